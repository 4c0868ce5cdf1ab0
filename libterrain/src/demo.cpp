// The generated demo catchment: the DTM and its polygons, written so that the files in
// data/demo-catchment can be regenerated and checked (tests/terrain/test_demo.cpp).
#include "sekiryu/terrain/demo.h"

#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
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

std::string geojson(double x0, double y0, const std::vector<Geo>& features, bool line) {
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
    auto pt = [&](const std::array<double, 2>& p) { s << "[ " << x0 + p[0] << ", " << y0 - p[1] << " ]"; };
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

// dtm.tif: float32, deflate, EPSG:32632, north-west corner (x0, y0), elevation(u, v) at pixel centres.
template <class F>
void write_dtm(const std::string& dir, double x0, double y0, double cell, int nx, int ny, F elevation) {
  detail::register_gdal();
  detail::QuietGdal quiet;
  std::filesystem::create_directories(dir);
  const std::string tif = (std::filesystem::path(dir) / "dtm.tif").string();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (!drv) throw InputError("GDAL has no GTiff driver");
  char** opts = nullptr;
  opts = CSLSetNameValue(opts, "COMPRESS", "DEFLATE");
  opts = CSLSetNameValue(opts, "PREDICTOR", "3");
  GDALDatasetUniquePtr ds(drv->Create(tif.c_str(), nx, ny, 1, GDT_Float32, opts));
  CSLDestroy(opts);
  if (!ds) throw InputError(tif + ": cannot create GeoTIFF (" + detail::QuietGdal::last_error() + ")");
  double gt[6] = {x0, cell, 0, y0, 0, -cell};
  ds->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.importFromEPSG(32632);
  ds->SetSpatialRef(&srs);
  std::vector<float> z(size_t(nx) * size_t(ny));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) z[size_t(j) * size_t(nx) + size_t(i)] = float(elevation((i + 0.5) * cell, (j + 0.5) * cell));
  if (ds->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, nx, ny, z.data(), nx, ny, GDT_Float32, 0, 0) != CE_None)
    throw InputError(tif + ": writing failed (" + detail::QuietGdal::last_error() + ")");
}

void write_file(const std::string& dir, const char* name, const std::string& text) {
  std::ofstream f(std::filesystem::path(dir) / name);
  f << text;
  if (!f) throw InputError(detail::cat(dir, "/", name, ": cannot write"));
}

}  // namespace

double DemoCatchment::elevation(double u, double v) const {
  const double off = std::max(0.0, std::abs(v - thalweg_v) - 0.5 * bottom_width);
  double fade = 1;
  if (u > banks_fade_start) fade = std::max(0.0, 1 - (u - banks_fade_start) / (banks_fade_end - banks_fade_start));
  // On the fan a gentle convexity (0.5% per metre off the axis) spreads the flow.
  const double fan = (1 - fade) * 0.005 * std::abs(v - thalweg_v);
  // Optionally the foot of the fan meets an opposite valley side, a parabola steepening to 60
  // degrees (22 m high from u = 175 m). The demo has none since outflow: the flow leaves the east edge.
  const double rise = counter_slope_start > 0 && u > counter_slope_start ? 0.5 * counter_slope_end_tan * (u - counter_slope_start) *
                                                    (u - counter_slope_start) / (length - counter_slope_start)
                                              : 0.0;
  // Valley sides: where the channel's banks have faded the fan is held between slopes that
  // steepen to 60 degrees at the computation area's edge (27 m off the axis), 8.7 m high.
  const double side_off = std::max(0.0, std::abs(v - thalweg_v) - 17.0);
  const double sides = (1 - fade) * 0.5 * counter_slope_end_tan * side_off * side_off / 10.0;
  return z_top - drop(*this, u) + fade * bank_slope * off - fan + rise + sides;
}

void write_demo_catchment(const DemoCatchment& d, const std::string& dir) {
  write_dtm(dir, d.x0, d.y0, d.cell, int(std::lround(d.length / d.cell)), int(std::lround(d.width / d.cell)),
            [&](double u, double v) { return d.elevation(u, v); });
  auto write = [&](const char* name, const std::string& text) { write_file(dir, name, text); };
  const double c = d.thalweg_v;
  // Computation area: a corridor along the channel that widens over the fan.
  write("area.geojson", geojson(d.x0, d.y0, {{"computation area", {{0.5, c - 15}, {95, c - 15}, {140, c - 27}, {199.5, c - 27},
                                                          {199.5, c + 27}, {140, c + 27}, {95, c + 15}, {0.5, c + 15}}, ""}},
                                false));
  write("source.geojson", geojson(d.x0, d.y0, {{"landslide", box(8, c - 6, 32, c + 6), "\"depth\": 3.0, \"material\": \"debris\""}}, false));
  write("erosion.geojson",
        geojson(d.x0, d.y0, {{"channel bed", box(40, c - 4, 100, c + 4), "\"bed_depth\": 1.0, \"material\": \"channel-bed\""}}, false));
  write("check_dam.geojson", geojson(d.x0, d.y0, {{"check dam", {{106, c - 11}, {106, c + 11}}, "\"height\": 1.5, \"thickness\": 2.0"}}, true));
  write("buildings.geojson", geojson(d.x0, d.y0, {{"house A", box(150, c + 7, 160, c + 15), "\"height\": 6.0"},
                                         {"house B", box(166, c - 15, 174, c - 6), "\"height\": 6.0"}},
                                     false));
}

