// The USGS flume generator: volumes of the source and the bed, the geometry of the chute,
// the headgate as a moving boundary, and the scene the solver reads.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sekiryu/sim/engine.h"
#include "sekiryu/sim/scene.h"
#include "sekiryu/terrain/flume.h"
#include "sekiryu/terrain/flume_profile.h"
#include "terrain_fixtures.h"

namespace sekiryu::terrain {
namespace {
using namespace test;

constexpr double kPi = 3.14159265358979323846;

TEST(UsgsFlume, VolumesGeometryAndGate) {
  const auto dir = fresh_dir("flume");
  FlumeOptions o;
  o.dp = 0.2;  // coarser than the bed: 0.6 particles per column on average, the volume still matched
  o.out = (dir / "flume").string();
  const PrepareResult r = prepare_usgs_flume(o);
  const double bed_want = 47 * 2 * 0.12, src_want = 6;
  const double bed_err = r.bed_volume / bed_want - 1, src_err = r.source_volume / src_want - 1;
  EXPECT_LT(std::abs(bed_err), 0.01);
  EXPECT_LT(std::abs(src_err), 0.01);
  EXPECT_EQ(r.bed, size_t(std::llround(bed_want / 0.008)));
  EXPECT_EQ(r.fluid, size_t(std::llround(src_want / 0.008)));
  EXPECT_GT(r.moving, 0u);

  const SceneConfig s = load_scene(r.scene_file);
  ASSERT_EQ(s.motions.size(), 1u);
  EXPECT_EQ(s.motions[0].name, "headgate");
  const double th = 31 * kPi / 180;
  // The gate lifts along the bed normal (sin 31, 0, cos 31).
  EXPECT_NEAR(s.motions[0].velocity.x / s.motions[0].velocity.z, std::tan(th), 1e-9);
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_TRUE(s.materials[1].erodible);
  const ParticleSet p = build_particles(s);
  ASSERT_EQ(p.size(), r.boundary + r.moving + r.bed + r.fluid);
  size_t gate = 0;
  double bed_smin = 1e300, bed_smax = -1e300;
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec3d& x = p.pos[i];
    // Along-bed distance and height above the bed on the straight chute.
    const double sb = x.x * std::cos(th) - x.z * std::sin(th), n = x.x * std::sin(th) + x.z * std::cos(th);
    if (p.kind[i] == uint8_t(Kind::boundary_moving)) {
      ++gate;
      EXPECT_EQ(p.group[i], 0);
      EXPECT_GE(sb, -1e-9);
      EXPECT_LT(sb, 3 * o.dp);
    } else if (p.kind[i] == uint8_t(Kind::bed)) {
      EXPECT_EQ(p.material[i], 1);
      bed_smin = std::min(bed_smin, sb);
      bed_smax = std::max(bed_smax, sb);
      EXPECT_GT(n, 0.5 * o.dp);   // on the concrete floor
      EXPECT_LT(n, 1.5 * o.dp);   // 12 cm: at most one particle of 0.2 m
      EXPECT_LE(std::abs(x.y), 1.0);
    } else if (p.kind[i] == uint8_t(Kind::fluid)) {
      EXPECT_LT(sb, 0.0);         // behind the gate
      EXPECT_GT(sb, -3.3);        // the wedge: 1.9 m deep at the gate, 3.2 m long
      EXPECT_EQ(p.material[i], 0);
    }
  }
  EXPECT_EQ(gate, r.moving);
  EXPECT_NEAR(bed_smin, 6.0, 1e-6);
  EXPECT_NEAR(bed_smax, 53.0 - o.dp, 1e-6);
  EXPECT_GE(min_distance(p, o.dp, is_mass, is_wall), 0.5 * o.dp);

  // The runout pad falls at 2.4 degrees: the surface layer of its last two columns.
  double xlast = -1e300;
  for (size_t i = 0; i < p.size(); ++i) xlast = std::max(xlast, p.pos[i].x);
  const double pad = 2.4 * kPi / 180, xprev = xlast - o.dp * std::cos(pad);
  double z_last = -1e300, z_prev = -1e300;
  for (size_t i = 0; i < p.size(); ++i) {
    if (std::abs(p.pos[i].x - xlast) < 0.004) z_last = std::max(z_last, p.pos[i].z);
    if (std::abs(p.pos[i].x - xprev) < 0.004) z_prev = std::max(z_prev, p.pos[i].z);
  }
  EXPECT_NEAR(z_prev - z_last, o.dp * std::sin(pad), 1e-9);
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(r.summary_file));
  EXPECT_NEAR(j["source_depth_at_gate_m"].get<double>(), std::sqrt(6 * std::tan(th)), 1e-9);
  std::printf("[ flume dp 0.2 ] bed %zu particles %.4f m3 (error %.2e), source %zu particles %.4f m3 (error %.2e), "
              "gate %zu, fixed %zu, total %zu\n",
              r.bed, r.bed_volume, bed_err, r.fluid, r.source_volume, src_err, r.moving, r.boundary, p.size());

  auto e = make_engine(s, p, Device::cpu);
  e->step();
  EXPECT_EQ(e->steps(), 1);
}

