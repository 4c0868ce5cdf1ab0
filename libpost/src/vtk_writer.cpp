// VTK XML with raw appended data: no base64 and no per-value formatting, so a snapshot of
// millions of particles costs about one pass over its arrays.
#include "sekiryu/post/vtk_writer.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sekiryu::post {
namespace {

static_assert(std::endian::native == std::endian::little,
              "files declare byte_order=\"LittleEndian\" and hold raw memory");

template <class T> constexpr const char* vtk_type();
template <> constexpr const char* vtk_type<double>() { return "Float64"; }
template <> constexpr const char* vtk_type<float>() { return "Float32"; }
template <> constexpr const char* vtk_type<uint32_t>() { return "UInt32"; }
template <> constexpr const char* vtk_type<uint8_t>() { return "UInt8"; }

// ParaView may reload a series while the run writes it: it must never see a partial file.
void write_atomically(const std::string& path, const std::function<void(std::FILE*)>& body) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + path + ": cannot create " + tmp + ": " + std::strerror(errno));
  int err = 0;
  try {
    body(f);
    if (std::ferror(f)) err = errno ? errno : EIO;
  } catch (...) {
    std::fclose(f);
    std::remove(tmp.c_str());
    throw;
  }
  if (std::fclose(f) != 0 && !err) err = errno;
  std::error_code ec;
  if (!err) std::filesystem::rename(tmp, path, ec);
  if (err || ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + (err ? std::strerror(err) : ec.message()));
  }
}

std::string xml_escape(std::string_view s) {
  std::string r;
  for (char ch : s) {
    switch (ch) {
      case '&': r += "&amp;"; break;
      case '<': r += "&lt;"; break;
      case '>': r += "&gt;"; break;
      case '"': r += "&quot;"; break;
      default: r += ch;
    }
  }
  return r;
}

