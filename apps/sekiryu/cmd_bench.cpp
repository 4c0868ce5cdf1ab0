// `sekiryu bench`: the arguments of bench::run (sekiryu/sim/bench.h), a row per case as it
// completes, and the results as JSON.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "sekiryu/sim/bench.h"
#include "sekiryu/sim/scene.h"

namespace sekiryu::app {
namespace {

struct BenchArgs {
  bench::BenchOptions o;
  std::string device = "auto", json;
  std::string scene, out;  // --scene: a scene file to bench; --out: where --case catchment prepares
  bool prepare_only = false;
};

nlohmann::json case_json(const bench::BenchCase& r) {
  nlohmann::json j;
  j["settings"] = r.settings;
  j["case"] = r.scene_case;
  j["device"] = r.device;
  j["dp"] = r.dp;
  j["particles"] = r.particles;
  j["fluid"] = r.fluid;
  j["boundary"] = r.boundary;
  j["steps"] = r.steps;
  j["loop_wall_s"] = r.loop_wall_s;
  j["particle_steps_per_s"] = r.particle_steps_per_s;
  j["bytes_per_particle"] = r.bytes_per_particle;
  j["device_bytes"] = r.device_bytes;
  j["cell_index_bytes"] = r.cell_index_bytes;
  j["dense_cell_bytes"] = r.dense_cell_bytes;
  j["awake_share"] = r.awake_share;
  j["mean_dt_s"] = r.mean_dt_s;
  j["time_to_solution_s"] = r.time_to_solution_s;
  j["t_solution_s"] = r.t_solution_s;
  j["build_particles_s"] = r.build_particles_s;
  j["cells_per_support"] = r.cells_per_support;
  j["source"] = r.fluid;
  j["bed"] = r.bed;
  if (r.run_to_s > 0) {
    nlohmann::json run;
    run["t_s"] = r.run_to_s;
    run["t_asked_s"] = r.t_run_asked;
    run["wall_s"] = r.run_wall_s;
    run["steps"] = r.run_steps;
    run["particle_steps_per_s"] = r.run_particle_steps_per_s;
    run["active_particle_steps_per_s"] = r.run_active_particle_steps_per_s;
    run["device_bytes"] = r.run_device_bytes;
    run["cell_index_bytes"] = r.run_cell_index_bytes;
    run["activity"] = nlohmann::json::array();
    for (const auto& a : r.activity) run["activity"].push_back({a[0], a[1]});
    j["run"] = run;
  }
  const PhaseTimes& s = r.phase_s_per_step;
  j["phase_s_per_step"] = {{"sort", s.sort},
                           {"neighbours", s.neighbours},
                           {"forces", s.forces},
                           {"integrate", s.integrate},
                           {"output_one_snapshot", r.output_one_snapshot_s}};
  const PhaseTimes& f = r.phase_fraction;
  j["phase_fraction"] = {{"sort", f.sort}, {"neighbours", f.neighbours},
                         {"forces", f.forces}, {"integrate", f.integrate}};
  return j;
}

int bench_main(BenchArgs a) {
  a.o.device = parse_device(a.device);
  if (a.o.scene_case == "catchment" && a.scene.empty()) {
#ifdef SEKIRYU_HAVE_GEO
    const double dp = a.o.dp > 0 ? a.o.dp : 0.3;
    const std::string dir =
        a.out.empty() ? (std::filesystem::temp_directory_path() / "sekiryu_bench_catchment").string() : a.out;
    a.scene = prepare_catchment(dp, a.o.t_run > 0 ? a.o.t_run : 120.0, dir);
    if (a.prepare_only) return 0;
#else
    throw InputError("bench --case catchment: this sekiryu was built without GDAL, which preparing the catchment needs; "
                     "prepare it where GDAL is (`sekiryu bench --case catchment --dp DP --prepare-only --out DIR`) and "
                     "bench it here with `--scene DIR/scene/scene.yaml`");
#endif
  }
  a.o.on_run_sample = [](double t, double wall, double share) {
    std::printf("  run: t = %.4g s after %.4g s wall, %.1f%% swept\n", t, wall, 100 * share);
    std::fflush(stdout);
  };
  if (!a.scene.empty()) {
    const SceneConfig sc = load_scene(a.scene);
    a.o.dp = sc.dp;
    if (a.o.scene_case != "catchment") a.o.scene_case = sc.name;
    a.o.make_scene = [sc](double) { return bench::BenchScene{sc, build_particles(sc)}; };
  }
  std::printf("%-12s %-6s %10s %9s %12s %8s %9s %9s %10s %7s %7s %7s %7s %7s\n", "settings", "device", "particles",
              "dp(m)", "p-steps/s", "B/part", "cells(MB)", "dense(MB)", "TtS(s)", "sort%", "nbr%", "force%", "integ%", "swept%");
  const bench::BenchResult res = bench::run(a.o, [](const bench::BenchCase& r) {
    const PhaseTimes& f = r.phase_fraction;
    std::printf("%-12s %-6s %10zu %9.5f %12.4g %8.1f %9.3g %9.3g %10.4g %7.1f %7.1f %7.1f %7.1f %7.1f\n", r.settings.c_str(),
                r.device.c_str(), r.particles, r.dp, r.particle_steps_per_s, r.bytes_per_particle,
                double(r.cell_index_bytes) / 1e6, r.dense_cell_bytes / 1e6, r.time_to_solution_s, 100 * f.sort, 100 * f.neighbours, 100 * f.forces, 100 * f.integrate,
                100 * r.awake_share);
    if (r.run_to_s > 0) {
      std::printf("  run to %.4g s%s: %.4g s wall, %ld steps, %.4g particle-steps/s (all), %.4g (those that swept), %.1f MB on the "
                  "device, cell index %.3g MB; %zu source, %zu bed\n  swept share over time:",
                  r.run_to_s, r.run_to_s < r.t_run_asked * (1 - 1e-9) ? " (stopped at the wall limit)" : "", r.run_wall_s, r.run_steps, r.run_particle_steps_per_s, r.run_active_particle_steps_per_s,
                  double(r.run_device_bytes) / 1e6, double(r.run_cell_index_bytes) / 1e6, r.fluid, r.bed);
      for (const auto& s : r.activity) std::printf(" %.3g s %.1f%%;", s[0], 100 * s[1]);
      std::printf("\n");
    }
    std::fflush(stdout);
  });
  if (!a.json.empty()) {
    nlohmann::json doc;
    doc["date"] = res.date;
    doc["cpu"] = res.cpu;
    doc["threads"] = res.threads;
    doc["cuda_device"] = res.cuda_device;
    doc["results"] = nlohmann::json::array();
    for (const bench::BenchCase& r : res.results) doc["results"].push_back(case_json(r));
    const std::string tmp = a.json + ".tmp";
    std::ofstream(tmp) << doc.dump(2) << "\n";
    std::filesystem::rename(tmp, a.json);
  }
  return 0;
}

}  // namespace

std::function<int()> add_bench(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  auto* c = app.add_subcommand("bench", "Benchmark the 3-D dam break (DualSPHysics' first example), a rheology case, the field catchment or a scene");
  c->add_option("--particles", a->o.particles, "Target sizes, e.g. 1e6 4e6 (dp is refined to fit)");
  c->add_option("--dp", a->o.dp, "Particle spacing (m); default 0.0085 = 171 k particles")->check(CLI::PositiveNumber);
  c->add_option("--settings", a->o.settings, "dualsphysics, defaults or both")
      ->check(CLI::IsMember({"dualsphysics", "defaults", "both"}));
  c->add_option("--device", a->device, "cpu, cuda or auto")->check(CLI::IsMember({"cpu", "cuda", "auto"}));
  c->add_option("--steps", a->o.steps, "Timed steps")->check(CLI::PositiveNumber);
  c->add_option("--warmup", a->o.warmup, "Untimed steps first")->check(CLI::NonNegativeNumber);
  c->add_option("--t-solution", a->o.t_solution, "Simulated time for time-to-solution (s)");
  c->add_option("--json", a->json, "Write the machine-readable results here");
  c->add_option("--case", a->o.scene_case,
                 "dambreak (water), erosion (HBP debris column over an erodible Drucker-Prager bed), erosion-pore (the same "
                 "with the bed's pore pressure transported, docs/pore_pressure.md), granular "
                 "(the column as elastoplastic dry sand), granular-mui (the same with mu(I) friction) or "
                 "granular-corrected (the sand with velocity_gradient: corrected), or catchment (the field-size scene of "
                 "docs/performance.md: a 1 km gully catchment with a source and an erodible bed, prepared at --dp, "
                 "default 0.3 m; needs GDAL)")
      ->check(CLI::IsMember({"dambreak", "erosion", "erosion-pore", "granular", "granular-mui", "granular-corrected", "catchment"}));
  c->add_option("--scene", a->scene, "Bench this scene file instead of a built-in case (its dp; with --case catchment: the "
                                     "catchment prepared before, e.g. on a machine with GDAL)")
      ->check(CLI::ExistingFile);
  c->add_option("--t-run", a->o.t_run, "Also run a fresh engine to this simulated time (s): the time to solution measured, "
                                       "with the share of particles that swept their neighbours over time")
      ->check(CLI::PositiveNumber);
  c->add_option("--run-wall-limit", a->o.run_wall_limit, "Stop the --t-run run after this many wall seconds and report how far it got")
      ->check(CLI::PositiveNumber);
  c->add_option("--out", a->out, "--case catchment: prepare the catchment here (default: a folder in the temporary directory)");
  c->add_flag("--prepare-only", a->prepare_only, "--case catchment: prepare the catchment into --out and stop");
  c->add_flag("--no-output", a->o.no_output, "Skip timing a snapshot write");
  c->add_option("--cells-per-support", a->o.cells_per_support, "Override neighbours.cells_per_support")
      ->check(CLI::Range(1, 3));
  return [a] { return bench_main(*a); };
}

}  // namespace sekiryu::app
