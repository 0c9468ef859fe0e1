#pragma once
// Paths of detached data files, which NRRD and MetaImage give relative to the header's folder.
#include <string>
#include <string_view>

namespace isokit::io {

// `name` as is when absolute, else joined to the folder of `header`.
std::string data_file_path(const std::string& header, std::string_view name);

}  // namespace isokit::io
