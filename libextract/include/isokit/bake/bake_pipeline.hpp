#pragma once
// The whole bake of a volume's iso-surface: marching cubes, decimation, atlas, MikkTSpace tangents,
// normal map, and the map's own error figures. Writing the glTF file is the caller's (write_scene).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "isokit/bake/atlas.hpp"
#include "isokit/bake/decimate.hpp"
#include "isokit/bake/normal_map_bake.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/mesh_components.hpp"
#include "isokit/surface/marching_cubes.hpp"
#include "isokit/volume.hpp"

namespace isokit {

struct BakePipelineOptions {
    IndexRegion region;          // the grid points to extract (default: all)
    ComponentFilter components;  // specks dropped before decimation (--largest, --min-triangles)
    FaceTarget faces;            // default 1 % of the kept marching-cubes faces
    DecimateOptions decimate;
    int texture_size = 0;  // 0: auto (build_atlas: about two texels per voxel spacing)
    int supersample = 2;
    int threads = 0;                       // 0: all cores; the same output for any count
    std::size_t error_samples = 1u << 18;  // texel centres measured for the error figures (at most)
    // The exact unit normal at a world point (samples); adds the truth_* figures.
    std::function<Vec3(const Vec3&)> truth;
};

// Seconds per stage.
struct BakeStages {
    double extract = 0, decimate = 0, atlas = 0, tangents = 0, bake = 0, measure = 0;
};

struct BakeResult {
    std::size_t fine_triangles = 0;                           // after the component filter: what was decimated
    bool components_filtered = false;                         // options.components was active
    std::size_t components_before = 0, components_after = 0;  // when components_filtered
    AtlasMesh atlas;                                          // the coarse mesh split at chart borders, with its UVs
    std::vector<Vec4f> tangents;                              // one per atlas vertex (MikkTSpace)
    NormalMap map;
    std::vector<std::uint8_t> png;  // the map as PNG
    double search_distance = 0;     // world units (bake_search_distance)
    DecimateStats decimation;
    BakeStats bake;
    NormalMapError error;  // what a glTF client shows, against the filter (and truth)
    // The fine mesh as a client shades it (interpolated vertex normals) against truth, at points
    // spread uniformly over its area (when truth is given): the figure coarse + map compares with.
    std::optional<AngularErrorStats> fine_truth_error;
    BakeStages seconds;
};

// Runs every stage on `volume` at `iso` with the normals of `field`. An empty surface gives an
// empty mesh, a flat map and no error samples (the caller warns). Throws Error for bad options
// (face target above the surface's faces, texture size not a power of two or too large for the
// machine's memory, supersample outside 1..8).
BakeResult bake_surface(const Volume& volume, double iso, const GradientField& field,
                        const BakePipelineOptions& options);

}  // namespace isokit
