// MetaImage reader (ITK's MetaIO text header: "Key = Value" lines, ElementDataFile last). The
// data follows the header (LOCAL) or sits in a file relative to the header's folder.
#include <array>
#include <cctype>
#include <cmath>
#include <map>
#include <sstream>

#include "axis_frame.hpp"
#include "data_file_path.hpp"
#include "header_lines.hpp"
#include "input_file.hpp"
#include "isokit/error.hpp"
#include "isokit/io/read_volume.hpp"
#include "text_fields.hpp"
#include "voxel_data.hpp"

namespace isokit {

namespace {

struct Entry {
    std::string key;  // as written, for messages
    std::string value;
};

VoxelType metaimage_type(const std::string& spelling, const std::string& context) {
    // MetaIO's element types; its MET_LONG / MET_ULONG are 4 bytes wide.
    static const std::map<std::string, VoxelType> types{{"MET_UCHAR", VoxelType::u8},   {"MET_CHAR", VoxelType::i8},
                                                        {"MET_USHORT", VoxelType::u16}, {"MET_SHORT", VoxelType::i16},
                                                        {"MET_UINT", VoxelType::u32},   {"MET_INT", VoxelType::i32},
                                                        {"MET_ULONG", VoxelType::u32},  {"MET_LONG", VoxelType::i32},
                                                        {"MET_FLOAT", VoxelType::f32},  {"MET_DOUBLE", VoxelType::f64}};
    std::string name = spelling;
    for (char& c : name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    // A one-channel *_ARRAY element is the same scalar.
    const std::string base =
        name.size() > 6 && name.substr(name.size() - 6) == "_ARRAY" ? name.substr(0, name.size() - 6) : name;
    const auto it = types.find(base);
    if (it != types.end()) return it->second;
    if (base == "MET_LONG_LONG" || base == "MET_ULONG_LONG")
        throw Error(context + ": '" + spelling +
                    "' (64-bit integers) is not supported: isokit volumes hold at most "
                    "32-bit integers; convert the volume to MET_INT or MET_DOUBLE");
    throw Error(context + ": unsupported element type '" + spelling +
                "' (expected MET_UCHAR, MET_CHAR, MET_USHORT, MET_SHORT, MET_UINT, MET_INT, MET_FLOAT or MET_DOUBLE)");
}

// The header as entries by lower-case key (MetaIO keys are case-insensitive), and where LOCAL data start.
struct MetaHeader {
    std::string path;
    std::map<std::string, Entry> entries;
    std::uint64_t data_offset = 0;
    int ndims = 0;  // NDims, once read

    bool has(const char* id) const { return entries.count(id) > 0; }
    const std::string& value(const char* id) const { return entries.at(id).value; }
    std::string context(const char* id) const { return io::field_context(path, has(id) ? entries.at(id).key : id); }
    const std::string& require(const char* id, const char* name) const {
        if (!has(id)) throw Error(io::field_context(path, name) + ": missing (a MetaImage header needs it)");
        return value(id);
    }
};

// Step 1: "Key = Value" lines up to ElementDataFile, which ends the header.
MetaHeader read_header(io::InputFile& file, const std::string& path) {
    std::size_t line_number = 0;
    const io::HeaderLines header = io::read_header_lines(
        file,
        [&](std::string_view line) {
            ++line_number;
            const std::size_t eq = line.find('=');
            if (eq == std::string_view::npos) {
                if (!io::trim(line).empty())
                    throw Error(path + ": header line " + std::to_string(line_number) + " '" +
                                std::string(line.substr(0, 60)) + "' is not 'Key = Value'");
                return false;
            }
            // ElementDataFile is the last field of a MetaImage header: the data may follow it.
            return io::lower(io::trim(line.substr(0, eq))) == "elementdatafile";
        },
        "the ElementDataFile line, which must come last");

    MetaHeader h;
    h.path = path;
    h.data_offset = header.data_offset;
    for (const std::string& line : header.lines) {
        const std::size_t eq = line.find('=');
        if (eq == std::string::npos) continue;
        const std::string key(io::trim(std::string_view(line).substr(0, eq)));
        const std::string id = io::lower(key);
        if (h.entries.count(id)) throw Error(io::field_context(path, key) + ": given twice");
        h.entries[id] = {key, std::string(io::trim(std::string_view(line).substr(eq + 1)))};
    }
    return h;
}

// Step 2: object type, NDims, DimSize, ElementType, one channel.
void read_layout(MetaHeader& h, io::VoxelData& data) {
    if (h.has("objecttype") && io::lower(h.value("objecttype")) != "image")
        throw Error(h.context("objecttype") + ": '" + h.value("objecttype") + "' is not an Image");
    h.ndims = io::parse_dimension(h.require("ndims", "NDims"), h.context("ndims"));
    io::parse_sizes(h.require("dimsize", "DimSize"), h.ndims, h.context("dimsize"), data.dims);
    data.type = metaimage_type(h.require("elementtype", "ElementType"), h.context("elementtype"));
    if (h.has("elementnumberofchannels") &&
        io::parse_count(h.value("elementnumberofchannels"), h.context("elementnumberofchannels")) != 1)
        throw Error(h.context("elementnumberofchannels") + ": " + h.value("elementnumberofchannels") +
                    " channels; isokit reads scalar volumes (1 channel)");
}

// Step 3: geometry as ITK's MetaImageIO reads it, in ITK's LPS world: ElementSpacing (ElementSize
// when absent), Offset / Position / Origin = the world position of voxel (0, 0, 0), and
// TransformMatrix (Rotation, Orientation) written row after row, row a being the direction of
// index axis a (ITK's direction column a). CenterOfRotation only matters for MetaIO's spatial
// objects and AnatomicalOrientation is derived from the matrix: ITK ignores both for images.
void read_geometry(const MetaHeader& h, io::VoxelData& data, const ReadOptions& options) {
    const int n = h.ndims;
    const char* spacing_key = h.has("elementspacing") ? "elementspacing"
                              : h.has("elementsize")  ? "elementsize"
                                                      : nullptr;
    if (spacing_key) {
        const auto words = io::split_words(h.value(spacing_key));
        const auto spacing = io::parse_reals(h.value(spacing_key), n, h.context(spacing_key));
        for (int a = 0; a < n; ++a) {
            if (spacing[a] == 0 && data.dims[a] == 1) continue;  // one slice: no step to know (as ITK)
            if (!std::isfinite(spacing[a]) || spacing[a] <= 0)
                throw Error(h.context(spacing_key) + ": spacing of axis " + std::to_string(a) + " is " +
                            std::string(words[a]) + "; it must be finite and greater than 0");
            data.spacing[a] = spacing[a];
        }
    }
    for (const char* key : {"offset", "position", "origin"}) {
        if (!h.has(key)) continue;
        const auto origin = io::parse_reals(h.value(key), n, h.context(key));
        for (int a = 0; a < n; ++a) {
            if (!std::isfinite(origin[a]))
                throw Error(h.context(key) + ": value " + std::to_string(a) + " is not finite");
            data.origin[a] = origin[a];
        }
        break;
    }
    for (const char* key : {"transformmatrix", "rotation", "orientation"}) {
        if (!h.has(key)) continue;
        const auto m = io::parse_reals(h.value(key), static_cast<std::size_t>(n * n), h.context(key));
        std::array<Vec3, 3> steps{Vec3{0, 0, 0}, Vec3{0, 0, 0}, Vec3{0, 0, 0}};
        for (int a = 0; a < n; ++a)
            for (int w = 0; w < n; ++w) steps[a][w] = m[static_cast<std::size_t>(a * n + w)] * data.spacing[a];
        const io::AxisFrame frame = io::axis_frame(steps, data.dims, h.context(key));
        data.directions = frame.directions;
        break;
    }
    if (h.has("centerofrotation")) {
        const auto c = io::parse_reals(h.value("centerofrotation"), n, h.context("centerofrotation"));
        for (double x : c)
            if (x != 0) {
                io::add_note(options, h.path + ": " + h.entries.at("centerofrotation").key +
                                          " is ignored for images, as ITK does (Offset places the grid)");
                break;
            }
    }
    data.space = "LPS";
}

// Step 4: binary, byte order and compression.
void read_encoding(const MetaHeader& h, io::VoxelData& data) {
    if (h.has("binarydata") && !io::parse_bool(h.value("binarydata"), h.context("binarydata")))
        throw Error(h.context("binarydata") + ": ASCII data (BinaryData = False) is not supported");
    for (const char* key : {"binarydatabyteordermsb", "elementbyteordermsb"})
        if (h.has(key)) data.endian = io::parse_bool(h.value(key), h.context(key)) ? Endian::big : Endian::little;
    const bool compressed =
        h.has("compresseddata") && io::parse_bool(h.value("compresseddata"), h.context("compresseddata"));
    data.encoding = compressed ? io::Encoding::gzip : io::Encoding::raw;
}

// Step 5: ElementDataFile (LOCAL or a file beside the header), HeaderSize, CompressedDataSize.
void read_data_location(const MetaHeader& h, io::VoxelData& data) {
    const std::string& path = h.path;
    const bool compressed = data.encoding == io::Encoding::gzip;
    const std::string& data_file = h.require("elementdatafile", "ElementDataFile");
    const auto words = io::split_words(data_file);
    if (words.empty()) throw Error(h.context("elementdatafile") + ": empty file name");
    std::uint64_t start = 0;
    if (io::lower(data_file) == "local") {
        data.file = path;
        start = h.data_offset;
    } else if (words[0] == "LIST" || (words.size() >= 3 && words[0].find('%') != std::string_view::npos)) {
        throw Error(h.context("elementdatafile") +
                    ": data split over several files (LIST or a pattern) is not "
                    "supported; join the files into one");
    } else {
        data.file = io::data_file_path(path, data_file);
    }
    if (h.has("headersize")) {
        const std::int64_t skip = io::parse_integer(h.value("headersize"), h.context("headersize"));
        if (skip < -1) throw Error(h.context("headersize") + ": " + std::to_string(skip) + " is not >= -1");
        if (skip == -1 && compressed)
            throw Error(h.context("headersize") + ": -1 (data at the end) needs uncompressed data");
        if (skip == -1) data.from_end = true;
        else start += static_cast<std::uint64_t>(skip);
    }
    data.offset = start;
    if (compressed && h.has("compresseddatasize")) {
        const std::uint64_t csize = io::parse_count(h.value("compresseddatasize"), h.context("compresseddatasize"));
        io::InputFile df(data.file, path + ": data file '" + data.file + "'");
        const std::uint64_t available = df.size() > start ? df.size() - start : 0;
        if (csize > available)
            throw Error(h.context("compresseddatasize") + ": data is short: " + std::to_string(csize) +
                        " compressed bytes promised, the file holds " + std::to_string(available) +
                        " after the header");
    }
}

}  // namespace

Volume read_metaimage(const std::string& path, const ReadOptions& options) {
    io::InputFile file(path);
    MetaHeader header = read_header(file, path);
    io::VoxelData data;
    data.header = path;
    read_layout(header, data);
    read_geometry(header, data, options);
    read_encoding(header, data);
    read_data_location(header, data);
    return io::load_voxels(data, options);
}

}  // namespace isokit
