#include "primshade/core/camera.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace primshade {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

}  // namespace

BoundingSphere enclose(const BoundingSphere& a, const BoundingSphere& b) {
    const Vec3d d{b.center[0] - a.center[0], b.center[1] - a.center[1], b.center[2] - a.center[2]};
    const double dist = std::sqrt(dot(d, d));
    if (dist + b.radius <= a.radius) {
        return a;
    }
    if (dist + a.radius <= b.radius) {
        return b;
    }
    BoundingSphere s;
    s.radius = 0.5 * (dist + a.radius + b.radius);
    const double k = (s.radius - a.radius) / dist;
    s.center = {a.center[0] + k * d[0], a.center[1] + k * d[1], a.center[2] + k * d[2]};
    return s;
}

Mat4d Camera::projectionMatrix() const {
    Mat4d m{};
    const double n = near, f = far;
    if (projection == Projection::Perspective) {
        const double t = 1.0 / std::tan(fovY / 2);
        // Column-vector GL matrix P; row-vector storage is its transpose.
        m[0][0] = t / aspect;
        m[1][1] = t;
        m[2][2] = -(f + n) / (f - n);
        m[2][3] = -1;
        m[3][2] = -2 * f * n / (f - n);
    } else {
        const double halfH = orthoHeight / 2, halfW = halfH * aspect;
        m[0][0] = 1 / halfW;
        m[1][1] = 1 / halfH;
        m[2][2] = -2 / (f - n);
        m[3][2] = -(f + n) / (f - n);
        m[3][3] = 1;
    }
    return m;
}

Camera orbitCamera(const BoundingSphere& sphere, const OrbitParams& params, double aspect) {
    Camera cam;
    cam.aspect = aspect;
    cam.fovY = params.fovYDeg * kDegToRad;
    cam.projection = params.orthographic ? Projection::Orthographic : Projection::Perspective;
    const double R = sphere.radius;
    // Fit: the sphere's silhouette spans 1 / kFitMargin of the smaller of the vertical and
    // horizontal fields of view (on the image plane), leaving a margin around it.
    const double halfFov = std::min(cam.fovY / 2, std::atan(std::tan(cam.fovY / 2) * aspect));
    const double fitDistance = R / std::sin(std::atan(std::tan(halfFov) / kFitMargin));
    double distance = params.distanceRadii ? *params.distanceRadii * R : fitDistance;
    if (params.orthographic && !params.distanceRadii) {
        distance = 3 * R;  // any distance outside the sphere gives the same picture
    }
    cam.distance = distance;
    cam.orthoHeight = 2 * R * kFitMargin * (aspect < 1 ? 1 / aspect : 1);

    const double az = params.azimuthDeg * kDegToRad, el = params.elevationDeg * kDegToRad;
    const Vec3d toCamera{std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el)};
    const Vec3d eye{sphere.center[0] + distance * toCamera[0], sphere.center[1] + distance * toCamera[1],
                    sphere.center[2] + distance * toCamera[2]};
    // Camera basis in world space: z back toward the eye, x right, y up.
    const Vec3d z = toCamera;
    Vec3d up{0, 1, 0};
    if (std::abs(dot(up, z)) > 0.999999) {
        up = {-std::sin(az) * std::copysign(1.0, el), 0, -std::cos(az) * std::copysign(1.0, el)};
    }
    const Vec3d x = normalized(cross(up, z));
    const Vec3d y = cross(z, x);
    // worldToCamera (row vectors): p_view = (p - eye) [x y z].
    Mat4d m = identityMatrix();
    for (std::size_t i = 0; i < 3; ++i) {
        m[i][0] = x[i];
        m[i][1] = y[i];
        m[i][2] = z[i];
    }
    m[3][0] = -dot(eye, x);
    m[3][1] = -dot(eye, y);
    m[3][2] = -dot(eye, z);
    cam.worldToCamera = m;

    const double margin = 0.01 * R;
    cam.far = distance + R + margin;
    cam.near = std::max(distance - R - margin, cam.far * 1e-4);
    return cam;
}

std::array<double, 2> sphereDepthRange(const Camera& camera, const BoundingSphere& sphere) {
    const Vec3d c = transformPoint(sphere.center, camera.worldToCamera);
    const double depth = -c[2];
    return {std::max(0.0, depth - sphere.radius), depth + sphere.radius};
}

}  // namespace primshade

namespace primshade {

Camera lookAtCamera(const BoundingSphere& sphere, const ViewParams& view, double aspect) {
    Camera cam;
    cam.aspect = aspect;
    cam.fovY = view.fovY;
    cam.projection = Projection::Perspective;
    const Vec3d z = normalized({-view.forward[0], -view.forward[1], -view.forward[2]});
    Vec3d up = view.up;
    const double upLen = std::sqrt(dot(up, up));
    if (!(upLen > 0) || std::abs(dot(up, z)) > 0.999999 * upLen) {
        up = std::abs(z[1]) < 0.9 ? Vec3d{0, 1, 0} : Vec3d{0, 0, -1};
    }
    const Vec3d x = normalized(cross(up, z));
    const Vec3d y = cross(z, x);
    Mat4d m = identityMatrix();
    for (std::size_t i = 0; i < 3; ++i) {
        m[i][0] = x[i];
        m[i][1] = y[i];
        m[i][2] = z[i];
    }
    m[3][0] = -dot(view.eye, x);
    m[3][1] = -dot(view.eye, y);
    m[3][2] = -dot(view.eye, z);
    cam.worldToCamera = m;
    const Vec3d d{sphere.center[0] - view.eye[0], sphere.center[1] - view.eye[1], sphere.center[2] - view.eye[2]};
    cam.distance = std::sqrt(dot(d, d));
    // Near and far from the view depth of the centre (the sphere may be off the axis).
    const double depth = -transformPoint(sphere.center, m)[2];
    const double R = sphere.radius, margin = 0.01 * R;
    cam.far = std::max(depth + R + margin, 1e-6 * std::max(R, 1.0));
    cam.near = std::max(depth - R - margin, cam.far * 1e-4);
    return cam;
}

}  // namespace primshade
