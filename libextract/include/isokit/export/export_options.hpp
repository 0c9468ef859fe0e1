#pragma once
// What a writer needs besides the geometry: encoding choices and the provenance that glTF files
// carry in `extras`. Plain data; mesh_io.hpp checks it against the chosen format.
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "isokit/version.hpp"

namespace isokit {

// Output format. `automatic` picks it from the file extension (.ply .gltf .glb .obj .off); a name
// without one (/dev/null, a FIFO) needs an explicit format.
enum class ExportFormat { automatic, ply, gltf, glb, obj, off };

// KHR_draco_mesh_compression (triangle meshes only). Bits are the Draco quantisation bits; normals
// use Draco's octahedral transform. The defaults keep the normal error far below the difference
// between gradient filters (BENCHMARKS.md, "Export", torus mesh: 12 bits add 0.021 deg on average,
// 0.058 deg at most, while center difference and Goss alpha=4 differ by 4.5 deg on average).
struct DracoOptions {
    bool enabled = false;
    int position_bits = 14;  // 8..30
    int normal_bits = 12;    // 4..16
    int texcoord_bits = 14;  // 14..30: a 4096-texel atlas keeps its texels apart
    int speed = 5;           // 0 (smallest file) .. 10 (fastest); used for encoder and decoder
};

// EXT_meshopt_compression + KHR_mesh_quantization (meshes and point clouds). Positions become
// unsigned 16-bit integers on a uniform grid over the bounds, dequantised by the node transform;
// normals become octahedral-encoded normalized int8 (normal_bits <= 8) or int16 vectors. 12 bits:
// the same normal error as Draco's default (0.021 deg mean on the torus, BENCHMARKS.md).
struct MeshoptOptions {
    bool enabled = false;
    int position_bits = 14;  // 8..16
    int normal_bits = 12;    // 4..16
};

// How the file was made, for glTF `extras` (and a PLY comment). Plain values: export knows nothing
// of gradient filters. Empty / unset fields are left out.
struct ExportMetadata {
    std::string volume;  // file name or sample spec
    std::optional<double> iso;
    std::string filter;  // "central", "goss:4:7", ...
    std::optional<double> alpha;
    std::optional<int> taps;
    // The frame of the vertex data: its length unit ("mm", "1" for unitless) and anatomical space
    // ("LPS", "RAS"). PLY states them in a comment (its positions stay in these units); glTF in
    // asset.extras (its root node converts them to metres).
    std::string unit;
    std::string space;
    // Further named figures for asset.extras, in this order (the bake's face count, texture size
    // and error figures). glTF only.
    std::vector<std::pair<std::string, double>> figures;
};

struct ExportOptions {
    ExportFormat format = ExportFormat::automatic;
    bool ascii = false;  // PLY only: ASCII instead of binary little-endian
    DracoOptions draco;
    MeshoptOptions meshopt;
    ExportMetadata metadata;
    std::string generator = std::string("isokit ") + version;  // glTF asset.generator, PLY comment
    // fsync every file before it replaces the old one: on the disk when the writer returns, and a
    // failing device reported. Off: complete and renamed into place, written back by the kernel
    // afterwards (atomic_file.hpp).
    bool durable = false;
    // The volume's placement: a column-major 4x4 matrix (glTF node.matrix) taking the mesh's
    // coordinates to the scene's. isokit's meshes are already in physical units (origin + index *
    // spacing), so the default is the identity and is not written. Use it for what a volume
    // carries beyond origin and spacing (an orientation matrix, a unit change). glTF only; PLY, OBJ
    // and OFF hold the positions as given.
    std::array<double, 16> placement{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
};

bool is_identity(const std::array<double, 16>& matrix);

}  // namespace isokit
