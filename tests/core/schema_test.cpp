// Parser strictness at every level of the style schema, generated from the schema's own
// list of objects (style_io.hpp: SchemaObject, schemaKeys): every object gets an unknown
// key and every key of every object a value of the wrong type, and each must be an error
// naming its JSON path. A new object of the format is a new SchemaObject; this test then
// fails until the template below has an instance of it with every key.
// Kills, e.g., a reader that checks `curvature` or `ramp` only for being an object
// (`{"curvature": {"sorce": "screen"}}` validating as ok).
//
// Then the description of a layer (layer_schema.hpp) against what the reader, the writer
// and frame resolution do with it, and colours as the file writes them (presets, picked
// colours).
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "primshade/core/error.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/layer_schema.hpp"
#include "primshade/core/presets.hpp"
#include "primshade/core/style_io.hpp"

namespace primshade {
namespace {

using nlohmann::ordered_json;

// One style with an instance of every schema object and, across the instances, every key.
constexpr const char* kTemplate = R"({
  "primshade_style": 1, "name": "every key", "description": "a style with every key", "base": "#101010",
  "background": "#ffffff",
  "blend_space": "srgb", "curvature": {"source": "object", "scale": 1}, "depth_range": [0, 10],
  "layers": [
    {"name": "a", "description": "the first layer", "enabled": true, "blend": "over", "opacity": 1, "tint": 0,
     "light": {"direction": [0, 0, 1], "space": "world", "color": "#ffffff", "anchor": {"point": [0, 0, 0], "normal": [0, 1, 0], "tangent": [1, 0, 0]},
               "shadows": {"softness": 2, "strength": 0.8}},
     "specularity": 0, "extent": 0, "cutoff": 90, "falloff": 45, "anisotropy": 0, "enhancement": 0,
     "transition": 1,
     "ramp": {"stops": [{"pos": 0, "color": "#ffffff", "alpha": 1}], "interpolation": "linear",
              "domain": "cutoff", "offset": 0, "slope": 1}},
    {"light": {"azimuth": 10, "elevation": 20},
     "cutoff": {"driver": "time", "keys": [[0, 90], [1, 45]], "interpolation": "linear"},
     "ramp": {"driver": "time", "interpolation": "linear",
              "keys": [[0, {"stops": [{"pos": 0, "color": "#000000"}]}], [1, {"stops": [{"pos": 0, "color": "#ffffff"}]}]]}}
  ],
  "materials": {
    "Hair*": {"primshade_style": 1, "name": "hair", "description": "per material", "base": "material",
              "curvature": {"source": "object", "scale": 1}, "depth_range": [0, 10],
              "layers": [{"light": {"direction": [0, 1, 0]}, "tint": 1}]}
  }
})";

// Where each schema object occurs in the template (JSON pointers).
const std::map<SchemaObject, std::vector<std::string>>& instances() {
    static const std::map<SchemaObject, std::vector<std::string>> map{
        {SchemaObject::Style, {""}},
        {SchemaObject::Curvature, {"/curvature"}},
        {SchemaObject::Layer, {"/layers/0", "/layers/1"}},
        {SchemaObject::Light, {"/layers/0/light", "/layers/1/light"}},
        {SchemaObject::Anchor, {"/layers/0/light/anchor"}},
        {SchemaObject::Curve, {"/layers/1/cutoff"}},
        {SchemaObject::Ramp, {"/layers/0/ramp", "/layers/1/ramp/keys/0/1"}},
        {SchemaObject::KeyedRamp, {"/layers/1/ramp"}},
        {SchemaObject::Stop, {"/layers/0/ramp/stops/0", "/layers/1/ramp/keys/0/1/stops/0"}},
        {SchemaObject::MaterialStyle, {"/materials/Hair*"}},
        {SchemaObject::Shadows, {"/layers/0/light/shadows"}},
    };
    return map;
}

// "/layers/0/light" -> "layers[0].light" (the parser's message paths); "" -> "$".
std::string messagePath(const std::string& pointer) {
    if (pointer.empty()) {
        return "$";
    }
    std::string out;
    std::size_t i = 1;
    while (i <= pointer.size()) {
        const std::size_t next = std::min(pointer.find('/', i), pointer.size());
        const std::string token = pointer.substr(i, next - i);
        if (!token.empty() && token.find_first_not_of("0123456789") == std::string::npos) {
            out += "[" + token + "]";
        } else {
            out += (out.empty() ? "" : ".") + token;
        }
        i = next + 1;
    }
    return out;
}

