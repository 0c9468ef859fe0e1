#pragma once
// Decimation of an extracted iso-surface to a target face count, keeping its topology.
//
// The decimators collapse edges onto one of their end points, so the coarse vertices are a subset
// of the fine ones: their positions and normals are copied, and the coarse mesh keeps the fine
// mesh's world units and orientation. Border vertices (where the surface leaves the volume) are
// locked, so a bordered surface keeps its border. A collapse that would flip a face relative to the
// fine surface, or change the topology (edge-manifoldness, Euler characteristic), is refused.
#include <cstddef>
#include <string>

#include "isokit/mesh.hpp"

namespace isokit {

enum class Decimator {
    meshopt,   // meshopt_simplify (quadric error, border locked), then the flip and topology checks;
               // where they fail (or the target is below the topological floor), collapse
    openmesh,  // OpenMesh Decimater: ModQuadric priority, ModNormalFlipping, ModAspectRatio
    collapse,  // isokit's quadric half-edge collapse: link condition and fine-side test on every collapse
};

// "meshopt" | "collapse" | "openmesh"; throws Error naming `what` for anything else.
Decimator parse_decimator(const std::string& name, const std::string& what = "decimator");
std::string decimator_name(Decimator d);

// A face count: either `count` faces, or `percent` % of the fine mesh's faces.
struct FaceTarget {
    std::size_t count = 0;
    double percent = 1.0;  // used when count == 0
};

// Parses "N" (a positive integer) or "P%" (0 < P <= 100); throws Error naming `what` otherwise.
FaceTarget parse_face_target(const std::string& text, const std::string& what = "faces");
// The face count asked for on a mesh of `fine_faces` triangles (at least 4 for a percentage).
// Throws Error naming `what` when an explicit count is 0 or above fine_faces.
std::size_t resolve_face_target(const FaceTarget& target, std::size_t fine_faces, const std::string& what = "faces");

struct DecimateOptions {
    Decimator decimator = Decimator::meshopt;
    int threads =
        0;  // meshopt's passes at nearby face counts run side by side; 0: all cores. Same result for any count.
};

struct DecimateStats {
    std::size_t fine_faces = 0, faces = 0, vertices = 0;
    std::size_t target_faces = 0;  // asked for (at most fine_faces)
    std::size_t floor_faces = 0;   // topological_face_floor of the fine mesh (0 when nothing was decimated)
    // meshopt: simplification passes run (one that fails the topology or flip checks is redone at
    // a nearby face count, up to 6); when none passes, or the target is below the floor (0 passes),
    // collapse decimates (fallback).
    int passes = 0;
    bool fallback = false;
    double seconds = 0;
    // Why faces is above the target (empty when reached): the floor, or the checks that stopped the
    // collapses, in words for users.
    std::string shortfall;
    // At most 10 % above the target (meshopt lands near it, not on it).
    bool reached() const { return faces <= target_faces + target_faces / 10; }
};

// The fine mesh decimated to about `target_faces` triangles (fewer when topology allows and the
// decimator gets there; more when the topology or the flip/topology checks stop it earlier: see
// stats->shortfall). Normals are the fine
// vertices' normals. Throws Error when target_faces is 0; a target at or above the fine face count
// returns the mesh unchanged. An empty mesh gives an empty mesh.
TriangleMesh decimate(const TriangleMesh& fine, std::size_t target_faces, const DecimateOptions& options = {},
                      DecimateStats* stats = nullptr);

// A lower bound on the faces of any triangulation with the topology of `mesh` (its pieces, each
// piece's Euler characteristic and border) when border edges are kept: a closed piece of Euler
// characteristic X needs F = 2 (V - X) with V at least ceil((7 + sqrt(49 - 24 X)) / 2) vertices
// (the minimal triangulations of Jungerman and Ringel; 4 faces for a sphere, 14 for a torus, about
// 4 g for genus g), a piece with B border edges B - 2 X. Decimators stop above it: their faces
// must also stay close to the surface and keep their side.
struct FaceFloor {
    std::size_t faces = 0, components = 0, border_edges = 0;
    long euler = 0;
};
FaceFloor topological_face_floor(const TriangleMesh& mesh);

// Topology of an indexed triangle mesh (used vertices only): Euler characteristic V - E + F,
// and whether every edge has one or two faces, traversed in opposite directions when two.
struct MeshTopology {
    long euler = 0;
    std::size_t boundary_edges = 0;
    bool manifold = true;
};
MeshTopology mesh_topology(const TriangleMesh& mesh);

}  // namespace isokit
