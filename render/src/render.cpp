#include "isokit/render/render.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>

#include "isokit/error.hpp"
#include "isokit/metrics/timer.hpp"
#include "isokit/render/legend.hpp"
#include "isokit/render/normal_map.hpp"
#include "scene_impl.hpp"

namespace isokit::render {

namespace {

constexpr int tile_size = 16;

Vec3 normalized(const Vec3& v) {
    const double n = length(v);
    return n > 0 ? (1.0 / n) * v : v;
}

void validate(const RenderOptions& o) {
    if (o.width < 1 || o.height < 1 || o.width > 16384 || o.height > 16384)
        throw Error("render: image size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                    ": each side must be 1..16384 pixels");
    if (o.samples < 1 || o.samples > 8) throw Error("render: samples must be 1..8 (rays per pixel side)");
    if (o.threads < 0) throw Error("render: the thread count must be >= 0");
    if (!(std::isfinite(o.headlight) && o.headlight >= 0)) throw Error("render: headlight intensity must be >= 0");
    if (!(std::isfinite(o.key_light) && o.key_light >= 0)) throw Error("render: key light intensity must be >= 0");
    const double kl = length(o.key_direction);
    if (!(std::isfinite(kl) && kl > 0)) throw Error("render: key light direction must be a finite non-zero vector");
    if (!std::isfinite(o.scalar_min) || !std::isfinite(o.scalar_max))
        throw Error("render: the false-colour range (scalar_min, scalar_max) must be finite");
}

// Everything a pixel's rays need, fixed for the whole image.
struct Context {
    const Scene::Impl* scene;
    const Camera* camera;
    const RenderOptions* options;
    Rgb front, back, background;
    Vec3 key;  // world direction toward the key light
    double scalar_lo, scalar_scale;
    std::atomic<std::size_t> shadow_rays{0};
};

struct Hit {
    bool hit = false;
    Rgb color;
};

// What a primary ray sees: the shading normal and geometric normal turned to the viewer, the albedo.
struct Surface {
    bool hit = false;
    double t = 0;  // distance along the ray
    float opacity = 1;
    bool back = false;  // a mesh's back face
    Vec3 p, n, ng;
    Rgb albedo;
    double offset = 0;  // shadow-ray start beyond the surface
};

Surface surface_at(const Context& c, const Ray& ray, double tnear = 0) {
    RTCIntersectContext ictx;
    rtcInitIntersectContext(&ictx);
    RTCRayHit rh{};
    rh.ray.org_x = static_cast<float>(ray.origin[0]);
    rh.ray.org_y = static_cast<float>(ray.origin[1]);
    rh.ray.org_z = static_cast<float>(ray.origin[2]);
    rh.ray.dir_x = static_cast<float>(ray.direction[0]);
    rh.ray.dir_y = static_cast<float>(ray.direction[1]);
    rh.ray.dir_z = static_cast<float>(ray.direction[2]);
    rh.ray.tnear = static_cast<float>(tnear);
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.mask = 0xFFFFFFFFu;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    embree_library().rtcIntersect1(c.scene->scene, &ictx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return {};

    const SceneGeometry& g = *c.scene->geometries[rh.hit.geomID];
    const unsigned prim = rh.hit.primID;
    const Vec3 to_eye = -1.0 * ray.direction;
    Surface s;
    s.hit = true;
    s.t = rh.ray.tfar;
    s.opacity = g.opacity;
    s.p = ray.origin + static_cast<double>(rh.ray.tfar) * ray.direction;
    Vec3 n{0, 0, 0}, ng{0, 0, 0};
    float scalar = 0;
    s.offset = 1e-4 * c.scene->extent;
    if (g.kind == SceneGeometry::Kind::mesh) {
        const std::uint32_t* idx = &g.indices[3 * static_cast<std::size_t>(prim)];
        auto vertex = [&](std::uint32_t i) {
            return Vec3{g.vertices[3 * i], g.vertices[3 * i + 1], g.vertices[3 * i + 2]};
        };
        const Vec3 p0 = vertex(idx[0]);
        // Counter-clockwise seen from the front: this decides front and back, nothing else.
        ng = normalized(cross(vertex(idx[1]) - p0, vertex(idx[2]) - p0));
        // The shading normal: the per-vertex normals interpolated at the hit, with Embree's
        // barycentrics (u weighs the second vertex, v the third).
        const double u = rh.hit.u, w = rh.hit.v, w0 = 1.0 - u - w;
        auto normal = [&](std::uint32_t i) {
            return Vec3{g.normals[3 * i], g.normals[3 * i + 1], g.normals[3 * i + 2]};
        };
        n = normalized(w0 * normal(idx[0]) + u * normal(idx[1]) + w * normal(idx[2]));
        if (g.has_normal_map() && length(n) > 0) {
            // As a glTF client's fragment shader: interpolated uv and tangent, the map's texel in
            // the (T, B, N) frame of the front face; the side flip below applies to the result.
            auto blend = [&](const std::vector<float>& a, int size, int k) {
                return w0 * a[size * idx[0] + k] + u * a[size * idx[1] + k] + w * a[size * idx[2] + k];
            };
            const Vec3 t{blend(g.tangents, 4, 0), blend(g.tangents, 4, 1), blend(g.tangents, 4, 2)};
            const Vec3 ts = sample_normal_texture(g.normal_map, blend(g.texcoords, 2, 0), blend(g.texcoords, 2, 1));
            n = apply_normal_map(n, t, blend(g.tangents, 4, 3), ts);
        }
        if (g.has_scalars())
            scalar = static_cast<float>(w0 * g.scalars[idx[0]] + u * g.scalars[idx[1]] + w * g.scalars[idx[2]]);
    } else {
        const float* pn = &g.normals[3 * static_cast<std::size_t>(prim)];
        n = Vec3{pn[0], pn[1], pn[2]};
        ng = n;
        if (g.has_scalars()) scalar = g.scalars[prim];
        // Neighbouring discs overlap: start shadow rays beyond the disc's own neighbourhood.
        s.offset = 2.0 * g.vertices[4 * static_cast<std::size_t>(prim) + 3];
    }
    if (length(ng) == 0) ng = to_eye;  // degenerate triangle or a point without a normal
    if (length(n) == 0) n = ng;        // vertices whose normals were zero

    const bool back = dot(ng, to_eye) < 0;
    if (back) {  // shade the side we see
        n = -1.0 * n;
        ng = -1.0 * ng;
    }
    // A mesh's back faces show where it is open; a disc seen from behind near the outline is
    // just the edge of a point sample, coloured like the front.
    if (back && g.kind == SceneGeometry::Kind::mesh) {
        s.albedo = c.back;
    } else if (g.has_scalars()) {
        s.albedo = to_linear(colormap(c.options->colormap, (scalar - c.scalar_lo) * c.scalar_scale));
    } else {
        s.albedo = g.has_color ? g.color : c.front;
    }
    s.n = n;
    s.ng = ng;
    s.back = back && g.kind == SceneGeometry::Kind::mesh;
    return s;
}

Rgb shade(Context& c, const Surface& s, const Ray& ray, std::size_t& shadow_rays) {
    const Vec3 to_eye = -1.0 * ray.direction;
    const Vec3& n = s.n;
    std::array<LightSample, 2> lights{LightSample{to_eye, c.options->headlight, true},
                                      LightSample{c.key, c.options->key_light, true}};
    if (c.options->shadows && c.options->key_light > 0 && dot(n, c.key) > 0) {
        // Only the key light can cast a visible shadow: the headlight's shadows hide behind what casts them.
        const Vec3 o = s.p + s.offset * s.ng;
        RTCRay shadow{};
        shadow.org_x = static_cast<float>(o[0]);
        shadow.org_y = static_cast<float>(o[1]);
        shadow.org_z = static_cast<float>(o[2]);
        shadow.dir_x = static_cast<float>(c.key[0]);
        shadow.dir_y = static_cast<float>(c.key[1]);
        shadow.dir_z = static_cast<float>(c.key[2]);
        shadow.tnear = static_cast<float>(s.offset);
        shadow.tfar = std::numeric_limits<float>::infinity();
        shadow.mask = 0xFFFFFFFFu;
        RTCIntersectContext sctx;
        rtcInitIntersectContext(&sctx);
        embree_library().rtcOccluded1(c.scene->scene, &sctx, &shadow);
        ++shadow_rays;
        lights[1].visible = shadow.tfar >= 0;  // Embree sets tfar to -inf when occluded
    }
    return shade_blinn_phong(n, to_eye, s.albedo, c.options->material, lights);
}

// The colour along a primary ray. Translucent surfaces (opacity < 1) are composited front to back
// over what lies behind them, up to max_layers surfaces, then the background; their back faces are
// skipped (a translucent shell shows once, not again in the back-face colour from inside).
Hit trace(Context& c, const Ray& ray, std::size_t& shadow_rays) {
    constexpr int max_layers = 8;
    const double step = 1e-6 * c.scene->extent;
    Surface s = surface_at(c, ray);
    Rgb sum;
    float through = 1;  // fraction of light still passing the surfaces in front
    bool any = false;
    for (int layer = 0; s.hit; ++layer) {
        if (s.opacity < 1 && s.back && layer + 1 < max_layers) {
            s = surface_at(c, ray, s.t + step);
            continue;
        }
        any = true;
        const float a = layer + 1 == max_layers ? 1.0f : s.opacity;
        sum = sum + (through * a) * shade(c, s, ray, shadow_rays);
        through *= 1 - a;
        if (through <= 0) return {true, sum};
        s = surface_at(c, ray, s.t + step);
    }
    if (!any) return {};
    return {true, sum + through * c.background};
}

void init_context(Context& c, const Scene& scene, const Camera& camera, const RenderOptions& options) {
    c.scene = &scene.impl();
    c.camera = &camera;
    c.options = &options;
    c.front = to_linear(options.front_color);
    c.back = to_linear(options.back_color);
    c.background = to_linear(options.background);
    const Vec3 k = normalized(options.key_direction);
    c.key = normalized(k[0] * camera.right + k[1] * camera.up + (-k[2]) * camera.forward);
    double lo = options.scalar_min, hi = options.scalar_max;
    if (!(hi > lo)) {
        lo = 0;
        hi = scene.scalar_max() > 0 ? scene.scalar_max() : 1;
    }
    c.scalar_lo = lo;
    c.scalar_scale = 1.0 / (hi - lo);
}

void render_tile(Context& c, Image& image, int x0, int y0) {
    const RenderOptions& o = *c.options;
    const int x1 = std::min(x0 + tile_size, o.width), y1 = std::min(y0 + tile_size, o.height);
    const int n = o.samples;
    const float weight = 1.0f / static_cast<float>(n * n);
    const Rgb background = to_linear(o.background);
    std::size_t shadow_rays = 0;
    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
            Rgb sum;
            int hits = 0;
            for (int sy = 0; sy < n; ++sy) {
                for (int sx = 0; sx < n; ++sx) {
                    const Ray ray = camera_ray(*c.camera, x + (sx + 0.5) / n, y + (sy + 0.5) / n, o.width, o.height);
                    const Hit h = trace(c, ray, shadow_rays);
                    sum = sum + (h.hit ? h.color : background);
                    hits += h.hit;
                }
            }
            // Pixels no ray hit keep the background colour exactly (no round trip through linear).
            if (hits > 0) set_pixel(image, x, y, to_srgb8(weight * sum));
        }
    }
    c.shadow_rays += shadow_rays;
}

}  // namespace

Image render_image(const Scene& scene, const Camera& camera, const RenderOptions& options, RenderStats* stats) {
    validate(options);
    if (!scene.committed()) throw Error("render: the scene must be committed (Scene::commit) before rendering");
    Timer timer;
    Image image = make_image(options.width, options.height, options.background);

    Context c;
    init_context(c, scene, camera, options);
    const double lo = c.scalar_lo, hi = lo + 1.0 / c.scalar_scale;

    if (!scene.impl().geometries.empty()) {
        const int tiles_x = (options.width + tile_size - 1) / tile_size;
        const int tiles_y = (options.height + tile_size - 1) / tile_size;
        tbb::task_arena arena(options.threads == 0 ? tbb::task_arena::automatic : options.threads);
        arena.execute([&] {
            tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y), [&](const tbb::blocked_range<int>& r) {
                for (int t = r.begin(); t != r.end(); ++t)
                    render_tile(c, image, (t % tiles_x) * tile_size, (t / tiles_x) * tile_size);
            });
        });
    }
    scene.impl().device->check("tracing rays");

    if (options.legend && scene.has_scalars())
        image =
            add_legend(image, Font::load_default(), options.colormap, lo, hi, options.legend_title, options.background);

    if (stats) {
        stats->seconds = timer.seconds();
        stats->primary_rays =
            static_cast<std::size_t>(options.width) * options.height * options.samples * options.samples;
        stats->shadow_rays = c.shadow_rays.load();
    }
    return image;
}

NormalImage render_normals(const Scene& scene, const Camera& camera, const RenderOptions& options) {
    validate(options);
    if (!scene.committed()) throw Error("render: the scene must be committed (Scene::commit) before rendering");
    Context c;
    init_context(c, scene, camera, options);
    NormalImage out;
    out.width = options.width;
    out.height = options.height;
    out.normals.assign(static_cast<std::size_t>(out.width) * out.height, Vec3f{0, 0, 0});
    if (!scene.impl().geometries.empty()) {
        tbb::task_arena arena(options.threads == 0 ? tbb::task_arena::automatic : options.threads);
        arena.execute([&] {
            tbb::parallel_for(tbb::blocked_range<int>(0, out.height), [&](const tbb::blocked_range<int>& r) {
                for (int y = r.begin(); y != r.end(); ++y)
                    for (int x = 0; x < out.width; ++x) {
                        const Surface s = surface_at(c, camera_ray(camera, x + 0.5, y + 0.5, out.width, out.height));
                        if (s.hit) out.normals[static_cast<std::size_t>(y) * out.width + x] = to_float(s.n);
                    }
            });
        });
    }
    scene.impl().device->check("tracing rays");
    return out;
}

}  // namespace isokit::render