std::string memberPath(const std::string& pointer, const std::string& key) {
    return pointer.empty() ? key : messagePath(pointer) + "." + key;
}

// The parser's messages for `doc`, or none when it parses.
std::vector<std::string> errorsOf(const ordered_json& doc) {
    try {
        (void)parseStyle(doc.dump());
    } catch (const StyleError& e) {
        return e.errors();
    }
    return {};
}

std::string joined(const std::vector<std::string>& lines) {
    std::string s;
    for (const auto& l : lines) {
        s += "\n  " + l;
    }
    return s.empty() ? " (none: parsed as valid)" : s;
}

bool anyStartsWith(const std::vector<std::string>& lines, const std::string& prefix, const std::string& contains) {
    for (const auto& l : lines) {
        if (l.starts_with(prefix) && l.find(contains) != std::string::npos) {
            return true;
        }
    }
    return false;
}

TEST(Schema, TemplateIsValidAndHasEveryObjectAndKey) {
    const ordered_json doc = ordered_json::parse(kTemplate);
    EXPECT_EQ(joined(errorsOf(doc)), joined({}));
    for (std::size_t o = 0; o < kSchemaObjectCount; ++o) {
        const auto object = static_cast<SchemaObject>(o);
        const std::string name(schemaObjectName(object));
        const auto it = instances().find(object);
        ASSERT_NE(it, instances().end()) << "schema object \"" << name << "\" has no instance in the template";
        std::set<std::string> seen;
        for (const std::string& pointer : it->second) {
            const ordered_json& value = doc.at(ordered_json::json_pointer(pointer));
            ASSERT_TRUE(value.is_object()) << pointer;
            for (const auto& item : value.items()) {
                seen.insert(item.key());
            }
        }
        for (const std::string_view key : schemaKeys(object)) {
            EXPECT_TRUE(seen.contains(std::string(key)))
                << "key \"" << key << "\" of \"" << name << "\" occurs in no instance of the template";
        }
        for (const std::string& key : seen) {
            const auto keys = schemaKeys(object);
            EXPECT_NE(std::find(keys.begin(), keys.end(), key), keys.end())
                << "the template's \"" << name << "\" has key \"" << key << "\" that the schema does not list";
        }
    }
}

TEST(Schema, EveryObjectRejectsAnUnknownKey) {
    const ordered_json base = ordered_json::parse(kTemplate);
    int cases = 0;
    for (std::size_t o = 0; o < kSchemaObjectCount; ++o) {
        const auto object = static_cast<SchemaObject>(o);
        for (const std::string& pointer : instances().at(object)) {
            ordered_json doc = base;
            doc.at(ordered_json::json_pointer(pointer))["zz_unknown"] = 1;
            const auto errors = errorsOf(doc);
            EXPECT_TRUE(anyStartsWith(errors, messagePath(pointer) + ": unknown key \"zz_unknown\"", ""))
                << schemaObjectName(object) << " at " << messagePath(pointer) << ":" << joined(errors);
            ++cases;
        }
    }
    EXPECT_GE(cases, static_cast<int>(kSchemaObjectCount));
}

TEST(Schema, EveryKeyOfEveryObjectRejectsAWrongType) {
    const ordered_json base = ordered_json::parse(kTemplate);
    int cases = 0;
    for (std::size_t o = 0; o < kSchemaObjectCount; ++o) {
        const auto object = static_cast<SchemaObject>(o);
        for (const std::string& pointer : instances().at(object)) {
            for (const std::string_view keyView : schemaKeys(object)) {
                const std::string key(keyView);
                ordered_json doc = base;
                ordered_json& value = doc.at(ordered_json::json_pointer(pointer));
                if (!value.contains(key)) {
                    continue;
                }
                // A boolean is no key's type but "enabled"'s, which gets a string.
                const bool isBool = value[key].is_boolean();
                value[key] = isBool ? ordered_json("yes") : ordered_json(true);
                const auto errors = errorsOf(doc);
                const std::string path = memberPath(pointer, key);
                EXPECT_TRUE(anyStartsWith(errors, path + ": ", isBool ? "got a string" : "got a boolean"))
                    << schemaObjectName(object) << " key " << path << ":" << joined(errors);
                ++cases;
            }
        }
    }
    EXPECT_GE(cases, 40);
}

// ---------------------------------------------------------------------------------------
// The description of a layer (layer_schema.hpp)

