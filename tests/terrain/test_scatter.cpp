// Boulders scattered in a polygon: the count and the diameters honoured, no two overlapping,
// each inside the polygon, clear of the source, the building and the dam, resting on the
// terrain; the same seed gives the same boulders; an impossible count is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sekiryu/sim/engine.h"
#include "sekiryu/sim/scene.h"
#include "sekiryu/terrain/dtm.h"
#include "sekiryu/terrain/mesh.h"
#include "sekiryu/terrain/prepare.h"
#include "sekiryu/terrain/scatter.h"
#include "terrain_fixtures.h"

namespace sekiryu::terrain {
namespace {
using namespace test;

// Distance from (x, y) to the axis-aligned rectangle [ax, bx] x [ay, by] (0 inside).
double rect_distance(double x, double y, double ax, double ay, double bx, double by) {
  const double dx = std::max({ax - x, 0.0, x - bx}), dy = std::max({ay - y, 0.0, y - by});
  return std::hypot(dx, dy);
}

struct Case {
  fs::path dir;
  FauxDtmSpec spec;
  PrepareOptions opt;
  // Absolute rectangles [ax, bx] x [ay, by] of the source and the building, the dam's x.
  std::array<double, 4> source{}, building{};
  double dam_x = 0, dam_y0 = 0, dam_y1 = 0;
};

// A 60 x 50 m plane tilted at 0.3; a pentagon (radius 18 m) to scatter in that overlaps a
// source, a building and a check dam, which the boulders must keep clear of.
Case scatter_case(const std::string& name) {
  Case c;
  c.dir = fresh_dir(name);
  c.spec = faux(FauxShape::tilted_plane, 60, 50);
  const auto& s = c.spec;
  c.opt.dtm = write_faux_dtm(s, (c.dir / "dtm.tif").string());
  c.opt.sources = {write_polygons(c.dir / "src.geojson", {{rect(s, 14, 20, 20, 28), {{"depth", 1.0}}}})};
  c.source = {s.x0 + 14, s.y0 - 28, s.x0 + 20, s.y0 - 20};
  c.opt.buildings = {write_polygons(c.dir / "house.geojson", {{rect(s, 38, 26, 44, 32), {{"height", 3.0}}}})};
  c.building = {s.x0 + 38, s.y0 - 32, s.x0 + 44, s.y0 - 26};
  c.dam_x = s.x0 + 30;
  c.dam_y0 = s.y0 - 40;
  c.dam_y1 = s.y0 - 34;
  c.opt.check_dams = {write_lines(c.dir / "dam.geojson", {{{{c.dam_x, c.dam_y0}, {c.dam_x, c.dam_y1}}, {{"height", 1.0}, {"thickness", 1.0}}}})};
  c.opt.boulder_scatter = {write_polygons(c.dir / "scatter.geojson", {{pentagon(s, 30, 25, 18)}})};
  c.opt.scatter_count = 40;
  c.opt.scatter_d_min = 0.8;
  c.opt.scatter_d_max = 2.0;
  c.opt.scatter_seed = 7;
  c.opt.dp = 0.25;
  c.opt.out = (c.dir / "out").string();
  return c;
}

// The placed sphere of a summary entry: the scattered default shape scaled to its diameter
// (a sphere is not turned).
TriMesh sphere_of(const nlohmann::json& b) {
  const double r = b["diameter_m"].get<double>() / 2;
  TriMesh m = ellipsoid_mesh(r, r, r);
  for (V3& v : m.v)
    for (int k = 0; k < 3; ++k) v[size_t(k)] += b["centre_m"][size_t(k)].get<double>();
  return m;
}

double horizontal_radius(const TriMesh& m) {
  const V3 g = m.centroid();
  double r = 0;
  for (const V3& v : m.v) r = std::max(r, std::hypot(v[0] - g[0], v[1] - g[1]));
  return r;
}

TEST(Scatter, CountDiametersNoOverlapInsidePolygonRestingAndClear) {
  Case c = scatter_case("scatter_ok");
  const auto t0 = std::chrono::steady_clock::now();
  const PrepareResult r = prepare(c.opt);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(r.summary_file));
  const auto& bs = j["boulders"];
  ASSERT_EQ(bs.size(), 40u);
  EXPECT_EQ(j["boulder_scatter"]["regions"][0]["count"], 40);
  const Dtm dtm = load_dtm(c.opt.dtm);
  const Polygon region = read_polygons(c.opt.boulder_scatter[0], dtm.crs_wkt).front();
  const double dp = c.opt.dp, clear = dp;
  double dlo = 1e300, dhi = 0, min_gap = 1e300, rest_lo = 1e300, rest_hi = -1e300, feature_gap = 1e300;
  std::vector<TriMesh> meshes;
  for (const auto& b : bs) {
    const double d = b["diameter_m"].get<double>();
    dlo = std::min(dlo, d);
    dhi = std::max(dhi, d);
    EXPECT_GE(d, 0.8);
    EXPECT_LE(d, 2.0);
    const TriMesh m = sphere_of(b);
    EXPECT_NEAR(b["mass_kg"].get<double>(), 2650 * m.volume(), 1e-9 * b["mass_kg"].get<double>());
    EXPECT_GT(b["particles"].get<int>(), 0);
    // Inside the polygon, resting: every vertex over the region, the lowest dp/2 above the ground.
    double rest = 1e300;
    for (const V3& v : m.v) {
      EXPECT_TRUE(region.contains(v[0], v[1])) << b["feature"] << " leaves the polygon at " << v[0] << ", " << v[1];
      rest = std::min(rest, v[2] - *dtm.elevation(v[0], v[1]));
    }
    rest_lo = std::min(rest_lo, rest);
    rest_hi = std::max(rest_hi, rest);
    // Clear of the source, the building and the dam's band (half thickness 0.5 m).
    const double cx = b["centre_m"][0], cy = b["centre_m"][1], rh = horizontal_radius(m);
    const double gs = rect_distance(cx, cy, c.source[0], c.source[1], c.source[2], c.source[3]) - rh;
    const double gb = rect_distance(cx, cy, c.building[0], c.building[1], c.building[2], c.building[3]) - rh;
    const double gd = rect_distance(cx, cy, c.dam_x, c.dam_y0, c.dam_x, c.dam_y1) - 0.5 - rh;
    feature_gap = std::min({feature_gap, gs, gb, gd});
    meshes.push_back(m);
  }
  EXPECT_GT(dhi - dlo, 0.8) << "diameters do not spread over [0.8, 2]";
  EXPECT_GE(feature_gap, clear - 1e-9);
  EXPECT_GE(rest_lo, 0.0);
  EXPECT_LE(rest_hi, dp);
  EXPECT_NEAR(rest_lo, dp / 2, 1e-4);  // the DTM holds floats
  EXPECT_NEAR(rest_hi, dp / 2, 1e-4);
  // Pairwise: the footprint discs of the vertices (which hold the meshes) clear by >= clearance.
  for (size_t a = 0; a < meshes.size(); ++a)
    for (size_t b = a + 1; b < meshes.size(); ++b) {
      const V3 ga = meshes[a].centroid(), gb = meshes[b].centroid();
      const double gap = std::hypot(ga[0] - gb[0], ga[1] - gb[1]) - horizontal_radius(meshes[a]) - horizontal_radius(meshes[b]);
      min_gap = std::min(min_gap, gap);
    }
  EXPECT_GE(min_gap, clear - 1e-9);
  // The particles: boulders keep the lattice's spacing from the flow and the terrain.
  const ParticleSet p = build_particles(load_scene(r.scene_file));
  EXPECT_GE(min_distance(p, dp, is_mass, is_wall), 0.5 * dp);
  std::printf("[ scatter  ] 40 boulders d %.3f-%.3f m, %d particles; least pair gap %.3f m, to features %.3f m "
              "(clearance %.2f); rest %.5f-%.5f m above ground; prepare %.2f s\n",
              dlo, dhi, j["counts"]["boulders"].get<int>(), min_gap, feature_gap, clear, rest_lo, rest_hi, secs);
}

TEST(Scatter, SameSeedSameBouldersAndLognormalDiameters) {
  const auto dir = fresh_dir("scatter_seed");
  FauxDtmSpec spec = faux(FauxShape::cone, 60, 50);
  const Dtm dtm = load_dtm(write_faux_dtm(spec, (dir / "dtm.tif").string()));
  const Polygon region = read_polygons(write_polygons(dir / "r.geojson", {{pentagon(spec, 30, 25, 20)}}), dtm.crs_wkt).front();
  ScatterSpec s;
  s.count = 60;
  s.d_min = 0.3;
  s.d_max = 3.0;
  s.distribution = ScatterSpec::Distribution::lognormal;
  s.median = 1.0;
  s.sigma = 0.6;
  s.axes = {1, 0.7, 0.5};
  s.clearance = 0.2;
  s.seed = 42;
  auto run = [&](uint64_t seed) {
    ScatterSpec t = s;
    t.seed = seed;
    return scatter_boulders(dtm, region, nullptr, t, 0.25, {}, {}, {});
  };
  const auto a = run(42), b = run(42), other = run(43);
  ASSERT_EQ(a.size(), 60u);
  ASSERT_EQ(b.size(), 60u);
  size_t same_other = 0;
  double log_sum = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].diameter, b[k].diameter);
    EXPECT_EQ(a[k].mesh.v, b[k].mesh.v);
    EXPECT_GE(a[k].diameter, 0.3);
    EXPECT_LE(a[k].diameter, 3.0);
    // An ellipsoid: its bounding diameter is the drawn diameter.
    EXPECT_NEAR(bounding_diameter(a[k].mesh), a[k].diameter, 1e-9);
    if (a[k].mesh.v == other[k].mesh.v) ++same_other;
    log_sum += std::log(a[k].diameter);
  }
  EXPECT_EQ(same_other, 0u);
  const double gmean = std::exp(log_sum / double(a.size()));
  EXPECT_GT(gmean, 1.0 / 1.25);  // the median, as far as 60 draws truncated to [0.3, 3] tell
  EXPECT_LT(gmean, 1.25);
  for (size_t k = 1; k < a.size(); ++k) EXPECT_GE(a[k - 1].diameter, a[k].diameter);  // largest first
  std::printf("[ scatter  ] lognormal (median 1, sigma 0.6): geometric mean of 60 diameters %.3f m, range %.3f-%.3f m\n",
              gmean, a.back().diameter, a.front().diameter);
}

