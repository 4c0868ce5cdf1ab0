// terrain::prepare with materials, erosion zones, dams and buildings: the written scene (the
// file's materials with every key, read back by the solver), the summary, and the refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sekiryu/sim/engine.h"
#include "sekiryu/sim/scene.h"
#include "sekiryu/sim/snapshot_io.h"
#include "sekiryu/terrain/prepare.h"
#include "terrain_fixtures.h"

namespace sekiryu::terrain {
namespace {
using namespace test;

// A 24 x 16 m tilted plane, a 4 x 4 m debris source 1 m deep beside a 6 x 4 m erosion zone
// 0.8 m deep (attributes), dp 0.5 m.
using Inputs = PrepareCase;

Inputs bed_case(const std::string& name) {
  Inputs in = small_prepare_case(name, {{"material", "debris"}});
  in.opt.materials = write_materials(in.dir / "materials.yaml");
  in.opt.erosion = {write_polygons(in.dir / "zone.geojson", {{rect(in.spec, 10, 5, 16, 9), {{"bed_depth", 0.8}}, {{"material", "soil"}}}})};
  return in;
}

TEST(PrepareMaterials, SceneCarriesTheMaterialsAndTheSolverReadsTheBed) {
  Inputs in = bed_case("mat_e2e");
  const PrepareResult r = prepare(in.opt);
  EXPECT_EQ(r.fluid, 128u);       // 8 x 8 columns x 2
  EXPECT_EQ(r.bed, 154u);         // round(6 x 4 x 0.8 / 0.5^3) = round(153.6), over 12 x 8 columns
  EXPECT_NEAR(r.bed_volume, 24 * 0.8, 0.5 * 0.125);
  const SceneConfig s = load_scene(r.scene_file);
  // The file's materials, key for key (every key written, defaults included).
  const std::vector<Material> file = parse_materials(slurp(in.opt.materials), in.opt.materials);
  ASSERT_EQ(s.materials.size(), file.size());
  for (size_t k = 0; k < file.size(); ++k) {
    SceneConfig a, b;
    a.materials = {file[k]};
    b.materials = {s.materials[k]};
    EXPECT_EQ(write_scene(a), write_scene(b)) << "materials[" << k << "]";
  }
  EXPECT_NE(slurp(r.scene_file).find("  pore_fluid_rho0: 1000\n"), std::string::npos) << "not every key written";
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[1].name, "soil");
  EXPECT_TRUE(s.materials[1].erodible);
  EXPECT_EQ(s.eos.rho0, 1900);  // boundaries weigh as the source material
  const ParticleSet p = build_particles(s);  // the solver's own checks on kind 3 and materials
  EXPECT_EQ(p.count(Kind::bed), r.bed);
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == uint8_t(Kind::bed)) {
      EXPECT_EQ(p.material[i], 1);
    } else if (p.kind[i] == uint8_t(Kind::fluid)) {
      EXPECT_EQ(p.material[i], 0);
    }
  }
  const nlohmann::json j = nlohmann::json::parse(slurp(r.summary_file));
  EXPECT_EQ(j["counts"]["bed"], 154);
  EXPECT_EQ(j["counts"]["fluid"], 128);
  EXPECT_EQ(j["counts_by_material"][0]["material"], "debris");
  EXPECT_EQ(j["counts_by_material"][0]["fluid"], 128);
  EXPECT_EQ(j["counts_by_material"][1]["bed"], 154);
  EXPECT_NEAR(j["bed_volume_m3"].get<double>(), 19.25, 1e-9);  // 154 x 0.125
  EXPECT_EQ(j["erosion_zones"][0]["material"], "soil");
  auto e = make_engine(s, p, Device::cpu);
  for (int k = 0; k < 5; ++k) e->step();
  EXPECT_EQ(e->steps(), 5);
}

