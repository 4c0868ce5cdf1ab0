// Run-out figures (docs/products.md, "Run-out"): the geometry on rasters whose answer is known
// cell by cell, and through `export` on a slab that slid 10 m down a 0.2 slope with runaway
// particles far ahead of it, which must not set the run-out.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "post/synthetic.h"
#include "sekiryu/post/export.h"
#include "sekiryu/post/runout.h"
#include "sekiryu/sim/snapshot_io.h"

namespace sekiryu::post {
namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

// 20 x 5 cells of 1 m, row 0 at y = 5; ground z = 100 - 0.5 x. Release: columns 0-3 of rows
// 1-3, 2 m deep. Reach: columns 0-15 of rows 1-3. Last snapshot: columns 10-15 of rows 1-3, 1 m
// deep but 3 m in column 15, and one cell at column 18 below the 0.1 m threshold.
TEST(Runout, TheGeometryOfKnownRasters) {
  Grid g;
  g.geotransform = {0, 1, 0, 5, 0, -1};
  g.nx = 20;
  g.ny = 5;
  Raster terrain(g), source(g, 0), reach(g, 0), stop(g, 0);
  for (int r = 0; r < g.ny; ++r)
    for (int c = 0; c < g.nx; ++c) {
      const size_t k = size_t(r * g.nx + c);
      terrain.v[k] = float(100 - 0.5 * (c + 0.5));
      if (r < 1 || r > 3) continue;
      if (c <= 3) source.v[k] = 2;
      if (c <= 15) reach.v[k] = 1;
      if (c >= 10 && c <= 15) stop.v[k] = c == 15 ? 3 : 1;
    }
  stop.v[size_t(2 * g.nx + 18)] = 0.05f;
  const Runout o = runout_metrics({&terrain, &source, &reach, &stop, 0.1});
  ASSERT_TRUE(o.released);
  // The apex: the highest ground of the release, column 0 (the first row of it scanned).
  EXPECT_DOUBLE_EQ(o.apex.x, 0.5);
  EXPECT_DOUBLE_EQ(o.apex.y, 3.5);
  EXPECT_DOUBLE_EQ(o.apex.z, 99.75);
  // The reach toe: column 15, row 3 (y = 1.5), sqrt(15^2 + 2^2) away and 7.5 m lower.
  EXPECT_DOUBLE_EQ(o.reach_toe.x, 15.5);
  EXPECT_DOUBLE_EQ(o.reach_toe.y, 1.5);
  EXPECT_NEAR(o.reach_length, std::sqrt(229.0), 1e-12);
  EXPECT_NEAR(o.reach_drop, 7.5, 1e-5);
  EXPECT_NEAR(o.reach_angle_deg, std::atan(7.5 / std::sqrt(229.0)) * kDeg, 1e-5);
  EXPECT_DOUBLE_EQ(o.extent_area, 48.0);
  // The last snapshot: 18 cells (the one at column 18 is below the threshold), up to 3 m deep,
  // its volume-weighted centre at x = (3 (10.5 + ... + 14.5) + 9 x 15.5) / 24 = 13.625 m; the
  // release's at x = 2, y = 2.5 for both.
  ASSERT_TRUE(o.stopped_anywhere);
  EXPECT_DOUBLE_EQ(o.stop_area, 18.0);
  EXPECT_DOUBLE_EQ(o.stop_max_depth, 3.0);
  EXPECT_DOUBLE_EQ(o.stop_toe.x, 15.5);
  EXPECT_NEAR(o.source_centre.x, 2.0, 1e-12);
  EXPECT_NEAR(o.source_centre.y, 2.5, 1e-12);
  EXPECT_NEAR(o.stop_centre.x, 13.625, 1e-12);
  EXPECT_NEAR(o.centre_travel, 11.625, 1e-12);
  // Nothing released: no figures, and rasters off the grid are refused.
  const Raster none(g, 0);
  EXPECT_FALSE(runout_metrics({&terrain, &none, &reach, &stop, 0.1}).released);
  Grid other = g;
  other.nx = 19;
  const Raster off(other, 0);
  EXPECT_THROW(runout_metrics({&terrain, &source, &off, &stop, 0.1}), std::invalid_argument);
}

// dp 0.5: ground z = -0.2 x over 30 x 10 m (2 boundary layers); a 6 x 6 x 1.5 m slab at x 2-8
// in the first snapshot and at x 12-18 in the second, with three runaways at x 25-27 ahead.
ParticleSet slope_slab(double x0, bool runaways) {
  const double dp = 0.5;
  ParticleSet p;
  auto ground = [](double x) { return -0.2 * x; };
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 60; ++i) {
      const double x = (i + 0.5) * dp, y = (j + 0.5) * dp;
      for (int k = 0; k < 2; ++k) add(p, {x, y, ground(x) - (k + 0.5) * dp}, Kind::boundary_fixed);
      if (x < x0 || x > x0 + 6 || y < 2 || y > 8) continue;
      for (int k = 0; k < 3; ++k) add(p, {x, y, ground(x) + (k + 0.5) * dp}, Kind::fluid, {1, 0, 0});
    }
  if (runaways)
    for (double x : {25.25, 26.25, 27.25}) add(p, {x, 5.25, ground(x) + 0.25}, Kind::fluid, {20, 0, 0});
  return p;
}

