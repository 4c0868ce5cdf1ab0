// Transported pore-water pressure (materials[].pore_pressure; docs/pore_pressure.md) against
// Terzaghi's 1-D consolidation (tests/reference README: series solution, degree U and u/u0
// tables). A 2-D soil column 1 m deep, periodic in x, on an undrained wall, under a layer of free
// water at zero pressure (the drained face); gravity off and every density at rho0, so nothing
// moves and the excess pore pressure only diffuses: the test isolates the diffusion term, its two
// Laplacians and the two undrained/drained boundaries. Tolerances (issue 36): U within 3% at
// T_v = 0.19673 and 0.84809, u/u0 within 5% at the tabulated depths and times; the thesis form
// saturated (n_w = n) and the storage form quasi-saturated (n_w = 0.3), each with the conductivity
// that gives D = 0.1 m2/s by its own formula.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "sekiryu/sim/engine.h"
#include "sekiryu/sim/snapshot_io.h"
#include "sph/eos.h"
#include "support/device_param.h"
#include "support/sim_helpers.h"

namespace sekiryu {
namespace {

constexpr double kH = 1.0;     // soil rows from z = 0 to H - dp under water rows from z = H
constexpr double kDp = 0.025;  // 40 rows
constexpr double kHdr = kH + 0.5 * kDp;  // drainage length: undrained face z = -dp/2, drained z = H
constexpr double kU0 = 1.0e4;  // Pa, the instantaneous load's excess pore pressure
constexpr double kD = 0.1;     // m2/s, the consolidation coefficient (D of both forms)
constexpr double kDt = 4.0e-3; // s, fixed: nothing moves; the diffusion takes 4 sub-steps of it

// Terzaghi: u/u0 at Z = z'/H_dr from the drained face, and the degree of consolidation U.
double terzaghi_u(double Z, double tv) {
  double u = 0;
  for (int m = 0; m < 200; ++m) {
    const double M = M_PI * (2 * m + 1) / 2;
    u += 2 / M * std::sin(M * Z) * std::exp(-M * M * tv);
  }
  return u;
}
double terzaghi_degree(double tv) {
  double s = 0;
  for (int m = 0; m < 200; ++m) {
    const double M = M_PI * (2 * m + 1) / 2;
    s += 2 / (M * M) * std::exp(-M * M * tv);
  }
  return 1 - s;
}

SceneConfig consolidation_scene(PoreForm form, PoreLaplacian lap) {
  SceneConfig s;
  s.file = "<terzaghi>";
  s.name = "terzaghi";
  s.dimension = 2;
  s.dp = kDp;
  s.gravity = {0, 0, 0};
  s.eos.c0 = 10.0;
  s.t_end = 10.0;
  s.integrator.dt_fixed = kDt;
  s.density_diffusion.kind = DensityDiffusionKind::none;
  s.pore_water.laplacian = lap;
  Material soil;
  soil.name = "soil";
  soil.rho0 = 1800;
  soil.rheology = RheologyKind::hbp;
  soil.mu = 1.0;
  soil.yield = YieldKind::mohr_coulomb;
  soil.phi = 30;
  soil.porosity = 0.4;
  soil.pore_pressure = form;
  const double gamma_w = 1000.0 * 9.80665;  // rho_w x standard gravity (the scene has none)
  if (form == PoreForm::thesis) {  // saturated: D = K_w k / (n gamma_w)
    soil.water_content = 0.4;
    soil.hydraulic_conductivity = kD * soil.porosity * gamma_w / soil.water_bulk_modulus;
  } else {  // quasi-saturated: D = k / (gamma_w S), S = n_w / K_w + (n - n_w) / K_a
    soil.water_content = 0.3;
    const double S = soil.water_content / soil.water_bulk_modulus + (soil.porosity - soil.water_content) / soil.air_bulk_modulus;
    soil.hydraulic_conductivity = kD * gamma_w * S;
  }
  Material water;
  water.name = "water";
  water.rho0 = 1000;
  s.materials = {soil, water};
  // Lattice points sit at multiples of dp, box corners included: soil rows z = 0 .. H - dp, water
  // rows H .. H + 3 dp, wall rows -dp .. -3 dp. The undrained face is half a spacing below the
  // soil (the wall's virtual values mirror the soil's, as a wall of particles sits half a spacing
  // out); the drained face is the first water row, the particles that carry its zero pressure
  // (a Dirichlet value sits on the particles that hold it): H_dr = H + dp / 2.
  const double w = 8 * kDp;  // the periodic axis holds 5 cells of 2h at least
  FluidBox sb;
  sb.min = {0, 0, 0};
  sb.max = {w - kDp, 0, kH - kDp};
  sb.material = "soil";
  sb.material_index = 0;
  FluidBox wb;
  wb.min = {0, 0, kH};
  wb.max = {w - kDp, 0, kH + 3 * kDp};
  wb.material = "water";
  wb.material_index = 1;
  s.fluid = {sb, wb};
  BoundaryBox floor;
  floor.min = {0, 0, -3 * kDp};
  floor.max = {w - kDp, 0, -kDp};
  floor.fill = BoxFill::solid;
  s.boundaries.push_back(floor);
  s.domain.min = Vec3d{0, 0, -4 * kDp};
  s.domain.max = Vec3d{w, 0, kH + 6 * kDp};
  s.domain.periodic = {true, false, false};
  return s;
}

struct Column {
  std::map<long, double> row;  // u/u0 per soil row (row k at z = k dp), mean over the row
  double degree = 0;           // 1 - mean(u)/u0
};

Column measure(const ParticleSet& p) {
  Column c;
  std::map<long, int> n;
  double sum = 0;
  int count = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != uint8_t(Kind::fluid) || p.material[i] != 0) continue;
    const long k = std::lround(p.pos[i].z / kDp);
    c.row[k] += p.pore_pressure[i] / kU0;
    ++n[k];
    sum += p.pore_pressure[i] / kU0;
    ++count;
  }
  for (auto& [k, v] : c.row) v /= n[k];
  c.degree = 1 - sum / count;
  return c;
}

