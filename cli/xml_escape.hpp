#pragma once
// Text placed in the SVG plots the commands write (responses, bench Pareto plots).
#include <string>

namespace isokit::cli {

// `s` with &, <, > and " replaced by their entities, safe inside SVG/XML text and quoted attributes.
std::string xml_escape(const std::string& s);

}  // namespace isokit::cli
