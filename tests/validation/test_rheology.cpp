// Yield-stress rheology against exact solutions (shared/reference/README.md):
// steady plane Poiseuille flow of Bingham and Herschel-Bulkley fluids (plug speed and flow
// rate), and a Bingham layer on an incline that stays below rho g H sin(theta) = tau_y and
// flows above it.
// The scenes are in tests/cases/rheology_cases.h (shared with the measurement runner,
// tools/measure, which sweeps them over resolution and settings); every test here runs at its
// fixed resolution, on the CPU and (where a GPU is visible) on CUDA.
#include <gtest/gtest.h>

#include <cmath>
#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "cases/rheology_cases.h"
#include "sekiryu/sim/cases.h"
#include "sekiryu/sim/scene.h"
#include "support/device_param.h"
#include "support/sim_helpers.h"

namespace sekiryu {
namespace {
using namespace cases;

SEKIRYU_DEVICE_TEST_SUITE(RheologyPoiseuille);
SEKIRYU_DEVICE_TEST_SUITE(RheologyIncline);
SEKIRYU_DEVICE_TEST_SUITE(GranularSliding);
SEKIRYU_DEVICE_TEST_SUITE(BedStability);
SEKIRYU_DEVICE_TEST_SUITE(GranularCollapse);
SEKIRYU_DEVICE_TEST_SUITE(RheologyExtremes);
SEKIRYU_DEVICE_TEST_SUITE(GranularStepCollapse);

// The channel at 10 and 20 cells (tools/measure/sweeps/poiseuille.yaml runs 40 and 80). The
// target, 3% on plug and Q, is met only at 40-80 cells; at 20 cells each channel is a documented
// expected miss (docs/validation.md): plug and Q errors asserted within 1 point of the documented
// 20-cell figures (so that the test fails when a miss grows or closes: then update the docs), and
// the error falling from 10 to 20 cells.
struct Expected20 {
  double plug_pct, q_pct;  // documented errors at 20 cells, %
};
void check_channel(const char* name, const Channel& c, double mu_max, double t_end, Expected20 want, Device device) {
  const double up = c.plug(), q = c.flow_rate();
  std::printf("  %s: exact plug %.5f m/s, Q %.5e m2/s (y0 = %.4f m)\n", name, up, q, c.y0());
  double prev = 1e30;
  for (int cells : {10, 20}) {
    const ChannelResult r = run_channel(c, cells, mu_max, t_end, 0, Knobs{.device = device});
    const double ep = (r.plug - up) / up, eq = (r.q - q) / q;
    std::printf("  %s cells %d mu_max %g: plug %.5f (%+.2f%%), Q %.5e (%+.2f%%); %ld steps, %.1f s wall\n",
                name, cells, mu_max, r.plug, 100 * ep, r.q, 100 * eq, r.steps, r.wall);
    const double err = std::max(std::abs(ep), std::abs(eq));
    if (cells >= 20) {
      EXPECT_NEAR(100 * ep, want.plug_pct, 1.0) << name << ": plug, the documented 20-cell miss";
      EXPECT_NEAR(100 * eq, want.q_pct, 1.0) << name << ": Q, the documented 20-cell miss";
      EXPECT_LT(err, prev) << name << ": no convergence from 10 to 20 cells";
    }
    prev = err;
  }
}

// Expected miss at 20 cells: plug +4.73%, Q +0.03% (3% met by Q only; 40 and 80 cells miss too:
// docs/validation.md).
TEST_P(RheologyPoiseuille, BinghamPlugAndFlowRate) {
  Channel c;  // tau_y 5 Pa, mu_p 2 Pa s, G 200 Pa/m, h 0.05 m: xi = 0.5
  check_channel("Bingham", c, 100.0, 3.0, {4.73, 0.03}, device());
}

// The same channel with the arithmetic pair mean (viscosity.pair_mean): far worse at coarse
// resolution (the yield surface is smeared over the rows next to it), better once it is resolved:
// docs/validation.md has the 40- and 80-cell figures (3% still missed at 80). Expected miss at 20
// cells: plug -12.1%, Q -13.2%.
TEST_P(RheologyPoiseuille, BinghamArithmeticPairMean) {
  Channel c;
  c.mean = PairMean::arithmetic;
  check_channel("Bingham (arithmetic pair mean)", c, 100.0, 3.0, {-12.1, -13.2}, device());
}

// The channel with viscosity.renormalise and the arithmetic pair mean: the combination that
// meets 3% at 80 cells (docs/validation.md: plug +1.95%, Q +1.11%; -1.44 / -2.16% at 40). 20 cells
// are far too coarse for it: expected miss, plug -14.69%, Q -15.73%.
TEST_P(RheologyPoiseuille, BinghamRenormalisedArithmetic) {
  Channel c;
  c.renormalise = true;
  c.mean = PairMean::arithmetic;
  check_channel("Bingham (renormalised, arithmetic pair mean)", c, 100.0, 3.0, {-14.69, -15.73}, device());
}

// 20 cells are too coarse for the 3% target (met at 80: docs/validation.md): expected miss at 20
// cells, plug -19.5%, Q -25.0%.
TEST_P(RheologyPoiseuille, HerschelBulkleyPlugAndFlowRate) {
  Channel c;  // reference README example: tau_y 5 Pa, K 2 Pa s^n, n 0.5 -> plug 0.0521 m/s
  c.law = RheologyKind::herschel_bulkley;
  c.n = 0.5;
  EXPECT_NEAR(c.plug(), 0.0521, 1e-4);
  check_channel("Herschel-Bulkley", c, 100.0, 3.0, {-19.5, -25.0}, device());
}

}  // namespace
}  // namespace sekiryu

