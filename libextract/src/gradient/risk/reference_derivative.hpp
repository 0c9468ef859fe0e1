#pragma once
// The risk estimate's reference gradient: the Kaiser-windowed ideal derivative (Goss's filter, 15
// taps, alpha 9) across the edge, and the windowed sinc and its derivative along it, at any
// fraction t of the edge. Internal to libextract.
#include <array>

#include "edge_box.hpp"

namespace isokit::risk_detail {

// The reference's Kaiser window reaches zero 8 voxels out (one beyond the box, as Goss's window
// does beyond his taps) with alpha 9: its derivative's response stays within 0.32 % of the ideal up
// to 0.64 pi (`isokit filter --gradient goss:9:15 --response r.csv`), where the 8-lobe Lanczos
// derivative it replaces was 2-7 % low from 0.06 pi on (tests/bench/reference_checks.py) -- an error
// as large as the best filters' on smooth clean data, which the estimate then could not see past.
constexpr double kWindowHalf = kReach + 1;
constexpr double kReferenceAlpha = 9.0;

// The reference at fraction t along the edge: interpolation weights St(x) and derivative weights
// Dt(x) for x = -7..8 along the edge (the windowed sinc and the windowed ideal derivative, made a
// partition of unity and exact on linear ramps), and the derivative weights D0(m), m = -7..7,
// across it at the grid line (Goss's filter with 15 taps: the same windowed ideal derivative at t = 0).
struct Reference {
    std::array<double, kAlong> st{}, dt{};
};

// D0(m) for m = -7..7: the weight of v(i + m) in the derivative across the edge.
std::array<double, kAcross> reference_across();

// St and Dt at fraction t along the edge.
Reference reference_along(double t);

}  // namespace isokit::risk_detail
