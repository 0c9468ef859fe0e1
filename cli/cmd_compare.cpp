// isokit compare VOLUME --iso V --filters central,goss:4,goss:8,goss:16 -o DIR: extracts the
// iso-surface once with every filter's normals (the surface does not depend on the filter: one
// classification, one set of vertices and triangles, one BVH), renders each filter's shading of it
// from the same camera and writes a
// report folder: per-filter images, a labelled side-by-side grid, error maps where the true
// gradient is known (samples) or against --reference, a difference image of two filters,
// stats.csv, the filters' frequency responses and index.html tying it together.
#include <algorithm>
#include <filesystem>
#include <memory>

#include "auto_gradient.hpp"
#include "commands.hpp"
#include "compare_report.hpp"
#include "file_surfaces.hpp"
#include "isokit/error.hpp"
#include "isokit/metrics/filter_comparison.hpp"
#include "isokit/metrics/timer.hpp"
#include "isokit/render/plot.hpp"
#include "isokit/render/render.hpp"
#include "options.hpp"
#include "progress.hpp"
#include "report.hpp"
#include "view_options.hpp"

namespace isokit::cli {

namespace {

struct CompareOptions {
    VolumeOptions volume;
    ViewOptions view;
    OutputOptions report;
    std::optional<double> iso;
    std::string filters = "central,goss:4,goss:8,goss:16";
    std::string output;
    std::string difference;  // A,B
    std::string reference;   // error against this filter when there is no truth
    std::string title;
    std::string baked;  // --baked FILE.glb|.gltf
    int threads = 0;
    Frame frame = Frame::world;
};

// One item of --filters: a filter, or "auto" (chosen for the volume once it is read).
struct FilterRequest {
    bool is_auto = false;
    FilterSpec spec;
    std::string name;  // canonical; empty for auto
};

std::vector<FilterRequest> parse_requests(const std::string& list) {
    std::vector<FilterRequest> out;
    for (const std::string& item : filter_list_option("--filters", list)) {
        FilterRequest r;
        r.is_auto = item == "auto";
        if (!r.is_auto) {
            r.spec = parse_filter_option("--filters", item);
            r.name = filter_name(r.spec);
        }
        for (const FilterRequest& other : out)
            if (other.is_auto == r.is_auto && other.name == r.name)
                throw CLI::ValidationError("--filters", "'" + (r.is_auto ? item : r.name) + "' is listed twice");
        out.push_back(r);
    }
    return out;
}

// --difference A,B as indices into the requests (default: first and last).
std::pair<std::size_t, std::size_t> parse_difference(const std::string& text,
                                                     const std::vector<FilterRequest>& requests) {
    if (text.empty()) return {0, requests.size() - 1};
    const auto pair = filter_list_option("--difference", text);
    if (pair.size() != 2) throw CLI::ValidationError("--difference", "expected two filters A,B from --filters");
    auto find = [&](const std::string& item) {
        const bool is_auto = item == "auto";
        const std::string name = is_auto ? "" : filter_name(parse_filter_option("--difference", item));
        for (std::size_t i = 0; i < requests.size(); ++i)
            if (requests[i].is_auto == is_auto && requests[i].name == name) return i;
        throw CLI::ValidationError("--difference", "'" + item + "' is not one of --filters");
    };
    return {find(pair[0]), find(pair[1])};
}

// The label's first line: what the filter is, with Goss's alpha and taps spelled out.
std::string describe(const ComparedFilter& f) {
    switch (f.spec.kind) {
        case FilterKind::central:
            return "central difference";
        case FilterKind::goss:
            return "Goss \xCE\xB1=" + format_number(f.spec.alpha) + ", " + std::to_string(f.spec.taps) + " taps";
        default:
            return f.filter.name;
    }
}

// What --baked compares with: the camera of the filter views and the first filter's shading normals.
struct FineView {
    render::Camera camera;
    render::NormalImage normals;
};

// Renders every filter's shading of the shared surface (one scene, one BVH: each filter only swaps
// the normals) and, when measured, its error map on one colour bar. Returns the BVH time.
double render_views(const FilterComparison& c, std::vector<CompareView>& views, const CompareOptions& o,
                    const ResolvedView& view, double error_top, Progress& progress, const std::filesystem::path& dir,
                    FineView* fine) {
    progress.stage("building the BVH");
    const render::Device device;
    render::Scene scene(device);
    const std::size_t mesh_id = scene.add_mesh(TriangleMesh{c.positions, c.filters.front().normals, c.indices});
    scene.commit(o.threads);
    const render::Camera camera =
        render::fit_camera(scene.bounds(), view.camera, view.render.width, view.render.height);
    render::RenderOptions eo = view.render;
    eo.scalar_min = 0;
    eo.scalar_max = error_top;
    eo.legend_title = "angular error (\xC2\xB0)";
    for (std::size_t i = 0; i < views.size(); ++i) {
        const ComparedFilter& f = c.filters[i];
        CompareView& v = views[i];
        progress.stage("rendering, " + f.filter.name);
        scene.set_shading(mesh_id, f.normals);
        render::RenderStats stats;
        v.image = render::render_image(scene, camera, view.render, &stats);
        v.render_seconds = stats.seconds;
        render::write_png(v.image, (dir / v.file).string());
        if (fine && i == 0) *fine = {camera, render::render_normals(scene, camera, view.render)};
        if (!f.error) continue;
        progress.stage("error map, " + f.filter.name);
        scene.set_shading(mesh_id, f.normals, f.error->degrees);
        v.error_image = render::render_image(scene, camera, eo);
        v.error_file = v.file.substr(0, v.file.size() - 4) + "_error.png";
        render::write_png(v.error_image, (dir / v.error_file).string());
    }
    return scene.build_seconds();
}

// The baked file's meshes with and without their normal maps, in the volume's world frame (below
// the glTF root node), each in the house colour so that only the normals differ. Read and decoded
// before anything is written, so that a bad file leaves no half report behind.
struct BakedFile {
    std::vector<Surface> with_map, without_map;
};

BakedFile load_baked(const std::string& path) {
    MeshFile file = read_mesh_file(path);
    if (file.points || file.parts.empty())
        throw Error(path + ": not a baked glTF mesh (isokit bake writes one: a mesh with a normal map)");
    BakedFile b;
    b.with_map = file_surfaces(path, file, true, PartFrame::world);
    b.without_map = file_surfaces(path, std::move(file), false, PartFrame::world);
    if (std::none_of(b.with_map.begin(), b.with_map.end(), [](const Surface& s) { return s.normal_map.has_value(); }))
        throw Error(path + ": no mesh has a normal map (isokit bake writes one); compare --baked shows the map");
    for (auto* list : {&b.with_map, &b.without_map})
        for (Surface& s : *list) s.color.reset();
    return b;
}

// Renders the baked meshes from the fine views' camera and measures their shading normals against
// the fine mesh's, pixel by pixel.
BakedView render_baked(BakedFile file, const std::string& path, const FineView& fine, const ResolvedView& view,
                       const std::string& filter, Progress& progress, const std::filesystem::path& dir) {
    BakedView b;
    b.source = path;
    b.filter = filter;
    for (const Surface& s : file.with_map) {
        b.faces += s.mesh.triangle_count();
        if (s.normal_map && b.texture_width == 0) {
            b.texture_width = s.normal_map->width;
            b.texture_height = s.normal_map->height;
        }
    }
    const render::Device device;
    auto render_one = [&](std::vector<Surface>& surfaces, render::Image& image, render::NormalImageDifference& angle) {
        render::Scene scene(device);
        for (Surface& s : surfaces) add_surface(scene, s);
        scene.commit(view.render.threads);
        image = render::render_image(scene, fine.camera, view.render);
        angle = render::compare_normal_images(render::render_normals(scene, fine.camera, view.render), fine.normals);
    };
    progress.stage("rendering " + path + " with its normal map");
    render_one(file.with_map, b.with_map, b.with_map_angle);
    progress.stage("rendering " + path + " without its normal map");
    render_one(file.without_map, b.without_map, b.without_map_angle);
    render::write_png(b.with_map, (dir / b.with_map_file).string());
    render::write_png(b.without_map, (dir / b.without_map_file).string());
    return b;
}

nlohmann::json baked_json(const BakedView& b) {
    auto angle = [](const render::NormalImageDifference& d) {
        return nlohmann::json{{"mean", d.angle.mean}, {"rms", d.angle.rms},      {"p95", d.angle.p95},
                              {"max", d.angle.max},   {"pixels", d.angle.count}, {"only_one", d.only_one}};
    };
    return {{"file", b.source},
            {"filter", b.filter},
            {"faces", b.faces},
            {"texture", {b.texture_width, b.texture_height}},
            {"image_with_map", b.with_map_file},
            {"image_without_map", b.without_map_file},
            {"grid", b.grid_file},
            {"angle_with_map", angle(b.with_map_angle)},
            {"angle_without_map", angle(b.without_map_angle)}};
}

nlohmann::json compare_json(const FilterComparison& c, const std::vector<CompareView>& views, const CompareFiles& files,
                            const CompareReport& report, const std::string& output, const std::filesystem::path& dir,
                            const Volume& v, double iso) {
    nlohmann::json j;
    j["output"] = output;
    j["report"] = (dir / "index.html").string();
    j["volume"] = v.source;
    j["iso"] = iso;
    j["filters"] = nlohmann::json::array();
    for (std::size_t i = 0; i < views.size(); ++i) {
        const CompareView& r = views[i];
        nlohmann::json f;
        f["name"] = c.filters[i].filter.name;
        f["label"] = r.label;
        f["auto"] = r.is_auto;
        f["vertices"] = c.vertex_count();
        f["triangles"] = c.triangle_count();
        f["render_seconds"] = r.render_seconds;
        f["image"] = r.file;
        f["error_image"] = r.error_file.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.error_file);
        f["error"] = r.error ? nlohmann::json{{"mean", r.error->mean},
                                              {"rms", r.error->rms},
                                              {"p95", r.error->p95},
                                              {"max", r.error->max}}
                             : nlohmann::json(nullptr);
        if (r.is_auto) {
            f["auto_candidates"] = nlohmann::json::array();
            for (const auto& k : r.auto_candidates) f["auto_candidates"].push_back(auto_candidate_json(k));
        }
        j["filters"].push_back(f);
    }
    j["difference"] = {{"a", c.filters[report.difference_a].filter.name},
                       {"b", c.filters[report.difference_b].filter.name},
                       {"image", files.difference_file},
                       {"differing_pixels", files.difference.differing_pixels},
                       {"max_delta", files.difference.max_delta}};
    j["extract"] = {{"vertices", c.vertex_count()},
                    {"triangles", c.triangle_count()},
                    {"seconds", c.extraction.total_seconds},
                    {"normals_seconds", c.extraction.normals_seconds},
                    {"gradient_points", c.extraction.gradient_points},
                    {"fallback_normals", c.extraction.fallback_normals},
                    {"bvh_seconds", report.bvh_seconds}};
    return j;
}

void run_compare(const CompareOptions& o) {
    // Usage checks first: a typo must not cost a volume read.
    require_iso_for_files(o.iso, o.volume);
    const ResolvedView view = resolve_view(o.view, o.threads);
    std::vector<FilterRequest> requests = parse_requests(o.filters);
    const auto [diff_a, diff_b] = parse_difference(o.difference, requests);
    FilterComparisonOptions fo;
    if (!o.reference.empty()) fo.reference = parse_filter_option("--reference", o.reference);

    // The baked file is checked (read, maps decoded) before the volume is read and the folder made.
    std::optional<BakedFile> baked;
    if (!o.baked.empty()) baked = load_baked(o.baked);

    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(o.output, ec);
    if (ec || !fs::is_directory(o.output)) throw Error(o.output + ": cannot create the output folder: " + ec.message());
    const fs::path dir(o.output);

    const Timer total;
    Progress progress(o.report);
    const VolumeInput in = read_volume_input(o.volume, o.iso, progress, "every surface is empty");
    const Volume& v = in.loaded.volume;
    // "auto" becomes the filter chosen for these voxels (isokit filter --gradient auto VOLUME explains
    // the choice); it is then compared like any other, under its own name.
    std::vector<FilterSpec> specs;
    std::string auto_reason;
    std::vector<AutoFilterCandidate> auto_candidates;
    for (FilterRequest& r : requests) {
        if (r.is_auto) {
            progress.stage("choosing the auto filter");
            const AutoFilterChoice choice = choose_auto_filter(in.loaded, in.iso);
            r.spec = choice.spec;
            auto_reason = choice.reason;
            auto_candidates = choice.ranking;
        }
        specs.push_back(r.spec);
    }
    if (in.loaded.truth) fo.truth = in.loaded.truth->gradient;
    fo.threads = o.threads;
    fo.frame = o.frame;
    fo.on_stage = [&](const std::string& name) { progress.stage(name); };
    const FilterComparison c = compare_filters(v, in.iso, specs, fo);

    std::vector<CompareView> views(requests.size());
    double worst = 0;
    for (std::size_t i = 0; i < views.size(); ++i) {
        const ComparedFilter& f = c.filters[i];
        CompareView& view_i = views[i];
        view_i.is_auto = requests[i].is_auto;
        view_i.label = (view_i.is_auto ? "auto: " : "") + describe(f);
        view_i.file = (view_i.is_auto ? "auto_" : "") + slug(f.filter.name) + ".png";
        if (view_i.is_auto) view_i.auto_reason = auto_reason, view_i.auto_candidates = auto_candidates;
        if (f.error && f.error->stats.count > 0) view_i.error = f.error->stats;
        if (view_i.error) worst = std::max(worst, view_i.error->p95);
    }
    CompareReport report;
    report.title = o.title.empty() ? v.source + ", iso " + format_number(in.iso) : o.title;
    report.intro = v.source + (in.loaded.description.empty() ? "" : " (" + in.loaded.description + ")") + ", iso " +
                   format_number(in.iso) +
                   ". Each filter's normals come from its gradient, trilinearly interpolated at the marching-cubes "
                   "vertices; the surfaces share their vertices and differ only in their normals. All images use the "
                   "same camera (azimuth " +
                   format_number(o.view.azimuth) + ", elevation " + format_number(o.view.elevation) + ") and lights.";
    report.error_against = c.reference       ? "the " + c.reference->name + " filter"
                           : c.against_truth ? "the analytic gradient"
                                             : "";
    // Error maps share one colour bar so that they compare at a glance.
    report.error_top =
        o.view.error_max > 0 ? o.view.error_max : render::nice_ceiling(worst, std::array{1.0, 2.0, 2.5, 5.0, 10.0});
    report.colormap = o.view.colormap;
    report.difference_a = diff_a;
    report.difference_b = diff_b;
    FineView fine;
    report.bvh_seconds =
        render_views(c, views, o, view, report.error_top, progress, dir, o.baked.empty() ? nullptr : &fine);
    if (baked)
        report.baked =
            render_baked(std::move(*baked), o.baked, fine, view, c.filters.front().filter.name, progress, dir);

    progress.stage("grid and report");
    const CompareFiles files = write_compare_report(c, views, report, dir);
    progress.finish();

    if (o.report.json) {
        nlohmann::json j = compare_json(c, views, files, report, o.output, dir, v, in.iso);
        if (report.baked) j["baked"] = baked_json(*report.baked);
        j["seconds"] = total.seconds();
        print_json(j);
        return;
    }
    print_field("report", (dir / "index.html").string());
    for (std::size_t i = 0; i < views.size(); ++i) {
        const CompareView& r = views[i];
        const std::string& name = c.filters[i].filter.name;
        print_field(r.is_auto ? "auto: " + name : name,
                    r.error ? "mean " + fixed(r.error->mean, 3) + ", p95 " + fixed(r.error->p95, 3) + " degrees"
                            : std::to_string(c.triangle_count()) + " triangles");
    }
    if (const auto& b = report.baked) {
        print_field("baked, with map", "per-pixel angle to the fine mesh: mean " +
                                           fixed(b->with_map_angle.angle.mean, 3) + ", p95 " +
                                           fixed(b->with_map_angle.angle.p95, 3) + " degrees");
        print_field("baked, without map", "mean " + fixed(b->without_map_angle.angle.mean, 3) + ", p95 " +
                                              fixed(b->without_map_angle.angle.p95, 3) + " degrees");
    }
    print_field("seconds", format_number(total.seconds()));
}

}  // namespace

