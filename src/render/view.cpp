// The editor's interactive view (include/primshade/render/view.hpp).
#include "primshade/render/view.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <vector>

#include <tbb/parallel_for.h>

#include "crop.hpp"
#include "primshade/core/color.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/stopwatch.hpp"
#include "primshade/gl/context.hpp"
#include "primshade/gl/renderer.hpp"

namespace primshade::render {

namespace {

// The linear values at which the sRGB byte steps up: byte(x) = number of thresholds <= x,
// the same byte as floor(255 linearToSrgb(x) + 0.5) up to float rounding at the steps.
const std::array<float, 255>& linearByteThresholds() {
    static const std::array<float, 255> table = [] {
        std::array<float, 255> t{};
        for (int i = 1; i <= 255; ++i) {
            t[static_cast<std::size_t>(i - 1)] = srgbToLinear((static_cast<float>(i) - 0.5f) / 255.0f);
        }
        return t;
    }();
    return table;
}

float quantiseSrgb(float x) {
    if (!(x > 0.0f)) {
        return 0.0f;
    }
    return std::min(x, 1.0f);
}

// floor(255 x + 0.5) of x clamped to [0, 1] (NaN: 0): truncation is the floor of that
// positive value, and the loops over it vectorise.
unsigned char byteOf(float srgb) {
    // NOLINTNEXTLINE(bugprone-incorrect-roundings): the value is >= 0.5, where this is lround
    return static_cast<unsigned char>(static_cast<int>(255.0f * quantiseSrgb(srgb) + 0.5f));
}

// For x in (0, 1], the byte of the smallest float whose top 16 bits are those of x: the
// search for x's byte starts there and steps over the thresholds in between (at most one:
// a bucket spans less than the gap between two thresholds), so the byte is exact.
constexpr std::uint32_t kOneBits = 0x3F800000u;  // 1.0f
const std::vector<unsigned char>& linearByteBuckets() {
    static const std::vector<unsigned char> table = [] {
        const auto& t = linearByteThresholds();
        std::vector<unsigned char> b((kOneBits >> 16) + 1);
        for (std::uint32_t i = 0; i < b.size(); ++i) {
            const float x = std::bit_cast<float>(i << 16);
            b[i] = static_cast<unsigned char>(std::upper_bound(t.begin(), t.end(), x) - t.begin());
        }
        return b;
    }();
    return table;
}

// The tables passed in: the loop over a row looks them up once, not per channel.
unsigned char byteOfLinear(float linear, const float* thresholds, const unsigned char* buckets) {
    if (!(linear > 0.0f)) {
        return 0;
    }
    const std::uint32_t bits = std::bit_cast<std::uint32_t>(linear);
    if (bits >= kOneBits) {
        return 255;
    }
    unsigned b = buckets[bits >> 16];
    while (b < 255 && linear >= thresholds[b]) {
        ++b;
    }
    return static_cast<unsigned char>(b);
}

// SPEC §6b's visibility reference at the view's size: the nearest of each k x k block of
// the G-buffer's samples.
lines::DepthImage viewDepth(const image::GBuffer& g, int k, const RenderSettings& settings) {
    const int W = settings.width * k, H = settings.height * k;
    lines::DepthImage depth;
    depth.width = settings.width;
    depth.height = settings.height;
    depth.depth.assign(static_cast<std::size_t>(depth.width) * static_cast<std::size_t>(depth.height),
                       std::numeric_limits<float>::infinity());
    for (int y = 0; y < H; ++y) {
        for (int x = 0; x < W; ++x) {
            const std::size_t i =
                static_cast<std::size_t>(y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x);
            if (g.a[i] > 0 && g.nx[i] * g.nx[i] + g.ny[i] * g.ny[i] + g.nz[i] * g.nz[i] > 1e-12f) {
                float& d = depth.depth[static_cast<std::size_t>(y / k) * static_cast<std::size_t>(depth.width) +
                                       static_cast<std::size_t>(x / k)];
                d = std::min(d, -g.pz[i]);
            }
        }
    }
    return depth;
}

}  // namespace

namespace {

// How display bytes are made from colour values (displayBytes).
struct DisplayConversion {
    bool linear = false;   // the frame's blend space is linear: sRGB-encoded here
    bool checker = false;  // a transparent background over grey checkers
    const float* thresholds = linearByteThresholds().data();
    const unsigned char* buckets = linearByteBuckets().data();
};

// Display bytes of `count` pixels of output row `outRow` from column x0 on, into dst (4
// bytes a pixel): the colour values from src, 4 floats a pixel, `step` floats apart (0: one
// colour for every pixel).
// One pixel's display bytes from colour p, over a light (0.8) or dark (0.6) checker where
// conv.checker.
void displayPixel(const float* p, bool light, const DisplayConversion& conv, unsigned char* q) {
    if (conv.checker) {
        // Display values (sRGB-encoded straight colour) over grey checkers (as display.frag).
        const float a = std::clamp(p[3], 0.0f, 1.0f);
        const float g = light ? 0.8f : 0.6f;
        for (int c = 0; c < 3; ++c) {
            const float s = conv.linear ? linearToSrgb(std::clamp(p[c], 0.0f, 1.0f)) : quantiseSrgb(p[c]);
            q[c] = byteOf(s * a + g * (1.0f - a));
        }
    } else if (conv.linear) {
        for (int c = 0; c < 3; ++c) {
            q[c] = byteOfLinear(p[c], conv.thresholds, conv.buckets);
        }
    } else {
        for (int c = 0; c < 3; ++c) {
            q[c] = byteOf(p[c]);
        }
    }
    q[3] = 255;
}

void displayRow(const float* src, std::size_t step, int x0, int count, int outRow, const DisplayConversion& conv,
                unsigned char* dst) {
    const auto lightAt = [&](int x) { return (((x / 8) + (outRow / 8)) & 1) == 0; };
    if (step == 0) {
        // One colour for every pixel (the background): its bytes made once (once a checker).
        unsigned char bytes[2][4];
        displayPixel(src, true, conv, bytes[0]);
        displayPixel(src, false, conv, bytes[1]);
        for (int i = 0; i < count; ++i) {
            std::memcpy(dst + static_cast<std::size_t>(4 * i), bytes[conv.checker && !lightAt(x0 + i) ? 1 : 0], 4);
        }
        return;
    }
    for (int i = 0; i < count; ++i) {
        displayPixel(src + step * static_cast<std::size_t>(i), conv.checker && lightAt(x0 + i), conv,
                     dst + static_cast<std::size_t>(4 * i));
    }
}

DisplayConversion conversionFor(const FrameUniforms& frame, bool checkerboard) {
    DisplayConversion conv;
    conv.linear = static_cast<BlendSpace>(frame.blendSpace) == BlendSpace::Linear;
    conv.checker = checkerboard && frame.transparent != 0;
    return conv;
}

// The smallest rectangle holding a and b (empty ones ignored).
std::array<int, 4> bounding(const std::array<int, 4>& a, const std::array<int, 4>& b) {
    const bool ea = a[2] <= 0 || a[3] <= 0, eb = b[2] <= 0 || b[3] <= 0;
    if (ea || eb) {
        return ea ? b : a;
    }
    const int x0 = std::min(a[0], b[0]), y0 = std::min(a[1], b[1]);
    const int x1 = std::max(a[0] + a[2], b[0] + b[2]), y1 = std::max(a[1] + a[3], b[1] + b[3]);
    return {x0, y0, x1 - x0, y1 - y0};
}

}  // namespace

void displayBytes(const image::ImageF& color, const FrameUniforms& frame, bool checkerboard, bool bottomUp,
                  std::vector<unsigned char>& out) {
    const int w = color.width, h = color.height;
    out.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
    const DisplayConversion conv = conversionFor(frame, checkerboard);
    tbb::parallel_for(0, h, [&](int y) {
        const int outRow = bottomUp ? h - 1 - y : y;
        displayRow(color.row(y), 4, 0, w, outRow, conv,
                   out.data() + static_cast<std::size_t>(outRow) * static_cast<std::size_t>(w) * 4);
    });
}

ViewRenderer::ViewRenderer(gl::Context& context) : context_(&context) {
    renderer_ = std::make_unique<gl::Renderer>(*context_);
}

ViewRenderer::~ViewRenderer() = default;

void ViewRenderer::setMesh(const geometry::Mesh& mesh) { setMesh(mesh, geometry::boundingSphere(mesh)); }

void ViewRenderer::setMesh(const geometry::Mesh& mesh, const BoundingSphere& framing) {
    renderer_->setMesh(mesh);
    objectSphere_ = framing;
    materialNames_.clear();
    for (const auto& m : mesh.materials) {
        materialNames_.push_back(m.name);
    }
    hasMesh_ = true;
    ++meshGeneration_;
    lineMesh_.positions = mesh.positions;
    lineMesh_.indices = mesh.indices;
    lineMesh_.materialIds = mesh.materialIds;
    edges_.reset();
    strokeKey_.reset();
    key_.reset();
    newGBuffer();
    viewGBuffer_.reset();
}

unsigned ViewRenderer::texture() const { return renderer_->displayTexture(); }

std::string ViewRenderer::rendererName() const { return context_->info().renderer; }

bool ViewRenderer::isSoftware() const { return context_->info().software; }

bool ViewRenderer::coverageIsCheap(int samples) const { return renderer_->coverageIsCheap(samples); }

ViewFrameInfo ViewRenderer::render(const Style& style, const RenderSettings& settings, const ViewOptions& options) {
    if (!hasMesh_) {
        throw Error("view: no mesh");
    }
    const int k = supersamplingGrid(settings.samples);
    const Camera camera = sceneCamera(objectSphere_, settings);
    const Mat4d objectToWorld = upAxisTransform(settings.up);
    FrameSet frames = resolveFrames(style, materialNames_, sceneFrameContext(camera, settings, objectSphere_));
    const FrameUniforms resolved = frames.styles[0];
    const auto curvatureSource = static_cast<CurvatureSource>(resolved.curvatureSource);
    // The screen-curvature pass stores κ_s in the G-buffer's K (as SceneRenderer::render).
    for (FrameUniforms& f : frames.styles) {
        f.curvatureSource = static_cast<std::int32_t>(CurvatureSource::Object);
    }
    const FrameUniforms& frame = frames.styles[0];

    ViewFrameInfo info;
    GeometryKey key;
    key.worldToCamera = camera.worldToCamera;
    key.projection = camera.projectionMatrix();
    key.width = settings.width;
    key.height = settings.height;
    key.k = k;
    key.curvatureSource = static_cast<int>(curvatureSource);
    key.coverageSamples = settings.coverageSamples;
    key.normalMaps = settings.normalMaps;
    key.mesh = meshGeneration_;
    const int W = settings.width * k, H = settings.height * k;
    if (!key_ || !(*key_ == key)) {
        renderer_->setNormalMaps(settings.normalMaps);
        auto t = SteadyClock::now();
        renderer_->renderGBuffer(camera, objectToWorld, W, H, curvatureSource, settings.coverageSamples);
        info.gbufferMs = msSince(t);
        info.gbufferRendered = true;
        key_ = key;
        newGBuffer();
        viewGBuffer_.reset();
    }
    // SPEC §3b: the shadow amounts follow the casting lights (a moved light reads the cached
    // G-buffer back again); a style without casting layers does nothing here.
    std::vector<float> shadowLights;
    for (const std::size_t l : frame.shadowLayers()) {
        const LayerUniforms& L = frame.layers[l];
        shadowLights.insert(shadowLights.end(),
                            {L.light[0], L.light[1], L.light[2], L.shadowSoftness, static_cast<float>(L.sourceIndex)});
    }
    if (!shadowLights.empty() && (info.gbufferRendered || shadowLights != shadowLights_)) {
        renderer_->renderShadows(frame);
        newGBuffer();
    }
    shadowLights_ = std::move(shadowLights);
    camera_ = camera;
    objectToWorld_ = objectToWorld;
    frame_ = resolved;
    width_ = settings.width;
    height_ = settings.height;

    // On a software rasteriser (llvmpipe) every frame goes through the C++ engine: on the
    // mesh's rectangle of a one-sample frame it costs less than the specialized GLSL pass
    // (docs/PERFORMANCE.md, the orbit) and compiles no program while a slider or the camera
    // moves. SPEC §6b lines are drawn over the C++ engine's pixels, from the read-back depth.
    const bool drawLines = lines::hasLines(style);
    const bool cpuPath = options.forceCpu || k > 1 || options.aovs || drawLines || context_->info().software;
    if (!cpuPath) {
        shaded_ = {};
        shadedCropped_ = false;
        renderer_->setShadingProgram(gl::ShadingProgram::Uniform);
        auto t = SteadyClock::now();
        renderer_->renderShading(frames, settings.smooth, false);
        renderer_->displayShading(static_cast<BlendSpace>(frame.blendSpace) == BlendSpace::Linear,
                                  options.checkerboard);
        info.shadeMs = msSince(t);
        info.path = "gl uniform";
        displayKey_.reset();  // the display texture is the GL pass's, not bytes_
        return info;
    }
    cpu::ShadeOptions shadeOptions;
    shadeOptions.smooth = settings.smooth;
    shadeOptions.aovs = options.aovs && k == 1;
    // A frame of one sample per pixel, without AOVs or lines, shades only the mesh's
    // rectangle of the G-buffer: every pixel outside it is background.
    if (k == 1 && !options.aovs && !drawLines) {
        info.path = cropValid_ ? "cpu (cached G-buffer)" : "cpu";
        if (!cropValid_) {
            auto t = SteadyClock::now();
            cropRect_ = image::quadAligned(renderer_->coveredRect(), W, H);
            // The CPU's G-buffer of that rectangle as it is, where the renderer has one.
            lentCrop_ = renderer_->lendGBuffer(cropRect_);
            if (lentCrop_ == nullptr) {
                renderer_->readBackGBuffer(crop_, cropRect_);
            }
            cropValid_ = true;
            info.readbackMs = msSince(t);
        }
        auto t = SteadyClock::now();
        shadeCropped(frames, shadeOptions, info);
        info.shadeMs = msSince(t);
        t = SteadyClock::now();
        displayCropped(frame, options.checkerboard);
        info.displayMs = msSince(t);
        return info;
    }
    info.path = fullValid_ ? "cpu (cached G-buffer)" : "cpu";
    if (!fullValid_) {
        auto t = SteadyClock::now();
        readBackFull();
        info.readbackMs = msSince(t);
    }
    auto t = SteadyClock::now();
    shadedCropped_ = false;
    if (k > 1) {
        shaded_ = cpu::shade(full_, frames, shadeOptions);
        shaded_.color = resolveSupersampled(shaded_.color, k, frame);
    } else {
        // Into the last frame's buffers; only the changed layers' first pass (ShadeCache).
        shadeInto(full_, frames, shadeOptions, shaded_, info);
    }
    if (drawLines) {
        lines::prepareEdges(edges_, lineMesh_, style);
        lines::LineView view;
        view.objectToView = multiply(objectToWorld, camera.worldToCamera);
        view.camera = camera;
        view.width = settings.width;
        view.height = settings.height;
        view.time = settings.time;
        view.distance = camera.distance;
        const FrameContext context = sceneFrameContext(camera, settings, objectSphere_);
        const auto range = style.depthRange ? std::array<double, 2>{style.depthRange->near, style.depthRange->far}
                                            : context.depthRange.value_or(std::array<double, 2>{0, 1});
        view.depthNear = range[0];
        view.depthFar = range[1];
        StrokeKey strokeKey{style.lines,   view.objectToView, camera.projectionMatrix(),
                            view.width,    view.height,       view.time,
                            view.distance, view.depthNear,    view.depthFar,
                            generation_};
        if (!strokeKey_ || !(*strokeKey_ == strokeKey)) {
            strokeKey_.reset();
            strokes_ = lines::extractStrokes(style, *edges_, view, viewDepth(full_, k, settings));
            strokeKey_ = std::move(strokeKey);
        }
        lines::drawStrokes(strokes_, style, frame, shaded_.color, 0);
    }
    info.shadeMs = msSince(t);
    t = SteadyClock::now();
    displayBytes(shaded_.color, frame, options.checkerboard, true, bytes_);
    renderer_->uploadDisplay(bytes_.data(), settings.width, settings.height);
    displayKey_.reset();  // not the background outside a rectangle: the next cropped frame writes every byte
    info.displayMs = msSince(t);
    return info;
}

void ViewRenderer::newGBuffer() {
    ++generation_;
    fullValid_ = cropValid_ = false;
    lentCrop_ = nullptr;
}

void ViewRenderer::readBackFull() {
    renderer_->readBackGBuffer(full_);
    fullValid_ = true;
}

void ViewRenderer::shadeInto(const image::GBuffer& g, const FrameSet& frames, const cpu::ShadeOptions& shadeOptions,
                             cpu::ShadedImage& out, ViewFrameInfo& info) {
    // The cache holds the first pass of one G-buffer: cleared for another one. While the
    // camera turns (a new G-buffer this frame and the last) it is not filled (its planes
    // cost memory traffic of their own); the edit after it fills it.
    const bool same = cacheOn_ == &g && cacheGeneration_ == generation_;
    if (!same) {
        shadeCache_.clear();
        cacheOn_ = nullptr;
    }
    const bool turning = info.gbufferRendered && lastFresh_;
    lastFresh_ = info.gbufferRendered;
    if (turning && !same) {
        cpu::shade(g, frames, shadeOptions, out);
        info.layersComputed = static_cast<int>(frames.styles[0].layers.size());
        return;
    }
    cpu::shade(g, frames, shadeOptions, out, shadeCache_);
    cacheOn_ = &g;
    cacheGeneration_ = generation_;
    info.layersComputed = static_cast<int>(shadeCache_.layersComputed());
}

void ViewRenderer::shadeCropped(const FrameSet& frames, const cpu::ShadeOptions& shadeOptions, ViewFrameInfo& info) {
    const image::GBuffer& crop = lentCrop_ != nullptr ? *lentCrop_ : crop_;
    if (crop.width > 0 && crop.height > 0) {
        shadeInto(crop, frames, shadeOptions, cropShaded_, info);
    }
    background_ = detail::uncoveredColor(frames.styles[0]);  // the engine's uncovered pixels
    shadedCropped_ = true;
}

void ViewRenderer::displayCropped(const FrameUniforms& frame, bool checkerboard) {
    const int W = width_, H = height_;
    const DisplayConversion conv = conversionFor(frame, checkerboard);
    const DisplayKey key{background_, conv.linear, conv.checker, W, H};
    // bytes_ and the display texture hold the background outside displayRect_: the bytes
    // of that rectangle and of this frame's are made and uploaded again, no others.
    const std::array<int, 4> region =
        displayKey_ && *displayKey_ == key ? bounding(displayRect_, cropRect_) : std::array<int, 4>{0, 0, W, H};
    bytes_.resize(static_cast<std::size_t>(W) * static_cast<std::size_t>(H) * 4);
    const std::array<int, 4>& c = cropRect_;
    tbb::parallel_for(region[1], region[1] + region[3], [&](int row) {  // GL rows: bytes_'s rows
        unsigned char* out = bytes_.data() + 4 * static_cast<std::size_t>(row) * static_cast<std::size_t>(W);
        const int x0 = region[0], x1 = region[0] + region[2];
        if (row < c[1] || row >= c[1] + c[3] || c[2] <= 0) {
            displayRow(background_.data(), 0, x0, x1 - x0, row, conv, out + 4 * x0);
            return;
        }
        const int cx0 = std::max(x0, c[0]), cx1 = std::min(x1, c[0] + c[2]);
        displayRow(background_.data(), 0, x0, cx0 - x0, row, conv, out + 4 * x0);
        const float* src = cropShaded_.color.row(c[1] + c[3] - 1 - row) + static_cast<std::size_t>(4 * (cx0 - c[0]));
        displayRow(src, 4, cx0, cx1 - cx0, row, conv, out + 4 * cx0);
        displayRow(background_.data(), 0, cx1, x1 - cx1, row, conv, out + 4 * cx1);
    });
    renderer_->uploadDisplay(bytes_.data(), W, H, region);
    displayKey_ = key;
    displayRect_ = cropRect_;
}

const cpu::ShadedImage& ViewRenderer::shaded() {
    if (shadedCropped_) {
        // The whole frame: the background, the shaded rectangle over it.
        shaded_.u.clear();
        shaded_.intensity.clear();
        detail::composeCropped(cropShaded_.color, cropRect_, background_, width_, height_, shaded_.color);
        shadedCropped_ = false;
    }
    return shaded_;
}

const image::GBuffer* ViewRenderer::gbuffer() {
    if (!key_) {
        return nullptr;
    }
    if (key_->k == 1) {
        if (!fullValid_) {
            readBackFull();
        }
        return &full_;
    }
    if (!viewGBuffer_) {
        // Supersampled view: the picking G-buffer at the view's own size, then the
        // supersampled one again for the next style-only frame.
        renderer_->renderGBuffer(camera_, objectToWorld_, key_->width, key_->height,
                                 static_cast<CurvatureSource>(key_->curvatureSource), key_->coverageSamples);
        viewGBuffer_ = renderer_->readBackGBuffer();
        renderer_->renderGBuffer(camera_, objectToWorld_, key_->width * key_->k, key_->height * key_->k,
                                 static_cast<CurvatureSource>(key_->curvatureSource), key_->coverageSamples);
    }
    return &*viewGBuffer_;
}

}  // namespace primshade::render
