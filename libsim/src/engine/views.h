#pragma once
// Trivially copyable views handed to the particle loops by value: raw pointers + constants.
#include <cstdint>
#include <type_traits>

#include "sekiryu/sim/particles.h"
#include "sekiryu/sim/scene.h"
#include "sekiryu/sim/vec.h"
#include "sph/eos.h"
#include "sph/viscosity.h"
#include "rheology/rheology.h"

namespace sekiryu::detail {

constexpr int kMaxMotions = 16;

// Uniform cells over the domain, cells >= 2h; periodic axes wrap. Only the cells between each
// (ix, iy) column's lowest and highest occupied cell are indexed (cell_index.h).
struct GridView {
  double ox, oy, oz;        // domain minimum
  double cx, cy, cz;        // cell size per axis
  double lx, ly, lz;        // domain extent (period on periodic axes)
  int nx, ny, nz;
  int reach;                // cells scanned on each side (cells are 2h / reach)
  bool px, py, pz;          // periodic
  // Column c = ix + nx iy indexes its z cells [zlo[c], zlo[c] + off[c + 1] - off[c]) as the
  // compact cells off[c] + iz - zlo[c]; compact cell k holds the sorted particles
  // [cbegin[k], cbegin[k + 1]), so a run of z cells in one column is one range.
  const uint32_t* zlo;
  const uint32_t* off;
  const uint32_t* cbegin;
  // Activity (null when off): near[k] = 1 where compact cell k is within reach of a cell holding a
  // fluid particle; pkey[i] = sorted particle i's compact cell.
  const uint8_t* near;
  const uint32_t* pkey;

