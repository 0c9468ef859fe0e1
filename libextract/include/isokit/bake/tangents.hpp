#pragma once
// MikkTSpace tangents (Mikkelsen 2008), the tangent frame glTF prescribes for normal maps.
#include <vector>

#include "isokit/bake/atlas.hpp"
#include "isokit/mesh.hpp"
#include "isokit/vec.hpp"

namespace isokit {

// The MikkTSpace tangent of every triangle corner (3 per triangle, corner c of triangle t at 3t + c),
// computed on exactly the float data a glTF client reads (positions, normals, uvs in the glTF
// convention, indices), as the reference implementation does with its default settings:
// corners are the same vertex when position, normal and uv are equal (not by index); per-triangle
// frames are grouped at each vertex over edge-connected fans of the same UV orientation, averaged
// with corner-angle weights after projection onto the vertex normal. xyz is unit and orthogonal to
// the normal; w = +-1 with bitangent = cross(normal, xyz) * w (glTF's rule: +v in the image is down,
// so w is the reference's sign negated, as three.js applies it). Triangles with coincident corners
// copy the frame of a good triangle at the same vertex; corners with no usable frame (zero UV area
// throughout) get (1, 0, 0) like the reference. normals are unit; uvs has one entry per vertex.
std::vector<Vec4f> mikktspace_corner_tangents(const TriangleMesh& mesh, const std::vector<Vec2f>& uvs);

// One tangent per vertex for glTF's TANGENT. Corners of one vertex normally share their tangent
// bit for bit; where they do not (UV orientation changes at the vertex, or its triangles form
// separate fans), the vertex is split: each further distinct tangent gets a copy of the vertex
// (position, normal, uv, source_vertex) appended after the existing ones, and those corners are
// re-indexed to it. Welding by value makes the split invisible to MikkTSpace, so a client that
// recomputes the tangents (Blender) gets the same ones. Returns atlas.mesh.vertex_count() tangents.
std::vector<Vec4f> mikktspace_tangents(AtlasMesh& atlas);

}  // namespace isokit
