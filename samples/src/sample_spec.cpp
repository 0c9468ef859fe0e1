// Sample specs "sample:NAME[:NXxNYxNZ][:TYPE]" and the factory that builds them.
#include <charconv>
#include <limits>
#include <sstream>
#include <vector>

#include "isokit/error.hpp"
#include "sample_builders.hpp"

namespace isokit {

namespace {

constexpr std::string_view kPrefix = "sample:";

std::vector<std::string_view> split(std::string_view text, char sep) {
    std::vector<std::string_view> parts;
    std::size_t start = 0;
    for (;;) {
        const std::size_t end = text.find(sep, start);
        parts.push_back(text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
        if (end == std::string_view::npos) return parts;
        start = end + 1;
    }
}

bool all_digits(std::string_view s) {
    if (s.empty()) return false;
    for (char c : s)
        if (c < '0' || c > '9') return false;
    return true;
}

Dims parse_size(std::string_view part, const std::string& text) {
    const auto fields = split(part, 'x');
    if (fields.size() != 3) throw Error(text + ": size '" + std::string(part) + "' must be NXxNYxNZ, e.g. 128x128x64");
    Dims dims{0, 0, 0};
    std::size_t product = 1;
    for (std::size_t a = 0; a < 3; ++a) {
        const std::string_view f = fields[a];
        if (!all_digits(f))
            throw Error(text + ": size '" + std::string(part) + "': '" + std::string(f) + "' is not a whole number");
        const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), dims[a]);
        if (ec == std::errc::result_out_of_range || ptr != f.data() + f.size())
            throw Error(text + ": size '" + std::string(part) + "': '" + std::string(f) + "' is too large");
        if (dims[a] == 0) throw Error(text + ": size '" + std::string(part) + "': every dimension must be at least 1");
        if (product > std::numeric_limits<std::size_t>::max() / dims[a])
            throw Error(text + ": size '" + std::string(part) + "': the voxel count overflows");
        product *= dims[a];
    }
    return dims;
}

Dims default_dims(SampleKind kind) {
    switch (kind) {
        case SampleKind::sphere:
            return {128, 128, 128};
        case SampleKind::torus:
            return {256, 256, 128};
        case SampleKind::marschner_lobb:
            return {41, 41, 41};
    }
    return {0, 0, 0};
}

}  // namespace

bool is_sample_spec(std::string_view text) { return text.starts_with(kPrefix); }

std::string_view sample_name(SampleKind kind) {
    switch (kind) {
        case SampleKind::sphere:
            return "sphere";
        case SampleKind::torus:
            return "torus";
        case SampleKind::marschner_lobb:
            return "marschner-lobb";
    }
    return "?";
}

SampleSpec parse_sample_spec(std::string_view text) {
    const std::string t(text);
    if (!is_sample_spec(text)) throw Error(t + ": not a sample spec (expected sample:NAME[:NXxNYxNZ][:TYPE])");
    const auto parts = split(text.substr(kPrefix.size()), ':');
    SampleSpec spec;
    const std::string_view name = parts[0];
    if (name == "sphere") spec.kind = SampleKind::sphere;
    else if (name == "torus") spec.kind = SampleKind::torus;
    else if (name == "marschner-lobb" || name == "marschner_lobb") spec.kind = SampleKind::marschner_lobb;
    else throw Error(t + ": unknown sample '" + std::string(name) + "' (expected sphere, torus or marschner-lobb)");
    if (parts.size() > 3) throw Error(t + ": too many fields (expected sample:NAME[:NXxNYxNZ][:TYPE])");
    bool have_size = false;
    for (std::size_t p = 1; p < parts.size(); ++p) {
        const std::string_view part = parts[p];
        // A size starts with a digit; anything else must be a voxel type, which comes last.
        if (!part.empty() && part[0] >= '0' && part[0] <= '9') {
            if (have_size || spec.type)
                throw Error(t + ": unexpected size '" + std::string(part) +
                            "' (expected sample:NAME[:NXxNYxNZ][:TYPE])");
            spec.dims = parse_size(part, t);
            have_size = true;
        } else {
            if (spec.type) throw Error(t + ": more than one voxel type");
            spec.type = parse_voxel_type(part, t);
        }
    }
    return spec;
}

Sample make_sample_field(const SampleSpec& spec) {
    const Dims dims = spec.dims[0] == 0 ? default_dims(spec.kind) : spec.dims;
    const VoxelType type = spec.type.value_or(VoxelType::f32);
    std::ostringstream name;
    name << "sample:" << sample_name(spec.kind) << ":" << dims[0] << "x" << dims[1] << "x" << dims[2] << ":"
         << type_name(type);
    const std::string what = name.str();
    validate_geometry(dims, {1, 1, 1}, what);
    Sample s;
    switch (spec.kind) {
        case SampleKind::sphere:
            s = detail::build_sphere(dims, what);
            break;
        case SampleKind::torus:
            s = detail::build_torus(dims, what);
            break;
        case SampleKind::marschner_lobb:
            s = detail::build_marschner_lobb(dims, what);
            break;
    }
    s.volume.source = what;
    return s;
}

Sample make_sample(const SampleSpec& spec) {
    Sample s = make_sample_field(spec);
    detail::fill_sample_volume(s, spec.type.value_or(VoxelType::f32), spec.noise, spec.seed, spec.max_bytes);
    if (spec.noise > 0) {
        std::ostringstream d;
        d << "; Gaussian noise sigma " << spec.noise << " of the value range, seed " << spec.seed;
        s.description += d.str();
    }
    return s;
}

std::string samples_data_dir() { return ISOKIT_SAMPLES_DATA_DIR; }

}  // namespace isokit
