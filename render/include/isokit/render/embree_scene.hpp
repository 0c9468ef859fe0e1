#pragma once
// What the renderer traces: triangle meshes (smooth-shaded from their per-vertex normals) and
// point clouds (oriented discs), each optionally carrying one scalar per vertex or point for false
// colour. The scene copies what it is given into Embree's padded buffers, so the inputs need not
// outlive it.
#include <cstddef>
#include <memory>
#include <span>

#include "isokit/mesh.hpp"
#include "isokit/render/color.hpp"
#include "isokit/render/embree_device.hpp"
#include "isokit/render/normal_map.hpp"

namespace isokit::render {

// How much time the BVH builder spends: `fast` (Embree's low quality, a Morton-code build) suits
// previews, where the build costs more than the rays; `balanced` (medium, binned SAH) traces faster.
enum class BuildQuality { fast, balanced };

class Scene {
public:
    // The device must outlive the scene.
    explicit Scene(const Device& device, BuildQuality quality = BuildQuality::fast);
    ~Scene();
    Scene(Scene&&) noexcept;
    Scene& operator=(Scene&&) noexcept;

    // What add_mesh returns for a mesh without triangles, which adds nothing.
    static constexpr std::size_t no_geometry = static_cast<std::size_t>(-1);

    // Adds a triangle mesh and returns its id for set_shading. `scalars` is empty or holds one
    // value per vertex. A mesh without normals gets area-weighted ones. Throws Error for mismatched
    // sizes, indices out of range or non-finite positions. An empty mesh adds nothing (no_geometry).
    std::size_t add_mesh(const TriangleMesh& mesh, std::span<const float> scalars = {});

    // Replaces the per-vertex normals and false-colour scalars (empty: none) of mesh `id`. The
    // positions, and so the BVH, stay as they are: one surface shaded by several gradient filters
    // is built once. For no_geometry, empty spans are accepted and change nothing. Throws Error for
    // an unknown id, a point cloud (its normals orient the discs: they are geometry) or sizes that
    // do not match the mesh's vertex count.
    void set_shading(std::size_t id, std::span<const Vec3f> normals, std::span<const float> scalars = {});

    // Front-face albedo (linear light) of mesh `id`, e.g. its glTF material's base colour; without
    // it the mesh takes RenderOptions::front_color. Back faces keep RenderOptions::back_color.
    // Throws Error for an unknown id or a non-finite colour; no_geometry is accepted and ignored.
    void set_color(std::size_t id, const Rgb& albedo);

    // Opacity 0 < a <= 1 of mesh `id` (default 1): a translucent surface shows the surfaces inside
    // it (nested iso-surfaces), composited front to back. Throws Error for an unknown id or a value
    // outside (0, 1]; no_geometry is accepted and ignored.
    void set_opacity(std::size_t id, float opacity);

    // Shades mesh `id` through a tangent-space normal map (glTF normalTexture, see normal_map.hpp):
    // one texture coordinate (glTF convention: v = 0 at the image's top) and one tangent (unit xyz,
    // w = +-1) per vertex. Throws Error for an unknown id, a point cloud, an empty texture or sizes
    // that do not match the vertex count; no_geometry is accepted and ignored.
    void set_normal_map(std::size_t id, std::span<const Vec2f> texcoords, std::span<const Vec4f> tangents,
                        NormalTexture texture);

    // Adds points as discs facing their normals, of radius radius_scale * points.spacing (the
    // spacing must be > 0). `scalars` is empty or one per point. Throws Error like add_mesh.
    // radius_scale 0.9 (above sqrt(3)/2, half the diagonal of a lattice cell) leaves no gap between
    // the discs of points on a cubic lattice of that spacing (dividing cubes) at any orientation.
    void add_points(const PointCloud& points, std::span<const float> scalars = {}, double radius_scale = 0.9);

    // Builds the BVH. threads = 0: all cores; the result does not depend on the count.
    // Must be called after the last add and before rendering.
    void commit(int threads = 0);

    Bounds bounds() const;                // of everything added (discs included)
    bool has_scalars() const;             // some geometry carries scalars
    float scalar_max() const;             // largest finite scalar (0 if none)
    std::size_t primitive_count() const;  // triangles + points
    double build_seconds() const;         // time of the last commit()
    bool committed() const;

    struct Impl;
    const Impl& impl() const { return *impl_; }

private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace isokit::render
