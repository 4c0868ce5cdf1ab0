#pragma once
// Implicit viscous step (viscosity.implicit; docs/rheology.md "Implicit viscosity"): after the
// explicit update without the Morris term, the moving particles' velocities solve backward Euler
//   v_i - dt sum_j A_ij (v_j - v_i) = v*_i,   A_ij = -morris_coefficient(...) >= 0,
// with the effective viscosities of the step frozen. Walls, held bed particles and deposits are
// fixed (their velocity enters the right-hand side). Multiplied by m_i the system is symmetric
// (m_i A_ij = m_j A_ji) and positive definite, solved by conjugate gradients with the diagonal as
// preconditioner, matrix-free: each iteration is one sweep over the neighbours. A Jacobi sweep
// would also be stable, but a stiff plug's long modes need O(kappa) of them against
// O(sqrt(kappa)) here.
#include "integrate.h"
#include "rheology.h"

namespace sekiryu::detail {

// Solver vectors, allocated only when the scene asks for the implicit step (40 bytes a particle).
struct ImplicitView {
  Vec3f* b;     // v*, the explicit update (the right-hand side); the acceleration buffer, free here
  Vec3f* r;     // residual (force units: kg m/s)
  Vec3f* d;     // search direction
  Vec3f* q;     // K d
  float* diag;  // m_i (1 + dt sum_j A_ij)
};
static_assert(std::is_trivially_copyable_v<ImplicitView>);

// Sums of one CG sweep, in double: a million float products would lose the tolerance.
struct CgSums {
  double a, b, c;
};
struct CgSumsAdd {
  SK_HD CgSums operator()(const CgSums& x, const CgSums& y) const { return {x.a + y.a, x.b + y.b, x.c + y.c}; }
};

// A particle whose velocity the solve sets: moving fluid (not held, not deposited).
SK_HD bool implicit_unknown(const RheoView& rv, const uint8_t* kind, uint32_t i) {
  return kind[i] == uint8_t(Kind::fluid) && !is_deposited(rv, kind[i], i);
}

// What the neighbour sweeps of the solve read: the system over dt.
template <class K>
struct ImplicitSystem {
  ParticlesView p;
  GridView g;
  ForceParams f;
  K k;
  RheoView rv;
  ImplicitView iv;
  float dt;

  SK_HD bool unknown(uint32_t i) const { return implicit_unknown(rv, p.kind, i); }
  SK_HD float mass(uint32_t i) const { return rv.mat[p.material[i]].mass; }

