// Start-up plane Poiseuille flow (Morris et al. 1997): plates z = 0 and L, body force F along
// periodic x, laminar viscosity. u(L/2)/u_max against the exact series at the tabulated times:
// within 3% at the finest resolution, and the error falls as the resolution rises.
#include <gtest/gtest.h>

#include <cstdio>

#include "support/sim_helpers.h"

namespace sekiryu {
namespace {

constexpr double L = 1e-3, nu = 1e-6, F = 1e-4;
const double umax = F * L * L / (8 * nu);

double exact_u(double y, double t) {  // u(y, t) from the series solution, y from the lower plate
  const double pi = 3.14159265358979323846;
  double u = F * y * (L - y) / (2 * nu);
  for (int n = 0; n < 200; ++n) {
    const double k = 2 * n + 1;
    u -= 4 * F * L * L / (nu * pi * pi * pi * k * k * k) * std::sin(k * pi * y / L) * std::exp(-k * k * pi * pi * nu * t / (L * L));
  }
  return u;
}
double exact_centre(double t) { return exact_u(L / 2, t); }

// Largest relative error of u(L/2)/u_max over the tabulated times. DBC walls (own velocity): the
// plates are the first wall rows, z = 0 and L. Extrapolated wall velocities (Adami et al. 2012):
// the plates lie half a spacing beyond the fluid rows, so the centre falls between two rows,
// which are compared with the exact profile at their heights.
double max_error(int cells, WallVelocity walls = WallVelocity::own, bool renormalise = false) {
  const bool half = walls == WallVelocity::extrapolated;
  SceneConfig s;
  s.file = "<poiseuille>";
  s.dimension = 2;
  s.dp = L / cells;
  s.t_end = 1;
  s.gravity = {F, 0, 0};
  s.eos.c0 = 10 * umax * 10;  // Mach 0.01: compressibility far below the tolerance
  s.viscosity.kind = ViscosityKind::laminar;
  s.viscosity.nu = nu;
  s.density_diffusion.kind = DensityDiffusionKind::none;
  s.viscosity.wall_velocity = walls;
  s.viscosity.renormalise = renormalise;
  const int nx = 12;
  const double lx = nx * s.dp;
  s.domain.min = Vec3d{0, 0, -5 * s.dp};
  s.domain.max = Vec3d{lx, 0, L + 4 * s.dp};
  s.domain.periodic = {true, false, false};
  FluidBox f;
  f.min = {0, 0, 0};
  f.max = {lx - 0.5 * s.dp, 0, half ? L - 0.5 * s.dp : L};
  f.hydrostatic = false;
  s.fluid.push_back(f);
  const double walls_z[2] = {half ? -3 * s.dp : -2 * s.dp, L};
  const double plate = half ? -0.5 * s.dp : 0.0;  // the lower plate
  for (double z0 : walls_z) {  // three layers per wall: the kernel support
    BoundaryBox b;
    b.min = {0, 0, z0};
    b.max = {lx - 0.5 * s.dp, 0, z0 + 2 * s.dp};
    b.fill = BoxFill::solid;
    s.boundaries.push_back(b);
  }
  auto e = make_engine(s, build_particles(s), Device::cpu);
  double worst = 0;
  const double ref[] = {0.17862, 0.33877, 0.65999, 0.88798, 0.99258, 0.99995};
  const double times[] = {0.0225, 0.045, 0.1125, 0.225, 0.5, 1.0};
  for (int k = 0; k < 6; ++k) {
    test::run_until(*e, times[k]);
    const ParticleSet p = test::snapshot(*e);
    double sum = 0, want = 0;
    int cnt = 0;
    const double zc = plate + L / 2, window = half ? 0.6 * s.dp : 0.25 * s.dp;
    for (size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == 0 && std::abs(p.pos[i].z - zc) < window) {
        sum += p.vel[i].x;
        want += exact_u(p.pos[i].z - plate, times[k]);
        ++cnt;
      }
    const double got = sum / cnt / umax, exact = want / cnt / umax;
    EXPECT_NEAR(exact_centre(times[k]) / umax, ref[k], 2e-5);  // the table is the series
    const double err = std::abs(got - exact) / exact;
    std::printf("  L/dp %d t %.4f s: u/umax %.5f exact %.5f error %.2f%%\n", cells, times[k], got, exact, 100 * err);
    worst = std::max(worst, err);
  }
  return worst;
}

TEST(Poiseuille, StartupMatchesMorrisAndConverges) {
  const double e10 = max_error(10), e20 = max_error(20), e40 = max_error(40);
  std::printf("  worst error: L/dp 10: %.2f%%, 20: %.2f%%, 40: %.2f%%\n", 100 * e10, 100 * e20, 100 * e40);
  EXPECT_LT(e40, 0.03);
  EXPECT_LT(e20, e10);
  EXPECT_LT(e40, e20);
}

// The same start-up with extrapolated wall velocities (viscosity.wall_velocity): no-slip on the
// plates half a spacing beyond the fluid.
TEST(Poiseuille, StartupWithExtrapolatedWallVelocity) {
  const double e10 = max_error(10, WallVelocity::extrapolated), e20 = max_error(20, WallVelocity::extrapolated),
               e40 = max_error(40, WallVelocity::extrapolated);
  std::printf("  extrapolated walls, worst error: L/dp 10: %.2f%%, 20: %.2f%%, 40: %.2f%%\n", 100 * e10, 100 * e20,
              100 * e40);
  EXPECT_LT(e40, 0.03);
  EXPECT_LT(e40, e20);
}

// Renormalised viscous term (viscosity.renormalise), with DBC and with extrapolated walls.
TEST(Poiseuille, StartupRenormalised) {
  double e[3], x[3];
  const int cells[3] = {10, 20, 40};
  for (int k = 0; k < 3; ++k) {
    e[k] = max_error(cells[k], WallVelocity::own, true);
    x[k] = max_error(cells[k], WallVelocity::extrapolated, true);
  }
  std::printf("  renormalised, worst error L/dp 10 / 20 / 40: DBC %.2f / %.2f / %.2f%%, extrapolated walls %.2f / %.2f / %.2f%%\n",
              100 * e[0], 100 * e[1], 100 * e[2], 100 * x[0], 100 * x[1], 100 * x[2]);
  EXPECT_LT(e[2], 0.025);
  EXPECT_LT(e[2], e[1]);
  EXPECT_LT(x[2], 0.02);
  EXPECT_LT(x[2], x[1]);
}

}  // namespace
}  // namespace sekiryu
