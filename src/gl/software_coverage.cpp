// The coverage pass on the CPU (software_coverage.hpp).
#include "software_coverage.hpp"

#include "gl_objects.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace primshade::gl::detail {

std::array<float, 4> glslTransform(const float* m, float x, float y, float z, float w) {
    std::array<float, 4> r{};
    for (int row = 0; row < 4; ++row) {
        const float a = m[0 * 4 + row], b = m[1 * 4 + row], c = m[2 * 4 + row], d = m[3 * 4 + row];
        r[row] = ((a * x + b * y) + c * z) + d * w;
    }
    return r;
}

namespace {

constexpr int kFixedOrder = 8;  // llvmpipe's FIXED_ORDER: 1/256 pixel
constexpr std::int64_t kFixedOne = 1 << kFixedOrder;
// The 4 standard sample positions (llvmpipe's lp_sample_pos_4x) in 1/256 pixel.
constexpr std::array<std::array<std::int64_t, 2>, 4> kSamples{{{96, 32}, {224, 96}, {32, 160}, {160, 224}}};
constexpr int kStripeRows = 16;

// The samples of rows [ya, yb] that `tri` covers, ORed into mask (pixel (x, y) at
// mask[y * stride + x]: bits 0-3 the samples, bit 4 the centre). Pixels whose samples and
// centre are all covered already are skipped (unless kEveryCentre). The edge
// values of a row are stepped pixel by pixel in 32 bits where they fit (llvmpipe's 32-bit
// rasteriser does the same), else in 64 bits.
// With kEveryCentre (the G-buffer's visibility, softwareVisibility), no pixel is skipped and
// onCentre(px, py) is called at each pixel whose centre the triangle covers.
template <bool kEveryCentre, class OnCentre>
void coverTriangle(const CoverageTriangle& tri, int ya, int yb, std::uint8_t* mask, int stride, OnCentre onCentre) {
    const int width = tri.x1 - tri.x0 + 1;
    // Bound of |E| over the box: the value at a corner plus the steps across it.
    const std::int64_t X0 = std::int64_t{tri.x0} * kFixedOne, Y0 = std::int64_t{ya} * kFixedOne;
    bool narrow = true;
    for (int i = 0; i < 3 && narrow; ++i) {
        const std::int64_t e0 = tri.c[i] + tri.dcdy[i] * Y0 - tri.dcdx[i] * X0;
        const std::int64_t span =
            (std::abs(tri.dcdx[i]) * (width + 1) + std::abs(tri.dcdy[i]) * (yb - ya + 2)) * kFixedOne;
        const std::int64_t c0 = tri.centreC[i] + tri.centreDcdy[i] * Y0 - tri.centreDcdx[i] * X0;
        const std::int64_t centreSpan =
            (std::abs(tri.centreDcdx[i]) * (width + 1) + std::abs(tri.centreDcdy[i]) * (yb - ya + 2)) * kFixedOne;
        narrow = std::abs(e0) + span < (std::int64_t{1} << 30) && std::abs(c0) + centreSpan < (std::int64_t{1} << 30);
    }
    // The centre's edge values at (x, y) (bit 4 of the mask; 0 without a centre triangle).
    const auto centreAt = [&](std::int64_t X, std::int64_t Y) {
        bool in3 = tri.centre;
        for (int i = 0; i < 3; ++i) {
            in3 = in3 && tri.centreC[i] + tri.centreDcdy[i] * Y - tri.centreDcdx[i] * X > 0;
        }
        return in3 ? 16u : 0u;
    };
    // The narrow path's edge values at the first pixel of row ya, stepped down a row (+dcdy)
    // and along it (-dcdx) in 32 bits: exact, every value inside the box being below 2^30.
    alignas(16) std::int32_t rowE[3][4] = {}, step[3][4] = {}, rowStep[3][4] = {};
    std::int32_t rowEc[3] = {}, centreStep[3] = {}, centreRowStep[3] = {};
    if (narrow) {
        for (int i = 0; i < 3; ++i) {
            for (std::size_t k = 0; k < 4; ++k) {
                const std::int64_t X = X0 + kSamples[k][0], Y = Y0 + kSamples[k][1];
                rowE[i][k] = static_cast<std::int32_t>(tri.c[i] + tri.dcdy[i] * Y - tri.dcdx[i] * X);
                step[i][k] = static_cast<std::int32_t>(tri.dcdx[i] * kFixedOne);
                rowStep[i][k] = static_cast<std::int32_t>(tri.dcdy[i] * kFixedOne);
            }
            rowEc[i] = static_cast<std::int32_t>(tri.centreC[i] + tri.centreDcdy[i] * Y0 - tri.centreDcdx[i] * X0);
            centreStep[i] = static_cast<std::int32_t>(tri.centreDcdx[i] * kFixedOne);
            centreRowStep[i] = static_cast<std::int32_t>(tri.centreDcdy[i] * kFixedOne);
        }
    }
    for (int py = ya; py <= yb; ++py) {
        std::uint8_t* row = mask + static_cast<std::ptrdiff_t>(py) * stride;
        if (narrow) {
            alignas(16) std::int32_t e[3][4];
            std::int32_t ec[3];
            for (int i = 0; i < 3; ++i) {
                for (std::size_t k = 0; k < 4; ++k) {
                    e[i][k] = rowE[i][k];
                    rowE[i][k] += rowStep[i][k];
                }
                ec[i] = rowEc[i];
                rowEc[i] += centreRowStep[i];
            }
            const std::int32_t centreOn = tri.centre ? 1 : 0;
#if defined(__SSE2__)
            const __m128i zero = _mm_setzero_si128();
            __m128i e0 = _mm_load_si128(reinterpret_cast<const __m128i*>(e[0]));
            __m128i e1 = _mm_load_si128(reinterpret_cast<const __m128i*>(e[1]));
            __m128i e2 = _mm_load_si128(reinterpret_cast<const __m128i*>(e[2]));
            const __m128i s0 = _mm_load_si128(reinterpret_cast<const __m128i*>(step[0]));
            const __m128i s1 = _mm_load_si128(reinterpret_cast<const __m128i*>(step[1]));
            const __m128i s2 = _mm_load_si128(reinterpret_cast<const __m128i*>(step[2]));
            // The centre's values in locals, not the array: the mask's byte stores may alias
            // an array, which would keep them in memory.
            std::int32_t c0 = ec[0], c1 = ec[1], c2 = ec[2];
            const std::int32_t cs0 = centreStep[0], cs1 = centreStep[1], cs2 = centreStep[2];
            for (int px = tri.x0; px <= tri.x1; ++px) {
                if (kEveryCentre || row[px] != 31) {
                    const __m128i in = _mm_and_si128(
                        _mm_and_si128(_mm_cmpgt_epi32(e0, zero), _mm_cmpgt_epi32(e1, zero)), _mm_cmpgt_epi32(e2, zero));
                    const std::int32_t centre = centreOn & (c0 > 0) & (c1 > 0) & (c2 > 0);
                    row[px] |= static_cast<std::uint8_t>(_mm_movemask_ps(_mm_castsi128_ps(in)) | (centre << 4));
                    if constexpr (kEveryCentre) {
                        if (centre != 0) {
                            onCentre(px, py);
                        }
                    }
                }
                e0 = _mm_sub_epi32(e0, s0);
                e1 = _mm_sub_epi32(e1, s1);
                e2 = _mm_sub_epi32(e2, s2);
                c0 -= cs0, c1 -= cs1, c2 -= cs2;
            }
#else
            for (int px = tri.x0; px <= tri.x1; ++px) {
                if (kEveryCentre || row[px] != 31) {
                    unsigned bits = 0;
                    for (std::size_t k = 0; k < 4; ++k) {
                        bits |= static_cast<unsigned>((e[0][k] > 0) & (e[1][k] > 0) & (e[2][k] > 0)) << k;
                    }
                    const unsigned centre = static_cast<unsigned>(centreOn & (ec[0] > 0) & (ec[1] > 0) & (ec[2] > 0));
                    row[px] |= static_cast<std::uint8_t>(bits | (centre << 4));
                    if constexpr (kEveryCentre) {
                        if (centre != 0) {
                            onCentre(px, py);
                        }
                    }
                }
                for (int i = 0; i < 3; ++i) {
                    for (std::size_t k = 0; k < 4; ++k) {
                        e[i][k] -= step[i][k];
                    }
                    ec[i] -= centreStep[i];
                }
            }
#endif
            continue;
        }
        for (int px = tri.x0; px <= tri.x1; ++px) {
            unsigned bits = 0;
            for (std::size_t k = 0; k < kSamples.size(); ++k) {
                const std::int64_t X = std::int64_t{px} * kFixedOne + kSamples[k][0];
                const std::int64_t Y = std::int64_t{py} * kFixedOne + kSamples[k][1];
                bool in3 = true;
                for (int i = 0; i < 3; ++i) {
                    in3 = in3 && tri.c[i] + tri.dcdy[i] * Y - tri.dcdx[i] * X > 0;
                }
                bits |= in3 ? 1u << k : 0u;
            }
            const unsigned centre = centreAt(std::int64_t{px} * kFixedOne, std::int64_t{py} * kFixedOne);
            row[px] |= static_cast<std::uint8_t>(bits | centre);
            if constexpr (kEveryCentre) {
                if (centre != 0) {
                    onCentre(px, py);
                }
            }
        }
    }
}

// The edge planes of the triangle (x, y) as llvmpipe sets them up (lp_setup_tri.c:
// do_triangle_ccw, after triangle_both made it counter-clockwise); false where it has no area.
bool setUpPlanes(std::int64_t x[3], std::int64_t y[3], std::int64_t* c, std::int64_t* dcdx, std::int64_t* dcdy) {
    const std::int64_t area = (x[0] - x[1]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[0] - y[1]);
    if (area == 0) {
        return false;
    }
    if (area < 0) {  // made counter-clockwise (rotate_fixed_position_01)
        std::swap(x[0], x[1]);
        std::swap(y[0], y[1]);
    }
    for (int e = 0; e < 3; ++e) {
        const int f = (e + 1) % 3;
        dcdx[e] = y[e] - y[f], dcdy[e] = x[e] - x[f];
        c[e] = dcdx[e] * x[e] - dcdy[e] * y[e];
        if (dcdx[e] < 0 || (dcdx[e] == 0 && dcdy[e] > 0)) {
            ++c[e];  // the top-left fill convention: left edges, and top edges
        }
    }
    return true;
}

// The triangle of indices i[0..2] set up for the 4 samples and for the centre, its pixel box
// kept to the rectangle; an empty box (x0 > x1) where it covers no sample there.
CoverageTriangle setUp(const std::uint32_t* i, const SoftwareCoverageWork& work, int rx0, int ry0, int rx1, int ry1,
                       std::int8_t closed, bool frontIsClockwise) {
    CoverageTriangle tri{};
    tri.x0 = 1, tri.x1 = 0;
    std::int64_t x[3], y[3], cx[3], cy[3];
    for (int k = 0; k < 3; ++k) {
        x[k] = work.x[i[k]], y[k] = work.y[i[k]];
        cx[k] = work.centreX[i[k]], cy[k] = work.centreY[i[k]];
    }
    if (closed != 0) {
        // Skipped (SoftwareCoverageInput::closed) where both snappings turn it away.
        const auto away = [&](const std::int64_t* px, const std::int64_t* py) {
            const std::int64_t area = (px[1] - px[0]) * (py[2] - py[0]) - (px[2] - px[0]) * (py[1] - py[0]);
            const bool towardViewer = (area > 0) != frontIsClockwise;  // counter-clockwise: y up
            return area == 0 || towardViewer != (closed > 0);
        };
        if (away(x, y) && away(cx, cy)) {
            tri.centre = false;
            return tri;
        }
    }
    tri.centre = setUpPlanes(cx, cy, tri.centreC, tri.centreDcdx, tri.centreDcdy);
    if (!setUpPlanes(x, y, tri.c, tri.dcdx, tri.dcdy)) {
        return tri;  // no sample covered; a centre of a triangle of no area here is none either
    }
    const std::int64_t minX = std::min({x[0], x[1], x[2]}), maxX = std::max({x[0], x[1], x[2]});
    const std::int64_t minY = std::min({y[0], y[1], y[2]}), maxY = std::max({y[0], y[1], y[2]});
    // The pixels with a sample inside the triangle's box (sample offsets 32 to 224; the
    // centre, 128, within a unit of its own snapping).
    tri.x0 = static_cast<int>(std::max<std::int64_t>(rx0, (minX + 31) >> kFixedOrder));
    tri.x1 = static_cast<int>(std::min<std::int64_t>(rx1, (maxX - 32) >> kFixedOrder));
    tri.y0 = static_cast<int>(std::max<std::int64_t>(ry0, (minY + 31) >> kFixedOrder));
    tri.y1 = static_cast<int>(std::min<std::int64_t>(ry1, (maxY - 32) >> kFixedOrder));
    if (tri.y0 > tri.y1) {
        tri.x0 = 1, tri.x1 = 0;
    }
    return tri;
}

int stripeCount(const PixelRect& rect) { return (rect[3] + kStripeRows - 1) / kStripeRows; }

// The first half of softwareCoverage and softwareVisibility: the window positions, the
// triangles set up and binned into stripes (work.binEnd, work.binned); false where some
// vertex lies outside the clip volume or an index outside the vertices.
bool prepare(const SoftwareCoverageInput& in, const PixelRect& rect, SoftwareCoverageWork& work) {
    // Window positions in 1/256 pixel (llvmpipe: the viewport transform x / w * scale +
    // translate in float, then a round to nearest even of x * 256).
    std::vector<std::int32_t>& fx = work.x;
    std::vector<std::int32_t>& fy = work.y;
    fx.resize(in.vertexCount);
    fy.resize(in.vertexCount);
    work.centreX.resize(in.vertexCount);
    work.centreY.resize(in.vertexCount);
    if (in.keepWindow) {
        work.windowX.resize(in.vertexCount), work.windowY.resize(in.vertexCount);
        work.windowZ.resize(in.vertexCount), work.inverseW.resize(in.vertexCount);
    }
    const float sx = static_cast<float>(in.frameWidth) * 0.5f, tx = sx;
    const float sy = static_cast<float>(in.frameHeight) * 0.5f, ty = sy - static_cast<float>(in.bottom);
    std::atomic<bool> inside = true;
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, in.vertexCount, 4096), [&](const tbb::blocked_range<std::size_t>& range) {
            for (std::size_t v = range.begin(); v < range.end(); ++v) {
                const float* p = in.positions + 3 * v;
                const std::array<float, 4> view = glslTransform(in.objectToView, p[0], p[1], p[2], 1.0f);
                const std::array<float, 4> clip = glslTransform(in.projection, view[0], view[1], view[2], view[3]);
                const float w = clip[3];
                const bool sides = in.unclippedSides || (std::fabs(clip[0]) <= w && std::fabs(clip[1]) <= w);
                if (!(w > 0.0f) || !sides || !(std::fabs(clip[2]) < w)) {
                    inside = false;
                    return;
                }
                const float rw = 1.0f / w;
                const float x = clip[0] * rw * sx + tx;
                const float y = clip[1] * rw * sy + ty;
                // Unclipped: kept where the 64-bit edge functions cannot overflow.
                constexpr float kFar = 32768.0f;
                if (!(std::fabs(x) <= kFar) || !(std::fabs(y) <= kFar)) {
                    inside = false;
                    return;
                }
                if (in.keepWindow) {  // the depth range's default [0, 1]: z / w * 0.5 + 0.5
                    work.windowX[v] = x, work.windowY[v] = y;
                    work.windowZ[v] = clip[2] * rw * 0.5f + 0.5f, work.inverseW[v] = rw;
                }
                fx[v] = static_cast<std::int32_t>(std::nearbyint(x * static_cast<float>(kFixedOne)));
                fy[v] = static_cast<std::int32_t>(std::nearbyint(y * static_cast<float>(kFixedOne)));
                // One sample a pixel: llvmpipe's pixel_offset of 0.5, subtracted in float.
                work.centreX[v] = static_cast<std::int32_t>(std::nearbyint((x - 0.5f) * static_cast<float>(kFixedOne)));
                work.centreY[v] = static_cast<std::int32_t>(std::nearbyint((y - 0.5f) * static_cast<float>(kFixedOne)));
            }
        });
    if (!inside) {
        return false;
    }
    for (std::size_t t = 0; t < in.indexCount; ++t) {
        if (in.indices[t] >= in.vertexCount) {
            return false;  // as GL would not draw it either
        }
    }

    // Triangle set-up (lp_setup_tri.c: do_triangle_ccw), binned into stripes of rows.
    const int rx0 = rect[0], ry0 = rect[1], rx1 = rect[0] + rect[2] - 1, ry1 = rect[1] + rect[3] - 1;
    const int stripes = stripeCount(rect);
    std::vector<CoverageTriangle>& triangles = work.triangles;
    triangles.resize(in.indexCount / 3);
    // Each triangle's box (x0, x1, y0, y1) on its own, for the binning; the set-up triangle
    // stored only where the box is not empty (the rasteriser reads the binned ones only).
    std::vector<std::array<int, 4>>& boxes = work.boxes;
    boxes.resize(triangles.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, triangles.size(), 2048),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                          for (std::size_t t = range.begin(); t < range.end(); ++t) {
                              const CoverageTriangle tri =
                                  setUp(in.indices + 3 * t, work, rx0, ry0, rx1, ry1,
                                        in.closed != nullptr ? in.closed[t] : std::int8_t{0}, in.frontIsClockwise);
                              boxes[t] = {tri.x0, tri.x1, tri.y0, tri.y1};
                              if (tri.x0 <= tri.x1) {
                                  triangles[t] = tri;
                              }
                          }
                      });
    // The stripes a triangle touches, [first, last] (last < first for an empty box).
    const auto firstStripe = [&](const std::array<int, 4>& box) { return (box[2] - ry0) / kStripeRows; };
    const auto lastStripe = [&](const std::array<int, 4>& box) {
        return box[0] <= box[1] ? (box[3] - ry0) / kStripeRows : firstStripe(box) - 1;
    };
    std::vector<std::uint32_t>& binEnd = work.binEnd;
    binEnd.assign(static_cast<std::size_t>(stripes) + 1, 0);
    for (const std::array<int, 4>& box : boxes) {
        for (int s = firstStripe(box); s <= lastStripe(box); ++s) {
            ++binEnd[static_cast<std::size_t>(s) + 1];
        }
    }
    // A counting sort of the triangles into their stripes, in drawing order within each.
    for (std::size_t s = 1; s < binEnd.size(); ++s) {
        binEnd[s] += binEnd[s - 1];
    }
    std::vector<std::uint32_t>& binned = work.binned;
    std::vector<std::uint32_t>& fill = work.fill;
    binned.resize(binEnd.back());
    fill.assign(binEnd.begin(), binEnd.end() - 1);
    for (std::size_t t = 0; t < boxes.size(); ++t) {
        const std::array<int, 4>& box = boxes[t];
        for (int s = firstStripe(box); s <= lastStripe(box); ++s) {
            binned[fill[static_cast<std::size_t>(s)]++] = static_cast<std::uint32_t>(t);
        }
    }
    return true;
}

}  // namespace

