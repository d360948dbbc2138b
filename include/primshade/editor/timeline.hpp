// The editor's clock and where things are in its view, without any window code: the
// timeline (time, play and pause, frame range, fps), the driver values under the cursor
// (SPEC §6) and the view's pins of anchored lights. The key commands are in keys.hpp.
#pragma once

#include <optional>
#include <utility>

#include "primshade/core/camera.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/layer_schema.hpp"
#include "primshade/core/param.hpp"
#include "primshade/image/gbuffer.hpp"

namespace primshade::editor {

using ParamId = LayerParamId;  // layer_schema.hpp

// The clock of the editor's view: the time the view shows (seconds), the frame range
// first..last (inclusive, frame n at n / fps as `primshade render --frames A:B --fps F`),
// playing or paused.
class Timeline {
public:
    double time() const { return time_; }
    bool playing() const { return playing_; }
    int firstFrame() const { return first_; }
    int lastFrame() const { return last_; }
    double fps() const { return fps_; }
    double startTime() const { return first_ / fps_; }
    double endTime() const { return last_ / fps_; }
    // The frame shown: the last frame at or before the time.
    int frame() const;

    // Scrubbing: the time clamped to [startTime, endTime] (NaN: startTime).
    void setTime(double seconds);
    void setFrame(int frame);  // clamped to the range
    // first and last clamped to [0, 1000000] and ordered (last >= first); the time stays in range.
    void setRange(int first, int last);
    // Clamped to [1, 240] (NaN: 24); the frame shown stays the same.
    void setFps(double fps);

    void play();
    void pause();
    void toggle() { playing_ ? pause() : play(); }

    // While playing: moves the clock by `seconds` of wall time and shows the frame it
    // reached (whole frames), wrapping past the last frame to the first. Returns true
    // when the frame shown changed. Paused: does nothing.
    bool advance(double seconds);
    // While playing: the wall time until the next frame is due (seconds, >= 0).
    double secondsToNextFrame() const;

    bool operator==(const Timeline&) const = default;

private:
    double time_ = 0;
    double clock_ = 0;  // the continuous playback position (seconds)
    bool playing_ = false;
    int first_ = 0;
    int last_ = 96;
    double fps_ = 24;
};

// The per-pixel driver values of SPEC §6 at one pixel of the view's G-buffer.
struct CursorSample {
    double depth = 0;   // clamp((-P.z - near) / (far - near), 0, 1); 0 without a depth range
    double facing = 0;  // n.v, v = normalize(-P) (perspective) or (0, 0, 1)
    bool hasDepth = false;
};

// The depth and facing at pixel (x, y) (row 0 at the top, as the view's G-buffer is read
// back) of `g`, with the depth range of `style` or else `ctx` (SPEC §6). nullopt where the
// pixel is outside or not covered.
std::optional<CursorSample> sampleCursor(const image::GBuffer& g, int x, int y, const Style& style,
                                         const FrameContext& ctx);

// The driver values that key buttons key at: the timeline's time, the depth and facing
// last seen under the cursor on the model.
struct DriverPositions {
    double time = 0;
    std::optional<CursorSample> cursor;
};

// Where a key of `driver` goes now on layer `layer`: the time, the cursor's depth or
// facing, the layer's l.v (its light as the style writes it, before anchors) or the
// camera distance of `ctx`. nullopt when not known (no cursor sample, no distance).
std::optional<double> driverPosition(const Style& style, int layer, Driver driver, const DriverPositions& at,
                                     const FrameContext& ctx);

// The interval the curve editor plots for `driver`: the timeline's range (time), [0, 1]
// (depth, facing), [-1, 1] (light_facing), [0, 2 x the camera distance] (distance),
// widened to hold every key of `curve` (may be null).
std::pair<double, double> driverDomain(Driver driver, const Timeline& timeline, const FrameContext& ctx,
                                       const Curve* curve);

// How close a key must be to a driver value to be "at" it: half a frame for time, 1/200
// of the domain otherwise.
double keyTolerance(Driver driver, const Timeline& timeline, std::pair<double, double> domain);

const char* driverName(Driver driver);  // the style file's name ("light_facing")

// Whether the enabled layers of `style` change with time (a time curve on a parameter, a
// light angle or a keyed ramp): playback redraws the view only then.
bool dependsOnTime(const Style& style);

// --- pins of anchored lights ------------------------------------------------------------

struct ViewPoint {
    double x = 0, y = 0;  // view pixels: x right, y down from the top row
    Vec3d view{0, 0, 0};  // the point in view space
};

// Object-space point `p` seen through `camera` (objectToWorld, then worldToCamera and the
// projection) on a width x height view; nullopt behind the camera or outside the view.
std::optional<ViewPoint> projectToView(const Vec3d& p, const Camera& camera, const Mat4d& objectToWorld, int width,
                                       int height);
// Whether the G-buffer's surface at the point's pixel (rows top first, the view's size)
// is in front of it by more than 2% of its depth: the point is hidden by the model.
bool hiddenBySurface(const image::GBuffer& g, const ViewPoint& p);

}  // namespace primshade::editor
