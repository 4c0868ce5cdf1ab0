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

namespace {

// The attributes and the geometry (in the target CRS) of one feature.
struct RawFeature {
  long fid = -1;
  std::string name;
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> texts;
  std::unique_ptr<OGRGeometry> geom;
};

// Opens the first layer of `path` and hands every feature, transformed into the target CRS,
// to `f`. One place for the CRS rules of docs/terrain.md (RFC 7946 degrees, reprojection).
template <class F>
void for_each_feature(const std::string& path, const std::string& target_crs_wkt, F&& f) {
  detail::register_gdal();
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such vector file");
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
  layer->ResetReading();
  OGRFeatureDefn* defn = layer->GetLayerDefn();
  for (auto& feat : *layer) {
    RawFeature r;
    r.fid = long(feat->GetFID());
    for (int k = 0; k < defn->GetFieldCount(); ++k) {
      if (!feat->IsFieldSetAndNotNull(k)) continue;
      const OGRFieldDefn* fd = defn->GetFieldDefn(k);
      std::string key = fd->GetNameRef();
      std::transform(key.begin(), key.end(), key.begin(), [](unsigned char c) { return char(std::tolower(c)); });
      const OGRFieldType t = fd->GetType();
      if (t == OFTReal || t == OFTInteger || t == OFTInteger64) r.numbers[key] = feat->GetFieldAsDouble(k);
      else if (t == OFTString) r.texts[key] = feat->GetFieldAsString(k);
    }
    if (const auto it = r.texts.find("name"); it != r.texts.end()) r.name = it->second;
    const std::string label = path + " feature " + std::to_string(r.fid) + (r.name.empty() ? "" : " (" + r.name + ")");
    OGRGeometry* g = feat->GetGeometryRef();
    if (!g || g->IsEmpty()) throw InputError(label + ": has no geometry");
    r.geom.reset(g->clone());
    if (ct && layer->GetSpatialRef()->IsGeographic()) {
      OGREnvelope env;
      r.geom->getEnvelope(&env);
      if (env.MinX < -180 || env.MaxX > 180 || env.MinY < -90 || env.MaxY > 90)
        throw InputError(label + ": the layer says its CRS is geographic (degrees; GeoJSON without a \"crs\" member "
                         "means WGS 84) but the coordinates are not degrees; declare the projected CRS, e.g. "
                         "ogr2ogr -a_srs EPSG:<code> fixed.gpkg " + path);
    }
    if (ct && r.geom->transform(ct.get()) != OGRERR_NONE)
      throw InputError(label + ": cannot be transformed into the DTM's CRS (" + detail::QuietGdal::last_error() + ")");
    f(r, label);
  }
}

Bounds2 bounds_of(const std::vector<Ring>& rings) {
  Bounds2 b{1e300, 1e300, -1e300, -1e300};
  for (const Ring& r : rings)
    for (const auto& v : r) {
      b.xmin = std::min(b.xmin, v[0]); b.xmax = std::max(b.xmax, v[0]);
      b.ymin = std::min(b.ymin, v[1]); b.ymax = std::max(b.ymax, v[1]);
    }
  return b;
}

}  // namespace

std::vector<Polygon> read_polygons(const std::string& path, const std::string& target_crs_wkt) {
  std::vector<Polygon> out;
  for_each_feature(path, target_crs_wkt, [&](RawFeature& r, const std::string& label) {
    Polygon p;
    p.file = path;
    p.fid = r.fid;
    p.name = r.name;
    p.numbers = std::move(r.numbers);
    p.texts = std::move(r.texts);
    const OGRwkbGeometryType type = wkbFlatten(r.geom->getGeometryType());
    if (type == wkbPolygon) {
      add_polygon(r.geom->toPolygon(), p);
    } else if (type == wkbMultiPolygon) {
      for (const OGRPolygon* part : *r.geom->toMultiPolygon()) add_polygon(part, p);
    } else {
      throw InputError(label + ": is a " + OGRGeometryTypeToName(type) + "; a polygon is needed");
    }
    bool valid = true;
    if (OGRGeometryFactory::haveGEOS()) {
      valid = r.geom->IsValid();
    } else {
      for (const Ring& ring : p.rings) valid = valid && !ring_self_intersects(ring);
    }
    if (!valid)
      throw InputError(label + ": is not a valid polygon (self-intersecting or otherwise invalid); fix it, e.g. "
                       "ogr2ogr -makevalid fixed.gpkg " + path + ", or QGIS 'Fix geometries'");
    if (!(p.area > 0)) throw InputError(label + ": has zero area");
    p.bounds = bounds_of(p.rings);
    out.push_back(std::move(p));
  });
  if (out.empty()) throw InputError(path + ": holds no polygon");
  return out;
}

