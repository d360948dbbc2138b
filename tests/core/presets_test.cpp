// loadStyleOrPreset: the one resolver of "builtin:<preset>" or a style file (CLI -s, Python
// Style.load, the editor's open).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "primshade/core/error.hpp"
#include "primshade/core/presets.hpp"
#include "primshade/core/style_io.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;

TEST(Presets, ResolvesBuiltinNamesAndFiles) {
    EXPECT_EQ(loadStyleOrPreset("builtin:comic"), parseStyle(*presetStyleJson("comic"), "builtin:comic"));
    const fs::path file = fs::path(testing::TempDir()) / "presets_test_style.json";
    saveStyle(loadStyleOrPreset("builtin:sunset"), file);
    EXPECT_EQ(loadStyleOrPreset(file.string()), loadStyleOrPreset("builtin:sunset"));
}

TEST(Presets, AnUnknownPresetListsThePresets) {
    try {
        (void)loadStyleOrPreset("builtin:nope");
        FAIL() << "builtin:nope loaded";
    } catch (const UnknownPresetError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("unknown preset \"nope\" (presets: ", 0), 0u) << what;
        EXPECT_NE(what.find("comic"), std::string::npos) << what;
    }
}

// Issue 17: `-s comic` (no such file) suggests builtin:comic; a real file of that name wins.
TEST(Presets, AMissingFileNamedLikeAPresetSuggestsIt) {
    const fs::path cwd = fs::current_path();
    const fs::path dir = fs::path(testing::TempDir()) / "presets_test_cwd";
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::current_path(dir);
    try {
        (void)loadStyleOrPreset("comic");
        ADD_FAILURE() << "comic loaded";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), "comic: no such file (did you mean builtin:comic?)");
    }
    EXPECT_THROW((void)loadStyleOrPreset("not-a-preset"), Error);
    { std::ofstream(dir / "comic") << *presetStyleJson("wrapped"); }
    EXPECT_EQ(loadStyleOrPreset("comic").name, loadStyleOrPreset("builtin:wrapped").name);
    fs::current_path(cwd);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace primshade