// u/u0 at Z from the drained face: between the two rows around it (Z = 1: the bottom row, where
// the undrained wall makes the profile flat).
double at_depth(const Column& c, double Z) {
  const double z = kH - Z * kHdr;
  const double r = z / kDp;
  const long k0 = std::max(0L, long(std::floor(r)));
  const double f = std::clamp(r - double(k0), 0.0, 1.0);
  return c.row.at(k0) * (1 - f) + c.row.at(k0 + 1) * f;
}

using Case = std::tuple<Device, PoreForm, PoreLaplacian>;
class TerzaghiConsolidation : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    if (std::get<0>(GetParam()) == Device::cuda && !cuda_available())
      GTEST_SKIP() << "no CUDA device visible: the CUDA instance is not run";
  }
};

TEST_P(TerzaghiConsolidation, DegreeAndProfilesFollowTheSeriesSolution) {
  const auto [dev, form, lap] = GetParam();
  const SceneConfig s = consolidation_scene(form, lap);
  ParticleSet p0 = build_particles(s);
  p0.pore_pressure.assign(p0.size(), 0.0f);
  for (size_t i = 0; i < p0.size(); ++i)
    if (p0.kind[i] == uint8_t(Kind::fluid) && p0.material[i] == 0) p0.pore_pressure[i] = float(kU0);
  auto e = make_engine(s, p0, dev);
  const Derived& d = e->derived();
  const PoreCoefficients pc = pore_coefficients(s, d, s.materials[0]);
  ASSERT_NEAR(pc.diffusivity, kD, 1e-9 * kD);  // the form's D

  // T_v -> (U, then u/u0 at Z = 0.25, 0.5, 0.75, 1.0); the tables' values, checked against the series.
  const std::vector<std::pair<double, std::vector<double>>> profiles = {
      {0.1, {0.4238, 0.7357, 0.9013, 0.9493}}, {0.2, {0.3021, 0.5532, 0.7162, 0.7723}}, {0.5, {0.1419, 0.2622, 0.3426, 0.3708}}};
  const double zs[4] = {0.25, 0.5, 0.75, 1.0};
  std::vector<double> times = {0.1, 0.19673, 0.2, 0.5, 0.84809};
  for (double tv : times) {
    test::run_until(*e, tv * kHdr * kHdr / kD);
    const ParticleSet p = test::snapshot(*e);
    ASSERT_EQ(p.pore_pressure.size(), p.size());
    const Column c = measure(p);
    const double tv_run = e->time() * kD / (kHdr * kHdr);
    const double u_ref = terzaghi_degree(tv_run);
    std::printf("  T_v %.5f: U = %.4f (series %.4f, %+.2f%%)", tv_run, c.degree, u_ref, 100 * (c.degree / u_ref - 1));
    if (tv == 0.19673 || tv == 0.84809) {
      EXPECT_NEAR(c.degree, u_ref, 0.03 * u_ref) << "T_v " << tv;
    }
    for (const auto& [t_tab, u_tab] : profiles) {
      if (t_tab != tv) continue;
      for (int k = 0; k < 4; ++k) {
        const double series = terzaghi_u(zs[k], tv_run);
        ASSERT_NEAR(terzaghi_u(zs[k], t_tab), u_tab[size_t(k)], 2e-4);  // the table is the series
        const double got = at_depth(c, zs[k]);
        std::printf("  Z %.2f: %.4f (%.4f, %+.1f%%)", zs[k], got, series, 100 * (got / series - 1));
        EXPECT_NEAR(got, series, 0.05 * series) << "T_v " << tv << ", z/H_dr " << zs[k];
      }
    }
    std::printf("\n");
  }
}

