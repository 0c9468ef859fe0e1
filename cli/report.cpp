#include "report.hpp"

#include <string_view>
#include <type_traits>
#include <variant>

#include <cmath>
#include <cstdio>
#include <iostream>

namespace isokit::cli {

void print_json(const nlohmann::json& j) {
    std::cout << j.dump(2) << '\n';
    std::cout.flush();
}

void add_figures(nlohmann::json& j, const std::vector<Figure>& figures) {
    for (const Figure& f : figures) {
        nlohmann::json* at = &j;
        std::string_view name = f.name;
        for (std::size_t dot = name.find('.'); dot != std::string_view::npos; dot = name.find('.')) {
            at = &(*at)[std::string(name.substr(0, dot))];
            name.remove_prefix(dot + 1);
        }
        std::visit(
            [&](const auto& v) {
                using T = std::decay_t<decltype(v)>;
                if constexpr (std::is_same_v<T, std::monostate>) (*at)[std::string(name)] = nullptr;
                else (*at)[std::string(name)] = v;
            },
            f.value);
    }
}

std::string format_number(double v) {
    if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

std::string format_vec(const Vec3& v) {
    return format_number(v[0]) + " " + format_number(v[1]) + " " + format_number(v[2]);
}

std::string format_bytes(double bytes) {
    const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
    int u = 0;
    while (bytes >= 1024 && u < 4) {
        bytes /= 1024;
        ++u;
    }
    char buf[40];
    std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
    return buf;
}

void print_field(const std::string& label, const std::string& value) {
    std::printf("%-15s %s\n", label.c_str(), value.c_str());
    std::fflush(stdout);
}

}  // namespace isokit::cli
