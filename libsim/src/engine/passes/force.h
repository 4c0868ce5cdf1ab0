#pragma once
// The force pass (continuity, momentum, density diffusion) and the dt signal it yields.
#include "rheology.h"
#include "sph/density_diffusion.h"
#include "sph/momentum.h"

namespace sekiryu::detail {

// Continuity (2.34), momentum (2.36 with 2.41-2.45), density diffusion (2.46-2.49).
// DBC: boundary particles only integrate density from fluid neighbours; boundary-boundary
// pairs do nothing. Density diffusion acts between fluid particles only (with materials: of
// the same material, never across a density jump).
// R (rheology): per-material mass and EOS, the viscous term with each particle's effective
// viscosity (Morris form with the pair viscosity of rheology.h), and held bed particles (Kind::bed): they do not move but
// run the stability test of 3.15 on the force they would feel (docs/rheology.md).
// A (activity on): a fixed boundary particle with no fluid near skips its sweep. A compile-time
// switch: the check alone, never true, cost the H200 8-10% of the dam break's rate at 1-4 M
// particles, so a scene without activity runs the loop without it.
template <class K, ViscosityKind V, DensityDiffusionKind D, bool R, bool A>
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
    if constexpr (A) {
      if (asleep(g, kind_i, i)) {  // what the sweep below gives a boundary particle with no fluid near
        out.acc[i] = Vec3f{0, 0, 0};
        out.drho[i] = 0.0f;
        out.vsig[i] = 0.0f;
        return;
      }
    }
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
          // viscosity.implicit: the Morris term is the solve's, after the step (implicit_viscosity.h).
          if (!f.visc_implicit) {
            const float muj = is_boundary(kind_j) ? mui : rv.mu[j];
            // Each branch keeps its own product, pair viscosity included: the off path then compiles
            // (fused multiply-adds included) as before the option existed, bit for bit (the pair
            // viscosity hoisted above the branch changes the rounding of a granular collapse).
            if (f.visc_renorm > 0.0f)
              vsum += sph::morris_viscosity(vij_visc, mj, rheo::pair_viscosity(mui, muj, f.pair_mean), r2, fac, rhoi, rhoj, f.eta2);
            else
              acc += sph::morris_viscosity(vij_visc, mj, rheo::pair_viscosity(mui, muj, f.pair_mean), r2, fac, rhoi, rhoj, f.eta2);
          }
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
          // With a transported pore pressure the weight drives on the total pressure and only the
          // resistance reads p' = p - p_w (Terzaghi): a p_w that rises toward p weakens the bed. With
          // 3.16's static factor both sides keep p_eff p (docs/rheology.md), as validated before it.
          const bool transported = rv.pw && rv.pore_on[mat_i];
          const float tau_y = rheo::yield_stress(mi, yield_pressure(rv, mat_i, i, pri));
          fails = support <= 0.0f || sqrtf(norm2(at)) / support * (transported ? fmaxf(pri, 0.0f) : mi.p_eff * pri) > tau_y;
        }
        if (fails) rv.yield[i] = 2;  // 2: released with nothing moving in its support (bed failure)
      }
    }
    if (f.visc_renorm > 0.0f) acc += vsum * (f.visc_renorm / fmaxf(m2, 0.5f * f.visc_renorm));
    out.acc[i] = fluid_i ? acc + f.gravity : Vec3f{0, 0, 0};
    out.drho[i] = drho;
    out.vsig[i] = vsig;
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

}  // namespace sekiryu::detail
