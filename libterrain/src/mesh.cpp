// Triangle meshes: mass properties by signed tetrahedra from the origin (each triangle with the
// origin; exact for a closed mesh), inside by ray parity, placement, ellipsoids. Readers: mesh_read.cpp.
#include "sekiryu/terrain/mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

namespace sekiryu::terrain {
namespace {

V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

}  // namespace

// Mass properties in coordinates relative to the bounding box's centre: sums of tetrahedra
// from a far origin (projected coordinates of 10^6 m) would cancel catastrophically.
namespace {
struct Local {
  V3 ref;
  std::vector<V3> q;
  explicit Local(const TriMesh& m) {
    const V3 a = m.lo(), b = m.hi();
    ref = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])};
    q.reserve(m.v.size());
    for (const V3& p : m.v) q.push_back(sub(p, ref));
  }
};
double volume6(const TriMesh& m, const std::vector<V3>& q) {
  double v6 = 0;
  for (const auto& t : m.f) v6 += dot(q[size_t(t[0])], cross(q[size_t(t[1])], q[size_t(t[2])]));
  return v6;
}
V3 centroid_local(const TriMesh& m, const std::vector<V3>& q) {
  double vol = 0;
  V3 c{0, 0, 0};
  for (const auto& t : m.f) {
    const V3 &a = q[size_t(t[0])], &b = q[size_t(t[1])], &d = q[size_t(t[2])];
    const double w = dot(a, cross(b, d)) / 6;
    vol += w;
    for (int k = 0; k < 3; ++k) c[size_t(k)] += w * (a[size_t(k)] + b[size_t(k)] + d[size_t(k)]) / 4;
  }
  for (double& x : c) x /= vol;
  return c;
}
}  // namespace

double TriMesh::volume() const {
  const Local l(*this);
  return volume6(*this, l.q) / 6;
}

V3 TriMesh::centroid() const {
  const Local l(*this);
  const V3 c = centroid_local(*this, l.q);
  return {l.ref[0] + c[0], l.ref[1] + c[1], l.ref[2] + c[2]};
}

std::array<double, 9> TriMesh::inertia() const {
  // Second moments: a tetrahedron (0, a, b, c) has int x x^T dV = det(M) M C M^T with
  // M = [a b c] and C = [[2,1,1],[1,2,1],[1,1,2]] / 120 (the unit tetrahedron's).
  const Local l(*this);
  double cov[3][3] = {};
  for (const auto& t : f) {
    const V3* p[3] = {&l.q[size_t(t[0])], &l.q[size_t(t[1])], &l.q[size_t(t[2])]};
    const double det = dot(*p[0], cross(*p[1], *p[2]));
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        double s = 0;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) s += (*p[i])[size_t(r)] * (i == j ? 2.0 : 1.0) * (*p[j])[size_t(c)];
        cov[r][c] += det * s / 120;
      }
  }
  const double m = volume6(*this, l.q) / 6;
  const V3 g = centroid_local(*this, l.q);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) cov[r][c] -= m * g[size_t(r)] * g[size_t(c)];
  const double tr = cov[0][0] + cov[1][1] + cov[2][2];
  std::array<double, 9> I{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) I[size_t(3 * r + c)] = (r == c ? tr : 0.0) - cov[r][c];
  return I;
}

bool TriMesh::contains(const V3& q) const {
  // A direction no lattice or axis-aligned face is parallel to.
  const V3 d{0.5773502691896258, 0.3174603174603175, 0.7521784374893891};
  int hits = 0;
  for (const auto& t : f) {  // Moller-Trumbore
    const V3 &a = v[size_t(t[0])], &b = v[size_t(t[1])], &c = v[size_t(t[2])];
    const V3 e1 = sub(b, a), e2 = sub(c, a), pv = cross(d, e2);
    const double det = dot(e1, pv);
    if (std::abs(det) < 1e-14) continue;
    const V3 tv = sub(q, a);
    const double u = dot(tv, pv) / det;
    if (u < 0 || u > 1) continue;
    const V3 qv = cross(tv, e1);
    const double w = dot(d, qv) / det;
    if (w < 0 || u + w > 1) continue;
    if (dot(e2, qv) / det > 0) ++hits;
  }
  return hits % 2 == 1;
}

V3 TriMesh::lo() const {
  V3 r{1e300, 1e300, 1e300};
  for (const V3& p : v)
    for (int k = 0; k < 3; ++k) r[size_t(k)] = std::min(r[size_t(k)], p[size_t(k)]);
  return r;
}

V3 TriMesh::hi() const {
  V3 r{-1e300, -1e300, -1e300};
  for (const V3& p : v)
    for (int k = 0; k < 3; ++k) r[size_t(k)] = std::max(r[size_t(k)], p[size_t(k)]);
  return r;
}

TriMesh placed(const TriMesh& m, double scale, double yaw_deg, double pitch_deg, double roll_deg, const V3& at) {
  const double k = 3.14159265358979323846 / 180;
  const double cy = std::cos(yaw_deg * k), sy = std::sin(yaw_deg * k), cp = std::cos(pitch_deg * k),
               sp = std::sin(pitch_deg * k), cr = std::cos(roll_deg * k), sr = std::sin(roll_deg * k);
  // R = Rz(yaw) Ry(pitch) Rx(roll)
  const double R[3][3] = {{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
                          {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
                          {-sp, cp * sr, cp * cr}};
  const V3 g = m.centroid();
  TriMesh o = m;
  for (V3& p : o.v) {
    const V3 q = sub(p, g);
    for (int r = 0; r < 3; ++r) p[size_t(r)] = at[size_t(r)] + scale * (R[r][0] * q[0] + R[r][1] * q[1] + R[r][2] * q[2]);
  }
  return o;
}

TriMesh ellipsoid_mesh(double a, double b, double c, int subdivisions) {
  TriMesh m;
  m.file = "(ellipsoid)";
  const double t = (1 + std::sqrt(5.0)) / 2;
  m.v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
         {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  m.f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
         {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8}, {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  auto unit = [](V3 p) {
    const double n = std::sqrt(dot(p, p));
    return V3{p[0] / n, p[1] / n, p[2] / n};
  };
  for (V3& p : m.v) p = unit(p);
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int i, int j) {
      const auto key = std::minmax(i, j);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const V3& p = m.v[size_t(i)];
      const V3& q = m.v[size_t(j)];
      m.v.push_back(unit({p[0] + q[0], p[1] + q[1], p[2] + q[2]}));
      return mid[key] = int(m.v.size()) - 1;
    };
    std::vector<std::array<int, 3>> f;
    f.reserve(4 * m.f.size());
    for (const auto& tri : m.f) {
      const int x = midpoint(tri[0], tri[1]), y = midpoint(tri[1], tri[2]), z = midpoint(tri[2], tri[0]);
      f.push_back({tri[0], x, z});
      f.push_back({tri[1], y, x});
      f.push_back({tri[2], z, y});
      f.push_back({x, y, z});
    }
    m.f = std::move(f);
  }
  for (V3& p : m.v) p = {a * p[0], b * p[1], c * p[2]};
  if (m.volume() < 0)
    for (auto& tri : m.f) std::swap(tri[1], tri[2]);
  return m;
}

double bounding_diameter(const TriMesh& m) {
  const V3 g = m.centroid();
  double r2 = 0;
  for (const V3& p : m.v) {
    const V3 d = sub(p, g);
    r2 = std::max(r2, dot(d, d));
  }
  return 2 * std::sqrt(r2);
}

}  // namespace sekiryu::terrain
