// primshade::gl::Renderer: the G-buffer pass (rasterising a Mesh), the screen-curvature
// pass (SPEC §5) and the GLSL shading pass (SPEC §2–§4b) on one OpenGL 4.5 context.
//
// The shading pass computes what cpu::shade computes (same model, same FrameUniforms
// bytes, as constants or in uniform or storage buffers: ShadingProgram), on a packed G-buffer of two RGBA32F texels per
// pixel (src/shaders/packing.glsl). Read-back gives the full SPEC §7 planes.
//
// Errors: construction throws primshade::Error when a program does not compile or link
// (with the first line of the info log); setGBuffer/renderGBuffer throw Error for sizes
// the context cannot hold or an unusable G-buffer; a shading pass throws Error when the
// program it compiles for its frame (ShadingProgram) does not compile.
#pragma once

#include <array>
#include <memory>

#include "primshade/core/camera.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/math.hpp"
#include "primshade/core/style.hpp"
#include "primshade/geometry/mesh.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"

namespace primshade::gl {

class Context;

// How the shading pass receives a frame's layers and ramp stops. Every kind computes the
// same shading.glsl; they differ in speed and in when they compile.
enum class ShadingProgram {
    // The frame compiled into the program as constants, so that the compiler folds every
    // parameter: the fastest pass (5x the Uniform one at 8 layers on llvmpipe), but one
    // compilation per distinct frame (cached, 16 per context; 0.1-0.2 s on llvmpipe).
    // For final frames. Frames beyond 64 layers or 512 stops use Uniform.
    Specialized,
    // One program for every frame, layers and stops in uniform blocks: a changed style
    // costs no compilation (interactive editing). Beyond 64 layers or 2048 stops, or where
    // the context's uniform blocks are under 64 KiB, Storage.
    Uniform,
    // One program for every frame, layers and stops in shader storage buffers (any count).
    Storage,
};

class Renderer {
public:
    // Makes `context` current and gets its programs (compiled on the first Renderer of a
    // context, then reused). The context must outlive the Renderer.
    explicit Renderer(Context& context);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // The one mesh-upload bridge: positions, normals, tangents (zeros when absent) and
    // curvature (zeros when absent) of `mesh` into GPU buffers, replacing the last mesh;
    // with Mesh::hasAppearance (SPEC §4c) also its colours, UVs, materials and textures
    // (mipmapped; a texture beyond GL_MAX_TEXTURE_SIZE is left out).
    void setMesh(const geometry::Mesh& mesh);

    // Whether the materials' normal maps perturb the G-buffer's normals (default on;
    // `render --no-normal-maps` turns them off).
    void setNormalMaps(bool on);

    // G-buffer pass of the current mesh, width x height pixels: view-space N (back faces
    // flip it), P, T, object κ at each pixel centre, and coverage A. coverageSamples 1: A = 1
    // where the centre is covered, else 0 (hard edges). coverageSamples N > 1 (anti-aliased
    // silhouettes): a multisampled pass of N samples gives A = the covered fraction of the
    // pixel, the shading attributes staying one sample per pixel; a pixel of the outer rim
    // (samples covered, centre not) takes the attributes of its nearest covered neighbour
    // (coverage_fill.frag.glsl). Throws Error where the context has fewer than N samples.
    // A mesh with an appearance (SPEC §4c) also gives the albedo (material factor x
    // base-colour texture, sampled mipmapped trilinear and sRGB-decoded, x vertex colour)
    // and material index of each pixel, and its normal maps perturb N (not T or κ).
    // Then, when source == Screen, the screen-curvature pass writes κ_s (SPEC §5) into K.
    // On llvmpipe at 1 or 4 samples the G-buffer of a mesh without textures is computed on
    // the CPU instead (software_gbuffer.hpp: the same covered pixels and A, the attributes
    // within llvmpipe's float rounding; PRIMSHADE_GL_GBUFFER=gl keeps the GL pass);
    // lastTimings().gbufferOnCpu says which ran.
    // The G-buffer keeps `camera`'s matrices for readBackGBuffer's header attributes.
    void renderGBuffer(const Camera& camera, const Mat4d& objectToWorld, int width, int height, CurvatureSource source,
                       int coverageSamples = 1);

