// The run stops with a message that names the particle, where and why, and keeps the last
// good snapshot: a particle leaving the domain, a collapsing dt, a NaN.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sekiryu/sim/run.h"
#include "sekiryu/sim/snapshot_io.h"
#include "cases/rheology_cases.h"
#include "support/sim_helpers.h"

namespace sekiryu {
namespace {

SceneConfig falling_block() {
  SceneConfig s;
  s.file = "falling.yaml";
  s.name = "falling";
  s.dimension = 2;
  s.dp = 0.02;
  s.t_end = 2.0;
  s.output.every = 0.02;
  s.eos.c0 = 20;
  FluidBox f;
  f.min = {0, 0, 0.2};
  f.max = {0.1, 0, 0.3};
  s.fluid.push_back(f);
  s.domain.min = Vec3d{-0.1, 0, 0.0};
  s.domain.max = Vec3d{0.2, 0, 0.4};
  return s;
}

std::string fresh_dir(const char* name) {
  const auto d = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(d);
  return d.string();
}

// The options of run a continued from a checkpoint in a fresh folder `name`: place(path) puts
// the checkpoint at path, the series' first snapshot there.
template <class F>
RunOptions restart_options(const RunOptions& a, const char* name, const F& place) {
  RunOptions b = a;
  b.out_dir = fresh_dir(name);
  std::filesystem::create_directories(b.out_dir + "/snapshots");
  b.restart = b.out_dir + "/snapshots/snap_0001.h5";
  place(b.restart);
  return b;
}

// Extrapolated walls must be as deep as the kernel support (one layer let sand through the 3-D
// tank's floor): a thinner surface box is refused before the run, naming the box, its layers and
// the count it needs (2 at h = sqrt(2) dp in 2-D, 3 at h = 2 dp); DBC walls keep one layer.
TEST(RunErrors, ThinExtrapolatedWallIsRefusedNamingTheBox) {
  SceneConfig s = falling_block();
  BoundaryBox floor;
  floor.min = {-0.06, 0, 0.02};
  floor.max = {0.16, 0, 0.1};
  floor.line = "falling.yaml:12";
  s.boundaries.push_back(floor);
  const ParticleSet p = build_particles(s);
  EXPECT_NO_THROW(make_engine(s, p, Device::cpu));  // DBC
  s.walls.pressure = WallPressure::extrapolated;
  try {
    make_engine(s, p, Device::cpu);
    ADD_FAILURE() << "a one-layer extrapolated wall was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("falling.yaml:12: boundaries[0].layers = 1"), std::string::npos) << m;
    EXPECT_NE(m.find("at least 2 layers"), std::string::npos) << m;
  }
  s.boundaries[0].layers = 2;
  EXPECT_NO_THROW(make_engine(s, p, Device::cpu));
  s.kernel.h_over_dp = 2.0;
  EXPECT_THROW(make_engine(s, p, Device::cpu), InputError);
  s.boundaries[0].layers = 3;
  EXPECT_NO_THROW(make_engine(s, p, Device::cpu));
}

// A dp typo that makes ~10^12 lattice points is refused from the boxes' extents at once (it
// used to count the points one by one, for hours, before any limit), naming the scene file,
// dp, the count and its memory; run_scene's max_particles refuses a scene just over it.
TEST(RunErrors, ParticleCountOverTheLimitIsRefusedBeforeCounting) {
  SceneConfig s = falling_block();
  s.dp = 1e-7;  // 0.1 m x 0.1 m: 10^12 points
  s.fluid[0].line = "falling.yaml:7";
  const auto t0 = std::chrono::steady_clock::now();
  try {
    build_particles(s);
    ADD_FAILURE() << "10^12 particles were accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("falling.yaml: dp = 1e-07 m gives 1e+12 particles", 0), 0u) << m;
    EXPECT_NE(m.find("(fluid[0] at falling.yaml:7 holds the most, 1e+12)"), std::string::npos) << m;
    EXPECT_NE(m.find("GiB at 150 bytes/particle"), std::string::npos) << m;
    EXPECT_NE(m.find("limit of 50000000"), std::string::npos) << m;
    EXPECT_NE(m.find("--max-particles"), std::string::npos) << m;
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  // A hollow tank counts its walls, not its inside: 1 m x 1 m at dp 1 mm, 4 faces of 3 layers.
  SceneConfig tank = falling_block();
  tank.dp = 1e-3;
  tank.fluid[0].min = {0.5, 0, 0.5};
  tank.fluid[0].max = {0.501, 0, 0.501};
  BoundaryBox walls;
  walls.min = {0, 0, 0};
  walls.max = {1, 0, 1};
  walls.layers = 3;
  tank.boundaries.push_back(walls);
  EXPECT_EQ(build_particles(tank, 13'000).size(), 4u + 1005u * 1005u - 999u * 999u);
  EXPECT_THROW(build_particles(tank, 12'000), InputError);

  RunOptions opt;
  opt.out_dir = fresh_dir("sekiryu_test_max_particles");
  opt.device = Device::cpu;
  opt.max_particles = build_particles(falling_block()).size() - 1;
  EXPECT_THROW(run_scene(falling_block(), opt, {}), InputError);
  EXPECT_FALSE(std::filesystem::exists(opt.out_dir)) << "a refused scene left its output folder";
}

// An output.every typo (1e-12 s, or a denormal 1e-320 s) is refused before the run with the
// snapshot count it implies (the run used to loop for ever stepping the next output time past
// the current one), and writes nothing; the next output time comes without such a loop.
TEST(RunErrors, SnapshotCountOverTheLimitIsRefusedBeforeTheRun) {
  for (const double every : {1e-12, 1e-320}) {
    SceneConfig s = falling_block();
    s.output.every = every;
    RunOptions opt;
    opt.out_dir = fresh_dir("sekiryu_test_every");
    opt.device = Device::cpu;
    try {
      run_scene(s, opt, {});
      ADD_FAILURE() << "output.every = " << every << " was accepted";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind("falling.yaml: output.every = ", 0), 0u) << m;
      EXPECT_NE(m.find(every == 1e-12 ? "1e-12 s writes 2e+12 snapshots to t = 2 s" : "writes inf snapshots"),
                std::string::npos) << m;
      EXPECT_NE(m.find("the limit of 100000"), std::string::npos) << m;
    }
    EXPECT_FALSE(std::filesystem::exists(opt.out_dir));
  }
  EXPECT_DOUBLE_EQ(next_output_time(0, 0.25), 0.25);
  EXPECT_DOUBLE_EQ(next_output_time(0.25, 0.25), 0.5);
  EXPECT_DOUBLE_EQ(next_output_time(0.3, 0.25), 0.5);
  EXPECT_DOUBLE_EQ(next_output_time(0.5 * (1 - 1e-13), 0.25), 0.75);  // within the tolerance: that one is due
  const double late = next_output_time(1e6, 1e-300);  // 10^306 outputs before it: no stepping through them
  EXPECT_GT(late, 1e6);
  EXPECT_LT(late, 1e6 * (1 + 1e-9));
}

// A run into a folder that holds a run's snapshots is refused (it used to overwrite the first
// snapshots and leave the old later ones, which export then read as one run), naming the
// folder and both ways on; overwrite replaces the run's outputs and keeps other files.
TEST(RunErrors, ExistingRunFolderIsRefusedUnlessOverwritten) {
  SceneConfig s = falling_block();
  s.t_end = 0.04;
  RunOptions opt;
  opt.out_dir = fresh_dir("sekiryu_test_existing");
  opt.device = Device::cpu;
  ASSERT_TRUE(run_scene(s, opt, {}).ok);
  const std::string snaps = opt.out_dir + "/snapshots/";
  ASSERT_TRUE(std::filesystem::exists(snaps + "snap_0002.h5"));
  std::ofstream(opt.out_dir + "/notes.txt") << "kept\n";
  s.t_end = 0.02;
  try {
    run_scene(s, opt, {});
    ADD_FAILURE() << "a second run into the folder was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(opt.out_dir + ": holds the snapshots of an earlier run", 0), 0u) << m;
    EXPECT_NE(m.find("--overwrite"), std::string::npos) << m;
    EXPECT_NE(m.find("--restart"), std::string::npos) << m;
  }
  EXPECT_TRUE(std::filesystem::exists(snaps + "snap_0002.h5")) << "the refused run touched the folder";
  RunOptions both = opt;
  both.overwrite = true;
  both.restart = snaps + "snap_0001.h5";
  EXPECT_THROW(run_scene(s, both, {}), InputError);
  RunOptions over = opt;
  over.overwrite = true;
  const RunResult r = run_scene(s, over, {});
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.snapshots, 2);
  EXPECT_TRUE(std::filesystem::exists(snaps + "snap_0001.h5"));
  EXPECT_FALSE(std::filesystem::exists(snaps + "snap_0002.h5")) << "a snapshot of the replaced run is left";
  EXPECT_TRUE(std::filesystem::exists(opt.out_dir + "/notes.txt"));
}

// A gauge outside the domain stops the run before its first step (the products would refuse it
// after hours of running), naming the gauge's line; one inside, at the domain's edge, is taken.
TEST(RunErrors, GaugeOutsideTheDomainIsRefusedBeforeTheRun) {
  const std::string gauges =
      "gauges:\n"
      "  - {name: edge, type: point, position: [0.2, 0.4]}\n"
      "  - {name: high, type: section, point: [0.05, 0.5], normal: [1, 0]}\n";
  const std::string text = "dimension: 2\ndp: 0.02\ntime: {end: 2}\neos: {c0: 20}\n"
                           "domain: {min: [-0.1, 0], max: [0.2, 0.4]}\n"
                           "fluid: [{min: [0, 0.2], max: [0.1, 0.3]}]\n" + gauges;
  const SceneConfig s = parse_scene(text, "gauged.yaml");
  ASSERT_EQ(s.gauges.size(), 2u);
  const ParticleSet p = build_particles(s);
  try {
    make_engine(s, p, Device::cpu);
    ADD_FAILURE() << "a section point above the domain was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("gauged.yaml:9: gauges[1] 'high': point [0.05, 0, 0.5] lies outside the domain"),
              std::string::npos) << m;
  }
  SceneConfig inside = s;
  inside.gauges.pop_back();
  EXPECT_NO_THROW(make_engine(inside, p, Device::cpu));
}

// The run log reports the viscosity cap's share of the moving yield-stress particles, and warns
// once when it governs the motion. A Bingham block in free fall has no shear at all, so its
// effective viscosity tau_y / gamma_dot exceeds any cap: every particle sits at the cap (100%).
// A Newtonian block has no cap to report.
TEST(RunLog, ViscosityCapShareIsReportedAndWarnedWhenItGoverns) {
  auto logged = [](RheologyKind law) {
    SceneConfig s = falling_block();
    s.t_end = 0.04;
    s.output.every = 0.02;
    s.output.vtk = false;
    Material m;
    m.name = "mud";
    m.rho0 = 2000;
    m.rheology = law;
    m.mu = 1;
    m.tau_y = law == RheologyKind::bingham ? 1e4 : 0;
    s.materials = {m};
    s.fluid[0].material = "mud";
    RunOptions o;
    o.out_dir = fresh_dir(law == RheologyKind::bingham ? "sekiryu_cap_bingham" : "sekiryu_cap_newtonian");
    o.device = Device::cpu;
    std::vector<std::string> lines;
    RunHooks h;
    h.log = [&](const std::string& l) { lines.push_back(l); };
    EXPECT_TRUE(run_scene(s, o, h).ok);
    return lines;
  };
  const std::vector<std::string> bingham = logged(RheologyKind::bingham);
  const auto count = [](const std::vector<std::string>& v, const std::string& needle) {
    return std::count_if(v.begin(), v.end(), [&](const std::string& l) { return l.find(needle) != std::string::npos; });
  };
  EXPECT_EQ(count(bingham, "36 of 36 moving yield-stress particles (100%) at the viscosity cap"), 2) << bingham.back();
  EXPECT_EQ(count(bingham, "warning: the viscosity cap governs the motion"), 1);
  EXPECT_EQ(count(bingham, "mud "), 1);  // the warning names the material and its cap
  const std::vector<std::string> newtonian = logged(RheologyKind::newtonian);
  EXPECT_EQ(count(newtonian, "viscosity cap"), 0);
}

// An erodible bed (phi 10) on a 30-degree slope with nothing on it fails by itself: the run log
// and entrainment.csv report it as bed failure, apart from entrainment, and warn once; with
// viscosity.implicit the log reports the solves at each snapshot.
TEST(RunLog, BedFailureIsLoggedApartFromEntrainmentWithTheImplicitSolves) {
  SceneConfig s = cases::slope_scene(30, 0.1, 10, cases::slope_bed(10));
  s.viscosity.implicit = true;
  s.t_end = 0.2;
  s.output.every = 0.1;
  s.output.vtk = false;
  RunOptions o;
  o.out_dir = fresh_dir("sekiryu_bed_failure_log");
  o.device = Device::cpu;
  std::vector<std::string> lines;
  RunHooks h;
  h.log = [&](const std::string& l) { lines.push_back(l); };
  ASSERT_TRUE(run_scene(s, o, h).ok);
  const auto count = [&](const std::string& needle) {
    return std::count_if(lines.begin(), lines.end(), [&](const std::string& l) { return l.find(needle) != std::string::npos; });
  };
  EXPECT_EQ(count("warning: bed failure: "), 1);
  EXPECT_EQ(count("implicit viscosity: "), 2);  // t = 0.1 and 0.2 s
  EXPECT_EQ(count(" 0 unconverged"), 2);
  std::ifstream csv(std::filesystem::path(o.out_dir) / "entrainment.csv");
  std::string header, row, last;
  std::getline(csv, header);
  while (std::getline(csv, row)) last = row;
  EXPECT_EQ(header, "time_s,held_bed,entrained,entrained_volume_m3,bed_failure,bed_failure_volume_m3");
  // The last row: 0.2 s, then held, entrained, volume, bed failure, volume; most of the 80 failed.
  std::vector<double> v;
  std::stringstream ss(last);
  for (std::string f; std::getline(ss, f, ',');) v.push_back(std::stod(f));
  ASSERT_EQ(v.size(), 6u) << last;
  EXPECT_GT(v[4], 40.0) << last;
  EXPECT_NEAR(v[5], v[4] * s.dp * s.dp, 1e-9) << last;
}

TEST(RunErrors, ParticleLeavingDomainStopsAndKeepsLastGoodSnapshot) {
  RunOptions opt;
  opt.out_dir = fresh_dir("sekiryu_test_leaving");
  opt.device = Device::cpu;
  const RunResult r = run_scene(falling_block(), opt, {});
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("left the domain"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("particle "), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("domain.min/max"), std::string::npos) << r.error;
  // Free fall from z = 0.2 to the domain floor takes sqrt(2 * 0.2 / g) = 0.2 s.
  EXPECT_NEAR(r.time, 0.2, 0.03);
  ASSERT_FALSE(r.last_snapshot.empty());
  SnapshotMeta m;
  const ParticleSet p = read_snapshot(r.last_snapshot, &m);
  EXPECT_LE(m.time, r.time);
  for (const Vec3d& x : p.pos) EXPECT_GE(x.z, 0.0);  // the kept state is a good one
}

TEST(RunErrors, CollapsingTimeStepStopsWithItsLimits) {
  SceneConfig s = falling_block();
  s.integrator.dt_min = 1.0;  // any real dt is below this
  RunOptions opt;
  opt.out_dir = fresh_dir("sekiryu_test_dt");
  opt.device = Device::cpu;
  const RunResult r = run_scene(s, opt, {});
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("time step collapsed"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("integrator.dt_min"), std::string::npos) << r.error;
}

TEST(RunErrors, NonFiniteStateIsReported) {
  SceneConfig s = falling_block();
  s.integrator.dt_fixed = 1e-4;
  ParticleSet p = build_particles(s);
  p.vel[3].x = std::numeric_limits<float>::quiet_NaN();
  auto e = make_engine(s, p, Device::cpu);
  try {
    e->step();
    e->step();
    FAIL() << "no error";
  } catch (const SimulationError& err) {
    EXPECT_NE(std::string(err.what()).find("non-finite"), std::string::npos) << err.what();
    EXPECT_NE(std::string(err.what()).find("particle 3"), std::string::npos) << err.what();
  }
}

}  // namespace
}  // namespace sekiryu

namespace sekiryu {
namespace {

// A run continued from a checkpoint reaches the same state as the uninterrupted run.
TEST(RunRestart, ContinuesFromCheckpointToTheSameState) {
  SceneConfig s = falling_block();
  s.t_end = 0.1;
  s.output.every = 0.05;
  BoundaryBox floor;
  floor.min = {-0.06, 0, 0.02};
  floor.max = {0.16, 0, 0.1};
  floor.faces.zmax = false;
  floor.layers = 2;
  s.boundaries.push_back(floor);
  RunOptions a;
  a.out_dir = fresh_dir("sekiryu_test_restart_a");
  a.device = Device::cpu;
  const RunResult ra = run_scene(s, a, {});
  ASSERT_TRUE(ra.ok) << ra.error;
  const std::string mid = a.out_dir + "/snapshots/snap_0001.h5";
  const RunOptions b = restart_options(a, "sekiryu_test_restart_b",
                                       [&](const std::string& to) { std::filesystem::copy_file(mid, to); });
  RunHooks hooks;
  double start = -1;
  hooks.on_start = [&](const SnapshotMeta& m) { start = m.time; };
  const RunResult rb = run_scene(s, b, hooks);
  ASSERT_TRUE(rb.ok) << rb.error;
  SnapshotMeta mid_meta;
  read_snapshot(mid, &mid_meta);
  EXPECT_EQ(start, mid_meta.time) << "on_start is given the checkpoint (the VTK series is kept up to it)";
  SnapshotMeta ma, mb;
  const ParticleSet pa = read_snapshot(a.out_dir + "/snapshots/snap_0002.h5", &ma);
  const ParticleSet pb = read_snapshot(b.out_dir + "/snapshots/snap_0002.h5", &mb);
  EXPECT_EQ(ma.step, mb.step);
  EXPECT_NEAR(ma.time, mb.time, 1e-12);
  double worst = 0;
  for (size_t i = 0; i < pa.size(); ++i) worst = std::max(worst, std::sqrt(norm2(pa.pos[i] - pb.pos[i])));
  std::printf("  largest distance between the continued and uninterrupted runs: %.3e m\n", worst);
  EXPECT_LT(worst, 1e-3 * s.dp);
  // A snapshot of another scene is refused, naming the file.
  SceneConfig other = s;
  other.name = "other";
  RunOptions c = b;
  c.out_dir = fresh_dir("sekiryu_test_restart_c");
  try {
    run_scene(other, c, {});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("snap_0001.h5"), std::string::npos) << e.what();
  }
}

// The elastoplastic deviatoric stress is state the particles do not show: a run continued from
// a checkpoint must carry it on (snapshot dataset 'stress') to reach the uninterrupted run's
// state. The same checkpoint with its stress dropped is the control: it must land far off.
TEST(RunRestart, ElastoplasticStressCarriesOver) {
  const double dp = 0.01, H0 = 0.1;
  SceneConfig s;
  s.file = "sand.yaml";
  s.name = "sand";
  s.dimension = 2;
  s.dp = dp;
  s.t_end = 0.1;
  s.output.every = 0.05;
  s.eos.c0 = 20 * std::sqrt(9.81 * H0);
  s.viscosity.kind = ViscosityKind::artificial;
  s.viscosity.alpha = 0.1;
  s.walls.pressure = WallPressure::extrapolated;
  Material m;
  m.name = "sand";
  m.rho0 = 2600;
  m.rheology = RheologyKind::elastoplastic;
  m.yield = YieldKind::mohr_coulomb;
  m.phi = 30;
  s.materials.push_back(m);
  FluidBox f;  // a column against the wall at x = 0, released at t = 0
  f.min = {dp, 0, dp};
  f.max = {0.05, 0, H0};
  s.fluid.push_back(f);
  test::add_floor_and_wall(s, dp, 0.3, 1.5 * H0);
  s.domain.min = Vec3d{-4 * dp, 0, -4 * dp};
  s.domain.max = Vec3d{0.34, 0, 2 * H0};

  RunOptions a;
  a.out_dir = fresh_dir("sekiryu_test_ep_restart_a");
  a.device = Device::cpu;
  const RunResult ra = run_scene(s, a, {});
  ASSERT_TRUE(ra.ok) << ra.error;
  const std::string mid = a.out_dir + "/snapshots/snap_0001.h5";
  SnapshotMeta mm;
  ParticleSet checkpoint = read_snapshot(mid, &mm);
  ASSERT_EQ(checkpoint.stress.size(), checkpoint.size());
  double smax = 0;
  for (const DeviatoricStress& t : checkpoint.stress) smax = std::max({smax, std::abs(double(t.xx)), std::abs(double(t.xz))});
  EXPECT_GT(smax, 100.0) << "the column carries its weight (rho0 g H0 = 2.6 kPa) partly as deviatoric stress";

  auto continued = [&](const char* name, const ParticleSet& from) {
    const RunOptions b = restart_options(a, name, [&](const std::string& to) { write_snapshot(to, from, mm); });
    const RunResult rb = run_scene(s, b, {});
    EXPECT_TRUE(rb.ok) << rb.error;
    return read_snapshot(b.out_dir + "/snapshots/snap_0002.h5", nullptr);
  };
  const ParticleSet end = read_snapshot(a.out_dir + "/snapshots/snap_0002.h5", nullptr);
  auto worst = [&](const ParticleSet& p) {
    double w = 0;
    for (size_t i = 0; i < p.size(); ++i) w = std::max(w, std::sqrt(norm2(p.pos[i] - end.pos[i])));
    return w;
  };
  const double with = worst(continued("sekiryu_test_ep_restart_b", checkpoint));
  ParticleSet unstressed = checkpoint;
  unstressed.stress.clear();
  const double without = worst(continued("sekiryu_test_ep_restart_c", unstressed));
  std::printf("  largest distance from the uninterrupted run at %.2f s: stress carried %.3e m, dropped %.3e m (dp %.2f)\n",
              s.t_end, with, without, dp);
  EXPECT_LT(with, 1e-4 * dp);
  EXPECT_GT(without, 1e-3 * dp);  // ten times the tolerance: the column relaxes elastically
}

}  // namespace
}  // namespace sekiryu
