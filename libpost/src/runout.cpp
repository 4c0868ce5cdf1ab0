#include "sekiryu/post/runout.h"

#include "sekiryu/post/process.h"
#include "sekiryu/sim/scene.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace sekiryu::post {
namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

RunoutPoint centre_of(const Grid& g, size_t c, const Raster& terrain) {
  const long col = long(c % size_t(g.nx)), row = long(c / size_t(g.nx));
  const auto& t = g.geotransform;
  return {t[0] + (double(col) + 0.5) * t[1], t[3] + (double(row) + 0.5) * t[5], double(terrain.v[c])};
}

bool above(const Raster& r, size_t c, double threshold) { return r.v[c] != kNodata && r.v[c] > threshold; }

// The cell of `mask` farthest from `from` (horizontally), and the figures to it.
struct Toe {
  bool found = false;
  RunoutPoint at;
  double length = 0, drop = 0, angle = 0;
};
Toe farthest(const Raster& mask, double threshold, const Raster& terrain, const RunoutPoint& from) {
  Toe best;
  double d2 = -1;
  for (size_t c = 0; c < mask.v.size(); ++c) {
    if (!above(mask, c, threshold) || terrain.v[c] == kNodata) continue;
    const RunoutPoint q = centre_of(mask.grid, c, terrain);
    const double e = (q.x - from.x) * (q.x - from.x) + (q.y - from.y) * (q.y - from.y);
    if (e > d2) {
      d2 = e;
      best.found = true;
      best.at = q;
    }
  }
  if (best.found) {
    best.length = std::sqrt(d2);
    best.drop = from.z - best.at.z;
    best.angle = best.length > 0 ? std::atan2(best.drop, best.length) * kDeg : 0;
  }
  return best;
}

// Volume-weighted centre (depth x cell) of the cells of `mask` above the threshold, with `depth`.
bool centre(const Raster& mask, const Raster& depth, double threshold, const Raster& terrain, RunoutPoint& out) {
  double w = 0, x = 0, y = 0, z = 0;
  for (size_t c = 0; c < mask.v.size(); ++c) {
    if (!above(mask, c, threshold) || terrain.v[c] == kNodata || depth.v[c] == kNodata) continue;
    const RunoutPoint q = centre_of(mask.grid, c, terrain);
    const double d = depth.v[c];
    w += d;
    x += d * q.x;
    y += d * q.y;
    z += d * q.z;
  }
  if (!(w > 0)) return false;
  out = {x / w, y / w, z / w};
  return true;
}

}  // namespace

Runout runout_metrics(const RunoutInputs& in) {
  for (const Raster* r : {in.terrain, in.source, in.reach, in.stop})
    if (!r) throw std::invalid_argument("runout_metrics: a raster is missing");
  const Grid& g = in.terrain->grid;
  for (const Raster* r : {in.source, in.reach, in.stop})
    if (r->grid.nx != g.nx || r->grid.ny != g.ny || r->v.size() != in.terrain->v.size())
      throw std::invalid_argument("runout_metrics: the rasters are not on one grid");
  const Raster& t = *in.terrain;
  const double th = in.threshold;
  Runout r;
  // The apex: the release's highest ground, the top of the scar the travel angle is quoted from.
  for (size_t c = 0; c < t.v.size(); ++c) {
    if (!above(*in.source, c, th) || t.v[c] == kNodata) continue;
    if (!r.released || t.v[c] > r.apex.z) r.apex = centre_of(g, c, t);
    r.released = true;
  }
  if (!r.released) return r;
  centre(*in.source, *in.source, th, t, r.source_centre);
  for (size_t c = 0; c < t.v.size(); ++c)
    if (above(*in.reach, c, th)) r.extent_area += g.cell_area();
  const Toe reach = farthest(*in.reach, th, t, r.apex);
  r.reach_toe = reach.at;
  r.reach_length = reach.length;
  r.reach_drop = reach.drop;
  r.reach_angle_deg = reach.angle;
  const Toe stop = farthest(*in.stop, th, t, r.apex);
  r.stopped_anywhere = stop.found;
  if (stop.found) {
    r.stop_toe = stop.at;
    r.stop_length = stop.length;
    r.stop_drop = stop.drop;
    r.stop_angle_deg = stop.angle;
    centre(*in.stop, *in.stop, th, t, r.stop_centre);
    for (size_t c = 0; c < t.v.size(); ++c) {
      if (!above(*in.stop, c, th)) continue;
      r.stop_area += g.cell_area();
      r.stop_max_depth = std::max(r.stop_max_depth, double(in.stop->v[c]));
    }
    r.centre_travel = std::hypot(r.stop_centre.x - r.source_centre.x, r.stop_centre.y - r.source_centre.y);
  }
  return r;
}

