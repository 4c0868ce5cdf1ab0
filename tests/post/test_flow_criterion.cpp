// What counts as flow (docs/products.md, "What counts as flow"): a slab moving at 1 m/s plus
// lone runaway particles at 20 m/s, at a coarse dp where one particle over a cell is 0.5 m deep
// by its column (above the old fixed 0.1 m threshold). The hazard maxima must be the slab's.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "post/band.h"
#include "post/synthetic.h"
#include "sekiryu/post/export.h"
#include "sekiryu/post/raster.h"
#include "sekiryu/sim/snapshot_io.h"

namespace sekiryu::post {
namespace {

// dp 0.5 m (cell dp, h 2 dp): a 6 x 6 m slab 1.5 m deep at 1 m/s; three runaways on dry ground
// ahead of it and one in the air just above it, at 20 m/s.
struct Runaways {
  Plane pl{.dp = 0.5, .ox = 0, .oy = 0, .lx = 20, .ly = 10, .fx0 = 2, .fx1 = 8, .fy0 = 2, .fy1 = 8, .thick = 1.5};
  std::vector<Vec3d> ahead{{15.25, 5.25, 0.25}, {16.75, 3.25, 0.25}, {14.25, 7.75, 0.25}};
  Vec3d above{5.25, 5.25, 1.75};
  ParticleSet make() const {
    ParticleSet p = pl.make(true, {1, 0, 0});
    for (const Vec3d& x : ahead) add(p, x, Kind::fluid, {20, 0, 0});
    add(p, above, Kind::fluid, {20, 0, 0});
    return p;
  }
};

TEST(FlowCriterion, RunawayParticlesNeitherCountAsFlowNorSetTheMaxima) {
  GDALAllRegister();
  const Runaways rw;
  const ParticleSet p = rw.make();
  const SnapshotMeta m = meta_for(rw.pl.dp, 1.0);

  // One runaway alone over its cell: the column reads 0.5 m (dp^3 over a dp x dp cell).
  Grid g = make_grid(p, rw.pl.dp, 0, nullptr, "");
  const CellState s = bin_particles(p, m, g, DepthMethod::column);
  EXPECT_NEAR(s.depth.v[size_t(g.index(rw.ahead[0].x, rw.ahead[0].y))], 0.5, 1e-6);
  const double thr = automatic_flow_threshold(s);
  std::printf("  dp 0.5 m, cell 0.5 m: smoothing radius %.3f m, one particle's smoothed depth %.4f m, threshold %.4f m; "
              "runaway's smoothed depth %.4f m\n",
              s.smoothing_radius, s.one_particle_depth, thr, s.flow_depth.v[size_t(g.index(rw.ahead[0].x, rw.ahead[0].y))]);
  EXPECT_DOUBLE_EQ(s.smoothing_radius, 2.0);  // 2h
  EXPECT_DOUBLE_EQ(thr, 2 * s.one_particle_depth);
  EXPECT_LT(s.flow_depth.v[size_t(g.index(rw.ahead[0].x, rw.ahead[0].y))], thr);
  // The smoothing conserves the fluid volume: the slab's 6 x 6 x 1.5 m plus 4 particles.
  double vol = 0;
  for (float d : s.flow_depth.v)
    if (d != kNodata) vol += d * g.cell_area();
  EXPECT_NEAR(vol, 54.0 + 4 * 0.125, 1e-3);

  TempDir tmp("runaways");
  fs::create_directories(tmp.path / "run/snapshots");
  write_snapshot((tmp.path / "run/snapshots/snap_0000.h5").string(), p, m);
  ExportOptions o;
  o.what = {"max-depth,max-speed,max-impact,arrival,extent"};
  o.out_dir = (tmp.path / "out").string();
  const ExportResult r = export_run((tmp.path / "run").string(), o);
  EXPECT_DOUBLE_EQ(r.threshold, thr);
  const fs::path out = tmp.path / "out";
  const Band speed = read_band(out / "max_speed.tif"), impact = read_band(out / "max_impact.tif");
  const Band depth = read_band(out / "max_depth.tif"), arrival = read_band(out / "arrival.tif");
  const float near_air = speed.at(rw.above.x, rw.above.y);
  std::printf("  max speed %.4f m/s (slab 1, runaways 20), max impact %.1f Pa (slab 1000); under the airborne runaway "
              "%.3f m/s (its column alone: %.3f m/s)\n",
              speed.max(), impact.max(), near_air, (3 * 1.0 + 20.0) / 4);
  // The runaways ahead: no flow, no maximum, no arrival, not in the extent.
  for (const Vec3d& x : rw.ahead) {
    EXPECT_EQ(speed.at(x.x, x.y), 0.0f);
    EXPECT_EQ(depth.at(x.x, x.y), 0.0f);
    EXPECT_EQ(arrival.at(x.x, x.y), kNodata);
  }
  EXPECT_NEAR(r.extent_area, 36.0, 1e-6);
  // The airborne one is averaged with the slab under the kernel: it raises the speed there by
  // less than a third of what its column alone would (5.75 m/s).
  EXPECT_LT(near_air - 1.0, (5.75 - 1.0) / 3);
  // Away from it the maxima are the slab's.
  EXPECT_NEAR(speed.at(3.25, 3.25), 1.0, 1e-5);
  EXPECT_NEAR(impact.at(3.25, 3.25), 1000.0, 0.05);
  // How the rasters were made is in their metadata.
  EXPECT_NEAR(std::stod(speed.tag("SEKIRYU_FLOW_THRESHOLD_M")), thr, 1e-9 * thr);  // written with 10 digits
  EXPECT_NE(speed.tag("SEKIRYU_FLOW_THRESHOLD").find("automatic"), std::string::npos) << speed.tag("SEKIRYU_FLOW_THRESHOLD");
  EXPECT_EQ(std::stod(speed.tag("SEKIRYU_SMOOTHING_RADIUS_M")), 2.0);

  // A given threshold below two particles' worth is used, with a warning.
  o.threshold = 0.1;
  o.out_dir = (tmp.path / "out_given").string();
  const ExportResult given = export_run((tmp.path / "run").string(), o);
  EXPECT_EQ(given.threshold, 0.1);
  ASSERT_FALSE(given.warnings.empty());
  EXPECT_TRUE(std::any_of(given.warnings.begin(), given.warnings.end(),
                          [](const std::string& w) { return w.find("two particles' worth") != std::string::npos; }));
  EXPECT_EQ(read_band(tmp.path / "out_given/max_speed.tif").tag("SEKIRYU_FLOW_THRESHOLD"), "given");
}

}  // namespace
}  // namespace sekiryu::post
