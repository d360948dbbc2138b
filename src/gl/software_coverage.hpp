// The coverage pass of SPEC §4 (anti-aliased silhouettes) computed on the CPU for a software
// rasteriser (internal to primshade::gl). On llvmpipe the multisampled coverage pass
// (coverage_pass.hpp) is the most expensive pass of a frame: every triangle rasterised at 4
// samples a pixel with no depth test. A sample's coverage is a pure function of the
// triangles' window positions, so the C++ here decides it as llvmpipe's rasteriser does
// (Mesa 22.3, lp_setup_tri.c): vertices snapped to 1/256 pixel (round to nearest even),
// edge functions in 64-bit integers, its fill convention, the 4 standard sample positions.
// The G-buffer and rim passes then read the number of covered samples of each pixel from a
// one-sample texture instead of the multisampled target. The pixel centres are decided too,
// as the one-sample G-buffer pass decides them, so the rim pixels (a sample covered, the
// centre not) are known and the rim pass runs at those only, as points
// (tests/gl/software_coverage_test.cpp holds both passes to the same G-buffer).
#pragma once

#include <epoxy/gl.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "coverage_pass.hpp"
#include "programs.hpp"
#include "view_math.hpp"

namespace primshade::gl::detail {

struct SoftwareCoverageInput {
    const float* positions = nullptr;  // object space, xyz per vertex
    std::size_t vertexCount = 0;
    const std::uint32_t* indices = nullptr;  // triangles
    std::size_t indexCount = 0;
    const float* objectToView = nullptr;  // GL column-major 4x4 (the G-buffer pass's uniforms)
    const float* projection = nullptr;
    int frameWidth = 0, frameHeight = 0;  // the viewport: (0, -bottom, frameWidth, frameHeight)
    int bottom = 0;
    bool keepWindow = false;  // keep the float window positions (SoftwareCoverageWork::windowX...)
    // Accept vertices beyond the view's sides (not behind its near or far plane, nor further
    // than 32768 pixels from the frame): their triangles are covered unclipped, where llvmpipe
    // clips them against the sides (no guard band) and re-snaps the cut edges, so a sample
    // near a cut edge can differ from llvmpipe's. For the G-buffer on the CPU, whose
    // attributes are llvmpipe's within rounding anyway; false for the counts the GL pass
    // reads (exact).
    bool unclippedSides = false;
    // For softwareVisibility: per triangle, geometry::closedOrientation of the mesh (null:
    // none), and whether a clockwise triangle in window coordinates faces the viewer (a
    // mirroring transform). A triangle of a closed part whose window positions, snapped for
    // the samples and for the centre alike, turn it away from the viewer is skipped: the
    // covered samples and centres are the same without it (each is covered by a triangle of
    // its part turned toward the viewer too, which is nearer wherever the part does not
    // cross itself), only which triangle a centre shows can change where a depth test
    // between a part's two sides was decided by rounding.
    const std::int8_t* closed = nullptr;
    bool frontIsClockwise = false;
};

// m (GL column-major 4x4) times (x, y, z, w) as the GLSL `m * v` on llvmpipe, in float with
// no fused multiply-adds (software_coverage.cpp is compiled with -ffp-contract=off).
std::array<float, 4> glslTransform(const float* m, float x, float y, float z, float w);

// A triangle set up as llvmpipe does (lp_setup_tri.c: do_triangle_ccw): counter-clockwise,
// a sample at (X, Y) in 1/256 pixel is inside where c[i] + dcdy[i] Y - dcdx[i] X > 0 for
// its three edges (the fill convention is in c).
struct CoverageTriangle {
    std::int64_t c[3];
    std::int64_t dcdx[3], dcdy[3];
    // The same for the one-sample G-buffer pass, which llvmpipe sets up from the positions
    // moved by half a pixel before snapping and tests at the pixel's corner (its centre):
    // almost always the planes above evaluated 128 further, not always (rounding).
    std::int64_t centreC[3];
    std::int64_t centreDcdx[3], centreDcdy[3];
    bool centre;         // false: no area at one sample
    int x0, x1, y0, y1;  // pixels that may hold a covered sample, inclusive, inside the rectangle
};

// Buffers of softwareCoverage kept between frames (a sequence allocates nothing per frame).
struct SoftwareCoverageWork {
    std::vector<std::int32_t> x, y;              // window positions, 1/256 pixel
    std::vector<std::int32_t> centreX, centreY;  // the same less half a pixel (one sample)
    // With SoftwareCoverageInput::keepWindow: the window position before snapping (x, y in
    // pixels of the band's rows, z in [0, 1]) and 1 / w_clip of each vertex.
    std::vector<float> windowX, windowY, windowZ, inverseW;
    std::vector<CoverageTriangle> triangles;  // set up where boxes[t] is not empty
    std::vector<std::array<int, 4>> boxes;    // x0, x1, y0, y1 of each (x0 > x1: none)
    std::vector<std::uint32_t> binEnd, binned, fill;
    std::vector<std::vector<std::int32_t>> stripeRim;
    // Output: the rim pixels (x, y pairs, GL rows of the targets): their centre is covered by no
    // triangle while some sample is, the pixels the rim pass writes.
    std::vector<std::int32_t> rim;
};

// The count (0 to 4) of the 4 standard sample positions each pixel of rect (x, y, w, h in
// the target's GL rows) has covered by some triangle, into `counts` (row-major from GL row
// 0, `targetWidth` a row; pixels outside rect are left as they are). Returns false, writing
// nothing, where some vertex lies outside the clip volume (llvmpipe would clip such
// triangles, which this does not reproduce): the caller draws the GL pass instead.
bool softwareCoverage(const SoftwareCoverageInput& in, const PixelRect& rect, int targetWidth,
                      std::vector<std::uint8_t>& counts, SoftwareCoverageWork& work);

// The covered samples (0 to 4) of a pixel's mask: bits 0-3 (a table: no popcnt instruction
// assumed).
inline int coveredSamples(std::uint8_t mask) {
    constexpr std::array<std::uint8_t, 16> kBits{0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
    return kBits[mask & 15u];
}

// What the G-buffer pass's depth test keeps at each pixel of a rectangle, for the G-buffer
// computed on the CPU (software_gbuffer.hpp). Planes of rect's w x h pixels, row-major from
// the rectangle's first GL row.
struct SoftwareVisibility {
    static constexpr std::uint32_t kNone = 0xffffffffu;
    int width = 0, height = 0;
    std::vector<std::uint32_t> triangle;  // the nearest triangle whose centre is covered, or kNone
    std::vector<float> depth;             // its window depth (as GL_LESS against a float target), 1 where none
    std::vector<std::uint8_t> samples;    // bits 0-3: the 4 samples some triangle covers; bit 4: a centre
};

// softwareCoverage's samples, and at each covered pixel centre the triangle a depth test
// GL_LESS keeps (the first drawn of equal depths): depth from the plane of the vertices'
// float window positions at the pixel centre, in double, stored as float. in.keepWindow
// is set here. The rim pixels (samples covered, no triangle kept) in work.rim. False as
// softwareCoverage (a vertex outside the clip volume).
bool softwareVisibility(SoftwareCoverageInput in, const PixelRect& rect, SoftwareVisibility& out,
                        SoftwareCoverageWork& work);

// The coverage of renderGBuffer through softwareCoverage: the mesh's positions and
// triangles kept on the CPU, the counts uploaded into an R8UI texture the G-buffer and rim
// passes read (PRIMSHADE_COVERAGE_COUNTS). Used on llvmpipe at 4 samples only; elsewhere,
// or with PRIMSHADE_GL_COVERAGE=multisample in the environment, the multisampled pass.
class SoftwareCoveragePass {
public:
    SoftwareCoveragePass() = default;
    ~SoftwareCoveragePass() = default;  // release() with the context current
    SoftwareCoveragePass(const SoftwareCoveragePass&) = delete;
    SoftwareCoveragePass& operator=(const SoftwareCoveragePass&) = delete;

    // Whether this pass stands in for the multisampled one on the renderer `renderer`
    // (GL_RENDERER) at `samples` coverage samples.
    static bool applies(const std::string& renderer, int samples);
    void setMesh(const std::vector<float>& positions, const std::vector<std::uint32_t>& indices);
    // The counts inside `rect` of targets of targetWidth x targetHeight, uploaded; false
    // (nothing done) where the frame needs the multisampled pass (softwareCoverage).
    bool draw(SoftwareCoverageInput in, const PixelRect& rect, int targetWidth, int targetHeight);
    GLuint texture() const { return texture_; }
    // The last draw's rim pixels (SoftwareCoverageWork::rim) as GL_POINTS: an ivec2 at
    // attribute 0 of this vertex array, rimPoints() of them.
    GLuint rimVao() const { return rimVao_; }
    GLsizei rimPoints() const { return rimPoints_; }
    void release();

private:
    std::vector<float> positions_;
    std::vector<std::uint32_t> indices_;
    std::vector<std::uint8_t> counts_;
    SoftwareCoverageWork work_;
    GLuint texture_ = 0;
    int width_ = 0, height_ = 0;
    GLuint rimVao_ = 0, rimBuffer_ = 0;
    std::size_t rimCapacity_ = 0;
    GLsizei rimPoints_ = 0;
};

// The coverage of a G-buffer pass at `samples` samples per pixel inside `rect`: the CPU's
// counts where SoftwareCoveragePass applies and the frame allows, else the multisampled pass
// drawn (`draw` without its program: the cache's); the programs of the source used
// compiled. Returns that source (Counts or Multisampled).
CoverageSource drawCoverage(CoverageDraw draw, CoveragePass& multisampled, SoftwareCoveragePass& counts,
                            ProgramCache& programs, const std::string& renderer, int samples, const PixelRect& rect,
                            int targetWidth, int targetHeight);

}  // namespace primshade::gl::detail
