// Activity (neighbours.activity, issue 34): fixed boundary particles with no fluid in their
// neighbour cells skip their sweeps. Everything they would sum there needs a fluid neighbour, so
// the run must be the all-active run bit for bit: positions, velocities and densities of every
// particle after a few hundred steps, on the dam break (DBC), the erosional dam break (rheology,
// an erodible bed; also with extrapolated wall velocity) and the granular column (elastoplastic,
// extrapolated wall pressure). The share of particles that swept must follow the flow: well
// under all of them while the column stands in its corner of the tank, more once it spreads
// (the dam breaks; the granular column has barely started to move after 200 steps).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <functional>

#include "sekiryu/sim/cases.h"
#include "sekiryu/sim/engine.h"
#include "support/device_param.h"
#include "support/sim_helpers.h"

namespace sekiryu {
namespace {

struct Sample {
  ParticleSet p;
  double share_first = 0, share_last = 0;
};

Sample run(SceneConfig s, bool activity, Device dev, long steps) {
  s.neighbours.activity = activity;
  auto e = make_engine(s, build_particles(s), dev);
  Sample r;
  for (long k = 0; k < steps; ++k) {
    e->step();
    if (k == 0) r.share_first = double(e->awake()) / double(e->size());
  }
  r.share_last = double(e->awake()) / double(e->size());
  e->download(r.p);
  return r;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// steps: the CI length; the sanitizer build runs a quarter.
void expect_identical(const char* name, const SceneConfig& s, Device dev, long steps, bool spreads = true) {
  if (test::quick()) steps /= 4;
  const Sample on = run(s, true, dev, steps), off = run(s, false, dev, steps);
  std::printf("  %s: %zu particles, %ld steps; swept: %.1f%% at the first step, %.1f%% at the last (off: %.0f%%)\n", name,
              on.p.size(), steps, 100 * on.share_first, 100 * on.share_last, 100 * off.share_last);
  ASSERT_EQ(on.p.size(), off.p.size());
  EXPECT_TRUE(same_bits(on.p.id, off.p.id));
  EXPECT_TRUE(same_bits(on.p.pos, off.p.pos)) << name << ": positions differ";
  EXPECT_TRUE(same_bits(on.p.vel, off.p.vel)) << name << ": velocities differ";
  EXPECT_TRUE(same_bits(on.p.rho, off.p.rho)) << name << ": densities differ";
  EXPECT_TRUE(same_bits(on.p.kind, off.p.kind)) << name << ": kinds differ (entrainment)";
  EXPECT_DOUBLE_EQ(off.share_last, 1.0);
  // The column fills a quarter of the tank's length: most of the tank's walls are asleep at first.
  EXPECT_LT(on.share_first, 0.8) << name;
  if (spreads) {
    EXPECT_GT(on.share_last, on.share_first) << name << ": the flow spread, so more of the tank woke";
  }
}

SEKIRYU_DEVICE_TEST_SUITE(Activity);

TEST_P(Activity, DamBreakIsTheAllActiveRunBitForBit) {
  expect_identical("dam break (dualsphysics settings)", dambreak3d_scene(0.03, true), device(), 300);
  expect_identical("dam break (defaults)", dambreak3d_scene(0.03, false), device(), 200);
}

TEST_P(Activity, ErosionAndGranularAreTheAllActiveRunBitForBit) {
  expect_identical("erosional dam break", erosion_dambreak3d_scene(0.03), device(), 200);
  SceneConfig wv = erosion_dambreak3d_scene(0.03);
  wv.viscosity.wall_velocity = WallVelocity::extrapolated;
  expect_identical("erosional dam break, wall velocity extrapolated", wv, device(), 200);
  SceneConfig g = granular_dambreak3d_scene(0.03);
  g.domain.min = Vec3d{-0.1, -0.1, -0.1};  // three wall layers of 0.03 m reach below the case's -0.05 m
  expect_identical("granular column (walls.pressure extrapolated)", g, device(), 200, false);  // still standing
}

}  // namespace
}  // namespace sekiryu
