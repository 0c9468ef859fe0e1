#pragma once
// Private: the side test every decimator applies (decimate.cpp, the OpenMesh plug-in's module).
#include "isokit/vec.hpp"

namespace isokit {

// A coarse face keeps the side of the fine surface when its geometric normal agrees with the fine
// normals of its corners (which are fine vertices): their sum, so that one corner on a crease does
// not veto an otherwise sound face.
inline bool keeps_side(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& na, const Vec3& nb, const Vec3& nc) {
    return dot(cross(b - a, c - a), na + nb + nc) > 0;
}

}  // namespace isokit
