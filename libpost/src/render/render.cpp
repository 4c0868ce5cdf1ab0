// Images of a run (docs/products.md, "Images"): particles -> a grid (bin_particles) -> terrain
// and flow surfaces -> GL -> Cairo overlays -> PNG; a series -> MP4 through ffmpeg.
#include "sekiryu/post/render.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "render_internal.h"
#include "sekiryu/post/files.h"
#include "sekiryu/post/process.h"
#include "sekiryu/post/run_files.h"
#include "sekiryu/sim/scene.h"
#include "sekiryu/sim/snapshot_io.h"

namespace sekiryu::post {
namespace fs = std::filesystem;

RenderColour render_colour_from_name(const std::string& n) {
  if (n == "depth") return RenderColour::depth;
  if (n == "speed") return RenderColour::speed;
  if (n == "material") return RenderColour::material;
  throw InputError("unknown colour '" + n + "'; valid: depth, speed, material");
}
RenderView render_view_from_name(const std::string& n) {
  if (n == "map") return RenderView::map;
  if (n == "oblique") return RenderView::oblique;
  throw InputError("unknown view '" + n + "'; valid: map, oblique");
}
std::array<int, 2> parse_size(const std::string& s) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 16 || h < 16 ||
      w > 8192 || h > 8192)
    throw InputError("size '" + s + "': expected WxH with 16..8192 pixels each, e.g. 1280x960");
  return {w, h};
}

namespace {

std::string find_on_path(const std::string& exe) {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "");
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path f = fs::path(dir) / exe;
    if (::access(f.c_str(), X_OK) == 0) return f.string();
  }
  return "";
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// "12" -> the snapshot whose file name number is 12; "first", "last".
std::vector<std::string> select(const std::vector<std::string>& snaps, const RenderRunOptions& o) {
  if (o.all) return snaps;
  if (o.snapshots.empty()) return {snaps.back()};
  std::vector<std::string> out;
  for (const auto& s : o.snapshots) {
    if (s == "last") { out.push_back(snaps.back()); continue; }
    if (s == "first") { out.push_back(snaps.front()); continue; }
    char* end = nullptr;
    const long n = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || n < 0)
      throw InputError("--snapshot '" + s + "': expected a snapshot number (NNNN of snap_NNNN.h5), first or last");
    bool found = false;
    for (const auto& f : snaps) {
      const std::string stem = fs::path(f).stem().string();  // snap_NNNN
      if (std::strtol(stem.c_str() + 5, nullptr, 10) == n) {
        out.push_back(f);
        found = true;
        break;
      }
    }
    if (!found)
      throw InputError("--snapshot " + s + ": no snapshot numbered " + s + " among the run's " + std::to_string(snaps.size()) +
                       " snapshots (" + fs::path(snaps.front()).filename().string() + " .. " +
                       fs::path(snaps.back()).filename().string() + ")");
  }
  return out;
}


}  // namespace

using render::bin;
using render::check;
using render::fmt;
using render::Frame;
using render::Layout;
using render::layout;
using render::materials_in;
using render::render_frame;
using render::render_grid;
using render::resolved;

