// Triangle meshes from files: OBJ and STL readers, and read_mesh (format by extension, then the
// closedness and orientation checks). PLY: mesh_ply.cpp.
#include "sekiryu/terrain/mesh.h"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include "sekiryu/sim/scene.h"
#include "mesh_readers.h"
#include "text_util.h"

namespace sekiryu::terrain {
namespace {

using detail::cat;

std::string lower_ext(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}

}  // namespace

namespace detail {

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

}  // namespace detail

using detail::read_obj;
using detail::read_ply;
using detail::read_stl;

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

}  // namespace sekiryu::terrain
