// isokit extract VOLUME --iso V -o OUT: marching cubes with normals from the chosen gradient
// filter, exported as PLY or glTF/GLB.
#include <filesystem>
#include <memory>

#include "commands.hpp"
#include "isokit/export/mesh_io.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/metrics/timer.hpp"
#include "isokit/surface/marching_cubes.hpp"
#include "auto_gradient.hpp"
#include "options.hpp"
#include "progress.hpp"
#include "report.hpp"

namespace isokit::cli {

namespace {

struct ExtractOptions {
    VolumeOptions volume;
    GradientOptions gradient;
    ExportCliOptions output;
    OutputOptions report;
    std::optional<double> iso;
    int threads = 0;
    Frame frame = Frame::world;
};

void run_extract(const ExtractOptions& o) {
    // Every usage check first, so that a typo never costs a volume read.
    check_extraction_usage(o.iso, o.volume, o.gradient);
    ExportOptions exp = resolve_export(o.output, false, o.report.json);

    const Timer total;
    Progress progress(o.report);
    const ExtractionInput in =
        read_extraction_input(o.volume, o.iso, o.gradient, o.report.quiet, progress, "the surface is empty");
    const GradientFilter& filter = in.chosen.filter;

    progress.stage("marching cubes, " + filter.name);
    const Timer t;
    const GradientField field(in.loaded.volume, filter);
    MarchingCubesOptions mc;
    mc.threads = o.threads;
    mc.frame = o.frame;
    MarchingCubesStats stats;
    const TriangleMesh mesh = marching_cubes(in.loaded.volume, in.iso, field, mc, &stats);
    const double extract_seconds = t.seconds();

    const WrittenFile file = write_extraction(o.output.output, exp, in, progress,
                                              [&](const ExportOptions& e) { write_mesh(o.output.output, mesh, e); });
    if (o.report.json) {
        nlohmann::json j = extraction_json(in, file, extract_seconds, total.seconds());
        j["vertices"] = mesh.vertex_count();
        j["triangles"] = mesh.triangle_count();
        j["normals_seconds"] = stats.normals_seconds;
        j["gradient_points"] = stats.gradient_points;
        print_json(j);
        return;
    }
    if (is_stdout_path(file.path)) return;  // the file itself is on stdout
    print_output_field(file);
    print_field("surface", std::to_string(mesh.vertex_count()) + " vertices, " +
                               std::to_string(mesh.triangle_count()) + " triangles at iso " + format_number(in.iso));
    print_field("filter", filter.name);
    print_field("seconds", format_number(extract_seconds) + " extract (" + format_number(stats.normals_seconds) +
                               " normals), " + format_number(in.read_seconds) + " read, " +
                               format_number(file.seconds) + " write");
}

}  // namespace

void register_extract(CLI::App& app) {
    auto o = std::make_shared<ExtractOptions>();
    auto* cmd = app.add_subcommand("extract", "triangle mesh of an iso-surface (marching cubes) to PLY or glTF");
    add_volume_options(*cmd, o->volume);
    add_iso_option(*cmd, o->iso);
    add_gradient_options(*cmd, o->gradient);
    add_export_options(*cmd, o->output, false);
    add_threads_option(*cmd, o->threads);
    add_frame_option(*cmd, o->frame);
    add_output_options(*cmd, o->report);
    cmd->callback([o] { run_extract(*o); });
}

}  // namespace isokit::cli