namespace sekiryu {
namespace {

// A Bingham layer on a 30 degree incline stays (creeps at the regularisation's rate) when
// rho g H sin(theta) = 0.8 tau_y and flows when it is 1.25 tau_y.
TEST_P(RheologyIncline, BinghamLayerStaysBelowYieldAndFlowsAbove) {
  // mu_max / mu_p = 200: the regularised creep below yield is 1/8 of the flow above it.
  const double H = 0.05, rho = 1000, theta = 30, mu_p = 5.0, mu_max = 1000.0, t_end = 0.6;
  const double G = rho * 9.81 * std::sin(theta * M_PI / 180.0);
  double speed[2];
  for (int c = 0; c < 2; ++c) {
    const double ratio = c == 0 ? 0.8 : 1.25;
    Material m;
    m.name = "bingham";
    m.rho0 = rho;
    m.rheology = RheologyKind::bingham;
    m.mu = mu_p;
    m.tau_y = G * H / ratio;
    m.mu_max = mu_max;
    SceneConfig s = slope_scene(theta, H, 10, m);
    s.t_end = t_end;
    auto e = make_engine(s, build_particles(s), device());
    test::run_until(*e, t_end);
    const ParticleSet p = test::snapshot(*e);
    double top = 0, z_top = -1;
    for (size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == 0) z_top = std::max(z_top, p.pos[i].z);
    int n = 0;
    for (size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == 0 && p.pos[i].z > z_top - 0.5 * s.dp) { top += p.vel[i].x; ++n; }
    speed[c] = top / n;
    const double biv = biviscous_surface_speed(G, H, m.tau_y, mu_p, mu_max);
    const double bingham = ratio > 1 ? G * std::pow(H - m.tau_y / G, 2) / (2 * mu_p) : 0.0;
    std::printf("  rho g H sin(theta) = %.2f tau_y: surface speed %.5f m/s; bi-viscous exact %.5f (%+.1f%%), "
                "Bingham exact %.5f; %ld steps\n",
                ratio, speed[c], biv, 100 * (speed[c] - biv) / biv, bingham, e->steps());
    // Below yield the layer must creep exactly as the bi-viscous model says (mu_max); above
    // it, at t = 0.6 s, the layer is still accelerating towards the Bingham plug speed, so only
    // "faster than the creep" is asserted (docs/validation.md: the steady figure is open).
    if (ratio < 1) {
      EXPECT_NEAR(speed[c], biv, 0.20 * biv);
    }
  }
  std::printf("  flowing / staying surface speed: %.1f\n", speed[1] / speed[0]);
  EXPECT_GT(speed[1], 3 * speed[0]);
}

// Steady dense granular flow down an incline with mu(I) (Jop, Forterre & Pouliquen 2006; GDR
// MiDi 2004): with tan(theta) between mu_s and mu_2 the inertial number is the same at every
// depth, I = I0 (tan(theta) - mu_s) / (mu_2 - tan(theta)), and the velocity is Bagnold's,
// u(z) = (2/3) (I / d) sqrt(rho g cos(theta) / rho_s) (H^1.5 - (H - z)^1.5). Jop's glass beads
// (phi 20.9 -> 32.76, I0 0.279, d 0.5 mm, rho_s 2450, bulk 1470) at theta 25 degrees, H = 20 d,
// elastoplastic on Mohr-Coulomb (tan(phi) on p'). Returns the measured and exact surface speeds.
// Asserted at 10 rows (tools/measure/sweeps/bagnold.yaml runs 20, 40, 80): the layer is steady (surface speed changes by
// less than 2% over the last second) and its surface speed is Bagnold's within 3% (10 rows: +1.72%,
// +9.0% before the walls joined the yield pressure's mean); without mu(I) (phi 20.9 on a 25 degree
// slope) the same layer keeps accelerating.
TEST_P(RheologyIncline, MuIGranularLayerFlowsAtBagnoldsProfile) {
  const double alpha = 0.02, t_end = 6.0;  // 6 s: steady by then at 10 rows
  const Knobs k{.device = device()};
  for (const int rows : {10}) {
    const Bagnold b = bagnold_layer(rows, alpha, t_end, true, WallVelocity::extrapolated, k);
    std::printf("  mu(I) incline, %d rows, alpha %.3f: surface %.4f m/s, Bagnold %.4f m/s (%+.2f%%), with the model's finite G "
                "%.4f m/s (%+.2f%%), profile rms %.2f%%, %+.2f%% over the last 1 s; %ld steps, %.1f s wall\n",
                rows, alpha, b.surface, b.exact, 100 * (b.surface - b.exact) / b.exact, b.exact_g,
                100 * (b.surface - b.exact_g) / b.exact_g, 100 * b.profile_err, 100 * b.accel, b.steps, b.wall);
    EXPECT_LT(std::abs(b.accel), 0.02) << rows << " rows: the layer must be steady";
    EXPECT_NEAR(b.surface, b.exact, 0.03 * b.exact) << rows << " rows";
    // The finite-G quadrature against Bagnold's closed form: faster, by 0.49% with the automatic G.
    EXPECT_GT(b.exact_g, b.exact);
    EXPECT_NEAR(b.exact_g, 1.0049 * b.exact, 0.0005 * b.exact);
  }
  const Bagnold c = bagnold_layer(10, alpha, 2.0, false, WallVelocity::extrapolated, k);
  std::printf("  rate-independent phi 20.9 on 25 degrees: surface %.4f m/s, %+.2f%% over the last 1 s\n", c.surface,
              100 * c.accel);
  EXPECT_GT(c.accel, 0.2) << "without mu(I) the layer must keep accelerating";
}

// Hypoelastic stress rate in homogeneous simple shear u_x = gd (z - z_c), no gravity, periodic
// along x (and y in 3-D), far from the slab's free faces: ds_xz / dt = G gd exactly (the Jaumann
// terms are O((gd t)^2) here). The kernel sum reads the gradient as gd M_zz (M the kernel's second
// moment on the lattice, 0.992 in 2-D at h = sqrt(2) dp); velocity_gradient: corrected divides M
// out. Asserted: corrected within 0.1% of G gd in 2-D and 3-D, the kernel sum low by more than
// 0.5% in 2-D (so that the test tells the two apart). Measured: 0.99224 / 1.00000 in 2-D, 0.99746
// / 1.00000 in 3-D (h = sqrt(3) dp).
double shear_stress_rate_ratio(int dim, VelocityGradient vg) {
  const double dp = dim == 2 ? 0.01 : 0.02, gd = 1.0, rows = 40;
  Material m;
  m.name = "elastic";
  m.rho0 = 1000;
  m.rheology = RheologyKind::elastoplastic;
  m.yield = YieldKind::constant;
  m.tau_y = 1e9;  // never yields
  m.velocity_gradient = vg;
  SceneConfig s;
  s.file = "<homogeneous-shear>";
  s.dimension = dim;
  s.dp = dp;
  s.gravity = {0, 0, 0};
  s.eos.c0 = 10;
  s.viscosity.kind = ViscosityKind::artificial;
  s.viscosity.alpha = 0;
  s.integrator.dt_fixed = 1e-4;
  s.materials.push_back(m);
  const double lx = 10 * dp, lz = rows * dp;
  s.domain.min = Vec3d{0, 0, -lz};
  s.domain.max = Vec3d{lx, dim == 3 ? lx : 0, 2 * lz};
  s.domain.periodic = {true, dim == 3, false};
  FluidBox f;
  f.min = {0, 0, 0};
  f.max = {lx - 0.5 * dp, dim == 3 ? lx - 0.5 * dp : 0, lz - 0.5 * dp};
  f.hydrostatic = false;
  s.fluid.push_back(f);
  ParticleSet p0 = build_particles(s);
  const double zc = 0.5 * (rows - 1) * dp;
  for (size_t i = 0; i < p0.size(); ++i) p0.vel[i].x = float(gd * (p0.pos[i].z - zc));
  auto e = make_engine(s, p0, Device::cpu);
  const auto mean_sxz = [&] {
    const ParticleSet p = test::snapshot(*e);
    double sum = 0;
    int n = 0;
    for (size_t i = 0; i < p.size(); ++i)
      if (std::abs(p.pos[i].z - zc) < 2.5 * dp) { sum += p.stress[i].xz; ++n; }
    return sum / n;
  };
  for (int k = 0; k < 5; ++k) e->step();
  const double s1 = mean_sxz(), t1 = e->time();
  for (int k = 0; k < 10; ++k) e->step();
  const double s2 = mean_sxz(), t2 = e->time();
  const double G = 3.0 * m.rho0 * s.eos.c0 * s.eos.c0 * 0.4 / 2.6;  // Poisson 0.3 on rho0 c0^2
  return (s2 - s1) / (G * gd * (t2 - t1));
}

TEST(ElastoplasticStress, HomogeneousShearStressRateIsGTimesShearRate) {
  for (const int dim : {2, 3}) {
    const double kernel = shear_stress_rate_ratio(dim, VelocityGradient::kernel);
    const double corrected = shear_stress_rate_ratio(dim, VelocityGradient::corrected);
    std::printf("  %d-D homogeneous shear: ds_xz/dt / (G gd) = %.5f (kernel sum), %.5f (corrected)\n", dim, kernel,
                corrected);
    EXPECT_NEAR(corrected, 1.0, 1e-3) << dim << "-D";
    if (dim == 2) {
      EXPECT_LT(kernel, 0.995) << "the kernel sum's lattice bias is gone: the test cannot tell the two apart";
    }
  }
}

// A granular layer sliding on a level floor stops by Coulomb friction: decelerated at g tan(phi)
// by the basal stress tan(phi) p, it comes to rest after v0^2 / (2 g tan(phi)). Elastoplastic
// Mohr-Coulomb phi 30, rate-independent, a layer of H = rows dp = 0.02 m set moving at v0 = 0.5 m/s
// (exact stop 0.0221 m after 0.088 s), periodic along x. The distance is the time integral of the
// mean speed (sampled every 0.5 ms).
// Asserted (both wall velocities): the overshoot falls with dp (2 -> 4 -> 8 -> 16 rows) and at 16
// rows the stop is Coulomb's within 3%; a layer twice as thick at the same dp (32 rows of 0.04 m)
// stops at the same distance, within 3%, as rigid sliding must.
TEST_P(GranularSliding, LayerStopsAtCoulombDistance) {
  for (const WallVelocity wv : {WallVelocity::own, WallVelocity::extrapolated}) {
    double prev = 1e9;
    for (const int rows : {2, 4, 8, 16}) {
      const Slide r = sliding_layer(rows, wv, 0.02, Knobs{.device = device()});
      const double err = (r.distance - r.exact) / r.exact;
      std::printf("  sliding layer, %d rows, wall velocity %s: stops after %.4f m (Coulomb %.4f m, %+.1f%%), mean speed %.4f m/s at 0.2 s\n",
                  rows, wv == WallVelocity::own ? "own" : "extrapolated", r.distance, r.exact, 100 * err, r.speed_end);
      EXPECT_LT(std::abs(err), prev) << rows << " rows: the error must fall with dp";
      prev = std::abs(err);
      if (rows == 16) {
        EXPECT_NEAR(r.distance, r.exact, 0.03 * r.exact);
      }
    }
    const Slide thick = sliding_layer(32, wv, 0.04, Knobs{.device = device()});
    std::printf("  sliding layer 0.04 m, 32 rows: stops after %.4f m (%+.1f%%)\n", thick.distance,
                100 * (thick.distance - thick.exact) / thick.exact);
    EXPECT_NEAR(thick.distance, thick.exact, 0.03 * thick.exact);
  }
}

// A Coulomb layer on a 35-degree slope, phi 30 (issue 33): the centre of mass must accelerate at
// g (sin theta - cos theta tan phi) = 0.987 m/s2, the target within 10% at H/dp = 5, 10 and 20.
// The periodic layer has no front and does not spread: the centre of mass is the whole answer.
// Met by the elastoplastic law at H/dp 20 only; expected misses (docs/validation.md, "Coulomb
// layer on a slope"), each asserted within 1 point of its documented figure so that the test
// fails when a miss grows or closes: elastoplastic +35.7% at 5, +14.7% at 10; viscoplastic
// Mohr-Coulomb (collapse()'s Bingham law, automatic cap) -20.0, -17.3, -13.4%. Both errors must
// fall with dp.
TEST_P(GranularSliding, CoulombLayerAcceleratesAtItsFrictionLimit) {
  const std::map<int, std::pair<double, double>> documented = {{5, {35.7, -20.0}}, {10, {14.7, -17.3}}, {20, {4.6, -13.4}}};
  double prev_ep = 1e9, prev_vp = 1e9;
  for (const auto& [rows, miss] : documented) {
    const SlopeAcceleration ep = accelerating_layer(rows, 35, CoulombLaw::elastoplastic, Knobs{.device = device()});
    const SlopeAcceleration vp = accelerating_layer(rows, 35, CoulombLaw::viscoplastic, Knobs{.device = device()});
    const double eep = 100 * (ep.accel - ep.exact) / ep.exact, evp = 100 * (vp.accel - vp.exact) / vp.exact;
    std::printf("  35-degree slope, phi 30, H/dp %d: exact %.4f m/s2; elastoplastic %.4f (%+.1f%%); viscoplastic "
                "Mohr-Coulomb %.4f (%+.1f%%, %.0f%% of its moving particles at the cap at 0.25 s)\n",
                rows, ep.exact, ep.accel, eep, vp.accel, evp, 100 * vp.capped_share);
    if (rows == 20) {
      EXPECT_NEAR(ep.accel, ep.exact, 0.10 * ep.exact) << "elastoplastic at H/dp 20";
    }
    EXPECT_NEAR(eep, miss.first, 1.0) << "elastoplastic at H/dp " << rows << ": the documented figure";
    EXPECT_NEAR(evp, miss.second, 1.0) << "viscoplastic at H/dp " << rows << ": the documented figure";
    EXPECT_LT(std::abs(eep), prev_ep) << "elastoplastic: the error must fall with dp";
    EXPECT_LT(std::abs(evp), prev_vp) << "viscoplastic: the error must fall with dp";
    prev_ep = std::abs(eep);
    prev_vp = std::abs(evp);
  }
}

// The erodible bed of the stability tests (slope_bed, rheology_cases.h) is Mohr-Coulomb because,
// on the solver's fluid-like stress state (isotropic pressure + shear), plane-strain Drucker-Prager is Mohr-Coulomb with tan(phi_eff) = 3 tan(phi) / sqrt(9 + 12 tan^2(phi)), i.e.
// phi_eff = 28.6 degrees for phi = 35: such a bed would fail at 30.

// An erodible bed on a 30 degree slope, nothing flowing on it: with phi 35 no particle moves
// more than 0.1 dp in 5 s; with phi 10 the bed fails (held particles yield and slide).
TEST_P(BedStability, ThirtyDegreeSlopeHoldsAtPhi35AndFailsAtPhi10) {
  for (double phi : {35.0, 10.0}) {
    SceneConfig s = slope_scene(30, 0.1, 10, slope_bed(phi));
    const double t_end = phi > 30 ? 5.0 : 0.5;
    s.t_end = t_end;
    const ParticleSet p0 = build_particles(s);
    auto e = make_engine(s, p0, device());
    test::run_until(*e, t_end);
    const ParticleSet p = test::snapshot(*e);
    double moved = 0;
    size_t held = 0, beds = 0, far = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      if (p0.kind[i] != uint8_t(Kind::bed)) continue;
      ++beds;
      held += p.kind[i] == uint8_t(Kind::bed);
      // Periodic x: the displacement along x wraps; compare in the minimum image.
      const double lx = s.domain.max->x - s.domain.min->x;
      double dx = p.pos[i].x - p0.pos[i].x;
      dx -= lx * std::floor(dx / lx + 0.5);
      const double d = std::sqrt(dx * dx + std::pow(p.pos[i].z - p0.pos[i].z, 2));
      moved = std::max(moved, d);
      far += d > s.dp;
    }
    std::printf("  phi %.0f: after %.2f s %zu of %zu bed particles still held; largest displacement %.4f dp; "
                "%zu moved more than dp\n", phi, e->time(), held, beds, moved / s.dp, far);
    if (phi > 30) {
      EXPECT_LT(moved, 0.1 * s.dp);
      EXPECT_EQ(held, beds);
    } else {
      EXPECT_GT(far, beds / 2) << "the phi 10 bed should fail on a 30 degree slope";
    }
  }
}

// The stability test against the infinite slope, by the bed's depth in particle rows (issue 33;
// docs/terrain.md, "Bed stability"): a 0.1 m bed on 30 degrees with phi 25, c 5 Pa has FS 0.81
// and must fail with nothing on it. Asserted: from 4 rows every bed particle is released within
// 1 s, as the infinite slope says. Expected miss, asserted as measured so that the test fails
// when it is fixed: a 1-row bed is held whatever its friction, a 2-row bed half released (8 of 16).
// Bed failure is counted apart from entrainment (issue 33; docs/rheology.md, "Entrainment and bed
// failure"). (a) The 10-row bed of the test below (phi 25 on 30 degrees, FS 0.81, nothing on it):
// all 80 are released in 1 s, at least 90% as bed failure (measured 72). The other 8 yield by the
// strain test under bed that has already failed and moves over them: a cascade, which the split
// counts as entrainment (by the failed bed, not by a flow from upstream). (b) The step collapse (20
// rows) onto a level phi-30 bed: at least 97% of the bed it releases is entrained (measured 143 of
// 146; the 3 failures are free faces the flow left behind, with nothing moving by them any more).
TEST_P(BedStability, FailureAloneIsNotEntrainmentAndAFlowEntrains) {
  SceneConfig s = slope_scene(30, 0.1, 10, slope_bed(25));
  s.t_end = 1.0;
  const ParticleSet p0 = build_particles(s);
  auto e = make_engine(s, p0, device());
  test::run_until(*e, s.t_end);
  const BedReleaseCount a = bed_release(p0, test::snapshot(*e), 0);
  std::printf("  slope with nothing on it: %zu held, %zu bed failure, %zu entrained\n", a.held, a.failed, a.entrained);
  EXPECT_EQ(a.held, 0u);
  EXPECT_GE(double(a.failed), 0.9 * double(a.failed + a.entrained));
  double t = 0;
  BedReleaseCount b;
  step_collapse_bed_moved(30, 20, &t, Knobs{.device = device()}, &b);
  std::printf("  step collapse onto a level bed, at %.3f s: %zu held, %zu entrained, %zu bed failure\n", t, b.held,
              b.entrained, b.failed);
  EXPECT_GT(b.entrained, 50u);
  EXPECT_GE(double(b.entrained), 0.97 * double(b.failed + b.entrained));
}

TEST_P(BedStability, BedBelowItsFrictionFailsFromFourRowsDeep) {
  const std::map<int, size_t> released_documented = {{1, 0}, {2, 8}, {4, 32}, {10, 80}};
  for (const auto& [rows, want] : released_documented) {
    SceneConfig s = slope_scene(30, 0.1, rows, slope_bed(25));
    s.t_end = 1.0;
    const ParticleSet p0 = build_particles(s);
    auto e = make_engine(s, p0, device());
    test::run_until(*e, s.t_end);
    const ParticleSet p = test::snapshot(*e);
    size_t beds = 0, released = 0;
    for (size_t i = 0; i < p.size(); ++i)
      if (p0.kind[i] == uint8_t(Kind::bed)) {
        ++beds;
        released += p.kind[i] != uint8_t(Kind::bed);
      }
    std::printf("  30-degree slope, phi 25 (infinite-slope FS 0.81), %d row%s: %zu of %zu bed particles released in 1 s\n",
                rows, rows == 1 ? "" : "s", released, beds);
    EXPECT_EQ(released, want) << rows << " rows" << (rows >= 4 ? "" : ": the documented miss");
    if (rows >= 4) {
      EXPECT_EQ(released, beds) << rows << " rows: FS < 1, every particle must fail";
    }
  }
}

}  // namespace
}  // namespace sekiryu

