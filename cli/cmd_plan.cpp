// isokit plan VOLUME --blocks N: the z ranges of the blocks of `extract --block I/N`, with the
// planes each reads (its cells and the filter's ghost planes), from the header alone.
#include <memory>

#include "commands.hpp"
#include "isokit/io/read_volume.hpp"
#include "isokit/stream/slab_plan.hpp"
#include "options.hpp"
#include "report.hpp"

namespace isokit::cli {

namespace {

struct PlanOptions {
    VolumeOptions volume;
    GradientOptions gradient;
    OutputOptions report;
    std::size_t blocks = 1;
};

void run_plan(const PlanOptions& o) {
    if (is_sample_spec(o.volume.spec))
        throw CLI::ValidationError("VOLUME", "plan splits a volume file; samples are made in memory");
    const GradientFilter filter = build_filter(o.gradient);
    VoxelLayout layout;
    ReadOptions read;
    read.layout = &layout;
    Volume g = read_volume(o.volume.spec, raw_file_options(o.volume), read);
    if (g.source.empty()) g.source = o.volume.spec;
    const std::vector<ZRange> blocks = block_ranges(g.dims[2], o.blocks);
    SlabShape shape;
    shape.dims = g.dims;
    shape.voxel_bytes = type_size(g.type());
    shape.radius = filter.radius();
    nlohmann::json list = nlohmann::json::array();
    for (std::size_t b = 0; b < blocks.size(); ++b) {
        const ZRange planes = slab_planes(blocks[b], g.dims[2], filter.radius());
        list.push_back({{"block", b},
                        {"cells", {blocks[b].begin, blocks[b].end}},
                        {"planes", {planes.begin, planes.end}},
                        {"bytes", planes.size() * shape.plane_bytes()}});
    }
    if (o.report.json) {
        nlohmann::json j;
        j["volume"] = g.source;
        j["dims"] = g.dims;
        j["type"] = std::string(type_name(g.type()));
        j["filter"] = filter.name;
        j["radius"] = filter.radius();
        j["cell_rows"] = g.dims[2] - 1;
        j["minimum_memory"] = minimum_stream_bytes(shape);
        j["blocks"] = list;
        print_json(j);
        return;
    }
    print_field("volume", g.source + ", " + std::to_string(g.dims[0]) + " x " + std::to_string(g.dims[1]) + " x " +
                              std::to_string(g.dims[2]) + " " + std::string(type_name(g.type())));
    print_field("filter", filter.name + " (reaches " + std::to_string(filter.radius()) + " planes)");
    print_field("minimum", format_bytes(double(minimum_stream_bytes(shape))) + " of --max-memory to stream");
    for (const auto& b : list)
        print_field("block " + std::to_string(b["block"].get<std::size_t>()),
                    "cells " + std::to_string(b["cells"][0].get<std::size_t>()) + ".." +
                        std::to_string(b["cells"][1].get<std::size_t>()) + ", reads planes " +
                        std::to_string(b["planes"][0].get<std::size_t>()) + ".." +
                        std::to_string(b["planes"][1].get<std::size_t>() - 1));
}

}  // namespace

void register_plan(CLI::App& app) {
    auto o = std::make_shared<PlanOptions>();
    auto* cmd = app.add_subcommand("plan", "the z ranges of extract --block I/N for a volume file (header only)");
    add_volume_options(*cmd, o->volume);
    add_gradient_options(*cmd, o->gradient);
    cmd->add_option("--blocks", o->blocks, "number of blocks N")->required()->check(CLI::PositiveNumber);
    add_output_options(*cmd, o->report);
    cmd->callback([o] { run_plan(*o); });
}

}  // namespace isokit::cli
