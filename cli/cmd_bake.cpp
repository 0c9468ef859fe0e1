// isokit bake VOLUME -o OUT.glb|OUT.gltf: a decimated mesh carrying the filter's normals in a
// tangent-space normal map (the library's bake_surface), written as a glTF scene.
#include <filesystem>
#include <memory>
#include <string_view>
#include <utility>

#include "auto_gradient.hpp"
#include "commands.hpp"
#include "decimate_options.hpp"
#include "isokit/bake/bake_pipeline.hpp"
#include "isokit/error.hpp"
#include "isokit/export/scene.hpp"
#include "isokit/metrics/timer.hpp"
#include "options.hpp"
#include "progress.hpp"
#include "report.hpp"
#include "scene_options.hpp"

namespace isokit::cli {

namespace {

struct BakeCliOptions {
    VolumeOptions volume;
    GradientOptions gradient;
    ExportCliOptions output;
    OutputOptions report;
    SceneOptions scene;  // --unit, --up, --colors (the material's base colour)
    DecimateCliOptions decimate;
    std::optional<double> iso;
    std::string texture_size = "auto";
    int supersample = 2;
    int threads = 0;
};

// BakePipelineOptions fields and the flags that set them.
constexpr std::pair<std::string_view, std::string_view> kBakeFlags[] = {
    {"faces", "--faces"}, {"texture_size", "--texture-size"}, {"supersample", "--supersample"}};

nlohmann::json stats_json(const AngularErrorStats& s) { return {{"mean", s.mean}, {"p95", s.p95}}; }

void run_bake(const BakeCliOptions& o) {
    require_iso_for_files(o.iso, o.volume);
    check_frame_options(o.scene);
    if (!is_auto_gradient(o.gradient)) (void)build_filter(o.gradient);
    ExportOptions exp = resolve_export(o.output, false, o.report.json);
    if (exp.format != ExportFormat::glb && exp.format != ExportFormat::gltf)
        throw CLI::ValidationError("--output", "bake writes glTF: use .glb or .gltf");
    BakePipelineOptions bo;
    try {
        bo.faces = parse_face_target(o.decimate.faces, "--faces");
        bo.decimate.decimator = parse_decimator(o.decimate.decimator, "--decimator");
        bo.texture_size = parse_texture_size(o.texture_size, "--texture-size");
    } catch (const Error& e) {
        throw CLI::ValidationError(e.what());
    }
    bo.supersample = o.supersample;
    bo.threads = o.threads;

    const Timer total;
    Progress progress(o.report);
    const ExtractionInput in =
        read_extraction_input(o.volume, o.iso, o.gradient, o.report.quiet, progress, "the surface is empty");
    const Volume& v = in.loaded.volume;
    if (in.loaded.truth) {
        const AnalyticField truth = *in.loaded.truth;
        bo.truth = [truth](const Vec3& p) {
            const Vec3 g = truth.gradient(p);
            const double l = length(g);
            return l > 0 ? (-1.0 / l) * g : Vec3{0, 0, 0};
        };
    }
    progress.stage("baking, " + in.chosen.filter.name);
    const GradientField field(v, in.chosen.filter);
    BakeResult r;
    try {
        r = bake_surface(v, in.iso, field, bo);
    } catch (const Error& e) {
        // An option that does not fit the surface or the machine: the library names its field, the
        // user typed the flag.
        const std::string m = e.what();
        for (const auto& [name, flag] : kBakeFlags)
            if (m.starts_with(std::string(name) + ": "))
                throw CLI::ValidationError(std::string(flag) + m.substr(name.size()));
        throw;
    }
    if (r.fine_triangles == 0 && !o.report.quiet) warn("the surface is empty: writing an empty scene");

    progress.stage("writing " + o.output.output);
    Timer t;
    record_extraction(exp, v.source, in.iso, in.chosen);
    exp.metadata.unit = world_unit(o.scene, in.loaded, o.volume);
    exp.metadata.space = v.space;
    auto& fig = exp.metadata.figures;
    fig = {{"fine_triangles", double(r.fine_triangles)},
           {"faces", double(r.atlas.mesh.triangle_count())},
           {"texture_size", double(r.atlas.texture_size)},
           {"supersample", double(o.supersample)}};
    if (r.error.samples) {
        fig.push_back({"bake_error_mean", r.error.error.mean});
        fig.push_back({"bake_error_p95", r.error.error.p95});
        fig.push_back({"bake_error_without_map_mean", r.error.error_without_map.mean});
        fig.push_back({"bake_error_without_map_p95", r.error.error_without_map.p95});
    }
    Scene scene;
    scene.root = scene_root(o.scene, in.loaded, o.volume);
    SceneMesh sm;
    sm.name = "iso " + format_number(in.iso);
    sm.mesh = &r.atlas.mesh;
    sm.iso = in.iso;
    if (r.atlas.mesh.triangle_count()) {
        sm.texcoords = &r.atlas.uvs;
        sm.tangents = &r.tangents;
        sm.material = surface_material(r.atlas.mesh, surface_color(o.scene, 0), "baked normals");
        sm.material.normal_texture_png = r.png;
    }
    scene.meshes.push_back(sm);
    write_scene(o.output.output, scene, exp);
    const double write_seconds = t.seconds();
    progress.finish();

    const std::size_t faces = r.atlas.mesh.triangle_count();
    if (o.report.json) {
        nlohmann::json j;
        j["output"] = o.output.output;
        j["volume"] = v.source;
        j["iso"] = in.iso;
        j["filter"] = in.chosen.filter.name;
        j["decimator"] = o.decimate.decimator;
        j["faces"] = faces;
        j["vertices"] = r.atlas.mesh.vertex_count();
        j["fine_triangles"] = r.fine_triangles;
        j["texture_size"] = r.atlas.texture_size;
        j["supersample"] = o.supersample;
        j["charts"] = r.atlas.charts;
        j["atlas_fill"] = r.atlas.fill;
        j["search_distance"] = r.search_distance;
        j["max_offset"] = r.bake.max_offset;
        j["misses"] = r.bake.misses;
        j["error_samples"] = r.error.samples;
        j["read_seconds"] = in.read_seconds;
        j["seconds"] = total.seconds();
        j["stages"] = {{"extract", r.seconds.extract}, {"decimate", r.seconds.decimate},
                       {"atlas", r.seconds.atlas},     {"tangents", r.seconds.tangents},
                       {"bake", r.seconds.bake},       {"measure", r.seconds.measure},
                       {"write", write_seconds}};
        const bool measured = r.error.samples > 0;
        j["error"] = measured ? stats_json(r.error.error) : nlohmann::json(nullptr);
        j["error_without_map"] = measured ? stats_json(r.error.error_without_map) : nlohmann::json(nullptr);
        if (r.error.truth_error && measured) {
            j["truth_error"] = stats_json(*r.error.truth_error);
            j["truth_error_without_map"] = stats_json(*r.error.truth_error_without_map);
        }
        if (r.fine_truth_error) j["fine_truth_error"] = stats_json(*r.fine_truth_error);
        print_json(j);
        return;
    }
    if (is_stdout_path(o.output.output)) return;
    print_field("output", o.output.output);
    print_field("mesh", std::to_string(faces) + " faces, " + std::to_string(r.atlas.mesh.vertex_count()) +
                            " vertices (from " + std::to_string(r.fine_triangles) + " triangles)");
    print_field("texture", std::to_string(r.atlas.texture_size) + "^2, " + std::to_string(r.atlas.charts) +
                               " charts, " + format_number(100 * r.atlas.fill) + " % filled");
    if (r.error.samples) {
        print_field("error", format_number(r.error.error.mean) + " deg mean, " + format_number(r.error.error.p95) +
                                 " p95 (without the map " + format_number(r.error.error_without_map.mean) + ", " +
                                 format_number(r.error.error_without_map.p95) + ")");
    }
    print_field("seconds", format_number(total.seconds()));
}

}  // namespace

void register_bake(CLI::App& app) {
    auto o = std::make_shared<BakeCliOptions>();
    auto* cmd =
        app.add_subcommand("bake", "decimated mesh + tangent-space normal map of the filter's normals, to glTF");
    add_volume_options(*cmd, o->volume);
    add_iso_option(*cmd, o->iso);
    add_gradient_options(*cmd, o->gradient);
    add_export_options(*cmd, o->output, false);
    add_threads_option(*cmd, o->threads);
    add_frame_options(*cmd, o->scene);
    add_decimate_options(*cmd, o->decimate, "1%");
    cmd->add_option("--texture-size", o->texture_size,
                    "normal map side in texels: a power of two, or auto (about two texels per voxel spacing)")
        ->capture_default_str();
    cmd->add_option("--supersample", o->supersample, "K x K samples per texel")
        ->check(CLI::Range(1, 8))
        ->capture_default_str();
    add_output_options(*cmd, o->report);
    cmd->callback([o] { run_bake(*o); });
}

}  // namespace isokit::cli
