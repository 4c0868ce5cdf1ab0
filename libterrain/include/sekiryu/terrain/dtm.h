#pragma once
// A digital terrain model as a value: elevations of band 1 of any raster GDAL reads, with its
// geotransform, CRS, nodata and pixel-is-area/point convention. No GDAL type leaks out.
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace sekiryu::terrain {

struct Bounds2 {
  double xmin = 0, ymin = 0, xmax = 0, ymax = 0;
  bool contains(double x, double y) const { return x >= xmin && x <= xmax && y >= ymin && y <= ymax; }
};

// load_dtm refuses a value further than this from the datum (m): an undeclared nodata value.
inline constexpr double kMaxElevation = 1e5;

struct Dtm {
  std::string file;                      // where it came from (for messages)
  std::string reprojected_from;          // the geographic raster it was warped from, if any
  int nx = 0, ny = 0;                    // columns, rows
  // GDAL order: x0, dx, rx, y0, ry, dy, always in the pixel-is-area convention (GDAL shifts
  // a pixel-is-point GeoTIFF by half a pixel when it reads it): pixel (i, j) covers
  // [i, i+1] x [j, j+1] and its value sits at its centre (i + 0.5, j + 0.5).
  std::array<double, 6> geotransform{0, 1, 0, 0, 0, -1};
  std::string crs_wkt;                   // projected CRS, metres (load_dtm refuses others)
  std::string crs_name;                  // "EPSG:32633" where GDAL identifies one, else empty
  std::optional<double> nodata;          // the band's nodata value as declared
  bool pixel_is_point = false;           // AREA_OR_POINT=Point in the source
  std::vector<float> z;                  // m, row-major (row 0 first); NaN where nodata

  double value(int i, int j) const { return double(z[size_t(j) * size_t(nx) + size_t(i)]); }
  // Bilinear elevation between pixel centres (linear extrapolation across the outer half
  // pixel, so the whole raster footprint is covered). nullopt outside the raster or where
  // one of the four pixels used is nodata.
  std::optional<double> elevation(double x, double y) const;
  Bounds2 footprint() const;             // the raster's outer edges, projected coordinates
  Bounds2 valid_bounds() const;          // the footprint of the pixels that hold data
  double cell_area() const;              // m2 of one pixel
  size_t valid_count() const;
};

// Loads band 1. `crs` (any definition GDAL reads, "EPSG:32633") is required when the raster
// has none and overrides the raster's own otherwise. A geographic raster is reprojected
// (GDALWarp: bilinear, exact, cells aligned to multiples of the resolution) to the UTM zone
// of its centre when `reproject_resolution` (m) > 0. Throws InputError naming the file on a
// missing or unreadable raster, a raster without CRS, a geographic CRS without a resolution
// (the message names the option and the gdalwarp command) or a CRS whose unit is not the metre.
Dtm load_dtm(const std::string& path, const std::string& crs = "", double reproject_resolution = 0);

// The CRS of a definition ("EPSG:n", WKT, PROJ string) as WKT; throws InputError naming `what`.
std::string crs_to_wkt(const std::string& definition, const std::string& what);
// True when both definitions name the same CRS.
bool same_crs(const std::string& a, const std::string& b);

}  // namespace sekiryu::terrain
