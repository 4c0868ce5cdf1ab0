// A steady 2-D jet on a wall: a long fluid rod of height A moving at v, no gravity, hits a
// vertical wall and turns along it. While the rod feeds the wall, the wall takes the jet's
// x-momentum flux F = rho Q v = rho A v^2 per unit width. The wall-force gauge's pair force
// (libpost gauges.h) is checked against it within 10% over the steady part; the momentum the
// fluid loses in that time checks the run itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "sekiryu/post/gauges.h"
#include "sekiryu/sim/engine.h"
#include "support/sim_helpers.h"

namespace sekiryu {
namespace {

TEST(Jet, SteadyJetOnWallGivesRhoQv) {
  // 5 particles across the jet: coarse, but the mean force over the steady part is already
  // within 10% (dp 0.01 gave +9% as well, at 40x the cost).
  const double dp = 0.02, A = 0.1, v = 1.0, L = 1.0, gap = 0.1, wall_x = L + gap;
  SceneConfig s;
  s.file = "<jet on a wall>";
  s.name = "jet";
  s.dimension = 2;
  s.dp = dp;
  s.t_end = 1e9;
  s.gravity = {0, 0, 0};
  s.eos.c0 = 10 * v;          // Mach 0.1
  s.viscosity.alpha = 0.1;    // damps the impact's acoustic ringing in the rod
  s.integrator.kind = IntegratorKind::symplectic;
  FluidBox f;
  f.min = {0, 0, -0.5 * A};
  f.max = {L, 0, 0.5 * A};
  f.velocity = {v, 0, 0};
  f.hydrostatic = false;
  s.fluid.push_back(f);
  // A solid wall 3 dp thick, tall enough that the sheets running up and down stay on it.
  BoundaryBox b;
  b.min = {wall_x, 0, -1.6};
  b.max = {wall_x + 2 * dp, 0, 1.6};
  b.fill = BoxFill::solid;
  s.boundaries.push_back(b);
  s.domain.min = Vec3d{-0.3, 0, -2.0};
  s.domain.max = Vec3d{wall_x + 0.3, 0, 2.0};
  const ParticleSet p0 = build_particles(s);
  auto e = make_engine(s, p0, Device::cpu);
  const post::GaugeEos eos{e->derived().c0, s.eos.gamma};
  const double mass = e->derived().mass;
  // The whole wall: the pair force counts every boundary particle the fluid reaches.
  const post::WallForceGauge g{"wall", {wall_x - 0.5 * dp, -1, -2}, {wall_x + 2.5 * dp, 1, 2}, {1, 0, 0}};
  // Steady part: from a quarter of the rod's passage after the head arrives (the impact
  // transient) to 80% of it (before the tail).
  const double t_a = gap / v + 0.25 * L / v, t_b = gap / v + 0.8 * L / v;
  double pair = 0, dbc = 0, px_a = 0, px_b = 0;
  int n = 0;
  auto momentum = [&](const ParticleSet& p) {
    double px = 0;
    for (size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == uint8_t(Kind::fluid)) px += mass * p.vel[i].x;
    return px;
  };
  double next = t_a;
  while (e->time() < t_b) {
    e->step();
    if (e->time() < next) continue;
    ParticleSet p;
    e->download(p);
    if (n == 0) px_a = momentum(p);
    const post::WallReading r = post::evaluate(g, p, e->meta(), eos);
    pair += r.pair_force;
    dbc += r.force;
    ++n;
    px_b = momentum(p);
    next += 0.005;
  }
  pair /= n;
  dbc /= n;
  const double exact = s.eos.rho0 * A * v * v;
  const double loss = (px_a - px_b) / (t_b - t_a);
  std::printf("  jet rho A v^2 = %.1f N/m over t = %.2f .. %.2f s (%d samples): pair force %.1f N/m (%+.1f%%), "
              "fluid momentum loss %.1f N/m (%+.1f%%), DBC p dp %.1f N/m (%+.0f%%)\n",
              exact, t_a, t_b, n, pair, 100 * (pair - exact) / exact, loss, 100 * (loss - exact) / exact, dbc,
              100 * (dbc - exact) / exact);
  EXPECT_GT(n, 80);
  EXPECT_NEAR(pair, exact, 0.10 * exact);
  EXPECT_NEAR(loss, exact, 0.15 * exact);
}

// The pair force on the left wall of the settled tank, against rho g H^2 / 2, is a measurement:
// `sekiryu_measure hydrostatic-wall-force` (tests/cases/post_cases.h).

}  // namespace
}  // namespace sekiryu
