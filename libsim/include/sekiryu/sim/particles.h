#pragma once
// Host-side particle state in structure-of-arrays, in id order: what snapshots hold and what
// the engine is built from. The single list of fields (name, type, unit) below drives
// allocation, HDF5/VTK names and docs/fields.md.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sekiryu/sim/vec.h"

namespace sekiryu {

// bed: an erodible-bed particle that has not yielded yet; it is held in place (like a boundary)
// until the yield test passes, then it turns fluid (entrained) for good.
enum class Kind : uint8_t { fluid = 0, boundary_fixed = 1, boundary_moving = 2, bed = 3 };

// How a particle left an erodible bed, in its `group` (which only moving boundaries use
// otherwise): entrained by the flow (it yielded with moving material in its support), or bed
// failure (the stability test released it with nothing moving in its support: a bed too steep for
// its friction). Issue 33: the products report the two apart.
enum class BedRelease : uint8_t { none = 0, entrained = 1, failed = 2 };

//  X(member, element type, components, unit, description)
#define SEKIRYU_PARTICLE_FIELDS(X)                                                     \
  X(pos, double, 3, "m", "position")                                                   \
  X(vel, float, 3, "m/s", "velocity")                                                  \
  X(rho, float, 1, "kg/m3", "density")                                                 \
  X(id, uint32_t, 1, "1", "particle id, stable over the run")                          \
  X(kind, uint8_t, 1, "1", "0 fluid, 1 fixed boundary, 2 moving boundary, 3 held bed")            \
  X(group, uint8_t, 1, "1", "moving boundary: index of its prescribed motion; fluid that left an erodible bed: 1 entrained by the flow, 2 bed failure (released with nothing moving in its support); else 0") \
  X(material, uint8_t, 1, "1", "index into the scene's materials (0 without materials)")

// Deviatoric stress of an elastoplastic material (Pa), symmetric: six components.
struct DeviatoricStress {
  float xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
};

struct ParticleSet {
  std::vector<Vec3d> pos;
  std::vector<Vec3f> vel;
  std::vector<float> rho;
  std::vector<uint32_t> id;
  std::vector<uint8_t> kind;
  std::vector<uint8_t> group;
  std::vector<uint8_t> material;
  // Optional (not in SEKIRYU_PARTICLE_FIELDS): empty unless a material is elastoplastic, so that
  // a restart carries on from the stress the run had reached (snapshot dataset 'stress').
  std::vector<DeviatoricStress> stress;
  // Optional: empty unless a material transports pore pressure (materials[].pore_pressure), so
  // that products read the field and a restart continues from it (snapshot dataset 'pore_pressure').
  std::vector<float> pore_pressure;

  size_t size() const { return pos.size(); }
  void resize(size_t n) {
    pos.resize(n); vel.resize(n); rho.resize(n); id.resize(n); kind.resize(n); group.resize(n); material.resize(n);
  }
  size_t count(Kind k) const {
    size_t c = 0;
    for (auto v : kind) c += (v == uint8_t(k));
    return c;
  }
};

// One material as the products need it.
struct MaterialConstants {
  std::string name;
  std::string law;         // the scene's rheology name
  double rho0 = 0;         // kg/m3, the phase's reference density (its Tait EOS)
  double mass = 0;         // kg, particle mass rho0 dp^dimension
  double pore_ratio = 0;   // rho_w / rho_sat of a saturated material (3.16), else 0
  bool erodible = false;
};

// The run's constants, so that a snapshot alone is enough to export and render it: products
// read these instead of re-reading or re-deriving the scene (which may not travel with the run).
// Absent (present = false) in snapshots written before they were stored.
struct RunConstants {
  bool present = false;
  double c0 = 0;             // m/s
  double gamma = 7;          // Tait exponent
  std::string kernel;        // "wendland" or "cubic"
  Vec3d gravity{};           // m/s2
  Vec3d domain_min{}, domain_max{};  // m, the computation domain
  std::vector<MaterialConstants> materials;  // the scene's `materials`, in order; empty: one phase
  bool georef = false;       // the scene's georef (CRS and geotransform of its DTM)
  std::string crs;
  std::array<double, 6> geotransform{};
  std::string scene_text;    // the scene file as the run read it (its gauges, for the products)
};

struct SnapshotMeta {
  double time = 0.0;   // s
  long step = 0;
  double dt = 0.0;     // s, last step
  double dp = 0.0;     // m
  double h = 0.0;      // m
  double rho0 = 0.0;   // kg/m3
  double mass = 0.0;   // kg, particle mass (uniform)
  int dimension = 3;
  std::string scene;   // scene name
  std::string scene_file;
  RunConstants run;
  // Inlets (scene `inlets`): the volume each material has fed across its sections by this time
  // (m3; m2 in 2-D). Empty in a scene without inlets.
  std::vector<double> inflow;
};

}  // namespace sekiryu
