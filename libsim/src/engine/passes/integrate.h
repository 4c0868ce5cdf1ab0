#pragma once
// Integrators: Verlet and Symplectic updates, periodic wrap, moving-body velocities.
#include "../views.h"

namespace sekiryu::detail {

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

// Inlets (inflow.h): the buffer particles of one slab, ids [lo, hi), reached the section and turn
// fluid, keeping the pressure they had as the buffer (the material's EOS may differ from the
// boundary's).
struct InflowConvertPass {
  uint8_t* kind;
  uint8_t* group;
  float* rho;
  const uint32_t* id;
  uint32_t lo, hi;
  sph::Tait buffer, fluid;
  SK_HD void operator()(uint32_t i) const {
    if (id[i] < lo || id[i] >= hi || kind[i] != uint8_t(Kind::boundary_moving)) return;
    kind[i] = uint8_t(Kind::fluid);
    group[i] = 0;
    rho[i] = fluid.density(buffer.pressure(rho[i]));
  }
};

}  // namespace sekiryu::detail
