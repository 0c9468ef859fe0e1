#include "view_options.hpp"

#include <charconv>

#include "isokit/error.hpp"

namespace isokit::cli {

namespace {

bool parse_int(std::string_view s, int& v) {
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && p == s.data() + s.size();
}

void parse_size(const std::string& text, int& w, int& h) {
    const auto x = text.find_first_of("xX");
    if (x == std::string::npos || !parse_int(std::string_view(text).substr(0, x), w) ||
        !parse_int(std::string_view(text).substr(x + 1), h) || w < 1 || h < 1 || w > 16384 || h > 16384)
        throw CLI::ValidationError("--size", "'" + text + "': expected WxH, e.g. 800x800 (1..16384 each)");
}

render::Rgb8 parse_colour(const std::string& text) {
    std::string_view s = text;
    if (!s.empty() && s[0] == '#') s.remove_prefix(1);
    unsigned v = 0;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v, 16);
    if (s.size() != 6 || ec != std::errc() || p != s.data() + s.size())
        throw CLI::ValidationError("--background", "'" + text + "': expected a hex colour RRGGBB, e.g. ffffff");
    return {static_cast<std::uint8_t>(v >> 16), static_cast<std::uint8_t>((v >> 8) & 0xFF),
            static_cast<std::uint8_t>(v & 0xFF)};
}

CLI::Validator finite_in(double lo, double hi) {
    return CLI::Validator(
        [lo, hi](std::string& s) -> std::string {
            double v = 0;
            auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
            if (ec != std::errc() || p != s.data() + s.size() || !(v >= lo && v <= hi))
                return "'" + s + "' must be a number in " + std::to_string(lo) + " .. " + std::to_string(hi);
            return {};
        },
        "NUMBER", "finite_in");
}

}  // namespace

void add_view_options(CLI::App& cmd, ViewOptions& o, const std::string& default_size) {
    o.size = default_size;
    const char* g = "View";
    cmd.add_option("--size", o.size, "image size WxH")->capture_default_str()->group(g);
    cmd.add_option("--azimuth", o.azimuth, "camera azimuth about +z, degrees (0 looks along +y)")
        ->check(finite_in(-1e6, 1e6))
        ->capture_default_str()
        ->group(g);
    cmd.add_option("--elevation", o.elevation, "camera elevation above the xy-plane, degrees")
        ->check(finite_in(-90, 90))
        ->capture_default_str()
        ->group(g);
    cmd.add_option("--zoom", o.zoom, "magnification (> 1 fills more of the image)")
        ->check(finite_in(1e-3, 1e3))
        ->capture_default_str()
        ->group(g);
    cmd.add_option("--fov", o.fov, "vertical field of view of the perspective camera, degrees")
        ->check(finite_in(1, 170))
        ->capture_default_str()
        ->group(g);
    cmd.add_flag("--ortho", o.ortho, "orthographic projection")->group(g);
    cmd.add_flag("--shadows", o.shadows, "shadows from the key light (one occlusion ray per lit hit)")->group(g);
    cmd.add_option("--samples", o.samples, "N x N rays per pixel (anti-aliasing)")
        ->check(CLI::Range(1, 8))
        ->capture_default_str()
        ->group(g);
    cmd.add_option("--background", o.background, "background colour, hex RRGGBB")->group(g);
    cmd.add_option("--colormap", o.colormap, "false-colour map")
        ->check(CLI::IsMember({"viridis", "inferno"}))
        ->capture_default_str()
        ->group(g);
    cmd.add_flag("--no-legend", o.no_legend, "no colour bar on false-colour images")->group(g);
    cmd.add_option("--error-max", o.error_max, "angular error (degrees) at the top of the colour map; 0: automatic")
        ->check(finite_in(0, 180))
        ->group(g);
}

ResolvedView resolve_view(const ViewOptions& o, int threads) {
    ResolvedView v;
    parse_size(o.size, v.render.width, v.render.height);
    if (!o.background.empty()) v.render.background = parse_colour(o.background);
    v.render.shadows = o.shadows;
    v.render.samples = o.samples;
    v.render.threads = threads;
    v.render.colormap = render::parse_colormap(o.colormap);
    v.render.legend = !o.no_legend;
    v.render.scalar_min = 0;
    v.render.scalar_max = o.error_max;
    v.camera.azimuth = o.azimuth;
    v.camera.elevation = o.elevation;
    v.camera.zoom = o.zoom;
    v.camera.fov = o.fov;
    v.camera.ortho = o.ortho;
    return v;
}

}  // namespace isokit::cli
