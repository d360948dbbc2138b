#include "primshade/core/style.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <system_error>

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

double pickedChannel(float picked) {
    if (!std::isfinite(picked)) {
        return picked;
    }
    const double k = std::round(static_cast<double>(picked) * 255.0);
    if (k >= 0 && k <= 255 && static_cast<float>(k / 255.0) == picked) {
        return k / 255.0;
    }
    std::array<char, 32> text{};
    const auto written = std::to_chars(text.data(), text.data() + text.size(), picked);  // shortest for a float
    double value = 0;
    const auto read = std::from_chars(text.data(), written.ptr, value);
    if (written.ec != std::errc() || read.ec != std::errc() || static_cast<float>(value) != picked) {
        return picked;  // not reached for finite floats; kept as a guard
    }
    return value;
}

Color pickedColor(float r, float g, float b) { return {pickedChannel(r), pickedChannel(g), pickedChannel(b)}; }

bool materialGlobMatch(std::string_view pattern, std::string_view name) {
    // Iterative wildcard matching with one backtrack point (the last `*`): O(|p| |n|).
    std::size_t p = 0, n = 0;
    std::size_t star = std::string_view::npos, resume = 0;
    while (n < name.size()) {
        if (p < pattern.size() && pattern[p] == '*') {
            star = p++;
            resume = n;
        } else if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == name[n])) {
            ++p;
            ++n;
        } else if (star != std::string_view::npos) {
            p = star + 1;
            n = ++resume;
        } else {
            return false;
        }
    }
    while (p < pattern.size() && pattern[p] == '*') {
        ++p;
    }
    return p == pattern.size();
}

const MaterialStyle* materialStyleFor(const Style& style, std::string_view name) {
    for (const MaterialStyle& m : style.materials) {
        if (materialGlobMatch(m.pattern, name)) {
            return &m;
        }
    }
    return nullptr;
}

// direction = (sin az cos el, sin el, cos az cos el), SPEC §3. Unit length by construction.
Vec3d directionFromAngles(double azimuthDeg, double elevationDeg) {
    const SinCos az = sinCosDegrees(azimuthDeg);
    const SinCos el = sinCosDegrees(elevationDeg);
    return {az.sin * el.cos, el.sin, az.cos * el.cos};
}

}  // namespace primshade
