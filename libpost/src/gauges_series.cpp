// Gauge series over a run's snapshots: CSV per gauge, one HDF5 table file, wall pressure maps.
#include "sekiryu/post/gauges.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "gauges_internal.h"
#include "sekiryu/post/run_files.h"
#include "sekiryu/post/table.h"
#include "sekiryu/post/volumes.h"
#include "sekiryu/post/vtk_writer.h"
#include "sekiryu/sim/scene.h"   // InputError
#include "sekiryu/sim/snapshot_io.h"

namespace sekiryu::post {
namespace fs = std::filesystem;

namespace {

using detail::check_names;

void check_eos(const GaugeEos& eos) {
  if (!(eos.c0 > 0) || !std::isfinite(eos.c0))
    throw InputError("gauges: the speed of sound c0 must be > 0 (got " + std::to_string(eos.c0) + ")");
  if (!(eos.gamma > 0)) throw InputError("gauges: gamma must be > 0");
}

std::vector<std::string> snapshots_of(const std::string& run_dir) {
  fs::path dir = fs::path(run_dir) / "snapshots";
  if (!fs::is_directory(dir)) dir = fs::path(run_dir);
  std::vector<std::string> snaps;
  std::error_code ec;
  if (fs::is_directory(dir, ec))
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (e.is_regular_file() && name.rfind("snap_", 0) == 0 && e.path().extension() == ".h5")
        snaps.push_back(e.path().string());
    }
  std::sort(snaps.begin(), snaps.end());
  if (snaps.empty()) throw InputError("no snapshots (snap_NNNN.h5) in '" + dir.string() + "'");
  return snaps;
}

}  // namespace

GaugeSeries::Peak::Peak()
    : p(-std::numeric_limits<double>::infinity()), tp(std::numeric_limits<double>::quiet_NaN()),
      pp(-std::numeric_limits<double>::infinity()), tpp(std::numeric_limits<double>::quiet_NaN()) {}

GaugeSeries::GaugeSeries(const GaugeSet& gauges, const GaugeEos& eos, const GaugeOutput& output)
    : gauges_(gauges), eos_(eos), output_(output) {
  check_eos(eos);
  check_names(gauges);
  for (const auto& g : gauges.points)
    tables_.push_back({g.name, {"time_s", "pressure_Pa", "vx_m_s", "vy_m_s", "vz_m_s", "depth_m", "neighbours",
                                "pore_pressure_Pa"}, {}});
  for (const auto& g : gauges.walls)
    tables_.push_back({g.name, {"time_s", "force_N_or_N_per_m", "mean_pressure_Pa", "particles", "pair_force_N_or_N_per_m"}, {}});
  for (const auto& g : gauges.sections)
    tables_.push_back({g.name, {"time_s", "discharge_flux_m3_s", "discharge_crossing_m3_s", "mass_flux_kg_s",
                                "particles_in_slab", "particles_crossed"}, {}});
  // Wall maps: per wall, per patch, the peak of each pressure and when it came.
  peaks_.resize(output.wall_maps ? gauges.walls.size() : 0);
}

void GaugeSeries::add(size_t k, const std::string& snapshot, const SnapshotMeta& m, const ParticleSet& p) {
  if (!(m.h > 0) || !(m.dp > 0) || !(m.mass > 0) || !(m.rho0 > 0))
    throw InputError(snapshot + ": snapshot metadata lacks h, dp, mass or rho0");
  const GaugeSet& gauges = gauges_;
  const GaugeEos& eos = eos_;
  size_t t = 0;
  for (const auto& g : gauges.points) {
    const PointReading r = evaluate(g, p, m, eos);
    tables_[t++].rows.push_back({m.time, r.pressure, r.velocity.x, r.velocity.y, r.velocity.z, r.depth,
                                 double(r.neighbours), r.pore_pressure});
  }
  for (size_t w = 0; w < gauges.walls.size(); ++w) {
    const WallForceGauge& g = gauges.walls[w];
    const WallReading r = evaluate(g, p, m, eos);
    tables_[t++].rows.push_back({m.time, r.force, r.mean_pressure, double(r.particles), r.pair_force});
    if (!output_.wall_maps) continue;
    for (const WallPatch& patch : wall_pressure_map(g, p, m, eos)) {
      Peak& e = peaks_[w][{patch.i, patch.j}];
      if (std::isnan(e.tp)) e.w = patch;
      if (patch.pressure > e.p) {
        e.p = patch.pressure;
        e.tp = m.time;
        e.w.face = patch.face;  // where the patch was then (a moving wall moves)
      }
      if (patch.pair_pressure > e.pp) {
        e.pp = patch.pair_pressure;
        e.tpp = m.time;
      }
      e.w.particles = std::max(e.w.particles, patch.particles);
    }
  }
  for (const auto& g : gauges.sections) {
    const SectionReading r = evaluate(g, p, m, k ? &prev_ : nullptr, prev_time_, &eos);
    tables_[t++].rows.push_back({m.time, r.flux, r.crossing, r.mass_flux, double(r.in_slab), double(r.crossed)});
  }
  if (!gauges.sections.empty()) {
    prev_ = p;
    prev_time_ = m.time;
  }
}

