#include "isokit/render/difference.hpp"

#include <algorithm>
#include <cstdlib>
#include <string>

#include "isokit/error.hpp"

namespace isokit::render {

Image difference_image(const Image& a, const Image& b, double gain, ColorMap map, DifferenceStats* stats) {
    if (a.width != b.width || a.height != b.height)
        throw Error("difference: images are " + std::to_string(a.width) + "x" + std::to_string(a.height) + " and " +
                    std::to_string(b.width) + "x" + std::to_string(b.height) + "; they must be the same size");
    Image out = make_image(a.width, a.height, {});
    DifferenceStats s;
    double total = 0;
    for (int y = 0; y < a.height; ++y) {
        for (int x = 0; x < a.width; ++x) {
            const Rgb8 p = pixel(a, x, y), q = pixel(b, x, y);
            const int d = std::max({std::abs(p.r - q.r), std::abs(p.g - q.g), std::abs(p.b - q.b)});
            s.max_delta = std::max(s.max_delta, d);
            s.differing_pixels += d > 0;
            total += d;
            set_pixel(out, x, y, colormap(map, d * gain / 255.0));
        }
    }
    const double n = static_cast<double>(a.width) * a.height;
    s.mean_delta = n > 0 ? total / n : 0;
    if (stats) *stats = s;
    return out;
}

}  // namespace isokit::render
