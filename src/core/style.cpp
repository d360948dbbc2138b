#include "primshade/core/style.hpp"

#include <cmath>
#include <numbers>

namespace primshade {

namespace {

struct SinCos {
    double sin;
    double cos;
};

// sin and cos of an angle in degrees, exact at multiples of 90° (so that, e.g., an
// elevation of 90° gives exactly (0, 1, 0)).
SinCos sinCosDegrees(double degrees) {
    const double reduced = std::remainder(degrees, 360.0);  // [-180, 180], exact
    if (reduced == 0) {
        return {0, 1};
    }
    if (reduced == 90) {
        return {1, 0};
    }
    if (reduced == -90) {
        return {-1, 0};
    }
    if (reduced == 180 || reduced == -180) {
        return {0, -1};
    }
    const double radians = reduced * (std::numbers::pi / 180.0);
    return {std::sin(radians), std::cos(radians)};
}

}  // namespace

// direction = (sin az cos el, sin el, cos az cos el), SPEC §3. Unit length by construction.
Vec3d directionFromAngles(double azimuthDeg, double elevationDeg) {
    const SinCos az = sinCosDegrees(azimuthDeg);
    const SinCos el = sinCosDegrees(elevationDeg);
    return {az.sin * el.cos, el.sin, az.cos * el.cos};
}

}  // namespace primshade
