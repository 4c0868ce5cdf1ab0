// The rheology validation cases (rheology_cases.h): scenes and runs, no assertions.
#include "cases/rheology_cases.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "sekiryu/sim/cases.h"
#include "support/sim_helpers.h"

namespace sekiryu::cases {

double Channel::plug() const {
  const double a = (n + 1) / n;
  return n / (n + 1) * std::pow(G / K, 1 / n) * std::pow(hw - y0(), a);
}
double Channel::u(double y) const {
  const double a = (n + 1) / n, ay = std::abs(y);
  if (ay <= y0()) return plug();
  return n / (n + 1) * std::pow(G / K, 1 / n) * (std::pow(hw - y0(), a) - std::pow(ay - y0(), a));
}
double Channel::flow_rate() const {
  const int m = 20000;
  double q = 0;
  for (int i = 0; i <= m; ++i) {
    const double y = -hw + 2 * hw * i / m;
    q += (i == 0 || i == m ? 0.5 : 1.0) * u(y);
  }
  return q * 2 * hw / m;
}

ChannelResult run_channel(const Channel& c, int cells, double mu_max, double t_end, double h_over_dp, const Knobs& knobs) {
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
  s.viscosity.implicit = knobs.implicit_viscosity;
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
  auto e = make_engine(s, build_particles(s), knobs.device);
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
  if (knobs.profile) {  // row means against the exact profile, for diagnosis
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

Material slope_bed(double phi) {
  Material m;
  m.name = "bed";
  m.rho0 = 1900;
  m.rheology = RheologyKind::hbp;
  m.mu = 1.0;
  m.m = 100;
  m.yield = YieldKind::mohr_coulomb;
  m.phi = phi;
  m.cohesion = 5;
  m.erodible = true;
  return m;
}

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

Bagnold bagnold_layer(int rows, double alpha, double t_end, bool mu_i, WallVelocity wall_velocity, const Knobs& knobs) {
  const double theta = 25, H = 0.01;
  Material m = glass_bead_mu_i(20.9);
  if (!mu_i) m.phi_2 = 0;  // rate-independent phi 20.9
  // Diagnosis knob: the elastic shear modulus G (default: Poisson 0.3 on rho0 c0^2, 26.6 kPa here).
  if (knobs.shear_modulus > 0) m.shear_modulus = knobs.shear_modulus;
  m.velocity_gradient = knobs.velocity_gradient;
  SceneConfig s = slope_scene(theta, H, rows, m);
  s.viscosity.kind = ViscosityKind::artificial;
  s.viscosity.alpha = alpha;
  s.walls.pressure = WallPressure::extrapolated;
  s.viscosity.wall_velocity = wall_velocity;
  s.t_end = t_end;
  // Diagnosis knob: the Courant number (0.2), to tell a time-step effect from a resolution one.
  if (knobs.cfl > 0) s.integrator.cfl = knobs.cfl;
  const auto t0 = std::chrono::steady_clock::now();
  auto e = make_engine(s, build_particles(s), knobs.device);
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
    if (err && knobs.profile) {  // row means against Bagnold, for diagnosis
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

// A granular layer sliding on a level floor stops by Coulomb friction: decelerated at g tan(phi)
// by the basal stress tan(phi) p, it comes to rest after v0^2 / (2 g tan(phi)). Elastoplastic
// Mohr-Coulomb phi 30, rate-independent, a layer of H = rows dp set moving at v0 = 0.5 m/s, periodic
// along x. The distance is the time integral of the mean speed (sampled every 0.5 ms).
Slide sliding_layer(int rows, WallVelocity wall_velocity, double H, const Knobs& knobs) {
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
  auto e = make_engine(s, build_particles(s), knobs.device);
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

SlopeAcceleration accelerating_layer(int rows, double theta_deg, CoulombLaw law, const Knobs& knobs) {
  const double phi = 30, g = 9.81, H = 0.02, th = theta_deg * M_PI / 180;
  Material m;
  if (law == CoulombLaw::elastoplastic) {
    m = glass_bead_mu_i(phi);
    m.phi_2 = 0;  // rate-independent: Coulomb's answer
  } else {
    m.name = "sand";  // as collapse(): mu_eff = mu + tau_y / gamma_dot, tau_y = p' tan(phi)
    m.rho0 = 1470;
    m.rheology = RheologyKind::bingham;
    m.mu = 0.01;
    m.yield = YieldKind::mohr_coulomb;
    m.phi = phi;
  }
  SceneConfig s = slope_scene(theta_deg, H, rows, m);
  if (law == CoulombLaw::elastoplastic) {  // as sliding_layer
    s.viscosity.kind = ViscosityKind::artificial;
    s.viscosity.alpha = 0.1;
    s.walls.pressure = WallPressure::extrapolated;
  }
  s.t_end = 0.25;
  auto e = make_engine(s, build_particles(s), knobs.device);
  double st = 0, su = 0, stt = 0, stu = 0, u = 0;
  int n = 0;
  for (double t = 0.01; t <= s.t_end + 1e-9; t += 0.01) {
    test::run_until(*e, t);
    const ParticleSet p = test::snapshot(*e);
    double sum = 0;
    int k = 0;
    for (size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == uint8_t(Kind::fluid)) {
        sum += p.vel[i].x;
        ++k;
      }
    u = sum / k;
    if (e->time() < 0.05 - 1e-9) continue;
    st += e->time();
    su += u;
    stt += e->time() * e->time();
    stu += e->time() * u;
    ++n;
  }
  SlopeAcceleration r{};
  r.accel = (n * stu - st * su) / (n * stt - st * st);
  r.exact = g * (std::sin(th) - std::cos(th) * std::tan(phi * M_PI / 180));
  r.speed_end = u;
  const Engine::CapShare c = e->viscosity_cap();
  r.capped_share = c.moving > 0 ? double(c.capped) / double(c.moving) : 0.0;
  return r;
}

// Dry granular column (Mohr-Coulomb, phi 30, no water) of height H0 and aspect ratio a against
// a wall at x = 0 on a rigid floor, released at t = 0; measured at the published stop time
// 2.5 sqrt(H0/g) and again at `late` sqrt(H0/g) (the capped viscosity lets the deposit creep). The
// column is an erodible material: it stands held until the stability test fails it (its free face
// first), then flows with the capped MC viscosity. deposit_speed > 0 turns deposition on (scene key
// materials[].deposit_speed). elastoplastic: the column stands by its own elastic stress (no hold,
// released at once). mu_i (elastoplastic only): the glass beads whose mu(I) Jop, Forterre &
// Pouliquen (2006) measured (phi 20.9 -> 32.76 degrees, I0 0.279, d 0.5 mm, rho_s 2450, bulk 0.6
// rho_s) instead of phi 30.
Collapse collapse(double a, double H0, int rows, double deposit_speed, double late, bool elastoplastic, bool mu_i,
                  const Knobs& knobs) {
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
    s.viscosity.alpha = knobs.alpha.value_or(0.1);  // a measurement knob: the damping's share
    s.walls.pressure = WallPressure::extrapolated;  // DBC walls pump up under a sliding flow
    // phi 30 as the other columns, with glass-bead mu(I); knobs.glass_beads takes Jop et al.'s
    // beads whole (phi 20.9).
    if (mu_i) m = glass_bead_mu_i(knobs.glass_beads ? 20.9 : 30.0);
    // A measurement knob, in Pa (automatic: 0.46 rho0 c0^2): the deposit's dependence on G.
    if (knobs.shear_modulus > 0) m.shear_modulus = knobs.shear_modulus;
    m.velocity_gradient = knobs.velocity_gradient;
    // mu(I): no-slip on the floor's surface, as on the incline (Bagnold test). A measurement knob,
    // knobs.wall_velocity, overrides it for either material.
    s.viscosity.wall_velocity = knobs.wall_velocity.value_or(mu_i ? WallVelocity::extrapolated : WallVelocity::own);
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
  auto e = make_engine(s, p0, knobs.device);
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
    if (knobs.profile) {  // deposit height and speed over x, for diagnosis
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

Slump bingham_slump(int rows, const std::vector<double>& times, double mu_p, const Knobs& knobs) {
  const double rho = 1000, g = 9.81, tau_y = 98.1, a = 0.1, H0 = 1.0 / 3.0;
  const double k = 2 * tau_y / (rho * g);  // h^2 = k (L - |x|)
  Slump out;
  out.exact_half_length = std::pow(3 * (2 * a * H0) / (4 * std::sqrt(k)), 2.0 / 3.0);
  out.exact_height = std::sqrt(k * out.exact_half_length);
  SceneConfig s;
  s.file = "<bingham-slump>";
  s.dimension = 2;
  s.dp = out.exact_height / rows;
  s.gravity = {0, 0, -g};
  s.eos.c0 = 10 * std::sqrt(g * H0);
  s.viscosity.kind = ViscosityKind::laminar;
  s.viscosity.implicit = knobs.implicit_viscosity;
  s.density_diffusion.kind = DensityDiffusionKind::fourtakas;
  if (knobs.cfl > 0) s.integrator.cfl = knobs.cfl;
  Material m;
  m.name = "slurry";
  m.rho0 = rho;
  m.rheology = RheologyKind::bingham;
  m.mu = mu_p;
  m.tau_y = tau_y;
  s.materials.push_back(m);
  const double half_floor = 2.5 * out.exact_half_length;
  s.domain.min = Vec3d{-half_floor - 4 * s.dp, 0, -4 * s.dp};
  s.domain.max = Vec3d{half_floor + 4 * s.dp, 0, 1.5 * H0};
  FluidBox f;
  f.min = {-a + 0.5 * s.dp, 0, 0};
  f.max = {a - 0.5 * s.dp, 0, H0 - 0.5 * s.dp};
  s.fluid.push_back(f);
  BoundaryBox b;
  b.min = {-half_floor, 0, -3 * s.dp};
  b.max = {half_floor, 0, -s.dp};
  b.fill = BoxFill::solid;
  s.boundaries.push_back(b);
  s.t_end = times.empty() ? 0 : times.back();
  auto e = make_engine(s, build_particles(s), knobs.device);
  const auto w0 = std::chrono::steady_clock::now();
  out.peak_speed = 0;
  for (const double t : times) {
    test::run_until(*e, t);
    const ParticleSet p = test::snapshot(*e);
    double right = 0, left = 0, top = 0, vmax = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != uint8_t(Kind::fluid)) continue;
      right = std::max(right, p.pos[i].x);
      left = std::max(left, -p.pos[i].x);
      top = std::max(top, p.pos[i].z);
      vmax = std::max(vmax, double(std::sqrt(norm2(p.vel[i]))));
    }
    // The outermost particle's centre is half a spacing inside the material's edge; the top one's
    // half a spacing below the surface.
    SlumpState st{e->time(), 0.5 * (left + right) + 0.5 * s.dp, top + 0.5 * s.dp, vmax};
    out.peak_speed = std::max(out.peak_speed, vmax);
    std::printf("    slump rows %d t %.3f s: half-length %.4f m, height %.4f m, max speed %.3e m/s\n", rows, st.t,
                st.half_length, st.height, st.max_speed);
    out.at.push_back(st);
    if (knobs.profile && t == times.back()) {  // surface height over x, for diagnosis
      for (double x0 = -half_floor; x0 < half_floor; x0 += 2 * s.dp) {
        double zt = -1;
        for (size_t i = 0; i < p.size(); ++i)
          if (p.kind[i] == uint8_t(Kind::fluid) && p.pos[i].x >= x0 && p.pos[i].x < x0 + 2 * s.dp) zt = std::max(zt, p.pos[i].z);
        const double xm = std::abs(x0 + s.dp), he = xm < out.exact_half_length ? std::sqrt(k * (out.exact_half_length - xm)) : 0;
        if (zt >= 0 || he > 0) std::printf("    slump profile x %+.3f top %.4f exact %.4f\n", x0 + s.dp, zt + 0.5 * s.dp, he);
      }
    }
  }
  out.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  out.steps = e->steps();
  return out;
}

double bed_area_moved(const ParticleSet& p0, const ParticleSet& p, uint8_t material, double reach, double dp) {
  size_t moved = 0;
  for (size_t i = 0; i < p.size(); ++i)
    moved += p0.material[i] == material && p0.kind[i] == uint8_t(Kind::bed) && norm2(p.pos[i] - p0.pos[i]) > reach * reach;
  return double(moved) * dp * dp;
}

BedReleaseCount bed_release(const ParticleSet& p0, const ParticleSet& p, uint8_t material) {
  BedReleaseCount c;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p0.kind[i] != uint8_t(Kind::bed) || p0.material[i] != material) continue;
    if (p.kind[i] == uint8_t(Kind::bed)) ++c.held;
    else if (p.group[i] == uint8_t(BedRelease::failed)) ++c.failed;
    else ++c.entrained;
  }
  return c;
}

double step_collapse_bed_moved(double phi_bed, int rows, double* t_out, const Knobs& knobs, BedReleaseCount* release) {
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
  auto e = make_engine(s, p0, knobs.device);
  test::run_until(*e, s.t_end);
  *t_out = e->time();
  const ParticleSet p = test::snapshot(*e);
  if (release) *release = bed_release(p0, p, 1);
  return bed_area_moved(p0, p, 1, dp, dp);
}
// The Louvain tank (Spinewine & Zech 2007; thesis 3.4.1 and 4.4.1): a bed of depth hb (material 1,
// `bed_material`) along the flume of length len, water (material 0) hw deep over it behind a gate at xg.
static void louvain_tank(SceneConfig& s, double dp, double hb, double hw, double xg, double len, const char* bed_material) {
  FluidBox bed;
  bed.min = {dp, 0, dp};
  bed.max = {len, 0, hb};
  bed.material = bed_material;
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
}

// Louvain erosional dam break (thesis 3.4.1, Table 3.1; Spinewine & Zech 2007), 2-D: 0.1 m of
// water over a 0.06 m saturated PVC-pellet bed (HBP m 10, n 1.2, DP phi 31, c 0, rho 1560),
// released at once; rows = bed rows (6 = dp 0.01 m; the thesis uses dp 0.002 m = 30 rows).
Louvain louvain_dam_break(int rows, double h_over_dp, const Knobs& knobs) {
  const double hb = 0.06, hw = 0.1, dp = hb / rows, xg = 0.5, len = 1.5;
  SceneConfig s;
  s.file = "<louvain>";
  s.dimension = 2;
  s.dp = dp;
  s.t_end = 1.0;
  s.eos.zeta = 20;
  s.integrator.cfl = 0.1;
  // A measurement knob: does the entrained excess scale with the kernel's width at fixed dp?
  if (h_over_dp > 0) s.kernel.h_over_dp = h_over_dp;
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
  louvain_tank(s, dp, hb, hw, xg, len, "pellets");
  const ParticleSet p0 = build_particles(s);
  auto e = make_engine(s, p0, knobs.device);
  Louvain out;
  out.particles = p0.size();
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
      if (!std::isfinite(p.pos[i].z) || !std::isfinite(p.rho[i]))
        throw std::runtime_error("louvain: particle " + std::to_string(i) + " not finite at t " + std::to_string(e->time()));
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
    out.entrained = entrained;
    out.moved_2mm = bed_area_moved(p0, p, 1, 0.002, dp);
    out.moved_5mm = bed_area_moved(p0, p, 1, 0.005, dp);
    out.moved_20mm = bed_area_moved(p0, p, 1, 0.02, dp);
  }
  out.time = e->time();
  out.steps = e->steps();
  return out;
}


PoreDamBreak pore_dam_break(int rows, PoreForm form, PoreLaplacian laplacian, double t_end, double every, const Knobs& knobs) {
  const double hb = 0.06, hw = 0.1, dp = hb / rows, xg = 0.5, len = 1.5;
  SceneConfig s;
  s.file = "<pore-dambreak>";
  s.name = "pore-dambreak";
  s.dimension = 2;
  s.dp = dp;
  s.t_end = t_end;
  s.eos.zeta = 20;
  s.integrator.cfl = 0.1;
  s.viscosity.kind = ViscosityKind::laminar;
  s.pore_water.laplacian = laplacian;
  Material w;
  w.name = "water";
  w.rho0 = 1000;
  w.mu = 1.0e-3;
  Material b;  // Table 4.1's underlying sediment
  b.name = "sediment";
  b.rho0 = 1650;
  b.rheology = RheologyKind::hbp;
  b.mu = 0.02 * 1650;
  b.n = 1.0;
  b.m = 100;
  b.yield = YieldKind::drucker_prager;
  b.phi = 40;
  b.cohesion = 1;
  b.erodible = true;
  b.porosity = 0.4;
  b.water_content = 0.25;
  b.pore_pressure = form;
  if (form == PoreForm::off) {  // the static estimate of 3.16 instead, for comparison
    b.saturated = true;
  } else {
    b.water_bulk_modulus = 2e9;
    b.hydraulic_conductivity = 1e-8;  // the table's "k = 1e-8", taken in m/s (docs/pore_pressure.md)
  }
  s.materials = {w, b};
  louvain_tank(s, dp, hb, hw, xg, len, "sediment");
  const ParticleSet p0 = build_particles(s);
  const auto t0 = std::chrono::steady_clock::now();
  auto e = make_engine(s, p0, knobs.device);
  const double static_ratio = b.water_content / b.porosity * 1000.0 / b.rho0;
  const sph::Tait eos = sph::Tait::make(float(b.rho0), float(e->derived().c0), float(s.eos.gamma));
  PoreDamBreak out;
  out.particles = p0.size();
  std::printf("  %zu particles (%zu water, %zu bed), dp %.4f m; %s form, %s Laplacian\n", p0.size(), p0.count(Kind::fluid),
              p0.count(Kind::bed), dp, form == PoreForm::thesis ? "thesis" : form == PoreForm::storage ? "storage" : "off (3.16)",
              laplacian == PoreLaplacian::naive ? "naive" : "brookshaw");
  std::printf("    t (s)   excess p_w under / beyond the column (Pa)   max excess (Pa)   max p_w/p   entrained\n");
  for (int k = 0;; ++k) {
    const double t = std::min(t_end, k * every);
    test::run_until(*e, t);
    const ParticleSet p = test::snapshot(*e);
    PoreSample q;
    q.t = e->time();
    double su = 0, sb = 0;
    size_t nu = 0, nb = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      if (p.material[i] != 1 || (p.kind[i] != uint8_t(Kind::bed) && p.kind[i] != uint8_t(Kind::fluid))) continue;
      if (!std::isfinite(p.pos[i].x)) throw std::runtime_error("pore-dambreak: particle " + std::to_string(i) + " not finite");
      const double pr = eos.pressure(p.rho[i]);
      const double pw = p.pore_pressure.empty() ? (1000.0 / b.rho0) * std::max(pr, 0.0) : double(p.pore_pressure[i]);
      const double ex = pw - static_ratio * std::max(pr, 0.0);
      (p.pos[i].x < xg ? su : sb) += ex;
      ++(p.pos[i].x < xg ? nu : nb);
      q.excess_max = std::max(q.excess_max, ex);
      if (pr > 100) q.ratio_max = std::max(q.ratio_max, pw / pr);
      q.entrained += p.kind[i] == uint8_t(Kind::fluid);
    }
    q.excess_under = nu ? su / double(nu) : 0;
    q.excess_beyond = nb ? sb / double(nb) : 0;
    std::printf("    %5.3f   %10.1f / %10.1f   %12.1f   %8.3f   %zu\n", q.t, q.excess_under, q.excess_beyond, q.excess_max,
                q.ratio_max, q.entrained);
    out.series.push_back(q);
    if (t >= t_end) break;
  }
  out.steps = e->steps();
  out.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace sekiryu::cases
