#pragma once
// The rheology validation cases, shared by the CI tests (tests/validation/test_rheology.cpp, at
// their fixed resolutions) and the measurement runner (tools/measure: sweeps over resolution and
// the settings in Knobs). Scene builders and runs only; assertions stay in the tests.
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "sekiryu/sim/engine.h"

namespace sekiryu::cases {

// What a measurement varies beyond a case's own arguments; the CI tests run the defaults.
struct Knobs {
  Device device = Device::cpu;
  bool profile = false;  // print row or bin profiles, for diagnosis
  VelocityGradient velocity_gradient = VelocityGradient::kernel;  // elastoplastic materials
  double shear_modulus = 0;  // Pa; 0: automatic (Poisson 0.3 on rho0 c0^2)
  double cfl = 0;            // 0: the scene's default (0.2)
  std::optional<double> alpha = std::nullopt;  // the elastoplastic collapse's artificial viscosity (default 0.1)
  std::optional<WallVelocity> wall_velocity = std::nullopt;  // the elastoplastic collapse's floor (default: by material)
  bool glass_beads = false;  // the mu(I) collapse with Jop et al.'s beads whole (phi 20.9, not 30)
  bool implicit_viscosity = false;  // scene key viscosity.implicit (the channel, the slump)
};

// ---- Plane Poiseuille flow of a yield-stress fluid ----------------------------------------
// Channel z in [0, 2 hw] between plates, driven along periodic x by G = rho g_x.
struct Channel {
  double rho = 1000, hw = 0.05, G = 200;
  double tau_y = 5, K = 2, n = 1;  // Bingham: n = 1, K = plastic viscosity
  RheologyKind law = RheologyKind::bingham;
  PairMean mean = PairMean::harmonic;      // scene key viscosity.pair_mean
  WallVelocity walls = WallVelocity::own;  // scene key viscosity.wall_velocity
  bool renormalise = false;                // scene key viscosity.renormalise
  double y0() const { return tau_y / G; }
  // Exact plug speed and flow rate per width (HB; Bingham is n = 1).
  double plug() const;
  double u(double y) const;  // y from the centre line
  double flow_rate() const;  // trapezoid on a fine grid of the exact profile
};

struct ChannelResult {
  double plug, q, t, wall;
  long steps;
};

// Runs the channel at `cells` rows to t_end, printing the plug's history (and, with
// knobs.profile, the row means against the exact profile).
ChannelResult run_channel(const Channel& c, int cells, double mu_max, double t_end, double h_over_dp = 0,
                          const Knobs& knobs = {});

// ---- Layers on a slope ---------------------------------------------------------------------
// A layer on a slope, modelled the laboratory way: the bed is level, periodic along x, and
// gravity is tilted by theta.
SceneConfig slope_scene(double theta_deg, double H, int rows, const Material& m);

// The erodible bed of the stability tests: HBP (mu 1 Pa s, m 100 s), Mohr-Coulomb phi, c 5 Pa,
// rho0 1900.
Material slope_bed(double phi);

// Surface speed of a bi-viscous layer (mu = min(mu_p + tau_y/gd, mu_max)) of depth H with shear
// stress G s at depth s: the exact answer the regularised solver should give.
double biviscous_surface_speed(double G, double H, double tau_y, double mu_p, double mu_max);

// An elastoplastic Mohr-Coulomb material of static friction angle phi with the rate dependence
// Jop, Forterre & Pouliquen (2006) measured on glass beads (add_glass_bead_mu_i), bulk rho0 0.6
// rho_s. phi = 20.9 is their beads.
Material glass_bead_mu_i(double phi);

// Steady dense granular flow down an incline with mu(I) against Bagnold's profile.
struct Bagnold {
  double surface, exact, profile_err, accel;  // accel: surface speed change over the last 1 s / surface
  double exact_g;  // the same layer's steady surface speed with the model's finite shear modulus
  long steps;
  double wall;
};
double bagnold_surface_speed_finite_g(const Material& m, double theta_deg, double H, double G);
Bagnold bagnold_layer(int rows, double alpha, double t_end, bool mu_i = true,
                      WallVelocity wall_velocity = WallVelocity::extrapolated, const Knobs& knobs = {});

// A granular layer sliding on a level floor to a Coulomb stop.
struct Slide {
  double distance, exact, speed_end;
};
Slide sliding_layer(int rows, WallVelocity wall_velocity, double H = 0.02, const Knobs& knobs = {});

// A Coulomb layer (phi 30, H = 0.02 m = rows dp) released from rest on a slope of theta > phi,
// periodic along x: its centre of mass accelerates at g (sin theta - cos theta tan phi). `law`:
// the elastoplastic Mohr-Coulomb material of sliding_layer, or the viscoplastic Mohr-Coulomb of
// collapse() (Bingham, mu 0.01 Pa s, tau_y = p' tan(phi), the automatic viscosity cap). accel:
// least-squares slope of the mean speed over [0.05, 0.25] s.
enum class CoulombLaw { elastoplastic, viscoplastic };
struct SlopeAcceleration {
  double accel, exact, speed_end;  // m/s2, m/s2, m/s at 0.25 s
  double capped_share;             // viscoplastic: moving particles at the cap at 0.25 s
};
SlopeAcceleration accelerating_layer(int rows, double theta_deg, CoulombLaw law, const Knobs& knobs = {});

// ---- Granular column collapse --------------------------------------------------------------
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
// 2.5 sqrt(H0/g) and again at late sqrt(H0/g). Details at the definition.
Collapse collapse(double a, double H0, int rows, double deposit_speed = 0, double late = 3, bool elastoplastic = false,
                  bool mu_i = false, const Knobs& knobs = {});

// ---- Yield-stress slump to rest ------------------------------------------------------------
// A Bingham column (rho 1000, tau_y 98.1 Pa, plastic viscosity mu_p) of half-width 0.1 m and height 1/3 m
// released in the middle of a no-slip floor. At rest its shallow-layer profile is
// h(x) = sqrt(2 tau_y (L - |x|) / (rho g)) (Liu & Mei 1989; Nye's perfectly plastic heap): for its
// area, half-length L = 0.5 m and height H = 0.1 m. `rows`: particles over H. Measured at each of
// `times` (s): the half-length (outermost particle beyond the centre, mean of both sides), height
// and the largest speed; peak: the largest speed seen at any of them.
struct SlumpState {
  double t, half_length, height, max_speed;
};
struct Slump {
  double exact_half_length, exact_height, peak_speed;
  std::vector<SlumpState> at;
  long steps;
  double wall;
};
Slump bingham_slump(int rows, const std::vector<double>& times, double mu_p = 1000, const Knobs& knobs = {});

// ---- Erodible beds ---------------------------------------------------------------------------
// Bed area (m2 per metre of width, 2-D) of one material's initially held particles that moved
// farther than `reach` from where they started; p and p0 are in id order.
double bed_area_moved(const ParticleSet& p0, const ParticleSet& p, uint8_t material, double reach, double dp);

// One material's initially held particles by how they stand at the end: still held, released by
// the flow (entrained), released by bed failure (BedRelease, the particle's group).
struct BedReleaseCount {
  size_t held = 0, entrained = 0, failed = 0;
};
BedReleaseCount bed_release(const ParticleSet& p0, const ParticleSet& p, uint8_t material);

// Granular step collapse onto an erodible bed of friction angle phi_bed: the bed area moved
// more than dp at 3 sqrt(H0/g) (the time reached in *t_out); `release`, if given, gets the bed's
// (material 1) release count.
double step_collapse_bed_moved(double phi_bed, int rows, double* t_out, const Knobs& knobs = {},
                               BedReleaseCount* release = nullptr);

// The Louvain erosional dam break (Spinewine & Zech 2007), `rows` bed rows; prints the surface and
// interface profiles at 0.25 .. 1.0 s. Throws std::runtime_error on a non-finite state.
struct Louvain {
  size_t particles = 0;
  double time = 0;
  long steps = 0;
  size_t entrained = 0;  // at 1.0 s
  double moved_2mm = 0, moved_5mm = 0, moved_20mm = 0;  // bed area displaced (m2/m) at 1.0 s
};
Louvain louvain_dam_break(int rows, double h_over_dp = 0, const Knobs& knobs = {});

// The two-layer pore-pressure dam break (thesis 4.4.1, Table 4.1): the Louvain tank with 0.1 m of
// water released over a 0.06 m wet sediment bed (rho 1650, DP phi 40, c 1 Pa, nu 0.02 m2/s, n 0.4,
// n_w 0.25, K_w 2e9 Pa, k 1e-8 m/s) that transports its pore pressure (`form`, `laplacian`). Prints,
// every `every` s to t_end, the bed's excess pore pressure (p_w minus the static share of its
// pressure) under the column (x < 0.5 m) and beyond it, and the largest p_w / p; returns the series.
// form off: 3.16's static estimate (saturated: true) instead, for comparison.
struct PoreSample {
  double t = 0;
  double excess_under = 0, excess_beyond = 0;  // Pa, mean over held and entrained bed particles
  double excess_max = 0;                       // Pa, the largest over the bed
  double ratio_max = 0;                        // largest p_w / p over bed particles with p > 100 Pa
  size_t entrained = 0;
};
struct PoreDamBreak {
  size_t particles = 0;
  long steps = 0;
  double wall = 0;  // s
  std::vector<PoreSample> series;
};
PoreDamBreak pore_dam_break(int rows, PoreForm form, PoreLaplacian laplacian, double t_end, double every,
                            const Knobs& knobs = {});

}  // namespace sekiryu::cases
