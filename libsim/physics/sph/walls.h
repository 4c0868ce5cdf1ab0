#pragma once
// Wall terms: the fluid-extrapolated wall pressure and velocity (Adami, Hu & Adams 2012) and the
// hydrostatic continuation of a held bed into the terrain under it.
#include <cmath>

#include "sekiryu/sim/vec.h"

namespace sekiryu::sph {

// Fluid particle f's term in the wall pressure sum p_w sum_f W = sum_f (p_f + rho_f g . r_wf) W.
SK_HD float wall_pressure_term(float pf, float rhof, const Vec3f& gravity, const Vec3f& r_wf) {
  return pf + rhof * dot(gravity, r_wf);
}

// p_w from the sums of wall_pressure_term W and of W; walls never pull (p_w >= 0).
SK_HD float wall_pressure(float sum_pw, float sum_w) {
  return sum_w > 0.0f ? fmaxf(sum_pw / sum_w, 0.0f) : 0.0f;
}

// The wall velocity 2 v_wall - v~ (v~ = sum_f v_f W / sum_f W) for which the velocity
// interpolated across the wall surface vanishes there (relative to the wall).
SK_HD Vec3f wall_velocity(const Vec3f& v_wall, const Vec3f& sum_vw, float sum_w) {
  return sum_w > 0.0f ? v_wall * 2.0f - sum_vw * (1.0f / sum_w) : v_wall;
}

// The pressure a held bed particle i sees at a terrain particle at r_i - r_ij: its own,
// continued hydrostatically (the terrain stands for bed material going on below).
SK_HD float hydrostatic_continuation(float pi, float rhoi, const Vec3f& gravity, const Vec3f& rij) {
  return pi - rhoi * dot(gravity, rij);
}

}  // namespace sekiryu::sph
