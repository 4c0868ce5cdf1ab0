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
#include <filesystem>
#include <string>
#include <vector>
#include <functional>

#include "sekiryu/sim/cases.h"
#include "sekiryu/sim/engine.h"
#include "sekiryu/sim/run.h"
#include "support/device_param.h"
#include "support/sim_helpers.h"

namespace sekiryu {
namespace {

using ActivityMode = ::sekiryu::Activity;  // the test suite below is named Activity too

struct Sample {
  ParticleSet p;
  double share_first = 0, share_last = 0;
};

Sample run(SceneConfig s, bool activity, Device dev, long steps) {
  s.neighbours.activity = activity ? ActivityMode::on : ActivityMode::off;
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
  if (spreads && !test::quick()) {  // the sanitizer build's quarter run ends before the front spreads
    EXPECT_GT(on.share_last, on.share_first) << name << ": the flow spread, so more of the tank woke";
  }
}

SEKIRYU_DEVICE_TEST_SUITE(Activity);

// auto: on only where fixed boundary particles are most of the scene. The dam break's are a
// quarter (its water fills the tank's walls: activity would cost more than it saves there).
TEST_P(Activity, AutoIsOffOnTheDamBreakOnOnAFloorMostlyDry) {
  const SceneConfig s = dambreak3d_scene(0.0085, true);  // the benchmark's 171 k particles
  ASSERT_EQ(s.neighbours.activity, ActivityMode::automatic);
  EXPECT_FALSE(make_engine(s, build_particles(s), device())->activity());
  SceneConfig f = dambreak3d_scene(0.03, true);  // a coarse column on a floor four times the tank's area
  f.boundaries.front().max.x *= 4;  // the tank
  f.boundaries.front().max.y *= 4;
  f.domain.max = Vec3d{f.domain.max->x * 4, f.domain.max->y * 4, f.domain.max->z};
  const ParticleSet p = build_particles(f);
  ASSERT_GT(2 * p.count(Kind::boundary_fixed), p.size());
  EXPECT_TRUE(make_engine(f, p, device())->activity());
}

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

// The run log reports, at every snapshot after the start, the cell index against a dense grid
// and the share of particles that swept; with activity off, only the cell index.
TEST(ActivityLog, EverySnapshotReportsTheIndexAndTheShare) {
  for (bool activity : {true, false}) {
    SceneConfig s = dambreak3d_scene(0.04, true);
    s.neighbours.activity = activity ? ActivityMode::on : ActivityMode::off;
    s.t_end = 0.02;
    s.output.every = 0.01;
    RunOptions o;
    o.out_dir = (std::filesystem::temp_directory_path() / (activity ? "sekiryu_activity_log_on" : "sekiryu_activity_log_off")).string();
    std::filesystem::remove_all(o.out_dir);
    o.device = Device::cpu;
    std::vector<std::string> log;
    RunHooks hooks;
    hooks.log = [&](const std::string& l) { log.push_back(l); };
    ASSERT_TRUE(run_scene(s, o, hooks).ok);
    size_t index_lines = 0, share_lines = 0;
    for (const std::string& l : log) {
      index_lines += l.find(": cell index: ") != std::string::npos && l.find("(a dense grid: ") != std::string::npos;
      if (l.find(": activity: ") != std::string::npos) {
        ++share_lines;
        EXPECT_NE(l.find("particles swept their neighbours ("), std::string::npos) << l;
      }
    }
    EXPECT_EQ(index_lines, 2u);  // t = 0.01 s and 0.02 s
    EXPECT_EQ(share_lines, activity ? 2u : 0u);
  }
}

}  // namespace
}  // namespace sekiryu
