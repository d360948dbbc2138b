// The "lines" key of a style (SPEC §6b): reading every key, defaults, the round trip, and
// one clear error per malformed line set.
#include <gtest/gtest.h>

#include <string>

#include "primshade/core/error.hpp"
#include "primshade/core/line_schema.hpp"
#include "primshade/core/style_io.hpp"

namespace primshade {
namespace {

std::string withLines(const std::string& lines) {
    return R"({"primshade_style": 1, "layers": [], "lines": )" + lines + "}";
}

// The one message of a style that must not parse.
std::string onlyError(const std::string& text) {
    try {
        (void)parseStyle(text, "s.json");
    } catch (const StyleError& e) {
        EXPECT_EQ(e.errors().size(), 1u) << e.what();
        return e.errors().empty() ? "" : e.errors().front();
    }
    ADD_FAILURE() << "parsed: " << text;
    return "";
}

TEST(StyleLines, ReadsEveryKey) {
    const Style s = parseStyle(withLines(R"([
      {"name": "ink", "enabled": false, "kinds": ["crease", "silhouette", "border"], "crease_angle": 45,
       "width": {"driver": "depth", "keys": [[0, 4], [1, 1]], "interpolation": "smooth"}, "width_space": "world",
       "color": "#102030", "opacity": {"driver": "time", "keys": [[0, 0], [2, 1]]}, "taper": 0.25, "blend": "multiply"},
      {}])"));
    ASSERT_EQ(s.lines.size(), 2u);
    const LineSet& a = s.lines[0];
    EXPECT_EQ(a.name, "ink");
    EXPECT_FALSE(a.enabled);
    EXPECT_EQ(a.kinds, (std::vector<LineKind>{LineKind::Crease, LineKind::Silhouette, LineKind::Border}));
    EXPECT_TRUE(a.has(LineKind::Border));
    EXPECT_FALSE(a.has(LineKind::Material));
    EXPECT_EQ(a.creaseAngle, Param(45));
    ASSERT_NE(a.width.curve(), nullptr);
    EXPECT_EQ(a.width.curve()->driver, Driver::Depth);
    EXPECT_EQ(a.width.curve()->interpolation, Interpolation::Smooth);
    EXPECT_EQ(a.widthSpace, WidthSpace::World);
    EXPECT_EQ(a.color, (Color{0x10 / 255.0, 0x20 / 255.0, 0x30 / 255.0}));
    ASSERT_NE(a.opacity.curve(), nullptr);
    EXPECT_EQ(a.taper, Param(0.25));
    EXPECT_EQ(a.blend, BlendMode::Multiply);
    // Defaults.
    EXPECT_EQ(s.lines[1], LineSet{});
    EXPECT_EQ(LineSet{}.kinds, std::vector<LineKind>{LineKind::Silhouette});
    EXPECT_EQ(LineSet{}.creaseAngle, Param(60));
    EXPECT_EQ(LineSet{}.width, Param(2));
    EXPECT_EQ(LineSet{}.color, kBlack);
}

TEST(StyleLines, RoundTripsAndIsWrittenOnlyWhenPresent) {
    const Style s = parseStyle(withLines(R"([{"kinds": ["material", "intersection", "contour"],
        "width": {"driver": "facing", "keys": [[0, 1], [1, 3]], "interpolation": "constant"}, "color": [0.1, 0.2, 0.3],
        "taper": {"driver": "distance", "keys": [[1, 0], [5, 1]]}, "blend": "screen", "crease_angle": 120}])"));
    const std::string text = serializeStyle(s);
    EXPECT_EQ(parseStyle(text), s);
    EXPECT_NE(text.find("\"lines\""), std::string::npos);
    EXPECT_NE(text.find("\"width_space\": \"pixels\""), std::string::npos) << "every key is written";
    const Style none = parseStyle(R"({"primshade_style": 1, "layers": []})");
    EXPECT_EQ(serializeStyle(none).find("\"lines\""), std::string::npos);
    EXPECT_EQ(parseStyle(serializeStyle(none)), none);
}

TEST(StyleLines, EachMalformedLineSetIsOneClearError) {
    EXPECT_EQ(onlyError(withLines("{}")), "lines: expected an array of line sets, got an object");
    EXPECT_EQ(onlyError(withLines("[3]")), "lines[0]: expected an object, got a number");
    EXPECT_EQ(onlyError(withLines(R"([{"kinds": ["silhuette"]}])")),
              "lines[0].kinds[0]: \"silhuette\" is not one of silhouette, crease, border, material, intersection, "
              "contour (did you mean \"silhouette\"?)");
    EXPECT_EQ(onlyError(withLines(R"([{"kinds": ["crease", "crease"]}])")),
              "lines[0].kinds[1]: \"crease\" is listed twice");
    EXPECT_EQ(onlyError(withLines(R"([{"kinds": []}])")),
              "lines[0].kinds: needs at least one edge kind (silhouette, crease, border, material, intersection, "
              "contour)");
    EXPECT_EQ(onlyError(withLines(R"([{"width": -1}])")), "lines[0].width: -1 is outside [0, 1000]");
    EXPECT_EQ(onlyError(withLines(R"([{"taper": 2}])")), "lines[0].taper: 2 is outside [0, 1]");
    EXPECT_EQ(onlyError(withLines(R"([{"crease_angle": {"driver": "depth", "keys": [[0, 200]]}}])")),
              "lines[0].crease_angle.keys[0][1]: 200 is outside [0, 180]");
    EXPECT_EQ(onlyError(withLines(R"([{"opacity": {"driver": "light_facing", "keys": [[0, 1]]}}])")),
              "lines[0].opacity.driver: \"light_facing\" needs a light, and a line set has none (use depth, facing, "
              "time or distance)");
    EXPECT_EQ(onlyError(withLines(R"([{"widht": 2}])")), "lines[0]: unknown key \"widht\" (did you mean \"width\"?)");
    EXPECT_EQ(onlyError(withLines(R"([{"width_space": "screen"}])")),
              "lines[0].width_space: \"screen\" is not one of pixels, world");
    EXPECT_EQ(onlyError(withLines(R"([{"color": "black"}])")),
              "lines[0].color: \"black\" is not a colour (expected \"#rrggbb\" or [r, g, b] in [0, 1])");
}

TEST(StyleLines, MaterialStylesHaveNoLines) {
    const std::string inlineLines =
        R"({"primshade_style": 1, "layers": [], "materials": {"*": {"layers": [], "lines": []}}})";
    EXPECT_NE(onlyError(inlineLines).find("materials.*: unknown key \"lines\""), std::string::npos);
}

TEST(StyleLines, SchemaRowsAreTheReadersDomains) {
    for (const LineParamInfo& p : kLineParams) {
        const std::string key = p.key;
        EXPECT_NO_THROW((void)parseStyle(withLines("[{\"" + key + "\": " + std::to_string(p.max) + "}]"))) << key;
        EXPECT_THROW((void)parseStyle(withLines("[{\"" + key + "\": " + std::to_string(p.max + 1) + "}]")), StyleError)
            << key;
        LineSet set;
        EXPECT_EQ(&lineParam(set, p.id), &(set.*p.member));
    }
}

}  // namespace
}  // namespace primshade
