#pragma once
// The benchmark (`sekiryu bench`): particle-steps per second, bytes per particle, phase split and
// time to solution on the DualSPHysics dam break (or the erosion and granular columns), for one
// or more sizes and settings. Host API; the CLI prints the rows and writes the JSON.
#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "sekiryu/sim/engine.h"

namespace sekiryu::bench {

// A scene the caller makes (the CLI's `--case catchment`, from libterrain) in place of a built-in
// case, at a dp.
struct BenchScene {
  SceneConfig scene;
  ParticleSet particles;
};

struct BenchOptions {
  std::vector<double> particles;  // target sizes; with dp empty: the reference dp
  double dp = 0;
  std::string settings = "both";  // dualsphysics, defaults or both (dambreak only)
  Device device = Device::automatic;
  long steps = 100, warmup = 10;
  double t_solution = 1.5;        // simulated time for time-to-solution (s)
  bool no_output = false;         // skip timing a snapshot write
  int cells_per_support = 0;      // > 0: overrides neighbours.cells_per_support
  std::string scene_case = "dambreak";  // "erosion": rheology + erodible bed; "granular": elastoplastic
  std::function<BenchScene(double dp)> make_scene;  // set: this scene, named scene_case
  // > 0: after the timed steps, a fresh engine runs to this simulated time: the time to solution
  // measured, not extrapolated, with the activity share sampled along the way.
  double t_run = 0;
  double run_wall_limit = 0;  // > 0: the run to t_run stops after this many wall seconds (it reports how far it got)
  // Sees each activity sample of the run to t_run as it is taken: (t s, wall s, share).
  std::function<void(double, double, double)> on_run_sample;
};

// One size and setting. Phases in s per step from a second, synchronised pass.
struct BenchCase {
  std::string settings;  // "dualsphysics" or "defaults"
  std::string scene_case;
  std::string device;
  double dp = 0;
  size_t particles = 0, fluid = 0, boundary = 0;
  long steps = 0;
  double loop_wall_s = 0, particle_steps_per_s = 0, bytes_per_particle = 0;
  size_t device_bytes = 0;
  size_t cell_index_bytes = 0;  // the compact cell index after the last step (in device_bytes)
  double dense_cell_bytes = 0;  // a dense grid over the domain's bounding box, for comparison
  double awake_share = 1;       // neighbours.activity: particles that swept their neighbours, last step
  double mean_dt_s = 0, time_to_solution_s = 0, t_solution_s = 0, build_particles_s = 0;
  int cells_per_support = 0;
  PhaseTimes phase_s_per_step;  // sort, neighbours, forces, integrate
  double output_one_snapshot_s = -1;  // -1: not timed
  PhaseTimes phase_fraction;
  size_t bed = 0;  // held bed particles of the scene (in `boundary`)
  // t_run > 0: the run to t_run (wall s, steps), its rate counting all particles and counting only
  // those that swept their neighbours (sampled every 50 steps), and the share that swept over time.
  double run_to_s = 0, run_wall_s = 0, t_run_asked = 0;
  long run_steps = 0;
  double run_particle_steps_per_s = 0, run_active_particle_steps_per_s = 0;
  size_t run_device_bytes = 0, run_cell_index_bytes = 0;
  std::vector<std::array<double, 2>> activity;  // (t s, share)
};

struct BenchResult {
  std::string date;  // UTC, YYYY-MM-DD
  std::string cpu;   // /proc/cpuinfo model name
  int threads = 0;   // OpenMP
  std::string cuda_device;
  std::vector<BenchCase> results;
};

// Runs every (dp, settings) case in order; on_case, if set, sees each as it completes.
BenchResult run(const BenchOptions& o, const std::function<void(const BenchCase&)>& on_case = {});

}  // namespace sekiryu::bench
