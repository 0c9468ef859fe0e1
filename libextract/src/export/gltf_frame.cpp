#include "isokit/export/gltf_frame.hpp"

#include <cmath>
#include <utility>

#include "isokit/error.hpp"

namespace isokit {

double metres_per_unit(std::string_view unit) {
    static constexpr std::pair<std::string_view, double> units[] = {
        {"m", 1.0},   {"cm", 1e-2}, {"mm", 1e-3},   {"um", 1e-6},   {"\xC2\xB5m", 1e-6}, {"micron", 1e-6},
        {"nm", 1e-9}, {"km", 1e3},  {"in", 0.0254}, {"ft", 0.3048}, {"1", 1.0},
    };
    for (const auto& [name, metres] : units)
        if (unit == name) return metres;
    throw Error("unit '" + std::string(unit) + "' is not one of m, cm, mm, um, nm, km, in, ft, 1");
}

Vec3 parse_world_axis(std::string_view axis) {
    const std::string text(axis);
    double sign = 1;
    if (!axis.empty() && (axis[0] == '+' || axis[0] == '-')) {
        sign = axis[0] == '-' ? -1 : 1;
        axis.remove_prefix(1);
    }
    if (axis.size() == 1 && axis[0] >= 'x' && axis[0] <= 'z') {
        Vec3 v{0, 0, 0};
        v[axis[0] - 'x'] = sign;
        return v;
    }
    throw Error("axis '" + text + "' is not one of +x, -x, +y, -y, +z, -z");
}

Vec3 forward_axis(const Vec3& up, std::string_view space) {
    const auto usable = [&](const Vec3& f) { return std::abs(dot(f, up)) < 0.5; };
    if (space == "LPS" && usable({0, -1, 0})) return {0, -1, 0};
    if (space == "RAS" && usable({0, 1, 0})) return {0, 1, 0};
    if (usable({0, -1, 0})) return {0, -1, 0};
    return {0, 0, 1};
}

std::array<double, 16> gltf_root(double metres, const Vec3& up, const Vec3& forward) {
    if (!(std::isfinite(metres) && metres > 0)) throw Error("the unit scale must be finite and positive");
    if (std::abs(length(up) - 1) > 1e-9 || std::abs(length(forward) - 1) > 1e-9 || std::abs(dot(up, forward)) > 1e-9)
        throw Error("the up and forward axes must be perpendicular unit vectors");
    const Vec3 right = cross(up, forward);
    // Row r of the rotation is the world direction that becomes glTF axis r.
    const Vec3 rows[3] = {right, up, forward};
    std::array<double, 16> m{};
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) m[c * 4 + r] = metres * rows[r][c] + 0.0;  // + 0.0: no -0 in the file
    m[15] = 1;
    return m;
}

}  // namespace isokit