// The thesis's Table 4.2 materials with the pore pressure transported (data/materials/
// usgs-flume-pore.yaml, the USGS series' input): the prepared scene reads back with the field on
// both materials, and after its first 20 steps every bed particle's pore pressure is its static
// share (n_w / n) (rho_w / rho0) of its pressure within 1% of the bed's hydrostatic scale (a start
// from another share, or a field lost on the way, is off by tens of percent). Later the acoustic
// settling moves p_w with E = rho0 c0^2 and the share with (n_w / n) (rho_w / rho0) of the same
// pressure change: 14.5 Pa (1.2%) by step 200, not a test of the floor.
// The series' materials (data/materials/usgs-flume-pore.yaml): the pore pressure transported in the
// bed only, starting at zero (an unsaturated bed with no water table). Under its own weight the bed
// stays put, so after 20 steps its p_w is still within 1% of the hydrostatic water pressure at its
// floor (the strain term of the settling lattice is all that moves it) and no bed particle has failed.
TEST(UsgsFlume, PorePressureMaterialsPrepareAndHoldTheBedAtRest) {
  const auto dir = fresh_dir("flume_pore");
  FlumeOptions o;
  o.dp = 0.12;
  o.materials = std::string(SEKIRYU_DATA_DIR) + "/materials/usgs-flume-pore.yaml";
  o.out = (dir / "flume").string();
  const PrepareResult r = prepare_usgs_flume(o);
  const SceneConfig s = load_scene(r.scene_file);
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[0].pore_pressure, PoreForm::off);
  EXPECT_FALSE(s.materials[0].saturated);
  EXPECT_EQ(s.materials[1].pore_pressure, PoreForm::thesis);
  EXPECT_EQ(s.materials[1].pore_pressure_start, PoreStart::zero);
  EXPECT_EQ(s.materials[1].water_content, 0.22);
  const ParticleSet p0 = build_particles(s);
  size_t bed0 = 0;
  for (size_t i = 0; i < p0.size(); ++i) bed0 += p0.kind[i] == uint8_t(Kind::bed);
  auto e = make_engine(s, p0, Device::cpu);
  for (int k = 0; k < 20; ++k) e->step();
  ParticleSet p;
  e->download(p);
  ASSERT_EQ(p.pore_pressure.size(), p.size());
  const double scale = 1000 * 9.81 * 0.12;  // the hydrostatic water pressure at the bed's floor
  double worst = 0;
  size_t n = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != uint8_t(Kind::bed)) continue;
    worst = std::max(worst, double(std::abs(p.pore_pressure[i])));
    ++n;
  }
  ASSERT_GT(n, 100u);
  std::printf("  %zu bed particles after %ld steps (t %.4f s): largest |p_w| %.2f Pa (scale %.0f Pa)\n", n, e->steps(),
              e->time(), worst, scale);
  EXPECT_EQ(n, bed0);
  EXPECT_LT(worst, 0.01 * scale);
}

// The prepared scene carries the papers' gauges on the floor at s = 32 and 66 m, and lets the flow
// leave off the pad (not upward), so that a runaway particle does not stop a run.
TEST(UsgsFlume, SceneHasTheGaugesAndOpenPad) {
  const auto dir = fresh_dir("flume_gauges");
  FlumeOptions o;
  o.dp = 0.25;
  o.no_bed = true;
  o.out = (dir / "bare").string();
  const SceneConfig s = load_scene(prepare_usgs_flume(o).scene_file);
  const FlumeProfile pr = FlumeProfile::make();
  ASSERT_EQ(s.gauges.size(), 2u);
  const double want[2] = {32, 66};
  for (int k = 0; k < 2; ++k) {
    const GaugeConfig& g = s.gauges[size_t(k)];
    EXPECT_EQ(g.type, GaugeKind::point);
    EXPECT_NEAR(pr.along(g.position.x, g.position.z), want[k], 1e-6) << g.name;
    double cx, cz;
    pr.centre(want[k], cx, cz);
    EXPECT_NEAR(std::hypot(g.position.x - cx, g.position.z - cz), 0.5 * o.dp, 1e-9) << g.name;
  }
  const std::array<bool, 6> open{false, true, true, true, true, false};
  EXPECT_EQ(s.domain.outflow, open);
}

// The centre line's inverse (terrain/flume_profile.h, which the measurement runner reads a flume run
// with): a point at height n over the bed at along-bed s maps back to s on every part, within 1e-5 m.
TEST(UsgsFlume, AlongBedDistanceInvertsTheCentreLine) {
  const FlumeProfile pr = FlumeProfile::make();
  for (double sv : {-10.0, 0.0, 32.0, 66.0, 73.9, 76.0, 80.0, 82.5, 90.0, 114.0}) {
    for (double n : {0.0, 0.05, 0.3}) {
      double cx, cz;
      pr.centre(sv, cx, cz);
      const double th = pr.theta(sv);
      EXPECT_NEAR(pr.along(cx + n * std::sin(th), cz + n * std::cos(th)), sv, 1e-5) << "s " << sv << ", n " << n;
    }
  }
}

TEST(UsgsFlume, BareBedAndDpThatDoesNotDivideTheDepth) {
  const auto dir = fresh_dir("flume_bare");
  FlumeOptions o;
  o.dp = 0.25;
  o.out = (dir / "bare").string();
  o.no_bed = true;
  const PrepareResult r = prepare_usgs_flume(o);
  EXPECT_EQ(r.bed, 0u);
  EXPECT_NEAR(r.source_volume, 6.0, 0.5 * 0.25 * 0.25 * 0.25);
  o.no_bed = false;
  o.overwrite = true;
  o.dp = 0.16;  // 12.5 columns across (13 drawn, 2.08 m), 0.75 particles of bed: the volume is kept
  const PrepareResult r2 = prepare_usgs_flume(o);
  EXPECT_LT(std::abs(r2.bed_volume / 11.28 - 1), 0.01);
  o.dp = 0.9;  // the channel cannot hold 2 particles across
  EXPECT_THROW(prepare_usgs_flume(o), InputError);
}

}  // namespace
}  // namespace sekiryu::terrain
