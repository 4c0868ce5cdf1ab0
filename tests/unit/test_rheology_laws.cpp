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
