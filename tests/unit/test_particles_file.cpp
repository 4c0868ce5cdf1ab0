// A scene may take prepared particles (the snapshot format) instead of boxes: they arrive
// unchanged, a mismatching dp is refused naming both files, and boxes beside a file are refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "sekiryu/sim/engine.h"
#include "sekiryu/sim/snapshot_io.h"

namespace sekiryu {
namespace {

TEST(ParticlesFile, SceneLoadsPreparedParticles) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "sekiryu_test_pfile";
  fs::remove_all(dir);
  fs::create_directories(dir);
  SceneConfig box;
  box.dimension = 2;
  box.dp = 0.05;
  box.t_end = 1;
  FluidBox f;
  f.min = {0, 0, 0};
  f.max = {0.5, 0, 0.5};
  box.fluid.push_back(f);
  const ParticleSet made = build_particles(box);
  SnapshotMeta m;
  m.dp = 0.05;
  m.dimension = 2;
  write_snapshot((dir / "prepared.h5").string(), made, m);
  auto scene_text = [](double dp) {
    return "dimension: 2\ndp: " + std::to_string(dp) +
           "\ntime: {end: 1}\nparticles: prepared.h5\ngeoref:\n  crs: EPSG:32725\n  geotransform: [100, 2, 0, 900, 0, -2]\n";
  };
  std::ofstream(dir / "scene.yaml") << scene_text(0.05);
  const SceneConfig s = load_scene((dir / "scene.yaml").string());
  EXPECT_EQ(s.particles_file, (dir / "prepared.h5").string());
  ASSERT_TRUE(s.georef.present);
  EXPECT_EQ(s.georef.crs, "EPSG:32725");
  EXPECT_EQ(s.georef.geotransform[5], -2.0);
  const ParticleSet p = build_particles(s);
  ASSERT_EQ(p.size(), made.size());
  for (size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p.pos[i].x, made.pos[i].x);

  std::ofstream(dir / "bad.yaml") << scene_text(0.04);
  try {
    build_particles(load_scene((dir / "bad.yaml").string()));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("prepared.h5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_scene(scene_text(0.05) + "fluid:\n  - {min: [0, 0, 0], max: [1, 0, 1]}\n", "both.yaml"),
               InputError);
}

}  // namespace
}  // namespace sekiryu
