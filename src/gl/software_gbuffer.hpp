// The G-buffer pass of gl::Renderer computed on the CPU for a software rasteriser (internal
// to primshade::gl). On llvmpipe the G-buffer pass is CPU work already: rasterising the mesh
// into three RGBA32F targets, then a read-back copies them out again. Where the coverage is
// counted on the CPU (software_coverage.hpp: llvmpipe, 4 samples), the pass is done here
// instead, with no GL at all, and the renderer's read-back unpacks these texels:
//
// - which pixel centres and samples are covered: llvmpipe's own rules, exactly
//   (softwareVisibility), so the covered pixels, the coverage A and the rim pixels are the
//   GL pass's (but for a sample along an edge that llvmpipe's clipper cut at the view's sides);
// - which triangle a centre shows: a depth test GL_LESS in draw order on float depths from
//   the vertices' window positions (as the GL pass on its GL_DEPTH_COMPONENT32F target);
// - what it holds: the vertex stage of gbuffer.vert.glsl in float, attributes interpolated
//   perspective-correct at the pixel centre (in double) and gbuffer.frag.glsl's values
//   (normalize, back faces flipped, unit t or none, A, κ, P), then coverage_fill.frag.glsl's
//   rim rule. Kept as the read-back's planes (not octahedral texels: packed only for a GL
//   pass that reads the targets). llvmpipe evaluates its attribute planes in float with its own rounding, so
//   these attributes are its values to within a few units in the last place, not bit for bit
//   (tests/gl/software_gbuffer_test.cpp measures the difference; docs/PERFORMANCE.md).
//
// Only the frames it reproduces come here: a mesh without textures (SPEC §4c: vertex
// colours, material factors and several materials are reproduced, the albedo
// uBaseColor.rgb x vColor.rgb and the material index of gbuffer.frag.glsl, the triangles in
// the GL pass's order, sorted by material; base-colour textures and normal maps are not),
// object κ, no vertex behind the near plane or beyond the far one (vertices beyond the
// view's sides are fine: SoftwareCoverageInput::unclippedSides), and not PRIMSHADE_GL_GBUFFER=gl in the
// environment; the others take the GL pass.
#pragma once

#include <epoxy/gl.h>

#include <cstdint>
#include <string>
#include <vector>

#include "primshade/geometry/mesh.hpp"
#include "primshade/image/gbuffer.hpp"
#include "software_coverage.hpp"
#include "view_math.hpp"

namespace primshade::gl::detail {

struct SoftwareGBufferInput {
    SoftwareCoverageInput coverage;       // positions, indices and matrices: set by draw from the mesh
    const float* normalMatrix = nullptr;  // GL column-major 3x3 (uNormalMatrix)
    bool perspective = true;              // v = normalize(-P), else (0, 0, 1)
    bool frontIsClockwise = false;        // glFrontFace(GL_CW): a mirroring transform
    int samples = 4;                      // coverage samples: 4 (A counted, the rim filled) or 1 (A = 1)
};

class SoftwareGBufferPass {
public:
    // Whether this pass stands in for the GL G-buffer pass on `renderer` at `samples`
    // coverage samples: llvmpipe at 1 sample, or where SoftwareCoveragePass applies (4),
    // unless PRIMSHADE_GL_GBUFFER=gl.
    static bool applies(const std::string& renderer, int samples);
    void setMesh(const geometry::Mesh& mesh);
    // Whether the mesh's G-buffer is reproduced here (it has no textures).
    bool reproducesMesh() const { return !textured_; }
    // The G-buffer of the pixels of `rect` (GL rows of the band's targets; no covered sample
    // outside it), with width x height the G-buffer's size (the rim reads no neighbour past
    // it). False, with nothing done, where the frame needs the GL pass (a vertex behind the
    // near plane or beyond the far one, or 32768 pixels off the frame).
    bool draw(SoftwareGBufferInput in, const PixelRect& rect, int width, int height);
    // The rectangle of the last draw (the mesh's rectangle widened to whole 2x2 quads):
    // every pixel outside it is uncovered.
    const PixelRect& rect() const { return rect_; }
    // The planes of rect() themselves (what readBack of that window copies), the covered
    // pixels' -P.z range accumulated into zMin, zMax: valid until the next draw or setMesh.
    image::GBuffer& lend(float& zMin, float& zMax);
    // The pixels of `window` (GL rows) into g's planes (sized here, as readBackGBuffer), the
    // covered pixels' -P.z range accumulated into zMin, zMax (unpackGBufferRows).
    void readBack(const PixelRect& window, image::GBuffer& g, float& zMin, float& zMax) const;
    // The texels of rect() into the G-buffer targets (t0, t1, P, and the albedo target where
    // the mesh has an appearance): what the GL pass would have drawn there, for a GL pass
    // that reads them (the shading pass, shadows, κ_s).
    void upload(GLuint t0, GLuint t1, GLuint position, GLuint albedo) const;

private:
    std::vector<float> positions_, normals_, tangents_, curvature_;
    std::vector<std::uint32_t> indices_;  // sorted by material, as MeshAppearance draws them
    std::vector<std::int8_t> closed_;     // geometry::closedOrientation of (positions_, indices_)
    // SPEC §4c: with an appearance, each vertex's rgb (1 where the mesh has none), each
    // triangle's material, the materials' factors (rgb).
    bool appearance_ = false, textured_ = false;
    std::vector<float> colors_, baseColors_;
    std::vector<std::uint32_t> triangleMaterial_;
    std::vector<float> view_;  // per vertex: view-space P, N, T (9 floats)
    SoftwareCoverageWork work_;
    SoftwareVisibility visibility_;
    image::GBuffer local_;  // rect_'s pixels, row 0 its top (its geometry planes only)
    PixelRect rect_{};
};

}  // namespace primshade::gl::detail
