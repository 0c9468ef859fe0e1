#include "slice_pattern.hpp"

#include <cctype>
#include <cstdio>

#include "isokit/error.hpp"

namespace isokit::io {

SlicePattern parse_slice_pattern(const std::string& pattern) {
    SlicePattern p;
    bool found = false;
    auto fail = [&](const std::string& why) {
        return Error("slice pattern '" + pattern + "': " + why +
                     " (expected one integer conversion such as %d or %03d; write %% for a literal %)");
    };
    for (std::size_t i = 0; i < pattern.size(); ++i) {
        std::string& literal = found ? p.suffix : p.prefix;
        if (pattern[i] != '%') {
            literal += pattern[i];
            continue;
        }
        if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
            literal += '%';
            ++i;
            continue;
        }
        if (found) throw fail("more than one conversion");
        std::size_t j = i + 1;
        std::string spec = "%";
        while (j < pattern.size() && std::string_view("-+ 0").find(pattern[j]) != std::string_view::npos)
            spec += pattern[j++];
        auto digits = [&](const char* what) {
            std::size_t n = 0;
            while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j]))) {
                spec += pattern[j++];
                if (++n > 3) throw fail(std::string(what) + " longer than 3 digits");
            }
        };
        digits("width");
        if (j < pattern.size() && pattern[j] == '.') {
            spec += pattern[j++];
            digits("precision");
        }
        if (j >= pattern.size()) throw fail("conversion '" + pattern.substr(i) + "' is incomplete");
        const char c = pattern[j];
        if (c != 'd' && c != 'i' && c != 'u')
            throw fail("conversion '" + pattern.substr(i, j - i + 1) + "' is not an integer conversion");
        spec += c == 'u' ? 'd' : c;  // slice numbers are never negative (the reader checks): %u prints as %d
        p.conversion = spec;
        found = true;
        i = j;
    }
    if (!found) throw fail("no conversion for the slice number");
    return p;
}

std::string slice_file_name(const SlicePattern& pattern, int number) {
    // The conversion is one validated integer conversion of at most 999 characters: nothing else
    // can run, and the buffer always holds it.
    char buffer[1024];
    std::snprintf(buffer, sizeof buffer, pattern.conversion.c_str(), number);
    return pattern.prefix + buffer + pattern.suffix;
}

}  // namespace isokit::io
