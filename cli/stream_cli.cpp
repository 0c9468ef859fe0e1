#include "stream_cli.hpp"

#include <filesystem>

#include "auto_gradient.hpp"
#include "isokit/export/mesh_io.hpp"
#include "isokit/export/scene.hpp"
#include "isokit/metrics/timer.hpp"
#include "isokit/samples/sample.hpp"
#include "isokit/stream/part_file.hpp"
#include "isokit/stream/stream_extract.hpp"
#include "isokit/surface/dividing_cubes.hpp"
#include "progress.hpp"
#include "report.hpp"

namespace isokit::cli {

namespace {

struct Block {
    std::size_t index = 0, count = 0;
};

Block parse_block(const std::string& text) {
    const auto slash = text.find('/');
    Block b;
    std::size_t used_i = 0, used_n = 0;
    try {
        if (slash == std::string::npos) throw std::invalid_argument("");
        b.index = std::stoul(text.substr(0, slash), &used_i);
        b.count = std::stoul(text.substr(slash + 1), &used_n);
    } catch (const std::exception&) {
        throw CLI::ValidationError("--block", "'" + text + "' is not I/N (block I of N, I from 0)");
    }
    if (used_i != slash || used_n != text.size() - slash - 1 || b.count == 0 || b.index >= b.count)
        throw CLI::ValidationError("--block", "'" + text + "' is not I/N with 0 <= I < N");
    return b;
}

// The usage checks of the out-of-core modes, before any voxel is read.
void check_stream_usage(const StreamExtractRequest& r) {
    const std::string mode = r.stream.mpi ? "--mpi" : r.stream.block.empty() ? "streaming" : "--block";
    if (is_sample_spec(r.volume.spec))
        throw CLI::ValidationError("VOLUME", mode + " reads a volume file plane by plane; samples are made in memory");
    if (!r.volume.slices.empty())
        throw CLI::ValidationError("--slices", mode + " needs one volume file; slice stacks are read whole");
    if (r.scene.isos.size() != 1)
        throw CLI::ValidationError("--iso", mode + " extracts one iso value (give exactly one)");
    if (r.gradient.name == "auto")
        throw CLI::ValidationError("--gradient", "auto chooses from the whole volume's noise; " + mode +
                                                     " needs a named filter (e.g. isokit extract --gradient auto "
                                                     "on a part, or `isokit filter`)");
    if (r.scene.components.active())
        throw CLI::ValidationError("--largest", mode + " cannot filter pieces: they span slabs");
    if (!r.decimate.faces.empty()) throw CLI::ValidationError("--faces", mode + " does not decimate");
    if (!r.scene.region.empty()) throw CLI::ValidationError("--region", mode + " extracts whole planes");
    if (r.output.output.find("%d") != std::string::npos)
        throw CLI::ValidationError("-o", "one iso value, one file: no %d with " + mode);
    if (r.stream.mpi && !r.stream.block.empty())
        throw CLI::ValidationError("--mpi", "writes one file with every rank; --block writes one part (give one)");
    if (!r.stream.block.empty()) {
        if (r.stream.parts.empty())
            throw CLI::ValidationError("--parts", "--block I/N writes its part into --parts DIR");
        if (!r.output.output.empty())
            throw CLI::ValidationError("-o",
                                       "--block writes a part into --parts DIR; `isokit merge DIR -o OUT` "
                                       "writes the output");
    } else {
        if (!r.stream.parts.empty()) throw CLI::ValidationError("--parts", "goes with --block I/N");
        if (r.output.output.empty()) throw CLI::ValidationError("-o", "is required");
    }
}

std::string frame_name(Frame f) { return f == Frame::world ? "world" : "index"; }

}  // namespace

void write_whole_output(const std::string& path, TriangleMesh&& mesh, const ExportOptions& exp,
                        const PartParams& params, double iso) {
    const ExportFormat format = export_format_for(path, exp.format);
    const bool gltf = format == ExportFormat::gltf || format == ExportFormat::glb;
    if (params.points()) {
        PointCloud cloud{std::move(mesh.positions), std::move(mesh.normals),
                         params.identity.at("points").at("spacing").get<double>()};
        ExportOptions e = exp;
        if (gltf) e.placement = params.root;
        write_points(path, cloud, e);
    } else if (gltf) {
        Scene scene;
        scene.root = params.root;
        scene.meshes.push_back(
            {"iso " + format_number(iso), &mesh, nullptr, nullptr, surface_material(mesh, params.color), iso});
        write_scene(path, scene, exp);
    } else {
        ExportOptions one = exp;
        one.metadata.iso = iso;
        write_mesh(path, mesh, one);
    }
}

void add_stream_options(CLI::App& cmd, StreamCliOptions& o) {
    auto* group = "Large volumes";
    cmd.add_flag("--stream", o.stream,
                 "read the volume plane by plane (out of core) even when it fits; a volume file larger than half of "
                 "--max-memory streams anyway")
        ->group(group);
    cmd.add_option("--block", o.block, "extract only block I of N (I/N, from 0; see `isokit plan`) into --parts DIR")
        ->group(group);
    cmd.add_flag("--mpi", o.mpi,
                 "run as one rank of `mpirun -np N isokit extract ... --mpi`: each rank extracts its own slabs; "
                 "binary PLY is written by all ranks with MPI-IO, other formats by rank 0")
        ->group(group);
    cmd.add_option("--parts", o.parts, "folder for --block's part file (`isokit merge DIR` joins them)")->group(group);
}

bool wants_streaming(const StreamExtractRequest& r) {
    if (r.stream.stream || r.stream.mpi || !r.stream.block.empty() || !r.stream.parts.empty()) return true;
    if (r.volume.max_memory == 0 || is_sample_spec(r.volume.spec) || !r.volume.slices.empty()) return false;
    VoxelLayout layout;
    ReadOptions read;
    read.layout = &layout;
    try {
        const Volume header = read_volume(r.volume.spec, raw_file_options(r.volume), read);
        return header.voxel_count() * type_size(header.type()) > r.volume.max_memory / 2;
    } catch (const Error&) {
        return false;  // text encodings and the like: the whole-volume reader says what it thinks
    }
}

std::string params_text(const PartParams& p) {
    nlohmann::ordered_json j;
    j["identity"] = p.identity;
    const ExportMetadata& m = p.metadata;
    j["metadata"] = {{"volume", m.volume},
                     {"iso", m.iso ? nlohmann::json(*m.iso) : nlohmann::json(nullptr)},
                     {"filter", m.filter},
                     {"alpha", m.alpha ? nlohmann::json(*m.alpha) : nlohmann::json(nullptr)},
                     {"taps", m.taps ? nlohmann::json(*m.taps) : nlohmann::json(nullptr)},
                     {"unit", m.unit},
                     {"space", m.space}};
    j["generator"] = p.generator;
    j["root"] = p.root;
    j["color"] = p.color;
    return j.dump();
}

PartParams parse_params(const std::string& text, const std::string& where) {
    PartParams p;
    try {
        const nlohmann::json j = nlohmann::json::parse(text);
        p.identity = j.at("identity");
        const auto& m = j.at("metadata");
        p.metadata.volume = m.at("volume").get<std::string>();
        if (!m.at("iso").is_null()) p.metadata.iso = m.at("iso").get<double>();
        p.metadata.filter = m.at("filter").get<std::string>();
        if (!m.at("alpha").is_null()) p.metadata.alpha = m.at("alpha").get<double>();
        if (!m.at("taps").is_null()) p.metadata.taps = m.at("taps").get<int>();
        p.metadata.unit = m.at("unit").get<std::string>();
        p.metadata.space = m.at("space").get<std::string>();
        p.generator = j.at("generator").get<std::string>();
        p.root = j.at("root").get<std::array<double, 16>>();
        p.color = j.at("color").get<std::array<float, 4>>();
    } catch (const std::exception& e) {
        throw Error(where + ": part parameters are malformed: " + e.what());
    }
    return p;
}

StreamSetup prepare_stream(const StreamExtractRequest& r, Progress& progress) {
    const bool block_mode = !r.stream.block.empty();
    StreamSetup s{block_mode ? ExportOptions{} : resolve_export(r.output, r.points != nullptr, r.report.json),
                  {resolve_filter(r.gradient), build_filter(r.gradient)},
                  r.scene.isos[0],
                  nullptr,
                  {},
                  {},
                  {}};
    progress.stage("reading the header of " + r.volume.spec);
    s.source = std::make_unique<PlaneSource>(r.volume.spec, raw_file_options(r.volume));
    LoadedVolume loaded;
    loaded.volume = s.source->geometry();
    loaded.description = r.volume.spec;
    const Volume& g = loaded.volume;

    record_extraction(s.exp, g.source, s.iso, s.chosen);
    s.exp.metadata.unit = world_unit(r.scene, loaded, r.volume);
    s.exp.metadata.space = g.space;
    s.params.metadata = s.exp.metadata;
    s.params.generator = s.exp.generator;
    s.params.root = scene_root(r.scene, loaded, r.volume);
    s.params.color = surface_color(r.scene, 0);
    s.params.identity = {{"dims", g.dims},
                         {"type", std::string(type_name(g.type()))},
                         {"iso", s.iso},
                         {"filter", s.chosen.filter.name},
                         {"frame", frame_name(r.frame)},
                         {"scale", g.scale},
                         {"offset", g.offset}};
    s.job.filter = s.chosen.filter;
    s.job.iso = s.iso;
    if (r.points) {
        DividingCubesOptions dc;
        dc.spacing = r.points->spacing;
        dc.image_size = r.points->image_size;
        s.job.points = true;
        s.job.subdivisions = dividing_cubes_subdivisions(g, dc);  // of the whole volume's geometry
        s.job.project = r.points->project;
        const double spacing = dividing_cubes_point_spacing(g, s.job.subdivisions);
        s.params.identity["points"] = {
            {"subdivisions", s.job.subdivisions}, {"project", s.job.project}, {"spacing", spacing}};
    }
    s.options.max_bytes = r.volume.max_memory;
    s.options.threads = r.threads;
    s.options.frame = r.frame;
    return s;
}

nlohmann::json stream_json(const StreamExtractRequest& r, const StreamSetup& s, const StreamStats& st,
                           const std::string& mode, const std::string& written, std::size_t peak) {
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(written, ec);
    nlohmann::json j;
    if (s.job.points) {  // the keys of the in-core `points --json`
        j["points"] = st.vertices;
        j["spacing"] = s.params.identity["points"]["spacing"];
        j["subdivisions"] = s.job.subdivisions;
    } else {
        j["vertices"] = st.vertices;
    }
    j["triangles"] = st.triangles;
    j["seconds"] = st.count_seconds + st.emit_seconds;
    j["output"] = written;
    j["volume"] = s.source->geometry().source;
    j["iso"] = s.iso;
    j["filter"] = s.chosen.filter.name;
    j["unit"] = s.exp.metadata.unit;
    j["mode"] = mode;
    j["peak_bytes"] = peak;
    j["estimate_bytes"] = st.estimate_bytes;
    j["max_memory"] = r.volume.max_memory > 0 ? nlohmann::json(r.volume.max_memory) : nlohmann::json(nullptr);
    j["slabs"] = st.slabs;
    j["bytes_read"] = st.bytes_read;
    j["count_seconds"] = st.count_seconds;
    j["emit_seconds"] = st.emit_seconds;
    j["bytes"] = ec ? nlohmann::json(nullptr) : nlohmann::json(bytes);
    return j;
}

void print_stream_fields(const StreamSetup& s, const StreamStats& st, const std::string& label,
                         const std::string& written, const std::string& mode, std::size_t peak) {
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(written, ec);
    print_field(label, written + (ec ? "" : " (" + format_bytes(static_cast<double>(bytes)) + ")"));
    if (s.job.points)
        print_field("points", std::to_string(st.vertices) + " at iso " + format_number(s.iso) + " (" +
                                  std::to_string(s.job.subdivisions) + " subdivisions per cell edge)");
    else
        print_field("surface", std::to_string(st.vertices) + " vertices, " + std::to_string(st.triangles) +
                                   " triangles at iso " + format_number(s.iso));
    print_field("filter", s.chosen.filter.name);
    print_field("mode", mode + ", " + std::to_string(st.slabs) + " slabs, peak memory " +
                            format_bytes(static_cast<double>(peak)));
    print_field("seconds", format_number(st.count_seconds) + " count, " + format_number(st.emit_seconds) + " emit");
}

void run_stream_extract(const StreamExtractRequest& r) {
    check_stream_usage(r);
    check_frame_options(r.scene);
    if (r.stream.mpi) return run_mpi_extract(r);
    const bool block_mode = !r.stream.block.empty();
    const Block block = block_mode ? parse_block(r.stream.block) : Block{};
    const Timer total;
    Progress progress(r.report);
    StreamSetup s = prepare_stream(r, progress);
    const Volume& g = s.source->geometry();
    StreamOptions& so = s.options;
    std::string written;
    StreamStats st;
    const std::string method = s.job.points ? "dividing cubes" : "marching cubes";
    progress.stage(block_mode ? "block " + r.stream.block + ", " + method + ", " + s.chosen.filter.name
                              : "streaming " + method + ", " + s.chosen.filter.name);
    if (block_mode) {
        so.cells = block_ranges(g.dims[2], block.count)[block.index];
        std::error_code ec;
        std::filesystem::create_directories(r.stream.parts, ec);
        written = (std::filesystem::path(r.stream.parts) / part_file_name(block.index, block.count)).string();
        PartHeader h;
        h.block = block.index;
        h.blocks = block.count;
        h.cells = so.cells;
        h.params = params_text(s.params);
        PartSink sink(written, h);
        st = stream_extract(*s.source, s.job, sink, so);
    } else {
        written = r.output.output;
        if (s.exp.format == ExportFormat::ply && !s.exp.ascii) {
            PlySink sink(written, s.exp, s.job.points);
            st = stream_extract(*s.source, s.job, sink, so);
        } else {
            MeshSink sink;
            st = stream_extract(*s.source, s.job, sink, so);
            progress.stage("writing " + written);
            write_whole_output(written, std::move(sink.mesh), s.exp, s.params, s.iso);
        }
    }
    progress.finish();
    const std::size_t peak = peak_resident_bytes();
    const std::string mode = block_mode ? "block" : "streaming";
    if (r.report.json) {
        nlohmann::json j = stream_json(r, s, st, mode, written, peak);
        j["total_seconds"] = total.seconds();
        if (block_mode) {
            j["output"] = nullptr;
            j["block"] = block.index;
            j["blocks"] = block.count;
            j["cells"] = {so.cells.begin, so.cells.end};
            j["part"] = written;
        }
        print_json(j);
        return;
    }
    print_stream_fields(s, st, block_mode ? "part" : "output", written,
                        block_mode ? "block " + r.stream.block : "streaming", peak);
}

}  // namespace isokit::cli
