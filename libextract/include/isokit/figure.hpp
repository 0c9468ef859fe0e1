#pragma once
// A named figure of a report (counts, measures, flags, words), for front ends to map to their own
// types: one list, so that the CLI's JSON and the Python module's dicts cannot drift apart.
#include <cstddef>
#include <string>
#include <variant>

namespace isokit {

// `name` is a report key; "group.key" nests (error.mean is {"error": {"mean": ...}}).
// monostate: not measured (JSON null, Python None); std::size_t: a count; double: a measure
// (degrees, seconds, world units, fractions).
struct Figure {
    std::string name;
    std::variant<std::monostate, bool, std::size_t, double, std::string> value;
};

}  // namespace isokit
