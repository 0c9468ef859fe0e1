#pragma once
// The speed/accuracy trade of gradient filters on one volume: for each filter, the median wall time
// of marching cubes (and of its normal stage), vertices per second, and, where the exact gradient
// is known, the angular error of the vertex normals; then the Pareto front of time against error.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "isokit/gradient/filter.hpp"
#include "isokit/mesh.hpp"
#include "isokit/metrics/angular_error.hpp"
#include "isokit/metrics/normal_error.hpp"
#include "isokit/vec.hpp"
#include "isokit/volume.hpp"
#include "isokit/world_frame.hpp"

namespace isokit {

struct FilterBenchmarkOptions {
    int repeat = 3;              // runs per filter (>= 1); times are the median over the runs
    int threads = 0;             // marching cubes threads, 0: all cores
    Frame frame = Frame::world;  // where the surface is placed; errors are measured in that frame
    // Called before each filter is run: (index, count, filter name). For progress display.
    std::function<void(std::size_t, std::size_t, const std::string&)> on_filter;
};

struct FilterBenchmarkRow {
    FilterSpec spec;
    std::string name;            // filter_name(spec)
    double seconds = 0;          // median: gradient field set-up + marching cubes, normals included
    double normals_seconds = 0;  // median MarchingCubesStats::normals_seconds
    std::size_t vertices = 0, triangles = 0;
    std::size_t gradient_points = 0;         // grid points whose gradient was computed
    double vertices_per_second = 0;          // vertices / seconds
    std::optional<AngularErrorStats> error;  // vertex normals vs the exact normal (when known, and
                                             // when the surface has a vertex to measure)
    bool pareto = false;                     // no other row is both faster and more accurate (needs error)
};

struct FilterBenchmark {
    double iso = 0;
    int repeat = 1;
    std::vector<FilterBenchmarkRow> rows;  // in the order the filters were given
};

// central, sobel, zucker-hummel, farid5, farid7, and Goss with taps 5, 7, 9, 11 and alpha 0, 2, 4, 8,
// 16 -- except alpha 0 with 5 or 9 taps: with (taps - 1) / 2 even the unwindowed truncated derivative
// has no response to a linear ramp (its taps sum to zero slope), so it cannot be normalised and
// make_filter refuses it.
std::vector<FilterSpec> default_benchmark_filters();

// Runs every filter on the volume at `iso`. `truth`, the exact gradient, may be empty (then no
// errors, no front); errors are normal_errors' statistics of the vertex normals against it.
// Throws Error for a bad option (repeat < 1) or a filter make_filter refuses.
FilterBenchmark benchmark_filters(const Volume& volume, double iso, const std::vector<FilterSpec>& filters,
                                  const GradientFunction& truth, const FilterBenchmarkOptions& options = {});

// Sets `pareto` on the rows that no other row dominates in (seconds, mean error): a row is
// dominated when another is at least as fast and at least as accurate, and strictly better in one.
void mark_pareto_front(std::vector<FilterBenchmarkRow>& rows);

}  // namespace isokit
