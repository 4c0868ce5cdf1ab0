// terrain::prepare end to end: the scene folder, its georeference, the refusals (no output
// left behind) and a short run of the solver on what it wrote.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sekiryu/sim/engine.h"
#include "sekiryu/sim/scene.h"
#include "sekiryu/sim/snapshot_io.h"
#include "sekiryu/terrain/prepare.h"
#include "terrain_fixtures.h"

namespace sekiryu::terrain {
namespace {
using namespace test;

// small_prepare_case (terrain_fixtures.h): a 24 x 16 m tilted plane, one 4 x 4 m source 1 m
// deep, dp 0.5 m.
using Inputs = PrepareCase;
inline Inputs small_case(const std::string& name) { return small_prepare_case(name); }

TEST(Prepare, WritesSceneParticlesAndSummaryThatTheSolverRuns) {
  Inputs in = small_case("prep_e2e");
  const PrepareResult r = prepare(in.opt);
  EXPECT_EQ(r.fluid, 128u);  // 8 x 8 columns x 2 particles
  EXPECT_EQ(r.boundary, 48u * 32u * 3u);
  EXPECT_NEAR(r.source_volume, 16.0, 1e-9);
  expect_no_temporary(in.dir);  // the temporary folder is gone
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(r.summary_file));
  EXPECT_EQ(j["counts"]["fluid"], 128);
  EXPECT_EQ(j["crs"], "EPSG:32633");
  EXPECT_GT(j["memory_estimate_bytes"].get<double>(), 0);

