// Style files (SPEC §8), pass 2: the style read from the strict JSON value (pass 1,
// strict_json.cpp), every problem collected as "path: message". docs/STYLE_FORMAT.md
// documents every key; keep the two in step. The layer parameters and enumerations are
// layer_schema.hpp's.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/core/layer_schema.hpp"
#include "primshade/core/limits.hpp"
#include "primshade/core/style_io.hpp"
#include "src/core/strict_json.hpp"
#include "src/core/style_read_values.hpp"

namespace primshade {

namespace {

using namespace style_read;

// Where a style's text came from, for its "materials" file references.
struct StyleSource {
    std::filesystem::path folder;             // references are relative to it
    std::vector<std::string> materialsOrder;  // the keys of "materials" in file order
    bool referenced = false;                  // a material's style file: no "materials" of its own
};
Style parseStyleFrom(std::string_view text, const std::string& sourceName, const std::filesystem::path& folder,
                     bool referenced);

class StyleReader : public ValueReader {
public:
    StyleReader(ErrorList errors, StyleSource source) : ValueReader(std::move(errors)), source_(std::move(source)) {}

    // The root. Stops early only on a newer format version (its keys are unknown here).
    Style readStyle(const json& root) {
        Style style;
        if (!root.is_object()) {
            typeError(root, "", "an object");
            return style;
        }
        // The version first: a newer file's keys may be unknown here, so that is the only error.
        if (const json* version = require(root, "", "primshade_style")) {
            if (!readVersion(*version, "primshade_style")) {
                return style;
            }
        }
        checkObject(root, "", SchemaObject::Style);
        readStyleMembers(root, "", style);
        if (const json* v = optionalMember(root, "background")) {
            readBackground(*v, "background", style.background);
        }
        if (const json* v = optionalMember(root, "blend_space")) {
            if (auto e = readEnum<BlendSpace>(*v, "blend_space")) {
                style.blendSpace = *e;
            }
        }
        if (const json* v = optionalMember(root, "materials")) {
            if (source_.referenced) {
                error("materials", "a material's style file cannot have per-material styles of its own");
            } else {
                readMaterials(*v, "materials", style.materials);
            }
        }
        return style;
    }

private:
    // The members a material's inline style shares with the root (all but the version,
    // background, blend_space and materials).
    void readStyleMembers(const json& object, const std::string& path, Style& style) {
        if (const json* v = optionalMember(object, "name")) {
            readName(*v, memberPath(path, "name"), style.name);
        }
        if (const json* v = optionalMember(object, "description")) {
            readName(*v, memberPath(path, "description"), style.description, "description");
        }
        if (const json* v = optionalMember(object, "base")) {
            const std::string basePath = memberPath(path, "base");
            if (v->is_string() && v->get_ref<const std::string&>() == "material") {
                style.baseFromMaterial = true;
            } else if (auto c = readColor(*v, basePath, "\"material\"")) {
                style.base = *c;
            }
        }
        if (const json* v = optionalMember(object, "curvature")) {
            readCurvature(*v, memberPath(path, "curvature"), style.curvature);
        }
        if (const json* v = optionalMember(object, "depth_range")) {
            style.depthRange = readDepthRange(*v, memberPath(path, "depth_range"));
        }
        if (const json* layers = require(object, path, "layers")) {
            readLayers(*layers, memberPath(path, "layers"), style.layers);
        }
    }

