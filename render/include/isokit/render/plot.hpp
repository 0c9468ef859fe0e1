#pragma once
// Small pieces shared by the figures and tables written beside a report (the SVG plots and CSV
// files of isokit compare, bench and filter): round axis and colour-bar limits, CSV fields.
#include <array>
#include <span>
#include <string>
#include <string_view>

namespace isokit::render {

// Mantissas of the usual "nice" numbers: 1, 2 or 5 times a power of ten.
inline constexpr std::array<double, 4> kNiceMantissas{1.0, 2.0, 5.0, 10.0};

// The smallest m * 10^k >= v with m from `mantissas` (ascending, 1 .. 10, ending in 10): a round
// upper end for an axis or a colour bar. 1 for v <= 0 or NaN.
double nice_ceiling(double v, std::span<const double> mantissas = kNiceMantissas);

// A tick step (1, 2 or 5 times a power of ten) giving about `count` ticks over `span` > 0.
inline double nice_step(double span, int count) { return nice_ceiling(span / count); }

// An axis or colour-bar tick value with `significant` digits (printf %g); values within 1e-12 of
// zero print as 0, not as the rounding noise of a tick loop.
std::string tick_label(double v, int significant = 6);

// `text` as one CSV field: quoted (inner quotes doubled) when it holds a comma, quote or newline.
std::string csv_field(std::string_view text);

}  // namespace isokit::render
