#pragma once
// Hand-built test geometry: an icosphere with exact normals, points on a sphere, a faceted copy.
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include "../common/icosphere.hpp"
#include "isokit/mesh.hpp"
#include "isokit/render/image.hpp"
#include "isokit/render/render.hpp"

namespace isokit::test {

inline Vec3f unit(const Vec3f& v) {
    const float n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return {v[0] / n, v[1] / n, v[2] / n};
}

// n points on the sphere (Fibonacci lattice) with exact normals; spacing = sqrt(area / n).
inline PointCloud sphere_points(int n, float radius = 1.0f) {
    PointCloud pc;
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
        const double z = 1.0 - (2.0 * i + 1.0) / n;
        const double r = std::sqrt(1.0 - z * z), phi = golden * i;
        const Vec3f u{static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)),
                      static_cast<float>(z)};
        pc.normals.push_back(u);
        pc.positions.push_back({radius * u[0], radius * u[1], radius * u[2]});
    }
    pc.spacing = std::sqrt(4.0 * std::numbers::pi * radius * radius / n);
    return pc;
}

// The same triangles with unshared vertices carrying the face normal (what flat shading shows).
inline TriangleMesh faceted(const TriangleMesh& m) {
    TriangleMesh out;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const Vec3f& a = m.positions[m.indices[3 * t]];
        const Vec3f& b = m.positions[m.indices[3 * t + 1]];
        const Vec3f& c = m.positions[m.indices[3 * t + 2]];
        const Vec3f e1{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        const Vec3f n =
            unit({e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]});
        for (const Vec3f* v : {&a, &b, &c}) {
            out.indices.push_back(static_cast<std::uint32_t>(out.positions.size()));
            out.positions.push_back(*v);
            out.normals.push_back(n);
        }
    }
    return out;
}

// How two renders' silhouettes (pixels not of the background colour) compare, row by row.
struct SilhouetteMatch {
    std::size_t area_a = 0, area_b = 0;  // covered pixels
    int worst_row = 0;                   // largest shift of a row's first or last covered pixel
    int lonely_rows = 0;                 // rows covered in one image and not the other
};

inline SilhouetteMatch compare_silhouettes(const render::Image& a, const render::Image& b, render::Rgb8 background) {
    SilhouetteMatch m;
    for (int y = 0; y < a.height; ++y) {
        int a0 = -1, a1 = -1, b0 = -1, b1 = -1;
        for (int x = 0; x < a.width; ++x) {
            const bool ha = render::pixel(a, x, y) != background, hb = render::pixel(b, x, y) != background;
            m.area_a += ha;
            m.area_b += hb;
            if (ha) a1 = x, a0 = a0 < 0 ? x : a0;
            if (hb) b1 = x, b0 = b0 < 0 ? x : b0;
        }
        m.lonely_rows += (a0 < 0) != (b0 < 0);
        if (a0 >= 0 && b0 >= 0) m.worst_row = std::max({m.worst_row, std::abs(a0 - b0), std::abs(a1 - b1)});
    }
    return m;
}

// A mesh and a point cloud rendered at 300x300 from one camera, fitted to the mesh.
struct MeshAndPoints {
    render::Image mesh, points;
    render::Rgb8 background;
};
inline MeshAndPoints render_mesh_and_points(const TriangleMesh& mesh, const PointCloud& points, double azimuth,
                                            double elevation) {
    render::Device device;
    render::Scene ms(device), ps(device);
    ms.add_mesh(mesh);
    ms.commit();
    ps.add_points(points);
    ps.commit();
    render::RenderOptions o;
    o.width = o.height = 300;
    render::CameraOptions co;
    co.azimuth = azimuth;
    co.elevation = elevation;
    const render::Camera cam = render::fit_camera(ms.bounds(), co, o.width, o.height);
    return {render::render_image(ms, cam, o), render::render_image(ps, cam, o), o.background};
}

}  // namespace isokit::test
