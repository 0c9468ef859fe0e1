#pragma once
// Gradient filters: how each component of the gradient is estimated from the voxels.
//
// Two shapes cover every design isokit offers:
//  - separable: component a = derivative kernel along axis a, smoothing kernel along the two other
//    axes (center difference and Goss use the identity; Sobel and Farid-Simoncelli their own);
//  - stencil: a full 3x3x3 operator for the x component (y and z by permuting axes), for operators
//    that are not separable (Zucker-Hummel).
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "isokit/gradient/kernel.hpp"

namespace isokit {

enum class FilterKind { central, goss, sobel, zucker_hummel, farid5, farid7 };

// What the user asked for: a name and, for Goss, taps and alpha. `cross_sigma` > 0 adds a Gaussian
// smoothing of that sigma (voxels) across the derivative axis (isokit's extension for noisy data).
struct FilterSpec {
    FilterKind kind = FilterKind::central;
    int taps = 7;        // Goss only: M + 1, odd, >= 3
    double alpha = 4.0;  // Goss only: Kaiser window parameter, >= 0
    bool raw = false;    // Goss only: the paper's taps unnormalised
    double cross_sigma = 0.0;
};

struct GradientFilter {
    std::string name;  // canonical compact name, e.g. "goss:4:7", "central", "farid7"
    bool separable = true;
    Kernel derivative;  // separable: along the component's axis
    Kernel smoothing;   // separable: along both other axes
    // stencil: weights w[dz][dy][dx] (offsets -1..1) of the x component, applied as
    // g_x(i,j,k) = sum w[dz+1][dy+1][dx+1] v(i+dx, j+dy, k+dz); odd in dx, symmetric in dy and dz.
    // Separable derivative kernels are odd-symmetric (h(-n) = -h(n)), smoothing kernels symmetric.
    std::array<std::array<std::array<double, 3>, 3>, 3> stencil{};
    int radius() const;  // how far the filter reaches from the centre voxel
};

// Builds the filter. Throws Error for out-of-range parameters (message names the parameter).
GradientFilter make_filter(const FilterSpec& spec);

// Parses the compact form used in lists and on the command line: "central", "goss" (defaults),
// "goss:4" (alpha), "goss:4:9" (alpha, taps), "sobel", "zucker-hummel", "farid5", "farid7".
// Throws Error naming the text for anything else.
FilterSpec parse_filter(std::string_view text);
std::string filter_name(const FilterSpec& spec);
std::string_view kind_name(FilterKind kind);

// The items of a comma-separated filter list ("central,goss:4,auto"), unparsed, so that callers can
// give names of their own (such as "auto") a meaning. Throws Error for an empty list or item.
std::vector<std::string> split_filter_list(std::string_view list);
// Every item parsed with parse_filter ("central,goss:4,goss:8:9,sobel+s0.8"). Throws Error naming
// the empty item or the text that does not parse.
std::vector<FilterSpec> parse_filter_list(std::string_view list);

// The 1-D derivative kernel of a filter: its own taps for a separable filter; for a stencil
// (Zucker-Hummel), the taps it applies to a signal that varies along x only (the stencil summed
// over y and z). Its frequency response is the filter's response along an axis.
Kernel derivative_kernel(const GradientFilter& f);

}  // namespace isokit
