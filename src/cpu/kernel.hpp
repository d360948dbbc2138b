// Internal: the SIMD shading kernel of primshade::cpu: the passes (kernel_bands.cpp) over
// the model (kernel_steps-inl.h) and the shared geometry (kernel_geometry.cpp), and the
// encodings (kernel_encode.cpp).
#pragma once

#include <cstddef>
#include <vector>

#include "primshade/core/frame.hpp"

namespace primshade::cpu::detail {

// Input planes, structure of arrays, indexed by pixel. Optional planes are null.
struct KernelPlanes {
    const float* nx = nullptr;
    const float* ny = nullptr;
    const float* nz = nullptr;
    const float* px = nullptr;  // null: orthographic, v = (0,0,1)
    const float* py = nullptr;
    const float* pz = nullptr;
    const float* tx = nullptr;  // null: no tangent (fallback frame)
    const float* ty = nullptr;
    const float* tz = nullptr;
    const float* kappa = nullptr;     // κ before the style's scale; null: 0
    const float* coverage = nullptr;  // null: 1 where |N| > 0.5, else 0
    const float* depthZ = nullptr;    // P.z for the SPEC §6 depth driver (also orthographic); null: no P
    const float* cr = nullptr;        // SPEC §4c albedo, linear RGB (read where FrameUniforms::needsAlbedo);
    const float* cg = nullptr;        // null: 1
    const float* cb = nullptr;
    // SPEC §3b: per shadow slot (LayerUniforms::shadowSlot) the shadow amount s, or null
    // (s = 0); the array itself null where the frame has no casting layer.
    const float* const* shadow = nullptr;
};

struct KernelOutputs {
    float* rgba = nullptr;              // 4 floats per pixel
    float* const* u = nullptr;          // per enabled layer, or null
    float* const* intensity = nullptr;  // per enabled layer, or null
};

// Shades pixels [begin, end).
void shadeSpan(const KernelPlanes& in, const FrameUniforms& frame, const KernelOutputs& out, std::size_t begin,
               std::size_t end);

// The rows of an image of height H as quad bands, top first: pairs of rows counted from the
// bottom (GL window coordinates), so with H odd the top row is a band of its own.
struct Band {
    std::size_t firstRow;
    std::size_t rows;  // 1 or 2
};
std::vector<Band> quadBands(std::size_t height);

// w = |d/dx| + |d/dy| per 2x2 quad of one band (SPEC §4b) for the plane f (rows x width,
// band-local), written to every pixel of the quad: forward differences from the quad's
// lower-left pixel in window coordinates (the band's last row). A difference whose partner
// pixel is not shaded (cov <= 0, or outside the image) counts as 0, so silhouettes stay
// crisp (docs/SPEC_NOTES.md).
void quadFootprints(const float* f, const float* cov, std::size_t rows, std::size_t width, float* w);

// Shades the given quad bands of an image `width` pixels wide with the edge smoothing of
// SPEC §4b. AOVs (if any) hold the exact values.
void shadeBands(const KernelPlanes& in, const FrameUniforms& frame, const KernelOutputs& out, const Band* bands,
                std::size_t bandCount, std::size_t width);

// shadeBands' pass 1 (u and p per layer, and the coverage and driver values it reads) kept
// for the whole image between calls, pixel-indexed; depth and facing hold kChunk readable
// values past the last pixel (LayerIo: whole vectors).
inline constexpr std::size_t kCachePad = 256;  // >= the kernel's chunk (kernel_steps-inl.h kChunk)
struct AngleCache {
    std::vector<float> cov, depth, facing;
    std::vector<std::vector<float>> u, p;  // per layer of the frame
};

// shadeBands with pass 1 run only for the layers l with recompute[l] != 0 (their u and p
// written to the cache), and for none when `geometry` is false (cov, depth and facing read
// from the cache too; with `geometry` true they are written). The planes must hold the
// image's pixels (depth, facing: plus kChunk, where the frame needs them). No AOVs
// (out.u null). The same values as shadeBands: passes 2 and 3 are its own.
void shadeBandsCached(const KernelPlanes& in, const FrameUniforms& frame, const KernelOutputs& out, const Band* bands,
                      std::size_t bandCount, std::size_t width, AngleCache& cache, const std::vector<char>& recompute,
                      bool geometry);

// γ of SPEC §2 as a driven layer evaluates it per pixel, in float (intensityExponent of
// frame.hpp is the double one): gamma[i] for falloff[i] and cutoff[i] in radians.
void intensityExponents(const float* falloff, const float* cutoff, float* gamma, std::size_t count);

// The kernel's own elementary functions (kernel_steps-inl.h) over arrays, for the tests of
// their error bounds: acos on [-1, 1], ln(1 + x) on (-1, 0], exp on [-87, 0], tanh, 1/sqrt
// on x > 0, 1/x on x != 0.
enum class KernelFunction { Acos, Log1pNeg, ExpNeg, Tanh, Rsqrt, Reciprocal };
void kernelFunction(KernelFunction function, const float* x, float* y, std::size_t count);

// Colour transfer of an encoding pass.
enum class Transfer { None, SrgbToLinear, LinearToSrgb };

// Converts pixels [begin, end) of interleaved RGBA into `channels` (3 or 4) interleaved
// output channels: each colour value through `transfer`, then times alpha when
// `premultiply`; alpha copied when channels == 4.
void encodeSpan(const float* rgba, float* out, int channels, Transfer transfer, bool premultiply, std::size_t begin,
                std::size_t end);

}  // namespace primshade::cpu::detail