    // A horizontal band of a frame: `count` GL window rows from `bottom` (row 0 is the
    // frame's bottom). `capacity` (>= count) is the height the targets are made for, so
    // that bands of different heights reuse one set of targets (no fresh memory per band).
    struct FrameRows {
        int bottom = 0;
        int count = 0;
        int capacity = 0;
    };
    // renderGBuffer of the rows `rows` of the width x height frame only: the G-buffer is
    // width x rows.count and holds the pixels the whole frame holds there (the viewport is
    // the frame's, moved down by rows.bottom, for the coverage pass too; κ_s is scaled by
    // the frame's height). The rows above the band in taller targets are uncovered. A
    // neighbour-reading pass (coverage rim, κ_s) gives the frame's values from 2 rows inside
    // the band's edges (where they are not the frame's). Throws Error where the frame is
    // beyond the context's viewport limits.
    void renderGBuffer(const Camera& camera, const Mat4d& objectToWorld, int width, int height, FrameRows rows,
                       CurvatureSource source, int coverageSamples = 1);

    // The view depth -P.z of the nearest surface at each pixel centre of rows `rows` of the
    // width x height frame (what the GL G-buffer pass with one coverage sample gives there,
    // bit for bit: the same vertex stage, depth test and interpolation; the G-buffer computed
    // on the CPU on llvmpipe, software_gbuffer.hpp, within float rounding), +infinity where no surface
    // is (or its normal does not normalise: background in the G-buffer): width x rows.count
    // floats into `into`, row 0 the band's top. A pass of its own (one R32F target, 4
    // bytes a pixel read back), for SPEC §6b line visibility; the G-buffer is left as it is.
    void renderViewDepth(const Camera& camera, const Mat4d& objectToWorld, int width, int height, FrameRows rows,
                         float* into);

    // The current G-buffer as SPEC §7 planes, row 0 at the top; every plane present, the
    // albedo and material planes where the mesh has an appearance (or the G-buffer set
    // has them; else they are empty), and the mesh's material names. Uncovered pixels hold N = P = T = 0, K = 0, A = 0,
    // C = M = 0. After renderGBuffer the header has worldToCamera, objectToWorld, projection and depthRange (the
    // covered pixels' view depths; absent when none is covered).
    image::GBuffer readBackGBuffer();
    // The same into `into`, reusing its planes' memory (a band loop allocates nothing).
    void readBackGBuffer(image::GBuffer& into);
    // The rectangle {x, y, w, h} (GL rows, row 0 at the bottom) of the current G-buffer
    // outside which every pixel is uncovered: the last G-buffer pass's mesh rectangle (the
    // whole G-buffer after setGBuffer; {0, 0, 0, 0} before any).
    std::array<int, 4> coveredRect() const;
    // Whether the anti-aliased coverage of `samples` samples per pixel costs little next to
    // the G-buffer pass itself: on a GPU, and on llvmpipe at 4 samples, where it is counted
    // on the CPU (unless PRIMSHADE_GL_COVERAGE=multisample), not on another CPU rasteriser.
    bool coverageIsCheap(int samples) const;
    // readBackGBuffer of the pixels of `window` ({x, y, w, h}, GL rows) only, into a
    // G-buffer of the window's w x h pixels (row 0 the window's top), each the whole
    // read-back's pixel there; the depth range is that of the covered pixels in the window
    // (the whole read-back's where the window holds coveredRect()). Throws Error where the
    // window is not inside the G-buffer.
    void readBackGBuffer(image::GBuffer& into, const std::array<int, 4>& window);
    // What readBackGBuffer(into, window) would give, without the copy, where the current
    // G-buffer was computed on the CPU (Timings::gbufferOnCpu), `window` is the rectangle it
    // was computed for (image::quadAligned of coveredRect()) and no cast shadows are held:
    // the renderer's own planes, valid until the next renderGBuffer, setGBuffer or setMesh.
    // Null otherwise (read back instead).
    const image::GBuffer* lendGBuffer(const std::array<int, 4>& window);

