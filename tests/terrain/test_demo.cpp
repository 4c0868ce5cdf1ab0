// The demo catchment: the committed files in data/demo-catchment are the generator's, and
// they prepare into the scene the demo runs (volumes, counts, slopes).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sekiryu/sim/engine.h"
#include "sekiryu/sim/scene.h"
#include "sekiryu/terrain/demo.h"
#include "sekiryu/terrain/dtm.h"
#include "sekiryu/terrain/prepare.h"
#include "support/test_flags.h"
#include "terrain_fixtures.h"

namespace sekiryu::terrain {
namespace {
using namespace test;

const fs::path kDemo = fs::path(SEKIRYU_DATA_DIR) / "demo-catchment";
const fs::path kGully = fs::path(SEKIRYU_DATA_DIR) / "gully-catchment";
constexpr double kPi = 3.14159265358979323846;

// `terrain_tests --regenerate-demo --gtest_filter='DemoCatchment.*'` rewrites the files.
TEST(DemoCatchment, CommittedFilesAreTheGenerators) {
  const DemoCatchment d;
  if (::sekiryu::test::flags().regenerate_demo) write_demo_catchment(d, kDemo.string());
  const auto dir = fresh_dir("demo_gen");
  write_demo_catchment(d, dir.string());
  for (const char* f : {"area.geojson", "source.geojson", "erosion.geojson", "check_dam.geojson", "buildings.geojson"})
    EXPECT_EQ(slurp(dir / f), slurp(kDemo / f)) << f;
  const Dtm a = load_dtm((kDemo / "dtm.tif").string()), b = load_dtm((dir / "dtm.tif").string());
  ASSERT_EQ(a.z.size(), b.z.size());
  for (size_t k = 0; k < a.z.size(); ++k) ASSERT_EQ(a.z[k], b.z[k]) << k;
  EXPECT_EQ(a.crs_name, "EPSG:32632");
  EXPECT_LT(fs::file_size(kDemo / "dtm.tif"), 200'000u);
  // The thalweg: 30 degrees on the upper channel, 5 on the fan.
  auto slope = [&](double u) {
    const double y = d.y0 - d.thalweg_v;
    return std::atan((*a.elevation(d.x0 + u - 2, y) - *a.elevation(d.x0 + u + 2, y)) / 4) * 180 / kPi;
  };
  EXPECT_NEAR(slope(50), 30, 0.01);
  EXPECT_NEAR(slope(170), 5, 0.01);
}

TEST(DemoCatchment, PreparesWithItsVolumesAndStructures) {
  const auto dir = fresh_dir("demo_prep");
  PrepareOptions o;
  o.dtm = (kDemo / "dtm.tif").string();
  o.area = (kDemo / "area.geojson").string();
  o.sources = {(kDemo / "source.geojson").string()};
  o.erosion = {(kDemo / "erosion.geojson").string()};
  o.check_dams = {(kDemo / "check_dam.geojson").string()};
  o.buildings = {(kDemo / "buildings.geojson").string()};
  o.materials = (kDemo / "materials.yaml").string();
  o.dp = 1.0;
  o.zeta = 10;
  o.t_end = 1;
  o.out = (dir / "demo").string();
  const PrepareResult r = prepare(o);
  EXPECT_LT(std::abs(r.source_volume / (24 * 12 * 3.0) - 1), 0.01);
  EXPECT_LT(std::abs(r.bed_volume / (60 * 8 * 1.0) - 1), 0.01);
  const nlohmann::json j = nlohmann::json::parse(slurp(r.summary_file));
  ASSERT_EQ(j["structures"].size(), 3u);
  EXPECT_EQ(j["structures"][0]["type"], "check_dam");
  EXPECT_GT(j["structures"][0]["particles"].get<int>(), 0);
  // 10 x 8 columns 6 m high; the 4 x 2 columns more than 3 from the outside hold only the
  // 3-layer roof. House B: 8 x 9 columns, 2 x 3 of them roof only.
  EXPECT_EQ(j["structures"][1]["particles"], 72 * 6 + 8 * 3);
  EXPECT_EQ(j["structures"][2]["particles"], 66 * 6 + 6 * 3);
  const SceneConfig s = load_scene(r.scene_file);
  ASSERT_EQ(s.materials.size(), 2u);
  const ParticleSet p = build_particles(s);
  EXPECT_GE(min_distance(p, o.dp, is_mass, is_wall), 0.5 * o.dp);
  std::printf("[ demo dp 1 ] %zu particles: %zu boundary (%zu structures), %zu bed (%.1f m3), %zu fluid (%.1f m3)\n", p.size(),
              r.boundary, r.structure, r.bed, r.bed_volume, r.fluid, r.source_volume);
}

// The same flag rewrites data/gully-catchment.
TEST(GullyCatchment, CommittedFilesAreTheGenerators) {
  const GullyCatchment d;
  if (::sekiryu::test::flags().regenerate_demo) write_gully_catchment(d, kGully.string());
  const auto dir = fresh_dir("gully_gen");
  write_gully_catchment(d, dir.string());
  for (const char* f : {"area.geojson", "source.geojson"}) EXPECT_EQ(slurp(dir / f), slurp(kGully / f)) << f;
  const Dtm a = load_dtm((kGully / "dtm.tif").string()), b = load_dtm((dir / "dtm.tif").string());
  ASSERT_EQ(a.z.size(), b.z.size());
  for (size_t k = 0; k < a.z.size(); ++k) ASSERT_EQ(a.z[k], b.z[k]) << k;
  EXPECT_EQ(a.crs_name, "EPSG:32632");
  EXPECT_LT(fs::file_size(kGully / "dtm.tif"), 200'000u);
  // The closed-form thalweg drop against a midpoint sum of tan(angle), 0.01 m steps.
  double z = 0;
  for (double u = 0.005; u < 500; u += 0.01) z += 0.01 * std::tan(d.slope_deg(u) * kPi / 180);
  EXPECT_NEAR(d.thalweg_drop(500), z, 1e-3);
  EXPECT_NEAR(d.slope_deg(0), 43, 1e-12);
  EXPECT_NEAR(d.slope_deg(220), 30, 1e-12);
  EXPECT_NEAR(d.slope_deg(450), 5, 1e-12);
}

TEST(GullyCatchment, PreparesItsThreeThousandCubicMetreSource) {
  const auto dir = fresh_dir("gully_prep");
  PrepareOptions o;
  o.dtm = (kGully / "dtm.tif").string();
  o.area = (kGully / "area.geojson").string();
  o.sources = {(kGully / "source.geojson").string()};
  o.materials = (kGully / "materials.yaml").string();
  o.dp = 2.0;
  o.zeta = 10;
  o.t_end = 1;
  o.out = (dir / "gully").string();
  const PrepareResult r = prepare(o);
  // 60 x 16 m x 3.125 m along the meandering axis; the lattice at dp 2 holds it within 5%.
  EXPECT_LT(std::abs(r.source_volume / 3000.0 - 1), 0.05) << r.source_volume;
  const SceneConfig s = load_scene(r.scene_file);
  const ParticleSet p = build_particles(s);
  EXPECT_GE(min_distance(p, o.dp, is_mass, is_wall), 0.5 * o.dp);
  std::printf("[ gully dp 2 ] %zu particles: %zu boundary, %zu fluid (%.1f m3)\n", p.size(), r.boundary, r.fluid,
              r.source_volume);
  const nlohmann::json j = nlohmann::json::parse(slurp(r.summary_file));
  EXPECT_EQ(j["layers"], 3);
  EXPECT_EQ(j["max_layers"], 3);  // a viscoplastic material: DBC walls, the layers asked for
  EXPECT_EQ(s.walls.pressure, WallPressure::dbc);
}

// An elastoplastic material: extrapolated walls (its yield reads their pressure) and, as they do
// not stiffen, terrain at least 4 dp thick normal to the slope in every column: layers =
// ceil(4 / cos(slope)), 5 on any slope up to 36.9 degrees (5 held a settling deposit on this
// gully at dp 0.5 m where 3 let it through, docs/accuracy.md).
TEST(GullyCatchment, AnElastoplasticSourceGetsExtrapolatedWallsThickOnTheSlopes) {
  const auto dir = fresh_dir("gully_ep");
  PrepareOptions o;
  o.dtm = (kGully / "dtm.tif").string();
  o.area = (kGully / "area.geojson").string();
  o.sources = {(kGully / "source.geojson").string()};
  o.materials = (kGully / "materials-elastoplastic.yaml").string();
  o.dp = 2.0;
  o.zeta = 10;
  o.t_end = 1;
  o.out = (dir / "gully").string();
  const PrepareResult r = prepare(o);
  const nlohmann::json j = nlohmann::json::parse(slurp(r.summary_file));
  const double steepest = j["steepest_slope_deg"].get<double>();
  EXPECT_GT(steepest, 43.0);  // the gully's top, its 35-degree sides and the roughness
  EXPECT_EQ(j["max_layers"].get<int>(), int(std::ceil(4 / std::cos(steepest * kPi / 180) - 1e-9)));
  const SceneConfig s = load_scene(r.scene_file);
  EXPECT_EQ(s.walls.pressure, WallPressure::extrapolated);
  // Every terrain column holds at least 4 layers (5 where it slopes at all): more particles than
  // the 3-layer HBP preparation of the same terrain, whose count is 44,805 boundary particles.
  EXPECT_GT(r.boundary, size_t(44805) * 5 / 3);
  const ParticleSet p = build_particles(s);
  EXPECT_GE(min_distance(p, o.dp, is_mass, is_wall), 0.5 * o.dp);
}

}  // namespace
}  // namespace sekiryu::terrain