// The strain term alone: a uniform compression v = -a (x - xc) in 2-D (div v = -2a) with no
// pore-pressure gradient raises p_w at E 2a per second in the interior, E being the form's
// stiffness (4.17-4.18 for thesis, 1 / S for storage) below the cap, and the cap rho0 c0^2 above
// it. Tolerance 2%: the kernel divergence of a linear field on a 2-D lattice at h = sqrt(2) dp
// is 0.8% low.
struct Strain {
  PoreForm form;
  double water_content;
};
class PoreStrain : public ::testing::TestWithParam<std::tuple<Device, int>> {
 protected:
  void SetUp() override {
    if (std::get<0>(GetParam()) == Device::cuda && !cuda_available())
      GTEST_SKIP() << "no CUDA device visible: the CUDA instance is not run";
  }
};

TEST_P(PoreStrain, UniformCompressionRaisesThePorePressureAtTheFormsStiffness) {
  const auto [dev, which] = GetParam();
  const Strain cases[3] = {{PoreForm::thesis, 0.2}, {PoreForm::storage, 0.2}, {PoreForm::thesis, 0.4}};
  const Strain c = cases[which];
  SceneConfig s;
  s.file = "<compression>";
  s.name = "compression";
  s.dimension = 2;
  s.dp = 0.01;
  s.gravity = {0, 0, 0};
  s.eos.c0 = 40.0;
  s.t_end = 1.0;
  s.integrator.dt_fixed = 1e-4;
  s.density_diffusion.kind = DensityDiffusionKind::none;
  Material soil;
  soil.name = "soil";
  soil.rho0 = 1800;
  soil.rheology = RheologyKind::hbp;
  soil.mu = 1e-3;
  soil.yield = YieldKind::mohr_coulomb;
  soil.phi = 30;
  soil.porosity = 0.4;
  soil.water_content = c.water_content;
  soil.pore_pressure = c.form;
  soil.hydraulic_conductivity = 1e-6;
  s.materials = {soil};
  FluidBox b;
  b.min = {0, 0, 0};
  b.max = {0.5, 0, 0.5};
  b.hydrostatic = false;
  s.fluid = {b};
  s.domain.min = Vec3d{-0.1, 0, -0.1};
  s.domain.max = Vec3d{0.6, 0, 0.6};
  ParticleSet p0 = build_particles(s);
  const double a = 0.1;  // 1/s
  for (size_t i = 0; i < p0.size(); ++i)
    p0.vel[i] = to_float(Vec3d{-a * (p0.pos[i].x - 0.25), 0, -a * (p0.pos[i].z - 0.25)});
  auto e = make_engine(s, p0, dev);
  const PoreCoefficients pc = pore_coefficients(s, e->derived(), s.materials[0]);
  const double n = soil.porosity, nw = c.water_content, kw = soil.water_bulk_modulus, ka = soil.air_bulk_modulus;
  const double form = c.form == PoreForm::thesis ? kw / (n * (nw + (n - nw) * kw / ka)) : 1.0 / (nw / kw + (n - nw) / ka);
  const double cap = soil.rho0 * 40.0 * 40.0;
  EXPECT_NEAR(pc.form_stiffness, form, 1e-9 * form);
  EXPECT_DOUBLE_EQ(pc.stiffness, std::min(form, cap));
  e->step();
  const ParticleSet p = test::snapshot(*e);
  const double expect = pc.stiffness * 2 * a * e->time();
  double sum = 0;
  int m = 0;
  const double margin = 3 * e->derived().h;
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec3d x = p.pos[i];
    if (x.x < margin || x.x > 0.5 - margin || x.z < margin || x.z > 0.5 - margin) continue;
    sum += p.pore_pressure[i];
    ++m;
  }
  ASSERT_GT(m, 100);
  std::printf("  E = %.4g Pa (form %.4g, cap %.4g): interior p_w %.4g Pa after %.3g s, expected %.4g\n", pc.stiffness, form, cap,
              sum / m, e->time(), expect);
  EXPECT_NEAR(sum / m, expect, 0.02 * expect);
}

