// primshade::render: meshes to pictures. Frames a scene with the orbit camera, rasterises
// the G-buffer with OpenGL (headless EGL, or any gl::Context), shades it in GLSL or with
// the C++ engine, supersamples, and returns what `primshade render` writes. The editor
// drives the same object.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "primshade/core/camera.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/style.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/geometry/mesh.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/lines/lines.hpp"

namespace primshade::gl {
class Context;
class Renderer;
}  // namespace primshade::gl

namespace primshade::render {

enum class UpAxis { Y, Z };  // the file's up axis; world +Y is up

enum class ShadingBackend {
    Gl,    // the GLSL shading pass
    Cpu,   // the C++ engine on the read-back G-buffer
    Auto,  // the faster one for this machine: Cpu on a software rasteriser, else Gl
};

// Samples a render holds at once (RenderSettings::maxBandPixels): 256 Ki, about 50 MB of
// band memory (GL targets, read-back, G-buffer, shading). Small bands are faster too on a
// software rasteriser: they stay in cache and reuse their memory (docs/PERFORMANCE.md,
// "Memory and time by image size").
inline constexpr std::int64_t kDefaultMaxBandPixels = std::int64_t{1} << 18;
// The band size of a sequence (`render --frames`, the sequence benchmark): 2 Mi samples, so
// frames up to 1920x1080 are one band. A sequence reuses its band memory from frame to
// frame (no first-touch page faults after frame 0), so what is left of a band's cost is
// rasterising the whole mesh once more per band; the measured times are in
// docs/PERFORMANCE.md, "Sequences and animated scenes".
inline constexpr std::int64_t kSequenceMaxBandPixels = std::int64_t{1} << 21;

struct RenderSettings {
    int width = 1280;
    int height = 720;
    OrbitParams camera;
    UpAxis up = UpAxis::Y;
    ShadingBackend shading = ShadingBackend::Auto;
    int samples = 1;                 // per pixel: 1, 4, 9 or 16 (a k x k grid)
    int coverageSamples = 4;         // coverage A per G-buffer pixel: 1 = hard edges (gl::Renderer::renderGBuffer)
    bool smooth = true;              // SPEC §4b
    bool normalMaps = true;          // SPEC §4c: the materials' normal maps perturb n (--no-normal-maps)
    double time = 0;                 // seconds
    bool aovs = false;               // u and I per enabled layer at the output size
    bool keepGBuffer = false;        // return the output-size G-buffer (for --gbuffer-out)
    double lightTurnDeg = 0;         // world-space lights turned about world +Y (--light-orbit)
    std::optional<ViewParams> view;  // world space: instead of the orbit camera (a file's camera)
    Vec3d pan{0, 0, 0};              // world units added to the orbit centre (the editor's pan)
    bool sequence = false;           // one of many frames: GL shading uses one generic program (no compile per frame)
    // A frame of more samples (width x height x samples) than this is rendered in
    // horizontal bands of at most this many (G-buffer, shading, resolve, AOVs and outputs
    // band by band), so memory stays bounded at any size; <= 0: one band. Bands give the
    // whole frame's pixels (Render.BandsGiveTheWholeFramesPixels).
    std::int64_t maxBandPixels = kDefaultMaxBandPixels;
};

struct RenderTimings {
    double gbufferMs = 0;
    double shadeMs = 0;         // GL: the pass and its read-back; CPU: cpu::shade
    double shadeCompileMs = 0;  // GL: compiling the frame's shading program (0 when cached), part of shadeMs
    double readbackMs = 0;
    double resolveMs = 0;  // supersampling resolve
    double linesMs = 0;    // SPEC §6b: the depth pass, edges and strokes, their drawing (0 without lines)
};

struct RenderResult {
    FrameUniforms frame;                    // as shaded
    cpu::ShadedImage image;                 // output size; colour in the blend space (as cpu::shade)
    std::optional<image::GBuffer> gbuffer;  // output size, samples 1, with header attributes
    std::string backend;                    // "gl" or "cpu"
    RenderTimings timings;
    std::vector<lines::Stroke> strokes;  // SPEC §6b: the visible strokes drawn over the image (render --lines-svg)
};

// One band of a render (SceneRenderer::renderBands): output rows [top, top + rows), which
// are rows [first, first + rows) of the band's images (a band is computed with a margin
// of rows that screen-space curvature reads). Pointers not asked for are null; with
// samples > 1 and AOVs or the G-buffer, the colour comes in one sweep of bands, and the
// AOVs and G-buffer (one sample per pixel) in a second sweep.
struct RenderBand {
    int top = 0;
    int rows = 0;
    int first = 0;
    const FrameUniforms* frame = nullptr;                   // as shaded, the same for every band
    const image::ImageF* color = nullptr;                   // RGBA in the blend space (as RenderResult::image.color)
    const std::vector<image::ImageF>* u = nullptr;          // settings.aovs: u per enabled layer
    const std::vector<image::ImageF>* intensity = nullptr;  // settings.aovs: I per enabled layer
    const image::GBuffer* gbuffer = nullptr;                // settings.keepGBuffer, with header attributes
    const image::ImageF* lines =
        nullptr;  // settings.aovs and a style with lines: their alpha (1 channel, rows as color's)
};
using BandSink = std::function<void(const RenderBand&)>;

// k for `samples` samples per pixel (a k x k grid): 1, 4, 9 or 16 give 1..4; else Error.
int supersamplingGrid(int samples);

// The object-to-world transform for a file's up axis (Z up: rotate -90° about X).
Mat4d upAxisTransform(UpAxis up);

// The camera of a render: the orbit camera (settings.camera) around the scene's
// bounding sphere (`objectSphere`, object space) moved by settings.up and settings.pan, at
// the settings' aspect. SceneRenderer::render and the editor's view use it.
Camera sceneCamera(const BoundingSphere& objectSphere, const RenderSettings& settings);

// The frame context of a render with that camera (time, matrices, distance).
FrameContext sceneFrameContext(const Camera& camera, const RenderSettings& settings);
// The same with the SPEC §6 depth range of renders: the view depths of the nearest and
// farthest points of the scene's bounding sphere (object space, before framing).
FrameContext sceneFrameContext(const Camera& camera, const RenderSettings& settings,
                               const BoundingSphere& objectSphere);

class SceneRenderer {
public:
    // Creates a headless GL context (throws Error when none can be made).
    SceneRenderer();
    // Uses an existing context (the editor's window); the caller keeps it alive.
    explicit SceneRenderer(gl::Context& context);
    ~SceneRenderer();
    SceneRenderer(const SceneRenderer&) = delete;
    SceneRenderer& operator=(const SceneRenderer&) = delete;

