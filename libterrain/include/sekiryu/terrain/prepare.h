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
  std::string name;                    // scene name; default: the output folder's name
  size_t max_particles = 50'000'000;
  bool overwrite = false;              // replace an existing output folder
  std::string out;                     // output folder
};

struct PrepareResult {
  std::string scene_file, particles_file, summary_file;
  std::string summary_json;            // the text written to summary.json
  size_t boundary = 0, fluid = 0;
  double source_volume = 0;            // m3
};

// Throws InputError (file, field and value in the message); on any error no output folder
// is left behind.
PrepareResult prepare(const PrepareOptions& opt);

}  // namespace sekiryu::terrain
