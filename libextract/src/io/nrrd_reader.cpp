// NRRD reader, after the NRRD0005 format definition (teem.sourceforge.net/nrrd/format.html):
// a magic line, "field: description" lines and "key:=value" pairs, then a blank line and the data
// (attached), or a `data file` field naming where the data is (detached).
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "axis_frame.hpp"
#include "data_file_path.hpp"
#include "header_lines.hpp"
#include "input_file.hpp"
#include "isokit/error.hpp"
#include "isokit/io/read_volume.hpp"
#include "nrrd_type.hpp"
#include "text_fields.hpp"
#include "voxel_data.hpp"

namespace isokit {

namespace {

using io::field_context;

// Field names without their spaces, so that "data file" and "datafile" are one field.
const std::set<std::string>& known_fields() {
    static const std::set<std::string> fields{"dimension",
                                              "type",
                                              "sizes",
                                              "spacings",
                                              "spacedirections",
                                              "spaceorigin",
                                              "space",
                                              "spacedimension",
                                              "endian",
                                              "encoding",
                                              "datafile",
                                              "byteskip",
                                              "lineskip",
                                              "content",
                                              "kinds",
                                              "centers",
                                              "centerings",
                                              "labels",
                                              "units",
                                              "spaceunits",
                                              "axismins",
                                              "axismaxs",
                                              "thicknesses",
                                              "measurementframe",
                                              "sampleunits",
                                              "oldmin",
                                              "oldmax",
                                              "min",
                                              "max",
                                              "number",
                                              "blocksize"};
    return fields;
}

std::string without_spaces(std::string_view s) {
    std::string out;
    for (char c : s)
        if (c != ' ' && c != '\t') out += c;
    return out;
}

// "(1,0,0)" -> {1, 0, 0}, exactly `n` components.
std::vector<double> parse_vector(std::string_view word, int n, const std::string& context) {
    if (word.size() < 2 || word.front() != '(' || word.back() != ')')
        throw Error(context + ": '" + std::string(word) + "' is not a vector like (1,0,0)");
    std::vector<double> v;
    std::string_view inner = word.substr(1, word.size() - 2);
    std::size_t start = 0;
    for (;;) {
        const std::size_t comma = inner.find(',', start);
        v.push_back(io::parse_real(io::trim(inner.substr(start, comma - start)), context));
        if (comma == std::string_view::npos) break;
        start = comma + 1;
    }
    if (static_cast<int>(v.size()) != n)
        throw Error(context + ": vector '" + std::string(word) + "' has " + std::to_string(v.size()) +
                    " components, the space has " + std::to_string(n));
    for (double c : v)
        if (!std::isfinite(c)) throw Error(context + ": vector '" + std::string(word) + "' is not finite");
    return v;
}

// Vectors may contain spaces inside the parentheses: split at ") (" boundaries, keep "none".
std::vector<std::string> split_vectors(std::string_view text) {
    std::vector<std::string> words;
    std::string current;
    int depth = 0;
    for (char c : text) {
        if (c == '(') ++depth;
        if (c == ')') --depth;
        const bool space = c == ' ' || c == '\t';
        if (space && depth == 0) {
            if (!current.empty()) words.push_back(current);
            current.clear();
        } else if (!space) {
            current += c;
        }
    }
    if (!current.empty()) words.push_back(current);
    return words;
}

struct Field {
    std::string name;  // as written, for messages
    std::string value;
};

// The header as fields by name (without spaces) and key/value pairs, and where attached data start.
struct NrrdHeader {
    std::string path;
    std::map<std::string, Field> fields;
    std::map<std::string, std::string> keys;
    std::uint64_t data_offset = 0;
    bool reached_end = false;
    int dim = 0;  // `dimension`, once read

