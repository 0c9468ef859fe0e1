// read_raw and read_slice_stack: user-described data must match the file sizes exactly; slice
// patterns are validated; the MRbrain stack read slice by slice equals the single-file read.
#include <cmath>

#include "io_test_support.hpp"

using namespace isokit;
using isokit::test::require_error;
using isokit::test::sample;
using isokit::test::TempDir;
using isokit::test::write_file;

namespace {
RawOptions mrbrain_slice_options() {
    RawOptions raw;
    raw.dims = {256, 256, 0};
    raw.type = VoxelType::u16;
    raw.endian = Endian::big;
    raw.spacing = {1, 1, 2};
    return raw;
}
}  // namespace

TEST_CASE("raw files: header bytes, byte order, geometry", "[raw]") {
    TempDir dir;
    write_file(dir.file("v.bin"), std::string("HEAD") + std::string("\x01\x02\x03\x04\x05\x06\x07\x08", 8));
    RawOptions raw;
    raw.dims = {2, 1, 2};
    raw.type = VoxelType::u16;
    raw.endian = Endian::big;
    raw.header_bytes = 4;
    raw.spacing = {0.5, 1, 3};
    raw.origin = {1, 2, 3};
    const Volume v = read_raw(dir.file("v.bin"), raw);
    CHECK(v.value(0, 0, 0) == 0x0102);
    CHECK(v.value(1, 0, 1) == 0x0708);
    CHECK(v.spacing == Vec3{0.5, 1, 3});
    CHECK(v.origin == Vec3{1, 2, 3});
    CHECK(v.source == dir.file("v.bin"));
    raw.endian = Endian::little;
    CHECK(read_volume(dir.file("v.bin"), raw).value(0, 0, 0) == 0x0201);
}

TEST_CASE("raw files: wrong sizes and geometry are refused naming the file", "[raw][malformed]") {
    TempDir dir;
    write_file(dir.file("v.raw"), std::string(100, '\x05'));
    RawOptions raw;
    raw.dims = {10, 10, 1};
    CHECK(read_raw(dir.file("v.raw"), raw).value(9, 9, 0) == 5);
    raw.dims = {10, 10, 2};
    require_error([&] { read_raw(dir.file("v.raw"), raw); }, {"v.raw", "short", "100 missing"});
    raw.dims = {9, 10, 1};
    require_error([&] { read_raw(dir.file("v.raw"), raw); }, {"v.raw", "10 bytes more", "dimensions"});
    raw.dims = {10, 10, 1};
    raw.header_bytes = 1;
    require_error([&] { read_raw(dir.file("v.raw"), raw); }, {"v.raw", "short", "1 missing"});
    raw.header_bytes = 0;
    raw.dims = {10, 0, 1};
    require_error([&] { read_raw(dir.file("v.raw"), raw); }, {"v.raw", "dimension y is 0"});
    raw.dims = {std::size_t{1} << 40, std::size_t{1} << 40, 1};
    require_error([&] { read_raw(dir.file("v.raw"), raw); }, {"v.raw", "overflow"});
    raw.dims = {10, 10, 1};
    for (double bad : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
        raw.spacing = {1, 1, bad};
        require_error([&] { read_raw(dir.file("v.raw"), raw); }, {"v.raw", "spacing along z"});
    }
    raw.spacing = {1, 1, 1};
    ReadOptions small;
    small.max_bytes = 99;
    require_error([&] { read_raw(dir.file("v.raw"), raw, small); }, {"v.raw", "limit"});
    require_error([&] { read_raw(dir.file("nothing.raw"), raw); }, {"nothing.raw", "cannot open"});
    require_error([&] { read_volume(dir.file("v.raw")); }, {"v.raw", "unknown volume format"});
}

