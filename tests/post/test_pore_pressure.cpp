// Pore pressure at point gauges (gauges.h PointReading::pore_pressure): the saturated-mixture
// estimate of thesis 3.16, p_w = p rho_w / rho_sat, on a synthetic bed at rest. A 0.5 m bed of
// held particles (rho_sat = 2000 kg/m3) with hydrostatic densities, p = rho_sat g (0.5 - z):
// the saturated half (rho_w = 1000) reads p_w = rho_w g d, the dry half 0, both p = rho_sat g d.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "post/synthetic.h"
#include "sekiryu/post/gauges.h"
#include "sekiryu/sim/scene.h"
#include "sekiryu/sim/snapshot_io.h"

namespace sekiryu::post {
namespace {

constexpr double kDp = 0.05, kBed = 0.5, kRhoSat = 2000, kRhoW = 1000, kC0 = 20, kG = 9.81;

// The plane of synthetic.h without fluid; held bed particles over x in [0.5, 2.5), y in
// [0.5, 1.5), z in [0, 0.5): material 1 (saturated) for x < 1.5, material 2 (dry) beyond.
ParticleSet saturated_bed() {
  Plane pl;
  ParticleSet p = pl.make(false);
  for (int k = 0; k < int(std::lround(kBed / kDp)); ++k)
    for (int j = 10; j < 30; ++j)
      for (int i = 10; i < 50; ++i) {
        const double x = (i + 0.5) * kDp;
        add(p, {x, (j + 0.5) * kDp, (k + 0.5) * kDp}, Kind::bed, {0, 0, 0}, uint8_t(x < 1.5 ? 1 : 2));
      }
  // Hydrostatic densities of the bed's own Tait EOS (rho0 = rho_sat).
  const double b = kRhoSat * kC0 * kC0 / 7;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == uint8_t(Kind::bed))
      p.rho[i] = float(kRhoSat * std::pow(1 + kRhoSat * kG * (kBed - p.pos[i].z) / b, 1.0 / 7));
  return p;
}

TEST(PorePressure, SaturatedBedReadsRhoWaterGd) {
  TempDir tmp("pore");
  const fs::path run = tmp.path / "run";
  fs::create_directories(run / "snapshots");
  const std::string scene = (run / "scene.yaml").string();
  std::ofstream(scene) << "dimension: 3\ndp: 0.05\ntime: {end: 1}\nparticles: snapshots/snap_0000.h5\n"
                          "eos: {c0: 20}\n"
                          "materials:\n"
                          "  - {name: water}\n"
                          "  - {name: wet, rho0: 2000, rheology: bingham, tau_y: 100, erodible: true, saturated: true, pore_fluid_rho0: 1000}\n"
                          "  - {name: dry, rho0: 2000, rheology: bingham, tau_y: 100, erodible: true}\n"
                          "gauges:\n"
                          "  - {name: wet, type: point, position: [1.0, 1.0, 0.25]}\n"
                          "  - {name: dry, type: point, position: [2.0, 1.0, 0.25]}\n";
  const ParticleSet p = saturated_bed();
  write_snapshot((run / "snapshots/snap_0000.h5").string(), p, meta_for(kDp, 0, scene));

  const GaugeEos eos = eos_from_scene(load_scene(scene), p);
  ASSERT_EQ(eos.pore_ratio.size(), 3u);
  EXPECT_DOUBLE_EQ(eos.pore_ratio[1], kRhoW / kRhoSat);
  EXPECT_EQ(eos.pore_ratio[2], 0.0);
  const double d = kBed - 0.25;
  const PointReading wet = evaluate(PointGauge{"wet", 1.0, 1.0, 0.25}, p, meta_for(kDp, 0), eos);
  const PointReading dry = evaluate(PointGauge{"dry", 2.0, 1.0, 0.25}, p, meta_for(kDp, 0), eos);
  std::printf("  saturated bed, d = %.2f m: p = %.1f Pa (rho_sat g d = %.1f), p_w = %.1f Pa (rho_w g d = %.1f); "
              "dry: p = %.1f Pa, p_w = %.1f Pa\n", d, wet.pressure, kRhoSat * kG * d, wet.pore_pressure,
              kRhoW * kG * d, dry.pressure, dry.pore_pressure);
  EXPECT_GT(wet.neighbours, 100);  // held bed particles count
  EXPECT_NEAR(wet.pressure, kRhoSat * kG * d, 1e-3 * kRhoSat * kG * d);
  EXPECT_NEAR(wet.pore_pressure, kRhoW * kG * d, 1e-3 * kRhoW * kG * d);
  EXPECT_NEAR(dry.pressure, kRhoSat * kG * d, 1e-3 * kRhoSat * kG * d);
  EXPECT_EQ(dry.pore_pressure, 0.0);
  // Across the wet/dry contact (x = 1.5) the kernel mixes them: between 0 and rho_w g d.
  const PointReading edge = evaluate(PointGauge{"edge", 1.5, 1.0, 0.25}, p, meta_for(kDp, 0), eos);
  EXPECT_NEAR(edge.pore_pressure, 0.5 * kRhoW * kG * d, 1e-3 * kRhoW * kG * d);  // symmetric: half

  // Through the scene: the pore_pressure_Pa column of gauges_wet.csv.
  const fs::path out = tmp.path / "out";
  write_scene_gauges(run.string(), out.string());
  std::ifstream csv(out / "gauges_wet.csv");
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  EXPECT_EQ(header, "time_s,pressure_Pa,vx_m_s,vy_m_s,vz_m_s,depth_m,neighbours,pore_pressure_Pa");
  EXPECT_NEAR(std::stod(row.substr(row.rfind(',') + 1)), kRhoW * kG * d, 1e-3 * kRhoW * kG * d);
}

}  // namespace
}  // namespace sekiryu::post
