#include "compare_report.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>

#include "isokit/atomic_file.hpp"
#include "isokit/gradient/frequency_response.hpp"
#include "isokit/render/grid.hpp"
#include "isokit/render/report.hpp"
#include "isokit/render/text.hpp"
#include "report.hpp"
#include "response_plot.hpp"

namespace isokit::cli {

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

namespace {

void write_grids(const FilterComparison& c, const std::vector<CompareView>& views, const CompareReport& report,
                 const std::filesystem::path& dir) {
    const render::Font font = render::Font::load_default();
    auto label_of = [&](std::size_t i) {
        std::vector<std::string> lines{views[i].label};
        if (const auto& e = views[i].error)
            lines.push_back("mean " + fixed(e->mean, 2) + "\xC2\xB0  p95 " + fixed(e->p95, 2) + "\xC2\xB0");
        lines.push_back(c.filters[i].filter.name + ", " + std::to_string(c.triangle_count()) + " triangles");
        return lines;
    };
    render::GridOptions go;
    go.columns = static_cast<int>(std::min<std::size_t>(views.size(), 4));
    go.title = report.title;
    std::vector<render::GridCell> cells;
    for (std::size_t i = 0; i < views.size(); ++i) cells.push_back({views[i].image, label_of(i)});
    render::write_png(render::make_grid(cells, font, go), (dir / "grid.png").string());
    if (const auto& b = report.baked) {
        auto angle = [](const render::NormalImageDifference& d) {
            return "per-pixel angle to fine: mean " + fixed(d.angle.mean, 2) + "\xC2\xB0";
        };
        const std::string faces = std::to_string(b->faces) + " faces";
        std::vector<render::GridCell> baked{
            {views[0].image,
             {"fine mesh", c.filters[0].filter.name + ", " + std::to_string(c.triangle_count()) + " triangles"}},
            {b->with_map,
             {"coarse + map",
              faces + ", " + std::to_string(b->texture_width) + "x" + std::to_string(b->texture_height) + " map",
              angle(b->with_map_angle)}},
            {b->without_map, {"coarse without map", faces, angle(b->without_map_angle)}}};
        render::GridOptions bo = go;
        bo.columns = 3;
        bo.title = report.title + ": baked " + std::filesystem::path(b->source).filename().string();
        render::write_png(render::make_grid(baked, font, bo), (dir / b->grid_file).string());
    }
    if (!c.measured()) return;
    cells.clear();
    for (std::size_t i = 0; i < views.size(); ++i) cells.push_back({views[i].error_image, label_of(i)});
    go.title = report.title + ": angular error against " + report.error_against;
    render::write_png(render::make_grid(cells, font, go), (dir / "grid_error.png").string());
}

// The extraction and the BVH are shared, so their times repeat on every row.
std::string stats_csv(const FilterComparison& c, const std::vector<CompareView>& views, const CompareReport& report) {
    std::string csv =
        "filter,kind,alpha,taps,vertices,triangles,shared_extract_seconds,shared_bvh_seconds,render_seconds,"
        "error_against,error_mean,error_rms,error_p95,error_max\n";
    for (std::size_t i = 0; i < views.size(); ++i) {
        const ComparedFilter& f = c.filters[i];
        const bool goss = f.spec.kind == FilterKind::goss;
        csv += f.filter.name + "," + std::string(kind_name(f.spec.kind)) + "," +
               (goss ? format_number(f.spec.alpha) : "") + "," + std::to_string(f.filter.derivative.taps.size()) + "," +
               std::to_string(c.vertex_count()) + "," + std::to_string(c.triangle_count()) + "," +
               format_number(c.extraction.total_seconds) + "," + format_number(report.bvh_seconds) + "," +
               format_number(views[i].render_seconds) + ",";
        if (const auto& e = views[i].error)
            csv += "\"" + report.error_against + "\"," + format_number(e->mean) + "," + format_number(e->rms) + "," +
                   format_number(e->p95) + "," + format_number(e->max);
        else csv += ",,,,";
        csv += "\n";
    }
    return csv;
}

render::Report report_page(const FilterComparison& c, const std::vector<CompareView>& views,
                           const CompareReport& report, const CompareFiles& files) {
    render::Report rep;
    rep.title = "isokit compare: " + report.title;
    rep.intro.push_back(report.intro);
    rep.sections.push_back({"Side by side", {}, {{"grid.png", "the filters from the same camera", 0}}, {}, {}});
    render::ReportSection per{"Per filter", {}, {}, {}, {}};
    for (std::size_t i = 0; i < views.size(); ++i) {
        per.figures.push_back({views[i].file, views[i].label + " (" + c.filters[i].filter.name + ")", 360});
        if (views[i].is_auto) {
            per.paragraphs.push_back("Why auto chose " + c.filters[i].filter.name + ": " + views[i].auto_reason);
            // Where the rounding bootstrap ran, each candidate's measured noise over white noise's
            // is part of the evidence too.
            const auto& candidates = views[i].auto_candidates;
            const bool bootstrap = std::any_of(candidates.begin(), candidates.end(),
                                               [](const AutoFilterCandidate& k) { return k.noise_factor != 1.0; });
            render::ReportTable t{
                {"candidate auto weighed", "estimated mean error", "bias alone", "noise alone", "bias floor added"}, {}};
            if (bootstrap) t.header.push_back("rounding noise over white");
            for (const auto& k : candidates) {
                t.rows.push_back({k.name, fixed(k.predicted_error, 2), fixed(k.bias_error, 2), fixed(k.noise_error, 2),
                                  fixed(k.floor_error, 2)});
                if (bootstrap) t.rows.back().push_back(fixed(k.noise_factor, 2));
            }
            per.tables.push_back(t);
        }
    }
    rep.sections.push_back(per);
    if (c.measured()) {
        render::ReportSection err{"Angular error", {}, {}, {}, {}};
        err.paragraphs.push_back("Angle between each vertex normal and the normal from " + report.error_against +
                                 ", in degrees; colour bar 0 to " + format_number(report.error_top) + " degrees (" +
                                 report.colormap + ").");
        render::ReportTable t{{"filter", "mean", "rms", "p95", "max"}, {}};
        err.figures.push_back({"grid_error.png", "error maps side by side", 0});
        for (const CompareView& v : views) {
            if (v.error)
                t.rows.push_back({v.label, fixed(v.error->mean, 3), fixed(v.error->rms, 3), fixed(v.error->p95, 3),
                                  fixed(v.error->max, 3)});
            else t.rows.push_back({v.label, "-", "-", "-", "-"});
            err.figures.push_back({v.error_file, "error map, " + v.label, 360});
        }
        err.tables.push_back(t);
        rep.sections.push_back(err);
    }
    if (const auto& b = report.baked) {
        render::ReportSection sec{"Baked file", {}, {}, {}, {}};
        sec.paragraphs.push_back(
            b->source +
            ": the coarse mesh with its normal map (decoded as glTF clients do) and without it, beside "
            "the fine mesh shaded by " +
            b->filter +
            ", from the same camera. The angle is between the shading normals each render shows at a pixel and the "
            "fine mesh's, over the pixels both cover.");
        sec.figures.push_back({b->grid_file, "fine mesh / coarse + map / coarse without map", 0});
        render::ReportTable t{{"render", "mean", "p95", "max", "pixels"}, {}};
        for (const auto& [name, d] :
             {std::pair{"coarse + map", &b->with_map_angle}, std::pair{"coarse without map", &b->without_map_angle}})
            t.rows.push_back({name, fixed(d->angle.mean, 3), fixed(d->angle.p95, 3), fixed(d->angle.max, 3),
                              std::to_string(d->angle.count)});
        sec.tables.push_back(t);
        rep.sections.push_back(sec);
    }
    const CompareView& A = views[report.difference_a];
    const CompareView& B = views[report.difference_b];
    render::ReportSection diff{"Difference", {}, {}, {}, {}};
    diff.paragraphs.push_back(
        "Largest channel difference between the renders of " + A.label + " and " + B.label +
        ", amplified 4x (inferno; black: identical). " + std::to_string(files.difference.differing_pixels) +
        " pixels differ; the largest difference is " + std::to_string(files.difference.max_delta) + " of 255.");
    diff.figures.push_back(
        {files.difference_file,
         c.filters[report.difference_a].filter.name + " vs " + c.filters[report.difference_b].filter.name, 480});
    rep.sections.push_back(diff);
    rep.sections.push_back({"Frequency response",
                            {},
                            {{"response.svg",
                              "|H(f)| of each derivative kernel against the ideal 2\xCF\x80"
                              "f",
                              0}},
                            {},
                            {}});
    rep.sections.push_back({"Files", {}, {}, {}, {{"stats.csv", "stats.csv: sizes, timings and errors per filter"}}});
    return rep;
}

}  // namespace

CompareFiles write_compare_report(const FilterComparison& c, const std::vector<CompareView>& views,
                                  const CompareReport& report, const std::filesystem::path& dir) {
    write_grids(c, views, report, dir);

    CompareFiles files;
    const std::string& a = c.filters[report.difference_a].filter.name;
    const std::string& b = c.filters[report.difference_b].filter.name;
    files.difference_file = "difference_" + slug(a) + "_vs_" + slug(b) + ".png";
    render::write_png(render::difference_image(views[report.difference_a].image, views[report.difference_b].image, 4.0,
                                               render::ColorMap::inferno, &files.difference),
                      (dir / files.difference_file).string());

    // Every filter's derivative kernel, Zucker-Hummel's included (its stencil seen along one axis).
    std::vector<ResponseCurve> curves;
    for (const ComparedFilter& f : c.filters) {
        const Kernel k = derivative_kernel(f.filter);
        curves.push_back({f.filter.name, k, frequency_response(k, 256)});
    }
    write_file_atomically((dir / "response.svg").string(),
                          response_svg(curves, "Frequency response of the derivative kernels"));

    write_file_atomically((dir / "stats.csv").string(), stats_csv(c, views, report));
    render::write_report(report_page(c, views, report, files), (dir / "index.html").string());
    return files;
}

}  // namespace isokit::cli
