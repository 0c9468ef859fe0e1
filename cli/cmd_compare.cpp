// isokit compare VOLUME --iso V --filters central,goss:4,goss:8,goss:16 -o DIR: extracts the
// iso-surface once with every filter's normals (the surface does not depend on the filter: one
// classification, one set of vertices and triangles, one BVH), renders each filter's shading of it
// from the same camera and writes a
// report folder: per-filter images, a labelled side-by-side grid, error maps where the true
// gradient is known (samples) or against --reference, a difference image of two filters,
// stats.csv, the filters' frequency responses and index.html tying it together.
#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <memory>
#include <sstream>

#include "auto_gradient.hpp"
#include "commands.hpp"
#include "isokit/atomic_file.hpp"
#include "isokit/error.hpp"
#include "isokit/gradient/frequency_response.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/metrics/angular_error.hpp"
#include "isokit/metrics/timer.hpp"
#include "isokit/render/difference.hpp"
#include "isokit/render/grid.hpp"
#include "isokit/render/render.hpp"
#include "isokit/render/report.hpp"
#include "isokit/surface/marching_cubes.hpp"
#include "normal_error.hpp"
#include "options.hpp"
#include "progress.hpp"
#include "report.hpp"
#include "response_plot.hpp"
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
    std::string difference;   // A,B
    std::string reference;    // error against this filter when there is no truth
    std::string title;
    int threads = 0;
    Frame frame = Frame::world;
};

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::stringstream in(s);
    std::string item;
    while (std::getline(in, item, sep))
        if (!item.empty()) out.push_back(item);
    return out;
}

// File-name form of a filter name: goss:4:7 -> goss_4_7.
std::string slug(std::string name) {
    for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-') c = '_';
    return name;
}

std::string fixed(double v, int digits) {
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(digits);
    s << v;
    return s.str();
}

// The label's first line: what the filter is, with Goss's alpha and taps spelled out.
std::string describe(const FilterSpec& spec, const GradientFilter& f) {
    switch (spec.kind) {
        case FilterKind::central: return "central difference";
        case FilterKind::goss: return "Goss \xCE\xB1=" + format_number(spec.alpha) + ", " + std::to_string(spec.taps) + " taps";
        default: return f.name;
    }
}

// A round upper end for the shared error colour bar (1, 2 or 5 times a power of ten, rounded up).
double nice_ceiling(double v) {
    if (!(v > 0)) return 1;
    const double p = std::pow(10.0, std::floor(std::log10(v)));
    for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
        if (v <= m * p) return m * p;
    return 10 * p;
}

struct FilterResult {
    std::string text;          // as given on the command line
    bool is_auto = false;      // "auto": chosen for the volume once it is read
    std::string auto_reason;
    FilterSpec spec;
    GradientFilter filter;
    std::string label, file, error_file;
    double render_seconds = 0;
    std::optional<AngularErrorStats> error;
    render::Image image, error_image;
    std::vector<float> errors;   // kept until the error map is rendered
    std::vector<Vec3f> normals;  // this filter's normals of the shared surface, kept as long
};

