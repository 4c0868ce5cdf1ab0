#pragma once
// Excess pore-water pressure transported per particle (thesis Chapter 4; METHOD.md section 3;
// docs/pore_pressure.md): dp_w/dt = D lap(p_w) + E eps_v_dot, eps_v_dot = -div v (compression
// positive; the engine takes it from the density's rate). Two forms set D and E from the material:
//   thesis (4.10, 4.17-4.18): D = K_w k / (n_w gamma_w), E = K_w / (n [n_w + (n - n_w) K_w / K_a]);
//   storage (METHOD.md):      S = n_w / K_w + (n - n_w) / K_a, D = k / (gamma_w S), E = 1 / S;
// At n_w = n (saturated) both give 4.10's D = K_w k / (n gamma_w); storage gives 4.10's E = K_w / n,
// thesis K_w / n^2 (4.17 already divides the strain by n, and 4.18 divides it again): kept as
// the thesis writes it. In a WCSPH mixture both E are far above the mixture's own numerical bulk
// modulus and the engine caps them there (docs/pore_pressure.md).
// The undrained wall of 4.11-4.13 is written as its virtual particles: a wall neighbour j carries
// p_w,i continued hydrostatically, p_w,i + gamma_s . (x_j - x_i), gamma_s = (n_w / n) rho_w g,
// so that the static pore pressure the run starts from is steady at the wall and 4.11's gravity
// flux 2 k / dz is the one the pair term carries.
#include <cmath>
#include <cstdint>

#include "sekiryu/sim/hd.h"
#include "sekiryu/sim/vec.h"

namespace sekiryu::pore {

enum Form : uint8_t { off = 0, thesis = 1, storage = 2 };

// The coefficients of one form (host, double: they span 1e-9 to 1e10).
struct Coefficients {
  double diffusivity = 0;  // D, m2/s
  double stiffness = 0;    // E, Pa
};

// k (m/s) from an intrinsic permeability kappa (m2): k = kappa rho_w g / mu_w.
inline double conductivity_from_permeability(double kappa, double rho_w, double g, double mu_w) {
  return kappa * rho_w * g / mu_w;
}

inline Coefficients coefficients(Form f, double k, double n, double n_w, double k_w, double k_a, double gamma_w) {
  Coefficients c;
  if (f == thesis) {
    c.diffusivity = k_w * k / (n_w * gamma_w);
    c.stiffness = k_w / (n * (n_w + (n - n_w) * k_w / k_a));
  } else if (f == storage) {
    const double s = n_w / k_w + (n - n_w) / k_a;
    c.diffusivity = k / (gamma_w * s);
    c.stiffness = 1.0 / s;
  }
  return c;
}

// The pore pressure the run starts from: the static share n_w / n of the water's part
// rho_w / rho0 of the mixture's pressure p (hydrostatic in a saturated bed).
SK_HD float static_pore_pressure(float p, float saturation_rho_ratio) {
  return fmaxf(p, 0.0f) * saturation_rho_ratio;
}

// A wall neighbour's virtual pore pressure (the undrained boundary): p_w,i continued along the
// static gradient gamma_s, r_ij = x_i - x_j.
SK_HD float undrained_wall(float pwi, const Vec3f& gamma_s, const Vec3f& rij) {
  return pwi - dot(gamma_s, rij);
}

// Brookshaw's Laplacian (4.19) pair weight: lap f_i = sum_j w_ij (f_j - f_i), w_ij = 2 V_j
// r_ij . (-grad W_ij) / (r^2 + eta^2) with grad W_ij = fac r_ij (fac = W'(r) / r < 0).
SK_HD float brookshaw_weight(float vj, float fac, float r2, float eta2) {
  return -2.0f * vj * fac * r2 / (r2 + eta2);
}

// The Naive Laplacian of Asai et al. 2023 (4.21-4.27) in one sweep. With L = sum_j V_j grad W_ij
// (x) (x_j - x_i) = -sum_j V_j fac r r (symmetric), A = L^-1, the corrected gradient
// g = A sum_j V_j (f_j - f_i) grad W_ij and the Laplacian
//   2 sum_j V_j (r . A grad W) / r^2 (f_i - f_j - r . g)
// = 2 A : S - 2 A_ab T_abc g_c,  S = sum_j V_j fac (f_i - f_j) r r / r^2,  T = sum_j V_j fac r r r / r^2,
// so no per-particle field holds A or g between two sweeps. The sums are accumulated by add().
struct NaiveSums {
  float l[6] = {0, 0, 0, 0, 0, 0};   // L: xx, xy, xz, yy, yz, zz
  float g[3] = {0, 0, 0};            // sum_j V_j (f_j - f_i) grad W_ij
  float s[6] = {0, 0, 0, 0, 0, 0};   // S
  float t[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};  // T: xxx xxy xxz xyy xyz xzz yyy yyz yzz zzz

