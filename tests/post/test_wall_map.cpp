// Wall pressure maps (gauges.h wall_pressure_map, GaugeOutput::wall_maps) on the settled 2-D
// hydrostatic tank of tests/unit/test_gauges.cpp (dp 0.015, 0.3 m of water, 3 wall layers):
// the peak pressure on the left wall at depth d against rho g d.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "post/synthetic.h"
#include "sekiryu/post/gauges.h"
#include "sekiryu/sim/engine.h"
#include "sekiryu/sim/snapshot_io.h"
#include "support/sim_helpers.h"

namespace sekiryu::post {
namespace {

struct Tank {
  SceneConfig scene;
  ParticleSet p;
  SnapshotMeta meta;
  GaugeEos eos;
  double surface = 0;  // m, top fluid particle + dp/2 near the centre
};

const Tank& settled_tank() {
  static const Tank t = [] {
    Tank r;
    r.scene = test::hydrostatic_tank_scene(IntegratorKind::symplectic);
    auto e = make_engine(r.scene, build_particles(r.scene), Device::cpu);
    const long steps = test::quick() ? 4000 : 20000;  // as tests/unit/test_gauges.cpp
    const auto t0 = std::chrono::steady_clock::now();
    for (long k = 0; k < steps; ++k) e->step();
    e->download(r.p);
    r.meta = e->meta();
    r.eos = GaugeEos(e->derived().c0, r.scene.eos.gamma);
    double top = -1e9;
    for (size_t i = 0; i < r.p.size(); ++i)
      if (r.p.kind[i] == uint8_t(Kind::fluid) && std::abs(r.p.pos[i].x - 0.3) < 0.1) top = std::max(top, r.p.pos[i].z);
    r.surface = top + 0.5 * r.scene.dp;
    std::printf("  tank settled: %ld steps to t = %.3f s in %.1f s\n", steps, e->time(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return r;
  }();
  return t;
}

std::vector<std::vector<double>> read_csv(const fs::path& f, std::string* header) {
  std::ifstream in(f);
  std::getline(in, *header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

TEST(WallPressureMap, SettledTankWallReadsRhoGd) {
  const Tank& t = settled_tank();
  const double dp = t.scene.dp, rho_g = t.scene.eos.rho0 * 9.81;
  // The left wall, all 3 layers, the corner particle (z = 0) left out.
  const WallForceGauge g{"left", {-2.5 * dp, -1, 0.5 * dp}, {0.5 * dp, 1, 1.0}, {-1, 0, 0}};
  const std::vector<WallPatch> map = wall_pressure_map(g, t.p, t.meta, t.eos);
  ASSERT_EQ(map.size(), 30u);  // z = dp .. 0.45 m
  for (const WallPatch& w : map) {
    EXPECT_EQ(w.particles, 3);
    EXPECT_NEAR(w.face.x, 0.5 * dp, 1e-9);  // on the wall surface, dp/2 in front of the first layer
  }
  // The peak over two snapshots: the settled state, then the same with zero pressure.
  TempDir tmp("wallmap");
  fs::create_directories(tmp.path / "run/snapshots");
  write_snapshot((tmp.path / "run/snapshots/snap_0000.h5").string(), t.p, t.meta);
  ParticleSet calm = t.p;
  for (auto& r : calm.rho) r = float(t.scene.eos.rho0);
  SnapshotMeta m1 = t.meta;
  m1.time += 0.5;
  write_snapshot((tmp.path / "run/snapshots/snap_0001.h5").string(), calm, m1);
  GaugeSet set;
  set.walls.push_back(g);
  const fs::path out = tmp.path / "out";
  GaugeOutput o;
  o.h5 = true;
  o.wall_maps = true;
  const auto files = write_gauges((tmp.path / "run").string(), out.string(), set, t.eos, o);
  ASSERT_EQ(files.size(), 4u);  // series csv, map csv, map vtp, h5
  {
    std::ifstream vtp(out / "gauges_left_pressure_map.vtp", std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(vtp)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("NumberOfPoints=\"30\" NumberOfVerts=\"30\""), std::string::npos);
    EXPECT_NE(text.find("Name=\"peak_pressure_Pa\""), std::string::npos);
    // 4 Float32 fields, Float64 points, 2 Int64 arrays, each with an 8-byte length.
    EXPECT_NE(text.find("offset=\"" + std::to_string(4 * (8 + 30 * 4) + (8 + 30 * 24) + (8 + 30 * 8)) + "\""), std::string::npos);
  }
  std::string header;
  const auto rows = read_csv(out / "gauges_left_pressure_map.csv", &header);
  EXPECT_EQ(header, "i,j,x_m,y_m,z_m,peak_pressure_Pa,peak_time_s,peak_pair_pressure_Pa,pair_peak_time_s,particles");
  ASSERT_EQ(rows.size(), 30u);
  // Below the free surface, away from the surface and the bed by 2h (the kernel's reach).
  double worst = 0, worst_pair = 0, mean = 0, mean_pair = 0;
  int n = 0;
  for (const auto& r : rows) {
    const double d = t.surface - r[4];
    if (d < 0.05 || d > 0.25) continue;
    const double exact = rho_g * d, e = (r[5] - exact) / exact, ep = (r[7] - exact) / exact;
    std::printf("  z %.4f m, d %.4f m: peak %.1f Pa (%+.2f%%), pair %.1f Pa (%+.2f%%), rho g d %.1f Pa\n", r[4], d,
                r[5], 100 * e, r[7], 100 * ep, exact);
    worst = std::max(worst, std::abs(e));
    worst_pair = std::max(worst_pair, std::abs(ep));
    mean += e;
    mean_pair += ep;
    ++n;
    EXPECT_NEAR(r[6], t.meta.time, 1e-6);  // the settled snapshot, not the calm one
    EXPECT_NEAR(r[8], t.meta.time, 1e-6);
  }
  mean /= n;
  mean_pair /= n;
  std::printf("  %d patches with d in 0.05 .. 0.25 m: interpolated pressure mean %+.2f%% worst %.2f%%; "
              "pair pressure mean %+.2f%% worst %.2f%%\n", n, 100 * mean, 100 * worst, 100 * mean_pair, 100 * worst_pair);
  ASSERT_GE(n, 12);
  // The quick (sanitizer) run stops at 4000 steps, before the tank has settled: there the
  // pressures still read 4-9% low (measured worst 5.3% / 8.6%), so it checks 10%.
  const double tol = test::quick() ? 0.10 : 0.03;
  EXPECT_LT(worst, tol);
  EXPECT_LT(worst_pair, tol);
  // Summed over the face, the pair pressures give the gauge's pair force.
  double sum = 0;
  for (const auto& r : rows) sum += r[7] * dp;
  const WallReading wr = evaluate(g, t.p, t.meta, t.eos);
  EXPECT_NEAR(sum, wr.pair_force, 1e-6 * std::abs(wr.pair_force));
}

}  // namespace
}  // namespace sekiryu::post
