// primshade::cpu: G-buffer preparation, the threaded SIMD engine, the scalar reference
// path and the file encodings.
#include "primshade/cpu/shade.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "primshade/core/assert.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/shading.hpp"
#include "src/cpu/kernel.hpp"

namespace primshade::cpu {

namespace {

constexpr std::size_t kGrain = 8192;  // pixels per task: a fixed partition

// Runs body(begin, end) over [0, count) on `threads` threads (0: all).
template <class Body>
void parallelPixels(std::size_t count, int threads, const Body& body, std::size_t grain = kGrain) {
    const auto run = [&] {
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, count, grain),
            [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); }, tbb::simple_partitioner());
    };
    if (threads == 1) {
        body(std::size_t{0}, count);
    } else if (threads > 1) {
        tbb::task_arena arena(threads);
        arena.execute(run);
    } else {
        run();
    }
}

// Sizes an image to w x h x c, keeping its buffer (and its contents) when it holds as many
// values: a frame loop's later frames allocate and clear nothing.
void fit(image::ImageF& image, int w, int h, int c) {
    image.width = w, image.height = h, image.channels = c;
    image.data.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * static_cast<std::size_t>(c));
}

void fitOutputs(ShadedImage& out, const image::GBuffer& g, const FrameUniforms& frame, const ShadeOptions& options) {
    fit(out.color, g.width, g.height, 4);
    const std::size_t aovs = options.aovs ? frame.layers.size() : 0;
    out.u.resize(aovs);
    out.intensity.resize(aovs);
    for (std::size_t i = 0; i < aovs; ++i) {
        fit(out.u[i], g.width, g.height, 1);
        fit(out.intensity[i], g.width, g.height, 1);
    }
}

ShadedImage allocate(const image::GBuffer& g, const FrameUniforms& frame, const ShadeOptions& options) {
    ShadedImage out;
    fitOutputs(out, g, frame, options);
    return out;
}

}  // namespace

namespace detail {

std::vector<Band> quadBands(std::size_t height) {
    std::vector<Band> bands;
    std::size_t row = 0;
    if (height % 2 == 1) {
        bands.push_back({0, 1});
        row = 1;
    }
    for (; row + 1 < height; row += 2) {
        bands.push_back({row, 2});
    }
    return bands;
}

void quadFootprints(const float* f, const float* cov, std::size_t rows, std::size_t width, float* w) {
    const std::size_t bottom = (rows - 1) * width;  // window-space lower row of the quad
    for (std::size_t x0 = 0; x0 < width; x0 += 2) {
        const std::size_t base = bottom + x0;
        float dx = 0, dy = 0;
        if (cov[base] > 0.0f) {
            if (x0 + 1 < width && cov[base + 1] > 0.0f) {
                dx = f[base + 1] - f[base];
            }
            if (rows == 2 && cov[x0] > 0.0f) {
                dy = f[x0] - f[base];  // the band's first memory row is the row above
            }
        }
        const float footprint = std::abs(dx) + std::abs(dy);
        for (std::size_t r = 0; r < rows; ++r) {
            w[r * width + x0] = footprint;
            if (x0 + 1 < width) {
                w[r * width + x0 + 1] = footprint;
            }
        }
    }
}

}  // namespace detail

namespace {

// The precondition of every function taking a G-buffer (shade.hpp): the normal planes hold
// width x height values, each optional plane none or as many. Unused where NDEBUG compiles
// PRIMSHADE_EXPECTS out.
[[maybe_unused]] bool planesFit(const image::GBuffer& g) {
    const auto fits = [&](const std::vector<float>& plane, bool required) {
        return plane.size() == g.pixelCount() || (!required && plane.empty());
    };
    return g.width >= 0 && g.height >= 0 && fits(g.nx, true) && fits(g.ny, true) && fits(g.nz, true) &&
           fits(g.px, false) && fits(g.py, false) && fits(g.pz, false) && fits(g.tx, false) && fits(g.ty, false) &&
           fits(g.tz, false) && fits(g.k, false) && fits(g.a, false) && fits(g.cr, false) && fits(g.cg, false) &&
           fits(g.cb, false) && fits(g.m, false) && g.cr.size() == g.cg.size() && g.cr.size() == g.cb.size() &&
           std::all_of(g.shadows.begin(), g.shadows.end(), [&](const auto& s) { return fits(s.second, true); });
}

// FrameUniforms::needsAlbedo is set wherever the albedo is read (resolveFrame sets it so).
[[maybe_unused]] bool albedoFlagged(const FrameUniforms& frame) {
    bool reads = frame.baseFromAlbedo != 0;
    for (const LayerUniforms& L : frame.layers) {
        reads = reads || L.tint != 0.0f;
    }
    for (const CurveUniform& c : frame.curves) {
        reads = reads || static_cast<CurveTarget>(c.target) == CurveTarget::Tint;
    }
    return frame.needsAlbedo || !reads;
}

}  // namespace

