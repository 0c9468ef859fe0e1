#pragma once
// The subcommands. Each lives in cli/cmd_<name>.cpp and registers itself on the app with one
// function; main() calls them in the order they appear in --help. A registered subcommand does its
// work in its CLI11 callback: it throws CLI::ValidationError (or another CLI::ParseError) for bad
// usage, which exits 2, and isokit::Error for bad data, which exits 1.
#include <CLI/CLI.hpp>

namespace isokit::cli {

void register_info(CLI::App& app);     // cmd_info.cpp
void register_filter(CLI::App& app);   // cmd_filter.cpp
void register_extract(CLI::App& app);  // cmd_extract.cpp
void register_points(CLI::App& app);   // cmd_points.cpp
void register_render(CLI::App& app);   // cmd_render.cpp
void register_compare(CLI::App& app);  // cmd_compare.cpp
void register_bench(CLI::App& app);    // cmd_bench.cpp
void register_bake(CLI::App& app);     // cmd_bake.cpp
void register_plan(CLI::App& app);     // cmd_plan.cpp
void register_merge(CLI::App& app);    // cmd_merge.cpp

}  // namespace isokit::cli
