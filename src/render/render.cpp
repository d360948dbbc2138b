// primshade::render: the pipeline of `primshade render`.
#include "primshade/render/render.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <tbb/parallel_for.h>

#include "crop.hpp"
#include "primshade/core/anchor.hpp"
#include "primshade/core/assert.hpp"
#include "primshade/core/color.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/stopwatch.hpp"
#include "primshade/gl/context.hpp"
#include "primshade/gl/renderer.hpp"

namespace primshade::render {

namespace {

// The orbit sphere in world space: the up-axis transform, then the pan.
BoundingSphere worldSphere(const BoundingSphere& objectSphere, const RenderSettings& settings) {
    BoundingSphere sphere = objectSphere;
    sphere.center = transformPoint(objectSphere.center, upAxisTransform(settings.up));
    for (std::size_t i = 0; i < 3; ++i) {
        sphere.center[i] += settings.pan[i];
    }
    return sphere;
}

}  // namespace

int supersamplingGrid(int samples) {
    const int k = static_cast<int>(std::lround(std::sqrt(static_cast<double>(std::max(samples, 0)))));
    if (samples < 1 || k * k != samples || k > 4) {
        throw Error("samples " + std::to_string(samples) + ": use 1, 4, 9 or 16 samples per pixel");
    }
    return k;
}

Mat4d upAxisTransform(UpAxis up) {
    Mat4d m = identityMatrix();
    if (up == UpAxis::Z) {
        // (x, y, z) -> (x, z, -y): object +Z becomes world +Y.
        m[1][1] = 0;
        m[1][2] = -1;
        m[2][1] = 1;
        m[2][2] = 0;
    }
    return m;
}

Camera sceneCamera(const BoundingSphere& objectSphere, const RenderSettings& settings) {
    const double aspect = static_cast<double>(settings.width) / settings.height;
    const BoundingSphere sphere = worldSphere(objectSphere, settings);
    return settings.view ? lookAtCamera(sphere, *settings.view, aspect) : orbitCamera(sphere, settings.camera, aspect);
}

FrameContext sceneFrameContext(const Camera& camera, const RenderSettings& settings) {
    FrameContext context;
    context.time = settings.time;
    context.worldToCamera = camera.worldToCamera;
    context.objectToWorld = upAxisTransform(settings.up);
    context.distance = camera.distance;
    context.worldLightTurnDeg = settings.lightTurnDeg;
    context.orthographic = camera.projection == Projection::Orthographic;
    return context;
}

FrameContext sceneFrameContext(const Camera& camera, const RenderSettings& settings,
                               const BoundingSphere& objectSphere) {
    FrameContext context = sceneFrameContext(camera, settings);
    context.depthRange = sphereDepthRange(camera, worldSphere(objectSphere, settings));
    return context;
}

SceneRenderer::SceneRenderer() : ownedContext_(gl::Context::createHeadless()), context_(ownedContext_.get()) {
    renderer_ = std::make_unique<gl::Renderer>(*context_);
}

SceneRenderer::SceneRenderer(gl::Context& context) : context_(&context) {
    renderer_ = std::make_unique<gl::Renderer>(*context_);
}

SceneRenderer::~SceneRenderer() = default;

void SceneRenderer::setMesh(const geometry::Mesh& mesh) { setMesh(mesh, geometry::boundingSphere(mesh)); }

void SceneRenderer::setMesh(const geometry::Mesh& mesh, const BoundingSphere& framing) {
    renderer_->setMesh(mesh);
    objectSphere_ = framing;
    keepSurface(mesh);
    edges_.reset();
    hasMesh_ = true;
}

void SceneRenderer::keepSurface(const geometry::Mesh& mesh) {
    mesh_.positions = mesh.positions;  // for anchored lights (closestSurfacePoint)
    mesh_.normals = mesh.normals;
    mesh_.tangents = mesh.tangents;
    mesh_.indices = mesh.indices;
    mesh_.materialIds = mesh.materialIds;  // material lines (SPEC §6b)
    materialNames_.clear();                // SPEC §4c: the G-buffer's names, for the style's "materials"
    for (const auto& m : mesh.materials) {
        materialNames_.push_back(m.name);
    }
}

void SceneRenderer::updateMesh(const geometry::Mesh& mesh) {
    if (!hasMesh_) {
        setMesh(mesh);
        return;
    }
    renderer_->setMesh(mesh);
    keepSurface(mesh);  // a deforming mesh: anchors follow it
    edges_.reset();     // and lines
}

std::vector<std::string> SceneRenderer::lineWarnings(const Style& style) {
    if (!lines::hasLines(style) || !hasMesh_) {
        return {};
    }
    lines::prepareEdges(edges_, mesh_, style);
    return lines::lineWarnings(style, *edges_);
}

void SceneRenderer::releaseContext() { context_->releaseCurrent(); }

std::string SceneRenderer::rendererName() const { return context_->info().renderer; }

bool SceneRenderer::isSoftware() const { return context_->info().software; }

namespace {

// Output rows of a band: GL window rows [bottom, bottom + count) (row 0 at the bottom).
struct BandRows {
    int bottom = 0;
    int count = 0;
};

// The view-depth pass's bands (SceneRenderer::lineDepth) hold this many times the samples
// of a G-buffer band: 8 x 256 Ki samples, about 24 MB.
constexpr std::int64_t kDepthBandFactor = 8;

// Rows computed around a band for what reads neighbours (SPEC §5 κ_s: one row each side);
// even, so that the SPEC §4b quads of the band's targets are the frame's.
constexpr int kBandMargin = 2;

// The bands of a frame, top first. Every band's bottom row is even in GL rows, so the
// SPEC §4b 2x2 quads (pairs of GL rows from the bottom) of each band are the frame's; the
// top band is one row short when the height is odd (its top row a quad row of its own).
std::vector<BandRows> frameBands(int width, int height, int k, std::int64_t maxPixels) {
    const std::int64_t perRow = static_cast<std::int64_t>(width) * k * k;
    if (maxPixels <= 0 || perRow * height <= maxPixels) {
        return {{0, height}};
    }
    std::int64_t h = std::max<std::int64_t>(2, maxPixels / perRow);
    h -= h % 2;
    const int rows = static_cast<int>(std::min<std::int64_t>(h, height));
    std::vector<BandRows> bands;
    int top = height;
    int bottom = height - rows + height % 2;
    while (top > 0) {
        const int b = std::max(bottom, 0);
        bands.push_back({b, top - b});
        top = b;
        bottom = b - rows;
    }
    return bands;
}

// Whether a frame's shading is the GLSL pass (else the C++ engine on the read-back).
bool shadesWithGl(const RenderSettings& settings, const gl::ContextInfo& context) {
    return settings.shading == ShadingBackend::Gl || (settings.shading == ShadingBackend::Auto && !context.software);
}

// SPEC §6b: whether a frame's ink lines take their depth from the read-back G-buffer of
// its one band (one sample per pixel, shaded by the C++ engine) instead of a view-depth
// pass of their own.
bool linesDepthFromBand(const RenderSettings& settings, int k, bool useGl) {
    return !useGl && k == 1 && frameBands(settings.width, settings.height, 1, settings.maxBandPixels).size() == 1;
}

void resizeImage(image::ImageF& image, int w, int h, int c) {
    image.width = w, image.height = h, image.channels = c;
    image.data.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * static_cast<std::size_t>(c));
}

// The view depth -P.z of rows [first, first + rows) of `g` into rows [top, top + rows) of
// `depth` where the pixel is covered (SPEC §4: A > 0 and |N| > 0), for SPEC §6b visibility.
void copyDepth(const image::GBuffer& g, int first, int rows, int top, lines::DepthImage& depth) {
    const auto w = static_cast<std::size_t>(g.width);
    for (int r = 0; r < rows; ++r) {
        for (std::size_t x = 0; x < w; ++x) {
            const std::size_t i = static_cast<std::size_t>(first + r) * w + x;
            if (g.a[i] > 0 && g.nx[i] * g.nx[i] + g.ny[i] * g.ny[i] + g.nz[i] * g.nz[i] > 1e-12f) {
                depth.depth[static_cast<std::size_t>(top + r) * w + x] = -g.pz[i];
            }
        }
    }
}

// Copies rows [first, first + rows) of `band` to rows [top, top + rows) of `image`.
void copyRows(const image::ImageF& band, int first, int rows, int top, image::ImageF& image) {
    const std::size_t rowFloats = static_cast<std::size_t>(band.width) * static_cast<std::size_t>(band.channels);
    std::copy_n(band.row(first), rowFloats * static_cast<std::size_t>(rows), image.row(top));
}

}  // namespace

