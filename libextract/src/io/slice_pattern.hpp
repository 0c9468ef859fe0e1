#pragma once
// File-name patterns of slice stacks ("MRbrain.%d", "slice_%03d.raw"). The pattern is checked and
// taken apart once; names are then built from its parts, so a pattern never reaches printf whole
// and conversions such as %s or %n cannot be smuggled in.
#include <string>

namespace isokit::io {

struct SlicePattern {
    std::string prefix, suffix;  // literal text around the number ("%%" already turned into "%")
    std::string conversion;      // the validated integer conversion, e.g. "%03d"
};

// Exactly one conversion %[flags][width][.precision]d|i|u with flags from "-+ 0" and width and
// precision of at most 3 digits; "%%" is a literal percent sign. Throws Error naming the pattern.
SlicePattern parse_slice_pattern(const std::string& pattern);
std::string slice_file_name(const SlicePattern& pattern, int number);

}  // namespace isokit::io
