// Scene-declared gauges and cross-section discharge on a uniform stream with a known answer:
// fluid 0.3 m deep, 0.5 m wide at 2 m/s gives Q = 0.3 m3/s by both estimates (flux through a
// dp-thick slab, and particles crossing between snapshots).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "post/synthetic.h"
#include "sekiryu/post/export.h"
#include "sekiryu/post/gauges.h"
#include "sekiryu/sim/scene.h"
#include "sekiryu/sim/snapshot_io.h"

namespace sekiryu::post {
namespace {

constexpr double kDp = 0.05;

// 20 x 10 x 6 particles over x in [0, 1], y in [0, 0.5], z in [0, 0.3], moved by `shift` in x.
ParticleSet stream(double shift) {
  ParticleSet p;
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 20; ++i)
        add(p, {(i + 0.5) * kDp + shift, (j + 0.5) * kDp, (k + 0.5) * kDp}, Kind::fluid, {2, 0, 0});
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 40; ++i) add(p, {(i + 0.5) * kDp, (j + 0.5) * kDp, -0.5 * kDp}, Kind::boundary_fixed);
  return p;
}

struct StreamRun {
  TempDir tmp{"sections"};
  fs::path dir = tmp.path / "run";
  std::string scene = (dir / "scene.yaml").string();
  explicit StreamRun(const std::string& gauges) {
    fs::create_directories(dir / "snapshots");
    std::ofstream(scene) << "dimension: 3\ndp: 0.05\ntime: {end: 1}\nparticles: snapshots/snap_0000.h5\n"
                            "eos: {c0: 20}\ndomain: {min: [-0.5, -0.5, -0.5], max: [2.5, 1, 1]}\n"
                         << gauges;
    // 2 m/s over 0.075 s: the lattice moves 3 dp.
    write_snapshot((dir / "snapshots/snap_0000.h5").string(), stream(0), meta_for(kDp, 0, scene));
    write_snapshot((dir / "snapshots/snap_0001.h5").string(), stream(0.15), meta_for(kDp, 0.075, scene));
  }
};

TEST(SectionGauge, UniformStreamDischarge) {
  SectionGauge g;
  g.name = "xs";
  g.point = {0.5125, 0, 0};  // between lattice columns: exactly one column within dp/2
  const ParticleSet a = stream(0), b = stream(0.15);
  const SnapshotMeta ma = meta_for(kDp, 0), mb = meta_for(kDp, 0.075);
  const SectionReading r0 = evaluate(g, a, ma, nullptr, 0);
  EXPECT_NEAR(r0.flux, 0.3, 1e-9);
  EXPECT_NEAR(r0.mass_flux, 300, 1e-6);
  EXPECT_EQ(r0.in_slab, 60);
  EXPECT_TRUE(std::isnan(r0.crossing));
  const SectionReading r1 = evaluate(g, b, mb, &a, ma.time);
  EXPECT_EQ(r1.crossed, 180);
  EXPECT_NEAR(r1.crossing, 0.3, 1e-9);
  // Reversed normal: negative discharge; a box over half the width: half.
  g.normal = {-1, 0, 0};
  EXPECT_NEAR(evaluate(g, b, mb, &a, ma.time).crossing, -0.3, 1e-9);
  g.normal = {1, 0, 0};
  g.max.y = 0.25;
  EXPECT_NEAR(evaluate(g, b, mb, &a, ma.time).flux, 0.15, 1e-9);
  EXPECT_NEAR(evaluate(g, b, mb, &a, ma.time).crossing, 0.15, 1e-9);
}

TEST(SceneGauges, ParsedFromTheSceneAndWrittenAsCsvAndHdf5) {
  const StreamRun run(
      "gauges:\n"
      "  - {name: mid, type: point, position: [0.5, 0.25, 0.15]}\n"
      "  - {name: bed, type: wall, min: [0, 0, -0.05], max: [2, 0.5, -0.01], normal: [0, 0, -1]}\n"
      "  - {name: xs, type: section, point: [0.5125, 0, 0], normal: [1, 0, 0], max: [9, 0.25, 9]}\n");
  const GaugeSet set = load_gauges(run.scene);
  ASSERT_EQ(set.points.size(), 1u);
  ASSERT_EQ(set.walls.size(), 1u);
  ASSERT_EQ(set.sections.size(), 1u);
  EXPECT_DOUBLE_EQ(set.sections[0].max.y, 0.25);
  const fs::path out = run.tmp.path / "out";
  const auto files = write_scene_gauges(run.dir.string(), out.string());
  ASSERT_EQ(files.size(), 6u);  // 3 series, the wall's pressure map (csv, vtp), gauges.h5
  EXPECT_EQ(fs::path(files.back()).filename(), "gauges.h5");
  EXPECT_EQ(fs::path(files[3]).filename(), "gauges_bed_pressure_map.csv");
  EXPECT_EQ(fs::path(files[4]).filename(), "gauges_bed_pressure_map.vtp");
  {
    // The bed under the stream (normal down): one patch per boundary particle, 40 x 10.
    std::ifstream map(out / "gauges_bed_pressure_map.csv");
    int lines = 0;
    for (std::string l; std::getline(map, l);) ++lines;
    EXPECT_EQ(lines, 401);
  }
  std::ifstream csv(out / "gauges_xs.csv");
  std::string header, r0, r1;
  std::getline(csv, header);
  std::getline(csv, r0);
  std::getline(csv, r1);
  EXPECT_EQ(header, "time_s,discharge_flux_m3_s,discharge_crossing_m3_s,mass_flux_kg_s,particles_in_slab,particles_crossed");
  EXPECT_EQ(r0, "0,0.15,nan,150,30,0");
  EXPECT_EQ(r1, "0.075,0.15,0.15,150,30,90");
  std::ifstream point(out / "gauges_mid.csv");
  std::getline(point, header);
  std::getline(point, r0);
  // vx = 2 from the Shepard interpolation of a uniform field.
  EXPECT_NEAR(std::stod(r0.substr(r0.find(',', r0.find(',') + 1) + 1)), 2.0, 1e-6);
}

