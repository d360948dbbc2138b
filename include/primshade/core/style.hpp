// The style: a stack of shading primitives composited like painting layers (SPEC §2–§4,
// §8). Plain value types: copy, compare, serialise (style_io.hpp), test.
//
// Units are the style file's: angles in degrees, colours sRGB-encoded in [0, 1].
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "primshade/core/math.hpp"
#include "primshade/core/param.hpp"

namespace primshade {

// An sRGB-encoded colour, components in [0, 1] (as picked in a painting program).
struct Color {
    double r = 0, g = 0, b = 0;
    bool operator==(const Color&) const = default;
};

inline constexpr Color kWhite{1, 1, 1};
inline constexpr Color kBlack{0, 0, 0};

// A channel picked in single precision (a colour picker's float, ImGui's): exactly k / 255
// where the float is the float of k / 255 (so a colour picked as 8-bit stays "#rrggbb" in
// the file), else the shortest decimal that reads back as the same float (so the file
// holds 0.6039216, not 0.6039215922355652). The float of the result is `picked`, so the
// picture is the same either way; non-finite values pass through.
double pickedChannel(float picked);
Color pickedColor(float r, float g, float b);  // pickedChannel of each

struct RampStop {
    double pos = 0;  // [0, 1], non-decreasing along the ramp
    Color color = kWhite;
    double alpha = 1;  // [0, 1]
    bool operator==(const RampStop&) const = default;
};

enum class RampDomain {
    Cutoff,  // x = u / c: the ramp spans the primitive from centre to cut-off
    Full,    // x = u / π
};

// K(p): the colour profile of SPEC §2. p = clamp(offset + slope * x, 0, 1).
struct Ramp {
    std::vector<RampStop> stops{RampStop{}};  // at least one
    Interpolation interpolation = Interpolation::Linear;
    RampDomain domain = RampDomain::Cutoff;
    double offset = 0;
    double slope = 1;
    bool operator==(const Ramp&) const = default;
};

struct RampKey {
    double x = 0;
    Ramp ramp;
    bool operator==(const RampKey&) const = default;
};

// A ramp keyed on a driver (SPEC §6): every key ramp has the same stop count; pos, colour
// and alpha interpolate stop by stop; the ramp's interpolation, domain, offset and slope
// come from the first key. `interpolation` here is between keys (as for a Curve).
struct RampCurve {
    Driver driver = Driver::Time;
    std::vector<RampKey> keys;
    Interpolation interpolation = Interpolation::Linear;
    bool operator==(const RampCurve&) const = default;
};

using RampParam = std::variant<Ramp, RampCurve>;

enum class LightSpace {
    View,    // fixed to the camera (the prototype's "fixed light")
    World,   // stays put while the camera orbits
    Object,  // turns with the model
};

// azimuth turns about +Y from +Z toward +X; elevation rises from the XZ plane toward +Y.
struct AzimuthElevation {
    Param azimuth{0};    // degrees
    Param elevation{0};  // degrees, [-90, 90]
    bool operator==(const AzimuthElevation&) const = default;
};

// SPEC §3 anchor. The normal (and tangent) at the point are what the per-frame solve needs;
// the SPEC leaves their source open (docs/SPEC_NOTES.md #10): with `normal`, the anchor
// carries its own surface (snap writes it); without, `render` takes the closest mesh point's
// and `shade` the G-buffer pixel the point projects onto.
struct LightAnchor {
    Vec3d point{0, 0, 0};          // object space
    std::optional<Vec3d> normal;   // object space, finite, not 0
    std::optional<Vec3d> tangent;  // object space, finite (0: unknown); only with `normal`
    bool operator==(const LightAnchor&) const = default;
};

// SPEC §3b: the layer's light casts shadows. softness: the light's angular diameter seen
// from the surface, degrees, [0, 45] (0: a direction, hard shadows); strength: [0, 1], how far
// the shadow moves u toward π (u' = u + strength s (π - u), s the shadow amount).
struct LightShadows {
    double softness = 0;
    double strength = 1;
    bool operator==(const LightShadows&) const = default;
};

struct Light {
    // As written in the file: a direction (finite, not all 0; normalised where used, see
    // resolveLightDirection in frame.hpp) or angles.
    std::variant<Vec3d, AzimuthElevation> direction = Vec3d{0, 0, 1};
    LightSpace space = LightSpace::World;
    Color color = kWhite;
    std::optional<LightAnchor> anchor;
    std::optional<LightShadows> shadows;  // absent: no shadows (today's pixels exactly)
    bool operator==(const Light&) const = default;
};

enum class BlendMode { Over, Add, Multiply, Screen, Lighten, Darken };

struct Layer {
    std::string name;
    std::string description;  // free text (e.g. how sure `primshade fit` is of the layer); may be empty
    bool enabled = true;
    BlendMode blend = BlendMode::Over;
    Param opacity{1};  // [0, 1]
    Param tint{0};     // t, [0, 1] (SPEC §4c): K becomes K ((1 - t) + t a), a the albedo
    Light light;