TEST(PrepareMaterials, DamsAndBuildingsStandOnTheTerrain) {
  Inputs in = bed_case("mat_structures");
  const auto& s = in.spec;
  // A dam across the zone (y = const axis, 1 m thick, 1.5 m high) and a 4 x 3 m building 2 m high.
  in.opt.check_dams = {write_lines(in.dir / "dam.geojson", {{{{s.x0 + 13, s.y0 - 4}, {s.x0 + 13, s.y0 - 10}}, {{"height", 1.5}, {"thickness", 1.0}}}})};
  in.opt.buildings = {write_polygons(in.dir / "houses.geojson", {{rect(s, 18, 10, 22, 13), {{"height", 2.0}}}})};
  const PrepareResult r = prepare(in.opt);
  const nlohmann::json j = nlohmann::json::parse(slurp(r.summary_file));
  const auto& dam = j["structures"][0];
  const auto& house = j["structures"][1];
  EXPECT_EQ(dam["type"], "check_dam");
  // Axis x = 13 m, band |x - 13| <= 0.5: columns 12.75 and 13.25 (2 across) x 12 along y
  // (y = 4 .. 10 m plus the band's round ends reach 3.75 and 10.25 -> 14 rows); crest 1.5 m
  // above the lowest ground on the axis. The plane falls towards +x by 0.2 m/m.
  EXPECT_EQ(dam["columns"], 2 * 14);
  EXPECT_NEAR(dam["crest_z_m"].get<double>(), faux_elevation(s, s.x0 + 13, 0) + 1.5, 1e-4);
  // round((crest - z) / dp): 3 at x = 13.25 (1.55 m) and at x = 12.75 (1.45 m)
  EXPECT_EQ(dam["particles"], 14 * (3 + 3));
  // The building: 8 x 6 columns, all within 3 of its outside (walls): 48 x 4 particles.
  EXPECT_EQ(house["type"], "building");
  EXPECT_EQ(house["columns"], 48);
  EXPECT_EQ(house["particles"], 48 * 4);
  EXPECT_EQ(j["counts"]["structures"], 14 * 6 + 48 * 4);
  // No bed under the dam: 2 x 8 of the zone's 12 x 8 columns are the dam's.
  EXPECT_EQ(j["erosion_zones"][0]["structure_columns"], 16);
  EXPECT_EQ(j["erosion_zones"][0]["columns"], 80);
  EXPECT_NEAR(j["erosion_zones"][0]["target_volume_m3"].get<double>(), 24 * 0.8 * 80 / 96, 1e-9);
  const SceneConfig sc = load_scene(r.scene_file);
  const ParticleSet p = build_particles(sc);
  EXPECT_GE(min_distance(p, in.opt.dp, is_mass, is_wall), 0.5 * in.opt.dp);
  for (size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == uint8_t(Kind::bed)) {
      EXPECT_GT(std::abs(p.pos[i].x - (s.x0 + 13)), 0.5);
    }
}