  SK_HD uint32_t ncols() const { return uint32_t(nx) * uint32_t(ny); }
  SK_HD uint32_t column(int ix, int iy) const { return uint32_t(ix) + uint32_t(nx) * uint32_t(iy); }
  SK_HD static int axis_cell(double x, double o, double c, int n) {
    const int i = int(floor((x - o) / c));
    return i < 0 ? -1 : (i >= n ? n : i);
  }
  // Minimum image on periodic axes, then float: pair differences are small.
  SK_HD Vec3f diff(double xi, double yi, double zi, double xj, double yj, double zj) const {
    double dx = xi - xj, dy = yi - yj, dz = zi - zj;
    if (px) dx -= lx * floor(dx / lx + 0.5);
    if (py) dy -= ly * floor(dy / ly + 0.5);
    if (pz) dz -= lz * floor(dz / lz + 0.5);
    return {float(dx), float(dy), float(dz)};
  }
};
static_assert(std::is_trivially_copyable_v<GridView>);

// Calls f(ka, kb) for every run [ka, kb] of held compact cells among the (2 reach + 1)^d cells
// around cell (ix, iy, iz): one run per neighbour column unless z wraps.
template <class F>
SK_HD void for_each_cell_run(const GridView& g, int ix, int iy, int iz, F& f) {
  const int r = g.reach;
  const int zr = g.nz > 1 ? r : 0, yr = g.ny > 1 ? r : 0, xr = g.nx > 1 ? r : 0;
  const int z0 = iz - zr, z1 = iz + zr;
  const bool zwrap = g.pz && (z0 < 0 || z1 >= g.nz);
  for (int dy = -yr; dy <= yr; ++dy) {
    int ky = iy + dy;
    if (ky < 0 || ky >= g.ny) {
      if (!g.py) continue;
      ky = (ky + g.ny) % g.ny;
    }
    for (int dx = -xr; dx <= xr; ++dx) {
      int kx = ix + dx;
      if (kx < 0 || kx >= g.nx) {
        if (!g.px) continue;
        kx = (kx + g.nx) % g.nx;
      }
      const uint32_t c = g.column(kx, ky);
      const uint32_t o = g.off[c], m = g.off[c + 1] - o;
      if (m == 0) continue;
      const int lo = int(g.zlo[c]), hi = lo + int(m) - 1;
      if (!zwrap) {
        const int a = z0 > lo ? z0 : lo, b = z1 < hi ? z1 : hi;
        if (a <= b) f(o + uint32_t(a - lo), o + uint32_t(b - lo));
      } else {
        for (int dz = -zr; dz <= zr; ++dz) {
          const int kz = (iz + dz + g.nz) % g.nz;
          if (kz >= lo && kz <= hi) f(o + uint32_t(kz - lo), o + uint32_t(kz - lo));
        }
      }
    }
  }
}

// Calls f(j) for every particle j in the (2 reach + 1)^d cells around cell (ix, iy, iz). The
// column walk of for_each_cell_run written out again, without its callback: this is the force
// pass's inner loop, and this form is the one measured on the GPU (docs/performance.md, "Cell
// index"); the callback form was not, and an extra level in this loop has cost before.
template <class F>
SK_HD void for_each_candidate(const GridView& g, int ix, int iy, int iz, F& f) {
  const int r = g.reach;
  const int zr = g.nz > 1 ? r : 0, yr = g.ny > 1 ? r : 0, xr = g.nx > 1 ? r : 0;
  const int z0 = iz - zr, z1 = iz + zr;
  const bool zwrap = g.pz && (z0 < 0 || z1 >= g.nz);
  for (int dy = -yr; dy <= yr; ++dy) {
    int ky = iy + dy;
    if (ky < 0 || ky >= g.ny) {
      if (!g.py) continue;
      ky = (ky + g.ny) % g.ny;
    }
    for (int dx = -xr; dx <= xr; ++dx) {
      int kx = ix + dx;
      if (kx < 0 || kx >= g.nx) {
        if (!g.px) continue;
        kx = (kx + g.nx) % g.nx;
      }
      const uint32_t c = g.column(kx, ky);
      const uint32_t o = g.off[c], m = g.off[c + 1] - o;
      if (m == 0) continue;
      const int lo = int(g.zlo[c]), hi = lo + int(m) - 1;
      if (!zwrap) {
        const int a = z0 > lo ? z0 : lo, b = z1 < hi ? z1 : hi;
        if (a > b) continue;
        const uint32_t s = g.cbegin[o + uint32_t(a - lo)], e = g.cbegin[o + uint32_t(b - lo) + 1];
        for (uint32_t j = s; j < e; ++j) f(j);
      } else {
        for (int dz = -zr; dz <= zr; ++dz) {
          const int kz = (iz + dz + g.nz) % g.nz;
          if (kz < lo || kz > hi) continue;
          const uint32_t k = o + uint32_t(kz - lo);
          for (uint32_t j = g.cbegin[k], e = g.cbegin[k + 1]; j < e; ++j) f(j);
        }
      }
    }
  }
}

// Activity (neighbours.activity): a fixed boundary particle whose cell is within reach of no
// cell holding a fluid particle finds no fluid in its sweeps, and every term it would sum there
// needs one, so it skips them.
SK_HD bool asleep(const GridView& g, uint8_t kind, uint32_t i) {
  return g.near && kind == uint8_t(Kind::boundary_fixed) && !g.near[g.pkey[i]];
}

struct ParticlesView {
  double *x, *y, *z;
  Vec3f* vel;
  float* rho;
  uint32_t* id;
  uint8_t* kind;
  uint8_t* group;
  uint8_t* material;  // rheology only, else null
  const Vec3f* wall_vel;  // viscosity.wall_velocity extrapolated only, else null
};
static_assert(std::is_trivially_copyable_v<ParticlesView>);

// Outputs of one force evaluation.
struct ForceOut {
  Vec3f* acc;
  float* drho;
  float* vsig;  // max viscous signal h |v.r|/(r^2+eta^2) per particle (dt, 2.55)
};

// Constants of the force pass, by value.
struct ForceParams {
  float h, eta2, r2max, mass, c0, alpha, nu, dh_c0, rho0, inv_b, inv_gamma;
  Vec3f gravity;
  bool visc_boundary;
  uint8_t pair_mean;  // rheo::PairMean as a byte
  float visc_renorm;  // viscosity.renormalise: the dimension; 0: off
  bool visc_implicit;  // viscosity.implicit: the Morris term of moving particles is left to the solve
  sph::Tait eos;
};
static_assert(std::is_trivially_copyable_v<ForceParams>);

SK_HD bool is_boundary(uint8_t kind) {
  return kind == uint8_t(Kind::boundary_fixed) || kind == uint8_t(Kind::boundary_moving);
}

// The rheology module's state and constants; empty (null) when the scene has no materials.
struct RheoView {
  rheo::MaterialParams mat[kMaxMaterials];
  float* mu;         // effective viscosity per particle (Pa s), from RheologyPass
  uint8_t* yield;    // held particle: 1 when its yield test passed this step (erodible or
                     // depositing scenes only)
  uint8_t* deposit;  // deposition state of a fluid particle: 0 not yet flowed faster than its
                     // material's deposit speed, 1 flowing, 2 deposited (held like a bed)
  sph::Sym3* stress;  // elastoplastic materials only: deviatoric stress (Pa), zero on all others
  float stress_dt;    // the time the stress advances in this evaluation (0: it is read only)
  bool wall_pressure;  // walls.pressure extrapolated: the walls carry the fluid's pressure, so the
                       // elastoplastic yield mean may read them
  const float* pw;     // transported pore pressure (materials[].pore_pressure), else null: the yield
                       // stress of a material that transports it reads p' = p - p_w
  uint8_t pore_on[kMaxMaterials];  // per material: 1 where it transports p_w
};
static_assert(std::is_trivially_copyable_v<RheoView>);

// The pore-pressure module's state and constants (materials[].pore_pressure); absent otherwise.
struct PoreMaterial {
  float diffusivity;  // D, m2/s
  float stiffness;    // E, Pa (capped at rho0 c0^2)
  float start_ratio;  // p_w / p at the start: (n_w / n) rho_w / rho0
  Vec3f gamma_s;      // (n_w / n) rho_w g: the undrained wall's static gradient (Pa/m)
  uint8_t on;         // 1: transports p_w; 0: a neighbour of another material (drained value)
  uint8_t liquid;     // a Newtonian material: its pore pressure is its pressure (free water)
  uint8_t relax;      // pore_pressure_start drained: relaxed before t = 0
};
struct PoreView {
  PoreMaterial mat[kMaxMaterials];
  float* pw;    // pore pressure per particle (Pa); on non-transporting particles their drained value
  float* rate;  // dp_w/dt of the sub-step
  bool naive;   // pore_water.laplacian: naive, else brookshaw
  bool relaxing;  // the drained start's sweeps: diffusion only, and only where the material relaxes
};
static_assert(std::is_trivially_copyable_v<PoreView>);

}  // namespace sekiryu::detail
