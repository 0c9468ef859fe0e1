// Renderer speed: BVH build time and rays per second at 800x800 for the paper's torus (marching
// cubes of sample:torus, central differences) and a ~1M-triangle mesh, with 1 and 2 threads, and
// the whole preview (scene copy + BVH + render + PNG encode), for both BVH build qualities. Prints
// a table of wall-clock milliseconds, then the process CPU milliseconds of the same stages (the
// honest figure on a shared, loaded machine); medians of 5 runs after one warm-up.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <vector>

#include "isokit/gradient/gradient_field.hpp"
#include "isokit/metrics/timer.hpp"
#include "isokit/render/render.hpp"
#include "isokit/samples/sample.hpp"
#include "isokit/surface/marching_cubes.hpp"

using namespace isokit;

namespace {

// A torus with ripples, nu x nv quads split in two: 2 nu nv triangles, exact normals.
TriangleMesh rippled_torus(int nu, int nv) {
    TriangleMesh m;
    const double R = 1.0, r0 = 0.4;
    for (int j = 0; j < nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            const double u = 2 * std::numbers::pi * i / nu, v = 2 * std::numbers::pi * j / nv;
            const double r = r0 * (1 + 0.03 * std::sin(40 * u) * std::sin(20 * v));
            const Vec3 p{(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)};
            const Vec3 n{std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v)};
            m.positions.push_back(to_float(p));
            m.normals.push_back(to_float(n));
        }
    }
    auto id = [&](int i, int j) { return static_cast<std::uint32_t>((j % nv) * nu + (i % nu)); };
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i)
            m.indices.insert(m.indices.end(),
                             {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    return m;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// CPU seconds of the whole process: on a loaded machine this, not the wall clock, says what the
// work costs (with one thread it equals the wall time of an idle machine).
double cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

void measure(const char* name, const TriangleMesh& mesh, const render::Device& device, render::BuildQuality q) {
    render::RenderOptions o;  // 800x800, one ray per pixel
    for (int threads : {1, 2}) {
        std::vector<double> build, trace, trace_shadow, preview, copy_cpu, build_cpu, trace_cpu, preview_cpu;
        std::size_t rays = 0, shadow_rays = 0;
        for (int run = 0; run < 6; ++run) {
            const Timer whole;
            const double c0 = cpu_seconds();
            render::Scene scene(device, q);
            scene.add_mesh(mesh);
            const double c1 = cpu_seconds();
            scene.commit(threads);
            const double c2 = cpu_seconds();
            o.threads = threads;
            o.shadows = false;
            const render::Camera cam = render::fit_camera(scene.bounds(), {}, o.width, o.height);
            render::RenderStats s;
            const render::Image im = render::render_image(scene, cam, o, &s);
            const double c3 = cpu_seconds();
            const std::string png = render::encode_png(im);
            const double whole_seconds = whole.seconds();
            const double c4 = cpu_seconds();
            o.shadows = true;
            render::RenderStats ss;
            (void)render::render_image(scene, cam, o, &ss);
            if (run == 0) continue;  // warm-up
            build.push_back(scene.build_seconds());
            trace.push_back(s.seconds);
            trace_shadow.push_back(ss.seconds);
            preview.push_back(whole_seconds);
            copy_cpu.push_back(c1 - c0);
            build_cpu.push_back(c2 - c1);
            trace_cpu.push_back(c3 - c2);
            preview_cpu.push_back(c4 - c0);
            rays = s.primary_rays;
            shadow_rays = ss.primary_rays + ss.shadow_rays;
        }
        std::printf("%-20s %-8s %9zu %3d | %8.1f %8.1f %7.2f %8.1f %7.2f %9.1f | %7.1f %7.1f %7.1f %9.1f\n", name,
                    q == render::BuildQuality::fast ? "fast" : "balanced", mesh.triangle_count(), threads,
                    1e3 * median(build), 1e3 * median(trace), rays / median(trace) / 1e6, 1e3 * median(trace_shadow),
                    shadow_rays / median(trace_shadow) / 1e6, 1e3 * median(preview), 1e3 * median(copy_cpu),
                    1e3 * median(build_cpu), 1e3 * median(trace_cpu), 1e3 * median(preview_cpu));
    }
}

}  // namespace

int main() {
    std::printf("isokit render benchmark: 800x800, 1 ray per pixel; medians of 5 runs; Embree %s\n",
                render::embree_version().c_str());
    const render::Device device;
    const Sample torus = make_sample(parse_sample_spec("sample:torus"));
    const GradientField field(torus.volume, make_filter(parse_filter("central")));
    const TriangleMesh torus_mesh = marching_cubes(torus.volume, torus.iso, field);
    const TriangleMesh big = rippled_torus(1024, 512);

    std::printf("%-20s %-8s %9s %3s | %8s %8s %7s %8s %7s %9s | %7s %7s %7s %9s\n", "mesh", "bvh", "triangles", "thr",
                "bvh_ms", "trace_ms", "Mrays/s", "shadow_ms", "Mrays/s", "preview", "cpu:copy", "bvh", "trace",
                "preview");
    for (auto q : {render::BuildQuality::fast, render::BuildQuality::balanced}) {
        measure("sample:torus (MC)", torus_mesh, device, q);
        measure("rippled torus 1M", big, device, q);
    }
    return 0;
}
