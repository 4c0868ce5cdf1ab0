// Hydrograph inlets (docs/scene.md, "inlets"): a flow fed through a section at Q(t). The volume in
// the scene plus what left follows the hydrograph's integral within 2% (the tolerance)
// once a few slabs have passed, and within half a slab plus half a particle at any time (the
// inlet's resolution: a slab carries dp / speed of discharge); every particle fed is counted once;
// the flow enters without a pressure shock; a run continued from a checkpoint feeds the same
// particles as the uninterrupted one.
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

// 2-D, dp 0.02 m: a floor (z = 0, three layers) under gravity tilted 10 degrees down +x, nothing
// on it. The inlet at x = 0 feeds 0.1 m2/s at 2 m/s (5 cm deep) after a 0.3 s rise, for 0.9 s,
// then falls to 0 by 1.5 s: 0.12 m2, 300 particles. What runs off the floor's end leaves.
SceneConfig fed_floor(double t_end) {
  SceneConfig s;
  s.file = "fed_floor.yaml";
  s.name = "fed_floor";
  s.dimension = 2;
  s.dp = 0.02;
  s.t_end = t_end;
  s.output.every = 0.1;
  const double th = 10.0 * M_PI / 180.0;
  s.gravity = {9.81 * std::sin(th), 0, -9.81 * std::cos(th)};
  BoundaryBox floor;
  floor.min = {-0.4, 0, 0};
  floor.max = {1.2, 0, 0.4};
  floor.faces = {false, false, false, false, true, false};
  floor.layers = 3;
  s.boundaries.push_back(floor);
  s.domain.min = Vec3d{-0.5, 0, -0.3};
  s.domain.max = Vec3d{1.3, 0, 0.5};
  s.domain.outflow = {false, true, false, false, true, false};  // xmax, zmin
  Inlet in;
  in.name = "upstream";
  in.from = in.to = {0, 0, 0};
  in.direction = {1, 0, 0};
  in.speed = 2.0;
  in.hydrograph = {{0, 0}, {0.3, 0.1}, {1.2, 0.1}, {1.5, 0}};
  s.inlets.push_back(in);
  return s;
}

// The hydrograph's volume to t (its integral, by the trapezoids it is made of).
double hydrograph_volume(const Inlet& in, double t) {
  double v = 0;
  const auto& h = in.hydrograph;
  for (size_t k = 0; k + 1 < h.size(); ++k) {
    if (t <= h[k][0]) break;
    const double te = std::min(t, h[k + 1][0]);
    const double qe = h[k][1] + (h[k + 1][1] - h[k][1]) * (te - h[k][0]) / (h[k + 1][0] - h[k][0]);
    v += 0.5 * (h[k][1] + qe) * (te - h[k][0]);
  }
  return v;
}


struct Left {
  double t;
  uint32_t id;
};
std::vector<Left> read_outflow(const std::string& dir) {
  std::ifstream f(fs::path(dir) / "outflow.csv");
  std::string line;
  std::getline(f, line);
  std::vector<Left> rows;
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::string t, id;
    std::getline(ss, t, ',');
    std::getline(ss, id, ',');
    rows.push_back({std::stod(t), uint32_t(std::stoul(id))});
  }
  return rows;
}

SEKIRYU_DEVICE_TEST_SUITE(Inflow);