    // SPEC §4c "materials": {"GLOB": STYLE_OR_PATH, ...}, in the file's order.
    void readMaterials(const json& value, const std::string& path, std::vector<MaterialStyle>& out) {
        if (!value.is_object()) {
            typeError(value, path, "an object {\"GLOB\": a style or a style file, ...}");
            return;
        }
        if (value.size() > limits::kMaxMaterials) {
            error(path, "has " + std::to_string(value.size()) + " entries, more than the limit of " +
                            std::to_string(limits::kMaxMaterials));
            return;
        }
        std::vector<std::string> order = source_.materialsOrder;
        if (order.size() != value.size()) {  // not read by readStrictJson (a caller's json): its own order
            order.clear();
            for (const auto& item : value.items()) {
                order.push_back(item.key());
            }
        }
        for (const std::string& pattern : order) {
            const auto it = value.find(pattern);
            if (it == value.end()) {
                continue;
            }
            const std::string entryPath = memberPath(path, pattern);
            MaterialStyle entry;
            entry.pattern = pattern;
            if (pattern.empty()) {
                error(entryPath, "an empty glob matches no material name (use \"*\" for every material)");
                continue;
            }
            if (pattern.size() > limits::kMaxNameLength) {
                error(entryPath, "the glob is " + std::to_string(pattern.size()) +
                                     " bytes long, more than the limit of " + std::to_string(limits::kMaxNameLength));
                continue;
            }
            if (it->is_string()) {
                if (!readMaterialFile(it->get_ref<const std::string&>(), entryPath, entry)) {
                    continue;
                }
            } else if (it->is_object()) {
                const std::size_t before = errors_.total();
                readInlineStyle(*it, entryPath, entry.style);
                if (errors_.total() != before) {
                    continue;
                }
            } else {
                typeError(*it, entryPath, "a style object or a style file path (a string)");
                continue;
            }
            out.push_back(std::move(entry));
        }
    }

    bool readMaterialFile(const std::string& file, const std::string& path, MaterialStyle& entry) {
        if (file.empty()) {
            error(path, "an empty file name (give a style file path relative to this style, or a style object)");
            return false;
        }
        if (file.size() > limits::kMaxNameLength) {
            error(path, "the file name is " + std::to_string(file.size()) + " bytes, over " +
                            std::to_string(limits::kMaxNameLength));
            return false;
        }
        entry.path = file;  // relative to the folder of this style
        const std::filesystem::path full = source_.folder / std::filesystem::path(file);
        try {
            entry.style = parseStyleFrom(readFileLimited(full, limits::kMaxStyleFileBytes), full.string(),
                                         full.parent_path(), true);
        } catch (const StyleError& e) {  // what(): "FILE: first; second; ..."
            error(path, "in " + jsonQuoted(file) + ": " + std::string(e.what()).substr(e.file().size() + 2));
            return false;
        } catch (const Error& e) {
            error(path, e.what());
            return false;
        }
        return true;
    }

    void readInlineStyle(const json& value, const std::string& path, Style& style) {
        if (!value.is_object()) {
            typeError(value, path, "a style object");
            return;
        }
        for (const char* key : {"background", "blend_space"}) {
            if (value.contains(key)) {
                error(memberPath(path, key),
                      "a material's style takes the top-level style's background and blend_space (remove it here)");
            }
        }
        if (value.contains("materials")) {
            error(memberPath(path, "materials"), "a material's style cannot have per-material styles of its own");
        }
        if (const json* version = optionalMember(value, "primshade_style")) {
            if (!readVersion(*version, memberPath(path, "primshade_style"))) {
                return;
            }
        }
        checkObject(value, path, SchemaObject::MaterialStyle, {"background", "blend_space", "materials"});
        readStyleMembers(value, path, style);
    }

    bool readVersion(const json& value, const std::string& path) {
        if (!value.is_number()) {
            typeError(value, path, "the format version 1 (a number)");
            return true;
        }
        if (!value.is_number_integer()) {
            // As written: 1.0 is read as a float; print it with its point.
            const double v = value.get<double>();
            std::string text = formatNumber(v);
            if (std::isfinite(v) && std::floor(v) == v && text.find_first_of(".e") == std::string::npos) {
                text += ".0";
            }
            error(path, text + " must be the integer " + std::to_string(kStyleFormatVersion) +
                            " (the format version, without a decimal point)");
            return true;
        }
        const bool negative = value.is_number_integer() && !value.is_number_unsigned() && value.get<std::int64_t>() < 0;
        const std::string text = value.dump();
        if (!negative && value.get<std::uint64_t>() > static_cast<std::uint64_t>(kStyleFormatVersion)) {
            error(path, "format version " + text + " was written by a newer primshade (this one reads version " +
                            std::to_string(kStyleFormatVersion) + ")");
            return false;
        }
        if (negative || value.get<std::uint64_t>() < 1) {
            error(path, text + " is not a format version (expected " + std::to_string(kStyleFormatVersion) + ")");
        }
        return true;
    }