void checkShadeable(const image::GBuffer& g, const FrameUniforms& frame) {
    PRIMSHADE_EXPECTS(planesFit(g),
                      "a G-buffer's normal planes hold width x height values and each optional "
                      "plane is empty or holds as many");
    PRIMSHADE_EXPECTS(albedoFlagged(frame), "FrameUniforms::needsAlbedo is set where the albedo is read");
    if (g.isPerspective() && !g.hasPosition()) {
        throw Error("the G-buffer says it is perspective but has no position (P) channels");
    }
    if (frame.needsDepth && !g.hasPosition()) {
        throw Error("the style's \"depth\" driver needs view positions: the G-buffer has no P channels");
    }
}

FrameContext frameContextFor(const image::GBuffer& g, double time) {
    FrameContext ctx;
    ctx.time = time;
    if (g.worldToCamera) {
        ctx.worldToCamera = *g.worldToCamera;
    }
    if (g.objectToWorld) {
        ctx.objectToWorld = *g.objectToWorld;
    }
    ctx.orthographic = !g.isPerspective();
    // SPEC §6: the header's primshade:depthRange, else the covered pixels' view depths.
    if (g.depthRange) {
        ctx.depthRange = *g.depthRange;
    } else if (g.hasPosition()) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (std::size_t i = 0; i < g.pixelCount(); ++i) {
            if (image::isCovered(g, i)) {
                lo = std::min(lo, -static_cast<double>(g.pz[i]));
                hi = std::max(hi, -static_cast<double>(g.pz[i]));
            }
        }
        if (lo <= hi) {
            ctx.depthRange = std::array<double, 2>{lo, hi};
        }
    }
    // Anchors without a normal: the covered pixel whose P is closest to the point, within
    // 1% of the point's view depth (docs/STYLE_FORMAT.md, Anchors).
    if (g.hasPosition()) {
        ctx.anchorSurface = [&g](const Vec3d& /*objectPoint*/, const Vec3d& p) -> std::optional<AnchorSample> {
            double best = std::numeric_limits<double>::infinity();
            std::size_t at = 0;
            for (std::size_t i = 0; i < g.pixelCount(); ++i) {
                if (!image::isCovered(g, i)) {
                    continue;
                }
                const double dx = g.px[i] - p[0], dy = g.py[i] - p[1], dz = g.pz[i] - p[2];
                const double d2 = dx * dx + dy * dy + dz * dz;
                if (d2 < best) {
                    best = d2;
                    at = i;
                }
            }
            if (!(std::sqrt(best) <= 0.01 * std::abs(p[2]))) {
                return std::nullopt;
            }
            AnchorSample s;
            s.normal = {g.nx[at], g.ny[at], g.nz[at]};
            if (g.hasTangent()) {
                s.tangent = {g.tx[at], g.ty[at], g.tz[at]};
            }
            return s;
        };
    }
    return ctx;
}

