#include "isokit/render/colormap.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "isokit/error.hpp"

namespace isokit::render {

namespace {

// Degree-6 polynomial fits c0 + c1 t + ... + c6 t^6 of the sRGB components of matplotlib's
// viridis and inferno maps (coefficients published by Matt Zucconi, 2019). The fit stays within
// about 4/255 of matplotlib's 256-entry tables (largest at the ends): far below what a false-colour
// preview can show, and 14 numbers per map instead of 768.
using Coefficients = std::array<std::array<double, 3>, 7>;

constexpr Coefficients viridis_fit{{
    {0.2777273272234177, 0.005407344544966578, 0.3340998053353061},
    {0.1050930431085774, 1.404613529898575, 1.384590162594685},
    {-0.3308618287255563, 0.214847559468213, 0.09509516302823659},
    {-4.634230498983486, -5.799100973351585, -19.33244095627987},
    {6.228269936347081, 14.17993336680509, 56.69055260068105},
    {4.776384997670288, -13.74514537774601, -65.35303263337234},
    {-5.435455855934631, 4.645852612178535, 26.3124352495832},
}};

constexpr Coefficients inferno_fit{{
    {0.0002189403691192265, 0.001651004631001012, -0.01948089843709184},
    {0.1065134194856116, 0.5639564367884091, 3.932712388889277},
    {11.60249308247187, -3.972853965665698, -15.9423941062914},
    {-41.70399613139459, 17.43639888205313, 44.35414519872813},
    {77.162935699427, -33.40235894210092, -81.80730925738993},
    {-71.31942824499214, 32.62606426397723, 73.20951985803202},
    {25.13112622477341, -12.24266895238567, -23.07032500287172},
}};

std::uint8_t channel(const Coefficients& c, int k, double t) {
    double v = c[6][k];
    for (int i = 5; i >= 0; --i) v = v * t + c[i][k];  // Horner
    return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
}

}  // namespace

Rgb8 colormap(ColorMap map, double t) {
    t = std::isnan(t) ? 0.0 : std::clamp(t, 0.0, 1.0);
    const Coefficients& c = map == ColorMap::viridis ? viridis_fit : inferno_fit;
    return {channel(c, 0, t), channel(c, 1, t), channel(c, 2, t)};
}

ColorMap parse_colormap(std::string_view name) {
    if (name == "viridis") return ColorMap::viridis;
    if (name == "inferno") return ColorMap::inferno;
    throw Error("colour map '" + std::string(name) + "': expected viridis or inferno");
}

std::string_view colormap_name(ColorMap map) { return map == ColorMap::viridis ? "viridis" : "inferno"; }

}  // namespace isokit::render
