#pragma once
// Test inputs for libterrain: temporary folders, analytic DTMs (FauxDtm) and polygon files
// written through OGR in any driver (GeoJSON, GPKG, ESRI Shapefile).
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "sekiryu/terrain/faux_dtm.h"
#include "sekiryu/terrain/polygons.h"

namespace sekiryu::terrain::test {

namespace fs = std::filesystem;

inline fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("sekiryu_terrain_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

struct Feature {
  Ring ring;                                  // outer ring (not closed)
  std::map<std::string, double> numbers;      // numeric attributes
};

inline std::string write_polygons(const fs::path& path, const std::vector<Feature>& features,
                                  const std::string& crs = "EPSG:32633", const std::string& driver = "GeoJSON") {
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName(driver.c_str());
  if (!drv) throw std::runtime_error("no OGR driver " + driver);
  fs::remove(path);
  GDALDatasetUniquePtr ds(drv->Create(path.string().c_str(), 0, 0, 0, GDT_Unknown, nullptr));
  if (!ds) throw std::runtime_error("cannot create " + path.string());
  OGRSpatialReference srs;
  srs.SetFromUserInput(crs.c_str());
  OGRLayer* layer = ds->CreateLayer("polygons", &srs, wkbPolygon, nullptr);
  std::vector<std::string> fields;
  for (const Feature& f : features)
    for (const auto& kv : f.numbers)
      if (std::find(fields.begin(), fields.end(), kv.first) == fields.end()) fields.push_back(kv.first);
  for (const std::string& name : fields) {
    OGRFieldDefn fd(name.c_str(), OFTReal);
    layer->CreateField(&fd);
  }
  for (const Feature& f : features) {
    OGRFeature feat(layer->GetLayerDefn());
    for (const auto& [k, v] : f.numbers) feat.SetField(k.c_str(), v);
    OGRLinearRing lr;
    for (const auto& p : f.ring) lr.addPoint(p[0], p[1]);
    lr.addPoint(f.ring.front()[0], f.ring.front()[1]);
    OGRPolygon poly;
    poly.addRing(&lr);
    feat.SetGeometry(&poly);
    if (layer->CreateFeature(&feat) != OGRERR_NONE) throw std::runtime_error("cannot write a feature");
  }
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

}  // namespace sekiryu::terrain::test
