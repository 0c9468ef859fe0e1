#pragma once
// Which side of the iso value a voxel is on, read in its native type.
//
// inside(v) <=> f(v) >= 0 with f(v) = scale * v + offset - iso computed in double: values equal to
// the iso value count as inside (the symbolic perturbation of ambiguity.hpp). NaN voxels are outside.
// For the common identity map (scale 1, offset 0) the full-volume scan compares the raw value with
// a threshold of the voxel type that gives exactly the same answer, so it never converts voxels.
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "isokit/volume.hpp"

namespace isokit::surface_detail {

template <class T>
struct IsoClassifier {
    VolumeView<T> view;
    double iso = 0;
    bool identity = true;  // scale 1, offset 0: inside <=> raw >= threshold
    T threshold{};
    bool none_inside = false;  // identity and the threshold is above every value of T

    IsoClassifier(const VolumeView<T>& v, double iso_value) : view(v), iso(iso_value) {
        identity = view.scale == 1.0 && view.offset == 0.0;
        if (!identity) return;
        if constexpr (std::is_integral_v<T>) {
            // double(raw) >= iso <=> raw >= ceil(iso) for integers (exactly representable in double).
            const double c = std::ceil(iso);
            if (c > double(std::numeric_limits<T>::max())) none_inside = true;
            else if (c <= double(std::numeric_limits<T>::lowest())) threshold = std::numeric_limits<T>::lowest();
            else threshold = static_cast<T>(c);
        } else if constexpr (std::is_same_v<T, float>) {
            // The smallest float whose double value is >= iso.
            if (iso > double(std::numeric_limits<float>::max())) {
                none_inside = true;
            } else if (iso < double(std::numeric_limits<float>::lowest())) {
                threshold = std::numeric_limits<float>::lowest();
            } else {
                float t = static_cast<float>(iso);
                if (double(t) < iso) t = std::nextafter(t, std::numeric_limits<float>::infinity());
                threshold = t;
            }
        } else {
            threshold = static_cast<T>(iso);
        }
    }

    double f(T raw) const { return view.scale * static_cast<double>(raw) + view.offset - iso; }
    // Fast test, identical in result to f(raw) >= 0.
    bool inside(T raw) const {
        if (identity) return !none_inside && raw >= threshold;
        return f(raw) >= 0;
    }
};

}  // namespace isokit::surface_detail
