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
