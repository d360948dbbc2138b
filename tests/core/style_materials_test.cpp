// SPEC §4c in style files: "base": "material", a layer's "tint", and "materials" (globs in
// the file's order, inline styles and style files relative to the style), their errors and
// round trips.
#include <gtest/gtest.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "primshade/core/error.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/style.hpp"
#include "primshade/core/style_io.hpp"
#include "style_test_util.hpp"

namespace primshade {
namespace {

using namespace style_test;

void writeText(const fs::path& path, const std::string& text) {
    fs::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << text;
}

const std::string kMaterialLayer = R"({"layers": [{"light": {"direction": [0, 1, 0]}, "tint": 1}]})";

TEST(MaterialGlob, Matches) {
    EXPECT_TRUE(materialGlobMatch("Hair*", "Hair"));
    EXPECT_TRUE(materialGlobMatch("Hair*", "Hair.001"));
    EXPECT_FALSE(materialGlobMatch("Hair*", "hair"));  // case-sensitive
    EXPECT_FALSE(materialGlobMatch("Hair*", "MyHair"));
    EXPECT_TRUE(materialGlobMatch("*Hair*", "MyHair.001"));
    EXPECT_TRUE(materialGlobMatch("Skin", "Skin"));
    EXPECT_FALSE(materialGlobMatch("Skin", "Skin2"));
    EXPECT_TRUE(materialGlobMatch("Mat_??", "Mat_07"));
    EXPECT_FALSE(materialGlobMatch("Mat_??", "Mat_7"));
    EXPECT_TRUE(materialGlobMatch("*", ""));
    EXPECT_TRUE(materialGlobMatch("a*b*c", "aXXbYYbc"));
    EXPECT_FALSE(materialGlobMatch("a*b*c", "aXXbYYb"));
    EXPECT_TRUE(materialGlobMatch("**x", "x"));
    EXPECT_FALSE(materialGlobMatch("", "x"));
}

TEST(StyleMaterials, BaseMaterialAndTintReadAndRoundTrip) {
    const Style style = parseStyle(layerStyle(R"("tint": 0.25)").insert(1, R"("base": "material", )"));
    EXPECT_TRUE(style.baseFromMaterial);
    EXPECT_EQ(style.base, kBlack);
    EXPECT_EQ(style.layers.at(0).tint, Param(0.25));
    expectRoundTrip(style);
    const std::string text = serializeStyle(style);
    EXPECT_NE(text.find("\"base\": \"material\""), std::string::npos) << text;
    EXPECT_NE(text.find("\"opacity\": 1,\n      \"tint\": 0.25,\n      \"light\""), std::string::npos) << text;
    // tint takes a curve like every numeric parameter, checked against [0, 1].
    const Layer driven = parseLayer(R"("tint": {"driver": "facing", "keys": [[0, 1], [1, 0]]})");
    ASSERT_NE(driven.tint.curve(), nullptr);
    EXPECT_EQ(driven.tint.curve()->driver, Driver::Facing);
    EXPECT_ONLY_ERROR(layerStyle(R"("tint": 1.5)"), "layers[0].tint: 1.5 is outside [0, 1]");
    EXPECT_ONLY_ERROR(layerStyle(R"("tint": {"driver": "depth", "keys": [[0, -0.5]]})"),
                      "layers[0].tint.keys[0][1]: -0.5 is outside [0, 1]");
}

TEST(StyleMaterials, InlineStylesKeepTheFilesOrder) {
    const Style style = parseStyle(topStyle(R"("materials": {"Z*": )" + kMaterialLayer + R"(, "A*": {"layers": []},
        "*": {"base": "material", "layers": []}})"));
    ASSERT_EQ(style.materials.size(), 3u);
    EXPECT_EQ(style.materials[0].pattern, "Z*");  // the file's order, not sorted
    EXPECT_EQ(style.materials[1].pattern, "A*");
    EXPECT_EQ(style.materials[2].pattern, "*");
    EXPECT_TRUE(style.materials[0].path.empty());
    EXPECT_EQ(style.materials[0].style.layers.at(0).tint, Param(1));
    EXPECT_TRUE(style.materials[2].style.baseFromMaterial);
    // First match wins; "*" catches the rest.
    EXPECT_EQ(materialStyleFor(style, "Zebra"), &style.materials[0]);
    EXPECT_EQ(materialStyleFor(style, "Apple"), &style.materials[1]);
    EXPECT_EQ(materialStyleFor(style, "Other"), &style.materials[2]);
    expectRoundTrip(style);
    const std::string text = serializeStyle(style);
    EXPECT_LT(text.find("\"Z*\""), text.find("\"A*\"")) << text;
    // A style without materials writes no "materials".
    EXPECT_EQ(serializeStyle(parseStyle(topStyle(""))).find("materials"), std::string::npos);
}

TEST(StyleMaterials, FilesAreRelativeToTheStyleAndRoundTrip) {
    const fs::path dir = freshTempDir("materials_files");
    writeText(dir / "skin.json", R"({"primshade_style": 1, "name": "skin", "background": "#000000",
        "blend_space": "linear", "layers": [{"light": {"direction": [1, 0, 0]}, "tint": 0.5}]})");
    writeText(dir / "sub" / "hair.json", R"({"primshade_style": 1, "name": "hair", "base": "material", "layers": []})");
    writeText(dir / "main.json", R"({"primshade_style": 1, "layers": [],
        "materials": {"Hair*": "sub/hair.json", "Skin": "skin.json", "Eyes": {"layers": []}}})");
    const Style style = loadStyle(dir / "main.json");
    ASSERT_EQ(style.materials.size(), 3u);
    EXPECT_EQ(style.materials[0].path, "sub/hair.json");
    EXPECT_EQ(style.materials[0].style.name, "hair");
    EXPECT_TRUE(style.materials[0].style.baseFromMaterial);
    EXPECT_EQ(style.materials[1].style.layers.at(0).tint, Param(0.5));
    EXPECT_EQ(style.materials[1].style.blendSpace, BlendSpace::Linear);  // kept, not used (the top level's)
    // load(save(s)) == s, saved next to the files it names.
    saveStyle(style, dir / "saved.json");
    EXPECT_EQ(loadStyle(dir / "saved.json"), style);
    EXPECT_NE(readAll(dir / "saved.json").find("\"Skin\": \"skin.json\""), std::string::npos);
    // parseStyle with a folder reads the same.
    EXPECT_EQ(parseStyle(readAll(dir / "main.json"), "main.json", dir), style);
    fs::remove_all(dir);
}

