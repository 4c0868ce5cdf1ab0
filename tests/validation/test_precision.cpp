// Kilometre-scale coordinates (METHOD.md "precision"): a particle 5 km from the origin moving
// 1 mm per step stays within 1e-3 dp (dp = 0.3 m) of its exact path over 100,000 steps, with
// both integrators. The float32 control shows the tolerance is one float positions would miss.
#include <gtest/gtest.h>

#include <cstdio>

#include "support/sim_helpers.h"

namespace sekiryu {
namespace {

void check(IntegratorKind integ) {
  SceneConfig s;
  s.file = "<precision>";
  s.dimension = 3;
  s.dp = 0.3;
  s.t_end = 1e9;
  s.gravity = {0, 0, 0};
  s.eos.c0 = 10;
  s.integrator.kind = integ;
  s.integrator.dt_fixed = 1e-3;
  // A lone particle needs no fine grid: coarse cells keep the 100 m path cheap to index.
  s.kernel.h_over_dp = 4;
  s.neighbours.cells_per_support = 1;
  const Vec3d x0{5000.0, 3000.0, 1000.0};
  const Vec3f v{0.8f, 0.6f, 0.0f};  // |v| dt = 1 mm
  s.domain.min = Vec3d{x0.x - 3, x0.y - 3, x0.z - 3};
  s.domain.max = Vec3d{x0.x + 83, x0.y + 63, x0.z + 3};
  ParticleSet p;
  p.resize(1);
  p.pos[0] = x0; p.vel[0] = v; p.rho[0] = 1000; p.id[0] = 0;
  p.kind[0] = uint8_t(Kind::fluid); p.group[0] = 0;
  s.fluid.push_back(FluidBox{});  // the engine takes particles as given
  auto e = make_engine(s, p, Device::cpu);
  const long steps = 100000;
  for (long n = 0; n < steps; ++n) e->step();
  const ParticleSet q = test::snapshot(*e);
  const long double t = (long double)steps * 1e-3L;
  const long double ex = x0.x + t * v.x, ey = x0.y + t * v.y;
  const double err = std::sqrt(double((q.pos[0].x - ex) * (q.pos[0].x - ex) + (q.pos[0].y - ey) * (q.pos[0].y - ey)));
  // Control: the same walk in float32 absolute coordinates.
  float fx = float(x0.x);
  for (long n = 0; n < steps; ++n) fx += float(1e-3 * v.x);
  const double ferr = std::abs(double(fx) - double(ex));
  std::printf("  error after %ld steps: %.3e m (tolerance %.1e m); float32 positions: %.3e m\n", steps, err,
              1e-3 * s.dp, ferr);
  EXPECT_LT(err, 1e-3 * s.dp);
  EXPECT_GT(ferr, 1e-3 * s.dp);  // the tolerance is a real one
}

TEST(Precision, FiveKilometresFromOriginSymplectic) { check(IntegratorKind::symplectic); }
TEST(Precision, FiveKilometresFromOriginVerlet) { check(IntegratorKind::verlet); }

}  // namespace
}  // namespace sekiryu
