#pragma once
// Frequency response of derivative kernels (the paper's figures 1-4).
#include <vector>

#include "isokit/gradient/kernel.hpp"

namespace isokit {

struct ResponseSample {
    double frequency;  // cycles per sample, 0 .. 0.5 (Nyquist)
    double magnitude;  // |H|
    double ideal;      // |H| of the ideal derivative: 2 pi f
};

// |H(f)| of the kernel at n + 1 evenly spaced frequencies over [0, Nyquist] (n >= 1).
// For a derivative (odd) kernel H(f) = -i sum_n h(n) sin(2 pi f n) ... evaluated exactly from the taps.
std::vector<ResponseSample> frequency_response(const Kernel& kernel, int n);

}  // namespace isokit