TEST(Scatter, KeepsInsideTheComputationAreaAndClearOfPointBoulders) {
  const auto dir = fresh_dir("scatter_area");
  FauxDtmSpec spec = faux(FauxShape::tilted_plane, 60, 50);
  const Dtm dtm = load_dtm(write_faux_dtm(spec, (dir / "dtm.tif").string()));
  const Polygon region = read_polygons(write_polygons(dir / "r.geojson", {{pentagon(spec, 30, 25, 20)}}), dtm.crs_wkt).front();
  // The area cuts the pentagon's west half off; a 6 m point boulder stands at its centre.
  const Polygon area = read_polygons(write_polygons(dir / "a.geojson", {{rect(spec, 28, 2, 58, 48)}}), dtm.crs_wkt).front();
  Boulder big;
  big.mesh = ellipsoid_mesh(3, 3, 3);
  for (V3& v : big.mesh.v) {
    v[0] += spec.x0 + 40;
    v[1] += spec.y0 - 25;
  }
  ScatterSpec s;
  s.count = 50;
  s.d_min = 0.6;
  s.d_max = 1.6;
  s.clearance = 0.3;
  const auto bs = scatter_boulders(dtm, region, &area, s, 0.25, {}, {}, {big});
  ASSERT_EQ(bs.size(), 50u);
  double west = 1e300, to_big = 1e300;
  for (const Boulder& b : bs) {
    const V3 g = b.mesh.centroid();
    to_big = std::min(to_big, std::hypot(g[0] - (spec.x0 + 40), g[1] - (spec.y0 - 25)) - 3 - horizontal_radius(b.mesh));
    for (const V3& v : b.mesh.v) {
      EXPECT_TRUE(area.contains(v[0], v[1]));
      west = std::min(west, v[0] - (spec.x0 + 28));
    }
  }
  EXPECT_GE(west, 0.0);
  EXPECT_GE(to_big, 0.3 - 1e-9);
  std::printf("[ scatter  ] 50 boulders: least distance to the area's west edge %.3f m, gap to the point boulder %.3f m\n", west,
              to_big);
}

