#pragma once
// How commands print results: one JSON object on stdout for --json, short aligned text otherwise.
#include <nlohmann/json.hpp>

#include <array>
#include <string>

#include <vector>

#include "isokit/figure.hpp"
#include "isokit/vec.hpp"

namespace isokit::cli {

// Prints `j` on stdout (indented, one trailing newline) and flushes.
void print_json(const nlohmann::json& j);

// Adds `figures` to the object `j`, nesting "group.key" names.
void add_figures(nlohmann::json& j, const std::vector<Figure>& figures);

// A double with 6 significant digits, for text (JSON carries the full precision).
std::string format_number(double v);
// "a b c" of the three components.
std::string format_vec(const Vec3& v);
// "1.5 MiB", "640 KiB", "12 B".
std::string format_bytes(double bytes);

// Prints "label  value" with the label padded to a common width, on stdout.
void print_field(const std::string& label, const std::string& value);

}  // namespace isokit::cli
