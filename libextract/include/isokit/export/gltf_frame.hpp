#pragma once
// How a volume's world frame lands in glTF's: glTF is metres, +Y up, and a default camera looks
// down -Z at the origin (so the front of an object faces +Z). The root node of an isokit scene
// scales world units to metres and rotates the chosen up axis to +Y and the forward axis to +Z;
// vertex data stays in world units, so quantisation is unchanged.
#include <array>
#include <string>
#include <string_view>

#include "isokit/vec.hpp"

namespace isokit {

// Metres per world unit for a unit name: m, cm, mm, um (also "µm", "micron"), nm, km, in, ft, and
// "1" (world units taken as metres). Throws Error listing the known names for anything else.
double metres_per_unit(std::string_view unit);

// "+x", "-x", "+y", "-y", "+z", "-z" (a bare "x" is "+x") as a unit world vector; throws Error.
Vec3 parse_world_axis(std::string_view axis);

// The forward axis for a given up axis: for an anatomical frame ("LPS", "RAS") the anterior
// direction (LPS: -y, RAS: +y), so that a face looks at a default camera; otherwise, and when
// anterior is parallel to up, -y (which turns a z-up frame into glTF's y-up as Blender and most
// tools do), else +z.
Vec3 forward_axis(const Vec3& up, std::string_view space);

// Column-major 4x4 (glTF node.matrix): world vector w -> metres * (dot(w, up x forward),
// dot(w, up), dot(w, forward)). A rotation times a positive scale, so its determinant is positive.
// Throws Error when metres is not finite and positive or up and forward are not perpendicular unit
// axes.
std::array<double, 16> gltf_root(double metres, const Vec3& up, const Vec3& forward);

}  // namespace isokit