std::string Polyline::label() const {
  std::string s = file + " feature " + std::to_string(fid);
  if (!name.empty()) s += " (" + name + ")";
  return s;
}

double Polyline::distance(double x, double y) const {
  double best = 1e300;
  for (const Ring& r : parts)
    for (size_t k = 0; k + 1 < r.size(); ++k) {
      const double ax = r[k][0], ay = r[k][1], bx = r[k + 1][0] - ax, by = r[k + 1][1] - ay;
      const double l2 = bx * bx + by * by;
      const double t = l2 > 0 ? std::clamp(((x - ax) * bx + (y - ay) * by) / l2, 0.0, 1.0) : 0.0;
      best = std::min(best, std::hypot(x - ax - t * bx, y - ay - t * by));
    }
  return best;
}

double Polyline::length() const {
  double l = 0;
  for (const Ring& r : parts)
    for (size_t k = 0; k + 1 < r.size(); ++k) l += std::hypot(r[k + 1][0] - r[k][0], r[k + 1][1] - r[k][1]);
  return l;
}

std::vector<Polyline> read_polylines(const std::string& path, const std::string& target_crs_wkt) {
  std::vector<Polyline> out;
  for_each_feature(path, target_crs_wkt, [&](RawFeature& r, const std::string& label) {
    Polyline p;
    p.file = path;
    p.fid = r.fid;
    p.name = r.name;
    p.numbers = std::move(r.numbers);
    p.texts = std::move(r.texts);
    auto add = [&](const OGRLineString* ls) {
      Ring part;
      for (int k = 0; k < ls->getNumPoints(); ++k) part.push_back({ls->getX(k), ls->getY(k)});
      if (part.size() >= 2) p.parts.push_back(std::move(part));
    };
    const OGRwkbGeometryType type = wkbFlatten(r.geom->getGeometryType());
    if (type == wkbLineString) add(r.geom->toLineString());
    else if (type == wkbMultiLineString)
      for (const OGRLineString* part : *r.geom->toMultiLineString()) add(part);
    else
      throw InputError(label + ": is a " + OGRGeometryTypeToName(type) + "; a line (the dam's axis) is needed");
    if (p.parts.empty() || !(p.length() > 0)) throw InputError(label + ": has zero length");
    p.bounds = bounds_of(p.parts);
    out.push_back(std::move(p));
  });
  if (out.empty()) throw InputError(path + ": holds no line");
  return out;
}

std::string Point::label() const {
  std::string s = file + " feature " + std::to_string(fid);
  if (!name.empty()) s += " (" + name + ")";
  return s;
}

std::vector<Point> read_points(const std::string& path, const std::string& target_crs_wkt) {
  std::vector<Point> out;
  for_each_feature(path, target_crs_wkt, [&](RawFeature& r, const std::string& label) {
    if (wkbFlatten(r.geom->getGeometryType()) != wkbPoint)
      throw InputError(label + ": is a " + OGRGeometryTypeToName(wkbFlatten(r.geom->getGeometryType())) +
                       "; a point (the boulder's position) is needed");
    Point p;
    p.file = path;
    p.fid = r.fid;
    p.name = r.name;
    p.x = r.geom->toPoint()->getX();
    p.y = r.geom->toPoint()->getY();
    p.numbers = std::move(r.numbers);
    p.texts = std::move(r.texts);
    out.push_back(std::move(p));
  });
  if (out.empty()) throw InputError(path + ": holds no point");
  return out;
}

}  // namespace sekiryu::terrain