    bool has(const char* id) const { return fields.count(id) > 0; }
    const std::string& value(const char* id) const { return fields.at(id).value; }
    std::string context(const char* id) const { return field_context(path, has(id) ? fields.at(id).name : id); }
    const std::string& require(const char* id, const char* name) const {
        if (!has(id)) throw Error(field_context(path, name) + ": missing (a NRRD header needs it)");
        return value(id);
    }
};

// Step 1: the magic line, then every field and key/value pair, each checked against the format.
NrrdHeader read_header(io::InputFile& file, const std::string& path) {
    bool first = true;
    const io::HeaderLines header = io::read_header_lines(
        file,
        [&](std::string_view line) {
            if (first) {
                first = false;
                if (line.substr(0, 4) != "NRRD")
                    throw Error(path + ": not a NRRD file (the first line must be the magic NRRD0001..NRRD0005)");
                return false;
            }
            return line.empty();
        },
        "the blank line that ends it");
    if (header.lines.empty()) throw Error(path + ": not a NRRD file: it is empty");  // found by fuzz_nrrd
    const std::string& magic = header.lines.at(0);
    if (magic.size() != 8 || magic.substr(0, 7) != "NRRD000" || magic[7] < '1' || magic[7] > '9')
        throw Error(path + ": not a NRRD file: bad magic '" + magic.substr(0, 20) + "'");
    if (magic[7] > '5') throw Error(path + ": NRRD version " + magic + " is newer than NRRD0005, which isokit reads");

    // Collect the fields first: their meaning depends on each other (dimension, space).
    NrrdHeader h;
    h.path = path;
    h.data_offset = header.data_offset;
    h.reached_end = header.reached_end;
    for (std::size_t n = 1; n < header.lines.size(); ++n) {
        const std::string& line = header.lines[n];
        if (line.empty() || line[0] == '#') continue;
        const std::size_t field_sep = line.find(": ");
        const std::size_t key_sep = line.find(":=");
        if (key_sep != std::string::npos && (field_sep == std::string::npos || key_sep < field_sep)) {
            h.keys[line.substr(0, key_sep)] = line.substr(key_sep + 2);
            continue;
        }
        std::string name, value;
        if (field_sep != std::string::npos) {
            name = line.substr(0, field_sep);
            value = std::string(io::trim(std::string_view(line).substr(field_sep + 2)));
        } else if (!line.empty() && line.back() == ':') {
            name = line.substr(0, line.size() - 1);  // a field with an empty description
        } else {
            throw Error(path + ": header line " + std::to_string(n + 1) + " '" + line.substr(0, 60) +
                        "' is not 'field: value' (unknown field or missing ': ')");
        }
        const std::string id = without_spaces(name);
        if (!known_fields().count(id))
            throw Error(field_context(path, name) + ": unknown field (not in the NRRD format definition)");
        if (h.fields.count(id)) throw Error(field_context(path, name) + ": given twice");
        // The lines after "data file: LIST" name files, they are not fields.
        if (id == "datafile" && value.rfind("LIST", 0) == 0)
            throw Error(field_context(path, name) +
                        ": data split over several files (LIST) is not supported; "
                        "join the files into one");
        h.fields[id] = {name, value};
    }
    return h;
}

// Step 2: dimension, sizes, type and kinds.
void read_layout(NrrdHeader& h, io::VoxelData& data) {
    h.dim = io::parse_dimension(h.require("dimension", "dimension"), h.context("dimension"));
    io::parse_sizes(h.require("sizes", "sizes"), h.dim, h.context("sizes"), data.dims);
    const int dim = h.dim;
    data.type = io::parse_nrrd_type(h.require("type", "type"), h.context("type"));

    if (h.has("kinds")) {
        const auto kinds = io::split_words(h.value("kinds"));
        if (static_cast<int>(kinds.size()) != dim)
            throw Error(h.context("kinds") + ": expected " + std::to_string(dim) + " values, found " +
                        std::to_string(kinds.size()));
        for (int a = 0; a < dim; ++a) {
            const std::string k = io::lower(kinds[a]);
            if (k != "domain" && k != "space" && k != "???" && k != "none")
                throw Error(h.context("kinds") + ": axis " + std::to_string(a) + " has kind '" + std::string(kinds[a]) +
                            "'; isokit reads scalar volumes whose axes are all spatial (domain or space)");
        }
    }
}

// Step 3: encoding and byte order.
void read_encoding(const NrrdHeader& h, io::VoxelData& data) {
    const std::string encoding = io::lower(h.require("encoding", "encoding"));
    if (encoding == "raw") {
        data.encoding = io::Encoding::raw;
    } else if (encoding == "gzip" || encoding == "gz") {
        data.encoding = io::Encoding::gzip;
    } else if (encoding == "ascii" || encoding == "text" || encoding == "txt") {
        data.encoding = io::Encoding::ascii;
    } else if (encoding == "hex") {
        data.encoding = io::Encoding::hex;
    } else if (encoding == "bzip2" || encoding == "bz2") {
        throw Error(h.context("encoding") + ": encoding '" + encoding +
                    "' is not supported (raw, gzip, ascii or hex); "
                    "unu save -e gzip converts it");
    } else {
        throw Error(h.context("encoding") + ": unknown encoding '" + encoding + "'");
    }
    if (h.has("endian")) {
        const std::string endian = io::lower(h.value("endian"));
        if (endian == "little") data.endian = Endian::little;
        else if (endian == "big") data.endian = Endian::big;
        else throw Error(h.context("endian") + ": '" + endian + "' is not little or big");
    } else if (type_size(data.type) > 1 && data.encoding != io::Encoding::ascii) {  // text has no byte order
        throw Error(field_context(h.path, "endian") + ": missing (required for " +
                    std::string(io::nrrd_type_name(data.type)) + " voxels)");
    }
}

// A space as NRRD names it: its dimension, the label Volume::space gets, and whether isokit
// mirrors x to give a right-handed frame (LAS is RAS with x mirrored).
struct SpaceInfo {
    int dimension = 0;
    std::string label;
    bool mirror_x = false;
};

SpaceInfo space_of(const std::string& name, const std::string& context) {
    static const std::map<std::string, SpaceInfo> spaces{{"right-anterior-superior", {3, "RAS"}},
                                                         {"ras", {3, "RAS"}},
                                                         {"left-anterior-superior", {3, "RAS", true}},
                                                         {"las", {3, "RAS", true}},
                                                         {"left-posterior-superior", {3, "LPS"}},
                                                         {"lps", {3, "LPS"}},
                                                         {"scanner-xyz", {3, "scanner-xyz"}},
                                                         {"3d-right-handed", {3, "3D-right-handed"}},
                                                         {"3d-left-handed", {3, "3D-left-handed"}},
                                                         {"right-anterior-superior-time", {4, ""}},
                                                         {"rast", {4, ""}},
                                                         {"left-anterior-superior-time", {4, ""}},
                                                         {"last", {4, ""}},
                                                         {"left-posterior-superior-time", {4, ""}},
                                                         {"lpst", {4, ""}},
                                                         {"scanner-xyz-time", {4, ""}},
                                                         {"3d-right-handed-time", {4, ""}},
                                                         {"3d-left-handed-time", {4, ""}}};
    const auto it = spaces.find(io::lower(name));
    if (it == spaces.end()) throw Error(context + ": unknown space '" + name + "'");
    return it->second;
}

// `space units: "mm" "mm" "mm"`: the one unit of every axis, spelled as isokit names units.
std::string space_unit(const NrrdHeader& h, int space_dim, const ReadOptions& options) {
    std::vector<std::string> units;
    const std::string& text = h.value("spaceunits");
    for (std::size_t at = 0; at < text.size();) {
        const std::size_t open = text.find('"', at);
        if (open == std::string::npos) break;
        const std::size_t close = text.find('"', open + 1);
        if (close == std::string::npos) throw Error(h.context("spaceunits") + ": unterminated quote");
        units.push_back(io::lower(text.substr(open + 1, close - open - 1)));
        at = close + 1;
    }
    if (static_cast<int>(units.size()) != space_dim)
        throw Error(h.context("spaceunits") + ": expected " + std::to_string(space_dim) + " quoted units, found " +
                    std::to_string(units.size()));
    for (const std::string& u : units)
        if (u != units[0]) {
            io::add_note(options, h.path + ": the space units differ between axes; the unit is left unknown");
            return "";
        }
    static const std::map<std::string, std::string> names{
        {"millimeter", "mm"}, {"millimeters", "mm"}, {"millimetre", "mm"}, {"meter", "m"},    {"meters", "m"},
        {"metre", "m"},       {"centimeter", "cm"},  {"micron", "um"},     {"microns", "um"}, {"micrometer", "um"}};
    const auto it = names.find(units[0]);
    return it != names.end() ? it->second : units[0];
}

// `axis mins` (and `axis maxs`) place the samples of a volume without a space, as teem does:
// a cell-centred axis (the default, teem's nrrdDefaultCenter) has its first sample half a step
// past the min, a node-centred one on it; without `spacings` the step is (max - min) / n for
// cells and / (n - 1) for nodes.
void read_axis_positions(const NrrdHeader& h, io::VoxelData& data) {
    const int dim = h.dim;
    const auto mins = io::parse_reals(h.value("axismins"), dim, h.context("axismins"));
    for (double m : mins)
        if (!std::isfinite(m)) return;  // "nan" marks an axis without a position: then no origin is known
    std::array<bool, 3> cell{true, true, true};
    const char* centers = h.has("centers") ? "centers" : h.has("centerings") ? "centerings" : nullptr;
    if (centers) {
        const auto words = io::split_words(h.value(centers));
        if (static_cast<int>(words.size()) != dim)
            throw Error(h.context(centers) + ": expected " + std::to_string(dim) + " values, found " +
                        std::to_string(words.size()));
        for (int a = 0; a < dim; ++a) {
            const std::string c = io::lower(words[a]);
            if (c != "cell" && c != "node" && c != "???" && c != "none")
                throw Error(h.context(centers) + ": axis " + std::to_string(a) + " has centering '" +
                            std::string(words[a]) + "' (expected cell or node)");
            cell[a] = c != "node";
        }
    }
    if (h.has("axismaxs") && !h.has("spacings")) {
        const auto maxs = io::parse_reals(h.value("axismaxs"), dim, h.context("axismaxs"));
        for (int a = 0; a < dim; ++a) {
            const double cells = static_cast<double>(data.dims[a]) - (cell[a] ? 0 : 1);
            if (!std::isfinite(maxs[a]) || cells < 1) continue;
            const double step = (maxs[a] - mins[a]) / cells;
            if (!(step > 0))
                throw Error(h.context("axismaxs") + ": axis " + std::to_string(a) + " ends at or before its min");
            data.spacing[a] = step;
        }
    }
    for (int a = 0; a < dim; ++a) data.origin[a] = mins[a] + (cell[a] ? 0.5 * data.spacing[a] : 0.0);
}

// Step 4: geometry. `spacings` (and `axis mins`) without a space, or a space with `space
// directions` and `space origin`; both end as spacing, directions and origin (see AxisFrame).
void read_geometry(const NrrdHeader& h, io::VoxelData& data, const ReadOptions& options) {
    const int dim = h.dim;
    SpaceInfo space;
    if (h.has("space")) space = space_of(h.value("space"), h.context("space"));
    int space_dim = space.dimension;
    if (h.has("spacedimension")) {
        const auto sd = io::parse_count(h.value("spacedimension"), h.context("spacedimension"));
        if (space_dim != 0 && static_cast<int>(sd) != space_dim)
            throw Error(h.context("spacedimension") + ": " + std::to_string(sd) + " contradicts field 'space'");
        if (sd < 1 || sd > 4)
            throw Error(h.context("spacedimension") + ": " + std::to_string(sd) + " is not supported");
        space_dim = static_cast<int>(sd);
    }
    if (space_dim == 4 || (space_dim != 0 && space_dim < dim))
        throw Error(field_context(h.path, h.has("space") ? h.fields.at("space").name : "space dimension") + ": a " +
                    std::to_string(space_dim) + "-D space is not supported for a " + std::to_string(dim) +
                    "-D volume (isokit reads 3-D spatial volumes)");
    if (h.has("spacings") && h.has("spacedirections"))
        throw Error(h.context("spacings") + ": given together with 'space directions'; NRRD allows only one");
    if (h.has("spacings")) {
        const auto words = io::split_words(h.value("spacings"));
        const auto spacings = io::parse_reals(h.value("spacings"), dim, h.context("spacings"));
        for (int a = 0; a < dim; ++a) {
            if (spacings[a] == 0 && data.dims[a] == 1) continue;  // one sample: no step to know (as teem)
            if (!std::isfinite(spacings[a]) || spacings[a] <= 0)
                throw Error(h.context("spacings") + ": spacing of axis " + std::to_string(a) + " is " +
                            std::string(words[a]) + "; it must be finite and greater than 0");
            data.spacing[a] = spacings[a];
        }
    }
    if (h.has("spacedirections")) {
        if (space_dim == 0) throw Error(h.context("spacedirections") + ": given without 'space' or 'space dimension'");
        const auto words = split_vectors(h.value("spacedirections"));
        if (static_cast<int>(words.size()) != dim)
            throw Error(h.context("spacedirections") + ": expected " + std::to_string(dim) + " vectors, found " +
                        std::to_string(words.size()));
        std::array<Vec3, 3> steps{Vec3{0, 0, 0}, Vec3{0, 0, 0}, Vec3{0, 0, 0}};
        for (int a = 0; a < dim; ++a) {
            if (io::lower(words[a]) == "none")
                throw Error(h.context("spacedirections") + ": axis " + std::to_string(a) +
                            " is 'none' (not spatial); isokit reads volumes whose axes are all spatial");
            const auto v = parse_vector(words[a], space_dim, h.context("spacedirections"));
            for (int c = 0; c < space_dim; ++c) steps[a][c] = v[c];
        }
        if (space.mirror_x)
            for (Vec3& s : steps) s[0] = -s[0];
        // A 2-D image (zero third step): axis_frame completes the frame with the normal of its plane.
        const io::AxisFrame frame = io::axis_frame(steps, data.dims, h.context("spacedirections"));
        data.spacing = frame.spacing;
        data.directions = frame.directions;
    }
    if (h.has("spaceorigin")) {
        if (space_dim == 0) throw Error(h.context("spaceorigin") + ": given without 'space' or 'space dimension'");
        const auto v = parse_vector(h.value("spaceorigin"), space_dim, h.context("spaceorigin"));
        for (int c = 0; c < space_dim; ++c) data.origin[c] = v[c];
        if (space.mirror_x) data.origin[0] = -data.origin[0];
    } else if (h.has("axismins") && space_dim == 0) {
        read_axis_positions(h, data);
    }
    if (space_dim != 0) {
        data.space = space.label;
        if (space.mirror_x)
            io::add_note(options, h.path +
                                      ": space left-anterior-superior is read as right-anterior-superior "
                                      "(x mirrored), a right-handed frame");
        if (space.label == "3D-left-handed")
            io::add_note(options, h.path +
                                      ": the space is 3D-left-handed; isokit keeps its coordinates, so "
                                      "right-handed viewers show the mirror image");
    }
    if (h.has("spaceunits") && space_dim != 0) data.unit = space_unit(h, space_dim, options);
}

// Step 5: where the data is: attached or `data file`, `line skip` (lines of the file, before any
// compressed stream, as teem counts them) and `byte skip` (bytes of the file for raw data, of the
// inflated stream for gzip; -1: the data are the last bytes of either).
void read_data_location(const NrrdHeader& h, io::VoxelData& data) {
    const std::string& path = h.path;
    std::int64_t byte_skip = 0;
    std::uint64_t line_skip = 0;
    if (h.has("byteskip")) {
        byte_skip = io::parse_integer(h.value("byteskip"), h.context("byteskip"));
        if (byte_skip < -1) throw Error(h.context("byteskip") + ": " + std::to_string(byte_skip) + " is not >= -1");
        if (byte_skip == -1 && data.encoding != io::Encoding::raw && data.encoding != io::Encoding::gzip)
            throw Error(h.context("byteskip") + ": -1 (data at the end of the file) needs raw or gzip encoding");
    }
    if (h.has("lineskip")) line_skip = io::parse_count(h.value("lineskip"), h.context("lineskip"));
    std::uint64_t start = h.data_offset;
    if (h.has("datafile")) {
        const std::string& value = h.value("datafile");
        const auto words = io::split_words(value);
        if (words.empty()) throw Error(h.context("datafile") + ": empty file name");
        if (words[0] == "LIST" || (words.size() >= 4 && words[0].find('%') != std::string_view::npos))
            throw Error(h.context("datafile") +
                        ": data split over several files (LIST or a format string) is not "
                        "supported; join the files into one");
        data.file = io::data_file_path(path, value);
        start = 0;
    } else {
        if (h.reached_end)
            throw Error(path +
                        ": the header ends without the blank line that starts attached data, and no "
                        "'data file' field names a detached one");
        data.file = path;
    }
    if (line_skip > 0) {
        io::InputFile data_file(data.file, data.file == path ? path : path + ": data file '" + data.file + "'");
        data_file.seek(start);
        std::uint64_t lines = 0, position = start;
        char buffer[1 << 14];
        while (lines < line_skip) {
            const std::size_t got = data_file.read_some(buffer, sizeof buffer);
            if (got == 0)
                throw Error(h.context("lineskip") + ": the data file '" + data.file + "' has only " +
                            std::to_string(lines) + " lines, " + std::to_string(line_skip) + " to skip");
            for (std::size_t i = 0; i < got && lines < line_skip; ++i, ++position)
                if (buffer[i] == '\n') ++lines;
        }
        start = position;
    }
    if (byte_skip == -1) {
        data.from_end = true;
        data.offset = start;  // gzip: the stream starts here; raw: unused
    } else if (data.encoding != io::Encoding::gzip) {
        data.offset = start + static_cast<std::uint64_t>(byte_skip);
    } else {
        data.offset = start;  // for compressed data the skip counts inflated bytes
        data.inflated_skip = static_cast<std::uint64_t>(byte_skip);
    }
}

// Step 6: isokit's own key/value pairs: the value map of a volume that came from NIfTI.
void read_value_map(const NrrdHeader& h, Volume& volume) {
    for (const auto& [key, value] : h.keys) {
        if (key != "isokit_value_scale" && key != "isokit_value_offset") continue;
        const std::string ctx = h.path + ": key '" + key + "'";
        const double x = io::parse_real(io::trim(value), ctx);
        if (!std::isfinite(x)) throw Error(ctx + ": value is not finite");
        (key == "isokit_value_scale" ? volume.scale : volume.offset) = x;
    }
}

}  // namespace

Volume read_nrrd(const std::string& path, const ReadOptions& options) {
    io::InputFile file(path);
    NrrdHeader header = read_header(file, path);
    io::VoxelData data;
    data.header = path;
    read_layout(header, data);
    read_encoding(header, data);
    read_geometry(header, data, options);
    read_data_location(header, data);
    Volume volume = io::load_voxels(data, options);
    read_value_map(header, volume);
    return volume;
}

}  // namespace isokit
