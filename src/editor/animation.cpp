// The editor's timeline and key commands (include/primshade/editor/animation.hpp).
#include "primshade/editor/animation.hpp"

#include <algorithm>
#include <cmath>

#include "primshade/core/layer_schema.hpp"
#include "primshade/editor/document.hpp"

namespace primshade::editor {

namespace {

constexpr int kMaxFrame = 1000000;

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

// --- Timeline ---------------------------------------------------------------------------

int Timeline::frame() const { return static_cast<int>(std::floor(time_ * fps_ + 1e-6)); }

void Timeline::setTime(double seconds) {
    if (!std::isfinite(seconds)) {
        seconds = startTime();
    }
    time_ = std::clamp(seconds, startTime(), endTime());
    clock_ = time_;
}

void Timeline::setFrame(int frame) { setTime(std::clamp(frame, first_, last_) / fps_); }

void Timeline::setRange(int first, int last) {
    first_ = std::clamp(first, 0, kMaxFrame);
    last_ = std::clamp(last, first_, kMaxFrame);
    setTime(time_);
}

void Timeline::setFps(double fps) {
    const int f = frame();
    fps_ = std::isfinite(fps) ? std::clamp(fps, 1.0, 240.0) : 24.0;
    setFrame(f);
}

void Timeline::play() {
    playing_ = true;
    clock_ = time_;
}

void Timeline::pause() {
    playing_ = false;
    clock_ = time_;
}

bool Timeline::advance(double seconds) {
    if (!playing_ || !(seconds > 0)) {
        return false;
    }
    const int before = frame();
    clock_ += seconds;
    const double span = (last_ - first_ + 1) / fps_;  // the last frame shows for 1 / fps too
    if (clock_ >= startTime() + span) {
        clock_ = startTime() + std::fmod(clock_ - startTime(), span);
    }
    const int f = std::clamp(static_cast<int>(std::floor(clock_ * fps_ + 1e-6)), first_, last_);
    time_ = f / fps_;
    return f != before;
}

double Timeline::secondsToNextFrame() const {
    const double next = (std::floor(clock_ * fps_ + 1e-6) + 1.0) / fps_;
    return std::max(next - clock_, 0.0);
}

// --- driver values ----------------------------------------------------------------------

std::optional<CursorSample> sampleCursor(const image::GBuffer& g, int x, int y, const Style& style,
                                         const FrameContext& ctx) {
    if (x < 0 || y < 0 || x >= g.width || y >= g.height) {
        return std::nullopt;
    }
    const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(g.width) + static_cast<std::size_t>(x);
    if (!image::isCovered(g, i)) {
        return std::nullopt;
    }
    const Vec3d n = normalized(Vec3d{g.nx[i], g.ny[i], g.nz[i]});
    CursorSample s;
    Vec3d v{0, 0, 1};
    if (g.hasPosition()) {
        const Vec3d P{g.px[i], g.py[i], g.pz[i]};
        if (g.isPerspective() && dot(P, P) > 0) {
            v = normalized(Vec3d{-P[0], -P[1], -P[2]});
        }
        std::optional<std::array<double, 2>> range;
        if (style.depthRange) {
            range = std::array<double, 2>{style.depthRange->near, style.depthRange->far};
        } else if (g.depthRange) {
            range = g.depthRange;
        } else {
            range = ctx.depthRange;
        }
        if (range && (*range)[1] - (*range)[0] >= 1e-6) {
            s.depth = std::clamp((-P[2] - (*range)[0]) / ((*range)[1] - (*range)[0]), 0.0, 1.0);
            s.hasDepth = true;
        }
    }
    s.facing = dot(n, v);
    return s;
}

std::optional<double> driverPosition(const Style& style, int layer, Driver driver, const DriverPositions& at,
                                     const FrameContext& ctx) {
    switch (driver) {
        case Driver::Time: return at.time;
        case Driver::Depth:
            if (at.cursor && at.cursor->hasDepth) {
                return at.cursor->depth;
            }
            return std::nullopt;
        case Driver::Facing:
            if (at.cursor) {
                return at.cursor->facing;
            }
            return std::nullopt;
        case Driver::LightFacing: {
            if (layer < 0 || layer >= static_cast<int>(style.layers.size())) {
                return std::nullopt;
            }
            FrameContext c = ctx;
            c.time = at.time;
            return resolveLightDirection(style.layers[static_cast<std::size_t>(layer)].light, c)[2];
        }
        case Driver::Distance: return ctx.distance;
    }
    return std::nullopt;
}

std::pair<double, double> driverDomain(Driver driver, const Timeline& timeline, const FrameContext& ctx,
                                       const Curve* curve) {
    std::pair<double, double> d{0, 1};
    switch (driver) {
        case Driver::Time: d = {timeline.startTime(), std::max(timeline.endTime(), timeline.startTime() + 1e-3)}; break;
        case Driver::Depth:
        case Driver::Facing: d = {0, 1}; break;
        case Driver::LightFacing: d = {-1, 1}; break;
        case Driver::Distance: d = {0, std::max(2.0 * ctx.distance.value_or(1.0), 1e-3)}; break;
    }
    if (curve != nullptr && !curve->keys.empty()) {
        d.first = std::min(d.first, curve->keys.front().x);
        d.second = std::max(d.second, curve->keys.back().x);
    }
    return d;
}

double keyTolerance(Driver driver, const Timeline& timeline, std::pair<double, double> domain) {
    if (driver == Driver::Time) {
        return 0.5 / timeline.fps();
    }
    return (domain.second - domain.first) / 200.0;
}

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

const char* driverName(Driver driver) { return enumName(driver); }

bool dependsOnTime(const Style& style) {
    const auto timed = [](const Param& p) {
        const Curve* c = p.curve();
        return c != nullptr && c->driver == Driver::Time;
    };
    for (const Layer& L : style.layers) {
        if (!L.enabled) {
            continue;
        }
        for (const ParamInfo& info : paramInfos()) {
            if (timed(layerParam(L, info.id))) {
                return true;
            }
        }
        if (const auto* ae = std::get_if<AzimuthElevation>(&L.light.direction);
            ae != nullptr && (timed(ae->azimuth) || timed(ae->elevation))) {
            return true;
        }
        if (const auto* rc = std::get_if<RampCurve>(&L.ramp); rc != nullptr && rc->driver == Driver::Time) {
            return true;
        }
    }
    return false;
}

// --- commands ---------------------------------------------------------------------------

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
    if (paramOf(doc.style(), layer, id) == nullptr || !std::isfinite(x)) {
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
    if (paramOf(doc.style(), layer, id) == nullptr || !std::isfinite(x) || !std::isfinite(y)) {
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
    const Param* cur = paramOf(doc.style(), layer, id);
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
    const Param* cur = paramOf(doc.style(), layer, id);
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
    const Param* cur = paramOf(doc.style(), layer, id);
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
    const Param* cur = paramOf(doc.style(), layer, id);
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
    const Param* cur = paramOf(doc.style(), layer, id);
    if (cur == nullptr || cur->isConstant()) {
        return;
    }
    doc.edit(keyLabel(id, "remove the keys of"), [&](Style& s) {
        Param& p = paramRef(s, layer, id);
        p = p.evaluate(x);
    });
}

// --- pins -------------------------------------------------------------------------------

std::optional<ViewPoint> projectToView(const Vec3d& p, const Camera& camera, const Mat4d& objectToWorld, int width,
                                       int height) {
    const Vec3d v = transformPoint(transformPoint(p, objectToWorld), camera.worldToCamera);
    const Mat4d proj = camera.projectionMatrix();
    std::array<double, 4> clip{};
    for (std::size_t j = 0; j < 4; ++j) {
        clip[j] = v[0] * proj[0][j] + v[1] * proj[1][j] + v[2] * proj[2][j] + proj[3][j];
    }
    if (!(clip[3] > 0)) {
        return std::nullopt;  // behind the camera
    }
    ViewPoint out;
    out.x = (clip[0] / clip[3] * 0.5 + 0.5) * width;
    out.y = (0.5 - clip[1] / clip[3] * 0.5) * height;
    out.view = v;
    if (!(out.x >= 0 && out.y >= 0 && out.x < width && out.y < height)) {
        return std::nullopt;
    }
    return out;
}

bool hiddenBySurface(const image::GBuffer& g, const ViewPoint& p) {
    const auto x = static_cast<int>(p.x), y = static_cast<int>(p.y);
    if (!g.hasPosition() || x < 0 || y < 0 || x >= g.width || y >= g.height) {
        return false;
    }
    const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(g.width) + static_cast<std::size_t>(x);
    return image::isCovered(g, i) && g.pz[i] > p.view[2] + 0.02 * std::abs(p.view[2]);
}

// --- keyed ramps ------------------------------------------------------------------------

int rampKeyAt(const RampCurve& ramp, double x, double tolerance) { return nearestKey(ramp.keys, x, tolerance); }

void addRampKey(Document& doc, int layer, double x, Driver driverIfPlain, double tolerance) {
    if (layer < 0 || layer >= static_cast<int>(doc.style().layers.size()) || !std::isfinite(x)) {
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
    if (layer < 0 || layer >= static_cast<int>(doc.style().layers.size())) {
        return;
    }
    const auto* rc = std::get_if<RampCurve>(&doc.style().layers[static_cast<std::size_t>(layer)].ramp);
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
    if (layer < 0 || layer >= static_cast<int>(doc.style().layers.size())) {
        return;
    }
    const auto* rc = std::get_if<RampCurve>(&doc.style().layers[static_cast<std::size_t>(layer)].ramp);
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