std::vector<float> screenCurvature(const image::GBuffer& g) {
    const int W = g.width;
    const int H = g.height;
    const std::size_t count = g.pixelCount();
    // Slopes n_x/n_z, n_y/n_z of unit normals, and which pixels may take part.
    std::vector<float> sx(count), sy(count);
    std::vector<unsigned char> valid(count);
    for (std::size_t i = 0; i < count; ++i) {
        const shading::Vec3f N{g.nx[i], g.ny[i], g.nz[i]};
        const float A = image::coverageAt(g, i);
        valid[i] = shading::isShaded(N, A) ? 1 : 0;
        if (valid[i] != 0) {
            const shading::Vec3f n = shading::normalize(N);
            // |n_z| is kept >= 0.01 so that grazing normals give large but finite slopes.
            const float nz = std::copysign(std::max(std::abs(n.z), 0.01f), n.z);
            sx[i] = n.x / nz;
            sy[i] = n.y / nz;
        }
    }
    const auto depth = [&](std::size_t i) { return g.hasPosition() ? -g.pz[i] : 1.0f; };
    constexpr std::size_t kNone = static_cast<std::size_t>(-1);  // no neighbour (image border)
    const auto usable = [&](std::size_t c, std::size_t nb) {
        if (nb == kNone || valid[nb] == 0) {
            return false;
        }
        const float zc = depth(c);
        return std::abs(depth(nb) - zc) <= 0.01f * std::abs(zc);
    };
    // d/dstep of f at c with neighbours lo (step -1) and hi (step +1).
    const auto derivative = [&](const std::vector<float>& f, std::size_t c, std::size_t lo, std::size_t hi) {
        const bool l = usable(c, lo);
        const bool h = usable(c, hi);
        if (l && h) {
            return 0.5f * (f[hi] - f[lo]);
        }
        if (h) {
            return f[hi] - f[c];
        }
        if (l) {
            return f[c] - f[lo];
        }
        return 0.0f;
    };
    std::vector<float> kappa(count, 0.0f);
    const float halfH = 0.5f * static_cast<float>(H);
    parallelPixels(static_cast<std::size_t>(H), 0, [&](std::size_t y0, std::size_t y1) {
        for (std::size_t y = y0; y < y1; ++y) {
            for (std::size_t x = 0; x < static_cast<std::size_t>(W); ++x) {
                const std::size_t c = y * static_cast<std::size_t>(W) + x;
                if (valid[c] == 0) {
                    continue;
                }
                const std::size_t w = static_cast<std::size_t>(W);
                const std::size_t left = x > 0 ? c - 1 : kNone;
                const std::size_t right = x + 1 < w ? c + 1 : kNone;
                // Row 0 is the top: +y (up) is the row above.
                const std::size_t up = y > 0 ? c - w : kNone;
                const std::size_t down = y + 1 < static_cast<std::size_t>(H) ? c + w : kNone;
                const float dx = derivative(sx, c, left, right);
                const float dy = derivative(sy, c, down, up);
                kappa[c] = 0.5f * (dx + dy) * halfH;
            }
        }
    });
    return kappa;
}

std::vector<float> curvatureFor(const image::GBuffer& g, CurvatureSource source) {
    if (source == CurvatureSource::Screen) {
        return screenCurvature(g);
    }
    return g.hasCurvature() ? g.k : std::vector<float>(g.pixelCount(), 0.0f);
}

ShadedImage shade(const image::GBuffer& g, const FrameUniforms& frame, const ShadeOptions& options) {
    ShadedImage out;
    shade(g, frame, options, out);
    return out;
}

