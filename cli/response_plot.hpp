#pragma once
// Frequency-response tables and plots of derivative kernels, laid out like Goss's figures 1-4: the
// ideal derivative |H| = 2 pi f against each kernel's |H(f)| over 0..Nyquist, with the kernels'
// taps drawn as stems below. Presentation only: the responses come from frequency_response().
#include <string>
#include <vector>

#include "isokit/gradient/frequency_response.hpp"
#include "isokit/gradient/kernel.hpp"

namespace isokit::cli {

struct ResponseCurve {
    std::string label;
    Kernel kernel;
    std::vector<ResponseSample> response;  // all curves sampled at the same frequencies
};

// CSV: a header "frequency,ideal,<label>..." then one row per frequency.
std::string response_csv(const std::vector<ResponseCurve>& curves);

// A self-contained SVG: responses with the ideal (dashed) on top, the taps below, and a legend.
std::string response_svg(const std::vector<ResponseCurve>& curves, const std::string& title);

}  // namespace isokit::cli
