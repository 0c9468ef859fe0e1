#include "isokit/render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "isokit/error.hpp"

namespace isokit::render {

namespace {

constexpr double deg = std::numbers::pi / 180.0;

Vec3 normalized(const Vec3& v) {
    const double n = length(v);
    return n > 0 ? (1.0 / n) * v : v;
}

void require(bool ok, const std::string& what) {
    if (!ok) throw Error(what);
}

}  // namespace

Camera fit_camera(const Bounds& bounds, const CameraOptions& options, int width, int height) {
    require(std::isfinite(options.azimuth), "camera: the azimuth must be a finite number of degrees");
    require(std::isfinite(options.elevation) && std::abs(options.elevation) <= 90,
            "camera: the elevation must be -90..90 degrees");
    require(std::isfinite(options.zoom) && options.zoom > 0, "camera: the zoom must be > 0");
    require(std::isfinite(options.fov) && options.fov > 0 && options.fov < 180,
            "camera: the field of view must be in (0, 180) degrees");
    require(width > 0 && height > 0, "camera: the image width and height must be > 0");

    Vec3 lo{-0.5, -0.5, -0.5}, hi{0.5, 0.5, 0.5};
    if (!bounds.empty()) {
        lo = bounds.lo;
        hi = bounds.hi;
    }
    const Vec3 centre = 0.5 * (lo + hi);

    Camera cam;
    const double az = options.azimuth * deg, el = options.elevation * deg;
    // The eye sits at (sin az, -cos az) around +z, lifted by the elevation; it looks at the centre.
    const Vec3 to_eye{std::sin(az) * std::cos(el), -std::cos(az) * std::cos(el), std::sin(el)};
    cam.forward = -1.0 * to_eye;
    // At the poles the world up is parallel to the view: take the azimuth's horizontal instead.
    Vec3 right = cross(cam.forward, Vec3{0, 0, 1});
    if (length(right) < 1e-9) right = Vec3{std::cos(az), std::sin(az), 0};
    cam.right = normalized(right);
    cam.up = normalized(cross(cam.right, cam.forward));
    cam.aspect = static_cast<double>(width) / height;

    // Fit the eight corners of the box as seen from this direction (tighter than its bounding
    // sphere). Orthographic: the largest half-extent across the view. Perspective: a corner with
    // lateral offsets (x, y) at depth z toward the eye is inside the view cone when the eye is at
    // least z + max(|x| / (t aspect), |y| / t) from the centre, t = tan(fov / 2).
    const double t = std::tan(0.5 * options.fov * deg);
    double half = 0, depth = 0, distance = 0;
    for (int c = 0; c < 8; ++c) {
        const Vec3 corner{c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1], c & 4 ? hi[2] : lo[2]};
        const Vec3 d = corner - centre;
        const double lateral = std::max(std::abs(dot(d, cam.right)) / cam.aspect, std::abs(dot(d, cam.up)));
        const double z = dot(d, to_eye);
        half = std::max(half, lateral);
        depth = std::max(depth, z);
        distance = std::max(distance, z + 1.04 * lateral / t / options.zoom);
    }
    if (!(half > 0)) {  // a single point: show a unit neighbourhood
        half = 0.5;
        distance = half / t;
    }
    cam.ortho = options.ortho;
    if (options.ortho) {
        cam.half_height = 1.04 * half / options.zoom;      // a margin so silhouettes do not touch the border
        cam.eye = centre + (2.0 * depth + half) * to_eye;  // in front of everything
    } else {
        cam.half_height = t;
        cam.eye = centre + distance * to_eye;
    }
    return cam;
}

Ray camera_ray(const Camera& camera, double px, double py, int width, int height) {
    const double sx = (2.0 * px / width - 1.0) * camera.aspect * camera.half_height;
    const double sy = (1.0 - 2.0 * py / height) * camera.half_height;
    if (camera.ortho) return {camera.eye + sx * camera.right + sy * camera.up, camera.forward};
    return {camera.eye, normalized(camera.forward + sx * camera.right + sy * camera.up)};
}

ImagePoint project(const Camera& camera, const Vec3& point, int width, int height) {
    const Vec3 d = point - camera.eye;
    double sx = dot(d, camera.right), sy = dot(d, camera.up);
    if (!camera.ortho) {
        const double z = dot(d, camera.forward);
        if (!(z > 0)) return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
        sx /= z;
        sy /= z;
    }
    const double px = (sx / (camera.aspect * camera.half_height) + 1.0) * 0.5 * width;
    const double py = (1.0 - sy / camera.half_height) * 0.5 * height;
    return {px, py};
}

}  // namespace isokit::render
