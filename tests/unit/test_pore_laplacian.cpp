// The pore-pressure Laplacians of porewater/pore_pressure.h, Brookshaw's pair form
// (brookshaw_weight) and the Naive Laplacian of Asai et al. 2023 on the corrected kernel
// gradient (NaiveSums), against exact Laplacians. 2-D (the x-z plane), Wendland C2,
// h = sqrt(2) dp, V = dp^2, eta^2 = 0.01 h^2, float as in the solver. Particles on a square
// lattice over the unit square, regular or jittered by a fixed pseudo-random 0.1 dp per axis;
// fields f = x^2 + 3 z^2 + x z (lap 8) and f = sin(2 pi x) sin(2 pi z) (lap -8 pi^2 f), errors
// at interior particles (full support), relative to the exact Laplacian's RMS there, at
// dp = 1/20 .. 1/160. The error table is printed in markdown (docs/validation.md).
// Tolerances, each set from the measured value with a margin and from why it is what it is:
//   regular lattice, quadratic: Naive < 1e-3 (exact but for float round-off, <= 8e-5 measured);
//     Brookshaw < 2.5% (1.98%: the lattice's kernel sum, 0.78%, and eta^2, 1.2%) and equal to
//     that lattice-sum prediction within 1e-3;
//   regular lattice, sinusoid: Naive order > 1.7 from 1/20 to 1/160 (1.98; O(h^2) truncation);
//   jittered: the Naive error falls from 1/20 to 1/40 at order > 0.7 (1.28), then stays at a
//     floor set by the disorder, which does not depend on dp (h / dp and jitter / dp are fixed,
//     so the arrangement in units of h is the same at every dp): the quadratic's error stays
//     within 30% of its value at 1/20 (0.59-0.61% measured) and below 1%; Brookshaw's error
//     grows as 1/dp (at least 4x from 1/20 to 1/160; 12.5x and 7.8x measured); Naive is at
//     least 3x below Brookshaw at every dp (5x to 440x measured);
//   linear field at the edge of the particle set (one-sided support): |Naive| < 1e-3 |grad f| / dp
//     (< 1e-5 measured), |Brookshaw| > 0.1 |grad f| / dp (0.34 to 0.55 measured).
// Every check runs in the x-z and the x-y plane (different entries of NaiveSums' sums); the table
// is printed for x-z.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <string>
#include <vector>

#include "porewater/pore_pressure.h"
#include "sph/kernels.h"

