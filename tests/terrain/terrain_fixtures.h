#pragma once
// Test inputs for libterrain: temporary folders, analytic DTMs (FauxDtm) and polygon files
// written through OGR in any driver (GeoJSON, GPKG, ESRI Shapefile), the small prepare case
// the end-to-end tests start from, and the refusal check they share.
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <map>
#include <sstream>
#include <unordered_map>
#include <stdexcept>
#include <string>
#include <vector>

#include "sekiryu/sim/particles.h"
#include "sekiryu/sim/scene.h"
#include "sekiryu/terrain/faux_dtm.h"
#include "sekiryu/terrain/polygons.h"
#include "sekiryu/terrain/prepare.h"

namespace sekiryu::terrain::test {

namespace fs = std::filesystem;

// Folders made by fresh_dir, removed when the test program exits.
inline std::vector<fs::path>& made_dirs() {
  static std::vector<fs::path> dirs;
  static const bool registered = [] {
    std::atexit([] {
      std::error_code ec;
      for (const fs::path& d : made_dirs()) fs::remove_all(d, ec);
    });
    return true;
  }();
  (void)registered;
  return dirs;
}

// Per process, so that two builds' test runs (CI runs Release and ASan) never share a folder.
inline fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("sekiryu_terrain_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  made_dirs().push_back(d);
  return d;
}

struct Feature {
  Feature(Ring r, std::map<std::string, double> n = {}, std::map<std::string, std::string> t = {})
      : ring(std::move(r)), numbers(std::move(n)), texts(std::move(t)) {}
  Ring ring;                                  // outer ring (not closed); a line's vertices for write_lines
  std::map<std::string, double> numbers;      // numeric attributes
  std::map<std::string, std::string> texts;   // string attributes
};

// Polygon (or, with lines = true, line-string) features through any OGR driver.
inline std::string write_features(const fs::path& path, const std::vector<Feature>& features, const std::string& crs,
                                  const std::string& driver, bool lines) {
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName(driver.c_str());
  if (!drv) throw std::runtime_error("no OGR driver " + driver);
  fs::remove(path);
  GDALDatasetUniquePtr ds(drv->Create(path.string().c_str(), 0, 0, 0, GDT_Unknown, nullptr));
  if (!ds) throw std::runtime_error("cannot create " + path.string());
  OGRSpatialReference srs;
  srs.SetFromUserInput(crs.c_str());
  OGRLayer* layer = ds->CreateLayer("features", &srs, lines ? wkbLineString : wkbPolygon, nullptr);
  std::vector<std::pair<std::string, OGRFieldType>> fields;
  auto add_field = [&](const std::string& name, OGRFieldType t) {
    for (const auto& f : fields)
      if (f.first == name) return;
    fields.emplace_back(name, t);
  };
  for (const Feature& f : features) {
    for (const auto& kv : f.numbers) add_field(kv.first, OFTReal);
    for (const auto& kv : f.texts) add_field(kv.first, OFTString);
  }
  for (const auto& [name, type] : fields) {
    OGRFieldDefn fd(name.c_str(), type);
    layer->CreateField(&fd);
  }
  for (const Feature& f : features) {
    OGRFeature feat(layer->GetLayerDefn());
    for (const auto& [k, v] : f.numbers) feat.SetField(k.c_str(), v);
    for (const auto& [k, v] : f.texts) feat.SetField(k.c_str(), v.c_str());
    if (lines) {
      OGRLineString ls;
      for (const auto& p : f.ring) ls.addPoint(p[0], p[1]);
      feat.SetGeometry(&ls);
    } else {
      OGRLinearRing lr;
      for (const auto& p : f.ring) lr.addPoint(p[0], p[1]);
      lr.addPoint(f.ring.front()[0], f.ring.front()[1]);
      OGRPolygon poly;
      poly.addRing(&lr);
      feat.SetGeometry(&poly);
    }
    if (layer->CreateFeature(&feat) != OGRERR_NONE) throw std::runtime_error("cannot write a feature");
  }
  return path.string();
}

inline std::string write_polygons(const fs::path& path, const std::vector<Feature>& features,
                                  const std::string& crs = "EPSG:32633", const std::string& driver = "GeoJSON") {
  return write_features(path, features, crs, driver, false);
}

inline std::string write_lines(const fs::path& path, const std::vector<Feature>& features,
                               const std::string& crs = "EPSG:32633") {
  return write_features(path, features, crs, "GeoJSON", true);
}

// A source material (HBP, Mohr-Coulomb) and an erodible bed material, in the scene format.
inline std::string write_materials(const fs::path& path) {
  std::ofstream f(path);
  f << "# test materials\n"
       "materials:\n"
       "  - name: debris\n    rho0: 1900\n    rheology: hbp\n    mu: 5\n    m: 100\n"
       "    yield: mohr_coulomb\n    phi: 30\n    cohesion: 50\n"
       "  - name: soil\n    rho0: 2000\n    rheology: hbp\n    mu: 5\n    m: 100\n"
       "    yield: mohr_coulomb\n    phi: 30\n    cohesion: 100\n    erodible: true\n"
       "    porosity: 0.4\n    water_content: 0.25\n";
  return path.string();
}

// A DTM of nx x ny 1 m pixels whose north-west corner is (x0, y0) of the spec.
inline FauxDtmSpec faux(FauxShape shape, int nx = 60, int ny = 50) {
  FauxDtmSpec s;
  s.shape = shape;
  s.nx = nx;
  s.ny = ny;
  s.cell = 1.0;
  s.z0 = 100;
  s.slope = shape == FauxShape::plane ? 0.0 : 0.3;
  s.side = shape == FauxShape::v_channel ? 0.5 : 0.0;
  return s;
}

// A convex pentagon inside the DTM, in metres relative to its north-west corner (dx east, dy south).
inline Ring pentagon(const FauxDtmSpec& s, double cx, double cy, double r) {
  Ring ring;
  for (int k = 0; k < 5; ++k) {
    const double a = 0.3 + k * 2 * 3.14159265358979 / 5;
    ring.push_back({s.x0 + cx + r * std::cos(a), s.y0 - cy + r * std::sin(a)});
  }
  return ring;
}

inline Ring rect(const FauxDtmSpec& s, double ax, double ay, double bx, double by) {
  return {{s.x0 + ax, s.y0 - ay}, {s.x0 + bx, s.y0 - ay}, {s.x0 + bx, s.y0 - by}, {s.x0 + ax, s.y0 - by}};
}

// Smallest distance between a particle of kind in `a` and one of kind in `b`, searched in the
// 5 x 5 lattice columns around each (enough for distances up to 2 dp).
template <class A, class B>
double min_distance(const ParticleSet& p, double dp, A&& in_a, B&& in_b) {
  std::unordered_map<int64_t, std::vector<size_t>> cols;
  auto key = [&](double x, double y) {
    return (int64_t(std::floor(x / dp)) << 32) ^ (int64_t(std::floor(y / dp)) & 0xffffffff);
  };
  for (size_t i = 0; i < p.size(); ++i)
    if (in_b(p.kind[i])) cols[key(p.pos[i].x, p.pos[i].y)].push_back(i);
  double best = 1e300;
  for (size_t i = 0; i < p.size(); ++i) {
    if (!in_a(p.kind[i])) continue;
    for (int a = -2; a <= 2; ++a)
      for (int b = -2; b <= 2; ++b) {
        const auto it = cols.find(key(p.pos[i].x + a * dp, p.pos[i].y + b * dp));
        if (it == cols.end()) continue;
        for (size_t j : it->second)
          if (j != i) best = std::min(best, std::sqrt(norm2(p.pos[i] - p.pos[j])));
      }
  }
  return best;
}

inline bool is_mass(uint8_t k) { return k == uint8_t(Kind::fluid) || k == uint8_t(Kind::bed); }
inline bool is_wall(uint8_t k) { return k == uint8_t(Kind::boundary_fixed) || k == uint8_t(Kind::boundary_moving); }

inline bool is_fluid(uint8_t k) { return k == uint8_t(Kind::fluid); }

// The analytic shapes the parametrised tests run on (named for gtest).
struct ShapeCase {
  const char* name;
  FauxShape shape;
};
inline std::vector<ShapeCase> all_shapes() {
  return {{"plane", FauxShape::plane}, {"tilted", FauxShape::tilted_plane}, {"channel", FauxShape::v_channel}, {"cone", FauxShape::cone}};
}
inline std::string shape_name(const ::testing::TestParamInfo<ShapeCase>& tp) { return tp.param.name; }

inline std::string slurp(const fs::path& path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// A prepare() call's inputs in their own folder.
struct PrepareCase {
  fs::path dir;
  FauxDtmSpec spec;
  PrepareOptions opt;
};

// A 24 x 16 m plane of 1 m pixels tilted at 0.2, one 4 x 4 m source 1 m deep (attribute;
// `source_texts` adds string attributes, e.g. its material), dp 0.5 m, 1 s of simulated time.
inline PrepareCase small_prepare_case(const std::string& name, const std::map<std::string, std::string>& source_texts = {}) {
  PrepareCase c;
  c.dir = fresh_dir(name);
  c.spec = faux(FauxShape::tilted_plane, 24, 16);
  c.spec.slope = 0.2;
  c.opt.dtm = write_faux_dtm(c.spec, (c.dir / "dtm.tif").string());
  c.opt.sources = {write_polygons(c.dir / "src.geojson", {{rect(c.spec, 3, 5, 7, 9), {{"depth", 1.0}}, source_texts}})};
  c.opt.dp = 0.5;
  c.opt.t_end = 1.0;
  c.opt.out = (c.dir / "out").string();
  return c;
}

// No temporary output folder (".out.tmp-<pid>") is left in `dir`.
inline void expect_no_temporary(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".out.tmp"), std::string::npos) << entry.path();
}

