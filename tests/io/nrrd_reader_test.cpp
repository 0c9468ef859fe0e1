// read_nrrd on small crafted files: every supported header form, and every malformed one refused
// with an Error naming the file and the problem.
#include <cmath>

#include "io_test_support.hpp"

using namespace isokit;
using isokit::test::require_error;
using isokit::test::TempDir;
using isokit::test::write_file;

namespace {

// A 3 x 2 x 2 volume whose voxel i holds i + 1, stored in `type` with the given byte order.
std::string voxels_u16(Endian e, std::size_t n = 12) {
    std::string s;
    for (std::size_t i = 0; i < n; ++i) {
        const auto v = static_cast<std::uint16_t>(i + 1 + 256 * i);
        const char lo = static_cast<char>(v & 0xff), hi = static_cast<char>(v >> 8);
        s += e == Endian::little ? std::string{lo, hi} : std::string{hi, lo};
    }
    return s;
}

std::string header(const std::string& fields) { return "NRRD0004\n" + fields + "\n"; }

const char* basic = "type: ushort\ndimension: 3\nsizes: 3 2 2\nendian: little\nencoding: raw\n";

}  // namespace

TEST_CASE("NRRD attached raw data in both byte orders", "[nrrd]") {
    TempDir dir;
    for (Endian e : {Endian::little, Endian::big}) {
        const std::string path = dir.file(e == Endian::little ? "le.nrrd" : "be.nrrd");
        write_file(path, header(std::string("type: uint16\ndimension: 3\nsizes: 3 2 2\nspacings: 0.5 1 2\nendian: ") +
                                (e == Endian::little ? "little" : "big") + "\nencoding: raw\n") +
                             voxels_u16(e));
        const Volume v = read_nrrd(path);
        CHECK(v.dims == Dims{3, 2, 2});
        CHECK(v.spacing == Vec3{0.5, 1, 2});
        CHECK(v.value(0, 0, 0) == 1);
        CHECK(v.value(2, 1, 1) == 12 + 256 * 11);
    }
}

TEST_CASE("NRRD accepts every type spelling of the format", "[nrrd]") {
    const std::vector<std::pair<std::string, VoxelType>> spellings{{"signed char", VoxelType::i8},
                                                                   {"int8", VoxelType::i8},
                                                                   {"int8_t", VoxelType::i8},
                                                                   {"uchar", VoxelType::u8},
                                                                   {"unsigned char", VoxelType::u8},
                                                                   {"uint8", VoxelType::u8},
                                                                   {"uint8_t", VoxelType::u8},
                                                                   {"short", VoxelType::i16},
                                                                   {"short int", VoxelType::i16},
                                                                   {"signed short", VoxelType::i16},
                                                                   {"signed short int", VoxelType::i16},
                                                                   {"int16", VoxelType::i16},
                                                                   {"int16_t", VoxelType::i16},
                                                                   {"ushort", VoxelType::u16},
                                                                   {"unsigned short", VoxelType::u16},
                                                                   {"unsigned short int", VoxelType::u16},
                                                                   {"uint16", VoxelType::u16},
                                                                   {"uint16_t", VoxelType::u16},
                                                                   {"int", VoxelType::i32},
                                                                   {"signed int", VoxelType::i32},
                                                                   {"int32", VoxelType::i32},
                                                                   {"int32_t", VoxelType::i32},
                                                                   {"uint", VoxelType::u32},
                                                                   {"unsigned int", VoxelType::u32},
                                                                   {"uint32", VoxelType::u32},
                                                                   {"uint32_t", VoxelType::u32},
                                                                   {"float", VoxelType::f32},
                                                                   {"double", VoxelType::f64}};
    TempDir dir;
    for (const auto& [spelling, type] : spellings) {
        INFO(spelling);
        const std::string path = dir.file("t.nrrd");
        write_file(path, header("type: " + spelling + "\ndimension: 3\nsizes: 1 1 2\nendian: big\nencoding: raw\n") +
                             std::string(2 * type_size(type), '\x01'));
        const Volume v = read_nrrd(path);
        CHECK(v.type() == type);
    }
    for (const char* wide : {"int64", "uint64_t", "long long", "unsigned long long int", "ulonglong"}) {
        write_file(dir.file("wide.nrrd"), header(std::string("type: ") + wide +
                                                 "\ndimension: 3\nsizes: 1 1 1\nendian: little\nencoding: raw\n") +
                                              std::string(8, '\0'));
        require_error([&] { read_nrrd(dir.file("wide.nrrd")); }, {"wide.nrrd", "type", "64-bit"});
    }
    write_file(dir.file("block.nrrd"), header("type: block\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n"));
    require_error([&] { read_nrrd(dir.file("block.nrrd")); }, {"block.nrrd", "type", "not supported"});
    write_file(dir.file("banana.nrrd"), header("type: banana\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n"));
    require_error([&] { read_nrrd(dir.file("banana.nrrd")); }, {"banana.nrrd", "unknown type"});
}

