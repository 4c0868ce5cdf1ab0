#pragma once
// Off-screen images of a run (docs/products.md, "Images"): shaded terrain, the flow coloured by
// depth, speed or material, with colour bar, scale bar, north arrow and time label; a PNG per
// snapshot and an MP4 (ffmpeg) for a series. OpenGL 3.3 core through EGL (the NVIDIA device
// platform when there is one, else Mesa's surfaceless llvmpipe) and Cairo for the 2-D overlays.
// Built with SEKIRYU_RENDER (SEKIRYU_HAVE_RENDER is defined then); no GL or Cairo types here.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sekiryu/sim/particles.h"

namespace sekiryu::post {

enum class RenderColour { depth, speed, material };
enum class RenderView { map, oblique };
// "depth"/"speed"/"material", "map"/"oblique"; other names throw InputError listing the valid ones.
RenderColour render_colour_from_name(const std::string& name);
RenderView render_view_from_name(const std::string& name);
// "WxH" (16..8192 each); throws InputError naming the value.
std::array<int, 2> parse_size(const std::string& wxh);

struct RenderOptions {
  RenderColour colour = RenderColour::depth;
  RenderView view = RenderView::map;
  int width = 1280, height = 960;       // px
  double threshold = -1;                // m; cells with column depth above it are drawn as flow; < 0: dp / 2
  double range_lo = 0, range_hi = 0;    // colour-bar range; lo == hi: 0 .. the maximum over the frames
  std::vector<std::string> material_names;  // colour-bar labels for `material` (else "material k")
};

// A rendered frame in memory: RGBA, row 0 at the top.
struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;
  const uint8_t* at(int x, int y) const { return &rgba[(size_t(y) * width + x) * 4]; }
};

// Where the map lies in the image (map view): pixel (column, row from the top) of a world (x, y).
struct FrameInfo {
  std::array<double, 4> world{};     // x0, x1, y0, y1 shown in the map area (map view)
  std::array<int, 4> viewport{};     // px, x0, y0 (from the top), width, height of the map area
  double cell = 0;                   // m, the render grid's cell
  std::array<double, 2> to_pixel(double x, double y) const;
};

// One particle state to an image. Throws InputError for a 2-D snapshot or one without boundary
// particles, std::runtime_error when no EGL/GL 3.3 context can be made.
Image render_state(const ParticleSet& p, const SnapshotMeta& meta, const RenderOptions& o, FrameInfo* info = nullptr);
// PNG through Cairo, to a temporary name and renamed.
void write_png(const std::string& path, const Image& img);
// Reads a PNG back (tests, image checks); throws std::runtime_error naming the file.
Image read_png(const std::string& path);
// The GL renderer and EGL platform in use ("llvmpipe (...) via EGL surfaceless"); makes the context.
std::string render_device();

struct RenderRunOptions {
  RenderOptions render;
  std::vector<std::string> snapshots;  // snapshot numbers (NNNN of snap_NNNN.h5), "first", "last"; empty: last
  bool all = false;                    // every snapshot, plus an MP4
  bool movie = true;                   // with `all` (or several snapshots): make the MP4 if ffmpeg is there
  int fps = 10;
  std::string out_dir;                 // empty: RUN/images
  std::function<void(const std::string&)> log, warning;
};
struct RenderRunResult {
  std::vector<std::string> images;  // final paths
  std::string movie;                // empty: none made
  std::vector<std::string> warnings;
  std::string device;
  double seconds_read = 0, seconds_render = 0, seconds_write = 0;
};
// Renders the chosen snapshots of a run folder. Bad input (no snapshots, an unknown snapshot
// number, a truncated file) throws InputError before the output folder is created.
RenderRunResult render_run(const std::string& run_dir, const RenderRunOptions& o);

}  // namespace sekiryu::post
