#pragma once
// Boulders scattered in a polygon: a count, a diameter distribution and a seed give boulders
// (spheres / ellipsoids, or a mesh scaled to each diameter) that do not overlap each other,
// the sources, the structures or the boulders placed by points, each inside the polygon and
// resting on the terrain (generate() rests them). Deterministic for a seed on every platform.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sekiryu/terrain/dtm.h"
#include "sekiryu/terrain/generate.h"
#include "sekiryu/terrain/mesh.h"
#include "sekiryu/terrain/polygons.h"

namespace sekiryu::terrain {

struct ScatterSpec {
  size_t count = 0;
  enum class Distribution { uniform, lognormal } distribution = Distribution::uniform;
  double d_min = 0, d_max = 0;          // m, diameters: the bounding sphere's (see bounding_diameter)
  double median = 0;                    // m, lognormal: median diameter (0: sqrt(d_min d_max))
  double sigma = 0.5;                   // lognormal: standard deviation of ln d (truncated to [d_min, d_max])
  uint64_t seed = 1;
  std::array<double, 3> axes{1, 1, 1};  // default shape: ellipsoid semi-axes in proportion (1 1 1: sphere)
  const TriMesh* shape = nullptr;       // else this mesh, scaled so its bounding diameter is d
  double clearance = 0;                 // m, least horizontal gap to other boulders and to excluded features
  double density = 2650;                // kg/m3
  int tries = 2000;                     // random positions tried per boulder
};

// Boulders (label "<polygon label> boulder k", `diameter` set, `z` unset) in `region`, largest
// first, each at a uniformly drawn position with a uniformly drawn yaw (none for spheres and
// ellipsoids round about z; pitch = roll = 0) where
// its footprint disc (the mesh's largest horizontal distance from its centroid) lies inside
// the region and the computation area, over valid DTM cells, and at least `clearance` from
// every boulder placed before (here or in `existing`), from every source polygon and building
// footprint, and from every check dam's band (max(thickness/2, dp/sqrt 2) about its axis).
// Erosion zones are not excluded: a boulder rests on the bed surface (the DTM).
// Throws InputError naming the region: bad parameters, or when not every boulder fits in
// `tries` positions ("only K of N boulders fit", K counted by trying every boulder).
std::vector<Boulder> scatter_boulders(const Dtm& dtm, const Polygon& region, const Polygon* area, const ScatterSpec& spec,
                                      double dp, const std::vector<Source>& sources,
                                      const std::vector<Structure>& structures, const std::vector<Boulder>& existing);

}  // namespace sekiryu::terrain
