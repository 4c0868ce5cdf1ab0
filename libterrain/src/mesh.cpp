// Triangle meshes: OBJ, STL and PLY readers, closedness, mass properties by signed tetrahedra from
// the origin (each triangle with the origin; exact for a closed mesh), inside by ray parity.
#include "sekiryu/terrain/mesh.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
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


// PLY (ASCII, binary little- or big-endian): the header declares elements with scalar and list
// properties; `vertex` needs x, y, z and `face` a list `vertex_indices` (or `vertex_index`);
// other elements and properties are read past. Every count is checked against the bytes left,
// so a truncated or lying file is refused before anything large is allocated.
struct PlyProperty {
  std::string name;
  std::string type;        // scalar type, or the item type of a list
  std::string count_type;  // list: the count's type; empty: scalar
};
struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> props;
};

int ply_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

class PlyBinary {
 public:
  PlyBinary(const std::string& bytes, size_t at, bool big, const std::string& file)
      : b_(bytes), at_(at), big_(big), file_(file) {}
  double read(const std::string& t, const PlyElement& e, uint64_t item) {
    const int n = ply_size(t);
    if (at_ + size_t(n) > b_.size())
      throw InputError(cat(file_, ": the PLY file is truncated (element ", e.name, " ", std::to_string(item), " of ",
                           std::to_string(e.count), ", byte ", std::to_string(at_), " of ", std::to_string(b_.size()), ")"));
    unsigned char c[8] = {};
    std::memcpy(c, b_.data() + at_, size_t(n));
    at_ += size_t(n);
    const bool host_little = std::endian::native == std::endian::little;
    if (big_ == host_little) {  // the bytes in reverse order (the first n of r are used)
      unsigned char r[8];
      for (size_t i = 0; i < 8; ++i) r[i] = c[(size_t(n) + 7 - i) & 7];
      std::memcpy(c, r, 8);
    }
    auto as = [&](auto v) { std::memcpy(&v, c, sizeof v); return double(v); };
    if (t == "char" || t == "int8") return as(int8_t{});
    if (t == "uchar" || t == "uint8") return as(uint8_t{});
    if (t == "short" || t == "int16") return as(int16_t{});
    if (t == "ushort" || t == "uint16") return as(uint16_t{});
    if (t == "int" || t == "int32") return as(int32_t{});
    if (t == "uint" || t == "uint32") return as(uint32_t{});
    if (t == "float" || t == "float32") return as(float{});
    return as(double{});
  }
  size_t left() const { return b_.size() - at_; }

 private:
  const std::string& b_;
  size_t at_;
  bool big_;
  const std::string& file_;
};

// A vertex index read as a number: -1 (refused later as out of range) unless a whole int.
int ply_index(double w) {
  return w >= 0 && w < 2147483647.0 && w == std::floor(w) ? int(w) : -1;
}

