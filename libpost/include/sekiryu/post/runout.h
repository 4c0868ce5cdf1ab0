#pragma once
// Run-out figures from the product rasters (docs/products.md, "Run-out"): how far the flow
// reached and where it stopped, as a hazard engineer quotes them (run-out length, drop, travel
// angle or Fahrboeschung, deposit area). Pure arithmetic on rasters of one grid, no GDAL, so the
// figures are testable on synthetic rasters and the same on every build.
#include <optional>
#include <string>
#include <vector>

#include "sekiryu/post/raster.h"

namespace sekiryu::post {

struct RunoutPoint {
  double x = 0, y = 0, z = 0;  // cell centre; z the ground (terrain raster)
};

struct RunoutInputs {
  const Raster* terrain = nullptr;  // ground elevation (m), kNodata outside the terrain
  const Raster* source = nullptr;   // smoothed flow depth of the release (the first snapshot with flow)
  const Raster* reach = nullptr;    // max_depth: > threshold where the cell ever counted as flow
  const Raster* stop = nullptr;     // smoothed flow depth of the last snapshot (depths and centre too:
                                    // the deposit raster's column depth is one particle's at a coarse dp)
  double threshold = 0;             // m, the flow threshold of the other products
};

// One snapshot against the release: how far its farthest flow cell is from the apex, how far its
// volume-weighted centre is from the release's, and its volume-weighted mean smoothed speed.
struct RunoutFront {
  double time = 0;           // s
  double toe_length = 0;     // m
  double centre_travel = 0;  // m
  double mean_speed = 0;     // m/s
};

struct Runout {
  bool released = false;  // a cell of the first snapshot counted as flow
  // The release's highest ground (the top of the scar) and its volume-weighted centre.
  RunoutPoint apex, source_centre;
  // The extent's cell farthest from the apex (horizontally): run-out length, drop and travel
  // angle atan(drop / length).
  RunoutPoint reach_toe;
  double reach_length = 0, reach_drop = 0, reach_angle_deg = 0;
  // The last snapshot's flow cells: where the flow stands at the end (the deposit if it stopped).
  bool stopped_anywhere = false;
  RunoutPoint stop_toe, stop_centre;
  double stop_length = 0, stop_drop = 0, stop_angle_deg = 0;
  double stop_area = 0;       // m2
  double stop_max_depth = 0;  // m, smoothed
  double centre_travel = 0;   // m, horizontal, release centre to the last snapshot's centre
  double extent_area = 0;     // m2, cells of the reach raster above the threshold
  std::vector<RunoutFront> series;  // filled by the caller, one per snapshot from the release on
};

// Throws std::invalid_argument if the rasters are missing or differ in grid size.
Runout runout_metrics(const RunoutInputs& in);

// `release` is runout_metrics' result for the release (its apex and source centre); `flow` and
// `speed` one snapshot's smoothed depth and speed.
RunoutFront runout_front(const Runout& release, const Raster& terrain, const Raster& flow, const Raster& speed,
                         double threshold, double time);

// The run-out over one pass through a run's snapshots, from each snapshot's binned state (the
// export's, so the figures and the rasters agree): the release is the first snapshot with flow;
// the reach mask is the extent's (the largest depth while the cell counts as flow).
class RunoutSeries {
 public:
  void add(const CellState& s, double time, double threshold);
  Runout result() const;  // released = false before any snapshot with flow

 private:
  Raster terrain_, source_, reach_, last_;
  Runout release_;
  std::vector<RunoutFront> fronts_;
  double threshold_ = 0;
};

// Without GDAL (the measurement runner on the GPU machine): every snapshot of `run_dir` binned on
// the products' grid (the run's georef, else dp cells; `cell` > 0 replaces the cell) with the
// products' automatic threshold unless `threshold` is given. Throws InputError as export_run.
Runout runout_of_run(const std::string& run_dir, double cell = 0, std::optional<double> threshold = {},
                     double* used_threshold = nullptr);

// runout.json: the figures, their units and how they were made (the threshold, which cells).
std::string runout_json(const Runout& r, double threshold);

}  // namespace sekiryu::post
