// Style files, pass 2: a layer's light (SPEC §3: direction or angles, space, colour, anchor;
// §3b: shadows). docs/STYLE_FORMAT.md documents every key.
#include <optional>
#include <string>

#include "primshade/core/style.hpp"
#include "primshade/core/style_io.hpp"
#include "src/core/style_read_values.hpp"

namespace primshade::style_read {

namespace {

// SPEC §3b "shadows": {"softness": DEG, "strength": S}, both optional.
std::optional<LightShadows> readShadows(ValueReader& r, const json& value, const std::string& path) {
    if (!r.checkObject(value, path, SchemaObject::Shadows)) {
        return std::nullopt;
    }
    const std::size_t before = r.errors().total();
    LightShadows shadows;
    if (const json* v = ValueReader::optionalMember(value, "softness")) {
        shadows.softness = r.readNumber(*v, memberPath(path, "softness"), {0, 45}).value_or(0);
    }
    if (const json* v = ValueReader::optionalMember(value, "strength")) {
        shadows.strength = r.readNumber(*v, memberPath(path, "strength"), kUnit).value_or(1);
    }
    if (r.errors().total() != before) {
        return std::nullopt;
    }
    return shadows;
}

}  // namespace

std::optional<Light> readLight(ValueReader& r, const json& value, const std::string& path) {
    const std::size_t before = r.errors().total();
    if (!r.checkObject(value, path, SchemaObject::Light)) {
        return std::nullopt;
    }
    Light light;
    const json* direction = ValueReader::optionalMember(value, "direction");
    const json* azimuth = ValueReader::optionalMember(value, "azimuth");
    const json* elevation = ValueReader::optionalMember(value, "elevation");
    if (direction != nullptr && (azimuth != nullptr || elevation != nullptr)) {
        r.error(path, "give either \"direction\" or \"azimuth\" and \"elevation\", not both");
    } else if (direction != nullptr) {
        const std::string directionPath = memberPath(path, "direction");
        if (auto d = r.readVec3(*direction, directionPath)) {
            if ((*d)[0] == 0 && (*d)[1] == 0 && (*d)[2] == 0) {
                r.error(directionPath, "[0, 0, 0] is not a direction (give a non-zero vector)");
            } else {
                light.direction = *d;
            }
        }
    } else if (azimuth != nullptr || elevation != nullptr) {
        if (azimuth == nullptr) {
            r.error(path, "\"elevation\" needs \"azimuth\" too");
        }
        if (elevation == nullptr) {
            r.error(path, "\"azimuth\" needs \"elevation\" too");
        }
        AzimuthElevation angles;
        if (azimuth != nullptr) {
            if (auto p = r.readParam(*azimuth, memberPath(path, "azimuth"), kAnyFinite, false)) {
                angles.azimuth = std::move(*p);
            }
        }
        if (elevation != nullptr) {
            if (auto p = r.readParam(*elevation, memberPath(path, "elevation"), {-90, 90}, false)) {
                angles.elevation = std::move(*p);
            }
        }
        light.direction = std::move(angles);
    } else {
        r.error(path, "missing \"direction\" (or \"azimuth\" and \"elevation\")");
    }
    if (const json* v = ValueReader::optionalMember(value, "space")) {
        if (auto e = r.readEnum<LightSpace>(*v, memberPath(path, "space"))) {
            light.space = *e;
        }
    }
    if (const json* v = ValueReader::optionalMember(value, "color")) {
        if (auto c = r.readColor(*v, memberPath(path, "color"))) {
            light.color = *c;
        }
    }
    if (const json* v = ValueReader::optionalMember(value, "anchor")) {
        const std::string anchorPath = memberPath(path, "anchor");
        if (r.checkObject(*v, anchorPath, SchemaObject::Anchor)) {
            LightAnchor anchor;
            bool ok = false;
            if (const json* point = r.require(*v, anchorPath, "point")) {
                if (auto p = r.readVec3(*point, memberPath(anchorPath, "point"))) {
                    anchor.point = *p;
                    ok = true;
                }
            }
            if (const json* normal = ValueReader::optionalMember(*v, "normal")) {
                const std::string normalPath = memberPath(anchorPath, "normal");
                if (auto n = r.readVec3(*normal, normalPath)) {
                    if ((*n)[0] == 0 && (*n)[1] == 0 && (*n)[2] == 0) {
                        r.error(normalPath, "[0, 0, 0] is not a normal (give a non-zero vector)");
                        ok = false;
                    } else {
                        anchor.normal = *n;
                    }
                } else {
                    ok = false;
                }
            }
            if (const json* tangent = ValueReader::optionalMember(*v, "tangent")) {
                const std::string tangentPath = memberPath(anchorPath, "tangent");
                if (auto t = r.readVec3(*tangent, tangentPath)) {
                    if (ValueReader::optionalMember(*v, "normal") == nullptr) {
                        r.error(tangentPath, "a tangent needs the anchor's \"normal\"");
                        ok = false;
                    } else {
                        anchor.tangent = *t;
                    }
                } else {
                    ok = false;
                }
            }
            if (ok) {
                light.anchor = anchor;
            }
        }
    }
    if (const json* v = ValueReader::optionalMember(value, "shadows")) {
        if (auto shadows = readShadows(r, *v, memberPath(path, "shadows"))) {
            light.shadows = *shadows;
        }
    }
    if (r.errors().total() != before) {
        return std::nullopt;
    }
    return light;
}

}  // namespace primshade::style_read
