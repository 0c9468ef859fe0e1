// Peak memory of evaluating the gradient field on the voxels around an iso-surface, the way an
// extraction does: every corner of every cell the surface crosses, sweeping z with a cache that
// frees what the sweep has passed. Prints the figures BENCHMARKS.md records.
//
// usage: bench_gradient_memory [SAMPLE_SPEC] [FILTER]   (default sample:sphere:512x512x512:u8 goss:4:7)
#include <sys/resource.h>

#include <cstdio>
#include <string>

#include "isokit/gradient/gradient_field.hpp"
#include "isokit/metrics/timer.hpp"
#include "isokit/samples/sample.hpp"

using namespace isokit;

namespace {
double peak_rss_mib() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_maxrss / 1024.0;  // Linux reports KiB
}
}  // namespace

int main(int argc, char** argv) {
    const std::string spec = argc > 1 ? argv[1] : "sample:sphere:512x512x512:u8";
    const std::string filter = argc > 2 ? argv[2] : "goss:4:7";
    const Sample s = make_sample(parse_sample_spec(spec));
    const Volume& v = s.volume;
    const double after_volume = peak_rss_mib();
    const GradientField field(v, make_filter(parse_filter(filter)));
    GradientCache cache(field);
    Timer timer;
    std::size_t crossed = 0, peak_cache = 0;
    double checksum = 0;
    const auto inside = [&](std::size_t i, std::size_t j, std::size_t k) { return v.value(i, j, k) >= s.iso; };
    for (std::size_t k = 0; k + 1 < v.dims[2]; ++k) {
        for (std::size_t j = 0; j + 1 < v.dims[1]; ++j)
            for (std::size_t i = 0; i + 1 < v.dims[0]; ++i) {
                const bool first = inside(i, j, k);
                bool mixed = false;
                for (int c = 1; c < 8 && !mixed; ++c)
                    mixed = inside(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2)) != first;
                if (!mixed) continue;
                ++crossed;
                for (int c = 0; c < 8; ++c) checksum += cache.at_grid(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2))[0];
            }
        peak_cache = std::max(peak_cache, cache.bytes());
        cache.release_below(k);
    }
    const double seconds = timer.seconds();
    const double full_mib = double(v.voxel_count()) * 3 * sizeof(float) / (1 << 20);
    std::printf("volume            %s (%zu x %zu x %zu %s, %.1f MiB)\n", spec.c_str(), v.dims[0], v.dims[1], v.dims[2],
                std::string(type_name(v.type())).c_str(), double(v.byte_size()) / (1 << 20));
    std::printf("filter            %s\n", field.filter().name.c_str());
    std::printf("crossed cells     %zu\n", crossed);
    std::printf("gradients         %zu computed (%.2f%% of the voxels)\n", cache.computed_points(),
                100.0 * double(cache.computed_points()) / double(v.voxel_count()));
    std::printf("cache peak        %.1f MiB\n", double(peak_cache) / (1 << 20));
    std::printf("process peak RSS  %.1f MiB (%.1f MiB after building the volume)\n", peak_rss_mib(), after_volume);
    std::printf("full float field  %.1f MiB (what isokit never allocates)\n", full_mib);
    std::printf("time              %.2f s (checksum %.6g)\n", seconds, checksum);
    return 0;
}