  // One neighbour: r = x_i - x_j, df = f_j - f_i.
  SK_HD void add(const Vec3f& r, float r2, float vj, float fac, float df) {
    const float w = vj * fac, x = r.x, y = r.y, z = r.z;
    l[0] -= w * x * x; l[1] -= w * x * y; l[2] -= w * x * z; l[3] -= w * y * y; l[4] -= w * y * z; l[5] -= w * z * z;
    g[0] += w * df * x; g[1] += w * df * y; g[2] += w * df * z;
    const float ws = -w * df / r2;
    s[0] += ws * x * x; s[1] += ws * x * y; s[2] += ws * x * z; s[3] += ws * y * y; s[4] += ws * y * z; s[5] += ws * z * z;
    const float wt = w / r2;
    t[0] += wt * x * x * x; t[1] += wt * x * x * y; t[2] += wt * x * x * z; t[3] += wt * x * y * y;
    t[4] += wt * x * y * z; t[5] += wt * x * z * z; t[6] += wt * y * y * y; t[7] += wt * y * y * z;
    t[8] += wt * y * z * z; t[9] += wt * z * z * z;
  }

  // The Laplacian. An axis without neighbours (y or z in 2-D) keeps 1 in L; where the support is
  // badly truncated (det L <= 1/4, the free surface) A = I: L^-1 would amplify the noise there.
  SK_HD float laplacian() const {
    float a00 = l[0], a01 = l[1], a02 = l[2], a11 = l[3], a12 = l[4], a22 = l[5];
    if (a00 == 0.0f) a00 = 1.0f;
    if (a11 == 0.0f) a11 = 1.0f;
    if (a22 == 0.0f) a22 = 1.0f;
    const float c00 = a11 * a22 - a12 * a12, c01 = a02 * a12 - a01 * a22, c02 = a01 * a12 - a02 * a11;
    const float det = a00 * c00 + a01 * c01 + a02 * c02;
    float A[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    if (det > 0.25f) {
      const float q = 1.0f / det;
      A[0][0] = c00 * q; A[0][1] = A[1][0] = c01 * q; A[0][2] = A[2][0] = c02 * q;
      A[1][1] = (a00 * a22 - a02 * a02) * q; A[1][2] = A[2][1] = (a01 * a02 - a00 * a12) * q;
      A[2][2] = (a00 * a11 - a01 * a01) * q;
    }
    float gc[3];
    for (int a = 0; a < 3; ++a) gc[a] = A[a][0] * g[0] + A[a][1] * g[1] + A[a][2] * g[2];
    const float as = A[0][0] * s[0] + A[1][1] * s[3] + A[2][2] * s[5] + 2.0f * (A[0][1] * s[1] + A[0][2] * s[2] + A[1][2] * s[4]);
    // T contracted with g over its third index: a symmetric 3x3 (xx, xy, xz, yy, yz, zz).
    const float tg[6] = {t[0] * gc[0] + t[1] * gc[1] + t[2] * gc[2], t[1] * gc[0] + t[3] * gc[1] + t[4] * gc[2],
                         t[2] * gc[0] + t[4] * gc[1] + t[5] * gc[2], t[3] * gc[0] + t[6] * gc[1] + t[7] * gc[2],
                         t[4] * gc[0] + t[7] * gc[1] + t[8] * gc[2], t[5] * gc[0] + t[8] * gc[1] + t[9] * gc[2]};
    const float at = A[0][0] * tg[0] + A[1][1] * tg[3] + A[2][2] * tg[5] +
                     2.0f * (A[0][1] * tg[1] + A[0][2] * tg[2] + A[1][2] * tg[4]);
    return 2.0f * as - 2.0f * at;
  }
};

}  // namespace sekiryu::pore
