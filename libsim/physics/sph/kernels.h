#pragma once
// Smoothing kernels (thesis 2.5, 2.6), support radius 2h. Each exposes w(r) and
// fac(r) = (dW/dr) / r so that grad_i W_ij = r_ij * fac, r_ij = r_i - r_j.
// T is the precision: float in the particle loops, double in the products (libpost), where
// sums run over few particles and the result is written in double.
#include "sekiryu/sim/hd.h"

namespace sekiryu::sph {

constexpr float kPi = 3.14159265358979f;
constexpr double kPiD = 3.14159265358979323846;

template <class T>
struct WendlandC2T {
  T h = 0, inv_h = 0, aw = 0;  // aw: normalisation
  static WendlandC2T make(T h, int dim) {
    WendlandC2T k;
    const T pi = T(kPiD);
    k.h = h;
    k.inv_h = T(1) / h;
    k.aw = dim == 2 ? T(7) / (T(4) * pi * h * h) : T(21) / (T(16) * pi * h * h * h);
    return k;
  }
  SK_HD T w(T r) const {
    const T q = r * inv_h;
    if (q >= T(2)) return T(0);
    const T t = T(1) - T(0.5) * q;
    return aw * t * t * t * t * (T(2) * q + T(1));
  }
  SK_HD T fac(T r) const {  // (dW/dr)/r
    const T q = r * inv_h;
    if (q >= T(2)) return T(0);
    const T t = T(1) - T(0.5) * q;
    return T(-5) * aw * t * t * t * inv_h * inv_h;
  }
};

template <class T>
struct CubicSplineT {
  T h = 0, inv_h = 0, aw = 0;
  static CubicSplineT make(T h, int dim) {
    CubicSplineT k;
    const T pi = T(kPiD);
    k.h = h;
    k.inv_h = T(1) / h;
    k.aw = dim == 2 ? T(10) / (T(7) * pi * h * h) : T(1) / (pi * h * h * h);
    return k;
  }
  SK_HD T w(T r) const {
    const T q = r * inv_h;
    if (q >= T(2)) return T(0);
    if (q < T(1)) return aw * (T(1) - T(1.5) * q * q + T(0.75) * q * q * q);
    const T t = T(2) - q;
    return aw * T(0.25) * t * t * t;
  }
  SK_HD T fac(T r) const {
    const T q = r * inv_h;
    if (q >= T(2)) return T(0);
    if (q < T(1)) return aw * (T(-3) + T(2.25) * q) * inv_h * inv_h;
    const T t = T(2) - q;
    // q > 1 here, so dividing by q is safe.
    return -aw * T(0.75) * t * t * inv_h * inv_h / q;
  }
};

using WendlandC2 = WendlandC2T<float>;
using CubicSpline = CubicSplineT<float>;

}  // namespace sekiryu::sph