std::string strain_name(const ::testing::TestParamInfo<std::tuple<Device, int>>& info) {
  static const char* const kinds[] = {"thesis_quasi_saturated", "storage_quasi_saturated", "saturated_capped"};
  return std::string(kinds[std::get<1>(info.param)]) + "_" + device_name(std::get<0>(info.param));
}
INSTANTIATE_TEST_SUITE_P(, PoreStrain, ::testing::Combine(::testing::Values(Device::cpu, Device::cuda), ::testing::Values(0, 1, 2)),
                         strain_name);

// Off costs nothing: the same scene without pore pressure holds 8 bytes per particle less (p_w
// and its rate), and no other field changes.
TEST(PorePressureOff, HoldsNoField) {
  SceneConfig on = consolidation_scene(PoreForm::thesis, PoreLaplacian::naive);
  SceneConfig off = on;
  off.materials[0].pore_pressure = PoreForm::off;
  const ParticleSet p = build_particles(on);
  const auto e_on = make_engine(on, p, Device::cpu);
  const auto e_off = make_engine(off, p, Device::cpu);
  EXPECT_EQ(e_on->device_bytes() - e_off->device_bytes(), 8 * p.size());
  ParticleSet q;
  e_off->download(q);
  EXPECT_TRUE(q.pore_pressure.empty());
}

