// A hydrograph inlet on real-shaped terrain (issue 34; docs/scene.md, "inlets"): the gully
// catchment prepared at dp 2 m with an inlet across its channel at u = 60 m (43-40 degrees; the
// section 12 m wide over the 4 m floor and its 35 degree sides; no direction given, so the section's
// downhill normal). Q rises to 400 m3/s in 2 s and holds (a surge) at 8 m/s: 4.2 m deep. At every
// snapshot what the engine says it fed is the inflow particles in the scene plus those that left,
// and it follows the hydrograph's integral to half a slab plus half a particle (within 2% at the
// end); the inflow runs downhill from the section and stays on the terrain's boundary layers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "sekiryu/sim/run.h"
#include "sekiryu/sim/scene.h"
#include "sekiryu/sim/snapshot_io.h"
#include "sekiryu/terrain/dtm.h"
#include "sekiryu/terrain/prepare.h"
#include "support/sim_helpers.h"
#include "terrain_fixtures.h"

namespace sekiryu::terrain {
namespace {

namespace fs = std::filesystem;

double volume(const Inlet& in, double t) {  // the hydrograph's integral to t (its trapezoids)
  double v = 0;
  const auto& h = in.hydrograph;
  for (size_t k = 0; k + 1 < h.size() && t > h[k][0]; ++k) {
    const double te = std::min(t, h[k + 1][0]);
    v += 0.5 * (h[k][1] + h[k][1] + (h[k + 1][1] - h[k][1]) * (te - h[k][0]) / (h[k + 1][0] - h[k][0])) * (te - h[k][0]);
  }
  return v;
}

TEST(TerrainInlet, ASurgeFedIntoTheGullyFollowsItsHydrographAndRunsDownhill) {
  const double dp = 2.0;
  const auto dir = test::fresh_dir("terrain_inlet");
  // the surge passes 10 m down the channel by 8 s
  const PrepareOptions o = test::gully_options(dp, ::sekiryu::test::quick() ? 3 : 8, dir / "scene");
  const PrepareResult pr = prepare(o);
  SceneConfig s = load_scene(pr.scene_file);
  Inlet in;
  in.name = "upper_channel";
  in.material = "debris";
  in.material_index = 0;
  in.from = {613060, 5100911, 0};
  in.to = {613060, 5100923, 0};
  in.speed = 8;
  in.hydrograph = {{0, 0}, {2, 400}, {60, 400}};
  s.inlets.push_back(in);
  const size_t built = build_particles(s).size();
  const Dtm dtm = load_dtm(o.dtm);

  const double vp = dp * dp * dp, tau = dp / in.speed, bound = 0.5 * 400 * tau + 0.5 * vp;
  double worst_fed = 0, deepest = -1e30, worst_rho = 0, upstream = 1e30, last_gap = 0;
  double mean_x = 0;
  int snapshots = 0;
  std::set<uint32_t> seen;
  RunHooks hooks;
  hooks.on_snapshot = [&](const ParticleSet& p, const SnapshotMeta& m, const std::string&, int) {
    ++snapshots;
    size_t n = 0;
    double sx = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != uint8_t(Kind::fluid) || p.id[i] < built) continue;
      ++n;
      seen.insert(p.id[i]);
      sx += p.pos[i].x;
      upstream = std::min(upstream, p.pos[i].x - in.from.x);
      if (const auto ground = dtm.elevation(p.pos[i].x, p.pos[i].y)) deepest = std::max(deepest, *ground - p.pos[i].z);
      // Where the buffer lets go (the first 3 dp): no insertion shock. Downstream the surge runs at
      // 20 m/s and more against a c0 of 80 m/s, and its density is the flow's business.
      if (p.pos[i].x - in.from.x < 3 * dp) worst_rho = std::max(worst_rho, std::abs(double(p.rho[i]) / 1900.0 - 1.0));
    }
    mean_x = n ? sx / double(n) - in.from.x : 0.0;
    const double fed = m.inflow.empty() ? 0.0 : m.inflow[0];
    EXPECT_NEAR(fed, double(seen.size()) * vp, 1e-6) << "t = " << m.time << ": fed is not the particles fed so far";
    worst_fed = std::max(worst_fed, std::abs(fed - volume(in, m.time)));
    last_gap = std::abs(fed - volume(in, m.time)) / std::max(volume(in, m.time), 1e-30);
  };
  RunOptions ro;
  ro.out_dir = (dir / "run").string();
  ro.device = Device::cpu;
  const RunResult r = run_scene(s, ro, hooks);
  ASSERT_TRUE(r.ok) << r.error;
  std::printf("[ gully inlet dp 2 m ] %d snapshots to %.1f s: %zu particles fed (%.0f m3, hydrograph %.0f m3, %.2f%% off); "
              "at most %.1f m3 off at a snapshot (bound %.1f); the inflow's centre %.1f m downstream of the section, its "
              "nearest %.2f m; deepest under the DTM %.2f m; densities within %.1f%% of rest by the section\n",
              snapshots, r.time, seen.size(), double(seen.size()) * vp, volume(in, r.time), 100 * last_gap, worst_fed, bound,
              mean_x, upstream, deepest, 100 * worst_rho);
  EXPECT_LE(worst_fed, bound + 1e-6);
  if (!::sekiryu::test::quick()) {
    EXPECT_LT(last_gap, 0.02);
  }
  // By 8 s the surge's centre is 30 m down the channel; by the sanitizer build's 3 s, 9 m.
  EXPECT_GT(mean_x, ::sekiryu::test::quick() ? 5.0 : 10.0) << "the inflow did not run downhill (east) from its section";
  EXPECT_GT(upstream, -dp) << "inflow upstream of its section";
  EXPECT_LT(deepest, dp) << "an inflow particle passed the first terrain layer";
  EXPECT_LT(worst_rho, 0.10);
}

}  // namespace
}  // namespace sekiryu::terrain
