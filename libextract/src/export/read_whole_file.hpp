#pragma once
// Internal to the export module: the readers load a file whole, then parse it in memory.
#include <string>
#include <vector>

namespace isokit {

// Throws Error naming `path` if it is missing, not a regular file or unreadable.
std::vector<char> read_whole_file(const std::string& path);

}  // namespace isokit