TEST(Scatter, MeshShapeScaledToTheDiameter) {
  Case c = scatter_case("scatter_mesh");
  {
    std::ofstream f(c.dir / "cube.obj");
    for (int k = 0; k < 8; ++k) f << "v " << (k & 1 ? 1 : -1) << " " << (k & 2 ? 1 : -1) << " " << (k & 4 ? 1 : -1) << "\n";
    f << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  }
  c.opt.scatter_mesh = (c.dir / "cube.obj").string();
  c.opt.scatter_count = 10;
  c.opt.scatter_d_min = c.opt.scatter_d_max = 1.5 * std::sqrt(3.0);  // cubes of 1.5 m: the diagonal
  c.opt.scatter_density = 2000;
  const PrepareResult r = prepare(c.opt);
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(r.summary_file));
  ASSERT_EQ(j["boulders"].size(), 10u);
  for (const auto& b : j["boulders"]) {
    // Exact for the mesh (relative 1e-9: the scaled and turned vertices round).
    EXPECT_NEAR(b["mesh_volume_m3"].get<double>(), 1.5 * 1.5 * 1.5, 1e-9 * 3.375);
    EXPECT_NEAR(b["mass_kg"].get<double>(), 2000 * 1.5 * 1.5 * 1.5, 1e-9 * 6750);
    EXPECT_NEAR(b["inertia_kg_m2"][8].get<double>(), 2000 * 3.375 * 1.5 * 1.5 / 6, 1e-9 * 2531.25);  // m a^2 / 6, any yaw
  }
}