TEST_CASE("NRRD detached headers: data file / datafile relative to the header's folder", "[nrrd]") {
    TempDir dir;
    std::filesystem::create_directory(dir.file("sub"));
    write_file(dir.file("sub/data.raw"), voxels_u16(Endian::big));
    write_file(dir.file("a.nhdr"),
               "NRRD0004\ntype: uint16\ndimension: 3\nsizes: 3 2 2\nendian: big\n"
               "encoding: raw\ndata file: sub/data.raw\n");
    write_file(dir.file("sub/b.nhdr"),
               "NRRD0005\ntype: uint16\ndimension: 3\nsizes: 3 2 2\nendian: big\n"
               "encoding: raw\ndatafile: ./data.raw\n");
    for (const char* name : {"a.nhdr", "sub/b.nhdr"}) {
        const Volume v = read_volume(dir.file(name));
        CHECK(v.value(1, 0, 0) == 2 + 256);
        CHECK(v.source == dir.file(name));
    }
    write_file(dir.file("gone.nhdr"),
               "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 3 2 2\nencoding: raw\n"
               "data file: nowhere.raw\n");
    require_error([&] { read_nrrd(dir.file("gone.nhdr")); }, {"gone.nhdr", "data file", "nowhere.raw", "cannot open"});
    write_file(dir.file("list.nhdr"),
               "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 3 2 2\nencoding: raw\n"
               "data file: LIST\nx.raw\n");
    require_error([&] { read_nrrd(dir.file("list.nhdr")); }, {"list.nhdr", "data file", "not supported"});
}

TEST_CASE("NRRD gzip encoding, byte skip and line skip", "[nrrd]") {
    TempDir dir;
    const std::string gz = test::gzip_of(voxels_u16(Endian::little), dir.file("scratch.nrrd"));
    write_file(dir.file("gz.nrrd"), header(std::string(basic).replace(std::string(basic).find("raw"), 3, "gzip")) + gz);
    CHECK(read_nrrd(dir.file("gz.nrrd")).value(2, 1, 1) == 12 + 256 * 11);

    // byte skip counts inflated bytes for gzip
    const std::string gz_skip = test::gzip_of("abcd" + voxels_u16(Endian::little), dir.file("scratch.nrrd"));
    write_file(
        dir.file("gzskip.nrrd"),
        header("type: ushort\ndimension: 3\nsizes: 3 2 2\nendian: little\nencoding: gz\nbyte skip: 4\n") + gz_skip);
    CHECK(read_nrrd(dir.file("gzskip.nrrd")).value(0, 0, 0) == 1);

    write_file(dir.file("d.raw"), "line one\nline two\nXY" + voxels_u16(Endian::little));
    write_file(dir.file("skips.nhdr"),
               "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 3 2 2\nendian: little\n"
               "encoding: raw\nline skip: 2\nbyte skip: 2\ndata file: d.raw\n");
    CHECK(read_nrrd(dir.file("skips.nhdr")).value(2, 1, 1) == 12 + 256 * 11);
    write_file(dir.file("end.nhdr"),
               "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 3 2 2\nendian: little\n"
               "encoding: raw\nbyteskip: -1\ndata file: d.raw\n");
    CHECK(read_nrrd(dir.file("end.nhdr")).value(0, 0, 0) == 1);
    // gzip with line skip: lines of the file before the stream (as teem reads them) ...
    write_file(dir.file("gzl.raw.gz"), "text line\nanother\n" + gz);
    write_file(dir.file("gzlines.nhdr"),
               "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 3 2 2\nendian: little\n"
               "encoding: gzip\nline skip: 2\ndata file: gzl.raw.gz\n");
    CHECK(read_nrrd(dir.file("gzlines.nhdr")).value(2, 1, 1) == 12 + 256 * 11);
    // ... and byte skip -1: the voxels are the last bytes of the inflated stream (a NRRD header
    // over a .nii.gz, whose stream starts with the NIfTI header).
    write_file(dir.file("tail.gz"),
               test::gzip_of(std::string(352, 'h') + voxels_u16(Endian::little), dir.file("scratch.nrrd")));
    write_file(dir.file("tail.nhdr"),
               "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 3 2 2\nendian: little\n"
               "encoding: gzip\nbyte skip: -1\ndata file: tail.gz\n");
    const Volume tail = read_nrrd(dir.file("tail.nhdr"));
    CHECK(tail.value(0, 0, 0) == 1);
    CHECK(tail.value(2, 1, 1) == 12 + 256 * 11);
    write_file(dir.file("short.gz"), test::gzip_of("abc", dir.file("scratch.nrrd")));
    write_file(dir.file("short.nhdr"),
               "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 3 2 2\nendian: little\n"
               "encoding: gzip\nbyte skip: -1\ndata file: short.gz\n");
    require_error([&] { read_nrrd(dir.file("short.nhdr")); }, {"short.nhdr", "short", "inflates to 3 bytes"});
    write_file(dir.file("lines.nhdr"),
               "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 3 2 2\nendian: little\n"
               "encoding: raw\nline skip: 9\ndata file: d.raw\n");
    require_error([&] { read_nrrd(dir.file("lines.nhdr")); }, {"lines.nhdr", "line skip", "lines"});
}

