// Post-processing measurements (post_cases.h).
#include "cases/post_cases.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "post/synthetic.h"
#include "sekiryu/post/gauges.h"
#include "sekiryu/sim/engine.h"
#include "sekiryu/sim/snapshot_io.h"
#include "support/sim_helpers.h"
#ifdef SEKIRYU_HAVE_GEO
#include "sekiryu/post/export.h"
#endif
#ifdef SEKIRYU_HAVE_RENDER
#include "sekiryu/post/render.h"
#endif

namespace sekiryu::cases {

WallForce hydrostatic_wall_pair_force(long steps) {
  const SceneConfig s = test::hydrostatic_tank_scene(IntegratorKind::symplectic);
  auto e = make_engine(s, build_particles(s), Device::cpu);
  for (long k = 0; k < steps; ++k) e->step();
  ParticleSet p;
  e->download(p);
  const double dp = s.dp;
  double top = -1e9;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == 0 && std::abs(p.pos[i].x - 0.3) < 0.1) top = std::max(top, p.pos[i].z);
  const double H = top, exact = 0.5 * s.eos.rho0 * 9.81 * H * H;
  const post::WallForceGauge g{"left", {-0.5 * dp, -1, 0.5 * dp}, {0.5 * dp, 1, 1.0}, {-1, 0, 0}};
  const post::WallReading r = post::evaluate(g, p, e->meta(), post::GaugeEos{e->derived().c0, s.eos.gamma});
  // The first layer alone: the pair force reaches 2h = 2.6 dp into the wall, so take 3 layers.
  const post::WallForceGauge g3{"left3", {-2.5 * dp, -1, 0.5 * dp}, {0.5 * dp, 1, 1.0}, {-1, 0, 0}};
  const post::WallReading r3 = post::evaluate(g3, p, e->meta(), post::GaugeEos{e->derived().c0, s.eos.gamma});
  std::printf("  t %.3f s, H %.4f m, rho g H^2/2 %.1f N/m: DBC p dp %.1f (%+.1f%%), pair (layer 1) %.1f (%+.1f%%), "
              "pair (3 layers) %.1f (%+.1f%%)\n", e->time(), H, exact, r.force, 100 * (r.force - exact) / exact,
              r.pair_force, 100 * (r.pair_force - exact) / exact, r3.pair_force, 100 * (r3.pair_force - exact) / exact);
  return {e->time(), H, exact, r.force, r.pair_force, r3.pair_force};
}

#ifdef SEKIRYU_HAVE_GEO
namespace {

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// ~n particles: a plane of a x 0.8a (2 layers) and a lobe over its middle 0.6a x 0.6a, `layers` deep.
// A slope z = 0.2 x with 2 boundary layers under it and a fluid lobe on it, moving at 1 m/s.
ParticleSet slope(size_t n, double dp) {
  using post::add;
  // Fluid dominates: layers (0.36 a^2 / dp^2) = n with layers = 0.04 a / dp (4% of the width deep).
  const double a = std::cbrt(double(n) * dp * dp * dp / (0.04 * 0.36));
  const double lx = std::max(a, 20 * dp), ly = 0.8 * lx;
  const int nx = int(lx / dp), ny = int(ly / dp);
  const size_t plane = size_t(nx) * ny * 2;
  const double cols = 0.36 * double(nx) * double(nx);
  const int layers = std::max(1, int(std::lround((double(n) - double(plane)) / cols)));
  ParticleSet p;
  p.pos.reserve(n * 11 / 10);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = (i + 0.5) * dp, y = (j + 0.5) * dp, z = 0.2 * x;
      for (int k = 0; k < 2; ++k) add(p, {x, y, z - (k + 0.5) * dp}, Kind::boundary_fixed);
      if (x < 0.2 * lx || x > 0.8 * lx || std::abs(y - 0.5 * ly) > 0.3 * lx) continue;
      for (int k = 0; k < layers; ++k) add(p, {x, y, z + (k + 0.5) * dp}, Kind::fluid, {1, 0, 0.2f});
    }
  return p;
}

}  // namespace

void bench_products(size_t n, const std::string& keep_dir, bool no_vdb) {
  using namespace post;
  const double dp = 0.05;
  TempDir tmp("bench");
  const fs::path run = !keep_dir.empty() ? fs::path(keep_dir) / "run" : tmp.path / "run";
  fs::create_directories(run / "snapshots");
  // A scene beside the snapshot: c0 for max-pressure (the run has no georef: no CRS).
  const std::string scene = (run / "scene.yaml").string();
  std::ofstream(scene) << "dimension: 3\ndp: " << dp << "\ntime: {end: 10}\nparticles: snapshots/snap_0000.h5\n"
                          "eos: {c0: 20}\n";
  auto t = std::chrono::steady_clock::now();
  const ParticleSet p = slope(n, dp);
  const SnapshotMeta m = meta_for(dp, 10, scene);
  write_snapshot((run / "snapshots/snap_0000.h5").string(), p, m);
  std::printf("particles %zu (fluid %zu), snapshot %.1f MB, generate + write %.2f s\n", p.size(),
              p.count(Kind::fluid), double(fs::file_size(run / "snapshots/snap_0000.h5")) / 1e6, since(t));
  t = std::chrono::steady_clock::now();
  SnapshotMeta mm;
  const ParticleSet back = read_snapshot((run / "snapshots/snap_0000.h5").string(), &mm);
  std::printf("read_snapshot %.2f s\n", since(t));
  for (const char* what : {"deposit,max-depth,max-speed,max-impact,arrival,extent", "max-pressure", "erosion-depth",
                           "volumes", "terrain", "level-set"}) {
    ExportOptions o;
    o.what = {what};
    o.out_dir = (tmp.path / "out").string();
    if (std::string(what) == "level-set" && no_vdb) continue;
    if (std::string(what) == "level-set" &&
        std::none_of(products().begin(), products().end(), [](const ProductInfo& pi) { return std::string(pi.name) == "level-set"; }))
      continue;
    t = std::chrono::steady_clock::now();
    const ExportResult r = export_run(run.string(), o);
    std::printf("export %-55s %7.2f s (grid %d x %d)\n", what, since(t), r.grid.nx, r.grid.ny);
  }
#ifdef SEKIRYU_HAVE_RENDER
  t = std::chrono::steady_clock::now();
  const std::string dev = render_device();
  std::printf("EGL context %.2f s (%s)\n", since(t), dev.c_str());
  for (const auto view : {RenderView::map, RenderView::oblique}) {
    RenderRunOptions o;
    o.render.width = 1920;
    o.render.height = 1080;
    o.render.view = view;
    o.out_dir = (tmp.path / "img").string();
    t = std::chrono::steady_clock::now();
    const RenderRunResult r = render_run(run.string(), o);
    std::printf("render %-8s 1920x1080: total %.2f s (read %.2f, bin + draw %.2f, png %.2f) on %s\n",
                view == RenderView::map ? "map" : "oblique", since(t), r.seconds_read, r.seconds_render,
                r.seconds_write, r.device.c_str());
  }
#endif
}
#else
void bench_products(size_t, const std::string&, bool) {
  throw std::runtime_error("bench-products needs a build with GDAL (SEKIRYU_GEO)");
}
#endif

}  // namespace sekiryu::cases
