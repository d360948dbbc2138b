// Style files (SPEC §8, docs/STYLE_FORMAT.md): every key read, with its default and as
// written (one test per field).
#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/core/limits.hpp"
#include "primshade/core/style.hpp"
#include "primshade/core/style_io.hpp"
#include "style_test_util.hpp"

namespace primshade {
namespace {

using namespace style_test;

// ---------------------------------------------------------------------------------------
// Minimal and default values

TEST(StyleParse, MinimalStyleGetsEveryDefault) {
    const Style style = parseStyle(R"({"primshade_style": 1, "layers": []})");
    EXPECT_EQ(style, Style{});
    EXPECT_EQ(style.name, "");
    EXPECT_EQ(style.base, kBlack);
    EXPECT_FALSE(style.background.transparent);
    EXPECT_EQ(style.background.color, kWhite);
    EXPECT_EQ(style.blendSpace, BlendSpace::Srgb);
    EXPECT_EQ(style.curvature.source, CurvatureSource::Object);
    EXPECT_EQ(style.curvature.scale, 1);
    EXPECT_FALSE(style.depthRange.has_value());
    EXPECT_TRUE(style.layers.empty());
}

TEST(StyleParse, MinimalLayerGetsEveryDefault) {
    const Layer layer = parseLayer("");
    Layer expected;
    expected.light.direction = Vec3d{0, 0, 1};
    EXPECT_EQ(layer, expected);
    EXPECT_EQ(layer.name, "");
    EXPECT_TRUE(layer.enabled);
    EXPECT_EQ(layer.blend, BlendMode::Over);
    EXPECT_EQ(layer.opacity, Param(1));
    EXPECT_EQ(layer.specularity, Param(0));
    EXPECT_EQ(layer.extent, Param(0));
    EXPECT_EQ(layer.cutoff, Param(90));
    EXPECT_EQ(layer.falloff, Param(60));
    EXPECT_EQ(layer.anisotropy, Param(0));
    EXPECT_EQ(layer.enhancement, Param(0));
    EXPECT_EQ(layer.transition, Param(1));
    EXPECT_EQ(layer.light.space, LightSpace::World);
    EXPECT_EQ(layer.light.color, kWhite);
    EXPECT_FALSE(layer.light.anchor.has_value());
    const Ramp* ramp = std::get_if<Ramp>(&layer.ramp);
    ASSERT_NE(ramp, nullptr);
    ASSERT_EQ(ramp->stops.size(), 1u);
    EXPECT_EQ(ramp->stops[0], (RampStop{0, kWhite, 1}));
    EXPECT_EQ(ramp->interpolation, Interpolation::Linear);
    EXPECT_EQ(ramp->domain, RampDomain::Cutoff);
    EXPECT_EQ(ramp->offset, 0);
    EXPECT_EQ(ramp->slope, 1);
}

TEST(StyleParse, SpecExample) {
    const Style style = parseStyle(R"json(
{ "primshade_style": 1, "name": "comic key", "base": "#6b5b95", "background": "#ffffff",
  "layers": [
    { "name": "key", "blend": "over",
      "light": {"direction": [0.4, 0.6, 0.7], "space": "view"},
      "cutoff": 90, "falloff": 90,
      "ramp": {"stops": [{"pos": 0, "color": "#ffe6b3"}], "interpolation": "constant"} } ] }
)json");
    EXPECT_EQ(style.name, "comic key");
    EXPECT_EQ(style.base, (Color{0x6b / 255.0, 0x5b / 255.0, 0x95 / 255.0}));
    ASSERT_EQ(style.layers.size(), 1u);
    const Layer& layer = style.layers[0];
    EXPECT_EQ(layer.name, "key");
    EXPECT_EQ(std::get<Vec3d>(layer.light.direction), (Vec3d{0.4, 0.6, 0.7}));  // kept as written
    EXPECT_EQ(layer.light.space, LightSpace::View);
    EXPECT_EQ(layer.falloff, Param(90));
    const Ramp& ramp = std::get<Ramp>(layer.ramp);
    EXPECT_EQ(ramp.interpolation, Interpolation::Constant);
    EXPECT_EQ(ramp.stops[0].color, (Color{1, 0xe6 / 255.0, 0xb3 / 255.0}));
    expectRoundTrip(style);
}

// ---------------------------------------------------------------------------------------
// One test per field: parse a non-default value, check it, round-trip it.

TEST(StyleField, Name) {
    const Style style = parseStyle(topStyle(R"("name": "Ink \"wash\" \u00e9\u6f22 \n")"));
    EXPECT_EQ(style.name, "Ink \"wash\" \xc3\xa9\xe6\xbc\xa2 \n");
    expectRoundTrip(style);
}

TEST(StyleField, Description) {
    const Style none = parseStyle(topStyle(R"("name": "plain")"));
    EXPECT_EQ(none.description, "");
    EXPECT_EQ(serializeStyle(none).find("description"), std::string::npos);  // empty: not written
    const Style style = parseStyle(topStyle(R"("name": "ink", "description": "Flat inks, a hard \"key\" \u00e9")"));
    EXPECT_EQ(style.description, "Flat inks, a hard \"key\" \xc3\xa9");
    const std::string text = serializeStyle(style);
    const std::size_t name = text.find("\"name\"");
    const std::size_t description = text.find("\"description\"");
    const std::size_t base = text.find("\"base\"");
    EXPECT_LT(name, description);  // written between name and base
    EXPECT_LT(description, base);
    expectRoundTrip(style);
    EXPECT_STYLE_ERROR(topStyle(R"("description": 3)"), "description");
    EXPECT_STYLE_ERROR(topStyle("\"description\": \"" + std::string(limits::kMaxNameLength + 1, 'd') + "\""),
                       "description: the description is 4097 bytes long, more than the limit of 4096");
    EXPECT_STYLE_ERROR(topStyle(R"("descripton": "typo")"), "did you mean \"description\"");
}

TEST(StyleField, Base) {
    EXPECT_EQ(parseStyle(topStyle(R"("base": "#FF8000")")).base, (Color{1, 128 / 255.0, 0}));
    EXPECT_EQ(parseStyle(topStyle(R"("base": "#ff8000")")).base, (Color{1, 128 / 255.0, 0}));
    EXPECT_EQ(parseStyle(topStyle(R"("base": [0.25, 0.5, 1])")).base, (Color{0.25, 0.5, 1}));
    EXPECT_EQ(parseStyle(topStyle(R"("base": [0, 1e-300, 1])")).base, (Color{0, 1e-300, 1}));
    expectRoundTrip(parseStyle(topStyle(R"("base": [0.1, 0.2, 0.3])")));
}

TEST(StyleField, Background) {
    const Style transparent = parseStyle(topStyle(R"("background": "transparent")"));
    EXPECT_TRUE(transparent.background.transparent);
    expectRoundTrip(transparent);
    const Style grey = parseStyle(topStyle(R"("background": "#808080")"));
    EXPECT_FALSE(grey.background.transparent);
    EXPECT_EQ(grey.background.color, (Color{128 / 255.0, 128 / 255.0, 128 / 255.0}));
    expectRoundTrip(grey);
    EXPECT_EQ(parseStyle(topStyle(R"("background": [0.5, 0.5, 0.5])")).background.color, (Color{0.5, 0.5, 0.5}));
}

TEST(StyleField, BlendSpace) {
    EXPECT_EQ(parseStyle(topStyle(R"("blend_space": "linear")")).blendSpace, BlendSpace::Linear);
    EXPECT_EQ(parseStyle(topStyle(R"("blend_space": "srgb")")).blendSpace, BlendSpace::Srgb);
    expectRoundTrip(parseStyle(topStyle(R"("blend_space": "linear")")));
}

TEST(StyleField, Curvature) {
    const Style style = parseStyle(topStyle(R"("curvature": {"source": "screen", "scale": -2.5})"));
    EXPECT_EQ(style.curvature.source, CurvatureSource::Screen);
    EXPECT_EQ(style.curvature.scale, -2.5);
    expectRoundTrip(style);
    EXPECT_EQ(parseStyle(topStyle(R"("curvature": {})")).curvature, CurvatureSettings{});
}

TEST(StyleField, DepthRange) {
    const Style style = parseStyle(topStyle(R"("depth_range": [0, 12.5])"));
    ASSERT_TRUE(style.depthRange.has_value());
    EXPECT_EQ(*style.depthRange, (DepthRange{0, 12.5}));
    expectRoundTrip(style);
}

TEST(StyleField, Layers) {
    const Style style = parseStyle(R"({"primshade_style": 1, "layers": [
        {"name": "a", "light": {"direction": [1, 0, 0]}},
        {"name": "b", "light": {"direction": [0, 1, 0]}}]})");
    ASSERT_EQ(style.layers.size(), 2u);
    EXPECT_EQ(style.layers[0].name, "a");  // first = bottom
    EXPECT_EQ(style.layers[1].name, "b");
    expectRoundTrip(style);
}

TEST(LayerField, NameEnabledBlend) {
    const Layer layer = parseLayer(R"("name": "rim", "enabled": false, "blend": "screen")");
    EXPECT_EQ(layer.name, "rim");
    EXPECT_FALSE(layer.enabled);
    EXPECT_EQ(layer.blend, BlendMode::Screen);
    const std::vector<std::pair<std::string, BlendMode>> modes{
        {"over", BlendMode::Over},     {"add", BlendMode::Add},         {"multiply", BlendMode::Multiply},
        {"screen", BlendMode::Screen}, {"lighten", BlendMode::Lighten}, {"darken", BlendMode::Darken}};
    for (const auto& [name, mode] : modes) {
        EXPECT_EQ(parseLayer("\"blend\": \"" + name + "\"").blend, mode) << name;
    }
}

TEST(LayerField, EveryNumericParameterAsNumber) {
    for (const NumericField& field : kNumericFields) {
        for (const double x : {field.lo, field.hi, (field.lo + field.hi) / 2 + 0.1234}) {
            const Layer layer = parseLayer("\"" + field.key + "\": " + num(x));
            EXPECT_EQ(layer.*field.member, Param(x)) << field.key;
        }
    }
}

TEST(LayerField, EveryNumericParameterAsCurve) {
    for (const NumericField& field : kNumericFields) {
        const std::string json = "\"" + field.key + R"(": {"driver": "depth", "keys": [[0, )" + num(field.lo) +
                                 "], [0.5, " + num(field.hi) + R"(]], "interpolation": "smooth"})";
        const Layer layer = parseLayer(json);
        Curve expected{Driver::Depth, {{0, field.lo}, {0.5, field.hi}}, Interpolation::Smooth};
        EXPECT_EQ(layer.*field.member, Param(expected)) << field.key;
        Style style;
        style.layers.push_back(layer);
        expectRoundTrip(style);
    }
}

TEST(LayerField, CurveDriversAndInterpolations) {
    const std::vector<std::pair<std::string, Driver>> drivers{{"time", Driver::Time},
                                                              {"depth", Driver::Depth},
                                                              {"facing", Driver::Facing},
                                                              {"light_facing", Driver::LightFacing},
                                                              {"distance", Driver::Distance}};
    for (const auto& [name, driver] : drivers) {
        const Layer layer = parseLayer(R"("cutoff": {"driver": ")" + name + R"(", "keys": [[0, 10]]})");
        const Curve* curve = layer.cutoff.curve();
        ASSERT_TRUE(curve != nullptr);
        EXPECT_EQ(curve->driver, driver);
        EXPECT_EQ(curve->interpolation, Interpolation::Linear);  // default
    }
    const std::vector<std::pair<std::string, Interpolation>> interpolations{
        {"linear", Interpolation::Linear}, {"smooth", Interpolation::Smooth}, {"constant", Interpolation::Constant}};
    for (const auto& [name, interpolation] : interpolations) {
        const Layer layer =
            parseLayer(R"("cutoff": {"driver": "time", "keys": [[0, 10], [1, 20]], "interpolation": ")" + name + "\"}");
        const Curve* curve = layer.cutoff.curve();
        ASSERT_TRUE(curve != nullptr);
        EXPECT_EQ(curve->interpolation, interpolation);
    }
}

TEST(LightField, DirectionKeptAsWritten) {
    const Layer layer = parseLayer(R"("light": {"direction": [3, -4, 12.5]})");
    EXPECT_EQ(std::get<Vec3d>(layer.light.direction), (Vec3d{3, -4, 12.5}));
    Style style;
    style.layers.push_back(layer);
    expectRoundTrip(style);
}

TEST(LightField, AzimuthElevation) {
    const Layer layer = parseLayer(R"("light": {"azimuth": -400.5, "elevation": 90})");
    const auto& angles = std::get<AzimuthElevation>(layer.light.direction);
    EXPECT_EQ(angles.azimuth, Param(-400.5));
    EXPECT_EQ(angles.elevation, Param(90));
    const Layer animated = parseLayer(
        R"("light": {"azimuth": {"driver": "time", "keys": [[0, 0], [4, 360]]}, "elevation": {"driver": "facing", "keys": [[0, -90]]}})");
    const auto& curves = std::get<AzimuthElevation>(animated.light.direction);
    const Curve* azimuth = curves.azimuth.curve();
    const Curve* elevation = curves.elevation.curve();
    ASSERT_TRUE(azimuth != nullptr && elevation != nullptr);
    EXPECT_EQ(azimuth->keys.back().y, 360);
    EXPECT_EQ(elevation->driver, Driver::Facing);
    Style style;
    style.layers = {layer, animated};
    expectRoundTrip(style);
}

TEST(LightField, SpaceColorAnchor) {
    const Layer layer = parseLayer(
        R"("light": {"direction": [0, 1, 0], "space": "object", "color": [0.5, 0.25, 1], "anchor": {"point": [1, -2, 3.5]}})");
    EXPECT_EQ(layer.light.space, LightSpace::Object);
    EXPECT_EQ(layer.light.color, (Color{0.5, 0.25, 1}));
    ASSERT_TRUE(layer.light.anchor.has_value());
    EXPECT_EQ(layer.light.anchor->point, (Vec3d{1, -2, 3.5}));
    EXPECT_EQ(parseLayer(R"("light": {"direction": [0, 1, 0], "space": "view"})").light.space, LightSpace::View);
    EXPECT_EQ(parseLayer(R"("light": {"direction": [0, 1, 0], "space": "world"})").light.space, LightSpace::World);
    Style style;
    style.layers.push_back(layer);
    expectRoundTrip(style);
}

TEST(LightField, AnchorNormalAndTangent) {
    const Layer layer = parseLayer(
        R"("light": {"direction": [0, 1, 0], "anchor": {"point": [1, 2, 3], "normal": [0, 2, 0], "tangent": [0, 0, 0]}})");
    ASSERT_TRUE(layer.light.anchor.has_value());
    EXPECT_EQ(layer.light.anchor->normal, (Vec3d{0, 2, 0}));
    EXPECT_EQ(layer.light.anchor->tangent, (Vec3d{0, 0, 0}));
    const Layer normalOnly =
        parseLayer(R"("light": {"direction": [0, 1, 0], "anchor": {"point": [1, 2, 3], "normal": [0.1, 0.2, 0.3]}})");
    ASSERT_TRUE(normalOnly.light.anchor.has_value());
    EXPECT_FALSE(normalOnly.light.anchor->tangent.has_value());
    Style style;
    style.layers = {layer, normalOnly};
    expectRoundTrip(style);
    const std::string text = serializeStyle(style);
    EXPECT_NE(text.find(R"("anchor": {"point": [1, 2, 3], "normal": [0, 2, 0], "tangent": [0, 0, 0]})"),
              std::string::npos)
        << text;
}

TEST(RampField, StopsInterpolationDomainOffsetSlope) {
    const Layer layer = parseLayer(R"("ramp": {"stops": [{"pos": 0, "color": "#000000", "alpha": 0.5},
        {"pos": 0.5, "color": [1, 0.5, 0]}, {"pos": 0.5, "color": "#FFFFFF", "alpha": 0}],
        "interpolation": "smooth", "domain": "full", "offset": -0.25, "slope": 2.5})");
    const Ramp& ramp = std::get<Ramp>(layer.ramp);
    ASSERT_EQ(ramp.stops.size(), 3u);
    EXPECT_EQ(ramp.stops[0], (RampStop{0, kBlack, 0.5}));
    EXPECT_EQ(ramp.stops[1], (RampStop{0.5, Color{1, 0.5, 0}, 1}));
    EXPECT_EQ(ramp.stops[2], (RampStop{0.5, kWhite, 0}));  // equal positions are allowed
    EXPECT_EQ(ramp.interpolation, Interpolation::Smooth);
    EXPECT_EQ(ramp.domain, RampDomain::Full);
    EXPECT_EQ(ramp.offset, -0.25);
    EXPECT_EQ(ramp.slope, 2.5);
    EXPECT_EQ(
        std::get<Ramp>(parseLayer(R"("ramp": {"stops": [{"pos": 0, "color": "#000000"}], "domain": "cutoff"})").ramp)
            .domain,
        RampDomain::Cutoff);
    EXPECT_EQ(
        std::get<Ramp>(
            parseLayer(R"("ramp": {"stops": [{"pos": 0, "color": "#000000"}], "interpolation": "constant"})").ramp)
            .interpolation,
        Interpolation::Constant);
    Style style;
    style.layers.push_back(layer);
    expectRoundTrip(style);
}

TEST(RampField, KeyedRamp) {
    const Layer layer = parseLayer(R"("ramp": {"driver": "light_facing", "interpolation": "constant", "keys": [
        [-1, {"stops": [{"pos": 0, "color": "#ff0000"}, {"pos": 1, "color": "#00ff00"}], "interpolation": "constant"}],
        [1, {"stops": [{"pos": 0.2, "color": "#0000ff"}, {"pos": 0.3, "color": "#ffffff", "alpha": 0.1}]}]]})");
    const RampCurve* curve = std::get_if<RampCurve>(&layer.ramp);
    ASSERT_NE(curve, nullptr);
    EXPECT_EQ(curve->driver, Driver::LightFacing);
    EXPECT_EQ(curve->interpolation, Interpolation::Constant);
    ASSERT_EQ(curve->keys.size(), 2u);
    EXPECT_EQ(curve->keys[0].x, -1);
    EXPECT_EQ(curve->keys[1].x, 1);
    EXPECT_EQ(curve->keys[0].ramp.interpolation, Interpolation::Constant);
    EXPECT_EQ(curve->keys[1].ramp.stops[1], (RampStop{0.3, kWhite, 0.1}));
    Style style;
    style.layers.push_back(layer);
    expectRoundTrip(style);
    // The key interpolation defaults to linear.
    const Layer plain =
        parseLayer(R"("ramp": {"driver": "time", "keys": [[0, {"stops": [{"pos": 0, "color": "#000000"}]}]]})");
    EXPECT_EQ(std::get<RampCurve>(plain.ramp).interpolation, Interpolation::Linear);
}

}  // namespace
}  // namespace primshade