TEST_CASE("NRRD ascii and hex encodings", "[nrrd]") {
    TempDir dir;
    // The voxels of voxels_u16 as text: i + 1 + 256 i, with every separator NRRD files use.
    std::string text;
    for (int i = 0; i < 12; ++i) text += std::to_string(i + 1 + 256 * i) + (i % 3 == 2 ? "\n" : i % 2 ? ", " : "\t ");
    const std::string ascii = "type: ushort\ndimension: 3\nsizes: 3 2 2\nencoding: ascii\n";  // no endian needed
    write_file(dir.file("a.nrrd"), header(ascii) + text + "\n\n");
    const Volume a = read_nrrd(dir.file("a.nrrd"));
    CHECK(a.value(0, 0, 0) == 1);
    CHECK(a.value(2, 1, 1) == 12 + 256 * 11);
    // Detached, with line skip and floats in several spellings.
    write_file(dir.file("f.txt"), "# a comment line\n-1.5 +2 3e2 .25\n-0 1e-3\n");
    write_file(dir.file("f.nhdr"),
               "NRRD0004\ntype: float\ndimension: 3\nsizes: 3 2 1\nencoding: text\n"
               "line skip: 1\ndata file: f.txt\n");
    const Volume f = read_nrrd(dir.file("f.nhdr"));
    CHECK(f.value(0, 0, 0) == -1.5);
    CHECK(f.value(1, 0, 0) == 2);
    CHECK(f.value(2, 0, 0) == 300);
    CHECK(f.value(0, 1, 0) == 0.25);
    CHECK(f.value(2, 1, 0) == Approx(1e-3));
    // hex: two digits per byte in the header's byte order, white space between pairs allowed.
    std::string hex;
    const char* digits = "0123456789aBcDeF";
    for (unsigned char c : voxels_u16(Endian::big))
        hex += std::string{digits[c >> 4], digits[c & 15]} + (c % 5 ? "" : "\n ");
    write_file(dir.file("h.nrrd"),
               header("type: ushort\ndimension: 3\nsizes: 3 2 2\nendian: big\nencoding: hex\n") + hex);
    const Volume h = read_nrrd(dir.file("h.nrrd"));
    CHECK(h.value(0, 0, 0) == 1);
    CHECK(h.value(2, 1, 1) == 12 + 256 * 11);
    CHECK(read_volume(dir.file("h.nrrd")).dims == Dims{3, 2, 2});

    // Refused, naming the file: too few values, a word, a fraction or an overflow for an integer
    // type, too few or bad hex digits, and missing endian for hex.
    auto expect = [&](const std::string& name, const std::string& fields, const std::string& body,
                      std::initializer_list<std::string> words) {
        INFO(name);
        write_file(dir.file(name), header(fields) + body);
        require_error([&] { read_nrrd(dir.file(name)); }, words);
    };
    expect("few.nrrd", ascii, "1 2 3 4 5 6 7 8 9 10 11\n", {"few.nrrd", "short"});
    expect("word.nrrd", ascii, "1 2 3 4 5 x 7 8 9 10 11 12\n", {"word.nrrd", "value 5", "'x'", "whole number"});
    expect("frac.nrrd", ascii, "1 2 3 4 5 6.5 7 8 9 10 11 12\n", {"frac.nrrd", "value 5", "whole number"});
    expect("big.nrrd", ascii, "1 2 3 4 5 65536 7 8 9 10 11 12\n", {"big.nrrd", "65536", "outside the range"});
    expect("long.nrrd", ascii, std::string(100, '1') + " 2 3 4 5 6 7 8 9 10 11 12\n", {"long.nrrd"});
    const std::string hexf = "type: ushort\ndimension: 3\nsizes: 3 2 2\nendian: big\nencoding: hex\n";
    expect("hexfew.nrrd", hexf, hex.substr(0, hex.size() - 4), {"hexfew.nrrd", "short"});
    expect("hexbad.nrrd", hexf, "zz" + hex, {"hexbad.nrrd", "'z'", "not a hex digit"});
    expect("hexend.nrrd", "type: ushort\ndimension: 3\nsizes: 3 2 2\nencoding: hex\n", hex,
           {"hexend.nrrd", "endian", "missing"});
    // A long ascii file streams through the reader's blocks: 200,000 values across many 64 KiB reads.
    std::string many;
    for (int i = 0; i < 200000; ++i) many += std::to_string(i % 65536) + (i % 17 ? " " : "\n");
    write_file(dir.file("many.nrrd"),
               header("type: ushort\ndimension: 3\nsizes: 100 100 20\nencoding: ascii\n") + many);
    const Volume m = read_nrrd(dir.file("many.nrrd"));
    CHECK(m.value(99, 99, 19) == 199999 % 65536);
    CHECK(m.value(37, 12, 5) == (37 + 100 * 12 + 10000 * 5) % 65536);
}

