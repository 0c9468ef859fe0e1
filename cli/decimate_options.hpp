#pragma once
// --faces N|P% and --decimator, shared by extract (optional decimation) and bake (default 1 %).
#include <CLI/CLI.hpp>

#include <cstddef>
#include <string>

#include "isokit/bake/decimate.hpp"

namespace isokit::cli {

struct DecimateCliOptions {
    std::string faces;  // empty: no decimation
    std::string decimator = "meshopt";
};

// Adds --faces (checked when parsed: 0, negative and non-numeric values are usage errors) and
// --decimator to `cmd`. `default_faces` is shown in --help and used when --faces is absent ("" for
// none).
void add_decimate_options(CLI::App& cmd, DecimateCliOptions& o, const std::string& default_faces);

// The face count for a surface of `fine_faces` triangles; CLI::ValidationError naming --faces when
// an explicit count exceeds it.
std::size_t resolve_faces(const DecimateCliOptions& o, std::size_t fine_faces);

// Warns on stderr when a decimation stopped above its target: faces reached, target, and why (the
// topological floor or the checks), with the options that change the topology.
void warn_shortfall(const DecimateStats& stats, double iso);

}  // namespace isokit::cli
