#pragma once
// Pore-water pressure (materials[].pore_pressure): the start value, its rate from one neighbour
// sweep, and the sub-step update. The physics is physics/porewater/pore_pressure.h.
#include "rheology.h"
#include "porewater/pore_pressure.h"

namespace sekiryu::detail {

// The pore pressure a particle of a material that does not transport it shows: its pressure where
// it is a free liquid (water over a wet bed: the pore water drains into it), 0 for a dry material.
SK_HD float drained_pore_pressure(const RheoView& rv, const PoreView& pv, uint8_t m, float rho) {
  return pv.mat[m].liquid ? fmaxf(0.0f, rv.mat[m].eos.pressure(rho)) : 0.0f;
}

// The start: the static share of the particle's pressure (first = 0, every particle), or that of
// the inlet slab [id_lo, id_hi) that has just turned fluid (its buffer carried the wall EOS's
// density until then).
struct PoreStartPass {
  const uint8_t* kind;
  const uint8_t* material;
  const float* rho;
  RheoView rv;
  PoreView pv;
  const uint32_t* id;  // with id_lo < id_hi: only those ids
  uint32_t id_lo, id_hi;
  SK_HD void operator()(uint32_t i) const {
    if (id_lo < id_hi && (id[i] < id_lo || id[i] >= id_hi)) return;
    // A wall's entry is never read (its neighbours see the undrained value).
    if (is_boundary(kind[i])) { pv.pw[i] = 0.0f; return; }
    const uint8_t m = material[i];
    pv.pw[i] = pv.mat[m].on ? pore::static_pore_pressure(rv.mat[m].eos.pressure(rho[i]), pv.mat[m].start_ratio)
                            : drained_pore_pressure(rv, pv, m, rho[i]);
  }
};

// dp_w/dt = D lap p_w + E eps_v_dot at a particle that transports p_w (fluid or held bed).
// Neighbours: their own p_w, a free liquid's pressure, a dry material's 0; a wall's is the
// undrained virtual value (p_w,i continued along the static gradient). The volumetric strain rate
// is the one the mixture's density takes, eps_v_dot = (d rho / dt) / rho from the force pass, not a
// kernel divergence of its own: the two differ by density diffusion and at a truncated support,
// and a pore pressure that integrates its own divergence drifts away from the pressure it must stay
// below (undrained, the storage form's p_w grew to 100 kPa over a 1 kPa bed in the two-layer dam
// break; with the density's rate p_w - p_w0 = E ln(rho / rho_0) there, whatever the history).
template <class K>
struct PoreRatePass {
  ParticlesView p;
  GridView g;
  ForceParams f;
  K k;
  RheoView rv;
  PoreView pv;
  const float* drho;  // the step's density rate (the last force evaluation's)
  SK_HD void operator()(uint32_t i) const {
    const uint8_t kind = p.kind[i];
    if (is_boundary(kind) || !pv.mat[p.material[i]].on) return;
    const PoreMaterial& pm = pv.mat[p.material[i]];
    if (pv.relaxing && !pm.relax) { pv.rate[i] = 0.0f; return; }
    const double xi = p.x[i], yi = p.y[i], zi = p.z[i];
    const float pwi = pv.pw[i];
    float lap = 0.0f;
    pore::NaiveSums ns;
    auto body = [&](uint32_t j) SK_INLINE_LAMBDA {
      if (j == i) return;
      const Vec3f rij = g.diff(xi, yi, zi, p.x[j], p.y[j], p.z[j]);
      const float r2 = norm2(rij);
      if (r2 >= f.r2max || r2 < 1e-24f) return;
      const float fac = k.fac(sqrtf(r2));
      const uint8_t kj = p.kind[j];
      const bool wall = is_boundary(kj);
      const uint8_t mj = p.material[j];
      const float vj = (wall ? f.mass : rv.mat[mj].mass) / p.rho[j];
      const float pwj = wall ? pore::undrained_wall(pwi, pm.gamma_s, rij) : pv.mat[mj].on ? pv.pw[j]
                                                                                 : drained_pore_pressure(rv, pv, mj, p.rho[j]);
      if (pv.naive) ns.add(rij, r2, vj, fac, pwj - pwi);
      else lap += pore::brookshaw_weight(vj, fac, r2, f.eta2) * (pwj - pwi);
    };
    int ix, iy, iz;
    cell_of(g, xi, yi, zi, ix, iy, iz);
    for_each_candidate(g, ix, iy, iz, body);
    if (pv.naive) lap = ns.laplacian();
    pv.rate[i] = pm.diffusivity * lap + (pv.relaxing ? 0.0f : pm.stiffness * drho[i] / p.rho[i]);
  }
};

// The drained start's residual: the largest |dp_w/dt| and |p_w| over the relaxing particles.
struct PoreResidual {
  float rate, pw;
};
struct PoreResidualOf {
  const uint8_t* kind;
  const uint8_t* material;
  PoreView pv;
  SK_HD PoreResidual operator()(uint32_t i) const {
    if (is_boundary(kind[i]) || !pv.mat[material[i]].relax) return {0.0f, 0.0f};
    return {fabsf(pv.rate[i]), fabsf(pv.pw[i])};
  }
};
struct PoreResidualMax {
  SK_HD PoreResidual operator()(const PoreResidual& a, const PoreResidual& b) const {
    return {fmaxf(a.rate, b.rate), fmaxf(a.pw, b.pw)};
  }
};

// One sub-step: p_w += dt dp_w/dt where it is transported; elsewhere the drained value, so that
// snapshots show what the neighbours saw.
struct PoreUpdatePass {
  const uint8_t* kind;
  const uint8_t* material;
  const float* rho;
  RheoView rv;
  PoreView pv;
  float dt;
  SK_HD void operator()(uint32_t i) const {
    if (is_boundary(kind[i])) return;
    const uint8_t m = material[i];
    if (pv.mat[m].on) pv.pw[i] += dt * pv.rate[i];
    else pv.pw[i] = drained_pore_pressure(rv, pv, m, rho[i]);
  }
};

}  // namespace sekiryu::detail
