// A G-buffer of SPEC §7 packed into the shading pass's textures (gbuffer_pack.hpp).
#include "gbuffer_pack.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <epoxy/gl.h>
#include <tbb/parallel_for.h>

#include "packing.hpp"
#include "primshade/core/error.hpp"

namespace primshade::gl::detail {

PackedGBuffer packGBuffer(const image::GBuffer& g) {
    const std::size_t n = g.pixelCount();
    const bool perspective = g.isPerspective();
    if (perspective && !g.hasPosition()) {
        throw Error("setGBuffer: a perspective G-buffer needs positions (P)");
    }
    const auto sized = [n](const std::vector<float>& p) { return p.empty() || p.size() == n; };
    if (g.nx.size() != n || g.ny.size() != n || g.nz.size() != n || !sized(g.px) || !sized(g.py) || !sized(g.pz) ||
        !sized(g.tx) || !sized(g.ty) || !sized(g.tz) || !sized(g.k) || !sized(g.a) || !sized(g.cr) ||
        g.cg.size() != g.cr.size() || g.cb.size() != g.cr.size() || !sized(g.m)) {
        throw Error("setGBuffer: the planes do not match the G-buffer size");
    }
    const int W = g.width, H = g.height;
    PackedGBuffer out;
    std::vector<float>&t0 = out.t0, &t1 = out.t1, &tp = out.position, &ta = out.albedo;
    t0.resize(4 * n);
    t1.resize(4 * n);
    tp.assign(4 * n, 0.0f);
    // SPEC §4c: albedo (1 where absent) and material index (0 where absent).
    const bool withAlbedo = g.hasAlbedo() || g.hasMaterial();
    ta.assign(withAlbedo ? 4 * n : 0, 0.0f);
    for (int y = 0; y < H; ++y) {
        const std::size_t glRow = static_cast<std::size_t>(H - 1 - y) * static_cast<std::size_t>(W);
        for (int x = 0; x < W; ++x) {
            const std::size_t i =
                static_cast<std::size_t>(y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x);
            const std::size_t s = 4 * (glRow + static_cast<std::size_t>(x));
            const bool shaded = image::isCovered(g, i);
            Oct on{0, 0}, ov{0, 0}, ot{kNoTangent, kNoTangent};
            if (shaded) {
                const float nl = std::sqrt(g.nx[i] * g.nx[i] + g.ny[i] * g.ny[i] + g.nz[i] * g.nz[i]);
                on = octEncode(g.nx[i] / nl, g.ny[i] / nl, g.nz[i] / nl);
                if (perspective) {
                    const float pl = std::sqrt(g.px[i] * g.px[i] + g.py[i] * g.py[i] + g.pz[i] * g.pz[i]);
                    if (!(pl >= 1e-12f)) {
                        throw Error("setGBuffer: covered pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                                    ") has |P| < 1e-12 in a perspective G-buffer");
                    }
                    ov = octEncode(-g.px[i] / pl, -g.py[i] / pl, -g.pz[i] / pl);
                }
                if (g.hasTangent()) {
                    const float tl = std::sqrt(g.tx[i] * g.tx[i] + g.ty[i] * g.ty[i] + g.tz[i] * g.tz[i]);
                    if (tl > 0.0f) {
                        ot = octEncode(g.tx[i] / tl, g.ty[i] / tl, g.tz[i] / tl);
                    }
                }
            }
            t0[s] = on.x, t0[s + 1] = on.y, t0[s + 2] = ov.x, t0[s + 3] = ov.y;
            t1[s] = ot.x, t1[s + 1] = ot.y;
            t1[s + 2] = shaded ? image::coverageAt(g, i) : 0.0f;
            t1[s + 3] = shaded && g.hasCurvature() ? g.k[i] : 0.0f;
            if (shaded && g.hasPosition()) {
                tp[s] = g.px[i], tp[s + 1] = g.py[i], tp[s + 2] = g.pz[i], tp[s + 3] = 1.0f;
            }
            if (shaded && withAlbedo) {
                ta[s] = g.hasAlbedo() ? g.cr[i] : 1.0f;
                ta[s + 1] = g.hasAlbedo() ? g.cg[i] : 1.0f;
                ta[s + 2] = g.hasAlbedo() ? g.cb[i] : 1.0f;
                ta[s + 3] = g.hasMaterial() ? g.m[i] : 0.0f;
            }
        }
    }
    return out;
}

}  // namespace primshade::gl::detail

