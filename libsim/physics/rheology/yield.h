#pragma once
// A material's yield criterion tau_y = a p' + k, p' = p_eff p (thesis 3.9-3.12, 3.16;
// docs/rheology.md), from one place: the particle loops' MaterialParams take their coefficients
// from it, and `sekiryu prepare` the infinite-slope factor of safety of an erosion zone under
// the solver's own stability test (3.15). Host only (it reads the scene's Material).
#include <cmath>
#include <limits>

#include "sekiryu/sim/scene.h"

namespace sekiryu::rheo {

struct YieldCriterion {
  double a = 0;      // friction coefficient on p'
  double k = 0;      // Pa, cohesion term (or the constant yield stress)
  double p_eff = 1;  // p' / p: 1 - rho_w / rho_sat for a saturated mixture
};

// The friction coefficient of a friction angle in the material's criterion: tan(phi) for
// Mohr-Coulomb; Drucker-Prager 3-D (3.12), else plane strain (3.11).
inline double yield_friction(const Material& m, double phi_deg, int dimension) {
  const double phi = phi_deg * M_PI / 180.0;
  switch (m.yield) {
    case YieldKind::constant: return 0.0;
    case YieldKind::mohr_coulomb: return std::tan(phi);
    case YieldKind::drucker_prager:
      return dimension == 3 ? 2.0 * std::sqrt(3.0) * std::sin(phi) / (3.0 - std::sin(phi))
                            : 3.0 * std::tan(phi) / std::sqrt(9.0 + 12.0 * std::tan(phi) * std::tan(phi));
  }
  return 0.0;
}

inline YieldCriterion yield_criterion(const Material& m, int dimension) {
  YieldCriterion y;
  const double phi = m.phi * M_PI / 180.0, c = m.cohesion;
  y.a = yield_friction(m, m.phi, dimension);
  switch (m.yield) {
    case YieldKind::constant: y.k = m.tau_y; break;
    case YieldKind::mohr_coulomb: y.k = c; break;
    case YieldKind::drucker_prager:
      y.k = dimension == 3 ? 2.0 * std::sqrt(3.0) * c * std::cos(phi) / (3.0 - std::sin(phi))
                           : 3.0 * c / std::sqrt(9.0 + 12.0 * std::tan(phi) * std::tan(phi));
      break;
  }
  y.p_eff = m.saturated ? 1.0 - m.pore_fluid_rho0 / m.rho0 : 1.0;
  return y;
}

// The factor of safety of a held particle at pressure p on an infinite slope tan(theta): the
// stability test fails it when the static shear stress tan(theta) p' exceeds a p' + k.
inline double infinite_slope_safety(const YieldCriterion& y, double tan_theta, double p) {
  const double inf = std::numeric_limits<double>::infinity();
  if (!(tan_theta > 0)) return inf;
  const double pe = y.p_eff * p;
  if (!(pe > 0)) return y.k > 0 ? inf : y.a / tan_theta;
  return (y.a * pe + y.k) / (tan_theta * pe);
}

}  // namespace sekiryu::rheo
