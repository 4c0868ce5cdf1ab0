// `sekiryu prepare`: DTM + polygons -> scene (libterrain). Filled in by the terrain issue.
#include <cstdio>

#include "commands.h"

namespace sekiryu::app {

std::function<int()> add_prepare(CLI::App& app) {
  app.add_subcommand("prepare", "Build a scene from a DTM and polygons (terrain issue; not yet available)");
  return [] {
    std::fprintf(stderr, "sekiryu prepare: not implemented yet\n");
    return 2;
  };
}

}  // namespace sekiryu::app
