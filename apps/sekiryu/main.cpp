// sekiryu: the command line. Each subcommand is a thin layer over library calls.
#include <cstdio>
#include <exception>
#include <functional>

#include "commands.h"
#include "sekiryu/sim/engine.h"
#include "sekiryu/sim/scene.h"

int main(int argc, char** argv) {
  CLI::App app{"sekiryu: debris-flow SPH on CPU and CUDA"};
  app.require_subcommand(1);
  std::function<int()> action;
  auto* info = app.add_subcommand("info", "Show the backends this build has");
  info->callback([&] {
    action = [] {
      std::printf("sekiryu %s\nbackends: cpu%s\n", "0.1.0",
#ifdef SEKIRYU_HAVE_CUDA
                  " cuda"
#else
                  ""
#endif
      );
      const std::string dev = sekiryu::cuda_device_name();
      std::printf("cuda device: %s\n", dev.empty() ? "none" : dev.c_str());
      return 0;
    };
  });
  auto run = sekiryu::app::add_run(app);
  auto bench = sekiryu::app::add_bench(app);
  app.get_subcommand("run")->callback([&] { action = run; });
  app.get_subcommand("bench")->callback([&] { action = bench; });
  auto gauges = sekiryu::app::add_gauges(app);
  app.get_subcommand("gauges")->callback([&] { action = gauges; });
  auto schema = sekiryu::app::add_schema(app);
  app.get_subcommand("schema")->callback([&] { action = schema; });
#ifdef SEKIRYU_HAVE_GEO
  auto prepare = sekiryu::app::add_prepare(app);
  auto exporter = sekiryu::app::add_export(app);
  app.get_subcommand("prepare")->callback([&] { action = prepare; });
  app.get_subcommand("export")->callback([&] { action = exporter; });
#endif
#ifdef SEKIRYU_HAVE_RENDER
  auto renderer = sekiryu::app::add_render(app);
  app.get_subcommand("render")->callback([&] { action = renderer; });
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return action ? action() : 0;
  } catch (const sekiryu::InputError& e) {
    std::fprintf(stderr, "sekiryu: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sekiryu: error: %s\n", e.what());
    return 3;
  }
}
