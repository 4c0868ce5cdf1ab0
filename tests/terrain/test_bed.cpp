// Erosion zones (bed particles) and materials on analytic DTMs: bed volumes, where the bed
// and the boundary below it sit, clearances, hydrostatic densities under a source.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "sekiryu/sim/scene.h"
#include "sekiryu/terrain/generate.h"
#include "terrain_fixtures.h"

namespace sekiryu::terrain {
namespace {
using namespace test;

class BedOnShape : public ::testing::TestWithParam<ShapeCase> {};

GenerateOptions two_materials(double dp) {
  GenerateOptions o;
  o.dp = dp;
  o.materials = {{"debris", 1900, false}, {"soil", 2000, true}};
  o.rho0 = 1900;
  return o;
}

int64_t col_key(const Vec3d& x, double dp) {
  return (int64_t(std::floor(x.x / dp)) << 32) ^ (int64_t(std::floor(x.y / dp)) & 0xffffffff);
}

TEST_P(BedOnShape, BedVolumeLayoutAndClearance) {
  const auto dir = fresh_dir(std::string("bed_") + GetParam().name);
  const FauxDtmSpec s = faux(GetParam().shape);
  const Dtm dtm = load_dtm(write_faux_dtm(s, (dir / "d.tif").string()));
  // Bed depth raster: 2 m at the west edge thinning by 2 cm per metre eastwards (linear, so
  // bilinear sampling is exact and the zone's volume is area x depth at its centroid).
  FauxDtmSpec ds = s;
  ds.shape = FauxShape::tilted_plane;
  ds.z0 = 2.0;
  ds.slope = 0.02;
  const Dtm depth = load_dtm(write_faux_dtm(ds, (dir / "depth.tif").string()));
  const double dp = 0.5;
  std::vector<ErosionZone> zones(2);
  zones[0].shape = read_polygons(write_polygons(dir / "z0.geojson", {{pentagon(s, 20, 25, 9), {}}}), dtm.crs_wkt)[0];
  zones[0].depth = 1.3;  // no multiple of dp
  zones[0].material = 1;
  zones[1].shape = read_polygons(write_polygons(dir / "z1.geojson", {{rect(s, 38, 8, 52, 19), {}}}), dtm.crs_wkt)[0];
  zones[1].depth_raster = &depth;
  zones[1].material = 1;
  std::vector<Source> src(1);  // on top of the pentagon's bed
  src[0].shape = read_polygons(write_polygons(dir / "s.geojson", {{rect(s, 16, 21, 24, 29), {}}}), dtm.crs_wkt)[0];
  src[0].depth = 1.0;
  src[0].material = 0;
  const Model m = generate(dtm, nullptr, src, two_materials(dp), zones);

  ASSERT_EQ(m.beds.size(), 2u);
  const double want0 = zones[0].shape.area * 1.3;
  const double want1 = 14.0 * 11.0 * (2.0 - 0.02 * 45.0);  // 169.4 m3
  const double err0 = m.beds[0].volume / want0 - 1, err1 = m.beds[1].volume / want1 - 1;
  EXPECT_LT(std::abs(err0), 0.01);
  EXPECT_LT(std::abs(err1), 0.01);
  EXPECT_EQ(m.bed, m.beds[0].particles + m.beds[1].particles);
  EXPECT_EQ(m.particles.count(Kind::bed), m.bed);
  EXPECT_EQ(m.particles.count(Kind::fluid), m.fluid);

  // Per column: bed top on the surface, boundary exactly dp below the bed, fluid dp above it.
  struct Col { double bed_top = -1e300, bed_bot = 1e300, wall_top = -1e300, fluid_bot = 1e300; };
  std::map<int64_t, Col> cols;
  for (size_t i = 0; i < m.particles.size(); ++i) {
    const Vec3d& x = m.particles.pos[i];
    Col& c = cols[col_key(x, dp)];
    const uint8_t k = m.particles.kind[i];
    if (k == uint8_t(Kind::bed)) {
      EXPECT_EQ(m.particles.material[i], 1);
      c.bed_top = std::max(c.bed_top, x.z);
      c.bed_bot = std::min(c.bed_bot, x.z);
    } else if (k == uint8_t(Kind::fluid)) {
      EXPECT_EQ(m.particles.material[i], 0);
      c.fluid_bot = std::min(c.fluid_bot, x.z);
    } else {
      c.wall_top = std::max(c.wall_top, x.z);
    }
  }
  double worst_top = 0;
  size_t bed_cols = 0;
  for (size_t i = 0; i < m.particles.size(); ++i) {
    if (m.particles.kind[i] != uint8_t(Kind::bed)) continue;
    const Vec3d& x = m.particles.pos[i];
    const Col& c = cols[col_key(x, dp)];
    if (x.z != c.bed_top) continue;
    ++bed_cols;
    worst_top = std::max(worst_top, std::abs(x.z - faux_elevation(s, x.x, x.y)));
    EXPECT_NEAR(c.wall_top, c.bed_bot - dp, 1e-9);
    if (c.fluid_bot < 1e300) {
      EXPECT_NEAR(c.fluid_bot, c.bed_top + dp, 1e-9);
    }
  }
  EXPECT_EQ(bed_cols, m.beds[0].columns + m.beds[1].columns);
  EXPECT_LT(worst_top, 0.5 * dp);
  const double clear = min_distance(m.particles, dp, is_mass, is_wall);
  EXPECT_GE(clear, 0.5 * dp);

  // Densities: the bed's top particle carries 1 m of debris where the source lies on it.
  float rho_loaded = 0, rho_free = 1e9f;
  for (size_t i = 0; i < m.particles.size(); ++i) {
    if (m.particles.kind[i] != uint8_t(Kind::bed)) continue;
    const Vec3d& x = m.particles.pos[i];
    const Col& c = cols[col_key(x, dp)];
    if (x.z != c.bed_top) continue;
    EXPECT_GT(m.particles.rho[i], 2000.0f);
    if (c.fluid_bot < 1e300) rho_loaded = std::max(rho_loaded, m.particles.rho[i]);
    else rho_free = std::min(rho_free, m.particles.rho[i]);
  }
  // Tait: rho = rho0 (1 + p / B)^(1/7), p = 1900 g 1.0 + 2000 g dp/2 under the source.
  const double b = 2000 * m.c0 * m.c0 / 7;
  EXPECT_NEAR(rho_loaded, 2000 * std::pow(1 + (1900 * 9.81 * 1.0 + 2000 * 9.81 * 0.25) / b, 1 / 7.0), 0.01);
  EXPECT_NEAR(rho_free, 2000 * std::pow(1 + 2000 * 9.81 * 0.25 / b, 1 / 7.0), 0.01);
  std::printf("[ %s ] bed volume error pentagon %.3e (depth 1.3 m), raster zone %.3e; bed top max |z - surface| %.3e m; "
              "min bed/source-boundary distance %.3f dp; %zu bed, %zu fluid, %zu boundary\n",
              GetParam().name, err0, err1, worst_top, clear / dp, m.bed, m.fluid, m.boundary);
}

INSTANTIATE_TEST_SUITE_P(Shapes, BedOnShape,
                         ::testing::ValuesIn(all_shapes()), shape_name);

TEST(Bed, DepthAMultipleOfDpGivesFullColumnsAndTheBoundaryClosesTheZoneSides) {
  const auto dir = fresh_dir("bed_plane_exact");
  const FauxDtmSpec s = faux(FauxShape::plane, 30, 20);
  const Dtm dtm = load_dtm(write_faux_dtm(s, (dir / "d.tif").string()));
  std::vector<ErosionZone> zones(1);
  zones[0].shape = read_polygons(write_polygons(dir / "z.geojson", {{rect(s, 10, 5, 20, 15), {}}}), dtm.crs_wkt)[0];
  zones[0].depth = 2.0;
  zones[0].material = 1;
  std::vector<Source> src(1);
  src[0].shape = read_polygons(write_polygons(dir / "s.geojson", {{rect(s, 2, 2, 6, 6), {}}}), dtm.crs_wkt)[0];
  src[0].depth = 1.0;
  const Model m = generate(dtm, nullptr, src, two_materials(1.0), zones);
  EXPECT_EQ(m.bed, 10u * 10u * 2u);  // 10 x 10 columns, 2 m at dp 1
  EXPECT_EQ(m.beds[0].columns, 100u);
  EXPECT_DOUBLE_EQ(m.beds[0].volume, 200.0);
  // Terrain: 30 x 20 columns x 3 layers, moved down by 2 under the zone; the 40 columns around
  // the zone reach 2 further down, so the pit left by entrainment has walls.
  EXPECT_EQ(m.boundary, 600u * 3u + 40u * 2u);
}

}  // namespace
}  // namespace sekiryu::terrain