double GullyCatchment::slope_deg(double u) const {
  if (u <= scar_end) return steep_top_deg + (scar_deg - steep_top_deg) * std::max(0.0, u) / scar_end;
  if (u <= gully_end) return scar_deg + (mouth_deg - scar_deg) * (u - scar_end) / (gully_end - scar_end);
  if (u <= fan_start) return mouth_deg + (fan_deg - mouth_deg) * (u - gully_end) / (fan_start - gully_end);
  return fan_deg;
}

double GullyCatchment::thalweg_drop(double u) const {
  // The integral of tan(angle) over pieces where the angle is linear in u: -ln(cos a) / k.
  const double r = kPi / 180;
  const double knots[] = {0, scar_end, gully_end, fan_start};
  double z = 0;
  for (int k = 0; k < 4; ++k) {
    const double a = knots[k], b = k + 1 < 4 ? knots[k + 1] : 1e300;
    if (u <= a) break;
    const double e = std::min(u, b);
    const double a0 = slope_deg(a) * r, a1 = slope_deg(e) * r;
    z += std::abs(a1 - a0) < 1e-12 ? (e - a) * std::tan(a0) : (e - a) * (std::log(std::cos(a0)) - std::log(std::cos(a1))) / (a1 - a0);
  }
  return z;
}

double GullyCatchment::axis_v(double u) const {
  return thalweg_v + meander_amplitude * std::sin(2 * kPi * u / meander_wavelength);
}

double GullyCatchment::elevation(double u, double v) const {
  const double off = std::abs(v - axis_v(u));
  // The gully: a V with a narrow floor, its sides fading onto the fan between gully_end and fan_start.
  double fade = 1;
  if (u > gully_end) fade = std::max(0.0, 1 - (u - gully_end) / (fan_start - gully_end));
  const double v_side = std::max(0.0, off - 0.5 * floor_width) * std::tan(side_deg * kPi / 180);
  // On the fan a gentle convexity spreads the flow; valley sides beyond fan_half_width hold it.
  const double fan = (1 - fade) * 0.01 * off;
  const double side_off = std::max(0.0, off - fan_half_width);
  const double sides = (1 - fade) * side_off * side_off / 20.0;
  // The fan's foot meets the opposite valley side (a parabola), which keeps the run-out on the terrain.
  const double rise = u > counter_slope_start ? 0.5 * 1.2 * (u - counter_slope_start) * (u - counter_slope_start) /
                                                    (length - counter_slope_start)
                                              : 0.0;
  // Ground a real DTM has and a formula lacks: a fixed sum of incommensurate waves (metres,
  // 12-70 m wavelengths), so the flow meets steps, bends and cross-slopes at every resolution.
  const double rough =
      roughness * (0.35 * std::sin(2 * kPi * (u / 37.0 + v / 53.0)) + 0.25 * std::sin(2 * kPi * (u / 23.0 - v / 17.0) + 1.3) +
                   0.2 * std::sin(2 * kPi * (u / 71.0) + 0.4) * std::cos(2 * kPi * v / 29.0) +
                   0.2 * std::sin(2 * kPi * (u / 12.7 + v / 13.9) + 2.1));
  return z_top - thalweg_drop(u) + fade * v_side - fan + sides + rise + rough;
}

void write_gully_catchment(const GullyCatchment& d, const std::string& dir) {
  write_dtm(dir, d.x0, d.y0, d.cell, int(std::lround(d.length / d.cell)), int(std::lround(d.width / d.cell)),
            [&](double u, double v) { return d.elevation(u, v); });
  // A polygon following the meandering axis at +-half(u), from u0 to u1, sampled every 5 m.
  auto corridor = [&](double u0, double u1, auto half) {
    std::vector<std::array<double, 2>> pts;
    for (double u = u0; u <= u1 + 1e-9; u += 5) pts.push_back({u, d.axis_v(u) - half(u)});
    for (double u = u1; u >= u0 - 1e-9; u -= 5) pts.push_back({u, d.axis_v(u) + half(u)});
    return pts;
  };
  auto area_half = [&](double u) {
    if (u <= d.gully_end) return 30.0;
    return std::min(d.fan_half_width + 14.0, 30.0 + (d.fan_half_width + 14.0 - 30.0) * (u - d.gully_end) / (d.fan_start - d.gully_end));
  };
  write_file(dir, "area.geojson", geojson(d.x0, d.y0, {{"computation area", corridor(2.5, d.length - 2.5, area_half), ""}}, false));
  // The source: by default 60 x 16 m on the 36.5-33 degree scar, 3.125 m deep: 3,000 m3.
  const double sw = d.source_half_width;
  char props[128];
  std::snprintf(props, sizeof props, "\"depth\": %.10g, \"material\": \"debris\"", d.source_depth);
  write_file(dir, "source.geojson",
             geojson(d.x0, d.y0, {{"landslide", corridor(d.source_start, d.source_start + d.source_length, [&](double) { return sw; }), props}},
                     false));
  if (d.bed_depth > 0) {
    const double bw = d.bed_half_width;
    std::snprintf(props, sizeof props, "\"bed_depth\": %.10g, \"material\": \"channel-bed\"", d.bed_depth);
    write_file(dir, "erosion.geojson",
               geojson(d.x0, d.y0, {{"channel bed", corridor(d.bed_start, d.bed_end, [&](double) { return bw; }), props}}, false));
  }
}

}  // namespace sekiryu::terrain
