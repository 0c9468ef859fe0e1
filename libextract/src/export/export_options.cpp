#include "isokit/export/export_options.hpp"

namespace isokit {

bool is_identity(const std::array<double, 16>& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (m[c * 4 + r] != (c == r ? 1.0 : 0.0)) return false;
    return true;
}

}  // namespace isokit