// prepare() raises InputError whose message holds `must_contain` (and `also`), and leaves
// neither the output folder nor a temporary one behind.
inline void expect_refused(const PrepareCase& c, const std::string& must_contain, const std::string& also = "") {
  try {
    prepare(c.opt);
    ADD_FAILURE() << "no error for " << must_contain;
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(must_contain), std::string::npos) << m;
    if (!also.empty()) {
      EXPECT_NE(m.find(also), std::string::npos) << m;
    }
    std::printf("  refused: %s\n", m.c_str());
  }
  EXPECT_FALSE(fs::exists(c.opt.out));
  expect_no_temporary(c.dir);
}

// The gully catchment (data/gully-catchment) with its HBP source, as `sekiryu prepare` takes it
// (3 terrain layers), at dp to t_end with zeta 10 and snapshots every 0.5 s, into `out`.
inline PrepareOptions gully_options(double dp, double t_end, const fs::path& out) {
  const fs::path g = fs::path(SEKIRYU_DATA_DIR) / "gully-catchment";
  PrepareOptions o;
  o.dtm = (g / "dtm.tif").string();
  o.area = (g / "area.geojson").string();
  o.sources = {(g / "source.geojson").string()};
  o.materials = (g / "materials.yaml").string();
  o.dp = dp;
  o.zeta = 10;
  o.t_end = t_end;
  o.output_every = 0.5;
  o.out = out.string();
  return o;
}

}  // namespace sekiryu::terrain::test