namespace sekiryu::pore {
namespace {

constexpr double kTwoPi = 2.0 * sph::kPiD;
constexpr double kJitter = 0.1;  // amplitude per axis, in dp
constexpr double kEta2 = 0.01;   // eta^2 / h^2
constexpr int kReach = 4;        // lattice offsets searched: 2h + 2 jitter = 3.03 dp < 4 dp
constexpr int kNs[] = {20, 40, 80, 160};  // 1 / dp

enum class Field { linear, quadratic, sinusoid };

// Coordinates relative to the square's centre: |f| and so the float round-off of f_j - f_i stay
// small.
double value(Field f, double x, double z) {
  switch (f) {
    case Field::linear: return 2 * x + 3 * z;
    case Field::quadratic: return x * x + 3 * z * z + x * z;
    case Field::sinusoid: return std::sin(kTwoPi * x) * std::sin(kTwoPi * z);
  }
  return 0;
}

double exact_laplacian(Field f, double x, double z) {
  switch (f) {
    case Field::linear: return 0;
    case Field::quadratic: return 8;
    case Field::sinusoid: return -2 * kTwoPi * kTwoPi * value(f, x, z);
  }
  return 0;
}

uint64_t splitmix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// Uniform in [-1, 1), a function of the key alone: the same on every platform and standard
// library (std::uniform_real_distribution is not).
double unit_jitter(uint64_t key) { return double(splitmix64(key) >> 11) * 0x1.0p-52 - 1.0; }

// The plane of the particles: x-z is the project's 2-D one; x-y exercises the other off-diagonal
// entries of NaiveSums' L, S and T (the header is dimension-agnostic).
enum class Plane { xz, xy };

// An n x n lattice over the unit square, positions relative to the centre, the second axis z or y
// (the third component 0), particle (a, b) at index a + n b.
struct Lattice {
  int n = 0;
  double dp = 0;
  std::vector<Vec3d> x;  // double, as the solver's positions
  std::vector<float> f;  // float, as the solver's p_w
  size_t index(int a, int b) const { return size_t(a) + size_t(n) * size_t(b); }
};

Lattice make_lattice(int n, double jitter, Field field, Plane plane) {
  Lattice l;
  l.n = n;
  l.dp = 1.0 / n;
  l.x.resize(size_t(n) * size_t(n));
  l.f.resize(l.x.size());
  for (int b = 0; b < n; ++b)
    for (int a = 0; a < n; ++a) {
      const uint64_t key = (uint64_t(n) << 40) ^ (uint64_t(b) << 20) ^ uint64_t(a);
      const double x = (a + 0.5) * l.dp - 0.5 + jitter * l.dp * unit_jitter(2 * key);
      const double z = (b + 0.5) * l.dp - 0.5 + jitter * l.dp * unit_jitter(2 * key + 1);
      l.x[l.index(a, b)] = plane == Plane::xz ? Vec3d{x, 0.0, z} : Vec3d{x, z, 0.0};
      l.f[l.index(a, b)] = float(value(field, x, z));
    }
  return l;
}

struct Result {
  float brookshaw = 0, naive = 0;
  float det = 0;  // det L in the particles' plane: the header inverts L only where it exceeds 1/4
};

// Both Laplacians at particle (a, b) over the neighbours the lattice holds: at its edge the
// support is truncated.
Result laplacians(const Lattice& l, int a, int b) {
  const float h = float(std::sqrt(2.0) * l.dp), vj = float(l.dp * l.dp), eta2 = float(kEta2) * h * h;
  const sph::WendlandC2 k = sph::WendlandC2::make(h, 2);
  const size_t i = l.index(a, b);
  float brookshaw = 0;
  NaiveSums sums;
  for (int bj = std::max(0, b - kReach); bj <= std::min(l.n - 1, b + kReach); ++bj)
    for (int aj = std::max(0, a - kReach); aj <= std::min(l.n - 1, a + kReach); ++aj) {
      const size_t j = l.index(aj, bj);
      if (j == i) continue;
      const Vec3f r = to_float(l.x[i] - l.x[j]);
      const float r2 = norm2(r);
      const float fac = k.fac(std::sqrt(r2));
      if (fac == 0.0f) continue;
      const float df = l.f[j] - l.f[i];
      brookshaw += brookshaw_weight(vj, fac, r2, eta2) * df;
      sums.add(r, r2, vj, fac, df);
    }
  const float det = sums.l[5] == 0.0f ? sums.l[0] * sums.l[3] - sums.l[1] * sums.l[1]
                                      : sums.l[0] * sums.l[5] - sums.l[2] * sums.l[2];
  return {brookshaw, sums.laplacian(), det};
}

struct Errors {
  double rms_b = 0, max_b = 0, rms_n = 0, max_n = 0;  // relative to the exact Laplacian's RMS
};

// Over the particles farther than 2h + dp from the square's edges (by their lattice position,
// so that both arrangements use the same particles): all of them have a full support.
Errors interior_errors(int n, bool jittered, Field field, Plane plane) {
  const Lattice l = make_lattice(n, jittered ? kJitter : 0.0, field, plane);
  const double h = std::sqrt(2.0) * l.dp, inner = 0.5 - (2 * h + l.dp);
  double se_b = 0, se_n = 0, sx = 0, mb = 0, mn = 0;
  int count = 0;
  for (int b = 0; b < n; ++b)
    for (int a = 0; a < n; ++a) {
      if (std::abs((a + 0.5) * l.dp - 0.5) >= inner || std::abs((b + 0.5) * l.dp - 0.5) >= inner) continue;
      const Vec3d& x = l.x[l.index(a, b)];
      const double exact = exact_laplacian(field, x.x, plane == Plane::xz ? x.z : x.y);
      const Result r = laplacians(l, a, b);
      const double eb = r.brookshaw - exact, en = r.naive - exact;
      se_b += eb * eb;
      se_n += en * en;
      sx += exact * exact;
      mb = std::max(mb, std::abs(eb));
      mn = std::max(mn, std::abs(en));
      ++count;
    }
  const double rx = std::sqrt(sx / count);
  return {std::sqrt(se_b / count) / rx, mb / rx, std::sqrt(se_n / count) / rx, mn / rx};
}

struct Row {
  Plane plane;
  Field field;
  bool jittered;
  int n;
  Errors e;
};

const std::vector<Row>& table() {
  static const std::vector<Row> rows = [] {
    std::vector<Row> r;
    for (Plane plane : {Plane::xz, Plane::xy})
      for (Field field : {Field::quadratic, Field::sinusoid})
        for (bool jittered : {false, true})
          for (int n : kNs) r.push_back({plane, field, jittered, n, interior_errors(n, jittered, field, plane)});
    return r;
  }();
  return rows;
}

const Errors& errors(Field field, bool jittered, int n, Plane plane = Plane::xz) {
  for (const Row& r : table())
    if (r.plane == plane && r.field == field && r.jittered == jittered && r.n == n) return r.e;
  ADD_FAILURE() << "no row for n " << n;
  return table().front().e;
}

// Observed order between 1 / dp = n1 and n2 > n1: negative where the error grows.
double order(double e1, double e2, int n1, int n2) { return std::log(e1 / e2) / std::log(double(n2) / n1); }

const char* name(Field f) { return f == Field::quadratic ? "quadratic" : "sinusoid"; }
const char* arrangement(bool jittered) { return jittered ? "jittered 0.1 dp" : "regular lattice"; }

void print_tables() {
  std::printf("\n| field | particles | dp | Brookshaw RMS | Brookshaw max | Naive RMS | Naive max |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const Row& r : table())
    if (r.plane == Plane::xz)
      std::printf("| %s | %s | 1/%d | %.2e | %.2e | %.2e | %.2e |\n", name(r.field), arrangement(r.jittered), r.n,
                  r.e.rms_b, r.e.max_b, r.e.rms_n, r.e.max_n);
  std::printf("\nObserved order of the RMS error (negative: it grows as dp falls)\n\n");
  std::printf("| field | particles | dp | Brookshaw | Naive |\n|---|---|---|---|---|\n");
  const int count = int(std::size(kNs));
  for (Field field : {Field::quadratic, Field::sinusoid})
    for (bool jittered : {false, true})
      for (int k = 0; k < count; ++k) {
        const int n1 = k + 1 < count ? kNs[k] : kNs[0], n2 = k + 1 < count ? kNs[k + 1] : kNs[count - 1];
        const Errors &e1 = errors(field, jittered, n1), &e2 = errors(field, jittered, n2);
        std::printf("| %s | %s | 1/%d to 1/%d | %.2f | %.2f |\n", name(field), arrangement(jittered), n1, n2,
                    order(e1.rms_b, e2.rms_b, n1, n2), order(e1.rms_n, e2.rms_n, n1, n2));
      }
  std::printf("\nNaive on the quadratic on the regular lattice is exact: what is left is float round-off,\n"
              "~ eps |f| / dp^2, hence its order of about -2.\n\n");
}

constexpr int kCoarse = kNs[0], kFine = kNs[std::size(kNs) - 1];

std::string where(Plane plane, int n) { return std::string(plane == Plane::xz ? "x-z" : "x-y") + " dp 1/" + std::to_string(n); }

TEST(PoreLaplacian, RegularLatticeIsAccurateForAQuadratic) {
  // On the lattice L = lambda I, so Naive's weight r . A r / r^2 is one constant and it returns
  // tr H exactly. Brookshaw returns tr H lambda', lambda' = -sum V fac x^2 r^2 / (r^2 + eta^2):
  // off 1 by the lattice's kernel sum and by eta^2, both independent of dp.
  const double h = std::sqrt(2.0);  // in dp
  const sph::WendlandC2T<double> k = sph::WendlandC2T<double>::make(h, 2);
  double lambda = 0;
  for (int a = -kReach; a <= kReach; ++a)
    for (int b = -kReach; b <= kReach; ++b) {
      const double r2 = a * a + b * b;
      if (r2 > 0) lambda -= k.fac(std::sqrt(r2)) * a * a * r2 / (r2 + kEta2 * h * h);
    }
  for (Plane plane : {Plane::xz, Plane::xy})
    for (int n : kNs) {
      const Errors& e = errors(Field::quadratic, false, n, plane);
      EXPECT_LT(e.rms_n, 1e-3) << where(plane, n);
      EXPECT_LT(e.max_n, 1e-2) << where(plane, n);
      EXPECT_LT(e.rms_b, 0.025) << where(plane, n);
      EXPECT_NEAR(e.rms_b, std::abs(1 - lambda), 1e-3) << where(plane, n);
    }
}

TEST(PoreLaplacian, NaiveConvergesAtSecondOrderOnTheRegularLattice) {
  // Exact for quadratics there, so what is left is the O(h^2) truncation.
  for (Plane plane : {Plane::xz, Plane::xy}) {
    const double e1 = errors(Field::sinusoid, false, kCoarse, plane).rms_n;
    const double e2 = errors(Field::sinusoid, false, kFine, plane).rms_n;
    EXPECT_GT(order(e1, e2, kCoarse, kFine), 1.7) << where(plane, kFine);
  }
}

TEST(PoreLaplacian, InteriorErrorOnJitteredParticles) {
  print_tables();
  for (Plane plane : {Plane::xz, Plane::xy}) {
    // Naive: where the O(h^2) truncation dominates (coarse dp), the error falls with dp...
    const double e20 = errors(Field::sinusoid, true, kNs[0], plane).rms_n;
    const double e40 = errors(Field::sinusoid, true, kNs[1], plane).rms_n;
    EXPECT_GT(order(e20, e40, kNs[0], kNs[1]), 0.7) << where(plane, kNs[1]);
    EXPECT_LT(errors(Field::sinusoid, true, kFine, plane).rms_n, 0.5 * e20) << where(plane, kFine);
    // ...down to the floor the disorder sets: the arrangement in units of h is the same at every
    // dp and the operator is exact for linear fields only, so a quadratic's relative error is the
    // same at every dp (its deviatoric Hessian seen through the particles' third and fourth
    // moments, which L^-1 does not correct). Bounded, and small at 0.1 dp jitter.
    const double floor = errors(Field::quadratic, true, kCoarse, plane).rms_n;
    for (int n : kNs) {
      const Errors& e = errors(Field::quadratic, true, n, plane);
      EXPECT_LT(e.rms_n, 0.01) << where(plane, n);
      EXPECT_NEAR(e.rms_n / floor, 1.0, 0.3) << where(plane, n);
    }
    // Brookshaw: on disordered particles sum_j w_ij r_ij does not vanish, so the gradient part of
    // f_j - f_i leaves an error ~ |grad f| jitter / dp^2 (0.07 |grad f| / dp measured at 0.1 dp
    // jitter): it grows as dp falls. Only for a field without gradient would it stay constant
    // (the 0th-order error of the second moments).
    for (Field field : {Field::quadratic, Field::sinusoid}) {
      EXPECT_GT(errors(field, true, kFine, plane).rms_b, 4 * errors(field, true, kCoarse, plane).rms_b)
          << name(field) << " " << where(plane, kFine);
      for (int n : kNs)
        EXPECT_LT(3 * errors(field, true, n, plane).rms_n, errors(field, true, n, plane).rms_b)
            << name(field) << " " << where(plane, n);
    }
  }
}

TEST(PoreLaplacian, NaiveIsExactForLinearFieldsAtATruncatedSupport) {
  // The particles of the square's left and bottom edges (not its corners): their neighbours are
  // on one side only. The corrected gradient is exact for a linear field on any arrangement, so
  // f_i - f_j - r . g vanishes pair by pair; Brookshaw's sum_j w_ij r_ij is one-sided, ~ 1 / dp.
  for (Plane plane : {Plane::xz, Plane::xy})
    for (int n : kNs)
      for (bool jittered : {false, true}) {
        const Lattice l = make_lattice(n, jittered ? kJitter : 0.0, Field::linear, plane);
        const double scale = std::sqrt(2.0 * 2.0 + 3.0 * 3.0) / l.dp;  // |grad f| / dp
        for (int k = kReach; k < n - kReach; ++k)
          for (bool left : {true, false}) {
            const Result r = left ? laplacians(l, 0, k) : laplacians(l, k, 0);
            // Where det L <= 1/4 the header falls back to A = I, which is not exact: this test is
            // about the corrected branch (det 0.31 to 0.39 measured at these edges).
            ASSERT_GT(r.det, 0.25f) << where(plane, n) << " k " << k;
            EXPECT_LT(std::abs(r.naive), 1e-3 * scale) << where(plane, n) << " k " << k << " " << arrangement(jittered);
            EXPECT_GT(std::abs(r.brookshaw), 0.1 * scale) << where(plane, n) << " k " << k << " " << arrangement(jittered);
          }
      }
}

}  // namespace
}  // namespace sekiryu::pore
