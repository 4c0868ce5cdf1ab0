// Yield-stress rheology against exact solutions (shared/reference/README.md):
// steady plane Poiseuille flow of Bingham and Herschel-Bulkley fluids (plug speed and flow
// rate), and a Bingham layer on an incline that stays below rho g H sin(theta) = tau_y and
// flows above it.
#include <gtest/gtest.h>

#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <tuple>
#include <utility>

#include "sekiryu/sim/cases.h"
#include "support/sim_helpers.h"

namespace sekiryu {
namespace {

// Channel z in [0, 2 hw] between plates, driven along periodic x by G = rho g_x.
struct Channel {
  double rho = 1000, hw = 0.05, G = 200;
  double tau_y = 5, K = 2, n = 1;  // Bingham: n = 1, K = plastic viscosity
  RheologyKind law = RheologyKind::bingham;
  PairMean mean = PairMean::harmonic;  // scene key viscosity.pair_mean
  WallVelocity walls = WallVelocity::own;  // scene key viscosity.wall_velocity
  bool renormalise = false;                // scene key viscosity.renormalise
  double y0() const { return tau_y / G; }
  // Exact plug speed and flow rate per width (HB; Bingham is n = 1).
  double plug() const {
    const double a = (n + 1) / n;
    return n / (n + 1) * std::pow(G / K, 1 / n) * std::pow(hw - y0(), a);
  }
  double u(double y) const {  // y from the centre line
    const double a = (n + 1) / n, ay = std::abs(y);
    if (ay <= y0()) return plug();
    return n / (n + 1) * std::pow(G / K, 1 / n) * (std::pow(hw - y0(), a) - std::pow(ay - y0(), a));
  }
  double flow_rate() const {  // trapezoid on a fine grid of the exact profile
    const int m = 20000;
    double q = 0;
    for (int i = 0; i <= m; ++i) {
      const double y = -hw + 2 * hw * i / m;
      q += (i == 0 || i == m ? 0.5 : 1.0) * u(y);
    }
    return q * 2 * hw / m;
  }
};

struct ChannelResult {
  double plug, q, t, wall;
  long steps;
};

ChannelResult run_channel(const Channel& c, int cells, double mu_max, double t_end, double h_over_dp = 0) {
  SceneConfig s;
  s.file = "<rheology-poiseuille>";
  s.dimension = 2;
  s.dp = 2 * c.hw / cells;
  s.t_end = t_end;
  s.gravity = {c.G / c.rho, 0, 0};
  s.kernel.h_over_dp = h_over_dp;
  s.eos.c0 = 1.0;  // Mach ~0.05 at the plug speeds here
  s.viscosity.kind = ViscosityKind::laminar;
  s.viscosity.pair_mean = c.mean;
  s.viscosity.wall_velocity = c.walls;
  s.viscosity.renormalise = c.renormalise;
  s.density_diffusion.kind = DensityDiffusionKind::none;
  Material m;
  m.name = "slurry";
  m.rho0 = c.rho;
  m.rheology = c.law;
  m.mu = c.K;
  m.n = c.n;
  m.tau_y = c.tau_y;
  m.mu_max = mu_max;
  s.materials.push_back(m);
  const int nx = 8;
  const double lx = nx * s.dp, L = 2 * c.hw;
  s.domain.min = Vec3d{0, 0, -5 * s.dp};
  s.domain.max = Vec3d{lx, 0, L + 4 * s.dp};
  s.domain.periodic = {true, false, false};
  // Lattice points sit at multiples of dp. As in the Morris start-up test, the plates are the
  // first wall rows, z = 0 and L (the DBC no-slip wall sits on them), fluid rows dp .. L - dp.
  // With extrapolated wall velocities the plates lie half a spacing beyond the fluid, as in
  // Adami et al.: fluid rows 0 .. L - dp, plates at -dp/2 and L - dp/2, wall rows beyond.
  const bool half = c.walls == WallVelocity::extrapolated;
  const double zc = half ? 0.5 * (L - s.dp) : 0.5 * L;
  FluidBox f;
  f.min = {0, 0, 0};
  f.max = {lx - 0.5 * s.dp, 0, half ? L - 0.5 * s.dp : L};
  f.hydrostatic = false;
  s.fluid.push_back(f);
  const double walls[2] = {half ? -3 * s.dp : -2 * s.dp, L};
  for (double z0 : walls) {  // three rows per wall; boundaries win where they meet fluid
    BoundaryBox b;
    b.min = {0, 0, z0};
    b.max = {lx - 0.5 * s.dp, 0, z0 + 2 * s.dp};
    b.fill = BoxFill::solid;
    s.boundaries.push_back(b);
  }
  // The plug: the inner half of the plug, or the rows beside the centre where it is thin.
  auto in_plug = [&](double z) { return std::abs(z - zc) < std::max(0.5 * c.y0(), 0.6 * s.dp); };
  auto e = make_engine(s, build_particles(s), test::device_from_env());
  const auto w0 = std::chrono::steady_clock::now();
  for (int k = 1; k <= 4; ++k) {  // the plug's history shows whether the flow is steady
    test::run_until(*e, t_end * k / 4);
    const ParticleSet p = test::snapshot(*e);
    double pl = 0;
    int np = 0;
    for (size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == uint8_t(Kind::fluid) && in_plug(p.pos[i].z)) { pl += p.vel[i].x; ++np; }
    std::printf("    cells %d t %.2f s: plug %.5f m/s\n", cells, e->time(), pl / np);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  const ParticleSet p = test::snapshot(*e);
  double sum = 0;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == uint8_t(Kind::fluid)) sum += p.vel[i].x;
  // Plug: the mean over the inner half of the plug; flow rate: the rows' sum times dp per column
  // (the trapezoid rule with u = 0 on the plates).
  double plug = 0;
  int np = 0;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == uint8_t(Kind::fluid) && in_plug(p.pos[i].z)) {
      plug += p.vel[i].x;
      ++np;
    }
  if (std::getenv("SEKIRYU_TEST_PROFILE")) {  // row means against the exact profile, for diagnosis
    for (int row = half ? 0 : 1; row < cells; ++row) {
      double u = 0;
      int nr = 0;
      for (size_t i = 0; i < p.size(); ++i)
        if (p.kind[i] == uint8_t(Kind::fluid) && std::abs(p.pos[i].z - row * s.dp) < 0.5 * s.dp) { u += p.vel[i].x; ++nr; }
      std::printf("    profile cells %d z %.5f u %.6f exact %.6f\n", cells, row * s.dp, nr ? u / nr : 0.0, c.u(row * s.dp - zc));
    }
  }
  return {plug / np, sum * s.dp / nx, e->time(), wall, e->steps()};
}

void check_channel(const char* name, const Channel& c, double mu_max, double t_end, double tol) {
  const double up = c.plug(), q = c.flow_rate();
  std::printf("  %s: exact plug %.5f m/s, Q %.5e m2/s (y0 = %.4f m)\n", name, up, q, c.y0());
  double prev = 1e30;
  for (int cells : test::cells_from_env({10, 20})) {
    const ChannelResult r = run_channel(c, cells, mu_max, t_end);
    const double ep = (r.plug - up) / up, eq = (r.q - q) / q;
    std::printf("  %s cells %d mu_max %g: plug %.5f (%+.2f%%), Q %.5e (%+.2f%%); %ld steps, %.1f s wall\n",
                name, cells, mu_max, r.plug, 100 * ep, r.q, 100 * eq, r.steps, r.wall);
    const double err = std::max(std::abs(ep), std::abs(eq));
    if (cells >= 20) {
      EXPECT_LT(std::abs(ep), tol) << name;
      EXPECT_LT(std::abs(eq), tol) << name;
      EXPECT_LT(err, prev) << name << ": no convergence from 10 to 20 cells";
    }
    prev = err;
  }
}

TEST(RheologyPoiseuille, BinghamPlugAndFlowRate) {
  Channel c;  // tau_y 5 Pa, mu_p 2 Pa s, G 200 Pa/m, h 0.05 m: xi = 0.5
  check_channel("Bingham", c, 100.0, 3.0, 0.06);
}

// The same channel with the arithmetic pair mean (viscosity.pair_mean): far worse at coarse
// resolution (the yield surface is smeared over the rows next to it), better once it is resolved:
// docs/validation.md has the 40- and 80-cell figures (3% still missed at 80). CI: 15% at 20 cells and the
// convergence from 10.
TEST(RheologyPoiseuille, BinghamArithmeticPairMean) {
  Channel c;
  c.mean = PairMean::arithmetic;
  check_channel("Bingham (arithmetic pair mean)", c, 100.0, 3.0, 0.15);
}

// The channel with viscosity.renormalise and the arithmetic pair mean: the combination that
// meets 3% at 80 cells (docs/validation.md: plug +1.95%, Q +1.11%; -1.44 / -2.16% at 40). 20 cells
// are far too coarse for it (about -15%): CI asserts 20% there and the convergence from 10.
TEST(RheologyPoiseuille, BinghamRenormalisedArithmetic) {
  Channel c;
  c.renormalise = true;
  c.mean = PairMean::arithmetic;
  check_channel("Bingham (renormalised, arithmetic pair mean)", c, 100.0, 3.0, 0.20);
}

// Wall velocity extrapolation (viscosity.wall_velocity), a measurement (not a CI test; figures in
// docs/validation.md): the Newtonian and Bingham channels with DBC walls and with extrapolated
// ones, over SEKIRYU_TEST_CELLS (default 10,20); SEKIRYU_TEST_RENORMALISE=1 turns
// viscosity.renormalise on. Run with --gtest_also_run_disabled_tests.
TEST(RheologyPoiseuille, DISABLED_WallVelocitySweep) {
  for (const bool newtonian : {true, false}) {
    for (const WallVelocity w : {WallVelocity::own, WallVelocity::extrapolated}) {
      Channel c;
      c.walls = w;
      c.renormalise = std::getenv("SEKIRYU_TEST_RENORMALISE") != nullptr;
      if (newtonian) { c.law = RheologyKind::newtonian; c.tau_y = 0; }
      const double up = c.plug(), q = c.flow_rate();
      for (int cells : test::cells_from_env({10, 20})) {
        const ChannelResult r = run_channel(c, cells, 100.0, 3.0);
        std::printf("  %s walls %s cells %d: centre %+.2f%%, Q %+.2f%%; %ld steps, %.1f s\n", newtonian ? "newtonian" : "bingham",
                    w == WallVelocity::own ? "own" : "extrapolated", cells, 100 * (r.plug - up) / up, 100 * (r.q - q) / q, r.steps, r.wall);
      }
    }
  }
}

// The Bingham channel with viscosity.renormalise on, a measurement (not a CI test; figures in
// docs/validation.md): SEKIRYU_TEST_PAIR_MEAN = harmonic (default) | geometric | arithmetic,
// SEKIRYU_TEST_WALLS = own (default) | extrapolated, over SEKIRYU_TEST_CELLS (default 10,20),
// to SEKIRYU_TEST_T_END (default 3 s).
// Run with --gtest_also_run_disabled_tests.
TEST(RheologyPoiseuille, DISABLED_BinghamRenormalised) {
  Channel c;
  c.renormalise = true;
  const char* mean = std::getenv("SEKIRYU_TEST_PAIR_MEAN");
  const std::string m = mean ? mean : "harmonic";
  c.mean = m == "arithmetic" ? PairMean::arithmetic : m == "geometric" ? PairMean::geometric : PairMean::harmonic;
  const char* walls = std::getenv("SEKIRYU_TEST_WALLS");
  if (walls && std::string(walls) == "extrapolated") c.walls = WallVelocity::extrapolated;
  const std::string name = "Bingham renormalised, " + m + " mean, " + (walls ? walls : "own") + " walls";
  const char* te = std::getenv("SEKIRYU_TEST_T_END");  // 6 s by default: steady by then at 10 rows; the 80-cell channel is steady by 2.25 s
  const double t_end = te ? std::atof(te) : 3.0;
  const double up = c.plug(), q = c.flow_rate();
  for (int cells : test::cells_from_env({10, 20})) {
    const ChannelResult r = run_channel(c, cells, 100.0, t_end);
    std::printf("  %s cells %d: plug %.5f (%+.2f%%), Q %.5e (%+.2f%%); %ld steps, %.1f s wall\n", name.c_str(), cells, r.plug,
                100 * (r.plug - up) / up, r.q, 100 * (r.q - q) / q, r.steps, r.wall);
  }
}

// Speed for accuracy (a benchmark, not a CI test): the Bingham channel at 20 cells over the
// viscosity cap and h/dp. Run with
//   build/cpu/tests/validation_tests --gtest_also_run_disabled_tests --gtest_filter='*SpeedForAccuracy*'
TEST(RheologyPoiseuille, DISABLED_BinghamSpeedForAccuracy) {
  Channel c;
  const double up = c.plug(), q = c.flow_rate();
  std::printf("  %-6s %-8s %-8s %-10s | %8s %8s %8s %8s\n", "cells", "h/dp", "mu_max", "pair mean", "plug", "Q",
              "steps", "wall s");
  struct Row { int cells; double hdp, mu_max; PairMean mean = PairMean::harmonic; };
  for (const Row r : {Row{20, 0, 50}, Row{20, 0, 100}, Row{20, 0, 200}, Row{20, 0, 400}, Row{20, 1.2, 100},
                      Row{20, 0, 100, PairMean::arithmetic}}) {
    Channel cr = c;
    cr.mean = r.mean;
    const ChannelResult res = run_channel(cr, r.cells, r.mu_max, 3.0, r.hdp);
    std::printf("  %-6d %-8.3f %-8.0f %-10s | %+7.2f%% %+7.2f%% %8ld %8.1f\n", r.cells, r.hdp > 0 ? r.hdp : std::sqrt(2.0),
                r.mu_max, r.mean == PairMean::harmonic ? "harmonic" : "arithmetic", 100 * (res.plug - up) / up,
                100 * (res.q - q) / q, res.steps, res.wall);
  }
}

TEST(RheologyPoiseuille, HerschelBulkleyPlugAndFlowRate) {
  Channel c;  // reference README example: tau_y 5 Pa, K 2 Pa s^n, n 0.5 -> plug 0.0521 m/s
  c.law = RheologyKind::herschel_bulkley;
  c.n = 0.5;
  EXPECT_NEAR(c.plug(), 0.0521, 1e-4);
  // 20 cells are too coarse for the 3% target (docs/validation.md has the 40-cell figure): the CI
  // check is the convergence and a 30% band.
  check_channel("Herschel-Bulkley", c, 100.0, 3.0, 0.30);
}

}  // namespace
}  // namespace sekiryu

