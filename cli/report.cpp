#include "report.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>

namespace isokit::cli {

void print_json(const nlohmann::json& j) {
    std::cout << j.dump(2) << '\n';
    std::cout.flush();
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