namespace {

// SPEC §3b: the G-buffer's shadow plane of each shadow slot of `frame` (null: none, s = 0).
std::vector<const float*> shadowPlanes(const image::GBuffer& g, const FrameUniforms& frame) {
    std::vector<const float*> planes;
    for (const std::size_t l : frame.shadowLayers()) {
        const std::vector<float>* plane = g.shadow(frame.layers[l].sourceIndex);
        planes.push_back(plane != nullptr ? plane->data() : nullptr);
    }
    return planes;
}

// The kernel's input planes for `frame`; `screenKappa` holds the SPEC §5 screen estimate,
// computed here the first time a frame asks for it; `shadows` the shadow planes by slot.
detail::KernelPlanes kernelPlanes(const image::GBuffer& g, const FrameUniforms& frame, std::vector<float>& screenKappa,
                                  std::vector<const float*>& shadows) {
    detail::KernelPlanes in;
    shadows = shadowPlanes(g, frame);
    in.shadow = shadows.empty() ? nullptr : shadows.data();
    in.nx = g.nx.data();
    in.ny = g.ny.data();
    in.nz = g.nz.data();
    if (g.isPerspective()) {
        in.px = g.px.data();
        in.py = g.py.data();
        in.pz = g.pz.data();
    }
    if (g.hasTangent()) {
        in.tx = g.tx.data();
        in.ty = g.ty.data();
        in.tz = g.tz.data();
    }
    in.kappa = g.hasCurvature() ? g.k.data() : nullptr;
    if (static_cast<CurvatureSource>(frame.curvatureSource) == CurvatureSource::Screen) {
        if (screenKappa.empty()) {
            screenKappa = screenCurvature(g);
        }
        in.kappa = screenKappa.data();
    }
    in.depthZ = g.hasPosition() ? g.pz.data() : nullptr;
    in.coverage = g.hasCoverage() ? g.a.data() : nullptr;
    if (g.hasAlbedo()) {
        in.cr = g.cr.data();
        in.cg = g.cg.data();
        in.cb = g.cb.data();
    }
    return in;
}

// Runs the kernel for `frame` over the whole image, or (rows not null) over the rows
// listed (ascending) with, when smoothing, the quad bands holding them.
void runKernel(const image::GBuffer& g, const detail::KernelPlanes& in, const FrameUniforms& frame,
               const detail::KernelOutputs& o, const ShadeOptions& options, const std::vector<std::size_t>* rows) {
    const auto W = static_cast<std::size_t>(g.width);
    if (options.smooth) {
        std::vector<detail::Band> bands = detail::quadBands(static_cast<std::size_t>(g.height));
        if (rows != nullptr) {
            std::vector<detail::Band> used;
            std::size_t r = 0;
            for (const detail::Band& b : bands) {
                while (r < rows->size() && (*rows)[r] < b.firstRow) {
                    ++r;
                }
                if (r < rows->size() && (*rows)[r] < b.firstRow + b.rows) {
                    used.push_back(b);
                }
            }
            bands = std::move(used);
        }
        parallelPixels(
            bands.size(), options.threads,
            [&](std::size_t b, std::size_t e) { detail::shadeBands(in, frame, o, bands.data() + b, e - b, W); }, 4);
    } else if (rows != nullptr) {
        parallelPixels(
            rows->size(), options.threads,
            [&](std::size_t b, std::size_t e) {
                for (std::size_t i = b; i < e; ++i) {
                    detail::shadeSpan(in, frame, o, (*rows)[i] * W, ((*rows)[i] + 1) * W);
                }
            },
            std::max<std::size_t>(1, kGrain / std::max<std::size_t>(W, 1)));
    } else {
        parallelPixels(g.pixelCount(), options.threads,
                       [&](std::size_t b, std::size_t e) { detail::shadeSpan(in, frame, o, b, e); });
    }
}

// SPEC §4c: each covered pixel's style index in `set` (0 where not covered), and the rows
// holding pixels of each style k > 0.
std::vector<std::vector<std::size_t>> rowsOfStyles(const image::GBuffer& g, const FrameSet& set,
                                                   std::vector<std::uint16_t>& styleOf) {
    const std::size_t n = g.pixelCount();
    const auto W = static_cast<std::size_t>(g.width);
    styleOf.assign(n, 0);
    std::vector<std::vector<std::size_t>> rows(set.styles.size());
    for (std::size_t y = 0; y < static_cast<std::size_t>(g.height); ++y) {
        for (std::size_t x = 0; x < W; ++x) {
            const std::size_t i = y * W + x;
            if (!isCovered(g, i)) {
                continue;
            }
            const std::size_t k = set.styleFor(materialAt(g, i));
            styleOf[i] = static_cast<std::uint16_t>(k);
            if (k > 0 && (rows[k].empty() || rows[k].back() != y)) {
                rows[k].push_back(y);
            }
        }
    }
    return rows;
}

// Copies the RGBA of the pixels of style k in rows `rows` from `from` into `to`.
void keepStyle(const std::vector<std::uint16_t>& styleOf, std::size_t k, const std::vector<std::size_t>& rows,
               std::size_t width, const image::ImageF& from, image::ImageF& to) {
    for (const std::size_t y : rows) {
        for (std::size_t i = y * width; i < (y + 1) * width; ++i) {
            if (styleOf[i] == k) {
                std::copy_n(from.data.data() + 4 * i, 4, to.data.data() + 4 * i);
            }
        }
    }
}

}  // namespace

