// Polygons read with OGR, transformed into the DTM's CRS, checked for validity.
#include "sekiryu/terrain/polygons.h"

#include <ogr_geometry.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include "gdal_util.h"
#include "sekiryu/sim/scene.h"

namespace sekiryu::terrain {
namespace {

double ring_area(const Ring& r) {
  double a = 0;
  for (size_t k = 0, n = r.size(); k < n; ++k) {
    const auto& p = r[k];
    const auto& q = r[(k + 1) % n];
    a += p[0] * q[1] - q[0] * p[1];
  }
  return 0.5 * a;
}

Ring to_ring(const OGRLinearRing* lr) {
  Ring r;
  const int n = lr->getNumPoints();
  for (int k = 0; k < n; ++k) r.push_back({lr->getX(k), lr->getY(k)});
  if (r.size() > 1 && r.front() == r.back()) r.pop_back();
  return r;
}

// Segment intersection test (proper crossings and touching), used when GDAL lacks GEOS.
bool segments_touch(const std::array<double, 2>& a, const std::array<double, 2>& b,
                    const std::array<double, 2>& c, const std::array<double, 2>& d) {
  auto orient = [](const auto& p, const auto& q, const auto& r) {
    const double v = (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
    return (v > 0) - (v < 0);
  };
  auto on = [](const auto& p, const auto& q, const auto& r) {  // r on segment pq, given collinear
    return std::min(p[0], q[0]) <= r[0] && r[0] <= std::max(p[0], q[0]) && std::min(p[1], q[1]) <= r[1] &&
           r[1] <= std::max(p[1], q[1]);
  };
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && on(a, b, c)) || (o2 == 0 && on(a, b, d)) || (o3 == 0 && on(c, d, a)) || (o4 == 0 && on(c, d, b));
}

bool ring_self_intersects(const Ring& r) {
  const size_t n = r.size();
  if (n < 3) return true;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // adjacent edges share a vertex
      if (segments_touch(r[i], r[(i + 1) % n], r[j], r[(j + 1) % n])) return true;
    }
  return false;
}

void add_polygon(const OGRPolygon* poly, Polygon& out) {
  if (!poly || poly->IsEmpty()) return;
  out.rings.push_back(to_ring(poly->getExteriorRing()));
  double a = std::abs(ring_area(out.rings.back()));
  for (int k = 0; k < poly->getNumInteriorRings(); ++k) {
    out.rings.push_back(to_ring(poly->getInteriorRing(k)));
    a -= std::abs(ring_area(out.rings.back()));
  }
  out.area += a;
}

}  // namespace

std::string Polygon::label() const {
  std::string s = file + " feature " + std::to_string(fid);
  if (!name.empty()) s += " (" + name + ")";
  return s;
}

std::vector<std::pair<double, double>> Polygon::spans(double y) const {
  std::vector<double> xs;
  for (const Ring& r : rings)
    for (size_t k = 0, n = r.size(); k < n; ++k) {
      const auto& p = r[k];
      const auto& q = r[(k + 1) % n];
      if ((p[1] <= y) != (q[1] <= y)) xs.push_back(p[0] + (y - p[1]) * (q[0] - p[0]) / (q[1] - p[1]));
    }
  std::sort(xs.begin(), xs.end());
  std::vector<std::pair<double, double>> out;
  for (size_t k = 0; k + 1 < xs.size(); k += 2) out.emplace_back(xs[k], xs[k + 1]);
  return out;
}

bool Polygon::contains(double x, double y) const {
  for (const auto& [a, b] : spans(y))
    if (x >= a && x < b) return true;
  return false;
}

