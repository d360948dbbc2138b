// Cameras: the orbit camera of `primshade render` (`--camera AZ,EL,D`, `--fov`, `--ortho`)
// framed on the scene's bounding sphere, and the matrices the renderers need.
//
// View space is OpenGL's (SPEC §1): camera at the origin looking down -Z, +Y up. Angles
// follow the light convention of SPEC §3: the camera sits in direction
// (sin az cos el, sin el, cos az cos el) from the sphere's centre.
#pragma once

#include <array>
#include <optional>

#include "primshade/core/math.hpp"

namespace primshade {

enum class Projection { Perspective, Orthographic };

struct BoundingSphere {
    Vec3d center{0, 0, 0};  // world space
    double radius = 1;      // > 0
};

// The smallest sphere centred on the line through both centres that holds both (a or b
// when one holds the other): the framing of a scene of several parts.
BoundingSphere enclose(const BoundingSphere& a, const BoundingSphere& b);

struct OrbitParams {
    double azimuthDeg = 30;
    double elevationDeg = 20;             // [-90, 90]
    std::optional<double> distanceRadii;  // camera distance in bounding-sphere radii; absent: fit
    double fovYDeg = 30;                  // vertical field of view (perspective)
    bool orthographic = false;            // shows the sphere's diameter vertically
    bool operator==(const OrbitParams&) const = default;
};

struct Camera {
    Mat4d worldToCamera = identityMatrix();  // rigid, row vectors
    Projection projection = Projection::Perspective;
    double fovY = 0.5235987755982988;  // radians, vertical (perspective)
    double orthoHeight = 2;            // visible height in world units (orthographic)
    double aspect = 16.0 / 9.0;        // width / height
    double near = 0.1;                 // > 0, view-space distance
    double far = 100;
    double distance = 1;  // camera to the sphere's centre, scene units (the "distance" driver)

    // OpenGL clip-space projection (row vectors, so p_clip = p_view * M).
    Mat4d projectionMatrix() const;
};

// How much larger than the bounding sphere's silhouette the auto-fit frame is: the sphere
// spans 1/1.1 of the image height (or width, when taller than wide), so a sphere keeps a
// margin of about 4.5% of the frame at the top and bottom, in perspective and orthographic.
constexpr double kFitMargin = 1.1;

// The orbit camera looking at the sphere's centre with world +Y up (at the poles, +Y is
// replaced by the direction the camera would face at azimuth `az`, so it never degenerates).
// Auto distance fits the sphere in the vertical field of view (or, when the image is
// taller than wide, the horizontal one) with kFitMargin; orthographic shows kFitMargin
// times the sphere's diameter. Near and far enclose the sphere with a margin of 1% of its
// radius (so depth precision follows the scene at any field of view), near at least
// 1e-4 of far.
Camera orbitCamera(const BoundingSphere& sphere, const OrbitParams& params, double aspect);

// View depths (-z) of the sphere's nearest and farthest points, near clamped at 0: the
// default depth range of SPEC §6 for renders.
std::array<double, 2> sphereDepthRange(const Camera& camera, const BoundingSphere& sphere);

}  // namespace primshade

namespace primshade {

// A camera given by where it is and where it looks (a file's camera: --camera-from-file).
struct ViewParams {
    Vec3d eye{0, 0, 1};                // world space
    Vec3d forward{0, 0, -1};           // unit, the view direction
    Vec3d up{0, 1, 0};                 // need not be orthogonal to forward
    double fovY = 0.5235987755982988;  // radians, vertical
};

// The perspective camera at `view`, near and far enclosing `sphere` (world space) with a
// margin as orbitCamera's (near at least far * 1e-4 when the camera is inside it).
// `distance` is the eye to the sphere's centre. A degenerate up (parallel to forward) is
// replaced as orbitCamera does at the poles.
Camera lookAtCamera(const BoundingSphere& sphere, const ViewParams& view, double aspect);

}  // namespace primshade