RunoutFront runout_front(const Runout& release, const Raster& terrain, const Raster& flow, const Raster& speed,
                         double threshold, double time) {
  RunoutFront f;
  f.time = time;
  if (!release.released) return f;
  f.toe_length = farthest(flow, threshold, terrain, release.apex).length;
  RunoutPoint c;
  if (centre(flow, flow, threshold, terrain, c))
    f.centre_travel = std::hypot(c.x - release.source_centre.x, c.y - release.source_centre.y);
  double w = 0, u = 0;
  for (size_t k = 0; k < flow.v.size(); ++k) {
    if (!above(flow, k, threshold) || speed.v[k] == kNodata) continue;
    w += flow.v[k];
    u += double(flow.v[k]) * speed.v[k];
  }
  f.mean_speed = w > 0 ? u / w : 0;
  return f;
}

void RunoutSeries::add(const CellState& s, double time, double threshold) {
  if (terrain_.v.empty()) {
    terrain_ = s.terrain;
    reach_ = Raster(s.depth.grid, kNodata);
    threshold_ = threshold;
  }
  if (!release_.released && std::any_of(s.flow_depth.v.begin(), s.flow_depth.v.end(),
                                        [&](float d) { return d != kNodata && d > threshold; })) {
    source_ = s.flow_depth;
    release_ = runout_metrics({&terrain_, &source_, &source_, &source_, threshold});
  }
  for (size_t c = 0; c < reach_.v.size(); ++c) {
    const float d = s.depth.v[c];
    if (d == kNodata) continue;
    reach_.v[c] = std::max(reach_.v[c], s.flow_depth.v[c] > threshold ? d : 0.0f);
  }
  last_ = s.flow_depth;
  if (release_.released) fronts_.push_back(runout_front(release_, terrain_, s.flow_depth, s.flow_speed, threshold, time));
}

Runout RunoutSeries::result() const {
  if (!release_.released) return {};
  Runout r = runout_metrics({&terrain_, &source_, &reach_, &last_, threshold_});
  r.series = fronts_;
  return r;
}

Runout runout_of_run(const std::string& run_dir, double cell, std::optional<double> threshold, double* used_threshold) {
  if (threshold && (!(*threshold >= 0) || !std::isfinite(*threshold)))
    throw InputError("threshold " + std::to_string(*threshold) + " m: expected >= 0");
  if (cell < 0 || !std::isfinite(cell)) throw InputError("cell " + std::to_string(cell) + " m: expected > 0");
  RunoutSeries series;
  Grid grid;
  double th = 0;
  FunctionStage stage([&](size_t k, const std::string& snap, const SnapshotMeta& meta, const ParticleSet& p) {
    if (k == 0) {
      if (meta.dimension != 3)
        throw InputError(snap + ": a " + std::to_string(meta.dimension) + "-D run has no map products (3-D only)");
      const bool geo = meta.run.present && meta.run.georef;
      grid = make_grid(p, meta.dp, cell, geo ? &meta.run.geotransform : nullptr, geo ? meta.run.crs : std::string());
    }
    const CellState s = bin_particles(p, meta, grid, DepthMethod::column);
    if (k == 0) th = threshold.value_or(automatic_flow_threshold(s));
    series.add(s, meta.time, th);
  });
  process_run(run_dir, {&stage});
  if (used_threshold) *used_threshold = th;
  return series.result();
}

std::string runout_json(const Runout& r, double threshold) {
  using nlohmann::json;
  auto pt = [](const RunoutPoint& p) { return json{{"x", p.x}, {"y", p.y}, {"z", p.z}}; };
  json j;
  j["units"] = "m, m2, degrees; x, y in the products' CRS (cell centres), z the ground";
  j["flow_threshold_m"] = threshold;
  j["method"] =
      "apex: the highest ground under the flow cells of the first snapshot with flow; reach: the extent's cell farthest from the apex "
      "(horizontal); stop: the last snapshot's flow cells (smoothed depth > threshold), the deposit if the flow stopped; "
      "angle = atan(drop / length); centres volume-weighted";
  j["released"] = r.released;
  if (r.released) {
    j["apex"] = pt(r.apex);
    j["source_centre"] = pt(r.source_centre);
    j["extent_area_m2"] = r.extent_area;
    j["reach"] = {{"toe", pt(r.reach_toe)}, {"length_m", r.reach_length}, {"drop_m", r.reach_drop},
                  {"travel_angle_deg", r.reach_angle_deg}};
    if (r.stopped_anywhere)
      j["last_snapshot"] = {{"toe", pt(r.stop_toe)},           {"length_m", r.stop_length},
                            {"drop_m", r.stop_drop},           {"travel_angle_deg", r.stop_angle_deg},
                            {"area_m2", r.stop_area},          {"max_depth_m", r.stop_max_depth},
                            {"centre", pt(r.stop_centre)},     {"centre_travel_m", r.centre_travel}};
    json t = json::array(), toe = json::array(), centre = json::array(), speed = json::array();
    for (const RunoutFront& f : r.series) {
      t.push_back(f.time);
      toe.push_back(f.toe_length);
      centre.push_back(f.centre_travel);
      speed.push_back(f.mean_speed);
    }
    j["series"] = {{"time_s", t}, {"toe_m", toe}, {"centre_travel_m", centre}, {"mean_speed_m_s", speed}};
  }
  return j.dump(2) + "\n";
}

}  // namespace sekiryu::post
