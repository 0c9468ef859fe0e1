// Gradients per second for each filter: single grid points (the cache's path) and x runs (at_row).
#include <benchmark/benchmark.h>

#include <vector>

#include "isokit/gradient/gradient_field.hpp"
#include "isokit/samples/sample.hpp"

using namespace isokit;

namespace {
const Sample& torus() {
    static const Sample s = make_sample(parse_sample_spec("sample:torus"));
    return s;
}

void points(benchmark::State& state, const char* filter) {
    const GradientField field(torus().volume, make_filter(parse_filter(filter)));
    const Dims d = torus().volume.dims;
    double sink = 0;
    std::size_t n = 0;
    for (auto _ : state) {
        // A plane through the ring, visited in memory order as an extraction sweep would.
        for (std::size_t j = 0; j < d[1]; ++j)
            for (std::size_t i = 0; i < d[0]; ++i) sink += field.at_grid(i, j, d[2] / 2)[0];
        n += d[0] * d[1];
    }
    benchmark::DoNotOptimize(sink);
    state.counters["gradients/s"] = benchmark::Counter(double(n), benchmark::Counter::kIsRate);
}

void rows(benchmark::State& state, const char* filter) {
    const GradientField field(torus().volume, make_filter(parse_filter(filter)));
    const Dims d = torus().volume.dims;
    std::vector<double> gx(d[0]), gy(d[0]), gz(d[0]);
    std::size_t n = 0;
    for (auto _ : state) {
        for (std::size_t j = 0; j < d[1]; ++j) {
            field.at_row(0, d[0], j, d[2] / 2, gx.data(), gy.data(), gz.data());
            benchmark::DoNotOptimize(gx.data());
        }
        n += d[0] * d[1];
    }
    state.counters["gradients/s"] = benchmark::Counter(double(n), benchmark::Counter::kIsRate);
}
}  // namespace

#define ISOKIT_FILTER_BENCH(label, name)                                   \
    BENCHMARK_CAPTURE(points, label, name)->Unit(benchmark::kMillisecond); \
    BENCHMARK_CAPTURE(rows, label, name)->Unit(benchmark::kMillisecond)

ISOKIT_FILTER_BENCH(central, "central");
ISOKIT_FILTER_BENCH(goss_a4_t7, "goss:4:7");
ISOKIT_FILTER_BENCH(goss_a4_t11, "goss:4:11");
ISOKIT_FILTER_BENCH(goss_a4_t33, "goss:4:33");
ISOKIT_FILTER_BENCH(sobel, "sobel");
ISOKIT_FILTER_BENCH(zucker_hummel, "zucker-hummel");
ISOKIT_FILTER_BENCH(farid5, "farid5");
ISOKIT_FILTER_BENCH(farid7, "farid7");

BENCHMARK_MAIN();
