// NRRD reader, after the NRRD0005 format definition (teem.sourceforge.net/nrrd/format.html):
// a magic line, "field: description" lines and "key:=value" pairs, then a blank line and the data
// (attached), or a `data file` field naming where the data is (detached).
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
    static const std::set<std::string> fields{
        "dimension", "type", "sizes", "spacings", "spacedirections", "spaceorigin", "space", "spacedimension",
        "endian", "encoding", "datafile", "byteskip", "lineskip", "content", "kinds", "centers", "centerings",
        "labels", "units", "spaceunits", "axismins", "axismaxs", "thicknesses", "measurementframe",
        "sampleunits", "oldmin", "oldmax", "min", "max", "number", "blocksize"};
    return fields;
}

std::string without_spaces(std::string_view s) {
    std::string out;
    for (char c : s)
        if (c != ' ' && c != '\t') out += c;
    return out;
}

// Spaces named by the format, with their dimension.
int space_dimension_of(const std::string& name, const std::string& context) {
    static const std::map<std::string, int> spaces{
        {"right-anterior-superior", 3}, {"ras", 3}, {"left-anterior-superior", 3}, {"las", 3},
        {"left-posterior-superior", 3}, {"lps", 3}, {"scanner-xyz", 3}, {"3d-right-handed", 3},
        {"3d-left-handed", 3}, {"right-anterior-superior-time", 4}, {"rast", 4},
        {"left-anterior-superior-time", 4}, {"last", 4}, {"left-posterior-superior-time", 4}, {"lpst", 4},
        {"scanner-xyz-time", 4}, {"3d-right-handed-time", 4}, {"3d-left-handed-time", 4}};
    const auto it = spaces.find(io::lower(name));
    if (it == spaces.end()) throw Error(context + ": unknown space '" + name + "'");
    return it->second;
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

}  // namespace

