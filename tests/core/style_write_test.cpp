// Style files (SPEC §8): the canonical writer, the round trip (per field and randomised),
// atomic saving and the presets in styles/.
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
// Serialisation

TEST(StyleSerialize, WritesEveryKeyInSpecOrder) {
    Style style;
    style.layers.emplace_back();
    const std::string text = serializeStyle(style);
    const std::vector<std::string> keys{
        "\"primshade_style\"", "\"name\"",       "\"base\"",        "\"background\"", "\"blend_space\"",
        "\"curvature\"",       "\"source\"",     "\"scale\"",       "\"layers\"",     "\"name\"",
        "\"enabled\"",         "\"blend\"",      "\"opacity\"",     "\"light\"",      "\"direction\"",
        "\"space\"",           "\"color\"",      "\"specularity\"", "\"extent\"",     "\"cutoff\"",
        "\"falloff\"",         "\"anisotropy\"", "\"enhancement\"", "\"transition\"", "\"ramp\"",
        "\"stops\"",           "\"pos\"",        "\"color\"",       "\"alpha\"",      "\"interpolation\"",
        "\"domain\"",          "\"offset\"",     "\"slope\""};
    std::size_t at = 0;
    for (const std::string& key : keys) {
        const std::size_t found = text.find(key, at);
        ASSERT_NE(found, std::string::npos) << key << " missing or out of order in\n" << text;
        at = found + key.size();
    }
    EXPECT_EQ(text.find("depth_range"), std::string::npos);  // absent stays absent
    EXPECT_EQ(text.find("anchor"), std::string::npos);
    EXPECT_EQ(text.back(), '\n');
    EXPECT_EQ(text.rfind("{\n  \"primshade_style\": 1,\n", 0), 0u) << text;  // 2-space indent
    EXPECT_NE(text.find("\"background\": \"#ffffff\""), std::string::npos);
    EXPECT_NE(text.find("\"direction\": [0, 0, 1]"), std::string::npos);
}

TEST(StyleSerialize, ColoursAsHexOnlyWhenExact) {
    Style style;
    style.base = Color{1, 128 / 255.0, 0};
    style.background.color = Color{0.5, 0.5, 0.5};
    const std::string text = serializeStyle(style);
    EXPECT_NE(text.find("\"base\": \"#ff8000\""), std::string::npos) << text;
    EXPECT_NE(text.find("\"background\": [0.5, 0.5, 0.5]"), std::string::npos) << text;
    expectRoundTrip(style);
    // Every 8-bit value reads back to the same double.
    for (int k = 0; k < 256; ++k) {
        Style s;
        s.base = Color{k / 255.0, (255 - k) / 255.0, 1};
        expectRoundTrip(s);
        EXPECT_NE(serializeStyle(s).find("\"base\": \"#"), std::string::npos);
    }
}

TEST(StyleSerialize, NumbersRoundTripExactly) {
    Style style;
    style.curvature.scale = 0.1 + 0.2;
    style.depthRange = DepthRange{1.0 / 3.0, 1e300};
    Layer layer;
    layer.extent = std::nextafter(180.0, 0.0);
    layer.cutoff = 0.01;
    layer.transition = -0.0;
    layer.anisotropy = -0.999;
    layer.light.direction = Vec3d{5e-324, -1.7976931348623157e308, 2.2250738585072014e-308};
    style.layers.push_back(layer);
    expectRoundTrip(style);
    const Style back = parseStyle(serializeStyle(style));
    EXPECT_TRUE(std::signbit(back.layers[0].transition.constant()));
}

// A random valid style: every enum, params and curves, keyed ramps, exact and inexact
// colours, awkward doubles and names.
class RandomStyles {
public:
    explicit RandomStyles(std::uint64_t seed) : rng_(seed) {}