namespace primshade::gl::detail {

void unpackGBufferRows(const float* t0, const float* t1, const float* tp, const float* albedo, const PixelRect& window,
                       int glFirst, int rows, StagedColumns columns, image::GBuffer& g, float& zMin, float& zMax) {
    // Unpacked in parallel, one row per task; the depth range reduces per row (min and
    // max are exact, so the result does not depend on the partition).
    std::vector<float> rowMin(static_cast<std::size_t>(rows), std::numeric_limits<float>::infinity());
    std::vector<float> rowMax(static_cast<std::size_t>(rows), -std::numeric_limits<float>::infinity());
    const bool withAlbedo = albedo != nullptr || (t1 == nullptr && !g.cr.empty());
    const int W = window[2];
    tbb::parallel_for(0, rows, [&](int r) {
        const int y = window[1] + window[3] - 1 - (glFirst + r);  // g's row (row 0 at the window's top)
        const std::size_t stagingRow = static_cast<std::size_t>(r) * static_cast<std::size_t>(columns.count);
        float lo = std::numeric_limits<float>::infinity(), hi = -lo;
        for (int x = 0; x < W; ++x) {
            const std::size_t i =
                static_cast<std::size_t>(y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x);
            const int column = window[0] + x - columns.x0;
            const bool staged = t1 != nullptr && column >= 0 && column < columns.count;
            const std::size_t s = staged ? 4 * (stagingRow + static_cast<std::size_t>(column)) : 0;
            const float A = staged ? t1[s + 2] : 0.0f;  // not staged: cleared, uncovered
            if (!(A > 0.0f)) {  // every plane 0 (SPEC §7 read-back), written here, not cleared first
                g.nx[i] = g.ny[i] = g.nz[i] = 0.0f;
                g.px[i] = g.py[i] = g.pz[i] = 0.0f;
                g.tx[i] = g.ty[i] = g.tz[i] = 0.0f;
                g.k[i] = g.a[i] = 0.0f;
                if (withAlbedo) {
                    g.cr[i] = g.cg[i] = g.cb[i] = g.m[i] = 0.0f;
                }
                continue;
            }
            float v[3];
            octDecode(t0[s], t0[s + 1], v);
            g.nx[i] = v[0], g.ny[i] = v[1], g.nz[i] = v[2];
            v[0] = v[1] = v[2] = 0.0f;
            if (t1[s] < 2.0f) {
                octDecode(t1[s], t1[s + 1], v);
            }
            g.tx[i] = v[0], g.ty[i] = v[1], g.tz[i] = v[2];
            g.a[i] = A;
            g.k[i] = t1[s + 3];
            g.px[i] = tp[s], g.py[i] = tp[s + 1], g.pz[i] = tp[s + 2];
            if (withAlbedo) {
                g.cr[i] = albedo[s], g.cg[i] = albedo[s + 1], g.cb[i] = albedo[s + 2], g.m[i] = albedo[s + 3];
            }
            lo = std::min(lo, -tp[s + 2]);
            hi = std::max(hi, -tp[s + 2]);
        }
        rowMin[static_cast<std::size_t>(r)] = lo;
        rowMax[static_cast<std::size_t>(r)] = hi;
    });
    zMin = std::min(zMin, *std::min_element(rowMin.begin(), rowMin.end()));
    zMax = std::max(zMax, *std::max_element(rowMax.begin(), rowMax.end()));
}

void readBackRect(const GLuint* textures, int staged, const PixelRect& rect, const PixelRect& window,
                  std::vector<float>* staging, image::GBuffer& g, float& zMin, float& zMax) {
    const PixelRect r = intersect(rect, window);
    const StagedColumns columns{r[0], r[2]};
    const int chunk = std::max(1, std::min(window[3], (1 << 16) / std::max(columns.count, 1)));
    const int end = window[1] + window[3];
    for (int first = window[1], rows = 0; first < end; first += rows) {
        // A chunk of rows, cut where the rectangle's rows begin or end.
        const bool inRect = first >= r[1] && first < r[1] + r[3];
        const int cut = inRect ? r[1] + r[3] : (first < r[1] ? r[1] : end);
        rows = std::min({chunk, end - first, cut - first});
        for (int t = 0; inRect && t < staged; ++t) {
            staging[t].resize(static_cast<std::size_t>(columns.count) * static_cast<std::size_t>(rows) * 4);
            glPixelStorei(GL_PACK_ALIGNMENT, 4);
            glGetTextureSubImage(textures[t], 0, columns.x0, first, 0, columns.count, rows, 1, GL_RGBA, GL_FLOAT,
                                 static_cast<GLsizei>(staging[t].size() * sizeof(float)), staging[t].data());
        }
        const auto at = [&](int t) { return inRect && t < staged ? staging[t].data() : nullptr; };
        unpackGBufferRows(at(0), at(1), at(2), at(3), window, first, rows, columns, g, zMin, zMax);
    }
}

std::optional<std::array<double, 2>> depthRangeOf(float zMin, float zMax) {
    if (!(zMin <= zMax)) {
        return std::nullopt;
    }
    return std::array<double, 2>{std::max(0.0, static_cast<double>(zMin)), static_cast<double>(zMax)};
}

}  // namespace primshade::gl::detail
