// isokit points VOLUME --iso V -o OUT: dividing cubes, oriented points on the iso-surface with
// normals from the chosen gradient filter, exported as PLY or glTF/GLB (mode POINTS).
#include <cmath>
#include <filesystem>
#include <memory>

#include "auto_gradient.hpp"
#include "commands.hpp"
#include "isokit/export/mesh_io.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/metrics/timer.hpp"
#include "isokit/surface/dividing_cubes.hpp"
#include "options.hpp"
#include "progress.hpp"
#include "report.hpp"
#include "scene_options.hpp"
#include "stream_cli.hpp"

namespace isokit::cli {

namespace {

struct PointsOptions {
    VolumeOptions volume;
    GradientOptions gradient;
    ExportCliOptions output;
    OutputOptions report;
    std::optional<double> iso;
    SceneOptions scene;  // --unit, --up
    double spacing = 0;
    int image_size = 0;
    bool project = false;
    int threads = 0;
    Frame frame = Frame::world;
    StreamCliOptions stream;  // --stream, --block, --parts, --mpi
};

void run_points(const PointsOptions& o) {
    SceneOptions scene = o.scene;
    if (o.iso) scene.isos = {*o.iso};
    const DecimateCliOptions no_decimation;
    const PointsRequest density{o.spacing, o.image_size, o.project};
    const StreamExtractRequest streaming{o.volume, o.gradient, o.output,  o.report, scene,
                                         no_decimation, o.stream, o.threads, o.frame, &density};
    if (wants_streaming(streaming)) return run_stream_extract(streaming);
    if (o.output.output.empty()) throw CLI::ValidationError("-o", "is required");
    check_extraction_usage(o.iso, o.volume, o.gradient);
    check_frame_options(o.scene);
    ExportOptions exp = resolve_export(o.output, true, o.report.json);

    const Timer total;
    Progress progress(o.report);
    const ExtractionInput in =
        read_extraction_input(o.volume, o.iso, o.gradient, o.report.quiet, progress, "the point set is empty");
    const GradientFilter& filter = in.chosen.filter;

    progress.stage("dividing cubes, " + filter.name);
    const Timer t;
    const GradientField field(in.loaded.volume, filter);
    DividingCubesOptions dc;
    dc.spacing = o.spacing;
    dc.image_size = o.image_size;
    dc.project = o.project;
    dc.threads = o.threads;
    dc.frame = o.frame;
    dc.max_bytes = o.volume.max_memory;
    DividingCubesStats stats;
    const PointCloud points = dividing_cubes(in.loaded.volume, in.iso, field, dc, &stats);
    const double extract_seconds = t.seconds();

    exp.metadata.unit = world_unit(o.scene, in.loaded, o.volume);
    exp.metadata.space = in.loaded.volume.space;
    if (exp.format == ExportFormat::gltf || exp.format == ExportFormat::glb)
        exp.placement = scene_root(o.scene, in.loaded, o.volume);
    const WrittenFile file = write_extraction(
        o.output.output, exp, in, progress, [&](const ExportOptions& e) { write_points(o.output.output, points, e); });
    if (o.report.json) {
        nlohmann::json j = extraction_json(in, file, extract_seconds, total.seconds());
        j["points"] = points.size();
        j["triangles"] = 0;
        j["spacing"] = points.spacing;
        j["subdivisions"] = stats.subdivisions;
        j["crossed_cells"] = stats.crossed_cells;
        print_json(j);
        return;
    }
    if (is_stdout_path(file.path)) return;  // the file itself is on stdout
    print_output_field(file);
    print_field("points", std::to_string(points.size()) + " at iso " + format_number(in.iso) + ", spacing " +
                              format_number(points.spacing) + " (" + std::to_string(stats.subdivisions) +
                              " subdivisions per cell edge)");
    print_field("filter", filter.name);
    print_field("seconds", format_number(extract_seconds) + " extract, " + format_number(in.read_seconds) + " read, " +
                               format_number(file.seconds) + " write");
}

}  // namespace

void register_points(CLI::App& app) {
    auto o = std::make_shared<PointsOptions>();
    auto* cmd = app.add_subcommand("points", "oriented points on an iso-surface (dividing cubes) to PLY or glTF");
    add_volume_options(*cmd, o->volume, "--voxel-spacing");
    add_iso_option(*cmd, o->iso);
    add_gradient_options(*cmd, o->gradient);
    auto* spacing = cmd->add_option("--spacing", o->spacing, "wanted distance between points, physical units")
                        ->check(finite_positive());
    auto* image =
        cmd->add_option("--image-size", o->image_size, "dense enough for an image of N pixels across the whole volume")
            ->check(CLI::Range(1, 1 << 16));
    spacing->excludes(image);
    cmd->add_flag("--project", o->project, "move each point onto the trilinear iso-surface (Newton steps)");
    add_export_options(*cmd, o->output, true);
    add_frame_options(*cmd, o->scene, false);
    add_threads_option(*cmd, o->threads);
    add_frame_option(*cmd, o->frame);
    add_output_options(*cmd, o->report);
    add_stream_options(*cmd, o->stream);
    cmd->get_option("-o")->required(false);  // --block writes into --parts instead
    cmd->callback([o] { run_points(*o); });
}

}  // namespace isokit::cli
