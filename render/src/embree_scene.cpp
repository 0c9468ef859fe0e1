#include "isokit/render/embree_scene.hpp"

#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "isokit/error.hpp"
#include "isokit/metrics/timer.hpp"
#include "scene_impl.hpp"

namespace isokit::render {

namespace {

constexpr std::size_t padding_floats = 4;

void grow(Bounds& b, const Vec3& lo, const Vec3& hi) {
    if (!b.valid) {
        b.lo = lo;
        b.hi = hi;
        b.valid = true;
        return;
    }
    for (int k = 0; k < 3; ++k) {
        b.lo[k] = std::min(b.lo[k], lo[k]);
        b.hi[k] = std::max(b.hi[k], hi[k]);
    }
}

// Unit normal, or zero for a zero or non-finite input (the tracer then falls back to the face).
void push_normal(std::vector<float>& out, const Vec3f& n) {
    const double len = length(to_double(n));
    const bool ok = std::isfinite(len) && len > 0;
    for (int k = 0; k < 3; ++k) out.push_back(ok ? static_cast<float>(n[k] / len) : 0.0f);
}

// Area-weighted vertex normals, for meshes that arrive without any; push_normal normalises them, and
// leaves a vertex without a usable face at zero (the tracer then falls back to the face).
std::vector<Vec3f> summed_face_normals(const TriangleMesh& mesh) {
    const std::vector<Vec3> sum = face_normal_sums(mesh.positions, mesh.indices);
    std::vector<Vec3f> out(sum.size());
    for (std::size_t v = 0; v < sum.size(); ++v) out[v] = to_float(sum[v]);
    return out;
}

std::vector<float> copy_scalars(std::span<const float> scalars, std::size_t count, const char* what, float& max) {
    if (scalars.empty()) return {};
    if (scalars.size() != count)
        throw Error(std::string("render: ") + what + ": " + std::to_string(scalars.size()) + " scalars for " +
                    std::to_string(count) + " elements");
    std::vector<float> out(scalars.begin(), scalars.end());
    for (float& s : out) {
        if (!std::isfinite(s)) s = 0;  // an unknown value shows as the bottom of the map
        max = std::max(max, s);
    }
    out.resize(out.size() + padding_floats, 0.0f);
    return out;
}

}  // namespace

Scene::Impl::~Impl() {
    for (auto& g : geometries)
        if (g->geometry) embree_library().rtcReleaseGeometry(g->geometry);
    if (scene) embree_library().rtcReleaseScene(scene);
}

Scene::Scene(const Device& device, BuildQuality quality) : impl_(std::make_unique<Impl>()) {
    impl_->device = &device;
    impl_->quality = quality == BuildQuality::fast ? RTC_BUILD_QUALITY_LOW : RTC_BUILD_QUALITY_MEDIUM;
    impl_->scene = embree_library().rtcNewScene(device.handle());
    device.check("creating a scene");
    embree_library().rtcSetSceneBuildQuality(impl_->scene, static_cast<RTCBuildQuality>(impl_->quality));
    // Robust traversal: no cracks between neighbouring triangles of a fine mesh.
    embree_library().rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
}

Scene::~Scene() = default;
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;

std::size_t Scene::add_mesh(const TriangleMesh& mesh, std::span<const float> scalars) {
    if (mesh.indices.size() % 3 != 0)
        throw Error("render: mesh: " + std::to_string(mesh.indices.size()) +
                    " indices is not a whole number of triangles");
    if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size())
        throw Error("render: mesh: " + std::to_string(mesh.normals.size()) + " normals for " +
                    std::to_string(mesh.positions.size()) + " vertices");
    if (mesh.triangle_count() == 0) return no_geometry;
    const std::size_t nv = mesh.positions.size();
    for (std::uint32_t i : mesh.indices)
        if (i >= nv)
            throw Error("render: mesh: vertex index " + std::to_string(i) + " out of range (" + std::to_string(nv) +
                        " vertices)");

    auto g = std::make_unique<SceneGeometry>();
    g->kind = SceneGeometry::Kind::mesh;
    g->vertices.reserve(3 * nv + padding_floats);
    Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
    for (std::size_t v = 0; v < nv; ++v) {
        const Vec3f& p = mesh.positions[v];
        if (!finite(p)) throw Error("render: mesh: vertex " + std::to_string(v) + " has a non-finite position");
        for (int k = 0; k < 3; ++k) {
            g->vertices.push_back(p[k]);
            lo[k] = std::min(lo[k], double(p[k]));
            hi[k] = std::max(hi[k], double(p[k]));
        }
    }
    g->vertices.resize(g->vertices.size() + padding_floats, 0.0f);
    const std::vector<Vec3f> computed = mesh.normals.empty() ? summed_face_normals(mesh) : std::vector<Vec3f>{};
    const std::vector<Vec3f>& normals = mesh.normals.empty() ? computed : mesh.normals;
    g->normals.reserve(3 * nv + padding_floats);
    for (const Vec3f& n : normals) push_normal(g->normals, n);
    g->normals.resize(g->normals.size() + padding_floats, 0.0f);
    g->indices = mesh.indices;
    g->indices.resize(g->indices.size() + padding_floats, 0u);
    g->scalars = copy_scalars(scalars, nv, "mesh", impl_->scalar_max);