TEST_CASE("NRRD geometry: space directions, space origin, axis mins, dimension 2", "[nrrd]") {
    TempDir dir;
    const std::string data = voxels_u16(Endian::little);
    std::vector<std::string> notes;
    ReadOptions options;
    options.notes = &notes;

    write_file(dir.file("space.nrrd"),
               header("type: ushort\ndimension: 3\nspace: RAS\nsizes: 3 2 2\n"
                      "space directions: (0.5,0,0) (0, 1.5, 0) (0,0,3)\nspace origin: (1,-2,3.5)\n"
                      "endian: little\nencoding: raw\n") +
                   data);
    Volume v = read_nrrd(dir.file("space.nrrd"), options);
    CHECK(v.spacing == Vec3{0.5, 1.5, 3});
    CHECK(v.origin == Vec3{1, -2, 3.5});
    CHECK(notes.empty());

    CHECK(v.space == "RAS");
    CHECK(is_identity(v.directions));

    // Rotated 90 degrees about z: spacing = the lengths, directions = the unit vectors (columns).
    write_file(dir.file("rot.nrrd"),
               header("type: ushort\ndimension: 3\nspace dimension: 3\nsizes: 3 2 2\n"
                      "space directions: (0,2,0) (-1,0,0) (0,0,3)\nendian: little\nencoding: raw\n") +
                   data);
    v = read_nrrd(dir.file("rot.nrrd"), options);
    CHECK(v.spacing == Vec3{2, 1, 3});
    CHECK(v.directions == Mat3{{{0, -1, 0}, {1, 0, 0}, {0, 0, 1}}});
    CHECK(v.space.empty());
    CHECK(notes.empty());

    // A sheared grid is kept (world = origin + D (index * spacing) for any invertible D) ...
    write_file(dir.file("shear.nrrd"),
               header("type: ushort\ndimension: 3\nspace: LPS\nsizes: 3 2 2\nspace units: \"mm\" \"mm\" \"mm\"\n"
                      "space directions: (1,0,0) (1,1,0) (0,0,1)\nendian: little\nencoding: raw\n") +
                   data);
    v = read_nrrd(dir.file("shear.nrrd"));
    CHECK(v.spacing[1] == Approx(std::sqrt(2.0)));
    CHECK(v.world(0, 1, 0)[0] == Approx(1));
    CHECK(v.world(0, 1, 0)[1] == Approx(1));
    CHECK(v.space == "LPS");
    CHECK(v.unit == "mm");
    // ... unless its axes are (almost) in one plane, or a long axis has no step.
    write_file(dir.file("flatgrid.nrrd"),
               header("type: ushort\ndimension: 3\nspace: LPS\nsizes: 3 2 2\n"
                      "space directions: (1,0,0) (1,0.0001,0) (0,0,1)\nendian: little\nencoding: raw\n") +
                   data);
    require_error([&] { read_nrrd(dir.file("flatgrid.nrrd")); }, {"flatgrid.nrrd", "space directions", "coplanar"});
    write_file(dir.file("zero.nrrd"),
               header("type: ushort\ndimension: 3\nspace: LPS\nsizes: 3 2 2\n"
                      "space directions: (1,0,0) (0,0,0) (0,0,1)\nendian: little\nencoding: raw\n") +
                   data);
    require_error([&] { read_nrrd(dir.file("zero.nrrd")); }, {"zero.nrrd", "space directions", "zero-length"});
    // LAS is RAS with x mirrored; an axis of one sample may have no step.
    write_file(dir.file("las.nrrd"), header("type: ushort\ndimension: 3\nspace: left-anterior-superior\nsizes: 6 2 1\n"
                                            "space directions: (2,0,0) (0,3,0) (0,0,0)\nspace origin: (10,20,30)\n"
                                            "endian: little\nencoding: raw\n") +
                                         data);
    v = read_nrrd(dir.file("las.nrrd"), options);
    CHECK(v.space == "RAS");
    CHECK(v.origin == Vec3{-10, 20, 30});
    CHECK(v.spacing == Vec3{2, 3, 1});
    CHECK(v.directions == Mat3{{{-1, 0, 0}, {0, 1, 0}, {0, 0, -1}}});
    REQUIRE(notes.size() == 1);
    CHECK_THAT(notes[0], Catch::Contains("las.nrrd") && Catch::Contains("mirrored"));
    write_file(dir.file("none.nrrd"),
               header("type: ushort\ndimension: 3\nspace: LPS\nsizes: 3 2 2\n"
                      "space directions: none (0,1,0) (0,0,1)\nendian: little\nencoding: raw\n") +
                   data);
    require_error([&] { read_nrrd(dir.file("none.nrrd")); }, {"none.nrrd", "space directions", "none"});
    write_file(dir.file("both.nrrd"),
               header("type: ushort\ndimension: 3\nspace: LPS\nsizes: 3 2 2\nspacings: 1 1 1\n"
                      "space directions: (1,0,0) (0,1,0) (0,0,1)\nendian: little\nencoding: raw\n") +
                   data);
    require_error([&] { read_nrrd(dir.file("both.nrrd")); }, {"both.nrrd", "spacings", "only one"});
    write_file(dir.file("vec.nrrd"),
               header("type: ushort\ndimension: 3\nspace: LPS\nsizes: 3 2 2\n"
                      "space directions: (1,0) (0,1,0) (0,0,1)\nendian: little\nencoding: raw\n") +
                   data);
    require_error([&] { read_nrrd(dir.file("vec.nrrd")); }, {"vec.nrrd", "space directions", "components"});

    // axis mins as teem places samples: cell-centred by default (half a step in), node on the min.
    write_file(dir.file("mins.nrrd"), header(std::string(basic) + "axis mins: 10 20 30\nspacings: 2 1 4\n") + data);
    CHECK(read_nrrd(dir.file("mins.nrrd")).origin == Vec3{11, 20.5, 32});
    write_file(dir.file("nodes.nrrd"),
               header(std::string(basic) + "axis mins: 10 20 30\ncenters: node cell node\n") + data);
    CHECK(read_nrrd(dir.file("nodes.nrrd")).origin == Vec3{10, 20.5, 30});
    write_file(dir.file("maxs.nrrd"),
               header(std::string(basic) + "axis mins: 0 0 0\naxis maxs: 3 4 2\ncenters: cell node node\n") + data);
    v = read_nrrd(dir.file("maxs.nrrd"));
    CHECK(v.spacing == Vec3{1, 4, 2});
    CHECK(v.origin == Vec3{0.5, 0, 0});
    write_file(
        dir.file("zerospacing.nrrd"),
        header("type: ushort\ndimension: 3\nsizes: 6 2 1\nspacings: 0.5 2 0\nendian: little\nencoding: raw\n") + data);
    CHECK(read_nrrd(dir.file("zerospacing.nrrd")).spacing == Vec3{0.5, 2, 1});

    write_file(
        dir.file("flat.nrrd"),
        header("type: ushort\ndimension: 2\nsizes: 6 2\nspacings: 0.25 4\nendian: little\nencoding: raw\n") + data);
    v = read_nrrd(dir.file("flat.nrrd"));
    CHECK(v.dims == Dims{6, 2, 1});
    CHECK(v.spacing == Vec3{0.25, 4, 1});
}

