#pragma once
// The solver's public face: build an engine from a scene and its particles, step it, read
// particles back. Backends (OpenMP CPU, CUDA) share one generic implementation; this header
// needs no CUDA.
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sekiryu/sim/particles.h"
#include "sekiryu/sim/scene.h"

namespace sekiryu {

enum class Device { cpu, cuda, automatic };
Device parse_device(const std::string& s);  // "cpu" | "cuda" | "auto"
const char* device_name(Device d);
bool cuda_available();        // built with CUDA and a device is present
std::string cuda_device_name();  // empty without one

// The run cannot go on (NaN, particles leaving the domain, dt collapse): the message says
// which particle, where and why.
struct SimulationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Wall time per named phase, accumulated since the last reset (seconds).
struct PhaseTimes {
  double sort = 0, neighbours = 0, forces = 0, integrate = 0;
  double total() const { return sort + neighbours + forces + integrate; }
};

// Derived constants, computed once from the scene (and reported by `run` and `bench`).
struct Derived {
  double h = 0, c0 = 0, mass = 0, b = 0;
  Vec3d domain_min{}, domain_max{};
  int ncell[3] = {1, 1, 1};
};
Derived derive(const SceneConfig& s, const ParticleSet& p);
// A material's viscosity cap mu_max (Pa s): its own, or the automatic rho0 viscous_dt_coef h c0 /
// cfl that makes the viscous time-step limit equal the acoustic one (docs/rheology.md); under
// viscosity.implicit, implicit_cap_coef in place of viscous_dt_coef.
double viscosity_cap(const SceneConfig& s, const Derived& d, const Material& m);
// A material's transported pore pressure (materials[].pore_pressure; docs/pore_pressure.md):
// dp_w/dt = diffusivity lap p_w + stiffness eps_v_dot. The stiffness is the form's, capped at the
// mixture's numerical bulk modulus rho0 c0^2 (`form_stiffness` keeps the uncapped value for the
// log). gamma_w = rho_w |g| (standard gravity where the scene has none). Zeros when off.
struct PoreCoefficients {
  double conductivity = 0;    // k, m/s
  double diffusivity = 0;     // D, m2/s
  double stiffness = 0;       // E, Pa
  double form_stiffness = 0;  // E before the cap, Pa
};
PoreCoefficients pore_coefficients(const SceneConfig& s, const Derived& d, const Material& m);
// The explicit diffusion sub-step's limit diffusion_cfl h^2 / D_max (s); infinity without pore pressure.
double pore_diffusion_dt(const SceneConfig& s, const Derived& d);
// The constants a snapshot carries for the products (particles.h RunConstants).
RunConstants run_constants(const SceneConfig& s, const Derived& d);

class Engine {
 public:
  virtual ~Engine() = default;
  virtual void step() = 0;                       // one time step; throws SimulationError
  virtual double time() const = 0;               // s
  virtual double dt() const = 0;                 // s, last step
  virtual long steps() const = 0;
  virtual size_t size() const = 0;
  virtual void download(ParticleSet& out) const = 0;  // in id order (gaps where particles left)
  virtual SnapshotMeta meta() const = 0;
  virtual size_t device_bytes() const = 0;       // bytes held by particle/grid buffers
  virtual const Derived& derived() const = 0;
  virtual Device device() const = 0;
  virtual void synchronize() const = 0;         // wait for queued device work
  // Continue from a checkpoint taken at (time, steps) after a step of dt; the next step starts
  // the integrator afresh (Verlet takes an Euler step). first_inflow_id: the first id the scene's
  // inlets hand out, one past the ids the scene itself builds (the checkpoint holds what they fed).
  virtual void resume_at(double time, long steps, double dt, uint32_t first_inflow_id) = 0;
  virtual void set_profiling(bool on) = 0;       // per-phase timing (synchronises phases)
  virtual PhaseTimes phase_times() const = 0;
  virtual void reset_phase_times() = 0;
  // The moving particles of yield-stress materials (bingham, cross, herschel_bulkley, hbp; fluid,
  // not deposited) and how many of them flow at their material's viscosity cap mu_max
  // (docs/rheology.md, "Time step and the viscosity cap"); {0, 0} without such materials.
  struct CapShare {
    size_t moving = 0, capped = 0;
  };
  virtual CapShare viscosity_cap() = 0;
  // The implicit viscous solves (viscosity.implicit) since the last call: how many, their
  // iterations (total and largest) and how many stopped at implicit_max_iterations; zero without
  // the implicit step. Resets the counts.
  struct ImplicitReport {
    long solves = 0, iterations = 0, max_iterations = 0, unconverged = 0;
  };
  virtual ImplicitReport implicit_viscosity() = 0;
  // The drained start (materials[].pore_pressure_start: drained), relaxed when the engine was made:
  // the diffusion sweeps, the pseudo-time they covered (s) and the residual estimate over the
  // largest |p_w| (pore_water.relax_tolerance); sweeps 0 when no material relaxes or on a restart.
  struct PoreRelaxReport {
    long sweeps = 0;
    double pseudo_time = 0, residual = 0;
  };
  virtual PoreRelaxReport pore_relaxation() const = 0;
  // Outflow (domain.outflow, domain.terrain_outflow): the particles taken out of the simulation
  // since the last call, each once, stamped with the time the step that found them began: the
  // snapshot at that time still holds them.
  enum class OutflowReason : uint8_t { xmin, xmax, ymin, ymax, zmin, zmax, off_terrain, below_terrain };
  struct OutflowEvent {
    double time = 0;  // s
    uint32_t id = 0;
    uint8_t kind = 0, material = 0;
    uint8_t group = 0;  // an eroded bed particle's BedRelease (moving boundaries' group otherwise)
    Vec3d pos{};
    Vec3f vel{};
    OutflowReason reason{};
  };
  virtual std::vector<OutflowEvent> take_outflow() = 0;
  // The cell index after the last step (docs/ARCHITECTURE.md, "Cells"): the cells it holds (each
  // (x, y) column's run between its lowest and highest occupied cell), its bytes, and the bytes
  // of a dense grid over the domain's bounding box (4 bytes a cell) for comparison.
  struct CellIndexReport {
    size_t cells = 0, columns = 0, bytes = 0;
    double dense_cells = 0, dense_bytes = 0;
  };
  virtual CellIndexReport cell_index() const = 0;
  // Activity (neighbours.activity): whether it is on (auto resolved), and the particles that swept
  // their neighbours in the last step (all but the fixed boundary particles with no fluid in their
  // neighbour cells; size() when off).
  virtual bool activity() const = 0;
  virtual size_t awake() = 0;
};
const char* outflow_reason_name(Engine::OutflowReason r);  // "xmin", ..., "off_terrain", "below_terrain"

// Particles must be in id order (ids strictly increasing: 0..N-1 for a scene, with gaps in a
// snapshot taken after outflow). Throws InputError on an inconsistent scene.
std::unique_ptr<Engine> make_engine(const SceneConfig& scene, const ParticleSet& particles,
                                    Device device);

// The particle limit of `sekiryu run` and `sekiryu prepare` (--max-particles), and the memory a
// particle costs the solver (host + device) in the messages that refuse a scene over it.
inline constexpr size_t kDefaultMaxParticles = 50'000'000;
inline constexpr double kBytesPerParticle = 150;

// Lattice particles for the scene's fluid and boundary boxes (boundary wins where they meet).
// Throws InputError, before any loop or allocation, when the boxes' lattice holds more than
// max_particles points (a dp typo must not hang the run counting 10^12 points).
ParticleSet build_particles(const SceneConfig& scene, size_t max_particles = kDefaultMaxParticles);

}  // namespace sekiryu