void shade(const image::GBuffer& g, const FrameUniforms& frame, const ShadeOptions& options, ShadedImage& out) {
    checkShadeable(g, frame);
    fitOutputs(out, g, frame, options);
    std::vector<float> screenKappa;
    std::vector<const float*> shadows;
    const detail::KernelPlanes in = kernelPlanes(g, frame, screenKappa, shadows);
    std::vector<float*> u, I;
    for (std::size_t i = 0; i < out.u.size(); ++i) {
        u.push_back(out.u[i].data.data());
        I.push_back(out.intensity[i].data.data());
    }
    detail::KernelOutputs o;
    o.rgba = out.color.data.data();
    o.u = options.aovs ? u.data() : nullptr;
    o.intensity = options.aovs ? I.data() : nullptr;
    runKernel(g, in, frame, o, options, nullptr);
}

ShadedImage shade(const image::GBuffer& g, const FrameSet& set, const ShadeOptions& options) {
    ShadedImage out;
    shade(g, set, options, out);
    return out;
}

void shade(const image::GBuffer& g, const FrameSet& set, const ShadeOptions& options, ShadedImage& out) {
    PRIMSHADE_EXPECTS(!set.styles.empty(), "a FrameSet holds the top-level style");
    shade(g, set.styles[0], options, out);  // every pixel: the background, the AOVs
    if (set.single()) {
        return;
    }
    std::vector<std::uint16_t> styleOf;
    const std::vector<std::vector<std::size_t>> rows = rowsOfStyles(g, set, styleOf);
    std::vector<float> screenKappa;
    image::ImageF scratch;
    for (std::size_t k = 1; k < set.styles.size(); ++k) {
        if (rows[k].empty()) {
            continue;
        }
        const FrameUniforms& frame = set.styles[k];
        checkShadeable(g, frame);
        fit(scratch, g.width, g.height, 4);
        std::vector<const float*> shadows;
        const detail::KernelPlanes in = kernelPlanes(g, frame, screenKappa, shadows);
        detail::KernelOutputs o;
        o.rgba = scratch.data.data();
        runKernel(g, in, frame, o, options, &rows[k]);
        keepStyle(styleOf, k, rows[k], static_cast<std::size_t>(g.width), scratch, out.color);
    }
}

namespace {

// A layer as pass 1 sees it: its uniforms without the offsets into the frame's arrays, and
// the stops, curves (key offsets made relative) and keys it refers to.
struct LayerKey {
    LayerUniforms layer{};
    std::vector<RampStopUniform> stops;
    std::vector<CurveUniform> curves;
    std::vector<CurveKeyUniform> keys;
    bool operator==(const LayerKey&) const = default;
};

LayerKey layerKey(const FrameUniforms& frame, const LayerUniforms& L) {
    LayerKey k;
    k.layer = L;
    k.layer.stopOffset = 0;
    k.layer.curveOffset = 0;
    const auto stops = frame.stops.begin() + L.stopOffset;
    k.stops.assign(stops, stops + L.stopCount);
    for (std::int32_t c = 0; c < L.curveCount; ++c) {
        CurveUniform curve = frame.curves[static_cast<std::size_t>(L.curveOffset) + static_cast<std::size_t>(c)];
        const auto keys = frame.keys.begin() + curve.keyOffset;
        curve.keyOffset = static_cast<std::int32_t>(k.keys.size());
        k.keys.insert(k.keys.end(), keys, keys + curve.keyCount);
        k.curves.push_back(curve);
    }
    return k;
}

// The frame without its layers (what every layer's pass 1 shares).
FrameUniforms frameKey(const FrameUniforms& frame) {
    FrameUniforms k = frame;
    k.layers.clear();
    k.stops.clear();
    k.curves.clear();
    k.keys.clear();
    return k;
}

}  // namespace