TEST_CASE("NRRD malformed headers are refused naming the file and field", "[nrrd][malformed]") {
    TempDir dir;
    const std::string data = voxels_u16(Endian::little);
    auto expect = [&](const std::string& name, const std::string& fields, std::initializer_list<std::string> words,
                      const std::string& body = "") {
        INFO(name);
        write_file(dir.file(name), header(fields) + (body.empty() ? data : body));
        require_error([&] { read_nrrd(dir.file(name)); }, words);
    };
    expect("unknown.nrrd", std::string(basic) + "colour: red\n", {"unknown.nrrd", "colour", "unknown field"});
    expect("noline.nrrd", std::string(basic) + "just words\n", {"noline.nrrd", "line 7", "field: value"});
    expect("twice.nrrd", std::string(basic) + "sizes: 3 2 2\n", {"twice.nrrd", "sizes", "twice"});
    expect("nosizes.nrrd", "type: ushort\ndimension: 3\nendian: little\nencoding: raw\n",
           {"nosizes.nrrd", "sizes", "missing"});
    expect("notype.nrrd", "dimension: 3\nsizes: 3 2 2\nendian: little\nencoding: raw\n",
           {"notype.nrrd", "type", "missing"});
    expect("noenc.nrrd", "type: ushort\ndimension: 3\nsizes: 3 2 2\nendian: little\n",
           {"noenc.nrrd", "encoding", "missing"});
    expect("nodim.nrrd", "type: ushort\nsizes: 3 2 2\nendian: little\nencoding: raw\n",
           {"nodim.nrrd", "dimension", "missing"});
    expect("noendian.nrrd", "type: ushort\ndimension: 3\nsizes: 3 2 2\nencoding: raw\n",
           {"noendian.nrrd", "endian", "missing"});
    expect("endian.nrrd", "type: ushort\ndimension: 3\nsizes: 3 2 2\nendian: middle\nencoding: raw\n",
           {"endian.nrrd", "endian", "middle"});
    expect("dim4.nrrd", "type: ushort\ndimension: 4\nsizes: 3 2 2 1\nendian: little\nencoding: raw\n",
           {"dim4.nrrd", "dimension", "not supported"});
    expect("count.nrrd", "type: ushort\ndimension: 3\nsizes: 3 2\nendian: little\nencoding: raw\n",
           {"count.nrrd", "sizes", "expected 3 values"});
    expect("word.nrrd", "type: ushort\ndimension: 3\nsizes: 3 two 2\nendian: little\nencoding: raw\n",
           {"word.nrrd", "sizes", "not a whole number"});
    expect("negative.nrrd", "type: ushort\ndimension: 3\nsizes: 3 -2 2\nendian: little\nencoding: raw\n",
           {"negative.nrrd", "sizes", "not a whole number"});
    expect("zero.nrrd", "type: ushort\ndimension: 3\nsizes: 3 0 2\nendian: little\nencoding: raw\n",
           {"zero.nrrd", "sizes", "is 0"});
    expect("bzip2.nrrd", "type: ushort\ndimension: 3\nsizes: 3 2 2\nendian: little\nencoding: bzip2\n",
           {"bzip2.nrrd", "encoding", "not supported", "gzip"});
    expect("kinds.nrrd", std::string(basic) + "kinds: RGB-color domain domain\n", {"kinds.nrrd", "kinds", "RGB-color"});
    expect("space.nrrd", std::string(basic) + "space: sideways\n", {"space.nrrd", "space", "unknown space"});
    expect("time.nrrd", std::string(basic) + "space: RAST\n", {"time.nrrd", "space", "not supported"});
    expect("skip.nrrd", std::string(basic) + "byte skip: -2\n", {"skip.nrrd", "byte skip"});
    for (const char* bad : {"0", "-1", "nan", "inf"}) {
        expect(std::string("spacing") + bad + ".nrrd",
               "type: ushort\ndimension: 3\nsizes: 3 2 2\nspacings: 1 " + std::string(bad) +
                   " 1\nendian: little\nencoding: raw\n",
               {"spacing" + std::string(bad) + ".nrrd", "spacings", bad, "greater than 0"});
    }
    expect("zerodir.nrrd",
           "type: ushort\ndimension: 3\nspace: LPS\nsizes: 3 2 2\nspace directions: (1,0,0) (0,0,0) (0,0,1)\n"
           "endian: little\nencoding: raw\n",
           {"zerodir.nrrd", "space directions", "zero-length"});
    expect("nandir.nrrd",
           "type: ushort\ndimension: 3\nspace: LPS\nsizes: 3 2 2\nspace directions: (1,0,0) (0,nan,0) (0,0,1)\n"
           "endian: little\nencoding: raw\n",
           {"nandir.nrrd", "space directions", "not finite"});

    write_file(dir.file("magic.nrrd"), "NRRX0004\n" + std::string(basic) + "\n" + data);
    require_error([&] { read_nrrd(dir.file("magic.nrrd")); }, {"magic.nrrd", "not a NRRD"});
    write_file(dir.file("version.nrrd"), "NRRD0009\n" + std::string(basic) + "\n" + data);
    require_error([&] { read_nrrd(dir.file("version.nrrd")); }, {"version.nrrd", "NRRD0009"});
    write_file(dir.file("noblank.nrrd"), "NRRD0004\n" + std::string(basic));
    require_error([&] { read_nrrd(dir.file("noblank.nrrd")); }, {"noblank.nrrd", "blank line"});
    write_file(dir.file("binary.nrrd"), std::string("NRRD0004\ntype: u\0char\n", 22));
    require_error([&] { read_nrrd(dir.file("binary.nrrd")); }, {"binary.nrrd", "NUL", "blank line"});
    require_error([&] { read_nrrd(dir.file("absent.nrrd")); }, {"absent.nrrd", "cannot open"});
    require_error([&] { read_nrrd(dir.file("")); }, {"not a regular file"});
}

