#include "scene_options.hpp"

#include <charconv>
#include <cmath>

#include "isokit/export/gltf_frame.hpp"
#include "isokit/export/scene.hpp"
#include "isokit/render/color.hpp"
#include "isokit/surface/close_handles.hpp"
#include "report.hpp"

namespace isokit::cli {

namespace {

// "#RRGGBB" or "RRGGBB".
std::optional<render::Rgb8> parse_hex_color(std::string s) {
    if (!s.empty() && s[0] == '#') s.erase(0, 1);
    if (s.size() != 6) return std::nullopt;
    unsigned v = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + 6, v, 16);
    if (ec != std::errc() || ptr != s.data() + 6) return std::nullopt;
    return render::Rgb8{std::uint8_t(v >> 16), std::uint8_t(v >> 8), std::uint8_t(v)};
}

// "A:B" with A < B, either side may be empty (0 / the end); false if malformed.
bool parse_index_range(const std::string& text, std::size_t dim, std::size_t& a, std::size_t& b) {
    const auto colon = text.find(':');
    if (colon == std::string::npos) return false;
    const std::string lo = text.substr(0, colon), hi = text.substr(colon + 1);
    auto number = [](const std::string& t, std::size_t fallback, std::size_t& out) {
        if (t.empty()) return out = fallback, true;
        const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
        return ec == std::errc() && ptr == t.data() + t.size();
    };
    return number(lo, 0, a) && number(hi, dim, b);
}

}  // namespace

void add_iso_list_option(CLI::App& cmd, std::vector<double>& isos) {
    cmd.add_option(
           "--iso", isos,
           "iso value, or V1,V2,... for one surface each (samples carry their own; files need one, see isokit info)")
        ->delimiter(',')
        ->allow_extra_args(false)  // one token per --iso: a following VOLUME is not an iso value
        ->check(finite_number());
}

void add_frame_options(CLI::App& cmd, SceneOptions& o, bool colors) {
    auto* group = "Scene";
    cmd.add_option("--unit", o.unit,
                   "length unit of the volume's coordinates (m, cm, mm, um, nm, in, ft, 1); default: the file's, "
                   "else mm for scans and 1 for samples and raw files")
        ->group(group);
    cmd.add_option("--up", o.up, "glTF: the world axis that becomes +Y (+x, -x, +y, -y, +z, -z)")
        ->capture_default_str()
        ->group(group);
    if (!colors) return;
    cmd.add_option("--colors", o.colors, "glTF: surface colours #RRGGBB,... (sRGB), one per iso value")
        ->delimiter(',')
        ->allow_extra_args(false)
        ->group(group);
}

void add_surface_filter_options(CLI::App& cmd, SceneOptions& o) {
    auto* group = "Scene";
    cmd.add_option("--region", o.region,
                   "extract only grid points X0:X1,Y0:Y1,Z0:Z1 (index ranges, end excluded, a side may be left "
                   "empty); normals at the cut equal the full extraction's")
        ->group(group);
    cmd.add_flag("--largest", o.components.largest, "keep only the largest connected surface")->group(group);
    cmd.add_option("--min-triangles", o.components.min_triangles, "drop connected pieces of fewer triangles")
        ->group(group);
    cmd.add_option("--close-handles", o.close_handles,
                   "close the region above the iso value by a ball of R voxels before extraction: fills tunnels "
                   "and gaps narrower than about 2R, so the surface loses those handles (this changes its Euler "
                   "characteristic; decimation alone never does)")
        ->check(CLI::Range(0.0, 16.0))
        ->group(group);
}

const Volume& volume_to_extract(const SceneOptions& o, const Volume& volume, Volume& closed) {
    if (o.close_handles <= 0) return volume;
    closed = close_inside(volume, o.close_handles);
    return closed;
}

std::optional<double> first_iso(const SceneOptions& o) {
    return o.isos.empty() ? std::nullopt : std::optional<double>(o.isos[0]);
}