TEST(SceneGauges, BadGaugesAreClearErrorsAndWriteNothing) {
  auto expect_error = [](const std::string& gauges, const std::string& needle) {
    const StreamRun run(gauges);
    const fs::path out = run.tmp.path / "out";
    try {
      write_scene_gauges(run.dir.string(), out.string());
      ADD_FAILURE() << "no error for " << gauges;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("scene.yaml"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(out));
  };
  expect_error("gauges:\n  - {name: far, type: point, position: [5, 0, 0]}\n", "'far': position [5, 0, 0] lies outside");
  expect_error("gauges:\n  - {name: q, type: section, point: [0.5, 0, 3], normal: [1, 0, 0]}\n", "'q': point");
  // Read by the scene's own gauge reader: messages are file:line: gauges[i].key: problem.
  expect_error("gauges:\n  - {name: a, type: probe, position: [0, 0, 0]}\n",
               "gauges[0].type: unknown name 'probe'; valid names: point, wall, section");
  expect_error("gauges:\n  - {name: a, type: point, position: [0, 0]}\n",
               "gauges[0].position: expected a list of 3 numbers [x, y, z]");
  expect_error("gauges:\n  - {name: a, type: point}\n", "gauges[0].position: required for a point gauge");
  expect_error("gauges:\n  - {name: a, type: point, positon: [0, 0, 0]}\n", "unknown key 'positon'");
  expect_error("gauges:\n  - {name: a, type: point, position: [0, 0, 0], colour: red}\n", "unknown key 'colour'");
  expect_error("gauges:\n  - {name: a, type: point, position: [0, 0, 0], normal: [1, 0, 0]}\n",
               "gauges[0].normal: is for wall and section gauges, not for a point gauge");
  expect_error("gauges:\n  - {name: a, type: point, position: [0, 0, 0]}\n  - {name: a, type: point, position: [0, 0, 0]}\n",
               "gauges[1].name: duplicate gauge name 'a', already used by gauges[0]");
  expect_error("gauges:\n  - {name: a/b, type: point, position: [0, 0, 0]}\n", "holds a path separator");
  expect_error("gauges:\n  - {name: w, type: wall, min: [0, 0, 0], max: [1, 1, 1], normal: [0, 0, 0]}\n",
               "gauges[0].normal: a zero normal");
  expect_error("gauges:\n  - {name: w, type: wall, min: [0, 0, 1], max: [1, 1, 0], normal: [1, 0, 0]}\n",
               "gauges[0].max: z = 0 is below min z = 1");
  expect_error("gauges:\n  - {name: s, type: section, point: [0.5, 0, 0]}\n", "gauges[0].normal: required for a section gauge");
}

// `sekiryu gauges`: gauges and volumes from one pass; a bad gauge leaves no file at all.
TEST(SceneGauges, RunSeriesWritesGaugesAndVolumesTogether) {
  {
    const StreamRun run("gauges:\n  - {name: xs, type: section, point: [0.5125, 0, 0], normal: [1, 0, 0]}\n");
    const fs::path out = run.tmp.path / "out";
    const std::vector<std::string> files = write_run_series(run.dir.string(), out.string(), VolumeOptions{});
    EXPECT_EQ(files.size(), 4u);  // gauges_xs.csv, gauges.h5, volumes.csv, volumes.h5
    std::ifstream v(out / "volumes.csv");
    std::string header, r0;
    std::getline(v, header);
    std::getline(v, r0);
    EXPECT_EQ(header.substr(0, 17), "time_s,fluid_m3,s") << header;
    // 1,200 fluid particles of dp^3 = 1.25e-4 m3: 0.15 m3 of fluid.
    EXPECT_NEAR(std::stod(r0.substr(r0.find(',') + 1)), 0.15, 1e-12) << r0;
    EXPECT_TRUE(fs::exists(out / "gauges_xs.csv"));
  }
  const StreamRun run("gauges:\n  - {name: far, type: point, position: [5, 0, 0]}\n");
  const fs::path out = run.tmp.path / "out";
  EXPECT_THROW(write_run_series(run.dir.string(), out.string(), VolumeOptions{}), InputError);
  EXPECT_FALSE(fs::exists(out / "volumes.csv"));
}

TEST(SceneGauges, ExportWritesThemAndRefusesOneOutsideTheDomain) {
  {
    const StreamRun run("gauges:\n  - {name: xs, type: section, point: [0.5125, 0, 0], normal: [1, 0, 0]}\n");
    ExportOptions o;
    o.what = {"gauges,deposit"};
    o.out_dir = (run.tmp.path / "out").string();
    const ExportResult r = export_run(run.dir.string(), o);
    EXPECT_EQ(r.files.size(), 3u);  // deposit.tif, gauges_xs.csv, gauges.h5
    EXPECT_TRUE(fs::exists(run.tmp.path / "out/gauges_xs.csv"));
  }
  const StreamRun run("gauges:\n  - {name: high, type: point, position: [0.5, 0.2, 7]}\n");
  ExportOptions o;  // every product: the bad gauge stops all of them
  o.out_dir = (run.tmp.path / "out").string();
  EXPECT_THROW(export_run(run.dir.string(), o), InputError);
  EXPECT_FALSE(fs::exists(run.tmp.path / "out"));
}

}  // namespace
}  // namespace sekiryu::post
