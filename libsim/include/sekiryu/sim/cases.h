#pragma once
// Built-in scenes used by `sekiryu bench` and the tests.
#include "sekiryu/sim/scene.h"

namespace sekiryu {

// DualSPHysics' first example (CaseDambreak): tank 1.6 x 0.67 x 0.4 m, open top; water column
// 0.4 x 0.67 x 0.3 m at the origin; obstacle 0.12 x 0.12 x 0.45 m at (0.9, 0.24, 0).
// dualsphysics_settings: cubic spline, h = sqrt(3) dp, artificial viscosity 0.1, Fourtakas
// delta 0.1, Verlet Ns 40, CFL 0.2, c0 = 20 sqrt(g 0.3), gamma 7. Otherwise this project's
// defaults (Wendland C2, Symplectic, same viscosity and diffusion).
SceneConfig dambreak3d_scene(double dp, bool dualsphysics_settings);

// The same tank as an erosional dam break: the column is a debris material (HBP with a
// Mohr-Coulomb yield stress, rho0 1800) and a 0.06 m erodible bed (Drucker-Prager, phi 30,
// rho0 1900) covers the floor from x = 0.4 m to the obstacle. The cost of rheology + erosion
// against dambreak3d_scene(dp, false) is the benchmark's Newtonian baseline.
SceneConfig erosion_dambreak3d_scene(double dp);
// The erosion dam break with the bed's pore pressure transported (thesis form, k 1e-7 m/s: D 0.068
// m2/s, one diffusion sub-step per step at dp 0.0085) instead of 3.16's static estimate: the
// module's cost against the same scene (bench case erosion-pore; CpuVsCuda.ErosionPorePressure3D).
SceneConfig erosion_pore_dambreak3d_scene(double dp);

// The dam-break column as dry sand (rheology: elastoplastic, Mohr-Coulomb phi 30, rho0 2600)
// on walls with extrapolated pressure: the granular module's benchmark and CPU-vs-CUDA case.
SceneConfig granular_dambreak3d_scene(double dp);

// Adds to an elastoplastic Mohr-Coulomb / Drucker-Prager material the mu(I) rate dependence Jop,
// Forterre & Pouliquen (2006) measured on glass beads, on top of its own phi: phi_2 = phi +
// (32.76 - 20.9) degrees, I0 0.279, d 0.5 mm, rho_s 2450 (bench case granular-mui, the tests).
void add_glass_bead_mu_i(Material& m);

// dp at which dambreak3d_scene holds about n particles (128,310 fluid + 43,186 boundary
// at dp = 0.0085 m in DualSPHysics; fluid scales as dp^-3, boundary as dp^-2).
double dambreak3d_dp_for(double n);

}  // namespace sekiryu
