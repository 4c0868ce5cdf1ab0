#pragma once
// The particle loops, written once as functors with SK_HD call operators: the OpenMP backend
// runs them in a parallel for, the CUDA backend in a kernel. Physics formulas come from
// libsim/physics (sph/, rheology/); this file only arranges them over neighbours.
#include "sekiryu/sim/scene.h"
#include "views.h"
#include "sph/density_diffusion.h"
#include "sph/kernels.h"
#include "sph/viscosity.h"
#include "sph/momentum.h"
#include "sph/walls.h"

namespace sekiryu::detail {

// Cell key per particle; particles outside the domain or with non-finite state get key
// ncells, which sorts last, so one read after the sort tells whether the run must stop.
struct KeyPass {
  ParticlesView p;
  GridView g;
  uint32_t* key;
  SK_HD void operator()(uint32_t i) const {
    const double x = p.x[i], y = p.y[i], z = p.z[i];
    const Vec3f v = p.vel[i];
    const float r = p.rho[i];
    const bool finite = std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && std::isfinite(v.x) &&
                        std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(r);
    const int ix = finite ? GridView::axis_cell(x, g.ox, g.cx, g.nx) : -1;
    const int iy = finite ? GridView::axis_cell(y, g.oy, g.cy, g.ny) : -1;
    const int iz = finite ? GridView::axis_cell(z, g.oz, g.cz, g.nz) : -1;
    const bool inside = ix >= 0 && ix < g.nx && iy >= 0 && iy < g.ny && iz >= 0 && iz < g.nz;
    key[i] = inside ? g.key(ix, iy, iz) : g.ncells();
  }
};

// cbegin[k] = first i with key[i] >= k, for k in [0, ncells]: a binary search per cell, so the
// work is even across threads however sparse the grid is.
struct CellBeginPass {
  const uint32_t* key;
  uint32_t* cbegin;
  uint32_t n;
  SK_HD void operator()(uint32_t k) const {
    uint32_t lo = 0, hi = n;
    while (lo < hi) {
      const uint32_t mid = lo + (hi - lo) / 2;
      if (key[mid] < k) lo = mid + 1; else hi = mid;
    }
    cbegin[k] = lo;
  }
};

template <class T>
struct GatherPass {
  T* dst;
  const T* src;
  const uint32_t* perm;
  SK_HD void operator()(uint32_t i) const { dst[i] = src[perm[i]]; }
};

// A Sym3 field reordered in two 12-byte halves through the 12-byte scratch: gather half k into
// the scratch, then put it back in place.
struct GatherSym3HalfPass {
  float* dst;        // scratch, 3 floats per particle
  const float* src;  // the Sym3 field as 6 floats per particle
  const uint32_t* perm;
  int half;
  SK_HD void operator()(uint32_t i) const {
    const float* s = src + 6 * size_t(perm[i]) + 3 * half;
    dst[3 * size_t(i)] = s[0]; dst[3 * size_t(i) + 1] = s[1]; dst[3 * size_t(i) + 2] = s[2];
  }
};
struct PutSym3HalfPass {
  float* field;
  const float* src;
  int half;
  SK_HD void operator()(uint32_t i) const {
    float* d = field + 6 * size_t(i) + 3 * half;
    d[0] = src[3 * size_t(i)]; d[1] = src[3 * size_t(i) + 1]; d[2] = src[3 * size_t(i) + 2];
  }
};

SK_HD void cell_of(const GridView& g, double x, double y, double z, int& ix, int& iy, int& iz) {
  ix = GridView::axis_cell(x, g.ox, g.cx, g.nx);
  iy = GridView::axis_cell(y, g.oy, g.cy, g.ny);
  iz = GridView::axis_cell(z, g.oz, g.cz, g.nz);
  ix = ix >= g.nx ? g.nx - 1 : ix;
  iy = iy >= g.ny ? g.ny - 1 : iy;
  iz = iz >= g.nz ? g.nz - 1 : iz;
}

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

// A fluid particle that came to rest (deposition): held like a bed particle.
SK_HD bool is_deposited(const RheoView& rv, uint8_t kind, uint32_t i) {
  return rv.deposit && kind == uint8_t(Kind::fluid) && rv.deposit[i] == 2;
}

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
      const float pbar = pw / sw;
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
    const float tau_y = rheo::yield_stress(mi, mi.eos.pressure(p.rho[i]));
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

// Continuity (2.34), momentum (2.36 with 2.41-2.45), density diffusion (2.46-2.49).
// DBC: boundary particles only integrate density from fluid neighbours; boundary-boundary
// pairs do nothing. Density diffusion acts between fluid particles only (with materials: of
// the same material, never across a density jump).
// R (rheology): per-material mass and EOS, the viscous term with each particle's effective
// viscosity (Morris form with the pair viscosity of rheology.h), and held bed particles (Kind::bed): they do not move but
// run the stability test of 3.15 on the force they would feel (docs/rheology.md).
template <class K, ViscosityKind V, DensityDiffusionKind D, bool R>
struct ForcePass {
  ParticlesView p;
  GridView g;
  ForceOut out;
  ForceParams f;
  K k;
  const sph::Sym3* tau;  // SPS only
  RheoView rv;           // R only
  SK_HD void operator()(uint32_t i) const {
    const uint8_t kind_i = p.kind[i];
    // fluid: moving fluid; held: a bed particle or a deposited one (they do not move)
    bool held_i = false;
    if constexpr (R) held_i = kind_i == uint8_t(Kind::bed) || is_deposited(rv, kind_i, i);
    const bool fluid_i = kind_i == uint8_t(Kind::fluid) && !held_i;
    const double xi = p.x[i], yi = p.y[i], zi = p.z[i];
    const Vec3f vi = p.vel[i];
    const float rhoi = p.rho[i];
    uint8_t mat_i = 0;
    float pri, mui = 0.0f;
    if constexpr (R) {
      mat_i = p.material[i];
      pri = is_boundary(kind_i) ? f.eos.pressure(rhoi) : rv.mat[mat_i].eos.pressure(rhoi);
      mui = rv.mu[i];
    } else {
      pri = f.eos.pressure(rhoi);
    }
    sph::Sym3 ti{0, 0, 0, 0, 0, 0};
    if constexpr (R) {
      if (rv.stress && fluid_i) ti = rv.stress[i];  // elastoplastic deviatoric stress (zero if not)
    }
    if constexpr (V == ViscosityKind::laminar_sps) {
      if (fluid_i) ti = tau[i];
    }
    Vec3f acc{0, 0, 0}, gradp{0, 0, 0}, avisc{0, 0, 0}, apress{0, 0, 0};
    // viscosity.renormalise: the viscous terms are summed apart and scaled by d / m2, m2 the
    // second moment sum_j V_j r_ij . (-grad W_ij) (d on a full continuous support; 0.992 d on a
    // square 2-D lattice at h = sqrt(2) dp), so that the Morris Laplacian of a quadratic field is
    // exact on the particles' own arrangement. Capped at 2x where the support is truncated.
    Vec3f vsum{0, 0, 0};
    float m2 = 0;
    bool touched = false;  // held bed: a moving neighbour within the support
    bool swept = false;    // deposited: a neighbour moving faster than its deposit speed
    float drho = 0, vsig = 0;
    auto body = [&](uint32_t j) SK_INLINE_LAMBDA {
      const uint8_t kind_j = p.kind[j];
      bool fluid_j = kind_j == uint8_t(Kind::fluid);
      if constexpr (R) fluid_j = fluid_j && !is_deposited(rv, kind_j, j);
      if (j == i || (!fluid_i && !fluid_j && !held_i)) return;
      const Vec3f rij = g.diff(xi, yi, zi, p.x[j], p.y[j], p.z[j]);
      const float r2 = norm2(rij);
      if (r2 >= f.r2max || r2 < 1e-24f) return;
      const float fac = k.fac(sqrtf(r2));
      const Vec3f gw = rij * fac;
      const Vec3f vij = vi - p.vel[j];
      const Vec3f vij_visc = p.wall_vel ? vi - viscous_velocity(p, j) : vij;
      const float rhoj = p.rho[j];
      float mj = f.mass, prj;
      uint8_t mat_j = 0;
      if constexpr (R) {
        mat_j = p.material[j];
        if (is_boundary(kind_j)) {
          prj = f.eos.pressure(rhoj);
        } else {
          mj = rv.mat[mat_j].mass;
          prj = rv.mat[mat_j].eos.pressure(rhoj);
        }
      } else {
        prj = f.eos.pressure(rhoj);
      }
      const float volj = mj / rhoj;
      if (held_i) {  // stability test inputs only: the pressure field and the drag of the flow
        if (is_boundary(kind_j)) {
          // The terrain supports the bed: a wall neighbour stands for bed material continuing
          // hydrostatically, so only free faces leave the pressure force unbalanced.
          const float pm = sph::hydrostatic_continuation(pri, rhoi, f.gravity, rij);
          apress -= sph::pressure_pair(gw, rv.mat[mat_i].mass, pri, pm, rhoi, rhoi);
          return;
        }
        gradp += sph::pressure_gradient_pair(gw, volj, pri, prj);
        apress -= sph::pressure_pair(gw, mj, pri, prj, rhoi, rhoj);
        if (fluid_j) {
          touched = true;
          if constexpr (R) swept = swept || norm2(p.vel[j]) >= rv.mat[mat_j].deposit_speed2;
          drho += sph::continuity(rhoi, volj, vij, gw);
          avisc += sph::morris_viscosity(vij, mj, rheo::pair_viscosity(mui, rv.mu[j], f.pair_mean), r2, fac, rhoi, rhoj, f.eta2);
        }
        return;
      }
      drho += sph::continuity(rhoi, volj, vij, gw);
      if (!fluid_i) return;
      if (f.visc_renorm > 0.0f) m2 -= volj * fac * r2;
      vsig = fmaxf(vsig, sph::viscous_signal(f.h, vij, rij, r2, f.eta2));
      acc -= sph::pressure_pair(gw, mj, pri, prj, rhoi, rhoj);
      if constexpr (R) {
        if (rv.stress) {  // sigma = -p I + s: the deviatoric part in the same symmetric form
          // A wall shows the particle's own deviator (zero gradient into the wall, as DBC gives
          // the wall a pressure): with a stress-free wall the shear stress would fall to zero at
          // the floor and the floor would carry no friction.
          const sph::Sym3 sj = is_boundary(kind_j) ? ti : rv.stress[j];
          const sph::Sym3 ss{ti.xx + sj.xx, ti.xy + sj.xy, ti.xz + sj.xz, ti.yy + sj.yy, ti.yz + sj.yz, ti.zz + sj.zz};
          acc += rheo::sym_dot(ss, gw) * (mj / (rhoi * rhoj));
        }
        if (!is_boundary(kind_j) || f.visc_boundary) {
          const float muj = is_boundary(kind_j) ? mui : rv.mu[j];
          // Each branch keeps its own product, pair viscosity included: the off path then compiles
          // (fused multiply-adds included) as before the option existed, bit for bit (the pair
          // viscosity hoisted above the branch changes the rounding of a granular collapse).
          if (f.visc_renorm > 0.0f)
            vsum += sph::morris_viscosity(vij_visc, mj, rheo::pair_viscosity(mui, muj, f.pair_mean), r2, fac, rhoi, rhoj, f.eta2);
          else
            acc += sph::morris_viscosity(vij_visc, mj, rheo::pair_viscosity(mui, muj, f.pair_mean), r2, fac, rhoi, rhoj, f.eta2);
          if constexpr (V == ViscosityKind::artificial)
            acc += sph::artificial_viscosity(rij, vij, r2, fac, mj, 0.5f * (rhoi + rhoj), f.alpha, f.c0,
                                             f.h, f.eta2);
        }
      } else if (fluid_j || f.visc_boundary) {
        if constexpr (V == ViscosityKind::artificial) {
          acc += sph::artificial_viscosity(rij, vij, r2, fac, mj, 0.5f * (rhoi + rhoj),
                                           f.alpha, f.c0, f.h, f.eta2);
        } else {
          if (f.visc_renorm > 0.0f)
            vsum += sph::laminar_viscosity(vij_visc, r2, fac, mj, rhoi, rhoj, f.nu, f.eta2);
          else
            acc += sph::laminar_viscosity(vij_visc, r2, fac, mj, rhoi, rhoj, f.nu, f.eta2);
          if constexpr (V == ViscosityKind::laminar_sps) {
            const sph::Sym3 tj = fluid_j ? tau[j] : sph::Sym3{0, 0, 0, 0, 0, 0};
            acc += sph::sps_acceleration(ti, tj, rhoi, rhoj, gw, mj);
          }
        }
      }
      if (!fluid_j || (R && mat_i != mat_j)) return;
      if constexpr (D == DensityDiffusionKind::molteni) {
        drho += sph::ddt_molteni(rhoi, rhoj, r2, fac, volj, f.dh_c0, f.eta2);
      } else if constexpr (D == DensityDiffusionKind::fourtakas) {
        const float gz = -dot(f.gravity, rij);
        const float rho0 = R ? rv.mat[mat_i].eos.rho0 : f.rho0;
        const float inv_b = R ? rv.mat[mat_i].inv_b : f.inv_b;
        drho += sph::ddt_fourtakas(rhoi, rhoj, gz, r2, fac, volj, f.dh_c0, f.eta2, rho0, inv_b,
                                   f.inv_gamma);
      }
    };
    int ix, iy, iz;
    cell_of(g, xi, yi, zi, ix, iy, iz);
    for_each_candidate(g, ix, iy, iz, body);
    if constexpr (R) {
      // A held particle in contact with the flow yields by the strain test (3.13) alone; the
      // stability test is for the static skeleton (slopes, free faces), where the flow's
      // pressure noise cannot trip it.
      // A deposit creeps around itself until it is all at rest, and its surface (p' -> 0) passes
      // any strain test: it is released only where a flow faster than the deposit speed sweeps
      // it, by the strain test. (The stability test, on the noisy pressure of a freshly stopped
      // deposit, would release most of it.)
      const bool deposited_i = held_i && kind_i == uint8_t(Kind::fluid);
      if (deposited_i && !swept) rv.yield[i] = 0;
      if (held_i && !deposited_i && rv.yield && !touched) {
        // 3.15 on a held particle: the force it would feel as a fluid (pressure of the held
        // skeleton and the walls, gravity, drag of the flow over it), A. Along the pressure gradient n (into the bed) the pressure
        // carries it; the part of A across n must be carried by friction. The static shear
        // stress estimate is |A_t| / s p', s = the pressure support along n: on an infinite
        // slope |A_t| / s = tan(slope) and the estimate is rho g d sin(theta); at a free face
        // the unbalanced outward pressure makes |A_t| large.
        const rheo::MaterialParams& mi = rv.mat[mat_i];
        const Vec3f a = apress + f.gravity + avisc;
        const float gp = sqrtf(norm2(gradp));
        bool fails = false;
        if (gp > 0.0f) {
          const Vec3f nrm = gradp * (1.0f / gp);
          const float support = -dot(apress, nrm);
          const Vec3f at = a - nrm * dot(a, nrm);
          const float tau_y = rheo::yield_stress(mi, pri);
          fails = support <= 0.0f || sqrtf(norm2(at)) / support * (mi.p_eff * pri) > tau_y;
        }
        if (fails) rv.yield[i] = 1;
      }
    }
    if (f.visc_renorm > 0.0f) acc += vsum * (f.visc_renorm / fmaxf(m2, 0.5f * f.visc_renorm));
    out.acc[i] = fluid_i ? acc + f.gravity : Vec3f{0, 0, 0};
    out.drho[i] = drho;
    out.vsig[i] = vsig;
  }
};

// A held bed particle whose yield test passed this step joins the flow, for good; a deposited
// one flows again (and deposits again only after it has flowed faster than the deposit speed).
struct BedYieldPass {
  uint8_t* kind;
  const uint8_t* yield;
  uint8_t* deposit;  // deposition state, or null
  SK_HD void operator()(uint32_t i) const {
    if (!yield[i]) return;
    if (kind[i] == uint8_t(Kind::bed)) kind[i] = uint8_t(Kind::fluid);
    else if (deposit && deposit[i] == 2) deposit[i] = 0;
  }
};

template <class T>
struct FillPass {
  T* a;
  T v;
  SK_HD void operator()(uint32_t i) const { a[i] = v; }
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

// Largest fluid acceleration and viscous signal: the inputs of the variable dt (2.55).
struct DtSignal {
  float amax, vmax, numax;  // numax: largest effective kinematic viscosity (rheology only)
};
struct DtSignalOf {
  ForceOut out;
  const float* mu;  // rheology: effective viscosity, else null
  const float* rho;
  const uint8_t* kind;
  SK_HD DtSignal operator()(uint32_t i) const {
    const float nu = (mu && kind[i] == uint8_t(Kind::fluid)) ? mu[i] / rho[i] : 0.0f;
    return {sqrtf(norm2(out.acc[i])), out.vsig[i], nu};
  }
};
struct DtSignalMax {
  SK_HD DtSignal operator()(const DtSignal& a, const DtSignal& b) const {
    return {fmaxf(a.amax, b.amax), fmaxf(a.vmax, b.vmax), fmaxf(a.numax, b.numax)};
  }
};

// Constants of one integration update.
struct StepParams {
  double dt;
  float rho0;
  GridView g;  // periodic wrap
  Vec3f motion_vel[kMaxMotions];
};

// Into [o, o + l). A coordinate a hair below o (a particle on the period's first plane that
// drifted by 1e-20 m) comes back as o + l once rounded, which is outside: take o there.
SK_HD double wrap_axis(double x, double o, double l) {
  x -= l * floor((x - o) / l);
  return x < o + l ? x : o;
}

SK_HD void wrap(const GridView& g, double& x, double& y, double& z) {
  if (g.px) x = wrap_axis(x, g.ox, g.lx);
  if (g.py) y = wrap_axis(y, g.oy, g.ly);
  if (g.pz) z = wrap_axis(z, g.oz, g.lz);
}

SK_HD Vec3f body_velocity(const StepParams& s, uint8_t kind, uint8_t group) {
  return kind == uint8_t(Kind::boundary_moving) ? s.motion_vel[group] : Vec3f{0, 0, 0};
}

// Verlet (2.50-2.52): leapfrog over two levels, a plain Euler step every Ns steps.
struct VerletPass {
  ParticlesView p;
  ForceOut out;
  Vec3f* vel_m1;
  float* rho_m1;
  StepParams s;
  bool euler;
  SK_HD void operator()(uint32_t i) const {
    const float dt = float(s.dt);
    const float rho = p.rho[i];
    const float rho_base = euler ? rho : rho_m1[i];
    float rho_new = rho_base + (euler ? dt : 2.0f * dt) * out.drho[i];
    rho_m1[i] = rho;
    const Vec3f v = p.vel[i];
    if (p.kind[i] == uint8_t(Kind::fluid)) {
      const Vec3f a = out.acc[i];
      const Vec3f v_new = (euler ? v : vel_m1[i]) + a * (euler ? dt : 2.0f * dt);
      double x = p.x[i] + s.dt * double(v.x) + 0.5 * s.dt * s.dt * double(a.x);
      double y = p.y[i] + s.dt * double(v.y) + 0.5 * s.dt * s.dt * double(a.y);
      double z = p.z[i] + s.dt * double(v.z) + 0.5 * s.dt * s.dt * double(a.z);
      wrap(s.g, x, y, z);
      p.x[i] = x; p.y[i] = y; p.z[i] = z;
      vel_m1[i] = v;
      p.vel[i] = v_new;
    } else {
      if (is_boundary(p.kind[i])) rho_new = fmaxf(rho_new, s.rho0);  // DBC: boundary density never below rho0
      const Vec3f vb = body_velocity(s, p.kind[i], p.group[i]);
      p.x[i] += s.dt * double(vb.x); p.y[i] += s.dt * double(vb.y); p.z[i] += s.dt * double(vb.z);
      vel_m1[i] = vb;
      p.vel[i] = vb;
    }
    p.rho[i] = rho_new;
  }
};

// Symplectic predictor: half step from level n, keeping v^n and rho^n for the corrector.
// Positions need no copy: r^{n+1} = r^n + dt (v^{n+1} + v^n)/2 = r^{n+1/2} + dt v^{n+1}/2.
struct SymplecticPredictPass {
  ParticlesView p;
  ForceOut out;
  Vec3f* vel0;
  float* rho0_;
  StepParams s;
  SK_HD void operator()(uint32_t i) const {
    const double hdt = 0.5 * s.dt;
    const Vec3f v = p.vel[i];
    vel0[i] = v;
    rho0_[i] = p.rho[i];
    float rho = p.rho[i] + float(hdt) * out.drho[i];
    if (p.kind[i] == uint8_t(Kind::fluid)) {
      double x = p.x[i] + hdt * double(v.x), y = p.y[i] + hdt * double(v.y), z = p.z[i] + hdt * double(v.z);
      wrap(s.g, x, y, z);
      p.x[i] = x; p.y[i] = y; p.z[i] = z;
      p.vel[i] = v + out.acc[i] * float(hdt);
    } else {
      if (is_boundary(p.kind[i])) rho = fmaxf(rho, s.rho0);
      const Vec3f vb = body_velocity(s, p.kind[i], p.group[i]);
      p.x[i] += hdt * double(vb.x); p.y[i] += hdt * double(vb.y); p.z[i] += hdt * double(vb.z);
      p.vel[i] = vb;
    }
    p.rho[i] = rho;
  }
};

// Symplectic corrector (METHOD.md's consistent form of 2.53).
struct SymplecticCorrectPass {
  ParticlesView p;
  ForceOut out;
  const Vec3f* vel0;
  const float* rho0_;
  StepParams s;
  SK_HD void operator()(uint32_t i) const {
    const float dt = float(s.dt);
    const double hdt = 0.5 * s.dt;
    const float eps = -(out.drho[i] / p.rho[i]) * dt;
    float rho = rho0_[i] * (2.0f - eps) / (2.0f + eps);
    const bool fluid = p.kind[i] == uint8_t(Kind::fluid);
    const Vec3f v = fluid ? vel0[i] + out.acc[i] * dt : body_velocity(s, p.kind[i], p.group[i]);
    if (is_boundary(p.kind[i])) rho = fmaxf(rho, s.rho0);
    if (fluid || p.kind[i] == uint8_t(Kind::boundary_moving)) {
      double x = p.x[i] + hdt * double(v.x), y = p.y[i] + hdt * double(v.y), z = p.z[i] + hdt * double(v.z);
      if (fluid) wrap(s.g, x, y, z);
      p.x[i] = x; p.y[i] = y; p.z[i] = z;
    }
    p.vel[i] = v;
    p.rho[i] = rho;
  }
};

}  // namespace sekiryu::detail
