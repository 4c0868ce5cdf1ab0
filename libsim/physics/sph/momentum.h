#pragma once
// Pair terms of the continuity (2.34) and momentum (2.36) equations, pressure part. fac =
// (dW/dr)/r, gw = grad_i W_ij = r_ij fac. The pressure factor is templated on the precision so
// that the products' wall-force gauge (libpost, double) sums the force the solver applies.
#include "sekiryu/sim/vec.h"

namespace sekiryu::sph {

// drho_i/dt from pair (i, j): rho_i V_j v_ij . grad_i W_ij, V_j = m_j / rho_j.
SK_HD float continuity(float rhoi, float volj, const Vec3f& vij, const Vec3f& gw) {
  return rhoi * volj * dot(vij, gw);
}

// m_j (p_i + p_j) / (rho_i rho_j): pair (i, j) pushes i by -grad_i W_ij times this.
template <class T>
SK_HD T pressure_pair_factor(T mj, T pi, T pj, T rhoi, T rhoj) {
  return mj * (pi + pj) / (rhoi * rhoj);
}

// The pressure acceleration of i from j is minus this.
SK_HD Vec3f pressure_pair(const Vec3f& gw, float mj, float pi, float pj, float rhoi, float rhoj) {
  return gw * pressure_pair_factor(mj, pi, pj, rhoi, rhoj);
}

// Pair (i, j) contribution to the SPH pressure gradient at i: V_j (p_j - p_i) grad_i W_ij.
SK_HD Vec3f pressure_gradient_pair(const Vec3f& gw, float volj, float pi, float pj) {
  return gw * (volj * (pj - pi));
}

// The viscous signal |h v_ij . r_ij / (r^2 + eta^2)| of the time-step limit (2.55).
SK_HD float viscous_signal(float h, const Vec3f& vij, const Vec3f& rij, float r2, float eta2) {
  return fabsf(h * dot(vij, rij) / (r2 + eta2));
}

}  // namespace sekiryu::sph