  // on(j, A_ij, unknown_j) for every neighbour the explicit Morris term of ForcePass would sum over
  // for a moving particle i (walls only with viscosity.boundary; a wall shows mu_i).
  template <class F>
  SK_HD void for_each_pair(uint32_t i, const F& on) const {
    const double xi = p.x[i], yi = p.y[i], zi = p.z[i];
    const float rhoi = p.rho[i], mui = rv.mu[i];
    auto body = [&](uint32_t j) SK_INLINE_LAMBDA {
      if (j == i) return;
      const bool wall = is_boundary(p.kind[j]);
      if (wall && !f.visc_boundary) return;
      const Vec3f rij = g.diff(xi, yi, zi, p.x[j], p.y[j], p.z[j]);
      const float r2 = norm2(rij);
      if (r2 >= f.r2max || r2 < 1e-24f) return;
      const float fac = k.fac(sqrtf(r2));
      const float mj = wall ? f.mass : mass(j);
      const float muj = wall ? mui : rv.mu[j];
      const float a = -sph::morris_coefficient(mj, rheo::pair_viscosity(mui, muj, f.pair_mean), r2, fac, rhoi,
                                               p.rho[j], f.eta2);
      on(j, a, unknown(j));
    };
    int ix, iy, iz;
    cell_of(g, xi, yi, zi, ix, iy, iz);
    for_each_candidate(g, ix, iy, iz, body);
  }
};

// Start from x0 = v*: r0 = m_i dt sum_j A_ij (v_j - v_i), the explicit viscous impulse. Returns
// {r.z, sum m v*^2, sum m} for the stopping test.
template <class K>
struct ImplicitStartPass {
  ImplicitSystem<K> sys;
  SK_HD CgSums operator()(uint32_t i) const {
    const ImplicitView& iv = sys.iv;
    const Vec3f vi = sys.p.vel[i];
    iv.b[i] = vi;
    if (!sys.unknown(i)) {
      iv.r[i] = iv.d[i] = Vec3f{0, 0, 0};
      iv.diag[i] = 1.0f;
      return {0, 0, 0};
    }
    const float mi = sys.mass(i);
    float sa = 0.0f;
    Vec3f sv{0, 0, 0};
    sys.for_each_pair(i, [&](uint32_t j, float a, bool) SK_INLINE_LAMBDA {
      sa += a;
      sv += (viscous_velocity(sys.p, j) - vi) * a;
    });
    const float diag = mi * (1.0f + sys.dt * sa);
    const Vec3f r = sv * (mi * sys.dt);
    iv.r[i] = r;
    iv.d[i] = r * (1.0f / diag);
    iv.diag[i] = diag;
    return {double(dot(r, r)) / diag, double(mi) * dot(vi, vi), double(mi)};
  }
};

// q = K d over the unknowns (the fixed neighbours' part is in r already). Returns {d.q, 0, 0}.
template <class K>
struct ImplicitProductPass {
  ImplicitSystem<K> sys;
  SK_HD CgSums operator()(uint32_t i) const {
    const ImplicitView& iv = sys.iv;
    if (!sys.unknown(i)) {
      iv.q[i] = Vec3f{0, 0, 0};
      return {0, 0, 0};
    }
    Vec3f s{0, 0, 0};
    sys.for_each_pair(i, [&](uint32_t j, float a, bool unknown) SK_INLINE_LAMBDA {
      if (unknown) s += iv.d[j] * a;
    });
    const Vec3f di = iv.d[i];
    const Vec3f q = di * iv.diag[i] - s * (sys.mass(i) * sys.dt);
    iv.q[i] = q;
    return {double(dot(di, q)), 0, 0};
  }
};

// v += alpha d, r -= alpha q (fixed particles: d = q = r = 0). Returns {r.z, 0, 0}, z = r / diag.
struct ImplicitUpdatePass {
  Vec3f* vel;
  ImplicitView iv;
  float alpha;
  SK_HD CgSums operator()(uint32_t i) const {
    vel[i] += iv.d[i] * alpha;
    const Vec3f r = iv.r[i] - iv.q[i] * alpha;
    iv.r[i] = r;
    return {double(dot(r, r)) / iv.diag[i], 0, 0};
  }
};

// d = z + beta d.
struct ImplicitDirectionPass {
  ImplicitView iv;
  float beta;
  SK_HD void operator()(uint32_t i) const { iv.d[i] = iv.r[i] * (1.0f / iv.diag[i]) + iv.d[i] * beta; }
};

// The corrector moved the particles by dt (v^n + v*) / 2: move them by the velocity the solve
// changed too, so that the position update stays the trapezoid of the velocities it ends with.
struct ImplicitPositionPass {
  ParticlesView p;
  ImplicitView iv;
  RheoView rv;
  GridView g;
  double half_dt;
  SK_HD void operator()(uint32_t i) const {
    if (!implicit_unknown(rv, p.kind, i)) return;
    const Vec3f dv = p.vel[i] - iv.b[i];
    double x = p.x[i] + half_dt * double(dv.x), y = p.y[i] + half_dt * double(dv.y), z = p.z[i] + half_dt * double(dv.z);
    wrap(g, x, y, z);
    p.x[i] = x; p.y[i] = y; p.z[i] = z;
  }
};

}  // namespace sekiryu::detail