TEST(Runout, ExportMeasuresTheSlabNotTheRunaways) {
  TempDir tmp("runout");
  fs::create_directories(tmp.path / "run/snapshots");
  write_snapshot((tmp.path / "run/snapshots/snap_0000.h5").string(), slope_slab(2, false), meta_for(0.5, 0.0));
  write_snapshot((tmp.path / "run/snapshots/snap_0001.h5").string(), slope_slab(12, true), meta_for(0.5, 1.0));
  ExportOptions o;
  o.what = {"runout"};
  o.out_dir = (tmp.path / "out").string();
  const ExportResult r = export_run((tmp.path / "run").string(), o);
  ASSERT_TRUE(r.runout && r.runout->released);
  const Runout& ro = *r.runout;
  std::printf("  apex x %.3f, reach toe x %.3f (%.3f m, %.3f deg), last toe x %.3f, centre moved %.4f m, area %.2f m2\n",
              ro.apex.x, ro.reach_toe.x, ro.reach_length, ro.reach_angle_deg, ro.stop_toe.x, ro.centre_travel, ro.stop_area);
  // Within the smoothing radius (2h = 2 m) of the slab's edges, never at the runaways (x 25-27).
  EXPECT_GT(ro.apex.x, 0.0);
  EXPECT_LE(ro.apex.x, 2.25);
  EXPECT_GE(ro.reach_toe.x, 17.75);
  EXPECT_LT(ro.reach_toe.x, 20.0);
  EXPECT_GE(ro.stop_toe.x, 17.75);
  EXPECT_LT(ro.stop_toe.x, 20.0);
  // The ground falls 0.2 m per m along x (the terrain raster is the ground at cell centres).
  EXPECT_NEAR(ro.reach_drop, 0.2 * (ro.reach_toe.x - ro.apex.x), 1e-5);
  EXPECT_NEAR(ro.reach_angle_deg, std::atan(ro.reach_drop / ro.reach_length) * kDeg, 1e-9);
  // The volume-weighted centres move with the slab: 10 m.
  EXPECT_NEAR(ro.centre_travel, 10.0, 0.05);
  // 6 x 6 m, grown by the smoothing up to the threshold: no more than a cell's ring of 2 m.
  EXPECT_GE(ro.stop_area, 36.0);
  EXPECT_LE(ro.stop_area, 10.0 * 10.0);
  // The file says the same, with its threshold.
  std::ifstream f(tmp.path / "out/runout.json");
  ASSERT_TRUE(f) << "runout.json not written";
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_DOUBLE_EQ(j["reach"]["length_m"].get<double>(), ro.reach_length);
  EXPECT_DOUBLE_EQ(j["flow_threshold_m"].get<double>(), r.threshold);
  EXPECT_DOUBLE_EQ(j["last_snapshot"]["centre_travel_m"].get<double>(), ro.centre_travel);
  // The series: the release at rest in place, then the slab 10 m on at 1 m/s.
  ASSERT_EQ(ro.series.size(), 2u);
  EXPECT_EQ(j["series"]["time_s"].size(), 2u);
  EXPECT_NEAR(ro.series[0].centre_travel, 0.0, 1e-9);
  EXPECT_NEAR(ro.series[1].centre_travel, ro.centre_travel, 1e-9);
  EXPECT_DOUBLE_EQ(ro.series[1].toe_length, ro.stop_length);
  EXPECT_NEAR(ro.series[1].mean_speed, 1.0, 1e-5);
  // The measurement runner's path (no GDAL: the GPU machine) picks the same grid and threshold.
  double used = 0;
  const Runout direct = runout_of_run((tmp.path / "run").string(), 0, {}, &used);
  EXPECT_DOUBLE_EQ(used, r.threshold);
  EXPECT_DOUBLE_EQ(direct.reach_length, ro.reach_length);
  EXPECT_DOUBLE_EQ(direct.stop_area, ro.stop_area);
  EXPECT_DOUBLE_EQ(direct.centre_travel, ro.centre_travel);
}

}  // namespace
}  // namespace sekiryu::post
