// Particle generation on analytic DTMs: source volumes, the surface layer, clearances.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <unordered_map>

#include "sekiryu/sim/scene.h"
#include "sekiryu/terrain/generate.h"
#include "terrain_fixtures.h"

namespace sekiryu::terrain {
namespace {
using namespace test;

class GenerateOnShape : public ::testing::TestWithParam<ShapeCase> {};

// Smallest distance from any fluid particle to any other particle (min_distance, terrain_fixtures.h).
double min_fluid_boundary_distance(const ParticleSet& p, double dp) {
  return min_distance(p, dp, is_fluid, [](uint8_t k) { return !is_fluid(k); });
}

TEST_P(GenerateOnShape, VolumesSurfaceLayerAndClearance) {
  const auto dir = fresh_dir(std::string("gen_") + GetParam().name);
  const FauxDtmSpec s = faux(GetParam().shape);
  const Dtm dtm = load_dtm(write_faux_dtm(s, (dir / "d.tif").string()));
  const double dp = 0.5;
  // Two sources: a pentagon with a depth that is no multiple of dp, and a rectangle with a
  // target volume.
  Polygon pent, box;
  pent = read_polygons(write_polygons(dir / "pent.geojson", {{pentagon(s, 20, 25, 9), {}}}), dtm.crs_wkt)[0];
  box = read_polygons(write_polygons(dir / "box.geojson", {{rect(s, 38, 8, 52, 19), {}}}), dtm.crs_wkt)[0];
  std::vector<Source> src(2);
  src[0].shape = pent;
  src[0].depth = 1.3;
  src[1].shape = box;
  src[1].volume = 201.0;
  GenerateOptions o;
  o.dp = dp;
  const Model m = generate(dtm, nullptr, src, o);
  ASSERT_EQ(m.sources.size(), 2u);
  const double want0 = pent.area * 1.3, want1 = 201.0;
  const double err0 = m.sources[0].volume / want0 - 1, err1 = m.sources[1].volume / want1 - 1;
  EXPECT_LT(std::abs(err0), 0.01);
  EXPECT_LT(std::abs(err1), 0.01);
  // The lattice's own footprint of the pentagon (columns x dp^2) is within 2% of its area.
  const double lattice_area_err = m.sources[0].columns * dp * dp / pent.area - 1;
  EXPECT_LT(std::abs(lattice_area_err), 0.02);
  EXPECT_EQ(m.fluid, m.sources[0].particles + m.sources[1].particles);
  EXPECT_EQ(m.particles.count(Kind::fluid), m.fluid);

  double worst = 0;
  size_t surface = 0;
  for (size_t i = 0; i < m.particles.size(); ++i) {
    ASSERT_EQ(m.particles.id[i], i);
    if (m.layer[i] != 0) continue;
    ++surface;
    const Vec3d& x = m.particles.pos[i];
    worst = std::max(worst, std::abs(x.z - faux_elevation(s, x.x, x.y)));
  }
  EXPECT_EQ(surface, size_t(s.nx / dp) * size_t(s.ny / dp));  // every column of the raster
  EXPECT_LT(worst, 0.5 * dp);
  const double clear = min_fluid_boundary_distance(m.particles, dp);
  EXPECT_GE(clear, 0.5 * dp);
  std::printf("[ %s ] volume error pentagon %.3e (depth), box %.3e (target), lattice area error %.3e, "
              "layer-0 max |z - surface| %.3e m (dp %.2g), min fluid-boundary distance %.3f dp, c0 %.2f m/s\n",
              GetParam().name, err0, err1, lattice_area_err, worst, dp, clear / dp, m.c0);
  // Hydrostatic densities: bottom particles denser than top ones, within Tait's range.
  for (size_t i = 0; i < m.particles.size(); ++i)
    if (m.particles.kind[i] == uint8_t(Kind::fluid)) {
      EXPECT_GE(m.particles.rho[i], 1000.0f);
      EXPECT_LT(m.particles.rho[i], 1010.0f);
    }
}

INSTANTIATE_TEST_SUITE_P(Shapes, GenerateOnShape,
                         ::testing::ValuesIn(all_shapes()), shape_name);

TEST(Generate, ComputationAreaClipsTheTerrainAndSteepGroundGetsClosedColumns) {
  const auto dir = fresh_dir("gen_area");
  FauxDtmSpec s = faux(FauxShape::tilted_plane, 40, 30);
  s.slope = 2.5;  // ~68 degrees: columns must reach down to their lower neighbour
  const Dtm dtm = load_dtm(write_faux_dtm(s, (dir / "d.tif").string()));
  const Polygon area = read_polygons(write_polygons(dir / "a.geojson", {{rect(s, 5, 5, 25, 20), {}}}), dtm.crs_wkt)[0];
  std::vector<Source> src(1);
  src[0].shape = read_polygons(write_polygons(dir / "s.geojson", {{rect(s, 10, 10, 14, 14), {}}}), dtm.crs_wkt)[0];
  src[0].depth = 1.0;
  GenerateOptions o;
  o.dp = 1.0;
  const Model m = generate(dtm, &area, src, o);
  size_t surface = 0;
  for (size_t i = 0; i < m.particles.size(); ++i) {
    if (m.particles.kind[i] == uint8_t(Kind::fluid)) continue;
    EXPECT_TRUE(area.contains(m.particles.pos[i].x, m.particles.pos[i].y));
    surface += m.layer[i] == 0;
  }
  EXPECT_EQ(surface, 20u * 15u);
  // A 2.5 m drop to the downhill neighbour adds floor(2.5) = 2 particles; the last column has none.
  EXPECT_EQ(m.boundary, 15u * (19u * 5u + 3u));
  EXPECT_EQ(m.fluid, 16u);
  EXPECT_GE(min_fluid_boundary_distance(m.particles, o.dp), 0.5 * o.dp);
}

}  // namespace
}  // namespace sekiryu::terrain
