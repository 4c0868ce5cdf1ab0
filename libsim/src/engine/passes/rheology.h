#pragma once
// Velocity gradient and strain rate, the SPS and rheology pre-passes, bed yield and deposition.
#include "walls.h"
#include "sph/viscosity.h"

namespace sekiryu::detail {

// Velocity gradient L[a][b] = d v_a / d x_b at particle i, from all neighbours (walls included,
// with their viscous velocity); mass_of(j) is the neighbour's mass (uniform, or per material).
// on_pair(j, r_ij, r, vol_j, fac_ij) sees every neighbour of the sweep, fac_ij = W'(r)/r being the
// factor of grad W it already holds, so that a caller gathering something else over the same
// neighbours (the elastoplastic yield pressure, the correction moment) needs no second sweep.
template <class K, class M, class C>
SK_HD void velocity_gradient(const ParticlesView& p, const GridView& g, const ForceParams& f, const K& k,
                             uint32_t i, const M& mass_of, const C& on_pair, float (&L)[3][3]) {
  const double xi = p.x[i], yi = p.y[i], zi = p.z[i];
  const Vec3f vi = p.vel[i];
  for (auto& row : L) row[0] = row[1] = row[2] = 0.0f;
  auto body = [&](uint32_t j) SK_INLINE_LAMBDA {
    if (j == i) return;
    const Vec3f rij = g.diff(xi, yi, zi, p.x[j], p.y[j], p.z[j]);
    const float r2 = norm2(rij);
    if (r2 >= f.r2max || r2 < 1e-24f) return;
    const float r = sqrtf(r2);
    const float vj = mass_of(j) / p.rho[j];
    const float fac = k.fac(r);
    on_pair(j, rij, r, vj, fac);
    const Vec3f gw = rij * fac;
    const Vec3f dv = (viscous_velocity(p, j) - vi) * vj;
    L[0][0] += dv.x * gw.x; L[0][1] += dv.x * gw.y; L[0][2] += dv.x * gw.z;
    L[1][0] += dv.y * gw.x; L[1][1] += dv.y * gw.y; L[1][2] += dv.y * gw.z;
    L[2][0] += dv.z * gw.x; L[2][1] += dv.z * gw.y; L[2][2] += dv.z * gw.z;
  };
  int ix, iy, iz;
  cell_of(g, xi, yi, zi, ix, iy, iz);
  for_each_candidate(g, ix, iy, iz, body);
}

// Strain-rate tensor D = sym(grad v) at particle i.
template <class K, class M>
SK_HD sph::Sym3 strain_rate(const ParticlesView& p, const GridView& g, const ForceParams& f, const K& k,
                            uint32_t i, const M& mass_of) {
  float L[3][3];
  velocity_gradient(p, g, f, k, i, mass_of, [](uint32_t, const Vec3f&, float, float, float) SK_INLINE_LAMBDA {}, L);
  return {L[0][0], 0.5f * (L[0][1] + L[1][0]), 0.5f * (L[0][2] + L[2][0]),
          L[1][1], 0.5f * (L[1][2] + L[2][1]), L[2][2]};
}

// SPS pre-pass: strain rate from the velocity gradient, then tau/rho (2.44-2.45).
template <class K>
struct SpsPass {
  ParticlesView p;
  GridView g;
  ForceParams f;
  K k;
  sph::Sym3* tau;
  float delta;  // filter width (dp)
  float cs, ci;
  SK_HD void operator()(uint32_t i) const {
    if (p.kind[i] != uint8_t(Kind::fluid)) {
      tau[i] = sph::Sym3{0, 0, 0, 0, 0, 0};
      return;
    }
    const sph::Sym3 s = strain_rate(p, g, f, k, i, [&](uint32_t) SK_INLINE_LAMBDA { return f.mass; });
    tau[i] = sph::sps_stress_over_rho(s, cs, ci, delta);
  }
};

// The pressure the yield stress reads: p' = p - p_w where the particle's material transports its
// pore pressure (materials[].pore_pressure), else p (the material's p_eff applies 3.16).
SK_HD float yield_pressure(const RheoView& rv, uint8_t material, uint32_t i, float p) {
  return rv.pw && rv.pore_on[material] ? p - rv.pw[i] : p;
}

// A fluid particle that came to rest (deposition): held like a bed particle.
SK_HD bool is_deposited(const RheoView& rv, uint8_t kind, uint32_t i) {
  return rv.deposit && kind == uint8_t(Kind::fluid) && rv.deposit[i] == 2;
}

// Rheology pre-pass: shear rate from the velocity gradient (all neighbours, walls included),
// yield stress from the particle's own pressure, effective viscosity (3.1-3.12). A held bed
// particle also runs the strain test of 3.13: it yields when the stress its shear rate would
// carry, mu_eff gamma_dot, exceeds tau_y.
template <class K>
struct RheologyPass {
  ParticlesView p;
  GridView g;
  ForceParams f;
  K k;
  RheoView rv;
  SK_HD void operator()(uint32_t i) const {
    const uint8_t kind = p.kind[i];
    if (is_boundary(kind)) {
      rv.mu[i] = 0.0f;
      return;
    }
    const rheo::MaterialParams& mi = rv.mat[p.material[i]];
    if (rv.stress && mi.law == rheo::elastoplastic) {
      // No viscosity: the stress is carried elastically up to the yield stress. It advances once
      // per step (the first evaluation), with the velocity the integrator has just produced.
      rv.mu[i] = 0.0f;
      if (rv.yield) rv.yield[i] = 0;
      if (!(rv.stress_dt > 0.0f)) return;
      // The yield stress reads the kernel mean of the compressive pressure of the particle and
      // its neighbours: a layer spreading over the floor is stretched into (numerical) tension,
      // and its own pressure alone would leave it frictionless. Walls join the mean only where
      // they carry the fluid's extrapolated pressure: without them the mean is one-sided at the
      // floor and reads the first rows' p' from shallower neighbours (a 2-row layer's first row:
      // 173 Pa against its own 216), which lets the floor slip; a DBC wall's pressure is pumped
      // by the flow and would not be the fluid's.
      float L[3][3];
      const auto mass_of = [&](uint32_t j) SK_INLINE_LAMBDA {
        return is_boundary(p.kind[j]) ? f.mass : rv.mat[p.material[j]].mass;
      };
      const auto pressure_of = [&](uint32_t j) SK_INLINE_LAMBDA {
        return fmaxf(0.0f, is_boundary(p.kind[j]) ? f.eos.pressure(p.rho[j])
                                                   : rv.mat[p.material[j]].eos.pressure(p.rho[j]));
      };
      const float w0 = k.w(0.0f) * (mi.mass / p.rho[i]);
      float pw = w0 * pressure_of(i), sw = w0;
      // velocity_gradient: corrected: M = sum_j V_j r_ji (x) grad W_ij over the same sweep.
      float M[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
      const bool corrected = mi.corrected_gradient;
      velocity_gradient(p, g, f, k, i, mass_of, [&](uint32_t j, const Vec3f& rij, float r, float vj, float fac) SK_INLINE_LAMBDA {
        if (corrected) rheo::add_gradient_moment(M, rij, -vj * fac);
        if (!rv.wall_pressure && is_boundary(p.kind[j])) return;
        const float vw = k.w(r) * vj;
        pw += vw * pressure_of(j);
        sw += vw;
      }, L);
      if (corrected) rheo::correct_gradient(L, M);
      const float pbar = yield_pressure(rv, p.material[i], i, pw / sw);
      const sph::Sym3 t = rheo::elastic_trial_stress(rv.stress[i], L, mi.two_g, rv.stress_dt);
      const float q = rheo::deviator_norm(t);
      // mu(I) only where the material has it: the rate-independent branch solves for no plastic rate.
      const float tau_y = mi.yield_a2 != mi.yield_a
                              ? rheo::plastic_inertial_yield_stress(mi, pbar, q, 0.5f * mi.two_g * rv.stress_dt)
                              : rheo::yield_stress(mi, pbar);
      rv.stress[i] = rheo::radial_return(t, q, tau_y);
      return;
    }
    const sph::Sym3 d = strain_rate(p, g, f, k, i, [&](uint32_t j) SK_INLINE_LAMBDA {
      return is_boundary(p.kind[j]) ? f.mass : rv.mat[p.material[j]].mass;
    });
    const float dd = d.xx * d.xx + d.yy * d.yy + d.zz * d.zz + 2.0f * (d.xy * d.xy + d.xz * d.xz + d.yz * d.yz);
    const float gd = sqrtf(2.0f * dd);
    const float tau_y = rheo::yield_stress(mi, yield_pressure(rv, p.material[i], i, mi.eos.pressure(p.rho[i])));
    const float mu = rheo::effective_viscosity(mi, gd, tau_y);
    rv.mu[i] = mu;
    if (!rv.yield) return;
    const bool yielded = tau_y >= 0.0f && mu * gd > tau_y;
    if (kind == uint8_t(Kind::bed) || is_deposited(rv, kind, i)) {
      rv.yield[i] = yielded ? 1 : 0;
      return;
    }
    rv.yield[i] = 0;
    // Deposition: the capped law lets a deposit creep at the cap's rate for ever (and a
    // cohesionless surface, where p' -> 0, never counts as un-yielded); a particle that has
    // flowed faster than the deposit speed and is back below it is held instead, like a bed
    // particle, until its yield tests pass. The first motion from rest must exceed the speed:
    // a source at rest is not a deposit.
    if (rv.deposit && mi.deposit_speed2 > 0.0f) {
      if (norm2(p.vel[i]) >= mi.deposit_speed2) rv.deposit[i] = 1;
      else if (rv.deposit[i] == 1) rv.deposit[i] = 2;
    }
  }
};

// A held bed particle whose yield test passed this step joins the flow, for good, and its group
// keeps how (yield 1: the strain test, flow in its support: entrained; 2: the stability test with
// nothing moving in its support: bed failure). A deposited one flows again (and deposits again
// only after it has flowed faster than the deposit speed).
struct BedYieldPass {
  uint8_t* kind;
  uint8_t* group;
  const uint8_t* yield;
  uint8_t* deposit;  // deposition state, or null
  SK_HD void operator()(uint32_t i) const {
    if (!yield[i]) return;
    if (kind[i] == uint8_t(Kind::bed)) {
      kind[i] = uint8_t(Kind::fluid);
      group[i] = uint8_t(yield[i] == 2 ? BedRelease::failed : BedRelease::entrained);
    }
    else if (deposit && deposit[i] == 2) deposit[i] = 0;
  }
};

// Deposition: a deposited particle loses its remaining speed, so that with no acceleration it
// stays where it stopped.
struct RestPass {
  Vec3f* vel;
  Vec3f* vel_m1;  // Verlet's previous velocity, else null
  const uint8_t* kind;
  const uint8_t* deposit;
  SK_HD void operator()(uint32_t i) const {
    if (kind[i] != uint8_t(Kind::fluid) || deposit[i] != 2) return;
    vel[i] = Vec3f{0, 0, 0};
    if (vel_m1) vel_m1[i] = Vec3f{0, 0, 0};
  }
};

// Deposition state after a restart (it is not in the snapshot): a fluid particle of a
// depositing material exactly at rest was deposited, any other has flowed.
struct RestartDepositPass {
  const Vec3f* vel;
  const uint8_t* kind;
  const uint8_t* material;
  RheoView rv;
  SK_HD void operator()(uint32_t i) const {
    const Vec3f v = vel[i];
    const bool depositing = kind[i] == uint8_t(Kind::fluid) && rv.mat[material[i]].deposit_speed2 > 0.0f;
    rv.deposit[i] = !depositing ? 0 : (v.x == 0.0f && v.y == 0.0f && v.z == 0.0f) ? 2 : 1;
  }
};

// Moving particles of yield-stress materials, and those at their material's cap: a particle is
// at the cap when its effective viscosity is within 0.1% of mu_max (the laws clamp to it).
struct CapCount {
  uint32_t moving, capped;
};
struct CapCountOf {
  const float* mu;
  const uint8_t* kind;
  const uint8_t* material;
  const uint8_t* deposit;  // null without deposition
  float mu_max[kMaxMaterials];
  bool counted[kMaxMaterials];  // yield-stress laws only
  SK_HD CapCount operator()(uint32_t i) const {
    if (kind[i] != uint8_t(Kind::fluid) || (deposit && deposit[i] == 2)) return {0u, 0u};
    const uint8_t m = material[i];
    if (!counted[m]) return {0u, 0u};
    return {1u, mu[i] >= 0.999f * mu_max[m] ? 1u : 0u};
  }
};
struct CapCountSum {
  SK_HD CapCount operator()(const CapCount& a, const CapCount& b) const {
    return {a.moving + b.moving, a.capped + b.capped};
  }
};

}  // namespace sekiryu::detail
