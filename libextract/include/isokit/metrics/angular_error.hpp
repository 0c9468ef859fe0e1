#pragma once
// Angular error between normal sets, in degrees.
#include <functional>
#include <vector>

#include "isokit/vec.hpp"

namespace isokit {

struct AngularErrorStats {
    double mean = 0, rms = 0, p95 = 0, max = 0;  // degrees
    std::size_t count = 0;
};

// Angle in degrees between two directions (need not be unit); 0 when either is zero.
double angle_degrees(const Vec3& a, const Vec3& b);

// Per-element angles of a against b (same size), in degrees.
std::vector<double> angular_errors(const std::vector<Vec3f>& a, const std::vector<Vec3f>& b);
AngularErrorStats summarize(std::vector<double> errors_degrees);

}  // namespace isokit
