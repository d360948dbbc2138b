// Every style limit of limits.hpp, checked at the limit (accepted) and one past it
// (rejected with the documented message), in one place: the contract of docs/LIMITS.md.
// Some limits are also covered next to their feature in tests/core/style_errors_test.cpp; this file is
// the checklist that each constant is enforced where the table says.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "primshade/core/error.hpp"
#include "primshade/core/limits.hpp"
#include "primshade/core/style_io.hpp"

namespace primshade {
namespace {

const std::string kLight = R"("light": {"direction": [0, 0, 1]})";
const std::string kStop = R"({"pos": 0, "color": "#000000"})";

std::string styleWithLayers(const std::string& layers) {
    return R"({"primshade_style": 1, "layers": [)" + layers + "]}";
}
std::string styleWithLayer(const std::string& members) { return styleWithLayers("{" + members + ", " + kLight + "}"); }

// The joined message of the StyleError parseStyle throws; "" when it parses.
std::string errorOf(const std::string& json) {
    try {
        (void)parseStyle(json, "limits.json");
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

#define EXPECT_REJECTED(json, needle)                                                   \
    do {                                                                                \
        const std::string message_ = errorOf(json);                                     \
        EXPECT_NE(message_.find(needle), std::string::npos) << "message: " << message_; \
    } while (false)

std::string repeated(std::size_t n, const std::string& item) {
    std::string s;
    for (std::size_t i = 0; i < n; ++i) {
        s += (i ? ", " : "") + item;
    }
    return s;
}

std::string stops(std::size_t n) {
    std::string s;
    for (std::size_t i = 0; i < n; ++i) {
        s += std::string(i ? ", " : "") + R"({"pos": )" + std::to_string(static_cast<double>(i) / 4096.0) +
             R"(, "color": "#000000"})";
    }
    return s;
}

std::string curveKeys(std::size_t n) {
    std::string s;
    for (std::size_t i = 0; i < n; ++i) {
        s += std::string(i ? ", " : "") + "[" + std::to_string(i) + ", 10]";
    }
    return s;
}

TEST(Limits, LayerCount) {
    const std::string layer = "{" + kLight + "}";
    EXPECT_EQ(parseStyle(styleWithLayers(repeated(limits::kMaxLayers, layer))).layers.size(), limits::kMaxLayers);
    EXPECT_REJECTED(styleWithLayers(repeated(limits::kMaxLayers + 1, layer)),
                    "layers: has 65 layers, more than the limit of 64");
}

TEST(Limits, RampStops) {
    EXPECT_EQ(errorOf(styleWithLayer(R"("ramp": {"stops": [)" + stops(limits::kMaxRampStops) + "]}")), "");
    EXPECT_REJECTED(styleWithLayer(R"("ramp": {"stops": [)" + stops(limits::kMaxRampStops + 1) + "]}"),
                    "layers[0].ramp.stops: has 65 stops, more than the limit of 64");
}

TEST(Limits, RampStopsInsideAKeyedRamp) {
    const std::string json = styleWithLayer(R"("ramp": {"driver": "time", "keys": [[0, {"stops": [)" +
                                            stops(limits::kMaxRampStops + 1) + "]}]]}");
    EXPECT_REJECTED(json, "more than the limit of 64");
}

TEST(Limits, CurveKeys) {
    EXPECT_EQ(
        errorOf(styleWithLayer(R"("cutoff": {"driver": "time", "keys": [)" + curveKeys(limits::kMaxCurveKeys) + "]}")),
        "");
    EXPECT_REJECTED(
        styleWithLayer(R"("cutoff": {"driver": "time", "keys": [)" + curveKeys(limits::kMaxCurveKeys + 1) + "]}"),
        "layers[0].cutoff.keys: has 4097 keys, more than the limit of 4096");
}

TEST(Limits, KeyedRampKeys) {
    std::string keys;
    for (std::size_t i = 0; i <= limits::kMaxCurveKeys; ++i) {
        keys += std::string(i ? ", " : "") + "[" + std::to_string(i) + R"(, {"stops": [)" + kStop + "]}]";
    }
    EXPECT_REJECTED(styleWithLayer(R"("ramp": {"driver": "time", "keys": [)" + keys + "]}"),
                    "has 4097 keys, more than the limit of 4096");
}

TEST(Limits, JsonDepth) {
    const std::string deep = std::string(limits::kMaxJsonDepth + 1, '[') + std::string(limits::kMaxJsonDepth + 1, ']');
    EXPECT_REJECTED(R"({"primshade_style": 1, "layers": [], "name": )" + deep + "}",
                    "nesting is deeper than the limit of 64 levels");
    // Far past the limit: rejected the same way (no stack exhaustion in the parser).
    const std::string abyss(1 << 20, '[');
    EXPECT_REJECTED(R"({"primshade_style": 1, "layers": )" + abyss, "nesting is deeper than the limit of 64");
}

TEST(Limits, StyleNameLength) {
    const auto named = [](std::size_t n) {
        return R"({"primshade_style": 1, "layers": [], "name": ")" + std::string(n, 'n') + "\"}";
    };
    EXPECT_EQ(parseStyle(named(limits::kMaxNameLength)).name.size(), limits::kMaxNameLength);
    EXPECT_REJECTED(named(limits::kMaxNameLength + 1),
                    "name: the name is 4097 bytes long, more than the limit of 4096");
}

TEST(Limits, LayerNameLength) {
    EXPECT_EQ(parseStyle(styleWithLayer("\"name\": \"" + std::string(limits::kMaxNameLength, 'l') + "\""))
                  .layers.at(0)
                  .name.size(),
              limits::kMaxNameLength);
    EXPECT_REJECTED(styleWithLayer("\"name\": \"" + std::string(limits::kMaxNameLength + 1, 'l') + "\""),
                    "layers[0].name: the name is 4097 bytes long, more than the limit of 4096");
}

TEST(Limits, NameLengthCountsBytesNotCharacters) {
    // 2049 two-byte characters (é) = 4098 bytes.
    std::string name;
    for (int i = 0; i < 2049; ++i) {
        name += "\xc3\xa9";
    }
    EXPECT_REJECTED(R"({"primshade_style": 1, "layers": [], "name": ")" + name + "\"}", "more than the limit of 4096");
}

TEST(Limits, StyleTextSize) {
    const std::string big =
        R"({"primshade_style": 1, "layers": [], "name": ")" + std::string(limits::kMaxStyleFileBytes, 'a') + "\"}";
    EXPECT_REJECTED(big, "more than the limit of 16777216");
}

TEST(Limits, StyleFileSizeIsCheckedBeforeReading) {
    const std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("primshade_limits_" + std::to_string(::getpid()) + ".json");
    {
        std::ofstream out(path, std::ios::binary);
        out << R"({"primshade_style": 1, "layers": []})";
    }
    // Sparse: the size is over the limit without writing 16 MiB.
    std::filesystem::resize_file(path, limits::kMaxStyleFileBytes + 1);
    try {
        (void)loadStyle(path);
        ADD_FAILURE() << "loaded a file over the size limit";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("16777217 bytes, more than the limit of 16777216"), std::string::npos) << what;
        EXPECT_NE(what.find(path.filename().string()), std::string::npos) << what;
    }
    std::filesystem::remove(path);
}

}  // namespace
}  // namespace primshade
