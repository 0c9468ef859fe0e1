// isokit bake VOLUME [--iso V1,V2,...] -o OUT.glb|OUT.gltf: per iso value a decimated mesh carrying
// the filter's normals in a tangent-space normal map (the library's bake_surface), written as one
// glTF scene (a named mesh, its own atlas, tangents and material per surface).
#include <filesystem>
#include <memory>
#include <string_view>
#include <utility>

#include "auto_gradient.hpp"
#include "commands.hpp"
#include "decimate_options.hpp"
#include "isokit/bake/bake_figures.hpp"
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
    SceneOptions scene;  // --iso list, --unit, --up, --colors, --region, --largest, --min-triangles
    DecimateCliOptions decimate;
    std::string texture_size = "auto";
    int supersample = 2;
    int threads = 0;
};

// BakePipelineOptions fields and the flags that set them.
constexpr std::pair<std::string_view, std::string_view> kBakeFlags[] = {
    {"faces", "--faces"}, {"texture_size", "--texture-size"}, {"supersample", "--supersample"}};

// One surface's figures: the JSON keys of issue 18 (one iso: also the top level of the report).
nlohmann::json surface_json(double iso, const BakeResult& r) {
    nlohmann::json j;
    j["iso"] = iso;
    add_figures(j, bake_figures(r));
    return j;
}

