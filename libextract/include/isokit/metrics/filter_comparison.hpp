#pragma once
// Several gradient filters on one iso-surface: the surface does not depend on the filter (one
// classification, one set of vertices and triangles), only the normals do. For each filter its
// normals of the shared surface and, where there is something to measure against (the exact
// gradient, or a reference filter), their per-vertex angular error. `isokit compare` renders and
// reports this data; the comparison itself holds no presentation.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "isokit/gradient/filter.hpp"
#include "isokit/metrics/normal_error.hpp"
#include "isokit/surface/marching_cubes.hpp"
#include "isokit/vec.hpp"
#include "isokit/volume.hpp"
#include "isokit/world_frame.hpp"

namespace isokit {

struct FilterComparisonOptions {
    // The exact gradient of the function the volume samples; may be empty.
    GradientFunction truth;
    // Measure against this filter's interpolated gradient instead of the truth (for volumes without
    // one). Its own spec: it inherits nothing from the compared filters.
    std::optional<FilterSpec> reference;
    int threads = 0;  // 0: all cores; the result is the same for any count
    // The frame of the surface: the volume's world frame (default) or its axis-aligned index frame.
    // truth is given in the index frame and is carried into `frame` (world_frame.hpp).
    Frame frame = Frame::world;
    // Called as each stage starts ("marching cubes, 3 filters", "angular error, goss:4:7"), for
    // progress display.
    std::function<void(const std::string&)> on_stage;
};

struct ComparedFilter {
    FilterSpec spec;
    GradientFilter filter;
    std::vector<Vec3f> normals;         // one per vertex of the shared surface, unit length
    std::optional<NormalErrors> error;  // when measured (truth or reference known)
};

struct FilterComparison {
    // The shared surface, in physical coordinates: three indices per triangle, counter-clockwise
    // seen from the side the normals point to.
    std::vector<Vec3f> positions;
    std::vector<std::uint32_t> indices;
    std::vector<ComparedFilter> filters;      // in the order given
    std::optional<GradientFilter> reference;  // what the errors are measured against, if a filter
    bool against_truth = false;               // errors are against the exact gradient
    MarchingCubesStats extraction;            // the one extraction, every filter's normals included

    bool measured() const { return reference.has_value() || against_truth; }
    std::size_t vertex_count() const { return positions.size(); }
    std::size_t triangle_count() const { return indices.size() / 3; }
};

// Extracts the surface of `volume` at `iso` once with the normals of every filter in `specs`, then
// measures each against options.reference if given, else against options.truth if given. Throws
// Error for an empty list, a filter make_filter refuses, or a non-finite iso value.
FilterComparison compare_filters(const Volume& volume, double iso, const std::vector<FilterSpec>& specs,
                                 const FilterComparisonOptions& options = {});

}  // namespace isokit