std::vector<double> resolve_isos(const SceneOptions& o, const LoadedVolume& loaded) {
    std::vector<double> isos = o.isos;
    if (isos.empty()) isos.push_back(resolve_iso(std::nullopt, loaded));
    for (std::size_t i = 0; i < isos.size(); ++i)
        for (std::size_t k = 0; k < i; ++k)
            if (isos[k] == isos[i]) throw CLI::ValidationError("--iso", "lists " + format_number(isos[i]) + " twice");
    for (double iso : isos) check_iso_in_range(loaded.volume, iso, "that surface is empty");
    return isos;
}

IndexRegion resolve_region(const std::string& region, const Dims& dims) {
    IndexRegion r;
    if (region.empty()) return r;
    std::vector<std::string> parts;
    std::size_t at = 0;
    for (std::size_t comma; (comma = region.find(',', at)) != std::string::npos; at = comma + 1)
        parts.push_back(region.substr(at, comma - at));
    parts.push_back(region.substr(at));
    if (parts.size() != 3) throw CLI::ValidationError("--region", "'" + region + "' is not X0:X1,Y0:Y1,Z0:Z1");
    for (int a = 0; a < 3; ++a) {
        std::size_t lo = 0, hi = 0;
        if (!parse_index_range(parts[a], dims[a], lo, hi))
            throw CLI::ValidationError("--region", "'" + parts[a] + "' is not a range A:B of grid indices");
        const std::string axis(1, "xyz"[a]);
        if (hi > dims[a])
            throw CLI::ValidationError("--region", axis + " range " + parts[a] + " ends outside the volume (" + axis +
                                                       " has " + std::to_string(dims[a]) +
                                                       " grid points, 0:" + std::to_string(dims[a]) + ")");
        if (hi < lo + 2)
            throw CLI::ValidationError(
                "--region", axis + " range " + parts[a] + " is empty: it needs at least 2 grid points (one cell)");
        r.begin[a] = lo;
        r.end[a] = hi;
    }
    return r;
}

void check_frame_options(const SceneOptions& o) {
    try {
        if (!o.unit.empty()) (void)metres_per_unit(o.unit);
    } catch (const Error& e) {
        throw CLI::ValidationError("--unit", e.what());
    }
    try {
        (void)parse_world_axis(o.up);
    } catch (const Error& e) {
        throw CLI::ValidationError("--up", e.what());
    }
    for (const std::string& c : o.colors)
        if (!parse_hex_color(c)) throw CLI::ValidationError("--colors", "'" + c + "' is not a colour #RRGGBB");
    if (!o.colors.empty() && !o.isos.empty() && o.colors.size() < o.isos.size())
        throw CLI::ValidationError("--colors", std::to_string(o.colors.size()) + " colours for " +
                                                   std::to_string(o.isos.size()) + " iso values");
}

std::string world_unit(const SceneOptions& o, const LoadedVolume& loaded, const VolumeOptions& volume) {
    if (!o.unit.empty()) return o.unit;
    if (!loaded.volume.unit.empty()) {
        try {
            (void)metres_per_unit(loaded.volume.unit);
            return loaded.volume.unit;
        } catch (const Error&) {
            warn(volume.spec + " declares the unit '" + loaded.volume.unit +
                 "', which isokit does not know; taking mm (give --unit)");
            return "mm";
        }
    }
    const bool raw = !volume.dims.empty() && volume.slices.empty();
    return loaded.is_sample || raw ? "1" : "mm";
}

std::array<double, 16> scene_root(const SceneOptions& o, const LoadedVolume& loaded, const VolumeOptions& volume) {
    const Vec3 up = parse_world_axis(o.up);
    return gltf_root(metres_per_unit(world_unit(o, loaded, volume)), up, forward_axis(up, loaded.volume.space));
}

std::array<float, 4> surface_color(const SceneOptions& o, std::size_t i) {
    if (i < o.colors.size()) {
        const render::Rgb c = render::to_linear(*parse_hex_color(o.colors[i]));
        return {c.r, c.g, c.b, 1.0f};
    }
    return palette_color(i);
}

}  // namespace isokit::cli
