// The one check of a render's settings (include/primshade/render/validate.hpp).
#include "primshade/render/validate.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>

#include "primshade/core/limits.hpp"

namespace primshade::render {

namespace {

// A number as a user writes it: the shortest form that reads back the same (95, 0.5, 1e-07).
std::string number(double v) {
    char buf[32];
    const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    return ec == std::errc() ? std::string(buf, end) : std::to_string(v);
}

bool finite(const Vec3d& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

}  // namespace

void validate(const RenderSettings& s) {
    if (!std::isfinite(s.time)) {
        throw SettingError("time", "time must be a finite number of seconds");
    }
    const std::string size = std::to_string(s.width) + "x" + std::to_string(s.height);
    if (s.width < 1 || s.height < 1 || s.width > limits::kMaxImageSide || s.height > limits::kMaxImageSide ||
        static_cast<std::int64_t>(s.width) * s.height > limits::kMaxImagePixels) {
        throw SettingError("size", "size " + size + ": each side must be 1 to " +
                                       std::to_string(limits::kMaxImageSide) + " and the image at most " +
                                       std::to_string(limits::kMaxImagePixels) + " pixels");
    }
    int k = 1;
    try {
        k = supersamplingGrid(s.samples);
    } catch (const Error& e) {
        throw SettingError("samples", e.what());
    }
    if (static_cast<std::int64_t>(s.width) * k * s.height * k > limits::kMaxImagePixels) {
        throw SettingError("size", "size " + size + " with samples " + std::to_string(s.samples) +
                                       " exceeds the limit of " + std::to_string(limits::kMaxImagePixels) + " pixels");
    }
    if (s.coverageSamples != 1 && s.coverageSamples != 4 && s.coverageSamples != 8) {
        throw SettingError("coverage_samples", "coverage_samples " + std::to_string(s.coverageSamples) +
                                                   ": use 1 (hard edges), 4 or 8 coverage samples per pixel");
    }
    const OrbitParams& c = s.camera;
    if (!(c.fovYDeg >= kMinFovDeg && c.fovYDeg <= kMaxFovDeg)) {
        throw SettingError("fov", "fov " + number(c.fovYDeg) + ": the field of view must be " + number(kMinFovDeg) +
                                      " to " + number(kMaxFovDeg) + " degrees");
    }
    if (!std::isfinite(c.azimuthDeg)) {
        throw SettingError("camera", "camera: the azimuth must be a finite number of degrees");
    }
    if (!(c.elevationDeg >= -90 && c.elevationDeg <= 90)) {
        throw SettingError("camera", "camera: elevation " + number(c.elevationDeg) + " is outside [-90, 90]");
    }
    // A perspective camera may be inside the bounding sphere (a distance of 1 or less: a
    // close-up; the near plane follows, camera.hpp); an orthographic one shows the whole
    // sphere, so it looks from outside.
    if (c.distanceRadii && !(*c.distanceRadii > 0.0 && std::isfinite(*c.distanceRadii))) {
        throw SettingError("camera", "camera: distance " + number(*c.distanceRadii) +
                                         " must be more than 0 radii (1 is the bounding sphere's surface, less a "
                                         "close-up from inside it)");
    }
    if (c.distanceRadii && c.orthographic && !(*c.distanceRadii > 1.0)) {
        throw SettingError("camera", "camera: distance " + number(*c.distanceRadii) +
                                         ": an orthographic camera shows the whole scene from outside it (more than "
                                         "1 radius); for a close-up use a perspective camera at a distance of 1 or "
                                         "less, or a narrower field of view");
    }
    if (!std::isfinite(s.lightTurnDeg)) {
        throw SettingError("light_turn", "light_turn must be a finite number of degrees");
    }
    if (!finite(s.pan)) {
        throw SettingError("pan", "pan must be finite (world units)");
    }
    if (s.view && (!finite(s.view->eye) || !finite(s.view->forward) || !finite(s.view->up))) {
        throw SettingError("view", "view: the file's camera is not finite at this time");
    }
}

}  // namespace primshade::render