TEST_CASE("NRRD sizes that overflow, exceed memory or the data are refused before allocating", "[nrrd][malformed]") {
    TempDir dir;
    // 2^32 * 2^32 * 2 voxels: the product needs 65 bits.
    write_file(dir.file("overflow.nrrd"),
               header("type: uchar\ndimension: 3\nsizes: 4294967296 4294967296 2\nencoding: raw\n") + "x");
    require_error([&] { read_nrrd(dir.file("overflow.nrrd")); }, {"overflow.nrrd", "overflow"});
    // 2^21 cubed 2-byte voxels: the voxel count fits, the bytes do not.
    write_file(
        dir.file("bytes.nrrd"),
        header("type: short\ndimension: 3\nsizes: 2097152 2097152 2097152\nendian: little\nencoding: raw\n") + "x");
    require_error([&] { read_nrrd(dir.file("bytes.nrrd")); }, {"bytes.nrrd", "overflow"});
    // Complete data, but more than the memory limit allows.
    const std::string big(64 * 64 * 64, '\x07');
    write_file(dir.file("memory.nrrd"), header("type: uchar\ndimension: 3\nsizes: 64 64 64\nencoding: raw\n") + big);
    ReadOptions small;
    small.max_bytes = 100000;
    require_error([&] { read_nrrd(dir.file("memory.nrrd"), small); }, {"memory.nrrd", "limit"});
    CHECK(read_nrrd(dir.file("memory.nrrd")).value(63, 63, 63) == 7);
    // A header promising a huge volume over a tiny file: refused from the file size, nothing allocated.
    write_file(dir.file("huge.nrrd"), header("type: float\ndimension: 3\nsizes: 100000 100000 100000\n"
                                             "endian: little\nencoding: raw\n") +
                                          "tiny");
    require_error([&] { read_nrrd(dir.file("huge.nrrd")); }, {"huge.nrrd", "short"});
    // One byte short.
    const std::string data = voxels_u16(Endian::little);
    write_file(dir.file("short.nrrd"), header(basic) + data.substr(0, data.size() - 1));
    require_error([&] { read_nrrd(dir.file("short.nrrd")); }, {"short.nrrd", "short", "1 missing"});
    write_file(dir.file("s.raw"), data.substr(0, 20));
    write_file(dir.file("short.nhdr"), "NRRD0004\n" + std::string(basic) + "data file: s.raw\n");
    require_error([&] { read_nrrd(dir.file("short.nhdr")); }, {"short.nhdr", "s.raw", "short", "4 missing"});
}

