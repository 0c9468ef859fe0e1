// Headerless raw reader: the input carries the user's options (what --dims/--type/--endian/
// --spacing/--header-bytes would give) followed by the file's bytes:
//   bytes 0..11  nx, ny, nz (u32 little-endian each)
//   byte  12     voxel type (mod 8, in VoxelType order u8 i8 u16 i16 u32 i32 f32 f64)
//   byte  13     bit 0: big endian
//   bytes 14..15 header bytes (u16 little-endian)
//   bytes 16..18 spacing of x, y, z, each an index into kSpacings (mod 8)
//   bytes 19..   the raw file
#include <cmath>
#include <limits>

#include "harness_support.hpp"
#include "isokit/io/read_volume.hpp"

namespace {

constexpr double kSpacings[8] = {
    1.0,   0.5, 2.5, 0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
    1e-300};

std::uint32_t u32_at(const std::uint8_t* p) {
    return std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 | std::uint32_t{p[3]} << 24;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace isokit;
    constexpr std::size_t header = 19;
    if (size < header) return 0;
    RawOptions raw;
    raw.dims = {u32_at(data), u32_at(data + 4), u32_at(data + 8)};
    raw.type = static_cast<VoxelType>(data[12] % 8);
    raw.endian = (data[13] & 1) ? Endian::big : Endian::little;
    raw.header_bytes = std::size_t{data[14]} | std::size_t{data[15]} << 8;
    raw.spacing = {kSpacings[data[16] % 8], kSpacings[data[17] % 8], kSpacings[data[18] % 8]};
    const std::string path = fuzz::scratch().write("input.raw", data + header, size - header);
    fuzz::read_and_check([&] { return read_raw(path, raw, ReadOptions{fuzz::max_bytes}); });
    return 0;
}
