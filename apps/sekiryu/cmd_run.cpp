// `sekiryu run SCENE`: simulate, write HDF5 snapshots (and VTK), report progress.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "commands.h"
#include "sekiryu/post/vtk_writer.h"
#include "sekiryu/sim/run.h"

namespace sekiryu::app {
namespace {

std::string hms(double s) {
  char b[32];
  const long t = long(std::lround(s));
  if (t >= 3600) std::snprintf(b, sizeof b, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else std::snprintf(b, sizeof b, "%ldm%02lds", t / 60, t % 60);
  return b;
}

struct RunArgs {
  std::string scene, out, device = "auto";
  double t_end = 0;
  long max_steps = 0;
  bool no_vtk = false, overwrite = false;
  std::string restart;
  size_t max_particles = kDefaultMaxParticles;
};

int run_main(const RunArgs& a) {
  namespace fs = std::filesystem;
  SceneConfig scene = load_scene(a.scene);
  if (a.no_vtk) scene.output.vtk = false;
  RunOptions opt;
  // A restart continues the run its checkpoint belongs to: RUN/snapshots/snap_NNNN.h5 -> RUN.
  const fs::path from = fs::path(a.restart).lexically_normal();
  const bool in_run = !a.restart.empty() && from.parent_path().filename() == "snapshots";
  opt.out_dir = !a.out.empty() ? a.out : in_run ? from.parent_path().parent_path().string() : ("runs/" + scene.name);
  if (opt.out_dir.empty()) opt.out_dir = ".";
  opt.device = parse_device(a.device);
  opt.t_end = a.t_end;
  opt.max_steps = a.max_steps;
  opt.restart = a.restart;
  opt.max_particles = a.max_particles;
  opt.overwrite = a.overwrite;
  const bool tty = isatty(fileno(stderr));
  RunHooks hooks;
  hooks.log = [](const std::string& s) { std::fprintf(stderr, "%s\n", s.c_str()); };
  std::unique_ptr<post::PvdSeries> pvd;
  if (scene.output.vtk) {
    // Made once the run has passed its checks, so that a refused scene leaves no folder; a
    // restart keeps the series' entries up to its checkpoint.
    hooks.on_start = [&](const SnapshotMeta& start) {
      fs::create_directories(fs::path(opt.out_dir) / "vtk");
      const std::string path = (fs::path(opt.out_dir) / "vtk" / "particles.pvd").string();
      pvd = opt.restart.empty() ? std::make_unique<post::PvdSeries>(path)
                                : std::make_unique<post::PvdSeries>(path, start.time);
    };
    hooks.on_snapshot = [&](const ParticleSet& p, const SnapshotMeta& m, const std::string&, int idx) {
      char name[64];
      std::snprintf(name, sizeof name, "particles_%04d.vtu", idx);
      post::write_vtu((fs::path(opt.out_dir) / "vtk" / name).string(), p, m);
      pvd->add(m.time, name);
    };
  }
  double last_line = -1e9;
  hooks.on_progress = [&](const Progress& p) {
    const double frac = p.t_end > 0 ? std::min(1.0, p.time / p.t_end) : 0.0;
    if (tty) {
      char bar[31];
      const int filled = int(frac * 30);
      for (int i = 0; i < 30; ++i) bar[i] = i < filled ? '#' : '.';
      bar[30] = 0;
      std::fprintf(stderr, "\r[%s] %5.1f%% t %.4f/%.4f s  step %ld  dt %.2e s  %zu particles  ETA %s ",
                   bar, 100 * frac, p.time, p.t_end, p.steps, p.dt, p.particles, hms(p.eta).c_str());
      if (frac >= 1.0) std::fprintf(stderr, "\n");
    } else if (p.wall - last_line >= 10.0 || frac >= 1.0) {
      std::fprintf(stderr, "t %.4f/%.4f s (%.1f%%) step %ld dt %.3e s particles %zu wall %s ETA %s\n",
                   p.time, p.t_end, 100 * frac, p.steps, p.dt, p.particles, hms(p.wall).c_str(),
                   hms(p.eta).c_str());
      last_line = p.wall;
    }
  };
  const RunResult r = run_scene(scene, opt, hooks);
  if (tty) std::fprintf(stderr, "\n");
  std::fprintf(stderr, "%s %ld steps to t = %.4f s in %s (%.3g particle-steps/s on %s)\n",
               r.ok ? "finished:" : "STOPPED:", r.steps, r.time, hms(r.wall).c_str(),
               r.wall > 0 ? double(r.particles) * r.steps / r.wall : 0.0, device_name(r.device));
  std::fprintf(stderr, "outputs: %s (%d HDF5 snapshots%s)\n", fs::absolute(opt.out_dir).c_str(),
               r.snapshots, scene.output.vtk ? ", ParaView series vtk/particles.pvd" : "");
  if (!r.ok) {
    std::fprintf(stderr, "sekiryu: %s\nlast good snapshot: %s\n", r.error.c_str(), r.last_snapshot.c_str());
    return 1;
  }
  return 0;
}

}  // namespace

std::function<int()> add_run(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  auto* c = app.add_subcommand("run", "Run a scene: HDF5 snapshots (+ VTK) in the output folder");
  c->add_option("scene", a->scene, "Scene file (YAML), see docs/scene.md")->required();
  c->add_option("-o,--out", a->out, "Output folder (default runs/<scene name>)");
  c->add_option("--device", a->device, "cpu, cuda or auto")->check(CLI::IsMember({"cpu", "cuda", "auto"}));
  c->add_option("--t-end", a->t_end, "Override time.end (s)")->check(CLI::PositiveNumber);
  c->add_option("--max-steps", a->max_steps, "Stop after this many steps")->check(CLI::PositiveNumber);
  c->add_flag("--no-vtk", a->no_vtk, "Write HDF5 snapshots only");
  c->add_flag("--overwrite", a->overwrite, "Replace the run in the output folder (its snapshots and series)");
  c->add_option("--restart", a->restart, "Continue from this snapshot (checkpoint) of the same scene")
      ->check(CLI::ExistingFile);
  c->add_option("--max-particles", a->max_particles, "Refuse a scene whose boxes make more particles than this")
      ->capture_default_str();
  return [a] { return run_main(*a); };
}

}  // namespace sekiryu::app
