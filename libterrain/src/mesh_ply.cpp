// Triangle meshes from PLY files (ASCII, binary little- or big-endian).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

#include "sekiryu/sim/scene.h"
#include "mesh_readers.h"
#include "text_util.h"

namespace sekiryu::terrain::detail {
namespace {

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

}  // namespace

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

}  // namespace sekiryu::terrain::detail
