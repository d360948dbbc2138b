// Style files (SPEC §8): strict JSON and every error path (the message names the JSON path
// and the allowed range).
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
// Strict JSON

TEST(StrictJson, SyntaxErrorGivesOneErrorWithBytePosition) {
    const auto errors = errorsOf("{\"primshade_style\": 1,\n \"layers\": [}");
    ASSERT_EQ(errors.size(), 1u) << joined(errors);
    EXPECT_NE(errors[0].find("invalid JSON at byte 36 (line 2, column 13)"), std::string::npos) << errors[0];
}

TEST(StrictJson, RejectsComments) {
    EXPECT_STYLE_ERROR("{\"primshade_style\": 1, // version\n \"layers\": []}", "invalid JSON");
    EXPECT_STYLE_ERROR("{\"primshade_style\": 1, /* v */ \"layers\": []}", "invalid JSON");
    EXPECT_STYLE_ERROR("# comment\n{\"primshade_style\": 1, \"layers\": []}", "invalid JSON");
}

TEST(StrictJson, RejectsTrailingCommas) {
    EXPECT_STYLE_ERROR(R"({"primshade_style": 1, "layers": [],})", "invalid JSON");
    EXPECT_STYLE_ERROR(R"({"primshade_style": 1, "base": [0, 0, 0,], "layers": []})", "invalid JSON");
}

TEST(StrictJson, RejectsNanAndInfinity) {
    EXPECT_STYLE_ERROR(layerStyle(R"("cutoff": NaN)"), "invalid JSON");
    EXPECT_STYLE_ERROR(layerStyle(R"("cutoff": Infinity)"), "invalid JSON");
    EXPECT_STYLE_ERROR(layerStyle(R"("cutoff": -Infinity)"), "invalid JSON");
    EXPECT_STYLE_ERROR(layerStyle(R"("cutoff": nan)"), "invalid JSON");
}

TEST(StrictJson, RejectsNumbersThatOverflow) {
    const auto errors = errorsOf(layerStyle(R"("cutoff": 1e999)"));
    ASSERT_EQ(errors.size(), 1u) << joined(errors);
    EXPECT_NE(errors[0].find("1e999 is not a finite number"), std::string::npos) << errors[0];
    EXPECT_NE(errors[0].find("layers[0].cutoff"), std::string::npos) << errors[0];
    EXPECT_STYLE_ERROR(layerStyle(R"("extent": -1e400)"), "is not a finite number");
    // Underflow to zero is a valid (tiny) number.
    EXPECT_EQ(parseLayer(R"("extent": 1e-400)").extent, Param(0));
}

