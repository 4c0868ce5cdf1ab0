// Timings of export and render on synthetic snapshots (docs/performance.md, "Products"); not a
// test: DISABLED_ so CI skips it. Run:
//   SEKIRYU_BENCH_PARTICLES=150000 post_tests --gtest_also_run_disabled_tests --gtest_filter='*Bench*'
// A slope z = 0.2 x with 2 boundary layers under it and a fluid lobe on it, moving at 1 m/s.
// SEKIRYU_BENCH_KEEP=DIR writes the run (DIR/run: scene.yaml + snapshots/snap_0000.h5) there and
// keeps it, so `sekiryu export` / `render` can be timed on it (scripts/device_run_post.sh).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "post/synthetic.h"
#include "sekiryu/post/export.h"
#include "sekiryu/sim/snapshot_io.h"
#ifdef SEKIRYU_HAVE_RENDER
#include "sekiryu/post/render.h"
#endif

namespace sekiryu::post {
namespace {

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// ~n particles: a plane of a x 0.8a (2 layers) and a lobe over its middle 0.6a x 0.6a, `layers` deep.
ParticleSet slope(size_t n, double dp) {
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

TEST(DISABLED_Bench, ExportAndRender) {
  const char* env = std::getenv("SEKIRYU_BENCH_PARTICLES");
  const size_t n = env ? size_t(std::atof(env)) : 150000;
  const double dp = 0.05;
  TempDir tmp("bench");
  const char* keep = std::getenv("SEKIRYU_BENCH_KEEP");
  const fs::path run = keep ? fs::path(keep) / "run" : tmp.path / "run";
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
    if (std::string(what) == "level-set" && std::getenv("SEKIRYU_BENCH_NO_VDB")) continue;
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

}  // namespace
}  // namespace sekiryu::post
