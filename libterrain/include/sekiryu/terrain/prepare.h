#pragma once
// `sekiryu prepare` as a library call: DTM + polygons -> OUT/scene.yaml, OUT/particles.h5,
// OUT/summary.json, written into a temporary folder and renamed into place.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sekiryu::terrain {

struct PrepareOptions {
  std::string dtm;                     // raster path
  std::vector<std::string> sources;    // polygon files (every polygon of each is a source)
  std::string area;                    // computation-area polygon file; empty: DTM valid extent
  std::string crs;                     // CRS for a raster without one (or to override it)
  std::optional<double> reproject_resolution;  // m: a geographic DTM is warped to its UTM zone at this cell size
  double dp = 0;                       // m
  std::optional<double> depth;         // m, for sources without `depth`/`volume` attributes
  int layers = 3;
  double t_end = 60;                   // s
  double output_every = 1.0;           // s
  double zeta = 20;                    // c0 = zeta sqrt(g H), H the deepest source + bed column
  std::string name;                    // scene name; default: the output folder's name
  size_t max_particles = 50'000'000;
  bool overwrite = false;              // replace an existing output folder
  std::string out;                     // output folder

  // Materials: a YAML file holding a `materials:` list in the scene format (docs/scene.md),
  // copied verbatim into scene.yaml. Empty: one Newtonian phase, no erosion zones.
  std::string materials;
  std::string source_material;         // for sources without a `material` attribute
  // Erosion zones (polygons): attribute `bed_depth` (m) and `material`, else the options.
  std::vector<std::string> erosion;
  std::optional<double> bed_depth;     // m
  std::string bed_depth_raster;        // raster of bed depth (m), sampled bilinearly
  std::string bed_material;
  // Check dams (lines): attributes `height` (crest above the lowest ground under the dam, m) or
  // `crest_z` (m), and `thickness` (m); else the options.
  std::vector<std::string> check_dams;
  std::optional<double> dam_height, dam_thickness;
  // Buildings (footprint polygons): attribute `height` (m above ground), else the option.
  std::vector<std::string> buildings;
  std::optional<double> building_height;
  // Boulders (points): attributes `mesh` (OBJ/STL/PLY, relative to the points file), `scale`,
  // `yaw`, `pitch`, `roll` (degrees), `z` (centroid elevation; default: resting on the
  // ground), `density` (kg/m3, default 2650); `boulder_mesh` for points without `mesh`.
  std::vector<std::string> boulders;
  std::string boulder_mesh;
  // Scattered boulders (scatter.h): every polygon of each file receives `scatter_count`
  // boulders (attribute `count` overrides) with diameters from `scatter_distribution`
  // ("uniform" in [min, max], or "lognormal" of `scatter_median` (default sqrt(min max)) and
  // `scatter_sigma`, truncated to [min, max]), placed by `scatter_seed` (+ the polygon's index
  // among all scatter polygons), shaped as ellipsoids of `scatter_axes` or `scatter_mesh`
  // scaled to each diameter, `scatter_clearance` (default dp) apart and from sources, dams,
  // buildings and point boulders, resting on the terrain.
  std::vector<std::string> boulder_scatter;
  size_t scatter_count = 0;
  std::string scatter_distribution = "uniform";
  std::optional<double> scatter_d_min, scatter_d_max;  // m
  double scatter_median = 0, scatter_sigma = 0.5;
  uint64_t scatter_seed = 1;
  std::array<double, 3> scatter_axes{1, 1, 1};
  std::string scatter_mesh;
  std::optional<double> scatter_clearance;  // m
  double scatter_density = 2650;           // kg/m3
};

struct PrepareResult {
  std::string scene_file, particles_file, summary_file;
  std::string summary_json;            // the text written to summary.json
  size_t boundary = 0, fluid = 0, bed = 0, moving = 0, structure = 0, boulder = 0;
  double source_volume = 0;            // m3
  double bed_volume = 0;               // m3
  std::vector<std::string> warnings;   // also in summary.json: e.g. an erosion zone that fails by itself
};

// Throws InputError (file, field and value in the message); on any error no output folder
// is left behind.
PrepareResult prepare(const PrepareOptions& opt);

}  // namespace sekiryu::terrain
