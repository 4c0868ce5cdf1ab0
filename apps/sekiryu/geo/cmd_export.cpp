// `sekiryu export RUN`: rasters and extents from snapshots (libpost). Filled in by the
// post-processing issue.
#include <cstdio>

#include "commands.h"

namespace sekiryu::app {

std::function<int()> add_export(CLI::App& app) {
  app.add_subcommand("export", "Hazard rasters and extents from a run (post-processing issue; not yet available)");
  return [] {
    std::fprintf(stderr, "sekiryu export: not implemented yet\n");
    return 2;
  };
}

}  // namespace sekiryu::app
