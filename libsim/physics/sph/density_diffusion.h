#pragma once
// Density diffusion terms (thesis 2.46-2.49, with METHOD.md's corrected 2.49). Returns the
// contribution of pair (i, j) to drho_i/dt; fac = (dW/dr)/r.
#include <cmath>

#include "sekiryu/sim/vec.h"

namespace sekiryu::sph {

// Molteni & Colagrossi: 2 delta h c0 sum (rho_j - rho_i) (r_ji . grad_i W)/|r|^2 V_j.
SK_HD float ddt_molteni(float rhoi, float rhoj, float r2, float fac, float vj, float dh_c0,
                        float eta2) {
  return 2.0f * dh_c0 * (rhoj - rhoi) * (-r2 * fac) / (r2 + eta2) * vj;
}

// Fourtakas et al. 2020: the dynamic part only, the hydrostatic density difference removed:
// rho^H_ji = rho0 [ (1 + rho0 g z_ij / B)^(1/gamma) - 1 ], g z_ij = -(gravity . r_ij).
SK_HD float ddt_fourtakas(float rhoi, float rhoj, float gz_ij, float r2, float fac, float vj,
                          float dh_c0, float eta2, float rho0, float inv_b, float inv_gamma) {
  // Within one kernel support x = rho0 g z_ij / B is ~1e-3, where (1 + x)^(1/gamma) - 1 as a
  // cubic series is exact to float rounding (|error| < x^4) and costs no powf.
  const float x = rho0 * gz_ij * inv_b;
  const float a = inv_gamma;
  const float series = x * (a + x * (0.5f * a * (a - 1.0f) + x * (a * (a - 1.0f) * (a - 2.0f) / 6.0f)));
  const float rho_h = rho0 * (fabsf(x) < 1e-2f ? series : powf(fmaxf(1.0f + x, 1e-6f), a) - 1.0f);
  return 2.0f * dh_c0 * ((rhoj - rhoi) - rho_h) * (-r2 * fac) / (r2 + eta2) * vj;
}

}  // namespace sekiryu::sph
