// Off-screen images of synthetic snapshots: the requested size, not blank, the flow colour
// exactly where the flow is (a known colour-map value) and the grey hillshade elsewhere; a
// series gives one PNG per snapshot and an MP4; bad input writes nothing.
#ifdef SEKIRYU_HAVE_RENDER
#include <gtest/gtest.h>

#include <fstream>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "post/synthetic.h"
#include "sekiryu/post/render.h"
#include "sekiryu/sim/scene.h"
#include "sekiryu/sim/snapshot_io.h"

// Cairo's text goes through fontconfig, which keeps its pattern cache to the end of the
// process; Mesa's software driver (swrast_dri.so, llvmpipe) drops a 128-byte realloc'd buffer of
// its own on some hosts (this on the 2026-12-20 CI host, an AVX2 AMD EPYC; earlier hosts passed), with no
// frame of ours in the (driver-truncated) stack; the EGL context is kept for the process by design (egl_gl.cpp).
// LeakSanitizer (the asan preset) would report both. Read by LSan only.
extern "C" const char* __lsan_default_suppressions() { return "leak:libfontconfig\nleak:swrast_dri.so\n"; }

namespace sekiryu::post {
namespace {

int chroma(const uint8_t* px) { return std::max({px[0], px[1], px[2]}) - std::min({px[0], px[1], px[2]}); }

// Pixels of the map at world points on a regular lattice over [x0, x1] x [y0, y1].
template <class F>
void for_points(const FrameInfo& fi, double x0, double x1, double y0, double y1, F f) {
  for (int j = 0; j <= 6; ++j)
    for (int i = 0; i <= 6; ++i) {
      const double x = x0 + (x1 - x0) * i / 6, y = y0 + (y1 - y0) * j / 6;
      const auto p = fi.to_pixel(x, y);
      f(x, y, int(p[0]), int(p[1]));
    }
}

TEST(Render, MapOfSlabHasFlowColourOnlyOverTheFlow) {
  const Plane pl;  // flow over [0.5, 2.5] x [0.5, 1.5], terrain [0, 3] x [0, 2]
  RenderOptions o;
  o.width = 400;
  o.height = 300;
  FrameInfo fi;
  const Image img = render_state(pl.make(), meta_for(pl.dp, 1.5), o, &fi);
  ASSERT_EQ(img.width, 400);
  ASSERT_EQ(img.height, 300);
  // Not blank: the pixels spread.
  double mean = 0, var = 0;
  for (size_t i = 0; i < img.rgba.size(); i += 4) mean += img.rgba[i + 1];
  mean /= img.rgba.size() / 4;
  for (size_t i = 0; i < img.rgba.size(); i += 4) var += (img.rgba[i + 1] - mean) * (img.rgba[i + 1] - mean);
  EXPECT_GT(std::sqrt(var / (img.rgba.size() / 4)), 20.0);
  // A uniform 0.5 m slab with the automatic range is the top of viridis (253, 231, 37), lit
  // flat: x (0.6 + 0.4 cos 45deg) = 0.883.
  const double lit_flow = 0.6 + 0.4 * std::sqrt(0.5), lit_terrain = 0.25 + 0.75 * std::sqrt(0.5);
  const double margin = 3 * fi.cell;
  int flow_points = 0;
  for_points(fi, 0.5 + margin, 2.5 - margin, 0.5 + margin, 1.5 - margin, [&](double x, double y, int c, int r) {
    const uint8_t* px = img.at(c, r);
    EXPECT_NEAR(px[0], 253 * lit_flow, 4) << "flow at " << x << ", " << y;
    EXPECT_NEAR(px[1], 231 * lit_flow, 4) << "flow at " << x << ", " << y;
    EXPECT_NEAR(px[2], 37 * lit_flow, 4) << "flow at " << x << ", " << y;
    ++flow_points;
  });
  EXPECT_EQ(flow_points, 49);
  // Dry terrain around the slab (strips between the flow's edge and the terrain's): grey.
  // Cloud-in-cell spreads the edge particles' volume into the next cell: keep two cells away.
  const double e = 2 * fi.cell;
  for (const auto& [x0, x1, y0, y1] : {std::array<double, 4>{0.05, 0.5 - e, 0.05, 1.95}, {2.5 + e, 2.95, 0.05, 1.95},
                                       {0.05, 2.95, 0.05, 0.5 - e}, {0.05, 2.95, 1.5 + e, 1.95}})
    for_points(fi, x0, x1, y0, y1, [&](double x, double y, int c, int r) {
      const uint8_t* px = img.at(c, r);
      EXPECT_LE(chroma(px), 2) << "terrain at " << x << ", " << y;
      EXPECT_NEAR(px[0], 208 * lit_terrain, 3) << "terrain at " << x << ", " << y;
    });
  // Outside the terrain: the background, and no flow colour anywhere in the map area except
  // over the slab (its footprint plus a cell where the surface meets the terrain).
  const uint8_t* bg = img.at(fi.viewport[0] + 2, fi.viewport[1] + 2);
  EXPECT_EQ(bg[0], 250);
  int coloured_outside = 0, coloured_inside = 0;
  for (int r = fi.viewport[1]; r < fi.viewport[1] + fi.viewport[3]; ++r)
    for (int c = fi.viewport[0]; c < fi.viewport[0] + fi.viewport[2]; ++c) {
      const double x = fi.world[0] + (c + 0.5 - fi.viewport[0]) / fi.viewport[2] * (fi.world[1] - fi.world[0]);
      const double y = fi.world[3] - (r + 0.5 - fi.viewport[1]) / fi.viewport[3] * (fi.world[3] - fi.world[2]);
      const bool near_flow = x > 0.5 - fi.cell && x < 2.5 + fi.cell && y > 0.5 - fi.cell && y < 1.5 + fi.cell;
      if (chroma(img.at(c, r)) > 30) (near_flow ? coloured_inside : coloured_outside)++;
    }
  EXPECT_EQ(coloured_outside, 0);
  // The slab's footprint grown by one cell all round (cloud-in-cell puts the edge particles'
  // volume partly into the next cell, above the default threshold dp/2), in pixels.
  const double px_per_m = fi.viewport[2] / (fi.world[1] - fi.world[0]);
  const double drawn = (2.0 + 2 * fi.cell) * (1.0 + 2 * fi.cell);
  std::printf("  map %dx%d, cell %.3f m: flow-coloured area %.4f m2 for %.4f m2 (footprint + 1 cell), %+.2f%%; "
              "outside: %d px\n", img.width, img.height, fi.cell, coloured_inside / (px_per_m * px_per_m), drawn,
              100 * (coloured_inside / (drawn * px_per_m * px_per_m) - 1), coloured_outside);
  EXPECT_NEAR(coloured_inside / (drawn * px_per_m * px_per_m), 1.0, 0.03);
}

TEST(Render, MaterialsGetTheirCategoryColours) {
  const Plane pl;
  ParticleSet p = pl.make();
  for (size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == uint8_t(Kind::fluid) && p.pos[i].x > 1.5) p.material[i] = 1;
  RenderOptions o;
  o.width = 320;
  o.height = 240;
  o.colour = RenderColour::material;
  o.material_names = {"mud", "gravel"};
  FrameInfo fi;
  const Image img = render_state(p, meta_for(pl.dp, 0), o, &fi);
  const double lit = 0.6 + 0.4 * std::sqrt(0.5);
  const auto a = fi.to_pixel(0.9, 1.0), b = fi.to_pixel(2.1, 1.0);
  const uint8_t* pa = img.at(int(a[0]), int(a[1]));
  const uint8_t* pb = img.at(int(b[0]), int(b[1]));
  EXPECT_NEAR(pa[0], 31 * lit, 4);  // tab10 blue
  EXPECT_NEAR(pa[2], 180 * lit, 4);
  EXPECT_NEAR(pb[0], 255 * lit, 4);  // tab10 orange
  EXPECT_NEAR(pb[2], 14 * lit, 4);
}

TEST(Render, ObliqueViewShowsTheFlow) {
  const Plane pl;
  RenderOptions o;
  o.width = 320;
  o.height = 200;
  o.view = RenderView::oblique;
  o.colour = RenderColour::speed;
  const Image img = render_state(pl.make(true, {1.5f, 0, 0}), meta_for(pl.dp, 0), o);
  ASSERT_EQ(img.width, 320);
  ASSERT_EQ(img.height, 200);
  int coloured = 0, grey = 0;
  for (int r = 0; r < img.height; ++r)
    for (int c = 0; c < img.width * 6 / 7 - 10; ++c) {  // left of the colour bar
      const uint8_t* px = img.at(c, r);
      if (chroma(px) > 60) ++coloured;
      else if (chroma(px) < 3 && px[0] < 240) ++grey;
    }
  EXPECT_GT(coloured, 2000);
  EXPECT_GT(grey, 2000);
}

TEST(Render, SeriesGivesFramesAndMovieAndBadInputWritesNothing) {
  const Plane pl;
  TempDir tmp("render");
  const fs::path run = tmp.path / "run";
  fs::create_directories(run / "snapshots");
  for (int k = 0; k < 3; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "snap_%04d.h5", k);
    write_snapshot((run / "snapshots" / name).string(), pl.make(true, {0, 0, 0}, 0.2 * (k + 1)),
                   meta_for(pl.dp, 0.5 * k));
  }
  RenderRunOptions o;
  o.render.width = 240;
  o.render.height = 180;
  o.snapshots = {"7"};
  o.out_dir = (tmp.path / "img").string();
  EXPECT_THROW(render_run(run.string(), o), InputError);
  EXPECT_FALSE(fs::exists(tmp.path / "img"));
  o.snapshots.clear();
  const RenderRunResult one = render_run(run.string(), o);  // default: the last snapshot
  ASSERT_EQ(one.images.size(), 1u);
  EXPECT_EQ(fs::path(one.images[0]).filename(), "snap_0002_map_depth.png");
  const Image back = read_png(one.images[0]);
  EXPECT_EQ(back.width, 240);
  EXPECT_EQ(back.height, 180);
  o.all = true;
  const RenderRunResult all = render_run(run.string(), o);
  EXPECT_EQ(all.images.size(), 3u);
  for (const auto& e : fs::directory_iterator(tmp.path / "img"))
    EXPECT_EQ(e.path().string().find(".part."), std::string::npos) << e.path();
  // A given range renders in one pass (each snapshot read once); a bad snapshot late in the
  // series still leaves no frame behind.
  RenderRunOptions given = o;
  given.render.range_lo = 0;
  given.render.range_hi = 1;
  given.movie = false;
  given.out_dir = (tmp.path / "img_range").string();
  EXPECT_EQ(render_run(run.string(), given).images.size(), 3u);
  std::ofstream(run / "snapshots" / "snap_0003.h5") << "not HDF5";
  given.out_dir = (tmp.path / "img_bad").string();
  EXPECT_THROW(render_run(run.string(), given), InputError);
  if (fs::exists(given.out_dir)) {
    EXPECT_TRUE(fs::is_empty(given.out_dir));
  }
  fs::remove(run / "snapshots" / "snap_0003.h5");
  if (std::system("command -v ffmpeg > /dev/null 2>&1") == 0) {
    ASSERT_FALSE(all.movie.empty());
    EXPECT_GT(fs::file_size(all.movie), 1000u);
  } else {
    EXPECT_TRUE(all.movie.empty());
    EXPECT_FALSE(all.warnings.empty());
  }
}

}  // namespace
}  // namespace sekiryu::post
#endif