// The memory of one band, kept from band to band and frame to frame: page faults on fresh
// memory cost more than the work on this machine (docs/PERFORMANCE.md).
struct SceneRenderer::BandBuffers {
    image::GBuffer gbuffer;  // the band's G-buffer as read back
    // A one-band frame shaded by the engine on the mesh's rectangle only (crop.hpp): that
    // rectangle's G-buffer and colour.
    image::GBuffer crop;
    cpu::ShadedImage cropShaded;
    image::ImageF lines;      // the band's line AOV (SPEC §6b)
    cpu::ShadedImage shaded;  // the engine's band at the sample resolution, or the exact AOV pass
    cpu::ShadedImage out;     // the band at the output size: colour, u, I
};

void SceneRenderer::warmUp(const Style& style, const RenderSettings& settings) {
    if (hasMesh_) {
        return;
    }
    geometry::Mesh triangle;  // the vertex layout of every mesh without an appearance
    triangle.positions = {-0.5f, -0.5f, 0.0f, 0.5f, -0.5f, 0.0f, 0.0f, 0.5f, 0.0f};
    triangle.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1};
    triangle.tangents = {1, 0, 0, 1, 0, 0, 1, 0, 0};
    triangle.curvature = {0, 0, 0};
    triangle.indices = {0, 1, 2};
    const int k = supersamplingGrid(std::max(settings.samples, 1));
    RenderSettings small = settings;
    const BoundingSphere sphere = geometry::boundingSphere(triangle);
    CurvatureSource source = CurvatureSource::Object;
    try {
        const Camera camera = sceneCamera(sphere, small);
        source = static_cast<CurvatureSource>(
            resolveFrames(style, {}, sceneFrameContext(camera, small, sphere)).styles[0].curvatureSource);
    } catch (const Error&) {
        return;  // render reports it
    }
    // The code llvmpipe compiles depends on the targets' formats and states, and on
    // whether their sides are powers of two (not on their size): stand-in targets alike.
    const std::vector<BandRows> bands = frameBands(settings.width, settings.height, k, settings.maxBandPixels);
    int rows = settings.height * k;
    if (bands.size() > 1) {
        rows = 0;
        for (const BandRows& b : bands) {
            rows = std::max(rows, k * (b.count + 2 * kBandMargin));
        }
    }
    const auto alike = [](int n) { return (n & (n - 1)) == 0 ? 16 : 24; };
    const int w = alike(settings.width * k), h = alike(rows);
    small.width = w, small.height = h;
    const Camera camera = sceneCamera(sphere, small);
    const Mat4d objectToWorld = upAxisTransform(settings.up);
    renderer_->setMesh(triangle);
    renderer_->renderGBuffer(camera, objectToWorld, w, h,
                             gl::Renderer::FrameRows{0, bands.size() > 1 ? h - 2 : h, bands.size() > 1 ? h : 0}, source,
                             settings.coverageSamples);
    if (lines::hasLines(style) && !linesDepthFromBand(settings, k, shadesWithGl(settings, context_->info()))) {
        std::vector<float> depth(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
        renderer_->renderViewDepth(camera, objectToWorld, w, h, gl::Renderer::FrameRows{0, h, 0}, depth.data());
    }
}