    Style style() {
        Style s;
        s.name = name();
        s.base = color();
        s.background.transparent = coin(0.3);
        s.background.color = s.background.transparent ? kWhite : color();
        s.blendSpace = coin(0.5) ? BlendSpace::Srgb : BlendSpace::Linear;
        s.curvature.source = coin(0.5) ? CurvatureSource::Object : CurvatureSource::Screen;
        s.curvature.scale = number(-100, 100);
        if (coin(0.4)) {
            const double nearValue = coin(0.3) ? 0.0 : number(0, 50);
            s.depthRange = DepthRange{nearValue, nearValue + number(1e-6, 100)};
        }
        const int layers = integer(0, 8);
        for (int i = 0; i < layers; ++i) {
            s.layers.push_back(layer());
        }
        return s;
    }

private:
    bool coin(double p) { return std::bernoulli_distribution(p)(rng_); }
    int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }

    // Within [lo, hi]: the ends, integers, short decimals and full-precision doubles.
    double number(double lo, double hi) {
        switch (integer(0, 5)) {
            case 0: return lo;
            case 1: return hi;
            case 2: return std::clamp(std::round(std::uniform_real_distribution<double>(lo, hi)(rng_)), lo, hi);
            case 3:
                return std::clamp(std::round(std::uniform_real_distribution<double>(lo, hi)(rng_) * 100) / 100, lo, hi);
            default: return std::uniform_real_distribution<double>(lo, hi)(rng_);
        }
    }

    std::string name() {
        static const std::vector<std::string> parts{"",
                                                    "key",
                                                    "rim light",
                                                    "\"quoted\"",
                                                    "back\\slash",
                                                    "tab\t",
                                                    "\xc3\xa9t\xc3\xa9",
                                                    "\xe6\xbc\xa2\xe5\xad\x97",
                                                    "\xf0\x9f\x8e\xa8",
                                                    "line\nbreak",
                                                    "\x01"};
        std::string out;
        const int n = integer(0, 3);
        for (int i = 0; i < n; ++i) {
            out += parts[static_cast<std::size_t>(integer(0, static_cast<int>(parts.size()) - 1))];
        }
        return out;
    }

    Color color() {
        if (coin(0.5)) {
            return Color{integer(0, 255) / 255.0, integer(0, 255) / 255.0, integer(0, 255) / 255.0};
        }
        return Color{number(0, 1), number(0, 1), number(0, 1)};
    }

    template <typename E>
    E pick(std::initializer_list<E> values) {
        return *(values.begin() + integer(0, static_cast<int>(values.size()) - 1));
    }

    Driver driver(bool allowLightFacing = true) {
        while (true) {
            const Driver d = pick({Driver::Time, Driver::Depth, Driver::Facing, Driver::LightFacing, Driver::Distance});
            if (allowLightFacing || d != Driver::LightFacing) {
                return d;
            }
        }
    }

    Interpolation interpolation() {
        return pick({Interpolation::Linear, Interpolation::Smooth, Interpolation::Constant});
    }

    std::vector<double> increasingX(int count) {
        std::vector<double> xs;
        double x = number(-10, 10);
        for (int i = 0; i < count; ++i) {
            xs.push_back(x);
            // Sometimes the next representable double: the tightest strictly increasing keys.
            const double next = coin(0.2) ? std::nextafter(x, 1e300) : x + number(1e-3, 5);
            x = std::max(next, std::nextafter(x, 1e300));
        }
        return xs;
    }

    Param param(double lo, double hi, bool allowLightFacing = true) {
        if (coin(0.6)) {
            return Param(number(lo, hi));
        }
        Curve curve;
        curve.driver = driver(allowLightFacing);
        curve.interpolation = interpolation();
        for (const double x : increasingX(integer(1, 6))) {
            curve.keys.push_back({x, number(lo, hi)});
        }
        return Param(curve);
    }

    Ramp ramp(int stops) {
        Ramp r;
        r.stops.clear();
        std::vector<double> positions;
        for (int i = 0; i < stops; ++i) {
            positions.push_back(number(0, 1));
        }
        std::sort(positions.begin(), positions.end());
        for (const double pos : positions) {
            r.stops.push_back({pos, color(), coin(0.5) ? 1.0 : number(0, 1)});
        }
        r.interpolation = interpolation();
        r.domain = coin(0.5) ? RampDomain::Cutoff : RampDomain::Full;
        r.offset = coin(0.5) ? 0.0 : number(-2, 2);
        r.slope = coin(0.5) ? 1.0 : number(-5, 5);
        return r;
    }

    RampParam rampParam() {
        const int stops = integer(1, 6);
        if (coin(0.7)) {
            return ramp(stops);
        }
        RampCurve curve;
        curve.driver = driver();
        curve.interpolation = interpolation();
        for (const double x : increasingX(integer(1, 4))) {
            curve.keys.push_back({x, ramp(stops)});
        }
        return curve;
    }

    Vec3d vec3(double scale) {
        while (true) {
            Vec3d v{number(-scale, scale), number(-scale, scale), number(-scale, scale)};
            if (v[0] != 0 || v[1] != 0 || v[2] != 0) {
                return v;
            }
        }
    }

    Light light() {
        Light l;
        if (coin(0.5)) {
            l.direction = vec3(1);
        } else {
            l.direction = AzimuthElevation{param(-720, 720, false), param(-90, 90, false)};
        }
        l.space = pick({LightSpace::View, LightSpace::World, LightSpace::Object});
        l.color = color();
        if (coin(0.2)) {
            l.anchor = LightAnchor{vec3(100), std::nullopt, std::nullopt};
            if (coin(0.5)) {
                l.anchor->normal = vec3(1);
                if (coin(0.5)) {
                    l.anchor->tangent = vec3(1);
                }
            }
        }
        return l;
    }

    Layer layer() {
        Layer l;
        l.name = name();
        l.enabled = coin(0.8);
        l.blend = pick({BlendMode::Over, BlendMode::Add, BlendMode::Multiply, BlendMode::Screen, BlendMode::Lighten,
                        BlendMode::Darken});
        l.opacity = param(0, 1);
        l.light = light();
        l.specularity = param(0, 1);
        l.extent = param(-180, 180);
        l.cutoff = param(0.01, 180);
        l.falloff = param(0, 180);
        l.anisotropy = param(-0.999, 0.999);
        l.enhancement = param(-180, 180);
        l.transition = param(-1000, 1000);
        l.ramp = rampParam();
        return l;
    }

    std::mt19937_64 rng_;
};

