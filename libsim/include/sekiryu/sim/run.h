#pragma once
// The run driver: the one time loop with its triggers (snapshots every output.every of
// simulated time, progress every wall second) around Engine::step.
#include <functional>
#include <string>
#include <vector>

#include "sekiryu/sim/engine.h"

namespace sekiryu {

// A run writes at most this many snapshots (time.end / output.every + 1): a typo in output.every
// is refused before the run instead of filling the disk or looping.
inline constexpr double kMaxSnapshots = 100'000;

struct RunOptions {
  std::string out_dir;       // snapshots go to out_dir/snapshots/snap_NNNN.h5
  Device device = Device::automatic;
  double t_end = 0;          // s; 0: the scene's time.end
  long max_steps = 0;        // 0: unlimited
  std::string restart;       // snapshot to continue from (its time, step and particles)
  size_t max_particles = kDefaultMaxParticles;  // a scene whose boxes make more is refused
  // An out_dir that holds a run's snapshots is refused unless this is set (its snapshots and
  // series are then removed first) or the run continues it (restart).
  bool overwrite = false;
};

struct Progress {
  double time, t_end, dt, wall, eta;
  long steps;
  size_t particles;
};

struct RunHooks {
  // After each snapshot file is written (e.g. for VTK output).
  std::function<void(const ParticleSet&, const SnapshotMeta&, const std::string& snapshot_path, int index)>
      on_snapshot;
  std::function<void(const Progress&)> on_progress;
  std::function<void(const std::string&)> log;
  // Once the run is checked and its folder ready, before the first snapshot, with the state it
  // starts from (a restart's checkpoint: its time).
  std::function<void(const SnapshotMeta& start)> on_start;
};

struct RunResult {
  bool ok = true;
  std::string error;          // SimulationError message if !ok
  std::string last_snapshot;  // last good snapshot on disk
  int snapshots = 0;
  long steps = 0;
  double time = 0, wall = 0;
  size_t particles = 0;
  Device device = Device::cpu;
};

// Throws InputError before anything is written on a bad scene or options (too many particles or
// snapshots, an existing run folder without overwrite).
RunResult run_scene(const SceneConfig& scene, const RunOptions& opt, const RunHooks& hooks);

// The first output time k * every (k >= 1) after t, without stepping through the ones before
// (a restart late in a run of tiny `every`).
double next_output_time(double t, double every);

// RUN/outflow.csv, which run_scene writes with outflow (docs/products.md, "Outflow"): its header,
// and per row what its readers use (the restart, the erosion rasters) with the row's text.
inline constexpr const char* kOutflowCsvHeader =
    "time_s,id,material,kind,release,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,reason,volume_m3,mass_kg";
struct OutflowRow {
  double time = 0;
  uint32_t id = 0;
  std::string material, release;  // release: none, entrained, bed_failure
  std::string line;
};
// Empty without the file; rows that do not have the header's fields are skipped.
std::vector<OutflowRow> read_outflow_csv(const std::string& path);

}  // namespace sekiryu
