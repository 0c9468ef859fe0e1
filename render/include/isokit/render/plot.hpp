#pragma once
// Line plots as standalone SVG (for the filters' frequency responses): no scripts, no external
// resources, width and height set so browsers give the image a natural size.
#include <span>
#include <string>
#include <vector>

namespace isokit::render {

struct PlotSeries {
    std::string name;
    std::vector<double> x, y;        // same size; non-finite points are skipped
    bool dashed = false;
};

struct PlotOptions {
    std::string title, x_label, y_label;
    int width = 720, height = 440;
    double x_min = 0, x_max = 0;     // max <= min: fitted to the data
    double y_min = 0, y_max = 0;
};

// The SVG document. Throws Error for series whose x and y sizes differ.
std::string line_plot_svg(std::span<const PlotSeries> series, const PlotOptions& options = {});

}  // namespace isokit::render
