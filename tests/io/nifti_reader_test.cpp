// read_nifti on crafted NIfTI-1 files: both byte orders, gzip, scl_slope/scl_inter through
// Volume::value, origin, and each malformed header refused naming the file and field.
#include <cmath>

#include "io_test_support.hpp"

using namespace isokit;
using isokit::test::require_error;
using isokit::test::TempDir;
using isokit::test::write_file;

namespace {

// A NIfTI-1 "n+1" header (348 bytes + 4 bytes of empty extension flag) built field by field.
struct NiftiHeader {
    Endian endian = Endian::little;
    std::array<std::int16_t, 8> dim{3, 3, 2, 2, 1, 1, 1, 1};
    std::int16_t datatype = 4, bitpix = 16;
    std::array<float, 8> pixdim{1, 1.5f, 2, 2.5f, 1, 1, 1, 1};
    float vox_offset = 352, scl_slope = 0, scl_inter = 0;
    std::int16_t qform_code = 0, sform_code = 0;
    std::array<float, 3> quatern{0, 0, 0};  // b, c, d
    std::array<float, 3> qoffset{0, 0, 0};
    std::uint8_t xyzt_units = 0;
    std::array<float, 12> srow{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
    std::int32_t sizeof_hdr = 348;
    std::string magic{"n+1\0", 4};

    std::string bytes() const {
        std::string h(352, '\0');
        auto put = [&](std::size_t at, auto value) {
            unsigned char b[sizeof value];
            std::memcpy(b, &value, sizeof value);
            if (endian == Endian::big) std::reverse(b, b + sizeof value);
            std::memcpy(h.data() + at, b, sizeof value);
        };
        put(0, sizeof_hdr);
        for (int i = 0; i < 8; ++i) put(40 + 2 * i, dim[i]);
        put(70, datatype);
        put(72, bitpix);
        for (int i = 0; i < 8; ++i) put(76 + 4 * i, pixdim[i]);
        put(108, vox_offset);
        put(112, scl_slope);
        put(116, scl_inter);
        put(252, qform_code);
        put(254, sform_code);
        for (int i = 0; i < 3; ++i) put(256 + 4 * i, quatern[i]);
        for (int i = 0; i < 3; ++i) put(268 + 4 * i, qoffset[i]);
        h[123] = static_cast<char>(xyzt_units);
        for (int i = 0; i < 12; ++i) put(280 + 4 * i, srow[i]);
        std::memcpy(h.data() + 344, magic.data(), 4);
        return h;
    }
};

// 3 x 2 x 2 int16 voxels 100 * (i - 5).
std::string voxels(Endian e) {
    std::string s;
    for (int i = 0; i < 12; ++i) {
        const auto u = static_cast<std::uint16_t>(static_cast<std::int16_t>(100 * (i - 5)));
        const char lo = static_cast<char>(u & 0xff), hi = static_cast<char>(u >> 8);
        s += e == Endian::little ? std::string{lo, hi} : std::string{hi, lo};
    }
    return s;
}

}  // namespace

TEST_CASE("NIfTI-1 in both byte orders, plain and gzip", "[nifti]") {
    TempDir dir;
    for (Endian e : {Endian::little, Endian::big}) {
        NiftiHeader h;
        h.endian = e;
        const std::string file = h.bytes() + voxels(e);
        const std::string tag = e == Endian::little ? "le" : "be";
        write_file(dir.file(tag + ".nii"), file);
        write_file(dir.file(tag + ".nii.gz"), test::gzip_of(file, dir.file("scratch.nrrd")));
        for (const std::string& name : {tag + ".nii", tag + ".nii.gz"}) {
            INFO(name);
            const Volume v = read_volume(dir.file(name));
            CHECK(v.type() == VoxelType::i16);
            CHECK(v.dims == Dims{3, 2, 2});
            CHECK(v.spacing == Vec3{1.5, 2, 2.5});
            CHECK(v.scale == 1.0);
            CHECK(v.value(0, 0, 0) == -500);
            CHECK(v.value(2, 1, 1) == 600);
            CHECK(v.source == dir.file(name));
        }
    }
}

TEST_CASE("NIfTI-1 .hdr/.img pairs: either name, both byte orders, gzip, vox_offset in the image", "[nifti]") {
    TempDir dir;
    auto check_values = [&](const std::string& path, const std::string& header) {
        INFO(path);
        const Volume v = read_volume(path);
        CHECK(v.type() == VoxelType::i16);
        CHECK(v.dims == Dims{3, 2, 2});
        CHECK(v.spacing == Vec3{1.5, 2, 2.5});
        CHECK(v.value(0, 0, 0) == -500);
        CHECK(v.value(2, 1, 1) == 600);
        CHECK(v.source == header);
    };
    for (Endian e : {Endian::little, Endian::big}) {
        NiftiHeader h;
        h.endian = e;
        h.magic = std::string("ni1\0", 4);
        h.vox_offset = 0;
        const std::string tag = e == Endian::little ? "le" : "be";
        const std::string header = h.bytes().substr(0, 348);  // a pair's header is exactly 348 bytes
        write_file(dir.file(tag + ".hdr"), header);
        write_file(dir.file(tag + ".img"), voxels(e));
        check_values(dir.file(tag + ".hdr"), dir.file(tag + ".hdr"));
        check_values(dir.file(tag + ".img"), dir.file(tag + ".hdr"));
        write_file(dir.file(tag + ".hdr.gz"), test::gzip_of(header, dir.file("scratch.nrrd")));
        write_file(dir.file(tag + ".img.gz"), test::gzip_of(voxels(e), dir.file("scratch.nrrd")));
        check_values(dir.file(tag + ".hdr.gz"), dir.file(tag + ".hdr.gz"));
        check_values(dir.file(tag + ".img.gz"), dir.file(tag + ".hdr.gz"));
    }
    NiftiHeader h;
    h.magic = std::string("ni1\0", 4);
    h.vox_offset = 4;  // bytes of the .img before the voxels
    write_file(dir.file("SKIP.HDR"), h.bytes());
    write_file(dir.file("SKIP.IMG"), "abcd" + voxels(Endian::little));
    check_values(dir.file("SKIP.HDR"), dir.file("SKIP.HDR"));

    // What is refused, naming both files where both are involved.
    write_file(dir.file("lonely.hdr"), h.bytes());
    require_error([&] { read_nifti(dir.file("lonely.hdr")); }, {"lonely.hdr", "lonely.img", "cannot open"});
    write_file(dir.file("short.hdr"), h.bytes());
    write_file(dir.file("short.img"), "abcd" + voxels(Endian::little).substr(3));
    require_error([&] { read_nifti(dir.file("short.img")); }, {"short.hdr", "short.img", "short", "3 missing"});
    write_file(dir.file("misnamed.nii"), h.bytes());
    require_error([&] { read_nifti(dir.file("misnamed.nii")); }, {"misnamed.nii", "ni1", "not named .hdr"});
    NiftiHeader single;
    write_file(dir.file("single.hdr"), single.bytes() + voxels(Endian::little));
    write_file(dir.file("single.img"), voxels(Endian::little));
    require_error([&] { read_nifti(dir.file("single.img")); }, {"single.hdr", "n+1", "single.img"});
    h.vox_offset = -4;
    write_file(dir.file("negative.hdr"), h.bytes());
    write_file(dir.file("negative.img"), voxels(Endian::little));
    require_error([&] { read_nifti(dir.file("negative.hdr")); }, {"negative.hdr", "vox_offset", "at least 0"});
}

TEST_CASE("NIfTI-1 scl_slope and scl_inter apply through Volume::value, slope 0 means none", "[nifti]") {
    TempDir dir;
    NiftiHeader h;
    h.scl_slope = 0.5f;
    h.scl_inter = -3;
    write_file(dir.file("scaled.nii"), h.bytes() + voxels(Endian::little));
    Volume v = read_nifti(dir.file("scaled.nii"));
    CHECK(v.scale == 0.5);
    CHECK(v.offset == -3);
    CHECK(view_of<std::int16_t>(v).data[11] == 600);  // stored values are untouched
    CHECK(v.value(2, 1, 1) == 0.5 * 600 - 3);
    CHECK(value_range(v) == std::array<double, 2>{-253, 297});
    h.scl_slope = -2;  // a negative slope flips the range
    write_file(dir.file("neg.nii"), h.bytes() + voxels(Endian::little));
    CHECK(value_range(read_nifti(dir.file("neg.nii"))) == std::array<double, 2>{-1203, 997});
    h.scl_slope = 0;
    h.scl_inter = 1000;
    write_file(dir.file("none.nii"), h.bytes() + voxels(Endian::little));
    v = read_nifti(dir.file("none.nii"));
    CHECK(v.scale == 1.0);
    CHECK(v.offset == 0.0);
    h.scl_slope = std::nanf("");
    write_file(dir.file("nan.nii"), h.bytes() + voxels(Endian::little));
    CHECK(read_nifti(dir.file("nan.nii")).scale == 1.0);
}

TEST_CASE("NIfTI-1 types, origin, extensions before vox_offset, 2-D images", "[nifti]") {
    TempDir dir;
    const std::vector<std::pair<int, VoxelType>> types{
        {2, VoxelType::u8},   {4, VoxelType::i16},  {8, VoxelType::i32},   {16, VoxelType::f32},
        {64, VoxelType::f64}, {256, VoxelType::i8}, {512, VoxelType::u16}, {768, VoxelType::u32}};
    for (const auto& [code, type] : types) {
        NiftiHeader h;
        h.datatype = static_cast<std::int16_t>(code);
        h.bitpix = static_cast<std::int16_t>(8 * type_size(type));
        write_file(dir.file("t.nii"), h.bytes() + std::string(12 * type_size(type), '\x02'));
        CHECK(read_nifti(dir.file("t.nii")).type() == type);
    }
    NiftiHeader h;
    h.vox_offset = 400;  // an extension between the header and the data
    h.qform_code = 1;
    h.qoffset = {-10, 20, 30.5f};
    write_file(dir.file("q.nii"), h.bytes() + std::string(48, 'e') + voxels(Endian::little) + "trailing bytes");
    Volume v = read_nifti(dir.file("q.nii"));
    CHECK(v.origin == Vec3{-10, 20, 30.5});
    CHECK(v.value(0, 0, 0) == -500);
    h.sform_code = 2;
    h.srow = {1.5f, 0, 0, 7, 0, 2, 0, 8, 0, 0, 2.5f, 9};
    write_file(dir.file("s.nii"), h.bytes() + std::string(48, 'e') + voxels(Endian::little));
    CHECK(read_nifti(dir.file("s.nii")).origin == Vec3{7, 8, 9});
    NiftiHeader flat;
    flat.dim = {2, 6, 2, 0, 0, 0, 0, 0};
    flat.pixdim = {1, 0.5f, 0.25f, 0, 0, 0, 0, 0};
    write_file(dir.file("flat.nii"), flat.bytes() + voxels(Endian::little));
    v = read_nifti(dir.file("flat.nii"));
    CHECK(v.dims == Dims{6, 2, 1});
    CHECK(v.spacing == Vec3{0.5, 0.25, 1});
}

TEST_CASE("NIfTI-1 malformed headers are refused naming the file and field", "[nifti][malformed]") {
    TempDir dir;
    auto expect = [&](const std::string& name, const NiftiHeader& h, std::initializer_list<std::string> words,
                      std::string body = voxels(Endian::little)) {
        INFO(name);
        write_file(dir.file(name), h.bytes() + body);
        require_error([&] { read_nifti(dir.file(name)); }, words);
    };
    NiftiHeader h;
    h.sizeof_hdr = 350;
    expect("size.nii", h, {"size.nii", "sizeof_hdr", "350"});
    h = {};
    h.sizeof_hdr = 540;
    expect("two.nii", h, {"two.nii", "NIfTI-2"});
    h = {};
    h.magic = std::string("ni1\0", 4);
    expect("pair.nii", h, {"pair.nii", "magic", "ni1", "not named .hdr"});
    h.magic = std::string("\0\0\0\0", 4);
    expect("analyze.nii", h, {"analyze.nii", "magic"});
    for (int code : {0, 1, 32, 128, 1024, 1280, 1536, 1792, 2048, 2304, 77}) {
        h = {};
        h.datatype = static_cast<std::int16_t>(code);
        expect("type" + std::to_string(code) + ".nii", h,
               {"type" + std::to_string(code) + ".nii", "datatype", "not supported"});
    }
    h = {};
    h.datatype = 1024;
    expect("int64.nii", h, {"int64.nii", "datatype", "int64"});
    h = {};
    h.dim = {4, 3, 2, 2, 5, 1, 1, 1};
    expect("time.nii", h, {"time.nii", "dim[4]", "not supported"});
    h.dim = {8, 3, 2, 2, 1, 1, 1, 1};
    expect("ndim.nii", h, {"ndim.nii", "dim[0]"});
    h.dim = {3, 3, 0, 2, 1, 1, 1, 1};
    expect("zero.nii", h, {"zero.nii", "dim[2]", "at least 1"});
    h.dim = {3, 3, -2, 2, 1, 1, 1, 1};
    expect("negdim.nii", h, {"negdim.nii", "dim[2]"});
    for (float bad : {0.0f, -1.0f, std::nanf(""), INFINITY}) {
        h = {};
        h.pixdim[3] = bad;
        expect("pixdim.nii", h, {"pixdim.nii", "pixdim[3]", "greater than 0"});
    }
    for (float bad : {100.0f, -352.0f, 352.5f, std::nanf("")}) {
        h = {};
        h.vox_offset = bad;
        expect("offset.nii", h, {"offset.nii", "vox_offset"});
    }
    h = {};
    h.vox_offset = 1e9f;
    expect("far.nii", h, {"far.nii", "short"});
    h = {};
    expect("short.nii", h, {"short.nii", "short", "1 missing"}, voxels(Endian::little).substr(1));
    h.scl_slope = 2;
    h.scl_inter = INFINITY;
    expect("inter.nii", h, {"inter.nii", "scl_inter"});
    h = {};
    h.sform_code = 1;
    h.srow[3] = std::nanf("");
    expect("origin.nii", h, {"origin.nii", "srow", "not finite"});

    write_file(dir.file("tiny.nii"), "not a header");
    require_error([&] { read_nifti(dir.file("tiny.nii")); }, {"tiny.nii", "too short"});
    const std::string gz = test::gzip_of(NiftiHeader{}.bytes() + voxels(Endian::little), dir.file("scratch.nrrd"));
    write_file(dir.file("cut.nii.gz"), gz.substr(0, gz.size() / 2));
    require_error([&] { read_nifti(dir.file("cut.nii.gz")); }, {"cut.nii.gz", "gzip"});
    write_file(dir.file("fewer.nii.gz"), test::gzip_of(NiftiHeader{}.bytes() + "xx", dir.file("scratch.nrrd")));
    require_error([&] { read_nifti(dir.file("fewer.nii.gz")); }, {"fewer.nii.gz", "gzip", "short"});
    std::string corrupt = gz;
    corrupt[20] = static_cast<char>(corrupt[20] ^ 0xff);
    corrupt[21] = static_cast<char>(corrupt[21] ^ 0xff);
    write_file(dir.file("corrupt.nii.gz"), corrupt);
    require_error([&] { read_nifti(dir.file("corrupt.nii.gz")); }, {"corrupt.nii.gz", "gzip"});

    h = {};
    h.dim = {3, 100, 100, 100, 1, 1, 1, 1};
    h.datatype = 2;
    h.bitpix = 8;
    write_file(dir.file("memory.nii"), h.bytes() + std::string(1000000, '\0'));
    ReadOptions small;
    small.max_bytes = 4096;
    require_error([&] { read_nifti(dir.file("memory.nii"), small); }, {"memory.nii", "limit"});
}

TEST_CASE("NIfTI-1 orientation: sform, else qform (quaternion, qfac), else pixdim; RAS and units", "[nifti][world]") {
    TempDir dir;
    const auto world = [](const Volume& v, double i, double j, double k) { return v.world(i, j, k); };
    // sform: a permutation with a flip (j runs along -z, k along +y), as in coronal scans.
    NiftiHeader h;
    h.sform_code = 1;
    h.qform_code = 1;  // the sform wins
    h.quatern = {0.5f, 0.5f, 0.5f};
    h.srow = {-1.5f, 0, 0, 10, 0, 0, 2.5f, -20, 0, -2, 0, 30};
    h.xyzt_units = 2 | 8;  // mm, seconds
    write_file(dir.file("sform.nii"), h.bytes() + voxels(Endian::little));
    Volume v = read_nifti(dir.file("sform.nii"));
    CHECK(v.space == "RAS");
    CHECK(v.unit == "mm");
    CHECK(v.spacing == Vec3{1.5, 2, 2.5});
    CHECK(v.directions == Mat3{{{-1, 0, 0}, {0, 0, 1}, {0, -1, 0}}});
    CHECK(world(v, 2, 1, 1) == Vec3{10 - 3, -20 + 2.5, 30 - 2});

    // qform: 90 degrees about z (b = c = 0, d = sin 45), qfac -1 flips k; spacing from pixdim.
    h.sform_code = 0;
    h.quatern = {0, 0, static_cast<float>(std::sqrt(0.5))};
    h.pixdim[0] = -1;
    h.qoffset = {1, 2, 3};
    h.xyzt_units = 3;  // micrometres
    write_file(dir.file("qform.nii"), h.bytes() + voxels(Endian::little));
    v = read_nifti(dir.file("qform.nii"));
    CHECK(v.space == "RAS");
    CHECK(v.unit == "um");
    CHECK(v.spacing == Vec3{1.5, 2, 2.5});
    const Vec3 p = world(v, 1, 1, 1);  // x = -j * 2, y = i * 1.5, z = -k * 2.5 (qfac)
    CHECK(p[0] == Approx(1 - 2));
    CHECK(p[1] == Approx(2 + 1.5));
    CHECK(p[2] == Approx(3 - 2.5));
    CHECK(determinant(v.directions) == Approx(-1));

    // Neither: method 1, pixdim alone, no world frame named.
    h.qform_code = 0;
    write_file(dir.file("none.nii"), h.bytes() + voxels(Endian::little));
    v = read_nifti(dir.file("none.nii"));
    CHECK(is_identity(v.directions));
    CHECK(v.space.empty());
    CHECK(v.origin == Vec3{0, 0, 0});

    // One slice with pixdim[3] = 0 (as nibabel writes 2-D images saved as 3-D) reads as spacing 1,
    // and a zero third sform column is completed by the normal of the slice.
    NiftiHeader slice;
    slice.dim = {3, 6, 2, 1, 1, 1, 1, 1};
    slice.pixdim = {1, 0.5f, 0.25f, 0, 1, 1, 1, 1};
    write_file(dir.file("slice.nii"), slice.bytes() + voxels(Endian::little));
    CHECK(read_nifti(dir.file("slice.nii")).spacing == Vec3{0.5, 0.25, 1});
    slice.sform_code = 2;
    slice.srow = {0, 0.25f, 0, 0, -0.5f, 0, 0, 0, 0, 0, 0, 0};
    write_file(dir.file("slice_s.nii"), slice.bytes() + voxels(Endian::little));
    v = read_nifti(dir.file("slice_s.nii"));
    CHECK(v.spacing == Vec3{0.5, 0.25, 1});
    CHECK(v.directions == Mat3{{{0, 1, 0}, {-1, 0, 0}, {0, 0, 1}}});
}
