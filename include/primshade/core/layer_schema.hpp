// One description of a layer: a row per numeric layer parameter (SPEC §2 and opacity) and
// a name table per enumeration of the style. Everything that lists parameters or names
// enumerators derives from here: the style reader and writer (style_io), frame resolution
// (frame.cpp), the editor's parameter list and combos, Python's parameter keys and the
// GLSL prelude of the GL shaders (src/gl/prelude.cpp). A new layer parameter is a Layer
// member, a row below, a LayerUniforms field and the model's use of it
// (docs/ARCHITECTURE.md, "Adding a layer parameter").
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <optional>
#include <span>
#include <string_view>

#include "primshade/core/param.hpp"
#include "primshade/core/style.hpp"

namespace primshade {

// The numeric layer parameters, in kLayerParams' order.
enum class LayerParamId : std::int32_t {
    Specularity,
    Extent,
    Cutoff,
    Falloff,
    Anisotropy,
    Enhancement,
    Transition,
    Opacity,
    Tint,
};
inline constexpr std::size_t kLayerParamCount = 9;

// What a per-pixel curve drives (CurveUniform::target, frame.hpp): a parameter, in
// LayerParamId's order, or the layer's keyed ramp.
enum class CurveTarget : std::int32_t {
    Specularity,
    Extent,
    Cutoff,
    Falloff,
    Anisotropy,
    Enhancement,
    Transition,
    Opacity,
    Tint,
    Ramp,  // the keys' y are unused; key k selects the layer's k-th key ramp
};

inline constexpr double kDegreesToRadians = std::numbers::pi / 180.0;

struct LayerParamInfo {
    LayerParamId id;
    const char* key;     // the style file's key ("cutoff")
    const char* symbol;  // the paper's symbol ("c"); "" for opacity
    const char* label;   // what the editor calls it
    const char* unit;    // the file unit: "°" or ""
    double min, max;     // the file's domain, inclusive (SPEC §2, §8); curve keys' y too
    double toUniform;    // file unit to LayerUniforms' (radians for angles)
    CurveTarget target;  // what a per-pixel curve of it drives
    Param Layer::*member;
    bool primitive;    // a SPEC §2 parameter (the file lists it after "light"); false: opacity, tint
    const char* help;  // a tooltip in an artist's words
};

inline constexpr std::array<LayerParamInfo, kLayerParamCount> kLayerParams{{
    {LayerParamId::Specularity, "specularity", "α", "specularity", "", 0, 1, 1, CurveTarget::Specularity,
     &Layer::specularity, true,
     "0: a matte light, centred on the surface normal (a diffuse look).\n"
     "1: a shiny highlight around the mirror direction, sliding as the view turns.\n"
     "Between: the centre moves from one to the other."},
    {LayerParamId::Extent, "extent", "τ", "extent", "°", -180, 180, kDegreesToRadians, CurveTarget::Extent,
     &Layer::extent, true,
     "Wraps the light around the object: positive values grow the lit area past the\n"
     "terminator, negative values shrink it toward the centre."},
    {LayerParamId::Cutoff, "cutoff", "c", "cut-off", "°", 0.01, 180, kDegreesToRadians, CurveTarget::Cutoff,
     &Layer::cutoff, true,
     "Where the primitive ends: beyond this angle from its centre it paints nothing.\n"
     "90° lights half a sphere; small values make a small spot."},
    {LayerParamId::Falloff, "falloff", "f", "fall-off", "°", 0, 180, kDegreesToRadians, CurveTarget::Falloff,
     &Layer::falloff, true,
     "Where the intensity drops to half. Close to the cut-off: a crisp comic edge.\n"
     "Small: a soft gradient that starts right at the centre."},
    {LayerParamId::Anisotropy, "anisotropy", "λ", "anisotropy", "", -0.999, 0.999, 1, CurveTarget::Anisotropy,
     &Layer::anisotropy, true,
     "Stretches the shape along the surface's tangents (positive) or across them\n"
     "(negative): brushed metal, hair, satin."},
    {LayerParamId::Enhancement, "enhancement", "μ", "enhancement", "°", -180, 180, kDegreesToRadians,
     CurveTarget::Enhancement, &Layer::enhancement, true,
     "Lets the shape of the surface move the edge: positive grows the primitive on\n"
     "bumps and shrinks it in hollows, so details read better. 0: curvature is ignored."},
    {LayerParamId::Transition, "transition", "χ", "transition", "", -1000, 1000, 1, CurveTarget::Transition,
     &Layer::transition, true,
     "How fast the curvature effect saturates: large values switch it fully on at\n"
     "gentle curvature; small values need strong curvature. See the shape info."},
    {LayerParamId::Opacity, "opacity", "", "opacity", "", 0, 1, 1, CurveTarget::Opacity, &Layer::opacity, false,
     "How much of this layer shows over the layers below it (0: none)."},
    {LayerParamId::Tint, "tint", "t", "tint", "", 0, 1, 1, CurveTarget::Tint, &Layer::tint, false,
     "How much the model's own colour (its texture, vertex colours, material colour)\n"
     "tints this layer's colour: 0 ignores it, 1 multiplies the colour by it."},
}};

static_assert(
    [] {
        for (std::size_t i = 0; i < kLayerParams.size(); ++i) {
            const LayerParamInfo& p = kLayerParams[i];
            if (static_cast<std::size_t>(p.id) != i || static_cast<std::size_t>(p.target) != i || !(p.min < p.max)) {
                return false;
            }
        }
        return true;
    }(),
    "kLayerParams is indexed by LayerParamId, and CurveTarget follows it");

constexpr const LayerParamInfo& layerParamInfo(LayerParamId id) { return kLayerParams[static_cast<std::size_t>(id)]; }

// The row of a file key, or nullptr.
constexpr const LayerParamInfo* findLayerParam(std::string_view key) {
    for (const LayerParamInfo& p : kLayerParams) {
        if (key == p.key) {
            return &p;
        }
    }
    return nullptr;
}

inline Param& layerParam(Layer& layer, LayerParamId id) { return layer.*(layerParamInfo(id).member); }
inline const Param& layerParam(const Layer& layer, LayerParamId id) { return layer.*(layerParamInfo(id).member); }

// ---------------------------------------------------------------------------------------
// Enumerations: the file's name and the editor's label of each enumerator, in the
// enumerators' order (enumNames<E>()[i].value == E(i)).

template <typename E>
struct EnumName {
    const char* name;  // in the style file ("light_facing")
    E value;
    const char* label;  // in the editor's combos ("light_facing (l·v)")
};

template <typename E>
struct EnumNameTable;  // specialised for each enumeration of the style below

template <>
struct EnumNameTable<BlendMode> {
    static constexpr std::array<EnumName<BlendMode>, 6> names{{{"over", BlendMode::Over, "over"},
                                                               {"add", BlendMode::Add, "add"},
                                                               {"multiply", BlendMode::Multiply, "multiply"},
                                                               {"screen", BlendMode::Screen, "screen"},
                                                               {"lighten", BlendMode::Lighten, "lighten"},
                                                               {"darken", BlendMode::Darken, "darken"}}};
};
template <>
struct EnumNameTable<Driver> {
    static constexpr std::array<EnumName<Driver>, 5> names{{{"time", Driver::Time, "time (s)"},
                                                            {"depth", Driver::Depth, "depth"},
                                                            {"facing", Driver::Facing, "facing (n·v)"},
                                                            {"light_facing", Driver::LightFacing, "light_facing (l·v)"},
                                                            {"distance", Driver::Distance, "distance"}}};
};
template <>
struct EnumNameTable<Interpolation> {
    static constexpr std::array<EnumName<Interpolation>, 3> names{{{"linear", Interpolation::Linear, "linear"},
                                                                   {"smooth", Interpolation::Smooth, "smooth"},
                                                                   {"constant", Interpolation::Constant, "constant"}}};
};
template <>
struct EnumNameTable<RampDomain> {
    static constexpr std::array<EnumName<RampDomain>, 2> names{
        {{"cutoff", RampDomain::Cutoff, "cut-off (centre to c)"}, {"full", RampDomain::Full, "full (centre to 180°)"}}};
};
template <>
struct EnumNameTable<LightSpace> {
    static constexpr std::array<EnumName<LightSpace>, 3> names{
        {{"view", LightSpace::View, "view (fixed to the camera)"},
         {"world", LightSpace::World, "world (fixed in the scene)"},
         {"object", LightSpace::Object, "object (turns with the model)"}}};
};
template <>
struct EnumNameTable<BlendSpace> {
    static constexpr std::array<EnumName<BlendSpace>, 2> names{
        {{"srgb", BlendSpace::Srgb, "sRGB (as picked)"}, {"linear", BlendSpace::Linear, "linear light"}}};
};
template <>
struct EnumNameTable<CurvatureSource> {
    static constexpr std::array<EnumName<CurvatureSource>, 2> names{
        {{"object", CurvatureSource::Object, "object (mesh)"}, {"screen", CurvatureSource::Screen, "screen (image)"}}};
};

template <typename E>
constexpr std::span<const EnumName<E>> enumNames() {
    return EnumNameTable<E>::names;
}

// The file's name of `value` ("over"); the first name for a value out of range.
template <typename E>
constexpr const char* enumName(E value) {
    const auto names = enumNames<E>();
    const auto i = static_cast<std::size_t>(value);
    return i < names.size() ? names[i].name : names.front().name;
}

// The editor's labels, in the enumerators' order (ImGui::Combo's items).
template <typename E>
constexpr auto enumLabels() {
    std::array<const char*, EnumNameTable<E>::names.size()> labels{};
    for (std::size_t i = 0; i < labels.size(); ++i) {
        labels[i] = EnumNameTable<E>::names[i].label;
    }
    return labels;
}

// The enumerator a file's name stands for, or nullopt.
template <typename E>
constexpr std::optional<E> enumFromName(std::string_view name) {
    for (const EnumName<E>& entry : enumNames<E>()) {
        if (name == entry.name) {
            return entry.value;
        }
    }
    return std::nullopt;
}

namespace detail {
template <typename E>
constexpr bool enumTableInOrder() {
    for (std::size_t i = 0; i < EnumNameTable<E>::names.size(); ++i) {
        if (static_cast<std::size_t>(EnumNameTable<E>::names[i].value) != i) {
            return false;
        }
    }
    return true;
}
static_assert(enumTableInOrder<BlendMode>() && enumTableInOrder<Driver>() && enumTableInOrder<Interpolation>() &&
              enumTableInOrder<RampDomain>() && enumTableInOrder<LightSpace>() && enumTableInOrder<BlendSpace>() &&
              enumTableInOrder<CurvatureSource>());
}  // namespace detail

}  // namespace primshade
