// isokit merge DIR -o OUT: joins the part files of `extract --block I/N --parts DIR` into the file
// one run writes (the same bytes), after checking them as a set.
#include <filesystem>
#include <memory>

#include "commands.hpp"
#include "isokit/metrics/timer.hpp"
#include "isokit/stream/part_file.hpp"
#include "options.hpp"
#include "progress.hpp"
#include "report.hpp"
#include "stream_cli.hpp"

namespace isokit::cli {

namespace {

struct MergeOptions {
    std::string parts;
    ExportCliOptions output;
    OutputOptions report;
};

void run_merge(const MergeOptions& o) {
    ExportOptions exp = resolve_export(o.output, false, o.report.json);
    const Timer total;
    Progress progress(o.report);
    progress.stage("checking the parts in " + o.parts);
    const MergePlan plan = plan_merge(o.parts);
    const PartParams params = parse_params(plan.headers[0].params, plan.files[0]);
    exp.metadata = params.metadata;
    exp.generator = params.generator;
    const double iso = params.metadata.iso.value_or(0.0);
    progress.stage("merging " + std::to_string(plan.files.size()) + " parts into " + o.output.output);
    if (exp.format == ExportFormat::ply && !exp.ascii) {
        PlySink sink(o.output.output, exp, params.points());
        merge_parts(plan, sink);
    } else {
        MeshSink sink;
        merge_parts(plan, sink);
        write_whole_output(o.output.output, std::move(sink.mesh), exp, params, iso);
    }
    progress.finish();
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(o.output.output, ec);
    if (o.report.json) {
        nlohmann::json j;
        j["parts"] = plan.files.size();
        j[params.points() ? "points" : "vertices"] = plan.vertices;
        j["triangles"] = plan.triangles;
        j["output"] = o.output.output;
        j["peak_bytes"] = peak_resident_bytes();
        j["total_seconds"] = total.seconds();
        j["bytes"] = ec ? nlohmann::json(nullptr) : nlohmann::json(bytes);
        print_json(j);
        return;
    }
    print_field("output", o.output.output + (ec ? "" : " (" + format_bytes(static_cast<double>(bytes)) + ")"));
    if (params.points())
        print_field("points", std::to_string(plan.vertices) + " from " + std::to_string(plan.files.size()) + " parts");
    else
        print_field("surface", std::to_string(plan.vertices) + " vertices, " + std::to_string(plan.triangles) +
                                   " triangles from " + std::to_string(plan.files.size()) + " parts");
}

}  // namespace

void register_merge(CLI::App& app) {
    auto o = std::make_shared<MergeOptions>();
    auto* cmd = app.add_subcommand("merge", "join the part files of extract --block I/N into one PLY or glTF file");
    cmd->add_option("DIR", o->parts, "the --parts folder of the blocks")->required();
    add_export_options(*cmd, o->output, false);
    add_output_options(*cmd, o->report);
    cmd->callback([o] { run_merge(*o); });
}

}  // namespace isokit::cli
