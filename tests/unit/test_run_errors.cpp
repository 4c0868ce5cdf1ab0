// The run stops with a message that names the particle, where and why, and keeps the last
// good snapshot: a particle leaving the domain, a collapsing dt, a NaN.
#include <gtest/gtest.h>

#include <filesystem>

#include "sekiryu/sim/run.h"
#include "sekiryu/sim/snapshot_io.h"
#include "support/sim_helpers.h"

namespace sekiryu {
namespace {

SceneConfig falling_block() {
  SceneConfig s;
  s.file = "falling.yaml";
  s.name = "falling";
  s.dimension = 2;
  s.dp = 0.02;
  s.t_end = 2.0;
  s.output.every = 0.02;
  s.eos.c0 = 20;
  FluidBox f;
  f.min = {0, 0, 0.2};
  f.max = {0.1, 0, 0.3};
  s.fluid.push_back(f);
  s.domain.min = Vec3d{-0.1, 0, 0.0};
  s.domain.max = Vec3d{0.2, 0, 0.4};
  return s;
}

std::string fresh_dir(const char* name) {
  const auto d = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(d);
  return d.string();
}

TEST(RunErrors, ParticleLeavingDomainStopsAndKeepsLastGoodSnapshot) {
  RunOptions opt;
  opt.out_dir = fresh_dir("sekiryu_test_leaving");
  opt.device = Device::cpu;
  const RunResult r = run_scene(falling_block(), opt, {});
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("left the domain"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("particle "), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("domain.min/max"), std::string::npos) << r.error;
  // Free fall from z = 0.2 to the domain floor takes sqrt(2 * 0.2 / g) = 0.2 s.
  EXPECT_NEAR(r.time, 0.2, 0.03);
  ASSERT_FALSE(r.last_snapshot.empty());
  SnapshotMeta m;
  const ParticleSet p = read_snapshot(r.last_snapshot, &m);
  EXPECT_LE(m.time, r.time);
  for (const Vec3d& x : p.pos) EXPECT_GE(x.z, 0.0);  // the kept state is a good one
}

TEST(RunErrors, CollapsingTimeStepStopsWithItsLimits) {
  SceneConfig s = falling_block();
  s.integrator.dt_min = 1.0;  // any real dt is below this
  RunOptions opt;
  opt.out_dir = fresh_dir("sekiryu_test_dt");
  opt.device = Device::cpu;
  const RunResult r = run_scene(s, opt, {});
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("time step collapsed"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("integrator.dt_min"), std::string::npos) << r.error;
}

TEST(RunErrors, NonFiniteStateIsReported) {
  SceneConfig s = falling_block();
  s.integrator.dt_fixed = 1e-4;
  ParticleSet p = build_particles(s);
  p.vel[3].x = std::numeric_limits<float>::quiet_NaN();
  auto e = make_engine(s, p, Device::cpu);
  try {
    e->step();
    e->step();
    FAIL() << "no error";
  } catch (const SimulationError& err) {
    EXPECT_NE(std::string(err.what()).find("non-finite"), std::string::npos) << err.what();
    EXPECT_NE(std::string(err.what()).find("particle 3"), std::string::npos) << err.what();
  }
}

}  // namespace
}  // namespace sekiryu