lines::DepthImage SceneRenderer::lineDepth(const Camera& camera, const Mat4d& objectToWorld,
                                           const RenderSettings& settings) {
    const int W = settings.width, H = settings.height;
    lines::DepthImage depth;
    depth.width = W;
    depth.height = H;
    depth.depth.resize(static_cast<std::size_t>(W) * static_cast<std::size_t>(H));
    // The view-depth pass holds 12 bytes a sample (R32F, its depth buffer, the read-back),
    // a tenth of a G-buffer band's: bands of kDepthBandFactor x the samples (one band up
    // to 1920x1080 by default).
    const std::vector<BandRows> bands = frameBands(
        W, H, 1, settings.maxBandPixels > 0 ? settings.maxBandPixels * kDepthBandFactor : settings.maxBandPixels);
    int capacity = 0;
    for (const BandRows& b : bands) {
        capacity = bands.size() == 1 ? 0 : std::max(capacity, b.count);
    }
    for (const BandRows& b : bands) {
        // Pixel centres only (one coverage sample): a rim pixel whose centre misses is
        // background here, and visibility looks at the 3 x 3 pixels around a sample anyway.
        const std::size_t top = static_cast<std::size_t>(H - (b.bottom + b.count));
        renderer_->renderViewDepth(camera, objectToWorld, W, H, gl::Renderer::FrameRows{b.bottom, b.count, capacity},
                                   depth.depth.data() + top * static_cast<std::size_t>(W));
    }
    return depth;
}