TEST_CASE("NRRD bad gzip data is refused: garbage, corrupt, truncated, too long, too small", "[nrrd][malformed]") {
    TempDir dir;
    const std::string hdr = header("type: ushort\ndimension: 3\nsizes: 3 2 2\nendian: little\nencoding: gzip\n");
    const std::string gz = test::gzip_of(voxels_u16(Endian::little), dir.file("scratch.nrrd"));

    write_file(dir.file("garbage.nrrd"), hdr + "this is not gzip at all, not even close");
    require_error([&] { read_nrrd(dir.file("garbage.nrrd")); }, {"garbage.nrrd", "gzip"});

    std::string corrupt = gz;
    corrupt[12] = static_cast<char>(corrupt[12] ^ 0x5a);
    corrupt[13] = static_cast<char>(corrupt[13] ^ 0xa5);
    write_file(dir.file("corrupt.nrrd"), hdr + corrupt);
    require_error([&] { read_nrrd(dir.file("corrupt.nrrd")); }, {"corrupt.nrrd", "gzip"});

    std::string bad_crc = gz;
    bad_crc[bad_crc.size() - 6] = static_cast<char>(bad_crc[bad_crc.size() - 6] ^ 1);  // CRC-32 of the trailer
    write_file(dir.file("crc.nrrd"), hdr + bad_crc);
    require_error([&] { read_nrrd(dir.file("crc.nrrd")); }, {"crc.nrrd", "corrupt gzip", "check"});

    write_file(dir.file("cut.nrrd"), hdr + gz.substr(0, gz.size() / 2));
    require_error([&] { read_nrrd(dir.file("cut.nrrd")); }, {"cut.nrrd", "gzip"});

    const std::string short_gz = test::gzip_of(voxels_u16(Endian::little).substr(0, 20), dir.file("scratch.nrrd"));
    write_file(dir.file("fewer.nrrd"), hdr + short_gz);
    require_error([&] { read_nrrd(dir.file("fewer.nrrd")); }, {"fewer.nrrd", "gzip", "short"});

    const std::string long_gz = test::gzip_of(voxels_u16(Endian::little) + "extra", dir.file("scratch.nrrd"));
    write_file(dir.file("longer.nrrd"), hdr + long_gz);
    require_error([&] { read_nrrd(dir.file("longer.nrrd")); }, {"longer.nrrd", "gzip", "more than"});

    // 100 bytes of gzip cannot hold 10^15 voxels: refused from the compressed size, before allocating.
    write_file(dir.file("bomb.nrrd"),
               header("type: uchar\ndimension: 3\nsizes: 100000 100000 100000\nencoding: gzip\n") + gz);
    require_error([&] { read_nrrd(dir.file("bomb.nrrd")); }, {"bomb.nrrd", "cannot inflate"});

    // Two concatenated gzip members are one stream.
    const std::string d = voxels_u16(Endian::little);
    write_file(dir.file("members.nrrd"), hdr + test::gzip_of(d.substr(0, 10), dir.file("scratch.nrrd")) +
                                             test::gzip_of(d.substr(10), dir.file("scratch.nrrd")));
    CHECK(read_nrrd(dir.file("members.nrrd")).value(2, 1, 1) == 12 + 256 * 11);
}
