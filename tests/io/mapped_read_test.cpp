// Voxels without copies: uncompressed native-order data are a read-only mapping of the file, the
// rest is read into uninitialised memory and swapped block by block; both give the same voxels for
// any thread count, and a file that shrinks under the reader gives an error, not SIGBUS.
#include <sys/mman.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "../../libextract/src/io/input_file.hpp"
#include "io_test_support.hpp"

using namespace isokit;
using isokit::test::require_error;
using isokit::test::TempDir;
using isokit::test::write_file;

namespace {

// The path of the file mapped at `address` in this process, from /proc/self/maps ("" if none).
std::string mapped_file_at(const void* address) {
    std::ifstream maps("/proc/self/maps");
    const auto a = reinterpret_cast<std::uintptr_t>(address);
    std::string line;
    while (std::getline(maps, line)) {
        std::istringstream in(line);
        std::string range, perms, offset, dev, inode, path;
        in >> range >> perms >> offset >> dev >> inode >> path;
        const auto dash = range.find('-');
        const auto lo = std::stoull(range.substr(0, dash), nullptr, 16),
                   hi = std::stoull(range.substr(dash + 1), nullptr, 16);
        if (a >= lo && a < hi) return path;
    }
    return "";
}

// A detached NRRD header for `raw` (f32 nx x ny x nz, given endianness and byte skip).
std::string nhdr(const std::string& raw, Dims d, const char* endian, std::size_t skip = 0) {
    return "NRRD0004\ntype: float\ndimension: 3\nsizes: " + std::to_string(d[0]) + " " + std::to_string(d[1]) + " " +
           std::to_string(d[2]) + "\nendian: " + endian + "\nencoding: raw\nbyte skip: " + std::to_string(skip) +
           "\ndata file: " + raw + "\n";
}

// f32 voxels v(i) = i * 0.25 - 1000 in little- or big-endian bytes.
std::string float_bytes(std::size_t count, bool big) {
    std::string out(count * 4, '\0');
    for (std::size_t i = 0; i < count; ++i) {
        const float f = static_cast<float>(i) * 0.25f - 1000.0f;
        std::uint32_t u;
        std::memcpy(&u, &f, 4);
        if (big) u = __builtin_bswap32(u);
        std::memcpy(out.data() + 4 * i, &u, 4);
    }
    return out;
}

std::string voxel_bytes(const Volume& v) { return test::bytes_of(v.data(), v.byte_size()); }

}  // namespace

TEST_CASE("mapped read: native raw voxels are a view of the file, not a copy", "[mapped]") {
    TempDir dir;
    const Dims d{64, 48, 40};  // 480 KiB, several pages
    write_file(dir.file("v.raw"), float_bytes(d[0] * d[1] * d[2], false));
    write_file(dir.file("v.nhdr"), nhdr("v.raw", d, "little"));
    const Volume mapped = read_volume(dir.file("v.nhdr"));
    REQUIRE(mapped.external);
    const std::string raw_path = std::filesystem::canonical(dir.file("v.raw")).string();
    CHECK(mapped_file_at(mapped.data()) == raw_path);
    ReadOptions copy;
    copy.map = false;
    const Volume read = read_volume(dir.file("v.nhdr"), std::nullopt, copy);
    CHECK(mapped_file_at(read.data()) != raw_path);  // the heap or an anonymous mapping
    CHECK(voxel_bytes(mapped) == voxel_bytes(read));
    CHECK(mapped.value(5, 2, 3) == Approx((5 + 64 * (2 + 48 * 3)) * 0.25 - 1000));
    CHECK(value_range(mapped) == std::array<double, 2>{-1000.0, (d[0] * d[1] * d[2] - 1) * 0.25 - 1000});
    // The volume keeps the mapping alive after the reader has closed the file, and copies share it.
    const Volume other = mapped;
    CHECK(other.data() == mapped.data());

    // A byte skip that leaves the floats misaligned cannot be viewed as float: read into memory.
    std::string shifted = "abc" + float_bytes(d[0] * d[1] * d[2], false);
    write_file(dir.file("s.raw"), shifted);
    write_file(dir.file("s.nhdr"), nhdr("s.raw", d, "little", 3));
    const Volume s = read_volume(dir.file("s.nhdr"));
    CHECK(mapped_file_at(s.data()) != std::filesystem::canonical(dir.file("s.raw")).string());
    CHECK(voxel_bytes(s) == voxel_bytes(read));
}