std::vector<Polygon> read_polygons(const std::string& path, const std::string& target_crs_wkt) {
  detail::register_gdal();
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such polygon file");
  detail::QuietGdal quiet;
  GDALDatasetUniquePtr ds(GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_VERBOSE_ERROR));
  if (!ds) throw InputError(path + ": not a vector file OGR can read (" + detail::QuietGdal::last_error() + ")");
  if (ds->GetLayerCount() < 1) throw InputError(path + ": holds no layer");
  OGRLayer* layer = ds->GetLayer(0);
  std::unique_ptr<OGRCoordinateTransformation> ct;
  OGRSpatialReference target;
  target.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  if (!target_crs_wkt.empty()) target.SetFromUserInput(target_crs_wkt.c_str());
  if (const OGRSpatialReference* src = layer->GetSpatialRef(); src && !target_crs_wkt.empty() && !src->IsSame(&target)) {
    OGRSpatialReference s2 = *src;
    s2.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    ct.reset(OGRCreateCoordinateTransformation(&s2, &target));
    if (!ct) throw InputError(path + ": cannot transform its CRS into the DTM's (" + detail::QuietGdal::last_error() + ")");
  }
  std::vector<Polygon> out;
  layer->ResetReading();
  OGRFeatureDefn* defn = layer->GetLayerDefn();
  for (auto& feat : *layer) {
    Polygon p;
    p.file = path;
    p.fid = long(feat->GetFID());
    for (int f = 0; f < defn->GetFieldCount(); ++f) {
      if (!feat->IsFieldSetAndNotNull(f)) continue;
      const OGRFieldDefn* fd = defn->GetFieldDefn(f);
      std::string key = fd->GetNameRef();
      std::transform(key.begin(), key.end(), key.begin(), [](unsigned char c) { return char(std::tolower(c)); });
      const OGRFieldType t = fd->GetType();
      if (t == OFTReal || t == OFTInteger || t == OFTInteger64) p.numbers[key] = feat->GetFieldAsDouble(f);
      else if (key == "name") p.name = feat->GetFieldAsString(f);
    }
    OGRGeometry* g = feat->GetGeometryRef();
    if (!g || g->IsEmpty()) throw InputError(p.label() + ": has no geometry");
    std::unique_ptr<OGRGeometry> geom(g->clone());
    if (ct && layer->GetSpatialRef()->IsGeographic()) {
      OGREnvelope env;
      geom->getEnvelope(&env);
      if (env.MinX < -180 || env.MaxX > 180 || env.MinY < -90 || env.MaxY > 90)
        throw InputError(p.label() + ": the layer says its CRS is geographic (degrees; GeoJSON without a \"crs\" member "
                         "means WGS 84) but the coordinates are not degrees; declare the projected CRS, e.g. "
                         "ogr2ogr -a_srs EPSG:<code> fixed.gpkg " + path);
    }
    if (ct && geom->transform(ct.get()) != OGRERR_NONE)
      throw InputError(p.label() + ": cannot be transformed into the DTM's CRS (" + detail::QuietGdal::last_error() + ")");
    const OGRwkbGeometryType type = wkbFlatten(geom->getGeometryType());
    if (type == wkbPolygon) {
      add_polygon(geom->toPolygon(), p);
    } else if (type == wkbMultiPolygon) {
      for (const OGRPolygon* part : *geom->toMultiPolygon()) add_polygon(part, p);
    } else {
      throw InputError(p.label() + ": is a " + OGRGeometryTypeToName(type) + "; a polygon is needed");
    }
    bool valid = true;
    if (OGRGeometryFactory::haveGEOS()) {
      valid = geom->IsValid();
    } else {
      for (const Ring& r : p.rings) valid = valid && !ring_self_intersects(r);
    }
    if (!valid)
      throw InputError(p.label() + ": is not a valid polygon (self-intersecting or otherwise invalid); fix it, e.g. "
                       "ogr2ogr -makevalid fixed.gpkg " + path + ", or QGIS 'Fix geometries'");
    if (!(p.area > 0)) throw InputError(p.label() + ": has zero area");
    p.bounds = Bounds2{1e300, 1e300, -1e300, -1e300};
    for (const Ring& r : p.rings)
      for (const auto& v : r) {
        p.bounds.xmin = std::min(p.bounds.xmin, v[0]); p.bounds.xmax = std::max(p.bounds.xmax, v[0]);
        p.bounds.ymin = std::min(p.bounds.ymin, v[1]); p.bounds.ymax = std::max(p.bounds.ymax, v[1]);
      }
    out.push_back(std::move(p));
  }
  if (out.empty()) throw InputError(path + ": holds no polygon");
  return out;
}

}  // namespace sekiryu::terrain
