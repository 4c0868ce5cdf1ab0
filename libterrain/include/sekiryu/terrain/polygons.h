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
  std::map<std::string, std::string> texts;  // string attributes that are set (keys lower case)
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

// A line feature (check-dam axis): one or more parts of projected vertices.
struct Polyline {
  std::string file;
  long fid = -1;
  std::string name;
  std::vector<Ring> parts;         // open vertex lists, one per part of a multi-line
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> texts;
  Bounds2 bounds;

  std::string label() const;
  double distance(double x, double y) const;  // m, to the nearest segment
  double length() const;
};

// Reads every line / multi-line feature of the first layer of `path` (same CRS rules as
// read_polygons). Throws InputError naming file and feature on a non-line geometry.
std::vector<Polyline> read_polylines(const std::string& path, const std::string& target_crs_wkt);

// A point feature (a boulder's position) with its attributes.
struct Point {
  std::string file;
  long fid = -1;
  std::string name;
  double x = 0, y = 0;
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> texts;
  std::string label() const;
};

// Reads every point feature of the first layer of `path` (same CRS rules as read_polygons).
std::vector<Point> read_points(const std::string& path, const std::string& target_crs_wkt);

}  // namespace sekiryu::terrain