Volume read_nrrd(const std::string& path, const ReadOptions& options) {
    io::InputFile file(path);
    bool first = true;
    const io::HeaderLines header = io::read_header_lines(file, [&](std::string_view line) {
        if (first) {
            first = false;
            if (line.substr(0, 4) != "NRRD")
                throw Error(path + ": not a NRRD file (the first line must be the magic NRRD0001..NRRD0005)");
            return false;
        }
        return line.empty();
    }, "the blank line that ends it");
    if (header.lines.empty()) throw Error(path + ": not a NRRD file: it is empty");  // found by fuzz_nrrd
    const std::string& magic = header.lines.at(0);
    if (magic.size() != 8 || magic.substr(0, 7) != "NRRD000" || magic[7] < '1' || magic[7] > '9')
        throw Error(path + ": not a NRRD file: bad magic '" + magic.substr(0, 20) + "'");
    if (magic[7] > '5') throw Error(path + ": NRRD version " + magic + " is newer than NRRD0005, which isokit reads");

    // Collect the fields first: their meaning depends on each other (dimension, space).
    std::map<std::string, Field> fields;
    std::map<std::string, std::string> keys;
    for (std::size_t n = 1; n < header.lines.size(); ++n) {
        const std::string& line = header.lines[n];
        if (line.empty() || line[0] == '#') continue;
        const std::size_t field_sep = line.find(": ");
        const std::size_t key_sep = line.find(":=");
        if (key_sep != std::string::npos && (field_sep == std::string::npos || key_sep < field_sep)) {
            keys[line.substr(0, key_sep)] = line.substr(key_sep + 2);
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
        if (fields.count(id)) throw Error(field_context(path, name) + ": given twice");
        // The lines after "data file: LIST" name files, they are not fields.
        if (id == "datafile" && value.rfind("LIST", 0) == 0)
            throw Error(field_context(path, name) + ": data split over several files (LIST) is not supported; "
                        "join the files into one");
        fields[id] = {name, value};
    }
    auto has = [&](const char* id) { return fields.count(id) > 0; };
    auto context = [&](const char* id) { return field_context(path, has(id) ? fields.at(id).name : id); };
    auto require = [&](const char* id, const char* name) -> const std::string& {
        if (!has(id)) throw Error(field_context(path, name) + ": missing (a NRRD header needs it)");
        return fields.at(id).value;
    };

    // dimension, sizes, type
    const std::uint64_t dimension = io::parse_count(require("dimension", "dimension"), context("dimension"));
    if (dimension != 2 && dimension != 3)
        throw Error(context("dimension") + ": " + std::to_string(dimension) +
                    " is not supported (isokit reads 3-D scalar volumes; 2-D reads as one slice)");
    const int dim = static_cast<int>(dimension);
    const auto sizes = io::parse_counts(require("sizes", "sizes"), dim, context("sizes"));
    io::VoxelData data;
    data.header = path;
    for (int a = 0; a < 3; ++a) data.dims[a] = a < dim ? sizes[a] : 1;
    for (int a = 0; a < dim; ++a)
        if (sizes[a] == 0) throw Error(context("sizes") + ": size of axis " + std::to_string(a) + " is 0");
    data.type = io::parse_nrrd_type(require("type", "type"), context("type"));

    if (has("kinds")) {
        const auto kinds = io::split_words(fields.at("kinds").value);
        if (static_cast<int>(kinds.size()) != dim)
            throw Error(context("kinds") + ": expected " + std::to_string(dim) + " values, found " +
                        std::to_string(kinds.size()));
        for (int a = 0; a < dim; ++a) {
            const std::string k = io::lower(kinds[a]);
            if (k != "domain" && k != "space" && k != "???" && k != "none")
                throw Error(context("kinds") + ": axis " + std::to_string(a) + " has kind '" + std::string(kinds[a]) +
                            "'; isokit reads scalar volumes whose axes are all spatial (domain or space)");
        }
    }

    // encoding and endian
    const std::string encoding = io::lower(require("encoding", "encoding"));
    if (encoding == "raw") {
        data.encoding = io::Encoding::raw;
    } else if (encoding == "gzip" || encoding == "gz") {
        data.encoding = io::Encoding::gzip;
    } else if (encoding == "ascii" || encoding == "text" || encoding == "txt") {
        data.encoding = io::Encoding::ascii;
    } else if (encoding == "hex") {
        data.encoding = io::Encoding::hex;
    } else if (encoding == "bzip2" || encoding == "bz2") {
        throw Error(context("encoding") + ": encoding '" + encoding + "' is not supported (raw, gzip, ascii or hex); "
                    "unu save -e gzip converts it");
    } else {
        throw Error(context("encoding") + ": unknown encoding '" + encoding + "'");
    }
    if (has("endian")) {
        const std::string endian = io::lower(fields.at("endian").value);
        if (endian == "little") data.endian = Endian::little;
        else if (endian == "big") data.endian = Endian::big;
        else throw Error(context("endian") + ": '" + endian + "' is not little or big");
    } else if (type_size(data.type) > 1 && data.encoding != io::Encoding::ascii) {  // text has no byte order
        throw Error(field_context(path, "endian") + ": missing (required for " +
                    std::string(io::nrrd_type_name(data.type)) + " voxels)");
    }

    // geometry: spacings, or space + space directions + space origin
    int space_dim = 0;
    if (has("space")) space_dim = space_dimension_of(fields.at("space").value, context("space"));
    if (has("spacedimension")) {
        const auto sd = io::parse_count(fields.at("spacedimension").value, context("spacedimension"));
        if (space_dim != 0 && static_cast<int>(sd) != space_dim)
            throw Error(context("spacedimension") + ": " + std::to_string(sd) + " contradicts field 'space'");
        if (sd < 1 || sd > 4) throw Error(context("spacedimension") + ": " + std::to_string(sd) + " is not supported");
        space_dim = static_cast<int>(sd);
    }
    if (space_dim == 4 || (space_dim != 0 && space_dim < dim))
        throw Error(field_context(path, has("space") ? fields.at("space").name : "space dimension") + ": a " +
                    std::to_string(space_dim) + "-D space is not supported for a " + std::to_string(dim) +
                    "-D volume (isokit reads 3-D spatial volumes)");
    if (has("spacings") && has("spacedirections"))
        throw Error(context("spacings") + ": given together with 'space directions'; NRRD allows only one");
    if (has("spacings")) {
        const auto words = io::split_words(fields.at("spacings").value);
        const auto spacings = io::parse_reals(fields.at("spacings").value, dim, context("spacings"));
        for (int a = 0; a < dim; ++a) {
            if (!std::isfinite(spacings[a]) || spacings[a] <= 0)
                throw Error(context("spacings") + ": spacing of axis " + std::to_string(a) + " is " +
                            std::string(words[a]) + "; it must be finite and greater than 0");
            data.spacing[a] = spacings[a];
        }
    }
    if (has("spacedirections")) {
        if (space_dim == 0)
            throw Error(context("spacedirections") + ": given without 'space' or 'space dimension'");
        const auto words = split_vectors(fields.at("spacedirections").value);
        if (static_cast<int>(words.size()) != dim)
            throw Error(context("spacedirections") + ": expected " + std::to_string(dim) + " vectors, found " +
                        std::to_string(words.size()));
        std::array<Vec3, 3> axes{Vec3{0, 0, 0}, Vec3{0, 0, 0}, Vec3{0, 0, 0}};
        for (int a = 0; a < dim; ++a) {
            if (io::lower(words[a]) == "none")
                throw Error(context("spacedirections") + ": axis " + std::to_string(a) +
                            " is 'none' (not spatial); isokit reads volumes whose axes are all spatial");
            const auto v = parse_vector(words[a], space_dim, context("spacedirections"));
            for (int c = 0; c < space_dim; ++c) axes[a][c] = v[c];
        }
        // A 2-D image in 2-D or 3-D space: complete the frame with the normal of its plane.
        if (dim == 2) {
            const Vec3& u = axes[0];
            const Vec3& v = axes[1];
            axes[2] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
            const double n = std::sqrt(axes[2][0] * axes[2][0] + axes[2][1] * axes[2][1] + axes[2][2] * axes[2][2]);
            if (n > 0)
                for (double& c : axes[2]) c /= n;
        }
        const io::AxisFrame frame = io::analyse_axes(axes);
        if (!frame.orthogonal) {
            if (frame.skewed_a == frame.skewed_b)
                throw Error(context("spacedirections") + ": axis " + std::to_string(frame.skewed_a) +
                            " has a zero-length direction");
            throw Error(context("spacedirections") + ": axes " + std::to_string(frame.skewed_a) + " and " +
                        std::to_string(frame.skewed_b) +
                        " are not at right angles; isokit cannot represent a sheared grid");
        }
        for (int a = 0; a < dim; ++a) data.spacing[a] = frame.lengths[a];
        if (!frame.axis_aligned) {
            std::ostringstream note;
            note << path << ": space directions are not axis-aligned; read on the index grid with spacing "
                 << data.spacing[0] << " " << data.spacing[1] << " " << data.spacing[2]
                 << " (the lengths of the directions); the orientation is dropped";
            io::add_note(options, note.str());
        }
    }
    if (has("spaceorigin")) {
        if (space_dim == 0) throw Error(context("spaceorigin") + ": given without 'space' or 'space dimension'");
        const auto v = parse_vector(fields.at("spaceorigin").value, space_dim, context("spaceorigin"));
        for (int c = 0; c < space_dim; ++c) data.origin[c] = v[c];
    } else if (has("axismins") && space_dim == 0) {
        const auto words = io::split_words(fields.at("axismins").value);
        const auto mins = io::parse_reals(fields.at("axismins").value, dim, context("axismins"));
        bool finite = true;
        for (double m : mins) finite = finite && std::isfinite(m);
        if (finite)  // "nan" marks an axis without a position: then no origin is known
            for (int a = 0; a < dim; ++a) data.origin[a] = mins[a];
    }

    // where the data is
    std::int64_t byte_skip = 0;
    std::uint64_t line_skip = 0;
    if (has("byteskip")) {
        byte_skip = io::parse_integer(fields.at("byteskip").value, context("byteskip"));
        if (byte_skip < -1) throw Error(context("byteskip") + ": " + std::to_string(byte_skip) + " is not >= -1");
        if (byte_skip == -1 && data.encoding != io::Encoding::raw)
            throw Error(context("byteskip") + ": -1 (data at the end of the file) needs raw encoding");
    }
    if (has("lineskip")) {
        line_skip = io::parse_count(fields.at("lineskip").value, context("lineskip"));
        if (line_skip > 0 && data.encoding == io::Encoding::gzip)
            throw Error(context("lineskip") + ": line skip with " + encoding + " encoding is not supported");
    }
    std::uint64_t start = header.data_offset;
    if (has("datafile")) {
        const std::string& value = fields.at("datafile").value;
        const auto words = io::split_words(value);
        if (words.empty()) throw Error(context("datafile") + ": empty file name");
        if (words[0] == "LIST" || (words.size() >= 4 && words[0].find('%') != std::string_view::npos))
            throw Error(context("datafile") + ": data split over several files (LIST or a format string) is not "
                        "supported; join the files into one");
        data.file = io::data_file_path(path, value);
        start = 0;
    } else {
        if (header.reached_end)
            throw Error(path + ": the header ends without the blank line that starts attached data, and no "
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
                throw Error(context("lineskip") + ": the data file '" + data.file + "' has only " +
                            std::to_string(lines) + " lines, " + std::to_string(line_skip) + " to skip");
            for (std::size_t i = 0; i < got && lines < line_skip; ++i, ++position)
                if (buffer[i] == '\n') ++lines;
        }
        start = position;
    }
    if (byte_skip == -1) {
        data.from_end = true;
    } else if (data.encoding != io::Encoding::gzip) {
        data.offset = start + static_cast<std::uint64_t>(byte_skip);
    } else {
        data.offset = start;  // for compressed data the skip counts inflated bytes
        data.inflated_skip = static_cast<std::uint64_t>(byte_skip);
    }

    Volume volume = io::load_voxels(data, options);
    // isokit's own key/value pairs: the value map of a volume that came from NIfTI.
    for (const auto& [key, value] : keys) {
        if (key != "isokit_value_scale" && key != "isokit_value_offset") continue;
        const std::string ctx = path + ": key '" + key + "'";
        const double x = io::parse_real(io::trim(value), ctx);
        if (!std::isfinite(x)) throw Error(ctx + ": value is not finite");
        (key == "isokit_value_scale" ? volume.scale : volume.offset) = x;
    }
    return volume;
}

}  // namespace isokit
