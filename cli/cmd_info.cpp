// isokit info VOLUME: what a volume is (dims, type, spacing, origin, value range) and a suggested
// iso value (Otsu's threshold of its histogram).
#include <memory>

#include "commands.hpp"
#include "isokit/otsu_threshold.hpp"
#include "options.hpp"
#include "progress.hpp"
#include "report.hpp"

namespace isokit::cli {

namespace {

struct InfoOptions {
    VolumeOptions volume;
    OutputOptions output;
};

void run_info(const InfoOptions& o) {
    Progress progress(o.output);
    progress.stage("reading " + o.volume.spec);
    LoadedVolume loaded = load_volume(o.volume);
    const Volume& v = loaded.volume;
    progress.stage("histogram");
    const auto range = value_range(v, v.source);
    const double suggested = otsu_threshold(v, 256, v.source);
    progress.finish();

    if (o.output.json) {
        nlohmann::json j;
        j["source"] = v.source;
        j["dims"] = {v.dims[0], v.dims[1], v.dims[2]};
        j["spacing"] = {v.spacing[0], v.spacing[1], v.spacing[2]};
        j["origin"] = {v.origin[0], v.origin[1], v.origin[2]};
        nlohmann::json directions = nlohmann::json::array();  // column c: the world direction of index axis c
        for (int c = 0; c < 3; ++c) directions.push_back({v.directions[0][c], v.directions[1][c], v.directions[2][c]});
        j["directions"] = directions;
        j["space"] = v.space;
        j["unit"] = v.unit;
        j["type"] = std::string(type_name(v.type()));
        j["range"] = {range[0], range[1]};
        j["suggested_iso"] = suggested;
        j["voxels"] = v.voxel_count();
        j["bytes"] = v.byte_size();
        j["scale"] = v.scale;
        j["offset"] = v.offset;
        j["sample"] = loaded.is_sample;
        if (loaded.natural_iso) j["sample_iso"] = *loaded.natural_iso;
        if (loaded.is_sample) j["description"] = loaded.description;
        print_json(j);
        return;
    }
    print_field("volume", v.source);
    if (loaded.is_sample) print_field("sample", loaded.description);
    print_field("dims", std::to_string(v.dims[0]) + " x " + std::to_string(v.dims[1]) + " x " +
                            std::to_string(v.dims[2]) + "  (" + std::to_string(v.voxel_count()) + " voxels, " +
                            format_bytes(static_cast<double>(v.byte_size())) + ")");
    print_field("type", std::string(type_name(v.type())));
    print_field("spacing", format_vec(v.spacing));
    print_field("origin", format_vec(v.origin) + (v.unit.empty() ? "" : " " + v.unit));
    if (!is_identity(v.directions))
        for (int c = 0; c < 3; ++c)
            print_field(std::string("direction ") + "ijk"[c],
                        format_vec(Vec3{v.directions[0][c], v.directions[1][c], v.directions[2][c]}));
    if (!v.space.empty()) print_field("space", v.space);
    if (v.scale != 1.0 || v.offset != 0.0)
        print_field("value map", format_number(v.scale) + " * stored + " + format_number(v.offset));
    print_field("range", format_number(range[0]) + " .. " + format_number(range[1]));
    print_field("suggested iso", format_number(suggested) + "  (Otsu)");
    if (loaded.natural_iso) print_field("sample iso", format_number(*loaded.natural_iso));
}

}  // namespace

void register_info(CLI::App& app) {
    auto o = std::make_shared<InfoOptions>();
    auto* cmd = app.add_subcommand("info", "dims, type, spacing, origin, value range and a suggested iso value");
    add_volume_options(*cmd, o->volume);
    add_output_options(*cmd, o->output);
    cmd->callback([o] { run_info(*o); });
}

}  // namespace isokit::cli