    // Uploads an external G-buffer (what `primshade shade` reads). Throws Error where a
    // perspective G-buffer has no positions.
    void setGBuffer(const image::GBuffer& gbuffer);

    // SPEC §3b: the shadow amounts of frame's casting layers for the current G-buffer: after
    // renderGBuffer, a shadow map per casting layer (gl/shadow_pass.hpp) and s per pixel;
    // after setGBuffer, the G-buffer's own S<i> planes (a missing one: s = 0). Kept until
    // the next G-buffer (a repeated call for the same lights does nothing); readBackGBuffer
    // then returns them as the planes S<i>. The shading pass calls it for a frame that casts;
    // call it before readBackGBuffer where no GL shading pass runs (the CPU engine). A frame
    // without casting layers costs nothing here.
    void renderShadows(const FrameUniforms& frame);

    // The shading pass on the current G-buffer, read back: RGBA in the style's blend
    // space, exactly what cpu::shade's ShadedImage::color holds (opaque: over the
    // background, alpha 1; transparent: straight colour, alpha = coverage). κ follows
    // frame.curvatureSource as in cpu::shade: Object uses the G-buffer's K, Screen the
    // screen-curvature pass on its normals. smooth: SPEC §4b edge smoothing.
    // Precondition: a G-buffer was rendered or set.
    image::ImageF shade(const FrameUniforms& frame, bool smooth);

    // SPEC §4c per-material styles: each pixel shaded with frames.styleFor(its material)
    // (uncovered pixels and a G-buffer without materials: styles[0]), each style's pass
    // evaluated as if the whole image had that style (§4b footprints included), as
    // cpu::shade of a FrameSet. One pass per style.
    image::ImageF shade(const FrameSet& frames, bool smooth);
    void renderShading(const FrameSet& frames, bool smooth, bool finish = true);

    // shade() split in two: the pass alone (result kept on the GPU; waits for the GPU
    // when `finish`), and the read-back of its last result.
    void renderShading(const FrameUniforms& frame, bool smooth, bool finish = true);
    image::ImageF readShading();
    void readShading(image::ImageF& into);  // reusing into's memory

    // The interactive view (the editor): an RGBA8 texture of the G-buffer's size holding
    // display values (sRGB-encoded, opaque), GL rows (row 0 at the bottom), for a host to
    // draw (an ImGui image). displayShading converts the last shading pass on the GPU
    // (encodeSrgb: the frame's blend space is linear; checkerboard: a transparent
    // background shows checkers under the colour); uploadDisplay replaces it with pixels
    // made on the CPU (width x height x 4 bytes, bottom row first).
    void displayShading(bool encodeSrgb, bool checkerboard);
    void uploadDisplay(const unsigned char* rgba, int width, int height);
    // The same for the texels of `rect` ({x, y, w, h}, GL rows) only, from the whole image's
    // bytes: the rest of the texture keeps what it held (undefined where the texture was
    // made anew for another size).
    void uploadDisplay(const unsigned char* rgba, int width, int height, const std::array<int, 4>& rect);
    // The display texture's GL name (0 before the first displayShading or uploadDisplay).
    unsigned displayTexture() const;

    // How the shading pass receives the frame (ShadingProgram; default Specialized).
    void setShadingProgram(ShadingProgram kind);

    struct Timings {
        double compileMs = 0;       // program compilation for this context (0 when cached)
        double gbufferMs = 0;       // last renderGBuffer (incl. screen curvature), GPU finished
        bool gbufferOnCpu = false;  // the last renderGBuffer was computed on the CPU (llvmpipe, 4 samples)
        double shadeMs = 0;         // last shading pass, GPU finished
        double shadowMs = 0;        // last renderShadows that did work (maps and amounts), GPU finished
        double readbackMs = 0;      // last readBackGBuffer or readShading
        double shadeCompileMs = 0;  // compilation in the last shading pass (0: the program was cached)
        ShadingProgram shadingProgram = ShadingProgram::Specialized;  // what the last shading pass used
    };
    const Timings& lastTimings() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace primshade::gl