// A restart continues the pore pressure: a checkpoint written and read back (HDF5) mid-way through
// the consolidation, continued, matches the uninterrupted run (nothing else moves here, so the only
// state that could be lost is p_w; without it the restart would start from the static share, 0).
TEST(PorePressureRestart, ContinuesFromTheCheckpointsField) {
  const SceneConfig s = consolidation_scene(PoreForm::thesis, PoreLaplacian::naive);
  ParticleSet p0 = build_particles(s);
  p0.pore_pressure.assign(p0.size(), 0.0f);
  for (size_t i = 0; i < p0.size(); ++i)
    if (p0.kind[i] == uint8_t(Kind::fluid) && p0.material[i] == 0) p0.pore_pressure[i] = float(kU0);
  auto whole = make_engine(s, p0, Device::cpu);
  test::run_until(*whole, 0.5);
  const std::string path = (std::filesystem::temp_directory_path() / "pore_restart.h5").string();
  write_snapshot(path, test::snapshot(*whole), whole->meta());
  SnapshotMeta m;
  const ParticleSet back = read_snapshot(path, &m);
  ASSERT_EQ(back.pore_pressure.size(), back.size());
  auto resumed = make_engine(s, back, Device::cpu);
  resumed->resume_at(m.time, m.step, m.dt, back.id.back() + 1);
  test::run_until(*whole, 1.0);
  test::run_until(*resumed, 1.0);
  ASSERT_EQ(whole->steps(), resumed->steps());
  const ParticleSet a = test::snapshot(*whole), b = test::snapshot(*resumed);
  double worst = 0, mean = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    worst = std::max(worst, double(std::abs(a.pore_pressure[i] - b.pore_pressure[i])));
    mean += a.pore_pressure[i] / double(a.size());
  }
  std::printf("  p_w at 1 s: mean %.1f Pa, largest difference after the restart %.3g Pa\n", mean, worst);
  EXPECT_GT(mean, 0.3 * kU0);  // still consolidating: the comparison means something
  EXPECT_LT(worst, 1e-3 * kU0);
  std::filesystem::remove(path);
}

// The drained start (pore_pressure_start: drained): a saturated bed (n_w = n) 0.2 m deep under 0.2
// m of standing water, periodic in x, on an undrained floor. Its static share starts below the
// water's pressure at the interface (by (1 - rho_w / rho_sat) of the water's weight, 0.39 rho_w g h_w
// = 20% of the bed floor's pore pressure here), so a static start takes the water in. Relaxed, every
// bed particle's p_w is the water's hydrostatic pressure continued (the bottom water row's mean
// pressure, plus rho_w g times the depth below that row), within 2% of its value at the
// floor (the relaxation's own error; measured 0.5 Pa of 3924); and 0.2 s later (the run
// proceeding, the strain term on) within 5%, the reference itself being one row of WCSPH pressure
// with its acoustic noise (measured 2.6%), where the static start is 20% off.
class PoreDrainedStart : public ::testing::TestWithParam<Device> {
 protected:
  void SetUp() override {
    if (GetParam() == Device::cuda && !cuda_available()) GTEST_SKIP() << "no CUDA device visible: the CUDA instance is not run";
  }
};

