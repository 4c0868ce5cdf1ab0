// Dtm and polygons: what GDAL/OGR give back for analytic inputs, and the refusals.
#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "sekiryu/sim/scene.h"
#include "sekiryu/terrain/dtm.h"
#include "terrain_fixtures.h"

namespace sekiryu::terrain {
namespace {
using namespace test;

TEST(Dtm, BilinearSamplingReproducesATiltedPlaneAndRespectsNodata) {
  const auto dir = fresh_dir("dtm_sample");
  FauxDtmSpec s = faux(FauxShape::v_channel, 40, 30);
  s.nodata = -9999;
  s.hole = Bounds2{s.x0 + 30, s.y0 - 10, s.x0 + 35, s.y0 - 5};
  const Dtm d = load_dtm(write_faux_dtm(s, (dir / "c.tif").string()));
  EXPECT_EQ(d.nx, 40);
  EXPECT_EQ(d.ny, 30);
  EXPECT_EQ(d.crs_name, "EPSG:32633");
  EXPECT_EQ(d.geotransform[0], s.x0);
  EXPECT_EQ(d.geotransform[5], -1.0);
  ASSERT_TRUE(d.nodata);
  EXPECT_EQ(*d.nodata, -9999);
  EXPECT_FALSE(d.pixel_is_point);
  double worst = 0;
  // Away from the thalweg (where bilinear cuts the V's corner) the surface is piecewise planar.
  for (double fx = 0.05; fx < 25; fx += 0.37)
    for (double fy = 0.05; fy < 12; fy += 0.41) {
      const double x = s.x0 + fx, y = s.y0 - fy;
      const auto z = d.elevation(x, y);
      ASSERT_TRUE(z) << fx << " " << fy;
      worst = std::max(worst, std::abs(*z - faux_elevation(s, x, y)));
    }
  EXPECT_LT(worst, 1e-3);
  EXPECT_FALSE(d.elevation(s.x0 + 32.5, s.y0 - 7.5));  // in the hole
  EXPECT_FALSE(d.elevation(s.x0 - 0.1, s.y0 - 5));     // west of the raster
  EXPECT_TRUE(d.elevation(s.x0 + 0.01, s.y0 - 0.01));  // outer half pixel: extrapolated
  const Bounds2 fp = d.footprint();
  EXPECT_DOUBLE_EQ(fp.xmax, s.x0 + 40);
  EXPECT_DOUBLE_EQ(fp.ymin, s.y0 - 30);
}

TEST(Dtm, PixelIsPointIsReadAndTheGeoreferenceStaysPixelIsArea) {
  const auto dir = fresh_dir("dtm_point");
  FauxDtmSpec s = faux(FauxShape::tilted_plane, 20, 10);
  s.pixel_is_point = true;
  const Dtm d = load_dtm(write_faux_dtm(s, (dir / "p.tif").string()));
  EXPECT_TRUE(d.pixel_is_point);
  EXPECT_NEAR(d.geotransform[0], s.x0, 1e-6);
  const double x = s.x0 + 7.3, y = s.y0 - 4.2;
  EXPECT_NEAR(*d.elevation(x, y), faux_elevation(s, x, y), 1e-3);
}

TEST(Dtm, RefusalsNameTheFileAndTheFix) {
  const auto dir = fresh_dir("dtm_refuse");
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  FauxDtmSpec geo = faux(FauxShape::plane, 10, 10);
  geo.crs = "EPSG:4326";
  geo.x0 = 15.2;
  geo.y0 = 46.1;
  geo.cell = 0.001;
  const std::string g = write_faux_dtm(geo, (dir / "geo.tif").string());
  const std::string mg = message([&] { load_dtm(g); });
  EXPECT_NE(mg.find("geo.tif"), std::string::npos) << mg;
  EXPECT_NE(mg.find("gdalwarp -t_srs EPSG:32633"), std::string::npos) << mg;

  FauxDtmSpec none = faux(FauxShape::plane, 10, 10);
  none.crs = "";
  const std::string n = write_faux_dtm(none, (dir / "nocrs.tif").string());
  const std::string mn = message([&] { load_dtm(n); });
  EXPECT_NE(mn.find("nocrs.tif"), std::string::npos) << mn;
  EXPECT_NE(mn.find("--crs"), std::string::npos) << mn;
  EXPECT_EQ(load_dtm(n, "EPSG:32633").crs_name, "EPSG:32633");
  EXPECT_NE(message([&] { load_dtm(n, "EPSG:999999"); }).find("EPSG:999999"), std::string::npos);

  EXPECT_NE(message([&] { load_dtm((dir / "missing.tif").string()); }).find("missing.tif"), std::string::npos);
  {
    std::ofstream f(dir / "corrupt.tif", std::ios::binary);
    uint32_t x = 12345;
    for (int k = 0; k < 4096; ++k) f.put(char((x = x * 1664525u + 1013904223u) >> 24));
  }
  const std::string mc = message([&] { load_dtm((dir / "corrupt.tif").string()); });
  EXPECT_NE(mc.find("corrupt.tif"), std::string::npos) << mc;
}

// A row of 1e30 m (an undeclared nodata value) used to be read as terrain, and prepare then
// reported an unsigned-wrapped particle count; it is refused, naming the file, the pixel and
// the value. Declared as nodata, the same raster loads with that row missing.
TEST(Dtm, ElevationsFarFromTheDatumAreRefusedNamingThePixel) {
  const auto dir = fresh_dir("dtm_far");
  FauxDtmSpec s = faux(FauxShape::plane, 10, 10);
  s.nodata = 1e30;
  s.hole = Bounds2{s.x0, s.y0 - 6, s.x0 + 10, s.y0 - 5};  // row 5
  const std::string declared = write_faux_dtm(s, (dir / "declared.tif").string());
  EXPECT_EQ(load_dtm(declared).valid_count(), 90u);
  const std::string undeclared = write_faux_dtm(s, (dir / "undeclared.tif").string());
  {
    GDALDataset* ds = GDALDataset::Open(undeclared.c_str(), GDAL_OF_RASTER | GDAL_OF_UPDATE);
    ASSERT_NE(ds, nullptr);
    ASSERT_EQ(ds->GetRasterBand(1)->DeleteNoDataValue(), CE_None);
    GDALClose(ds);
  }
  try {
    load_dtm(undeclared);
    ADD_FAILURE() << "a row of 1e30 m was read as terrain";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(undeclared + ": band 1 row 5 column 0 holds an elevation of 1e+30 m, outside -100000 .. 100000 m", 0), 0u) << m;
    EXPECT_NE(m.find("-a_nodata"), std::string::npos) << m;
  }
}

TEST(Polygons, GeoJsonGeoPackageAndShapefileGiveTheSameAreaAndAttributes) {
  const auto dir = fresh_dir("polys");
  const FauxDtmSpec s = faux(FauxShape::plane);
  const std::vector<Feature> f = {{rect(s, 10, 10, 30, 25), {{"depth", 2.0}}}, {pentagon(s, 45, 30, 6), {{"volume", 150.0}}}};
  for (const auto& [name, driver] : std::vector<std::pair<std::string, std::string>>{
           {"p.geojson", "GeoJSON"}, {"p.gpkg", "GPKG"}, {"p.shp", "ESRI Shapefile"}}) {
    const auto polys = read_polygons(write_polygons(dir / name, f, "EPSG:32633", driver), load_dtm(write_faux_dtm(s, (dir / "d.tif").string())).crs_wkt);
    ASSERT_EQ(polys.size(), 2u) << name;
    EXPECT_NEAR(polys[0].area, 300.0, 1e-6) << name;
    EXPECT_EQ(polys[0].numbers.at("depth"), 2.0) << name;
    EXPECT_EQ(polys[1].numbers.at("volume"), 150.0) << name;
    EXPECT_TRUE(polys[0].contains(s.x0 + 20, s.y0 - 20));
    EXPECT_FALSE(polys[0].contains(s.x0 + 5, s.y0 - 20));
  }
}

TEST(Polygons, ReprojectsFromAnotherCrsAndRefusesABowTie) {
  const auto dir = fresh_dir("polys_crs");
  const FauxDtmSpec s = faux(FauxShape::plane);
  const std::string wkt = crs_to_wkt("EPSG:32633", "test");
  // The same square given in UTM 34N coordinates (EPSG:32634) lands on the 33N square.
  OGRSpatialReference a, b;
  a.SetFromUserInput("EPSG:32633");
  b.SetFromUserInput("EPSG:32634");
  a.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  b.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&a, &b));
  Ring r = rect(s, 10, 10, 30, 25);
  for (auto& p : r) ct->Transform(1, &p[0], &p[1]);
  const auto polys = read_polygons(write_polygons(dir / "z34.geojson", {{r, {}}}, "EPSG:32634"), wkt);
  EXPECT_NEAR(polys[0].bounds.xmin, s.x0 + 10, 0.01);
  EXPECT_NEAR(polys[0].area, 300.0, 1.0);  // a transformed rectangle is close to one

  const Ring bow = {{s.x0 + 10, s.y0 - 10}, {s.x0 + 30, s.y0 - 25}, {s.x0 + 30, s.y0 - 10}, {s.x0 + 10, s.y0 - 25}};
  const std::string bad = write_polygons(dir / "bowtie.geojson", {{rect(s, 1, 1, 5, 5), {}}, {bow, {}}});
  try {
    read_polygons(bad, wkt);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bowtie.geojson feature 1"), std::string::npos) << m;
    EXPECT_NE(m.find("self-intersecting"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace sekiryu::terrain
