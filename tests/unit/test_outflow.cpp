// Outflow (docs/scene.md, "domain"): a flow that runs off the end of its floor leaves the
// simulation and the run goes on to its end time. Every particle taken out is in outflow.csv once,
// with where, when and why; what stays plus what left is what started (the volume products'
// left_m3); a face not marked for outflow still stops the run; and a run continued from a
// checkpoint across the outflow takes out the same particles as the uninterrupted one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "sekiryu/post/volumes.h"
#include "sekiryu/sim/run.h"
#include "sekiryu/sim/snapshot_io.h"
#include "support/device_param.h"
#include "support/sim_helpers.h"

namespace sekiryu {
namespace {

namespace fs = std::filesystem;

// 2-D, dp 0.02 m: a 0.1 m x 0.2 m water column at the left end of a floor (z = 0) that ends at
// x = 0.3 m; nothing beyond it. The column collapses, runs along the floor and off its end.
SceneConfig floor_end(bool terrain_outflow) {
  SceneConfig s;
  s.file = "floor_end.yaml";
  s.name = "floor_end";
  s.dimension = 2;
  s.dp = 0.02;
  s.t_end = 0.5;
  s.output.every = 0.05;
  s.eos.c0 = 20;
  FluidBox f;
  f.min = {0, 0, 0};
  f.max = {0.1, 0, 0.2};
  s.fluid.push_back(f);
  BoundaryBox floor;  // the floor and a back wall, drawn outward
  floor.min = {-0.02, 0, 0};
  floor.max = {0.3, 0, 0.4};
  floor.faces = {true, false, true, true, true, false};
  floor.layers = 3;
  s.boundaries.push_back(floor);
  s.domain.min = Vec3d{-0.2, 0, -0.4};
  s.domain.max = Vec3d{0.6, 0, 0.6};
  if (terrain_outflow) s.domain.terrain_outflow = true;
  else s.domain.outflow[4] = true;  // zmin: what falls off the floor leaves through the domain's floor
  return s;
}


struct Row {
  double t, x, z;
  uint32_t id;
  std::string reason;
  double volume;
};
std::vector<Row> read_outflow(const std::string& dir) {
  std::ifstream f(fs::path(dir) / "outflow.csv");
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line, "time_s,id,material,kind,release,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,reason,volume_m3,mass_kg");
  std::vector<Row> rows;
  while (std::getline(f, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string v; std::getline(ss, v, ',');) c.push_back(v);
    EXPECT_EQ(c.size(), 14u) << line;
    if (c.size() != 14) continue;
    EXPECT_EQ(c[4], "none") << line;  // no erodible material here
    rows.push_back({std::stod(c[0]), std::stod(c[5]), std::stod(c[7]), uint32_t(std::stoul(c[1])), c[11], std::stod(c[12])});
  }
  return rows;
}


// Each removed id once, and the removed plus the last snapshot's ids are the initial ones.
void expect_every_particle_accounted(const std::vector<Row>& rows, const ParticleSet& last, size_t initial) {
  std::set<uint32_t> gone;
  for (const Row& r : rows) EXPECT_TRUE(gone.insert(r.id).second) << "id " << r.id << " removed twice";
  for (size_t i = 0; i < last.size(); ++i) EXPECT_EQ(gone.count(last.id[i]), 0u) << "id " << last.id[i] << " removed and present";
  EXPECT_EQ(gone.size() + last.size(), initial);
}

SEKIRYU_DEVICE_TEST_SUITE(Outflow);

TEST_P(Outflow, FlowOffTheTerrainLeavesAndTheRunGoesOn) {
  const SceneConfig s = floor_end(true);
  const ParticleSet p0 = build_particles(s);
  RunOptions o;
  o.out_dir = test::fresh_run_dir("sekiryu_test_outflow_terrain", device());
  o.device = device();
  std::vector<std::string> log;
  RunHooks hooks;
  hooks.log = [&](const std::string& l) { log.push_back(l); };
  const RunResult r = run_scene(s, o, hooks);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_GE(r.time, s.t_end);
  const std::vector<Row> rows = read_outflow(o.out_dir);
  const ParticleSet last = read_snapshot(test::snapshot_files(o.out_dir).back());
  std::printf("  %zu of %zu fluid particles left, the first at t = %.3f s; %zu remain\n", rows.size(),
              p0.count(Kind::fluid), rows.empty() ? 0.0 : rows.front().t, last.count(Kind::fluid));
  // A 0.2 m column's front runs at about 2 sqrt(g H) = 2.8 m/s: off the 0.3 m floor well before 0.5 s.
  ASSERT_GT(rows.size(), p0.count(Kind::fluid) / 4);
  expect_every_particle_accounted(rows, last, p0.size());
  for (const Row& row : rows) {
    EXPECT_EQ(row.reason, "off_terrain");
    // Taken out as it passes the floor's end (the columns beyond hold no boundary particle, from
    // within a grid cell of x = 0.3 m), before it falls below the floor.
    EXPECT_GT(row.x, 0.3) << row.id;
    EXPECT_GT(row.z, -2 * s.dp) << row.id;
    EXPECT_DOUBLE_EQ(row.volume, s.dp * s.dp);
  }
  // The volume products (from the snapshots) and the solver's list (outflow.csv) agree on what left.
  const post::Table t = post::volume_series(o.out_dir, {});
  const size_t left = size_t(std::find(t.columns.begin(), t.columns.end(), "left_m3") - t.columns.begin());
  ASSERT_LT(left, t.columns.size());
  EXPECT_NEAR(t.rows.back()[left], double(rows.size()) * s.dp * s.dp, 1e-12);
  // The log says so, with the volume, once per snapshot after the first outflow, and warns once.
  EXPECT_EQ(std::count_if(log.begin(), log.end(), [](const std::string& l) { return l.rfind("warning: outflow", 0) == 0; }), 1);
  EXPECT_TRUE(std::any_of(log.begin(), log.end(), [](const std::string& l) {
    return l.find("outflow: ") != std::string::npos && l.find("particles left the simulation (fluid ") != std::string::npos;
  }));
}

TEST_P(Outflow, ThroughAMarkedFaceOnlyAnyOtherStops) {
  // zmin marked: what falls off the floor's end leaves through the domain's floor, 0.4 m below.
  const SceneConfig s = floor_end(false);
  const ParticleSet p0 = build_particles(s);
  RunOptions o;
  o.out_dir = test::fresh_run_dir("sekiryu_test_outflow_face", device());
  o.device = device();
  SceneConfig longer = s;
  longer.t_end = 0.7;
  longer.domain.max->x = 1.5;  // room to fall to zmin before reaching xmax
  const RunResult r = run_scene(longer, o, {});
  ASSERT_TRUE(r.ok) << r.error;
  const std::vector<Row> rows = read_outflow(o.out_dir);
  ASSERT_FALSE(rows.empty());
  expect_every_particle_accounted(rows, read_snapshot(test::snapshot_files(o.out_dir).back()), p0.size());
  for (const Row& row : rows) {
    EXPECT_EQ(row.reason, "zmin");
    EXPECT_LT(row.z, -0.4);
    EXPECT_GT(row.x, 0.3);
  }
  // The same run with xmax marked instead: the first particle through the floor stops the run.
  SceneConfig other = longer;
  other.domain.outflow = {false, true, false, false, false, false};
  o.out_dir = test::fresh_run_dir("sekiryu_test_outflow_stop", device());
  const RunResult stop = run_scene(other, o, {});
  ASSERT_FALSE(stop.ok);
  EXPECT_NE(stop.error.find("left the domain"), std::string::npos) << stop.error;
  EXPECT_NE(stop.error.find("domain.outflow"), std::string::npos) << stop.error;
  EXPECT_TRUE(read_outflow(o.out_dir).empty());
}

TEST_P(Outflow, RestartAcrossTheOutflowTakesOutTheSameParticles) {
  SceneConfig s = floor_end(true);
  s.t_end = 0.3;
  RunOptions a;
  a.out_dir = test::fresh_run_dir("sekiryu_test_outflow_restart_a", device());
  a.device = device();
  ASSERT_TRUE(run_scene(s, a, {}).ok);
  const std::vector<Row> ra = read_outflow(a.out_dir);
  // The checkpoint at 0.2 s: some particles have left, more leave after it.
  const std::string mid = a.out_dir + "/snapshots/snap_0004.h5";
  SnapshotMeta mm;
  const ParticleSet pm = read_snapshot(mid, &mm);
  // A row stamped with the checkpoint's time left in the step after it: the checkpoint holds it.
  const size_t before = size_t(std::count_if(ra.begin(), ra.end(), [&](const Row& r) { return r.t < mm.time; }));
  std::printf("  checkpoint t = %.3f s: %zu left before it, %zu after\n", mm.time, before, ra.size() - before);
  ASSERT_GT(before, 0u);
  ASSERT_GT(ra.size(), before);
  EXPECT_EQ(pm.size() + before, build_particles(s).size());
  RunOptions b = a;
  b.out_dir = test::fresh_run_dir("sekiryu_test_outflow_restart_b", device());
  fs::create_directories(b.out_dir + "/snapshots");
  b.restart = b.out_dir + "/snapshots/snap_0004.h5";
  fs::copy_file(mid, b.restart);
  const RunResult rb = run_scene(s, b, {});
  ASSERT_TRUE(rb.ok) << rb.error;
  const std::vector<Row> rows_b = read_outflow(b.out_dir);
  std::set<uint32_t> after_a, after_b;
  for (const Row& r : ra)
    if (r.t >= mm.time) after_a.insert(r.id);
  for (const Row& r : rows_b) after_b.insert(r.id);
  EXPECT_EQ(after_a, after_b);
  // Continued in the uninterrupted run's own folder, the file keeps the rows before the checkpoint
  // and lists the rest once: the same rows as the uninterrupted run.
  RunOptions c = a;
  c.restart = b.restart;
  ASSERT_TRUE(run_scene(s, c, {}).ok);
  const std::vector<Row> rc = read_outflow(a.out_dir);
  ASSERT_EQ(rc.size(), ra.size());
  for (size_t k = 0; k < rc.size(); ++k) EXPECT_EQ(rc[k].id, ra[k].id) << k;
  // The same end state, particle by particle (by id).
  const ParticleSet ea = read_snapshot(test::snapshot_files(a.out_dir).back()), eb = read_snapshot(test::snapshot_files(b.out_dir).back());
  ASSERT_EQ(ea.size(), eb.size());
  double worst = 0;
  for (size_t i = 0; i < ea.size(); ++i) {
    ASSERT_EQ(ea.id[i], eb.id[i]);
    worst = std::max(worst, std::sqrt(norm2(ea.pos[i] - eb.pos[i])));
  }
  std::printf("  largest distance between the continued and uninterrupted runs: %.3e m\n", worst);
  EXPECT_LT(worst, 1e-3 * s.dp);
}

}  // namespace
}  // namespace sekiryu
