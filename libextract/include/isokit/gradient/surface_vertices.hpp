#pragma once
// The marching-cubes vertices of an iso-surface, sampled without extracting it: the places where
// `--gradient auto` (filter_risk.hpp) reads every candidate filter.
#include <cstddef>
#include <vector>

#include "isokit/volume.hpp"

namespace isokit {

// One marching-cubes vertex: the grid edge from (i, j, k) to its neighbour along `axis`, crossed
// at fraction t (0..1) from (i, j, k).
struct SurfaceVertex {
    std::size_t i = 0, j = 0, k = 0;
    int axis = 0;
    double t = 0;
};

// Up to `max_vertices` iso crossings spread over the whole surface: of all the crossings, axis by
// axis in memory order, every n-th one (each vertex equally likely, those on the faces included).
// Deterministic (no thread or visiting-order dependence).
std::vector<SurfaceVertex> sample_surface_vertices(const Volume& volume, double iso, std::size_t max_vertices);

}  // namespace isokit
