// Terrain that holds (issue 34): a fast flow down real-shaped steep terrain must stay on the
// terrain's boundary layers. The gully catchment (a 5 m DTM, 43 degrees at the top, 30 at the
// foot, meander and roughness) with its 3,000 m3 HBP source as `sekiryu prepare` writes it (3
// terrain layers, DBC walls, outflow on), at dp 2 and 1 m: at every snapshot no fluid particle
// lies more than one layer (dp) below the DTM's surface under it, and the solver took none out
// as below the terrain. The flow must be fast for the test to mean anything: its fastest
// particle passes 5 m/s.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sekiryu/sim/run.h"
#include "sekiryu/sim/scene.h"
#include "sekiryu/terrain/dtm.h"
#include "sekiryu/terrain/prepare.h"
#include "support/sim_helpers.h"
#include "terrain_fixtures.h"

namespace sekiryu::terrain {
namespace {

namespace fs = std::filesystem;

class TerrainHolds : public ::testing::TestWithParam<double> {};

TEST_P(TerrainHolds, AFastGullyFlowStaysAboveTheFirstLayer) {
  const double dp = GetParam();
  const auto dir = test::fresh_dir("terrain_holds");
  // the front reaches the 30-degree reach by 8 s
  const PrepareOptions o = test::gully_options(dp, ::sekiryu::test::quick() ? 2 : 8, dir / "scene");
  const PrepareResult pr = prepare(o);
  const SceneConfig s = load_scene(pr.scene_file);
  const Dtm dtm = load_dtm(o.dtm);

  double worst = -1e30, fastest = 0;  // deepest a fluid particle got under the surface (m); speed
  int snapshots = 0;
  RunHooks hooks;
  hooks.on_snapshot = [&](const ParticleSet& p, const SnapshotMeta&, const std::string&, int) {
    ++snapshots;
    for (size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != uint8_t(Kind::fluid)) continue;
      const auto ground = dtm.elevation(p.pos[i].x, p.pos[i].y);
      if (ground) worst = std::max(worst, *ground - p.pos[i].z);
      fastest = std::max(fastest, double(std::sqrt(norm2(p.vel[i]))));
    }
  };
  RunOptions ro;
  ro.out_dir = (dir / "run").string();
  ro.device = Device::cpu;
  const RunResult r = run_scene(s, ro, hooks);
  ASSERT_TRUE(r.ok) << r.error;
  size_t below = 0, left = 0;
  for (const OutflowRow& row : read_outflow_csv((fs::path(ro.out_dir) / "outflow.csv").string())) {
    ++left;
    below += row.line.find(",below_terrain,") != std::string::npos;
  }
  std::printf("[ gully dp %g m ] %zu particles, %d snapshots to %.1f s: fastest %.1f m/s; deepest under the surface "
              "%.3f m (%.2f dp); %zu particles left, %zu of them below the terrain\n",
              dp, pr.boundary + pr.fluid, snapshots, r.time, fastest, worst, worst / dp, left, below);
  EXPECT_GT(fastest, 5.0) << "not a fast flow";
  EXPECT_LT(worst, dp) << "a fluid particle passed the first terrain layer";
  EXPECT_EQ(below, 0u);
}

INSTANTIATE_TEST_SUITE_P(Dp, TerrainHolds, ::testing::Values(2.0, 1.0),
                         [](const ::testing::TestParamInfo<double>& i) { return i.param == 2.0 ? "dp2m" : "dp1m"; });

}  // namespace
}  // namespace sekiryu::terrain
