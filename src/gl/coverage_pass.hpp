// The coverage pass of gl::Renderer (internal): SPEC §4/§7 anti-aliased silhouettes. The
// mesh drawn with `samples` samples per pixel, no depth test, into a multisampled R8 target
// (1 in every sample a triangle covers), which the G-buffer and rim passes read.
#pragma once

#include <epoxy/gl.h>

#include <array>
#include <string>

#include "view_math.hpp"

namespace primshade::gl::detail {

struct CoverageDraw {
    GLuint program = 0;  // gbuffer.vert + coverage.frag
    GLuint vao = 0;
    GLsizei indexCount = 0;
    const float* objectToView = nullptr;  // GL matrices of the G-buffer pass
    const float* normalMatrix = nullptr;
    const float* projection = nullptr;
    int bottom = 0;  // the band's bottom row in the frame (GL rows)
    int frameWidth = 0, frameHeight = 0;
};

class CoveragePass {
public:
    CoveragePass() = default;
    ~CoveragePass() = default;  // release() with the context current
    CoveragePass(const CoveragePass&) = delete;
    CoveragePass& operator=(const CoveragePass&) = delete;

    // The target for targets of width x height and `samples` samples per pixel; throws
    // primshade::Error naming `renderer` where the context has fewer samples.
    void ensure(const std::string& renderer, int samples, int width, int height);
    // The mesh's coverage, drawn inside `rect` (x, y, w, h in the targets' GL rows: meshRect,
    // no covered sample outside it; a band's rows only).
    void draw(const CoverageDraw& d, const PixelRect& rect) const;
    // The multisampled target, for a sampler2DMS.
    GLuint target() const { return target_; }
    int samples() const { return samples_; }
    void release();

private:
    GLuint target_ = 0, fbo_ = 0;
    int samples_ = 0, width_ = 0, height_ = 0;
};

// The rim pass of the coverage (coverage_fill.frag.glsl): after the G-buffer pass, in place
// in its targets, inside `rect` (meshRect: no pixel outside it has a covered sample).
struct RimFill {
    GLuint normalView = 0, tangentCover = 0, position = 0, depth = 0;
    GLuint albedo = 0;          // the albedo target, 0 where the mesh has none
    GLuint coverage = 0;        // the multisampled target or the CPU's counts (software_coverage.hpp)
    GLuint program = 0;         // coverage_fill.frag's variant for those
    GLuint fbo = 0;             // the targets without depth
    GLuint emptyVao = 0;        // for the full-screen triangle
    int width = 0, height = 0;  // the G-buffer's
    // The rim pixels as points instead (software_coverage.hpp: known on the CPU), with
    // rim_points.vert.glsl in `program`; 0: the full-screen triangle over rect.
    GLuint pointsVao = 0;
    GLsizei points = 0;
};
void fillCoverageRim(const RimFill& f, const PixelRect& rect);

}  // namespace primshade::gl::detail
