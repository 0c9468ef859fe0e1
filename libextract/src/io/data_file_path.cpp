#include "data_file_path.hpp"

#include <filesystem>

namespace isokit::io {

std::string data_file_path(const std::string& header, std::string_view name) {
    const std::filesystem::path file{std::string(name)};
    if (file.is_absolute()) return file.string();
    return (std::filesystem::path(header).parent_path() / file).lexically_normal().string();
}

}  // namespace isokit::io
