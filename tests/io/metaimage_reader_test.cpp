// read_metaimage on small crafted files: LOCAL and separate data, byte order, compression,
// HeaderSize, spacing fallbacks, and each malformed header refused naming the file and field.
#include "io_test_support.hpp"

using namespace isokit;
using isokit::test::require_error;
using isokit::test::TempDir;
using isokit::test::write_file;

namespace {
// 3 x 2 x 2 int16 voxels -5, -4, ..., 6 in the given byte order.
std::string voxels_i16(Endian e) {
    std::string s;
    for (int i = 0; i < 12; ++i) {
        const auto u = static_cast<std::uint16_t>(static_cast<std::int16_t>(i - 5) * 257);
        const char lo = static_cast<char>(u & 0xff), hi = static_cast<char>(u >> 8);
        s += e == Endian::little ? std::string{lo, hi} : std::string{hi, lo};
    }
    return s;
}
const std::string head = "ObjectType = Image\nNDims = 3\nDimSize = 3 2 2\nElementType = MET_SHORT\n";
}  // namespace

TEST_CASE("MetaImage LOCAL data, both byte-order keys, spacing and origin", "[metaimage]") {
    TempDir dir;
    write_file(dir.file("le.mha"), head +
                                       "ElementSpacing = 0.5 0.75 2\nOffset = 1 2 3\n"
                                       "BinaryDataByteOrderMSB = False\nElementDataFile = LOCAL\n" +
                                       voxels_i16(Endian::little));
    Volume v = read_volume(dir.file("le.mha"));
    CHECK(v.type() == VoxelType::i16);
    CHECK(v.dims == Dims{3, 2, 2});
    CHECK(v.spacing == Vec3{0.5, 0.75, 2});
    CHECK(v.origin == Vec3{1, 2, 3});
    CHECK(v.value(0, 0, 0) == -5 * 257);
    CHECK(v.value(2, 1, 1) == 6 * 257);
    write_file(dir.file("be.mha"), head +
                                       "ElementSize = 4 5 6\nPosition = -1 -2 -3\nElementByteOrderMSB = True\n"
                                       "ElementDataFile = LOCAL\n" +
                                       voxels_i16(Endian::big));
    v = read_volume(dir.file("be.mha"));
    CHECK(v.spacing == Vec3{4, 5, 6});  // ElementSize when ElementSpacing is absent
    CHECK(v.origin == Vec3{-1, -2, -3});
    CHECK(v.value(2, 1, 1) == 6 * 257);
    write_file(dir.file("crlf.mha"),
               "NDims = 2\r\nDimSize = 6 2\r\nElementType = MET_SHORT\r\nOrigin = 7 8\r\n"
               "ElementDataFile = LOCAL\r\n" +
                   voxels_i16(Endian::little));
    v = read_volume(dir.file("crlf.mha"));
    CHECK(v.dims == Dims{6, 2, 1});
    CHECK(v.origin == Vec3{7, 8, 0});
}

TEST_CASE("MetaImage separate data file, HeaderSize, compressed data", "[metaimage]") {
    TempDir dir;
    std::filesystem::create_directory(dir.file("d"));
    write_file(dir.file("d/v.raw"), "HDR" + voxels_i16(Endian::little));
    write_file(dir.file("v.mhd"), head + "HeaderSize = 3\nElementDataFile = d/v.raw\n");
    CHECK(read_volume(dir.file("v.mhd")).value(1, 0, 0) == -4 * 257);
    write_file(dir.file("end.mhd"), head + "HeaderSize = -1\nElementDataFile = d/v.raw\n");
    CHECK(read_volume(dir.file("end.mhd")).value(1, 0, 0) == -4 * 257);

    // MetaIO writes zlib streams; gzip streams are accepted too.
    const std::string zlib = test::zlib_stored_of(voxels_i16(Endian::little));
    write_file(dir.file("z.mha"), head + "CompressedData = True\nCompressedDataSize = " + std::to_string(zlib.size()) +
                                      "\nElementDataFile = LOCAL\n" + zlib);
    CHECK(read_volume(dir.file("z.mha")).value(2, 1, 1) == 6 * 257);
    const std::string gz = test::gzip_of(voxels_i16(Endian::big), dir.file("scratch.nrrd"));
    write_file(dir.file("g.mha"),
               head + "ElementByteOrderMSB = True\nCompressedData = True\nElementDataFile = LOCAL\n" + gz);
    CHECK(read_volume(dir.file("g.mha")).value(2, 1, 1) == 6 * 257);

    std::vector<std::string> notes;
    ReadOptions options;
    options.notes = &notes;
    write_file(dir.file("rot.mha"), head +
                                        "TransformMatrix = 0 1 0 -1 0 0 0 0 1\nAnatomicalOrientation = RAI\n"
                                        "ITK_InputFilterName = MetaImageIO\nElementDataFile = LOCAL\n" +
                                        voxels_i16(Endian::little));
    // As ITK reads it: row a of the written matrix is the direction of index axis a; LPS world.
    const Volume r = read_metaimage(dir.file("rot.mha"), options);
    CHECK(r.directions == Mat3{{{0, -1, 0}, {1, 0, 0}, {0, 0, 1}}});
    CHECK(r.space == "LPS");
    CHECK(notes.empty());
    write_file(dir.file("cor.mha"), head + "Offset = 1 2 3\nCenterOfRotation = 5 5 5\nElementDataFile = LOCAL\n" +
                                        voxels_i16(Endian::little));
    CHECK(read_metaimage(dir.file("cor.mha"), options).origin == Vec3{1, 2, 3});
    REQUIRE(notes.size() == 1);
    CHECK_THAT(notes[0],
               Catch::Contains("cor.mha") && Catch::Contains("CenterOfRotation") && Catch::Contains("ignored"));
    // ElementSpacing 0 on an axis of one slice reads as 1, as ITK does.
    write_file(dir.file("slice.mha"),
               "NDims = 3\nDimSize = 6 2 1\nElementType = MET_SHORT\nElementSpacing = 0.5 2 0\n"
               "ElementDataFile = LOCAL\n" +
                   voxels_i16(Endian::little));
    CHECK(read_metaimage(dir.file("slice.mha")).spacing == Vec3{0.5, 2, 1});
}