TEST(StyleMaterials, FileErrorsNameTheEntry) {
    const fs::path dir = freshTempDir("materials_errors");
    writeText(dir / "nested.json", R"({"primshade_style": 1, "layers": [], "materials": {"x": "nested.json"}})");
    writeText(dir / "broken.json", R"({"primshade_style": 1, "layers": [{"cutoff": 200}]})");
    const auto errorsIn = [&](const std::string& materials) {
        writeText(dir / "main.json", R"({"primshade_style": 1, "layers": [], "materials": )" + materials + "}");
        try {
            loadStyle(dir / "main.json");
        } catch (const StyleError& e) {
            EXPECT_EQ(e.file(), (dir / "main.json").string());
            return joined(e.errors());
        }
        return std::string("(parsed)");
    };
    EXPECT_EQ(errorsIn(R"({"Skin": "nested.json"})"),
              "materials.Skin: in \"nested.json\": materials: a material's style file cannot have per-material styles "
              "of its own\n");
    EXPECT_EQ(errorsIn(R"({"Skin": "broken.json"})"),
              "materials.Skin: in \"broken.json\": layers[0]: missing required key \"light\"; layers[0].cutoff: 200 is "
              "outside [0.01, 180]\n");
    const std::string missing = errorsIn(R"({"Skin": "missing.json"})");
    EXPECT_EQ(missing.rfind("materials.Skin: " + (dir / "missing.json").string(), 0), 0u) << missing;
    EXPECT_EQ(errorsIn(R"({"Skin": ""})"),
              "materials.Skin: an empty file name (give a style file path relative to "
              "this style, or a style object)\n");
    fs::remove_all(dir);
}

