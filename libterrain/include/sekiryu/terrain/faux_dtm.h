#pragma once
// Analytic DTMs for tests (PDAL's FauxReader idea): a known surface written as a GeoTIFF with a
// known geotransform and projected CRS through GDAL's GTiff driver.
#include <optional>
#include <string>

#include "sekiryu/terrain/dtm.h"

namespace sekiryu::terrain {

enum class FauxShape {
  plane,         // z = z0
  tilted_plane,  // z = z0 - slope (x - x0)          (falls towards +x)
  v_channel,     // z = z0 - slope (x - x0) + side |y - yc|   (thalweg along y = yc)
  cone           // z = z0 - slope r, r = distance to the raster centre
};

struct FauxDtmSpec {
  FauxShape shape = FauxShape::plane;
  int nx = 64, ny = 48;          // pixels
  double cell = 1.0;             // m
  double x0 = 500000.0;          // m, west edge
  double y0 = 4100000.0;         // m, north edge
  double z0 = 100.0;             // m
  double slope = 0.0;            // dz/dx (tilted plane, channel) or dz/dr (cone)
  double side = 0.0;             // dz/d|y - yc| of the channel banks
  std::string crs = "EPSG:32633";  // empty: write no CRS
  bool pixel_is_point = false;   // tag AREA_OR_POINT=Point (the georeference moves half a pixel)
  std::optional<double> nodata;  // declared nodata value
  Bounds2 hole{0, 0, -1, -1};    // pixels whose centre lies inside are set to nodata (empty by default)
};

// The analytic elevation at (x, y).
double faux_elevation(const FauxDtmSpec& s, double x, double y);
// Writes the GeoTIFF (pixel centres sample faux_elevation) and returns `path`.
std::string write_faux_dtm(const FauxDtmSpec& s, const std::string& path);

}  // namespace sekiryu::terrain
