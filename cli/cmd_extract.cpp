// isokit extract VOLUME --iso V -o OUT: marching cubes with normals from the chosen gradient
// filter, exported as PLY or glTF/GLB.
#include <filesystem>
#include <memory>

#include "commands.hpp"
#include "isokit/bake/decimate.hpp"
#include "isokit/export/mesh_io.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/metrics/timer.hpp"
#include "isokit/surface/marching_cubes.hpp"
#include "auto_gradient.hpp"
#include "decimate_options.hpp"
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
    DecimateCliOptions decimate;
    std::optional<double> iso;
    int threads = 0;
};

void run_extract(const ExtractOptions& o) {
    // Every usage check first, so that a typo never costs a volume read.
    require_iso_for_files(o.iso, o.volume);
    if (!is_auto_gradient(o.gradient)) (void)build_filter(o.gradient);  // usage errors before any read
    ExportOptions exp = resolve_export(o.output, false, o.report.json);

    const Timer total;
    Progress progress(o.report);
    const ExtractionInput in =
        read_extraction_input(o.volume, o.iso, o.gradient, o.report.quiet, progress, "the surface is empty");
    const Volume& v = in.loaded.volume;
    const double iso = in.iso, read_seconds = in.read_seconds;
    const ChosenFilter& chosen = in.chosen;
    const GradientFilter& filter = chosen.filter;

    progress.stage("marching cubes, " + filter.name);
    Timer t;
    const GradientField field(v, filter);
    MarchingCubesOptions mc;
    mc.threads = o.threads;
    MarchingCubesStats stats;
    TriangleMesh mesh = marching_cubes(v, iso, field, mc, &stats);
    const double extract_seconds = t.seconds();

    // Decimation collapses edges onto fine vertices, so each coarse vertex keeps the filter normal
    // evaluated where it lies (on the fine surface; the coarse faces between them may leave it).
    const std::size_t fine_triangles = mesh.triangle_count();
    DecimateStats decimated;
    if (!o.decimate.faces.empty() && fine_triangles > 0) {
        progress.stage("decimating to " + o.decimate.faces + " faces");
        DecimateOptions d;
        d.decimator = parse_decimator(o.decimate.decimator);
        mesh = decimate(mesh, resolve_faces(o.decimate, fine_triangles), d, &decimated);
    }

    progress.stage("writing " + o.output.output);
    t.reset();
    record_extraction(exp, v.source, iso, chosen);
    write_mesh(o.output.output, mesh, exp);
    const double write_seconds = t.seconds();
    progress.finish();

    std::error_code ec;
    const auto bytes = std::filesystem::file_size(o.output.output, ec);
    if (o.report.json) {
        nlohmann::json j;
        j["vertices"] = mesh.vertex_count();
        j["triangles"] = mesh.triangle_count();
        j["seconds"] = extract_seconds;
        j["output"] = o.output.output;
        j["volume"] = v.source;
        j["iso"] = iso;
        j["filter"] = filter.name;
        j["read_seconds"] = read_seconds;
        j["normals_seconds"] = stats.normals_seconds;
        j["write_seconds"] = write_seconds;
        j["total_seconds"] = total.seconds();
        j["gradient_points"] = stats.gradient_points;
        if (!o.decimate.faces.empty()) {
            j["fine_triangles"] = fine_triangles;
            j["decimate_seconds"] = decimated.seconds;
        }
        j["bytes"] = ec ? nlohmann::json(nullptr) : nlohmann::json(bytes);
        print_json(j);
        return;
    }
    if (is_stdout_path(o.output.output)) return;  // the file itself is on stdout
    print_field("output", o.output.output + (ec ? "" : " (" + format_bytes(static_cast<double>(bytes)) + ")"));
    print_field("surface", std::to_string(mesh.vertex_count()) + " vertices, " +
                               std::to_string(mesh.triangle_count()) + " triangles at iso " + format_number(iso));
    print_field("filter", filter.name);
    print_field("seconds", format_number(extract_seconds) + " extract (" + format_number(stats.normals_seconds) +
                               " normals), " + format_number(read_seconds) + " read, " +
                               format_number(write_seconds) + " write");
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
    add_decimate_options(*cmd, o->decimate, "");
    add_output_options(*cmd, o->report);
    cmd->callback([o] { run_extract(*o); });
}

}  // namespace isokit::cli