TEST(PrepareMaterials, BadMaterialsZonesAndStructuresAreRefused) {
  {
    Inputs in = bed_case("mat_unknown");
    in.opt.sources = {write_polygons(in.dir / "granite.geojson", {{rect(in.spec, 3, 5, 7, 9), {{"depth", 1.0}}, {{"material", "granite"}}}})};
    expect_refused(in, "granite.geojson feature 0", "unknown material 'granite'");
  }
  {
    Inputs in = bed_case("mat_unknown_option");
    in.opt.erosion = {write_polygons(in.dir / "z.geojson", {{rect(in.spec, 10, 5, 16, 9), {{"bed_depth", 0.8}}}})};
    in.opt.bed_material = "clay";
    expect_refused(in, "--bed-material", "unknown material 'clay'");
  }
  {
    Inputs in = bed_case("mat_not_erodible");
    in.opt.erosion = {write_polygons(in.dir / "z.geojson", {{rect(in.spec, 10, 5, 16, 9), {{"bed_depth", 0.8}}, {{"material", "debris"}}}})};
    expect_refused(in, "z.geojson feature 0", "not erodible");
  }
  {
    Inputs in = bed_case("mat_erodible_source");
    in.opt.sources = {write_polygons(in.dir / "s.geojson", {{rect(in.spec, 3, 5, 7, 9), {{"depth", 1.0}}, {{"material", "soil"}}}})};
    expect_refused(in, "s.geojson feature 0", "erodible");
  }
  {
    Inputs in = bed_case("mat_none");
    in.opt.materials.clear();
    in.opt.sources = {write_polygons(in.dir / "s.geojson", {{rect(in.spec, 3, 5, 7, 9), {{"depth", 1.0}}}})};
    expect_refused(in, "--erosion", "--materials");
  }
  {
    Inputs in = bed_case("mat_negative_bed");
    in.opt.erosion = {write_polygons(in.dir / "neg.geojson", {{rect(in.spec, 10, 5, 16, 9), {{"bed_depth", -0.5}}}})};
    expect_refused(in, "neg.geojson feature 0", "bed_depth = -0.5");
  }
  {
    Inputs in = bed_case("mat_no_bed_depth");
    in.opt.erosion = {write_polygons(in.dir / "z.geojson", {{rect(in.spec, 10, 5, 16, 9), {}}})};
    expect_refused(in, "z.geojson feature 0", "bed_depth");
  }
  {
    Inputs in = bed_case("mat_bad_file");
    std::ofstream(in.dir / "bad.yaml") << "materials:\n  - name: mud\n    rheology: plasticine\n";
    in.opt.materials = (in.dir / "bad.yaml").string();
    expect_refused(in, "bad.yaml:3", "plasticine");
  }
  {
    Inputs in = bed_case("mat_extra_key");
    std::ofstream(in.dir / "extra.yaml") << "dp: 2\nmaterials:\n  - name: mud\n";
    in.opt.materials = (in.dir / "extra.yaml").string();
    expect_refused(in, "extra.yaml:1", "only the `materials:` list");
  }
  {
    Inputs in = bed_case("mat_zone_outside");
    in.opt.erosion = {write_polygons(in.dir / "far.geojson", {{rect(in.spec, 20, 5, 30, 9), {{"bed_depth", 1.0}}}})};
    expect_refused(in, "far.geojson feature 0", "outside the DTM");
  }
  {
    Inputs in = bed_case("mat_source_on_house");
    in.opt.buildings = {write_polygons(in.dir / "house.geojson", {{rect(in.spec, 4, 6, 6, 8), {{"height", 3.0}}}})};
    expect_refused(in, "src.geojson feature 0", "house.geojson feature 0");
  }
  {
    Inputs in = bed_case("mat_dam_no_thickness");
    in.opt.check_dams = {write_lines(in.dir / "dam.geojson", {{{{in.spec.x0 + 13, in.spec.y0 - 4}, {in.spec.x0 + 13, in.spec.y0 - 10}}, {{"height", 1.5}}}})};
    expect_refused(in, "dam.geojson feature 0", "thickness");
  }
  {
    Inputs in = bed_case("mat_dam_is_polygon");
    in.opt.check_dams = {write_polygons(in.dir / "dampoly.geojson", {{rect(in.spec, 12, 4, 14, 10), {{"height", 1.5}, {"thickness", 1.0}}}})};
    expect_refused(in, "dampoly.geojson feature 0", "line");
  }
  {
    Inputs in = bed_case("mat_depth_raster_crs");
    in.opt.erosion = {write_polygons(in.dir / "z.geojson", {{rect(in.spec, 10, 5, 16, 9), {}, {{"material", "soil"}}}})};
    FauxDtmSpec d = in.spec;
    d.crs = "EPSG:32634";
    in.opt.bed_depth_raster = write_faux_dtm(d, (in.dir / "depth34.tif").string());
    expect_refused(in, "depth34.tif", "gdalwarp");
  }
  {
    Inputs in = bed_case("mat_depth_raster_nodata");
    in.opt.erosion = {write_polygons(in.dir / "z.geojson", {{rect(in.spec, 10, 5, 16, 9), {}, {{"material", "soil"}}}})};
    FauxDtmSpec d = in.spec;
    d.crs = "";  // taken to be in the DTM's CRS
    d.shape = FauxShape::plane;
    d.z0 = 0.5;
    d.nodata = -1;
    d.hole = Bounds2{d.x0 + 12, d.y0 - 8, d.x0 + 14, d.y0 - 6};
    in.opt.bed_depth_raster = write_faux_dtm(d, (in.dir / "depth_holes.tif").string());
    expect_refused(in, "z.geojson feature 0", "depth_holes.tif has no value");
    d.nodata.reset();
    in.opt.bed_depth_raster = write_faux_dtm(d, (in.dir / "depth_ok.tif").string());
    const PrepareResult r = prepare(in.opt);  // 6 x 4 m x 0.5 m from the raster
    EXPECT_NEAR(r.bed_volume, 12.0, 0.5 * 0.125);
  }
  {
    Inputs in = bed_case("mat_house_no_height");
    in.opt.buildings = {write_polygons(in.dir / "h.geojson", {{rect(in.spec, 18, 10, 22, 13), {}}})};
    expect_refused(in, "h.geojson feature 0", "height");
  }
}

}  // namespace
}  // namespace sekiryu::terrain

