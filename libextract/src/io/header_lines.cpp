#include "header_lines.hpp"

#include <array>

#include "isokit/error.hpp"

namespace isokit::io {

HeaderLines read_header_lines(InputFile& file, const std::function<bool(std::string_view)>& is_last,
                              std::string_view header_end) {
    HeaderLines header;
    std::string line;
    std::array<char, 1 << 14> buffer;
    std::uint64_t consumed = 0;  // bytes of the file up to and including the last complete line
    std::uint64_t position = 0;
    file.seek(0);
    for (;;) {
        const std::size_t got = file.read_some(buffer.data(), buffer.size());
        if (got == 0) break;
        for (std::size_t i = 0; i < got; ++i) {
            const char c = buffer[i];
            ++position;
            if (c == '\n') {
                if (!line.empty() && line.back() == '\r') line.pop_back();
                consumed = position;
                header.lines.push_back(std::move(line));
                line.clear();
                if (is_last(header.lines.back())) {
                    header.data_offset = consumed;
                    return header;
                }
                continue;
            }
            if (c == '\0')
                throw Error(file.path() + ": binary data (a NUL byte) at byte " + std::to_string(position - 1) +
                            " of the header, before " + std::string(header_end));
            line += c;
            if (position > max_header_bytes)
                throw Error(file.path() + ": header longer than " + std::to_string(max_header_bytes >> 20) +
                            " MiB without " + std::string(header_end) + "; this is not a text header");
        }
    }
    if (!line.empty()) {
        if (line.back() == '\r') line.pop_back();
        header.lines.push_back(std::move(line));
    }
    header.data_offset = file.size();
    header.reached_end = true;
    return header;
}

}  // namespace isokit::io
