// isokit extract VOLUME --iso V[,V2,...] -o OUT: marching cubes with normals from the chosen gradient
// filter, exported as PLY or a glTF/GLB scene (one named mesh per iso value).
#include <sys/resource.h>

#include <memory>
#include <optional>

#include "auto_gradient.hpp"
#include "commands.hpp"
#include "decimate_options.hpp"
#include "isokit/bake/bake_figures.hpp"
#include "isokit/bake/decimate.hpp"
#include "isokit/export/mesh_io.hpp"
#include "isokit/export/scene.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/metrics/timer.hpp"
#include "isokit/stream/slab_plan.hpp"
#include "isokit/surface/marching_cubes.hpp"
#include "options.hpp"
#include "progress.hpp"
#include "report.hpp"
#include "scene_options.hpp"
#include "stream_cli.hpp"

namespace isokit::cli {

namespace {

struct ExtractOptions {
    VolumeOptions volume;
    GradientOptions gradient;
    ExportCliOptions output;
    OutputOptions report;
    SceneOptions scene;
    DecimateCliOptions decimate;
    StreamCliOptions stream;
    int threads = 0;
    Frame frame = Frame::world;
};

struct Surface {
    double iso = 0;
    TriangleMesh mesh;
    std::size_t components_before = 0, components_after = 0;
    std::optional<DecimateStats> decimation;  // with --faces
    std::string output;
};

// Minor + major page faults of the process so far (getrusage): on virtual machines each costs
// about 10 us, so a regression in how memory is touched shows up here before it shows in seconds.
long page_faults() {
    struct rusage u {};
    if (::getrusage(RUSAGE_SELF, &u) != 0) return -1;
    return u.ru_minflt + u.ru_majflt;
}

// The file of surface k: OUT with its printf-style %d replaced by k, or OUT itself.
std::string output_of(const std::string& pattern, std::size_t k) {
    const auto at = pattern.find("%d");
    if (at == std::string::npos) return pattern;
    return pattern.substr(0, at) + std::to_string(k) + pattern.substr(at + 2);
}

void run_extract(const ExtractOptions& o) {
    const StreamExtractRequest streaming{o.volume,   o.gradient, o.output,  o.report, o.scene,
                                         o.decimate, o.stream,   o.threads, o.frame};
    if (wants_streaming(streaming)) {
        if (o.scene.close_handles > 0)
            throw CLI::ValidationError("--close-handles",
                                       "needs the whole volume in memory (not with streaming or blocks)");
        return run_stream_extract(streaming);
    }
    if (o.output.output.empty()) throw CLI::ValidationError("-o", "is required");
    // Every usage check first, so that a typo never costs a volume read.
    check_extraction_usage(first_iso(o.scene), o.volume, o.gradient);
    check_frame_options(o.scene);
    ExportOptions exp = resolve_export(o.output, false, o.report.json);
    const bool per_file = o.output.output.find("%d") != std::string::npos;
    const bool gltf = exp.format == ExportFormat::gltf || exp.format == ExportFormat::glb;
    if (o.scene.isos.size() > 1 && !gltf && !per_file)
        throw CLI::ValidationError("--iso",
                                   "several iso values need a glTF/GLB scene or -o with %d (e.g. out_%d.ply), "
                                   "one file per value");

    const Timer total;
    Progress progress(o.report);
    ExtractionInput in = read_extraction_input(o.volume, first_iso(o.scene), o.gradient, o.report.quiet, progress,
                                               "the surface is empty");
    Volume closed;
    const Volume& v = volume_to_extract(o.scene, in.loaded.volume, closed);
    const ChosenFilter& chosen = in.chosen;
    const GradientFilter& filter = chosen.filter;
    const std::vector<double> isos = resolve_isos(o.scene, in.loaded);
    MarchingCubesOptions mc;
    mc.threads = o.threads;
    mc.frame = o.frame;
    mc.region = resolve_region(o.scene.region, v.dims);
    const auto root = scene_root(o.scene, in.loaded, o.volume);

    progress.stage("marching cubes, " + filter.name);
    Timer t;
    std::optional<GradientField> field(std::in_place, v, filter);
    std::vector<Surface> surfaces;
    std::size_t fine_triangles = 0;
    double decimate_seconds = 0;
    MarchingCubesStats stats, sum;
    for (double iso : isos) {
        Surface s;
        s.iso = iso;
        s.mesh = marching_cubes(v, iso, *field, mc, &stats);
        sum.normals_seconds += stats.normals_seconds;
        sum.gradient_points += stats.gradient_points;
        if (o.scene.components.active())
            s.mesh = filter_components(s.mesh, o.scene.components, &s.components_before, &s.components_after);
        // Decimation collapses edges onto fine vertices, so each coarse vertex keeps the filter
        // normal evaluated where it lies (on the fine surface; the faces between may leave it).
        fine_triangles += s.mesh.triangle_count();
        if (!o.decimate.faces.empty() && s.mesh.triangle_count() > 0) {
            progress.stage("decimating to " + o.decimate.faces + " faces");
            DecimateOptions d;
            d.decimator = parse_decimator(o.decimate.decimator, "--decimator");
            d.threads = o.threads;
            DecimateStats ds;
            s.mesh = decimate(s.mesh, resolve_faces(o.decimate, s.mesh.triangle_count()), d, &ds);
            decimate_seconds += ds.seconds;
            if (!o.report.quiet) warn_shortfall(ds, iso);
            s.decimation = ds;
        }
        surfaces.push_back(std::move(s));
    }
    const double extract_seconds = t.seconds();
    // Writing needs the mesh and the volume's header only: the voxels (the file's mapping, a
    // reader's buffer) are freed before the write's buffers come, which made the write the job's
    // peak (MRbrain: volume + mesh + the PLY's 2 MiB of buffers; issue 16).
    field.reset();
    release_voxels(closed);
    release_voxels(in.loaded.volume);

    exp.metadata.unit = world_unit(o.scene, in.loaded, o.volume);
    exp.metadata.space = v.space;
    // Surface k as a named mesh of a scene, in its own colour.
    auto scene_mesh = [&](std::size_t k) {
        return SceneMesh{"iso " + format_number(surfaces[k].iso),
                         &surfaces[k].mesh,
                         nullptr,
                         nullptr,
                         surface_material(surfaces[k].mesh, surface_color(o.scene, k)),
                         surfaces[k].iso};
    };
    WrittenFile file = write_extraction(o.output.output, exp, in, progress, [&](const ExportOptions& e) {
        if (gltf && !per_file) {
            ExportOptions all = e;
            if (isos.size() > 1) all.metadata.iso.reset();  // each mesh carries its own
            Scene scene;
            scene.root = root;
            for (std::size_t k = 0; k < surfaces.size(); ++k) {
                scene.meshes.push_back(scene_mesh(k));
                surfaces[k].output = o.output.output;
            }
            write_scene(o.output.output, scene, all);
            return;
        }
        for (std::size_t k = 0; k < surfaces.size(); ++k) {
            ExportOptions one = e;
            one.metadata.iso = surfaces[k].iso;
            surfaces[k].output = output_of(o.output.output, k);
            if (gltf) {
                Scene scene;
                scene.root = root;
                scene.meshes.push_back(scene_mesh(k));
                write_scene(surfaces[k].output, scene, one);
            } else {
                write_mesh(surfaces[k].output, surfaces[k].mesh, one);
            }
        }
    });
    // A %d pattern names no file: the size is that of the one file written, if only one was.
    if (per_file) file.bytes = surfaces.size() == 1 ? file_bytes(surfaces[0].output) : std::nullopt;

    std::size_t vertices = 0, triangles = 0, before = 0, after = 0;
    for (const Surface& s : surfaces)
        vertices += s.mesh.vertex_count(), triangles += s.mesh.triangle_count(), before += s.components_before,
            after += s.components_after;
    if (o.report.json) {
        nlohmann::json j = extraction_json(in, file, extract_seconds, total.seconds());
        j["vertices"] = vertices;
        j["triangles"] = triangles;
        j["iso"] = isos.size() == 1 ? nlohmann::json(isos[0]) : nlohmann::json(isos);
        j["unit"] = exp.metadata.unit;
        j["root"] = gltf ? nlohmann::json(root) : nlohmann::json(nullptr);
        nlohmann::json list = nlohmann::json::array();
        for (const Surface& s : surfaces) {
            nlohmann::json e = {{"iso", s.iso},
                                {"vertices", s.mesh.vertex_count()},
                                {"triangles", s.mesh.triangle_count()},
                                {"output", s.output}};
            if (o.scene.components.active())
                e["components"] = {{"before", s.components_before}, {"after", s.components_after}};
            if (s.decimation) add_figures(e, decimation_figures(*s.decimation, "decimation."));
            list.push_back(e);
        }
        j["surfaces"] = list;
        if (o.scene.components.active()) j["components"] = {{"before", before}, {"after", after}};
        if (!o.scene.region.empty())
            j["region"] = {{"begin", mc.region.begin},
                           {"end",
                            {std::min(mc.region.end[0], v.dims[0]), std::min(mc.region.end[1], v.dims[1]),
                             std::min(mc.region.end[2], v.dims[2])}}};
        j["normals_seconds"] = sum.normals_seconds;
        j["page_faults"] = page_faults();
        j["gradient_points"] = sum.gradient_points;
        j["mode"] = "in-core";
        if (o.scene.close_handles > 0) j["close_handles"] = o.scene.close_handles;
        j["peak_bytes"] = peak_resident_bytes();
        if (!o.decimate.faces.empty()) {
            j["fine_triangles"] = fine_triangles;
            j["decimate_seconds"] = decimate_seconds;
            if (surfaces.size() == 1 && surfaces[0].decimation)
                add_figures(j, decimation_figures(*surfaces[0].decimation, "decimation."));
        }
        print_json(j);
        return;
    }
    if (is_stdout_path(o.output.output)) return;  // the file itself is on stdout
    print_output_field(file);
    for (const Surface& s : surfaces)
        print_field("surface",
                    std::to_string(s.mesh.vertex_count()) + " vertices, " + std::to_string(s.mesh.triangle_count()) +
                        " triangles at iso " + format_number(s.iso) +
                        (o.scene.components.active() ? ", " + std::to_string(s.components_after) + " of " +
                                                           std::to_string(s.components_before) + " pieces kept"
                                                     : std::string()));
    print_field("filter", filter.name);
    print_field("seconds", format_number(extract_seconds) + " extract (" + format_number(sum.normals_seconds) +
                               " normals), " + format_number(in.read_seconds) + " read, " +
                               format_number(file.seconds) + " write");
}

}  // namespace

void register_extract(CLI::App& app) {
    auto o = std::make_shared<ExtractOptions>();
    auto* cmd =
        app.add_subcommand("extract", "triangle meshes of iso-surfaces (marching cubes) to PLY or a glTF scene");
    add_volume_options(*cmd, o->volume);
    add_iso_list_option(*cmd, o->scene.isos);
    add_gradient_options(*cmd, o->gradient);
    add_export_options(*cmd, o->output, false);
    add_frame_options(*cmd, o->scene);
    add_surface_filter_options(*cmd, o->scene);
    add_threads_option(*cmd, o->threads);
    add_frame_option(*cmd, o->frame);
    add_decimate_options(*cmd, o->decimate, "");
    add_stream_options(*cmd, o->stream);
    cmd->get_option("-o")->required(false);  // --block writes into --parts instead
    add_output_options(*cmd, o->report);
    cmd->callback([o] { run_extract(*o); });
}

}  // namespace isokit::cli
