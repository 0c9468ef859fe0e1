#include "face_groups.hpp"

#include <array>

#include "edge_box.hpp"

namespace isokit::risk_detail {

namespace {

constexpr std::size_t kMinGroup = 128;  // vertices a group holds at least (FaceGroups)

}  // namespace

FaceGroups face_groups(const Dims& dims, const std::vector<SurfaceVertex>& vertices) {
    std::array<std::size_t, kReach + 1> at{};
    std::vector<std::size_t> d(vertices.size());
    for (std::size_t v = 0; v < vertices.size(); ++v) ++at[d[v] = face_distance(dims, vertices[v])];
    std::array<std::size_t, kReach + 1> label{};
    std::size_t next = 0, open = 0;
    for (std::size_t k = 0; k < kReach; ++k) {
        label[k] = next;
        open += at[k];
        if (open >= kMinGroup) ++next, open = 0;
    }
    label[kReach] = next;  // the inside, with what is left open before it
    if (open + at[kReach] < kMinGroup && next > 0)
        for (std::size_t& l : label)
            if (l == next) l = next - 1;
    FaceGroups g;
    g.count = label[kReach] + 1;
    g.size.assign(g.count, 0);
    g.of.resize(vertices.size());
    for (std::size_t v = 0; v < vertices.size(); ++v) ++g.size[g.of[v] = label[d[v]]];
    g.distance = std::move(d);
    return g;
}

}  // namespace isokit::risk_detail
