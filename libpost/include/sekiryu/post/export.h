#pragma once
// Hazard products from a run's snapshots (docs/products.md): rasters as Cloud-Optimised
// GeoTIFF and the run-out extent as GeoPackage + GeoJSON, in the run's CRS on its grid.
// Needs GDAL (built with SEKIRYU_GEO). Every file is written to a temporary name and renamed
// into place only after every product was made, so a failure leaves no partial output.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sekiryu/post/raster.h"
#include "sekiryu/post/run_files.h"
#include "sekiryu/post/runout.h"
#include "sekiryu/sim/scene.h"

namespace sekiryu::post {

// The products, by the names `--what` takes; each writes the files listed.
struct ProductInfo {
  const char* name;      // "max-depth"
  const char* files;     // "max_depth.tif"
  const char* unit;
  const char* meaning;
};
const std::vector<ProductInfo>& products();
// Splits "a,b,c" (spaces ignored, duplicates dropped). Empty: all products but level-set. Throws InputError
// naming the unknown product and listing the valid ones.
std::vector<std::string> parse_products(const std::string& csv);

struct ExportOptions {
  std::vector<std::string> what;  // product names; empty: all but level-set
  std::string out_dir;            // empty: RUN/products
  double cell = 0;                // m; 0: the georef grid, or dp
  // m: the smoothed flow depth above which a cell counts as flow (arrival, extent, maxima;
  // CellState::flow_depth); empty: automatic_flow_threshold (0.1 m, or two particles' worth).
  std::optional<double> threshold;
  std::string crs;                // overrides the scene's CRS (assigned, not reprojected)
  std::optional<Georef> georef;   // overrides the scene's georef (library callers, tests)
  std::optional<GaugeEos> eos;    // overrides the EOS derived from the scene (max-pressure)
  DepthMethod method = DepthMethod::column;
  std::vector<int> level_sets;    // snapshot numbers for `level-set`; empty: the last
  std::function<void(const std::string&)> log;      // progress lines
  std::function<void(const std::string&)> warning;  // warning lines
};

struct ExportResult {
  std::vector<std::string> files;     // written, final paths
  std::vector<std::string> warnings;  // also passed to options.warning
  Grid grid;
  int snapshots = 0;
  double extent_area = 0;       // m2, sum over the extent polygons
  double extent_perimeter = 0;  // m
  double threshold = 0;         // m, the flow threshold used (given or automatic)
  double smoothing_radius = 0;  // m, of the flow criterion
  std::optional<Runout> runout;  // with the runout product
};

// Reads every snapshot (a missing or truncated one: InputError naming it), accumulates the
// products and writes them to options.out_dir.
ExportResult export_run(const std::string& run_dir, const ExportOptions& options);

// Writers (GDAL). Both write to a temporary name and rename.
void write_cog(const std::string& path, const Raster& r);
// Polygons of the cells where r > threshold, with area_m2 and perimeter_m attributes, to
// .gpkg or .geojson (driver from the extension). Returns {total area, total perimeter}.
std::pair<double, double> write_extent(const std::string& path, const Raster& r, double threshold);

}  // namespace sekiryu::post