std::string num(double x) {
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
    return std::string(buffer, result.ptr);
}

// A style with one layer whose `key` is `value` (JSON text).
std::string layerWith(const std::string& key, const std::string& value) {
    return R"({"primshade_style": 1, "layers": [{"light": {"direction": [0, 0, 1]}, ")" + key + "\": " + value + "}]}";
}

TEST(LayerSchema, LayerKeysAreTheRowsInTheFilesOrder) {
    const std::vector<std::string> expected{"name",    "description", "enabled",     "blend",      "opacity",
                                            "tint",    "light",       "specularity", "extent",     "cutoff",
                                            "falloff", "anisotropy",  "enhancement", "transition", "ramp"};
    const auto keys = schemaKeys(SchemaObject::Layer);
    EXPECT_EQ(std::vector<std::string>(keys.begin(), keys.end()), expected);
    Layer layer;
    for (const LayerParamInfo& p : kLayerParams) {
        EXPECT_EQ(findLayerParam(p.key), &p);
        EXPECT_EQ(&layerParam(layer, p.id), &(layer.*p.member)) << p.key;
        EXPECT_GT(std::string(p.help).size(), 20u) << p.key;
        EXPECT_EQ(std::string(p.unit).empty(), p.toUniform == 1) << p.key << ": degrees convert to radians";
    }
    EXPECT_EQ(findLayerParam("ramp"), nullptr);
}

// Every row's domain is what the reader accepts, as a number and as a curve key's y, and
// one step beyond either end is an error naming the path and the row's range.
TEST(LayerSchema, EveryRowsDomainIsWhatTheReaderEnforces) {
    for (const LayerParamInfo& p : kLayerParams) {
        const std::string key = p.key;
        std::string range = "[";
        range += num(p.min) + ", " + num(p.max) + "]";
        for (const double x : {p.min, p.max}) {
            EXPECT_EQ(joined(errorsOf(ordered_json::parse(layerWith(key, num(x))))), joined({})) << key << " = " << x;
            const std::string curve = R"({"driver": "facing", "keys": [[0, )" + num(x) + "]]}";
            EXPECT_EQ(joined(errorsOf(ordered_json::parse(layerWith(key, curve)))), joined({})) << key;
        }
        for (const double x : {std::nextafter(p.min, -1e9), std::nextafter(p.max, 1e9)}) {
            const auto errors = errorsOf(ordered_json::parse(layerWith(key, num(x))));
            ASSERT_EQ(errors.size(), 1u) << key << " = " << num(x) << joined(errors);
            EXPECT_EQ(errors[0], "layers[0]." + key + ": " + num(x) + " is outside " + range);
            const std::string curve = R"({"driver": "time", "keys": [[0, 0.5], [1, )" + num(x) + "]]}";
            const auto curveErrors = errorsOf(ordered_json::parse(layerWith(key, curve)));
            ASSERT_FALSE(curveErrors.empty()) << key;
            EXPECT_EQ(curveErrors.back(), "layers[0]." + key + ".keys[1][1]: " + num(x) + " is outside " + range);
        }
    }
}

// Every row's key is written and read back, as a number and as a curve.
TEST(LayerSchema, EveryKeyRoundTrips) {
    for (const LayerParamInfo& p : kLayerParams) {
        Style style;
        style.layers.resize(2);
        const double value = p.min + 0.375 * (p.max - p.min);
        style.layers[0].*p.member = value;
        style.layers[1].*p.member = Curve{Driver::Depth, {{0, p.min}, {1, p.max}}, Interpolation::Smooth};
        style.depthRange = DepthRange{0, 1};
        const std::string text = serializeStyle(style);
        std::string member = "\"";
        member += p.key;
        member += "\": ";
        member += num(value);
        EXPECT_NE(text.find(member), std::string::npos) << text;
        const Style back = parseStyle(text);
        EXPECT_TRUE(back == style) << p.key << "\n" << text;
        EXPECT_EQ(back.layers[0].*p.member, Param(value)) << p.key;
    }
}

