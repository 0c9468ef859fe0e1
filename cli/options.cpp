#include "options.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>

#include "isokit/error.hpp"
#include "isokit/export/mesh_io.hpp"
#include "isokit/io/read_volume.hpp"
#include "report.hpp"

namespace isokit::cli {

namespace {

// Parses a whole string as a number; false if anything is left over.
template <class T>
bool parse_number(const std::string& text, T& value) {
    const char* end = text.data() + text.size();
    auto [ptr, ec] = std::from_chars(text.data(), end, value);
    return ec == std::errc() && ptr == end;
}

CLI::Validator odd_taps() {
    return CLI::Validator(
        [](std::string& s) -> std::string {
            int v = 0;
            if (!parse_number(s, v)) return "'" + s + "' is not an integer";
            if (v < 3 || v % 2 == 0) return "'" + s + "' must be an odd number of taps, at least 3";
            return {};
        },
        "ODD>=3", "odd_taps");
}

CLI::Validator filter_name_validator() {
    return CLI::Validator(
        [](std::string& s) -> std::string {
            if (s == "auto") return {};  // chosen from the volume: auto_gradient.hpp (commands that read one)
            try {
                (void)parse_filter(s);
            } catch (const Error& e) {
                return e.what();
            }
            return {};
        },
        "central|goss|sobel|zucker-hummel|farid5|farid7", "filter");
}

bool given(const std::string& s) { return !s.empty(); }
template <class T>
bool given(const std::vector<T>& v) {
    return !v.empty();
}

// Options that only make sense for raw files and slice stacks, by name, if any was given.
std::string first_raw_option(const VolumeOptions& o) {
    if (given(o.dims)) return "--dims";
    if (given(o.type)) return "--type";
    if (given(o.endian)) return "--endian";
    if (given(o.voxel_spacing)) return "--voxel-spacing";
    if (given(o.origin)) return "--origin";
    if (o.header_bytes != 0) return "--header-bytes";
    if (given(o.slices)) return "--slices";
    return {};
}

RawOptions raw_options(const VolumeOptions& o, bool stack) {
    RawOptions raw;
    if (stack) {
        if (o.dims.size() != 2 && o.dims.size() != 3)
            throw CLI::ValidationError("--dims", "a slice stack needs NX,NY (the slice size)");
    } else if (o.dims.size() != 3) {
        throw CLI::ValidationError("--dims", "a raw file needs NX,NY,NZ");
    }
    if (!given(o.type)) throw CLI::ValidationError("--type", "a raw file needs its voxel type (u8, u16, ...)");
    raw.dims = {o.dims[0], o.dims[1], o.dims.size() == 3 ? o.dims[2] : 1};
    raw.type = parse_voxel_type(o.type, "--type");
    raw.endian = o.endian == "big" ? Endian::big : Endian::little;
    if (given(o.voxel_spacing)) raw.spacing = {o.voxel_spacing[0], o.voxel_spacing[1], o.voxel_spacing[2]};
    if (given(o.origin)) raw.origin = {o.origin[0], o.origin[1], o.origin[2]};
    raw.header_bytes = o.header_bytes;
    return raw;
}

LoadedVolume load_sample(const VolumeOptions& o) {
    if (const std::string opt = first_raw_option(o); !opt.empty())
        throw CLI::ValidationError(opt, "applies to raw files and slice stacks, not to a sample");
    SampleSpec spec;
    try {
        spec = parse_sample_spec(o.spec);
    } catch (const Error& e) {
        throw CLI::ValidationError("VOLUME", e.what());
    }
    spec.noise = o.noise;
    spec.seed = o.seed;
    spec.max_bytes = o.max_memory;
    Sample sample = make_sample(spec);
    LoadedVolume out;
    out.volume = std::move(sample.volume);
    out.natural_iso = sample.iso;
    out.truth = std::move(sample.truth);
    out.description = sample.description.empty() ? o.spec : sample.description;
    out.is_sample = true;
    if (out.volume.source.empty()) out.volume.source = o.spec;
    return out;
}

}  // namespace

CLI::Validator finite_non_negative() {
    return CLI::Validator(
        [](std::string& s) -> std::string {
            double v = 0;
            if (!parse_number(s, v) || !std::isfinite(v)) return "'" + s + "' is not a finite number";
            if (v < 0) return "'" + s + "' is negative; it must be >= 0";
            return {};
        },
        "FINITE>=0", "finite_non_negative");
}

CLI::Validator finite_positive() {
    return CLI::Validator(
        [](std::string& s) -> std::string {
            double v = 0;
            if (!parse_number(s, v) || !std::isfinite(v)) return "'" + s + "' is not a finite number";
            if (v <= 0) return "'" + s + "' must be greater than 0";
            return {};
        },
        "FINITE>0", "finite_positive");
}

CLI::Validator finite_number() {
    return CLI::Validator(
        [](std::string& s) -> std::string {
            double v = 0;
            if (!parse_number(s, v) || !std::isfinite(v)) return "'" + s + "' is not a finite number";
            return {};
        },
        "FINITE", "finite");
}

void add_volume_options(CLI::App& cmd, VolumeOptions& o, const std::string& spacing_flag) {
    cmd.add_option("VOLUME", o.spec,
                   "volume file (.nrrd .nhdr .mha .mhd .nii .nii.gz, raw with --dims), a slice pattern "
                   "with --slices, or sample:NAME[:NXxNYxNZ][:TYPE] (sphere, torus, marschner-lobb)")
        ->required();
    auto* samples = "Samples";
    cmd.add_option("--noise", o.noise, "sample: Gaussian noise, sigma as a fraction of the value range")
        ->check(finite_non_negative())
        ->group(samples);
    cmd.add_option("--seed", o.seed, "sample: seed of the noise")->group(samples);

    auto* raw = "Raw files and slice stacks";
    cmd.add_option("--dims", o.dims, "raw: NX,NY,NZ (NX,NY for a slice stack)")
        ->delimiter(',')
        ->expected(2, 3)
        ->check(CLI::PositiveNumber)
        ->group(raw);
    cmd.add_option("--type", o.type, "raw: voxel type")
        ->check(CLI::IsMember({"u8", "i8", "u16", "i16", "u32", "i32", "f32", "f64"}))
        ->group(raw);
    cmd.add_option("--endian", o.endian, "raw: byte order (default little)")
        ->check(CLI::IsMember({"little", "big"}))
        ->group(raw);
    const std::string names = spacing_flag == "--spacing" ? "--spacing,--voxel-spacing" : spacing_flag;
    cmd.add_option(names, o.voxel_spacing, "raw: voxel spacing SX,SY,SZ (default 1,1,1)")
        ->delimiter(',')
        ->expected(3)
        ->check(finite_positive())
        ->group(raw);
    cmd.add_option("--origin", o.origin, "raw: position X,Y,Z of the first voxel (default 0,0,0)")
        ->delimiter(',')
        ->expected(3)
        ->check(finite_number())
        ->group(raw);
    cmd.add_option("--header-bytes", o.header_bytes, "raw: bytes to skip at the start of the file (of each slice)")
        ->group(raw);
    cmd.add_option("--slices", o.slices, "slice stack FIRST..LAST: VOLUME is a printf-style pattern such as MRbrain.%d")
        ->check(CLI::Validator(
            [](std::string& s) -> std::string {
                int a = 0, b = 0;
                return parse_range(s, a, b) ? std::string() : "'" + s + "' is not FIRST..LAST";
            },
            "FIRST..LAST", "range"))
        ->group(raw);
    cmd.add_option("--max-memory", "refuse volumes larger than this (e.g. 512M, 4G; default: physical memory)")
        ->check(CLI::Validator(
            [](std::string& s) -> std::string {
                return parse_byte_size(s) ? std::string() : "'" + s + "' is not a size such as 512M or 4G";
            },
            "", "size"))
        ->type_name("SIZE")
        ->each([&o](const std::string& s) { o.max_memory = parse_byte_size(s).value_or(0); });
}

std::optional<RawOptions> raw_file_options(const VolumeOptions& o) {
    if (!given(o.dims)) return std::nullopt;
    return raw_options(o, false);
}

LoadedVolume load_volume(const VolumeOptions& o) {
    if (is_sample_spec(o.spec)) return load_sample(o);
    if (o.noise != 0) throw CLI::ValidationError("--noise", "applies to samples only");

    ReadOptions read;
    read.max_bytes = o.max_memory;
    std::vector<std::string> notes;
    read.notes = &notes;
    LoadedVolume out;
    if (given(o.slices)) {
        int first = 0, last = 0;
        parse_range(o.slices, first, last);
        if (o.spec.find('%') == std::string::npos)
            throw CLI::ValidationError("--slices", "VOLUME must be a printf-style pattern such as MRbrain.%d");
        out.volume = read_slice_stack(o.spec, first, last, raw_options(o, true), read);
    } else if (given(o.dims)) {
        out.volume = read_volume(o.spec, raw_options(o, false), read);
    } else {
        if (const std::string opt = first_raw_option(o); !opt.empty())
            throw CLI::ValidationError(opt, "applies to raw files (give --dims) and slice stacks (--slices)");
        out.volume = read_volume(o.spec, std::nullopt, read);
    }
    if (out.volume.source.empty()) out.volume.source = o.spec;
    out.description = o.spec;
    for (const std::string& note : notes) std::cerr << "isokit: note: " << note << '\n';
    return out;
}

void add_gradient_options(CLI::App& cmd, GradientOptions& o) {
    auto* group = "Gradient";
    cmd.add_option("--gradient,-g", o.name,
                   "gradient filter: central, goss, sobel, zucker-hummel, farid5, farid7, or goss:ALPHA[:TAPS]")
        ->check(filter_name_validator())
        ->capture_default_str()
        ->group(group);
    cmd.add_option("--taps", o.taps, "goss: number of taps M+1, odd (default 7)")->check(odd_taps())->group(group);
    cmd.add_option("--alpha", o.alpha, "goss: Kaiser window parameter, >= 0 (default 4)")
        ->check(finite_non_negative())
        ->group(group);
    cmd.add_flag("--raw", o.raw, "goss: the paper's taps as printed, not normalised to the exact slope")->group(group);
    cmd.add_option("--cross-sigma", o.cross_sigma,
                   "Gaussian smoothing (sigma in voxels) across the derivative axis, for noisy data")
        ->check(finite_non_negative())
        ->group(group);
}

FilterSpec resolve_filter(const GradientOptions& o) {
    FilterSpec spec;
    try {
        spec = parse_filter(o.name);
    } catch (const Error& e) {
        throw CLI::ValidationError("--gradient", e.what());
    }
    const bool goss = spec.kind == FilterKind::goss;
    if (o.taps) {
        if (!goss) throw CLI::ValidationError("--taps", "only the goss filter takes a number of taps");
        spec.taps = *o.taps;
    }
    if (o.alpha) {
        if (!goss) throw CLI::ValidationError("--alpha", "only the goss filter takes an alpha");
        spec.alpha = *o.alpha;
    }
    if (o.raw) {
        if (!goss) throw CLI::ValidationError("--raw", "only the goss filter has raw (unnormalised) taps");
        spec.raw = true;
    }
    spec.cross_sigma = o.cross_sigma;
    return spec;
}

GradientFilter build_filter(const GradientOptions& o) {
    const FilterSpec spec = resolve_filter(o);
    try {
        return make_filter(spec);
    } catch (const Error& e) {
        throw CLI::ValidationError("--gradient", e.what());
    }
}

FilterSpec parse_filter_option(const std::string& flag, const std::string& text) {
    try {
        return parse_filter(text);
    } catch (const Error& e) {
        throw CLI::ValidationError(flag, e.what());
    }
}

std::vector<std::string> filter_list_option(const std::string& flag, const std::string& text) {
    try {
        return split_filter_list(text);
    } catch (const Error& e) {
        throw CLI::ValidationError(flag, e.what());
    }
}

void add_output_options(CLI::App& cmd, OutputOptions& o, bool with_json) {
    if (with_json) cmd.add_flag("--json", o.json, "print one JSON object on stdout");
    auto* quiet = cmd.add_flag("--quiet,-q", o.quiet, "no progress on stderr");
    auto* progress = cmd.add_flag("--progress", o.progress, "progress on stderr even when it is not a terminal");
    quiet->excludes(progress);
}

void add_threads_option(CLI::App& cmd, int& threads) {
    cmd.add_option("--threads,-j", threads, "worker threads (0: all cores); the output is the same for any count")
        ->check(CLI::Range(0, 4096))
        ->capture_default_str();
}

void add_frame_option(CLI::App& cmd, Frame& frame) {
    cmd.add_option("--frame",
                   "world (default): place the surface in the file's world frame (its orientation); "
                   "index: on the axis-aligned grid, origin + index * spacing")
        ->check(CLI::IsMember({"world", "index"}))
        ->type_name("world|index")
        ->each([&frame](const std::string& s) { frame = parse_frame(s, "--frame"); });
}

void add_export_options(CLI::App& cmd, ExportCliOptions& o, bool points) {
    cmd.add_option("-o,--output", o.output, "output file: OUT.ply, .glb, .gltf, .obj or .off")->required();
    auto* group = "Export";
    cmd.add_option("--format", o.format, "output format when -o has no telling extension (e.g. /dev/stdout)")
        ->check(CLI::IsMember({"ply", "gltf", "glb", "obj", "off"}))
        ->group(group);
    cmd.add_flag("--ascii", o.ascii, "PLY: ASCII instead of binary")->group(group);
    cmd.add_flag("--sync", o.sync,
                 "wait until the output is on the disk (fsync) before it replaces the old file; by default it is "
                 "complete and in place when isokit returns, and the kernel writes it back")
        ->group(group);
    if (!points) {
        cmd.add_flag("--draco", o.draco.enabled, "glTF/GLB: KHR_draco_mesh_compression")->group(group);
        cmd.add_option("--draco-position-bits", o.draco.position_bits, "Draco quantisation of positions")
            ->check(CLI::Range(8, 30))
            ->capture_default_str()
            ->group(group);
        cmd.add_option("--draco-normal-bits", o.draco.normal_bits, "Draco quantisation of normals")
            ->check(CLI::Range(4, 16))
            ->capture_default_str()
            ->group(group);
        cmd.add_option("--draco-speed", o.draco.speed, "Draco speed, 0 (smallest) .. 10 (fastest)")
            ->check(CLI::Range(0, 10))
            ->capture_default_str()
            ->group(group);
    }
    auto* meshopt =
        cmd.add_flag("--meshopt", o.meshopt.enabled, "glTF/GLB: EXT_meshopt_compression + KHR_mesh_quantization")
            ->group(group);
    cmd.add_option("--meshopt-position-bits", o.meshopt.position_bits, "meshopt quantisation of positions")
        ->check(CLI::Range(8, 16))
        ->capture_default_str()
        ->group(group);
    cmd.add_option("--meshopt-normal-bits", o.meshopt.normal_bits, "meshopt quantisation of normals")
        ->check(CLI::Range(4, 16))
        ->capture_default_str()
        ->group(group);
    if (!points) meshopt->excludes(cmd.get_option("--draco"));
}

ExportOptions resolve_export(const ExportCliOptions& o, bool points, bool json) {
    ExportOptions e;
    e.durable = o.sync;
    ExportFormat requested = ExportFormat::automatic;
    if (o.format == "ply") requested = ExportFormat::ply;
    else if (o.format == "gltf") requested = ExportFormat::gltf;
    else if (o.format == "glb") requested = ExportFormat::glb;
    else if (o.format == "obj") requested = ExportFormat::obj;
    else if (o.format == "off") requested = ExportFormat::off;
    try {
        e.format = export_format_for(o.output, requested);
    } catch (const Error& err) {
        throw CLI::ValidationError("--output",
                                   std::string(err.what()) + " (use .ply, .glb, .gltf, .obj, .off or --format)");
    }
    const bool gltf = e.format == ExportFormat::gltf || e.format == ExportFormat::glb;
    if (o.ascii && e.format != ExportFormat::ply) throw CLI::ValidationError("--ascii", "applies to PLY output only");
    if ((o.draco.enabled || o.meshopt.enabled) && !gltf)
        throw CLI::ValidationError(o.draco.enabled ? "--draco" : "--meshopt", "applies to .glb/.gltf output only");
    if (o.draco.enabled && points) throw CLI::ValidationError("--draco", "compresses triangle meshes only, not points");
    if (is_stdout_path(o.output) && json)
        throw CLI::ValidationError("--json", "cannot share stdout with -o " + o.output);
    e.ascii = o.ascii;
    e.draco = o.draco;
    e.meshopt = o.meshopt;
    return e;
}

bool is_stdout_path(const std::string& path) {
    return path == "/dev/stdout" || path == "/dev/fd/1" || path == "/proc/self/fd/1";
}

void add_iso_option(CLI::App& cmd, std::optional<double>& iso) {
    cmd.add_option("--iso", iso, "iso value (samples carry their own; files need one, see isokit info)")
        ->check(finite_number());
}

void require_iso_for_files(const std::optional<double>& iso, const VolumeOptions& volume) {
    if (!iso && !is_sample_spec(volume.spec))
        throw CLI::ValidationError("--iso",
                                   "required for a volume file (only samples carry an iso value; "
                                   "'isokit info' suggests one)");
}

double resolve_iso(const std::optional<double>& iso, const LoadedVolume& loaded) {
    if (iso) return *iso;
    if (loaded.natural_iso) return *loaded.natural_iso;
    throw CLI::ValidationError("--iso", "required for a volume file (only samples carry an iso value)");
}

std::array<double, 2> check_iso_in_range(const Volume& volume, double iso, const std::string& consequence) {
    const auto range = value_range(volume, volume.source);
    if (iso < range[0] || iso > range[1])
        warn("iso " + format_number(iso) + " is outside the value range " + format_number(range[0]) + " .. " +
             format_number(range[1]) + " of " + volume.source + "; " + consequence);
    return range;
}

std::optional<std::size_t> parse_byte_size(const std::string& text) {
    std::size_t pos = 0;
    while (pos < text.size() && (std::isdigit(static_cast<unsigned char>(text[pos])) || text[pos] == '.')) ++pos;
    double number = 0;
    if (pos == 0 || !parse_number(text.substr(0, pos), number)) return std::nullopt;
    std::string unit = text.substr(pos);
    for (auto& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    if (unit.size() >= 2 && unit.substr(unit.size() - 2) == "IB") unit.resize(unit.size() - 2);
    else if (!unit.empty() && unit.back() == 'B') unit.pop_back();
    double factor = 1;
    if (unit.empty()) factor = 1;
    else if (unit == "K") factor = 1024.0;
    else if (unit == "M") factor = 1024.0 * 1024;
    else if (unit == "G") factor = 1024.0 * 1024 * 1024;
    else if (unit == "T") factor = 1024.0 * 1024 * 1024 * 1024;
    else return std::nullopt;
    const double bytes = number * factor;
    if (!std::isfinite(bytes) || bytes < 1 || bytes >= 1.8e19) return std::nullopt;
    return static_cast<std::size_t>(bytes);
}

bool parse_range(const std::string& text, int& first, int& last) {
    const auto dots = text.find("..");
    if (dots == std::string::npos) return false;
    return parse_number(text.substr(0, dots), first) && parse_number(text.substr(dots + 2), last) && first <= last &&
           first >= 0;
}

void warn(const std::string& message) { std::cerr << "isokit: warning: " << message << '\n'; }

}  // namespace isokit::cli
