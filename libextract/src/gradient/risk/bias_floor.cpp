#include "bias_floor.hpp"

#include <cmath>

#include "box_smoothing.hpp"
#include "table.hpp"

namespace isokit::risk_detail {

bool bias_floor(const BoxEvaluator& boxes, const Box& data, BoxEvaluator::Scratch& smoothed, double t, int e,
                float* row) {
    built_once<BoxSmoothing>()(data, smoothed.box);
    const BoxEvaluator::AtT a = boxes.prepare(smoothed, t);
    const Vec3 reference =
        boxes.physical(e, boxes.reference_gradient(a, [&](int x, int y, int z) { return smoothed.box.at(x, y, z); }));
    const double length = std::sqrt(dot(reference, reference));
    if (!(length > 0)) return false;
    const Vec3 u = (1.0 / length) * reference;
    boxes.evaluate_all(smoothed, a, t, 0.0, [&](std::size_t f, const Evaluation& ev) {
        row[f] = float(perpendicular_energy(boxes.physical(e, ev.g) - reference, u));
    });
    return true;
}

}  // namespace isokit::risk_detail