namespace sekiryu::terrain {
namespace {
using namespace test;

// Infinite-slope stability of an erosion zone (docs/terrain.md, "Bed stability"), against the
// textbook factor of safety of a cohesionless infinite slope, FS = tan(phi_eff) / tan(theta):
// the 6 x 4 m zone of bed_case on planes of slope 1 (45 deg) and 0.5 (26.6 deg), a Mohr-Coulomb
// soil of phi 30 without cohesion; and at slope 0.65 (33 deg) Drucker-Prager 3-D with the same
// phi, whose friction on the solver's stress state is tan(phi_eff) = 2 sqrt 3 sin(phi) /
// (3 - sin(phi)) = 0.693 (34.7 deg).
PrepareResult on_slope(const std::string& name, double slope, const char* yield) {
  PrepareCase in = small_prepare_case(name, {{"material", "debris"}});
  in.spec.slope = slope;
  in.opt.dtm = write_faux_dtm(in.spec, (in.dir / "dtm.tif").string());
  std::ofstream(in.dir / "materials.yaml")
      << "materials:\n"
         "  - {name: debris, rho0: 1900, rheology: hbp, mu: 5, m: 100, yield: mohr_coulomb, phi: 30, cohesion: 50}\n"
         "  - {name: soil, rho0: 2000, rheology: hbp, mu: 5, m: 100, yield: " << yield << ", phi: 30, erodible: true}\n";
  in.opt.materials = (in.dir / "materials.yaml").string();
  in.opt.erosion = {write_polygons(in.dir / "zone.geojson", {{rect(in.spec, 10, 5, 16, 9), {{"bed_depth", 0.8}}, {}}})};
  return prepare(in.opt);
}

TEST(PrepareBedStability, ZoneSteeperThanItsFrictionIsReportedWithItsArea) {
  const double tan30 = std::tan(30 * M_PI / 180);
  const PrepareResult steep = on_slope("stab_45", 1.0, "mohr_coulomb");
  ASSERT_EQ(steep.warnings.size(), 1u);
  const std::string& w = steep.warnings[0];
  EXPECT_NE(w.find("zone.geojson feature 0: 24 m2 of the erosion zone (100% of its bed)"), std::string::npos) << w;
  EXPECT_NE(w.find("material 'soil' (Mohr-Coulomb phi 30 deg, cohesion 0 Pa) can hold"), std::string::npos) << w;
  nlohmann::json zone = nlohmann::json::parse(steep.summary_json)["erosion_zones"][0];
  EXPECT_DOUBLE_EQ(zone["unstable_area_m2"].get<double>(), 24.0);
  EXPECT_NEAR(zone["min_factor_of_safety"].get<double>(), tan30 / 1.0, 1e-3 * tan30);
  EXPECT_NEAR(zone["max_slope_deg"].get<double>(), 45.0, 0.05);
  EXPECT_EQ(nlohmann::json::parse(steep.summary_json)["warnings"].size(), 1u);

  const PrepareResult gentle = on_slope("stab_27", 0.5, "mohr_coulomb");
  EXPECT_TRUE(gentle.warnings.empty()) << gentle.warnings.front();
  zone = nlohmann::json::parse(gentle.summary_json)["erosion_zones"][0];
  EXPECT_EQ(zone["unstable_area_m2"].get<double>(), 0.0);
  EXPECT_NEAR(zone["min_factor_of_safety"].get<double>(), tan30 / 0.5, 1e-3 * tan30 / 0.5);

  const PrepareResult mc = on_slope("stab_33_mc", 0.65, "mohr_coulomb");
  const PrepareResult dp = on_slope("stab_33_dp", 0.65, "drucker_prager");
  EXPECT_EQ(mc.warnings.size(), 1u);
  EXPECT_TRUE(dp.warnings.empty());
  const double a_dp = 2 * std::sqrt(3.0) * 0.5 / (3 - 0.5);
  EXPECT_NEAR(nlohmann::json::parse(dp.summary_json)["erosion_zones"][0]["min_factor_of_safety"].get<double>(), a_dp / 0.65,
              1e-3);
}

}  // namespace
}  // namespace sekiryu::terrain