struct ShadeCache::Impl {
    detail::AngleCache planes;
    std::optional<FrameUniforms> frame;  // frameKey of the cached values
    std::vector<LayerKey> layers;
    std::vector<const float*> gbufferPlanes;  // the G-buffer's planes and size they were computed on
    int width = 0, height = 0;
    std::size_t computed = 0;
};

ShadeCache::ShadeCache() : impl_(std::make_unique<Impl>()) {}
ShadeCache::~ShadeCache() = default;
ShadeCache::ShadeCache(ShadeCache&&) noexcept = default;
ShadeCache& ShadeCache::operator=(ShadeCache&&) noexcept = default;

void ShadeCache::clear() {
    impl_->frame.reset();
    impl_->layers.clear();
}

std::size_t ShadeCache::layersComputed() const { return impl_->computed; }

void shade(const image::GBuffer& g, const FrameSet& set, const ShadeOptions& options, ShadedImage& out,
           ShadeCache& cache) {
    PRIMSHADE_EXPECTS(!set.styles.empty(), "a FrameSet holds the top-level style");
    ShadeCache::Impl& c = *cache.impl_;
    if (!options.smooth || options.aovs || !set.single()) {
        cache.clear();
        c.computed = set.styles[0].layers.size();
        shade(g, set, options, out);
        return;
    }
    const FrameUniforms& frame = set.styles[0];
    checkShadeable(g, frame);
    fitOutputs(out, g, frame, options);
    std::vector<float> screenKappa;
    std::vector<const float*> shadows;
    const detail::KernelPlanes in = kernelPlanes(g, frame, screenKappa, shadows);
    std::vector<const float*> planes = {in.nx, in.ny, in.nz,    in.px,       in.py, in.pz, in.tx,
                                        in.ty, in.tz, in.kappa, in.coverage, in.cr, in.cg, in.cb};
    planes.insert(planes.end(), shadows.begin(), shadows.end());
    FrameUniforms key = frameKey(frame);
    const std::size_t layers = frame.layers.size();
    const bool geometry = !c.frame || !(*c.frame == key) || c.gbufferPlanes != planes || c.width != g.width ||
                          c.height != g.height || c.layers.size() != layers ||
                          static_cast<CurvatureSource>(frame.curvatureSource) == CurvatureSource::Screen;
    std::vector<char> recompute(layers, 1);
    std::vector<LayerKey> keys;
    keys.reserve(layers);
    for (std::size_t l = 0; l < layers; ++l) {
        keys.push_back(layerKey(frame, frame.layers[l]));
        recompute[l] = geometry || !(keys[l] == c.layers[l]) ? 1 : 0;
    }
    const std::size_t n = g.pixelCount();
    detail::AngleCache& a = c.planes;
    a.cov.resize(n);
    a.depth.resize(frame.needsDepth ? n + detail::kCachePad : 0);
    a.facing.resize(frame.needsFacing ? n + detail::kCachePad : 0);
    a.u.resize(layers);
    a.p.resize(layers);
    for (std::size_t l = 0; l < layers; ++l) {
        a.u[l].resize(n);
        a.p[l].resize(n);
    }
    // The cache is consistent only once the kernel has run: an exception leaves it cleared.
    cache.clear();
    detail::KernelOutputs o;
    o.rgba = out.color.data.data();
    const std::vector<detail::Band> bands = detail::quadBands(static_cast<std::size_t>(g.height));
    parallelPixels(
        bands.size(), options.threads,
        [&](std::size_t b, std::size_t e) {
            detail::shadeBandsCached(in, frame, o, bands.data() + b, e - b, static_cast<std::size_t>(g.width), a,
                                     recompute, geometry);
        },
        4);
    c.frame = std::move(key);
    c.layers = std::move(keys);
    c.gbufferPlanes = std::move(planes);
    c.width = g.width;
    c.height = g.height;
    c.computed = static_cast<std::size_t>(std::count(recompute.begin(), recompute.end(), 1));
}