    RTCDevice device = impl_->device->handle();
    g->geometry = embree_library().rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    embree_library().rtcSetGeometryBuildQuality(g->geometry, static_cast<RTCBuildQuality>(impl_->quality));
    const unsigned nt = static_cast<unsigned>(mesh.triangle_count());
    embree_library().rtcSetSharedGeometryBuffer(g->geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                g->vertices.data(), 0, 3 * sizeof(float), nv);
    embree_library().rtcSetSharedGeometryBuffer(g->geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                g->indices.data(), 0, 3 * sizeof(std::uint32_t), nt);
    // The normals and scalars stay ours (the tracer interpolates them at the hit): Embree sees
    // only what its BVH needs, and set_shading can swap them without a rebuild.
    embree_library().rtcCommitGeometry(g->geometry);
    embree_library().rtcAttachGeometryByID(impl_->scene, g->geometry, static_cast<unsigned>(impl_->geometries.size()));
    impl_->device->check("adding a mesh");

    grow(impl_->bounds, lo, hi);
    impl_->primitives += nt;
    impl_->geometries.push_back(std::move(g));
    impl_->committed = false;
    return impl_->geometries.size() - 1;
}

void Scene::set_shading(std::size_t id, std::span<const Vec3f> normals, std::span<const float> scalars) {
    if (id == no_geometry) {
        if (!normals.empty() || !scalars.empty())
            throw Error("render: set_shading: " + std::to_string(normals.size()) +
                        " normals for a mesh that added no geometry (it has no triangles)");
        return;
    }
    if (id >= impl_->geometries.size())
        throw Error("render: set_shading: no geometry " + std::to_string(id) + " (the scene has " +
                    std::to_string(impl_->geometries.size()) + ")");
    SceneGeometry& g = *impl_->geometries[id];
    if (g.kind != SceneGeometry::Kind::mesh)
        throw Error("render: set_shading: geometry " + std::to_string(id) +
                    " is a point cloud, whose normals orient its discs; add the points again instead");
    const std::size_t nv = (g.vertices.size() - padding_floats) / 3;
    if (normals.size() != nv)
        throw Error("render: set_shading: " + std::to_string(normals.size()) + " normals for " + std::to_string(nv) +
                    " vertices");
    g.normals.clear();
    for (const Vec3f& n : normals) push_normal(g.normals, n);
    g.normals.resize(g.normals.size() + padding_floats, 0.0f);
    float unused = 0;
    g.scalars = copy_scalars(scalars, nv, "mesh", unused);
    impl_->scalar_max = 0;
    for (const auto& other : impl_->geometries)
        if (other->has_scalars())
            for (std::size_t i = 0; i + padding_floats < other->scalars.size(); ++i)
                impl_->scalar_max = std::max(impl_->scalar_max, other->scalars[i]);
}

namespace {

SceneGeometry& mesh_geometry(Scene::Impl& impl, std::size_t id, const char* what) {
    if (id >= impl.geometries.size())
        throw Error(std::string("render: ") + what + ": no geometry " + std::to_string(id) + " (the scene has " +
                    std::to_string(impl.geometries.size()) + ")");
    SceneGeometry& g = *impl.geometries[id];
    if (g.kind != SceneGeometry::Kind::mesh)
        throw Error(std::string("render: ") + what + ": geometry " + std::to_string(id) + " is a point cloud");
    return g;
}

}  // namespace

void Scene::set_color(std::size_t id, const Rgb& albedo) {
    if (id == no_geometry) return;
    SceneGeometry& g = mesh_geometry(*impl_, id, "set_color");
    if (!std::isfinite(albedo.r) || !std::isfinite(albedo.g) || !std::isfinite(albedo.b))
        throw Error("render: set_color: the colour of geometry " + std::to_string(id) + " is not finite");
    g.color = albedo;
    g.has_color = true;
}

void Scene::set_opacity(std::size_t id, float opacity) {
    if (id == no_geometry) return;
    SceneGeometry& g = mesh_geometry(*impl_, id, "set_opacity");
    if (!(opacity > 0 && opacity <= 1))
        throw Error("render: set_opacity: the opacity of geometry " + std::to_string(id) + " must be in (0, 1]");
    g.opacity = opacity;
}

