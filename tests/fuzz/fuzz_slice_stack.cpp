// Slice-stack reader. The input carries the options and the slice files:
//   bytes 0..1 nx, 2..3 ny (u16 LE), 4..5 first, 6..7 last (i16 LE)
//   byte 8 voxel type (mod 8), byte 9 bit 0: big endian, byte 10 header bytes per slice
//   byte 11 pattern: < 4 picks one of kPatterns (slice files are written for it); otherwise the
//           pattern is fuzzed too: byte 13 is its length L and bytes 14..14+L its text ('/' becomes
//           '_' so it stays in the scratch folder), and no slice files exist
//   byte 12 how many slice files to write (mod 17), numbered first, first + 1, ...
//   rest    the slice files' bytes, split evenly (the last one takes what is left)
#include <filesystem>

#include "harness_support.hpp"
#include "isokit/io/read_volume.hpp"

namespace {

struct NamedPattern {
    const char* pattern;  // what the user gives
    const char* format;   // a constant printf format making the same names (never user text)
};
constexpr NamedPattern kPatterns[4] = {
    {"s%d", "s%d"}, {"s%03d", "s%03d"}, {"slice.%i.raw", "slice.%i.raw"}, {"MR%+d", "MR%+d"}};

int i16_at(const std::uint8_t* p) { return static_cast<std::int16_t>(std::uint16_t(p[0] | p[1] << 8)); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace isokit;
    if (size < 14) return 0;
    RawOptions raw;
    raw.dims = {std::size_t(data[0] | data[1] << 8), std::size_t(data[2] | data[3] << 8), 0};
    const int first = i16_at(data + 4), last = i16_at(data + 6);
    raw.type = static_cast<VoxelType>(data[8] % 8);
    raw.endian = (data[9] & 1) ? Endian::big : Endian::little;
    raw.header_bytes = data[10];
    const unsigned count = data[12] % 17;

    // A fresh folder per input, so slices of an earlier input never leak into this one.
    const std::string dir = fuzz::scratch().dir() + "/stack";
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    std::filesystem::create_directory(dir);

    std::size_t at = 14;
    std::string pattern;
    if (data[11] < 4) {
        const NamedPattern& p = kPatterns[data[11]];
        pattern = dir + "/" + p.pattern;
        const std::size_t rest = size - at;
        const std::size_t each = count ? rest / count : 0;
        for (unsigned s = 0; s < count; ++s) {
            char name[64];
            std::snprintf(name, sizeof name, p.format, first + static_cast<int>(s));
            const std::size_t n = s + 1 == count ? size - at : each;
            fuzz::scratch().write(std::string("stack/") + name, data + at, n);
            at += n;
        }
    } else {
        const std::size_t length = std::min<std::size_t>(data[13], size - at);
        std::string text(reinterpret_cast<const char*>(data + at), length);
        for (char& c : text)
            if (c == '/') c = '_';
        pattern = dir + "/" + text;
    }
    fuzz::read_and_check([&] { return read_slice_stack(pattern, first, last, raw, ReadOptions{fuzz::max_bytes}); });
    return 0;
}