bool softwareCoverage(const SoftwareCoverageInput& in, const PixelRect& rect, int targetWidth,
                      std::vector<std::uint8_t>& counts, SoftwareCoverageWork& work) {
    if (rect[2] <= 0 || rect[3] <= 0) {
        return true;
    }
    if (!prepare(in, rect, work)) {
        return false;
    }
    const int rx0 = rect[0], ry0 = rect[1], ry1 = rect[1] + rect[3] - 1;
    const int stripes = stripeCount(rect);
    const std::vector<CoverageTriangle>& triangles = work.triangles;
    const std::vector<std::uint32_t>& binEnd = work.binEnd;
    const std::vector<std::uint32_t>& binned = work.binned;
    // Each stripe's pixels: the samples some triangle covers (E > 0 for its three edges),
    // and the rim pixels.
    work.stripeRim.resize(static_cast<std::size_t>(stripes));
    tbb::parallel_for(0, stripes, [&](int s) {
        std::vector<std::int32_t>& rim = work.stripeRim[static_cast<std::size_t>(s)];
        rim.clear();
        const int sy0 = ry0 + s * kStripeRows, sy1 = std::min(ry1, sy0 + kStripeRows - 1);
        const int w = rect[2];
        std::vector<std::uint8_t> mask(static_cast<std::size_t>(w) * static_cast<std::size_t>(sy1 - sy0 + 1), 0);
        for (std::uint32_t b = binEnd[static_cast<std::size_t>(s)]; b < binEnd[static_cast<std::size_t>(s) + 1]; ++b) {
            const std::uint32_t index = binned[b];
            coverTriangle<false>(triangles[index], std::max(triangles[index].y0, sy0),
                                 std::min(triangles[index].y1, sy1),
                                 mask.data() - static_cast<std::ptrdiff_t>(sy0) * w - rx0, w, [](int, int) {});
        }
        for (int py = sy0; py <= sy1; ++py) {
            const std::uint8_t* row = mask.data() + static_cast<std::size_t>(py - sy0) * static_cast<std::size_t>(w);
            std::uint8_t* out = counts.data() + static_cast<std::size_t>(py) * static_cast<std::size_t>(targetWidth) +
                                static_cast<std::size_t>(rx0);
            for (int x = 0; x < w; ++x) {
                out[x] = static_cast<std::uint8_t>(coveredSamples(row[x]));
                if ((row[x] & 15) != 0 && (row[x] & 16) == 0) {
                    rim.insert(rim.end(), {rx0 + x, py});
                }
            }
        }
    });
    work.rim.clear();
    for (int s = 0; s < stripes; ++s) {
        const std::vector<std::int32_t>& r = work.stripeRim[static_cast<std::size_t>(s)];
        work.rim.insert(work.rim.end(), r.begin(), r.end());
    }
    return true;
}