    void readName(const json& value, const std::string& path, std::string& out, const char* what = "name") {
        if (!value.is_string()) {
            typeError(value, path, "a string");
            return;
        }
        const auto& text = value.get_ref<const std::string&>();
        if (text.size() > limits::kMaxNameLength) {
            error(path, std::string("the ") + what + " is " + std::to_string(text.size()) +
                            " bytes long, more than the limit of " + std::to_string(limits::kMaxNameLength));
            return;
        }
        out = text;
    }

    void readBackground(const json& value, const std::string& path, Background& out) {
        if (value.is_string() && value.get_ref<const std::string&>() == "transparent") {
            out = Background{true, kWhite};
            return;
        }
        if (value.is_string() && !value.get_ref<const std::string&>().starts_with("#")) {
            error(path, jsonQuoted(value.get_ref<const std::string&>()) +
                            " is not a colour (expected \"#rrggbb\", [r, g, b] in [0, 1] or \"transparent\")");
            return;
        }
        if (auto c = readColor(value, path)) {
            out = Background{false, *c};
        }
    }

    void readCurvature(const json& value, const std::string& path, CurvatureSettings& out) {
        if (!checkObject(value, path, SchemaObject::Curvature)) {
            return;
        }
        if (const json* v = optionalMember(value, "source")) {
            if (auto e = readEnum<CurvatureSource>(*v, memberPath(path, "source"))) {
                out.source = *e;
            }
        }
        if (const json* v = optionalMember(value, "scale")) {
            if (auto x = readNumber(*v, memberPath(path, "scale"))) {
                out.scale = *x;
            }
        }
    }

    std::optional<DepthRange> readDepthRange(const json& value, const std::string& path) {
        if (!value.is_array()) {
            typeError(value, path, "an array [near, far]");
            return std::nullopt;
        }
        if (value.size() != 2) {
            error(path, "expected [near, far], got an array of " + std::to_string(value.size()) + " elements");
            return std::nullopt;
        }
        const auto nearValue = readNumber(value[0], elementPath(path, 0), {0, kInf});
        const auto farValue = readNumber(value[1], elementPath(path, 1), {0, kInf});
        if (!nearValue || !farValue) {
            return std::nullopt;
        }
        if (!(*nearValue < *farValue)) {
            error(path,
                  "near (" + formatNumber(*nearValue) + ") must be less than far (" + formatNumber(*farValue) + ")");
            return std::nullopt;
        }
        return DepthRange{*nearValue, *farValue};
    }

    std::optional<Ramp> readRamp(const json& value, const std::string& path) {
        const std::size_t before = errors_.total();
        if (!checkObject(value, path, SchemaObject::Ramp)) {
            return std::nullopt;
        }
        Ramp ramp;
        ramp.stops.clear();
        if (const json* stops = require(value, path, "stops")) {
            readStops(*stops, memberPath(path, "stops"), ramp.stops);
        }
        if (const json* v = optionalMember(value, "interpolation")) {
            if (auto e = readEnum<Interpolation>(*v, memberPath(path, "interpolation"))) {
                ramp.interpolation = *e;
            }
        }
        if (const json* v = optionalMember(value, "domain")) {
            if (auto e = readEnum<RampDomain>(*v, memberPath(path, "domain"))) {
                ramp.domain = *e;
            }
        }
        if (const json* v = optionalMember(value, "offset")) {
            ramp.offset = readNumber(*v, memberPath(path, "offset")).value_or(0);
        }
        if (const json* v = optionalMember(value, "slope")) {
            ramp.slope = readNumber(*v, memberPath(path, "slope")).value_or(1);
        }
        if (errors_.total() != before) {
            return std::nullopt;
        }
        return ramp;
    }

