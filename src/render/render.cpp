// primshade::render: the pipeline of `primshade render`.
#include "primshade/render/render.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <tbb/parallel_for.h>

#include "primshade/core/anchor.hpp"
#include "primshade/core/color.hpp"
#include "primshade/core/error.hpp"
#include "primshade/gl/context.hpp"
#include "primshade/gl/renderer.hpp"

namespace primshade {

namespace {

double msSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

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

void SceneRenderer::setMesh(const Mesh& mesh) { setMesh(mesh, boundingSphere(mesh)); }

void SceneRenderer::setMesh(const Mesh& mesh, const BoundingSphere& framing) {
    renderer_->setMesh(mesh);
    objectSphere_ = framing;
    keepSurface(mesh);
    hasMesh_ = true;
}

void SceneRenderer::keepSurface(const Mesh& mesh) {
    mesh_.positions = mesh.positions;  // for anchored lights (closestSurfacePoint)
    mesh_.normals = mesh.normals;
    mesh_.tangents = mesh.tangents;
    mesh_.indices = mesh.indices;
}

void SceneRenderer::updateMesh(const Mesh& mesh) {
    if (!hasMesh_) {
        setMesh(mesh);
        return;
    }
    renderer_->setMesh(mesh);
    keepSurface(mesh);  // a deforming mesh: anchors follow it
}

std::string SceneRenderer::rendererName() const { return context_->info().renderer; }

bool SceneRenderer::isSoftware() const { return context_->info().software; }

RenderResult SceneRenderer::render(const Style& style, const RenderSettings& settings) {
    if (!hasMesh_) {
        throw Error("render: no mesh");
    }
    const int k = supersamplingGrid(settings.samples);
    RenderResult result;
    const Mat4d objectToWorld = upAxisTransform(settings.up);
    const BoundingSphere sphere = worldSphere(objectSphere_, settings);
    const Camera camera = sceneCamera(objectSphere_, settings);
    FrameContext context = sceneFrameContext(camera, settings, objectSphere_);  // SPEC §6 depth range
    // Anchors without a normal: the closest mesh point's normal and tangent (SPEC §3).
    context.anchorSurface = [this, &context](const Vec3d& objectPoint,
                                             const Vec3d& /*viewPoint*/) -> std::optional<AnchorSample> {
        const std::optional<SurfacePoint> sp = closestSurfacePoint(mesh_, objectPoint);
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
    result.frame = resolveFrame(style, context);
    // The screen-curvature pass stores κ_s in the G-buffer's K: every consumer reads K.
    const auto curvatureSource = static_cast<CurvatureSource>(result.frame.curvatureSource);
    FrameUniforms frame = result.frame;
    frame.curvatureSource = static_cast<std::int32_t>(CurvatureSource::Object);

    const bool useGl = settings.shading == ShadingBackend::Gl ||
                       (settings.shading == ShadingBackend::Auto && !context_->info().software);
    result.backend = useGl ? "gl" : "cpu";

    // The frame at k x the output size.
    const int W = settings.width * k, H = settings.height * k;
    auto t = std::chrono::steady_clock::now();
    renderer_->renderGBuffer(camera, objectToWorld, W, H, curvatureSource, settings.coverageSamples);
    result.timings.gbufferMs = msSince(t);
    ImageF color;
    std::optional<GBuffer> outputGBuffer;
    cpu::ShadeOptions options;
    options.smooth = settings.smooth;
    if (useGl) {
        t = std::chrono::steady_clock::now();
        renderer_->setShadingProgram(settings.sequence ? gl::ShadingProgram::Uniform : gl::ShadingProgram::Specialized);
        color = renderer_->shade(frame, settings.smooth);
        result.timings.shadeMs = msSince(t);
        result.timings.shadeCompileMs = renderer_->lastTimings().shadeCompileMs;
        if (k == 1 && (settings.keepGBuffer || settings.aovs)) {
            t = std::chrono::steady_clock::now();
            outputGBuffer = renderer_->readGBuffer();
            result.timings.readbackMs = msSince(t);
        }
    } else {
        t = std::chrono::steady_clock::now();
        GBuffer g = renderer_->readGBuffer();
        result.timings.readbackMs = msSince(t);
        t = std::chrono::steady_clock::now();
        options.aovs = settings.aovs && k == 1;
        cpu::ShadedImage shaded = cpu::shade(g, frame, options);
        result.timings.shadeMs = msSince(t);
        color = std::move(shaded.color);
        if (k == 1) {
            result.image.u = std::move(shaded.u);
            result.image.intensity = std::move(shaded.intensity);
            outputGBuffer = std::move(g);
        }
    }
    t = std::chrono::steady_clock::now();
    result.image.color = k == 1 ? std::move(color) : resolveSupersampled(color, k, frame);
    result.timings.resolveMs = msSince(t);

    // AOVs and the G-buffer are evaluated once per output pixel.
    if (k > 1 && (settings.keepGBuffer || settings.aovs)) {
        renderer_->renderGBuffer(camera, objectToWorld, settings.width, settings.height, curvatureSource,
                                 settings.coverageSamples);
        outputGBuffer = renderer_->readGBuffer();
    }
    if (settings.aovs && result.image.u.empty()) {
        cpu::ShadeOptions aovOptions;
        aovOptions.aovs = true;
        cpu::ShadedImage exact = cpu::shade(*outputGBuffer, frame, aovOptions);
        result.image.u = std::move(exact.u);
        result.image.intensity = std::move(exact.intensity);
    }
    if (settings.keepGBuffer) {
        // The depth range a render's depth drivers use (SPEC §6): the bounding sphere's.
        const auto range = sphereDepthRange(camera, sphere);
        outputGBuffer->depthRange = std::array<double, 2>{range[0], range[1]};
        result.gbuffer = std::move(outputGBuffer);
    }
    return result;
}

ImageF resolveSupersampled(const ImageF& color, int k, const FrameUniforms& frame) {
    const int w = color.width / k, h = color.height / k;
    ImageF out(w, h, 4);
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
    return out;
}

}  // namespace primshade