TEST_CASE("MetaImage malformed headers are refused naming the file and field", "[metaimage][malformed]") {
    TempDir dir;
    const std::string data = voxels_i16(Endian::little);
    auto expect = [&](const std::string& name, const std::string& fields, std::initializer_list<std::string> words,
                      const std::string& body = "") {
        INFO(name);
        write_file(dir.file(name), fields + (body.empty() ? data : body));
        require_error([&] { read_metaimage(dir.file(name)); }, words);
    };
    const std::string local = "ElementDataFile = LOCAL\n";
    expect("nodims.mha", "NDims = 3\nElementType = MET_SHORT\n" + local, {"nodims.mha", "DimSize", "missing"});
    expect("nondims.mha", "DimSize = 3 2 2\nElementType = MET_SHORT\n" + local, {"nondims.mha", "NDims", "missing"});
    expect("notype.mha", "NDims = 3\nDimSize = 3 2 2\n" + local, {"notype.mha", "ElementType", "missing"});
    expect("nofile.mha", head, {"nofile.mha", "ElementDataFile", "NUL"});
    expect("nofile2.mhd", head, {"nofile2.mhd", "ElementDataFile", "missing"}, "\n");
    expect("line.mha", "NDims = 3\nthis line has no equals sign\n" + head + local,
           {"line.mha", "line 2", "Key = Value"});
    expect("twice.mha", head + "NDims = 3\n" + local, {"twice.mha", "NDims", "twice"});
    expect("ndims.mha", "NDims = 4\nDimSize = 3 2 2 1\nElementType = MET_SHORT\n" + local,
           {"ndims.mha", "NDims", "not supported"});
    expect("count.mha", "NDims = 3\nDimSize = 3 2\nElementType = MET_SHORT\n" + local,
           {"count.mha", "DimSize", "expected 3 values"});
    expect("zero.mha", "NDims = 3\nDimSize = 3 0 2\nElementType = MET_SHORT\n" + local,
           {"zero.mha", "DimSize", "is 0"});
    expect("type.mha", "NDims = 3\nDimSize = 3 2 2\nElementType = MET_RGB\n" + local,
           {"type.mha", "ElementType", "MET_RGB", "unsupported"});
    expect("wide.mha", "NDims = 3\nDimSize = 3 2 2\nElementType = MET_LONG_LONG\n" + local,
           {"wide.mha", "ElementType", "64-bit"});
    expect("channels.mha", head + "ElementNumberOfChannels = 3\n" + local,
           {"channels.mha", "ElementNumberOfChannels", "channels"});
    expect("object.mha", "ObjectType = Tube\n" + head.substr(head.find('\n') + 1) + local,
           {"object.mha", "ObjectType", "Tube"});
    expect("ascii.mha", head + "BinaryData = False\n" + local, {"ascii.mha", "BinaryData", "not supported"});
    expect("bool.mha", head + "ElementByteOrderMSB = Maybe\n" + local, {"bool.mha", "ElementByteOrderMSB", "Maybe"});
    for (const char* bad : {"0", "-2", "nan"})
        expect(std::string("spacing") + bad + ".mha", head + "ElementSpacing = 1 1 " + bad + "\n" + local,
               {"spacing" + std::string(bad) + ".mha", "ElementSpacing", "greater than 0"});
    expect("origin.mha", head + "Offset = 0 inf 0\n" + local, {"origin.mha", "Offset", "not finite"});
    expect("short.mha", head + local, {"short.mha", "short", "1 missing"}, data.substr(0, data.size() - 1));
    expect("list.mha", head + "ElementDataFile = LIST\n", {"list.mha", "ElementDataFile", "not supported"});
    expect("gone.mhd", head + "ElementDataFile = gone.raw\n", {"gone.mhd", "data file", "gone.raw", "cannot open"});
    // An absolute data file outside the header's folder: the message still names the header.
    expect("absolute.mhd", head + "ElementDataFile = /nonexistent isokit dir/data.raw\n",
           {"absolute.mhd", "/nonexistent isokit dir/data.raw", "cannot open"});
    expect("badzip.mha", head + "CompressedData = True\n" + local, {"badzip.mha", "gzip"},
           "definitely not a zlib stream");
    expect("csize.mha", head + "CompressedData = True\nCompressedDataSize = 9999\n" + local,
           {"csize.mha", "CompressedDataSize", "short"}, test::zlib_stored_of(data));
    expect("overflow.mha", "NDims = 3\nDimSize = 4294967296 4294967296 4294967296\nElementType = MET_UCHAR\n" + local,
           {"overflow.mha", "overflow"});
    write_file(dir.file("memory.mha"),
               "NDims = 3\nDimSize = 50 50 50\nElementType = MET_UCHAR\n" + local + std::string(50 * 50 * 50, 'x'));
    ReadOptions small;
    small.max_bytes = 1000;
    require_error([&] { read_metaimage(dir.file("memory.mha"), small); }, {"memory.mha", "limit"});
}