bool softwareVisibility(SoftwareCoverageInput in, const PixelRect& rect, SoftwareVisibility& out,
                        SoftwareCoverageWork& work) {
    const int w = std::max(rect[2], 0), h = std::max(rect[3], 0);
    out.width = w, out.height = h;
    const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    out.triangle.resize(n), out.depth.resize(n), out.samples.resize(n);
    work.rim.clear();
    if (n == 0) {
        return true;
    }
    in.keepWindow = true;
    if (!prepare(in, rect, work)) {
        return false;
    }
    const int rx0 = rect[0], ry0 = rect[1], ry1 = rect[1] + rect[3] - 1;
    const int stripes = stripeCount(rect);
    work.stripeRim.resize(static_cast<std::size_t>(stripes));
    tbb::parallel_for(0, stripes, [&](int s) {
        const int sy0 = ry0 + s * kStripeRows, sy1 = std::min(ry1, sy0 + kStripeRows - 1);
        const std::size_t first = static_cast<std::size_t>(sy0 - ry0) * static_cast<std::size_t>(w);
        const std::size_t count = static_cast<std::size_t>(sy1 - sy0 + 1) * static_cast<std::size_t>(w);
        std::fill_n(out.triangle.begin() + static_cast<std::ptrdiff_t>(first), count, SoftwareVisibility::kNone);
        std::fill_n(out.depth.begin() + static_cast<std::ptrdiff_t>(first), count, 1.0f);
        std::fill_n(out.samples.begin() + static_cast<std::ptrdiff_t>(first), count, std::uint8_t{0});
        // Pixel (px, py) of the targets at [py * w + px] of these (the rectangle's origin off).
        const std::ptrdiff_t origin = -static_cast<std::ptrdiff_t>(ry0) * w - rx0;
        std::uint32_t* ids = out.triangle.data();
        float* depth = out.depth.data();
        for (std::uint32_t b = work.binEnd[static_cast<std::size_t>(s)];
             b < work.binEnd[static_cast<std::size_t>(s) + 1]; ++b) {
            const std::uint32_t t = work.binned[b];
            const CoverageTriangle& tri = work.triangles[t];
            // The depth plane through the three vertices' window positions.
            const std::uint32_t* v = in.indices + 3 * static_cast<std::size_t>(t);
            const double x0 = work.windowX[v[0]], y0 = work.windowY[v[0]], z0 = work.windowZ[v[0]];
            const double ax = work.windowX[v[1]] - x0, ay = work.windowY[v[1]] - y0, az = work.windowZ[v[1]] - z0;
            const double bx = work.windowX[v[2]] - x0, by = work.windowY[v[2]] - y0, bz = work.windowZ[v[2]] - z0;
            const double area = ax * by - bx * ay;
            const double dzdx = area != 0.0 ? (az * by - bz * ay) / area : 0.0;
            const double dzdy = area != 0.0 ? (ax * bz - bx * az) / area : 0.0;
            // z at the centre of (px, py): zRow(py) + dzdx px, the row's part once per row.
            int lastRow = -1;
            double zRow = 0;
            const auto onCentre = [&](int px, int py) {
                if (py != lastRow) {
                    lastRow = py;
                    zRow = z0 + dzdx * (0.5 - x0) + dzdy * (py + 0.5 - y0);
                }
                const std::ptrdiff_t i = static_cast<std::ptrdiff_t>(py) * w + px + origin;
                const auto z = static_cast<float>(zRow + dzdx * px);
                if (z < depth[i]) {
                    depth[i] = z, ids[i] = t;
                }
            };
            coverTriangle<true>(tri, std::max(tri.y0, sy0), std::min(tri.y1, sy1), out.samples.data() + origin, w,
                                onCentre);
        }
        std::vector<std::int32_t>& rim = work.stripeRim[static_cast<std::size_t>(s)];
        rim.clear();
        for (std::size_t i = first; i < first + count; ++i) {
            if ((out.samples[i] & 15) != 0 && out.triangle[i] == SoftwareVisibility::kNone) {
                const auto x = static_cast<std::int32_t>(i % static_cast<std::size_t>(w));
                const auto y = static_cast<std::int32_t>(i / static_cast<std::size_t>(w));
                rim.insert(rim.end(), {rx0 + x, ry0 + y});
            }
        }
    });
    for (int s = 0; s < stripes; ++s) {
        const std::vector<std::int32_t>& r = work.stripeRim[static_cast<std::size_t>(s)];
        work.rim.insert(work.rim.end(), r.begin(), r.end());
    }
    return true;
}

