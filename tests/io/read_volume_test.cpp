// read_volume picks the reader by extension (any case), then by content; raw options mean raw.
#include "io_test_support.hpp"

using namespace isokit;
using isokit::test::require_error;
using isokit::test::sample;
using isokit::test::TempDir;
using isokit::test::write_file;

TEST_CASE("read_volume dispatches by extension, then by content", "[dispatch]") {
    TempDir dir;
    const std::string nrrd = test::read_file(sample("BaselineVolume.nrrd"));
    const std::string nii = test::read_file(sample("anatomical.nii"));
    const std::string niigz = test::read_file(sample("KmeansTest_T1UCharRaw.nii.gz"));
    write_file(dir.file("UPPER.NRRD"), nrrd);
    write_file(dir.file("baseline.dat"), nrrd);
    write_file(dir.file("anatomical.img"), nii);
    write_file(dir.file("kmeans.gz"), niigz);
    write_file(dir.file("local.txt"),
               "ObjectType = Image\nNDims = 3\nDimSize = 1 1 2\nElementType = MET_UCHAR\n"
               "ElementDataFile = LOCAL\nab");
    CHECK(read_volume(dir.file("UPPER.NRRD")).dims == Dims{256, 256, 51});
    CHECK(read_volume(dir.file("baseline.dat")).dims == Dims{256, 256, 51});
    CHECK(read_volume(dir.file("anatomical.img")).dims == Dims{33, 41, 25});
    CHECK(read_volume(dir.file("kmeans.gz")).dims == Dims{128, 128, 62});
    CHECK(read_volume(dir.file("local.txt")).value(0, 0, 1) == 'b');

    std::string pair = nii;
    std::memcpy(pair.data() + 344, "ni1", 4);
    write_file(dir.file("pair.hdr"), pair.substr(0, 348));
    require_error([&] { read_volume(dir.file("pair.hdr")); }, {"pair.hdr", "pair.img", "cannot open"});
    // The whole .nii as the .img of a pair: vox_offset 352 then skips its header bytes.
    write_file(dir.file("pair.img"), nii);
    const Volume single = read_volume(dir.file("anatomical.img")), paired = read_volume(dir.file("pair.img"));
    CHECK(paired.dims == Dims{33, 41, 25});
    CHECK(paired.source == dir.file("pair.hdr"));
    REQUIRE(paired.type() == single.type());
    CHECK(test::bytes_of(paired.data(), paired.byte_size()) == test::bytes_of(single.data(), single.byte_size()));
    CHECK(paired.spacing == single.spacing);
    write_file(dir.file("mystery.bin"), "no format at all");
    require_error([&] { read_volume(dir.file("mystery.bin")); }, {"mystery.bin", "unknown volume format"});
    require_error([&] { read_volume(dir.file("missing.nrrd")); }, {"missing.nrrd", "cannot open"});

    RawOptions raw;
    raw.dims = {4, 2, 2};
    write_file(dir.file("raw.nrrd"), "NRRD0004 is just");  // raw options win over the extension
    CHECK(read_volume(dir.file("raw.nrrd"), raw).value(0, 0, 0) == 'N');
}
