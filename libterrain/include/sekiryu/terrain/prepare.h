#pragma once
// `sekiryu prepare` as a library call: DTM + polygons -> OUT/scene.yaml, OUT/particles.h5,
// OUT/summary.json, written into a temporary folder and renamed into place.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace sekiryu::terrain {

struct PrepareOptions {
  std::string dtm;                     // raster path
  std::vector<std::string> sources;    // polygon files (every polygon of each is a source)
  std::string area;                    // computation-area polygon file; empty: DTM valid extent
  std::string crs;                     // CRS for a raster without one (or to override it)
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
  // Boulders (points): attributes `mesh` (OBJ/STL, relative to the points file), `scale`,
  // `yaw`, `pitch`, `roll` (degrees), `z` (centroid elevation; default: resting on the
  // ground), `density` (kg/m3, default 2650); `boulder_mesh` for points without `mesh`.
  std::vector<std::string> boulders;
  std::string boulder_mesh;
};

struct PrepareResult {
  std::string scene_file, particles_file, summary_file;
  std::string summary_json;            // the text written to summary.json
  size_t boundary = 0, fluid = 0, bed = 0, moving = 0, structure = 0, boulder = 0;
  double source_volume = 0;            // m3
  double bed_volume = 0;               // m3
};

// Throws InputError (file, field and value in the message); on any error no output folder
// is left behind.
PrepareResult prepare(const PrepareOptions& opt);

}  // namespace sekiryu::terrain
