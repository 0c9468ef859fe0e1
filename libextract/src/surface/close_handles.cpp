#include "isokit/surface/close_handles.hpp"

#include <tbb/parallel_for.h>

#include <cmath>
#include <string>
#include <vector>

#include "isokit/error.hpp"

namespace isokit {

namespace {

struct Offset {
    int di, dj, dk;
};

// One pass of the closing: each voxel takes the extreme (`larger`: the maximum) of `in` over the
// ball's offsets that stay inside the volume.
template <class T>
void ball_extreme(const std::vector<T>& in, std::vector<T>& out, const Dims& d, const std::vector<Offset>& ball,
                  bool larger) {
    const long nx = long(d[0]), ny = long(d[1]), nz = long(d[2]);
    tbb::parallel_for(long(0), nz, [&](long k) {
        for (long j = 0; j < ny; ++j)
            for (long i = 0; i < nx; ++i) {
                T best = in[std::size_t(i + nx * (j + ny * k))];
                for (const Offset& o : ball) {
                    const long x = i + o.di, y = j + o.dj, z = k + o.dk;
                    if (x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz) continue;
                    const T v = in[std::size_t(x + nx * (y + ny * z))];
                    if (larger ? v > best : v < best) best = v;
                }
                out[std::size_t(i + nx * (j + ny * k))] = best;
            }
    });
}

}  // namespace

Volume close_inside(const Volume& volume, double radius) {
    if (!std::isfinite(radius) || radius < 0 || radius > 16)
        throw Error("close handles: the radius " + std::to_string(radius) + " is outside 0..16 voxels");
    const int r = int(std::floor(radius));
    std::vector<Offset> ball;
    for (int dk = -r; dk <= r; ++dk)
        for (int dj = -r; dj <= r; ++dj)
            for (int di = -r; di <= r; ++di)
                if ((di || dj || dk) && double(di * di + dj * dj + dk * dk) <= radius * radius)
                    ball.push_back({di, dj, dk});
    Volume out = volume;
    out.external.reset();
    // Larger values lie above the iso value when the scale is positive.
    const bool up = volume.scale >= 0;
    visit(volume, [&](const auto& view) {
        using T = std::remove_const_t<std::remove_pointer_t<decltype(view.data)>>;
        std::vector<T> in(view.data, view.data + volume.voxel_count()), grown(in.size());
        ball_extreme(in, grown, volume.dims, ball, up);
        ball_extreme(grown, in, volume.dims, ball, !up);
        out.voxels = std::move(in);
    });
    return out;
}

}  // namespace isokit
