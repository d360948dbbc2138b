// The editor's interactive view (include/primshade/render/view.hpp).
#include "primshade/render/view.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <vector>

#include <tbb/parallel_for.h>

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

void displayBytes(const image::ImageF& color, const FrameUniforms& frame, bool checkerboard, bool bottomUp,
                  std::vector<unsigned char>& out) {
    const int w = color.width, h = color.height;
    out.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
    const bool linear = static_cast<BlendSpace>(frame.blendSpace) == BlendSpace::Linear;
    const bool checker = checkerboard && frame.transparent != 0;
    const float* thresholds = linearByteThresholds().data();
    const unsigned char* buckets = linearByteBuckets().data();
    tbb::parallel_for(0, h, [&](int y) {
        const int outRow = bottomUp ? h - 1 - y : y;
        const float* src = color.row(y);
        unsigned char* dst = out.data() + static_cast<std::size_t>(outRow) * static_cast<std::size_t>(w) * 4;
        for (int x = 0; x < w; ++x) {
            const float* p = src + static_cast<std::size_t>(4 * x);
            unsigned char* q = dst + static_cast<std::size_t>(4 * x);
            if (checker) {
                // Display values (sRGB-encoded straight colour) over grey checkers (as display.frag).
                const float a = std::clamp(p[3], 0.0f, 1.0f);
                const bool light = (((x / 8) + (outRow / 8)) & 1) == 0;
                const float g = light ? 0.8f : 0.6f;
                for (int c = 0; c < 3; ++c) {
                    const float s = linear ? linearToSrgb(std::clamp(p[c], 0.0f, 1.0f)) : quantiseSrgb(p[c]);
                    q[c] = byteOf(s * a + g * (1.0f - a));
                }
            } else if (linear) {
                for (int c = 0; c < 3; ++c) {
                    q[c] = byteOfLinear(p[c], thresholds, buckets);
                }
            } else {
                for (int c = 0; c < 3; ++c) {
                    q[c] = byteOf(p[c]);
                }
            }
            q[3] = 255;
        }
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
    cpuGBuffer_.reset();
    viewGBuffer_.reset();
}

unsigned ViewRenderer::texture() const { return renderer_->displayTexture(); }

std::string ViewRenderer::rendererName() const { return context_->info().renderer; }

bool ViewRenderer::isSoftware() const { return context_->info().software; }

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
        cpuGBuffer_.reset();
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
        cpuGBuffer_.reset();
    }
    shadowLights_ = std::move(shadowLights);
    camera_ = camera;
    objectToWorld_ = objectToWorld;
    frame_ = resolved;
    width_ = settings.width;
    height_ = settings.height;

    const bool software = context_->info().software;
    // On llvmpipe the specialized program is the fast GLSL path, but it compiles the frame
    // in (lights included): a new G-buffer whose frame is also new (a world light seen from
    // a turning camera, an edit) goes through the C++ engine instead, so no program is
    // compiled while the camera or a slider moves.
    const bool sameFrame = lastGlFrame_ && *lastGlFrame_ == frame && frames.single();
    // SPEC §6b lines are drawn over the C++ engine's pixels, from the read-back depth.
    const bool drawLines = lines::hasLines(style);
    const bool cpuPath =
        options.forceCpu || k > 1 || options.aovs || drawLines || (software && (!info.gbufferRendered || !sameFrame));
    if (!cpuPath) {
        shaded_ = {};
        renderer_->setShadingProgram(software ? gl::ShadingProgram::Specialized : gl::ShadingProgram::Uniform);
        auto t = SteadyClock::now();
        renderer_->renderShading(frames, settings.smooth, false);
        renderer_->displayShading(static_cast<BlendSpace>(frame.blendSpace) == BlendSpace::Linear,
                                  options.checkerboard);
        info.shadeMs = msSince(t);
        info.path = software ? "gl specialized" : "gl uniform";
        lastGlFrame_ = frame;
        return info;
    }
    info.path = cpuGBuffer_ ? "cpu (cached G-buffer)" : "cpu";
    lastGlFrame_ = frame;  // the next frame with a new G-buffer and this frame may use GLSL
    if (!cpuGBuffer_) {
        auto t = SteadyClock::now();
        readBack();
        info.readbackMs = msSince(t);
    }
    auto t = SteadyClock::now();
    cpu::ShadeOptions shadeOptions;
    shadeOptions.smooth = settings.smooth;
    shadeOptions.aovs = options.aovs && k == 1;
    if (k > 1) {
        shaded_ = cpu::shade(*cpuGBuffer_, frames, shadeOptions);
        shaded_.color = resolveSupersampled(shaded_.color, k, frame);
    } else {
        // Into the last frame's buffers; only the changed layers' first pass (ShadeCache).
        cpu::shade(*cpuGBuffer_, frames, shadeOptions, shaded_, shadeCache_);
        info.layersComputed = static_cast<int>(shadeCache_.layersComputed());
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
                            readBacks_};
        if (!strokeKey_ || !(*strokeKey_ == strokeKey)) {
            strokeKey_.reset();
            strokes_ = lines::extractStrokes(style, *edges_, view, viewDepth(*cpuGBuffer_, k, settings));
            strokeKey_ = std::move(strokeKey);
        }
        lines::drawStrokes(strokes_, style, frame, shaded_.color, 0);
    }
    info.shadeMs = msSince(t);
    t = SteadyClock::now();
    displayBytes(shaded_.color, frame, options.checkerboard, true, bytes_);
    renderer_->uploadDisplay(bytes_.data(), settings.width, settings.height);
    info.displayMs = msSince(t);
    return info;
}

void ViewRenderer::readBack() {
    cpuGBuffer_ = renderer_->readBackGBuffer();
    shadeCache_.clear();  // its values were of the G-buffer before
    ++readBacks_;
}

const image::GBuffer* ViewRenderer::gbuffer() {
    if (!key_) {
        return nullptr;
    }
    if (key_->k == 1) {
        if (!cpuGBuffer_) {
            readBack();
        }
        return &*cpuGBuffer_;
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
