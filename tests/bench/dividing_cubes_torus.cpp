// Dividing cubes on the paper's torus: points per second, normal error per filter against the
// analytic gradient, and what --project does to the distance from the analytic surface.
//   bench_dividing_cubes [SPEC [SPACING,... [FILTER,...]]]
//   bench_dividing_cubes --one SPEC SPACING FILTER     one run (for /usr/bin/time -v peak memory)
// Prints Markdown table rows; BENCHMARKS.md ("Dividing cubes") records them. Speed is given per
// CPU second (process CPU time, all threads) as well as per wall second: on a shared machine
// the wall figure is only an upper bound on the time.
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

#include "isokit/gradient/filter.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/metrics/angular_error.hpp"
#include "isokit/metrics/timer.hpp"
#include "isokit/samples/sample.hpp"
#include "isokit/surface/dividing_cubes.hpp"

using namespace isokit;

namespace {

std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    std::string item;
    while (std::getline(in, item, ',')) out.push_back(item);
    return out;
}

// Distance along the analytic gradient to the analytic surface (Newton on the truth).
double surface_distance(const Sample& s, const Vec3& p0) {
    Vec3 p = p0;
    for (int it = 0; it < 6; ++it) {
        const Vec3 g = s.truth.gradient(p);
        const double gg = dot(g, g);
        if (!(gg > 0)) break;
        p = p - ((s.truth.value(p) - s.iso) / gg) * g;
    }
    return length(p - p0);
}

double mean_distance(const Sample& s, const PointCloud& c) {
    double sum = 0;
    for (const Vec3f& p : c.positions) sum += surface_distance(s, to_double(p));
    return c.size() ? sum / static_cast<double>(c.size()) : 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc == 5 && std::string(argv[1]) == "--one") {
        const Sample s = make_sample(parse_sample_spec(argv[2]));
        const GradientField field(s.volume, make_filter(parse_filter(argv[4])));
        DividingCubesOptions o;
        o.spacing = std::atof(argv[3]);
        DividingCubesStats st;
        const std::clock_t cpu0 = std::clock();
        const PointCloud c = dividing_cubes(s.volume, s.iso, field, o, &st);
        const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
        std::printf("%s spacing %s %s: %zu points, n = %d, %.3f s wall, %.3f s CPU (%.2f M points/CPU s)\n", argv[2],
                    argv[3], argv[4], c.size(), st.subdivisions, st.seconds, cpu, c.size() / cpu / 1e6);
        return 0;
    }
    const std::string spec = argc > 1 ? argv[1] : "sample:torus";
    const auto spacings = split(argc > 2 ? argv[2] : "1,0.5");
    const auto filters =
        split(argc > 3 ? argv[3] : "central,goss:4:7,goss:8:7,goss:16:7,sobel,zucker-hummel,farid5,farid7");
    const Sample s = make_sample(parse_sample_spec(spec));
    std::printf("%s: %s\n\n", s.volume.source.c_str(), s.description.c_str());
    std::printf("| spacing | n | filter | points | wall s | CPU s | M points/CPU s | mean (deg) | rms | p95 | max |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const std::string& sp : spacings) {
        DividingCubesOptions o;
        o.spacing = std::atof(sp.c_str());
        for (const std::string& f : filters) {
            const GradientField field(s.volume, make_filter(parse_filter(f)));
            DividingCubesStats st;
            const std::clock_t cpu0 = std::clock();
            const PointCloud c = dividing_cubes(s.volume, s.iso, field, o, &st);
            const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
            std::vector<Vec3f> truth;
            truth.reserve(c.size());
            for (const Vec3f& p : c.positions) truth.push_back(to_float(-1.0 * s.truth.gradient(to_double(p))));
            const AngularErrorStats e = summarize(angular_errors(c.normals, truth));
            std::printf("| %s | %d | %s | %zu | %.3f | %.3f | %.2f | %.2f | %.2f | %.2f | %.2f |\n", sp.c_str(),
                        st.subdivisions, field.filter().name.c_str(), c.size(), st.seconds, cpu, c.size() / cpu / 1e6,
                        e.mean, e.rms, e.p95, e.max);
            std::fflush(stdout);
        }
    }
    std::printf(
        "\n| spacing | n | mean distance to the analytic surface | with --project | Newton moved (mean) | seconds with "
        "--project |\n");
    std::printf("|---|---|---|---|---|---|\n");
    const GradientField field(s.volume, make_filter(FilterSpec{}));
    for (const std::string& sp : spacings) {
        DividingCubesOptions o;
        o.spacing = std::atof(sp.c_str());
        DividingCubesStats st;
        const PointCloud plain = dividing_cubes(s.volume, s.iso, field, o, &st);
        o.project = true;
        DividingCubesStats sp_st;
        const PointCloud projected = dividing_cubes(s.volume, s.iso, field, o, &sp_st);
        std::printf("| %s | %d | %.4f | %.4f | %.4f | %.3f |\n", sp.c_str(), st.subdivisions, mean_distance(s, plain),
                    mean_distance(s, projected), sp_st.mean_projection, sp_st.seconds);
    }
    return 0;
}