RenderResult SceneRenderer::render(const Style& style, const RenderSettings& settings) {
    const int W = settings.width, H = settings.height;
    bool whole = false;  // one band: its buffers become the result, without a copy
    cpu::ShadedImage image;
    std::optional<image::GBuffer> gbuffer;
    RenderResult result = renderBands(style, settings, [&](const RenderBand& band) {
        if (band.top == 0 && band.rows == H) {
            whole = true;
            return;
        }
        if (band.color != nullptr) {
            if (image.color.data.empty()) {
                resizeImage(image.color, W, H, 4);
            }
            copyRows(*band.color, band.first, band.rows, band.top, image.color);
        }
        if (band.u != nullptr && band.intensity != nullptr) {
            if (image.u.empty()) {
                image.u.resize(band.u->size());
                image.intensity.resize(band.u->size());
                for (std::size_t i = 0; i < band.u->size(); ++i) {
                    resizeImage(image.u[i], W, H, 1);
                    resizeImage(image.intensity[i], W, H, 1);
                }
            }
            for (std::size_t i = 0; i < band.u->size(); ++i) {
                copyRows((*band.u)[i], band.first, band.rows, band.top, image.u[i]);
                copyRows((*band.intensity)[i], band.first, band.rows, band.top, image.intensity[i]);
            }
        }
        if (band.gbuffer != nullptr) {
            const image::GBuffer& g = *band.gbuffer;
            if (!gbuffer) {
                gbuffer = image::GBuffer{};
                gbuffer->width = W, gbuffer->height = H;
                gbuffer->worldToCamera = g.worldToCamera;
                gbuffer->objectToWorld = g.objectToWorld;
                gbuffer->projection = g.projection;
                gbuffer->depthRange = g.depthRange;
            }
            gbuffer->materials = g.materials;
            using image::GBuffer;
            for (auto plane : {&GBuffer::nx, &GBuffer::ny, &GBuffer::nz, &GBuffer::px, &GBuffer::py, &GBuffer::pz,
                               &GBuffer::tx, &GBuffer::ty, &GBuffer::tz, &GBuffer::k, &GBuffer::a, &GBuffer::cr,
                               &GBuffer::cg, &GBuffer::cb, &GBuffer::m}) {
                const std::vector<float>& from = g.*plane;
                std::vector<float>& to = *gbuffer.*plane;
                if (from.empty()) {
                    continue;
                }
                to.resize(gbuffer->pixelCount());
                const auto w = static_cast<std::size_t>(W);
                std::copy_n(from.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(band.first) * w),
                            static_cast<std::size_t>(band.rows) * w,
                            to.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(band.top) * w));
            }
        }
    });
    if (whole) {
        result.image = std::move(bands_->out);
        if (!settings.aovs) {
            result.image.u.clear();  // what an earlier frame with AOVs left
            result.image.intensity.clear();
        }
        if (settings.keepGBuffer) {
            result.gbuffer = std::move(bands_->gbuffer);
        }
    } else {
        result.image = std::move(image);
        result.gbuffer = std::move(gbuffer);
    }
    return result;
}

