// The generated demo catchment: the DTM and its polygons, written so that the files in
// data/demo-catchment can be regenerated and checked (tests/terrain/test_demo.cpp).
#include "sekiryu/terrain/demo.h"

#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "gdal_util.h"
#include "sekiryu/sim/scene.h"
#include "text_util.h"

namespace sekiryu::terrain {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Drop below the top along the thalweg: the integral of tan(angle), the angle falling
// linearly (rate k) from steep to fan over the transition, where it is -ln(cos angle) / k.
double drop(const DemoCatchment& d, double u) {
  const double a0 = d.steep_deg * kPi / 180, a1 = d.fan_deg * kPi / 180;
  const double k = (a1 - a0) / (d.transition_end - d.transition_start);
  double z = std::min(u, d.transition_start) * std::tan(a0);
  if (u > d.transition_start) {
    const double a = a0 + k * (std::min(u, d.transition_end) - d.transition_start);
    z += (std::log(std::cos(a0)) - std::log(std::cos(a))) / k;
  }
  if (u > d.transition_end) z += (u - d.transition_end) * std::tan(a1);
  return z;
}

struct Geo {
  std::string name;
  std::vector<std::array<double, 2>> pts;  // local (u, v)
  std::string props;                        // JSON members
};

std::string geojson(const DemoCatchment& d, const std::vector<Geo>& features, bool line) {
  std::ostringstream s;
  s.precision(12);
  s << "{\n\"type\": \"FeatureCollection\",\n"
    << "\"crs\": { \"type\": \"name\", \"properties\": { \"name\": \"urn:ogc:def:crs:EPSG::32632\" } },\n"
    << "\"features\": [\n";
  for (size_t f = 0; f < features.size(); ++f) {
    const Geo& g = features[f];
    s << "{ \"type\": \"Feature\", \"properties\": { \"name\": \"" << g.name << "\"" << (g.props.empty() ? "" : ", ")
      << g.props << " }, \"geometry\": { \"type\": \"" << (line ? "LineString" : "Polygon") << "\", \"coordinates\": "
      << (line ? "[ " : "[ [ ");
    auto pt = [&](const std::array<double, 2>& p) { s << "[ " << d.x0 + p[0] << ", " << d.y0 - p[1] << " ]"; };
    for (size_t k = 0; k < g.pts.size(); ++k) {
      if (k) s << ", ";
      pt(g.pts[k]);
    }
    if (!line) {
      s << ", ";
      pt(g.pts.front());
    }
    s << (line ? " ]" : " ] ]") << " } }" << (f + 1 < features.size() ? "," : "") << "\n";
  }
  s << "]\n}\n";
  return s.str();
}

std::vector<std::array<double, 2>> box(double u0, double v0, double u1, double v1) {
  return {{u0, v0}, {u1, v0}, {u1, v1}, {u0, v1}};
}

}  // namespace

double DemoCatchment::elevation(double u, double v) const {
  const double off = std::max(0.0, std::abs(v - thalweg_v) - 0.5 * bottom_width);
  double fade = 1;
  if (u > banks_fade_start) fade = std::max(0.0, 1 - (u - banks_fade_start) / (banks_fade_end - banks_fade_start));
  // On the fan a gentle convexity (0.5% per metre off the axis) spreads the flow.
  const double fan = (1 - fade) * 0.005 * std::abs(v - thalweg_v);
  // The foot of the fan meets the opposite valley side, a parabola steepening to 60 degrees
  // (22 m high), which keeps the flow on the terrain (the solver has no outflow yet).
  const double rise = u > counter_slope_start ? 0.5 * counter_slope_end_tan * (u - counter_slope_start) *
                                                    (u - counter_slope_start) / (length - counter_slope_start)
                                              : 0.0;
  // Valley sides: where the channel's banks have faded the fan is held between slopes that
  // steepen to 60 degrees at the computation area's edge (27 m off the axis), 8.7 m high.
  const double side_off = std::max(0.0, std::abs(v - thalweg_v) - 17.0);
  const double sides = (1 - fade) * 0.5 * counter_slope_end_tan * side_off * side_off / 10.0;
  return z_top - drop(*this, u) + fade * bank_slope * off - fan + rise + sides;
}

void write_demo_catchment(const DemoCatchment& d, const std::string& dir) {
  detail::register_gdal();
  detail::QuietGdal quiet;
  std::filesystem::create_directories(dir);
  const std::string tif = (std::filesystem::path(dir) / "dtm.tif").string();
  const int nx = int(std::lround(d.length / d.cell)), ny = int(std::lround(d.width / d.cell));
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (!drv) throw InputError("GDAL has no GTiff driver");
  char** opts = nullptr;
  opts = CSLSetNameValue(opts, "COMPRESS", "DEFLATE");
  opts = CSLSetNameValue(opts, "PREDICTOR", "3");
  GDALDatasetUniquePtr ds(drv->Create(tif.c_str(), nx, ny, 1, GDT_Float32, opts));
  CSLDestroy(opts);
  if (!ds) throw InputError(tif + ": cannot create GeoTIFF (" + detail::QuietGdal::last_error() + ")");
  double gt[6] = {d.x0, d.cell, 0, d.y0, 0, -d.cell};
  ds->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.importFromEPSG(32632);
  ds->SetSpatialRef(&srs);
  std::vector<float> z(size_t(nx) * size_t(ny));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) z[size_t(j) * size_t(nx) + size_t(i)] = float(d.elevation((i + 0.5) * d.cell, (j + 0.5) * d.cell));
  if (ds->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, nx, ny, z.data(), nx, ny, GDT_Float32, 0, 0) != CE_None)
    throw InputError(tif + ": writing failed (" + detail::QuietGdal::last_error() + ")");
  ds.reset();

  const double c = d.thalweg_v;
  auto write = [&](const char* name, const std::string& text) {
    std::ofstream f(std::filesystem::path(dir) / name);
    f << text;
    if (!f) throw InputError(detail::cat(dir, "/", name, ": cannot write"));
  };
  // Computation area: a corridor along the channel that widens over the fan.
  write("area.geojson", geojson(d, {{"computation area", {{0.5, c - 15}, {95, c - 15}, {140, c - 27}, {199.5, c - 27},
                                                          {199.5, c + 27}, {140, c + 27}, {95, c + 15}, {0.5, c + 15}}, ""}},
                                false));
  write("source.geojson", geojson(d, {{"landslide", box(8, c - 6, 32, c + 6), "\"depth\": 3.0, \"material\": \"debris\""}}, false));
  write("erosion.geojson",
        geojson(d, {{"channel bed", box(40, c - 4, 100, c + 4), "\"bed_depth\": 1.0, \"material\": \"channel-bed\""}}, false));
  write("check_dam.geojson", geojson(d, {{"check dam", {{106, c - 11}, {106, c + 11}}, "\"height\": 1.5, \"thickness\": 2.0"}}, true));
  write("buildings.geojson", geojson(d, {{"house A", box(150, c + 7, 160, c + 15), "\"height\": 6.0"},
                                         {"house B", box(166, c - 15, 174, c - 6), "\"height\": 6.0"}},
                                     false));
}

}  // namespace sekiryu::terrain
