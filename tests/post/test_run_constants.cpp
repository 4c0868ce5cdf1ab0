// Products on scenes with more than one material, and runs that travel without their scene:
// the gauges use each particle's material mass and EOS (as the solver's momentum equation
// does), and a snapshot's run constants (SnapshotMeta::run) replace the scene file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "post/synthetic.h"
#include "sekiryu/post/eos.h"
#include "sekiryu/post/export.h"
#include "sekiryu/post/gauges.h"
#include "sekiryu/sim/engine.h"
#include "sekiryu/sim/scene.h"
#include "sekiryu/sim/snapshot_io.h"
#include "sph/eos.h"

namespace sekiryu::post {
namespace {

constexpr double kG = 9.81, kC0 = 20.0, kSceneRho0 = 1000.0;

// A 2-D column of a fluid of density rho_f at rest, 40 rows deep (dp 0.01 m) and 30 wide, against
// a left wall of 3 layers that goes on under the floor. Densities are hydrostatic through each
// side's EOS: the fluid's own rho0 = rho_f, the walls' the scene's rho0 (as the solver has them),
// both at the pressure rho_f g (surface - z) of their height.
struct Column {
  static constexpr double dp = 0.01;
  static constexpr int rows = 40, cols = 30, layers = 3;
  ParticleSet p;
  SnapshotMeta m;
  GaugeEos eos;
  double rho_f, surface = (rows + 0.5) * dp, depth = rows * dp;
  explicit Column(double rho) : rho_f(rho) {
    const auto fluid_eos = sph::TaitT<double>::make(rho_f, kC0, 7);
    const auto wall_eos = sph::TaitT<double>::make(kSceneRho0, kC0, 7);
    auto put = [&](double x, double z, Kind k) {
      add(p, {x, 0, z}, k);
      const double pr = std::max(0.0, rho_f * kG * (surface - z));
      p.rho.back() = float(k == Kind::fluid ? fluid_eos.density(pr) : wall_eos.density(pr));
    };
    for (int l = 0; l < layers; ++l)
      for (int k = -layers + 1; k <= rows + 4; ++k) put(-l * dp, k * dp, Kind::boundary_fixed);  // the wall
    for (int l = 0; l < layers; ++l)
      for (int i = 1; i <= cols + 3; ++i) put(i * dp, -l * dp, Kind::boundary_fixed);  // the floor
    for (int k = 1; k <= rows; ++k)
      for (int i = 1; i <= cols; ++i) put(i * dp, k * dp, Kind::fluid);
    m = meta_for(dp, 0);
    m.dimension = 2;
    m.h = std::sqrt(2.0) * dp;
    m.rho0 = kSceneRho0;
    m.mass = kSceneRho0 * dp * dp;
    eos.c0 = kC0;
    eos.gamma = 7;
    eos.gravity = kG;
    if (rho_f != kSceneRho0) {  // a material other than the scene's eos.rho0
      eos.material_rho0 = {rho_f};
      eos.pore_ratio = {0.0};
    }
  }
  // Every wall particle (all 3 layers, down under the floor), normal into the wall.
  WallForceGauge wall() const {
    return {"left", {-(layers - 0.5) * dp, -1, -(layers - 0.5) * dp}, {0.5 * dp, 1, 1.0}, {-1, 0, 0}};
  }
};

// Reference: the hydrostatic force rho_f g H^2 / 2 per metre on the wall. The SPH pair force of
// two particle half-spaces at one uniform pressure p is p per area (the kernel's first moment
// across the interface), so the pair sum reads the integral of p over the wetted height up to
// the lattice's discretisation error, O(dp / H) = 2.5% here at most.
TEST(WallForceGauge, PairForceIsHydrostaticForEitherMaterialDensity) {
  double force[2] = {0, 0};
  const double rho[2] = {1000.0, 2000.0};
  for (int c = 0; c < 2; ++c) {
    const Column col(rho[c]);
    const WallReading r = evaluate(col.wall(), col.p, col.m, col.eos);
    const double exact = 0.5 * rho[c] * kG * col.depth * col.depth;
    std::printf("  rho_f %.0f kg/m3 (scene rho0 %.0f): pair force %.3f N/m, rho g H^2/2 %.3f N/m, error %+.2f%%\n",
                rho[c], kSceneRho0, r.pair_force, exact, 100 * (r.pair_force - exact) / exact);
    EXPECT_NEAR(r.pair_force, exact, 0.03 * exact);
    force[c] = r.pair_force;
  }
  // Twice the density, twice the force: the gauge reads the fluid with its own mass and rho0.
  // Within 2%: the wall's volume m_b / rho_b shrinks with the doubled pressure through the
  // scene's EOS (rho_b up to 1.8% above rho0 at the floor for 2000 kg/m3, against 0.9%).
  EXPECT_NEAR(force[1] / force[0], 2.0, 0.02);
}

// A stream of a material twice as dense as the scene's rho0: the discharge is a volume per
// second, depth x width x speed = 0.3 x 0.5 x 2 = 0.3 m3/s, whatever the density; the mass flux
// is rho_f times that.
TEST(SectionGauge, DischargeOfADenseMaterialIsItsVolume) {
  constexpr double dp = 0.05, rho_f = 2000;
  ParticleSet p;
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 20; ++i) {
        add(p, {(i + 0.5) * dp, (j + 0.5) * dp, (k + 0.5) * dp}, Kind::fluid, {2, 0, 0});
        p.rho.back() = float(rho_f);
      }
  const SnapshotMeta m = meta_for(dp, 0);
  GaugeEos eos(kC0);
  eos.material_rho0 = {rho_f};
  eos.pore_ratio = {0.0};
  SectionGauge g;
  g.name = "xs";
  g.point = {0.5125, 0, 0};
  const SectionReading r = evaluate(g, p, m, nullptr, 0, &eos);
  EXPECT_NEAR(r.flux, 0.3, 1e-9);
  EXPECT_NEAR(r.mass_flux, rho_f * 0.3, 1e-6);
}

// A run folder with a 3-D scene (dp 0.05, c0 20, a fixed domain) whose other keys are `more`.
struct RunFolder {
  TempDir tmp;
  fs::path dir = tmp.path / "run";
  std::string scene_path = (dir / "scene.yaml").string();
  std::string text;
  SceneConfig scene;
  RunFolder(const std::string& name, const std::string& more)
      : tmp(name),
        text("dimension: 3\ndp: 0.05\ntime: {end: 1}\nparticles: snapshots/snap_0000.h5\n"
             "eos: {c0: 20}\ndomain: {min: [-0.5, -0.5, -0.5], max: [2.5, 1, 1]}\n" + more) {
    fs::create_directories(dir / "snapshots");
    std::ofstream(scene_path) << text;
    scene = parse_scene(text, scene_path);
  }
  // Snapshot k at time t with the run constants of the scene.
  void write(int k, double t, const ParticleSet& p) const {
    SnapshotMeta m = meta_for(0.05, t, scene_path);
    m.run = run_constants(scene, derive(scene, p));
    write_snapshot((dir / ("snapshots/snap_000" + std::to_string(k) + ".h5")).string(), p, m);
  }
};

std::string read_file(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A run folder whose scene file is gone (copied to another machine): its snapshots' run
// constants give the products the gauges, c0 and materials. The section reads the exact
// discharge, and the series equal those exported while the scene was still there.
TEST(RunConstants, ARunFolderExportsItsGaugesWithoutItsScene) {
  const RunFolder run("constants", "materials:\n  - {name: mud, rho0: 2000}\n"
                                   "gauges:\n  - {name: xs, type: section, point: [0.5125, 0, 0], normal: [1, 0, 0]}\n");
  auto stream = [](double shift) {
    ParticleSet p;
    for (int k = 0; k < 6; ++k)
      for (int j = 0; j < 10; ++j)
        for (int i = 0; i < 20; ++i) {
          add(p, {(i + 0.5) * 0.05 + shift, (j + 0.5) * 0.05, (k + 0.5) * 0.05}, Kind::fluid, {2, 0, 0});
          p.rho.back() = 2000.0f;
        }
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 40; ++i) add(p, {(i + 0.5) * 0.05, (j + 0.5) * 0.05, -0.025}, Kind::boundary_fixed);
    return p;
  };
  run.write(0, 0, stream(0));
  run.write(1, 0.075, stream(0.15));
  write_scene_gauges(run.dir.string(), (run.tmp.path / "with").string());
  fs::remove(run.scene_path);
  write_scene_gauges(run.dir.string(), (run.tmp.path / "without").string());
  const std::string with = read_file(run.tmp.path / "with/gauges_xs.csv"),
                    without = read_file(run.tmp.path / "without/gauges_xs.csv");
  EXPECT_EQ(with, without);
  // time, flux, crossing, mass flux, in slab, crossed: 0.3 m3/s of mud at 2000 kg/m3.
  EXPECT_NE(without.find("\n0.075,0.3,0.3,600,60,180\n"), std::string::npos) << without;

  SnapshotMeta m;
  read_snapshot((run.dir / "snapshots/snap_0001.h5").string(), &m);
  ASSERT_TRUE(m.run.present);
  EXPECT_EQ(m.run.scene_text, run.text);
  EXPECT_DOUBLE_EQ(m.run.c0, 20.0);
  ASSERT_EQ(m.run.materials.size(), 1u);
  EXPECT_EQ(m.run.materials[0].name, "mud");
  EXPECT_EQ(m.run.materials[0].law, "newtonian");
  EXPECT_DOUBLE_EQ(m.run.materials[0].mass, 2000 * 0.05 * 0.05 * 0.05);
}

// The whole export of a georeferenced two-material run, with its scene file and after it is gone:
// byte-identical products, in the scene's CRS, with max-pressure (c0) and the erodible flags.
TEST(RunConstants, AMovedRunFolderExportsTheSameProducts) {
  const RunFolder run("moved", "georef: {crs: 'EPSG:32633', geotransform: [0, 0.05, 0, 0.5, 0, -0.05]}\n"
                               "materials:\n  - {name: mud, rho0: 2000}\n"
                               "  - {name: bed, rho0: 1900, rheology: bingham, tau_y: 100, erodible: true}\n");
  ParticleSet p;
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 20; ++i) add(p, {(i + 0.5) * 0.05, (j + 0.5) * 0.05, (k + 0.5) * 0.05}, Kind::fluid, {1, 0, 0});
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 40; ++i) add(p, {(i + 0.5) * 0.05, (j + 0.5) * 0.05, -0.025}, Kind::boundary_fixed);
  make_hydrostatic(p, [](double, double) { return 0.3; }, 20, 2000);
  run.write(0, 0, p);
  run.write(1, 0.1, p);
  auto exported = [&](const std::string& out) {
    ExportOptions o;
    o.what = {"deposit,max-pressure,volumes"};
    o.out_dir = (run.tmp.path / out).string();
    return export_run(run.dir.string(), o);
  };
  const ExportResult with = exported("with");
  fs::remove(run.scene_path);
  const ExportResult without = exported("without");
  ASSERT_EQ(with.files.size(), without.files.size());
  EXPECT_TRUE(without.warnings.empty()) << without.warnings.front();
  EXPECT_DOUBLE_EQ(without.grid.geotransform[3], 0.5);  // on the scene's DTM grid
  for (const char* f : {"deposit.tif", "max_pressure.tif", "volumes.csv"}) {
    const std::string a = read_file(run.tmp.path / "with" / f), b = read_file(run.tmp.path / "without" / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, b) << f;
  }
  EXPECT_NE(read_file(run.tmp.path / "without/volumes.csv").find("fluid_mud_m3"), std::string::npos);
}

}  // namespace
}  // namespace sekiryu::post