void register_compare(CLI::App& app) {
    auto o = std::make_shared<CompareOptions>();
    auto* cmd = app.add_subcommand(
        "compare", "the iso-surface shaded by each gradient filter, side by side; writes an HTML report");
    add_volume_options(*cmd, o->volume);
    add_iso_option(*cmd, o->iso);
    cmd->add_option("--filters", o->filters,
                    "comma-separated filters, compact form (central, goss:4, goss:4:9, sobel, ...; auto: the one "
                    "isokit picks for this volume)")
        ->capture_default_str();
    cmd->add_option("-o,--output", o->output, "output folder (created if missing)")->required();
    cmd->add_option("--difference", o->difference,
                    "two filters A,B whose renders to difference (default: first, last)");
    cmd->add_option("--reference", o->reference, "measure angular error against this filter (volumes without truth)");
    cmd->add_option("--title", o->title, "title of the grid and report");
    cmd->add_option("--baked", o->baked,
                    "a baked glTF (isokit bake, same volume, iso and --frame) shown beside the fine mesh of the first "
                    "of --filters: fine mesh / coarse + map / coarse without map, with per-pixel normal angles")
        ->check(CLI::ExistingFile);
    add_view_options(*cmd, o->view, "512x512");
    add_threads_option(*cmd, o->threads);
    add_frame_option(*cmd, o->frame);
    add_output_options(*cmd, o->report);
    cmd->callback([o] { run_compare(*o); });
}

}  // namespace isokit::cli
