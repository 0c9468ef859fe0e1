#include "isokit/world_frame.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "isokit/error.hpp"

namespace isokit {

Frame parse_frame(std::string_view name, std::string_view what) {
    if (name == "world") return Frame::world;
    if (name == "index") return Frame::index;
    throw Error(std::string(what) + ": unknown frame '" + std::string(name) + "' (expected world or index)");
}

bool frames_coincide(const Volume& volume) { return is_identity(volume.directions); }

Vec3 index_to_world(const Volume& volume, const Vec3& position) {
    if (frames_coincide(volume)) return position;
    return volume.origin + volume.directions * (position - volume.origin);
}

Vec3 world_to_index(const Volume& volume, const Vec3& world) {
    if (frames_coincide(volume)) return world;
    return volume.origin + inverse(volume.directions) * (world - volume.origin);
}

Vec3 gradient_to_world(const Volume& volume, const Vec3& gradient) {
    if (frames_coincide(volume)) return gradient;
    return transpose(inverse(volume.directions)) * gradient;
}

std::function<Vec3(const Vec3&)> world_gradient(const Volume& volume, std::function<Vec3(const Vec3&)> index_gradient) {
    if (frames_coincide(volume) || !index_gradient) return index_gradient;
    const Mat3 to_index = inverse(volume.directions);
    const Mat3 pullback = transpose(to_index);
    const Vec3 origin = volume.origin;
    return [=, f = std::move(index_gradient)](const Vec3& world) {
        return pullback * f(origin + to_index * (world - origin));
    };
}

void positions_to_world(const Volume& volume, std::vector<Vec3f>& positions) {
    if (frames_coincide(volume)) return;
    const Mat3& d = volume.directions;
    for (Vec3f& p : positions) p = to_float(volume.origin + d * (to_double(p) - volume.origin));
}

void normals_to_world(const Volume& volume, std::vector<Vec3f>& normals) {
    if (frames_coincide(volume)) return;
    const Mat3 pullback = transpose(inverse(volume.directions));
    for (Vec3f& n : normals) {
        const Vec3 w = pullback * to_double(n);
        const double len = length(w);
        if (len > 0) n = to_float((1 / len) * w);  // a zero normal (none known) stays zero
    }
}

void winding_to_world(const Volume& volume, std::vector<std::uint32_t>& indices) {
    if (frames_coincide(volume) || determinant(volume.directions) > 0) return;
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) std::swap(indices[t + 1], indices[t + 2]);
}

void to_world(const Volume& volume, TriangleMesh& mesh) {
    positions_to_world(volume, mesh.positions);
    normals_to_world(volume, mesh.normals);
    winding_to_world(volume, mesh.indices);
}

void to_world(const Volume& volume, PointCloud& points) {
    positions_to_world(volume, points.positions);
    normals_to_world(volume, points.normals);
}

}  // namespace isokit
