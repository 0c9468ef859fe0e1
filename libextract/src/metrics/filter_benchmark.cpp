#include "isokit/metrics/filter_benchmark.hpp"

#include <algorithm>
#include <cmath>

#include "isokit/error.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/metrics/timer.hpp"
#include "isokit/surface/marching_cubes.hpp"

namespace isokit {

namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

std::vector<FilterSpec> default_benchmark_filters() {
    std::vector<FilterSpec> list;
    for (FilterKind k :
         {FilterKind::central, FilterKind::sobel, FilterKind::zucker_hummel, FilterKind::farid5, FilterKind::farid7}) {
        FilterSpec s;
        s.kind = k;
        list.push_back(s);
    }
    for (int taps : {5, 7, 9, 11})
        for (double alpha : {0.0, 2.0, 4.0, 8.0, 16.0}) {
            // The unwindowed truncated derivative cos(pi n / M) / n with M / 2 even has zero ramp
            // response (the outermost taps vanish and the rest cancel in sum m h(-m)): not normalisable.
            if (alpha == 0 && ((taps - 1) / 2) % 2 == 0) continue;
            FilterSpec s;
            s.kind = FilterKind::goss;
            s.taps = taps;
            s.alpha = alpha;
            list.push_back(s);
        }
    return list;
}

void mark_pareto_front(std::vector<FilterBenchmarkRow>& rows) {
    for (auto& r : rows) {
        r.pareto = false;
        if (!r.error) continue;
        bool dominated = false;
        for (const auto& o : rows) {
            if (&o == &r || !o.error) continue;
            const bool no_worse = o.seconds <= r.seconds && o.error->mean <= r.error->mean;
            const bool better = o.seconds < r.seconds || o.error->mean < r.error->mean;
            if (no_worse && better) {
                dominated = true;
                break;
            }
        }
        r.pareto = !dominated;
    }
}

FilterBenchmark benchmark_filters(const Volume& volume, double iso, const std::vector<FilterSpec>& filters,
                                  const GradientFunction& truth, const FilterBenchmarkOptions& options) {
    if (options.repeat < 1)
        throw Error("filter benchmark: the repeat count must be at least 1, got " + std::to_string(options.repeat));
    if (!std::isfinite(iso)) throw Error("filter benchmark: the iso value must be finite");
    FilterBenchmark out;
    out.iso = iso;
    out.repeat = options.repeat;
    MarchingCubesOptions mc;
    mc.threads = options.threads;
    mc.frame = options.frame;
    const GradientFunction truth_in_frame = options.frame == Frame::world ? world_gradient(volume, truth) : truth;
    for (std::size_t f = 0; f < filters.size(); ++f) {
        FilterBenchmarkRow row;
        row.spec = filters[f];
        row.name = filter_name(row.spec);
        if (options.on_filter) options.on_filter(f, filters.size(), row.name);
        const GradientFilter filter = make_filter(row.spec);
        std::vector<double> total, normals;
        TriangleMesh mesh;
        for (int r = 0; r < options.repeat; ++r) {
            // The field is built inside the timed region: its set-up (folding taps, dispatch) is part
            // of what a user pays for a filter, and the cache starts cold on every run.
            const Timer t;
            const GradientField field(volume, filter);
            MarchingCubesStats stats;
            TriangleMesh m = marching_cubes(volume, iso, field, mc, &stats);
            total.push_back(t.seconds());
            normals.push_back(stats.normals_seconds);
            row.gradient_points = stats.gradient_points;
            if (r == 0) mesh = std::move(m);  // the output is the same bytes on every run
        }
        row.seconds = median(total);
        row.normals_seconds = median(normals);
        row.vertices = mesh.vertex_count();
        row.triangles = mesh.triangle_count();
        row.vertices_per_second = row.seconds > 0 ? double(row.vertices) / row.seconds : 0.0;
        if (truth) {
            const NormalErrors e = normal_errors(mesh.positions, mesh.normals, truth_in_frame, options.threads);
            if (e.stats.count > 0) row.error = e.stats;  // an empty surface has no error (not one of 0)
        }
        out.rows.push_back(std::move(row));
    }
    mark_pareto_front(out.rows);
    return out;
}

}  // namespace isokit
