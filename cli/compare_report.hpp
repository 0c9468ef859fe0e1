#pragma once
// The folder `isokit compare` writes from a filter comparison and its renders: the side-by-side
// grids, the difference image of two filters, the derivative kernels' frequency responses,
// stats.csv and index.html tying them together. Presentation only: the measurement is
// isokit::compare_filters, the images come from the renderer.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "isokit/gradient/auto_filter.hpp"
#include "isokit/metrics/filter_comparison.hpp"
#include "isokit/render/difference.hpp"
#include "isokit/render/image.hpp"
#include "isokit/render/normal_image.hpp"

namespace isokit::cli {

// One filter of the comparison as the report shows it.
struct CompareView {
    std::string label;             // first caption line, e.g. "Goss α=4, 7 taps"
    std::string file, error_file;  // its render and error map, relative to the folder
    bool is_auto = false;          // chosen by "auto" for this volume
    std::string auto_reason;
    std::vector<AutoFilterCandidate> auto_candidates;  // what auto weighed, best first
    std::optional<AngularErrorStats> error;            // none for an empty or unmeasured surface
    double render_seconds = 0;
    render::Image image, error_image;
};

// compare --baked: a baked file (coarse mesh + normal map) beside the fine mesh of the first
// filter, all from the camera of the filter views.
struct BakedView {
    std::string source;  // the baked file
    std::string filter;  // the fine mesh's filter (the first of --filters)
    std::size_t faces = 0;
    int texture_width = 0, texture_height = 0;  // of the first normal map
    render::Image with_map, without_map;
    std::string with_map_file = "baked_map.png", without_map_file = "baked_no_map.png", grid_file = "grid_baked.png";
    // Per-pixel angle between the shading normals of each baked render and the fine mesh's.
    render::NormalImageDifference with_map_angle, without_map_angle;
};

struct CompareReport {
    std::string title;          // of the grids and the page
    std::string intro;          // the page's first paragraph
    std::string error_against;  // "the analytic gradient", "the central filter", "" (unmeasured)
    double error_top = 0;       // top of the shared error colour bar, degrees
    std::string colormap;
    double bvh_seconds = 0;
    std::size_t difference_a = 0, difference_b = 0;  // the two views whose renders are differenced
    std::optional<BakedView> baked;                  // with --baked
};

// What the folder holds besides the per-filter images, for --json.
struct CompareFiles {
    std::string difference_file;
    render::DifferenceStats difference;
};

// Writes grid.png (and grid_error.png, and with report.baked its grid), the difference image, response.svg, stats.csv
// and index.html into `dir`; views[i] belongs to comparison.filters[i] and its images are written.
CompareFiles write_compare_report(const FilterComparison& comparison, const std::vector<CompareView>& views,
                                  const CompareReport& report, const std::filesystem::path& dir);

// File-name form of a filter name: goss:4:7 -> goss_4_7.
std::string slug(std::string name);
// `v` with `digits` decimals.
std::string fixed(double v, int digits);

}  // namespace isokit::cli