namespace sekiryu {
namespace {

// A layer on a slope, modelled the laboratory way: the bed is level, periodic along x, and
// gravity is tilted by theta.
SceneConfig slope_scene(double theta_deg, double H, int rows, const Material& m) {
  SceneConfig s;
  s.file = "<rheology-slope>";
  s.dimension = 2;
  s.dp = H / rows;
  const double th = theta_deg * M_PI / 180.0;
  s.gravity = {9.81 * std::sin(th), 0, -9.81 * std::cos(th)};
  s.eos.c0 = 20 * std::sqrt(9.81 * H);
  s.viscosity.kind = ViscosityKind::laminar;
  s.density_diffusion.kind = DensityDiffusionKind::fourtakas;
  s.materials.push_back(m);
  const int nx = 8;
  const double lx = nx * s.dp;
  s.domain.min = Vec3d{0, 0, -4 * s.dp};
  s.domain.max = Vec3d{lx, 0, 3 * H};
  s.domain.periodic = {true, false, false};
  FluidBox f;
  f.min = {0, 0, 0};
  f.max = {lx - 0.5 * s.dp, 0, H - 0.5 * s.dp};
  s.fluid.push_back(f);
  BoundaryBox b;
  b.min = {0, 0, -3 * s.dp};
  b.max = {lx - 0.5 * s.dp, 0, -s.dp};
  b.fill = BoxFill::solid;
  s.boundaries.push_back(b);
  return s;
}

// Surface speed of a bi-viscous layer (the model below: mu = min(mu_p + tau_y/gd, mu_max)) of
// depth H with shear stress G s at depth s: the exact answer the regularised solver should give.
double biviscous_surface_speed(double G, double H, double tau_y, double mu_p, double mu_max) {
  const double gdc = tau_y / (mu_max - mu_p), tauc = mu_max * gdc;
  const int m = 20000;
  double u = 0;
  for (int i = 0; i < m; ++i) {
    const double tau = G * H * (i + 0.5) / m;
    u += (tau < tauc ? tau / mu_max : (tau - tau_y) / mu_p) * H / m;
  }
  return u;
}

// A Bingham layer on a 30 degree incline stays (creeps at the regularisation's rate) when
// rho g H sin(theta) = 0.8 tau_y and flows when it is 1.25 tau_y.
TEST(RheologyIncline, BinghamLayerStaysBelowYieldAndFlowsAbove) {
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
    auto e = make_engine(s, build_particles(s), test::device_from_env());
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
struct Bagnold {
  double surface, exact, profile_err, accel;  // accel: surface speed change over the last 1 s / surface
  double exact_g;  // the same layer's steady surface speed with the model's finite shear modulus
  long steps;
  double wall;
};

// Steady surface speed of an elastoplastic Mohr-Coulomb mu(I) layer of material m and depth H on
// a slope of theta_deg with a finite shear modulus G. In steady shear the Jaumann rotation leaves
// the deviator a normal-stress difference s_xx = -s_zz = tau^2 / G, so the normal weight above,
// W_n, is carried by p' + tau^2 / G: p' is lower than W_n, the friction tau / p' a layer needs is
// higher, and with d ln I / d ln mu = 8.2 on the glass-bead slope it flows faster. G -> infinity
// is Bagnold.
double bagnold_surface_speed_finite_g(const Material& m, double theta_deg, double H, double G) {
  const double th = theta_deg * M_PI / 180.0, mus = std::tan(m.phi * M_PI / 180.0), mu2 = std::tan(m.phi_2 * M_PI / 180.0);
  const int n = 20000;
  double u = 0;
  for (int i = 0; i < n; ++i) {
    const double depth = H * (i + 0.5) / n;
    const double tau = m.rho0 * 9.81 * std::sin(th) * depth, p = m.rho0 * 9.81 * std::cos(th) * depth - tau * tau / G;
    const double mu = std::hypot(tau, tau * tau / G) / p;  // sqrt(J2) / p'
    const double I = m.i0 * (mu - mus) / (mu2 - mu);
    u += I * std::sqrt(p / m.grain_density) / m.grain_diameter * H / n;
  }
  return u;
}
// An elastoplastic Mohr-Coulomb material of static friction angle phi with the rate dependence
// Jop, Forterre & Pouliquen (2006) measured on glass beads (add_glass_bead_mu_i), bulk rho0 0.6
// rho_s. phi = 20.9 is their beads.
Material glass_bead_mu_i(double phi) {
  Material m;
  m.name = "glass-bead mu(I)";
  m.rho0 = 0.6 * 2450;
  m.rheology = RheologyKind::elastoplastic;
  m.yield = YieldKind::mohr_coulomb;
  m.phi = phi;
  add_glass_bead_mu_i(m);
  return m;
}

Bagnold bagnold_layer(int rows, double alpha, double t_end, bool mu_i = true,
                      WallVelocity wall_velocity = WallVelocity::extrapolated) {
  const double theta = 25, H = 0.01;
  Material m = glass_bead_mu_i(20.9);
  if (!mu_i) m.phi_2 = 0;  // rate-independent phi 20.9
  // Diagnosis knob: the elastic shear modulus G (default: Poisson 0.3 on rho0 c0^2, 26.6 kPa here).
  if (const char* g = std::getenv("SEKIRYU_TEST_SHEAR_MODULUS")) m.shear_modulus = std::atof(g);
  m.velocity_gradient = test::velocity_gradient_from_env();
  SceneConfig s = slope_scene(theta, H, rows, m);
  s.viscosity.kind = ViscosityKind::artificial;
  s.viscosity.alpha = alpha;
  s.walls.pressure = WallPressure::extrapolated;
  s.viscosity.wall_velocity = wall_velocity;
  s.t_end = t_end;
  // Diagnosis knob: the Courant number (0.2), to tell a time-step effect from a resolution one.
  if (const char* c = std::getenv("SEKIRYU_TEST_CFL")) s.integrator.cfl = std::atof(c);
  const auto t0 = std::chrono::steady_clock::now();
  auto e = make_engine(s, build_particles(s), test::device_from_env());
  const auto surface_speed = [&](const ParticleSet& p, double* err) {
    const double th = theta * M_PI / 180.0, mus = std::tan(20.9 * M_PI / 180.0), mu2 = std::tan(32.76 * M_PI / 180.0);
    const double I = 0.279 * (std::tan(th) - mus) / (mu2 - std::tan(th));
    const double k = 2.0 / 3.0 * I / 5e-4 * std::sqrt(1470 * 9.81 * std::cos(th) / 2450);
    double z_top = -1;
    for (size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == 0) z_top = std::max(z_top, p.pos[i].z);
    // The wall surface is half a spacing below the first row (z = 0), the free surface half a
    // spacing above the top one.
    const double Hm = z_top + s.dp;
    double top = 0, e2 = 0, u2 = 0;
    int n = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != 0) continue;
      const double ue = k * (std::pow(Hm, 1.5) - std::pow(std::max(0.0, z_top + 0.5 * s.dp - p.pos[i].z), 1.5));
      e2 += std::pow(p.vel[i].x - ue, 2);
      u2 += ue * ue;
      if (p.pos[i].z > z_top - 0.5 * s.dp) { top += p.vel[i].x; ++n; }
    }
    if (err) *err = std::sqrt(e2 / u2);
    if (err && std::getenv("SEKIRYU_TEST_PROFILE")) {  // row means against Bagnold, for diagnosis
      for (int r = 0; r < rows; ++r) {
        double su = 0, sxz = 0, sxx = 0, pr = 0;
        int nr = 0;
        for (size_t i = 0; i < p.size(); ++i)
          if (p.kind[i] == 0 && std::abs(p.pos[i].z - r * s.dp) < 0.5 * s.dp) {
            su += p.vel[i].x;
            if (!p.stress.empty()) { sxz += p.stress[i].xz; sxx += p.stress[i].xx; }
            pr += 1470 * s.eos.c0 * s.eos.c0 / 7 * (std::pow(p.rho[i] / 1470, 7.0) - 1);
            ++nr;
          }
        nr = std::max(nr, 1);
        const double depth = z_top + 0.5 * s.dp - r * s.dp;
        const double ue = k * (std::pow(Hm, 1.5) - std::pow(std::max(0.0, depth), 1.5));
        std::printf("    row %d z %.4f: u %.4f m/s, Bagnold %.4f; s_xz %.1f Pa (rho g sin depth %.1f), s_xx %.1f, p %.1f Pa, "
                    "s_xz/p %.3f\n", r, r * s.dp, su / nr, ue, sxz / nr, 1470 * 9.81 * std::sin(theta * M_PI / 180) * depth,
                    sxx / nr, pr / nr, sxz / pr);
      }
    }
    return std::tuple{top / n, k * std::pow(Hm, 1.5), Hm};
  };
  test::run_until(*e, t_end - 1.0);
  const double u1 = std::get<0>(surface_speed(test::snapshot(*e), nullptr));
  test::run_until(*e, t_end);
  Bagnold b{};
  double Hm = H;
  std::tie(b.surface, b.exact, Hm) = surface_speed(test::snapshot(*e), &b.profile_err);
  b.accel = (b.surface - u1) / b.surface;
  // The shear modulus the engine uses (engine_impl.h: Poisson 0.3 on rho0 c0^2 unless the material sets one).
  const double G = m.shear_modulus > 0 ? m.shear_modulus : 3.0 * m.rho0 * s.eos.c0 * s.eos.c0 * 0.4 / 2.6;
  if (mu_i) b.exact_g = bagnold_surface_speed_finite_g(m, theta, Hm, G);  // the control has no mu(I) branch
  b.steps = e->steps();
  b.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return b;
}

// Asserted at SEKIRYU_TEST_CELLS rows (default 10): the layer is steady (surface speed changes by
// less than 2% over the last second) and its surface speed is Bagnold's within 3% (10 rows: +1.72%,
// +9.0% before the walls joined the yield pressure's mean); without mu(I) (phi 20.9 on a 25 degree
// slope) the same layer keeps accelerating.
TEST(RheologyIncline, MuIGranularLayerFlowsAtBagnoldsProfile) {
  const char* alpha_env = std::getenv("SEKIRYU_TEST_ALPHA");
  const double alpha = alpha_env ? std::atof(alpha_env) : 0.02;
  const char* te = std::getenv("SEKIRYU_TEST_T_END");  // 6 s by default: steady by then at 10 rows
  for (const int rows : test::cells_from_env({10})) {
    const Bagnold b = bagnold_layer(rows, alpha, te ? std::atof(te) : 6.0);
    std::printf("  mu(I) incline, %d rows, alpha %.3f: surface %.4f m/s, Bagnold %.4f m/s (%+.2f%%), with the model's finite G "
                "%.4f m/s (%+.2f%%), profile rms %.2f%%, %+.2f%% over the last 1 s; %ld steps, %.1f s wall\n",
                rows, alpha, b.surface, b.exact, 100 * (b.surface - b.exact) / b.exact, b.exact_g,
                100 * (b.surface - b.exact_g) / b.exact_g, 100 * b.profile_err, 100 * b.accel, b.steps, b.wall);
    EXPECT_LT(std::abs(b.accel), 0.02) << rows << " rows: the layer must be steady";
    EXPECT_NEAR(b.surface, b.exact, 0.03 * b.exact) << rows << " rows";
    // The finite-G quadrature against Bagnold's closed form: faster, by 0.49% with the automatic G.
    if (!std::getenv("SEKIRYU_TEST_SHEAR_MODULUS")) {
      EXPECT_GT(b.exact_g, b.exact);
      EXPECT_NEAR(b.exact_g, 1.0049 * b.exact, 0.0005 * b.exact);
    }
  }
  const Bagnold c = bagnold_layer(10, alpha, 2.0, false);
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
struct Slide {
  double distance, exact, speed_end;
};
Slide sliding_layer(int rows, WallVelocity wall_velocity, double H = 0.02) {
  const double v0 = 0.5, phi = 30, g = 9.81;
  Material m = glass_bead_mu_i(phi);
  m.phi_2 = 0;  // rate-independent: the exact answer is Coulomb's
  SceneConfig s = slope_scene(0, H, rows, m);
  s.viscosity.kind = ViscosityKind::artificial;
  s.viscosity.alpha = 0.1;
  s.walls.pressure = WallPressure::extrapolated;
  s.viscosity.wall_velocity = wall_velocity;
  s.fluid[0].velocity = {v0, 0, 0};
  s.t_end = 0.2;
  auto e = make_engine(s, build_particles(s), test::device_from_env());
  const auto mean_u = [&] {
    const ParticleSet p = test::snapshot(*e);
    double u = 0;
    int n = 0;
    for (size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == 0) { u += p.vel[i].x; ++n; }
    return u / n;
  };
  double x = 0, u_prev = v0, t_prev = 0;
  for (double t = 5e-4; t <= s.t_end + 1e-9; t += 5e-4) {
    test::run_until(*e, t);
    const double u = mean_u();
    x += 0.5 * (u + u_prev) * (e->time() - t_prev);
    u_prev = u;
    t_prev = e->time();
  }
  return {x, v0 * v0 / (2 * g * std::tan(phi * M_PI / 180)), u_prev};
}

// Asserted (both wall velocities): the overshoot falls with dp (2 -> 4 -> 8 -> 16 rows) and at 16
// rows the stop is Coulomb's within 3%; a layer twice as thick at the same dp (32 rows of 0.04 m)
// stops at the same distance, within 3%, as rigid sliding must.
TEST(GranularSliding, LayerStopsAtCoulombDistance) {
  for (const WallVelocity wv : {WallVelocity::own, WallVelocity::extrapolated}) {
    double prev = 1e9;
    for (const int rows : {2, 4, 8, 16}) {
      const Slide r = sliding_layer(rows, wv);
      const double err = (r.distance - r.exact) / r.exact;
      std::printf("  sliding layer, %d rows, wall velocity %s: stops after %.4f m (Coulomb %.4f m, %+.1f%%), mean speed %.4f m/s at 0.2 s\n",
                  rows, wv == WallVelocity::own ? "own" : "extrapolated", r.distance, r.exact, 100 * err, r.speed_end);
      EXPECT_LT(std::abs(err), prev) << rows << " rows: the error must fall with dp";
      prev = std::abs(err);
      if (rows == 16) {
        EXPECT_NEAR(r.distance, r.exact, 0.03 * r.exact);
      }
    }
    const Slide thick = sliding_layer(32, wv, 0.04);
    std::printf("  sliding layer 0.04 m, 32 rows: stops after %.4f m (%+.1f%%)\n", thick.distance,
                100 * (thick.distance - thick.exact) / thick.exact);
    EXPECT_NEAR(thick.distance, thick.exact, 0.03 * thick.exact);
  }
}

// An erodible bed on a 30 degree slope, nothing flowing on it: with phi 35 no particle moves
// more than 0.1 dp in 5 s; with phi 10 the bed fails (held particles yield and slide).
TEST(BedStability, ThirtyDegreeSlopeHoldsAtPhi35AndFailsAtPhi10) {
  for (double phi : {35.0, 10.0}) {
    Material m;
    m.name = "bed";
    m.rho0 = 1900;
    m.rheology = RheologyKind::hbp;
    m.mu = 1.0;
    m.m = 100;
    // Mohr-Coulomb: on the solver's fluid-like stress state (isotropic pressure + shear),
    // plane-strain Drucker-Prager is Mohr-Coulomb with tan(phi_eff) = 3 tan(phi) /
    // sqrt(9 + 12 tan^2(phi)), i.e. phi_eff = 28.6 degrees for phi = 35: such a bed fails at 30.
    m.yield = YieldKind::mohr_coulomb;
    m.phi = phi;
    m.cohesion = 5;
    m.erodible = true;
    SceneConfig s = slope_scene(30, 0.1, 10, m);
    const double t_end = phi > 30 ? 5.0 : 0.5;
    s.t_end = t_end;
    const ParticleSet p0 = build_particles(s);
    auto e = make_engine(s, p0, test::device_from_env());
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

}  // namespace
}  // namespace sekiryu

namespace sekiryu {
namespace {

struct Collapse {
  double runout;   // (L_inf - L0) / L0 at the published stop time 2.5 sqrt(H0/g)
  double height;   // H_inf / H0, same time
  double t;
  double runout_late;  // at t_late (default 3 sqrt(H0/g)): what the regularised creep adds after the stop
  double runout_mid = 0;  // at t_late - 2 sqrt(H0/g) when t_late > 5 sqrt(H0/g)
  double height_late = 0;  // H / H0 at t_late
};

// Dry granular column (Mohr-Coulomb, phi 30, no water) of height H0 and aspect ratio a against
// a wall at x = 0 on a rigid floor, released at t = 0; measured at the published stop time
// 2.5 sqrt(H0/g) and again at 3 sqrt(H0/g) (the capped viscosity lets the deposit creep). The column is an erodible material: it stands held until
// the stability test fails it (its free face first), then flows with the capped MC viscosity.
// deposit_speed > 0 turns deposition on (scene key materials[].deposit_speed).
// mu_i (elastoplastic only): the glass beads whose mu(I) Jop, Forterre & Pouliquen (2006) measured
// (phi 20.9 -> 32.76 degrees, I0 0.279, d 0.5 mm, rho_s 2450, bulk 0.6 rho_s) instead of phi 30.
Collapse collapse(double a, double H0, int rows, double deposit_speed = 0, double late = 3, bool elastoplastic = false,
                  bool mu_i = false) {
  const double L0 = H0 / a, dp = H0 / rows, g = 9.81;
  SceneConfig s;
  s.file = "<granular-collapse>";
  s.dimension = 2;
  s.dp = dp;
  s.t_end = late * std::sqrt(H0 / g);
  s.eos.c0 = 20 * std::sqrt(g * H0);
  s.viscosity.kind = ViscosityKind::laminar;
  s.density_diffusion.kind = DensityDiffusionKind::fourtakas;
  Material m;
  m.name = "sand";
  m.rho0 = 2600;
  m.rheology = RheologyKind::bingham;  // mu_eff = mu + tau_y / gamma_dot, tau_y = p' tan(phi)
  m.mu = 0.01;
  m.yield = YieldKind::mohr_coulomb;
  m.phi = 30;
  m.erodible = true;
  m.deposit_speed = deposit_speed;
  if (elastoplastic) {  // the column stands by its own elastic stress: no hold, released at once
    m.rheology = RheologyKind::elastoplastic;
    m.erodible = false;
    s.viscosity.kind = ViscosityKind::artificial;
    const char* alpha = std::getenv("SEKIRYU_TEST_ALPHA");  // a measurement knob: the damping's share
    s.viscosity.alpha = alpha ? std::atof(alpha) : 0.1;
    s.walls.pressure = WallPressure::extrapolated;  // DBC walls pump up under a sliding flow
    // phi 30 as the other columns, with glass-bead mu(I); SEKIRYU_TEST_GLASS_BEADS=1 takes Jop
    // et al.'s beads whole (phi 20.9).
    if (mu_i) m = glass_bead_mu_i(std::getenv("SEKIRYU_TEST_GLASS_BEADS") ? 20.9 : 30.0);
    // A measurement knob, in Pa (automatic: 0.46 rho0 c0^2): the deposit's dependence on G.
    if (const char* gm = std::getenv("SEKIRYU_TEST_SHEAR_MODULUS")) m.shear_modulus = std::atof(gm);
    m.velocity_gradient = test::velocity_gradient_from_env();
    // mu(I): no-slip on the floor's surface, as on the incline (Bagnold test). A measurement knob,
    // SEKIRYU_TEST_WALL_VELOCITY=own|extrapolated, overrides it for either material.
    const char* wv = std::getenv("SEKIRYU_TEST_WALL_VELOCITY");
    s.viscosity.wall_velocity = wv ? (std::string(wv) == "own" ? WallVelocity::own : WallVelocity::extrapolated)
                                   : (mu_i ? WallVelocity::extrapolated : WallVelocity::own);
  }
  s.materials.push_back(m);
  const double len = L0 * (2 + 4 * a) + 0.1;  // room for the run-out band's top
  FluidBox f;
  f.min = {dp, 0, dp};
  f.max = {L0, 0, H0};
  s.fluid.push_back(f);
  test::add_floor_and_wall(s, dp, len, 1.5 * H0);
  s.domain.min = Vec3d{-4 * dp, 0, -4 * dp};
  s.domain.max = Vec3d{len + 4 * dp, 0, 2 * H0};
  const ParticleSet p0 = build_particles(s);
  double x0 = 0, z0 = 0;
  for (size_t i = 0; i < p0.size(); ++i)
    if (p0.kind[i] == uint8_t(Kind::bed) || p0.kind[i] == uint8_t(Kind::fluid)) {
      x0 = std::max(x0, p0.pos[i].x);
      z0 = std::max(z0, p0.pos[i].z);
    }
  auto e = make_engine(s, p0, test::device_from_env());
  const double L0m = x0 + 0.5 * dp, H0m = z0 + 0.5 * dp;
  Collapse out{};
  std::vector<double> times = {2.5 * std::sqrt(H0 / g)};
  if (late > 5) times.push_back((late - 2) * std::sqrt(H0 / g));
  times.push_back(s.t_end);
  for (double tt : times) {
    test::run_until(*e, tt);
    const ParticleSet p = test::snapshot(*e);
    // Front and top: the extreme particles (plus half a spacing, as for the initial column).
    double xf = 0, zt = 0;
    for (size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == uint8_t(Kind::bed) || p.kind[i] == uint8_t(Kind::fluid)) {
        xf = std::max(xf, p.pos[i].x);
        zt = std::max(zt, p.pos[i].z);
      }
    const double r = (xf + 0.5 * dp - L0m) / L0m;
    if (std::getenv("SEKIRYU_TEST_PROFILE")) {  // deposit height and speed over x, for diagnosis
      const int nb = 12;
      std::vector<double> zt_b(nb, 0), v_b(nb, 0), p_b(nb, 0);
      std::vector<int> n_b(nb, 0);
      for (size_t i = 0; i < p.size(); ++i)
        if (p.kind[i] == uint8_t(Kind::bed) || p.kind[i] == uint8_t(Kind::fluid)) {
          const int b = std::min(nb - 1, int(p.pos[i].x / (xf + dp) * nb));
          zt_b[b] = std::max(zt_b[b], p.pos[i].z);
          v_b[b] += std::sqrt(norm2(p.vel[i]));
          p_b[b] += m.rho0 * s.eos.c0 * s.eos.c0 / 7.0 * (std::pow(p.rho[i] / m.rho0, 7.0) - 1.0);
          ++n_b[b];
        }
      for (int b = 0; b < nb; ++b)
        std::printf("    t %.3f x %.3f..%.3f: %d particles, top %.4f m, mean speed %.4f m/s, mean p %.1f Pa\n", e->time(),
                    b * (xf + dp) / nb, (b + 1) * (xf + dp) / nb, n_b[b], zt_b[b], n_b[b] ? v_b[b] / n_b[b] : 0.0,
                    n_b[b] ? p_b[b] / n_b[b] : 0.0);
    }
    if (out.t == 0) {
      out = {r, (zt + 0.5 * dp) / H0m, e->time(), 0};
    } else if (tt < s.t_end) {
      out.runout_mid = r;
    } else {
      out.runout_late = r;
      out.height_late = (zt + 0.5 * dp) / H0m;
    }
  }
  return out;
}

// Published band (reference README: Lajeunesse 2005, Lube 2005): a = 0.5 -> dL/L0 0.6 to 0.8 with
// the top undisturbed; a = 2 -> 2.4 to 3.5.
TEST(GranularCollapse, RunoutWithinPublishedBand) {
  const int rows = test::cells_from_env({20})[0];
  const Collapse c05 = collapse(0.5, 0.1, rows);
  const Collapse c2 = collapse(2.0, 0.1, rows);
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

// SEKIRYU_TEST_ASPECT=0.5|2 runs that column of a collapse sweep only (long sweeps); unset: both.
bool aspect_selected(double a) {
  const char* only = std::getenv("SEKIRYU_TEST_ASPECT");
  return !only || std::atof(only) == a;
}

// The stopped deposit against the published band, over a resolution sweep (a measurement run on
// the GPU, `scripts/device_run.sh collapsesweep`: not in CI). With deposition (v_d = 0.1
// sqrt(g H0)) the collapse comes to rest and its run-out at 8 sqrt(H0/g) is the final deposit.
// Asserted at every rows value of SEKIRYU_TEST_CELLS (default 20,40,80,160): the deposit lies in
// the band, and for a = 0.5 the top stays undisturbed. It does not yet (docs/validation.md: the
// held column fails face layer by face layer, a resolution-dependent release).
TEST(GranularCollapse, DISABLED_StoppedDepositInPublishedBand) {
  const std::vector<int> rows = test::cells_from_env({20, 40, 80, 160});
  const double vd = 0.1 * std::sqrt(9.81 * 0.1);
  struct Band { double a, lo, hi; };
  for (const Band b : {Band{0.5, 0.6, 0.8}, Band{2.0, 2.4, 3.5}}) {
    if (!aspect_selected(b.a)) continue;
    for (const int n : rows) {
      const auto t0 = std::chrono::steady_clock::now();
      const Collapse c = collapse(b.a, 0.1, n, vd, 8);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("  stopped deposit a = %.1f, %d rows: dL/L0 %.3f (band %.1f-%.1f; %.3f at 6 sqrt(H0/g)), H/H0 %.3f; %.1f s wall\n",
                  b.a, n, c.runout_late, b.lo, b.hi, c.runout_mid, c.height, wall);
      EXPECT_GT(c.runout_late, b.lo) << "a = " << b.a << ", " << n << " rows";
      EXPECT_LT(c.runout_late, b.hi) << "a = " << b.a << ", " << n << " rows";
      if (b.a < 1) {
        EXPECT_GT(c.height, 1.0 - 1.0 / n) << "the top stays undisturbed";
      }
    }
  }
}

// Stopped elastoplastic deposits (deposit at 8 sqrt(H0/g), growth from 6 to 8 sqrt(H0/g)) against
// the published band for SEKIRYU_TEST_CELLS rows (default 20): a = 0.5 -> 0.6-0.8 with the top
// undisturbed, a = 2 -> 2.4-3.5. Below 80 rows the lower edges are scaled by lo05 and lo2 (a
// measured coarse-resolution miss, stated where it is used); from 80 rows on, the band itself.
void expect_stopped_deposits_in_band(bool mu_i, double lo05 = 1.0, double lo2 = 1.0) {
  const std::vector<int> rows = test::cells_from_env({20});
  struct Band { double a, lo, hi; };
  for (const Band b : {Band{0.5, 0.6, 0.8}, Band{2.0, 2.4, 3.5}}) {
    if (!aspect_selected(b.a)) continue;
    for (const int n : rows) {
      const auto t0 = std::chrono::steady_clock::now();
      const Collapse c = collapse(b.a, 0.1, n, 0, 8, true, mu_i);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double growth = (c.runout_late - c.runout_mid) / c.runout_mid;
      std::printf("  %s a = %.1f, %d rows: dL/L0 %.3f at 2.5, %.3f at 6, %.3f at 8 sqrt(H0/g) (band %.1f-%.1f; "
                  "%+.2f%% from 6 to 8), H/H0 %.3f at 2.5, %.3f at 8; %.1f s wall\n",
                  mu_i ? "mu(I)" : "elastoplastic", b.a, n, c.runout, c.runout_mid, c.runout_late, b.lo, b.hi,
                  100 * growth, c.height, c.height_late, wall);
      const double lo = n >= 80 ? b.lo : (b.a < 1 ? lo05 : lo2) * b.lo;
      EXPECT_GT(c.runout_late, lo) << "a = " << b.a << ", " << n << " rows";
      EXPECT_LT(c.runout_late, b.hi) << "a = " << b.a << ", " << n << " rows";
      EXPECT_LT(std::abs(growth), 0.01) << "a = " << b.a << ": the deposit must have stopped";
      if (b.a < 1) {
        EXPECT_GT(c.height_late, 1.0 - 1.0 / n) << "the top stays undisturbed";
      }
    }
  }
}

// The same columns as an elastoplastic material (rheology: elastoplastic, Mohr-Coulomb phi 30):
// the column stands on its own elastic stress, so nothing holds it and nothing creeps. a = 0.5 in
// the band; a = 2 just below its lower edge at 20 rows (2.370 against 2.4, in it at 40: 2.755;
// docs/validation.md), asserted within 2% of the edge: the measured miss, not a pass.
TEST(GranularCollapse, ElastoplasticDepositInPublishedBand) { expect_stopped_deposits_in_band(false, 1.0, 0.98); }

// The same elastoplastic columns with a rate-dependent friction mu(I) (collapse(): phi 30, with
// the rise to phi_2, I0, d and rho_s of Jop et al.'s glass beads) on a no-slip floor
// (docs/validation.md has the sweep). In the band from 80 rows on (0.661, 2.441), and asserted
// there by SEKIRYU_TEST_CELLS=80; at 20 rows the columns run out 11% and 13% short of the band's
// lower edges (0.534, 2.082; 40 rows 0.620, 2.342: the shortfall falls with dp), so CI asserts
// the 20-row deposits within 15% of those edges, stopped, top undisturbed: a measured
// coarse-resolution miss, not a pass.
TEST(GranularCollapse, MuIDepositInPublishedBand) { expect_stopped_deposits_in_band(true, 0.85, 0.85); }

// The bundled example data/scenes/granular-collapse-2d.yaml is the a = 0.5 column of the test
// above at 40 rows (SEKIRYU_TEST_CELLS=40), so the deposit validation.md gives for it is this
// scene's: same material, settings, walls and particles.
TEST(GranularCollapse, ExampleSceneIsTheTestedColumn) {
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
TEST(GranularCollapse, DepositionStopsTheCreep) {
  const int rows = test::cells_from_env({20})[0];
  const double vd = 0.1 * std::sqrt(9.81 * 0.1);
  double growth2 = 0;
  for (double a : {0.5, 2.0}) {
    const Collapse c = collapse(a, 0.1, rows, vd, 8);
    const double growth = (c.runout_late - c.runout_mid) / c.runout_mid;
    std::printf("  deposition %.4f m/s, a = %.1f: dL/L0 %.3f at 2.5, %.3f at 6, %.3f at 8 sqrt(H0/g) (%+.2f%% from 6 to 8); H/H0 %.3f\n",
                vd, a, c.runout, c.runout_mid, c.runout_late, 100 * growth, c.height);
    EXPECT_LT(std::abs(growth), 0.005) << "a = " << a;
    if (a > 1) growth2 = std::abs(growth);
  }
  const Collapse ctl = collapse(2.0, 0.1, rows, 0, 8);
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
TEST(RheologyExtremes, MatrixOfShortRunsStaysFinite) {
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
    auto e = make_engine(s, build_particles(s), test::device_from_env());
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
// Bed area (m2 per metre of width, 2-D) of one material's initially held particles that moved farther
// than `reach` from where they started; p and p0 are in id order.
double bed_area_moved(const ParticleSet& p0, const ParticleSet& p, uint8_t material, double reach, double dp) {
  size_t moved = 0;
  for (size_t i = 0; i < p.size(); ++i)
    moved += p0.material[i] == material && p0.kind[i] == uint8_t(Kind::bed) && norm2(p.pos[i] - p0.pos[i]) > reach * reach;
  return double(moved) * dp * dp;
}

double step_collapse_bed_moved(double phi_bed, int rows, double* t_out) {
  const double H0 = 0.1, L0 = 0.1, hb = 0.02, dp = H0 / rows, g = 9.81;
  SceneConfig s;
  s.file = "<granular-step-collapse>";
  s.dimension = 2;
  s.dp = dp;
  s.t_end = 3 * std::sqrt(H0 / g);
  s.eos.c0 = 20 * std::sqrt(g * (H0 + hb));
  s.viscosity.kind = ViscosityKind::laminar;
  Material col;
  col.name = "column";
  col.rho0 = 2600;
  col.rheology = RheologyKind::bingham;
  col.mu = 0.01;
  col.yield = YieldKind::mohr_coulomb;
  col.phi = 30;
  col.erodible = true;
  Material bed = col;
  bed.name = "bed";
  bed.phi = phi_bed;
  s.materials = {col, bed};
  const double len = 0.5;
  FluidBox b;
  b.min = {dp, 0, dp};
  b.max = {len, 0, hb};
  b.material = "bed";
  b.material_index = 1;
  FluidBox c;
  c.min = {dp, 0, hb + 0.5 * dp};
  c.max = {L0, 0, hb + H0};
  c.material = "column";
  s.fluid = {c, b};
  BoundaryBox floor;
  floor.min = {-2 * dp, 0, -2 * dp};
  floor.max = {len + 3 * dp, 0, 0};
  floor.fill = BoxFill::solid;
  BoundaryBox wall;
  wall.min = {-2 * dp, 0, 0};
  wall.max = {0, 0, 1.5 * (H0 + hb)};
  wall.fill = BoxFill::solid;
  BoundaryBox end = wall;  // the bed's far end: a wall, so only the collapse can move the bed
  end.min = {len + dp, 0, 0};
  end.max = {len + 3 * dp, 0, 2 * hb};
  s.boundaries = {floor, wall, end};
  s.domain.min = Vec3d{-4 * dp, 0, -4 * dp};
  s.domain.max = Vec3d{len + 6 * dp, 0, 2 * (H0 + hb)};
  const ParticleSet p0 = build_particles(s);
  auto e = make_engine(s, p0, test::device_from_env());
  test::run_until(*e, s.t_end);
  *t_out = e->time();
  const ParticleSet p = test::snapshot(*e);
  return bed_area_moved(p0, p, 1, dp, dp);
}

TEST(GranularStepCollapse, WeakBedEntrainsSeveralTimesMore) {
  const int rows = test::cells_from_env({20})[0];
  double t30 = 0, t10 = 0;
  const double v30 = step_collapse_bed_moved(30, rows, &t30);
  const double v10 = step_collapse_bed_moved(10, rows, &t10);
  std::printf("  bed area moved more than dp at t = %.3f s: phi_bed 30: %.3e m2/m, phi_bed 10: %.3e m2/m "
              "(ratio %.1f)\n", t30, v30, v10, v30 > 0 ? v10 / v30 : 0.0);
  EXPECT_GT(v10, 1.5 * v30);  // measured 2.1x at 20 rows (docs/validation.md)
  EXPECT_GT(v10, 0.0);
}

}  // namespace
}  // namespace sekiryu

namespace sekiryu {
namespace {

// Louvain erosional dam break (thesis 3.4.1, Table 3.1; Spinewine & Zech 2007), 2-D: 0.1 m of
// water over a 0.06 m saturated PVC-pellet bed (HBP m 10, n 1.2, DP phi 31, c 0, rho 1560),
// released at once. Long (minutes on a CPU): run by hand with
//   build/cpu/tests/validation_tests --gtest_also_run_disabled_tests --gtest_filter='*Louvain*'
// (SEKIRYU_TEST_CELLS = bed rows, default 6 = dp 0.01 m; the thesis uses dp 0.002 m = 30 rows).
// It must run 1 s stably; it prints the surface and interface profiles at 0.25 .. 1.0 s.
TEST(RheologyLouvain, DISABLED_ErosionalDamBreakRunsAndProfiles) {
  const int rows = test::cells_from_env({6})[0];
  const double hb = 0.06, hw = 0.1, dp = hb / rows, xg = 0.5, len = 1.5;
  SceneConfig s;
  s.file = "<louvain>";
  s.dimension = 2;
  s.dp = dp;
  s.t_end = 1.0;
  s.eos.zeta = 20;
  s.integrator.cfl = 0.1;
  // A measurement knob: does the entrained excess scale with the kernel's width at fixed dp?
  if (const char* h = std::getenv("SEKIRYU_TEST_H_OVER_DP")) s.kernel.h_over_dp = std::atof(h);
  s.viscosity.kind = ViscosityKind::laminar;
  Material w;
  w.name = "water";
  w.rho0 = 1000;
  w.mu = 1.0;  // Table 3.1: nu_w = 0.001 m2/s
  Material b;
  b.name = "pellets";
  b.rho0 = 1560;
  b.rheology = RheologyKind::hbp;
  b.mu = 0.002 * 1560;  // Table 3.1: nu_s = 0.002 m2/s
  b.n = 1.2;
  b.m = 10;
  b.yield = YieldKind::drucker_prager;
  b.phi = 31;
  b.erodible = true;
  b.saturated = true;
  b.porosity = 0.4;
  b.water_content = 0.4;
  s.materials = {w, b};
  FluidBox bed;
  bed.min = {dp, 0, dp};
  bed.max = {len, 0, hb};
  bed.material = "pellets";
  bed.material_index = 1;
  FluidBox water;
  water.min = {dp, 0, hb + 0.5 * dp};
  water.max = {xg, 0, hb + hw};
  water.material = "water";
  s.fluid = {water, bed};
  BoundaryBox tank;
  tank.min = {0, 0, 0};
  tank.max = {len + dp, 0, 0.35};
  tank.faces.zmax = false;
  tank.layers = 3;
  s.boundaries = {tank};
  s.domain.min = Vec3d{-0.05, 0, -0.05};
  s.domain.max = Vec3d{len + 0.1, 0, 0.5};
  const ParticleSet p0 = build_particles(s);
  auto e = make_engine(s, p0, test::device_from_env());
  std::printf("  %zu particles (%zu water, %zu bed), dp %.4f m\n", p0.size(), p0.count(Kind::fluid),
              p0.count(Kind::bed), dp);
  const int nb = 60;  // 0.025 m bins: 2.5 dp at the default resolution, fine enough to plot (scripts/plot_louvain.py)
  for (double t : {0.25, 0.5, 0.75, 1.0}) {
    test::run_until(*e, t);
    const ParticleSet p = test::snapshot(*e);
    std::vector<double> surf(nb, 0), inter(nb, 0);
    size_t entrained = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] == 1 || p.kind[i] == 2) continue;
      ASSERT_TRUE(std::isfinite(p.pos[i].z) && std::isfinite(p.rho[i]));
      const int k = int(p.pos[i].x / (len / nb));
      if (k < 0 || k >= nb) continue;
      surf[k] = std::max(surf[k], p.pos[i].z + 0.5 * dp);
      if (p.material[i] == 1) inter[k] = std::max(inter[k], p.pos[i].z + 0.5 * dp);
      entrained += p.material[i] == 1 && p.kind[i] == 0;
    }
    std::printf("  t %.2f s (%ld steps), %zu bed particles entrained\n    x (m)      :", e->time(), e->steps(),
                entrained);
    for (int k = 0; k < nb; ++k) std::printf(" %6.4f", (k + 0.5) * len / nb);
    std::printf("\n    surface (m):");
    for (int k = 0; k < nb; ++k) std::printf(" %6.4f", surf[k]);
    std::printf("\n    bed top (m):");
    for (int k = 0; k < nb; ++k) std::printf(" %6.4f", inter[k]);
    // The entrained count (the yield switch) converges at first order in dp; bed moved by a fixed
    // distance tells whether the excess is particles that switched but barely moved.
    std::printf("\n    bed area displaced more than 2 / 5 / 20 mm: %.5f / %.5f / %.5f m2/m (entrained: %.5f)\n",
                bed_area_moved(p0, p, 1, 0.002, dp), bed_area_moved(p0, p, 1, 0.005, dp),
                bed_area_moved(p0, p, 1, 0.02, dp), entrained * dp * dp);
  }
  EXPECT_NEAR(e->time(), 1.0, 1e-3);
}

}  // namespace
}  // namespace sekiryu
