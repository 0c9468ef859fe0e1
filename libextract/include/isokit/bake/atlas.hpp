#pragma once
// A texture atlas for baking: the mesh cut into charts, each laid flat in the unit UV square.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "isokit/mesh.hpp"
#include "isokit/vec.hpp"

namespace isokit {

// Limits of an explicit texture side (texels); `--texture-size auto` picks within 512..4096.
inline constexpr int kMinTextureSize = 16;
inline constexpr int kMaxTextureSize = 16384;

struct AtlasOptions {
    int texture_size = 0;      // texels per side, a power of two; 0: auto (see build_atlas)
    double voxel_spacing = 1;  // world units; the auto size aims at two texels per voxel spacing
    int gutter = 2;            // empty texels between the texel footprints of any two charts
};

// A mesh ready for baking: every vertex has one UV. Texel (i, j) of an N x N image (column i, row j
// counted from the top, row 0 first in the PNG) covers u in [i/N, (i+1)/N], v in [j/N, (j+1)/N]:
// the glTF convention, origin at the top-left of the image.
struct AtlasMesh {
    TriangleMesh mesh;                         // the input with vertices split where charts meet;
                                               // positions and normals copied, triangles in input order
    std::vector<Vec2f> uvs;                    // one per vertex, inside [0, 1]
    std::vector<std::uint32_t> source_vertex;  // one per vertex: its vertex in the input mesh
    std::vector<std::uint32_t> chart;          // one per triangle: its chart, 0..charts-1
    int texture_size = 0;                      // N, the side of the texture the UVs were packed for
    int charts = 0;
    double texels_per_unit = 0;  // texels per world unit in each chart's plane, the same for all charts
    double fill = 0;             // fraction of the texture's area inside chart triangles
};

// Cuts the mesh into charts and packs them. A chart is an edge-connected set of triangles with one
// dominant axis (+-x, +-y, +-z): that of the triangle's vertex normals where its geometric normal is
// within 60 degrees of it, else that of the geometric normal; then a triangle takes the axis of
// most of its neighbours, and components under 16 triangles join a neighbouring chart, where that
// angle allows. Each chart is projected orthographically onto the
// plane of its axis, unmirrored as seen from the side the normals point to (image right and image up
// are a right-handed frame of that plane), so no triangle is flipped and every glTF tangent has
// w = +1; where a chart's projection overlaps itself, the later triangle of each overlapping pair
// moves to a chart of its own. One scale for all charts: the UV area of a triangle is
// texels_per_unit^2 times its area times the cosine between its normal and the chart axis (1/2..1).
// Charts are packed as rectangles by stb_rect_pack with one texel of padding (a conservatively
// rasterised chart touches ceil(extent) + 1 texels) plus the gutter, at the largest density (to
// 0.1 %) that fits the texture.
// texture_size 0 picks the smallest power of two in 512..4096 whose packing reaches two texels per
// voxel_spacing (4096 if none does). Deterministic, single-threaded. A mesh without triangles gives
// an empty atlas of the chosen size. Throws Error for a texture size that is not a power of two in
// [kMinTextureSize, kMaxTextureSize], a negative gutter or one too large for the texture, a
// non-positive voxel_spacing with texture_size 0, or positions that are not finite.
AtlasMesh build_atlas(const TriangleMesh& mesh, const AtlasOptions& options = {});

// Parses a texture size: "auto" gives 0, otherwise a checked size (check_texture_size).
// Throws Error naming `option` for anything else ("texture_size: '1000' is not a power of two").
int parse_texture_size(const std::string& text, const std::string& option = "texture_size");

// Throws Error naming `option` unless size is a power of two in [kMinTextureSize, kMaxTextureSize]
// and size^2 * bytes_per_texel (the caller's working memory per texel) fits in half the machine's
// physical memory.
void check_texture_size(int size, double bytes_per_texel, const std::string& option = "texture_size");

}  // namespace isokit
