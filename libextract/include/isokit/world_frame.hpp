#pragma once
// The two frames an extraction can be placed in. Extraction runs on the index grid scaled by the
// spacing, the index frame: voxel (i, j, k) at origin + (i sx, j sy, k sz) (Volume::position). The
// world frame is the file's: origin + D (i sx, j sy, k sz) with D = Volume::directions
// (Volume::world), in the file's world units and anatomical frame (Volume::space). The two agree
// when D is the identity, and then every function here returns its input unchanged, bit for bit.
//
// Gradients pull back through the transform: a gradient g in the index frame (per unit length
// along each index axis, as GradientField computes it) is D^-T g in the world, for any invertible D
// (rotations, flips, permutations and sheared grids alike). A D with negative determinant mirrors
// the surface, so triangle winding is reversed to keep front faces on the normals' side.
#include <cstdint>
#include <functional>
#include <string_view>
#include <vector>

#include "isokit/mesh.hpp"
#include "isokit/volume.hpp"

namespace isokit {

enum class Frame { world, index };

// "world" or "index". Throws Error naming `what` for anything else.
Frame parse_frame(std::string_view name, std::string_view what = "frame");

// True when the world frame is the index frame (identity directions).
bool frames_coincide(const Volume& volume);

// Index-frame position -> world position, and back.
Vec3 index_to_world(const Volume& volume, const Vec3& position);
Vec3 world_to_index(const Volume& volume, const Vec3& world);
// Index-frame gradient (or normal) -> world gradient D^-T g; not normalised.
Vec3 gradient_to_world(const Volume& volume, const Vec3& gradient);

// A gradient known in the index frame (a sample's exact gradient, a GradientField), as a function
// of world positions giving world gradients. Returns `index_gradient` itself when the frames coincide.
std::function<Vec3(const Vec3&)> world_gradient(const Volume& volume, std::function<Vec3(const Vec3&)> index_gradient);

// Maps an index-frame surface into the world: positions, unit normals (D^-T n, renormalised) and,
// for det D < 0, the winding of every triangle. Meshes of other layouts use the three parts.
void to_world(const Volume& volume, TriangleMesh& mesh);
void to_world(const Volume& volume, PointCloud& points);
void positions_to_world(const Volume& volume, std::vector<Vec3f>& positions);
void normals_to_world(const Volume& volume, std::vector<Vec3f>& normals);
void winding_to_world(const Volume& volume, std::vector<std::uint32_t>& indices);

}  // namespace isokit