    // Uploads the scene (once per mesh change) and frames the camera on its bounding sphere.
    void setMesh(const geometry::Mesh& mesh);
    // The same, framed on `framing` (object space; an animation's bounds over all its poses).
    void setMesh(const geometry::Mesh& mesh, const BoundingSphere& framing);
    // Uploads a new pose of the scene and keeps the framing (a deforming or moving mesh).
    void updateMesh(const geometry::Mesh& mesh);

    // Renders one frame. Throws Error for what the style cannot evaluate here (resolveFrame).
    RenderResult render(const Style& style, const RenderSettings& settings);
    // The same frame handed to `sink` band by band, top to bottom (settings.maxBandPixels),
    // without ever holding the whole image: the result has the frame, backend and timings
    // (summed over bands), no image. The band's buffers are reused for the next band.
    RenderResult renderBands(const Style& style, const RenderSettings& settings, const BandSink& sink);

    // Compiles and first-draws what a frame of `style` with `settings` draws through the GL
    // (the G-buffer pass with its coverage samples, the view-depth pass of the style's
    // lines), on a one-triangle stand-in at a small size: llvmpipe JIT-compiles (or loads
    // from Mesa's shader cache) each program's code on its first draw, so the frame drawn
    // next pays none of it. Before the first setMesh only (else it does nothing); errors in
    // the style are left to render. For a renderer built while the scene loads.
    void warmUp(const Style& style, const RenderSettings& settings);
    // Makes the GL context current on no thread (after construction and warmUp on another
    // thread); the next call on any thread makes it current there.
    void releaseContext();

    // What the style's lines cannot draw on this mesh (lines::lineWarnings), one line each.
    std::vector<std::string> lineWarnings(const Style& style);

    // "llvmpipe (LLVM 15.0.6, 256 bits)" and whether it is a software rasteriser.
    std::string rendererName() const;
    bool isSoftware() const;

private:
    std::unique_ptr<gl::Context> ownedContext_;
    gl::Context* context_ = nullptr;
    std::unique_ptr<gl::Renderer> renderer_;
    BoundingSphere objectSphere_;
    void keepSurface(const geometry::Mesh& mesh);
    geometry::Mesh mesh_;  // positions, normals, tangents and indices: the surface of anchored lights
    std::vector<std::string> materialNames_;  // the mesh's materials (SPEC §4c "materials")
    bool hasMesh_ = false;
    struct BandBuffers;
    std::unique_ptr<BandBuffers> bands_;    // memory of the last band, reused
    std::optional<lines::EdgeMesh> edges_;  // the mesh's edges, built when a style first has lines
    // The view depth of every output pixel (SPEC §6b visibility), rasterised band by band.
    lines::DepthImage lineDepth(const Camera& camera, const Mat4d& objectToWorld, const RenderSettings& settings);
};

// Box-filters a k x k supersampled image to its output size, averaging linear light
// (premultiplied by coverage), and returns colour in the blend space again.
// Precondition: `color` is RGBA, k >= 1, and its width and height are multiples of k.
image::ImageF resolveSupersampled(const image::ImageF& color, int k, const FrameUniforms& frame);
void resolveSupersampled(const image::ImageF& color, int k, const FrameUniforms& frame,
                         image::ImageF& out);  // reusing out

}  // namespace primshade::render