ShadedImage shadeReference(const image::GBuffer& g, const FrameSet& set, const ShadeOptions& options) {
    PRIMSHADE_EXPECTS(!set.styles.empty(), "a FrameSet holds the top-level style");
    ShadedImage out = shadeReference(g, set.styles[0], options);
    if (set.single()) {
        return out;
    }
    std::vector<std::uint16_t> styleOf;
    const std::vector<std::vector<std::size_t>> rows = rowsOfStyles(g, set, styleOf);
    ShadeOptions own = options;
    own.aovs = false;
    for (std::size_t k = 1; k < set.styles.size(); ++k) {
        if (!rows[k].empty()) {  // the whole image in this style, its pixels kept
            const ShadedImage shaded = shadeReference(g, set.styles[k], own);
            keepStyle(styleOf, k, rows[k], static_cast<std::size_t>(g.width), shaded.color, out.color);
        }
    }
    return out;
}

ShadedImage shadeReference(const image::GBuffer& g, const FrameUniforms& frame, const ShadeOptions& options) {
    using namespace shading;
    checkShadeable(g, frame);
    ShadedImage out = allocate(g, frame, options);
    const std::vector<float> kappa = curvatureFor(g, static_cast<CurvatureSource>(frame.curvatureSource));
    const bool perspective = g.isPerspective();
    const std::size_t count = g.pixelCount();
    const std::size_t layers = frame.layers.size();
    // Per layer u and p (u = π where not shaded), and coverage (0 where not shaded).
    std::vector<float> u(layers * count), p(layers * count), cov(count);
    const bool driven = frame.hasPixelDrivers();
    // Per-pixel layers are evaluated again below, and the albedo is read there.
    const bool keepSurfaces = driven || frame.needsAlbedo;
    std::vector<Surface> surfaces(keepSurfaces ? count : 0);
    const std::vector<const float*> shadows = shadowPlanes(g, frame);
    parallelPixels(count, options.threads, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            const Vec3f N{g.nx[i], g.ny[i], g.nz[i]};
            const float A = image::coverageAt(g, i);
            const bool shaded = isShaded(N, A);
            cov[i] = shaded ? A : 0.0f;
            Surface s;
            if (shaded) {
                const Vec3f P = perspective ? Vec3f{g.px[i], g.py[i], g.pz[i]} : Vec3f{};
                const Vec3f T = g.hasTangent() ? Vec3f{g.tx[i], g.ty[i], g.tz[i]} : Vec3f{};
                s = makeSurface(N, viewDirection(perspective, P), T, kappa[i] * frame.curvatureScale);
                if (frame.needsDepth) {
                    s.depth = depthDriver(frame, g.pz[i]);
                }
                if (g.hasAlbedo()) {
                    s.albedo = albedoInBlendSpace(frame, Vec3f{g.cr[i], g.cg[i], g.cb[i]});
                }
            }
            if (keepSurfaces) {
                surfaces[i] = s;
            }
            PixelLayer px;
            for (std::size_t l = 0; l < layers; ++l) {
                const LayerUniforms& L = layerAtPixel(frame, frame.layers[l], s, px);
                float ul = shaded ? angleFromCentre(L, s, Vec3f{L.light[0], L.light[1], L.light[2]}) : kPi;
                if (shaded && L.shadowSlot >= 0 && shadows[static_cast<std::size_t>(L.shadowSlot)] != nullptr) {
                    ul = shadowedAngle(L, ul, shadows[static_cast<std::size_t>(L.shadowSlot)][i]);
                }
                u[l * count + i] = ul;
                p[l * count + i] = rampPosition(L, ul);
                if (!out.u.empty()) {
                    out.u[l].data[i] = ul;
                    out.intensity[l].data[i] = shaded ? intensity(L, ul) : 0.0f;
                }
            }
        }
    });
    // SPEC §4b footprints, per quad band.
    std::vector<float> wu(options.smooth ? layers * count : 0), wp(options.smooth ? layers * count : 0);
    if (options.smooth) {
        const auto W = static_cast<std::size_t>(g.width);
        for (const detail::Band& band : detail::quadBands(static_cast<std::size_t>(g.height))) {
            const std::size_t at = band.firstRow * W;
            for (std::size_t l = 0; l < layers; ++l) {
                detail::quadFootprints(u.data() + l * count + at, cov.data() + at, band.rows, W,
                                       wu.data() + l * count + at);
                detail::quadFootprints(p.data() + l * count + at, cov.data() + at, band.rows, W,
                                       wp.data() + l * count + at);
            }
        }
    }
    parallelPixels(count, options.threads, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            Rgba result = overBackground(frame, Rgba{}, 0.0f);
            if (cov[i] > 0.0f) {
                const Surface& s = keepSurfaces ? surfaces[i] : Surface{};
                float C[3];
                compositeStart(frame, s, C);
                PixelLayer px;
                for (std::size_t l = 0; l < layers; ++l) {
                    const LayerUniforms& L = layerAtPixel(frame, frame.layers[l], s, px);
                    const float ul = u[l * count + i], pl = p[l * count + i];
                    const float I = options.smooth ? intensitySmoothed(L, ul, wu[l * count + i]) : intensity(L, ul);
                    const Rgba k = options.smooth ? rampColorSmoothed(px.stops, L, pl, wp[l * count + i])
                                                  : rampColor(px.stops, L, pl);
                    const float a = I * k.a * L.opacity;
                    Rgba K{k.r * L.lightColor[0], k.g * L.lightColor[1], k.b * L.lightColor[2], a};
                    tintColor(L, s, K);
                    const auto mode = static_cast<BlendMode>(L.blend);
                    C[0] = blendChannel(mode, C[0], K.r, a);
                    C[1] = blendChannel(mode, C[1], K.g, a);
                    C[2] = blendChannel(mode, C[2], K.b, a);
                }
                result = overBackground(frame, Rgba{C[0], C[1], C[2], 1.0f}, cov[i]);
            }
            float* px = out.color.data.data() + 4 * i;
            px[0] = result.r;
            px[1] = result.g;
            px[2] = result.b;
            px[3] = result.a;
        }
    });
    return out;
}

