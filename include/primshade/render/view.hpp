// primshade::render's interactive view: what the editor shows, on a window's gl::Context.
//
// The same camera (sceneCamera), frame setup and shading engines as SceneRenderer::render,
// organised for frames that change a little each time:
// - the G-buffer is rasterised only when the camera, the size, the mesh or the curvature
//   source changed; a frame where only the style changed re-shades the G-buffer it has;
// - on a software rasteriser (llvmpipe) a style-only frame runs the C++ engine
//   (cpu::shade) on the G-buffer read back once and kept (no GL program is compiled while
//   a slider moves); a frame with a new G-buffer and the previous frame's uniforms (a
//   camera turning around view-space lights) shades in GLSL with the specialized program
//   (no read-back); a new G-buffer with new uniforms (world lights under a turning
//   camera) reads it back for the C++ engine rather than compile a program per frame;
//   on a GPU every frame shades in GLSL with the Uniform program (no compilation per change);
// - the result stays in an RGBA8 display texture of the view's size for the host to draw.
#pragma once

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
    std::string path;              // "cpu (cached G-buffer)", "cpu", "gl specialized", "gl uniform"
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
    // u and I of the last frame shaded with ViewOptions::aovs (else empty).
    const cpu::ShadedImage& shaded() const { return shaded_; }

    std::string rendererName() const;
    bool isSoftware() const;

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

    // cpuGBuffer_ read back (a new generation: the shade cache and the strokes are stale).
    void readBack();
    void uploadCpuImage(const image::ImageF& color, const FrameUniforms& frame, bool checkerboard);

    gl::Context* context_ = nullptr;
    std::unique_ptr<gl::Renderer> renderer_;
    BoundingSphere objectSphere_;
    std::vector<std::string> materialNames_;  // the mesh's (SPEC §4c "materials")
    bool hasMesh_ = false;
    std::uint64_t meshGeneration_ = 0;
    std::optional<GeometryKey> key_;
    std::optional<image::GBuffer> cpuGBuffer_;   // read back at k x the view size
    std::optional<image::GBuffer> viewGBuffer_;  // at the view size (k == 1: the same as cpuGBuffer_)
    Camera camera_;
    Mat4d objectToWorld_ = identityMatrix();
    FrameUniforms frame_;
    std::optional<FrameUniforms> lastGlFrame_;  // the last frame shaded (its program may be compiled)
    std::vector<float> shadowLights_;           // SPEC §3b: the casting lights the G-buffer's S<i> are for
    cpu::ShadedImage shaded_;
    // The engine's first-pass values on cpuGBuffer_: a frame that changed some layers'
    // parameters computes only theirs again (cleared with each read-back).
    cpu::ShadeCache shadeCache_;
    std::uint64_t readBacks_ = 0;  // cpuGBuffer_'s generation
    std::vector<unsigned char> bytes_;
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
        std::uint64_t readBack = 0;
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
