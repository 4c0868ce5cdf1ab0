#pragma once
// Wall passes: the walls' viscous velocity and pressure extrapolated from the fluid.
#include "neighbours.h"
#include "sph/kernels.h"
#include "sph/walls.h"

namespace sekiryu::detail {

// The velocity particle j shows the viscous terms: a wall's extrapolated one where the scene asks.
SK_HD Vec3f viscous_velocity(const ParticlesView& p, uint32_t j) {
  return p.wall_vel && is_boundary(p.kind[j]) ? p.wall_vel[j] : p.vel[j];
}

// Wall velocity extrapolation (viscosity.wall_velocity: extrapolated; Adami, Hu & Adams 2012):
// a wall particle takes 2 v_wall - v~, v~ the kernel-weighted mean velocity of the fluid around
// it, so that the velocity interpolated across the wall surface vanishes there (relative to the
// wall) rather than at the wall particle's centre; DBC alone lets the first fluid rows slip.
// Only wall entries are written: viscous_velocity() reads no other.
template <class K>
struct WallVelocityPass {
  ParticlesView p;
  GridView g;
  ForceParams f;
  K k;
  Vec3f* out;
  SK_HD void operator()(uint32_t i) const {
    if (!is_boundary(p.kind[i])) return;
    const Vec3f vi = p.vel[i];
    const double xi = p.x[i], yi = p.y[i], zi = p.z[i];
    Vec3f sv{0, 0, 0};
    float sw = 0;
    if (asleep(g, p.kind[i], i)) {  // no fluid near: the empty sums
      out[i] = sph::wall_velocity(vi, sv, sw);
      return;
    }
    auto body = [&](uint32_t j) SK_INLINE_LAMBDA {
      if (p.kind[j] != uint8_t(Kind::fluid)) return;
      const Vec3f rij = g.diff(xi, yi, zi, p.x[j], p.y[j], p.z[j]);
      const float r2 = norm2(rij);
      if (r2 >= f.r2max) return;
      const float w = k.w(sqrtf(r2));
      sv += p.vel[j] * w;
      sw += w;
    };
    int ix, iy, iz;
    cell_of(g, xi, yi, zi, ix, iy, iz);
    for_each_candidate(g, ix, iy, iz, body);
    out[i] = sph::wall_velocity(vi, sv, sw);
  }
};

// Wall pressure from the fluid (Adami, Hu & Adams 2012): p_w = (sum_f p_f W + g . sum_f rho_f
// r_wf W) / sum_f W, written as the wall's density through the wall EOS, so that a flow sliding
// over a wall cannot pump the wall's pressure up (DBC integrates it and clamps it at rho0).
template <class K>
struct WallPressurePass {
  ParticlesView p;
  GridView g;
  ForceParams f;
  K k;
  RheoView rv;
  SK_HD void operator()(uint32_t i) const {
    if (!is_boundary(p.kind[i])) return;
    const double xi = p.x[i], yi = p.y[i], zi = p.z[i];
    float sp = 0, sw = 0;
    if (asleep(g, p.kind[i], i)) {  // no fluid near: the empty sums
      p.rho[i] = f.eos.density(sph::wall_pressure(sp, sw));
      return;
    }
    auto body = [&](uint32_t j) SK_INLINE_LAMBDA {
      if (p.kind[j] != uint8_t(Kind::fluid)) return;
      const Vec3f rij = g.diff(xi, yi, zi, p.x[j], p.y[j], p.z[j]);
      const float r2 = norm2(rij);
      if (r2 >= f.r2max) return;
      const float w = k.w(sqrtf(r2));
      const float rhoj = p.rho[j];
      const float pj = p.material ? rv.mat[p.material[j]].eos.pressure(rhoj) : f.eos.pressure(rhoj);
      sp += w * sph::wall_pressure_term(pj, rhoj, f.gravity, rij);
      sw += w;
    };
    int ix, iy, iz;
    cell_of(g, xi, yi, zi, ix, iy, iz);
    for_each_candidate(g, ix, iy, iz, body);
    p.rho[i] = f.eos.density(sph::wall_pressure(sp, sw));
  }
};

}  // namespace sekiryu::detail
