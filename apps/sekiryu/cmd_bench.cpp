// `sekiryu bench`: particle-steps per second, bytes per particle, phase split and time to
// solution on the DualSPHysics dam break, for one or more sizes and settings.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>
#include <omp.h>

#include "commands.h"
#include "sekiryu/sim/cases.h"
#include "sekiryu/sim/engine.h"
#include "sekiryu/sim/snapshot_io.h"

namespace sekiryu::app {
namespace {

struct BenchArgs {
  std::vector<double> particles;  // targets; empty: the reference dp
  double dp = 0;
  std::string settings = "both", device = "auto", json;
  long steps = 100, warmup = 10;
  double t_solution = 1.5;
  bool no_output = false;
  int cells_per_support = 0;
  std::string scene_case = "dambreak";  // "erosion": rheology + erodible bed; "granular": elastoplastic
};

std::string cpu_model() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

nlohmann::json bench_one(double dp, bool ds, Device dev, const BenchArgs& a) {
  using clk = std::chrono::steady_clock;
  const bool granular = a.scene_case.rfind("granular", 0) == 0;
  SceneConfig scene = a.scene_case == "erosion" ? erosion_dambreak3d_scene(dp)
                      : granular                ? granular_dambreak3d_scene(dp)
                                                : dambreak3d_scene(dp, ds);
  if (a.scene_case == "granular-mui")  // the mu(I) branch (docs/rheology.md)
    for (Material& m : scene.materials) add_glass_bead_mu_i(m);
  if (a.scene_case == "granular-corrected")  // velocity_gradient: corrected (docs/scene.md)
    for (Material& m : scene.materials) m.velocity_gradient = VelocityGradient::corrected;
  if (a.cells_per_support > 0) scene.neighbours.cells_per_support = a.cells_per_support;
  const auto tb = clk::now();
  const ParticleSet p = build_particles(scene);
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
  const double per_step = loop / double(a.steps);
  const double mean_dt = sim / double(a.steps);
  nlohmann::json j;
  j["case"] = "dambreak-3d";
  j["settings"] = ds ? "dualsphysics" : "defaults";
  j["case"] = a.scene_case;
  j["device"] = device_name(e->device());
  j["dp"] = dp;
  j["particles"] = e->size();
  j["fluid"] = p.count(Kind::fluid);
  j["boundary"] = p.size() - p.count(Kind::fluid);
  j["steps"] = a.steps;
  j["loop_wall_s"] = loop;
  j["particle_steps_per_s"] = n * double(a.steps) / loop;
  j["bytes_per_particle"] = double(e->device_bytes()) / n;
  j["device_bytes"] = e->device_bytes();
  j["mean_dt_s"] = mean_dt;
  j["time_to_solution_s"] = per_step * a.t_solution / mean_dt;
  j["t_solution_s"] = a.t_solution;
  j["build_particles_s"] = build_s;
  j["cells_per_support"] = scene.neighbours.cells_per_support;
  const double tot = ph.total();
  j["phase_s_per_step"] = {{"sort", ph.sort / prof_steps},
                           {"neighbours", ph.neighbours / prof_steps},
                           {"forces", ph.forces / prof_steps},
                           {"integrate", ph.integrate / prof_steps},
                           {"output_one_snapshot", out_s}};
  j["phase_fraction"] = {{"sort", ph.sort / tot}, {"neighbours", ph.neighbours / tot},
                         {"forces", ph.forces / tot}, {"integrate", ph.integrate / tot}};
  return j;
}

int bench_main(const BenchArgs& a) {
  const Device dev = parse_device(a.device);
  std::vector<double> dps;
  if (a.dp > 0) dps.push_back(a.dp);
  for (double n : a.particles) dps.push_back(dambreak3d_dp_for(n));
  if (dps.empty()) dps.push_back(0.0085);
  std::vector<bool> settings;
  if (a.settings != "defaults" && a.scene_case == "dambreak") settings.push_back(true);
  if (a.settings != "dualsphysics" || a.scene_case != "dambreak") settings.push_back(false);

  nlohmann::json doc;
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
  doc["date"] = date;
  doc["cpu"] = cpu_model();
  doc["threads"] = omp_get_max_threads();
  doc["cuda_device"] = cuda_device_name();
  doc["results"] = nlohmann::json::array();
  std::printf("%-12s %-6s %10s %9s %12s %8s %10s %7s %7s %7s %7s\n", "settings", "device", "particles",
              "dp(m)", "p-steps/s", "B/part", "TtS(s)", "sort%", "nbr%", "force%", "integ%");
  for (double dp : dps) {
    for (bool ds : settings) {
      const nlohmann::json r = bench_one(dp, ds, dev, a);
      doc["results"].push_back(r);
      const auto& f = r["phase_fraction"];
      std::printf("%-12s %-6s %10zu %9.5f %12.4g %8.1f %10.4g %7.1f %7.1f %7.1f %7.1f\n",
                  r["settings"].get<std::string>().c_str(), r["device"].get<std::string>().c_str(),
                  r["particles"].get<size_t>(), dp, r["particle_steps_per_s"].get<double>(),
                  r["bytes_per_particle"].get<double>(), r["time_to_solution_s"].get<double>(),
                  100 * f["sort"].get<double>(), 100 * f["neighbours"].get<double>(),
                  100 * f["forces"].get<double>(), 100 * f["integrate"].get<double>());
      std::fflush(stdout);
    }
  }
  if (!a.json.empty()) {
    const std::string tmp = a.json + ".tmp";
    std::ofstream(tmp) << doc.dump(2) << "\n";
    std::filesystem::rename(tmp, a.json);
  }
  return 0;
}

}  // namespace

std::function<int()> add_bench(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  auto* c = app.add_subcommand("bench", "Benchmark the 3-D dam break (DualSPHysics' first example)");
  c->add_option("--particles", a->particles, "Target sizes, e.g. 1e6 4e6 (dp is refined to fit)");
  c->add_option("--dp", a->dp, "Particle spacing (m); default 0.0085 = 171 k particles")->check(CLI::PositiveNumber);
  c->add_option("--settings", a->settings, "dualsphysics, defaults or both")
      ->check(CLI::IsMember({"dualsphysics", "defaults", "both"}));
  c->add_option("--device", a->device, "cpu, cuda or auto")->check(CLI::IsMember({"cpu", "cuda", "auto"}));
  c->add_option("--steps", a->steps, "Timed steps")->check(CLI::PositiveNumber);
  c->add_option("--warmup", a->warmup, "Untimed steps first")->check(CLI::NonNegativeNumber);
  c->add_option("--t-solution", a->t_solution, "Simulated time for time-to-solution (s)");
  c->add_option("--json", a->json, "Write the machine-readable results here");
  c->add_option("--case", a->scene_case,
                 "dambreak (water), erosion (HBP debris column over an erodible Drucker-Prager bed), granular "
                 "(the column as elastoplastic dry sand), granular-mui (the same with mu(I) friction) or "
                 "granular-corrected (the sand with velocity_gradient: corrected)")
      ->check(CLI::IsMember({"dambreak", "erosion", "granular", "granular-mui", "granular-corrected"}));
  c->add_flag("--no-output", a->no_output, "Skip timing a snapshot write");
  c->add_option("--cells-per-support", a->cells_per_support, "Override neighbours.cells_per_support")
      ->check(CLI::Range(1, 3));
  return [a] { return bench_main(*a); };
}

}  // namespace sekiryu::app
