// Boulders from closed meshes: OBJ/STL reading, mass properties against the cube's and the
// tetrahedron's formulas, placement resting on the terrain, no overlaps, and the refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sekiryu/sim/engine.h"
#include "sekiryu/sim/scene.h"
#include "sekiryu/terrain/mesh.h"
#include "sekiryu/terrain/prepare.h"
#include "terrain_fixtures.h"

namespace sekiryu::terrain {
namespace {
using namespace test;

// A cube of side a centred on the origin, faces as quads (fanned into triangles by the reader).
std::string write_cube_obj(const fs::path& p, double a, bool open = false) {
  std::ofstream f(p);
  const double h = a / 2;
  for (int k = 0; k < 8; ++k) f << "v " << (k & 1 ? h : -h) << " " << (k & 2 ? h : -h) << " " << (k & 4 ? h : -h) << "\n";
  // outward quads (1-based)
  f << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\n";
  if (!open) f << "f 2 4 8 6\n";
  return p.string();
}

// The tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1) as ASCII STL, written inward (the reader
// turns it outward).
std::string write_tetra_stl(const fs::path& p) {
  std::ofstream f(p);
  const double v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int t[4][3] = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};  // inward
  f << "solid t\n";
  for (const auto& tri : t) {
    f << " facet normal 0 0 0\n  outer loop\n";
    for (int k : tri) f << "   vertex " << v[k][0] << " " << v[k][1] << " " << v[k][2] << "\n";
    f << "  endloop\n endfacet\n";
  }
  f << "endsolid t\n";
  return p.string();
}

TEST(Mesh, MassPropertiesOfACubeAndATetrahedron) {
  const auto dir = fresh_dir("mesh_props");
  const TriMesh cube = read_mesh(write_cube_obj(dir / "cube.obj", 2.0));
  EXPECT_NEAR(cube.volume(), 8.0, 1e-12);
  const auto I = cube.inertia();  // a^5 / 6 for unit density: m a^2 / 6
  EXPECT_NEAR(I[0], 8.0 * 4 / 6, 1e-12);
  EXPECT_NEAR(I[4], 8.0 * 4 / 6, 1e-12);
  EXPECT_NEAR(I[1], 0.0, 1e-12);
  EXPECT_TRUE(cube.contains({0.9, -0.9, 0.9}));
  EXPECT_FALSE(cube.contains({1.1, 0, 0}));
  const TriMesh tet = read_mesh(write_tetra_stl(dir / "t.stl"));
  EXPECT_NEAR(tet.volume(), 1.0 / 6, 1e-12);
  const V3 g = tet.centroid();
  EXPECT_NEAR(g[0], 0.25, 1e-12);
  // Unit tetrahedron: int x^2 dV = 1/60, int x y dV = 1/120; about the centroid (1/4)^3:
  // Ixx = 2 (1/60 - V/16) = 1/80, Ixy = -(1/120 - V/16) = 1/480.
  EXPECT_NEAR(tet.inertia()[0], 1.0 / 80, 1e-12);
  EXPECT_NEAR(tet.inertia()[1], 1.0 / 480, 1e-12);
  // Rotation keeps volume and the trace of the inertia.
  const TriMesh r = placed(cube, 1.0, 30, 20, 10, {5, 6, 7});
  EXPECT_NEAR(r.volume(), 8.0, 1e-9);
  const auto Ir = r.inertia();
  EXPECT_NEAR(Ir[0] + Ir[4] + Ir[8], 3 * 8.0 * 4 / 6, 1e-9);
  EXPECT_NEAR(r.centroid()[2], 7.0, 1e-12);
}

// A box a x b x c centred on (cx, cy, cz) as PLY: ASCII with quads (and extra vertex properties
// and an edge element the reader must read past), or binary (triangles, little- or big-endian).
// `drop_face` leaves the last face out (an open box); `cut` drops that many bytes off the end.
enum class Ply { ascii, binary_le, binary_be };
std::string write_box_ply(const fs::path& p, Ply fmt, double a, double b, double c, bool drop_face = false, size_t cut = 0,
                          V3 at = {0, 0, 0}) {
  std::vector<V3> v;
  for (int k = 0; k < 8; ++k)
    v.push_back({at[0] + (k & 1 ? a : -a) / 2, at[1] + (k & 2 ? b : -b) / 2, at[2] + (k & 4 ? c : -c) / 2});
  std::vector<std::vector<int>> quads = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::vector<std::vector<int>> faces;
  if (fmt == Ply::ascii) {
    faces = quads;
  } else {
    for (const auto& q : quads) {
      faces.push_back({q[0], q[1], q[2]});
      faces.push_back({q[0], q[2], q[3]});
    }
  }
  if (drop_face) faces.pop_back();
  std::ostringstream o;
  o << "ply\nformat " << (fmt == Ply::ascii ? "ascii" : fmt == Ply::binary_le ? "binary_little_endian" : "binary_big_endian")
    << " 1.0\ncomment a test box\n";
  if (fmt == Ply::ascii) {
    o << "element vertex 8\nproperty double x\nproperty double y\nproperty double z\nproperty float nx\nproperty uchar red\n"
         "element face " << faces.size() << "\nproperty list uchar int vertex_indices\nelement edge 1\nproperty int vertex1\n"
         "property int vertex2\nend_header\n";
    o.precision(17);
    for (const V3& q : v) o << q[0] << " " << q[1] << " " << q[2] << " 0.5 255\n";
    for (const auto& f : faces) {
      o << f.size();
      for (int i : f) o << " " << i;
      o << "\n";
    }
    o << "0 1\n";
  } else {
    o << "element vertex 8\nproperty float x\nproperty float y\nproperty float z\nelement face " << faces.size()
      << "\nproperty list uchar uint vertex_indices\nend_header\n";
    const bool swap = (fmt == Ply::binary_be) == (std::endian::native == std::endian::little);
    auto put = [&](const void* data, size_t n) {
      char c4[8];
      std::memcpy(c4, data, n);
      if (swap) std::reverse(c4, c4 + n);
      o.write(c4, std::streamsize(n));
    };
    for (const V3& q : v)
      for (double x : q) {
        const float f = float(x);
        put(&f, 4);
      }
    for (const auto& f : faces) {
      const uint8_t n = uint8_t(f.size());
      put(&n, 1);
      for (int i : f) {
        const uint32_t u = uint32_t(i);
        put(&u, 4);
      }
    }
  }
  std::string bytes = o.str();
  bytes.resize(bytes.size() - std::min(cut, bytes.size()));
  std::ofstream(p, std::ios::binary) << bytes;
  return p.string();
}

TEST(Mesh, PlyBoxesAsciiAndBinaryHaveTheBoxInertia) {
  const auto dir = fresh_dir("mesh_ply");
  // A 2 x 1 x 0.5 box: V = 1, Ixx = m (b^2 + c^2) / 12, ... (density 1).
  const double a = 2, b = 1, c = 0.5, m = a * b * c;
  for (Ply fmt : {Ply::ascii, Ply::binary_le, Ply::binary_be}) {
    const TriMesh box = read_mesh(write_box_ply(dir / "box.ply", fmt, a, b, c, false, 0, {10.5, -3.25, 7}));
    EXPECT_EQ(box.f.size(), 12u);
    EXPECT_NEAR(box.volume(), m, 1e-12);
    const V3 g = box.centroid();
    EXPECT_NEAR(g[0], 10.5, 1e-12);
    EXPECT_NEAR(g[1], -3.25, 1e-12);
    EXPECT_NEAR(g[2], 7, 1e-12);
    const auto I = box.inertia();
    EXPECT_NEAR(I[0], m * (b * b + c * c) / 12, 1e-12);
    EXPECT_NEAR(I[4], m * (a * a + c * c) / 12, 1e-12);
    EXPECT_NEAR(I[8], m * (a * a + b * b) / 12, 1e-12);
    EXPECT_NEAR(I[1], 0.0, 1e-12);
    EXPECT_NEAR(I[5], 0.0, 1e-12);
  }
}

TEST(Mesh, OpenTruncatedAndMalformedPlyAreRefused) {
  const auto dir = fresh_dir("mesh_ply_bad");
  auto refused = [&](const std::string& path, const std::string& what) {
    try {
      read_mesh(path);
      ADD_FAILURE() << path << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refused(write_box_ply(dir / "open.ply", Ply::ascii, 1, 1, 1, true), "open.ply: the mesh is open: 4 edges");
  refused(write_box_ply(dir / "open_bin.ply", Ply::binary_le, 1, 1, 1, true), "open_bin.ply: the mesh is open: 3 edges");
  // Binary cut inside the last face, and cut inside the vertices (the face count is then a lie).
  refused(write_box_ply(dir / "cut.ply", Ply::binary_le, 1, 1, 1, false, 3), "cut.ply: the PLY file is truncated");
  refused(write_box_ply(dir / "cut2.ply", Ply::binary_le, 1, 1, 1, false, 12 * 13 + 40), "cut2.ply: the PLY file is truncated");
  refused(write_box_ply(dir / "cut_ascii.ply", Ply::ascii, 1, 1, 1, false, 12), "cut_ascii.ply: the PLY file is truncated");
  std::ofstream(dir / "head.ply") << "ply\nformat ascii 1.0\nelement vertex 3\n";
  refused((dir / "head.ply").string(), "head.ply: the PLY header has no end_header line");
  std::ofstream(dir / "cloud.ply") << "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                                      "property float z\nend_header\n0 0 0\n";
  refused((dir / "cloud.ply").string(), "cloud.ply: the PLY file has no face element");
  std::ofstream(dir / "idx.ply") << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                    "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n";
  refused((dir / "idx.ply").string(), "idx.ply: PLY face 0 refers to vertex 7 of 3");
  std::ofstream(dir / "huge.ply") << "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                                     "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                     "end_header\n";
  refused((dir / "huge.ply").string(), "huge.ply: the PLY file is truncated: element vertex declares 4000000000 items");
}

TEST(Mesh, OpenAndUnknownMeshesAreRefused) {
  const auto dir = fresh_dir("mesh_bad");
  try {
    read_mesh(write_cube_obj(dir / "open.obj", 1.0, true));
    ADD_FAILURE() << "open mesh accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("open.obj: the mesh is open: 4 edges"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "b.off") << "OFF\n";
  EXPECT_THROW(read_mesh((dir / "b.off").string()), InputError);
  EXPECT_THROW(read_mesh((dir / "none.obj").string()), InputError);
}

using Inputs = PrepareCase;

// small_prepare_case with a 2 m cube mesh beside it, at dp 0.25 m.
Inputs boulder_case(const std::string& name) {
  Inputs in = small_prepare_case(name);
  write_cube_obj(in.dir / "cube.obj", 2.0);
  in.opt.dp = 0.25;
  return in;
}

std::string write_points(const fs::path& path, const std::vector<std::pair<std::array<double, 2>, std::map<std::string, double>>>& pts,
                         const std::string& mesh_file = "cube.obj") {
  GDALAllRegister();
  fs::remove(path);
  GDALDatasetUniquePtr ds(GetGDALDriverManager()->GetDriverByName("GeoJSON")->Create(path.string().c_str(), 0, 0, 0, GDT_Unknown, nullptr));
  OGRSpatialReference srs;
  srs.SetFromUserInput("EPSG:32633");
  OGRLayer* layer = ds->CreateLayer("boulders", &srs, wkbPoint, nullptr);
  OGRFieldDefn mesh("mesh", OFTString);
  layer->CreateField(&mesh);
  for (const char* n : {"scale", "yaw", "density"}) {
    OGRFieldDefn fd(n, OFTReal);
    layer->CreateField(&fd);
  }
  for (const auto& [xy, num] : pts) {
    OGRFeature f(layer->GetLayerDefn());
    f.SetField("mesh", mesh_file.c_str());
    for (const auto& [k, v] : num) f.SetField(k.c_str(), v);
    OGRPoint p(xy[0], xy[1]);
    f.SetGeometry(&p);
    if (layer->CreateFeature(&f) != OGRERR_NONE) throw std::runtime_error("cannot write a point");
  }
  return path.string();
}

TEST(Boulders, RestOnTheTerrainWithTheirMassAndNoOverlap) {
  Inputs in = boulder_case("boulders_ok");
  const auto& s = in.spec;
  // Two 2 m cubes, one turned by 45 degrees, 5 m apart, downhill of the source.
  in.opt.boulders = {write_points(in.dir / "b.geojson", {{{s.x0 + 12, s.y0 - 7}, {}}, {{s.x0 + 18, s.y0 - 7}, {{"yaw", 45.0}, {"density", 2000.0}}}})};
  const PrepareResult r = prepare(in.opt);
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(r.summary_file));
  ASSERT_EQ(j["boulders"].size(), 2u);
  for (int b = 0; b < 2; ++b) {
    const auto& e = j["boulders"][b];
    EXPECT_NEAR(e["mesh_volume_m3"].get<double>(), 8.0, 1e-9);
    // Lattice sampling of a 2 m cube at 0.25 m: 8 x 8 x 8 points when aligned.
    EXPECT_LT(std::abs(e["particle_volume_m3"].get<double>() / 8.0 - 1), 0.15);
    const double rho = b == 0 ? 2650 : 2000;
    EXPECT_NEAR(e["mass_kg"].get<double>(), rho * 8, 1e-6);
    EXPECT_NEAR(e["inertia_kg_m2"][0].get<double>(), rho * 8 * 4 / 6, 1e-6);
  }
  EXPECT_EQ(j["boulders"][0]["particles"], 8 * 8 * 8);
  EXPECT_EQ(j["counts"]["boulders"], j["boulders"][0]["particles"].get<int>() + j["boulders"][1]["particles"].get<int>());
  // Resting: the lowest vertex dp/2 above the ground under it (the downhill edge of the cube
  // on the plane falling towards +x: ground at x = 13 is the lowest, 0.2 lower than at 12).
  const double ground_low = faux_elevation(s, s.x0 + 13, 0), ground_high = faux_elevation(s, s.x0 + 11, 0);
  EXPECT_NEAR(j["boulders"][0]["centre_m"][2].get<double>(), std::max(ground_low, ground_high) + 0.125 + 1.0, 1e-4);
  const ParticleSet p = build_particles(load_scene(r.scene_file));
  EXPECT_GE(min_distance(p, in.opt.dp, is_mass, is_wall), 0.5 * in.opt.dp);
  // Boulder particles keep dp to the terrain and to each other (ids from first_id).
  const size_t first = j["boulders"][0]["first_id"];
  const size_t n = j["counts"]["boulders"];
  auto in_boulder = [&](size_t i) { return i >= first && i < first + n; };
  double closest = 1e300;
  for (size_t a = first; a < first + n; ++a)
    for (size_t b = 0; b < p.size(); ++b)
      if (b != a && !in_boulder(b) && std::abs(p.pos[b].x - p.pos[a].x) < 0.6 && std::abs(p.pos[b].y - p.pos[a].y) < 0.6)
        closest = std::min(closest, std::sqrt(norm2(p.pos[a] - p.pos[b])));
  EXPECT_GE(closest, 0.5 * in.opt.dp);
  std::printf("[ boulders ] %d + %d particles, closest other particle %.3f dp\n", j["boulders"][0]["particles"].get<int>(),
              j["boulders"][1]["particles"].get<int>(), closest / in.opt.dp);
}

TEST(Boulders, PlyMeshPreparesLikeTheObjCube) {
  Inputs in = boulder_case("boulders_ply");
  write_box_ply(in.dir / "cube.ply", Ply::binary_le, 2, 2, 2);
  in.opt.boulders = {write_points(in.dir / "b.geojson", {{{in.spec.x0 + 12, in.spec.y0 - 7}, {}}}, "cube.ply")};
  const PrepareResult r = prepare(in.opt);
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(r.summary_file));
  ASSERT_EQ(j["boulders"].size(), 1u);
  EXPECT_EQ(j["boulders"][0]["particles"], 8 * 8 * 8);
  EXPECT_NEAR(j["boulders"][0]["mass_kg"].get<double>(), 2650 * 8, 1e-6);
  EXPECT_NE(j["boulders"][0]["mesh"].get<std::string>().find("cube.ply"), std::string::npos);
}

TEST(Boulders, OverlapsOpenMeshesAndSourcesAreRefused) {
  {
    Inputs in = boulder_case("boulders_overlap");
    in.opt.boulders = {write_points(in.dir / "b.geojson", {{{in.spec.x0 + 12, in.spec.y0 - 7}, {}}, {{in.spec.x0 + 13, in.spec.y0 - 7}, {}}})};
    try {
      prepare(in.opt);
      ADD_FAILURE();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("b.geojson feature 1: the boulder overlaps"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("b.geojson feature 0"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(in.opt.out));
  }
  {
    Inputs in = boulder_case("boulders_on_source");
    in.opt.boulders = {write_points(in.dir / "b.geojson", {{{in.spec.x0 + 5, in.spec.y0 - 7}, {}}})};
    EXPECT_THROW(prepare(in.opt), InputError);
    EXPECT_FALSE(fs::exists(in.opt.out));
  }
  {
    Inputs in = boulder_case("boulders_open");
    write_cube_obj(in.dir / "cube.obj", 2.0, true);
    in.opt.boulders = {write_points(in.dir / "b.geojson", {{{in.spec.x0 + 12, in.spec.y0 - 7}, {}}})};
    EXPECT_THROW(prepare(in.opt), InputError);
    EXPECT_FALSE(fs::exists(in.opt.out));
  }
}

}  // namespace
}  // namespace sekiryu::terrain
