// Style files (SPEC §8): the objects of the schema and the keys each accepts (style_io.hpp:
// SchemaObject, schemaKeys), in the order the writer uses. The reader checks every object
// against these; tests/core/schema_test.cpp walks them all.
#include <array>
#include <cstddef>
#include <span>
#include <string_view>

#include "primshade/core/layer_schema.hpp"
#include "primshade/core/style_io.hpp"

namespace primshade {

namespace {

// Known keys, in the order the writer uses (SPEC §8).
constexpr std::array<std::string_view, 10> kStyleKeys{"primshade_style", "name",        "description", "base",
                                                      "background",      "blend_space", "curvature",   "depth_range",
                                                      "layers",          "materials"};
// An inline material style (SPEC §4c): the style's keys but background, blend_space (the
// top level's) and materials (no nesting); primshade_style is optional there.
constexpr std::array<std::string_view, 7> kMaterialStyleKeys{"primshade_style", "name",        "description", "base",
                                                             "curvature",       "depth_range", "layers"};
// A layer's: name, description, enabled, blend, opacity (kLayerParams' rows that are no SPEC §2
// primitive), light, the SPEC §2 parameters, ramp.
constexpr std::array<std::string_view, 6 + kLayerParamCount> kLayerKeys = [] {
    std::array<std::string_view, 6 + kLayerParamCount> keys{};
    std::size_t n = 0;
    for (const char* key : {"name", "description", "enabled", "blend"}) {
        keys[n++] = key;
    }
    for (const LayerParamInfo& p : kLayerParams) {
        if (!p.primitive) {
            keys[n++] = p.key;
        }
    }
    keys[n++] = "light";
    for (const LayerParamInfo& p : kLayerParams) {
        if (p.primitive) {
            keys[n++] = p.key;
        }
    }
    keys[n++] = "ramp";
    return keys;
}();
constexpr std::array<std::string_view, 7> kLightKeys{"direction", "azimuth", "elevation", "space",
                                                     "color",     "anchor",  "shadows"};
constexpr std::array<std::string_view, 2> kShadowsKeys{"softness", "strength"};
constexpr std::array<std::string_view, 3> kAnchorKeys{"point", "normal", "tangent"};
constexpr std::array<std::string_view, 2> kCurvatureKeys{"source", "scale"};
constexpr std::array<std::string_view, 3> kCurveKeys{"driver", "keys", "interpolation"};
constexpr std::array<std::string_view, 5> kRampKeys{"stops", "interpolation", "domain", "offset", "slope"};
constexpr std::array<std::string_view, 3> kStopKeys{"pos", "color", "alpha"};

struct SchemaEntry {
    SchemaObject object;
    std::string_view name;
    std::span<const std::string_view> keys;
};
// Indexed by SchemaObject.
constexpr std::array<SchemaEntry, kSchemaObjectCount> kSchema{{
    {SchemaObject::Style, "style", kStyleKeys},
    {SchemaObject::Curvature, "curvature", kCurvatureKeys},
    {SchemaObject::Layer, "layer", kLayerKeys},
    {SchemaObject::Light, "light", kLightKeys},
    {SchemaObject::Anchor, "anchor", kAnchorKeys},
    {SchemaObject::Curve, "curve", kCurveKeys},
    {SchemaObject::Ramp, "ramp", kRampKeys},
    {SchemaObject::KeyedRamp, "keyed ramp", kCurveKeys},
    {SchemaObject::Stop, "stop", kStopKeys},
    {SchemaObject::MaterialStyle, "material style", kMaterialStyleKeys},
    {SchemaObject::Shadows, "shadows", kShadowsKeys},
}};
static_assert([] {
    for (std::size_t i = 0; i < kSchema.size(); ++i) {
        if (static_cast<std::size_t>(kSchema[i].object) != i) {
            return false;
        }
    }
    return true;
}());

}  // namespace

std::string_view schemaObjectName(SchemaObject object) { return kSchema.at(static_cast<std::size_t>(object)).name; }

std::span<const std::string_view> schemaKeys(SchemaObject object) {
    return kSchema.at(static_cast<std::size_t>(object)).keys;
}

}  // namespace primshade
