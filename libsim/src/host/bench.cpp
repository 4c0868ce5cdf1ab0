// The benchmark (bench.h).
#include "sekiryu/sim/bench.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "sekiryu/sim/cases.h"
#include "sekiryu/sim/snapshot_io.h"

namespace sekiryu::bench {
namespace {

std::string cpu_model() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

BenchCase bench_one(double dp, bool ds, Device dev, const BenchOptions& a) {
  using clk = std::chrono::steady_clock;
  const bool granular = a.scene_case.rfind("granular", 0) == 0;
  const auto tb = clk::now();
  BenchScene made;
  if (a.make_scene) made = a.make_scene(dp);
  SceneConfig scene = a.make_scene                ? made.scene
                      : a.scene_case == "erosion" ? erosion_dambreak3d_scene(dp)
                      : a.scene_case == "erosion-pore" ? erosion_pore_dambreak3d_scene(dp)
                      : granular                  ? granular_dambreak3d_scene(dp)
                                                  : dambreak3d_scene(dp, ds);
  if (a.scene_case == "granular-mui")  // the mu(I) branch (docs/rheology.md)
    for (Material& m : scene.materials) add_glass_bead_mu_i(m);
  if (a.scene_case == "granular-corrected")  // velocity_gradient: corrected (docs/scene.md)
    for (Material& m : scene.materials) m.velocity_gradient = VelocityGradient::corrected;
  if (a.cells_per_support > 0) scene.neighbours.cells_per_support = a.cells_per_support;
  // The size is what the bench was asked for: only the lattice's own bound (2^32) applies.
  const ParticleSet p = a.make_scene ? std::move(made.particles) : build_particles(scene, UINT32_MAX);
  const double build_s = std::chrono::duration<double>(clk::now() - tb).count();
  auto e = make_engine(scene, p, dev);
  for (long i = 0; i < a.warmup; ++i) e->step();
  const double t0_sim = e->time();
  const auto t0 = clk::now();
  for (long i = 0; i < a.steps; ++i) e->step();
  e->synchronize();
  const double loop = std::chrono::duration<double>(clk::now() - t0).count();
  const double sim = e->time() - t0_sim;
  // Phase split from a second, synchronised pass (phase timers need a sync per phase).
  e->set_profiling(true);
  e->reset_phase_times();
  const long prof_steps = std::max(10L, a.steps / 2);
  for (long i = 0; i < prof_steps; ++i) e->step();
  const PhaseTimes ph = e->phase_times();
  // Output phase: one snapshot to a scratch file (skipped for huge sizes: minutes of disk).
  double out_s = -1;
  if (!a.no_output && e->size() <= 50'000'000) {
    const auto to = clk::now();
    ParticleSet out;
    e->download(out);
    const std::string tmp = (std::filesystem::temp_directory_path() / "sekiryu_bench_snap.h5").string();
    write_snapshot(tmp, out, e->meta());
    out_s = std::chrono::duration<double>(clk::now() - to).count();
    std::filesystem::remove(tmp);
  }

  const double n = double(e->size());
  BenchCase r;
  r.particles = e->size();
  r.device_bytes = e->device_bytes();
  r.cell_index_bytes = e->cell_index().bytes;
  r.dense_cell_bytes = e->cell_index().dense_bytes;
  r.awake_share = double(e->awake()) / n;
  if (a.t_run > 0) {
    // A fresh engine from t = 0 to t_run; activity sampled every 50 steps (a count pass).
    e.reset();
    auto run = make_engine(scene, p, dev);
    const auto tr = clk::now();
    double active = 0;
    const double every = a.t_run / 24;
    double next = 0;
    const auto wall = [&] { return std::chrono::duration<double>(clk::now() - tr).count(); };
    while (run->time() < a.t_run * (1 - 1e-12) && !(a.run_wall_limit > 0 && wall() > a.run_wall_limit)) {
      run->step();
      if (run->steps() % 50 == 0 || run->time() >= next) {
        const double share = double(run->awake()) / double(run->size());
        if (run->steps() % 50 == 0) active += 50.0 * share * double(run->size());
        if (run->time() >= next) {
          r.activity.push_back({run->time(), share});
          next += every;
          if (a.on_run_sample) a.on_run_sample(run->time(), wall(), share);
        }
      }
    }
    run->synchronize();
    r.run_wall_s = wall();
    r.run_to_s = run->time();
    r.t_run_asked = a.t_run;
    r.run_steps = run->steps();
    r.run_particle_steps_per_s = double(run->size()) * double(run->steps()) / r.run_wall_s;
    r.run_active_particle_steps_per_s = active / r.run_wall_s;
    r.run_device_bytes = run->device_bytes();
    r.run_cell_index_bytes = run->cell_index().bytes;
  }
  const double per_step = loop / double(a.steps);
  const double mean_dt = sim / double(a.steps);
  r.settings = ds ? "dualsphysics" : "defaults";
  r.scene_case = a.scene_case;
  r.device = device_name(dev == Device::automatic ? (cuda_available() ? Device::cuda : Device::cpu) : dev);
  r.dp = dp;
  r.fluid = p.count(Kind::fluid);
  r.bed = p.count(Kind::bed);
  r.boundary = p.size() - p.count(Kind::fluid);
  r.steps = a.steps;
  r.loop_wall_s = loop;
  r.particle_steps_per_s = n * double(a.steps) / loop;
  r.bytes_per_particle = double(r.device_bytes) / n;
  r.mean_dt_s = mean_dt;
  r.time_to_solution_s = per_step * a.t_solution / mean_dt;
  r.t_solution_s = a.t_solution;
  r.build_particles_s = build_s;
  r.cells_per_support = scene.neighbours.cells_per_support;
  const double tot = ph.total();
  r.phase_s_per_step = {ph.sort / prof_steps, ph.neighbours / prof_steps, ph.forces / prof_steps,
                        ph.integrate / prof_steps};
  r.output_one_snapshot_s = out_s;
  r.phase_fraction = {ph.sort / tot, ph.neighbours / tot, ph.forces / tot, ph.integrate / tot};
  return r;
}

}  // namespace

BenchResult run(const BenchOptions& a, const std::function<void(const BenchCase&)>& on_case) {
  std::vector<double> dps;
  if (a.dp > 0) dps.push_back(a.dp);
  for (double n : a.particles) dps.push_back(dambreak3d_dp_for(n));
  if (dps.empty()) dps.push_back(0.0085);
  std::vector<bool> settings;
  if (a.settings != "defaults" && a.scene_case == "dambreak" && !a.make_scene) settings.push_back(true);
  if (a.settings != "dualsphysics" || a.scene_case != "dambreak") settings.push_back(false);

  BenchResult res;
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
  res.date = date;
  res.cpu = cpu_model();
  res.threads = omp_get_max_threads();
  res.cuda_device = cuda_device_name();
  for (double dp : dps) {
    for (bool ds : settings) {
      res.results.push_back(bench_one(dp, ds, a.device, a));
      if (on_case) on_case(res.results.back());
    }
  }
  return res;
}

}  // namespace sekiryu::bench