RenderRunResult render_run(const std::string& run_dir, const RenderRunOptions& ro) {
  using clock = std::chrono::steady_clock;
  auto secs = [](clock::time_point a) { return std::chrono::duration<double>(clock::now() - a).count(); };
  RenderRunResult res;
  auto warn = [&](const std::string& w) {
    res.warnings.push_back(w);
    if (ro.warning) ro.warning(w);
  };
  auto log = [&](const std::string& s) { if (ro.log) ro.log(s); };
  if (ro.fps < 1 || ro.fps > 120) throw InputError("--fps " + std::to_string(ro.fps) + ": expected 1..120");
  const std::vector<std::string> chosen = select(list_snapshots(run_dir), ro);
  RenderOptions o = ro.render;
  const Layout l = layout(o.width, o.height);

  // Two stages over the snapshots (process.h): `range` fixes the grid on the first snapshot and
  // the colour range (and material count) over all; `frames` renders each once that is fixed.
  // One snapshot, or a series with a given --range, takes one pass, the stages side by side
  // (each snapshot read once); a series with an automatic range or material colours needs the
  // whole series first, so two.
  const bool given_range = o.range_hi > o.range_lo && o.colour != RenderColour::material;
  const bool one_pass = chosen.size() == 1 || given_range;
  Grid grid;
  double hi = 0;
  int mats = 1;
  SnapshotMeta first;
  FunctionStage range([&](size_t k, const std::string& snap, const SnapshotMeta& m, const ParticleSet& p) {
    check(m, o, snap);
    if (k == 0) {
      grid = render_grid(p, m, l.map[2], l.map[3]);
      first = m;
      o = resolved(o, m);
    }
    mats = std::max(mats, materials_in(p));
    if (o.range_hi <= o.range_lo && o.colour != RenderColour::material) hi = std::max(hi, bin(p, m, grid, o).max_value);
  });

  const fs::path out = ro.out_dir.empty() ? fs::path(run_dir) / "images" : fs::path(ro.out_dir);
  std::string tag;
  std::error_code ec;
  // Once the range is known (before the first frame): material names, the colour range, the folder.
  auto fix_range = [&] {
    if (o.material_names.empty() && first.run.present) {
      for (const MaterialConstants& mat : first.run.materials) o.material_names.push_back(mat.name);
    } else if (o.material_names.empty() && !first.scene_file.empty() && fs::exists(first.scene_file)) {
      try {
        for (const auto& mat : load_scene(first.scene_file).materials) o.material_names.push_back(mat.name);
      } catch (const std::exception& e) {
        warn(std::string("material names: the run's scene does not load (") + e.what() + ")");
      }
    }
    mats = std::max(mats, int(o.material_names.size()));
    if (o.range_hi > o.range_lo) hi = o.range_hi;
    else if (!(hi > o.range_lo)) hi = o.range_lo + (o.colour == RenderColour::depth ? std::max(first.dp, 1e-3) : 1.0);
    res.device = render_device();
    log("rendering " + std::to_string(chosen.size()) + " snapshot(s) on " + res.device + ", grid " +
        std::to_string(grid.nx) + " x " + std::to_string(grid.ny) + " cells of " + fmt(std::abs(grid.geotransform[1]), 4) +
        " m, colour range " + fmt(o.range_lo) + " .. " + fmt(hi));
    fs::create_directories(out, ec);
    if (ec) throw InputError("cannot create the output folder '" + out.string() + "': " + ec.message());
    tag = std::string(o.view == RenderView::map ? "map" : "oblique") + "_" +
          (o.colour == RenderColour::depth ? "depth" : o.colour == RenderColour::speed ? "speed" : "material");
  };
  std::vector<std::pair<std::string, std::string>> staged;  // tmp, final
  double in_frames = 0;
  FunctionStage frames([&](size_t k, const std::string& snap, const SnapshotMeta& m, const ParticleSet& p) {
    const auto tb = clock::now();
    if (k == 0) fix_range();
    const Frame f = bin(p, m, grid, o);
    const Image img = render_frame(f, m, o, hi, mats, nullptr);
    res.seconds_render += secs(tb);
    const auto tw = clock::now();
    const std::string name = fs::path(snap).stem().string() + "_" + tag;
    const std::string final_path = (out / (name + ".png")).string();
    // write_png renames at once; frames here are staged under .part until all are done.
    const std::string tmp = (out / (name + ".part.png")).string();
    write_png(tmp, img);
    staged.emplace_back(tmp, final_path);
    res.seconds_write += secs(tw);
    log("  " + final_path + " (t = " + fmt(m.time, 4) + " s)");
    in_frames += secs(tb);
  });
  const auto t0 = clock::now();
  try {
    if (one_pass) {
      process_snapshots(chosen, {&range, &frames});
    } else {
      process_snapshots(chosen, {&range});  // a bad snapshot fails here, before anything is written
      process_snapshots(chosen, {&frames});
    }
    res.seconds_read += secs(t0) - in_frames;
    for (const auto& [tmp, path] : staged) {
      publish(tmp, path);
      res.images.push_back(path);
    }
  } catch (...) {
    for (const auto& [tmp, path] : staged) fs::remove(tmp, ec);
    throw;
  }
  if (res.images.size() > 1 && ro.movie) {
    const std::string ffmpeg = find_on_path("ffmpeg");
    if (ffmpeg.empty()) {
      warn("ffmpeg is not on PATH: no MP4 made (the PNG frames are in " + out.string() + ")");
    } else {
      auto tm = clock::now();
      const std::string list = (out / (tag + ".frames.txt")).string(), movie = (out / (tag + ".mp4")).string(),
                        tmp = (out / (tag + ".tmp.mp4")).string();
      {
        std::ofstream lf(list);
        for (const auto& f : res.images) lf << "file " << shell_quote(fs::absolute(f).string()) << "\nduration " << 1.0 / ro.fps << "\n";
        lf << "file " << shell_quote(fs::absolute(res.images.back()).string()) << "\n";  // concat drops the last duration
      }
      // H.264 wants even sizes and yuv420p for players; mpeg4 if this ffmpeg lacks libx264.
      int rc = -1;
      for (const char* codec : {"libx264", "mpeg4"}) {
        const std::string cmd = shell_quote(ffmpeg) + " -loglevel error -y -f concat -safe 0 -i " + shell_quote(list) +
                                " -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2,format=yuv420p' -r " + std::to_string(ro.fps) +
                                " -c:v " + codec + " " + shell_quote(tmp) + " </dev/null";
        rc = std::system(cmd.c_str());
        if (rc == 0) break;
      }
      fs::remove(list, ec);
      if (rc == 0) {
        fs::rename(tmp, movie, ec);
        if (!ec) res.movie = movie;
      } else {
        fs::remove(tmp, ec);
        warn("ffmpeg failed (exit " + std::to_string(rc) + "): no MP4 made");
      }
      res.seconds_write += secs(tm);
    }
  }
  return res;
}

}  // namespace sekiryu::post
