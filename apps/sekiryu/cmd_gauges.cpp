// `sekiryu gauges RUN`: the scene's gauges and the volume time series of a run, as CSV and
// HDF5. Host-only (no GDAL), so it also serves 2-D runs and builds without the map products.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.h"
#include "sekiryu/post/gauges.h"
#include "sekiryu/post/table.h"
#include "sekiryu/post/volumes.h"

namespace sekiryu::app {

std::function<int()> add_gauges(CLI::App& app) {
  struct Args {
    std::string run, out;
    double rest_speed = 0.05;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("gauges", "The scene's gauges (points, walls, sections) and the volume time series "
                                           "of a run as CSV and HDF5");
  cmd->add_option("run", a->run, "Run folder (holding snapshots/snap_NNNN.h5)")->required();
  cmd->add_option("--out", a->out, "Output folder (default: RUN/products)");
  cmd->add_option("--rest-speed", a->rest_speed, "Speed in m/s below which fluid counts as deposited")
      ->capture_default_str();
  cmd->add_flag("--quiet,-q", a->quiet, "Only warnings and errors");
  return [a] {
    const std::string out = a->out.empty() ? a->run + "/products" : a->out;
    post::VolumeOptions vo;
    vo.rest_speed = a->rest_speed;
    std::vector<std::string> warnings;
    const std::vector<std::string> files = post::write_run_series(a->run, out, vo, &warnings);
    for (const auto& w : warnings) std::fprintf(stderr, "sekiryu gauges: warning: %s\n", w.c_str());
    if (!a->quiet) {
      std::printf("%zu files:\n", files.size());
      for (const auto& f : files) std::printf("  %s\n", f.c_str());
    }
    return 0;
  };
}

}  // namespace sekiryu::app
