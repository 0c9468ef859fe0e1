#pragma once
// Internal to libextract: the box around an edge, smoothed (the risk estimate's rounding bootstrap
// and bias floor).
#include <algorithm>
#include <array>
#include <vector>

#include "edge_box.hpp"

namespace isokit::risk_detail {

// The smoothing of the data the bootstrap rounds again: enough to leave the rounding's sawtooth
// far below a step (its response at pi is 1.5e-5), little enough to keep the field's curvature
// (96 % of it on a wave of 31 voxels, the evaluation's height field).
constexpr double kFieldSmoothing = 1.5;

// The box smoothed by gaussian_smoothing(kFieldSmoothing) along each axis, the kernel truncated
// at the box's faces and renormalised there: a smooth field with the data's slope and curvature,
// to round again in the rounding bootstrap, and to measure the bias floor on. The weights for
// every position on a line of the box's two lengths are formed once.
class BoxSmoothing {
public:
    BoxSmoothing();
    // Along x (in to out), y (out to tmp) and z (tmp to out). The first two run their innermost
    // loop over whole contiguous rows, which the compiler vectorises; only the pass along z (rows
    // of 15) is a plain dot product a voxel.
    void operator()(const Box& in, Box& out) const {
        // Cell (x, y, z) sits at (x * kAcross + y) * kAcross + z.
        constexpr int plane = kAcross * kAcross;
        Box tmp;
        for (int x = 0; x < kAlong; ++x) {
            double* row = out.v.data() + x * plane;
            std::fill(row, row + plane, 0.0);
            for (int j = std::max(0, x - r_); j <= std::min(kAlong - 1, x + r_); ++j) {
                const double w = weight(0, x, j);
                const double* src = in.v.data() + j * plane;
                for (int c = 0; c < plane; ++c) row[c] += w * src[c];
            }
        }
        for (int x = 0; x < kAlong; ++x)
            for (int y = 0; y < kAcross; ++y) {
                double* row = tmp.v.data() + x * plane + y * kAcross;
                std::fill(row, row + kAcross, 0.0);
                for (int j = std::max(0, y - r_); j <= std::min(kAcross - 1, y + r_); ++j) {
                    const double w = weight(1, y, j);
                    const double* src = out.v.data() + x * plane + j * kAcross;
                    for (int z = 0; z < kAcross; ++z) row[z] += w * src[z];
                }
            }
        for (int xy = 0; xy < kAlong * kAcross; ++xy) {
            const double* src = tmp.v.data() + xy * kAcross;
            for (int z = 0; z < kAcross; ++z) {
                double sum = 0;
                for (int j = std::max(0, z - r_); j <= std::min(kAcross - 1, z + r_); ++j)
                    sum += weight(1, z, j) * src[j];
                out.v[std::size_t(xy * kAcross + z)] = sum;
            }
        }
    }

private:
    // The weight of cell j in the smoothed value of cell i on a line along the edge (L = 0) or across it.
    double weight(int L, int i, int j) const {
        return weights_[std::size_t(L)][std::size_t(i * (2 * r_ + 1) + j - i + r_)];
    }
    int r_;
    std::array<std::vector<double>, 2> weights_;
};

}  // namespace isokit::risk_detail
