// primshade::render's interactive view: what the editor shows, on a window's gl::Context.
//
// The same camera (sceneCamera), frame setup and shading engines as SceneRenderer::render,
// organised for frames that change a little each time:
// - the G-buffer is rasterised only when the camera, the size, the mesh or the curvature
//   source changed; a frame where only the style changed re-shades the G-buffer it has;
// - on a software rasteriser (llvmpipe) every frame runs the C++ engine (cpu::shade: the
//   view's pixels are the engine's) on the G-buffer read back once and kept (no GL program
//   is compiled while a slider or the camera moves); a one-sample frame without AOVs or
//   lines reads back, shades and converts only the mesh's rectangle (the renderer's
//   coveredRect grown to the engine's quads: every pixel outside it is background) and
//   uploads only where this frame's or the last frame's rectangle lie;
//   on a GPU every frame shades in GLSL with the Uniform program (no compilation per change);
// - the result stays in an RGBA8 display texture of the view's size for the host to draw.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "primshade/render/render.hpp"

namespace primshade::render {

struct ViewOptions {
    bool checkerboard = true;  // a transparent background shows checkers
    bool aovs = false;         // keep u and I per enabled layer (CPU path; the inspection mode)
    bool forceCpu = false;     // always shade with the C++ engine (the tests' reference path)
};

struct ViewFrameInfo {
    std::string path;              // "cpu (cached G-buffer)", "cpu", "gl uniform"
    bool gbufferRendered = false;  // the G-buffer was rasterised for this frame
    double gbufferMs = 0, readbackMs = 0, shadeMs = 0, displayMs = 0;
    int layersComputed = 0;  // C++ engine: the layers whose first pass ran (cpu::ShadeCache)
};

class ViewRenderer {
public:
    // The context must outlive the view (the editor's window).
    explicit ViewRenderer(gl::Context& context);
    ~ViewRenderer();
    ViewRenderer(const ViewRenderer&) = delete;
    ViewRenderer& operator=(const ViewRenderer&) = delete;

    // Uploads the scene, framed on its bounding sphere or on `framing` (object space: an
    // animation's bounds over every pose, SceneSource::framing, so a new pose keeps the camera).
    void setMesh(const geometry::Mesh& mesh);
    void setMesh(const geometry::Mesh& mesh, const BoundingSphere& framing);
    bool hasMesh() const { return hasMesh_; }
    const BoundingSphere& objectSphere() const { return objectSphere_; }

    // Renders the view at settings.width x settings.height (settings.samples supersamples
    // through the C++ engine; AOV and G-buffer flags are ignored). Throws Error for what
    // the style cannot evaluate here (resolveFrame), leaving the last image in place.
    ViewFrameInfo render(const Style& style, const RenderSettings& settings, const ViewOptions& options = {});

    // The display texture (GL name, RGBA8, row 0 at the bottom) and its size.
    unsigned texture() const;
    int width() const { return width_; }
    int height() const { return height_; }

    // The last frame's camera, object-to-world transform and uniforms.
    const Camera& camera() const { return camera_; }
    const Mat4d& objectToWorld() const { return objectToWorld_; }
    const FrameUniforms& frame() const { return frame_; }

    // The view's G-buffer on the CPU at the view's size (read back on first use after it
    // was rasterised; nullptr before any frame): picking and the inspection mode.
    const image::GBuffer* gbuffer();
    // The last frame shaded by the C++ engine: its colour (made whole here where the frame
    // shaded only the mesh's rectangle), u and I where it was shaded with ViewOptions::aovs
    // (else empty).
    const cpu::ShadedImage& shaded();

    std::string rendererName() const;
    bool isSoftware() const;
    // gl::Renderer::coverageIsCheap: whether moving frames can keep anti-aliased silhouettes.
    bool coverageIsCheap(int samples) const;

private:
    struct GeometryKey {
        Mat4d worldToCamera{};
        Mat4d projection{};
        int width = 0, height = 0, k = 1;
        int curvatureSource = 0;
        int coverageSamples = 1;
        bool normalMaps = true;
        std::uint64_t mesh = 0;
        bool operator==(const GeometryKey&) const = default;
    };

