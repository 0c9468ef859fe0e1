// isokit bench VOLUME --iso V: speed and normal accuracy of each gradient filter (median wall time of
// marching cubes and of its normal stage, vertices per second, angular error against the exact
// gradient where the volume is a sample), with the Pareto front of time against error. The
// measurement is isokit::benchmark_filters; this file parses, prints and writes.
#include <memory>

#include "auto_gradient.hpp"
#include "bench_plot.hpp"
#include "commands.hpp"
#include "isokit/atomic_file.hpp"
#include "isokit/metrics/filter_benchmark.hpp"
#include "isokit/samples/sample.hpp"
#include "options.hpp"
#include "progress.hpp"
#include "report.hpp"

namespace isokit::cli {

namespace {

struct BenchOptions {
    VolumeOptions volume;
    OutputOptions report;
    std::optional<double> iso;
    std::string filters;  // empty: default_benchmark_filters()
    int repeat = 3;
    int threads = 0;
    Frame frame = Frame::world;
    std::string csv, plot;
};

nlohmann::json row_json(const FilterBenchmarkRow& r) {
    nlohmann::json j;
    j["name"] = r.name;
    j["seconds"] = r.seconds;
    j["normals_seconds"] = r.normals_seconds;
    j["vertices"] = r.vertices;
    j["triangles"] = r.triangles;
    j["vertices_per_second"] = r.vertices_per_second;
    j["gradient_points"] = r.gradient_points;
    if (r.error)
        j["error"] = {{"mean", r.error->mean}, {"rms", r.error->rms}, {"p95", r.error->p95}, {"max", r.error->max}};
    else j["error"] = nullptr;
    j["pareto"] = r.pareto;
    return j;
}

void run_bench(const BenchOptions& o) {
    // Usage checks before any voxel is read.
    require_iso_for_files(o.iso, o.volume);
    std::vector<FilterSpec> filters;
    if (o.filters.empty()) filters = default_benchmark_filters();
    else
        for (const std::string& item : filter_list_option("--filters", o.filters))
            filters.push_back(parse_filter_option("--filters", item));
    if (!o.plot.empty() && !is_sample_spec(o.volume.spec))
        throw CLI::ValidationError("--plot",
                                   "plots error against time, so it needs a volume with a known gradient "
                                   "(a sample such as sample:torus)");

    Progress progress(o.report);
    const VolumeInput in = read_volume_input(o.volume, o.iso, progress, "every surface is empty");
    const LoadedVolume& loaded = in.loaded;
    const Volume& v = loaded.volume;
    const double iso = in.iso;

    FilterBenchmarkOptions opt;
    opt.repeat = o.repeat;
    opt.threads = o.threads;
    opt.frame = o.frame;
    opt.on_filter = [&](std::size_t i, std::size_t n, const std::string& name) {
        progress.stage("filter " + std::to_string(i + 1) + "/" + std::to_string(n) + ": " + name);
    };
    const GradientFunction truth = loaded.truth ? loaded.truth->gradient : GradientFunction{};
    const FilterBenchmark b = benchmark_filters(v, iso, filters, truth, opt);
    progress.finish();

    if (!o.csv.empty()) write_file_atomically(o.csv, bench_csv(b));
    if (!o.plot.empty()) {
        std::string title = "Normal error against time: " + v.source;
        if (o.volume.noise > 0) title += ", noise " + format_number(o.volume.noise);
        write_file_atomically(o.plot, bench_svg(b, title));
    }

    if (o.report.json) {
        nlohmann::json j;
        j["volume"] = v.source;
        j["dims"] = {v.dims[0], v.dims[1], v.dims[2]};
        j["iso"] = iso;
        j["noise"] = o.volume.noise;
        j["repeat"] = o.repeat;
        j["threads"] = o.threads;
        j["filters"] = nlohmann::json::array();
        nlohmann::json front = nlohmann::json::array();
        for (const auto& r : b.rows) {
            j["filters"].push_back(row_json(r));
            if (r.pareto) front.push_back(r.name);
        }
        j["pareto"] = front;
        j["csv"] = o.csv.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.csv);
        j["plot"] = o.plot.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.plot);
        print_json(j);
        return;
    }
    print_field("volume", loaded.description);
    print_field("iso", format_number(iso));
    print_field("runs", std::to_string(o.repeat) + " per filter (median times); errors in degrees" +
                            std::string(truth ? "" : ": none, the exact gradient is not known"));
    std::fputs(bench_table(b).c_str(), stdout);
    if (!o.csv.empty()) print_field("csv", o.csv);
    if (!o.plot.empty()) print_field("plot", o.plot);
    std::fflush(stdout);
}

}  // namespace

void register_bench(CLI::App& app) {
    auto o = std::make_shared<BenchOptions>();
    auto* cmd = app.add_subcommand("bench", "speed and normal accuracy of each gradient filter, with the Pareto front");
    add_volume_options(*cmd, o->volume);
    add_iso_option(*cmd, o->iso);
    cmd->add_option("--filters", o->filters,
                    "comma-separated filters, e.g. central,sobel,goss:4,goss:8:9,goss:4:7+s0.8 (default: central, "
                    "sobel, zucker-hummel, farid5, farid7, goss taps 5/7/9/11 x alpha 0/2/4/8/16 without the "
                    "unnormalisable alpha 0 at 5 and 9 taps)");
    cmd->add_option("--repeat", o->repeat, "runs per filter; times are the median")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    cmd->add_option("--csv", o->csv, "also write the table as CSV");
    cmd->add_option("--plot", o->plot, "write an SVG of error against time with the Pareto front (samples only)");
    add_threads_option(*cmd, o->threads);
    add_frame_option(*cmd, o->frame);
    add_output_options(*cmd, o->report);
    cmd->callback([o] { run_bench(*o); });
}

}  // namespace isokit::cli
