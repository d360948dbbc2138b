// Style files, pass 2: the value readers every object reader shares (numbers with their
// domains, colours, enumerations, vectors, curves), each problem collected as "path: message".
// Internal to primshade::core (style_read.cpp, style_read_light.cpp).
#pragma once

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include <nlohmann/json.hpp>

#include "primshade/core/layer_schema.hpp"
#include "primshade/core/limits.hpp"
#include "primshade/core/style.hpp"
#include "primshade/core/style_io.hpp"
#include "src/core/strict_json.hpp"

namespace primshade::style_read {

using nlohmann::json;
using namespace style_json;

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// A parameter's domain in file units, inclusive.
struct Domain {
    double lo;
    double hi;
};

inline constexpr Domain kUnit{0, 1};
inline constexpr Domain kAnyFinite{-kInf, kInf};

// The shared readers; errors go to errors_.
class ValueReader {
public:
    explicit ValueReader(ErrorList errors) : errors_(std::move(errors)) {}
    ErrorList& errors() { return errors_; }

    void error(const std::string& path, const std::string& message) { errors_.add(displayPath(path) + ": " + message); }

    void typeError(const json& value, const std::string& path, std::string_view expected) {
        error(path, "expected " + std::string(expected) + ", got " + describeType(value));
    }

    static const json* optionalMember(const json& object, std::string_view key) {
        const auto it = object.find(key);
        return it == object.end() ? nullptr : &*it;
    }

    const json* require(const json& object, const std::string& path, std::string_view key) {
        const json* member = optionalMember(object, key);
        if (member == nullptr) {
            error(path, "missing required key " + jsonQuoted(key));
        }
        return member;
    }

    // True when `value` is an object; reports every unknown key.
    // `reported`: keys already reported by the caller (not repeated as unknown).
    bool checkObject(const json& value, const std::string& path, SchemaObject object,
                     std::initializer_list<std::string_view> reported = {}) {
        const std::span<const std::string_view> known = schemaKeys(object);
        if (!value.is_object()) {
            typeError(value, path, "an object");
            return false;
        }
        for (const auto& item : value.items()) {
            const std::string& key = item.key();
            if (std::find(known.begin(), known.end(), key) != known.end() ||
                std::find(reported.begin(), reported.end(), key) != reported.end()) {
                continue;
            }
            const std::string suggestion = closestMatch(key, known);
            if (!suggestion.empty()) {
                error(path, "unknown key " + jsonQuoted(key) + " (did you mean " + jsonQuoted(suggestion) + "?)");
            } else {
                error(path, "unknown key " + jsonQuoted(key) + " (known keys: " + joinNames(known) + ")");
            }
        }
        return true;
    }

    std::optional<bool> readBool(const json& value, const std::string& path) {
        if (!value.is_boolean()) {
            typeError(value, path, "a boolean (true or false)");
            return std::nullopt;
        }
        return value.get<bool>();
    }

    std::optional<double> readNumber(const json& value, const std::string& path, Domain domain = kAnyFinite) {
        if (!value.is_number()) {
            typeError(value, path, "a number");
            return std::nullopt;
        }
        const double x = value.get<double>();
        if (!std::isfinite(x)) {  // not produced by the strict reader; kept as a guard
            error(path, "expected a finite number");
            return std::nullopt;
        }
        if (x < domain.lo && domain.hi == kInf) {
            error(path, formatNumber(x) + " is less than " + formatNumber(domain.lo));
            return std::nullopt;
        }
        if (x < domain.lo || x > domain.hi) {
            error(path,
                  formatNumber(x) + " is outside [" + formatNumber(domain.lo) + ", " + formatNumber(domain.hi) + "]");
            return std::nullopt;
        }
        return x;
    }

    // One of enumNames<E>()' file names.
    template <typename E>
    std::optional<E> readEnum(const json& value, const std::string& path) {
        constexpr auto table = enumNames<E>();
        std::array<std::string_view, EnumNameTable<E>::names.size()> names{};
        for (std::size_t i = 0; i < names.size(); ++i) {
            names[i] = table[i].name;
        }
        if (!value.is_string()) {
            typeError(value, path, "a string (one of " + joinNames(names) + ")");
            return std::nullopt;
        }
        const auto& text = value.get_ref<const std::string&>();
        for (const auto& entry : table) {
            if (entry.name == text) {
                return entry.value;
            }
        }
        std::string message = jsonQuoted(text) + " is not one of " + joinNames(names);
        const std::string suggestion = closestMatch(text, names);
        if (!suggestion.empty()) {
            message += " (did you mean " + jsonQuoted(suggestion) + "?)";
        }
        error(path, message);
        return std::nullopt;
    }