TEST_P(Inflow, TheFedVolumeFollowsTheHydrograph) {
  const SceneConfig s = fed_floor(2.0);
  const size_t built = build_particles(s).size();
  RunOptions o;
  o.out_dir = test::fresh_run_dir("sekiryu_test_inflow", device());
  o.device = device();
  std::vector<std::string> log;
  RunHooks hooks;
  hooks.log = [&](const std::string& l) { log.push_back(l); };
  const RunResult r = run_scene(s, o, hooks);
  ASSERT_TRUE(r.ok) << r.error;
  const Inlet& in = s.inlets[0];
  const double vp = s.dp * s.dp, tau = s.dp / in.speed;
  const std::vector<Left> left = read_outflow(o.out_dir);
  std::set<uint32_t> fed_ids;  // every fluid id the run has seen, and those that left
  double worst_late = 0, worst_rho = 0;
  size_t checked = 0;
  for (const std::string& path : test::snapshot_files(o.out_dir)) {
    SnapshotMeta m;
    const ParticleSet p = read_snapshot(path, &m);
    size_t fluid = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != uint8_t(Kind::fluid)) continue;
      ++fluid;
      fed_ids.insert(p.id[i]);
      EXPECT_GE(p.id[i], built) << "a fluid particle the scene did not feed";
      // No shock where the buffer lets go (particles fed onto others would compress by tens of
      // percent). The sheet accelerates down the slope away from the buffer's 2 m/s, so the fluid
      // just fed stretches: its density falls to 7% under rest there (docs/scene.md, "inlets").
      worst_rho = std::max(worst_rho, std::abs(p.rho[i] / 1000.0 - 1.0));
      // Nothing flows back into the buffer, upstream of the section.
      EXPECT_GT(p.pos[i].x, -s.dp) << "id " << p.id[i] << " at t = " << m.time;
    }
    const size_t gone = size_t(std::count_if(left.begin(), left.end(), [&](const Left& l) { return l.t < m.time; }));
    const double present = double(fluid + gone) * vp, planned = hydrograph_volume(in, m.time);
    // What the engine says it fed is what is there plus what left, particle for particle.
    ASSERT_EQ(m.inflow.size(), 1u);
    EXPECT_NEAR(m.inflow[0], present, 1e-9) << "t = " << m.time;
    // Half a slab of the largest discharge plus half a particle, at any time.
    EXPECT_LE(std::abs(present - planned), 0.5 * 0.1 * tau + 0.5 * vp + 1e-12) << "t = " << m.time;
    if (m.time >= 0.6 - 1e-9) {
      worst_late = std::max(worst_late, std::abs(present - planned) / planned);
      ++checked;
    }
    std::printf("  t = %.2f s: %6.4f m2 fed (%zu in the scene, %zu left), hydrograph %6.4f m2\n", m.time, present, fluid, gone,
                planned);
  }
  std::printf("  from 0.6 s on, the fed volume is at most %.2f%% off the hydrograph; densities within %.2f%% of rest\n",
              100 * worst_late, 100 * worst_rho);
  EXPECT_GE(checked, 10u);
  EXPECT_LT(worst_late, 0.02);
  EXPECT_LT(worst_rho, 0.10);
  // All of it: the hydrograph's 0.12 m2, to the particle.
  EXPECT_EQ(fed_ids.size() + 0, size_t(std::lround(hydrograph_volume(in, 2.0) / vp)));
  for (const Left& l : left) EXPECT_EQ(fed_ids.count(l.id), 1u) << "id " << l.id << " left without being fed";
  ASSERT_FALSE(left.empty()) << "the flow should reach the floor's end by 2 s";
  // The volume products close the balance: what is there plus what left is what was fed.
  const post::Table t = post::volume_series(o.out_dir, {});
  auto col = [&](const char* n) { return size_t(std::find(t.columns.begin(), t.columns.end(), n) - t.columns.begin()); };
  ASSERT_LT(col("inflow_m3"), t.columns.size());
  for (const auto& row : t.rows) EXPECT_NEAR(row[col("fluid_m3")] + row[col("left_m3")], row[col("inflow_m3")], 1e-12) << "t = " << row[0];
  EXPECT_NEAR(t.rows.back()[col("left_m3")], double(left.size()) * vp, 1e-12);
  // The log and inflow.csv say so.
  EXPECT_TRUE(std::any_of(log.begin(), log.end(), [](const std::string& l) { return l.find("inflow: ") != std::string::npos; }));
  std::ifstream csv(fs::path(o.out_dir) / "inflow.csv");
  std::string head;
  std::getline(csv, head);
  EXPECT_EQ(head, "time_s,fed_m3,hydrograph_m3,fed_fluid_m3");
}

TEST_P(Inflow, RestartAcrossTheInflowFeedsTheSameParticles) {
  const SceneConfig s = fed_floor(0.5);
  RunOptions a;
  a.out_dir = test::fresh_run_dir("sekiryu_test_inflow_restart_a", device());
  a.device = device();
  ASSERT_TRUE(run_scene(s, a, {}).ok);
  // The checkpoint at 0.4 s, on the rise: ten more slabs are fed and turn fluid after it.
  RunOptions b = a;
  b.out_dir = test::fresh_run_dir("sekiryu_test_inflow_restart_b", device());
  fs::create_directories(b.out_dir + "/snapshots");
  b.restart = b.out_dir + "/snapshots/snap_0004.h5";
  fs::copy_file(a.out_dir + "/snapshots/snap_0004.h5", b.restart);
  const RunResult rb = run_scene(s, b, {});
  ASSERT_TRUE(rb.ok) << rb.error;
  SnapshotMeta ma, mb;
  const ParticleSet ea = read_snapshot(test::snapshot_files(a.out_dir).back(), &ma), eb = read_snapshot(test::snapshot_files(b.out_dir).back(), &mb);
  ASSERT_EQ(ea.size(), eb.size());
  EXPECT_EQ(ma.inflow, mb.inflow);
  double worst = 0;
  for (size_t i = 0; i < ea.size(); ++i) {
    ASSERT_EQ(ea.id[i], eb.id[i]);
    ASSERT_EQ(ea.kind[i], eb.kind[i]) << "id " << ea.id[i];
    worst = std::max(worst, std::sqrt(norm2(ea.pos[i] - eb.pos[i])));
  }
  std::printf("  %zu particles at 0.5 s; largest distance between the continued and uninterrupted runs: %.3e m\n", ea.size(), worst);
  EXPECT_LT(worst, 1e-3 * s.dp);
}

TEST(InflowPlan, AnInletOffTheTerrainOrOutsideTheDomainIsRefused) {
  SceneConfig s = fed_floor(1.0);
  s.inlets[0].from = s.inlets[0].to = {1.25, 0, 0};  // beyond the floor's end
  s.inlets[0].line = "fed_floor.yaml:30";
  try {
    make_engine(s, build_particles(s), Device::cpu);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("fed_floor.yaml:30: inlets[0] 'upstream'"), std::string::npos) << m;
    EXPECT_NE(m.find("no terrain under the section"), std::string::npos) << m;
  }
  s = fed_floor(1.0);
  s.inlets[0].from = s.inlets[0].to = {-0.38, 0, 0};  // its buffer (4 slabs upstream) would start outside the domain
  s.domain.min->x = -0.45;
  try {
    make_engine(s, build_particles(s), Device::cpu);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("outside the domain"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sekiryu
