#pragma once
// Private: what the tracer needs to know about each geometry of a Scene.
#include "embree_library.hpp"

#include <cstdint>
#include <memory>
#include <vector>

#include "isokit/render/embree_scene.hpp"

namespace isokit::render {

struct SceneGeometry {
    enum class Kind { mesh, points } kind = Kind::mesh;
    RTCGeometry geometry = nullptr;  // our own reference, for rtcInterpolate0
    // Buffers shared with Embree, padded so that Embree's 16-byte loads of the last element stay
    // inside the allocation (Embree 3 requires this of shared buffers).
    std::vector<float> vertices;         // mesh: x y z per vertex; points: x y z r per point
    std::vector<float> normals;          // x y z per vertex / point, unit length or zero
    std::vector<float> scalars;          // empty, or one per vertex / point
    std::vector<std::uint32_t> indices;  // mesh: three per triangle
    bool has_color = false;              // else RenderOptions::front_color
    Rgb color;                           // linear front-face albedo
    float opacity = 1;                   // < 1: what lies behind shows through
    // Normal map (meshes only): u v per vertex, x y z w per vertex, the texture; empty: none.
    std::vector<float> texcoords, tangents;
    NormalTexture normal_map;
    bool has_scalars() const { return !scalars.empty(); }
    bool has_normal_map() const { return !texcoords.empty(); }
};

struct Scene::Impl {
    const Device* device = nullptr;
    RTCScene scene = nullptr;
    std::vector<std::unique_ptr<SceneGeometry>> geometries;  // indexed by Embree's geomID
    Bounds bounds;
    bool committed = false;
    double build_seconds = 0;
    float scalar_max = 0;
    std::size_t primitives = 0;
    double extent = 1;
    int quality = RTC_BUILD_QUALITY_LOW;  // bounding-sphere diameter, for ray offsets

    ~Impl();
};

}  // namespace isokit::render
