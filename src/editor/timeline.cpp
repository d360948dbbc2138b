// The editor's timeline, the driver values under the cursor and the view's pins
// (include/primshade/editor/timeline.hpp).
#include "primshade/editor/timeline.hpp"

#include <algorithm>
#include <cmath>

#include "primshade/core/layer_schema.hpp"
#include "primshade/editor/document.hpp"  // paramInfos

namespace primshade::editor {

namespace {

constexpr int kMaxFrame = 1000000;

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

}  // namespace primshade::editor