bool SoftwareCoveragePass::applies(const std::string& renderer, int samples) {
    if (samples != 4 || renderer.find("llvmpipe") == std::string::npos) {
        return false;
    }
    const char* choice = std::getenv("PRIMSHADE_GL_COVERAGE");
    return choice == nullptr || std::string(choice) != "multisample";
}

void SoftwareCoveragePass::setMesh(const std::vector<float>& positions, const std::vector<std::uint32_t>& indices) {
    positions_ = positions;
    indices_ = indices;
}

bool SoftwareCoveragePass::draw(SoftwareCoverageInput in, const PixelRect& rect, int targetWidth, int targetHeight) {
    in.positions = positions_.data();
    in.vertexCount = positions_.size() / 3;
    in.indices = indices_.data();
    in.indexCount = indices_.size();
    counts_.resize(static_cast<std::size_t>(targetWidth) * static_cast<std::size_t>(targetHeight));
    if (!softwareCoverage(in, rect, targetWidth, counts_, work_)) {
        return false;
    }
    if (texture_ == 0 || width_ != targetWidth || height_ != targetHeight) {
        deleteTexture(texture_);
        glCreateTextures(GL_TEXTURE_2D, 1, &texture_);
        glTextureStorage2D(texture_, 1, GL_R8UI, targetWidth, targetHeight);
        glTextureParameteri(texture_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTextureParameteri(texture_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        width_ = targetWidth, height_ = targetHeight;
    }
    if (rect[2] > 0 && rect[3] > 0) {  // the passes read the counts inside rect only
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        glPixelStorei(GL_UNPACK_ROW_LENGTH, targetWidth);
        glTextureSubImage2D(texture_, 0, rect[0], rect[1], rect[2], rect[3], GL_RED_INTEGER, GL_UNSIGNED_BYTE,
                            counts_.data() + static_cast<std::size_t>(rect[1]) * static_cast<std::size_t>(targetWidth) +
                                static_cast<std::size_t>(rect[0]));
        glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    }
    // The rim pixels as points for the rim pass (rim_points.vert.glsl).
    if (rimVao_ == 0) {
        glCreateVertexArrays(1, &rimVao_);
        glCreateBuffers(1, &rimBuffer_);
        glVertexArrayVertexBuffer(rimVao_, 0, rimBuffer_, 0, 2 * sizeof(std::int32_t));
        glVertexArrayAttribIFormat(rimVao_, 0, 2, GL_INT, 0);
        glVertexArrayAttribBinding(rimVao_, 0, 0);
        glEnableVertexArrayAttrib(rimVao_, 0);
    }
    rimPoints_ = static_cast<GLsizei>(work_.rim.size() / 2);
    const std::size_t bytes = std::max<std::size_t>(work_.rim.size() * sizeof(std::int32_t), 8);
    if (bytes > rimCapacity_) {
        glNamedBufferData(rimBuffer_, static_cast<GLsizeiptr>(bytes), nullptr, GL_STREAM_DRAW);
        rimCapacity_ = bytes;
    }
    if (rimPoints_ > 0) {
        glNamedBufferSubData(rimBuffer_, 0, static_cast<GLsizeiptr>(work_.rim.size() * sizeof(std::int32_t)),
                             work_.rim.data());
    }
    return true;
}

void SoftwareCoveragePass::release() {
    deleteTexture(texture_);
    width_ = height_ = 0;
    if (rimVao_ != 0) {
        glDeleteVertexArrays(1, &rimVao_);
        rimVao_ = 0;
    }
    deleteBuffer(rimBuffer_);
    rimCapacity_ = 0;
    rimPoints_ = 0;
}

CoverageSource drawCoverage(CoverageDraw draw, CoveragePass& multisampled, SoftwareCoveragePass& counts,
                            ProgramCache& programs, const std::string& renderer, int samples, const PixelRect& rect,
                            int targetWidth, int targetHeight) {
    if (SoftwareCoveragePass::applies(renderer, samples)) {
        SoftwareCoverageInput in;
        in.objectToView = draw.objectToView, in.projection = draw.projection;
        in.frameWidth = draw.frameWidth, in.frameHeight = draw.frameHeight, in.bottom = draw.bottom;
        if (counts.draw(in, rect, targetWidth, targetHeight)) {
            ensureCoveragePrograms(programs, CoverageSource::Counts);
            return CoverageSource::Counts;
        }
    }
    ensureCoveragePrograms(programs, CoverageSource::Multisampled);
    multisampled.ensure(renderer, samples, targetWidth, targetHeight);
    draw.program = programs.coverage;
    multisampled.draw(draw, rect);
    return CoverageSource::Multisampled;
}

}  // namespace primshade::gl::detail
