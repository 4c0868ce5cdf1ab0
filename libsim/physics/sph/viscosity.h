#pragma once
// Viscous terms of the momentum equation (thesis 2.41-2.45). Each returns the acceleration
// contribution of pair (i, j); fac = (dW/dr)/r, so grad_i W = r_ij * fac.
#include <cmath>

#include "sekiryu/sim/vec.h"

namespace sekiryu::sph {

// Monaghan artificial viscosity (2.41-2.42): only for approaching pairs.
SK_HD Vec3f artificial_viscosity(const Vec3f& rij, const Vec3f& vij, float r2, float fac,
                                 float mj, float rho_mean, float alpha, float c0, float h,
                                 float eta2) {
  const float vr = dot(vij, rij);
  if (vr >= 0.0f) return {0.0f, 0.0f, 0.0f};
  const float mu = h * vr / (r2 + eta2);
  const float pi_ij = -alpha * c0 * mu / rho_mean;
  return rij * (-mj * pi_ij * fac);
}

// Lo & Shao laminar viscosity (2.43).
SK_HD Vec3f laminar_viscosity(const Vec3f& vij, float r2, float fac,
                              float mj, float rhoi, float rhoj, float nu, float eta2) {
  const float rgw = r2 * fac;  // r_ij . grad W
  return vij * (mj * 4.0f * nu * rgw / ((rhoi + rhoj) * (r2 + eta2)));
}

// Morris et al. 1997 viscous term with a pair viscosity mu_ij (rheology.h's pair mean of the two
// effective viscosities): m_j mu_ij r^2 fac / (rho_i rho_j (r^2 + eta^2)) v_ij.
// The factor itself (negative: fac < 0) is what the implicit viscous step (viscosity.implicit)
// assembles its system from, so both read one expression.
SK_HD float morris_coefficient(float mj, float mu_ij, float r2, float fac, float rhoi, float rhoj, float eta2) {
  return mj * mu_ij * r2 * fac / (rhoi * rhoj * (r2 + eta2));
}
SK_HD Vec3f morris_viscosity(const Vec3f& vij, float mj, float mu_ij, float r2, float fac, float rhoi,
                             float rhoj, float eta2) {
  return vij * morris_coefficient(mj, mu_ij, r2, fac, rhoi, rhoj, eta2);
}

// Symmetric tensor stored as xx, xy, xz, yy, yz, zz.
struct Sym3 {
  float xx, xy, xz, yy, yz, zz;
};

// SPS (Smagorinsky) sub-particle stress over rho (2.44-2.45): tau/rho from the strain rate S.
SK_HD Sym3 sps_stress_over_rho(const Sym3& s, float cs, float ci, float delta) {
  const float s2 = s.xx * s.xx + s.yy * s.yy + s.zz * s.zz +
                   2.0f * (s.xy * s.xy + s.xz * s.xz + s.yz * s.yz);
  const float smag = sqrtf(2.0f * s2);
  const float nut = (cs * delta) * (cs * delta) * smag;
  const float tr3 = (s.xx + s.yy + s.zz) / 3.0f;
  const float iso = (2.0f / 3.0f) * ci * delta * delta * smag * smag;
  return {2.0f * nut * (s.xx - tr3) - iso, 2.0f * nut * s.xy, 2.0f * nut * s.xz,
          2.0f * nut * (s.yy - tr3) - iso, 2.0f * nut * s.yz, 2.0f * nut * (s.zz - tr3) - iso};
}

// Pair acceleration from the SPS stresses: sum m_j (T_i/rho_i + T_j/rho_j) . grad W,
// T = tau/rho.
SK_HD Vec3f sps_acceleration(const Sym3& ti, const Sym3& tj, float rhoi, float rhoj,
                             const Vec3f& gw, float mj) {
  const float a = 1.0f / rhoi, b = 1.0f / rhoj;
  const float xx = ti.xx * a + tj.xx * b, xy = ti.xy * a + tj.xy * b, xz = ti.xz * a + tj.xz * b;
  const float yy = ti.yy * a + tj.yy * b, yz = ti.yz * a + tj.yz * b, zz = ti.zz * a + tj.zz * b;
  return Vec3f{xx * gw.x + xy * gw.y + xz * gw.z, xy * gw.x + yy * gw.y + yz * gw.z,
               xz * gw.x + yz * gw.y + zz * gw.z} *
         mj;
}

}  // namespace sekiryu::sph
