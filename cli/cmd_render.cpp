// isokit render MESH_OR_VOLUME -o OUT.png: a ray-traced preview (Embree) of a mesh or point file
// (every mesh of a glTF scene in its material's colour, normal maps decoded as glTF clients do), or
// of a volume's iso-surfaces extracted on the spot (marching cubes, or dividing cubes with
// --points), optionally in false colour by the normals' angular error.
#include <memory>

#include "auto_gradient.hpp"
#include "commands.hpp"
#include "file_surfaces.hpp"
#include "isokit/error.hpp"
#include "isokit/export/mesh_io.hpp"
#include "isokit/export/scene.hpp"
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
#include "scene_options.hpp"
#include "view_options.hpp"

namespace isokit::cli {

namespace {

struct RenderCliOptions {
    VolumeOptions volume;
    GradientOptions gradient;
    ViewOptions view;
    OutputOptions report;
    std::vector<double> isos;
    std::string output;
    std::string output_normals;  // --output-normals FILE.pfm
    bool no_normal_map = false;
    float opacity = 0.4f;  // of the outer surfaces of a multi-iso render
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

// What gets rendered: meshes or points, and the per-vertex error if asked for.
struct Geometry {
    std::vector<Surface> surfaces;
    PointCloud points;
    bool is_points = false;
    std::optional<NormalErrors> point_error;  // with --color-by error and --points
    std::string source, filter;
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
        g.surfaces = file_surfaces(o.volume.spec, std::move(file), !o.no_normal_map, PartFrame::scene);
    }
    return g;
}

double diagonal(const std::vector<Vec3f>& positions) {
    const Bounds b = bounds_of(positions);
    return b.valid ? length(b.hi - b.lo) : 0.0;
}

Geometry from_volume(const RenderCliOptions& o, Progress& progress) {
    const std::optional<double> first = o.isos.empty() ? std::nullopt : std::optional<double>(o.isos[0]);
    const ExtractionInput in = read_extraction_input(o.volume, first, o.gradient, o.report.quiet, progress,
                                                     "the image shows only the background");
    const Volume& v = in.loaded.volume;
    SceneOptions scene_options;
    scene_options.isos = o.isos;
    const std::vector<double> isos = resolve_isos(scene_options, in.loaded);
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
        g.points = dividing_cubes(v, isos[0], field, dc);
        g.is_points = true;
        if (against) {
            progress.stage("angular error");
            g.point_error = normal_errors(g.points.positions, g.points.normals, against, o.threads);
        }
        return g;
    }
    for (std::size_t k = 0; k < isos.size(); ++k) {
        progress.stage("marching cubes, " + g.filter + (isos.size() > 1 ? ", iso " + format_number(isos[k]) : ""));
        MarchingCubesOptions mc;
        mc.threads = o.threads;
        mc.frame = o.frame;
        Surface s;
        s.iso = isos[k];
        s.name = "iso " + format_number(isos[k]);
        s.mesh = marching_cubes(v, isos[k], field, mc);
        // One surface keeps the renderer's own colour; a scene takes the palette its glTF export uses.
        if (isos.size() > 1) s.color = linear_rgb(palette_color(k));
        if (against) {
            progress.stage("angular error");
            s.error = normal_errors(s.mesh.positions, s.mesh.normals, against, o.threads);
        }
        g.surfaces.push_back(std::move(s));
    }
    // Nested surfaces hide each other: all but the innermost (the smallest) become translucent.
    if (g.surfaces.size() > 1) {
        // An empty surface (an iso value outside the range) is nobody's inside.
        std::size_t inner = 0;
        for (std::size_t k = 1; k < g.surfaces.size(); ++k) {
            const double d = diagonal(g.surfaces[k].mesh.positions), best = diagonal(g.surfaces[inner].mesh.positions);
            if (d > 0 && (best == 0 || d < best)) inner = k;
        }
        for (std::size_t k = 0; k < g.surfaces.size(); ++k)
            if (k != inner) g.surfaces[k].opacity = o.opacity;
    }
    return g;
}

void run_render(const RenderCliOptions& o) {
    const bool mesh_file = is_mesh_file(o.volume.spec);
    ResolvedView view = resolve_view(o.view, o.threads);
    if (mesh_file) {
        if (o.color_by == "error")
            throw CLI::ValidationError("--color-by", "error needs a volume to measure against, not a mesh file");
        if (!o.isos.empty()) throw CLI::ValidationError("--iso", "applies to volumes, not to a mesh file");
        if (o.points) throw CLI::ValidationError("--points", "applies to volumes; point files render as points anyway");
    } else {
        check_extraction_usage(o.isos.empty() ? std::nullopt : std::optional<double>(o.isos[0]), o.volume, o.gradient);
        if (!o.reference.empty()) (void)make_filter(parse_filter_option("--reference", o.reference));
        if (o.no_normal_map)
            throw CLI::ValidationError("--no-normal-map", "applies to glTF files with a normal map, not to volumes");
        if (o.points && o.isos.size() > 1)
            throw CLI::ValidationError("--iso", "--points renders one iso value, not a list");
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
    bool any_map = false;
    if (g.is_points) {
        scene.add_points(g.points,
                         g.point_error ? std::span<const float>(g.point_error->degrees) : std::span<const float>{});
    } else {
        for (Surface& s : g.surfaces) {
            any_map = any_map || s.normal_map.has_value();
            add_surface(scene, s);
        }
    }
    scene.commit(o.threads);

    progress.stage("rendering " + o.view.size);
    const render::Camera camera =
        render::fit_camera(scene.bounds(), view.camera, view.render.width, view.render.height);
    render::RenderStats stats;
    const render::Image image = render::render_image(scene, camera, view.render, &stats);
    std::optional<render::NormalImage> normals;
    if (!o.output_normals.empty()) normals = render::render_normals(scene, camera, view.render);
    progress.stage("writing " + o.output);
    render::write_png(image, o.output);
    if (normals) render::write_pfm(*normals, o.output_normals);
    progress.finish();

    // No statistics for an empty surface, or one without a vertex to measure (not an error of 0).
    std::vector<double> all_errors;
    std::size_t count = g.is_points ? g.points.size() : 0;
    for (const Surface& s : g.surfaces) count += s.mesh.triangle_count();
    if (g.point_error) all_errors.assign(g.point_error->degrees.begin(), g.point_error->degrees.end());
    for (const Surface& s : g.surfaces)
        if (s.error) all_errors.insert(all_errors.end(), s.error->degrees.begin(), s.error->degrees.end());
    // One surface reports its exact statistics; several pool their per-vertex angles.
    std::optional<AngularErrorStats> es;
    if (g.point_error && g.point_error->stats.count > 0) es = g.point_error->stats;
    else if (g.surfaces.size() == 1 && g.surfaces[0].error && g.surfaces[0].error->stats.count > 0)
        es = g.surfaces[0].error->stats;
    else if (g.surfaces.size() > 1 && !all_errors.empty()) es = summarize(all_errors);
    if (o.report.json) {
        nlohmann::json j;
        j["output"] = o.output;
        if (normals) j["output_normals"] = o.output_normals;
        j["width"] = image.width;
        j["height"] = image.height;
        j["source"] = g.source;
        if (!g.filter.empty()) j["filter"] = g.filter;
        j[g.is_points ? "points" : "triangles"] = count;
        if (!g.is_points) {
            j["surfaces"] = nlohmann::json::array();
            for (const Surface& s : g.surfaces) {
                nlohmann::json e = {{"name", s.name},
                                    {"vertices", s.mesh.positions.size()},
                                    {"triangles", s.mesh.triangle_count()},
                                    {"normal_map", s.normal_map.has_value()},
                                    {"opacity", s.opacity}};
                if (s.iso) e["iso"] = *s.iso;
                j["surfaces"].push_back(e);
            }
            j["normal_map"] = any_map;
        }
        j["bvh_seconds"] = scene.build_seconds();
        j["render_seconds"] = stats.seconds;
        j["primary_rays"] = stats.primary_rays;
        j["shadow_rays"] = stats.shadow_rays;
        j["rays_per_second"] = stats.seconds > 0 ? (stats.primary_rays + stats.shadow_rays) / stats.seconds : 0.0;
        j["total_seconds"] = total.seconds();
        if (es) j["error"] = {{"mean", es->mean}, {"rms", es->rms}, {"p95", es->p95}, {"max", es->max}};
        print_json(j);
        return;
    }
    print_field("output", o.output + " (" + std::to_string(image.width) + "x" + std::to_string(image.height) + ")");
    print_field(g.is_points ? "points" : "triangles", std::to_string(count));
    if (g.surfaces.size() > 1 || any_map)
        for (const Surface& s : g.surfaces)
            print_field(s.name.empty() ? "mesh" : s.name, std::to_string(s.mesh.triangle_count()) + " triangles" +
                                                              (s.normal_map ? ", normal map" : "") +
                                                              (s.opacity < 1 ? ", translucent" : ""));
    print_field("seconds", format_number(scene.build_seconds()) + " BVH, " + format_number(stats.seconds) +
                               " render, " + format_number(total.seconds()) + " total");
    if (es)
        print_field("angular error", "mean " + format_number(es->mean) + ", p95 " + format_number(es->p95) + ", max " +
                                         format_number(es->max) + " degrees");
}

}  // namespace

void register_render(CLI::App& app) {
    auto o = std::make_shared<RenderCliOptions>();
    auto* cmd = app.add_subcommand(
        "render",
        "ray-traced PNG preview of a mesh/point file (.ply, .glb, .gltf; normal maps decoded) or of a volume's "
        "iso-surfaces");
    add_volume_options(*cmd, o->volume);
    add_iso_list_option(*cmd, o->isos);
    add_gradient_options(*cmd, o->gradient);
    cmd->add_option("-o,--output", o->output, "output image, PNG")->required();
    cmd->add_option("--output-normals", o->output_normals,
                    "also write the per-pixel shading normals (after any normal map; world frame, zero on the "
                    "background) as a float image, PFM");
    cmd->add_flag("--no-normal-map", o->no_normal_map,
                  "glTF files: shade with the interpolated vertex normals, ignoring materials' normal maps");
    cmd->add_option("--opacity", o->opacity,
                    "several iso values: opacity of every surface but the innermost (1: opaque)")
        ->check(CLI::Range(0.01f, 1.0f))
        ->capture_default_str();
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