    // A new G-buffer on the GL side (a G-buffer pass, shadow amounts): the CPU copies are stale.
    void newGBuffer();
    void readBackFull();
    // cpu::shade of g into out, through shadeCache_ where it holds g's first pass or the
    // G-buffer is not new this frame.
    void shadeInto(const image::GBuffer& g, const FrameSet& frames, const cpu::ShadeOptions& shadeOptions,
                   cpu::ShadedImage& out, ViewFrameInfo& info);
    // The engine on crop_ into cropShaded_; background_ set.
    void shadeCropped(const FrameSet& frames, const cpu::ShadeOptions& shadeOptions, ViewFrameInfo& info);
    // bytes_ and the display texture made again where this frame or the last one differ
    // from the background (cropRect_ and displayRect_), every byte where displayKey_ changed.
    void displayCropped(const FrameUniforms& frame, bool checkerboard);
    gl::Context* context_ = nullptr;
    std::unique_ptr<gl::Renderer> renderer_;
    BoundingSphere objectSphere_;
    std::vector<std::string> materialNames_;  // the mesh's (SPEC §4c "materials")
    bool hasMesh_ = false;
    std::uint64_t meshGeneration_ = 0;
    std::optional<GeometryKey> key_;
    // The G-buffer on the CPU, read back on first use: full_ whole (k x the view size), crop_
    // the pixels of cropRect_ (GL rows: the renderer's coveredRect grown to whole quads of
    // the engine; every pixel outside it is uncovered) only, what a one-sample frame shades.
    image::GBuffer full_, crop_;
    // crop_'s pixels without a copy where the renderer lends them (gl::Renderer::lendGBuffer),
    // else null; valid while cropValid_.
    const image::GBuffer* lentCrop_ = nullptr;
    bool fullValid_ = false, cropValid_ = false;
    std::array<int, 4> cropRect_{};
    std::uint64_t generation_ = 0;               // of the GL G-buffer (newGBuffer)
    std::optional<image::GBuffer> viewGBuffer_;  // at the view size (k == 1: full_)
    Camera camera_;
    Mat4d objectToWorld_ = identityMatrix();
    FrameUniforms frame_;
    std::vector<float> shadowLights_;  // SPEC §3b: the casting lights the G-buffer's S<i> are for
    cpu::ShadedImage shaded_;
    cpu::ShadedImage cropShaded_;        // crop_ shaded
    bool shadedCropped_ = false;         // the last frame shaded crop_ only: shaded_ is made on demand
    std::array<float, 4> background_{};  // the engine's colour of an uncovered pixel in that frame
    // The engine's first-pass values on one G-buffer (cacheOn_ of generation cacheGeneration_):
    // a frame that changed some layers' parameters computes only theirs again.
    cpu::ShadeCache shadeCache_;
    const image::GBuffer* cacheOn_ = nullptr;
    std::uint64_t cacheGeneration_ = 0;
    bool lastFresh_ = false;  // the last frame shaded by the engine had a new G-buffer
    // The display bytes (GL rows), the same as the display texture and the background outside
    // displayRect_ where displayKey_ (what the background's bytes depend on) is set.
    std::vector<unsigned char> bytes_;
    struct DisplayKey {
        std::array<float, 4> background{};
        bool linear = false, checker = false;
        int width = 0, height = 0;
        bool operator==(const DisplayKey&) const = default;
    };
    std::optional<DisplayKey> displayKey_;
    std::array<int, 4> displayRect_{};
    // SPEC §6b: the mesh's edges (built when a style first has lines) and its surface for them.
    geometry::Mesh lineMesh_;
    std::optional<lines::EdgeMesh> edges_;
    // The last frame's strokes and what they were extracted for (the line sets, the view and
    // the G-buffer's generation): an edit of the layers draws them again without extracting.
    struct StrokeKey {
        std::vector<LineSet> lines;
        Mat4d objectToView{};
        Mat4d projection{};
        int width = 0, height = 0;
        double time = 0;
        std::optional<double> distance;
        double depthNear = 0, depthFar = 1;
        std::uint64_t generation = 0;
        bool operator==(const StrokeKey&) const = default;
    };
    std::optional<StrokeKey> strokeKey_;
    std::vector<lines::Stroke> strokes_;
    int width_ = 0, height_ = 0;
};

// Display bytes of a shaded colour image (ShadedImage::color: RGBA in the frame's blend
// space): sRGB-encoded 8-bit as writePng quantises (floor(255 x + 0.5)), opaque, a
// checkerboard under a transparent background when `checkerboard`, rows bottom first
// (GL's order) when `bottomUp`.
void displayBytes(const image::ImageF& color, const FrameUniforms& frame, bool checkerboard, bool bottomUp,
                  std::vector<unsigned char>& out);

}  // namespace primshade::render
