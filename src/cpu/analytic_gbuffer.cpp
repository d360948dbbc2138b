// Ray-cast analytic shapes into a SPEC §7 G-buffer.
#include "primshade/cpu/analytic_gbuffer.hpp"

#include <array>
#include <cmath>
#include <numbers>

#include <tbb/parallel_for.h>

namespace primshade::cpu {

namespace {

struct V3 {
    double x = 0, y = 0, z = 0;
};
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V3 normalize(V3 a) { return (1.0 / std::sqrt(dot(a, a))) * a; }

struct Hit {
    double t = 0;
    V3 p, n, tangent;
    double kappa = 0;  // mean curvature, 1 / scene units
};

constexpr V3 kSphereCentre{-0.85, -0.05, -6.0};
constexpr double kSphereRadius = 0.75;
constexpr V3 kTorusCentre{0.9, 0.05, -6.0};
constexpr double kTorusMajor = 0.55;  // R
constexpr double kTorusMinor = 0.3;   // r: the inner rim (cos v < -R/2r) is concave

// The torus axis, tilted toward the camera so that the hole shows.
V3 torusAxis() { return normalize(V3{0.25, 0.8, 0.55}); }

bool hitSphere(V3 dir, Hit& hit) {
    const V3 oc = V3{} - kSphereCentre;
    const double b = dot(oc, dir);
    const double c = dot(oc, oc) - kSphereRadius * kSphereRadius;
    const double disc = b * b - c;
    if (disc < 0) {
        return false;
    }
    const double t = -b - std::sqrt(disc);
    if (t <= 0) {
        return false;
    }
    hit.t = t;
    hit.p = t * dir;
    hit.n = normalize(hit.p - kSphereCentre);
    const V3 along = cross(V3{0, 1, 0}, hit.n);
    hit.tangent = dot(along, along) > 1e-12 ? normalize(along) : V3{1, 0, 0};
    hit.kappa = 1.0 / kSphereRadius;
    return true;
}

double torusDistance(V3 q, V3 axis) {
    const double h = dot(q, axis);
    const V3 radial = q - h * axis;
    const double rho = std::sqrt(dot(radial, radial));
    const double a = rho - kTorusMajor;
    return std::sqrt(a * a + h * h) - kTorusMinor;
}

// Sphere tracing of the torus signed distance, then Newton refinement along the ray.
bool hitTorus(V3 dir, Hit& hit) {
    const V3 axis = torusAxis();
    const V3 oc = V3{} - kTorusCentre;
    const double bound = kTorusMajor + kTorusMinor;
    const double b = dot(oc, dir);
    const double disc = b * b - (dot(oc, oc) - bound * bound);
    if (disc < 0) {
        return false;
    }
    double t = std::max(0.0, -b - std::sqrt(disc));
    const double tEnd = -b + std::sqrt(disc);
    for (int i = 0; i < 200 && t <= tEnd; ++i) {
        const double dist = torusDistance(t * dir - kTorusCentre, axis);
        if (dist < 1e-9) {
            break;
        }
        t += dist;
    }
    if (t > tEnd) {
        return false;
    }
    const V3 q = t * dir - kTorusCentre;
    if (torusDistance(q, axis) > 1e-6) {
        return false;
    }
    const double h = dot(q, axis);
    const V3 radial = q - h * axis;
    const double rho = std::sqrt(dot(radial, radial));
    const V3 ringPoint = (kTorusMajor / rho) * radial;
    hit.t = t;
    hit.p = t * dir;
    hit.n = normalize(q - ringPoint);
    hit.tangent = normalize(cross(axis, radial));
    const double cosV = (rho - kTorusMajor) / kTorusMinor;
    hit.kappa = (kTorusMajor + 2 * kTorusMinor * cosV) / (2 * kTorusMinor * (kTorusMajor + kTorusMinor * cosV));
    return true;
}

bool castRay(V3 dir, Hit& hit) {
    Hit a, b;
    const bool ha = hitSphere(dir, a);
    const bool hb = hitTorus(dir, b);
    if (!ha && !hb) {
        return false;
    }
    hit = (ha && (!hb || a.t < b.t)) ? a : b;
    return true;
}

}  // namespace

image::GBuffer analyticGBuffer(int width, int height) {
    image::GBuffer g;
    g.allocate(width, height);
    const double tanHalf = std::tan(15.0 * std::numbers::pi / 180.0);
    const double aspect = static_cast<double>(width) / height;
    // Scene radius: the largest distance from the bounding-box centre to the surface.
    const double sceneRadius = 0.5 * ((kTorusCentre.x + kTorusMajor + kTorusMinor) - (kSphereCentre.x - kSphereRadius));
    const auto rayThrough = [&](double x, double y) {  // pixel coordinates, row 0 at the top
        const double ndcX = 2.0 * x / width - 1.0;
        const double ndcY = 1.0 - 2.0 * y / height;
        return normalize(V3{ndcX * aspect * tanHalf, ndcY * tanHalf, -1.0});
    };
    tbb::parallel_for(0, height, [&](int y) {
        for (int x = 0; x < width; ++x) {
            const std::size_t i =
                static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
            // Coverage: a rotated-grid pattern of 4 samples.
            static constexpr std::array<std::array<double, 2>, 4> kSamples{
                {{0.375, 0.125}, {0.875, 0.375}, {0.625, 0.875}, {0.125, 0.625}}};
            int hits = 0;
            Hit any;
            for (const auto& s : kSamples) {
                Hit h;
                if (castRay(rayThrough(x + s[0], y + s[1]), h)) {
                    ++hits;
                    any = h;
                }
            }
            if (hits == 0) {
                continue;
            }
            Hit centre;
            const Hit& h = castRay(rayThrough(x + 0.5, y + 0.5), centre) ? centre : any;
            g.nx[i] = static_cast<float>(h.n.x);
            g.ny[i] = static_cast<float>(h.n.y);
            g.nz[i] = static_cast<float>(h.n.z);
            g.px[i] = static_cast<float>(h.p.x);
            g.py[i] = static_cast<float>(h.p.y);
            g.pz[i] = static_cast<float>(h.p.z);
            g.tx[i] = static_cast<float>(h.tangent.x);
            g.ty[i] = static_cast<float>(h.tangent.y);
            g.tz[i] = static_cast<float>(h.tangent.z);
            g.k[i] = static_cast<float>(h.kappa * sceneRadius);
            g.a[i] = static_cast<float>(hits) / 4.0f;
        }
    });
    g.worldToCamera = identityMatrix();
    g.objectToWorld = identityMatrix();
    g.projection = Projection::Perspective;
    g.depthRange = std::array<double, 2>{6.0 - sceneRadius, 6.0 + sceneRadius};
    return g;
}

}  // namespace primshade::cpu
