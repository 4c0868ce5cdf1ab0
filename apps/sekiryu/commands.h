#pragma once
#include <CLI/CLI.hpp>

namespace sekiryu::app {
// Each subcommand registers its options and returns the function that runs it.
std::function<int()> add_run(CLI::App& app);
std::function<int()> add_bench(CLI::App& app);
}  // namespace sekiryu::app
