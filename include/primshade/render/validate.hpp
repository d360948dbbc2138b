// The one check of a render's settings, shared by every front-end: `primshade render`
// (which reports a SettingError as misuse, exit 2, naming its option), Python's
// `render(...)` and the editor's Export. The same settings are accepted everywhere.
#pragma once

#include <string>
#include <utility>

#include "primshade/core/error.hpp"
#include "primshade/render/render.hpp"

namespace primshade::render {

// --fov / fov=: narrower is a telescope without depth precision to match, wider is no
// longer a perspective anyone means (180 is degenerate).
inline constexpr double kMinFovDeg = 1;
inline constexpr double kMaxFovDeg = 170;

// A setting outside its domain. what() starts with the setting's name as Python spells it
// ("fov 175: the field of view must be 1 to 170 degrees"); setting() is that name
// ("size", "fov", "camera", "samples", "coverage_samples", "time", "light_turn", "pan").
class SettingError : public Error {
public:
    SettingError(std::string setting, const std::string& message) : Error(message), setting_(std::move(setting)) {}
    const std::string& setting() const noexcept { return setting_; }

private:
    std::string setting_;
};

// Throws SettingError for the first setting outside its domain: the image size (each side
// 1 to limits::kMaxImageSide, at most limits::kMaxImagePixels pixels, also with the
// supersampling grid), the field of view (kMinFovDeg to kMaxFovDeg), the orbit camera
// (finite azimuth, elevation in [-90, 90], distance more than 0 radii: 1 or less is a
// perspective close-up inside the bounding sphere; orthographic: more than 1), samples (1, 4, 9,
// 16), coverage samples (1, 4, 8), a finite time, light turn and pan, a finite file camera
// (settings.view).
void validate(const RenderSettings& settings);

}  // namespace primshade::render
