// Export figures for BENCHMARKS.md: file size and write time per format for the torus mesh, and
// the angular error that Draco's and meshopt's normal quantisation adds per bit depth, next to the
// difference between the filters being compared (center difference vs Goss alpha=4).
// Usage: bench_export [VOLUME_SPEC] [SCRATCH_DIR]   (default sample:torus, /tmp/isokit-bench-export)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <functional>
#include <unordered_map>

#include "../../libextract/src/export/draco_encoder.hpp"
#include "isokit/export/mesh_io.hpp"
#include "isokit/gradient/filter.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/metrics/angular_error.hpp"
#include "isokit/metrics/timer.hpp"
#include "isokit/samples/sample.hpp"
#include "isokit/surface/marching_cubes.hpp"

using namespace isokit;

namespace {

TriangleMesh extract(const Sample& s, const char* filter) {
    const GradientField field(s.volume, make_filter(parse_filter(filter)));
    return marching_cubes(s.volume, s.iso, field);
}

// Draco renumbers vertices: pair each decoded vertex with the nearest written one (spatial hash).
std::vector<std::size_t> match(const TriangleMesh& written, const TriangleMesh& decoded, double cell) {
    auto key = [&](const Vec3f& p, int dx, int dy, int dz) {
        const long long x = std::llround(std::floor(p[0] / cell)) + dx, y = std::llround(std::floor(p[1] / cell)) + dy,
                        z = std::llround(std::floor(p[2] / cell)) + dz;
        return (x * 73856093LL) ^ (y * 19349663LL) ^ (z * 83492791LL);
    };
    std::unordered_multimap<long long, std::size_t> grid;
    for (std::size_t i = 0; i < written.positions.size(); ++i) grid.emplace(key(written.positions[i], 0, 0, 0), i);
    std::vector<std::size_t> out(decoded.positions.size());
    for (std::size_t i = 0; i < decoded.positions.size(); ++i) {
        double best = 1e300;
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    auto [a, b] = grid.equal_range(key(decoded.positions[i], dx, dy, dz));
                    for (auto it = a; it != b; ++it) {
                        const double d =
                            length(to_double(decoded.positions[i]) - to_double(written.positions[it->second]));
                        if (d < best) best = d, out[i] = it->second;
                    }
                }
    }
    return out;
}

double cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

// Median wall and CPU seconds of `runs` calls. On a shared machine CPU time is the figure to trust;
// wall time also holds the fsync of each atomic write.
std::pair<double, double> median_seconds(const std::function<void()>& f, int runs = 5) {
    std::vector<double> wall, cpu;
    for (int r = 0; r < runs; ++r) {
        Timer timer;
        const double c0 = cpu_seconds();
        f();
        cpu.push_back(cpu_seconds() - c0);
        wall.push_back(timer.seconds());
    }
    std::sort(wall.begin(), wall.end());
    std::sort(cpu.begin(), cpu.end());
    return {wall[runs / 2], cpu[runs / 2]};
}

}  // namespace

int main(int argc, char** argv) {
    const std::string spec = argc > 1 ? argv[1] : "sample:torus";
    const std::string dir = argc > 2 ? argv[2] : "/tmp/isokit-bench-export";
    std::filesystem::create_directories(dir);
    const Sample s = make_sample(parse_sample_spec(spec));
    const TriangleMesh central = extract(s, "central");
    const TriangleMesh goss = extract(s, "goss:4:7");
    std::printf("mesh: %s, marching cubes at iso %g: %zu vertices, %zu triangles\n\n", spec.c_str(), s.iso,
                goss.vertex_count(), goss.triangle_count());

    const AngularErrorStats filters = summarize(angular_errors(central.normals, goss.normals));
    std::printf("center difference vs goss:4:7, same vertices: mean %.3f, p95 %.3f, max %.3f deg\n\n", filters.mean,
                filters.p95, filters.max);

    const Bounds b = bounds_of(goss.positions);
    const double extent = std::max({b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]});
    std::printf("| normal bits | Draco mean | Draco p95 | Draco max | meshopt mean | meshopt p95 | meshopt max |\n");
    std::printf("|---|---|---|---|---|---|---|\n");
    for (int bits : {6, 8, 10, 12, 14, 16}) {
        DracoOptions d;
        d.enabled = true;
        d.normal_bits = bits;
        d.position_bits = 16;
        const DracoPayload p = encode_draco("bench", view_of(goss), nullptr, nullptr, d);
        const auto m = match(goss, p.decoded, extent / 256);
        std::vector<Vec3f> ref(m.size());
        for (std::size_t i = 0; i < m.size(); ++i) ref[i] = goss.normals[m[i]];
        const AngularErrorStats de = summarize(angular_errors(p.decoded.normals, ref));
        ExportOptions mo;
        mo.meshopt.enabled = true;
        mo.meshopt.normal_bits = bits;
        mo.meshopt.position_bits = 16;
        write_mesh(dir + "/q.glb", goss, mo);
        const AngularErrorStats me = summarize(angular_errors(read_mesh(dir + "/q.glb").normals, goss.normals));
        std::printf("| %d | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f |\n", bits, de.mean, de.p95, de.max, me.mean,
                    me.p95, me.max);
    }

    struct Format {
        const char* name;
        const char* file;
        ExportOptions options;
    };
    ExportOptions ascii, draco, meshopt;
    ascii.ascii = true;
    draco.draco.enabled = true;
    meshopt.meshopt.enabled = true;
    const Format formats[] = {{"PLY binary", "t.ply", {}},
                              {"PLY ASCII", "ta.ply", ascii},
                              {"GLB", "t.glb", {}},
                              {".gltf + .bin", "t.gltf", {}},
                              {"GLB Draco (defaults)", "td.glb", draco},
                              {"GLB meshopt (defaults)", "tm.glb", meshopt},
                              {"OBJ (OpenMesh)", "t.obj", {}},
                              {"OFF (OpenMesh)", "t.off", {}}};
    std::printf("\n| format | bytes | bytes/triangle | write CPU ms | write wall ms |\n|---|---|---|---|---|\n");
    for (const Format& f : formats) {
        const std::string path = dir + "/" + f.file;
        const auto [wall, cpu] = median_seconds([&] { write_mesh(path, goss, f.options); });
        std::uintmax_t bytes = std::filesystem::file_size(path);
        if (std::string(f.file) == "t.gltf") bytes += std::filesystem::file_size(dir + "/t.bin");
        std::printf("| %s | %ju | %.2f | %.0f | %.0f |\n", f.name, bytes, double(bytes) / goss.triangle_count(),
                    cpu * 1e3, wall * 1e3);
    }
    return 0;
}
