#include "sekiryu/sim/cases.h"

#include <cmath>

namespace sekiryu {

extern const char* const kErosionDambreakMaterials;   // data/materials/erosion-dambreak.yaml
extern const char* const kGranularDambreakMaterials;  // data/materials/granular-dambreak.yaml

SceneConfig dambreak3d_scene(double dp, bool ds) {
  SceneConfig s;
  s.file = "<built-in dambreak-3d>";
  s.name = "dambreak-3d";
  s.dimension = 3;
  s.dp = dp;
  s.t_end = 1.5;
  s.gravity = {0, 0, -9.81};
  s.kernel.kind = ds ? KernelKind::cubic : KernelKind::wendland;
  s.kernel.h_over_dp = std::sqrt(3.0);
  s.eos.rho0 = 1000;
  s.eos.gamma = 7;
  s.eos.c0 = 20.0 * std::sqrt(9.81 * 0.3);
  s.viscosity.kind = ViscosityKind::artificial;
  s.viscosity.alpha = 0.1;
  s.density_diffusion.kind = DensityDiffusionKind::fourtakas;
  s.density_diffusion.delta = 0.1;
  s.integrator.kind = ds ? IntegratorKind::verlet : IntegratorKind::symplectic;
  s.integrator.verlet_ns = 40;
  s.integrator.cfl = 0.2;
  s.output.every = 0.05;
  FluidBox f;
  f.min = {0, 0, 0};
  f.max = {0.4, 0.67, 0.3};
  s.fluid.push_back(f);
  BoundaryBox tank;
  tank.min = {0, 0, 0};
  // The far side wall sits on the first lattice plane at or beyond y = 0.67, as DualSPHysics
  // draws it: the fluid then holds 47 x 78 x 35 = 128,310 particles at dp = 0.0085 m.
  tank.max = {1.6, std::ceil(0.67 / dp - 1e-9) * dp, 0.4};
  tank.faces.zmax = false;
  s.boundaries.push_back(tank);
  BoundaryBox obstacle;
  obstacle.min = {0.9, 0.24, 0};
  obstacle.max = {1.02, 0.36, 0.45};
  obstacle.faces.zmin = false;
  s.boundaries.push_back(obstacle);
  // Enough head room that splashes off the obstacle stay inside.
  s.domain.min = Vec3d{-0.05, -0.05, -0.05};
  s.domain.max = Vec3d{1.65, 0.72, 1.2};
  return s;
}

SceneConfig erosion_dambreak3d_scene(double dp) {
  SceneConfig s = dambreak3d_scene(dp, false);
  s.file = "<built-in erosion-dambreak-3d>";
  s.name = "erosion-dambreak-3d";
  s.materials = parse_materials(kErosionDambreakMaterials, "built-in data/materials/erosion-dambreak.yaml");
  s.fluid[0].material = "debris";
  FluidBox b;
  b.min = {0.4 + dp, 0, 0};
  b.max = {0.9 - dp, 0.67, 0.06};
  b.material = "bed";
  b.material_index = 1;
  s.fluid.push_back(b);
  return s;
}

SceneConfig erosion_pore_dambreak3d_scene(double dp) {
  SceneConfig s = erosion_dambreak3d_scene(dp);
  s.name = "erosion-pore-dambreak-3d";
  for (Material& m : s.materials) {
    if (!m.saturated) continue;
    m.saturated = false;
    m.pore_pressure = PoreForm::thesis;
    m.hydraulic_conductivity = 1e-7;
  }
  return s;
}

void add_glass_bead_mu_i(Material& m) {
  m.phi_2 = m.phi + (32.76 - 20.9);
  m.i0 = 0.279;
  m.grain_diameter = 5e-4;
  m.grain_density = 2450;
}

SceneConfig granular_dambreak3d_scene(double dp) {
  SceneConfig s = dambreak3d_scene(dp, false);
  s.file = "<built-in granular-dambreak-3d>";
  s.name = "granular-dambreak-3d";
  s.materials = parse_materials(kGranularDambreakMaterials, "built-in data/materials/granular-dambreak.yaml");
  s.walls.pressure = WallPressure::extrapolated;
  // Extrapolated walls push only by the pressure they copy from the flow, so they must fill the
  // kernel support below the fluid: one layer (the dam break's DBC tank) lets a particle that
  // reaches the layer's plane through it (the floor leaked at t = 0.21 s at dp 0.02).
  for (BoundaryBox& b : s.boundaries) b.layers = 3;
  s.domain.max->y += 3 * dp;
  return s;
}

double dambreak3d_dp_for(double n) {
  auto count = [](double dp) {
    const double r = 0.0085 / dp;
    return 128310.0 * r * r * r + 43186.0 * r * r;
  };
  double lo = 1e-5, hi = 0.2;
  for (int i = 0; i < 100; ++i) {
    const double mid = std::sqrt(lo * hi);
    (count(mid) > n ? lo : hi) = mid;
  }
  return std::sqrt(lo * hi);
}

}  // namespace sekiryu
