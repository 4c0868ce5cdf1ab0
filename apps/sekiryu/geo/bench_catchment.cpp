// `sekiryu bench --case catchment`: the field-size scene of issue 34, generated and prepared.
// A 1 km gully catchment in the thesis's class (libterrain's gully generator, stretched): a 43-30
// degree gully to 300 m, 12 degrees at its mouth (600 m), a 5 degree fan to the counter-slope at
// 940 m, on a 5 m DTM with a real DTM's roughness; a 5,440 m3 source on the scar (150-250 m) and
// a 3 m erodible bed, 8 m wide, along the axis from 320 to 800 m (the floor and foot of the gully
// under 30 degrees, then the fan). At dp 0.3 m: about 0.2 M source, 0.43 M bed and 2.4 M terrain
// particles.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "../commands.h"
#include "sekiryu/terrain/demo.h"
#include "sekiryu/terrain/prepare.h"

namespace sekiryu::app {

std::string prepare_catchment(double dp, double t_end, const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path terrain = fs::path(dir) / "terrain";
  fs::create_directories(terrain);
  terrain::GullyCatchment g;
  g.length = 1000;
  g.width = 200;
  g.thalweg_v = 100;
  g.scar_end = 300;
  g.gully_end = 600;
  g.fan_start = 700;
  g.counter_slope_start = 940;
  g.source_start = 150;
  g.source_length = 100;
  g.source_depth = 3.4;
  g.bed_start = 320;
  g.bed_end = 800;
  g.bed_half_width = 4;
  g.bed_depth = 3;
  terrain::write_gully_catchment(g, terrain.string());
  // The gully's debris, and a bed cohesive enough to hold by itself where the band climbs the
  // gully's sides (prepare checks the infinite-slope factor of safety) until the flow loads it.
  std::ofstream(terrain / "materials.yaml") << R"(materials:
  - {name: debris, rho0: 1900, rheology: hbp, mu: 10, n: 1.0, m: 100, yield: mohr_coulomb, phi: 30, cohesion: 50}
  - {name: channel-bed, rho0: 2000, rheology: hbp, mu: 10, n: 1.0, m: 100, yield: mohr_coulomb, phi: 30, cohesion: 10000,
     erodible: true, porosity: 0.4, water_content: 0.25}
)";
  terrain::PrepareOptions o;
  o.dtm = (terrain / "dtm.tif").string();
  o.area = (terrain / "area.geojson").string();
  o.sources = {(terrain / "source.geojson").string()};
  o.erosion = {(terrain / "erosion.geojson").string()};
  o.materials = (terrain / "materials.yaml").string();
  o.dp = dp;
  o.zeta = 10;
  o.t_end = t_end;
  o.output_every = 10;
  o.name = "field-catchment";
  o.max_particles = 200'000'000;
  o.overwrite = true;
  o.out = (fs::path(dir) / "scene").string();
  const terrain::PrepareResult r = terrain::prepare(o);
  std::printf("catchment: %zu terrain + %zu bed (%.0f m3) + %zu source particles (%.0f m3) at dp %g m -> %s\n", r.boundary, r.bed,
              r.bed_volume, r.fluid, r.source_volume, dp, r.scene_file.c_str());
  for (const std::string& w : r.warnings) std::printf("catchment: warning: %s\n", w.c_str());
  return r.scene_file;
}

}  // namespace sekiryu::app
