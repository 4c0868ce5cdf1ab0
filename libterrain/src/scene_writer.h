#pragma once
// Private: the scene file text every prepared scene shares, the materials file, and the
// atomic write of a scene folder (temporary sibling, validated, renamed into place).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "sekiryu/sim/particles.h"
#include "sekiryu/sim/scene.h"

namespace sekiryu::terrain::detail {

// A `materials:` list file, read with the solver's own scene reader.
struct MaterialsFile {
  std::string path;
  std::string text;                 // as read, ends with a newline
  std::vector<Material> materials;  // in file order (particles carry these indices)
  int index(const std::string& name, const std::string& who) const;  // InputError when unknown
  std::string names() const;        // "a, b, c"
};
MaterialsFile read_materials_file(const std::string& path);
MaterialsFile parse_materials_text(const std::string& text, const std::string& label);

struct SceneText {
  std::string header;               // comment lines (without '#')
  std::string name;
  double dp = 0, rho0 = 1000, gamma = 7, zeta = 20, c0 = 0, g = 9.81;
  double t_end = 60, output_every = 1;
  std::string c0_note;
  std::array<double, 3> domain_min{}, domain_max{};
  std::string domain_note;
  bool outflow = false;             // a DTM scene: the flow leaves through every face and off the terrain
  std::array<bool, 6> outflow_faces{};  // faces the flow leaves through (xmin, xmax, ymin, ymax, zmin, zmax)
  bool extrapolated_walls = false;  // walls.pressure: extrapolated (an elastoplastic material)
  std::optional<std::string> crs;   // georef, when the scene is georeferenced
  std::array<double, 6> geotransform{};
  std::vector<Motion> motions;
  std::vector<std::string> motion_notes;  // a comment per motion (may be empty)
  const MaterialsFile* materials = nullptr;
  std::vector<GaugeConfig> gauges;
};
// Prepared scenes' artificial viscosity (docs/terrain.md): more damping than the solver's
// default 0.01 for coarse field runs.
constexpr double kPreparedAlpha = 0.1;
// The scene a prepared folder holds, and its text through the solver's scene writer (every key).
SceneConfig scene_config(const SceneText& s);
std::string scene_yaml(const SceneText& s);

// Writes particles.h5, scene.yaml and summary.json (the `summary` text) into a temporary
// sibling of `out`, parses the scene back with load_scene (and checks its particles with
// build_particles), then renames it into place. On any error nothing is left behind.
void write_scene_folder(const std::string& out, bool overwrite, const ParticleSet& p, const SnapshotMeta& meta,
                        const std::string& yaml, const std::string& summary);

std::string shortest(double v);     // shortest text that reads back to the same double

}  // namespace sekiryu::terrain::detail