TEST_CASE("mapped read: swapped and compressed voxels are the same for any thread count", "[mapped]") {
    TempDir dir;
    const Dims d{256, 128, 80};  // 10 MiB: several 4 MiB read blocks
    const std::size_t n = d[0] * d[1] * d[2];
    write_file(dir.file("big.raw"), float_bytes(n, true));
    write_file(dir.file("big.nhdr"), nhdr("big.raw", d, "big"));
    write_file(dir.file("little.raw"), float_bytes(n, false));
    write_file(dir.file("little.nhdr"), nhdr("little.raw", d, "little"));
    const Volume little = read_volume(dir.file("little.nhdr"));
    std::string one, two;
    tbb::task_arena(1).execute([&] { one = voxel_bytes(read_volume(dir.file("big.nhdr"))); });
    tbb::task_arena(2).execute([&] { two = voxel_bytes(read_volume(dir.file("big.nhdr"))); });
    CHECK(one == voxel_bytes(little));
    CHECK(two == one);
    // gzip, then swapped in parallel: the round trip through write_nrrd gives the same voxels.
    write_nrrd(little, dir.file("z.nrrd"), true);
    CHECK(voxel_bytes(read_volume(dir.file("z.nrrd"))) == voxel_bytes(little));
}

TEST_CASE("mapped read: the value range is one pass and still names the first NaN", "[mapped]") {
    TempDir dir;
    const Dims d{100, 90, 80};
    std::string bytes = float_bytes(d[0] * d[1] * d[2], false);
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    std::memcpy(bytes.data() + 4 * (7 + 100 * (8 + 90 * 70)), &inf, 4);  // later in index order
    std::memcpy(bytes.data() + 4 * (3 + 100 * (4 + 90 * 5)), &nan, 4);   // the first one
    write_file(dir.file("n.raw"), bytes);
    write_file(dir.file("n.nhdr"), nhdr("n.raw", d, "little"));
    {
        const Volume v = read_volume(dir.file("n.nhdr"));
        for (int threads : {1, 2})
            tbb::task_arena(threads).execute([&] {
                require_error([&] { value_range(v, "n.nhdr"); }, {"n.nhdr", "voxel (3, 4, 5)", "nan"});
            });
    }  // unmapped before the file is rewritten
    std::memcpy(bytes.data() + 4 * (3 + 100 * (4 + 90 * 5)), "\0\0\0\0", 4);
    write_file(dir.file("n.raw"), bytes);
    require_error([&] { check_finite(read_volume(dir.file("n.nhdr")), "n.nhdr"); }, {"voxel (7, 8, 70)", "inf"});
}

TEST_CASE("mapped read: a file that shrinks under the reader is an error, not SIGBUS", "[mapped][malformed]") {
    TempDir dir;
    const std::string path = dir.file("shrinks.raw");
    write_file(path, std::string(3 * 4096 + 100, 'x'));
    {
        // The size is read once, at open; the file shrinks before the voxels are mapped.
        io::InputFile file(path);
        REQUIRE(::truncate(path.c_str(), 4096) == 0);
        require_error([&] { (void)file.map(100, 3 * 4096); }, {"shrinks.raw", "changed size while being read"});
        // The same for the copying read, block by block.
        std::string out(3 * 4096, '\0');
        require_error([&] { file.read_at(out.data(), out.size(), 100, "voxel data"); },
                      {"shrinks.raw", "voxel data", "changed size while being read"});
    }
    // Through the reader: the header's promise is checked against the size at open, then the data
    // read; a header promising more than the file holds is the usual short-data error.
    write_file(dir.file("v.nhdr"), nhdr("shrinks.raw", {64, 32, 1}, "little"));
    require_error([&] { read_volume(dir.file("v.nhdr")); }, {"shrinks.raw", "data is short"});
}