void run_bake(const BakeCliOptions& o) {
    check_extraction_usage(first_iso(o.scene), o.volume, o.gradient);
    check_frame_options(o.scene);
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
    bo.components = o.scene.components;

    const Timer total;
    Progress progress(o.report);
    const ExtractionInput in = read_extraction_input(o.volume, first_iso(o.scene), o.gradient, o.report.quiet, progress,
                                                     "the surface is empty");
    Volume closed;
    const Volume& v = volume_to_extract(o.scene, in.loaded.volume, closed);
    const std::vector<double> isos = resolve_isos(o.scene, in.loaded);
    bo.region = resolve_region(o.scene.region, v.dims);
    if (in.loaded.truth) {
        const AnalyticField truth = *in.loaded.truth;
        bo.truth = [truth](const Vec3& p) {
            const Vec3 g = truth.gradient(p);
            const double l = length(g);
            return l > 0 ? (-1.0 / l) * g : Vec3{0, 0, 0};
        };
    }
    const GradientField field(v, in.chosen.filter);
    std::vector<BakeResult> baked(isos.size());
    for (std::size_t k = 0; k < isos.size(); ++k) {
        progress.stage("baking iso " + format_number(isos[k]) + ", " + in.chosen.filter.name);
        try {
            baked[k] = bake_surface(v, isos[k], field, bo);
        } catch (const Error& e) {
            // An option that does not fit the surface or the machine: the library names its field,
            // the user typed the flag.
            const std::string m = e.what();
            for (const auto& [name, flag] : kBakeFlags)
                if (m.starts_with(std::string(name) + ": "))
                    throw CLI::ValidationError(std::string(flag) + m.substr(name.size()));
            throw;
        }
        if (baked[k].fine_triangles == 0 && !o.report.quiet)
            warn("the surface at iso " + format_number(isos[k]) + " is empty: its mesh is left out of the scene");
        else if (!o.report.quiet) warn_shortfall(baked[k].decimation, isos[k]);
    }

    progress.stage("writing " + o.output.output);
    Timer t;
    record_extraction(exp, v.source, isos[0], in.chosen);
    if (isos.size() > 1) exp.metadata.iso.reset();  // each mesh carries its own
    exp.metadata.unit = world_unit(o.scene, in.loaded, o.volume);
    exp.metadata.space = v.space;
    auto& fig = exp.metadata.figures;
    fig = {{"supersample", double(o.supersample)}};
    Scene scene;
    scene.root = scene_root(o.scene, in.loaded, o.volume);
    for (std::size_t k = 0; k < isos.size(); ++k) {
        const BakeResult& r = baked[k];
        // One iso keeps the plain names; a list numbers them per surface.
        const std::string at = isos.size() > 1 ? "_" + std::to_string(k) : std::string();
        for (auto& f : bake_file_figures(r, at)) fig.push_back(std::move(f));
        SceneMesh sm;
        sm.name = "iso " + format_number(isos[k]);
        sm.mesh = &r.atlas.mesh;
        sm.iso = isos[k];
        if (r.atlas.mesh.triangle_count()) {
            sm.texcoords = &r.atlas.uvs;
            sm.tangents = &r.tangents;
            sm.material = surface_material(r.atlas.mesh, surface_color(o.scene, k), "baked normals " + sm.name);
            sm.material.normal_texture_png = r.png;
        }
        scene.meshes.push_back(sm);
    }
    write_scene(o.output.output, scene, exp);
    const double write_seconds = t.seconds();
    progress.finish();

    const bool components = o.scene.components.active();
    if (o.report.json) {
        nlohmann::json j;
        if (isos.size() == 1) {
            j = surface_json(isos[0], baked[0]);
        } else {
            // Sums over the surfaces; the per-surface figures (maps, errors) are in `surfaces`.
            std::size_t faces = 0, vertices = 0, fine = 0, charts = 0;
            for (const BakeResult& r : baked)
                faces += r.atlas.mesh.triangle_count(), vertices += r.atlas.mesh.vertex_count(),
                    fine += r.fine_triangles, charts += std::size_t(r.atlas.charts);
            j = {{"iso", isos}, {"faces", faces}, {"vertices", vertices}, {"fine_triangles", fine}, {"charts", charts}};
        }
        nlohmann::json list = nlohmann::json::array();
        for (std::size_t k = 0; k < isos.size(); ++k) list.push_back(surface_json(isos[k], baked[k]));
        j["surfaces"] = list;
        j["output"] = o.output.output;
        j["volume"] = v.source;
        j["filter"] = in.chosen.filter.name;
        j["decimator"] = o.decimate.decimator;
        j["supersample"] = o.supersample;
        if (o.scene.close_handles > 0) j["close_handles"] = o.scene.close_handles;
        j["read_seconds"] = in.read_seconds;
        j["seconds"] = total.seconds();
        // Each stage summed over the surfaces, and the writing of the file.
        nlohmann::json stages = nlohmann::json::object();
        for (const nlohmann::json& surface : list)
            for (const auto& [stage, seconds] : surface["stages"].items())
                stages[stage] = stages.value(stage, 0.0) + seconds.get<double>();
        stages["write"] = write_seconds;
        j["stages"] = stages;
        print_json(j);
        return;
    }
    if (is_stdout_path(o.output.output)) return;
    print_field("output", o.output.output);
    for (std::size_t k = 0; k < isos.size(); ++k) {
        const BakeResult& r = baked[k];
        const std::size_t faces = r.atlas.mesh.triangle_count();
        print_field("mesh", std::to_string(faces) + " faces, " + std::to_string(r.atlas.mesh.vertex_count()) +
                                " vertices (from " + std::to_string(r.fine_triangles) + " triangles; " +
                                std::to_string(r.decimation.target_faces) + " asked for, floor " +
                                std::to_string(r.decimation.floor_faces) + ") at iso " + format_number(isos[k]) +
                                (components ? ", " + std::to_string(r.components_after) + " of " +
                                                  std::to_string(r.components_before) + " pieces kept"
                                            : std::string()));
        print_field("texture", std::to_string(r.atlas.texture_size) + "^2, " + std::to_string(r.atlas.charts) +
                                   " charts, " + format_number(100 * r.atlas.fill) + " % filled");
        if (r.error.samples) {
            print_field("error", format_number(r.error.error.mean) + " deg mean, " + format_number(r.error.error.p95) +
                                     " p95 (without the map " + format_number(r.error.error_without_map.mean) + ", " +
                                     format_number(r.error.error_without_map.p95) + ")");
        }
    }
    print_field("seconds", format_number(total.seconds()));
}

}  // namespace

void register_bake(CLI::App& app) {
    auto o = std::make_shared<BakeCliOptions>();
    auto* cmd =
        app.add_subcommand("bake", "decimated mesh + tangent-space normal map of the filter's normals, to glTF");
    add_volume_options(*cmd, o->volume);
    add_iso_list_option(*cmd, o->scene.isos);
    add_gradient_options(*cmd, o->gradient);
    add_export_options(*cmd, o->output, false);
    add_threads_option(*cmd, o->threads);
    add_frame_options(*cmd, o->scene);
    add_surface_filter_options(*cmd, o->scene);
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