namespace {

void convert(const image::ImageF& rgba, int channels, detail::Transfer transfer, bool premultiply, image::ImageF& out) {
    fit(out, rgba.width, rgba.height, channels);
    parallelPixels(rgba.data.size() / 4, 0, [&](std::size_t b, std::size_t e) {
        detail::encodeSpan(rgba.data.data(), out.data.data(), channels, transfer, premultiply, b, e);
    });
}

image::ImageF convert(const image::ImageF& rgba, int channels, detail::Transfer transfer, bool premultiply) {
    image::ImageF out;
    convert(rgba, channels, transfer, premultiply, out);
    return out;
}

}  // namespace

image::ImageF encodeDisplay(const ShadedImage& image, const FrameUniforms& frame) {
    const bool linear = static_cast<BlendSpace>(frame.blendSpace) == BlendSpace::Linear;
    return convert(image.color, frame.transparent != 0 ? 4 : 3,
                   linear ? detail::Transfer::LinearToSrgb : detail::Transfer::None, false);
}

image::ImageF encodeLinear(const ShadedImage& image, const FrameUniforms& frame, int channels) {
    const bool srgb = static_cast<BlendSpace>(frame.blendSpace) == BlendSpace::Srgb;
    return convert(image.color, channels, srgb ? detail::Transfer::SrgbToLinear : detail::Transfer::None,
                   frame.transparent != 0);
}

void encodeDisplay(const image::ImageF& color, const FrameUniforms& frame, image::ImageF& out) {
    const bool linear = static_cast<BlendSpace>(frame.blendSpace) == BlendSpace::Linear;
    convert(color, frame.transparent != 0 ? 4 : 3, linear ? detail::Transfer::LinearToSrgb : detail::Transfer::None,
            false, out);
}

void encodeLinear(const image::ImageF& color, const FrameUniforms& frame, int channels, image::ImageF& out) {
    const bool srgb = static_cast<BlendSpace>(frame.blendSpace) == BlendSpace::Srgb;
    convert(color, channels, srgb ? detail::Transfer::SrgbToLinear : detail::Transfer::None, frame.transparent != 0,
            out);
}

}  // namespace primshade::cpu
