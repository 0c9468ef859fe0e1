// The bad-input table: one test per way a volume, an option or the output can be wrong, run end to
// end through the isokit binary. Each row crafts its files in a fresh folder and checks
//  - the exit code (1 for bad data or a failed write, 2 for bad usage, 0 for a warning),
//  - that stderr names the file and the problem (and no sanitizer or crash report appears),
//  - that the output keeps its previous bytes and nothing else (no temp file) is left beside it.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

// A folder of the test's own, removed at the end of the test.
struct Folder {
    fs::path path;
    Folder() {
        std::string pattern = (fs::temp_directory_path() / "isokit-bad-input-XXXXXX").string();
        REQUIRE(::mkdtemp(pattern.data()) != nullptr);
        path = pattern;
    }
    ~Folder() {
        std::error_code ec;
        fs::permissions(path, fs::perms::owner_all, fs::perm_options::add, ec);
        fs::remove_all(path, ec);
    }
    std::string operator/(const std::string& name) const { return (path / name).string(); }
};

void write_bytes(const std::string& path, const std::string& bytes) {
    std::ofstream f(path, std::ios::binary);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    REQUIRE(f.good());
}

std::string read_bytes(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

template <class T>
std::string bytes_of(const std::vector<T>& values) {
    return std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

std::string quoted(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// gzip of `data` by the gzip command (-n: no name or time stamp), so that this test needs no zlib.
std::string gzip(const std::string& data) {
    const std::string base =
        (fs::temp_directory_path() / ("isokit-bad-input-gz-" + std::to_string(::getpid()))).string();
    write_bytes(base, data);
    REQUIRE(std::system(("gzip -n -c " + quoted(base) + " > " + quoted(base + ".gz")).c_str()) == 0);
    const std::string z = read_bytes(base + ".gz");
    std::remove(base.c_str());
    std::remove((base + ".gz").c_str());
    return z;
}

struct Run {
    int code = -1;  // exit code, or -1 when killed by a signal
    int signal = 0;
    std::string out, err;
};

// Runs `isokit ARGS` through /bin/sh (so that rows can set limits first: `prefix` runs before it),
// stdout and stderr captured in files outside the folder under test.
Run isokit(const std::string& args, const std::string& prefix = "") {
    static int counter = 0;
    const std::string base = (fs::temp_directory_path() /
                              ("isokit-bad-input-run-" + std::to_string(::getpid()) + "-" + std::to_string(counter++)))
                                 .string();
    const std::string command = prefix + " " + quoted(ISOKIT_CLI) + " " + args + " >" + quoted(base + ".out") + " 2>" +
                                quoted(base + ".err") + " </dev/null";
    const std::string shell = "/bin/sh -c " + quoted(command);
    const int status = std::system(shell.c_str());
    Run r;
    if (WIFEXITED(status)) {
        r.code = WEXITSTATUS(status);
    } else if (WIFSIGNALED(status)) {
        r.signal = WTERMSIG(status);
    }
    r.out = read_bytes(base + ".out");
    r.err = read_bytes(base + ".err");
    std::remove((base + ".out").c_str());
    std::remove((base + ".err").c_str());
    // The shell itself reports a signal with exit code 128 + n.
    if (r.code > 128) r.signal = r.code - 128;
    INFO("isokit " << args << "\nexit " << r.code << " signal " << r.signal << "\nstderr: " << r.err);
    CHECK(r.signal == 0);
    CHECK(r.err.find("Sanitizer") == std::string::npos);
    CHECK(r.err.find("runtime error") == std::string::npos);
    CHECK(r.err.find("terminate called") == std::string::npos);
    return r;
}

bool matches(const std::string& text, const std::string& pattern) {
    return std::regex_search(text, std::regex(pattern, std::regex::icase | std::regex::ECMAScript));
}

std::set<std::string> listing(const fs::path& dir) {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
    return names;
}

const std::string kPrevious = "previous output, must survive\n";

// A failing data row: exit 1, "isokit: error:" naming `file` and matching `problem`, the existing
// output file unchanged and no other file created in the folder.
void expect_data_error(const Folder& dir, const std::string& args, const std::string& file, const std::string& problem,
                       const std::string& prefix = "") {
    const std::string out = dir / "out.ply";
    write_bytes(out, kPrevious);
    const auto before = listing(dir.path);
    const Run r = isokit(args + " -o " + quoted(out), prefix);
    INFO("stderr: " << r.err);
    CHECK(r.code == 1);
    CHECK(matches(r.err, "isokit: error: "));
    CHECK(r.err.find(fs::path(file).filename().string()) != std::string::npos);
    CHECK(matches(r.err, problem));
    CHECK(read_bytes(out) == kPrevious);
    CHECK(listing(dir.path) == before);
}

// NRRD with an attached header: `fields` between the magic line and the blank line.
std::string nrrd(const std::string& fields, const std::string& data) { return "NRRD0004\n" + fields + "\n" + data; }

std::string u8_ramp(std::size_t n) {
    std::string s(n, '\0');
    for (std::size_t i = 0; i < n; ++i) s[i] = static_cast<char>(i * 7 % 251);
    return s;
}

// NIfTI-1 single-file header (348 bytes + 4 extension bytes), little-endian, 3-D.
std::string nifti_header(int nx, int ny, int nz, short datatype, short bitpix, float vox_offset, float spacing = 1.0f) {
    std::string h(352, '\0');
    auto put = [&h](std::size_t at, const auto& v) { std::memcpy(h.data() + at, &v, sizeof v); };
    put(0, std::int32_t{348});
    const std::int16_t dim[8] = {
        3, static_cast<std::int16_t>(nx), static_cast<std::int16_t>(ny), static_cast<std::int16_t>(nz), 1, 1, 1, 1};
    std::memcpy(h.data() + 40, dim, sizeof dim);
    put(70, datatype);
    put(72, bitpix);
    const float pixdim[8] = {1, spacing, spacing, spacing, 1, 1, 1, 1};
    std::memcpy(h.data() + 76, pixdim, sizeof pixdim);
    put(108, vox_offset);
    std::memcpy(h.data() + 344, "n+1\0", 4);
    return h;
}

const char* kExtract = "extract --quiet --iso 100 ";

}  // namespace

TEST_CASE("bad input: truncated data (NRRD raw data cut short)", "[bad-input]") {
    Folder dir;
    const std::string vol = dir / "truncated.nrrd";
    write_bytes(vol, nrrd("type: uint8\ndimension: 3\nsizes: 8 8 8\nencoding: raw\n", u8_ramp(300)));
    expect_data_error(dir, kExtract + quoted(vol), vol, "(ends after|short|truncat|missing|expected).*\\d");
}

TEST_CASE("bad input: header that lies about sizes (MetaImage DimSize beyond its data)", "[bad-input]") {
    Folder dir;
    const std::string vol = dir / "liar.mha";
    write_bytes(
        vol, "NDims = 3\nDimSize = 1000 1000 1000\nElementType = MET_USHORT\nElementDataFile = LOCAL\n" + u8_ramp(64));
    expect_data_error(dir, kExtract + quoted(vol), vol, "(ends after|short|truncat|missing|holds only|expected)");
}

TEST_CASE("bad input: dims whose product overflows 64 bits", "[bad-input]") {
    Folder dir;
    const std::string vol = dir / "overflow.nrrd";
    write_bytes(vol, nrrd("type: uint8\ndimension: 3\nsizes: 4294967296 4294967296 16\nencoding: raw\n", u8_ramp(64)));
    expect_data_error(dir, kExtract + quoted(vol), vol, "overflow");
}

TEST_CASE("bad input: dims that need more memory than the machine has", "[bad-input]") {
    // A sparse 30 GB data file: the data really is there (so no size check refuses it first), the
    // machine's memory is what must stop the reader, before it allocates.
    Folder dir;
    const std::string data = dir / "huge.raw";
    const std::uintmax_t bytes = 30000ull * 1000 * 1000;
    { std::ofstream(data, std::ios::binary).put('\0'); }
    std::error_code ec;
    fs::resize_file(data, bytes, ec);
    if (ec) {
        WARN("cannot make a sparse 30 GB file here (" << ec.message() << "); row not run");
        return;
    }
    const std::string vol = dir / "huge.nhdr";
    write_bytes(vol,
                "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 30000 1000 1000\nencoding: raw\n"
                "data file: huge.raw\n\n");
    expect_data_error(dir, kExtract + quoted(vol), vol, "(memory|limit).*MiB");
}

TEST_CASE("bad input: --max-memory below the volume's size", "[bad-input]") {
    Folder dir;
    const std::string vol = dir / "two_mib.raw";
    write_bytes(vol, u8_ramp(128 * 128 * 128));
    expect_data_error(dir, kExtract + quoted(vol) + " --dims 128,128,128 --type u8 --max-memory 1M", vol,
                      "(memory|limit|max)");
}

TEST_CASE("bad input: zero spacing (NRRD spacings)", "[bad-input]") {
    Folder dir;
    const std::string vol = dir / "zero_spacing.nrrd";
    write_bytes(vol, nrrd("type: uint8\ndimension: 3\nsizes: 2 2 2\nspacings: 1 0 1\nencoding: raw\n", u8_ramp(8)));
    expect_data_error(dir, kExtract + quoted(vol), vol, "spacing");
}

TEST_CASE("bad input: negative spacing (MetaImage ElementSpacing)", "[bad-input]") {
    Folder dir;
    const std::string vol = dir / "negative_spacing.mha";
    write_bytes(vol,
                "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementSpacing = 1 -0.5 1\n"
                "ElementDataFile = LOCAL\n" +
                    u8_ramp(8));
    expect_data_error(dir, kExtract + quoted(vol), vol, "spacing");
}

TEST_CASE("bad input: NaN spacing (NIfTI pixdim)", "[bad-input]") {
    Folder dir;
    const std::string vol = dir / "nan_spacing.nii";
    write_bytes(vol, nifti_header(2, 2, 2, 2, 8, 352, std::numeric_limits<float>::quiet_NaN()) + u8_ramp(8));
    expect_data_error(dir, kExtract + quoted(vol), vol, "(spacing|pixdim)");
}

TEST_CASE("bad input: non-positive --spacing for a raw file is a usage error", "[bad-input]") {
    Folder dir;
    const std::string vol = dir / "ok.raw";
    write_bytes(vol, u8_ramp(8));
    const std::string out = dir / "out.ply";
    write_bytes(out, kPrevious);
    const Run r = isokit(kExtract + quoted(vol) + " --dims 2,2,2 --type u8 --spacing 1,0,1 -o " + quoted(out));
    CHECK(r.code == 2);
    CHECK(matches(r.err, "--spacing"));
    CHECK(read_bytes(out) == kPrevious);
}

TEST_CASE("bad input: unknown voxel type (NRRD type)", "[bad-input]") {
    Folder dir;
    const std::string vol = dir / "unknown_type.nrrd";
    write_bytes(vol, nrrd("type: quaternion\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n", u8_ramp(64)));
    expect_data_error(dir, kExtract + quoted(vol), vol, "type");
}

TEST_CASE("bad input: unknown voxel type (MetaImage ElementType)", "[bad-input]") {
    Folder dir;
    const std::string vol = dir / "unknown_type.mha";
    write_bytes(vol, "NDims = 3\nDimSize = 2 2 2\nElementType = MET_COMPLEX\nElementDataFile = LOCAL\n" + u8_ramp(64));
    expect_data_error(dir, kExtract + quoted(vol), vol, "ElementType");
}

TEST_CASE("bad input: corrupt gzip (NRRD gzip encoding, garbage stream)", "[bad-input]") {
    Folder dir;
    const std::string vol = dir / "corrupt.nrrd";
    std::string z = gzip(u8_ramp(512));
    for (std::size_t i = 12; i < z.size() - 8; i += 3) z[i] = static_cast<char>(z[i] ^ 0x5A);
    write_bytes(vol, nrrd("type: uint8\ndimension: 3\nsizes: 8 8 8\nencoding: gzip\n", z));
    expect_data_error(dir, kExtract + quoted(vol), vol, "(gzip|inflate|corrupt|compress|deflate|zlib)");
}

TEST_CASE("bad input: corrupt gzip (.nii.gz with a broken checksum)", "[bad-input]") {
    Folder dir;
    const std::string vol = dir / "corrupt.nii.gz";
    std::string z = gzip(nifti_header(4, 4, 4, 2, 8, 352) + u8_ramp(64));
    z[z.size() - 6] = static_cast<char>(z[z.size() - 6] ^ 0xFF);  // CRC32 trailer
    write_bytes(vol, z);
    expect_data_error(dir, kExtract + quoted(vol), vol, "(gzip|inflate|corrupt|compress|crc|check)");
}

TEST_CASE("bad input: corrupt gzip (truncated .nii.gz)", "[bad-input]") {
    Folder dir;
    const std::string vol = dir / "cut.nii.gz";
    const std::string z = gzip(nifti_header(8, 8, 8, 2, 8, 352) + u8_ramp(512));
    write_bytes(vol, z.substr(0, z.size() / 2));
    expect_data_error(dir, kExtract + quoted(vol), vol, "(gzip|inflate|corrupt|compress|truncat|ends|short)");
}

TEST_CASE("bad input: NIfTI vox_offset beyond the end of the file", "[bad-input]") {
    Folder dir;
    const std::string vol = dir / "far_offset.nii";
    write_bytes(vol, nifti_header(2, 2, 2, 2, 8, 1.0e9f) + u8_ramp(8));
    expect_data_error(dir, kExtract + quoted(vol), vol, "(vox_offset|ends|short)");
}

TEST_CASE("bad input: NIfTI vox_offset inside the header", "[bad-input]") {
    Folder dir;
    const std::string vol = dir / "early_offset.nii";
    write_bytes(vol, nifti_header(2, 2, 2, 2, 8, 100.0f) + u8_ramp(8));
    expect_data_error(dir, kExtract + quoted(vol), vol, "vox_offset");
}

TEST_CASE("bad input: NIfTI vox_offset not finite", "[bad-input]") {
    Folder dir;
    const std::string vol = dir / "nan_offset.nii";
    write_bytes(vol, nifti_header(2, 2, 2, 2, 8, std::numeric_limits<float>::quiet_NaN()) + u8_ramp(8));
    expect_data_error(dir, kExtract + quoted(vol), vol, "vox_offset");
}

TEST_CASE("bad input: slice stack with a missing slice", "[bad-input]") {
    Folder dir;
    for (int s : {1, 2, 4}) write_bytes(dir / ("slice" + std::to_string(s)), u8_ramp(16));
    expect_data_error(dir, kExtract + quoted(dir / "slice%d") + " --slices 1..4 --dims 4,4 --type u8", dir / "slice3",
                      "(cannot open|no such|missing)");
}

TEST_CASE("bad input: slice stack with a short slice", "[bad-input]") {
    Folder dir;
    for (int s : {1, 2, 3}) write_bytes(dir / ("slice" + std::to_string(s)), u8_ramp(s == 2 ? 15 : 16));
    expect_data_error(dir, kExtract + quoted(dir / "slice%d") + " --slices 1..3 --dims 4,4 --type u8", dir / "slice2",
                      "(\\b15\\b|short|ends|size|holds)");
}

TEST_CASE("bad input: NaN voxels", "[bad-input]") {
    Folder dir;
    const std::string vol = dir / "nan.nrrd";
    std::vector<float> v(8, 1.0f);
    v[5] = std::numeric_limits<float>::quiet_NaN();
    write_bytes(vol, nrrd("type: float\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n", bytes_of(v)));
    // voxel 5 is (1, 0, 1)
    expect_data_error(dir, "extract --quiet --iso 0.5 " + quoted(vol), vol,
                      "(nan|finite).*1, ?0, ?1|1, ?0, ?1.*(nan|finite)");
}

TEST_CASE("bad input: Inf voxels", "[bad-input]") {
    Folder dir;
    const std::string vol = dir / "inf.nrrd";
    std::vector<double> v(8, 1.0);
    v[2] = -std::numeric_limits<double>::infinity();
    write_bytes(vol, nrrd("type: double\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n", bytes_of(v)));
    expect_data_error(dir, "extract --quiet --iso 0.5 " + quoted(vol), vol, "(inf|finite)");
}

TEST_CASE("bad input: iso outside the value range warns and writes a valid empty mesh", "[bad-input]") {
    Folder dir;
    const std::string vol = dir / "ramp.nrrd";
    write_bytes(vol, nrrd("type: uint8\ndimension: 3\nsizes: 4 4 4\nencoding: raw\n", u8_ramp(64)));
    const std::string out = dir / "empty.ply";
    const Run r = isokit("extract --quiet --iso 1000 " + quoted(vol) + " --ascii -o " + quoted(out));
    CHECK(r.code == 0);
    CHECK(matches(r.err, "warning: .*iso 1000.*outside"));
    CHECK(matches(r.err, "ramp\\.nrrd"));
    const std::string ply = read_bytes(out);
    CHECK(ply.rfind("ply\n", 0) == 0);
    CHECK(matches(ply, "element vertex 0\\b"));
    CHECK(matches(ply, "end_header\n$"));
}

TEST_CASE("bad input: output path in a missing folder", "[bad-input]") {
    Folder dir;
    const std::string out = dir / "no/such/folder/out.ply";
    const auto before = listing(dir.path);
    const Run r = isokit("extract --quiet sample:sphere:16x16x16 -o " + quoted(out));
    CHECK(r.code == 1);
    CHECK(matches(r.err, "isokit: error: .*no/such/folder"));
    CHECK_FALSE(fs::exists(dir / "no"));
    CHECK(listing(dir.path) == before);
}

TEST_CASE("bad input: unwritable folder (run as nobody)", "[bad-input]") {
    // Root ignores permission bits, so the command runs as `nobody` (setpriv) against a folder
    // it may enter but not write, holding an output it may not replace.
    if (std::system("command -v setpriv >/dev/null 2>&1") != 0 ||
        std::system("setpriv --reuid=65534 --regid=65534 --clear-groups true >/dev/null 2>&1") != 0) {
        WARN("setpriv cannot switch to nobody here; row not run");
        return;
    }
    Folder dir;
    fs::permissions(dir.path, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                  fs::perms::others_read | fs::perms::others_exec);
    const std::string out = dir / "out.ply";
    write_bytes(out, kPrevious);
    // The binary must be reachable by nobody for the row to mean anything.
    if (std::system(("setpriv --reuid=65534 --regid=65534 --clear-groups test -x " + quoted(ISOKIT_CLI)).c_str()) !=
        0) {
        WARN("the isokit binary is not executable by nobody; row not run");
        return;
    }
    const auto before = listing(dir.path);
    const Run r = isokit("extract --quiet sample:sphere:16x16x16 -o " + quoted(out),
                         "setpriv --reuid=65534 --regid=65534 --clear-groups");
    CHECK(r.code == 1);
    CHECK(matches(r.err, "isokit: error: .*out\\.ply"));
    CHECK(matches(r.err, "(permission|denied|cannot)"));
    CHECK(read_bytes(out) == kPrevious);
    CHECK(listing(dir.path) == before);
}

TEST_CASE("bad input: folder that refuses new files even to root (/proc)", "[bad-input]") {
    const Run r = isokit("extract --quiet sample:sphere:16x16x16 -o /proc/isokit-out.ply");
    CHECK(r.code == 1);
    CHECK(matches(r.err, "isokit: error: .*/proc/isokit-out\\.ply"));
    CHECK_FALSE(fs::exists("/proc/isokit-out.ply"));
}

TEST_CASE("bad input: full disk (file-size limit, SIGXFSZ ignored)", "[bad-input]") {
    // ulimit -f counts 512-byte blocks: 4 blocks = 2 KiB, far less than the sphere's mesh. With
    // SIGXFSZ ignored the oversized write fails with EFBIG, as on a full disk.
    Folder dir;
    const std::string out = dir / "out.ply";
    write_bytes(out, kPrevious);
    const auto before = listing(dir.path);
    const Run r = isokit("extract --quiet sample:sphere:32x32x32 -o " + quoted(out), "trap '' XFSZ; ulimit -f 4;");
    CHECK(r.code == 1);
    CHECK(matches(r.err, "isokit: error: .*out\\.ply"));
    CHECK(read_bytes(out) == kPrevious);
    CHECK(listing(dir.path) == before);
}

TEST_CASE("bad input: full device (/dev/full as the output)", "[bad-input]") {
    if (!fs::exists("/dev/full")) {
        WARN("no /dev/full here; row not run");
        return;
    }
    const Run r = isokit("extract --quiet sample:sphere:16x16x16 --format ply -o /dev/full");
    CHECK(r.code == 1);
    CHECK(matches(r.err, "isokit: error: .*/dev/full"));
}

TEST_CASE("bad input: OBJ output from an isokit copied without its OpenMesh plug-in", "[bad-input]") {
    // OBJ/OFF go through isokit-openmesh.so, loaded from LIBDIR/isokit beside the program's folder:
    // a copy of the program alone says what is missing and where it looked, exits 1 and keeps the
    // previous output; PLY, which needs no plug-in, still works.
    Folder bin, dir;
    const std::string copy = bin / "isokit";
    fs::copy_file(ISOKIT_CLI, copy);
    const std::string out = dir / "out.obj", err = bin / "err.txt";
    write_bytes(out, kPrevious);
    const auto before = listing(dir.path);
    const std::string run = quoted(copy) + " extract --quiet sample:sphere:16x16x16 -o ";
    const int status = std::system((run + quoted(out) + " 2>" + quoted(err)).c_str());
    CHECK((WIFEXITED(status) && WEXITSTATUS(status) == 1));
    const std::string message = read_bytes(err);
    CHECK(matches(
        message,
        "isokit: error: .*out\\.obj: OBJ output needs isokit's OpenMesh plug-in.*looked at .*isokit-openmesh\\.so"));
    CHECK(read_bytes(out) == kPrevious);
    CHECK(listing(dir.path) == before);
    const int ply = std::system((run + quoted(dir / "out.ply") + " >/dev/null").c_str());
    CHECK((WIFEXITED(ply) && WEXITSTATUS(ply) == 0));
}
