// NIfTI-1 reader (the 348-byte header of the NIfTI-1 standard, nifti1.h): single-file "n+1"
// images and "ni1" .hdr/.img pairs, each file plain or gzip-compressed. The byte order of the
// whole image follows from sizeof_hdr.
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>
#include <sstream>

#include "axis_frame.hpp"
#include "byte_swap.hpp"
#include "gzip_inflate.hpp"
#include "input_file.hpp"
#include "isokit/error.hpp"
#include "isokit/io/read_volume.hpp"
#include "text_fields.hpp"
#include "voxel_data.hpp"

namespace isokit {

namespace {

constexpr std::size_t header_size = 348;

// Field access on the raw header bytes, in the file's byte order.
struct RawHeader {
    unsigned char bytes[header_size];
    Endian endian = Endian::little;

    template <class T>
    T at(std::size_t offset) const {
        T value;
        std::memcpy(&value, bytes + offset, sizeof(T));
        io::to_native(&value, 1, sizeof(T), endian);
        return value;
    }
    std::int16_t dim(int i) const { return at<std::int16_t>(40 + 2 * static_cast<std::size_t>(i)); }
    float pixdim(int i) const { return at<float>(76 + 4 * static_cast<std::size_t>(i)); }
    float srow(int row, int col) const {
        return at<float>(280 + 16 * static_cast<std::size_t>(row) + 4 * static_cast<std::size_t>(col));
    }
};

// NIfTI-1 datatype codes (nifti1.h DT_*), with names for the refused ones.
bool nifti_type(int code, VoxelType& type) {
    switch (code) {
        case 2:
            type = VoxelType::u8;
            return true;
        case 4:
            type = VoxelType::i16;
            return true;
        case 8:
            type = VoxelType::i32;
            return true;
        case 16:
            type = VoxelType::f32;
            return true;
        case 64:
            type = VoxelType::f64;
            return true;
        case 256:
            type = VoxelType::i8;
            return true;
        case 512:
            type = VoxelType::u16;
            return true;
        case 768:
            type = VoxelType::u32;
            return true;
        default:
            return false;
    }
}

std::string refused_type_name(int code) {
    switch (code) {
        case 0:
            return "unknown (0)";
        case 1:
            return "binary (1 bit)";
        case 32:
            return "complex64";
        case 128:
            return "rgb24";
        case 1024:
            return "int64";
        case 1280:
            return "uint64";
        case 1536:
            return "float128";
        case 1792:
            return "complex128";
        case 2048:
            return "complex256";
        case 2304:
            return "rgba32";
        default:
            return "code " + std::to_string(code);
    }
}

// `path` with its suffix `from` (any case) replaced by `to` in the same case, or nothing if it
// does not end with `from`: a pair's header and image share their name (x.hdr + x.img, or
// x.hdr.gz + x.img.gz).
std::optional<std::string> swap_suffix(const std::string& path, std::string_view from, std::string_view to) {
    if (path.size() <= from.size() || io::lower(path.substr(path.size() - from.size())) != from) return std::nullopt;
    const bool upper = std::isupper(static_cast<unsigned char>(path[path.size() - from.size() + 1])) != 0;
    std::string out = path.substr(0, path.size() - from.size());
    for (char c : to) out += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    return out;
}

std::optional<std::string> pair_image(const std::string& header) {
    if (auto p = swap_suffix(header, ".hdr.gz", ".img.gz")) return p;
    return swap_suffix(header, ".hdr", ".img");
}

std::optional<std::string> pair_header(const std::string& image) {
    if (auto p = swap_suffix(image, ".img.gz", ".hdr.gz")) return p;
    return swap_suffix(image, ".img", ".hdr");
}

// Step 1: the header, wherever it is (a .nii, a pair's .hdr, either gzipped), its byte order and
// magic, and the file that holds the image.
struct NiftiHeader {
    RawHeader raw;
    std::string path;   // the header file
    std::string image;  // the file holding the voxels (the header itself for n+1)
    bool pair = false;
    bool gz = false;  // the header file is gzipped
};

NiftiHeader read_header(const std::string& given) {
    // Given the .img of a pair, read its .hdr (which names nothing: the pair shares its name). An
    // .img without a .hdr beside it may be a single-file image under another name.
    std::optional<std::string> header_of_image = pair_header(given);
    std::error_code ec;
    if (header_of_image && !std::filesystem::is_regular_file(*header_of_image, ec)) header_of_image.reset();
    NiftiHeader n;
    n.path = header_of_image.value_or(given);
    const std::string& path = n.path;
    RawHeader& h = n.raw;
    io::InputFile file(path);
    n.gz = io::starts_with_gzip_magic(file);
    if (n.gz) {
        io::GzipReader reader(file, 0, file.size());
        reader.read_exact(h.bytes, header_size, "NIfTI-1 header");
    } else {
        if (file.size() < header_size)
            throw Error(path + ": too short for a NIfTI-1 header: " + std::to_string(file.size()) +
                        " bytes, the header alone is 348");
        file.seek(0);
        file.read_exact(h.bytes, header_size, "NIfTI-1 header");
    }

    // sizeof_hdr is 348 in the file's byte order: reading it swapped tells a big-endian file.
    const std::int32_t sizeof_hdr = h.at<std::int32_t>(0);
    if (sizeof_hdr != 348) {
        h.endian = h.endian == Endian::little ? Endian::big : Endian::little;
        const std::int32_t swapped = h.at<std::int32_t>(0);
        if (swapped == 540 || sizeof_hdr == 540)
            throw Error(io::field_context(path, "sizeof_hdr") +
                        ": 540 means NIfTI-2, which is not supported (NIfTI-1 only)");
        if (swapped != 348)
            throw Error(io::field_context(path, "sizeof_hdr") + ": " + std::to_string(sizeof_hdr) +
                        " in either byte order, expected 348: not a NIfTI-1 file");
    }
    const std::string magic(reinterpret_cast<const char*>(h.bytes + 344), 3);
    n.pair = magic == "ni1" && h.bytes[347] == 0;
    if (!n.pair && (magic != "n+1" || h.bytes[347] != 0))
        throw Error(io::field_context(path, "magic") +
                    ": neither 'n+1' (one .nii file) nor 'ni1' (a .hdr/.img "
                    "pair): an Analyze 7.5 file or not NIfTI-1");
    n.image = path;
    if (n.pair) {
        const std::optional<std::string> img = pair_image(path);
        if (!img)
            throw Error(io::field_context(path, "magic") +
                        ": 'ni1' is the header of a .hdr/.img pair, but the file "
                        "is not named .hdr (or .hdr.gz), so its image cannot be found");
        n.image = *img;
    } else if (header_of_image) {
        throw Error(path + ": holds a single-file image (magic 'n+1'), not the header of " + given +
                    "; read the .nii image itself");
    }
    return n;
}

// Step 2: dims (one 3-D volume) and the datatype.
void read_layout(const NiftiHeader& n, io::VoxelData& data, const ReadOptions& options) {
    const RawHeader& h = n.raw;
    const std::string& path = n.path;
    const int ndim = h.dim(0);
    if (ndim < 1 || ndim > 7)
        throw Error(io::field_context(path, "dim[0]") + ": " + std::to_string(ndim) + " dimensions, expected 1 to 7");
    for (int i = 1; i <= 7; ++i) {
        const int d = i <= ndim ? h.dim(i) : 1;
        const std::string ctx = io::field_context(path, "dim[" + std::to_string(i) + "]");
        if (d < 1) throw Error(ctx + ": size " + std::to_string(d) + " must be at least 1");
        if (i <= 3) data.dims[i - 1] = static_cast<std::size_t>(d);
        else if (d != 1)
            throw Error(ctx + ": size " + std::to_string(d) +
                        " (a 4-D or higher series) is not supported; isokit "
                        "reads one 3-D volume");
    }

    const int code = h.at<std::int16_t>(70);
    if (!nifti_type(code, data.type))
        throw Error(io::field_context(path, "datatype") + ": " + refused_type_name(code) +
                    " is not supported (expected uint8, int8, int16, uint16, int32, uint32, float32 or float64)");
    const int bitpix = h.at<std::int16_t>(72);
    if (bitpix != static_cast<int>(8 * type_size(data.type)))
        io::add_note(options, path + ": bitpix " + std::to_string(bitpix) + " disagrees with datatype " +
                                  std::string(type_name(data.type)) + "; the datatype is used");
}

// The rotation of a qform (nifti1.h, "METHOD 2"): quaternion (a, b, c, d) with a from the unit
// norm, b, c, d renormalised when they alone exceed it, as nifti1_io does.
Mat3 quaternion_rotation(double b, double c, double d) {
    double a = 1.0 - (b * b + c * c + d * d);
    if (a < 1e-7) {
        const double s = 1.0 / std::sqrt(b * b + c * c + d * d);
        b *= s, c *= s, d *= s;
        a = 0;
    } else {
        a = std::sqrt(a);
    }
    return {{{a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)},
             {2 * (b * c + a * d), a * a + c * c - b * b - d * d, 2 * (c * d - a * b)},
             {2 * (b * d - a * c), 2 * (c * d + a * b), a * a + d * d - c * c - b * b}}};
}

// Step 3: geometry, as the standard orders the three methods: the sform when sform_code > 0
// (world = srow * (i, j, k, 1)), else the qform when qform_code > 0 (rotation, qfac = sign of
// pixdim[0] flipping k, pixdim scaling, qoffset), else pixdim alone (method 1, no world frame).
// sform and qform worlds are RAS; xyzt_units gives the unit.
void read_geometry(const NiftiHeader& n, io::VoxelData& data) {
    const RawHeader& h = n.raw;
    const std::string& path = n.path;
    const int ndim = h.dim(0);
    for (int a = 0; a < 3; ++a) {
        if (a >= ndim) break;  // pixdim of an absent axis is often 0: the spacing stays 1
        const float s = h.pixdim(a + 1);
        if (s == 0 && data.dims[a] == 1) continue;  // one slice: no step to know (nibabel, ITK agree)
        if (!std::isfinite(s) || s <= 0) {
            std::ostringstream m;
            m << io::field_context(path, "pixdim[" + std::to_string(a + 1) + "]") << ": spacing " << s
              << " must be finite and greater than 0";
            throw Error(m.str());
        }
        data.spacing[a] = s;
    }

    const int qform_code = h.at<std::int16_t>(252), sform_code = h.at<std::int16_t>(254);
    if (sform_code > 0) {
        std::array<Vec3, 3> steps{};
        for (int a = 0; a < 3; ++a)
            for (int w = 0; w < 3; ++w) steps[a][w] = h.srow(w, a);
        for (int w = 0; w < 3; ++w) data.origin[w] = h.srow(w, 3);
        const io::AxisFrame frame = io::axis_frame(steps, data.dims, io::field_context(path, "srow"));
        data.spacing = frame.spacing;
        data.directions = frame.directions;
        data.space = "RAS";
    } else if (qform_code > 0) {
        for (int w = 0; w < 3; ++w) data.origin[w] = h.at<float>(268 + 4 * static_cast<std::size_t>(w));
        const double b = h.at<float>(256), c = h.at<float>(260), d = h.at<float>(264);
        if (!std::isfinite(b) || !std::isfinite(c) || !std::isfinite(d))
            throw Error(io::field_context(path, "quatern_b/c/d") + ": not finite");
        Mat3 r = quaternion_rotation(b, c, d);
        if (h.pixdim(0) < 0)
            for (auto& row : r) row[2] = -row[2];
        std::array<Vec3, 3> steps{};
        for (int a = 0; a < 3; ++a)
            for (int w = 0; w < 3; ++w) steps[a][w] = r[w][a] * data.spacing[a];
        const io::AxisFrame frame = io::axis_frame(steps, data.dims, io::field_context(path, "quatern_b/c/d"));
        data.directions = frame.directions;
        data.space = "RAS";
    }
    for (int w = 0; w < 3; ++w)
        if (!std::isfinite(data.origin[w]))
            throw Error(io::field_context(path, sform_code > 0 ? "srow" : "qoffset") + ": origin is not finite");
    switch (h.bytes[123] & 0x07) {
        case 1:
            data.unit = "m";
            break;
        case 2:
            data.unit = "mm";
            break;
        case 3:
            data.unit = "um";
            break;
        default:
            break;  // unknown
    }
}

// Step 4: where the voxels start (vox_offset; in a pair, within the .img) and whether the image
// file is gzipped.
void read_data_location(const NiftiHeader& n, io::VoxelData& data) {
    const std::string& path = n.path;
    const float vox_offset = n.raw.at<float>(108);
    const float min_offset = n.pair ? 0.0f : static_cast<float>(header_size);
    if (!std::isfinite(vox_offset) || vox_offset < min_offset || vox_offset > 9.0e15f ||
        std::floor(vox_offset) != vox_offset) {
        std::ostringstream m;
        m << io::field_context(path, "vox_offset") << ": " << vox_offset << " is not a whole byte offset of at least "
          << min_offset << " (bad vox_offset)";
        throw Error(m.str());
    }
    data.file = n.image;
    data.endian = n.raw.endian;
    bool data_gz = n.gz;
    if (n.pair) {
        io::InputFile img(n.image, path + ": image file '" + n.image + "'");
        data_gz = io::starts_with_gzip_magic(img);
    }
    if (data_gz) {
        data.encoding = io::Encoding::gzip;
        data.offset = 0;
        data.inflated_skip = static_cast<std::uint64_t>(vox_offset);
        data.gzip_must_end = false;  // as for .nii files, bytes after the image are ignored
    } else {
        data.offset = static_cast<std::uint64_t>(vox_offset);
    }
}

}  // namespace

Volume read_nifti(const std::string& given, const ReadOptions& options) {
    const NiftiHeader header = read_header(given);
    io::VoxelData data;
    data.header = header.path;
    read_layout(header, data, options);
    read_geometry(header, data);
    read_data_location(header, data);
    Volume volume = io::load_voxels(data, options);
    const float slope = header.raw.at<float>(112), inter = header.raw.at<float>(116);
    if (std::isfinite(slope) && slope != 0) {
        if (!std::isfinite(inter)) throw Error(io::field_context(header.path, "scl_inter") + ": not finite");
        volume.scale = slope;
        volume.offset = inter;
    }
    return volume;
}

}  // namespace isokit
