// A geographic DTM (EPSG:4326) reprojected by GDALWarp to the UTM zone of its centre at a
// stated resolution: the CRS and grid, the surface against the analytic one, and a source on
// it whose particle volume matches its polygon.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sekiryu/sim/scene.h"
#include "sekiryu/terrain/dtm.h"
#include "sekiryu/terrain/prepare.h"
#include "terrain_fixtures.h"

namespace sekiryu::terrain {
namespace {
using namespace test;

// 40 x 30 pixels of 0.0001 deg from (15.000 E, 46.003 N): about 309 x 333 m in UTM 33N, a
// plane falling eastwards by 20 000 m per degree of longitude (about 0.26).
FauxDtmSpec geographic() {
  FauxDtmSpec g = faux(FauxShape::tilted_plane, 40, 30);
  g.crs = "EPSG:4326";
  g.x0 = 15.0;
  g.y0 = 46.003;
  g.cell = 0.0001;
  g.slope = 20000;
  return g;
}

struct Utm {
  OGRSpatialReference wgs, utm;
  std::unique_ptr<OGRCoordinateTransformation> to_utm, to_geo;
  Utm() {
    wgs.SetFromUserInput("EPSG:4326");
    utm.SetFromUserInput("EPSG:32633");
    wgs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    utm.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    to_utm.reset(OGRCreateCoordinateTransformation(&wgs, &utm));
    to_geo.reset(OGRCreateCoordinateTransformation(&utm, &wgs));
  }
  std::array<double, 2> forward(double lon, double lat) const {
    double x = lon, y = lat;
    to_utm->Transform(1, &x, &y);
    return {x, y};
  }
  std::array<double, 2> inverse(double x, double y) const {
    double lon = x, lat = y;
    to_geo->Transform(1, &lon, &lat);
    return {lon, lat};
  }
};

TEST(Reproject, GeographicDtmIsWarpedToItsUtmZone) {
  const auto dir = fresh_dir("reproject_dtm");
  const FauxDtmSpec g = geographic();
  const std::string path = write_faux_dtm(g, (dir / "geo.tif").string());
  const Dtm d = load_dtm(path, "", 2.0);
  EXPECT_EQ(d.crs_name, "EPSG:32633");
  EXPECT_EQ(d.reprojected_from, path);
  EXPECT_DOUBLE_EQ(d.geotransform[1], 2.0);
  EXPECT_DOUBLE_EQ(d.geotransform[5], -2.0);
  EXPECT_DOUBLE_EQ(std::fmod(d.geotransform[0], 2.0), 0.0);  // -tap: cells on multiples of 2 m
  EXPECT_GT(d.nx, 150);
  EXPECT_LT(d.nx, 160);
  // The surface: bilinear of a bilinear, against the analytic plane in degrees.
  const Utm t;
  double worst = 0;
  int n = 0;
  for (double fu = 0.1; fu < 0.9; fu += 0.07)
    for (double fv = 0.1; fv < 0.9; fv += 0.07) {
      const auto xy = t.forward(g.x0 + fu * g.nx * g.cell, g.y0 - fv * g.ny * g.cell);
      const auto z = d.elevation(xy[0], xy[1]);
      ASSERT_TRUE(z);
      const auto ll = t.inverse(xy[0], xy[1]);
      worst = std::max(worst, std::abs(*z - faux_elevation(g, ll[0], ll[1])));
      ++n;
    }
  EXPECT_LT(worst, 0.05);
  std::printf("[ reproject] %d x %d cells of 2 m in %s; surface error %.2g m (worst of %d points)\n", d.nx, d.ny,
              d.crs_name.c_str(), worst, n);
  // Outside the source raster: nodata, not zero.
  const auto corner = t.forward(g.x0 - 0.0002, g.y0 + 0.0002);
  EXPECT_FALSE(d.elevation(corner[0], corner[1]));
}

TEST(Reproject, SourceVolumeOnAReprojectedDtmAndRefusals) {
  const auto dir = fresh_dir("reproject_prepare");
  const FauxDtmSpec g = geographic();
  PrepareOptions o;
  o.dtm = write_faux_dtm(g, (dir / "geo.tif").string());
  const Utm t;
  const auto c = t.forward(g.x0 + 0.002, g.y0 - 0.0015);  // the raster's centre
  const Ring square = {{c[0] - 20, c[1] - 20}, {c[0] + 20, c[1] - 20}, {c[0] + 20, c[1] + 20}, {c[0] - 20, c[1] + 20}};
  o.sources = {write_polygons(dir / "src.geojson", {{square, {{"depth", 2.0}}}})};
  o.dp = 2.0;
  o.out = (dir / "out").string();
  // Without a resolution: refused, naming the option and the zone.
  try {
    prepare(o);
    ADD_FAILURE() << "a geographic DTM accepted without --reproject-resolution";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--reproject-resolution <cell m> to reproject it to EPSG:32633"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(o.out));
  o.reproject_resolution = -1;
  EXPECT_THROW(prepare(o), InputError);
  o.reproject_resolution = 2.0;
  const PrepareResult r = prepare(o);
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(r.summary_file));
  EXPECT_EQ(j["crs"], "EPSG:32633");
  EXPECT_EQ(j["dtm_reprojected"]["to"], "EPSG:32633");
  const double target = 40.0 * 40.0 * 2.0;
  const double err = std::abs(j["source_volume_m3"].get<double>() / target - 1);
  EXPECT_LT(err, 0.01);
  EXPECT_NEAR(j["sources"][0]["target_volume_m3"].get<double>(), target, 1e-6 * target);
  // The scene's georef is the projected one.
  const SceneConfig sc = load_scene(r.scene_file);
  EXPECT_EQ(sc.georef.crs, "EPSG:32633");
  EXPECT_GT(r.fluid, 0u);
  std::printf("[ reproject] source %.1f m3 of %.1f (error %.2g), %zu boundary + %zu fluid particles\n",
              j["source_volume_m3"].get<double>(), target, err, r.boundary, r.fluid);
}

}  // namespace
}  // namespace sekiryu::terrain