// Frame resolution takes every row's value in the uniforms' unit and gives a per-pixel
// curve of it the row's target.
TEST(LayerSchema, FrameResolvesEveryRowInTheUniformsUnit) {
    for (const LayerParamInfo& p : kLayerParams) {
        Style style;
        style.layers.resize(1);
        style.layers[0].*p.member = Curve{Driver::Facing, {{0, p.min}, {1, p.max}}, Interpolation::Linear};
        const FrameUniforms frame = resolveFrame(style, FrameContext{});
        ASSERT_EQ(frame.curves.size(), 1u) << p.key;
        EXPECT_EQ(static_cast<CurveTarget>(frame.curves[0].target), p.target) << p.key;
        ASSERT_EQ(frame.curves[0].keyCount, 2) << p.key;
        EXPECT_EQ(frame.keys[1].y, static_cast<float>(p.max * p.toUniform)) << p.key;
    }
}

template <typename E>
void expectNamesRoundTrip() {
    for (const EnumName<E>& e : enumNames<E>()) {
        EXPECT_EQ(enumFromName<E>(e.name), e.value) << e.name;
        EXPECT_STREQ(enumName(e.value), e.name);
        EXPECT_FALSE(std::string(e.label).empty()) << e.name;
    }
    EXPECT_EQ(enumFromName<E>("no such name"), std::nullopt);
    EXPECT_EQ(enumLabels<E>().size(), enumNames<E>().size());
}

// Every enumerator is written by its table's name and read back.
TEST(LayerSchema, EveryEnumeratorRoundTripsByItsName) {
    expectNamesRoundTrip<BlendMode>();
    expectNamesRoundTrip<Driver>();
    expectNamesRoundTrip<Interpolation>();
    expectNamesRoundTrip<RampDomain>();
    expectNamesRoundTrip<LightSpace>();
    expectNamesRoundTrip<BlendSpace>();
    expectNamesRoundTrip<CurvatureSource>();
    for (const EnumName<BlendMode>& blend : enumNames<BlendMode>()) {
        for (const EnumName<LightSpace>& space : enumNames<LightSpace>()) {
            Style style;
            style.layers.resize(1);
            style.layers[0].blend = blend.value;
            style.layers[0].light.space = space.value;
            const std::string text = serializeStyle(style);
            EXPECT_NE(text.find(std::string("\"blend\": \"") + blend.name + "\""), std::string::npos) << text;
            EXPECT_NE(text.find(std::string("\"space\": \"") + space.name + "\""), std::string::npos) << text;
            EXPECT_TRUE(parseStyle(text) == style) << text;
        }
    }
    for (const EnumName<Interpolation>& interp : enumNames<Interpolation>()) {
        for (const EnumName<RampDomain>& domain : enumNames<RampDomain>()) {
            Style style;
            style.blendSpace = BlendSpace::Linear;
            style.curvature.source = CurvatureSource::Screen;
            style.layers.resize(1);
            Ramp ramp;
            ramp.interpolation = interp.value;
            ramp.domain = domain.value;
            style.layers[0].ramp = ramp;
            style.layers[0].cutoff = Curve{Driver::LightFacing, {{0, 10}}, interp.value};
            EXPECT_TRUE(parseStyle(serializeStyle(style)) == style) << serializeStyle(style);
        }
    }
}

// ---------------------------------------------------------------------------------------
// Colours as the file writes them

// Every colour of `value` (the keys "color", "base" and "background") with its JSON path.
void collectColours(const nlohmann::json& value, const std::string& path,
                    std::vector<std::pair<std::string, nlohmann::json>>& out) {
    if (value.is_object()) {
        for (const auto& item : value.items()) {
            const std::string at = path + "/" + item.key();
            if (item.key() == "color" || item.key() == "base" || item.key() == "background") {
                out.emplace_back(at, item.value());
            } else {
                collectColours(item.value(), at, out);
            }
        }
    } else if (value.is_array()) {
        for (std::size_t i = 0; i < value.size(); ++i) {
            collectColours(value[i], path + "/" + std::to_string(i), out);
        }
    }
}

bool isHexColour(const nlohmann::json& v) {
    if (!v.is_string()) {
        return false;
    }
    const std::string s = v.get<std::string>();
    return s.size() == 7 && s[0] == '#' && s.find_first_not_of("0123456789abcdef", 1) == std::string::npos;
}

