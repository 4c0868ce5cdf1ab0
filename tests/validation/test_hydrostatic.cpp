// Still water in a 2-D tank (reference: p = rho0 g d, thesis 2.33 hydrostatics; reference
// README "Hydrostatics"). After >= 20,000 steps the pressure at depths d = H/4, H/2, 3H/4
// (tank centre) is within 2% of rho0 g d, kinetic energy has decayed from its start-up peak,
// and nothing blew up. Both integrators; and with the walls' pressure extrapolated from the fluid
// (walls.pressure: extrapolated), where the bottom wall row must also read rho0 g d within 3%.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "support/sim_helpers.h"

namespace sekiryu {
namespace {

void check(IntegratorKind integ, WallPressure walls = WallPressure::dbc) {
  SceneConfig s = test::hydrostatic_tank_scene(integ);
  s.walls.pressure = walls;
  const ParticleSet p0 = build_particles(s);
  auto e = make_engine(s, p0, Device::cpu);
  const long steps = 20000;
  double ke_peak = 0, ke_late = 0;
  for (long n = 1; n <= steps; ++n) {
    e->step();
    if (n % 250 == 0) {
      const double ke = test::kinetic_energy(test::snapshot(*e), e->derived().mass);
      ke_peak = std::max(ke_peak, ke);
      if (n > steps * 3 / 4) ke_late = std::max(ke_late, ke);
    }
  }
  const ParticleSet p = test::snapshot(*e);
  // Free surface: half a spacing above the mean height of the top particles near the centre.
  double top = -1e9;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == 0 && std::abs(p.pos[i].x - 0.3) < 0.1) top = std::max(top, p.pos[i].z);
  top += 0.5 * s.dp;
  const double g = 9.81, rho0 = s.eos.rho0, H = 0.3;
  for (double frac : {0.25, 0.5, 0.75}) {
    const double d = frac * H;
    const double pr = test::probe_pressure(p, *e, s, {0.3, 0.0, top - d});
    const double exact = rho0 * g * d;
    std::printf("  t %.3f s, d = %.3f m: p = %.1f Pa, rho g d = %.1f Pa, error %.2f%%\n", e->time(), d, pr,
                exact, 100 * (pr - exact) / exact);
    EXPECT_NEAR(pr, exact, 0.02 * exact) << "depth " << d;
  }
  if (walls == WallPressure::extrapolated) {  // the bottom wall row under the tank's centre
    const double b = e->derived().b;
    double pw = 0;
    int n = 0;
    for (size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] != 0 && std::abs(p.pos[i].x - 0.3) < 0.1 && std::abs(p.pos[i].z) < 0.25 * s.dp) {
        pw += b * (std::pow(p.rho[i] / rho0, s.eos.gamma) - 1.0);
        ++n;
      }
    ASSERT_GT(n, 0);
    pw /= n;
    const double exact = rho0 * g * top;
    std::printf("  bottom wall row (z = 0, %d particles): p = %.1f Pa, rho g d = %.1f Pa, error %.2f%%\n", n, pw, exact,
                100 * (pw - exact) / exact);
    EXPECT_NEAR(pw, exact, 0.03 * exact);
  }
  std::printf("  kinetic energy: start-up peak %.3e J/m, last quarter max %.3e J/m\n", ke_peak, ke_late);
  EXPECT_LT(ke_late, 0.5 * ke_peak);
  // Settled: particle speeds far below the wave speed sqrt(gH).
  double vmax = 0;
  for (size_t i = 0; i < p.size(); ++i) vmax = std::max(vmax, std::sqrt(norm2(to_double(p.vel[i]))));
  EXPECT_LT(vmax, 0.02 * std::sqrt(g * H));
}

TEST(Hydrostatic, SymplecticTankPressureWithin2Percent) { check(IntegratorKind::symplectic); }
TEST(Hydrostatic, VerletTankPressureWithin2Percent) { check(IntegratorKind::verlet); }
TEST(Hydrostatic, ExtrapolatedWallPressureWithin3Percent) { check(IntegratorKind::symplectic, WallPressure::extrapolated); }

}  // namespace
}  // namespace sekiryu
