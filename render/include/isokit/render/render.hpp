#pragma once
// Ray-traced preview images of a scene: one primary ray per sample, Blinn-Phong shading from the
// interpolated per-vertex normals, a headlight and a key light, optional shadows, gamma-correct
// (linear shading, sRGB output), optional false colour by the per-vertex scalars with a legend.
// Work is split into tiles run by TBB; every pixel depends on nothing but its own rays, so the
// image is the same bytes for any thread count.
#include <cstddef>
#include <string>

#include "isokit/render/camera.hpp"
#include "isokit/render/colormap.hpp"
#include "isokit/render/embree_scene.hpp"
#include "isokit/render/image.hpp"
#include "isokit/render/normal_image.hpp"
#include "isokit/render/shading.hpp"

namespace isokit::render {

struct RenderOptions {
    int width = 800, height = 800;
    Rgb8 background{38, 40, 46};
    Rgb8 front_color{214, 210, 200};  // albedo of front faces (sRGB)
    Rgb8 back_color{196, 96, 72};     // albedo of mesh back faces: insides show where a surface is open
    Material material;
    double headlight = 0.55;  // intensity of the light at the eye
    // Key light direction in camera space (x right, y up, z toward the viewer) and intensity.
    Vec3 key_direction{-0.55, 0.6, 0.58};
    double key_light = 0.6;
    bool shadows = false;  // occlusion rays toward the key light
    int samples = 1;       // samples x samples stratified rays per pixel (1..8)
    int threads = 0;       // 0: all cores
    // False colour (used where the scene carries scalars): scalar_min..scalar_max spans the map;
    // scalar_max <= scalar_min means 0 .. the scene's largest scalar.
    ColorMap colormap = ColorMap::viridis;
    double scalar_min = 0, scalar_max = 0;
    bool legend = true;  // a colour-bar panel added to the right of the image
    std::string legend_title = "angular error (deg)";
};

struct RenderStats {
    double seconds = 0;  // tracing and shading, BVH build excluded
    std::size_t primary_rays = 0, shadow_rays = 0;
};

// Renders the committed scene: width x height pixels, plus the legend's panel on the right when
// the scene carries scalars and options.legend is set. Throws Error for an uncommitted scene or bad options (the
// message names the option).
Image render_image(const Scene& scene, const Camera& camera, const RenderOptions& options,
                   RenderStats* stats = nullptr);

// The shading normal each pixel's centre ray sees (after the normal map, turned toward the
// viewer), zero where it hits nothing: the renderer's normals AOV, for comparing what two meshes
// shade under one camera. Uses options' size and threads only; the same for any thread count.
NormalImage render_normals(const Scene& scene, const Camera& camera, const RenderOptions& options);

}  // namespace isokit::render
