// `sekiryu render RUN`: PNG images (and an MP4 for a series) of a run, off-screen through EGL.
// A thin layer over post::render_run (docs/products.md, "Images").
#include <cstdio>
#include <memory>
#include <string>

#include "commands.h"
#include "sekiryu/post/render.h"
#include "sekiryu/sim/scene.h"

namespace sekiryu::app {

std::function<int()> add_render(CLI::App& app) {
  struct Args {
    std::string run, out, colour = "depth", view = "map", size = "1280x960", range;
    std::vector<std::string> snapshots;
    double threshold = -1;
    int fps = 10;
    bool all = false, no_movie = false, quiet = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("render", "Images of a run (shaded terrain, flow coloured by depth, speed or "
                                           "material) as PNG, and an MP4 of a series; no X server needed");
  cmd->add_option("run", a->run, "Run folder (holding snapshots/snap_NNNN.h5)")->required();
  cmd->add_option("--snapshot", a->snapshots, "Snapshot numbers (NNNN of snap_NNNN.h5), first or last; "
                                              "comma-separated or repeated (default: last)")
      ->delimiter(',');
  cmd->add_flag("--all", a->all, "Every snapshot, and an MP4 of them (if ffmpeg is on PATH)");
  cmd->add_option("--colour,--color", a->colour, "Flow colour: depth, speed or material")->capture_default_str();
  cmd->add_option("--view", a->view, "map (north up, orthographic) or oblique (perspective from the SSW)")
      ->capture_default_str();
  cmd->add_option("--size", a->size, "Image size WxH in pixels")->capture_default_str();
  cmd->add_option("--out", a->out, "Output folder (default: RUN/images)");
  cmd->add_option("--threshold", a->threshold, "Column depth in m above which a cell is drawn as flow (default: dp/2)");
  cmd->add_option("--range", a->range, "Colour-bar range LO:HI (default: 0 to the maximum over the frames)");
  cmd->add_option("--fps", a->fps, "Frames per second of the MP4")->capture_default_str();
  cmd->add_flag("--no-movie", a->no_movie, "No MP4 for a series");
  cmd->add_flag("--quiet,-q", a->quiet, "Only warnings and errors");
  return [a] {
    post::RenderRunOptions o;
    o.render.colour = post::render_colour_from_name(a->colour);
    o.render.view = post::render_view_from_name(a->view);
    const auto wh = post::parse_size(a->size);
    o.render.width = wh[0];
    o.render.height = wh[1];
    o.render.threshold = a->threshold;
    if (!a->range.empty()) {
      double lo = 0, hi = 0;
      char extra = 0;
      if (std::sscanf(a->range.c_str(), "%lf:%lf%c", &lo, &hi, &extra) != 2 || !(hi > lo))
        throw InputError("--range '" + a->range + "': expected LO:HI with HI > LO, e.g. 0:2.5");
      o.render.range_lo = lo;
      o.render.range_hi = hi;
    }
    o.snapshots = a->snapshots;
    o.all = a->all;
    o.movie = !a->no_movie;
    o.fps = a->fps;
    o.out_dir = a->out;
    if (!a->quiet) o.log = [](const std::string& s) { std::printf("%s\n", s.c_str()); };
    o.warning = [](const std::string& s) { std::fprintf(stderr, "sekiryu render: warning: %s\n", s.c_str()); };
    const post::RenderRunResult r = post::render_run(a->run, o);
    if (!a->quiet) {
      std::printf("%zu image(s)%s%s\n", r.images.size(), r.movie.empty() ? "" : ", movie ", r.movie.c_str());
      std::printf("time: read %.2f s, render %.2f s, write %.2f s\n", r.seconds_read, r.seconds_render, r.seconds_write);
    }
    return 0;
  };
}

}  // namespace sekiryu::app
