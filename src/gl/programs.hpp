// The GL programs of primshade::gl, compiled once per context (internal).
#pragma once

#include <epoxy/gl.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "primshade/core/frame.hpp"
#include "primshade/gl/renderer.hpp"  // ShadingProgram

namespace primshade::gl::detail {

struct ProgramCache {
    bool compiled = false;
    GLuint gbuffer = 0;             // gbuffer.vert + gbuffer.frag, on first use (gbufferProgram)
    GLuint screenCurvature = 0;     // fullscreen.vert + screen_curvature.frag, on first use
    GLuint viewDepth = 0;           // gbuffer.vert + view_depth.frag, on first use (depthProgram)
    double compileMs = 0;           // wall time of those three, milliseconds
    bool uniformBlocksFit = false;  // GL_MAX_UNIFORM_BLOCK_SIZE >= 64 KiB
    // fullscreen.vert + shade.frag for any frame, compiled on first use: [storage][smooth],
    // storage = PRIMSHADE_STORAGE_BUFFERS (layers and stops in shader storage buffers;
    // else uniform blocks), smooth = PRIMSHADE_SMOOTH (SPEC §4b).
    GLuint shade[2][2][2][4] = {};  // [storage][smooth][PRIMSHADE_MATERIAL_STYLES: a pass of a FrameSet]
                                    // [SPEC §3b shadowProgramIndex: none, amounts, maps hard, maps]
    // Specialized programs (one frame's layers and stops compiled in), by their defines;
    // the least recently used one is deleted beyond kMaxSpecializedPrograms.
    struct Specialized {
        std::string defines;
        GLuint program = 0;
        std::uint64_t lastUse = 0;
    };
    std::vector<Specialized> specialized;
    std::uint64_t useClock = 0;
    GLuint display = 0;  // fullscreen.vert + display.frag (interactive views), on first use
    // The anti-aliased coverage of renderGBuffer, on first use: gbuffer.vert + coverage.frag
    // (the multisampled pass), the G-buffer program with PRIMSHADE_COVERAGE (A from it) and
    // fullscreen.vert + coverage_fill.frag (the rim pixels); each [from the multisampled
    // target, from the CPU's counts (PRIMSHADE_COVERAGE_COUNTS, software_coverage.hpp; the rim
    // fill drawn as points at the rim pixels, rim_points.vert.glsl)].
    GLuint coverage = 0;
    GLuint gbufferCoverage[2] = {0, 0};
    GLuint coverageFill[2] = {0, 0};
    // The same with PRIMSHADE_ALBEDO (a mesh with an appearance, SPEC §4c: the albedo and
    // material target), on first use: G-buffer [without coverage, with the multisampled
    // coverage, with the counts] and the rim fill [multisampled, counts].
    GLuint gbufferAlbedo[3] = {0, 0, 0};
    GLuint coverageFillAlbedo[2] = {0, 0};
    // SPEC §3b shadow pass (shadow_pass.cpp), on first use: shadow_depth.vert + .frag (the
    // maps) and fullscreen.vert + shadow_resolve.frag (S<i> for a read-back), by its
    // channels (1 to 4) times 16 plus its soft channels' bits.
    GLuint shadowDepth = 0;
    std::map<int, GLuint> shadowResolve;
};

// SPEC §3b: where the shading pass takes each casting layer's shadow amount s from.
struct ShadowSource {
    enum class Kind { Amounts, Maps };
    // Amounts: the amounts texture (binding 6: an external G-buffer's S<i>, or resolved
    // first). Maps: looked up in the shading pass itself (shadow_lookup.glsl).
    Kind kind = Kind::Amounts;
    std::uint32_t softSlots = 0;  // Maps: bit k set where slot k's light is soft
    // Maps: slot k's lookup as "e0,e1,...": the first slot of the same light and softness
    // (a key light and its highlight), so that the specialized program looks it up once.
    std::string entries;
};
// The most casting layers the shading pass looks up itself (kMaxShadowSlots of
// shadow_lookup.glsl); a frame with more reads resolved amounts.
inline constexpr std::size_t kMaxShadowMapSlots = 16;
// The index of ProgramCache::shade's last dimension for a frame (0 where nothing casts).
int shadowProgramIndex(const FrameUniforms& frame, const ShadowSource& shadows);

// Specialized programs kept per context.
inline constexpr std::size_t kMaxSpecializedPrograms = 16;
// The largest frame compiled as constants; beyond it the uniform-block or storage-buffer
// program is used (source size and compile time grow with the stops).
inline constexpr std::size_t kMaxSpecializedLayers = 64;
inline constexpr std::size_t kMaxSpecializedStops = 512;
inline constexpr std::size_t kMaxSpecializedKeys = 512;  // per-pixel curve keys (SPEC §6)
// The uniform blocks of the Uniform program (kMaxLayers and kMaxUniformStops of
// shading.glsl: 64 KiB of stops).
inline constexpr std::size_t kMaxUniformLayers = 64;
inline constexpr std::size_t kMaxUniformStops = 2048;
inline constexpr std::size_t kMaxUniformCurves = 576;  // kMaxUniformCurves of shading.glsl
inline constexpr std::size_t kMaxUniformKeys = 4096;   // kMaxUniformKeys of shading.glsl: 64 KiB

// Prepares `cache` for its context (the limits the programs depend on); every program is
// compiled on first use. Needs the cache's context current.
void ensurePrograms(ProgramCache& cache);
// The G-buffer, screen-curvature and view-depth programs, compiled on first use (their
// wall time added to ProgramCache::compileMs). Throw primshade::Error naming the shader
// and the first line of the info log.
GLuint gbufferProgram(ProgramCache& cache);
GLuint screenCurvatureProgram(ProgramCache& cache);
GLuint depthProgram(ProgramCache& cache);

// The shading program of `kind` for `frame`, compiled on first use (the wall time of any
// compilation is added to *compileMs). `kind` must be usableProgram's for the frame.
// materialStyles: the variant for one style's pass of a FrameSet (PRIMSHADE_MATERIAL_STYLES:
// the material-to-style test and its discards, which cost llvmpipe 2x even when unused).
// shadows: where a casting frame's program takes s from (a frame that casts nothing: ignored).
GLuint shadeProgram(ProgramCache& cache, ShadingProgram kind, const FrameUniforms& frame, bool smooth,
                    double* compileMs, bool materialStyles = false, const ShadowSource& shadows = {});

// The display program (fullscreen.vert + display.frag), compiled on first use.
GLuint displayProgram(ProgramCache& cache);

// How a G-buffer pass takes its coverage A (renderGBuffer): none (one sample), the
// multisampled coverage pass, or the CPU's counts of covered samples.
enum class CoverageSource { None = 0, Multisampled = 1, Counts = 2 };

// The coverage programs of `source` (ProgramCache::coverage for the multisampled pass,
// ::gbufferCoverage and ::coverageFill), compiled on first use.
void ensureCoveragePrograms(ProgramCache& cache, CoverageSource source);

// The G-buffer programs with PRIMSHADE_ALBEDO (ProgramCache::gbufferAlbedo; with a
// coverage source also its coverage programs and coverageFillAlbedo), compiled on first use.
void ensureAlbedoPrograms(ProgramCache& cache, CoverageSource source);
// The shadow pass's depth program (ProgramCache::shadowDepth), compiled on first use.
void ensureShadowPrograms(ProgramCache& cache);
// The resolve program for `channels` slots (1 to 4), bit c of softChannels set where channel
// c's light is soft (ProgramCache::shadowResolve), compiled on first use.
GLuint shadowResolveProgram(ProgramCache& cache, int channels, unsigned softChannels);

// The Uniform and Storage programs' inputs (kind other than Specialized): the frame's
// layers, stops, curves and keys uploaded into buffers[0..3] and bound at bindings 0 to 3
// as uniform blocks (uploaded whole) or storage buffers, and uLayerCount of `program`
// (which must be current).
void uploadFrameBlocks(ShadingProgram kind, const FrameUniforms& frame, GLuint program, const GLuint* buffers);

// Whether some layer of `frame` casts shadows (its shading program reads them).
bool castsShadows(const FrameUniforms& frame);

bool canSpecialize(const FrameUniforms& frame);

// The kind `asked` where the frame and context allow it: Specialized where canSpecialize,
// Uniform where the frame fits the uniform blocks, else Storage.
ShadingProgram usableProgram(const ProgramCache& cache, ShadingProgram asked, const FrameUniforms& frame);

// The #define lines of frame's specialized program: PRIMSHADE_SPECIALIZED (the layers
// and stops as GLSL constants, every float written with 9 significant digits, so it reads
// back as the same float) and PRIMSHADE_LAYERS, plus PRIMSHADE_SMOOTH when `smooth` and
// PRIMSHADE_SHADOWS where a layer casts shadows (with PRIMSHADE_SHADOW_MAPS and
// PRIMSHADE_SHADOW_SOFT_SLOTS for shadows of Kind::Maps).
std::string specializedDefines(const FrameUniforms& frame, bool smooth, const ShadowSource& shadows = {});

// The declarations that PRIMSHADE_SPECIALIZED stands for: `const int uLayerCount` and the
// const arrays layers[], stops[], curves[] and keys[] (one zero entry where empty), each
// declaration and element preceded by `separator` (" " inside a #define line; "\n" for
// readable text, elements then indented).
std::string specializedConstants(const FrameUniforms& frame, std::string_view separator);

// The embedded source of `name` with `defines` ("#define X 1\n" lines) inserted after
// its #version line. Throws Error for an unknown name.
std::string shaderText(std::string_view name, std::string_view defines = {});

}  // namespace primshade::gl::detail
