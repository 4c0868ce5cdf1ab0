#pragma once
// Tait equation of state (thesis 2.33) and its inverse. T is the precision of the constants:
// float in the particle loops, double in the products and in particle generation.
#include <cmath>

#include "sekiryu/sim/hd.h"

namespace sekiryu::sph {

SK_HD float pow_of(float a, float b) { return powf(a, b); }
SK_HD double pow_of(double a, double b) { return pow(a, b); }

template <class T>
struct TaitT {
  T rho0 = 1000, inv_rho0 = T(1e-3), b = 0, gamma = 7;
  bool gamma7 = true;  // the common case takes a multiply chain instead of pow
  static TaitT make(T rho0, T c0, T gamma) {
    TaitT e;
    e.rho0 = rho0;
    e.inv_rho0 = T(1) / rho0;
    e.gamma = gamma;
    e.b = rho0 * c0 * c0 / gamma;  // B = rho0 c0^2 / gamma
    e.gamma7 = gamma == T(7);
    return e;
  }
  // p = B ((rho / rho0)^gamma - 1)
  SK_HD T pressure(T rho) const {
    const T x = rho * inv_rho0;
    if (gamma7) {
      const T x2 = x * x;
      return b * (x2 * x2 * x2 * x - T(1));
    }
    return b * (pow_of(x, gamma) - T(1));
  }
  // The density that gives pressure p, rho0 (1 + p / B)^(1/gamma), evaluated in the precision of
  // p (the hydrostatic initial state asks in double of the solver's float EOS).
  template <class P>
  SK_HD P density(P p) const {
    return P(rho0) * pow_of(P(1) + p / P(b), P(1) / P(gamma));
  }
};

using Tait = TaitT<float>;

}  // namespace sekiryu::sph
