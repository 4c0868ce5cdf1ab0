// Triangle meshes: OBJ and STL readers, closedness, mass properties by signed tetrahedra from
// the origin (each triangle with the origin; exact for a closed mesh), inside by ray parity.
#include "sekiryu/terrain/mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "sekiryu/sim/scene.h"
#include "text_util.h"

namespace sekiryu::terrain {
namespace {

using detail::cat;

V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

std::string lower_ext(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}

void read_obj(std::istream& in, TriMesh& m) {
  std::string line;
  int ln = 0;
  while (std::getline(in, line)) {
    ++ln;
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v") {
      V3 p{};
      if (!(s >> p[0] >> p[1] >> p[2])) throw InputError(cat(m.file, ":", std::to_string(ln), ": bad vertex line"));
      m.v.push_back(p);
    } else if (tag == "f") {
      std::vector<int> idx;
      for (std::string tok; s >> tok;) {
        const int k = std::atoi(tok.c_str());  // "i", "i/t", "i/t/n", "i//n"
        const int n = int(m.v.size());
        const int i = k > 0 ? k - 1 : n + k;
        if (k == 0 || i < 0 || i >= n)
          throw InputError(cat(m.file, ":", std::to_string(ln), ": face refers to vertex ", tok, " of ", std::to_string(n)));
        idx.push_back(i);
      }
      if (idx.size() < 3) throw InputError(cat(m.file, ":", std::to_string(ln), ": a face needs 3 vertices"));
      for (size_t k = 1; k + 1 < idx.size(); ++k) m.f.push_back({idx[0], idx[k], idx[k + 1]});  // fan
    }
  }
}

// STL stores triangles as vertex triples: merge equal coordinates into shared vertices.
void add_stl_triangle(TriMesh& m, std::map<V3, int>& ids, const V3 (&t)[3]) {
  std::array<int, 3> f{};
  for (int k = 0; k < 3; ++k) {
    const auto [it, fresh] = ids.emplace(t[k], int(m.v.size()));
    if (fresh) m.v.push_back(t[k]);
    f[size_t(k)] = it->second;
  }
  m.f.push_back(f);
}

void read_stl(const std::string& bytes, TriMesh& m) {
  std::map<V3, int> ids;
  const bool binary = bytes.size() >= 84 && [&] {
    uint32_t n;
    std::memcpy(&n, bytes.data() + 80, 4);
    return bytes.size() == 84 + size_t(n) * 50;
  }();
  if (binary) {
    uint32_t n;
    std::memcpy(&n, bytes.data() + 80, 4);
    for (uint32_t t = 0; t < n; ++t) {
      const char* p = bytes.data() + 84 + size_t(t) * 50 + 12;  // skip the normal
      V3 tri[3];
      for (int k = 0; k < 3; ++k)
        for (int a = 0; a < 3; ++a) {
          float x;
          std::memcpy(&x, p + 4 * (3 * k + a), 4);
          tri[k][size_t(a)] = x;
        }
      add_stl_triangle(m, ids, tri);
    }
    return;
  }
  std::istringstream in(bytes);
  std::string tok;
  V3 tri[3];
  int k = 0;
  while (in >> tok) {
    if (tok != "vertex") continue;
    if (!(in >> tri[k][0] >> tri[k][1] >> tri[k][2])) throw InputError(cat(m.file, ": bad STL vertex"));
    if (++k == 3) {
      add_stl_triangle(m, ids, tri);
      k = 0;
    }
  }
}

}  // namespace

TriMesh read_mesh(const std::string& path) {
  TriMesh m;
  m.file = path;
  if (!std::filesystem::is_regular_file(path)) throw InputError(cat(path, ": no such mesh file"));
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buf;
  buf << in.rdbuf();
  const std::string bytes = buf.str();
  const std::string ext = lower_ext(path);
  if (ext == ".obj") {
    std::istringstream s(bytes);
    read_obj(s, m);
  } else if (ext == ".stl") {
    read_stl(bytes, m);
  } else {
    throw InputError(cat(path, ": mesh format '", ext, "' is not read (OBJ or STL; convert PLY with e.g. meshlabserver)"));
  }
  if (m.f.empty()) throw InputError(cat(path, ": holds no triangle"));
  // Closed and oriented: every directed edge once, and its reverse once.
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : m.f)
    for (int k = 0; k < 3; ++k) ++directed[{t[size_t(k)], t[size_t((k + 1) % 3)]}];
  size_t open = 0;
  std::pair<int, int> example{-1, -1};
  for (const auto& [e, n] : directed) {
    if (n > 1)
      throw InputError(cat(path, ": edge ", std::to_string(e.first + 1), "-", std::to_string(e.second + 1),
                           " is used twice in the same direction (non-manifold or inconsistently oriented faces)"));
    if (!directed.count({e.second, e.first})) {
      ++open;
      example = e;
    }
  }
  if (open > 0)
    throw InputError(cat(path, ": the mesh is open: ", std::to_string(open), " edges belong to one face only (e.g. vertices ",
                         std::to_string(example.first + 1), "-", std::to_string(example.second + 1),
                         "); a boulder needs a closed surface"));
  if (m.volume() < 0)
    for (auto& t : m.f) std::swap(t[1], t[2]);
  if (!(m.volume() > 0)) throw InputError(cat(path, ": the mesh encloses no volume"));
  return m;
}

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

}  // namespace sekiryu::terrain
