#include "normal_error.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <functional>

#include "isokit/metrics/angular_error.hpp"

namespace isokit::cli {

namespace {

// Each element depends on its own vertex only: the same values for any thread count.
std::vector<float> per_vertex(const std::vector<Vec3f>& positions, const std::vector<Vec3f>& normals, int threads,
                              const std::function<Vec3(const Vec3&)>& gradient) {
    std::vector<float> out(positions.size(), 0.0f);
    tbb::task_arena arena(threads == 0 ? tbb::task_arena::automatic : threads);
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, positions.size(), 1024),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t i = r.begin(); i != r.end(); ++i) {
                                  const Vec3 g = gradient(to_double(positions[i]));
                                  out[i] = static_cast<float>(angle_degrees(to_double(normals[i]), -1.0 * g));
                              }
                          });
    });
    return out;
}

}  // namespace

std::vector<float> errors_against_truth(const std::vector<Vec3f>& positions, const std::vector<Vec3f>& normals,
                                        const AnalyticField& truth, const Volume& volume, Frame frame, int threads) {
    return per_vertex(positions, normals, threads,
                      frame == Frame::world ? world_gradient(volume, truth.gradient) : truth.gradient);
}

std::vector<float> errors_against_field(const std::vector<Vec3f>& positions, const std::vector<Vec3f>& normals,
                                        const GradientField& reference, Frame frame, int threads) {
    const std::function<Vec3(const Vec3&)> index = [&](const Vec3& p) { return reference.interpolate(p); };
    return per_vertex(positions, normals, threads,
                      frame == Frame::world ? world_gradient(reference.volume(), index) : index);
}

}  // namespace isokit::cli