    // "#rrggbb" (either case) or [r, g, b] in [0, 1]. `orElse`: the other value the key takes
    // (named in the messages).
    std::optional<Color> readColor(const json& value, const std::string& path, const char* orElse = nullptr) {
        const std::string alternatives =
            orElse == nullptr ? "\"#rrggbb\" or [r, g, b]" : "\"#rrggbb\", [r, g, b] or " + std::string(orElse);
        const std::string inUnit = orElse == nullptr ? "\"#rrggbb\" or [r, g, b] in [0, 1]"
                                                     : "\"#rrggbb\", [r, g, b] in [0, 1] or " + std::string(orElse);
        if (value.is_string()) {
            const auto& text = value.get_ref<const std::string&>();
            std::array<int, 3> channels{};
            bool ok = text.size() == 7 && text[0] == '#';
            for (std::size_t i = 0; ok && i < 3; ++i) {
                const char* first = text.data() + 1 + 2 * i;
                const auto result = std::from_chars(first, first + 2, channels[i], 16);
                ok = result.ec == std::errc() && result.ptr == first + 2 && first[0] != '-' && first[0] != '+';
            }
            if (!ok) {
                error(path, jsonQuoted(text) + " is not a colour (expected " + inUnit + ")");
                return std::nullopt;
            }
            return Color{channels[0] / 255.0, channels[1] / 255.0, channels[2] / 255.0};
        }
        if (value.is_array()) {
            if (value.size() != 3) {
                error(path, "expected [r, g, b], got an array of " + std::to_string(value.size()) + " elements");
                return std::nullopt;
            }
            const auto r = readNumber(value[0], elementPath(path, 0), kUnit);
            const auto g = readNumber(value[1], elementPath(path, 1), kUnit);
            const auto b = readNumber(value[2], elementPath(path, 2), kUnit);
            if (!r || !g || !b) {
                return std::nullopt;
            }
            return Color{*r, *g, *b};
        }
        typeError(value, path, "a colour (" + alternatives + ")");
        return std::nullopt;
    }

    // [x, y, z] of finite numbers.
    std::optional<Vec3d> readVec3(const json& value, const std::string& path) {
        if (!value.is_array()) {
            typeError(value, path, "an array [x, y, z]");
            return std::nullopt;
        }
        if (value.size() != 3) {
            error(path, "expected [x, y, z], got an array of " + std::to_string(value.size()) + " elements");
            return std::nullopt;
        }
        Vec3d out{};
        bool ok = true;
        for (std::size_t i = 0; i < 3; ++i) {
            const auto x = readNumber(value[i], elementPath(path, i));
            ok = ok && x.has_value();
            out[i] = x.value_or(0);
        }
        return ok ? std::optional<Vec3d>(out) : std::nullopt;
    }

    // The keys of a curve or keyed ramp: [[x, value], ...], 1..kMaxCurveKeys, x strictly
    // increasing. Calls readValue(index, x, value, path) for each well-formed key.
    template <typename ReadValue>
    void readKeys(const json& value, const std::string& path, std::string_view valueName, ReadValue&& readValue) {
        if (!value.is_array()) {
            typeError(value, path, "an array of [x, " + std::string(valueName) + "] keys");
            return;
        }
        if (value.empty()) {
            error(path, "needs at least one key");
            return;
        }
        if (value.size() > limits::kMaxCurveKeys) {
            error(path, "has " + std::to_string(value.size()) + " keys, more than the limit of " +
                            std::to_string(limits::kMaxCurveKeys));
            return;
        }
        double previous = 0;
        bool hasPrevious = false;
        for (std::size_t i = 0; i < value.size(); ++i) {
            const std::string keyPath = elementPath(path, i);
            const json& key = value[i];
            if (!key.is_array() || key.size() != 2) {
                if (key.is_array()) {
                    error(keyPath, "expected [x, " + std::string(valueName) + "], got an array of " +
                                       std::to_string(key.size()) + " elements");
                } else {
                    typeError(key, keyPath, "a key [x, " + std::string(valueName) + "]");
                }
                hasPrevious = false;
                continue;
            }
            const auto x = readNumber(key[0], elementPath(keyPath, 0));
            if (x && hasPrevious && !(*x > previous)) {
                error(elementPath(keyPath, 0), formatNumber(*x) + " is not greater than the previous key's x (" +
                                                   formatNumber(previous) + "); key x must strictly increase");
            }
            if (x) {
                previous = *x;
                hasPrevious = true;
            }
            readValue(i, x.value_or(0), key[1], elementPath(keyPath, 1));
        }
    }

    // A number or a curve object; y values checked against `domain`.
    std::optional<Param> readParam(const json& value, const std::string& path, Domain domain,
                                   bool allowLightFacing = true) {
        if (value.is_number()) {
            if (auto x = readNumber(value, path, domain)) {
                return Param(*x);
            }
            return std::nullopt;
        }
        if (!value.is_object()) {
            typeError(value, path, "a number or a curve object");
            return std::nullopt;
        }
        const std::size_t before = errors_.total();
        checkObject(value, path, SchemaObject::Curve);
        Curve curve;
        if (const json* v = require(value, path, "driver")) {
            if (auto d = readEnum<Driver>(*v, memberPath(path, "driver"))) {
                curve.driver = *d;
                if (*d == Driver::LightFacing && !allowLightFacing) {
                    error(memberPath(path, "driver"),
                          "\"light_facing\" cannot drive a light's own azimuth or elevation (it depends on them)");
                }
            }
        }
        if (const json* v = optionalMember(value, "interpolation")) {
            if (auto e = readEnum<Interpolation>(*v, memberPath(path, "interpolation"))) {
                curve.interpolation = *e;
            }
        }
        if (const json* v = require(value, path, "keys")) {
            readKeys(*v, memberPath(path, "keys"), "y",
                     [&](std::size_t /*index*/, double x, const json& y, const std::string& yPath) {
                         if (auto yValue = readNumber(y, yPath, domain)) {
                             curve.keys.push_back({x, *yValue});
                         }
                     });
        }
        if (errors_.total() != before) {
            return std::nullopt;
        }
        return Param(std::move(curve));
    }

protected:
    ErrorList errors_;
};

// SPEC §3 and §3b: a layer's "light" object (style_read_light.cpp); nullopt after an error.
std::optional<Light> readLight(ValueReader& reader, const json& value, const std::string& path);

}  // namespace primshade::style_read
