// isokit render MESH_OR_VOLUME -o OUT.png: a ray-traced preview (Embree) of a mesh or point file,
// or of a volume's iso-surface extracted on the spot (marching cubes, or dividing cubes with
// --points), optionally in false colour by the normals' angular error.
#include <memory>

#include "auto_gradient.hpp"
#include "commands.hpp"
#include "isokit/error.hpp"
#include "isokit/export/mesh_io.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/metrics/normal_error.hpp"
#include "isokit/metrics/timer.hpp"
#include "isokit/render/point_spacing.hpp"
#include "isokit/render/render.hpp"
#include "isokit/surface/dividing_cubes.hpp"
#include "isokit/surface/marching_cubes.hpp"
#include "isokit/world_frame.hpp"
#include "options.hpp"
#include "progress.hpp"
#include "report.hpp"
#include "view_options.hpp"

namespace isokit::cli {

namespace {

struct RenderCliOptions {
    VolumeOptions volume;
    GradientOptions gradient;
    ViewOptions view;
    OutputOptions report;
    std::optional<double> iso;
    std::string output;
    bool points = false;
    double point_spacing = 0;
    std::string color_by = "none";
    std::string reference;
    int threads = 0;
    Frame frame = Frame::world;
};

bool is_mesh_file(const std::string& path) {
    for (const char* ext : {".ply", ".glb", ".gltf", ".PLY", ".GLB", ".GLTF"}) {
        const std::string e = ext;
        if (path.size() > e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0) return true;
    }
    return false;
}

// What gets rendered: a mesh or points, and the per-vertex error if asked for.
struct Geometry {
    TriangleMesh mesh;
    PointCloud points;
    bool is_points = false;
    std::optional<NormalErrors> error;  // with --color-by error
    std::string source, filter;
    double iso = 0;
};

Geometry from_file(const RenderCliOptions& o) {
    MeshFile file = read_mesh_file(o.volume.spec);
    Geometry g;
    g.source = o.volume.spec;
    g.is_points = file.points;
    if (file.points) {
        g.points.positions = std::move(file.mesh.positions);
        g.points.normals = std::move(file.mesh.normals);
        g.points.spacing = o.point_spacing > 0 ? o.point_spacing : render::estimate_point_spacing(g.points.positions);
        if (g.points.normals.size() != g.points.positions.size())
            throw Error(o.volume.spec + ": the points carry no normals; the renderer shades discs by their normals");
    } else {
        g.mesh = std::move(file.mesh);
    }
    return g;
}

Geometry from_volume(const RenderCliOptions& o, Progress& progress) {
    const ExtractionInput in = read_extraction_input(o.volume, o.iso, o.gradient, o.report.quiet, progress,
                                                     "the image shows only the background");
    const Volume& v = in.loaded.volume;
    // What the error is measured against: --reference, a filter spec of its own (it inherits none of
    // the --gradient options), else the sample's exact gradient.
    std::optional<GradientField> reference;
    GradientFunction against;
    if (o.color_by == "error") {
        if (!o.reference.empty()) {
            reference.emplace(v, make_filter(parse_filter_option("--reference", o.reference)));
            against = [&](const Vec3& p) { return reference->interpolate(p); };
        } else if (in.loaded.truth) {
            against = in.loaded.truth->gradient;
        } else {
            throw CLI::ValidationError("--color-by",
                                       "error needs the true gradient (a sample:...) or --reference FILTER");
        }
        // Both are known in the volume's index frame; the surface is in o.frame.
        if (o.frame == Frame::world) against = world_gradient(v, against);
    }
    Geometry g;
    g.iso = in.iso;
    g.source = v.source;
    g.filter = in.chosen.filter.name;
    const GradientField field(v, in.chosen.filter);
    if (o.points) {
        progress.stage("dividing cubes, " + g.filter);
        DividingCubesOptions dc;
        dc.spacing = o.point_spacing;
        if (o.point_spacing == 0) {
            const ResolvedView view = resolve_view(o.view, o.threads);
            dc.image_size = std::max(view.render.width, view.render.height);  // dense enough to close the image
        }
        dc.threads = o.threads;
        dc.max_bytes = o.volume.max_memory;
        dc.frame = o.frame;
        g.points = dividing_cubes(v, g.iso, field, dc);
        g.is_points = true;
    } else {
        progress.stage("marching cubes, " + g.filter);
        MarchingCubesOptions mc;
        mc.threads = o.threads;
        mc.frame = o.frame;
        g.mesh = marching_cubes(v, g.iso, field, mc);
    }
    if (against) {
        progress.stage("angular error");
        g.error = g.is_points ? normal_errors(g.points.positions, g.points.normals, against, o.threads)
                              : normal_errors(g.mesh.positions, g.mesh.normals, against, o.threads);
    }
    return g;
}

void run_render(const RenderCliOptions& o) {
    const bool mesh_file = is_mesh_file(o.volume.spec);
    ResolvedView view = resolve_view(o.view, o.threads);
    if (mesh_file) {
        if (o.color_by == "error")
            throw CLI::ValidationError("--color-by", "error needs a volume to measure against, not a mesh file");
        if (o.iso) throw CLI::ValidationError("--iso", "applies to volumes, not to a mesh file");
        if (o.points) throw CLI::ValidationError("--points", "applies to volumes; point files render as points anyway");
    } else {
        check_extraction_usage(o.iso, o.volume, o.gradient);
        if (!o.reference.empty()) (void)make_filter(parse_filter_option("--reference", o.reference));
    }
    if (!o.reference.empty() && o.color_by != "error")
        throw CLI::ValidationError("--reference", "only applies with --color-by error");

    const Timer total;
    Progress progress(o.report);
    Geometry g;
    if (mesh_file) {
        progress.stage("reading " + o.volume.spec);
        g = from_file(o);
    } else {
        g = from_volume(o, progress);
    }

    progress.stage("building the BVH");
    const render::Device device;
    render::Scene scene(device);
    const std::vector<float> no_scalars;
    const std::vector<float>& scalars = g.error ? g.error->degrees : no_scalars;
    if (g.is_points) scene.add_points(g.points, scalars);
    else scene.add_mesh(g.mesh, scalars);
    scene.commit(o.threads);

    progress.stage("rendering " + o.view.size);
    const render::Camera camera =
        render::fit_camera(scene.bounds(), view.camera, view.render.width, view.render.height);
    render::RenderStats stats;
    const render::Image image = render::render_image(scene, camera, view.render, &stats);
    progress.stage("writing " + o.output);
    render::write_png(image, o.output);
    progress.finish();

    // No statistics for an empty surface, or one without a vertex to measure (not an error of 0).
    const bool has_error = g.error && g.error->stats.count > 0;
    const AngularErrorStats es = has_error ? g.error->stats : AngularErrorStats{};
    const std::size_t count = g.is_points ? g.points.size() : g.mesh.triangle_count();
    if (o.report.json) {
        nlohmann::json j;
        j["output"] = o.output;
        j["width"] = image.width;
        j["height"] = image.height;
        j["source"] = g.source;
        if (!g.filter.empty()) j["filter"] = g.filter;
        j[g.is_points ? "points" : "triangles"] = count;
        j["bvh_seconds"] = scene.build_seconds();
        j["render_seconds"] = stats.seconds;
        j["primary_rays"] = stats.primary_rays;
        j["shadow_rays"] = stats.shadow_rays;
        j["rays_per_second"] = stats.seconds > 0 ? (stats.primary_rays + stats.shadow_rays) / stats.seconds : 0.0;
        j["total_seconds"] = total.seconds();
        if (has_error) j["error"] = {{"mean", es.mean}, {"rms", es.rms}, {"p95", es.p95}, {"max", es.max}};
        print_json(j);
        return;
    }
    print_field("output", o.output + " (" + std::to_string(image.width) + "x" + std::to_string(image.height) + ")");
    print_field(g.is_points ? "points" : "triangles", std::to_string(count));
    print_field("seconds", format_number(scene.build_seconds()) + " BVH, " + format_number(stats.seconds) +
                               " render, " + format_number(total.seconds()) + " total");
    if (has_error)
        print_field("angular error", "mean " + format_number(es.mean) + ", p95 " + format_number(es.p95) + ", max " +
                                         format_number(es.max) + " degrees");
}

}  // namespace

void register_render(CLI::App& app) {
    auto o = std::make_shared<RenderCliOptions>();
    auto* cmd = app.add_subcommand(
        "render", "ray-traced PNG preview of a mesh/point file (.ply, .glb, .gltf) or of a volume's iso-surface");
    add_volume_options(*cmd, o->volume);
    add_iso_option(*cmd, o->iso);
    add_gradient_options(*cmd, o->gradient);
    cmd->add_option("-o,--output", o->output, "output image, PNG")->required();
    add_view_options(*cmd, o->view, "800x800");
    cmd->add_flag("--points", o->points, "extract oriented points (dividing cubes) and render them as discs");
    cmd->add_option("--point-spacing", o->point_spacing,
                    "distance between points (disc size); 0: from the image size, or estimated for point files")
        ->check(finite_non_negative());
    cmd->add_option("--color-by", o->color_by, "false colour: none, or error (angular error of the normals)")
        ->check(CLI::IsMember({"none", "error"}))
        ->capture_default_str();
    cmd->add_option("--reference", o->reference, "with --color-by error: measure against this filter, not the truth")
        ->check(CLI::Validator(
            [](std::string& s) -> std::string {
                try {
                    (void)parse_filter(s);
                } catch (const Error& e) {
                    return e.what();
                }
                return {};
            },
            "FILTER", "filter"));
    add_threads_option(*cmd, o->threads);
    add_frame_option(*cmd, o->frame);
    add_output_options(*cmd, o->report);
    cmd->callback([o] { run_render(*o); });
}

}  // namespace isokit::cli