void Scene::set_normal_map(std::size_t id, std::span<const Vec2f> texcoords, std::span<const Vec4f> tangents,
                           NormalTexture texture) {
    if (id == no_geometry) return;
    SceneGeometry& g = mesh_geometry(*impl_, id, "set_normal_map");
    const std::size_t nv = (g.vertices.size() - padding_floats) / 3;
    if (texcoords.size() != nv || tangents.size() != nv)
        throw Error("render: set_normal_map: " + std::to_string(texcoords.size()) + " texture coordinates and " +
                    std::to_string(tangents.size()) + " tangents for " + std::to_string(nv) + " vertices");
    if (texture.width < 1 || texture.height < 1 ||
        texture.rgb.size() != static_cast<std::size_t>(texture.width) * texture.height * 3)
        throw Error("render: set_normal_map: the texture holds no " + std::to_string(texture.width) + "x" +
                    std::to_string(texture.height) + " RGB image");
    g.texcoords.clear();
    g.tangents.clear();
    for (std::size_t v = 0; v < nv; ++v) {
        // A non-finite coordinate or tangent leaves that vertex shaded by its normal alone.
        const bool ok_uv = std::isfinite(texcoords[v][0]) && std::isfinite(texcoords[v][1]);
        g.texcoords.push_back(ok_uv ? texcoords[v][0] : 0.0f);
        g.texcoords.push_back(ok_uv ? texcoords[v][1] : 0.0f);
        const Vec4f& t = tangents[v];
        const bool ok_t = std::isfinite(t[0]) && std::isfinite(t[1]) && std::isfinite(t[2]) && std::isfinite(t[3]);
        for (int k = 0; k < 4; ++k) g.tangents.push_back(ok_t ? t[k] : 0.0f);
    }
    g.normal_map = std::move(texture);
}

void Scene::add_points(const PointCloud& points, std::span<const float> scalars, double radius_scale) {
    if (points.normals.size() != points.positions.size())
        throw Error("render: points: " + std::to_string(points.normals.size()) + " normals for " +
                    std::to_string(points.positions.size()) + " points");
    if (points.size() == 0) return;
    const double radius = points.spacing * radius_scale;
    if (!(std::isfinite(radius) && radius > 0))
        throw Error("render: points: spacing " + std::to_string(points.spacing) + " and radius scale " +
                    std::to_string(radius_scale) + " give no disc radius (both must be > 0)");
    const std::size_t np = points.size();
    auto g = std::make_unique<SceneGeometry>();
    g->kind = SceneGeometry::Kind::points;
    g->vertices.reserve(4 * np + padding_floats);
    Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
    for (std::size_t i = 0; i < np; ++i) {
        const Vec3f& p = points.positions[i];
        if (!finite(p)) throw Error("render: points: point " + std::to_string(i) + " has a non-finite position");
        for (int k = 0; k < 3; ++k) {
            g->vertices.push_back(p[k]);
            lo[k] = std::min(lo[k], p[k] - radius);
            hi[k] = std::max(hi[k], p[k] + radius);
        }
        g->vertices.push_back(static_cast<float>(radius));
    }
    g->vertices.resize(g->vertices.size() + padding_floats, 0.0f);
    g->normals.reserve(3 * np + padding_floats);
    for (const Vec3f& n : points.normals) push_normal(g->normals, n);
    g->normals.resize(g->normals.size() + padding_floats, 0.0f);
    g->scalars = copy_scalars(scalars, np, "points", impl_->scalar_max);

    RTCDevice device = impl_->device->handle();
    g->geometry = embree_library().rtcNewGeometry(device, RTC_GEOMETRY_TYPE_ORIENTED_DISC_POINT);
    embree_library().rtcSetGeometryBuildQuality(g->geometry, static_cast<RTCBuildQuality>(impl_->quality));
    embree_library().rtcSetSharedGeometryBuffer(g->geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                                g->vertices.data(), 0, 4 * sizeof(float), np);
    embree_library().rtcSetSharedGeometryBuffer(g->geometry, RTC_BUFFER_TYPE_NORMAL, 0, RTC_FORMAT_FLOAT3,
                                                g->normals.data(), 0, 3 * sizeof(float), np);
    embree_library().rtcCommitGeometry(g->geometry);
    embree_library().rtcAttachGeometryByID(impl_->scene, g->geometry, static_cast<unsigned>(impl_->geometries.size()));
    impl_->device->check("adding points");

    grow(impl_->bounds, lo, hi);
    impl_->primitives += np;
    impl_->geometries.push_back(std::move(g));
    impl_->committed = false;
}

void Scene::commit(int threads) {
    if (threads < 0) throw Error("render: the thread count must be >= 0");
    Timer timer;
    // Embree's builder runs on TBB, inside the arena it is called from.
    tbb::task_arena arena(threads == 0 ? tbb::task_arena::automatic : threads);
    arena.execute([&] { embree_library().rtcCommitScene(impl_->scene); });
    impl_->device->check("building the BVH");
    impl_->build_seconds = timer.seconds();
    impl_->committed = true;
    if (impl_->bounds.valid) {
        const double d = length(impl_->bounds.hi - impl_->bounds.lo);
        impl_->extent = d > 0 ? d : 1;
    }
}

Bounds Scene::bounds() const { return impl_->bounds; }
bool Scene::has_scalars() const {
    return std::any_of(impl_->geometries.begin(), impl_->geometries.end(),
                       [](const auto& g) { return g->has_scalars(); });
}
float Scene::scalar_max() const { return impl_->scalar_max; }
std::size_t Scene::primitive_count() const { return impl_->primitives; }
double Scene::build_seconds() const { return impl_->build_seconds; }
bool Scene::committed() const { return impl_->committed; }

}  // namespace isokit::render