namespace sekiryu {
namespace {

// Published band (reference README: Lajeunesse 2005, Lube 2005): a = 0.5 -> dL/L0 0.6 to 0.8 with
// the top undisturbed; a = 2 -> 2.4 to 3.5.
TEST_P(GranularCollapse, RunoutWithinPublishedBand) {
  const int rows = 20;
  const Knobs k{.device = device()};
  const Collapse c05 = collapse(0.5, 0.1, rows, 0, 3, false, false, k);
  const Collapse c2 = collapse(2.0, 0.1, rows, 0, 3, false, false, k);
  std::printf("  a = 0.5 (%d rows): dL/L0 %.3f (band 0.6-0.8), H_inf/H0 %.3f at t %.3f s; %.3f at 3 sqrt(H0/g)\n",
              rows, c05.runout, c05.height, c05.t, c05.runout_late);
  std::printf("  a = 2   (%d rows): dL/L0 %.3f (band 2.4-3.5), H_inf/H0 %.3f; %.3f at 3 sqrt(H0/g)\n", rows,
              c2.runout, c2.height, c2.runout_late);
  EXPECT_GT(c05.runout, 0.6);
  EXPECT_LT(c05.runout, 0.8);
  EXPECT_GT(c05.height, 1.0 - 1.0 / rows);  // the top undisturbed to one particle spacing
  EXPECT_GT(c2.runout, 2.4);
  EXPECT_LT(c2.runout, 3.5);
}

// Stopped elastoplastic deposits at 20 rows (deposit at 8 sqrt(H0/g), growth from 6 to 8
// sqrt(H0/g)) against the published band: a = 0.5 -> 0.6-0.8 with the top undisturbed, a = 2 ->
// 2.4-3.5. Where the 20-row deposit lies below the band (`miss` > 0: the figure docs/validation.md
// gives) it is a documented expected miss: asserted below the band's lower edge and within 3% of
// the documented figure, so that the test fails when the miss grows and when it closes (then the
// band applies: update the test and the docs). The band from 40 and 80 rows is measured by
// tools/measure/sweeps/collapse.yaml.
struct DepositExpectation {
  double a, lo, hi;
  double miss = 0;  // the documented 20-row run-out below lo; 0: in the band
};
void expect_stopped_deposits(bool mu_i, const DepositExpectation (&expect)[2], Device device) {
  const int n = 20;
  for (const DepositExpectation& b : expect) {
    const auto t0 = std::chrono::steady_clock::now();
    const Collapse c = collapse(b.a, 0.1, n, 0, 8, true, mu_i, Knobs{.device = device});
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double growth = (c.runout_late - c.runout_mid) / c.runout_mid;
    std::printf("  %s a = %.1f, %d rows: dL/L0 %.3f at 2.5, %.3f at 6, %.3f at 8 sqrt(H0/g) (band %.1f-%.1f; "
                "%+.2f%% from 6 to 8), H/H0 %.3f at 2.5, %.3f at 8; %.1f s wall\n",
                mu_i ? "mu(I)" : "elastoplastic", b.a, n, c.runout, c.runout_mid, c.runout_late, b.lo, b.hi,
                100 * growth, c.height, c.height_late, wall);
    if (b.miss > 0) {
      EXPECT_LT(c.runout_late, b.lo) << "a = " << b.a << ": the documented miss has closed: assert the band, update the docs";
      EXPECT_NEAR(c.runout_late, b.miss, 0.03 * b.miss) << "a = " << b.a << ": the documented miss";
    } else {
      EXPECT_GT(c.runout_late, b.lo) << "a = " << b.a << ", " << n << " rows";
      EXPECT_LT(c.runout_late, b.hi) << "a = " << b.a << ", " << n << " rows";
    }
    EXPECT_LT(std::abs(growth), 0.01) << "a = " << b.a << ": the deposit must have stopped";
    if (b.a < 1) {
      EXPECT_GT(c.height_late, 1.0 - 1.0 / n) << "the top stays undisturbed";
    }
  }
}

// The same columns as an elastoplastic material (rheology: elastoplastic, Mohr-Coulomb phi 30):
// the column stands on its own elastic stress, so nothing holds it and nothing creeps. a = 0.5 in
// the band (0.654); a = 2 an expected miss at 20 rows: 2.370 against 2.4 (in the band at 40 rows:
// 2.755; docs/validation.md).
TEST_P(GranularCollapse, ElastoplasticDepositInBandA2ExpectedMiss) {
  expect_stopped_deposits(false, {{0.5, 0.6, 0.8}, {2.0, 2.4, 3.5, 2.370}}, device());
}

// The same elastoplastic columns with a rate-dependent friction mu(I) (collapse(): phi 30, with
// the rise to phi_2, I0, d and rho_s of Jop et al.'s glass beads) on a no-slip floor
// (docs/validation.md has the sweep). In the band from 80 rows on (0.661, 2.441:
// tools/measure/sweeps/collapse.yaml); at 20 rows both columns are expected misses, 11% and 13%
// short of the band's lower edges (0.534, 2.082; 40 rows 0.620, 2.342: the shortfall falls with dp).
TEST_P(GranularCollapse, MuIDepositExpectedMissAt20Rows) {
  expect_stopped_deposits(true, {{0.5, 0.6, 0.8, 0.534}, {2.0, 2.4, 3.5, 2.082}}, device());
}

// The bundled example data/scenes/granular-collapse-2d.yaml is the a = 0.5 column of the test
// above at 40 rows (the runner's collapse case, rows 40), so the deposit validation.md gives for it is this
// scene's: same material, settings, walls and particles.
TEST(GranularCollapseScene, ExampleSceneIsTheTestedColumn) {
  const SceneConfig s = load_scene(std::string(SEKIRYU_DATA_DIR) + "/scenes/granular-collapse-2d.yaml");
  const Material want = glass_bead_mu_i(30);
  ASSERT_EQ(s.materials.size(), 1u);
  const Material& m = s.materials[0];
  EXPECT_EQ(m.rheology, want.rheology);
  EXPECT_EQ(m.yield, want.yield);
  EXPECT_DOUBLE_EQ(m.phi, want.phi);
  EXPECT_NEAR(m.phi_2, want.phi_2, 1e-9);
  EXPECT_DOUBLE_EQ(m.i0, want.i0);
  EXPECT_DOUBLE_EQ(m.grain_diameter, want.grain_diameter);
  EXPECT_DOUBLE_EQ(m.grain_density, want.grain_density);
  EXPECT_DOUBLE_EQ(m.rho0, want.rho0);
  EXPECT_EQ(s.dimension, 2);
  EXPECT_DOUBLE_EQ(s.dp, 0.0025);
  EXPECT_NEAR(s.t_end, 8 * std::sqrt(0.1 / 9.81), 1e-3);
  EXPECT_NEAR(s.eos.c0, 20 * std::sqrt(9.81 * 0.1), 1e-2);
  EXPECT_EQ(s.viscosity.kind, ViscosityKind::artificial);
  EXPECT_DOUBLE_EQ(s.viscosity.alpha, 0.1);
  EXPECT_EQ(s.viscosity.wall_velocity, WallVelocity::extrapolated);
  EXPECT_EQ(s.walls.pressure, WallPressure::extrapolated);
  EXPECT_EQ(s.density_diffusion.kind, DensityDiffusionKind::fourtakas);
  const ParticleSet p = build_particles(s);
  EXPECT_EQ(p.count(Kind::fluid), 40u * 80u);  // H0 / dp rows of L0 / dp
  double x0 = 0, z0 = 0;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == uint8_t(Kind::fluid)) {
      x0 = std::max(x0, p.pos[i].x);
      z0 = std::max(z0, p.pos[i].z);
    }
  EXPECT_NEAR(x0, 0.2, 1e-9);  // the column's last particles at L0 and H0, as collapse() builds them
  EXPECT_NEAR(z0, 0.1, 1e-9);
  SceneConfig t = s;  // the walls collapse() adds (test::add_floor_and_wall) give the same particles
  t.boundaries.clear();
  test::add_floor_and_wall(t, s.dp, 0.9, 0.15);
  EXPECT_EQ(build_particles(t).size(), p.size());
}

// Deposition (scene key materials[].deposit_speed): with a deposit speed of 0.1 sqrt(g H0) the
// collapsed column comes to rest; without it the capped law lets the deposit creep on.
// Asserted: with deposition the run-out grows by less than 0.5% from 6 to 8 sqrt(H0/g), at
// least 5x less than without (the control, a = 2 only: cheaper). The stopped run-out is printed
// against the published band (docs/validation.md).
TEST_P(GranularCollapse, DepositionStopsTheCreep) {
  const int rows = 20;
  const Knobs k{.device = device()};
  const double vd = 0.1 * std::sqrt(9.81 * 0.1);
  double growth2 = 0;
  for (double a : {0.5, 2.0}) {
    const Collapse c = collapse(a, 0.1, rows, vd, 8, false, false, k);
    const double growth = (c.runout_late - c.runout_mid) / c.runout_mid;
    std::printf("  deposition %.4f m/s, a = %.1f: dL/L0 %.3f at 2.5, %.3f at 6, %.3f at 8 sqrt(H0/g) (%+.2f%% from 6 to 8); H/H0 %.3f\n",
                vd, a, c.runout, c.runout_mid, c.runout_late, 100 * growth, c.height);
    EXPECT_LT(std::abs(growth), 0.005) << "a = " << a;
    if (a > 1) growth2 = std::abs(growth);
  }
  const Collapse ctl = collapse(2.0, 0.1, rows, 0, 8, false, false, k);
  const double gctl = (ctl.runout_late - ctl.runout_mid) / ctl.runout_mid;
  std::printf("  no deposition, a = 2.0: dL/L0 %.3f at 2.5, %.3f at 6, %.3f at 8 sqrt(H0/g) (%+.2f%% from 6 to 8)\n",
              ctl.runout, ctl.runout_mid, ctl.runout_late, 100 * gctl);
  EXPECT_GT(gctl, 5 * growth2);
}

}  // namespace
}  // namespace sekiryu