  const SceneConfig s = load_scene(r.scene_file);
  EXPECT_EQ(s.dp, 0.5);
  EXPECT_EQ(s.viscosity.alpha, 0.1);
  EXPECT_GT(s.eos.c0, 0);
  ASSERT_TRUE(s.domain.min && s.domain.max);
  const ParticleSet p = build_particles(s);
  ASSERT_EQ(p.size(), r.fluid + r.boundary);
  for (size_t i = 0; i < p.size(); ++i) {
    EXPECT_GT(p.pos[i].x, s.domain.min->x);
    EXPECT_LT(p.pos[i].z, s.domain.max->z);
    EXPECT_GT(p.pos[i].z, s.domain.min->z);
  }
  auto e = make_engine(s, p, Device::cpu);
  EXPECT_NEAR(e->derived().c0, s.eos.c0, 1e-12);
  for (int k = 0; k < 20; ++k) e->step();
  EXPECT_EQ(e->steps(), 20);
  std::printf("[ e2e ] %zu particles, 20 steps to t = %.4g s, c0 = %.3g m/s, cells %d x %d x %d\n", e->size(),
              e->time(), e->derived().c0, e->derived().ncell[0], e->derived().ncell[1], e->derived().ncell[2]);
}

TEST(Prepare, GeoreferenceSurvivesSceneToGeoTiffAndBack) {
  Inputs in = small_case("prep_georef");
  const PrepareResult r = prepare(in.opt);
  const SceneConfig s = load_scene(r.scene_file);
  ASSERT_TRUE(s.georef.present);
  // A product raster written by GDAL from the scene's georef only.
  const std::string tif = (in.dir / "product.tif").string();
  {
    GDALDatasetUniquePtr ds(GetGDALDriverManager()->GetDriverByName("GTiff")->Create(tif.c_str(), 4, 4, 1, GDT_Float32, nullptr));
    OGRSpatialReference srs;
    ASSERT_EQ(srs.SetFromUserInput(s.georef.crs.c_str()), OGRERR_NONE);
    ds->SetSpatialRef(&srs);
    std::array<double, 6> gt = s.georef.geotransform;
    ds->SetGeoTransform(gt.data());
  }
  GDALDatasetUniquePtr back(GDALDataset::Open(tif.c_str(), GDAL_OF_RASTER));
  ASSERT_TRUE(back);
  double gt[6];
  back->GetGeoTransform(gt);
  GDALDatasetUniquePtr orig(GDALDataset::Open(in.opt.dtm.c_str(), GDAL_OF_RASTER));
  double g0[6];
  orig->GetGeoTransform(g0);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(gt[k], g0[k]) << k;
  EXPECT_TRUE(back->GetSpatialRef()->IsSame(orig->GetSpatialRef()));
  EXPECT_STREQ(back->GetSpatialRef()->GetAuthorityCode(nullptr), "32633");
}

// Each bad input: InputError whose message names the file, and no output folder (nor a
// temporary one) left behind (expect_refused, terrain_fixtures.h).

TEST(Prepare, BadInputsAreRefusedWithTheFileNameAndLeaveNoOutput) {
  {
    Inputs in = small_case("bad_missing");
    in.opt.dtm = (in.dir / "nope.tif").string();
    expect_refused(in, "nope.tif");
  }
  {
    Inputs in = small_case("bad_corrupt");
    std::ofstream f(in.dir / "corrupt.tif", std::ios::binary);
    uint32_t x = 7;
    for (int k = 0; k < 8192; ++k) f.put(char((x = x * 1664525u + 1013904223u) >> 24));
    f.close();
    in.opt.dtm = (in.dir / "corrupt.tif").string();
    expect_refused(in, "corrupt.tif");
  }
  {
    Inputs in = small_case("bad_nocrs");
    FauxDtmSpec s = in.spec;
    s.crs = "";
    in.opt.dtm = write_faux_dtm(s, (in.dir / "nocrs.tif").string());
    expect_refused(in, "nocrs.tif", "--crs");
    in.opt.crs = "EPSG:32633";  // and with --crs it works
    EXPECT_NO_THROW(prepare(in.opt));
  }
  {
    Inputs in = small_case("bad_outside");
    in.opt.sources = {write_polygons(in.dir / "far.geojson", {{rect(in.spec, 20, 5, 30, 9), {{"depth", 1.0}}}})};
    expect_refused(in, "far.geojson", "outside the DTM");
  }
  {
    Inputs in = small_case("bad_bowtie");
    const auto& s = in.spec;
    in.opt.sources = {write_polygons(in.dir / "bow.geojson", {{{{s.x0 + 2, s.y0 - 2}, {s.x0 + 8, s.y0 - 8}, {s.x0 + 8, s.y0 - 2}, {s.x0 + 2, s.y0 - 8}}, {{"depth", 1.0}}}})};
    expect_refused(in, "bow.geojson feature 0", "self-intersecting");
  }
  {
    Inputs in = small_case("bad_nodata");
    FauxDtmSpec s = in.spec;
    s.nodata = -9999;
    s.hole = Bounds2{s.x0 + 4, s.y0 - 8, s.x0 + 6, s.y0 - 6};
    in.opt.dtm = write_faux_dtm(s, (in.dir / "holes.tif").string());
    expect_refused(in, "src.geojson feature 0", "nodata");
  }
  {
    Inputs in = small_case("bad_depth");
    in.opt.sources = {write_polygons(in.dir / "neg.geojson", {{rect(in.spec, 3, 5, 7, 9), {{"depth", -1.0}}}})};
    expect_refused(in, "neg.geojson feature 0", "depth = -1");
    in.opt.sources = {write_polygons(in.dir / "nodepth.geojson", {{rect(in.spec, 3, 5, 7, 9), {}}})};
    in.opt.depth = -2.0;
    expect_refused(in, "--depth = -2");
  }
  {
    Inputs in = small_case("bad_toomany");
    in.opt.dp = 0.005;
    in.opt.max_particles = 1'000'000;
    expect_refused(in, "dtm.tif", "GiB");
  }
  {
    Inputs in = small_case("bad_exists");
    fs::create_directories(in.opt.out);
    EXPECT_THROW(prepare(in.opt), InputError);
    EXPECT_TRUE(fs::is_empty(in.opt.out));
    in.opt.overwrite = true;
    EXPECT_NO_THROW(prepare(in.opt));
  }
}

}  // namespace
}  // namespace sekiryu::terrain
