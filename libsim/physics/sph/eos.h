#pragma once
// Tait equation of state (thesis 2.33) and its hydrostatic inverse.
#include <cmath>

#include "sekiryu/sim/hd.h"

namespace sekiryu::sph {

struct Tait {
  float rho0 = 1000.0f, inv_rho0 = 1e-3f, b = 0.0f, gamma = 7.0f;
  bool gamma7 = true;  // the common case takes a multiply chain instead of powf
  static Tait make(float rho0, float c0, float gamma) {
    Tait e;
    e.rho0 = rho0;
    e.inv_rho0 = 1.0f / rho0;
    e.gamma = gamma;
    e.b = rho0 * c0 * c0 / gamma;
    e.gamma7 = gamma == 7.0f;
    return e;
  }
  SK_HD float pressure(float rho) const {
    const float x = rho * inv_rho0;
    if (gamma7) {
      const float x2 = x * x;
      return b * (x2 * x2 * x2 * x - 1.0f);
    }
    return b * (powf(x, gamma) - 1.0f);
  }
  // Density that gives pressure p (used for the hydrostatic initial state).
  double density(double p) const { return rho0 * std::pow(1.0 + p / b, 1.0 / gamma); }
};

}  // namespace sekiryu::sph
