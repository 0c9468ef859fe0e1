// MetaImage reader (ITK's MetaIO text header: "Key = Value" lines, ElementDataFile last). The
// data follows the header (LOCAL) or sits in a file relative to the header's folder.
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
    static const std::map<std::string, VoxelType> types{
        {"MET_UCHAR", VoxelType::u8},   {"MET_CHAR", VoxelType::i8},    {"MET_USHORT", VoxelType::u16},
        {"MET_SHORT", VoxelType::i16},  {"MET_UINT", VoxelType::u32},   {"MET_INT", VoxelType::i32},
        {"MET_ULONG", VoxelType::u32},  {"MET_LONG", VoxelType::i32},   {"MET_FLOAT", VoxelType::f32},
        {"MET_DOUBLE", VoxelType::f64}};
    std::string name = spelling;
    for (char& c : name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    // A one-channel *_ARRAY element is the same scalar.
    const std::string base = name.size() > 6 && name.substr(name.size() - 6) == "_ARRAY" ? name.substr(0, name.size() - 6) : name;
    const auto it = types.find(base);
    if (it != types.end()) return it->second;
    if (base == "MET_LONG_LONG" || base == "MET_ULONG_LONG")
        throw Error(context + ": '" + spelling + "' (64-bit integers) is not supported: isokit volumes hold at most "
                    "32-bit integers; convert the volume to MET_INT or MET_DOUBLE");
    throw Error(context + ": unsupported element type '" + spelling +
                "' (expected MET_UCHAR, MET_CHAR, MET_USHORT, MET_SHORT, MET_UINT, MET_INT, MET_FLOAT or MET_DOUBLE)");
}

}  // namespace