std::vector<std::string> GaugeSeries::write(const std::string& out_dir) const {
  const GaugeSet& gauges = gauges_;
  const GaugeOutput& output = output_;
  const std::vector<Table>& tables = tables_;
  const auto& peaks = peaks_;
  // Map tables: one row per patch (sorted by patch index), and the same as VTK points.
  std::vector<Table> maps;
  std::vector<std::vector<Vec3d>> map_points;
  for (size_t w = 0; w < peaks.size(); ++w) {
    Table t{gauges.walls[w].name + "_pressure_map",
            {"i", "j", "x_m", "y_m", "z_m", "peak_pressure_Pa", "peak_time_s", "peak_pair_pressure_Pa",
             "pair_peak_time_s", "particles"},
            {}};
    std::vector<Vec3d> pts;
    for (const auto& [key, e] : peaks[w]) {
      t.rows.push_back({double(e.w.i), double(e.w.j), e.w.face.x, e.w.face.y, e.w.face.z, e.p, e.tp, e.pp, e.tpp,
                        double(e.w.particles)});
      pts.push_back(e.w.face);
    }
    maps.push_back(std::move(t));
    map_points.push_back(std::move(pts));
  }
  std::vector<std::string> finals;
  for (const auto& t : tables) finals.push_back((fs::path(out_dir) / ("gauges_" + t.name + ".csv")).string());
  for (const auto& t : maps) {
    finals.push_back((fs::path(out_dir) / ("gauges_" + t.name + ".csv")).string());
    finals.push_back((fs::path(out_dir) / ("gauges_" + t.name + ".vtp")).string());
  }
  std::vector<Table> all = tables;
  all.insert(all.end(), maps.begin(), maps.end());
  if (output.h5 && !all.empty()) finals.push_back((fs::path(out_dir) / "gauges.h5").string());
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw InputError("gauges: cannot create the output folder '" + out_dir + "': " + ec.message());
  try {
    for (size_t k = 0; k < tables.size(); ++k) write_csv(temp_path(finals[k]), tables[k]);
    for (size_t w = 0; w < maps.size(); ++w) {
      const std::string& csv = finals[tables.size() + 2 * w];
      const std::string& vtp = finals[tables.size() + 2 * w + 1];
      write_csv(temp_path(csv), maps[w]);
      std::vector<std::pair<std::string, std::vector<float>>> fields;
      for (const size_t c : {5, 6, 7, 8}) {
        std::vector<float> v;
        for (const auto& row : maps[w].rows) v.push_back(float(row[c]));
        fields.emplace_back(maps[w].columns[c], std::move(v));
      }
      write_points_vtp(temp_path(vtp), map_points[w], fields,
                       "sekiryu wall pressure map '" + gauges.walls[w].name +
                           "': points on the wall surface (m); peak_pressure_Pa: fluid pressure interpolated at the "
                           "wall, peak_pair_pressure_Pa: pair force / patch area, peak over the snapshots at "
                           "peak_time_s, pair_peak_time_s (s)");
    }
    if (output.h5 && !all.empty()) write_h5(temp_path(finals.back()), all);
    publish(finals);
  } catch (...) {
    discard(finals);
    throw;
  }
  return finals;
}

std::vector<std::string> write_gauges(const std::string& run_dir, const std::string& out_dir,
                                      const GaugeSet& gauges, const GaugeEos& eos, const GaugeOutput& output) {
  GaugeSeries series(gauges, eos, output);
  process_snapshots(snapshots_of(run_dir), {&series});
  return series.write(out_dir);
}

std::vector<std::string> write_scene_gauges(const std::string& run_dir, const std::string& out_dir) {
  const std::vector<std::string> snaps = snapshots_of(run_dir);
  SnapshotMeta m;
  const ParticleSet p = read_run_snapshot(snaps.front(), &m);
  const RunGauges g = run_gauges(snaps.front(), m, p);
  if (g.set.empty()) return {};
  return write_gauges(run_dir, out_dir, g.set, g.eos, GaugeOutput{true, true});
}

std::vector<std::string> write_run_series(const std::string& run_dir, const std::string& out_dir,
                                          const VolumeOptions& volume_options, std::vector<std::string>* warnings) {
  const std::vector<std::string> snaps = snapshots_of(run_dir);
  VolumeSeries volumes(volume_options, warnings);
  std::optional<GaugeSeries> gauges;
  FunctionStage series([&](size_t k, const std::string& snap, const SnapshotMeta& m, const ParticleSet& p) {
    if (k == 0) {  // the gauges are read and checked on the first snapshot, before any row
      const RunGauges g = run_gauges(snap, m, p);
      if (!g.set.empty()) gauges.emplace(g.set, g.eos, GaugeOutput{true, true});
    }
    if (gauges) gauges->add(k, snap, m, p);
  });
  process_snapshots(snaps, {&series, &volumes});
  // The volumes are staged first and published after the gauges (which publish themselves): a
  // failure leaves neither.
  const fs::path out(out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw InputError("cannot create the output folder '" + out.string() + "': " + ec.message());
  const std::vector<std::string> vf = {(out / "volumes.csv").string(), (out / "volumes.h5").string()};
  std::vector<std::string> files;
  try {
    write_csv(temp_path(vf[0]), volumes.table());
    write_h5(temp_path(vf[1]), {volumes.table()});
    if (gauges) files = gauges->write(out_dir);
    publish(vf);
  } catch (...) {
    discard(vf);
    throw;
  }
  files.insert(files.end(), vf.begin(), vf.end());
  return files;
}

}  // namespace sekiryu::post
