#pragma once
// The normal-map bake: for each texel of a coarse mesh's UV layout, the chosen filter's normal at
// the iso-surface, in the mesh's tangent frame (glTF: bitangent = cross(N, T) * T.w, +Y green).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "isokit/gradient/gradient_field.hpp"
#include "isokit/mesh.hpp"
#include "isokit/metrics/angular_error.hpp"
#include "isokit/vec.hpp"

namespace isokit {

// A square 8-bit RGB tangent-space normal map, row 0 at the top (texel (i, j) covers u in
// [i/size, (i+1)/size], v in [j/size, (j+1)/size], the glTF image convention). A texel decodes as
// t = rgb / 255 * 2 - 1; blue is always above 127 (t.z > 0).
struct NormalMap {
    int size = 0;
    std::vector<std::uint8_t> rgb;  // size * size * 3
};

// The mesh to bake onto: positions and unit normals (mesh), one UV and one tangent (unit xyz, w =
// +-1, the same w at the three corners of a triangle) per vertex.
struct BakeMesh {
    const TriangleMesh* mesh = nullptr;
    const std::vector<Vec2f>* uvs = nullptr;
    const std::vector<Vec4f>* tangents = nullptr;
};

struct BakeOptions {
    int size = 1024;      // texels per side
    int supersample = 2;  // K: K x K samples per texel, averaged
    int threads = 0;      // 0: all cores; the map is the same for any count
    // How far along the coarse normal the iso-surface is looked for, world units (bake_search_distance).
    double search_distance = 0;
    int dilation_rings = 8;  // rings grown from the charts by neighbour averages; the rest by pull-push
};

struct BakeStats {
    std::size_t texels = 0;   // texels touched by a triangle (conservative coverage)
    std::size_t samples = 0;  // surface searches
    std::size_t misses = 0;   // searches that found no crossing and kept the nearest point found
    double max_offset = 0;    // largest distance from the coarse surface to the iso-surface found
    double seconds = 0;
};

// How far the bake searches: twice the 99th percentile of the distances between the coarse faces
// and the iso-surface measured at each face's centroid and edge midpoints (searched within the
// face's longest edge), and at least two voxel spacings: the decimation error as the volume sees it.
double bake_search_distance(const TriangleMesh& coarse, const GradientField& field, double iso);

// Bakes the map. Each texel touched by a triangle (conservatively: its centre within half a texel
// diagonal of the triangle in UV) takes K x K samples; each sample takes the point of the nearest
// covering triangle (clamped into it), searches the iso-surface of the trilinear field along the
// interpolated normal within +-search_distance (the nearest crossing where values fall along the
// normal, as on the surface the face stands for; refined by Illinois regula falsi;
// without one, the nearest point found), and takes -grad/|grad| of the filter there, expressed in
// the interpolated frame exactly as a glTF client decodes it (the frame's inverse, so a non-orthogonal
// frame decodes to the filter's normal) with z clamped to >= 0.01. The samples' tangent-space vectors
// are averaged, then empty texels are filled (rings, then pull-push over a mip pyramid) so that
// bilinear filtering and every mip level read chart values, never background.
// Throws Error for a size that is not a power of two, supersample outside 1..8, arrays of the
// wrong size, or a search distance <= 0.
NormalMap bake_normal_map(const BakeMesh& mesh, const GradientField& field, double iso, const BakeOptions& options,
                          BakeStats* stats = nullptr);

// The PNG bytes of a map (stb_image_write).
std::vector<std::uint8_t> encode_png(const NormalMap& map);

// What a glTF client shows, measured: at texel centres inside the triangles (a regular subset of
// at most max_samples), the normal decoded from the 8-bit map (bilinear, clamp to edge, in the
// interpolated tangent frame: normalize(t.x T + t.y cross(N, T) w + t.z N)), and the interpolated
// vertex normal alone, each against the filter's normal at the iso-surface (found as the bake finds
// it) and, when `truth` is given, against truth(point) (the analytic normal).
struct NormalMapErrorOptions {
    double search_distance = 0;
    std::size_t max_samples = 1u << 20;
    int threads = 0;
    std::function<Vec3(const Vec3&)> truth;  // unit normal at a world point; empty: none
};

struct NormalMapError {
    AngularErrorStats error, error_without_map;
    std::optional<AngularErrorStats> truth_error, truth_error_without_map;
    std::size_t samples = 0;
};

NormalMapError normal_map_error(const BakeMesh& mesh, const NormalMap& map, const GradientField& field, double iso,
                                const NormalMapErrorOptions& options);

}  // namespace isokit
