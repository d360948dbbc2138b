// The editor's key commands: keys on parameter curves and keyed ramps
// (include/primshade/editor/keys.hpp).
#include "primshade/editor/keys.hpp"

#include <algorithm>
#include <cmath>

#include "primshade/core/layer_schema.hpp"
#include "primshade/editor/document.hpp"

namespace primshade::editor {

namespace {

Param* paramOf(Style& s, int layer, ParamId id) {
    if (layer < 0 || layer >= static_cast<int>(s.layers.size())) {
        return nullptr;
    }
    return &layerParam(s.layers[static_cast<std::size_t>(layer)], id);
}

const Param* paramOf(const Style& s, int layer, ParamId id) { return paramOf(const_cast<Style&>(s), layer, id); }

double clampToDomain(ParamId id, double y) {
    const ParamInfo& info = paramInfo(id);
    return std::clamp(y, info.min, info.max);
}

// The smallest gap kept between neighbouring keys (x strictly increases).
double keyGap(double a, double b) { return std::max(1e-6, 1e-6 * std::max(std::abs(a), std::abs(b))); }

// In the edits below the layer was checked before: a plain reference, no null to test.
Param& paramRef(Style& s, int layer, ParamId id) { return layerParam(s.layers[static_cast<std::size_t>(layer)], id); }

// A copy of the parameter's curve (callers checked that it has one).
Curve curveOf(const Param& p) {
    const Curve* c = p.curve();
    return c != nullptr ? *c : Curve{};
}

std::string keyLabel(ParamId id, const char* what) { return std::string(what) + " " + paramInfo(id).label; }

}  // namespace
namespace {

// The index of the key (anything with an x) nearest x within tolerance, or -1: the keys
// of parameter curves and of keyed ramps alike.
template <class Keys>
int nearestKey(const Keys& keys, double x, double tolerance) {
    int best = -1;
    double bestDistance = 0;
    for (std::size_t i = 0; i < keys.size(); ++i) {
        const double d = std::abs(keys[i].x - x);
        if (d <= tolerance && (best < 0 || d < bestDistance)) {
            best = static_cast<int>(i);
            bestDistance = d;
        }
    }
    return best;
}

}  // namespace

int keyAt(const Curve& curve, double x, double tolerance) { return nearestKey(curve.keys, x, tolerance); }
namespace {

// Inserts (x, y) into the curve's keys in order; returns its index.
std::size_t insertKey(Curve& c, double x, double y) {
    const auto at =
        std::lower_bound(c.keys.begin(), c.keys.end(), x, [](const CurveKey& k, double value) { return k.x < value; });
    if (at != c.keys.end() && at->x == x) {
        at->y = y;
        return static_cast<std::size_t>(at - c.keys.begin());
    }
    return static_cast<std::size_t>(c.keys.insert(at, CurveKey{x, y}) - c.keys.begin());
}

}  // namespace

void addKey(Document& doc, int layer, ParamId id, double x, Driver driverIfConstant, double tolerance) {
    if (paramOf(doc.layerStyle(), layer, id) == nullptr || !std::isfinite(x)) {
        return;
    }
    doc.edit(keyLabel(id, "key"), [&](Style& s) {
        Param& p = paramRef(s, layer, id);
        if (p.isConstant()) {
            p = Curve{driverIfConstant, {CurveKey{x, p.constant()}}, Interpolation::Linear};
            return;
        }
        Curve c = curveOf(p);
        if (keyAt(c, x, tolerance) >= 0) {
            return;
        }
        insertKey(c, x, c.evaluate(x));
        p = std::move(c);
    });
}

void setKeyValue(Document& doc, int layer, ParamId id, double x, double y, double tolerance, Driver driverIfConstant) {
    if (paramOf(doc.layerStyle(), layer, id) == nullptr || !std::isfinite(x) || !std::isfinite(y)) {
        return;
    }
    y = clampToDomain(id, y);
    doc.edit(keyLabel(id, "set"), [&](Style& s) {
        Param& p = paramRef(s, layer, id);
        if (p.isConstant()) {
            p = Curve{driverIfConstant, {CurveKey{x, y}}, Interpolation::Linear};
            return;
        }
        Curve c = curveOf(p);
        const int k = keyAt(c, x, tolerance);
        if (k >= 0) {
            c.keys[static_cast<std::size_t>(k)].y = y;
        } else {
            insertKey(c, x, y);
        }
        p = std::move(c);
    });
}

void moveKey(Document& doc, int layer, ParamId id, int key, double x, double y) {
    const Param* cur = paramOf(doc.layerStyle(), layer, id);
    if (cur == nullptr || cur->isConstant() || key < 0 || key >= static_cast<int>(cur->curve()->keys.size()) ||
        !std::isfinite(x) || !std::isfinite(y)) {
        return;
    }
    y = clampToDomain(id, y);
    doc.edit(keyLabel(id, "move key of"), [&](Style& s) {
        Param& p = paramRef(s, layer, id);
        Curve c = curveOf(p);
        const auto k = static_cast<std::size_t>(key);
        if (k > 0) {
            const double lo = c.keys[k - 1].x;
            x = std::max(x, lo + keyGap(lo, x));
        }
        if (k + 1 < c.keys.size()) {
            const double hi = c.keys[k + 1].x;
            x = std::min(x, hi - keyGap(hi, x));
        }
        // Neighbours closer than two gaps: the key keeps its x.
        if ((k > 0 && !(x > c.keys[k - 1].x)) || (k + 1 < c.keys.size() && !(x < c.keys[k + 1].x))) {
            x = c.keys[k].x;
        }
        c.keys[k] = CurveKey{x, y};
        p = std::move(c);
    });
}

void deleteKey(Document& doc, int layer, ParamId id, int key) {
    const Param* cur = paramOf(doc.layerStyle(), layer, id);
    if (cur == nullptr || cur->isConstant() || key < 0 || key >= static_cast<int>(cur->curve()->keys.size())) {
        return;
    }
    doc.edit(keyLabel(id, "delete key of"), [&](Style& s) {
        Param& p = paramRef(s, layer, id);
        Curve c = curveOf(p);
        if (c.keys.size() == 1) {
            p = c.keys.front().y;
            return;
        }
        c.keys.erase(c.keys.begin() + key);
        p = std::move(c);
    });
}

void setDriver(Document& doc, int layer, ParamId id, Driver driver, std::pair<double, double> from,
               std::pair<double, double> to) {
    const Param* cur = paramOf(doc.layerStyle(), layer, id);
    if (cur == nullptr || !std::isfinite(to.first) || !std::isfinite(to.second)) {
        return;
    }
    doc.edit(keyLabel(id, "driver of"), [&](Style& s) {
        Param& p = paramRef(s, layer, id);
        if (p.isConstant()) {
            p = Curve{driver, {CurveKey{to.first, p.constant()}}, Interpolation::Linear};
            return;
        }
        Curve c = curveOf(p);
        if (c.driver == driver) {
            return;
        }
        c.driver = driver;
        const double span = from.second - from.first;
        if (span > 0 && std::isfinite(span) && to.second > to.first) {
            const double scale = (to.second - to.first) / span;
            for (CurveKey& k : c.keys) {
                k.x = to.first + (k.x - from.first) * scale;
            }
            // Rounding can merge keys that were very close: keep x strictly increasing.
            for (std::size_t i = 1; i < c.keys.size(); ++i) {
                if (!(c.keys[i].x > c.keys[i - 1].x)) {
                    c.keys[i].x = c.keys[i - 1].x + keyGap(c.keys[i - 1].x, c.keys[i - 1].x);
                }
            }
        }
        p = std::move(c);
    });
}

void setKeyInterpolation(Document& doc, int layer, ParamId id, Interpolation interpolation) {
    const Param* cur = paramOf(doc.layerStyle(), layer, id);
    if (cur == nullptr || cur->isConstant()) {
        return;
    }
    doc.edit(keyLabel(id, "interpolation of"), [&](Style& s) {
        Param& p = paramRef(s, layer, id);
        Curve c = curveOf(p);
        c.interpolation = interpolation;
        p = std::move(c);
    });
}

void removeAnimation(Document& doc, int layer, ParamId id, double x) {
    const Param* cur = paramOf(doc.layerStyle(), layer, id);
    if (cur == nullptr || cur->isConstant()) {
        return;
    }
    doc.edit(keyLabel(id, "remove the keys of"), [&](Style& s) {
        Param& p = paramRef(s, layer, id);
        p = p.evaluate(x);
    });
}
// --- keyed ramps ------------------------------------------------------------------------

int rampKeyAt(const RampCurve& ramp, double x, double tolerance) { return nearestKey(ramp.keys, x, tolerance); }

void addRampKey(Document& doc, int layer, double x, Driver driverIfPlain, double tolerance) {
    if (layer < 0 || layer >= static_cast<int>(doc.layerStyle().layers.size()) || !std::isfinite(x)) {
        return;
    }
    doc.edit("key colour profile", [&](Style& s) {
        RampParam& r = s.layers[static_cast<std::size_t>(layer)].ramp;
        if (const Ramp* plain = std::get_if<Ramp>(&r)) {
            r = RampCurve{driverIfPlain, {RampKey{x, *plain}}, Interpolation::Linear};
            return;
        }
        auto& rc = std::get<RampCurve>(r);
        if (rampKeyAt(rc, x, tolerance) >= 0) {
            return;
        }
        RampKey key{x, evaluateRamp(rc, x)};
        const auto at = std::lower_bound(rc.keys.begin(), rc.keys.end(), x,
                                         [](const RampKey& k, double value) { return k.x < value; });
        if (at != rc.keys.end() && at->x == x) {
            return;
        }
        rc.keys.insert(at, std::move(key));
    });
}

void deleteRampKey(Document& doc, int layer, int key) {
    if (layer < 0 || layer >= static_cast<int>(doc.layerStyle().layers.size())) {
        return;
    }
    const auto* rc = std::get_if<RampCurve>(&doc.layerStyle().layers[static_cast<std::size_t>(layer)].ramp);
    if (rc == nullptr || key < 0 || key >= static_cast<int>(rc->keys.size())) {
        return;
    }
    doc.edit("delete colour profile key", [&](Style& s) {
        RampParam& r = s.layers[static_cast<std::size_t>(layer)].ramp;
        auto& curve = std::get<RampCurve>(r);
        if (curve.keys.size() == 1) {
            Ramp last = curve.keys.front().ramp;
            r = std::move(last);
            return;
        }
        curve.keys.erase(curve.keys.begin() + key);
    });
}

namespace {

// The stop a ramp has at `pos`: colour and alpha blended linearly between its neighbours
// (a stop inserted there changes the look as little as a straight blend can).
RampStop stopAt(const Ramp& r, double pos) {
    const auto& st = r.stops;
    if (pos <= st.front().pos) {
        return RampStop{pos, st.front().color, st.front().alpha};
    }
    for (std::size_t i = 1; i < st.size(); ++i) {
        if (pos <= st[i].pos) {
            const double span = st[i].pos - st[i - 1].pos;
            const double t = span > 0 ? (pos - st[i - 1].pos) / span : 0.0;
            const auto mix = [t](double a, double b) { return a + (b - a) * t; };
            return RampStop{pos,
                            Color{mix(st[i - 1].color.r, st[i].color.r), mix(st[i - 1].color.g, st[i].color.g),
                                  mix(st[i - 1].color.b, st[i].color.b)},
                            mix(st[i - 1].alpha, st[i].alpha)};
        }
    }
    return RampStop{pos, st.back().color, st.back().alpha};
}

// The first index where two stop lists differ (the stop added or deleted).
std::size_t firstDifference(const std::vector<RampStop>& a, const std::vector<RampStop>& b) {
    std::size_t i = 0;
    while (i < a.size() && i < b.size() && a[i] == b[i]) {
        ++i;
    }
    return i;
}

}  // namespace

void editRampKey(Document& doc, int layer, int key, const std::string& label,
                 const std::function<void(Ramp&)>& change) {
    if (layer < 0 || layer >= static_cast<int>(doc.layerStyle().layers.size())) {
        return;
    }
    const auto* rc = std::get_if<RampCurve>(&doc.layerStyle().layers[static_cast<std::size_t>(layer)].ramp);
    if (rc == nullptr || key < 0 || key >= static_cast<int>(rc->keys.size())) {
        return;
    }
    doc.edit(label, [&](Style& s) {
        auto& curve = std::get<RampCurve>(s.layers[static_cast<std::size_t>(layer)].ramp);
        const auto k = static_cast<std::size_t>(key);
        const Ramp before = curve.keys[k].ramp;
        Ramp after = before;
        change(after);
        if (after.stops.empty()) {
            return;  // a ramp keeps at least one stop
        }
        for (std::size_t j = 0; j < curve.keys.size(); ++j) {
            Ramp& r = curve.keys[j].ramp;
            if (j == k) {
                r = after;
                continue;
            }
            if (after.stops.size() == before.stops.size() + 1) {
                const std::size_t i = std::min(firstDifference(before.stops, after.stops), r.stops.size());
                // At the same place in this key's order (its stops may sit elsewhere).
                const double lo = i > 0 ? r.stops[i - 1].pos : 0.0;
                const double hi = i < r.stops.size() ? r.stops[i].pos : 1.0;
                const RampStop added = stopAt(r, std::clamp(after.stops[i].pos, lo, std::max(lo, hi)));
                r.stops.insert(r.stops.begin() + static_cast<std::ptrdiff_t>(i), added);
            } else if (after.stops.size() + 1 == before.stops.size()) {
                const std::size_t i = firstDifference(after.stops, before.stops);
                if (i < r.stops.size()) {
                    r.stops.erase(r.stops.begin() + static_cast<std::ptrdiff_t>(i));
                }
            }
            r.interpolation = after.interpolation;
            r.domain = after.domain;
            r.offset = after.offset;
            r.slope = after.slope;
        }
    });
}

}  // namespace primshade::editor