TEST_P(PoreDrainedStart, BedUnderStandingWaterStartsAtTheWatersHydrostaticPressure) {
  constexpr double dp = 0.02, hb = 0.2, hw = 0.2, g = 9.81;
  SceneConfig s;
  s.file = "<drained-start>";
  s.name = "drained-start";
  s.dimension = 2;
  s.dp = dp;
  s.t_end = 0.2;
  s.eos.zeta = 20;
  s.viscosity.kind = ViscosityKind::laminar;
  Material w;
  w.name = "water";
  w.rho0 = 1000;
  w.mu = 1.0e-3;
  Material b;
  b.name = "bed";
  b.rho0 = 2000;
  b.rheology = RheologyKind::hbp;
  b.mu = 10;
  b.yield = YieldKind::mohr_coulomb;
  b.phi = 40;
  b.cohesion = 1000;
  b.erodible = true;
  b.porosity = 0.4;
  b.water_content = 0.4;
  b.pore_pressure = PoreForm::thesis;
  b.hydraulic_conductivity = 1e-9;
  b.pore_pressure_start = PoreStart::drained;
  s.materials = {w, b};
  const double len = 10 * dp;
  FluidBox bed;
  bed.min = {0, 0, dp};
  bed.max = {len - dp, 0, hb};
  bed.material = "bed";
  bed.material_index = 1;
  FluidBox water;
  water.min = {0, 0, hb + dp};
  water.max = {len - dp, 0, hb + hw};
  water.material = "water";
  s.fluid = {water, bed};
  BoundaryBox floor;
  floor.min = {0, 0, -2 * dp};
  floor.max = {len - dp, 0, 0};
  floor.fill = BoxFill::solid;
  s.boundaries = {floor};
  s.domain.min = Vec3d{0, 0, -4 * dp};
  s.domain.max = Vec3d{len, 0, hb + hw + 10 * dp};
  s.domain.periodic = {true, false, false};
  const ParticleSet p0 = build_particles(s);
  auto e = make_engine(s, p0, GetParam());
  const Engine::PoreRelaxReport r = e->pore_relaxation();
  std::printf("  drained start: %ld sweeps, pseudo-time %.4g s, residual %.2g\n", r.sweeps, r.pseudo_time, r.residual);
  EXPECT_GT(r.sweeps, 0);
  EXPECT_LE(r.residual, s.pore_water.relax_tolerance);
  const sph::Tait eos = sph::Tait::make(1000.0f, float(e->derived().c0), float(s.eos.gamma));
  const double scale = 1000 * g * (hb + hw);  // the pore pressure at the bed's floor
  // The bed in equilibrium with the water it touches: the bottom water row's mean pressure,
  // continued at rho_w g below it.
  auto worst_departure = [&](const ParticleSet& p) {
    double p_int = 0;
    size_t nw = 0;
    for (size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == uint8_t(Kind::fluid) && p.material[i] == 0 && std::abs(p.pos[i].z - (hb + dp)) < 0.5 * dp) {
        p_int += eos.pressure(p.rho[i]);
        ++nw;
      }
    p_int /= double(std::max<size_t>(nw, 1));
    double worst = 0;
    size_t nb = 0;
    for (size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == uint8_t(Kind::bed)) {
        worst = std::max(worst, std::abs(p.pore_pressure[i] - (p_int + 1000 * g * (hb + dp - p.pos[i].z))));
        ++nb;
      }
    EXPECT_GT(nw, 5u);
    EXPECT_EQ(nb, p0.count(Kind::bed));
    return worst;
  };
  const double start = worst_departure(test::snapshot(*e));
  test::run_until(*e, s.t_end);
  const double later = worst_departure(test::snapshot(*e));
  std::printf("  largest departure from the water's hydrostatic pressure: %.1f Pa at the start, %.1f Pa at %.2f s (scale %.0f Pa)\n",
              start, later, e->time(), scale);
  EXPECT_LT(start, 0.02 * scale);
  EXPECT_LT(later, 0.05 * scale);
}
INSTANTIATE_TEST_SUITE_P(, PoreDrainedStart, ::testing::Values(Device::cpu, Device::cuda),
                         [](const ::testing::TestParamInfo<Device>& i) { return std::string(device_name(i.param)); });

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  const auto [dev, form, lap] = info.param;
  return std::string(form == PoreForm::thesis ? "thesis" : "storage") + "_" +
         (lap == PoreLaplacian::naive ? "naive" : "brookshaw") + "_" + device_name(dev);
}

INSTANTIATE_TEST_SUITE_P(, TerzaghiConsolidation,
                         ::testing::Combine(::testing::Values(Device::cpu, Device::cuda),
                                            ::testing::Values(PoreForm::thesis, PoreForm::storage),
                                            ::testing::Values(PoreLaplacian::naive, PoreLaplacian::brookshaw)),
                         case_name);

}  // namespace
}  // namespace sekiryu
