#pragma once
// The box of voxels every reading of the risk estimate (filter_risk.hpp) takes around one
// vertex's grid edge, in the edge's own frame, and where it lies against the volume's faces: the
// filters read the volume clamped there, as extraction does, and the reference reads it continued
// by odd reflection. Internal to libextract.
#include <algorithm>
#include <array>
#include <cstddef>

#include "isokit/gradient/surface_vertices.hpp"
#include "isokit/volume.hpp"

namespace isokit::risk_detail {

// Every evaluation at a vertex reads one box of voxels around its edge, in the edge's own frame:
// local axis 0 runs along the edge (offsets -7..8 from its lower end), axes 1 and 2 across it
// (offsets -7..7). The reference needs all of it; a filter may reach 7 voxels each way.
constexpr int kReach = 7;
constexpr int kAlong = 2 * kReach + 2;   // offsets -7 .. 8
constexpr int kAcross = 2 * kReach + 1;  // offsets -7 .. 7

struct Box {
    std::array<double, kAlong * kAcross * kAcross> v;
    double& at(int x, int y, int z) { return v[((x + kReach) * kAcross + (y + kReach)) * kAcross + (z + kReach)]; }
    double at(int x, int y, int z) const { return v[((x + kReach) * kAcross + (y + kReach)) * kAcross + (z + kReach)]; }
};

// The box around vertex s's edge read from the volume, clamped at its faces as extraction reads it.
template <class T>
void fill_box(const VolumeView<T>& v, const SurfaceVertex& s, Box& box) {
    const int e = s.axis, a1 = (e + 1) % 3, a2 = (e + 2) % 3;
    const long base[3] = {long(s.i), long(s.j), long(s.k)};
    const std::size_t stride[3] = {1, v.sy, v.sz};
    // Voxel offsets along each local axis, the index clamped to the volume once per axis.
    auto offsets = [&](int axis, int lo, int hi, std::size_t* out) {
        for (int x = lo; x <= hi; ++x)
            out[x - lo] =
                static_cast<std::size_t>(std::clamp(base[axis] + x, 0L, long(v.dims[axis]) - 1)) * stride[axis];
    };
    std::size_t ox[kAlong], oy[kAcross], oz[kAcross];
    offsets(e, -kReach, kReach + 1, ox);
    offsets(a1, -kReach, kReach, oy);
    offsets(a2, -kReach, kReach, oz);
    double* out = box.v.data();
    for (int x = 0; x < kAlong; ++x)
        for (int y = 0; y < kAcross; ++y) {
            const T* row = v.data + ox[x] + oy[y];
            for (int z = 0; z < kAcross; ++z) *out++ = v.scale * static_cast<double>(row[oz[z]]) + v.offset;
        }
}

// How near a vertex's edge lies to a face of the volume, in voxels, at most kReach: below kReach
// its box reads past a face.
inline std::size_t face_distance(const Dims& dims, const SurfaceVertex& s) {
    const std::size_t c[3] = {s.i, s.j, s.k};
    std::size_t d = kReach;
    for (int a = 0; a < 3; ++a) {
        const std::size_t far = dims[a] - 1 - c[a] - (a == s.axis ? 1 : 0);  // the edge's far end
        d = std::min({d, c[a], far});
    }
    return d;
}

// Where a vertex's box lies against the volume's faces: per local axis (0 along the edge), the
// index of the edge's lower end and the grid's size. The box holds the volume read clamped, as the
// filters read it (the face voxel repeated past a face).
struct FacePlace {
    struct Axis {
        long base = 0, size = 0;
        long clamped(int o) const { return std::clamp(base + o, 0L, size - 1) - base; }  // offset o's voxel
    };
    std::array<Axis, 3> axes;
    bool past_faces = false;  // whether any read of the box lies past a face
};

inline FacePlace face_place(const Dims& dims, const SurfaceVertex& s) {
    FacePlace p;
    const long base[3] = {long(s.i), long(s.j), long(s.k)};
    for (int L = 0; L < 3; ++L) {
        const int axis = (s.axis + L) % 3;
        FacePlace::Axis& a = p.axes[std::size_t(L)];
        a = {base[axis], long(dims[std::size_t(axis)])};
    }
    p.past_faces = face_distance(dims, s) < std::size_t(kReach);
    return p;
}

// The box's value at offsets o, the volume continued beyond its faces by odd reflection about the
// face voxel (f(-n) = 2 f(0) - f(n), and likewise at the far face): the continuation keeps value and
// slope at the face, so the reference's derivative stays right next to it, where a clamped
// continuation would halve it. Reflected indices beyond a small volume's far face are clamped. A
// mirrored offset stays within the box's reach, so the clamped box holds every voxel it needs.
inline double continued(const Box& box, const FacePlace& place, std::array<int, 3> o) {
    for (std::size_t L = 0; L < 3; ++L) {
        const FacePlace::Axis& a = place.axes[L];
        const long i = a.base + o[L], last = a.size - 1;
        if (i >= 0 && i <= last) continue;
        const long face = i < 0 ? 0 : last;
        std::array<int, 3> at_face = o, mirrored = o;
        at_face[L] = int(face - a.base);
        mirrored[L] = int(std::clamp(2 * face - i, 0L, last) - a.base);
        return 2 * continued(box, place, at_face) - continued(box, place, mirrored);
    }
    return box.at(o[0], o[1], o[2]);
}

// A box made up voxel by voxel (the rounding bootstrap's error field) read as fill_box reads the
// volume: every offset past a face takes the voxel it clamps to.
inline void clamp_past_faces(Box& box, const FacePlace& place) {
    const auto& ax = place.axes;
    for (int x = -kReach; x <= kReach + 1; ++x)
        for (int y = -kReach; y <= kReach; ++y)
            for (int z = -kReach; z <= kReach; ++z) {
                const int cx = int(ax[0].clamped(x)), cy = int(ax[1].clamped(y)), cz = int(ax[2].clamped(z));
                if (cx != x || cy != y || cz != z) box.at(x, y, z) = box.at(cx, cy, cz);
            }
}

// Weights w(o) at offsets lo..hi along one local axis, folded onto the voxels they read: clamped
// (the filters) or continued by odd reflection (the reference). Index o - kFoldLow holds the voxel
// at offset o; every read lands within kFoldLow..kFoldHigh.
constexpr int kFoldLow = -kReach - 1, kFoldHigh = kReach + 1;
using Folded = std::array<double, kFoldHigh - kFoldLow + 1>;

template <class W>
Folded fold(const FacePlace::Axis& axis, int lo, int hi, bool reflect, W w) {
    Folded out{};
    auto add = [&](long offset, double x) { out[std::size_t(offset - kFoldLow)] += x; };
    for (int o = lo; o <= hi; ++o) {
        const double x = w(o);
        const long i = axis.base + o, last = axis.size - 1;
        if (x == 0) continue;
        if (i >= 0 && i <= last) {
            add(o, x);
        } else if (!reflect) {
            add(axis.clamped(o), x);
        } else {
            const long face = i < 0 ? 0 : last;
            add(face - axis.base, 2 * x);
            add(std::clamp(2 * face - i, 0L, last) - axis.base, -x);
        }
    }
    return out;
}

inline double folded_dot(const Folded& a, const Folded& b) {
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
    return s;
}

}  // namespace isokit::risk_detail
