#pragma once
// Hydrograph inlets (scene `inlets`, docs/scene.md): what each inlet feeds, when and where,
// planned once on the host from the scene and the terrain's particles. Host only.
//
// The flow enters through a buffer: a few slabs of particles upstream of the section that move as
// a rigid body (moving boundary particles, so the fluid sees them as a piston and they see nothing
// but the fluid), dp apart along the terrain. A slab turns fluid as it reaches the section. Slab k
// carries the hydrograph's volume of [k tau, (k+1) tau), tau = dp / speed, rounded so that the sum
// over slabs is the hydrograph's volume to one particle; it reaches the section at (k + 1/2) tau.
#include <cstdint>
#include <vector>

#include "sekiryu/sim/engine.h"

namespace sekiryu::detail {

double inlet_volume(const Inlet& in, double t);  // the integral of Q (m3/s; m2/s in 2-D) from 0 to t

struct InflowSlab {
  double t_emit = 0;   // s: it appears at the buffer's upstream end
  double t_cross = 0;  // s: it reaches the section and turns fluid
  uint32_t count = 0;  // particles
  uint32_t offset = 0; // its first id, less the plan's first id (ids go in emission order)
  uint16_t inlet = 0;
};

struct InletPlan {
  uint8_t material = 0;
  uint8_t group = 0;         // its motion slot, after the scene's motions
  Vec3d along{};             // direction of travel, parallel to the terrain's mean slope under the inlet
  Vec3d across{};            // the layers' direction: normal to `along`, upwards
  Vec3f velocity{};          // speed * along
  double speed = 0;
  std::vector<Vec3d> base;   // per column dp apart across the section: the first layer's centre at the section
  double gn = 0;             // gravity across the layers (m/s2), for the hydrostatic start
  float rho_fluid = 0;       // the material's rest density
};

struct InflowPlan {
  std::vector<InletPlan> inlets;
  std::vector<InflowSlab> slabs;  // in emission order (by t_emit, then inlet), those due by t_end
  double dp = 0;
  double particle_volume = 0;     // dp^dimension
  size_t particles = 0;           // the slabs' particles
  float rho_buffer = 0;           // the buffer's rest density (the boundary EOS's rho0)
  double c0 = 0, gamma = 7;
  bool empty() const { return inlets.empty(); }
};

// Throws InputError (naming the inlet's line) when an inlet's section has no terrain under it or
// its buffer would leave the domain.
InflowPlan plan_inflow(const SceneConfig& s, const Derived& d, const ParticleSet& ps);

// A slab's particles at time t: positions and densities (hydrostatic in the buffer's EOS).
void slab_particles(const InflowPlan& p, const InflowSlab& slab, double t, std::vector<Vec3d>& pos, std::vector<float>& rho);

// The slowest an inlet may be matched by c0 (WCSPH: c0 >= 10 |v|), and the deepest its inflow
// gets (Q max / (speed width)): derive() takes both into the derived c0.
double inlet_speed_max(const SceneConfig& s);
double inlet_depth_max(const SceneConfig& s);

}  // namespace sekiryu::detail