    void readStops(const json& value, const std::string& path, std::vector<RampStop>& out) {
        if (!value.is_array()) {
            typeError(value, path, "an array of stops");
            return;
        }
        if (value.empty()) {
            error(path, "a ramp needs at least one stop");
            return;
        }
        if (value.size() > limits::kMaxRampStops) {
            error(path, "has " + std::to_string(value.size()) + " stops, more than the limit of " +
                            std::to_string(limits::kMaxRampStops));
            return;
        }
        std::optional<double> previous;
        for (std::size_t i = 0; i < value.size(); ++i) {
            const std::string stopPath = elementPath(path, i);
            const json& stop = value[i];
            if (!checkObject(stop, stopPath, SchemaObject::Stop)) {
                continue;
            }
            RampStop out1;
            if (const json* v = require(stop, stopPath, "pos")) {
                const std::string posPath = memberPath(stopPath, "pos");
                if (auto pos = readNumber(*v, posPath, kUnit)) {
                    if (previous && *pos < *previous) {
                        error(posPath, formatNumber(*pos) + " is less than the previous stop's pos (" +
                                           formatNumber(*previous) + "); stop positions must not decrease");
                    }
                    previous = pos;
                    out1.pos = *pos;
                }
            }
            if (const json* v = require(stop, stopPath, "color")) {
                if (auto c = readColor(*v, memberPath(stopPath, "color"))) {
                    out1.color = *c;
                }
            }
            if (const json* v = optionalMember(stop, "alpha")) {
                out1.alpha = readNumber(*v, memberPath(stopPath, "alpha"), kUnit).value_or(1);
            }
            out.push_back(out1);
        }
    }

    // A Ramp ({"stops": ...}) or a keyed ramp ({"driver": ..., "keys": [[x, ramp], ...]}).
    std::optional<RampParam> readRampParam(const json& value, const std::string& path) {
        if (!value.is_object()) {
            typeError(value, path, "a ramp object");
            return std::nullopt;
        }
        const bool keyed = value.contains("driver") || value.contains("keys");
        if (!keyed) {
            if (auto ramp = readRamp(value, path)) {
                return RampParam(std::move(*ramp));
            }
            return std::nullopt;
        }
        if (value.contains("stops")) {
            error(path, "a ramp has either \"stops\" or \"driver\" and \"keys\" (a keyed ramp), not both");
            return std::nullopt;
        }
        const std::size_t before = errors_.total();
        checkObject(value, path, SchemaObject::KeyedRamp);
        RampCurve curve;
        if (const json* v = require(value, path, "driver")) {
            if (auto d = readEnum<Driver>(*v, memberPath(path, "driver"))) {
                curve.driver = *d;
            }
        }
        if (const json* v = optionalMember(value, "interpolation")) {
            if (auto e = readEnum<Interpolation>(*v, memberPath(path, "interpolation"))) {
                curve.interpolation = *e;
            }
        }
        if (const json* v = require(value, path, "keys")) {
            std::optional<std::size_t> firstCount;
            readKeys(*v, memberPath(path, "keys"), "ramp",
                     [&](std::size_t keyIndex, double x, const json& rampValue, const std::string& rampPath) {
                         auto ramp = readRamp(rampValue, rampPath);
                         if (!ramp) {
                             return;
                         }
                         if (!firstCount) {
                             firstCount = ramp->stops.size();
                         } else if (ramp->stops.size() != *firstCount) {
                             error(memberPath(rampPath, "stops"),
                                   "key " + std::to_string(keyIndex) + " has " + std::to_string(ramp->stops.size()) +
                                       " stops, the first key has " + std::to_string(*firstCount) +
                                       " (every key ramp needs the same stop count)");
                         }
                         curve.keys.push_back({x, std::move(*ramp)});
                     });
        }
        if (errors_.total() != before) {
            return std::nullopt;
        }
        return RampParam(std::move(curve));
    }

