#pragma once
// A pinhole or orthographic camera fitted to the bounds of what it shows.
//
// World "up" is +z. The camera orbits the centre of the bounds: azimuth turns about +z (0 looks
// along +y from the -y side, 90 looks along -x from the +x side), elevation lifts the eye above
// the xy-plane. zoom > 1 magnifies.
#include "isokit/mesh.hpp"
#include "isokit/vec.hpp"

namespace isokit::render {

struct CameraOptions {
    double azimuth = 30;    // degrees
    double elevation = 25;  // degrees, -90..90
    double zoom = 1;        // > 0
    double fov = 30;        // vertical field of view of the perspective camera, degrees (0, 180)
    bool ortho = false;     // orthographic projection
};

struct Camera {
    Vec3 eye{0, 0, 0};
    Vec3 forward{0, 1, 0}, right{1, 0, 0}, up{0, 0, 1};  // orthonormal
    bool ortho = false;
    double half_height = 1;  // ortho: half the view height in world units; perspective: tan(fov / 2)
    double aspect = 1;       // width / height
};

struct Ray {
    Vec3 origin, direction;  // direction is unit length
};

// Fits the camera so that the box `bounds`, seen from the chosen direction, fills the view (with a
// 4% margin; zoom magnifies) of an image of width x height pixels. Empty bounds fit the unit cube. Throws Error naming
// the option for a non-finite or out-of-range azimuth, elevation, zoom or fov.
Camera fit_camera(const Bounds& bounds, const CameraOptions& options, int width, int height);

// The ray through image position (px, py), in pixels from the top-left corner of the image
// (pixel centres at half-integers).
Ray camera_ray(const Camera& camera, double px, double py, int width, int height);

// Where a world point lands on the image, in the same pixel coordinates (for tests and overlays).
// Points behind a perspective camera return {NaN, NaN}.
struct ImagePoint {
    double x, y;
};
ImagePoint project(const Camera& camera, const Vec3& point, int width, int height);

}  // namespace isokit::render