TEST(StyleMaterials, MalformedEntriesAreErrors) {
    EXPECT_ONLY_ERROR(topStyle(R"("materials": [])"),
                      "materials: expected an object {\"GLOB\": a style or a style file, ...}, got an array");
    EXPECT_ONLY_ERROR(topStyle(R"("materials": {"Skin": 3})"),
                      "materials.Skin: expected a style object or a style file path (a string), got a number");
    EXPECT_ONLY_ERROR(topStyle(R"("materials": {"": {"layers": []}})"),
                      "materials.: an empty glob matches no material name (use \"*\" for every material)");
    EXPECT_ONLY_ERROR(topStyle(R"("materials": {"Skin": {"layers": [], "background": "#000000"}})"),
                      "materials.Skin.background: a material's style takes the top-level style's background and "
                      "blend_space (remove it here)");
    EXPECT_ONLY_ERROR(topStyle(R"("materials": {"Skin": {"layers": [], "blend_space": "linear"}})"),
                      "materials.Skin.blend_space: a material's style takes the top-level style's background and "
                      "blend_space (remove it here)");
    EXPECT_ONLY_ERROR(topStyle(R"("materials": {"Skin": {"layers": [], "materials": {}}})"),
                      "materials.Skin.materials: a material's style cannot have per-material styles of its own");
    EXPECT_ONLY_ERROR(topStyle(R"("materials": {"Skin": {"name": "x"}})"),
                      "materials.Skin: missing required key \"layers\"");
    EXPECT_ONLY_ERROR(topStyle(R"("materials": {"Skin": {"layers": [], "lyers": []}})"),
                      "materials.Skin: unknown key \"lyers\" (did you mean \"layers\"?)");
    EXPECT_ONLY_ERROR(
        topStyle(R"("materials": {"Skin": {"layers": [{"light": {"direction": [0, 0, 1]}, "tint": 2}]}})"),
        "materials.Skin.layers[0].tint: 2 is outside [0, 1]");
    EXPECT_STYLE_ERROR(topStyle(R"("materials": {"Skin": {"layers": []}, "Skin": {"layers": []}})"),
                       "materials: duplicate key \"Skin\"");
    EXPECT_ONLY_ERROR(topStyle(R"("materials": {"Skin": {"primshade_style": 2, "layers": []}})"),
                      "materials.Skin.primshade_style: format version 2 was written by a newer primshade (this one "
                      "reads version 1)");
}

TEST(StyleMaterials, FramesPerMaterial) {
    Style style = parseStyle(topStyle(R"("blend_space": "linear", "background": "#102030", "materials": {
        "Hair*": {"base": "#ff0000", "layers": [{"light": {"direction": [0, 0, 1]}, "tint": 0.5}]},
        "Skin": {"base": "material", "layers": []}})"));
    FrameContext ctx;
    const FrameSet set = resolveFrames(style, {"Body", "Skin", "Hair.001", "Hair.002"}, ctx);
    ASSERT_EQ(set.styles.size(), 3u);  // the top level, then the styles in first use's order
    EXPECT_EQ(set.styleOfMaterial, (std::vector<std::int32_t>{0, 1, 2, 2}));
    EXPECT_EQ(set.styleFor(3), 2u);
    EXPECT_EQ(set.styleFor(4), 0u);  // no such material: the top level
    EXPECT_EQ(set.styleFor(-1), 0u);
    EXPECT_EQ(set.styles[1].baseFromAlbedo, 1);
    EXPECT_TRUE(set.styles[1].needsAlbedo);
    EXPECT_EQ(set.styles[2].layers.at(0).tint, 0.5f);
    EXPECT_TRUE(set.styles[2].needsAlbedo);
    EXPECT_FALSE(set.styles[0].needsAlbedo);
    for (const FrameUniforms& f : set.styles) {  // the top level's background and blend space
        EXPECT_EQ(f.blendSpace, static_cast<std::int32_t>(BlendSpace::Linear));
        EXPECT_EQ(f.background[0], set.styles[0].background[0]);
        EXPECT_EQ(f.background[2], set.styles[0].background[2]);
    }
    EXPECT_EQ(set.styles[2].base[0], 1.0f);  // #ff0000 decoded (linear)
    // A material style's frame errors name it.
    style.materials[0].style.layers[0].cutoff = Curve{Driver::Distance, {{0, 90}}, Interpolation::Linear};
    try {
        resolveFrames(style, {"Hair"}, ctx);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()),
                  "materials.Hair*.layers[0].cutoff: the \"distance\" driver needs a camera (renders only)");
    }
    EXPECT_NO_THROW(resolveFrames(style, {"Body"}, ctx));  // an unused material style is not resolved
}

}  // namespace
}  // namespace primshade