RenderResult SceneRenderer::renderBands(const Style& style, const RenderSettings& settings, const BandSink& sink) {
    if (!hasMesh_) {
        throw Error("render: no mesh");
    }
    const int k = supersamplingGrid(settings.samples);
    RenderResult result;
    const Mat4d objectToWorld = upAxisTransform(settings.up);
    const BoundingSphere sphere = worldSphere(objectSphere_, settings);
    const Camera camera = sceneCamera(objectSphere_, settings);
    // One frame for every band: the SPEC §6 depth range is the bounding sphere's.
    FrameContext context = sceneFrameContext(camera, settings, objectSphere_);
    // Anchors without a normal: the closest mesh point's normal and tangent (SPEC §3).
    context.anchorSurface = [this, &context](const Vec3d& objectPoint,
                                             const Vec3d& /*viewPoint*/) -> std::optional<AnchorSample> {
        const std::optional<geometry::SurfacePoint> sp = geometry::closestSurfacePoint(mesh_, objectPoint);
        if (!sp || !(dot(sp->normal, sp->normal) > 0)) {
            return std::nullopt;
        }
        AnchorSample sample;
        sample.normal = objectNormalToView(sp->normal, context);
        if (dot(sp->tangent, sp->tangent) > 0) {
            sample.tangent = objectDirectionToView(sp->tangent, context);
        }
        return sample;
    };
    // SPEC §4c: each material's style, matched against the mesh's material names (the
    // names the G-buffer's read-back carries, so its material indices are these).
    FrameSet frames = resolveFrames(style, materialNames_, context);
    result.frame = frames.styles[0];
    // The screen-curvature pass stores κ_s in the G-buffer's K: every consumer reads K.
    const auto curvatureSource = static_cast<CurvatureSource>(result.frame.curvatureSource);
    for (FrameUniforms& f : frames.styles) {
        f.curvatureSource = static_cast<std::int32_t>(CurvatureSource::Object);
    }
    const FrameUniforms& frame = frames.styles[0];

    const bool useGl = shadesWithGl(settings, context_->info());
    result.backend = useGl ? "gl" : "cpu";
    if (useGl) {
        renderer_->setShadingProgram(settings.sequence ? gl::ShadingProgram::Uniform : gl::ShadingProgram::Specialized);
    }
    renderer_->setNormalMaps(settings.normalMaps);
    // The depth range a render's depth drivers use (SPEC §6), for --gbuffer-out.
    const auto depthRange = sphereDepthRange(camera, sphere);
    const bool exactPass = settings.keepGBuffer || settings.aovs;  // one sample per pixel

    if (!bands_) {
        bands_ = std::make_unique<BandBuffers>();
    }
    BandBuffers& buf = *bands_;
    const int W = settings.width, H = settings.height;
    // SPEC §6b: the strokes, from the mesh's edges and the frame's depth, before any band
    // draws them. The depth is a pass of its own, but for a one-band, one-sample frame
    // shaded by the C++ engine, whose read-back G-buffer is that pass.
    const bool drawLines = lines::hasLines(style);
    const bool depthFromBand = drawLines && linesDepthFromBand(settings, k, useGl);
    lines::LineView view;
    const auto extractStrokes = [&](const lines::DepthImage& depth) {
        const auto t = SteadyClock::now();
        result.strokes = lines::extractStrokes(style, *edges_, view, depth);
        result.timings.linesMs += msSince(t);
    };
    if (drawLines) {
        const auto t = SteadyClock::now();
        lines::prepareEdges(edges_, mesh_, style);
        view.objectToView = multiply(objectToWorld, camera.worldToCamera);
        view.camera = camera;
        view.width = W;
        view.height = H;
        view.time = settings.time;
        view.distance = camera.distance;
        const auto range = style.depthRange ? std::array<double, 2>{style.depthRange->near, style.depthRange->far}
                                            : *context.depthRange;
        view.depthNear = range[0];
        view.depthFar = range[1];
        result.timings.linesMs += msSince(t);
        if (!depthFromBand) {
            const auto d = SteadyClock::now();
            const lines::DepthImage depth = lineDepth(camera, objectToWorld, settings);
            result.timings.linesMs += msSince(d);
            extractStrokes(depth);
        }
    }
    const std::vector<BandRows> bands = frameBands(W, H, k, settings.maxBandPixels);
    const bool single = bands.size() == 1;
    // The targets' height: the tallest band with its margins, so that every band reuses them.
    int capacity = 0;
    for (const BandRows& b : bands) {
        capacity = single ? 0 : std::max(capacity, b.count + 2 * kBandMargin);
    }
    cpu::ShadeOptions options;
    options.smooth = settings.smooth;
    cpu::ShadeOptions aovOptions;
    aovOptions.aovs = true;

    // The band's rows with their margins, inside the frame.
    const auto withMargin = [&](const BandRows& b) {
        const int lo = single ? b.bottom : std::max(0, b.bottom - kBandMargin);
        const int hi = single ? b.bottom + b.count : std::min(H, b.bottom + b.count + kBandMargin);
        return BandRows{lo, hi - lo};
    };
    const auto handOver = [&](const BandRows& b, const BandRows& m, bool color, bool exact) {
        RenderBand band;
        band.top = H - (b.bottom + b.count);
        band.rows = b.count;
        band.first = (m.bottom + m.count) - (b.bottom + b.count);
        band.frame = &result.frame;
        band.color = color ? &buf.out.color : nullptr;
        if (exact && settings.aovs) {
            band.u = &buf.out.u;
            band.intensity = &buf.out.intensity;
        }
        if (exact && settings.keepGBuffer) {
            buf.gbuffer.depthRange = std::array<double, 2>{depthRange[0], depthRange[1]};
            band.gbuffer = &buf.gbuffer;
        }
        if (exact && settings.aovs && drawLines) {
            const auto t = SteadyClock::now();
            lines::lineCoverage(result.strokes, style, W, m.count, H - (m.bottom + m.count), buf.lines);
            band.lines = &buf.lines;
            result.timings.linesMs += msSince(t);
        }
        sink(band);
    };
    // The u and I of the band's one-sample G-buffer (buf.gbuffer) into buf.out.
    const auto exactAovs = [&] {
        cpu::shade(buf.gbuffer, frame, aovOptions, buf.shaded);
        std::swap(buf.out.u, buf.shaded.u);
        std::swap(buf.out.intensity, buf.shaded.intensity);
    };

    // The colour at k x k samples per pixel (and, at one sample, the AOVs and G-buffer).
    for (const BandRows& b : bands) {
        const BandRows m = withMargin(b);
        const gl::Renderer::FrameRows rows{k * m.bottom, k * m.count, k * capacity};
        auto t = SteadyClock::now();
        renderer_->renderGBuffer(camera, objectToWorld, W * k, H * k, rows, curvatureSource, settings.coverageSamples);
        renderer_->renderShadows(frame);  // SPEC §3b: nothing unless a layer casts
        result.timings.gbufferMs += msSince(t);
        image::ImageF& color = k == 1 ? buf.out.color : buf.shaded.color;
        if (useGl) {
            t = SteadyClock::now();
            renderer_->renderShading(frames, settings.smooth, true);
            renderer_->readShading(color);
            result.timings.shadeMs += msSince(t);
            result.timings.shadeCompileMs += renderer_->lastTimings().shadeCompileMs;
            if (k == 1 && exactPass) {
                t = SteadyClock::now();
                renderer_->readBackGBuffer(buf.gbuffer);
                result.timings.readbackMs += msSince(t);
                if (settings.aovs) {
                    exactAovs();
                }
            }
        } else if (single && k == 1 && !exactPass && !depthFromBand) {
            // The mesh's rectangle only: every pixel outside it is the engine's uncovered one.
            t = SteadyClock::now();
            const std::array<int, 4> rect = image::quadAligned(renderer_->coveredRect(), W, H);
            renderer_->readBackGBuffer(buf.crop, rect);
            result.timings.readbackMs += msSince(t);
            t = SteadyClock::now();
            options.aovs = false;
            if (rect[2] > 0 && rect[3] > 0) {
                cpu::shade(buf.crop, frames, options, buf.cropShaded);
            }
            detail::composeCropped(buf.cropShaded.color, rect, detail::uncoveredColor(frame), W, H, buf.out.color);
            buf.out.u.clear(), buf.out.intensity.clear();
            result.timings.shadeMs += msSince(t);
        } else {
            t = SteadyClock::now();
            renderer_->readBackGBuffer(buf.gbuffer);
            result.timings.readbackMs += msSince(t);
            t = SteadyClock::now();
            options.aovs = settings.aovs && k == 1;
            cpu::shade(buf.gbuffer, frames, options, k == 1 ? buf.out : buf.shaded);
            result.timings.shadeMs += msSince(t);
            if (depthFromBand) {
                lines::DepthImage depth;
                depth.width = W;
                depth.height = H;
                depth.depth.assign(static_cast<std::size_t>(W) * static_cast<std::size_t>(H),
                                   std::numeric_limits<float>::infinity());
                copyDepth(buf.gbuffer, 0, H, 0, depth);
                extractStrokes(depth);
            }
        }
        if (k > 1) {
            t = SteadyClock::now();
            resolveSupersampled(buf.shaded.color, k, frame, buf.out.color);
            result.timings.resolveMs += msSince(t);
        }
        if (drawLines) {  // over the final pixels of the band, GL and CPU shading alike
            t = SteadyClock::now();
            lines::drawStrokes(result.strokes, style, result.frame, buf.out.color, H - (m.bottom + m.count));
            result.timings.linesMs += msSince(t);
        }
        handOver(b, m, true, k == 1);
    }
    // AOVs and the G-buffer are evaluated once per output pixel: a second sweep at one sample.
    if (k > 1 && exactPass) {
        for (const BandRows& b : bands) {
            const BandRows m = withMargin(b);
            renderer_->renderGBuffer(camera, objectToWorld, W, H, gl::Renderer::FrameRows{m.bottom, m.count, capacity},
                                     curvatureSource, settings.coverageSamples);
            renderer_->renderShadows(frame);
            renderer_->readBackGBuffer(buf.gbuffer);
            if (settings.aovs) {
                exactAovs();
            }
            handOver(b, m, false, true);  // one band: its colour stays in buf.out for render()
        }
    }
    return result;
}