    // The shading primitive (SPEC §2).
    Param specularity{0};  // α, [0, 1]
    Param extent{0};       // τ, degrees, [-180, 180]
    Param cutoff{90};      // c, degrees, [0.01, 180]
    Param falloff{60};     // f, degrees, [0, 180]
    Param anisotropy{0};   // λ, [-0.999, 0.999]
    Param enhancement{0};  // μ, degrees, [-180, 180]
    Param transition{1};   // χ, [-1000, 1000]

    RampParam ramp = Ramp{};
    bool operator==(const Layer&) const = default;
};

enum class BlendSpace {
    Srgb,    // colours blended as the sRGB-encoded values picked
    Linear,  // decoded to linear light, blended, encoded for display
};

enum class CurvatureSource { Object, Screen };

struct CurvatureSettings {
    CurvatureSource source = CurvatureSource::Object;
    double scale = 1;  // multiplies κ from either source
    bool operator==(const CurvatureSettings&) const = default;
};

struct Background {
    bool transparent = false;
    Color color = kWhite;  // ignored when transparent
    bool operator==(const Background&) const = default;
};

struct DepthRange {
    double near = 0;  // 0 <= near < far, scene units
    double far = 1;
    bool operator==(const DepthRange&) const = default;
};

inline constexpr int kStyleFormatVersion = 1;

struct MaterialStyle;

struct Style {
    std::string name;
    std::string description;  // one line for preset lists and galleries; may be empty
    Color base = kBlack;
    // SPEC §4c "base": "material": the composite starts from the albedo a, and `base` is
    // unused (the file holds "material" alone: a style read from a file has base black then,
    // so keep it black for an exact round trip).
    bool baseFromMaterial = false;
    Background background;
    BlendSpace blendSpace = BlendSpace::Srgb;
    CurvatureSettings curvature;
    std::optional<DepthRange> depthRange;
    std::vector<Layer> layers;  // first = bottom; at most limits::kMaxLayers
    // SPEC §4c per-material styles, in the file's order (the first whose glob matches a
    // material's name wins; unmatched materials use this style). At most
    // limits::kMaxMaterials; empty in a material's own style.
    std::vector<MaterialStyle> materials;
    bool operator==(const Style&) const = default;
};

// One entry of "materials": {"GLOB": STYLE_OR_PATH}.
struct MaterialStyle {
    std::string pattern;  // a glob over material names: `*` any run, `?` one character; case-sensitive
    std::string path;     // as written, relative to the style file's folder; empty: written inline
    // The material's style, read from `path` or inline. Its `materials` is empty; its
    // background and blend_space are not used (the top-level style's are).
    Style style;
    bool operator==(const MaterialStyle&) const = default;
};

// Whether `name` matches the glob `pattern` (`*` any run of characters, `?` one byte;
// every other byte itself, case-sensitive).
bool materialGlobMatch(std::string_view pattern, std::string_view name);

// The style of a material named `name`: the first entry of style.materials whose pattern
// matches, or nullptr (the top-level style).
const MaterialStyle* materialStyleFor(const Style& style, std::string_view name);

// The unit light direction of a light written as a direction, or as angles evaluated at
// the given azimuth and elevation (degrees).
Vec3d directionFromAngles(double azimuthDeg, double elevationDeg);

}  // namespace primshade
