#include "isokit/metrics/normal_error.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <limits>
#include <string>

#include "isokit/error.hpp"

namespace isokit {

NormalErrors normal_errors(const std::vector<Vec3f>& positions, const std::vector<Vec3f>& normals,
                           const GradientFunction& reference, int threads) {
    if (positions.size() != normals.size())
        throw Error("normal error: " + std::to_string(normals.size()) + " normals for " +
                    std::to_string(positions.size()) + " vertices");
    if (threads < 0) throw Error("normal error: the thread count must be >= 0");
    // NaN marks a vertex whose reference has no normal; it is filtered out below, never stored.
    std::vector<double> angles(positions.size());
    tbb::task_arena arena(threads == 0 ? tbb::task_arena::automatic : threads);
    arena.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, positions.size(), 1024), [&](const tbb::blocked_range<std::size_t>& r) {
                for (std::size_t i = r.begin(); i != r.end(); ++i) {
                    const Vec3 g = reference(to_double(positions[i]));
                    angles[i] = finite(g) && length(g) > 0 ? angle_degrees(to_double(normals[i]), -1.0 * g)
                                                           : std::numeric_limits<double>::quiet_NaN();
                }
            });
    });
    NormalErrors out;
    out.degrees.resize(angles.size());
    std::vector<double> measured;
    measured.reserve(angles.size());
    for (std::size_t i = 0; i < angles.size(); ++i) {
        if (std::isnan(angles[i])) {
            ++out.unmeasured;
            continue;
        }
        out.degrees[i] = static_cast<float>(angles[i]);
        measured.push_back(angles[i]);
    }
    out.stats = summarize(std::move(measured));
    return out;
}

}  // namespace isokit