void run_compare(const CompareOptions& o) {
    // Usage checks first: a typo must not cost a volume read.
    require_iso_for_files(o.iso, o.volume);
    ResolvedView view = resolve_view(o.view, o.threads);
    std::vector<FilterResult> results;
    for (const std::string& text : split(o.filters, ',')) {
        FilterResult r;
        r.text = text;
        if (text == "auto") {
            for (const FilterResult& other : results)
                if (other.is_auto) throw CLI::ValidationError("--filters", "'auto' is listed twice");
            r.is_auto = true;
            results.push_back(std::move(r));
            continue;
        }
        try {
            r.spec = parse_filter(text);
            r.filter = make_filter(r.spec);
        } catch (const Error& e) {
            throw CLI::ValidationError("--filters", e.what());
        }
        r.label = describe(r.spec, r.filter);
        r.file = slug(r.filter.name) + ".png";
        for (const FilterResult& other : results)
            if (!other.is_auto && other.filter.name == r.filter.name)
                throw CLI::ValidationError("--filters", "'" + r.filter.name + "' is listed twice");
        results.push_back(std::move(r));
    }
    if (results.empty()) throw CLI::ValidationError("--filters", "name at least one filter");
    std::size_t diff_a = 0, diff_b = results.size() - 1;
    if (!o.difference.empty()) {
        const auto pair = split(o.difference, ',');
        if (pair.size() != 2) throw CLI::ValidationError("--difference", "expected two filters A,B from --filters");
        auto find = [&](const std::string& name) {
            if (name == "auto") {
                for (std::size_t i = 0; i < results.size(); ++i)
                    if (results[i].is_auto) return i;
                throw CLI::ValidationError("--difference", "'auto' is not one of --filters");
            }
            std::string canonical;
            try {
                canonical = make_filter(parse_filter(name)).name;
            } catch (const Error& e) {
                throw CLI::ValidationError("--difference", e.what());
            }
            for (std::size_t i = 0; i < results.size(); ++i)
                if (!results[i].is_auto && results[i].filter.name == canonical) return i;
            throw CLI::ValidationError("--difference", "'" + name + "' is not one of --filters");
        };
        diff_a = find(pair[0]);
        diff_b = find(pair[1]);
    }
    std::optional<GradientFilter> reference;
    if (!o.reference.empty()) {
        try {
            reference = make_filter(parse_filter(o.reference));
        } catch (const Error& e) {
            throw CLI::ValidationError("--reference", e.what());
        }
    }

    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(o.output, ec);
    if (ec || !fs::is_directory(o.output)) throw Error(o.output + ": cannot create the output folder: " + ec.message());
    const fs::path dir(o.output);

    const Timer total;
    Progress progress(o.report);
    progress.stage("reading " + o.volume.spec);
    LoadedVolume loaded = load_volume(o.volume);
    const Volume& v = loaded.volume;
    const double iso = resolve_iso(o.iso, loaded);
    check_iso_in_range(v, iso, "every surface is empty");
    // "auto" becomes the filter chosen for these voxels (isokit filter --gradient auto VOLUME explains
    // the choice); it is then compared like any other, under its own name.
    for (FilterResult& r : results) {
        if (!r.is_auto) continue;
        progress.stage("choosing the auto filter");
        const AutoFilterChoice c = choose_auto_filter(loaded, iso);
        r.spec = c.spec;
        r.filter = make_filter(c.spec);
        r.auto_reason = c.reason;
        r.label = "auto: " + describe(r.spec, r.filter);
        r.file = "auto_" + slug(r.filter.name) + ".png";
    }
    const bool has_errors = loaded.truth.has_value() || reference.has_value();
    const std::string error_against =
        reference ? "the " + reference->name + " filter" : loaded.truth ? "the analytic gradient" : "";
    std::optional<GradientField> reference_field;
    if (reference) reference_field.emplace(v, *reference);

    // One extraction for every filter: the classification, vertex positions and triangles do not
    // depend on the filter, only the normals do.
    progress.stage("marching cubes, " + std::to_string(results.size()) + (results.size() == 1 ? " filter" : " filters"));
    std::deque<GradientField> fields;  // emplace_back never moves them
    std::vector<const GradientField*> field_list;
    for (const FilterResult& r : results) field_list.push_back(&fields.emplace_back(v, r.filter));
    MarchingCubesOptions mc;
    mc.threads = o.threads;
    mc.frame = o.frame;
    MarchingCubesStats mc_stats;
    MultiNormalMesh surface = marching_cubes_multi(v, iso, field_list, mc, &mc_stats);
    fields.clear();
    for (std::size_t f = 0; f < results.size(); ++f) results[f].normals = std::move(surface.normals[f]);
    const std::size_t vertices = surface.vertex_count(), triangles = surface.triangle_count();
    if (has_errors) {
        for (FilterResult& r : results) {
            progress.stage("angular error, " + r.filter.name);
            r.errors = reference_field
                           ? errors_against_field(surface.positions, r.normals, *reference_field, o.frame, o.threads)
                           : errors_against_truth(surface.positions, r.normals, *loaded.truth, v, o.frame, o.threads);
            // An empty surface has no error to report (not an error of 0).
            if (!r.errors.empty()) r.error = summarize(std::vector<double>(r.errors.begin(), r.errors.end()));
        }
    }

    // One scene, one BVH: each filter only swaps the normals (and, for its error map, the scalars).
    progress.stage("building the BVH");
    const render::Device device;
    render::Scene scene(device);
    const std::size_t mesh_id = scene.add_mesh(TriangleMesh{std::move(surface.positions), results.front().normals,
                                                            std::move(surface.indices)});
    surface = MultiNormalMesh{};  // the scene holds its own copy
    scene.commit(o.threads);
    const double bvh_seconds = scene.build_seconds();
    const render::Camera camera = render::fit_camera(scene.bounds(), view.camera, view.render.width, view.render.height);
    for (FilterResult& r : results) {
        progress.stage("rendering, " + r.filter.name);
        scene.set_shading(mesh_id, r.normals);
        render::RenderStats stats;
        r.image = render::render_image(scene, camera, view.render, &stats);
        r.render_seconds = stats.seconds;
        render::write_png(r.image, (dir / r.file).string());
    }

    // Error maps share one colour bar so that they compare at a glance.
    double error_top = o.view.error_max;
    if (has_errors && !(error_top > 0)) {
        double worst = 0;
        for (const FilterResult& r : results)
            if (r.error) worst = std::max(worst, r.error->p95);
        error_top = nice_ceiling(worst);
    }
    if (has_errors) {
        render::RenderOptions eo = view.render;
        eo.scalar_min = 0;
        eo.scalar_max = error_top;
        eo.legend_title = "angular error (\xC2\xB0)";
        for (FilterResult& r : results) {
            progress.stage("error map, " + r.filter.name);
            scene.set_shading(mesh_id, r.normals, r.errors);
            r.error_image = render::render_image(scene, camera, eo);
            r.error_file = r.file.substr(0, r.file.size() - 4) + "_error.png";
            render::write_png(r.error_image, (dir / r.error_file).string());
        }
    }
    for (FilterResult& r : results) {
        r.normals = {};
        r.errors = {};
    }

    progress.stage("grid and report");
    const render::Font font = render::Font::load_default();
    auto label_of = [&](const FilterResult& r) {
        std::vector<std::string> lines{r.label};
        if (r.error)
            lines.push_back("mean " + fixed(r.error->mean, 2) + "\xC2\xB0  p95 " + fixed(r.error->p95, 2) + "\xC2\xB0");
        lines.push_back(r.filter.name + ", " + std::to_string(triangles) + " triangles");
        return lines;
    };
    const std::string title = o.title.empty() ? v.source + ", iso " + format_number(iso) : o.title;
    render::GridOptions go;
    go.columns = static_cast<int>(std::min<std::size_t>(results.size(), 4));
    go.title = title;
    std::vector<render::GridCell> cells;
    for (const FilterResult& r : results) cells.push_back({r.image, label_of(r)});
    render::write_png(render::make_grid(cells, font, go), (dir / "grid.png").string());
    if (has_errors) {
        cells.clear();
        for (const FilterResult& r : results) cells.push_back({r.error_image, label_of(r)});
        go.title = title + ": angular error against " + error_against;
        render::write_png(render::make_grid(cells, font, go), (dir / "grid_error.png").string());
    }

    // The difference of two filters' renders.
    render::DifferenceStats ds;
    const FilterResult& A = results[diff_a];
    const FilterResult& B = results[diff_b];
    const std::string diff_file = "difference_" + slug(A.filter.name) + "_vs_" + slug(B.filter.name) + ".png";
    render::write_png(render::difference_image(A.image, B.image, 4.0, render::ColorMap::inferno, &ds),
                      (dir / diff_file).string());

    // Frequency responses of the derivative kernels.
    std::vector<ResponseCurve> curves;
    for (const FilterResult& r : results)
        if (r.filter.separable) curves.push_back({r.filter.name, r.filter.derivative, frequency_response(r.filter.derivative, 256)});
    const bool has_response = !curves.empty();
    if (has_response)
        write_file_atomically((dir / "response.svg").string(), response_svg(curves, "Frequency response of the derivative kernels"));

    // stats.csv
    // The extraction and the BVH are shared, so their times repeat on every row.
    std::string csv =
        "filter,kind,alpha,taps,vertices,triangles,shared_extract_seconds,shared_bvh_seconds,render_seconds,"
        "error_against,error_mean,error_rms,error_p95,error_max\n";
    for (const FilterResult& r : results) {
        const bool goss = r.spec.kind == FilterKind::goss;
        csv += r.filter.name + "," + std::string(kind_name(r.spec.kind)) + "," + (goss ? format_number(r.spec.alpha) : "") + "," +
               std::to_string(r.filter.derivative.taps.size()) + "," + std::to_string(vertices) + "," +
               std::to_string(triangles) + "," + format_number(mc_stats.total_seconds) + "," +
               format_number(bvh_seconds) + "," + format_number(r.render_seconds) + ",";
        if (r.error)
            csv += "\"" + error_against + "\"," + format_number(r.error->mean) + "," + format_number(r.error->rms) + "," +
                   format_number(r.error->p95) + "," + format_number(r.error->max);
        else
            csv += ",,,,";
        csv += "\n";
    }
    write_file_atomically((dir / "stats.csv").string(), csv);

    // index.html
    render::Report rep;
    rep.title = "isokit compare: " + title;
    rep.intro.push_back(v.source + (loaded.description.empty() ? "" : " (" + loaded.description + ")") + ", iso " +
                        format_number(iso) + ". Each filter's normals come from its gradient, trilinearly "
                        "interpolated at the marching-cubes vertices; the surfaces share their vertices and differ "
                        "only in their normals. All images use the same camera (azimuth " + format_number(o.view.azimuth) +
                        ", elevation " + format_number(o.view.elevation) + ") and lights.");
    render::ReportSection grid{"Side by side", {}, {{"grid.png", "the filters from the same camera", 0}}, {}, {}};
    rep.sections.push_back(grid);
    render::ReportSection per{"Per filter", {}, {}, {}, {}};
    for (const FilterResult& r : results) {
        per.figures.push_back({r.file, r.label + " (" + r.filter.name + ")", 360});
        if (r.is_auto) per.paragraphs.push_back("Why auto chose " + r.filter.name + ": " + r.auto_reason);
    }
    rep.sections.push_back(per);
    if (has_errors) {
        render::ReportSection err{"Angular error", {}, {}, {}, {}};
        err.paragraphs.push_back("Angle between each vertex normal and the normal from " + error_against +
                                 ", in degrees; colour bar 0 to " + format_number(error_top) + " degrees (" +
                                 o.view.colormap + ").");
        render::ReportTable t{{"filter", "mean", "rms", "p95", "max"}, {}};
        err.figures.push_back({"grid_error.png", "error maps side by side", 0});
        for (const FilterResult& r : results) {
            if (r.error)
                t.rows.push_back({r.label, fixed(r.error->mean, 3), fixed(r.error->rms, 3), fixed(r.error->p95, 3),
                                  fixed(r.error->max, 3)});
            else
                t.rows.push_back({r.label, "-", "-", "-", "-"});
            err.figures.push_back({r.error_file, "error map, " + r.label, 360});
        }
        err.tables.push_back(t);
        rep.sections.push_back(err);
    }
    render::ReportSection diff{"Difference", {}, {}, {}, {}};
    diff.paragraphs.push_back("Largest channel difference between the renders of " + A.label + " and " + B.label +
                              ", amplified 4x (inferno; black: identical). " + std::to_string(ds.differing_pixels) +
                              " pixels differ; the largest difference is " + std::to_string(ds.max_delta) + " of 255.");
    diff.figures.push_back({diff_file, A.filter.name + " vs " + B.filter.name, 480});
    rep.sections.push_back(diff);
    if (has_response) {
        render::ReportSection resp{"Frequency response", {}, {{"response.svg", "|H(f)| of each derivative kernel against the ideal 2\xCF\x80" "f", 0}}, {}, {}};
        rep.sections.push_back(resp);
    }
    render::ReportSection files{"Files", {}, {}, {}, {{"stats.csv", "stats.csv: sizes, timings and errors per filter"}}};
    rep.sections.push_back(files);
    render::write_report(rep, (dir / "index.html").string());
    progress.finish();

    if (o.report.json) {
        nlohmann::json j;
        j["output"] = o.output;
        j["report"] = (dir / "index.html").string();
        j["volume"] = v.source;
        j["iso"] = iso;
        j["filters"] = nlohmann::json::array();
        for (const FilterResult& r : results) {
            nlohmann::json f;
            f["name"] = r.filter.name;
            f["label"] = r.label;
            f["auto"] = r.is_auto;
            f["vertices"] = vertices;
            f["triangles"] = triangles;
            f["render_seconds"] = r.render_seconds;
            f["image"] = r.file;
            f["error_image"] = r.error_file.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.error_file);
            f["error"] = r.error ? nlohmann::json{{"mean", r.error->mean}, {"rms", r.error->rms}, {"p95", r.error->p95},
                                                  {"max", r.error->max}}
                                 : nlohmann::json(nullptr);
            j["filters"].push_back(f);
        }
        j["difference"] = {{"a", A.filter.name}, {"b", B.filter.name}, {"image", diff_file},
                           {"differing_pixels", ds.differing_pixels}, {"max_delta", ds.max_delta}};
        j["extract"] = {{"vertices", vertices}, {"triangles", triangles}, {"seconds", mc_stats.total_seconds},
                        {"normals_seconds", mc_stats.normals_seconds}, {"gradient_points", mc_stats.gradient_points},
                        {"fallback_normals", mc_stats.fallback_normals}, {"bvh_seconds", bvh_seconds}};
        j["seconds"] = total.seconds();
        print_json(j);
        return;
    }
    print_field("report", (dir / "index.html").string());
    for (const FilterResult& r : results)
        print_field(r.is_auto ? "auto: " + r.filter.name : r.filter.name, r.error ? "mean " + fixed(r.error->mean, 3) + ", p95 " + fixed(r.error->p95, 3) + " degrees"
                                           : std::to_string(triangles) + " triangles");
    print_field("seconds", format_number(total.seconds()));
}

}  // namespace

void register_compare(CLI::App& app) {
    auto o = std::make_shared<CompareOptions>();
    auto* cmd = app.add_subcommand("compare", "the iso-surface shaded by each gradient filter, side by side; writes an HTML report");
    add_volume_options(*cmd, o->volume);
    add_iso_option(*cmd, o->iso);
    cmd->add_option("--filters", o->filters, "comma-separated filters, compact form (central, goss:4, goss:4:9, sobel, ...; auto: the one "
                   "isokit picks for this volume)")
        ->capture_default_str();
    cmd->add_option("-o,--output", o->output, "output folder (created if missing)")->required();
    cmd->add_option("--difference", o->difference, "two filters A,B whose renders to difference (default: first, last)");
    cmd->add_option("--reference", o->reference, "measure angular error against this filter (volumes without truth)");
    cmd->add_option("--title", o->title, "title of the grid and report");
    add_view_options(*cmd, o->view, "512x512");
    add_threads_option(*cmd, o->threads);
    add_frame_option(*cmd, o->frame);
    add_output_options(*cmd, o->report);
    cmd->callback([o] { run_compare(*o); });
}

}  // namespace isokit::cli