void read_ply(const std::string& bytes, TriMesh& m) {
  // Header: lines up to "end_header".
  size_t pos = 0;
  int ln = 0;
  auto next_line = [&]() -> std::optional<std::string> {
    if (pos >= bytes.size()) return std::nullopt;
    size_t e = bytes.find('\n', pos);
    if (e == std::string::npos) e = bytes.size();
    std::string l = bytes.substr(pos, e - pos);
    pos = e + 1;
    ++ln;
    if (!l.empty() && l.back() == '\r') l.pop_back();
    return l;
  };
  auto bad = [&](const std::string& why) { return InputError(cat(m.file, ":", std::to_string(ln), ": ", why)); };
  const auto magic = next_line();
  if (!magic || *magic != "ply") throw InputError(cat(m.file, ": not a PLY file (no 'ply' on the first line)"));
  std::string format;
  std::vector<PlyElement> elems;
  for (;;) {
    const auto l = next_line();
    if (!l) throw InputError(cat(m.file, ": the PLY header has no end_header line (truncated?)"));
    std::istringstream s(*l);
    std::string kw;
    s >> kw;
    if (kw == "end_header") break;
    if (kw.empty() || kw == "comment" || kw == "obj_info") continue;
    if (kw == "format") {
      std::string ver;
      s >> format >> ver;
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        throw bad(cat("unknown PLY format '", format, "' (ascii, binary_little_endian or binary_big_endian)"));
    } else if (kw == "element") {
      PlyElement e;
      long long n = -1;
      if (!(s >> e.name >> n) || n < 0) throw bad("bad element line");
      e.count = uint64_t(n);
      elems.push_back(std::move(e));
    } else if (kw == "property") {
      if (elems.empty()) throw bad("a property before any element");
      PlyProperty p;
      std::string t;
      s >> t;
      if (t == "list") {
        s >> p.count_type >> p.type;
        if (ply_size(p.count_type) == 0 || p.count_type == "float" || p.count_type == "float32" ||
            p.count_type == "double" || p.count_type == "float64")
          throw bad(cat("bad list count type '", p.count_type, "'"));
      } else {
        p.type = t;
      }
      if (ply_size(p.type) == 0) throw bad(cat("unknown property type '", p.type, "'"));
      if (!(s >> p.name)) throw bad("a property without a name");
      elems.back().props.push_back(std::move(p));
    } else {
      throw bad(cat("unknown header keyword '", kw, "'"));
    }
  }
  if (format.empty()) throw InputError(cat(m.file, ": the PLY header has no format line"));
  const PlyElement* ve = nullptr;
  const PlyElement* fe = nullptr;
  for (const PlyElement& e : elems) {
    if (e.name == "vertex") ve = &e;
    if (e.name == "face") fe = &e;
  }
  if (!ve) throw InputError(cat(m.file, ": the PLY file has no vertex element"));
  if (!fe) throw InputError(cat(m.file, ": the PLY file has no face element (a point cloud is not a mesh)"));
  int ix = -1, iy = -1, iz = -1, iface = -1;
  for (size_t k = 0; k < ve->props.size(); ++k) {
    const PlyProperty& p = ve->props[k];
    if (!p.count_type.empty()) continue;
    if (p.name == "x") ix = int(k);
    if (p.name == "y") iy = int(k);
    if (p.name == "z") iz = int(k);
  }
  for (size_t k = 0; k < fe->props.size(); ++k)
    if (!fe->props[k].count_type.empty() && (fe->props[k].name == "vertex_indices" || fe->props[k].name == "vertex_index"))
      iface = int(k);
  if (ix < 0 || iy < 0 || iz < 0) throw InputError(cat(m.file, ": the PLY vertex element lacks x, y or z"));
  if (iface < 0) throw InputError(cat(m.file, ": the PLY face element has no list property vertex_indices"));

  // Each element item takes at least one byte (binary) or two characters (ASCII): a count
  // beyond that is a lie or a truncation, refused before reserving memory.
  const size_t left = bytes.size() - std::min(pos, bytes.size());
  for (const PlyElement& e : elems) {
    size_t min_item = 0;
    for (const PlyProperty& p : e.props) min_item += size_t(ply_size(p.count_type.empty() ? p.type : p.count_type));
    if (format == "ascii") min_item = 2 * e.props.size();
    if (min_item > 0 && e.count > left / min_item)
      throw InputError(cat(m.file, ": the PLY file is truncated: element ", e.name, " declares ", std::to_string(e.count),
                           " items but only ", std::to_string(left), " bytes follow the header"));
  }
  m.v.reserve(size_t(ve->count));
  m.f.reserve(size_t(fe->count));
  std::vector<int> idx;
  auto add_face = [&](uint64_t item) {
    const int n = int(m.v.size());
    if (idx.size() < 3) throw InputError(cat(m.file, ": PLY face ", std::to_string(item), " has fewer than 3 vertices"));
    for (int i : idx)
      if (i < 0 || i >= n)
        throw InputError(cat(m.file, ": PLY face ", std::to_string(item), " refers to vertex ", std::to_string(i), " of ",
                             std::to_string(n)));
    for (size_t k = 1; k + 1 < idx.size(); ++k) m.f.push_back({idx[0], idx[k], idx[k + 1]});  // fan
  };
  // One walk over the elements for both encodings; only how a number is read differs.
  std::optional<std::istringstream> text;
  std::optional<PlyBinary> bin;
  if (format == "ascii") text.emplace(bytes.substr(std::min(pos, bytes.size())));
  else bin.emplace(bytes, pos, format == "binary_big_endian", m.file);
  const PlyElement* at_e = nullptr;
  uint64_t at_item = 0;
  auto where = [&] { return cat("element ", at_e->name, " ", std::to_string(at_item), " of ", std::to_string(at_e->count)); };
  auto number = [&](const std::string& type) {
    if (bin) return bin->read(type, *at_e, at_item);
    double v = 0;
    if (!(*text >> v)) throw InputError(cat(m.file, ": the PLY file is truncated or not numeric (", where(), ")"));
    return v;
  };
  for (const PlyElement& e : elems)
    for (uint64_t item = 0; item < e.count; ++item) {
      at_e = &e;
      at_item = item;
      V3 p{};
      idx.clear();
      for (size_t k = 0; k < e.props.size(); ++k) {
        const PlyProperty& pr = e.props[k];
        if (pr.count_type.empty()) {
          const double v = number(pr.type);
          if (&e == ve) {
            if (int(k) == ix) p[0] = v;
            if (int(k) == iy) p[1] = v;
            if (int(k) == iz) p[2] = v;
          }
          continue;
        }
        const double n = number(pr.count_type);
        if (!(n >= 0) || n > 1e6 || (bin && double(bin->left()) < n * ply_size(pr.type)))
          throw InputError(cat(m.file, ": the PLY file is truncated (", where(), ": a list of ", detail::num(n), ")"));
        for (long q = 0; q < long(n); ++q) {
          const double w = number(pr.type);
          if (&e == fe && int(k) == iface) idx.push_back(ply_index(w));
        }
      }
      if (&e == ve) {
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
          throw InputError(cat(m.file, ": PLY vertex ", std::to_string(item), " is not finite"));
        m.v.push_back(p);
      }
      if (&e == fe) add_face(item);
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
  } else if (ext == ".ply") {
    read_ply(bytes, m);
  } else {
    throw InputError(cat(path, ": mesh format '", ext, "' is not read (OBJ, STL or PLY)"));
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
