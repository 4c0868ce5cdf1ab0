#pragma once
// Smoothing kernels (thesis 2.5, 2.6), support radius 2h. Each exposes w(q) and
// fac(r) = (dW/dr) / r so that grad_i W_ij = r_ij * fac, r_ij = r_i - r_j.
#include "sekiryu/sim/hd.h"

namespace sekiryu::sph {

constexpr float kPi = 3.14159265358979f;

struct WendlandC2 {
  float h = 0, inv_h = 0, aw = 0;  // aw: normalisation
  static WendlandC2 make(float h, int dim) {
    WendlandC2 k;
    k.h = h;
    k.inv_h = 1.0f / h;
    k.aw = dim == 2 ? 7.0f / (4.0f * kPi * h * h) : 21.0f / (16.0f * kPi * h * h * h);
    return k;
  }
  SK_HD float w(float r) const {
    const float q = r * inv_h;
    if (q >= 2.0f) return 0.0f;
    const float t = 1.0f - 0.5f * q;
    return aw * t * t * t * t * (2.0f * q + 1.0f);
  }
  SK_HD float fac(float r) const {  // (dW/dr)/r
    const float q = r * inv_h;
    if (q >= 2.0f) return 0.0f;
    const float t = 1.0f - 0.5f * q;
    return -5.0f * aw * t * t * t * inv_h * inv_h;
  }
};

struct CubicSpline {
  float h = 0, inv_h = 0, aw = 0;
  static CubicSpline make(float h, int dim) {
    CubicSpline k;
    k.h = h;
    k.inv_h = 1.0f / h;
    k.aw = dim == 2 ? 10.0f / (7.0f * kPi * h * h) : 1.0f / (kPi * h * h * h);
    return k;
  }
  SK_HD float w(float r) const {
    const float q = r * inv_h;
    if (q >= 2.0f) return 0.0f;
    if (q < 1.0f) return aw * (1.0f - 1.5f * q * q + 0.75f * q * q * q);
    const float t = 2.0f - q;
    return aw * 0.25f * t * t * t;
  }
  SK_HD float fac(float r) const {
    const float q = r * inv_h;
    if (q >= 2.0f) return 0.0f;
    if (q < 1.0f) return aw * (-3.0f + 2.25f * q) * inv_h * inv_h;
    const float t = 2.0f - q;
    // q > 1 here, so dividing by q is safe.
    return -aw * 0.75f * t * t * inv_h * inv_h / q;
  }
};

}  // namespace sekiryu::sph