TEST(StyleRoundTrip, RandomStyles) {
    RandomStyles random(20240611);
    for (int i = 0; i < 400; ++i) {
        const Style style = random.style();
        SCOPED_TRACE("random style " + std::to_string(i));
        expectRoundTrip(style);
        if (HasFailure()) {
            break;
        }
    }
}

// What fuzz/fuzz_style.cpp checks, on its seed corpus: a style that parses round-trips
// (canonical text accepted, same value, same text again); one that does not is a clean
// StyleError.
TEST(StyleRoundTrip, FuzzCorpus) {
    int valid = 0;
    for (const auto& entry : fs::directory_iterator(kSourceDir / "fuzz" / "corpus" / "style")) {
        SCOPED_TRACE(entry.path().filename().string());
        Style style;
        try {
            style = parseStyle(readAll(entry.path()), entry.path().string());
        } catch (const StyleError& e) {
            EXPECT_FALSE(e.errors().empty());
            continue;
        }
        expectRoundTrip(style);
        ++valid;
    }
    EXPECT_GE(valid, 4);
}

// ---------------------------------------------------------------------------------------
// Files

TEST(StyleFile, SaveAndLoad) {
    const fs::path dir = freshTempDir("save");
    Style style = parseStyle(topStyle(R"("name": "saved", "base": [0.1, 0.2, 0.3])"));
    saveStyle(style, dir / "a.json");
    EXPECT_EQ(loadStyle(dir / "a.json"), style);
    EXPECT_EQ(readAll(dir / "a.json"), serializeStyle(style));
    fs::remove_all(dir);
}

TEST(StyleFile, FailedSaveLeavesNoFile) {
    const fs::path dir = freshTempDir("failed");
    const fs::path target = dir / "missing" / "a.json";
    EXPECT_THROW(saveStyle(Style{}, target), Error);
    EXPECT_FALSE(fs::exists(target));
    EXPECT_FALSE(fs::exists(dir / "missing"));
    EXPECT_TRUE(fs::is_empty(dir));
    // Saving onto a folder fails and leaves it alone.
    fs::create_directories(dir / "folder.json");
    EXPECT_THROW(saveStyle(Style{}, dir / "folder.json"), Error);
    EXPECT_TRUE(fs::is_directory(dir / "folder.json"));
    fs::remove(dir / "folder.json");
    EXPECT_TRUE(fs::is_empty(dir));
    fs::remove_all(dir);
}

TEST(StyleFile, ExistingFileIsReplacedCompletely) {
    const fs::path dir = freshTempDir("replace");
    const fs::path target = dir / "style.json";
    // A long old file: a partial overwrite would leave its tail behind.
    Style big;
    for (int i = 0; i < 40; ++i) {
        big.layers.emplace_back();
        big.layers.back().name = "layer " + std::to_string(i);
    }
    saveStyle(big, target);
    const Style small = parseStyle(topStyle(R"("name": "small")"));
    saveStyle(small, target);
    EXPECT_EQ(readAll(target), serializeStyle(small));
    EXPECT_EQ(loadStyle(target), small);
    // No temporaries are left next to it.
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) {
        ++files;
    }
    EXPECT_EQ(files, 1u);
    fs::remove_all(dir);
}