    void readLayerParam(const json& layer, const std::string& path, std::string_view key, Domain domain, Param& out) {
        if (const json* v = optionalMember(layer, key)) {
            if (auto p = readParam(*v, memberPath(path, key), domain)) {
                out = std::move(*p);
            }
        }
    }

    void readLayer(const json& value, const std::string& path, Layer& layer) {
        if (!checkObject(value, path, SchemaObject::Layer)) {
            return;
        }
        if (const json* v = optionalMember(value, "name")) {
            readName(*v, memberPath(path, "name"), layer.name);
        }
        if (const json* v = optionalMember(value, "description")) {
            readName(*v, memberPath(path, "description"), layer.description, "description");
        }
        if (const json* v = optionalMember(value, "enabled")) {
            layer.enabled = readBool(*v, memberPath(path, "enabled")).value_or(true);
        }
        if (const json* v = optionalMember(value, "blend")) {
            layer.blend = readEnum<BlendMode>(*v, memberPath(path, "blend")).value_or(BlendMode::Over);
        }
        // kLayerParams in the file's order: opacity before the light, SPEC §2's after it.
        const auto readParams = [&](bool primitive) {
            for (const LayerParamInfo& p : kLayerParams) {
                if (p.primitive == primitive) {
                    readLayerParam(value, path, p.key, {p.min, p.max}, layer.*p.member);
                }
            }
        };
        readParams(false);
        if (const json* v = require(value, path, "light")) {
            if (auto light = readLight(*this, *v, memberPath(path, "light"))) {
                layer.light = std::move(*light);
            }
        }
        readParams(true);
        if (const json* v = optionalMember(value, "ramp")) {
            if (auto ramp = readRampParam(*v, memberPath(path, "ramp"))) {
                layer.ramp = std::move(*ramp);
            }
        }
    }

    void readLayers(const json& value, const std::string& path, std::vector<Layer>& out) {
        if (!value.is_array()) {
            typeError(value, path, "an array of layers");
            return;
        }
        if (value.size() > limits::kMaxLayers) {
            error(path, "has " + std::to_string(value.size()) + " layers, more than the limit of " +
                            std::to_string(limits::kMaxLayers));
            return;
        }
        out.resize(value.size());
        for (std::size_t i = 0; i < value.size(); ++i) {
            readLayer(value[i], elementPath(path, i), out[i]);
        }
    }

    StyleSource source_;
};

Style parseStyleFrom(std::string_view text, const std::string& sourceName, const std::filesystem::path& folder,
                     bool referenced) {
    ErrorList errors;
    StyleSource source;
    source.folder = folder;
    source.referenced = referenced;
    const json root = readStrictJson(text, sourceName, errors, "materials", &source.materialsOrder);
    StyleReader styleReader(std::move(errors), std::move(source));  // duplicate keys come first
    Style style = styleReader.readStyle(root);
    if (!styleReader.errors().empty()) {
        throw StyleError(sourceName, styleReader.errors().take());
    }
    return style;
}

}  // namespace

Style parseStyle(std::string_view text, const std::string& sourceName) {
    return parseStyleFrom(text, sourceName, std::filesystem::path("."), false);
}

Style parseStyle(std::string_view text, const std::string& sourceName, const std::filesystem::path& folder) {
    return parseStyleFrom(text, sourceName, folder, false);
}

Style loadStyle(const std::filesystem::path& path) {
    const std::string bytes = readFileLimited(path, limits::kMaxStyleFileBytes);
    return parseStyle(bytes, path.string(),
                      path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path());
}

}  // namespace primshade
