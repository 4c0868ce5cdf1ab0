#pragma once
// The scene: what a user writes (YAML), validated, in SI units. Pure data; the parser
// (scene_yaml.cpp) fills it and reports errors with file, line, key and value.
#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sekiryu/sim/vec.h"

namespace sekiryu {

// Raised for any invalid input; the message already names file, line, key and value.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Sizes the reader bounds before it loops over them (docs/scene.md): names become file names
// and HDF5 attributes, and a gauge list is read and checked item by item.
inline constexpr size_t kMaxNameLength = 255;   // characters of the scene's and any item's name
inline constexpr size_t kMaxGauges = 100'000;

enum class KernelKind { wendland, cubic };
enum class ViscosityKind { artificial, laminar, laminar_sps };
// How the Morris term combines two particles' effective viscosities (materials only).
enum class PairMean : uint8_t { harmonic, geometric, arithmetic };
// The velocity a wall particle shows the viscous terms: its own (DBC), or extrapolated from the
// fluid beside it so that no-slip holds on the wall surface, half a spacing out (Adami et al. 2012).
enum class WallVelocity : uint8_t { own, extrapolated };
enum class Activity : uint8_t { automatic, on, off };
// dbc: wall density integrated by continuity (clamped at rho0); extrapolated: set from the fluid
// around each wall particle (Adami, Hu & Adams 2012).
enum class WallPressure : uint8_t { dbc, extrapolated };
struct WallsConfig {
  WallPressure pressure = WallPressure::dbc;
};
enum class DensityDiffusionKind { none, molteni, fourtakas };
// Transported pore-water pressure (thesis Chapter 4): off, the thesis's quasi-saturated form
// (4.17-4.18) or the storage-consistent form (METHOD.md section 3); docs/pore_pressure.md.
enum class PoreForm : uint8_t { off, thesis, storage };
// Where p_w starts (docs/pore_pressure.md): the static share of the pressure; zero; or drained, the
// static share relaxed by the diffusion alone to its steady state before t = 0.
enum class PoreStart : uint8_t { static_share, zero, drained };
// The Laplacian of the pore-pressure diffusion: Brookshaw's (4.19) or the Naive form of Asai et
// al. 2023 (4.21-4.27, on the corrected kernel gradient).
enum class PoreLaplacian : uint8_t { naive, brookshaw };
struct PoreWaterConfig {
  PoreLaplacian laplacian = PoreLaplacian::naive;
  double diffusion_cfl = 0.1;  // explicit diffusion sub-step: at most this times h^2 / D
  int max_substeps = 20;       // sub-steps per step before the diffusion limits the step itself
  int relax_max_iterations = 200000;  // drained start: diffusion sweeps before t = 0 at most
  double relax_tolerance = 1e-3;      // drained start: stop when the estimated residual is below this share
};
enum class IntegratorKind { symplectic, verlet };

struct KernelConfig {
  KernelKind kind = KernelKind::wendland;
  double h_over_dp = 0.0;  // 0: default sqrt(dimension), i.e. h = sqrt(3) dp in 3-D, sqrt(2) dp in 2-D
};

struct EosConfig {
  double rho0 = 1000.0;    // kg/m3
  double gamma = 7.0;
  double c0 = 0.0;         // m/s; 0: c0 = zeta * sqrt(|g| * h_ref)
  double zeta = 20.0;      // coefficient of sound
  double h_ref = 0.0;      // m; 0: the tallest fluid block
};

struct ViscosityConfig {
  ViscosityKind kind = ViscosityKind::artificial;
  double alpha = 0.01;     // artificial viscosity coefficient
  double nu = 1.0e-6;      // m2/s kinematic viscosity (laminar, laminar_sps)
  double cs = 0.12;        // Smagorinsky constant (SPS)
  double ci = 0.0066;      // Yoshizawa constant (SPS)
  bool boundary = true;    // apply viscosity in fluid-boundary pairs
  PairMean pair_mean = PairMean::harmonic;  // materials: mu_i + mu_j replaced by twice this mean
  WallVelocity wall_velocity = WallVelocity::own;
  bool renormalise = false;  // viscous term scaled by d / its kernel's second moment per particle
  // Materials: the Morris term by backward Euler after the explicit update (no viscous dt limit).
  bool implicit = false;
  double implicit_cap_coef = 50.0;     // automatic mu_max = rho0 coef h c0 / cfl under implicit
  double implicit_tolerance = 1.0e-4;  // CG: residual velocity relative to the RMS velocity
  int implicit_max_iterations = 200;
};

struct DensityDiffusionConfig {
  DensityDiffusionKind kind = DensityDiffusionKind::fourtakas;
  double delta = 0.1;
};

struct IntegratorConfig {
  IntegratorKind kind = IntegratorKind::symplectic;
  int verlet_ns = 40;           // Euler step every Ns steps
  double cfl = 0.2;             // Courant number of 2.55
  double viscous_dt_coef = 0.125;  // dt <= coef * h^2 / nu
  double dt_fixed = 0.0;        // s; > 0 disables variable dt
  double dt_min = 1.0e-9;       // s; the run stops if dt falls below this
};

// A boundary (or fluid) region built from an axis-aligned box on the dp lattice.
enum class BoxFill { solid, surface };
struct BoxFaces {  // which faces a surface box draws
  bool xmin = true, xmax = true, ymin = true, ymax = true, zmin = true, zmax = true;
};

// Effective-viscosity laws (thesis 3.1-3.8, in the simple-shear-consistent form of
// docs/rheology.md): tau = 2 mu_eff D, gamma_dot = sqrt(2 D:D).
// elastoplastic: no effective viscosity; an elastic deviatoric stress limited by the yield
// stress (perfect plasticity, docs/rheology.md#elastoplastic-granular-material).
enum class RheologyKind { newtonian, bingham, cross, herschel_bulkley, hbp, elastoplastic };
// Elastoplastic: the velocity gradient that advances the stress. kernel: sum_j V_j (v_j - v_i) (x)
// grad W_ij; corrected: the same times M^-1, M = sum_j V_j r_ji (x) grad W_ij, exact for a linear
// field on any arrangement (the kernel sum reads 0.992 of it on a square 2-D lattice).
enum class VelocityGradient { kernel, corrected };
// Where the yield stress comes from: a constant, or the effective pressure p' (3.9-3.12).
enum class YieldKind { constant, mohr_coulomb, drucker_prager };

// One material: a source mass, an erodible bed, a granular column. Materials are indexed in
// the order the scene lists them; particles carry that index.
struct Material {
  std::string name;
  double rho0 = 1000.0;      // kg/m3 reference density (the Tait EOS per phase)
  RheologyKind rheology = RheologyKind::newtonian;
  double mu = 1.0e-3;        // Pa s: Newtonian viscosity, Bingham plastic viscosity, HB/HBP
                             // consistency K (Pa s^n), Cross zero-shear viscosity mu_0
  double mu_inf = 0.0;       // Pa s, Cross high-shear viscosity
  double n = 1.0;            // flow index (HB, HBP; the Cross exponent)
  double m = 100.0;          // s, Papanastasiou exponent (HBP)
  double mu_max = 0.0;       // Pa s, effective-viscosity cap; 0: automatic (docs/rheology.md)
  YieldKind yield = YieldKind::constant;
  double tau_y = 0.0;        // Pa, constant yield stress
  double cohesion = 0.0;     // Pa (Mohr-Coulomb, Drucker-Prager)
  double phi = 0.0;          // degrees, friction angle (Mohr-Coulomb, Drucker-Prager)
  bool erodible = false;     // bed: particles are held in place until they yield (3.13, 3.15)
  double porosity = 0.0;     // volume fraction of pores
  double water_content = 0.0;  // volumetric water content (<= porosity)
  bool saturated = false;    // yield on p' = p - p_w with the pore pressure of 3.16
  double pore_fluid_rho0 = 1000.0;  // kg/m3, the pore water's reference density (3.16)
  // Transported pore-water pressure (docs/pore_pressure.md). The conductivity k in m/s, or an
  // intrinsic permeability (m2) with the pore fluid's viscosity: k = kappa rho_w g / mu_w.
  PoreForm pore_pressure = PoreForm::off;
  double hydraulic_conductivity = 0.0;  // m/s
  double permeability = 0.0;            // m2
  double pore_fluid_viscosity = 1.0e-3; // Pa s
  double water_bulk_modulus = 2.0e9;    // Pa, K_w
  double air_bulk_modulus = 1.01325e5;  // Pa, K_a: isothermal air at atmospheric pressure
  // The start: the static share (n_w / n)(rho_w / rho0) p with undrained walls continuing it; 0
  // with no-flux walls (an unsaturated bed with no water table); or the static share relaxed to
  // the diffusion's steady state (a bed in equilibrium with the free water over it).
  PoreStart pore_pressure_start = PoreStart::static_share;
  double deposit_speed = 0.0;  // m/s; > 0: a particle that has flowed faster and is back below
                               // it comes to rest, held like a bed (deposition); 0: off
  double shear_modulus = 0.0;  // Pa, elastoplastic; 0: automatic (Poisson 0.3 on the EOS bulk modulus)
  // mu(I) (elastoplastic with a pressure yield; docs/rheology.md#rate-dependent-friction-mui):
  // the friction angle rises from phi at rest to phi_2 as the inertial number
  // I = gamma_dot d / sqrt(p' / rho_s) passes i0. phi_2 = 0: off (rate-independent).
  double phi_2 = 0.0;          // degrees, friction angle at I -> infinity (> phi)
  double i0 = 0.279;           // inertial number at which the friction is half-way (Jop et al. 2006)
  double grain_diameter = 0.0; // m, d
  double grain_density = 0.0;  // kg/m3, rho_s of the grains; 0: rho0
  VelocityGradient velocity_gradient = VelocityGradient::kernel;  // elastoplastic only
  std::string line;          // "file:line" where it was defined
  // A yield-stress viscosity law (bingham, cross, herschel_bulkley, hbp): the laws whose
  // effective viscosity diverges at rest and is held at the cap mu_max.
  bool viscoplastic() const {
    return rheology != RheologyKind::newtonian && rheology != RheologyKind::elastoplastic;
  }
};
constexpr int kMaxMaterials = 8;

struct FluidBox {
  Vec3d min{}, max{};       // m
  std::string material;     // name in materials; empty: the first (or the scene's only) material
  int material_index = 0;   // resolved by the parser
  Vec3d velocity{};         // m/s initial velocity
  bool hydrostatic = true;  // initial density from the Tait hydrostatic profile
  std::string line;         // "file:line" where it was defined, for messages
};

struct BoundaryBox {
  Vec3d min{}, max{};
  BoxFill fill = BoxFill::surface;
  BoxFaces faces{};
  int layers = 1;           // surface boxes: layers drawn outward from each face
  std::string motion;       // name of a motion, or empty for fixed
  std::string line;
};

// Prescribed rigid translation: velocity between t_start and t_end, at rest otherwise.
struct Motion {
  std::string name;
  Vec3d velocity{};         // m/s
  double t_start = 0.0;     // s
  double t_end = 1.0e30;    // s
};

// Cell-linked list: cells of 2h / cells_per_support; each particle scans
// (2 cells_per_support + 1)^d cells. Finer cells test fewer candidate pairs.
struct NeighbourConfig {
  int cells_per_support = 2;
  // Fixed boundary particles with no fluid particle in their neighbour cells skip the neighbour
  // sweeps: what they would compute there is exactly zero (docs/ARCHITECTURE.md, "One time step").
  // auto: on when fixed boundary particles are most of the scene (terrain), where it pays.
  Activity activity = Activity::automatic;
};

struct DomainConfig {
  std::optional<Vec3d> min, max;   // m; default: particle bounding box plus margin
  std::array<bool, 3> periodic{false, false, false};
  // Outflow (docs/scene.md, "domain"): fluid and bed particles that cross a face marked here
  // (xmin, xmax, ymin, ymax, zmin, zmax) leave the simulation, counted (Engine::take_outflow);
  // crossing another face stops the run.
  std::array<bool, 6> outflow{false, false, false, false, false, false};
  // Terrain scenes: a fluid particle over a grid column with no fixed boundary particle (off the
  // terrain: it left the computation area) or more than 2h below the column's lowest one (it
  // fell through the terrain) leaves too.
  bool terrain_outflow = false;
  bool any_outflow() const {
    for (bool b : outflow)
      if (b) return true;
    return terrain_outflow;
  }
};

struct OutputConfig {
  double every = 0.0;       // s of simulated time between snapshots; 0: only the last
  bool vtk = true;          // write .vtu + .pvd beside the HDF5 snapshots
};

// Where the scene's coordinates sit on the Earth: x, y are the projected coordinates of the
// CRS (metres), z the elevation. The DTM's geotransform travels so products land on its grid.
struct Georef {
  bool present = false;
  std::string crs;                       // WKT or any definition GDAL reads ("EPSG:32725")
  std::array<double, 6> geotransform{};  // GDAL order: x0, dx, rx, y0, ry, dy
};

// A measuring point, wall or section (docs/scene.md, "gauges"): read and checked with the scene,
// evaluated by the products (libpost), never by the solver, so gauges cost a run nothing.
enum class GaugeKind { point, wall, section };
struct GaugeConfig {
  std::string name;
  GaugeKind type = GaugeKind::point;
  Vec3d position{};                 // m; point
  Vec3d point{};                    // m; section: a point of the plane
  Vec3d normal{1.0, 0.0, 0.0};      // wall: force direction, fluid into wall; section: plane normal
  std::optional<Vec3d> min, max;    // m; wall: required; section: optional (unbounded)
  std::string line;                 // "file:line" of the entry, for messages
};

// An inlet (docs/scene.md, "inlets"): a material fed into the scene through a cross-section of the
// terrain at a prescribed discharge Q(t) (a hydrograph) and speed, for flows fed from upstream.
struct Inlet {
  std::string name;
  std::string material;        // name in materials; empty: the first (or the scene's only phase)
  int material_index = 0;      // resolved by the parser
  Vec3d from{}, to{};          // m: the section's ends (x, y; z unused: the flow enters on the terrain)
  Vec3d direction{};           // horizontal direction of the inflow; zero: the section's normal, downhill
  double speed = 1.0;          // m/s, along the terrain
  // (t s, Q m3/s; m2/s in 2-D): Q linear between the points, 0 before the first and after the last.
  std::vector<std::array<double, 2>> hydrograph;
  std::string line;            // "file:line" of the entry, for messages
};

struct SceneConfig {
  std::string file;         // where it came from (for messages)
  std::string text;         // the YAML it was parsed from (snapshots carry it)
  std::string name = "scene";
  int dimension = 3;        // 2: the x-z plane (y = 0), as DualSPHysics does
  double dp = 0.0;          // m, particle spacing (required)
  Vec3d gravity{0.0, 0.0, -9.81};  // m/s2
  double t_end = 0.0;       // s (required)
  KernelConfig kernel;
  EosConfig eos;
  ViscosityConfig viscosity;
  WallsConfig walls;
  PoreWaterConfig pore_water;
  DensityDiffusionConfig density_diffusion;
  IntegratorConfig integrator;
  NeighbourConfig neighbours;
  DomainConfig domain;
  OutputConfig output;
  std::vector<FluidBox> fluid;
  std::vector<BoundaryBox> boundaries;
  std::vector<Motion> motions;
  // Empty: one Newtonian phase with eos.rho0 and the viscosity block (the rheology module is
  // off and costs nothing). Non-empty: per-particle materials with their own rho0 and law.
  std::vector<Material> materials;
  bool rheology_enabled() const { return !materials.empty(); }
  bool has_erodible() const {
    for (const Material& m : materials)
      if (m.erodible) return true;
    return false;
  }
  bool has_elastoplastic() const {
    for (const Material& m : materials)
      if (m.rheology == RheologyKind::elastoplastic) return true;
    return false;
  }
  bool has_pore_pressure() const {
    for (const Material& m : materials)
      if (m.pore_pressure != PoreForm::off) return true;
    return false;
  }
  bool has_deposition() const {
    for (const Material& m : materials)
      if (m.deposit_speed > 0) return true;
    return false;
  }
  std::string particles_file;  // prepared particles (HDF5 snapshot format) instead of boxes
  Georef georef;
  std::vector<GaugeConfig> gauges;
  std::vector<Inlet> inlets;
};

// Parses and validates a YAML scene. Throws InputError naming file, line, key and value.
SceneConfig load_scene(const std::string& path);
SceneConfig parse_scene(const std::string& yaml_text, const std::string& name_for_messages);
// Writes a scene as YAML through the schema: every key, so that the file states all the
// physics it runs with (defaults included) and reads back to the same scene.
struct SceneWriteOptions {
  std::string header;  // comment lines at the top (without '#')
  // Comments after keys: {"eos.c0", "from zeta"}; a section name comments its header line.
  std::vector<std::pair<std::string, std::string>> comments;
};
std::string write_scene(const SceneConfig& s, const SceneWriteOptions& o = {});
// The Markdown key table of a section ("top", "eos", "materials[i]", ...) from the schema.
std::string scene_key_table(const std::string& section);
// `markdown` (docs/scene.md, named `name` in messages) with every generated table, between
// "<!-- keys: SECTION -->" and "<!-- /keys -->", brought up to date.
std::string update_scene_docs(const std::string& markdown, const std::string& name);
// A file holding only a `materials:` list, read by the scene's material reader (same checks,
// messages with the file's lines).
std::vector<Material> parse_materials(const std::string& yaml_text, const std::string& file);
// Only the `gauges` list of a scene's text (a snapshot's run/scene_text), read and checked by
// the scene's own gauge reader; every other top-level key is accepted and not read.
std::vector<GaugeConfig> parse_scene_gauges(const std::string& yaml_text, const std::string& file);
// Throws InputError naming the gauge's line when a point, a section's point or a wall's box lies
// outside the domain [lo, hi] (2-D ignores y); `file` names gauges without a line.
void check_gauges_in_domain(const std::vector<GaugeConfig>& gauges, const Vec3d& lo, const Vec3d& hi, int dimension,
                            const std::string& file);

// The scene's names of a kernel and of a rheology.
const char* name_of(KernelKind k);
const char* name_of(RheologyKind r);

}  // namespace sekiryu
