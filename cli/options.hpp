#pragma once
// Option parsing shared by the subcommands: the VOLUME argument and its reader options, the
// gradient choice, threads, memory limit and the output switches. Each add_* function registers
// options on a subcommand and binds them to a struct; the resolve/load functions turn the parsed
// values into library calls. Bad values are usage errors (CLI::ValidationError, exit 2); bad
// data are isokit::Error (exit 1).
#include <CLI/CLI.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "isokit/export/export_options.hpp"
#include "isokit/gradient/filter.hpp"
#include "isokit/io/read_volume.hpp"
#include "isokit/samples/sample.hpp"
#include "isokit/volume.hpp"
#include "isokit/world_frame.hpp"

namespace isokit::cli {

// VOLUME: a file path, a printf-style slice pattern with --slices, or a sample spec
// sample:NAME[:NXxNYxNZ][:TYPE].
struct VolumeOptions {
    std::string spec;
    // samples
    double noise = 0.0;
    std::uint64_t seed = 1;
    // raw files and slice stacks
    std::vector<std::size_t> dims;      // NX,NY,NZ (NX,NY for a slice stack)
    std::string type;                   // u8, u16, ...
    std::string endian;                 // little | big
    std::vector<double> voxel_spacing;  // SX,SY,SZ
    std::vector<double> origin;         // X,Y,Z
    std::size_t header_bytes = 0;
    std::string slices;  // FIRST..LAST
    // every reader
    std::size_t max_memory = 0;  // bytes; 0: physical memory
};

// Adds VOLUME (positional, required) and the reader options to `cmd`. `spacing_flag` names the
// voxel-spacing option: "--spacing" normally; `points` uses --spacing for the point spacing and
// passes "--voxel-spacing" (available as an alias everywhere).
void add_volume_options(CLI::App& cmd, VolumeOptions& o, const std::string& spacing_flag = "--spacing");

// A loaded volume and what is known about it.
struct LoadedVolume {
    Volume volume;
    std::optional<double> natural_iso;   // samples carry their iso value
    std::optional<AnalyticField> truth;  // samples carry their exact gradient
    std::string description;             // one line for reports
    bool is_sample = false;
};

// Reads the volume described by `o` (file, slice stack or sample). Throws CLI::ValidationError for
// options that do not fit the kind of VOLUME, isokit::Error for bad data.
LoadedVolume load_volume(const VolumeOptions& o);
// The description of a headerless raw VOLUME (--dims given), else nullopt; usage errors as
// load_volume.
std::optional<RawOptions> raw_file_options(const VolumeOptions& o);

// The gradient choice: --gradient NAME (or a compact form goss:ALPHA[:TAPS]), --taps, --alpha,
// --raw, --cross-sigma.
struct GradientOptions {
    std::string name = "central";
    std::optional<int> taps;
    std::optional<double> alpha;
    bool raw = false;
    double cross_sigma = 0.0;
};

void add_gradient_options(CLI::App& cmd, GradientOptions& o);

// The FilterSpec asked for. Throws CLI::ValidationError for options that do not apply (--taps with
// a filter other than goss) or values out of range.
FilterSpec resolve_filter(const GradientOptions& o);
// make_filter(resolve_filter(o)), with any parameter error reported as a usage error.
GradientFilter build_filter(const GradientOptions& o);

// A filter named by an option other than --gradient (--reference, --difference, a list item):
// parse_filter(text), its error reported once as a usage error of `flag`.
FilterSpec parse_filter_option(const std::string& flag, const std::string& text);
// The items of a filter list option (--filters, --response-set): split_filter_list(text), an empty
// item or list reported as a usage error of `flag`.
std::vector<std::string> filter_list_option(const std::string& flag, const std::string& text);

// -o OUT and the export switches: --format, --ascii, --draco[-*], --meshopt[-*].
struct ExportCliOptions {
    std::string output;
    std::string format;  // ply | gltf | glb | obj | off; empty: from the extension
    bool ascii = false;
    bool sync = false;   // --sync: ExportOptions::durable
    DracoOptions draco;  // the library's defaults (export_options.hpp says why)
    MeshoptOptions meshopt;
};

// `points`: no Draco options (KHR_draco_mesh_compression covers triangles only).
void add_export_options(CLI::App& cmd, ExportCliOptions& o, bool points);

// The ExportOptions for -o, checked against its format before any work is done: throws
// CLI::ValidationError for an unknown format, options the format cannot take, or --json (`json`)
// together with an output on stdout.
ExportOptions resolve_export(const ExportCliOptions& o, bool points, bool json = false);

// True when `path` names this process's stdout (/dev/stdout, /dev/fd/1, /proc/self/fd/1): the
// command's own report must then stay off stdout.
bool is_stdout_path(const std::string& path);

// --iso V (finite).
void add_iso_option(CLI::App& cmd, std::optional<double>& iso);
// The iso value: --iso if given, else the sample's own; throws CLI::ValidationError when a file has
// none. `spec` is the VOLUME argument (so this can run before the volume is read).
double resolve_iso(const std::optional<double>& iso, const LoadedVolume& loaded);
// The value range of the loaded voxels (Error for NaN/Inf ones), warning when `iso` lies outside
// it; `consequence` says what the user then gets, e.g. "the surface is empty".
std::array<double, 2> check_iso_in_range(const Volume& volume, double iso, const std::string& consequence);
// Usage check that needs no data: a file VOLUME without --iso.
void require_iso_for_files(const std::optional<double>& iso, const VolumeOptions& volume);

// --json, --quiet, --progress.
struct OutputOptions {
    bool json = false;
    bool quiet = false;
    bool progress = false;
};

void add_output_options(CLI::App& cmd, OutputOptions& o, bool with_json = true);

// --threads N (0: all cores).
void add_threads_option(CLI::App& cmd, int& threads);

// --frame world|index (default world): surfaces in the file's world frame, or on the axis-aligned
// index grid (origin + index * spacing).
void add_frame_option(CLI::App& cmd, Frame& frame);

// Validators reused by the commands: finite numbers, >= 0, > 0.
CLI::Validator finite_number();
CLI::Validator finite_non_negative();
CLI::Validator finite_positive();
// A byte size: "1048576", "512M", "4G", "1.5GiB" (K, M, G, T powers of 1024; optional "B"/"iB").
std::optional<std::size_t> parse_byte_size(const std::string& text);
// "FIRST..LAST" with integers FIRST <= LAST.
bool parse_range(const std::string& text, int& first, int& last);

// Warnings go to stderr with a fixed prefix (errors use "isokit: error: " in main).
void warn(const std::string& message);

}  // namespace isokit::cli