TEST(StyleFile, LoadErrorsNameTheFile) {
    const fs::path dir = freshTempDir("load");
    {
        std::ofstream out(dir / "bad.json");
        out << R"({"primshade_style": 1, "layers": [{"light": {"direction": [0, 0, 1]}, "cutoff": 200}]})";
    }
    try {
        loadStyle(dir / "bad.json");
        FAIL();
    } catch (const StyleError& e) {
        EXPECT_EQ(e.file(), (dir / "bad.json").string());
        EXPECT_EQ(std::string(e.what()),
                  (dir / "bad.json").string() + ": layers[0].cutoff: 200 is outside [0.01, 180]");
    }
    EXPECT_THROW(loadStyle(dir / "missing.json"), Error);
    fs::remove_all(dir);
}

TEST(StyleFile, RejectsFilesOverTheSizeLimit) {
    const fs::path dir = freshTempDir("big");
    {
        std::ofstream out(dir / "big.json", std::ios::binary);
        out << topStyle("\"name\": \"" + std::string(limits::kMaxStyleFileBytes, 'x') + "\"");
    }
    try {
        loadStyle(dir / "big.json");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("more than the limit"), std::string::npos) << e.what();
    }
    fs::remove_all(dir);
}

// Every bad style under tests/data/styles/ fails with the error its name promises.
TEST(StyleFile, BadStyleFiles) {
    const fs::path dir = kSourceDir / "tests" / "data" / "styles";
    ASSERT_TRUE(fs::is_directory(dir));
    const std::vector<std::pair<std::string, std::string>> cases{
        {"comments.json", "invalid JSON"},
        {"duplicate_key.json", "layers[0].light: duplicate key \"space\""},
        {"newer_version.json", "written by a newer primshade"},
        {"many_problems.json", "layers[1].light: unknown key \"colr\" (did you mean \"color\"?)"},
    };
    for (const auto& [file, needle] : cases) {
        try {
            loadStyle(dir / file);
            ADD_FAILURE() << file << " loaded";
        } catch (const StyleError& e) {
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << file << ": " << e.what();
        }
    }
}

// ---------------------------------------------------------------------------------------
// The presets: every file in styles/ validates and round-trips.

TEST(Presets, EveryStyleLoadsAndRoundTrips) {
    const fs::path dir = kSourceDir / "styles";
    std::size_t count = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        if (entry.path().extension() != ".json") {
            continue;
        }
        ++count;
        SCOPED_TRACE(entry.path().string());
        Style style;
        try {
            style = loadStyle(entry.path());
        } catch (const Error& e) {
            ADD_FAILURE() << e.what();
            continue;
        }
        EXPECT_FALSE(style.name.empty());
        EXPECT_FALSE(style.layers.empty());
        expectRoundTrip(style);
    }
    EXPECT_GE(count, 4u);
}

// docs/STYLE_FORMAT.md's complete example is styles/default.json.
TEST(Presets, DocumentedExampleIsTheDefault) {
    const std::string doc = readAll(kSourceDir / "docs" / "STYLE_FORMAT.md");
    const std::size_t section = doc.find("## Complete example");
    ASSERT_NE(section, std::string::npos);
    const std::size_t begin = doc.find("```json\n", section);
    ASSERT_NE(begin, std::string::npos);
    const std::size_t end = doc.find("```", begin + 8);
    ASSERT_NE(end, std::string::npos);
    EXPECT_EQ(parseStyle(doc.substr(begin + 8, end - begin - 8), "STYLE_FORMAT.md"),
              loadStyle(kSourceDir / "styles" / "default.json"));
}

TEST(Presets, DefaultIsAnIllustrationLook) {
    const Style style = loadStyle(kSourceDir / "styles" / "default.json");
    ASSERT_GE(style.layers.size(), 4u);
    bool toonBands = false;
    bool highlight = false;
    bool enhanced = false;
    bool viewOrWorldRim = false;
    for (const Layer& layer : style.layers) {
        if (const Ramp* ramp = std::get_if<Ramp>(&layer.ramp)) {
            toonBands = toonBands || (ramp->interpolation == Interpolation::Constant && ramp->stops.size() >= 2);
        }
        highlight = highlight || (layer.specularity == Param(1) && layer.falloff.isConstant() &&
                                  layer.cutoff.isConstant() && layer.falloff.constant() >= layer.cutoff.constant());
        enhanced = enhanced || !(layer.enhancement == Param(0));
        viewOrWorldRim = viewOrWorldRim || layer.blend == BlendMode::Add || layer.blend == BlendMode::Screen;
    }
    EXPECT_TRUE(toonBands);
    EXPECT_TRUE(highlight);
    EXPECT_TRUE(enhanced);
    EXPECT_TRUE(viewOrWorldRim);
}

}  // namespace
}  // namespace primshade
