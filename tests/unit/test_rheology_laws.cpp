// The effective-viscosity laws in simple shear against their definitions (docs/rheology.md):
// the stress mu_eff * gamma_dot must be the textbook law, and the caps and limits must hold.
#include <gtest/gtest.h>

#include <cmath>

#include "rheology/rheology.h"

namespace sekiryu {
namespace {

rheo::MaterialParams law(uint8_t l, float mu, float n, float m, float mu_max) {
  rheo::MaterialParams p{};
  p.law = l;
  p.mu = mu;
  p.n = n;
  p.m = m;
  p.mu_max = mu_max;
  p.p_eff = 1.0f;
  return p;
}

TEST(RheologyLaws, SimpleShearStressIsTheTextbookLaw) {
  const float tau_y = 5.0f;
  for (float gd : {0.1f, 1.0f, 10.0f, 100.0f}) {
    const auto b = law(rheo::bingham, 2.0f, 1.0f, 0.0f, 1e9f);
    EXPECT_NEAR(rheo::effective_viscosity(b, gd, tau_y) * gd, tau_y + 2.0f * gd, 1e-4f * (tau_y + 2 * gd));
    const auto hb = law(rheo::herschel_bulkley, 2.0f, 0.5f, 0.0f, 1e9f);
    const float want = tau_y + 2.0f * std::sqrt(gd);
    EXPECT_NEAR(rheo::effective_viscosity(hb, gd, tau_y) * gd, want, 1e-4f * want);
    // HBP tends to HB once m gamma_dot >> 1 and stays below it.
    const auto hbp = law(rheo::hbp, 2.0f, 0.5f, 100.0f, 1e9f);
    const float s = rheo::effective_viscosity(hbp, gd, tau_y) * gd;
    EXPECT_LE(s, want * (1 + 1e-5f));
    EXPECT_NEAR(s, tau_y * (1 - std::exp(-100.0f * gd)) + 2.0f * std::sqrt(gd), 1e-4f * want);
  }
}

TEST(RheologyLaws, LimitsAtRestAndCap) {
  const auto hbp = law(rheo::hbp, 0.0f, 1.0f, 50.0f, 1e9f);
  EXPECT_NEAR(rheo::effective_viscosity(hbp, 0.0f, 4.0f), 50.0f * 4.0f, 1e-3f);  // m tau_y
  EXPECT_NEAR(rheo::effective_viscosity(hbp, 1e-6f, 4.0f), 50.0f * 4.0f, 0.1f);
  const auto b = law(rheo::bingham, 1.0f, 1.0f, 0.0f, 300.0f);
  EXPECT_FLOAT_EQ(rheo::effective_viscosity(b, 0.0f, 10.0f), 300.0f);  // capped, finite at rest
  const auto cr = law(rheo::cross, 10.0f, 1.0f, 0.0f, 1e9f);
  EXPECT_NEAR(rheo::effective_viscosity(cr, 1e-8f, 5.0f), 10.0f, 1e-3f);  // mu_0 at rest
}

TEST(RheologyLaws, YieldStressFromEffectivePressure) {
  auto mc = law(rheo::bingham, 1.0f, 1.0f, 0.0f, 1e9f);
  mc.yield_a = std::tan(30.0f * 3.14159265f / 180.0f);
  mc.yield_k = 10.0f;
  EXPECT_NEAR(rheo::yield_stress(mc, 1000.0f), 10.0f + 577.35f, 0.05f);
  EXPECT_FLOAT_EQ(rheo::yield_stress(mc, -1000.0f), 0.0f);  // tension: clamped
  mc.p_eff = 1.0f - 1000.0f / 2000.0f;                       // saturated, 3.16
  EXPECT_NEAR(rheo::yield_stress(mc, 1000.0f), 10.0f + 288.68f, 0.05f);
}

// mu(I) (Jop, Forterre & Pouliquen 2006, glass beads: mu_s = tan 20.9, mu_2 = tan 32.76,
// I0 = 0.279, d = 0.5 mm, rho_s = 2450): the friction is mu_s at rest, (mu_s + mu_2) / 2 at
// I = I0, tends to mu_2, and is mu_2 where p' = 0 and the material shears.
TEST(RheologyLaws, InertialFrictionIsJopsLaw) {
  auto mp = law(rheo::elastoplastic, 0.0f, 1.0f, 0.0f, 1e9f);
  const float mus = std::tan(20.9f * 3.14159265f / 180.0f), mu2 = std::tan(32.76f * 3.14159265f / 180.0f);
  const float d = 5e-4f, rhos = 2450.0f, p = 800.0f;
  mp.yield_a = mus;
  mp.yield_a2 = mu2;
  mp.grain_dq = d * std::sqrt(rhos);
  mp.i0 = 0.279f;
  const auto gd_at = [&](float I) { return I * std::sqrt(p / rhos) / d; };  // I = gd d / sqrt(p / rho_s)
  EXPECT_NEAR(rheo::inertial_yield_stress(mp, p, 0.0f), mus * p, 1e-3f);
  EXPECT_NEAR(rheo::inertial_yield_stress(mp, p, gd_at(0.279f)), 0.5f * (mus + mu2) * p, 1e-3f * p);
  for (float I : {0.01f, 0.1f, 1.0f})
    EXPECT_NEAR(rheo::inertial_yield_stress(mp, p, gd_at(I)), (mus + (mu2 - mus) / (0.279f / I + 1.0f)) * p, 1e-4f * p) << I;
  EXPECT_NEAR(rheo::inertial_yield_stress(mp, p, gd_at(1e4f)), mu2 * p, 1e-3f * p);
  EXPECT_FLOAT_EQ(rheo::inertial_yield_stress(mp, -10.0f, 5.0f), 0.0f);  // tension: no friction
  mp.yield_k = 7.0f;
  EXPECT_FLOAT_EQ(rheo::inertial_yield_stress(mp, 0.0f, 0.0f), 7.0f);  // cohesion alone, no 0/0
  mp.yield_a2 = mus;  // off: the rate-independent yield stress
  EXPECT_FLOAT_EQ(rheo::inertial_yield_stress(mp, p, gd_at(1.0f)), rheo::yield_stress(mp, p));
}

// mu(I) on the plastic rate: the return lowers sqrt(J2) from the trial q by G dt gp and lands on
// the yield stress of that gp. In steady shear at gd the stress sits at tau_y(gd) and each step
// adds G dt gd, so the return must give back tau_y(gd) (the plastic rate is the whole rate);
// below the static yield stress nothing is plastic.
TEST(RheologyLaws, PlasticInertialReturnIsConsistent) {
  auto mp = law(rheo::elastoplastic, 0.0f, 1.0f, 0.0f, 1e9f);
  mp.yield_a = std::tan(20.9f * 3.14159265f / 180.0f);
  mp.yield_a2 = std::tan(32.76f * 3.14159265f / 180.0f);
  mp.grain_dq = 5e-4f * std::sqrt(2450.0f);
  mp.i0 = 0.279f;
  for (float p : {1.0f, 800.0f, 5e4f})
    for (float g_dt : {1e-3f, 1.0f, 1e3f})
      for (float gd : {0.1f, 10.0f, 1e3f}) {
        const float tau = rheo::inertial_yield_stress(mp, p, gd);
        EXPECT_NEAR(rheo::plastic_inertial_yield_stress(mp, p, tau + g_dt * gd, g_dt), tau, 2e-4f * tau)
            << p << " " << g_dt << " " << gd;
        for (float q : {1.01f * tau, 1.5f * tau, tau + 2.0f * g_dt * gd}) {  // any trial above yield
          // Reference: the defining equation q - G dt gp = tau_y(gp), bisected in double.
          const double k = mp.grain_dq, c = mp.i0 * std::sqrt(double(p));
          const auto tau_of = [&](double g) { return (mp.yield_a + (mp.yield_a2 - mp.yield_a) * k * g / (k * g + c)) * p; };
          double lo = 0.0, hi = q / g_dt;
          for (int it = 0; it < 200; ++it) {
            const double mid = 0.5 * (lo + hi);
            (q - g_dt * mid > tau_of(mid) ? lo : hi) = mid;
          }
          const float t = rheo::plastic_inertial_yield_stress(mp, p, q, g_dt);
          EXPECT_NEAR(t, tau_of(lo), 2e-4 * t) << p << " " << g_dt << " " << q;
          EXPECT_LE(t, q);
        }
      }
  EXPECT_FLOAT_EQ(rheo::plastic_inertial_yield_stress(mp, 800.0f, 0.9f * mp.yield_a * 800.0f, 1.0f),
                  rheo::yield_stress(mp, 800.0f));  // elastic
  mp.yield_k = 7.0f;
  EXPECT_FLOAT_EQ(rheo::plastic_inertial_yield_stress(mp, 0.0f, 50.0f, 1.0f), 7.0f);  // free surface: cohesion
}

}  // namespace
}  // namespace sekiryu

namespace sekiryu::rheo {
namespace {
// The three pair means stand for mu_i + mu_j: equal to it for equal viscosities, and across a
// 100:1 jump the harmonic one follows the softer side, the arithmetic one the stiffer.
TEST(RheologyLaws, PairMeansAgreeForEqualViscosities) {
  for (uint8_t m : {pair_harmonic, pair_geometric, pair_arithmetic})
    EXPECT_FLOAT_EQ(pair_viscosity(3.0f, 3.0f, m), 6.0f) << int(m);
  EXPECT_NEAR(pair_viscosity(1.0f, 100.0f, pair_harmonic), 400.0f / 101.0f, 1e-5f);
  EXPECT_NEAR(pair_viscosity(1.0f, 100.0f, pair_geometric), 20.0f, 1e-5f);
  EXPECT_NEAR(pair_viscosity(1.0f, 100.0f, pair_arithmetic), 101.0f, 1e-4f);
  EXPECT_EQ(pair_viscosity(0.0f, 0.0f, pair_harmonic), 0.0f);
}
}  // namespace
}  // namespace sekiryu::rheo