namespace sekiryu {
namespace {

// Stability at the extremes: a 2-D HBP block (0.1 x 0.05 m, dp 5 mm) released on a floor under
// gravity tilted by the slope; one parameter at a time over the ranges. Each case runs
// 300 steps and must finish with a finite state; the dt and cost table goes to validation.md.
TEST_P(RheologyExtremes, MatrixOfShortRunsStaysFinite) {
  struct Case {
    const char* what;
    double tau_y, nu, m, n, slope;
  };
  const Case base{"base", 100, 1e-3, 100, 1.0, 30};
  std::vector<Case> cases;
  for (double v : {0.0, 1e2, 1e4, 1e5}) { Case c = base; c.what = "tau_y"; c.tau_y = v; cases.push_back(c); }
  for (double v : {1e-6, 1e-2, 10.0}) { Case c = base; c.what = "nu"; c.nu = v; cases.push_back(c); }
  for (double v : {10.0, 1000.0}) { Case c = base; c.what = "m"; c.m = v; cases.push_back(c); }
  for (double v : {0.5, 1.5}) { Case c = base; c.what = "n"; c.n = v; cases.push_back(c); }
  for (double v : {0.0, 60.0}) { Case c = base; c.what = "slope"; c.slope = v; cases.push_back(c); }
  std::printf("  %-6s %8s %8s %6s %4s %5s | %10s %10s %9s %6s\n", "vary", "tau_y", "nu", "m", "n", "slope",
              "dt min", "dt last", "us/step", "vmax");
  for (const Case& c : cases) {
    const double dp = 0.005, H = 0.05, th = c.slope * M_PI / 180.0, rho = 1800;
    SceneConfig s;
    s.file = "<rheology-extremes>";
    s.dimension = 2;
    s.dp = dp;
    s.t_end = 1;
    s.gravity = {9.81 * std::sin(th), 0, -9.81 * std::cos(th)};
    s.eos.c0 = 20 * std::sqrt(9.81 * H);
    s.viscosity.kind = ViscosityKind::laminar;
    Material m;
    m.name = "mud";
    m.rho0 = rho;
    m.rheology = RheologyKind::hbp;
    m.mu = c.nu * rho;
    m.m = c.m;
    m.n = c.n;
    m.tau_y = c.tau_y;
    s.materials.push_back(m);
    FluidBox f;
    f.min = {0.1, 0, dp};
    f.max = {0.2, 0, H};
    s.fluid.push_back(f);
    BoundaryBox floor;
    floor.min = {0, 0, -2 * dp};
    floor.max = {0.6, 0, 0};
    floor.fill = BoxFill::solid;
    s.boundaries.push_back(floor);
    s.domain.min = Vec3d{-0.5, 0, -0.05};
    s.domain.max = Vec3d{1.2, 0, 0.3};
    auto e = make_engine(s, build_particles(s), device());
    double dt_min = 1e30;
    const auto w0 = std::chrono::steady_clock::now();
    ASSERT_NO_THROW({
      for (int k = 0; k < 300; ++k) {
        e->step();
        dt_min = std::min(dt_min, e->dt());
      }
    }) << c.what;
    const double us = 1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count() / 300;
    const ParticleSet p = test::snapshot(*e);
    double vmax = 0;
    bool finite = true;
    for (size_t i = 0; i < p.size(); ++i) {
      finite = finite && std::isfinite(p.rho[i]) && std::isfinite(norm2(to_double(p.vel[i])));
      if (p.kind[i] == 0) vmax = std::max(vmax, std::sqrt(norm2(to_double(p.vel[i]))));
    }
    std::printf("  %-6s %8.0e %8.0e %6.0f %4.1f %5.0f | %10.3e %10.3e %9.1f %6.3f\n", c.what, c.tau_y, c.nu, c.m,
                c.n, c.slope, dt_min, e->dt(), us, vmax);
    EXPECT_TRUE(finite) << c.what;
    EXPECT_LT(vmax, 10.0) << c.what << ": blow-up (a 5 cm block cannot reach 10 m/s in 300 steps)";
  }
}

}  // namespace
}  // namespace sekiryu

namespace sekiryu {
namespace {

// Granular step collapse (thesis 3.4.2, Table 3.2, in the spirit of its set-up): a dry column
// (phi 30) collapses onto an erodible granular bed; the bed's friction angle decides how much
// of it the collapse entrains. Reported: the volume of bed particles moved more than dp.
TEST_P(GranularStepCollapse, WeakBedEntrainsSeveralTimesMore) {
  const int rows = 20;
  double t30 = 0, t10 = 0;
  const double v30 = step_collapse_bed_moved(30, rows, &t30, Knobs{.device = device()});
  const double v10 = step_collapse_bed_moved(10, rows, &t10, Knobs{.device = device()});
  std::printf("  bed area moved more than dp at t = %.3f s: phi_bed 30: %.3e m2/m, phi_bed 10: %.3e m2/m "
              "(ratio %.1f)\n", t30, v30, v10, v30 > 0 ? v10 / v30 : 0.0);
  EXPECT_GT(v10, 1.5 * v30);  // measured 2.1x at 20 rows (docs/validation.md)
  EXPECT_GT(v10, 0.0);
}

}  // namespace
}  // namespace sekiryu

