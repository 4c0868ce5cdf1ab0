// The scene schema (libsim scene.h): one table of keys drives the reader, the writer and
// docs/scene.md. A written scene reads back to the same scene; the docs' key tables are the
// schema's; a defaults change shows in one place.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sekiryu/sim/cases.h"
#include "sekiryu/sim/scene.h"

namespace sekiryu {
namespace {
namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream t;
  t << in.rdbuf();
  return t.str();
}

TEST(SceneSchema, DocsKeyTablesAreTheSchemas) {
  const fs::path doc = fs::path(SEKIRYU_DOCS_DIR) / "scene.md";
  const std::string md = read_text(doc);
  ASSERT_FALSE(md.empty()) << doc;
  EXPECT_NE(md.find("<!-- keys: materials[i] -->"), std::string::npos);
  EXPECT_EQ(update_scene_docs(md, doc.string()), md)
      << "docs/scene.md's key tables differ from the schema (libsim/src/host/scene_schema.cpp); "
         "regenerate them with: sekiryu schema --docs docs/scene.md";
}

// Written with every key, a scene parses back to the same scene: the second writing equals the
// first, and the values a run depends on are the original's.
void expect_round_trip(const SceneConfig& s, const std::string& what) {
  const std::string text = write_scene(s);
  const SceneConfig back = parse_scene(text, what + " (written)");
  EXPECT_EQ(write_scene(back), text) << what;
  EXPECT_EQ(back.dp, s.dp) << what;
  EXPECT_EQ(back.t_end, s.t_end) << what;
  EXPECT_EQ(back.dimension, s.dimension) << what;
  EXPECT_EQ(back.kernel.h_over_dp, s.kernel.h_over_dp) << what;
  EXPECT_EQ(back.eos.c0, s.eos.c0) << what;
  EXPECT_EQ(back.density_diffusion.delta, s.density_diffusion.delta) << what;
  EXPECT_EQ(back.integrator.kind, s.integrator.kind) << what;
  ASSERT_EQ(back.materials.size(), s.materials.size()) << what;
  for (size_t k = 0; k < s.materials.size(); ++k) {
    EXPECT_EQ(back.materials[k].name, s.materials[k].name) << what;
    EXPECT_EQ(back.materials[k].rheology, s.materials[k].rheology) << what;
    EXPECT_EQ(back.materials[k].phi, s.materials[k].phi) << what;
    EXPECT_EQ(back.materials[k].mu, s.materials[k].mu) << what;
    EXPECT_EQ(back.materials[k].erodible, s.materials[k].erodible) << what;
  }
  ASSERT_EQ(back.fluid.size(), s.fluid.size()) << what;
  for (size_t k = 0; k < s.fluid.size(); ++k) {
    EXPECT_EQ(back.fluid[k].material_index, s.fluid[k].material_index) << what;
    EXPECT_EQ(back.fluid[k].max.z, s.fluid[k].max.z) << what;
  }
  ASSERT_EQ(back.boundaries.size(), s.boundaries.size()) << what;
  for (size_t k = 0; k < s.boundaries.size(); ++k) {
    EXPECT_EQ(back.boundaries[k].layers, s.boundaries[k].layers) << what;
    EXPECT_EQ(back.boundaries[k].faces.zmax, s.boundaries[k].faces.zmax) << what;
    EXPECT_EQ(back.boundaries[k].motion, s.boundaries[k].motion) << what;
  }
  EXPECT_EQ(back.motions.size(), s.motions.size()) << what;
  EXPECT_EQ(back.domain.periodic, s.domain.periodic) << what;
  ASSERT_EQ(back.gauges.size(), s.gauges.size()) << what;
  for (size_t k = 0; k < s.gauges.size(); ++k) {
    EXPECT_EQ(back.gauges[k].name, s.gauges[k].name) << what;
    EXPECT_EQ(back.gauges[k].type, s.gauges[k].type) << what;
    EXPECT_EQ(back.gauges[k].position.z, s.gauges[k].position.z) << what;
    EXPECT_EQ(back.gauges[k].point.x, s.gauges[k].point.x) << what;
    EXPECT_EQ(back.gauges[k].normal.x, s.gauges[k].normal.x) << what;
    EXPECT_EQ(back.gauges[k].min.has_value(), s.gauges[k].min.has_value()) << what;
    EXPECT_EQ(back.gauges[k].max.has_value(), s.gauges[k].max.has_value()) << what;
    if (s.gauges[k].max) {
      EXPECT_EQ(back.gauges[k].max->z, s.gauges[k].max->z) << what;
    }
  }
}

TEST(SceneSchema, WrittenScenesReadBackTheSame) {
  for (const auto& e : fs::directory_iterator(fs::path(SEKIRYU_DATA_DIR) / "scenes"))
    if (e.path().extension() == ".yaml") expect_round_trip(load_scene(e.path().string()), e.path().string());
  expect_round_trip(dambreak3d_scene(0.02, true), "dambreak3d_scene(dualsphysics)");
  expect_round_trip(erosion_dambreak3d_scene(0.02), "erosion_dambreak3d_scene");
  expect_round_trip(granular_dambreak3d_scene(0.02), "granular_dambreak3d_scene");
  SceneConfig p = parse_scene(
      "dimension: 2\ndp: 0.01\ntime: {end: 0.5}\ngravity: [0, -9.81]\n"
      "domain: {min: [0, -1], max: [1, 1], periodic: [x]}\n"
      "georef: {crs: 'EPSG:32633', geotransform: [500000, 5, 0, 5200000, 0, -5]}\n"
      "motions: [{name: 'gate''s', velocity: [0, 1], start: 0.1, end: 0.2}]\n"
      "fluid: [{min: [0, 0], max: [0.2, 0.4]}]\n"
      "boundaries: [{min: [0, -0.1], max: [1, 0], faces: [zmin], layers: 3, motion: \"gate's\"}]\n"
      "gauges:\n"
      "  - {name: mid, type: point, position: [0.1, 0.05]}\n"
      "  - {name: gate, type: wall, min: [0.9, -0.1], max: [1, 0.5], normal: [1, 0]}\n"
      "  - {name: q, type: section, point: [0.5, 0], normal: [1, 0], max: [0.6, 0.25]}\n",
      "periodic.yaml");
  expect_round_trip(p, "2-D periodic scene with a georef and a motion");
  const SceneConfig back = parse_scene(write_scene(p), "written");
  EXPECT_TRUE(back.georef.present);
  EXPECT_EQ(back.georef.crs, "EPSG:32633");
  EXPECT_EQ(back.georef.geotransform[5], -5.0);
  EXPECT_EQ(back.motions[0].name, "gate's");
  ASSERT_EQ(back.gauges.size(), 3u);
  EXPECT_EQ(back.gauges[1].type, GaugeKind::wall);
  EXPECT_EQ(back.gauges[1].max->z, 0.5);
  EXPECT_FALSE(back.gauges[2].min.has_value());  // a section's box is optional: unbounded below
  EXPECT_EQ(back.gauges[2].max->x, 0.6);
}

// Defaults come from scene.h's initializers alone: the writer and the docs read them off a
// default scene (density_diffusion.delta, written by hand in four places before the schema).
TEST(SceneSchema, DefaultsAreTheStructInitializers) {
  const SceneConfig d = parse_scene("dp: 1\ntime: {end: 1}\nfluid: [{min: [0, 0, 0], max: [1, 1, 1]}]\n", "min.yaml");
  const std::string text = write_scene(d);
  EXPECT_NE(text.find("density_diffusion:\n  model: fourtakas\n  delta: 0.1\n"), std::string::npos) << text;
  EXPECT_NE(text.find("  alpha: 0.01\n"), std::string::npos) << text;
  const std::string t = scene_key_table("density_diffusion");
  EXPECT_NE(t.find("| `delta` | number | — | `0.1` | [0, 1] |"), std::string::npos) << t;
  EXPECT_THROW(scene_key_table("nosuch"), InputError);
}

TEST(SceneSchema, CommentsAndHeaderAreWrittenAndIgnoredOnRead) {
  SceneWriteOptions o;
  o.header = "prepared by a test\nsecond line";
  o.comments = {{"eos.c0", "20 sqrt(g h)"}, {"domain", "the DTM's extent"}};
  const SceneConfig s = dambreak3d_scene(0.02, false);
  const std::string text = write_scene(s, o);
  EXPECT_EQ(text.rfind("# prepared by a test\n# second line\n", 0), 0u) << text;
  EXPECT_NE(text.find("  c0: "), std::string::npos);
  EXPECT_NE(text.find("  # 20 sqrt(g h)\n"), std::string::npos) << text;
  EXPECT_NE(text.find("domain:  # the DTM's extent\n"), std::string::npos) << text;
  EXPECT_EQ(write_scene(parse_scene(text, "c.yaml")), write_scene(s));
}

// A materials file read through the scene reader: its own line numbers in messages.
TEST(SceneSchema, MaterialsFileErrorsNameItsLines) {
  const auto m = parse_materials("materials:\n  - {name: mud, rho0: 1800, rheology: bingham, tau_y: 50}\n", "m.yaml");
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].tau_y, 50.0);
  try {
    parse_materials("materials:\n  - name: mud\n    phi: 95\n", "m.yaml");
    ADD_FAILURE() << "phi 95 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("m.yaml:3: materials[0].phi: 95 is out of range; allowed: [0, 89]"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sekiryu