image::ImageF resolveSupersampled(const image::ImageF& color, int k, const FrameUniforms& frame) {
    image::ImageF out;
    resolveSupersampled(color, k, frame, out);
    return out;
}

void resolveSupersampled(const image::ImageF& color, int k, const FrameUniforms& frame, image::ImageF& out) {
    PRIMSHADE_EXPECTS(k >= 1 && color.width % k == 0 && color.height % k == 0 && color.channels == 4,
                      "a supersampled RGBA image is k x k samples per output pixel");
    const int w = color.width / k, h = color.height / k;
    resizeImage(out, w, h, 4);
    const bool srgb = static_cast<BlendSpace>(frame.blendSpace) == BlendSpace::Srgb;
    const bool transparent = frame.transparent != 0;
    const float inv = 1.0f / static_cast<float>(k * k);
    tbb::parallel_for(0, h, [&](int y) {
        for (int x = 0; x < w; ++x) {
            float sum[4] = {0, 0, 0, 0};
            for (int sy = 0; sy < k; ++sy) {
                const float* row = color.row(y * k + sy) + static_cast<std::size_t>(4 * x * k);
                for (int sx = 0; sx < k; ++sx) {
                    const float* px = row + 4 * sx;
                    const float a = transparent ? px[3] : 1.0f;
                    for (int c = 0; c < 3; ++c) {
                        sum[c] += (srgb ? srgbToLinear(px[c]) : px[c]) * a;
                    }
                    sum[3] += px[3];
                }
            }
            float* dst = out.row(y) + static_cast<std::size_t>(4 * x);
            const float alpha = sum[3] * inv;
            for (int c = 0; c < 3; ++c) {
                float linear = sum[c] * inv;
                if (transparent) {
                    linear = alpha > 0.0f ? linear / alpha : 0.0f;
                }
                dst[c] = srgb ? linearToSrgb(linear) : linear;
            }
            dst[3] = alpha;
        }
    });
}

}  // namespace primshade::render
