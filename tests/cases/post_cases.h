#pragma once
// Post-processing measurements for the runner (tools/measure): the settled tank's wall pair force
// and the export / render timings on a synthetic snapshot (docs/performance.md, "Products").
#include <cstddef>
#include <string>

namespace sekiryu::cases {

// The pair force on the left wall of the hydrostatic tank (test::hydrostatic_tank_scene) after
// `steps` steps, against rho g H^2 / 2: the first wall layer alone and three layers.
struct WallForce {
  double time, H, exact, dbc, pair1, pair3;
};
WallForce hydrostatic_wall_pair_force(long steps);

// Export of every product group and render (map, oblique) on a synthetic slope of ~n particles;
// keep_dir non-empty writes the run (keep_dir/run: scene.yaml + snapshots/snap_0000.h5) there and
// keeps it, so that `sekiryu export` / `render` can be timed on it. Prints one line per timing.
// Needs a build with GDAL (SEKIRYU_GEO); throws std::runtime_error without.
void bench_products(size_t n, const std::string& keep_dir, bool no_vdb);

}  // namespace sekiryu::cases
