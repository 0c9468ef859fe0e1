#pragma once
// Topology simplification before extraction: a morphological closing of the region above the iso
// value, which fills the tunnels, gaps and narrow dents of that region (and joins pieces) narrower
// than about twice the radius, so iso-surfaces lose the handles they made. It changes the Euler
// characteristic on purpose; decimation alone never does.
#include "isokit/volume.hpp"

namespace isokit {

// The grey-level closing of `volume` by a ball of `radius` voxels (index units: offsets (di, dj, dk)
// with di^2 + dj^2 + dk^2 <= radius^2): the maximum over the ball, then the minimum over the ball
// (in value order, so a negative scale swaps them), each over the voxels inside the volume. For
// every iso value at once, the region above the iso value of the result is the binary closing of
// the original's; a voxel no ball fill reaches keeps its value, so the surface and its normals are
// unchanged away from what was closed. Same voxel type, geometry and metadata; radius 0 returns a
// copy. Throws Error for a negative or non-finite radius or one above 16 voxels. Parallel; the
// result does not depend on the thread count.
Volume close_inside(const Volume& volume, double radius);

}  // namespace isokit