TEST(Scatter, ImpossibleCountIsRefusedSayingHowManyFit) {
  Case c = scatter_case("scatter_full");
  c.opt.boulder_scatter = {write_polygons(c.dir / "small.geojson", {{rect(c.spec, 45, 5, 55, 15)}})};
  c.opt.scatter_count = 300;
  c.opt.scatter_d_min = 1.5;
  c.opt.scatter_d_max = 2.0;
  try {
    prepare(c.opt);
    ADD_FAILURE() << "300 boulders of 1.5-2 m in 100 m2 accepted";
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("small.geojson feature 0: only "), std::string::npos) << w;
    const size_t at = w.find("only ");
    const int fit = std::atoi(w.c_str() + at + 5);
    EXPECT_GT(fit, 5) << w;
    EXPECT_LT(fit, 60) << w;  // 100 m2 / (pi 0.75^2) even at the smallest size
    EXPECT_NE(w.find(" of 300 boulders fit"), std::string::npos) << w;
    std::printf("[ scatter  ] refused: %s\n", w.c_str());
  }
  EXPECT_FALSE(fs::exists(c.opt.out));
  expect_no_temporary(c.dir);
  // No diameters, an unknown distribution and a zero count are refused too.
  c.opt.scatter_count = 3;
  c.opt.scatter_d_max.reset();
  EXPECT_THROW(prepare(c.opt), InputError);
  c.opt.scatter_d_max = 2.0;
  c.opt.scatter_distribution = "gamma";
  EXPECT_THROW(prepare(c.opt), InputError);
  c.opt.scatter_distribution = "uniform";
  c.opt.scatter_count = 0;
  EXPECT_THROW(prepare(c.opt), InputError);
  c.opt.scatter_count = 3;
  c.opt.scatter_d_min = 0.4;  // < sqrt(3) dp: might hold no particle
  EXPECT_THROW(prepare(c.opt), InputError);
  EXPECT_FALSE(fs::exists(c.opt.out));
}

}  // namespace
}  // namespace sekiryu::terrain
