// Marching-cubes benchmark: stage times, triangles per second and peak memory for one volume, iso
// value and filter. Prints one JSON object per run on stdout (read by mc_vs_vtk_skimage.py).
//
//   bench_marching_cubes --write SPEC FILE.raw      write a sample as raw f32 (x fastest) and exit
//   bench_marching_cubes FILE.raw NX NY NZ ISO FILTER THREADS [REPEAT]
//
// Reading the volume from a raw file (not building the sample in-process) keeps the peak resident
// memory down to what the extraction itself needs beside the volume.
#include <sys/resource.h>
#include <time.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "isokit/gradient/filter.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/metrics/timer.hpp"
#include "isokit/samples/sample.hpp"
#include "isokit/surface/marching_cubes.hpp"

using namespace isokit;

namespace {

// Peak and current resident set, bytes (Linux /proc/self/status).
std::size_t status_kb(const char* key) {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(key, 0) == 0) return std::strtoull(line.c_str() + std::strlen(key), nullptr, 10);
    return 0;
}

// FNV-1a of the mesh arrays: equal across builds and thread counts exactly when the bytes are.
std::uint64_t mesh_hash(const TriangleMesh& m) {
    std::uint64_t h = 1469598103934665603ull;
    auto eat = [&](const void* data, std::size_t bytes) {
        const auto* b = static_cast<const unsigned char*>(data);
        for (std::size_t q = 0; q < bytes; ++q) h = (h ^ b[q]) * 1099511628211ull;
    };
    eat(m.positions.data(), m.positions.size() * sizeof(Vec3f));
    eat(m.normals.data(), m.normals.size() * sizeof(Vec3f));
    eat(m.indices.data(), m.indices.size() * sizeof(std::uint32_t));
    return h;
}

long minor_faults() {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_minflt;
}

double cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

int write_sample(const std::string& spec, const std::string& path) {
    Sample s = make_sample(parse_sample_spec(spec));
    const Volume& v = s.volume;
    std::vector<float> voxels(v.voxel_count());
    for (std::size_t q = 0; q < voxels.size(); ++q)
        voxels[q] =
            static_cast<float>(v.value(q % v.dims[0], (q / v.dims[0]) % v.dims[1], q / (v.dims[0] * v.dims[1])));
    // One large write, as programs that save volumes do: the page cache then holds the file in
    // large folios, which a reader's mapping maps 2 MiB at a time (written 4 bytes per fwrite,
    // it held 4 KiB folios, and the first pass over the mapped torus cost 23 ms CPU instead of 6).
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return 1;
    const bool written = std::fwrite(voxels.data(), sizeof(float), voxels.size(), f) == voxels.size();
    if (std::fclose(f) != 0 || !written) return 1;
    std::cout << "{\"spec\": \"" << spec << "\", \"dims\": [" << v.dims[0] << ", " << v.dims[1] << ", " << v.dims[2]
              << "], \"iso\": " << s.iso << "}\n";
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        if (argc == 4 && std::string(argv[1]) == "--write") return write_sample(argv[2], argv[3]);
        if (argc < 8) {
            std::cerr << "usage: " << argv[0]
                      << " --write SPEC FILE.raw | FILE.raw NX NY NZ ISO FILTER THREADS [REPEAT]\n";
            return 2;
        }
        const Dims dims{std::stoull(argv[2]), std::stoull(argv[3]), std::stoull(argv[4])};
        const double iso = std::stod(argv[5]);
        const std::string filter = argv[6];
        const int threads = std::stoi(argv[7]);
        const int repeat = argc > 8 ? std::stoi(argv[8]) : 1;
        Volume v = make_volume(dims, VoxelType::f32, argv[1]);
        {
            std::FILE* f = std::fopen(argv[1], "rb");
            auto& data = std::get<std::vector<float>>(v.voxels);
            if (!f || std::fread(data.data(), sizeof(float), data.size(), f) != data.size()) {
                std::cerr << argv[1] << ": cannot read " << data.size() << " floats\n";
                return 1;
            }
            std::fclose(f);
        }
        // Memory is reported beyond the loaded volume, as the Python script does for VTK and skimage.
        const std::size_t base_kb = status_kb("VmRSS:");
        for (int r = 0; r < repeat; ++r) {
            Timer t;
            const double cpu0 = cpu_seconds();
            const long faults0 = minor_faults();
            const GradientField field(v, make_filter(parse_filter(filter)));
            const double field_s = t.seconds();
            MarchingCubesOptions opt;
            opt.threads = threads;
            MarchingCubesStats st;
            TriangleMesh mesh = marching_cubes(v, iso, field, opt, &st);
            const double cpu = cpu_seconds() - cpu0;
            const long faults = minor_faults() - faults0;
            const std::size_t mesh_bytes = mesh.positions.size() * sizeof(Vec3f) * 2 + mesh.indices.size() * 4;
            const std::size_t peak = (status_kb("VmHWM:") - base_kb) * 1024;
            std::cout << "{\"tool\": \"isokit\", \"filter\": \"" << filter << "\", \"threads\": " << threads
                      << ", \"field_s\": " << field_s << ", \"classify_s\": " << st.classify_seconds
                      << ", \"allocate_s\": " << st.allocate_seconds << ", \"normals_s\": " << st.normals_seconds
                      << ", \"triangles_s\": " << st.triangles_seconds
                      << ", \"total_s\": " << st.total_seconds + field_s << ", \"cpu_s\": " << cpu
                      << ", \"vertices\": " << st.vertices << ", \"triangles\": " << st.triangles
                      << ", \"tri_per_s\": " << double(st.triangles) / (st.total_seconds + field_s)
                      << ", \"gradient_points\": " << st.gradient_points
                      << ", \"gradient_cache_bytes\": " << st.gradient_cache_bytes
                      << ", \"interior_vertices\": " << st.interior_vertices << ", \"tunnels\": " << st.tunnels
                      << ", \"volume_bytes\": " << v.byte_size() << ", \"mesh_bytes\": " << mesh_bytes
                      << ", \"peak_bytes\": " << peak << ", \"page_faults\": " << faults << ", \"mesh_hash\": \""
                      << std::hex << mesh_hash(mesh) << std::dec << "\"}" << std::endl;
        }
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 1;
    }
}
