#pragma once
// Reads the text header at the start of a file line by line, up to a line that ends it, without
// ever reading (or buffering) the binary data behind it.
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "input_file.hpp"

namespace isokit::io {

struct HeaderLines {
    std::vector<std::string> lines;  // without line terminators ("\n" or "\r\n")
    std::uint64_t data_offset = 0;   // the byte after the last line read
    bool reached_end = false;        // the file ended before a line ended the header
};

// Headers longer than this are refused: no real volume header comes close, and the limit keeps a
// binary file without line breaks from being buffered whole.
inline constexpr std::uint64_t max_header_bytes = 16u << 20;

// Reads lines until `is_last(line)` is true (that line included) or the end of the file. Throws
// Error naming the file and `header_end` (what ends the header, for the message) if the header
// holds a NUL byte or exceeds max_header_bytes.
HeaderLines read_header_lines(InputFile& file, const std::function<bool(std::string_view)>& is_last,
                              std::string_view header_end);

}  // namespace isokit::io
