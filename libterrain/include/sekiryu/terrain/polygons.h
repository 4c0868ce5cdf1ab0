#pragma once
// Polygons from OGR (GeoJSON, GeoPackage, Shapefile, ...) as values: rings of projected
// coordinates with their numeric attributes, checked for validity.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "sekiryu/terrain/dtm.h"

namespace sekiryu::terrain {

using Ring = std::vector<std::array<double, 2>>;

struct Polygon {
  std::string file;
  long fid = -1;                   // OGR feature id
  std::string name;                // attribute `name` if any
  std::vector<Ring> rings;         // outer rings and holes of all parts (even-odd rule)
  std::map<std::string, double> numbers;  // numeric attributes that are set (not NULL)
  double area = 0;                 // m2 (holes removed)
  Bounds2 bounds;

  std::string label() const;       // "src.geojson feature 3 (name)"
  bool contains(double x, double y) const;
  // x intervals inside the polygon along the line y (sorted, disjoint).
  std::vector<std::pair<double, double>> spans(double y) const;
};

// Reads every polygon feature of the first layer of `path`. Coordinates are transformed into
// `target_crs_wkt` when the layer declares a different CRS. Throws InputError naming the file
// (and feature id) on an unreadable file, an empty layer, a non-polygon geometry or an invalid
// (self-intersecting) polygon.
std::vector<Polygon> read_polygons(const std::string& path, const std::string& target_crs_wkt);

}  // namespace sekiryu::terrain
