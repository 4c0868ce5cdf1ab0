#pragma once
// Effective viscosity (thesis 3.1-3.8), yield stress from the effective pressure (3.9-3.12,
// in METHOD.md's consistent signs), pore pressure of a saturated mixture (3.16) and the yield
// test of held bed particles (3.13, 3.15). Conventions (docs/rheology.md): D = sym(grad v),
// gamma_dot = sqrt(2 D:D) (the shear rate in simple shear), tau = 2 mu_eff D, so that in simple
// shear |tau| = mu_eff gamma_dot = tau_y + K gamma_dot^n for Herschel-Bulkley: the law the exact
// Poiseuille solutions use. 3.8 as printed, taken with tau = 2 mu eps_dot and sqrt(II_D), gives a
// simple-shear yield stress of 2 tau_y; the form here keeps Bingham (3.2) and HB exact.
#include <cmath>
#include <cstdint>

#include "sekiryu/sim/hd.h"
#include "../sph/eos.h"
#include "../sph/viscosity.h"

namespace sekiryu::rheo {

enum Law : uint8_t { newtonian = 0, bingham = 1, cross = 2, herschel_bulkley = 3, hbp = 4, elastoplastic = 5 };

// One material, as the particle loops need it (float, by value).
struct MaterialParams {
  sph::Tait eos;  // the phase's own rho0, one c0 for all phases (METHOD.md 1)
  float mass;     // rho0 dp^dimension
  float inv_b;    // 1 / B, for the Fourtakas hydrostatic density
  uint8_t law;
  bool erodible;
  float mu, mu_inf, n, m, mu_max;
  float yield_a, yield_k;  // tau_y = max(0, yield_a p' + yield_k)
  float p_eff;             // p' = p_eff p (1 - rho_w/rho_sat when saturated, else 1)
  float deposit_speed2;    // deposition speed squared (m2/s2); 0: off
  float two_g;             // elastoplastic: twice the shear modulus (Pa)
  float yield_a2;          // mu(I): yield_a at I -> infinity (phi_2); == yield_a: rate-independent
  float grain_dq;          // mu(I): d sqrt(rho_s), so that I = gamma_dot grain_dq / sqrt(p')
  float i0;                // mu(I): I at which the friction is half-way from yield_a to yield_a2
  bool corrected_gradient;  // elastoplastic: the stress reads L M^-1 (velocity_gradient: corrected)
};

// Kernel-gradient correction (Bonet & Lok 1999) of an SPH velocity gradient L = sum_j V_j
// (v_j - v_i) (x) grad W_ij: for a linear field v = A x the sum gives A M with the moment
// M = sum_j V_j r_ji (x) grad W_ij, which is not I on a discrete arrangement (0.992 I on a square
// 2-D lattice at h = sqrt(2) dp: the elastic stress then lags the shear by 0.8% at any dp).
// add_gradient_moment adds one neighbour's w r_ij (x) r_ij, w = -V_j W'(r) / r.
SK_HD void add_gradient_moment(float (&M)[3][3], const Vec3f& r, float w) {
  const float a[3] = {r.x, r.y, r.z};
  for (int c = 0; c < 3; ++c)
    for (int b = 0; b < 3; ++b) M[c][b] += w * a[c] * a[b];
}
// L <- L M^-1. An axis without neighbours (y in 2-D) keeps M's 1 there; where the support is
// badly truncated (free surface, det M <= 1/4) L is left as it is: M^-1 would amplify the noise.
SK_HD void correct_gradient(float (&L)[3][3], float (&M)[3][3]) {
  for (int c = 0; c < 3; ++c)
    if (M[c][c] == 0.0f) M[c][c] = 1.0f;
  const float c00 = M[1][1] * M[2][2] - M[1][2] * M[2][1], c01 = M[1][2] * M[2][0] - M[1][0] * M[2][2],
              c02 = M[1][0] * M[2][1] - M[1][1] * M[2][0];
  const float det = M[0][0] * c00 + M[0][1] * c01 + M[0][2] * c02;
  if (!(det > 0.25f)) return;
  const float s = 1.0f / det;
  const float mi[3][3] = {{c00 * s, (M[0][2] * M[2][1] - M[0][1] * M[2][2]) * s, (M[0][1] * M[1][2] - M[0][2] * M[1][1]) * s},
                          {c01 * s, (M[0][0] * M[2][2] - M[0][2] * M[2][0]) * s, (M[0][2] * M[1][0] - M[0][0] * M[1][2]) * s},
                          {c02 * s, (M[0][1] * M[2][0] - M[0][0] * M[2][1]) * s, (M[0][0] * M[1][1] - M[0][1] * M[1][0]) * s}};
  for (auto& row : L) {
    const float l0 = row[0], l1 = row[1], l2 = row[2];
    for (int b = 0; b < 3; ++b) row[b] = l0 * mi[0][b] + l1 * mi[1][b] + l2 * mi[2][b];
  }
}

// Yield stress on the particle's effective pressure (compression positive); clamped >= 0 in
// tension.
SK_HD float yield_stress(const MaterialParams& mp, float p) {
  return fmaxf(0.0f, mp.yield_a * (mp.p_eff * p) + mp.yield_k);
}

// Yield stress with the rate-dependent friction mu(I) of Jop, Forterre & Pouliquen (2006),
// mu = mu_s + (mu_2 - mu_s) / (I0 / I + 1), I = gamma_dot d / sqrt(p' / rho_s), applied to the
// friction coefficient of the scene's yield criterion (yield_a at I = 0, yield_a2 at I -> infinity).
// Written as I / (I0 + I) = x / (x + I0 sqrt(p')) with x = gamma_dot d sqrt(rho_s), so p' -> 0
// (the free surface) gives mu_2 without a division by zero.
SK_HD float inertial_yield_stress(const MaterialParams& mp, float p, float gd) {
  const float pe = fmaxf(0.0f, mp.p_eff * p);
  const float x = gd * mp.grain_dq, den = x + mp.i0 * sqrtf(pe);
  const float a = mp.yield_a + (den > 0.0f ? (mp.yield_a2 - mp.yield_a) * x / den : 0.0f);
  return fmaxf(0.0f, a * pe + mp.yield_k);
}

// (1 - exp(-x)) / x without cancellation near 0 (its limit is 1).
SK_HD float one_minus_exp_over(float x) {
  return x < 1e-4f ? 1.0f - 0.5f * x : -expm1f(-x) / x;
}

// Effective viscosity at shear rate gd (1/s) with yield stress tau_y; never above mu_max (the
// documented cap that keeps the viscous time step finite, and the regularisation of Bingham
// and HB at gd -> 0).
SK_HD float effective_viscosity(const MaterialParams& mp, float gd, float tau_y) {
  const float g = fmaxf(gd, 1e-12f);
  float mu;
  switch (mp.law) {
    case bingham: mu = mp.mu + tau_y / g; break;
    case herschel_bulkley: mu = mp.mu * powf(g, mp.n - 1.0f) + tau_y / g; break;
    case hbp:
      mu = tau_y * mp.m * one_minus_exp_over(mp.m * g) + mp.mu * powf(g, mp.n - 1.0f);
      break;
    case cross: {
      // 3.3 with K = mu_0 / tau_y: mu_0 at rest, mu_inf at high shear.
      if (!(tau_y > 0.0f)) { mu = mp.mu_inf; break; }
      const float kg = powf(mp.mu / tau_y * g, mp.n);
      mu = (mp.mu + kg * mp.mu_inf) / (1.0f + kg);
      break;
    }
    default: mu = mp.mu; break;
  }
  return fminf(mu, mp.mu_max);
}

// Pair viscosity of the Morris term, standing for mu_i + mu_j (scene key viscosity.pair_mean;
// all three equal mu_i + mu_j when the viscosities are equal). Harmonic (the default): across a
// jump (plug edge: mu_max next to mu_p; a water-sediment interface) the stress carried is set
// by the softer side, as in a series of viscous layers; the most accurate at coarse resolution.
// Arithmetic: Morris's own mu_i + mu_j, second-order where mu varies smoothly; it converges
// faster once the yield surface is resolved (Bingham Poiseuille: docs/validation.md).
enum PairMeanCode : uint8_t { pair_harmonic = 0, pair_geometric = 1, pair_arithmetic = 2 };
SK_HD float pair_viscosity(float mui, float muj, uint8_t mean = pair_harmonic) {
  if (mean == pair_arithmetic) return mui + muj;
  if (mean == pair_geometric) return 2.0f * sqrtf(mui * muj);
  const float s = mui + muj;
  return s > 0.0f ? 4.0f * mui * muj / s : 0.0f;
}

// Elastoplastic deviatoric stress (rheology: elastoplastic; docs/rheology.md#elastoplastic-granular-material), one
// explicit step of dt: the Jaumann rate of a hypoelastic solid, ds/dt = 2G dev(D) + W s - s W
// (D, W the symmetric and skew parts of grad v, L[a][b] = d v_a / d x_b), then perfect plasticity
// by radial return: where sqrt(J2) exceeds the yield stress the deviator is scaled back onto the
// yield surface (no dilatancy). The pressure stays the EOS's, so in simple shear the stress
// carried is at most tau_y = yield_a p' + yield_k, the same yield stress the viscoplastic laws use.
// Two steps (trial, return) so that mu(I) can read the trial stress before the yield stress is set.
SK_HD sph::Sym3 elastic_trial_stress(const sph::Sym3& s, const float (&L)[3][3], float two_g, float dt) {
  const float dxx = L[0][0], dyy = L[1][1], dzz = L[2][2];
  const float dxy = 0.5f * (L[0][1] + L[1][0]), dxz = 0.5f * (L[0][2] + L[2][0]), dyz = 0.5f * (L[1][2] + L[2][1]);
  const float wxy = 0.5f * (L[0][1] - L[1][0]), wxz = 0.5f * (L[0][2] - L[2][0]), wyz = 0.5f * (L[1][2] - L[2][1]);
  const float tr3 = (dxx + dyy + dzz) / 3.0f;
  // (W s - s W)_ab with W skew: W = [[0, wxy, wxz], [-wxy, 0, wyz], [-wxz, -wyz, 0]].
  const float rxx = 2.0f * (wxy * s.xy + wxz * s.xz);
  const float ryy = 2.0f * (-wxy * s.xy + wyz * s.yz);
  const float rzz = -2.0f * (wxz * s.xz + wyz * s.yz);
  const float rxy = wxy * (s.yy - s.xx) + wxz * s.yz + wyz * s.xz;
  const float rxz = wxz * (s.zz - s.xx) + wxy * s.yz - wyz * s.xy;
  const float ryz = wyz * (s.zz - s.yy) - wxy * s.xz - wxz * s.xy;
  sph::Sym3 t{s.xx + dt * (two_g * (dxx - tr3) + rxx), s.xy + dt * (two_g * dxy + rxy),
              s.xz + dt * (two_g * dxz + rxz),       s.yy + dt * (two_g * (dyy - tr3) + ryy),
              s.yz + dt * (two_g * dyz + ryz),       s.zz + dt * (two_g * (dzz - tr3) + rzz)};
  const float t3 = (t.xx + t.yy + t.zz) / 3.0f;  // keep it deviatoric against rounding drift
  t.xx -= t3; t.yy -= t3; t.zz -= t3;
  return t;
}

// sqrt(J2) of a deviator: the shear stress in simple shear.
SK_HD float deviator_norm(const sph::Sym3& t) {
  return sqrtf(0.5f * (t.xx * t.xx + t.yy * t.yy + t.zz * t.zz) + t.xy * t.xy + t.xz * t.xz + t.yz * t.yz);
}

// q = deviator_norm(t), which the caller has already needed for the yield stress under mu(I).
SK_HD sph::Sym3 radial_return(const sph::Sym3& t, float q, float tau_y) {
  if (!(q > tau_y)) return t;
  const float f = q > 0.0f ? tau_y / q : 0.0f;
  return {t.xx * f, t.xy * f, t.xz * f, t.yy * f, t.yz * f, t.zz * f};
}

// Yield stress of the radial return with mu(I) on the plastic shear rate, the rate at which the
// grains rearrange (Dunatunga & Kamrin 2015): the total rate would count elastic loading and stiffen
// a column before it yields. The return lowers sqrt(J2) from q (the trial stress) by G dt gp, so the
// plastic rate gp solves q - G dt gp = inertial_yield_stress(gp); with I / (I0 + I) = k gp / (k gp + C),
// k = grain_dq, C = I0 sqrt(p'), that is a quadratic with one positive root (written without
// cancellation for either sign of b). q at or below the static yield stress: elastic, gp = 0.
// g_dt = G dt > 0. Returns tau_y(gp); equals the rate-independent yield stress where yield_a2 == yield_a.
SK_HD float plastic_inertial_yield_stress(const MaterialParams& mp, float p, float q, float g_dt) {
  const float pe = fmaxf(0.0f, mp.p_eff * p);
  const float e = q - (mp.yield_a * pe + mp.yield_k);  // excess over the static yield stress
  if (!(e > 0.0f)) return yield_stress(mp, p);
  const float k = mp.grain_dq, c = mp.i0 * sqrtf(pe), bk = (mp.yield_a2 - mp.yield_a) * pe * k;
  const float b = k * e - bk - g_dt * c, disc = sqrtf(b * b + 4.0f * g_dt * k * e * c);
  const float gp = b >= 0.0f ? (b + disc) / (2.0f * g_dt * k) : 2.0f * e * c / (disc - b);
  return inertial_yield_stress(mp, p, gp);
}

// The traction (s . n) of a symmetric tensor on a vector.
SK_HD Vec3f sym_dot(const sph::Sym3& s, const Vec3f& n) {
  return {s.xx * n.x + s.xy * n.y + s.xz * n.z, s.xy * n.x + s.yy * n.y + s.yz * n.z,
          s.xz * n.x + s.yz * n.y + s.zz * n.z};
}

}  // namespace sekiryu::rheo
