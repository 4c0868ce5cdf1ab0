// Kernels: unit integral (numerical quadrature), gradient = finite difference of W (an
// independent derivative), antisymmetry of grad W, compact support.
#include <gtest/gtest.h>

#include <cmath>

#include "sph/kernels.h"

namespace sekiryu::sph {
namespace {

template <class K>
double integral(int dim, float h) {
  const K k = K::make(h, dim);
  const int n = dim == 2 ? 400 : 120;  // cells per side over [-2h, 2h]
  const double step = 4.0 * h / n;
  double sum = 0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      for (int c = 0; c < (dim == 3 ? n : 1); ++c) {
        const double x = -2 * h + (a + 0.5) * step, y = -2 * h + (b + 0.5) * step;
        const double z = dim == 3 ? -2 * h + (c + 0.5) * step : 0.0;
        sum += k.w(float(std::sqrt(x * x + y * y + z * z)));
      }
  return sum * std::pow(step, dim);
}

template <class K>
void check_kernel(int dim) {
  const float h = 0.013f;
  EXPECT_NEAR(integral<K>(dim, h), 1.0, 2e-3) << "dim " << dim;
  const K k = K::make(h, dim);
  EXPECT_NEAR(k.w(2.0f * h), 0.0f, 1e-6f * k.aw);
  EXPECT_EQ(k.w(2.0f * h * 1.0001f), 0.0f);
  EXPECT_EQ(k.fac(2.0f * h * 1.0001f), 0.0f);
  for (float q = 0.05f; q < 1.99f; q += 0.0731f) {
    const double r = q * h, e = 1e-4 * h;
    const double dwdr = (double(k.w(float(r + e))) - double(k.w(float(r - e)))) / (2 * e);
    EXPECT_NEAR(k.fac(float(r)) * r, dwdr, 2e-3 * std::abs(dwdr) + 1e-3 * k.aw / h) << "q " << q;
  }
  // grad_i W_ij = r_ij fac(|r_ij|) must be exactly antisymmetric in i, j.
  const float rx = 0.3f * h, ry = -0.7f * h, rz = 0.2f * h;
  const float f = k.fac(std::sqrt(rx * rx + ry * ry + rz * rz));
  const float g = k.fac(std::sqrt((-rx) * (-rx) + (-ry) * (-ry) + (-rz) * (-rz)));
  EXPECT_EQ(rx * f, -((-rx) * g));
  EXPECT_EQ(ry * f, -((-ry) * g));
}

TEST(Kernels, WendlandC2NormalisedWithConsistentGradient2D) { check_kernel<WendlandC2>(2); }
TEST(Kernels, WendlandC2NormalisedWithConsistentGradient3D) { check_kernel<WendlandC2>(3); }
TEST(Kernels, CubicSplineNormalisedWithConsistentGradient2D) { check_kernel<CubicSpline>(2); }
TEST(Kernels, CubicSplineNormalisedWithConsistentGradient3D) { check_kernel<CubicSpline>(3); }

}  // namespace
}  // namespace sekiryu::sph

#include "sph/density_diffusion.h"
#include "sph/eos.h"

namespace sekiryu::sph {
namespace {

// The hydrostatic density difference of Fourtakas (corrected 2.49) against the closed form in
// double precision, across the series branch and the powf branch.
TEST(DensityDiffusion, FourtakasHydrostaticPartMatchesClosedForm) {
  const float rho0 = 1000, c0 = 30, gamma = 7;
  const float b = rho0 * c0 * c0 / gamma;
  for (double gz : {-50.0, -1.0, -0.05, -1e-3, 0.0, 1e-3, 0.05, 1.0, 50.0}) {
    // With rho_j - rho_i equal to the exact hydrostatic difference the term must vanish.
    const double exact = rho0 * (std::pow(1.0 + rho0 * gz / b, 1.0 / gamma) - 1.0);
    const float rhoi = 1000.0f, rhoj = float(1000.0 + exact);
    const float d = ddt_fourtakas(rhoi, rhoj, float(gz), 1e-4f, -1.0f, 1e-6f, 1.0f, 1e-8f, rho0,
                                  1.0f / b, 1.0f / gamma);
    const float scale = ddt_molteni(rhoi, rhoi + 1.0f, 1e-4f, -1.0f, 1e-6f, 1.0f, 1e-8f);
    EXPECT_LT(std::abs(d), 2e-3f * std::abs(scale) * std::max(1.0, std::abs(exact))) << "g z_ij " << gz;
  }
}

TEST(Eos, TaitPressureAndInverse) {
  const Tait e = Tait::make(1000.0f, 20.0f, 7.0f);
  EXPECT_FLOAT_EQ(e.b, 1000.0f * 400.0f / 7.0f);
  EXPECT_FLOAT_EQ(e.pressure(1000.0f), 0.0f);
  for (double p : {10.0, 1e3, 1e4}) EXPECT_NEAR(e.pressure(float(e.density(p))), p, 1e-3 * p + 0.5);
  const Tait g5 = Tait::make(1000.0f, 20.0f, 5.0f);  // the powf branch
  EXPECT_NEAR(g5.pressure(1010.0f), g5.b * (std::pow(1.01, 5.0) - 1.0), 1e-3 * g5.b * 0.05);
}

}  // namespace
}  // namespace sekiryu::sph
