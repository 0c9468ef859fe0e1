#pragma once
// The grid cell each marching-cubes triangle was made in, and what front ends derive from it: a
// cell mask applied after extraction, and the per-vertex value spread that scikit-image returns as
// `values`. A triangle's vertices lie on the edges (or inside) of one cell, so its centroid lies in
// that cell's closed box; the cell is the one whose lower corner is floor(centroid), in index units.
#include <cstddef>
#include <vector>

#include "isokit/mesh.hpp"
#include "isokit/volume.hpp"

namespace isokit {

// Lower-corner voxel (i, j, k) of the cell of triangle t, from positions in the volume's physical
// frame (origin + index * spacing), clamped to the cells of the volume.
Dims triangle_cell(const Volume& volume, const TriangleMesh& mesh, std::size_t t);

// The triangles whose cell's upper corner (i + 1, j + 1, k + 1) is non-zero in `mask` (any voxel
// type, same dims as the volume; the corner scikit-image's `mask` tests), with the vertices no kept
// triangle uses removed (order of the rest kept). Throws Error when the dims differ.
TriangleMesh keep_masked_cells(const TriangleMesh& mesh, const Volume& volume, const Volume& mask);

// For each vertex, the largest (max - min) of the 8 voxel values of the cells of its triangles
// (scale and offset applied; 0 for a vertex of no triangle). scikit-image's `values`: a measure of
// the local data range at the vertex, for colour maps. `threads` as MarchingCubesOptions::threads
// (0: all cores); the result is the same for every count.
std::vector<float> cell_value_spread(const TriangleMesh& mesh, const Volume& volume, int threads = 0);

}  // namespace isokit
