#include "isokit/mesh.hpp"

#include <algorithm>

namespace isokit {

Bounds bounds_of(const std::vector<Vec3f>& positions) {
    Bounds b;
    for (const auto& p : positions) {
        for (int a = 0; a < 3; ++a) {
            if (!b.valid || p[a] < b.lo[a]) b.lo[a] = p[a];
            if (!b.valid || p[a] > b.hi[a]) b.hi[a] = p[a];
        }
        b.valid = true;
    }
    return b;
}

}  // namespace isokit
