#pragma once
// The out-of-core modes of `extract` (streaming, --block I/N --parts DIR) and what `plan` and
// `merge` share with them: the options, the canonical parameter text a part carries, and the
// export settings merge rebuilds from it. Only maps options to the stream module's calls.
#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "auto_gradient.hpp"
#include "decimate_options.hpp"
#include "isokit/export/export_options.hpp"
#include "isokit/mesh.hpp"
#include "isokit/stream/stream_extract.hpp"
#include "isokit/world_frame.hpp"
#include "options.hpp"
#include "progress.hpp"
#include "scene_options.hpp"

namespace isokit::cli {

struct StreamCliOptions {
    bool stream = false;  // --stream: read plane by plane even when the volume fits
    std::string block;    // --block I/N
    std::string parts;    // --parts DIR
    bool mpi = false;     // --mpi: this process is one rank of an mpirun job
};

void add_stream_options(CLI::App& cmd, StreamCliOptions& o);

// What `points` adds: the density and --project of dividing cubes.
struct PointsRequest {
    double spacing = 0;
    int image_size = 0;
    bool project = false;
};

// Everything `extract` (or `points`, with `points` set) takes, for the streaming path.
struct StreamExtractRequest {
    const VolumeOptions& volume;
    const GradientOptions& gradient;
    const ExportCliOptions& output;
    const OutputOptions& report;
    const SceneOptions& scene;
    const DecimateCliOptions& decimate;
    const StreamCliOptions& stream;
    int threads = 0;
    Frame frame = Frame::world;
    const PointsRequest* points = nullptr;  // set: dividing cubes instead of marching cubes
};

// True when extract runs out of core: --stream or --block given, or a volume file whose voxels
// take more than half of --max-memory (its header is read to know).
bool wants_streaming(const StreamExtractRequest& r);

// Runs extract out of core (streamed to -o, or block I of N into --parts DIR). Throws
// CLI::ValidationError for options the mode cannot take, isokit::Error for bad data.
void run_stream_extract(const StreamExtractRequest& r);

// extract --mpi, one rank of an mpirun job (cli/mpi_extract.cpp when built with ISOKIT_MPI; else
// cli/mpi_unavailable.cpp, which refuses it as bad usage). Called by run_stream_extract after the
// usage checks.
void run_mpi_extract(const StreamExtractRequest& r);

// What a part carries so that merge writes the bytes one run would: export metadata, the glTF
// root and colour, and the identity of the extraction (volume dims, type, iso, filter, frame; for
// points also "points": subdivisions, project and the point spacing).
struct PartParams {
    ExportMetadata metadata;
    std::string generator;
    std::array<double, 16> root{};
    std::array<float, 4> color{};
    nlohmann::ordered_json identity;
    bool points() const { return identity.contains("points"); }
};

// Writes one output held whole as the in-core command does. A surface: glTF/GLB as a one-mesh
// scene (root, colour, named "iso V"), other formats with write_mesh. Points (params.points()):
// write_points, glTF/GLB placed under the root.
void write_whole_output(const std::string& path, TriangleMesh&& mesh, const ExportOptions& exp,
                        const PartParams& params, double iso);
std::string params_text(const PartParams& p);
PartParams parse_params(const std::string& text, const std::string& where);

// What every out-of-core mode prepares from the options: export settings, the filter, the plane
// source (header read), the parameters a part carries and the engine's options.
struct StreamSetup {
    ExportOptions exp;
    ChosenFilter chosen;
    double iso = 0;
    std::unique_ptr<PlaneSource> source;
    PartParams params;
    StreamOptions options;
    StreamJob job;  // the filter, iso and (for points) the density
};
StreamSetup prepare_stream(const StreamExtractRequest& r, Progress& progress);

// The --json report of an out-of-core run (the keys every mode shares) and its plain-text fields.
nlohmann::json stream_json(const StreamExtractRequest& r, const StreamSetup& s, const StreamStats& st,
                           const std::string& mode, const std::string& written, std::size_t peak);
void print_stream_fields(const StreamSetup& s, const StreamStats& st, const std::string& label,
                         const std::string& written, const std::string& mode, std::size_t peak);

}  // namespace isokit::cli
