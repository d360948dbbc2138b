// Helpers of the style file tests (style_read_test.cpp, style_write_test.cpp,
// style_errors_test.cpp): parsing with the error list, minimal styles around some members,
// the round trip and a fresh temporary folder.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "primshade/core/error.hpp"
#include "primshade/core/style.hpp"
#include "primshade/core/style_io.hpp"

#include <unistd.h>

namespace primshade::style_test {

namespace fs = std::filesystem;

inline const fs::path kSourceDir = PRIMSHADE_SOURCE_DIR;

// The errors parseStyle reports for `json` (empty when it parses).
inline std::vector<std::string> errorsOf(const std::string& json) {
    try {
        parseStyle(json, "test.json");
    } catch (const StyleError& e) {
        EXPECT_EQ(e.file(), "test.json");
        EXPECT_FALSE(e.errors().empty());
        return e.errors();
    }
    return {};
}

inline std::string joined(const std::vector<std::string>& errors) {
    std::string text;
    for (const auto& e : errors) {
        text += e + "\n";
    }
    return text;
}

// Expects parsing to fail with (at least) one error containing `needle`.
#define EXPECT_STYLE_ERROR(json, needle)                                                                    \
    do {                                                                                                    \
        const auto errors_ = errorsOf(json);                                                                \
        EXPECT_FALSE(errors_.empty()) << "parsed without errors: " << (json);                               \
        EXPECT_TRUE(std::any_of(errors_.begin(), errors_.end(),                                             \
                                [&](const std::string& e) { return e.find(needle) != std::string::npos; })) \
            << "no error contains '" << (needle) << "'; errors:\n"                                          \
            << joined(errors_);                                                                             \
    } while (false)

// Expects exactly one error, equal to `message`.
#define EXPECT_ONLY_ERROR(json, message)                  \
    do {                                                  \
        const auto errors_ = errorsOf(json);              \
        ASSERT_EQ(errors_.size(), 1u) << joined(errors_); \
        EXPECT_EQ(errors_[0], message);                   \
    } while (false)

inline const std::string kLight = R"("light": {"direction": [0, 0, 1]})";

// A style whose only layer has `members` (JSON object members, without braces) plus a light
// unless `members` names one.
inline std::string layerStyle(const std::string& members) {
    const bool hasLight = members.find("\"light\"") != std::string::npos;
    std::string layer = "{" + members;
    if (!hasLight) {
        layer += std::string(members.empty() ? "" : ", ") + kLight;
    }
    layer += "}";
    return R"({"primshade_style": 1, "layers": [)" + layer + "]}";
}

// A style with top-level `members` added to a minimal valid one.
inline std::string topStyle(const std::string& members) {
    return R"({"primshade_style": 1, "layers": [])" + std::string(members.empty() ? "" : ", ") + members + "}";
}

inline Layer parseLayer(const std::string& members) {
    const Style style = parseStyle(layerStyle(members));
    EXPECT_EQ(style.layers.size(), 1u);
    return style.layers.at(0);
}

inline void expectRoundTrip(const Style& style) {
    const std::string text = serializeStyle(style);
    Style back;
    try {
        back = parseStyle(text, "round-trip");
    } catch (const StyleError& e) {
        FAIL() << e.what() << "\n" << text;
    }
    EXPECT_TRUE(back == style) << text;
    EXPECT_EQ(serializeStyle(back), text);
}

inline fs::path freshTempDir(const std::string& name) {
    fs::path dir = fs::temp_directory_path() / ("primshade_style_test_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

inline std::string readAll(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

struct NumericField {
    std::string key;
    double lo;
    double hi;
    Param Layer::*member;
};

inline const std::vector<NumericField> kNumericFields{
    {"opacity", 0, 1, &Layer::opacity},
    {"tint", 0, 1, &Layer::tint},
    {"specularity", 0, 1, &Layer::specularity},
    {"extent", -180, 180, &Layer::extent},
    {"cutoff", 0.01, 180, &Layer::cutoff},
    {"falloff", 0, 180, &Layer::falloff},
    {"anisotropy", -0.999, 0.999, &Layer::anisotropy},
    {"enhancement", -180, 180, &Layer::enhancement},
    {"transition", -1000, 1000, &Layer::transition},
};

// Shortest text that reads back as x (as the error messages print numbers).
inline std::string num(double x) {
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
    return std::string(buffer, result.ptr);
}

}  // namespace primshade::style_test