TEST(StrictJson, RejectsDuplicateKeys) {
    EXPECT_ONLY_ERROR(R"({"primshade_style": 1, "layers": [], "layers": []})",
                      "$: duplicate key \"layers\" (RFC 8259 objects need unique names)");
    EXPECT_STYLE_ERROR(layerStyle(R"("cutoff": 10, "falloff": 5, "cutoff": 20)"),
                       "layers[0]: duplicate key \"cutoff\"");
    // Nested duplicates, and a duplicate whose value is a container.
    EXPECT_STYLE_ERROR(layerStyle(R"("light": {"direction": [0, 0, 1], "color": "#ffffff", "color": "#000000"})"),
                       "layers[0].light: duplicate key \"color\"");
    const auto errors = errorsOf(layerStyle(
        R"("ramp": {"stops": [{"pos": 0, "color": "#000000"}], "stops": [{"pos": 0, "color": [0, 0, 0]}]})"));
    ASSERT_EQ(errors.size(), 1u) << joined(errors);
    EXPECT_EQ(errors[0], "layers[0].ramp: duplicate key \"stops\" (RFC 8259 objects need unique names)");
    // Every duplicate is listed, with the other problems.
    const auto many =
        errorsOf(R"({"primshade_style": 1, "name": "a", "name": "b", "base": "x", "base": "y", "layers": []})");
    EXPECT_EQ(many.size(), 3u) << joined(many);
}

TEST(StrictJson, RejectsInvalidUtf8) {
    EXPECT_STYLE_ERROR(topStyle("\"name\": \"\xff\""), "invalid JSON");
    EXPECT_STYLE_ERROR(topStyle("\"name\": \"\xc0\xaf\""), "invalid JSON");      // overlong
    EXPECT_STYLE_ERROR(topStyle("\"name\": \"\xed\xa0\x80\""), "invalid JSON");  // surrogate
    EXPECT_STYLE_ERROR(topStyle("\"name\": \"\xe6\xbc\""), "invalid JSON");      // truncated
    EXPECT_STYLE_ERROR(topStyle("\"name\": \"\\ud800\""), "invalid JSON");       // lone surrogate escape
    EXPECT_STYLE_ERROR(topStyle("\"na\xffme\": 1"), "invalid JSON");             // in a key
    EXPECT_STYLE_ERROR(std::string("{\"primshade_style\": 1, \"layers\": []}\xff"), "invalid JSON");
    // Valid multi-byte UTF-8 is fine.
    EXPECT_EQ(parseStyle(topStyle("\"name\": \"\xf0\x9f\x8e\xa8\"")).name, "\xf0\x9f\x8e\xa8");
}

TEST(StrictJson, RejectsDeepNesting) {
    std::string deep;
    for (std::size_t i = 0; i < limits::kMaxJsonDepth + 10; ++i) {
        deep += "[";
    }
    for (std::size_t i = 0; i < limits::kMaxJsonDepth + 10; ++i) {
        deep += "]";
    }
    const auto errors = errorsOf(topStyle("\"name\": " + deep));
    ASSERT_EQ(errors.size(), 1u) << joined(errors);
    EXPECT_NE(errors[0].find("nesting is deeper than the limit of 64"), std::string::npos) << errors[0];
    // A million levels fail fast, without exhausting the stack.
    EXPECT_STYLE_ERROR(std::string(1000000, '['), "nesting is deeper");
    // Exactly at the limit is still JSON (then a type error).
    std::string atLimit = "\"name\": ";
    for (std::size_t i = 0; i < limits::kMaxJsonDepth - 1; ++i) {
        atLimit += "[";
    }
    for (std::size_t i = 0; i < limits::kMaxJsonDepth - 1; ++i) {
        atLimit += "]";
    }
    EXPECT_ONLY_ERROR(topStyle(atLimit), "name: expected a string, got an array");
}

TEST(StrictJson, ToleratesAByteOrderMark) {
    EXPECT_EQ(parseStyle("\xef\xbb\xbf" + topStyle(R"("name": "bom")")).name, "bom");
}

TEST(StrictJson, SyntaxErrorNamesTheContainer) {
    EXPECT_ONLY_ERROR("{\"primshade_style\": 1,\n \"layers\": [}",
                      "layers: invalid JSON at byte 36 (line 2, column 13): syntax error while parsing value - "
                      "unexpected '}'; expected '[', '{', or a literal");
}

TEST(StrictJson, RejectsNonObjectRootAndEmptyInput) {
    EXPECT_ONLY_ERROR("[]", "$: expected an object, got an array");
    EXPECT_ONLY_ERROR("1", "$: expected an object, got a number");
    EXPECT_STYLE_ERROR("", "$: empty file");  // issue 9: said as such, not as a JSON syntax error
    EXPECT_STYLE_ERROR("   ", "$: the file holds only white space");
    EXPECT_STYLE_ERROR(R"({"primshade_style": 1, "layers": []} {})", "invalid JSON");
    EXPECT_ONLY_ERROR(std::string("{\"primshade_style\": 1, \"layers\": []}\0{", 38),
                      "$: invalid JSON at byte 37: a NUL byte (JSON text is UTF-8 without raw control characters)");
}

TEST(StrictJson, RejectsOversizedInput) {
    std::string big = topStyle("\"name\": \"" + std::string(limits::kMaxStyleFileBytes, 'a') + "\"");
    EXPECT_STYLE_ERROR(big, "more than the limit of 16777216");
}

// ---------------------------------------------------------------------------------------
// The format version and required keys

TEST(StyleErrors, Version) {
    EXPECT_ONLY_ERROR(R"({"layers": []})", "$: missing required key \"primshade_style\"");
    EXPECT_ONLY_ERROR(R"({"primshade_style": 0, "layers": []})",
                      "primshade_style: 0 is not a format version (expected 1)");
    EXPECT_ONLY_ERROR(R"({"primshade_style": -3, "layers": []})",
                      "primshade_style: -3 is not a format version (expected 1)");
    EXPECT_ONLY_ERROR(R"({"primshade_style": 1.5, "layers": []})",
                      "primshade_style: 1.5 must be the integer 1 (the format version, without a decimal point)");
    EXPECT_ONLY_ERROR(R"({"primshade_style": 1.0, "layers": []})",
                      "primshade_style: 1.0 must be the integer 1 (the format version, without a decimal point)");
    EXPECT_ONLY_ERROR("", "$: empty file (expected a JSON object such as {\"primshade_style\": 1, \"layers\": []})");
    EXPECT_ONLY_ERROR(" \n",
                      "$: the file holds only white space (expected a JSON object such as "
                      "{\"primshade_style\": 1, \"layers\": []})");
    EXPECT_STYLE_ERROR(R"({"primshade_style": "1", "layers": []})", "primshade_style: expected the format version 1");
    // Newer: one error (the file's other keys may be unknown here).
    EXPECT_ONLY_ERROR(R"({"primshade_style": 2, "layers": [], "future_key": {}})",
                      "primshade_style: format version 2 was written by a newer primshade (this one reads version 1)");
    EXPECT_STYLE_ERROR(R"({"primshade_style": 18446744073709551615, "layers": []})", "written by a newer primshade");
}

TEST(StyleErrors, MissingLayersAndLight) {
    EXPECT_ONLY_ERROR(R"({"primshade_style": 1})", "$: missing required key \"layers\"");
    EXPECT_ONLY_ERROR(R"({"primshade_style": 1, "layers": [{}]})", "layers[0]: missing required key \"light\"");
    EXPECT_ONLY_ERROR(R"({"primshade_style": 1, "layers": {}})", "layers: expected an array of layers, got an object");
    EXPECT_ONLY_ERROR(R"({"primshade_style": 1, "layers": [3]})", "layers[0]: expected an object, got a number");
}

TEST(StyleErrors, TooManyLayers) {
    std::string layers;
    for (std::size_t i = 0; i <= limits::kMaxLayers; ++i) {
        layers += std::string(i ? ", " : "") + "{" + kLight + "}";
    }
    EXPECT_ONLY_ERROR(R"({"primshade_style": 1, "layers": [)" + layers + "]}",
                      "layers: has 65 layers, more than the limit of 64");
    // 64 is fine.
    layers.clear();
    for (std::size_t i = 0; i < limits::kMaxLayers; ++i) {
        layers += std::string(i ? ", " : "") + "{" + kLight + "}";
    }
    EXPECT_EQ(parseStyle(R"({"primshade_style": 1, "layers": [)" + layers + "]}").layers.size(), 64u);
}

// ---------------------------------------------------------------------------------------
// Unknown keys and enumerations

TEST(StyleErrors, UnknownKeySuggestsTheClosest) {
    EXPECT_ONLY_ERROR(layerStyle(R"("light": {"direction": [0, 0, 1], "colr": "#ffffff"})"),
                      "layers[0].light: unknown key \"colr\" (did you mean \"color\"?)");
    EXPECT_ONLY_ERROR(layerStyle(R"("cutof": 10)"), "layers[0]: unknown key \"cutof\" (did you mean \"cutoff\"?)");
    EXPECT_ONLY_ERROR(layerStyle(R"("lihgt": 1)"), "layers[0]: unknown key \"lihgt\" (did you mean \"light\"?)");
    EXPECT_ONLY_ERROR(topStyle(R"("Background": "#ffffff")"),
                      "$: unknown key \"Background\" (did you mean \"background\"?)");
    EXPECT_ONLY_ERROR(topStyle(R"("depthrange": [0, 1])"),
                      "$: unknown key \"depthrange\" (did you mean \"depth_range\"?)");
    EXPECT_STYLE_ERROR(layerStyle(R"("ramp": {"stops": [{"pos": 0, "colour": "#ffffff"}]})"),
                       "layers[0].ramp.stops[0]: unknown key \"colour\" (did you mean \"color\"?)");
    EXPECT_STYLE_ERROR(layerStyle(R"("cutoff": {"driver": "time", "keys": [[0, 1]], "interp": "linear"})"),
                       "layers[0].cutoff: unknown key \"interp\"");
}

TEST(StyleErrors, UnknownKeyFarFromAnyKnownListsThem) {
    EXPECT_ONLY_ERROR(topStyle(R"("zzzzzz": 1)"),
                      "$: unknown key \"zzzzzz\" (known keys: primshade_style, name, description, base, background, "
                      "blend_space, curvature, depth_range, layers, materials)");
    EXPECT_STYLE_ERROR(layerStyle(R"("light": {"direction": [0, 0, 1], "anchor": {"pt": [0, 0, 0]}})"),
                       "layers[0].light.anchor: unknown key \"pt\" (known keys: point, normal, tangent)");
}

TEST(StyleErrors, BadEnumerations) {
    EXPECT_ONLY_ERROR(R"({"primshade_style": 1, "layers": [{"light": {"direction": [0, 0, 1]}},
                         {"blend": "overlay", "light": {"direction": [0, 0, 1]}}]})",
                      "layers[1].blend: \"overlay\" is not one of over, add, multiply, screen, lighten, darken");
    EXPECT_ONLY_ERROR(
        layerStyle(R"("blend": "ovr")"),
        "layers[0].blend: \"ovr\" is not one of over, add, multiply, screen, lighten, darken (did you mean \"over\"?)");
    EXPECT_ONLY_ERROR(
        layerStyle(R"("blend": 1)"),
        "layers[0].blend: expected a string (one of over, add, multiply, screen, lighten, darken), got a number");
    EXPECT_STYLE_ERROR(topStyle(R"("blend_space": "sRGB")"), "blend_space: \"sRGB\" is not one of srgb, linear");
    EXPECT_STYLE_ERROR(topStyle(R"("curvature": {"source": "mesh"})"),
                       "curvature.source: \"mesh\" is not one of object, screen");
    EXPECT_STYLE_ERROR(layerStyle(R"("light": {"direction": [0, 0, 1], "space": "camera"})"),
                       "layers[0].light.space: \"camera\" is not one of view, world, object");
    EXPECT_STYLE_ERROR(layerStyle(R"("cutoff": {"driver": "clock", "keys": [[0, 1]]})"),
                       "layers[0].cutoff.driver: \"clock\" is not one of time, depth, facing, light_facing, distance");
    EXPECT_STYLE_ERROR(layerStyle(R"("cutoff": {"driver": "time", "keys": [[0, 1]], "interpolation": "cubic"})"),
                       "layers[0].cutoff.interpolation: \"cubic\" is not one of linear, smooth, constant");
    EXPECT_STYLE_ERROR(layerStyle(R"("ramp": {"stops": [{"pos": 0, "color": "#000000"}], "domain": "half"})"),
                       "layers[0].ramp.domain: \"half\" is not one of cutoff, full");
}

// ---------------------------------------------------------------------------------------
// Types and domains

TEST(StyleErrors, TypeErrors) {
    EXPECT_ONLY_ERROR(layerStyle(R"("cutoff": "90")"),
                      "layers[0].cutoff: expected a number or a curve object, got a string");
    EXPECT_ONLY_ERROR(layerStyle(R"("cutoff": [90])"),
                      "layers[0].cutoff: expected a number or a curve object, got an array");
    EXPECT_ONLY_ERROR(layerStyle(R"("enabled": 1)"),
                      "layers[0].enabled: expected a boolean (true or false), got a number");
    EXPECT_ONLY_ERROR(layerStyle(R"("name": null)"), "layers[0].name: expected a string, got null");
    EXPECT_ONLY_ERROR(topStyle(R"("curvature": {"scale": "2"})"), "curvature.scale: expected a number, got a string");
    EXPECT_ONLY_ERROR(topStyle(R"("curvature": 1)"), "curvature: expected an object, got a number");
    EXPECT_ONLY_ERROR(layerStyle(R"("light": "sun")"), "layers[0].light: expected an object, got a string");
    EXPECT_ONLY_ERROR(layerStyle(R"("ramp": [])"), "layers[0].ramp: expected a ramp object, got an array");
    EXPECT_ONLY_ERROR(layerStyle(R"("ramp": {"stops": [{"pos": true, "color": "#000000"}]})"),
                      "layers[0].ramp.stops[0].pos: expected a number, got a boolean");
}

TEST(StyleErrors, OutOfDomainForEveryParameter) {
    for (const NumericField& field : kNumericFields) {
        const double below = field.lo - (field.lo == 0.01 ? 0.005 : 1);
        const double above = field.hi + 0.5;
        for (const double x : {below, above}) {
            const auto errors = errorsOf(layerStyle("\"" + field.key + "\": " + num(x)));
            ASSERT_EQ(errors.size(), 1u) << field.key << "\n" << joined(errors);
            std::string range = "[";  // appended: GCC 12's -Wrestrict misfires on "literal" + string
            range += num(field.lo);
            range += ", ";
            range += num(field.hi);
            range += "]";
            EXPECT_EQ(errors[0], "layers[0]." + field.key + ": " + num(x) + " is outside " + range) << field.key;
        }
        // Curve values too, at their key's path.
        const auto errors = errorsOf(layerStyle("\"" + field.key + R"(": {"driver": "time", "keys": [[0, )" +
                                                num(field.lo) + "], [1, " + num(above) + "]]}"));
        ASSERT_EQ(errors.size(), 1u) << field.key << "\n" << joined(errors);
        EXPECT_EQ(errors[0].rfind("layers[0]." + field.key + ".keys[1][1]: " + num(above) + " is outside", 0), 0u)
            << errors[0];
    }
    EXPECT_ONLY_ERROR(layerStyle(R"("cutoff": 200)"), "layers[0].cutoff: 200 is outside [0.01, 180]");
    EXPECT_ONLY_ERROR(layerStyle(R"("cutoff": 0)"), "layers[0].cutoff: 0 is outside [0.01, 180]");
}

TEST(StyleErrors, AllProblemsAreCollected) {
    const auto errors = errorsOf(R"({"primshade_style": 1, "layers": [
        {"light": {"direction": [0, 0, 1]}},
        {"light": {"direction": [0, 0, 1]}},
        {"light": {"direction": [0, 0, 1]}, "cutoff": 200, "falloff": -1, "blend": "overlay", "opacty": 1}]})");
    ASSERT_EQ(errors.size(), 4u) << joined(errors);
    EXPECT_EQ(errors[0], "layers[2]: unknown key \"opacty\" (did you mean \"opacity\"?)");  // unknown keys first
    EXPECT_EQ(errors[1], "layers[2].blend: \"overlay\" is not one of over, add, multiply, screen, lighten, darken");
    EXPECT_EQ(errors[2], "layers[2].cutoff: 200 is outside [0.01, 180]");
    EXPECT_EQ(errors[3], "layers[2].falloff: -1 is outside [0, 180]");
    try {
        parseStyle(R"({"primshade_style": 1, "layers": [{"light": {"direction": [0, 0, 0]}, "cutoff": 200}]})",
                   "x.json");
        FAIL();
    } catch (const StyleError& e) {
        EXPECT_STREQ(e.what(),
                     "x.json: layers[0].light.direction: [0, 0, 0] is not a direction (give a non-zero vector); "
                     "layers[0].cutoff: 200 is outside [0.01, 180]");
    }
}

TEST(StyleErrors, ManyProblemsAreSummarised) {
    std::string members;
    for (int i = 0; i < 150; ++i) {
        members += std::string(i ? ", " : "") + "\"unknown" + std::to_string(i) + "\": 1";
    }
    const auto errors = errorsOf(topStyle(members));
    ASSERT_EQ(errors.size(), 101u);
    EXPECT_EQ(errors.back(), "$: 50 more problems not shown");
}

TEST(StyleErrors, NameLimit) {
    EXPECT_STYLE_ERROR(topStyle("\"name\": \"" + std::string(limits::kMaxNameLength + 1, 'n') + "\""),
                       "name: the name is 4097 bytes long, more than the limit of 4096");
    EXPECT_EQ(parseStyle(topStyle("\"name\": \"" + std::string(limits::kMaxNameLength, 'n') + "\"")).name.size(),
              limits::kMaxNameLength);
}

TEST(StyleErrors, DepthRange) {
    EXPECT_ONLY_ERROR(topStyle(R"("depth_range": [2, 1])"), "depth_range: near (2) must be less than far (1)");
    EXPECT_ONLY_ERROR(topStyle(R"("depth_range": [1, 1])"), "depth_range: near (1) must be less than far (1)");
    EXPECT_ONLY_ERROR(topStyle(R"("depth_range": [-1, 1])"), "depth_range[0]: -1 is less than 0");
    EXPECT_ONLY_ERROR(topStyle(R"("depth_range": [0, 1, 2])"),
                      "depth_range: expected [near, far], got an array of 3 elements");
    EXPECT_ONLY_ERROR(topStyle(R"("depth_range": 5)"), "depth_range: expected an array [near, far], got a number");
}

// ---------------------------------------------------------------------------------------
// Curves

TEST(CurveErrors, Keys) {
    EXPECT_ONLY_ERROR(
        layerStyle(R"("cutoff": {"driver": "time", "keys": [[0, 10], [0, 20]]})"),
        "layers[0].cutoff.keys[1][0]: 0 is not greater than the previous key's x (0); key x must strictly increase");
    EXPECT_STYLE_ERROR(layerStyle(R"("cutoff": {"driver": "time", "keys": [[1, 10], [0.5, 20]]})"),
                       "layers[0].cutoff.keys[1][0]: 0.5 is not greater than the previous key's x (1)");
    EXPECT_ONLY_ERROR(layerStyle(R"("cutoff": {"driver": "time", "keys": []})"),
                      "layers[0].cutoff.keys: needs at least one key");
    EXPECT_ONLY_ERROR(layerStyle(R"("cutoff": {"driver": "time"})"), "layers[0].cutoff: missing required key \"keys\"");
    EXPECT_ONLY_ERROR(layerStyle(R"("cutoff": {"keys": [[0, 10]]})"),
                      "layers[0].cutoff: missing required key \"driver\"");
    EXPECT_ONLY_ERROR(layerStyle(R"("cutoff": {"driver": "time", "keys": [[0, 10, 3]]})"),
                      "layers[0].cutoff.keys[0]: expected [x, y], got an array of 3 elements");
    EXPECT_ONLY_ERROR(layerStyle(R"("cutoff": {"driver": "time", "keys": [5]})"),
                      "layers[0].cutoff.keys[0]: expected a key [x, y], got a number");
    EXPECT_ONLY_ERROR(layerStyle(R"("cutoff": {"driver": "time", "keys": [["0", 10]]})"),
                      "layers[0].cutoff.keys[0][0]: expected a number, got a string");
    EXPECT_ONLY_ERROR(layerStyle(R"("cutoff": {"driver": "time", "keys": {}})"),
                      "layers[0].cutoff.keys: expected an array of [x, y] keys, got an object");
}

TEST(CurveErrors, TooManyKeys) {
    std::string keys;
    for (std::size_t i = 0; i <= limits::kMaxCurveKeys; ++i) {
        keys += std::string(i ? ", " : "") + "[" + std::to_string(i) + ", 10]";
    }
    EXPECT_ONLY_ERROR(layerStyle(R"("cutoff": {"driver": "time", "keys": [)" + keys + "]}"),
                      "layers[0].cutoff.keys: has 4097 keys, more than the limit of 4096");
}

TEST(CurveErrors, LightFacingCannotDriveTheLightsOwnAngles) {
    EXPECT_ONLY_ERROR(
        layerStyle(R"("light": {"azimuth": {"driver": "light_facing", "keys": [[0, 10]]}, "elevation": 0})"),
        "layers[0].light.azimuth.driver: \"light_facing\" cannot drive a light's own azimuth or elevation (it depends "
        "on them)");
    EXPECT_STYLE_ERROR(
        layerStyle(R"("light": {"azimuth": 0, "elevation": {"driver": "light_facing", "keys": [[0, 10]]}})"),
        "layers[0].light.elevation.driver: \"light_facing\" cannot drive");
    // Other parameters may use it.
    EXPECT_NO_THROW(parseLayer(R"("cutoff": {"driver": "light_facing", "keys": [[0, 10]]})"));
}

// ---------------------------------------------------------------------------------------
// Lights

TEST(LightErrors, DirectionForms) {
    EXPECT_ONLY_ERROR(layerStyle(R"("light": {"direction": [0, 0, 1], "azimuth": 10, "elevation": 5})"),
                      "layers[0].light: give either \"direction\" or \"azimuth\" and \"elevation\", not both");
    EXPECT_ONLY_ERROR(layerStyle(R"("light": {"direction": [0, 0, 1], "azimuth": 10})"),
                      "layers[0].light: give either \"direction\" or \"azimuth\" and \"elevation\", not both");
    EXPECT_ONLY_ERROR(layerStyle(R"("light": {})"),
                      "layers[0].light: missing \"direction\" (or \"azimuth\" and \"elevation\")");
    EXPECT_ONLY_ERROR(layerStyle(R"("light": {"azimuth": 10})"),
                      "layers[0].light: \"azimuth\" needs \"elevation\" too");
    EXPECT_ONLY_ERROR(layerStyle(R"("light": {"elevation": 10})"),
                      "layers[0].light: \"elevation\" needs \"azimuth\" too");
}

TEST(LightErrors, Direction) {
    EXPECT_ONLY_ERROR(layerStyle(R"("light": {"direction": [0, 0, 0]})"),
                      "layers[0].light.direction: [0, 0, 0] is not a direction (give a non-zero vector)");
    EXPECT_ONLY_ERROR(layerStyle(R"("light": {"direction": [0, -0.0, 0]})"),
                      "layers[0].light.direction: [0, 0, 0] is not a direction (give a non-zero vector)");
    EXPECT_ONLY_ERROR(layerStyle(R"("light": {"direction": [0, 1]})"),
                      "layers[0].light.direction: expected [x, y, z], got an array of 2 elements");
    EXPECT_ONLY_ERROR(layerStyle(R"("light": {"direction": [0, "1", 0]})"),
                      "layers[0].light.direction[1]: expected a number, got a string");
    EXPECT_ONLY_ERROR(layerStyle(R"("light": {"direction": "up"})"),
                      "layers[0].light.direction: expected an array [x, y, z], got a string");
}

TEST(LightErrors, Angles) {
    EXPECT_ONLY_ERROR(layerStyle(R"("light": {"azimuth": 0, "elevation": 91})"),
                      "layers[0].light.elevation: 91 is outside [-90, 90]");
    EXPECT_ONLY_ERROR(layerStyle(R"("light": {"azimuth": 0, "elevation": {"driver": "time", "keys": [[0, -95]]}})"),
                      "layers[0].light.elevation.keys[0][1]: -95 is outside [-90, 90]");
    EXPECT_ONLY_ERROR(layerStyle(R"("light": {"azimuth": "north", "elevation": 0})"),
                      "layers[0].light.azimuth: expected a number or a curve object, got a string");
    EXPECT_NO_THROW(parseLayer(R"("light": {"azimuth": 1e300, "elevation": -90})"));
}

TEST(LightErrors, Anchor) {
    EXPECT_ONLY_ERROR(layerStyle(R"("light": {"direction": [0, 0, 1], "anchor": {}})"),
                      "layers[0].light.anchor: missing required key \"point\"");
    EXPECT_ONLY_ERROR(layerStyle(R"("light": {"direction": [0, 0, 1], "anchor": [0, 0, 0]})"),
                      "layers[0].light.anchor: expected an object, got an array");
    EXPECT_ONLY_ERROR(layerStyle(R"("light": {"direction": [0, 0, 1], "anchor": {"point": [0, 0]}})"),
                      "layers[0].light.anchor.point: expected [x, y, z], got an array of 2 elements");
    EXPECT_ONLY_ERROR(
        layerStyle(R"("light": {"direction": [0, 0, 1], "anchor": {"point": [0, 0, 0], "normal": [0, 0, 0]}})"),
        "layers[0].light.anchor.normal: [0, 0, 0] is not a normal (give a non-zero vector)");
    EXPECT_ONLY_ERROR(
        layerStyle(R"("light": {"direction": [0, 0, 1], "anchor": {"point": [0, 0, 0], "tangent": [1, 0, 0]}})"),
        "layers[0].light.anchor.tangent: a tangent needs the anchor's \"normal\"");
    EXPECT_ONLY_ERROR(
        layerStyle(R"("light": {"direction": [0, 0, 1], "anchor": {"point": [0, 0, 0], "normal": [0, 1]}})"),
        "layers[0].light.anchor.normal: expected [x, y, z], got an array of 2 elements");
    EXPECT_ONLY_ERROR(
        layerStyle(R"("light": {"direction": [0, 0, 1], "anchor": {"point": [0, 0, 0], "normals": [0, 1, 0]}})"),
        "layers[0].light.anchor: unknown key \"normals\" (did you mean \"normal\"?)");
}

// ---------------------------------------------------------------------------------------
// Colours

TEST(ColorErrors, BadStrings) {
    const std::string expected = " is not a colour (expected \"#rrggbb\" or [r, g, b] in [0, 1])";
    const std::string expectedBase = " is not a colour (expected \"#rrggbb\", [r, g, b] in [0, 1] or \"material\")";
    for (const std::string bad : {"#12345g", "#123", "123456", "#1234567", "#-12345", "# 12345", "#+12345", "red", "",
                                  "#0x1234", "Material", "materials"}) {
        EXPECT_ONLY_ERROR(topStyle("\"base\": \"" + bad + "\""), "base: \"" + bad + "\"" + expectedBase);
    }
    EXPECT_ONLY_ERROR(layerStyle(R"("light": {"direction": [0, 0, 1], "color": "#12345g"})"),
                      "layers[0].light.color: \"#12345g\"" + expected);
    EXPECT_ONLY_ERROR(
        topStyle(R"("background": "none")"),
        "background: \"none\" is not a colour (expected \"#rrggbb\", [r, g, b] in [0, 1] or \"transparent\")");
    EXPECT_ONLY_ERROR(topStyle(R"("base": "transparent")"),
                      "base: \"transparent\"" + expectedBase);  // the background's
    EXPECT_ONLY_ERROR(topStyle(R"("base": 7)"),
                      "base: expected a colour (\"#rrggbb\", [r, g, b] or \"material\"), got a number");
    EXPECT_ONLY_ERROR(topStyle(R"("background": "material")"),
                      "background: \"material\" is not a colour (expected \"#rrggbb\", [r, g, b] in [0, 1] or "
                      "\"transparent\")");  // only the base
}

TEST(ColorErrors, ComponentsOutsideUnitRange) {
    EXPECT_ONLY_ERROR(topStyle(R"("base": [0, 1.5, 0])"), "base[1]: 1.5 is outside [0, 1]");
    EXPECT_ONLY_ERROR(topStyle(R"("base": [-0.1, 0, 0])"), "base[0]: -0.1 is outside [0, 1]");
    EXPECT_ONLY_ERROR(topStyle(R"("background": [0, 0, 255])"), "background[2]: 255 is outside [0, 1]");
    EXPECT_ONLY_ERROR(topStyle(R"("base": [0, 0])"), "base: expected [r, g, b], got an array of 2 elements");
    EXPECT_STYLE_ERROR(layerStyle(R"("ramp": {"stops": [{"pos": 0, "color": [2, 0, 0]}]})"),
                       "layers[0].ramp.stops[0].color[0]: 2 is outside [0, 1]");
}

// ---------------------------------------------------------------------------------------
// Ramps

TEST(RampErrors, Stops) {
    EXPECT_ONLY_ERROR(layerStyle(R"("ramp": {"stops": []})"), "layers[0].ramp.stops: a ramp needs at least one stop");
    EXPECT_ONLY_ERROR(layerStyle(R"("ramp": {})"), "layers[0].ramp: missing required key \"stops\"");
    EXPECT_ONLY_ERROR(
        layerStyle(R"("ramp": {"stops": [{"pos": 0.5, "color": "#000000"}, {"pos": 0.25, "color": "#000000"}]})"),
        "layers[0].ramp.stops[1].pos: 0.25 is less than the previous stop's pos (0.5); stop positions must not "
        "decrease");
    EXPECT_ONLY_ERROR(layerStyle(R"("ramp": {"stops": [{"pos": 1.5, "color": "#000000"}]})"),
                      "layers[0].ramp.stops[0].pos: 1.5 is outside [0, 1]");
    EXPECT_ONLY_ERROR(layerStyle(R"("ramp": {"stops": [{"pos": 0, "color": "#000000", "alpha": 2}]})"),
                      "layers[0].ramp.stops[0].alpha: 2 is outside [0, 1]");
    EXPECT_ONLY_ERROR(layerStyle(R"("ramp": {"stops": [{"color": "#000000"}]})"),
                      "layers[0].ramp.stops[0]: missing required key \"pos\"");
    EXPECT_ONLY_ERROR(layerStyle(R"("ramp": {"stops": [{"pos": 0}]})"),
                      "layers[0].ramp.stops[0]: missing required key \"color\"");
    EXPECT_ONLY_ERROR(layerStyle(R"("ramp": {"stops": [{"pos": 0, "color": "#000000"}], "slope": "steep"})"),
                      "layers[0].ramp.slope: expected a number, got a string");
    EXPECT_ONLY_ERROR(layerStyle(R"("ramp": {"stops": [{"pos": 0, "color": "#000000"}], "offset": null})"),
                      "layers[0].ramp.offset: expected a number, got null");
}

TEST(RampErrors, TooManyStops) {
    std::string stops;
    for (std::size_t i = 0; i <= limits::kMaxRampStops; ++i) {
        stops += std::string(i ? ", " : "") + R"({"pos": 0, "color": "#000000"})";
    }
    EXPECT_ONLY_ERROR(layerStyle(R"("ramp": {"stops": [)" + stops + "]}"),
                      "layers[0].ramp.stops: has 65 stops, more than the limit of 64");
}

TEST(RampErrors, KeyedRamps) {
    EXPECT_ONLY_ERROR(layerStyle(R"("ramp": {"driver": "time", "keys": [
        [0, {"stops": [{"pos": 0, "color": "#000000"}, {"pos": 1, "color": "#ffffff"}]}],
        [1, {"stops": [{"pos": 0, "color": "#000000"}, {"pos": 1, "color": "#ffffff"}]}],
        [2, {"stops": [{"pos": 0, "color": "#000000"}]}]]})"),
                      "layers[0].ramp.keys[2][1].stops: key 2 has 1 stops, the first key has 2 (every key ramp needs "
                      "the same stop count)");
    EXPECT_ONLY_ERROR(
        layerStyle(R"("ramp": {"driver": "time", "keys": [[0, {"stops": [{"pos": 0, "color": "#000000"}]}]],
                                   "stops": [{"pos": 0, "color": "#000000"}]})"),
        "layers[0].ramp: a ramp has either \"stops\" or \"driver\" and \"keys\" (a keyed ramp), not both");
    EXPECT_ONLY_ERROR(layerStyle(R"("ramp": {"driver": "time", "keys": [[0, {"stops": []}]]})"),
                      "layers[0].ramp.keys[0][1].stops: a ramp needs at least one stop");
    EXPECT_ONLY_ERROR(layerStyle(R"("ramp": {"keys": [[0, {"stops": [{"pos": 0, "color": "#000000"}]}]]})"),
                      "layers[0].ramp: missing required key \"driver\"");
    EXPECT_ONLY_ERROR(layerStyle(R"("ramp": {"driver": "time"})"), "layers[0].ramp: missing required key \"keys\"");
    EXPECT_ONLY_ERROR(
        layerStyle(R"("ramp": {"driver": "time", "keys": [[1, {"stops": [{"pos": 0, "color": "#000000"}]}],
                                                                          [1, {"stops": [{"pos": 0, "color": "#000000"}]}]]})"),
        "layers[0].ramp.keys[1][0]: 1 is not greater than the previous key's x (1); key x must strictly increase");
    EXPECT_ONLY_ERROR(layerStyle(R"("ramp": {"driver": "time", "keys": [[0, 5]]})"),
                      "layers[0].ramp.keys[0][1]: expected an object, got a number");
}

}  // namespace
}  // namespace primshade
