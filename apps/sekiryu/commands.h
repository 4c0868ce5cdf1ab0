#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace sekiryu::app {
// Each subcommand registers its options and returns the function that runs it.
std::function<int()> add_run(CLI::App& app);
std::function<int()> add_bench(CLI::App& app);
std::function<int()> add_gauges(CLI::App& app);
std::function<int()> add_schema(CLI::App& app);  // cmd_schema.cpp (the scene schema)  // cmd_gauges.cpp (libpost, host-only)
#ifdef SEKIRYU_HAVE_GEO
std::function<int()> add_prepare(CLI::App& app);  // geo/cmd_prepare.cpp (libterrain)
std::function<int()> add_export(CLI::App& app);   // geo/cmd_export.cpp (libpost rasters)
// geo/bench_catchment.cpp: the field catchment of `sekiryu bench --case catchment`, prepared into
// DIR/scene; returns its scene file.
std::string prepare_catchment(double dp, double t_end, const std::string& dir);
#endif
#ifdef SEKIRYU_HAVE_RENDER
std::function<int()> add_render(CLI::App& app);   // render/cmd_render.cpp (EGL images)
#endif
}  // namespace sekiryu::app
