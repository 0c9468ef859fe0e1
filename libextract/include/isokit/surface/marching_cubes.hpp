#pragma once
// Marching cubes with normals from the trilinearly interpolated gradient of a chosen filter.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "isokit/gradient/gradient_field.hpp"
#include "isokit/mesh.hpp"
#include "isokit/volume.hpp"
#include "isokit/world_frame.hpp"

namespace isokit {

// A box of grid points, index ranges [begin, end) per axis (x, y, z); end is clamped to the dims.
struct IndexRegion {
    Dims begin{0, 0, 0};
    Dims end{SIZE_MAX, SIZE_MAX, SIZE_MAX};
};

struct MarchingCubesOptions {
    int threads = 0;  // 0: all cores (more than the cores are not started). Same bytes for every count.
    // world: vertices and normals in the volume's world frame (see world_frame.hpp); index: on the
    // axis-aligned index grid, origin + index * spacing.
    Frame frame = Frame::world;
    // Only the cells between these grid points. The gradient still reads the voxels outside, so each
    // vertex and normal equals the full extraction's byte for byte (in another vertex order); time
    // and memory scale with the region. Needs at least 2 points per axis inside the volume.
    IndexRegion region;
};

// Timings of the stages, seconds, and counts (filled when `stats` is given).
struct MarchingCubesStats {
    double classify_seconds = 0;   // edge classification, counting, prefix sums
    double allocate_seconds = 0;   // allocation of the output arrays
    double normals_seconds = 0;    // vertex positions and gradient normals
    double triangles_seconds = 0;  // triangle indices (and any fallback normals)
    double total_seconds = 0;
    std::size_t gradient_points = 0;       // grid points whose gradient was computed
    std::size_t gradient_cache_bytes = 0;  // sum over workers of their gradient planes' peak size
    std::size_t vertices = 0, triangles = 0;
    std::size_t interior_vertices = 0;   // MC33-style vertices inside a cell (not on an edge)
    std::size_t tunnels = 0;             // cells whose interior test joined two contours by a tube
    std::size_t unresolved_tunnels = 0;  // cells with an interior tunnel left as two disks (no tube)
    std::size_t fallback_normals = 0;    // vertices given the area-weighted face normal
};

// Extracts the iso-surface value == iso as a closed, crack-free indexed mesh (open only where it
// leaves the volume), on the topology of the trilinear interpolant (asymptotic decider on faces, a
// tunnel test inside cells). Vertices lie on grid edges, one per crossed edge, in physical
// coordinates of options.frame (world by default), except for rare cell-interior vertices where a
// contour cannot be triangulated on edge vertices alone (stats->interior_vertices). The normal is -(interpolated
// gradient)/|..|, or the area-weighted face normal where that vanishes. Voxels equal to the iso value count as inside
// (value >= iso), and a vertex stays at least 1/256 of its edge from either grid point, so there are
// no duplicate vertices and no zero-area triangles. NaN voxels count as outside.
// An iso outside the value range gives an empty mesh (no error). Throws Error for a non-finite iso,
// negative threads, a field of another volume, or more vertices than 32-bit indices address.
TriangleMesh marching_cubes(const Volume& volume, double iso, const GradientField& field,
                            const MarchingCubesOptions& options = {}, MarchingCubesStats* stats = nullptr);

// One iso-surface with one normal array per gradient field. The surface itself (classification,
// vertex positions, triangles) does not depend on the filter, so comparing filters needs it once.
struct MultiNormalMesh {
    std::vector<Vec3f> positions;
    std::vector<std::uint32_t> indices;
    std::vector<std::vector<Vec3f>> normals;  // normals[f][v]: vertex v's normal from fields[f]

    std::size_t vertex_count() const { return positions.size(); }
    std::size_t triangle_count() const { return indices.size() / 3; }
    // A copy of the surface with the normals of field f.
    TriangleMesh mesh(std::size_t f) const;
};

// marching_cubes for several gradient fields of the same volume at once: the volume is classified
// and the vertices placed once; each vertex's normal is then taken from every field. normals[f]
// equals marching_cubes(volume, iso, *fields[f]).normals byte for byte, as do positions and
// indices. stats->gradient_points and gradient_cache_bytes sum over the fields, fallback_normals
// too. Throws Error as marching_cubes does, and for an empty or null field list.
MultiNormalMesh marching_cubes_multi(const Volume& volume, double iso, std::span<const GradientField* const> fields,
                                     const MarchingCubesOptions& options = {}, MarchingCubesStats* stats = nullptr);

}  // namespace isokit
