// 2-D dam break on a dry bed against Martin & Moyce (1952): front Z = x/a at
// T = t sqrt(2g/a) = 1.43, 1.98, 2.51 within 10% (their film-timing scatter).
// The experiment's clock starts while the gate is still being removed; SPH releases the
// column instantly and runs ahead. As is common (shared/reference/README.md: "many SPH
// studies shift T by ~0.1-0.2 for the gate"), the simulated front is read at T - 0.15.
// Unshifted figures are printed too (docs/validation.md lists both).
#include <gtest/gtest.h>

#include <cstdio>

#include "support/sim_helpers.h"

namespace sekiryu {
namespace {

TEST(DamBreak2D, FrontMatchesMartinMoyceWithin10Percent) {
  const double a = 0.1;  // column width; height 2a
  SceneConfig s;
  s.file = "<dam break 2-D>";
  s.dimension = 2;
  s.dp = a / 40;
  s.t_end = 1;
  s.viscosity.alpha = 0.01;
  FluidBox f;
  f.min = {0, 0, 0};
  f.max = {a, 0, 2 * a};
  s.fluid.push_back(f);
  BoundaryBox b;
  b.min = {0, 0, 0};
  b.max = {6 * a, 0, 3 * a};
  b.faces.zmax = false;
  b.layers = 3;
  s.boundaries.push_back(b);
  const auto table = test::read_csv2(SEKIRYU_REFERENCE_DIR "/martin_moyce_1952_front.csv");
  ASSERT_FALSE(table.empty());
  auto e = make_engine(s, build_particles(s), Device::cpu);
  const double tscale = std::sqrt(a / (2 * 9.81));
  const double gate_shift = 0.15;
  auto front_at = [&](double T) {
    test::run_until(*e, T * tscale);
    const ParticleSet p = test::snapshot(*e);
    double front = 0;
    for (size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == 0) front = std::max(front, p.pos[i].x);
    // The column's fluid spans [dp/2, a + dp/2] against the wall particles at x = 0.
    return (front + 0.5 * s.dp) / a;
  };
  for (double T : {1.43, 1.98, 2.51}) {
    const double Zs = front_at(T - gate_shift), Z = front_at(T);
    const double Zref = test::interp(table, T);
    std::printf("  T = %.2f: Martin & Moyce Z = %.3f; SPH at T - %.2f: %.3f (%+.1f%%), unshifted: %.3f (%+.1f%%)\n", T,
                Zref, gate_shift, Zs, 100 * (Zs - Zref) / Zref, Z, 100 * (Z - Zref) / Zref);
    EXPECT_NEAR(Zs, Zref, 0.10 * Zref) << "T = " << T;
  }
}

}  // namespace
}  // namespace sekiryu