TEST_CASE("slice stack of MRbrain equals the single-file read", "[slices][samples]") {
    TempDir dir;
    const std::string whole = test::read_file(sample("MRbrain_256x256x109_uint16be.raw"));
    const std::size_t slice = 256 * 256 * 2;
    REQUIRE(whole.size() == 109 * slice);
    // The Stanford archive's own naming: MRbrain.1 .. MRbrain.109.
    for (int k = 1; k <= 109; ++k)
        write_file(dir.file("MRbrain." + std::to_string(k)), whole.substr((k - 1) * slice, slice));
    const Volume stack = read_slice_stack(dir.file("MRbrain.%d"), 1, 109, mrbrain_slice_options());
    const Volume single = read_volume(sample("MRbrain.nhdr"));
    CHECK(stack.dims == single.dims);
    CHECK(stack.type() == VoxelType::u16);
    CHECK(stack.spacing == single.spacing);
    CHECK(stack.source == dir.file("MRbrain.%d"));
    REQUIRE(stack.byte_size() == single.byte_size());
    CHECK(std::memcmp(stack.data(), single.data(), single.byte_size()) == 0);
    CHECK(value_range(stack) == std::array<double, 2>{1026, 5119});

    // A sub-range with zero-padded names and a header on every slice.
    RawOptions raw = mrbrain_slice_options();
    raw.header_bytes = 16;
    for (int k = 40; k <= 43; ++k)
        write_file(dir.file("s0" + std::to_string(k) + "%.img"),
                   std::string(16, 'h') + whole.substr((k - 1) * slice, slice));
    const Volume part = read_slice_stack(dir.file("s%03d%%.img"), 40, 43, raw);
    CHECK(part.dims == Dims{256, 256, 4});
    CHECK(std::memcmp(part.data(), static_cast<const char*>(single.data()) + 39 * slice, 4 * slice) == 0);
}

TEST_CASE("slice stacks: missing or short slices and bad patterns are refused", "[slices][malformed]") {
    TempDir dir;
    RawOptions raw;
    raw.dims = {4, 4, 99};
    for (int k = 0; k < 5; ++k) write_file(dir.file("sl." + std::to_string(k)), std::string(16, static_cast<char>(k)));
    const Volume v = read_slice_stack(dir.file("sl.%d"), 0, 4, raw);
    CHECK(v.dims == Dims{4, 4, 5});
    CHECK(v.value(3, 3, 4) == 4);

    require_error([&] { read_slice_stack(dir.file("sl.%d"), 0, 5, raw); }, {"sl.5", "slice 5", "missing"});
    write_file(dir.file("sl.2"), std::string(15, 'x'));
    require_error([&] { read_slice_stack(dir.file("sl.%d"), 0, 4, raw); }, {"sl.2", "slice 2", "short", "1 missing"});
    write_file(dir.file("sl.2"), std::string(17, 'x'));
    require_error([&] { read_slice_stack(dir.file("sl.%d"), 0, 4, raw); }, {"sl.2", "slice 2", "1 extra"});
    write_file(dir.file("sl.2"), std::string(16, 'x'));
    require_error([&] { read_slice_stack(dir.file("sl.%d"), 3, 2, raw); }, {"sl.%d", "range"});
    require_error([&] { read_slice_stack(dir.file("sl.%d"), -1, 2, raw); }, {"sl.%d", "range"});
    ReadOptions small;
    small.max_bytes = 50;
    require_error([&] { read_slice_stack(dir.file("sl.%d"), 0, 4, raw, small); }, {"sl.%d", "limit"});
    RawOptions zero = raw;
    zero.dims = {4, 0, 1};
    require_error([&] { read_slice_stack(dir.file("sl.%d"), 0, 4, zero); }, {"sl.%d", "dimension y is 0"});

    for (const char* bad : {"%s%n", "slice%n", "%s", "%d%d", "nothing", "%5$d", "%ld", "%x", "%1000d", "%.5000d", "%*d",
                            "%", "end%", "%#d", "%lld"}) {
        INFO(bad);
        require_error([&] { read_slice_stack(dir.file(bad), 0, 4, raw); }, {bad, "slice pattern"});
    }
}