// Every preset in styles/ serialises back to the same values, every colour as "#rrggbb",
// and a second save is the first byte for byte (a saved file diffs cleanly against it).
TEST(StyleColours, EveryPresetSerialisesBackAsHex) {
    const auto names = presetStyleNames();
    ASSERT_GE(names.size(), 15u);
    for (const std::string& name : names) {
        const Style style = parseStyle(*presetStyleJson(name), name);
        const std::string text = serializeStyle(style);
        EXPECT_TRUE(parseStyle(text) == style) << name;
        EXPECT_EQ(serializeStyle(parseStyle(text)), text) << name;
        std::vector<std::pair<std::string, nlohmann::json>> colours;
        collectColours(nlohmann::json::parse(text), "", colours);
        EXPECT_GE(colours.size(), 3u) << name;
        for (const auto& [path, colour] : colours) {
            EXPECT_TRUE(isHexColour(colour) || colour == "transparent") << name << path << ": " << colour.dump();
        }
        // The preset's own colours are written as it writes them (same hex digits).
        std::vector<std::pair<std::string, nlohmann::json>> original;
        collectColours(nlohmann::json::parse(*presetStyleJson(name)), "", original);
        for (const auto& [path, colour] : original) {
            const nlohmann::json written = nlohmann::json::parse(text).at(nlohmann::json::json_pointer(path));
            if (colour.is_string()) {
                std::string lower = colour.get<std::string>();
                for (char& c : lower) {
                    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
                }
                EXPECT_EQ(written, lower) << name << path;
            }
        }
    }
}

std::vector<Color*> coloursOf(Style& style) {
    std::vector<Color*> out{&style.base, &style.background.color};
    const auto ramp = [&](Ramp& r) {
        for (RampStop& s : r.stops) {
            out.push_back(&s.color);
        }
    };
    for (Layer& layer : style.layers) {
        out.push_back(&layer.light.color);
        if (auto* plain = std::get_if<Ramp>(&layer.ramp)) {
            ramp(*plain);
        } else {
            for (RampKey& key : std::get<RampCurve>(layer.ramp).keys) {
                ramp(key.ramp);
            }
        }
    }
    return out;
}

// A colour that goes through a single-precision picker (the editor's) unchanged comes back
// as the same 8-bit colour, so the saved preset still writes "#rrggbb" and diffs cleanly.
// Kills an editor that stores the picker's floats as they are: 0x5e / 255 becomes
// 0.3686274588108063 and the file gets [0.3686274588108063, ...].
TEST(StyleColours, PickedEightBitColoursStayHex) {
    for (const std::string& name : presetStyleNames()) {
        Style style = parseStyle(*presetStyleJson(name), name);
        const Style opened = style;
        for (Color* c : coloursOf(style)) {
            *c = pickedColor(static_cast<float>(c->r), static_cast<float>(c->g), static_cast<float>(c->b));
        }
        EXPECT_TRUE(style == opened) << name;
        EXPECT_EQ(serializeStyle(style), serializeStyle(opened)) << name;
    }
    for (int k = 0; k <= 255; ++k) {
        EXPECT_EQ(pickedChannel(static_cast<float>(k / 255.0)), k / 255.0) << k;
    }
    // Stored as the float it was picked as, the colour is no longer 8-bit exact.
    Style raw;
    raw.base = Color{static_cast<float>(0x5e / 255.0), 0, 0};
    EXPECT_NE(serializeStyle(raw).find(R"("base": [0.3686274588108063, 0, 0])"), std::string::npos)
        << serializeStyle(raw);
    raw.base = pickedColor(static_cast<float>(0x5e / 255.0), 0, 0);
    EXPECT_NE(serializeStyle(raw).find(R"("base": "#5e0000")"), std::string::npos) << serializeStyle(raw);
}

// A colour picked off the 8-bit grid is written with the float's shortest digits (not
// 0.12300000339746475), and is the picked float where it is used.
TEST(StyleColours, PickedOtherColoursAreShortDecimals) {
    Style style;
    style.base = pickedColor(0.123f, 0.1f, 1.0f);
    EXPECT_EQ(static_cast<float>(style.base.r), 0.123f);
    EXPECT_EQ(style.base.r, 0.123);
    EXPECT_EQ(style.base.g, 0.1);
    EXPECT_EQ(style.base.b, 1.0);
    const std::string text = serializeStyle(style);
    EXPECT_NE(text.find(R"("base": [0.123, 0.1, 1])"), std::string::npos) << text;
    EXPECT_TRUE(parseStyle(text) == style);
    EXPECT_EQ(pickedChannel(0.43f), 0.43);  // an alpha
    EXPECT_EQ(pickedChannel(-0.0f), 0.0);
    EXPECT_TRUE(std::isnan(pickedChannel(std::numeric_limits<float>::quiet_NaN())));
}

}  // namespace
}  // namespace primshade
