#pragma once
// Options shared by `render` and `compare`: image size, camera, lighting switches and false colour.
#include <CLI/CLI.hpp>

#include <string>

#include "isokit/render/camera.hpp"
#include "isokit/render/render.hpp"

namespace isokit::cli {

struct ViewOptions {
    std::string size;  // WxH
    double azimuth = 30, elevation = 25, zoom = 1, fov = 30;
    bool ortho = false;
    bool shadows = false;
    int samples = 1;
    std::string background;  // RRGGBB (hex), empty: the renderer's default
    std::string colormap = "viridis";
    bool no_legend = false;
    double error_max = 0;  // degrees at the top of the colour map; 0: automatic
};

// Adds --size (default `default_size`), --azimuth, --elevation, --zoom, --fov, --ortho, --shadows,
// --samples, --background, --colormap, --no-legend, --error-max.
void add_view_options(CLI::App& cmd, ViewOptions& o, const std::string& default_size);

struct ResolvedView {
    render::RenderOptions render;
    render::CameraOptions camera;
};

// The renderer's options. Throws CLI::ValidationError naming the option for a bad --size or
// --background.
ResolvedView resolve_view(const ViewOptions& o, int threads);

}  // namespace isokit::cli
