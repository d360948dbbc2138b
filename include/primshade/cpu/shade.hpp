// primshade::cpu: styles shaded on G-buffers on the CPU (SPEC §2–§5, §7).
//
// Two implementations of one model: `shade` is the engine (blocked structure-of-arrays,
// explicit SIMD through Highway with run-time target dispatch, multi-threaded with
// oneTBB); `shadeReference` runs core's scalar reference (shading.hpp) pixel by pixel
// and is what the engine is tested against. Both are deterministic: every pixel is
// computed independently of the partition.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "primshade/core/frame.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"

namespace primshade::cpu {

struct ShadeOptions {
    bool aovs = false;    // also produce u and I per enabled layer
    int threads = 0;      // 0: every hardware thread; 1: the calling thread only
    bool smooth = false;  // SPEC §4b edge smoothing of hard steps and constant ramps (final images)
};

struct ShadedImage {
    // RGBA in the style's blend space. Opaque background: colour over background,
    // alpha 1. Transparent: straight colour, alpha = coverage (0, 0, 0, 0 where uncovered).
    image::ImageF color;
    // Per enabled layer (FrameUniforms::layers order), 1 channel each, exact model
    // values: u in radians (π where not shaded) and I(u) (0 where not shaded).
    std::vector<image::ImageF> u;
    std::vector<image::ImageF> intensity;
};

// Checks that `frame` can shade `gbuffer` (a perspective G-buffer, and a depth-driven
// style, need positions). Throws Error. Precondition (PRIMSHADE_EXPECTS, as for every
// function here that takes a G-buffer): the normal planes hold width x height values, and
// each optional plane is empty or holds as many (readGBuffer and the Python GBuffer give
// no other).
void checkShadeable(const image::GBuffer& gbuffer, const FrameUniforms& frame);

// The frame context a G-buffer gives: its header's camera and object transforms and
// projection, the SPEC §6 depth range (primshade:depthRange, else the covered pixels'
// view depths), and the surface for anchors without a normal (the covered pixel whose P is
// closest to the point, within 1% of its view depth). The context refers to `gbuffer`:
// use it (resolveFrame) while the G-buffer lives.
FrameContext frameContextFor(const image::GBuffer& gbuffer, double time);

// κ per pixel before the style's scale: the G-buffer's K (0 where absent) for the
// object source, the screen-space estimate of SPEC §5 for the screen source.
std::vector<float> curvatureFor(const image::GBuffer& gbuffer, CurvatureSource source);

// SPEC §5 screen curvature κ_s from the normal buffer (x right, y up, pixel units, times
// H/2); neighbours not shaded or whose view depth differs by more than 1% are excluded;
// central differences where both neighbours count, one-sided where one does, else 0.
std::vector<float> screenCurvature(const image::GBuffer& gbuffer);

ShadedImage shade(const image::GBuffer& gbuffer, const FrameUniforms& frame, const ShadeOptions& options = {});
// The same into `out`, reusing its buffers where their sizes fit (every value is written):
// a loop shading frame after frame (the editor's view) allocates and clears nothing after
// the first frame. The same values as shade().
void shade(const image::GBuffer& gbuffer, const FrameUniforms& frame, const ShadeOptions& options, ShadedImage& out);
ShadedImage shadeReference(const image::GBuffer& gbuffer, const FrameUniforms& frame, const ShadeOptions& options = {});

// SPEC §4c per-material styles: each covered pixel shaded with the style of its material
// (FrameSet::styleFor of its M, materialAt), evaluated as if the whole image had that style
// (so SPEC §4b footprints reach across material edges); the background and the AOVs are
// the top-level style's (styles[0]), at every pixel. One style: shade(gbuffer, styles[0]).
ShadedImage shade(const image::GBuffer& gbuffer, const FrameSet& set, const ShadeOptions& options = {});
void shade(const image::GBuffer& gbuffer, const FrameSet& set, const ShadeOptions& options, ShadedImage& out);
ShadedImage shadeReference(const image::GBuffer& gbuffer, const FrameSet& set, const ShadeOptions& options = {});

// What the engine keeps between calls on one G-buffer (the editor's view while a parameter
// changes): the per-pixel values of SPEC §4b's first pass (u and the ramp position of every
// layer, coverage, the per-pixel drivers). shade(..., cache) computes them again only for
// the layers whose uniforms changed (their stops, curves and keys included), for every
// layer when anything else in the frame or the G-buffer's planes or size changed, then
// composites every layer: the same values as shade(). It is used with smoothing, without
// AOVs and with one style (FrameSet::single); other calls shade as shade() and clear it.
// Memory: 4 (2 layers + 3) bytes a pixel. It cannot see a G-buffer's contents: call clear()
// whenever they may have changed (a new read-back can land in the same memory).
class ShadeCache {
public:
    ShadeCache();
    ~ShadeCache();
    ShadeCache(const ShadeCache&) = delete;
    ShadeCache& operator=(const ShadeCache&) = delete;
    ShadeCache(ShadeCache&&) noexcept;
    ShadeCache& operator=(ShadeCache&&) noexcept;
    void clear();
    // Layers whose first pass the last call computed (its frame's layer count when it
    // kept nothing): the tests' and benchmarks' view of what it saved.
    std::size_t layersComputed() const;
    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
    friend void shade(const image::GBuffer&, const FrameSet&, const ShadeOptions&, ShadedImage&, ShadeCache&);
};
void shade(const image::GBuffer& gbuffer, const FrameSet& set, const ShadeOptions& options, ShadedImage& out,
           ShadeCache& cache);

// Encodings for files (SPEC §4 "Files"). Display: sRGB-encoded, straight alpha; RGB over
// an opaque background, RGBA over a transparent one (PNG). Linear: linear light,
// premultiplied by alpha when the background is transparent; `channels` 4 (EXR RGBA) or
// 3 (PFM RGB).
image::ImageF encodeDisplay(const ShadedImage& image, const FrameUniforms& frame);
image::ImageF encodeLinear(const ShadedImage& image, const FrameUniforms& frame, int channels = 4);
// The same of a colour image (ShadedImage::color) into `out`, reusing its memory.
void encodeDisplay(const image::ImageF& color, const FrameUniforms& frame, image::ImageF& out);
void encodeLinear(const image::ImageF& color, const FrameUniforms& frame, int channels, image::ImageF& out);

}  // namespace primshade::cpu