std::string xml_unescape(std::string_view s) {
  static constexpr std::pair<std::string_view, char> kEntities[] = {{"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}};
  std::string r;
  for (size_t i = 0; i < s.size();) {
    bool hit = false;
    for (const auto& [e, c] : kEntities)
      if (s.substr(i, e.size()) == e) {
        r += c;
        i += e.size();
        hit = true;
        break;
      }
    if (!hit) r += s[i++];
  }
  return r;
}

// One appended array. Without data it is an Int64 sequence iota, iota + 1, ... (cell arrays,
// generated in pieces rather than held in memory).
struct Block {
  uint64_t bytes;
  const void* data;
  int64_t iota;
};

}  // namespace

void write_vtu(const std::string& path, const ParticleSet& p, const SnapshotMeta& meta) {
  const uint64_t n = p.size();
  const std::string ns = std::to_string(n);
  std::vector<Block> blocks;
  uint64_t offset = 0;
  std::string xml;
  auto array = [&](const char* type, const char* name, int comps, Block b, const char* extra = "") {
    xml += std::string("        <DataArray type=\"") + type + "\" Name=\"" + name + "\"" +
           (comps > 1 ? " NumberOfComponents=\"" + std::to_string(comps) + "\"" : "") + extra +
           " format=\"appended\" offset=\"" + std::to_string(offset) + "\"/>\n";
    offset += sizeof(uint64_t) + b.bytes;
    blocks.push_back(b);
  };

  std::string units = "<!-- sekiryu particles:";
#define SK_UNITS(m, T, C, unit, desc)                                                             \
  if (p.m.size() != n) throw std::invalid_argument("write_vtu " + path + ": field " #m " has " + \
                                                   std::to_string(p.m.size()) + " entries, pos has " + ns); \
  units += " " #m " [" unit "] " desc ";";
  SEKIRYU_PARTICLE_FIELDS(SK_UNITS)
#undef SK_UNITS
  const bool pore = !p.pore_pressure.empty();
  if (pore && p.pore_pressure.size() != n)
    throw std::invalid_argument("write_vtu " + path + ": field pore_pressure has " + std::to_string(p.pore_pressure.size()) +
                                " entries, pos has " + ns);
  if (pore) units += " pore_pressure [Pa] pore-water pressure p_w (materials[].pore_pressure);";

  xml = "<?xml version=\"1.0\"?>\n" + units + " -->\n" +
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
        "  <UnstructuredGrid>\n"
        "    <FieldData>\n";
  array("Float64", "TimeValue", 1, {sizeof meta.time, &meta.time, 0}, " NumberOfTuples=\"1\"");
  xml += "    </FieldData>\n    <Piece NumberOfPoints=\"" + ns + "\" NumberOfCells=\"" + ns + "\">\n      <PointData>\n";
#define SK_POINT_DATA(m, T, C, unit, desc) \
  if (std::string_view(#m) != "pos") array(vtk_type<T>(), #m, C, {n * C * sizeof(T), p.m.data(), 0});
  SEKIRYU_PARTICLE_FIELDS(SK_POINT_DATA)
#undef SK_POINT_DATA
  if (pore) array("Float32", "pore_pressure", 1, {n * sizeof(float), p.pore_pressure.data(), 0});
  xml += "      </PointData>\n      <Points>\n";
  array("Float64", "pos", 3, {n * sizeof(Vec3d), p.pos.data(), 0});
  xml += "      </Points>\n      <Cells>\n";
  const std::vector<uint8_t> types(n, 1);  // VTK_VERTEX
  array("Int64", "connectivity", 1, {n * sizeof(int64_t), nullptr, 0});
  array("Int64", "offsets", 1, {n * sizeof(int64_t), nullptr, 1});
  array("UInt8", "types", 1, {n, types.data(), 0});
  xml += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _";

  write_atomically(path, [&](std::FILE* f) {
    std::fwrite(xml.data(), 1, xml.size(), f);
    std::vector<int64_t> buf(std::min<uint64_t>(n, 1 << 16));
    for (const Block& b : blocks) {
      std::fwrite(&b.bytes, sizeof b.bytes, 1, f);
      if (b.data) {
        std::fwrite(b.data, 1, b.bytes, f);
        continue;
      }
      for (uint64_t i = 0; i < n; i += buf.size()) {
        const uint64_t k = std::min<uint64_t>(buf.size(), n - i);
        for (uint64_t j = 0; j < k; ++j) buf[j] = b.iota + int64_t(i + j);
        std::fwrite(buf.data(), sizeof(int64_t), k, f);
      }
    }
    static constexpr std::string_view tail = "\n  </AppendedData>\n</VTKFile>\n";
    std::fwrite(tail.data(), 1, tail.size(), f);
  });
}

void write_points_vtp(const std::string& path, const std::vector<Vec3d>& points,
                      const std::vector<std::pair<std::string, std::vector<float>>>& fields,
                      const std::string& comment) {
  const size_t n = points.size();
  for (const auto& [name, v] : fields)
    if (v.size() != n)
      throw std::invalid_argument("write_points_vtp " + path + ": field " + name + " has " + std::to_string(v.size()) +
                                  " values for " + std::to_string(n) + " points");
  std::vector<int64_t> conn(n), offs(n);
  for (size_t i = 0; i < n; ++i) {
    conn[i] = int64_t(i);
    offs[i] = int64_t(i + 1);
  }
  std::string c = comment;
  for (size_t k; (k = c.find("--")) != std::string::npos;) c.replace(k, 2, "- ");
  write_atomically(path, [&](std::FILE* f) {
    uint64_t off = 0;
    auto arr = [&](const char* type, const std::string& name, int comps, size_t bytes) {
      std::fprintf(f, "        <DataArray type=\"%s\" Name=\"%s\" NumberOfComponents=\"%d\" format=\"appended\" offset=\"%llu\"/>\n",
                   type, xml_escape(name).c_str(), comps, static_cast<unsigned long long>(off));
      off += 8 + bytes;
    };
    std::fprintf(f, "<?xml version=\"1.0\"?>\n<!-- %s -->\n"
                    "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
                    "  <PolyData>\n    <Piece NumberOfPoints=\"%zu\" NumberOfVerts=\"%zu\">\n      <PointData>\n",
                 c.c_str(), n, n);
    for (const auto& fd : fields) arr("Float32", fd.first, 1, n * 4);
    std::fprintf(f, "      </PointData>\n      <Points>\n");
    arr("Float64", "Points", 3, n * sizeof(Vec3d));
    std::fprintf(f, "      </Points>\n      <Verts>\n");
    arr("Int64", "connectivity", 1, n * 8);
    arr("Int64", "offsets", 1, n * 8);
    std::fprintf(f, "      </Verts>\n    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _");
    auto blob = [&](const void* data, size_t bytes) {
      const uint64_t nb = bytes;
      std::fwrite(&nb, 8, 1, f);
      if (bytes) std::fwrite(data, 1, bytes, f);
    };
    for (const auto& fd : fields) blob(fd.second.data(), n * 4);
    blob(points.data(), n * sizeof(Vec3d));
    blob(conn.data(), n * 8);
    blob(offs.data(), n * 8);
    std::fprintf(f, "\n  </AppendedData>\n</VTKFile>\n");
  });
}

PvdSeries::PvdSeries(std::string pvd_path) : path_(std::move(pvd_path)) {}

PvdSeries::PvdSeries(std::string pvd_path, double keep_until) : path_(std::move(pvd_path)) {
  std::ifstream in(path_);
  auto attr = [](const std::string& line, const char* name, std::string& out) {
    const std::string key = std::string(" ") + name + "=\"";
    const size_t a = line.find(key);
    if (a == std::string::npos) return false;
    const size_t b = line.find('"', a + key.size());
    if (b == std::string::npos) return false;
    out = line.substr(a + key.size(), b - a - key.size());
    return true;
  };
  for (std::string line; std::getline(in, line);) {
    std::string ts, file;
    if (line.find("<DataSet") == std::string::npos || !attr(line, "timestep", ts) || !attr(line, "file", file)) continue;
    char* end = nullptr;
    const double t = std::strtod(ts.c_str(), &end);
    // %.9g in the file: the checkpoint's own entry may read back a rounding above keep_until.
    if (end == ts.c_str() || !(t <= keep_until * (1 + 1e-8))) continue;
    entries_.emplace_back(t, xml_unescape(file));
  }
}

void PvdSeries::add(double time, const std::string& vtu_file_relative) {
  entries_.emplace_back(time, vtu_file_relative);
  std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                    "  <Collection>\n";
  for (const auto& [t, file] : entries_) {
    char ts[32];
    std::snprintf(ts, sizeof ts, "%.9g", t);
    xml += std::string("    <DataSet timestep=\"") + ts + "\" part=\"0\" file=\"" + xml_escape(file) + "\"/>\n";
  }
  xml += "  </Collection>\n</VTKFile>\n";
  write_atomically(path_, [&](std::FILE* f) { std::fwrite(xml.data(), 1, xml.size(), f); });
}

size_t write_terrain_vtp(const std::string& path, const Raster& t) {
  const Grid& g = t.grid;
  const auto& gt = g.geotransform;
  std::vector<int64_t> vid(g.size(), -1);
  std::vector<double> xyz;
  std::vector<float> elev;
  for (int r = 0; r < g.ny; ++r)
    for (int c = 0; c < g.nx; ++c) {
      const size_t k = size_t(r) * g.nx + c;
      if (t.v[k] == kNodata) continue;
      vid[k] = int64_t(elev.size());
      xyz.insert(xyz.end(), {gt[0] + (c + 0.5) * gt[1], gt[3] + (r + 0.5) * gt[5], double(t.v[k])});
      elev.push_back(t.v[k]);
    }
  std::vector<int64_t> conn, offs;
  for (int r = 0; r + 1 < g.ny; ++r)
    for (int c = 0; c + 1 < g.nx; ++c) {
      const size_t k = size_t(r) * g.nx + c;
      const int64_t a = vid[k], b = vid[k + 1], d = vid[k + g.nx], e = vid[k + g.nx + 1];
      if (a < 0 || b < 0 || d < 0 || e < 0) continue;
      // Counter-clockwise seen from above (rows run south when dy < 0).
      const bool flip = (gt[1] > 0) == (gt[5] < 0);
      for (const auto& tri : {std::array<int64_t, 3>{a, d, b}, std::array<int64_t, 3>{b, d, e}}) {
        conn.insert(conn.end(), {tri[0], flip ? tri[1] : tri[2], flip ? tri[2] : tri[1]});
        offs.push_back(int64_t(conn.size()));
      }
    }
  const size_t npts = elev.size(), ntri = offs.size();
  write_atomically(path, [&](std::FILE* f) {
    uint64_t off = 0;
    auto arr = [&](const char* type, const char* name, int comps, size_t bytes) {
      std::fprintf(f, "        <DataArray type=\"%s\" Name=\"%s\" NumberOfComponents=\"%d\" format=\"appended\" offset=\"%llu\"/>\n",
                   type, name, comps, static_cast<unsigned long long>(off));
      off += 8 + bytes;
    };
    std::fprintf(f, "<?xml version=\"1.0\"?>\n<!-- sekiryu terrain: elevation in m, x y in the scene's metres -->\n"
                    "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
                    "  <PolyData>\n    <Piece NumberOfPoints=\"%zu\" NumberOfPolys=\"%zu\">\n", npts, ntri);
    std::fprintf(f, "      <PointData Scalars=\"elevation\">\n");
    arr("Float32", "elevation", 1, elev.size() * 4);
    std::fprintf(f, "      </PointData>\n      <Points>\n");
    arr("Float64", "Points", 3, xyz.size() * 8);
    std::fprintf(f, "      </Points>\n      <Polys>\n");
    arr("Int64", "connectivity", 1, conn.size() * 8);
    arr("Int64", "offsets", 1, offs.size() * 8);
    std::fprintf(f, "      </Polys>\n    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _");
    auto blob = [&](const void* data, size_t bytes) {
      const uint64_t n = bytes;
      std::fwrite(&n, 8, 1, f);
      if (bytes) std::fwrite(data, 1, bytes, f);
    };
    blob(elev.data(), elev.size() * 4);
    blob(xyz.data(), xyz.size() * 8);
    blob(conn.data(), conn.size() * 8);
    blob(offs.data(), offs.size() * 8);
    std::fprintf(f, "\n  </AppendedData>\n</VTKFile>\n");
  });
  return ntri;
}

}  // namespace sekiryu::post
