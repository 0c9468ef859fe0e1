#pragma once
// The figures of a decimation and of one surface's bake, in report order: the lists that
// `isokit extract --faces`, `isokit bake --json` and the Python module's BakedSurface.figures map.
#include <string>
#include <utility>
#include <vector>

#include "isokit/bake/bake_pipeline.hpp"
#include "isokit/bake/decimate.hpp"
#include "isokit/figure.hpp"

namespace isokit {

// target, floor, reached, reason (DecimateStats::shortfall), passes, fallback, seconds; each name
// after `prefix`.
std::vector<Figure> decimation_figures(const DecimateStats& stats, const std::string& prefix = "");

// faces, vertices, fine_triangles, components.{before,after} (when the component filter ran),
// decimation.* (decimation_figures), texture_size, charts, atlas_fill, search_distance,
// max_offset, misses, error_samples, error and error_without_map .{mean,p95} (null without
// samples), truth_error and truth_error_without_map (when measured against truth),
// fine_truth_error, stages.{extract,decimate,atlas,tangents,bake,measure} (seconds).
std::vector<Figure> bake_figures(const BakeResult& result);

// What a baked file records of its surface in asset.extras (ExportOptions::metadata.figures):
// fine_triangles, faces, texture_size and, when the error was measured, bake_error_mean/_p95 and
// bake_error_without_map_mean/_p95; each name followed by `suffix` (a scene of several surfaces
// numbers them "_0", "_1", ...). `isokit bake` and the Python module's write both use it.
std::vector<std::pair<std::string, double>> bake_file_figures(const BakeResult& result, const std::string& suffix = "");

}  // namespace isokit