Volume read_metaimage(const std::string& path, const ReadOptions& options) {
    io::InputFile file(path);
    std::size_t line_number = 0;
    const io::HeaderLines header = io::read_header_lines(file, [&](std::string_view line) {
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
    }, "the ElementDataFile line, which must come last");

    std::map<std::string, Entry> entries;  // by lower-case key
    for (const std::string& line : header.lines) {
        const std::size_t eq = line.find('=');
        if (eq == std::string::npos) continue;
        const std::string key(io::trim(std::string_view(line).substr(0, eq)));
        const std::string id = io::lower(key);
        if (entries.count(id)) throw Error(io::field_context(path, key) + ": given twice");
        entries[id] = {key, std::string(io::trim(std::string_view(line).substr(eq + 1)))};
    }
    auto has = [&](const char* id) { return entries.count(id) > 0; };
    auto context = [&](const char* id) { return io::field_context(path, has(id) ? entries.at(id).key : id); };
    auto require = [&](const char* id, const char* name) -> const std::string& {
        if (!has(id)) throw Error(io::field_context(path, name) + ": missing (a MetaImage header needs it)");
        return entries.at(id).value;
    };

    if (has("objecttype") && io::lower(entries.at("objecttype").value) != "image")
        throw Error(context("objecttype") + ": '" + entries.at("objecttype").value + "' is not an Image");
    const std::uint64_t ndims = io::parse_count(require("ndims", "NDims"), context("ndims"));
    if (ndims != 2 && ndims != 3)
        throw Error(context("ndims") + ": " + std::to_string(ndims) +
                    " is not supported (isokit reads 3-D volumes; 2-D reads as one slice)");
    const int n = static_cast<int>(ndims);

    io::VoxelData data;
    data.header = path;
    const auto sizes = io::parse_counts(require("dimsize", "DimSize"), n, context("dimsize"));
    for (int a = 0; a < 3; ++a) data.dims[a] = a < n ? sizes[a] : 1;
    for (int a = 0; a < n; ++a)
        if (sizes[a] == 0) throw Error(context("dimsize") + ": size of axis " + std::to_string(a) + " is 0");
    data.type = metaimage_type(require("elementtype", "ElementType"), context("elementtype"));
    if (has("elementnumberofchannels") &&
        io::parse_count(entries.at("elementnumberofchannels").value, context("elementnumberofchannels")) != 1)
        throw Error(context("elementnumberofchannels") + ": " + entries.at("elementnumberofchannels").value +
                    " channels; isokit reads scalar volumes (1 channel)");

    const char* spacing_key = has("elementspacing") ? "elementspacing" : has("elementsize") ? "elementsize" : nullptr;
    if (spacing_key) {
        const auto words = io::split_words(entries.at(spacing_key).value);
        const auto spacing = io::parse_reals(entries.at(spacing_key).value, n, context(spacing_key));
        for (int a = 0; a < n; ++a) {
            if (!std::isfinite(spacing[a]) || spacing[a] <= 0)
                throw Error(context(spacing_key) + ": spacing of axis " + std::to_string(a) + " is " +
                            std::string(words[a]) + "; it must be finite and greater than 0");
            data.spacing[a] = spacing[a];
        }
    }
    for (const char* key : {"offset", "position", "origin"}) {
        if (!has(key)) continue;
        const auto origin = io::parse_reals(entries.at(key).value, n, context(key));
        for (int a = 0; a < n; ++a) {
            if (!std::isfinite(origin[a])) throw Error(context(key) + ": value " + std::to_string(a) + " is not finite");
            data.origin[a] = origin[a];
        }
        break;
    }
    for (const char* key : {"transformmatrix", "rotation", "orientation"}) {
        if (!has(key)) continue;
        const auto m = io::parse_reals(entries.at(key).value, static_cast<std::size_t>(n * n), context(key));
        std::array<Vec3, 3> axes{Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
        for (int a = 0; a < n; ++a)
            for (int w = 0; w < n; ++w) axes[a][w] = m[static_cast<std::size_t>(a * n + w)];
        if (!io::analyse_axes(axes).axis_aligned)
            io::add_note(options, path + ": " + entries.at(key).key +
                                      " is not the identity; read on the index grid, the orientation is dropped");
        break;
    }

    if (has("binarydata") && !io::parse_bool(entries.at("binarydata").value, context("binarydata")))
        throw Error(context("binarydata") + ": ASCII data (BinaryData = False) is not supported");
    for (const char* key : {"binarydatabyteordermsb", "elementbyteordermsb"})
        if (has(key)) data.endian = io::parse_bool(entries.at(key).value, context(key)) ? Endian::big : Endian::little;
    const bool compressed = has("compresseddata") && io::parse_bool(entries.at("compresseddata").value, context("compresseddata"));
    data.encoding = compressed ? io::Encoding::gzip : io::Encoding::raw;

    const std::string& data_file = require("elementdatafile", "ElementDataFile");
    const auto words = io::split_words(data_file);
    if (words.empty()) throw Error(context("elementdatafile") + ": empty file name");
    std::uint64_t start = 0;
    if (io::lower(data_file) == "local") {
        data.file = path;
        start = header.data_offset;
    } else if (words[0] == "LIST" || (words.size() >= 3 && words[0].find('%') != std::string_view::npos)) {
        throw Error(context("elementdatafile") + ": data split over several files (LIST or a pattern) is not "
                    "supported; join the files into one");
    } else {
        data.file = io::data_file_path(path, data_file);
    }
    if (has("headersize")) {
        const std::int64_t skip = io::parse_integer(entries.at("headersize").value, context("headersize"));
        if (skip < -1) throw Error(context("headersize") + ": " + std::to_string(skip) + " is not >= -1");
        if (skip == -1 && compressed) throw Error(context("headersize") + ": -1 (data at the end) needs uncompressed data");
        if (skip == -1) data.from_end = true;
        else start += static_cast<std::uint64_t>(skip);
    }
    data.offset = start;
    if (compressed && has("compresseddatasize")) {
        const std::uint64_t csize = io::parse_count(entries.at("compresseddatasize").value, context("compresseddatasize"));
        io::InputFile df(data.file, path + ": data file '" + data.file + "'");
        const std::uint64_t available = df.size() > start ? df.size() - start : 0;
        if (csize > available)
            throw Error(context("compresseddatasize") + ": data is short: " + std::to_string(csize) +
                        " compressed bytes promised, the file holds " + std::to_string(available) + " after the header");
    }
    return io::load_voxels(data, options);
}

}  // namespace isokit
