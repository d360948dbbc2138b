// The fitted model and its refinement (model.hpp).
#include "src/fit/model.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include <tbb/parallel_for.h>

#include <Eigen/Dense>

#include "primshade/core/color.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/fit/fit.hpp"
#include "primshade/fit/matcap.hpp"

namespace primshade::fit::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;

// sRGB decoding by table (display values in [0, 1]), for the loss's OKLab.
struct SrgbTable {
    std::array<float, 4097> v{};
    SrgbTable() {
        for (int i = 0; i <= 4096; ++i) {
            v[static_cast<std::size_t>(i)] = srgbToLinear(static_cast<float>(i) / 4096.0f);
        }
    }
    float operator()(float x) const {
        const float t = std::clamp(x, 0.0f, 1.0f) * 4096.0f;
        const int i = std::min(4095, static_cast<int>(t));
        const float f = t - static_cast<float>(i);
        return v[static_cast<std::size_t>(i)] +
               f * (v[static_cast<std::size_t>(i) + 1] - v[static_cast<std::size_t>(i)]);
    }
};
const SrgbTable& srgbTable() {
    static const SrgbTable t;
    return t;
}

inline Oklab labOf(float r, float g, float b) {
    const SrgbTable& t = srgbTable();
    return oklabFromLinear(t(r), t(g), t(b));
}

std::array<double, 3> normalize3(std::array<double, 3> v) {
    const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(len > 1e-12)) {
        return {0, 0, 1};
    }
    return {v[0] / len, v[1] / len, v[2] / len};
}

// Two unit vectors orthogonal to l and to each other.
void tangentBasis(const std::array<double, 3>& l, std::array<double, 3>& e1, std::array<double, 3>& e2) {
    const std::array<double, 3> a =
        std::abs(l[0]) < 0.9 ? std::array<double, 3>{1, 0, 0} : std::array<double, 3>{0, 1, 0};
    e1 = normalize3({l[1] * a[2] - l[2] * a[1], l[2] * a[0] - l[0] * a[2], l[0] * a[1] - l[1] * a[0]});
    e2 = {l[1] * e1[2] - l[2] * e1[1], l[2] * e1[0] - l[0] * e1[2], l[0] * e1[1] - l[1] * e1[0]};
}

// acos to about 1e-7 radians (Abramowitz and Stegun 4.4.46; libm's was a tenth of the
// fit's time): the argument is a float, whose own rounding near ±1 is larger.
inline double acosFast(float x) {
    const float ax = std::abs(x);
    const float poly =
        1.5707963050f +
        ax * (-0.2145988016f +
              ax * (0.0889789874f +
                    ax * (-0.0501743046f +
                          ax * (0.0308918810f + ax * (-0.0170881256f + ax * (0.0066700901f + ax * -0.0012624911f))))));
    const float r = std::sqrt(std::max(0.0f, 1.0f - ax)) * poly;
    return x >= 0 ? r : static_cast<float>(kPi) - r;
}

constexpr int kParamsPerLayer = 4;  // tangent offsets s, t; c; f/c (τ stays 0: c and f shape the plateau)
constexpr double kCMin = 0.02, kCMax = kPi;
constexpr double kPhiMin = 0.03, kPhiMax = 1.0;

}  // namespace

void throwIfCancelled(const std::atomic<bool>* cancel) {
    if (cancel != nullptr && cancel->load(std::memory_order_relaxed)) {
        throw Cancelled();
    }
}

image::ImageF resampleSquare(const image::ImageF& image, int resolution) {
    const int S = image.width;
    const int R = resolution;
    const int C = image.channels;
    image::ImageF out(R, R, C);
    // Weights of input index k for output index o: box overlap going down, tent going up.
    struct Tap {
        int k;
        double w;
    };
    std::vector<std::vector<Tap>> taps(static_cast<std::size_t>(R));
    const double scale = static_cast<double>(S) / R;
    for (int o = 0; o < R; ++o) {
        auto& t = taps[static_cast<std::size_t>(o)];
        if (scale >= 1.0) {
            const double lo = o * scale, hi = (o + 1) * scale;
            for (int k = static_cast<int>(std::floor(lo)); k < static_cast<int>(std::ceil(hi)) && k < S; ++k) {
                const double w = std::min<double>(hi, k + 1) - std::max<double>(lo, k);
                if (w > 1e-9) {
                    t.push_back({k, w});
                }
            }
        } else {
            const double x = (o + 0.5) * scale - 0.5;
            const int k0 = std::clamp(static_cast<int>(std::floor(x)), 0, S - 1);
            const int k1 = std::min(k0 + 1, S - 1);
            const double f = std::clamp(x - k0, 0.0, 1.0);
            t.push_back({k0, 1 - f});
            t.push_back({k1, f});
        }
    }
    for (int j = 0; j < R; ++j) {
        for (int i = 0; i < R; ++i) {
            for (int c = 0; c < C; ++c) {
                double sum = 0, wsum = 0;
                for (const Tap& ty : taps[static_cast<std::size_t>(j)]) {
                    const float* row = image.row(ty.k);
                    for (const Tap& tx : taps[static_cast<std::size_t>(i)]) {
                        const float v = row[static_cast<std::size_t>(tx.k) * C + c];
                        if (std::isfinite(v)) {
                            sum += ty.w * tx.w * v;
                            wsum += ty.w * tx.w;
                        }
                    }
                }
                out.row(j)[static_cast<std::size_t>(i) * C + c] =
                    wsum > 0 ? static_cast<float>(sum / wsum) : std::numeric_limits<float>::quiet_NaN();
            }
        }
    }
    return out;
}

Samples makeSamples(const image::ImageF& display, int resolution, int ringResolution) {
    Samples s;
    s.resolution = resolution;
    const double limitR = 1.0 - 1.5 * 2.0 / resolution;
    // One resolution's pixels whose centre radius is in (inner, outer limit], weight w.
    const auto addPixels = [&](int R, double inner, double weight) {
        const image::ImageF img = display.width == R ? display : resampleSquare(display, R);
        const double h = 2.0 / R;
        const double limit = 1.0 - 1.5 * h;
        for (int j = 0; j < R; ++j) {
            for (int i = 0; i < R; ++i) {
                const double x = -1.0 + (i + 0.5) * h, y = 1.0 - (j + 0.5) * h;
                const double rad = std::sqrt(x * x + y * y);
                if (rad > limit || rad <= inner) {
                    continue;
                }
                const float* px = img.row(j) + static_cast<std::size_t>(i) * img.channels;
                if (!std::isfinite(px[0] + px[1] + px[2])) {
                    continue;
                }
                const double z = std::sqrt(std::max(0.0, 1.0 - x * x - y * y));
                const double zc = std::max(z, 0.05);
                const auto push = [](std::array<std::vector<float>, 3>& v, double a, double b, double c) {
                    v[0].push_back(static_cast<float>(a));
                    v[1].push_back(static_cast<float>(b));
                    v[2].push_back(static_cast<float>(c));
                };
                push(s.n, x, y, z);
                push(s.r, 2 * z * x, 2 * z * y, 2 * z * z - 1);
                push(s.dnx, h, 0, -x / zc * h);
                push(s.dny, 0, h, -y / zc * h);
                push(s.drx, (2 * z - 2 * x * x / zc) * h, -2 * x * y / zc * h, -4 * x * h);
                push(s.dry, -2 * x * y / zc * h, (2 * z - 2 * y * y / zc) * h, -4 * y * h);
                const float r = std::clamp(px[0], 0.0f, 1.0f), g = std::clamp(px[1], 0.0f, 1.0f),
                            b = std::clamp(px[2], 0.0f, 1.0f);
                push(s.rgb, r, g, b);
                const Oklab lab = labOf(r, g, b);
                push(s.lab, 100.0 * lab.L, 100.0 * lab.a, 100.0 * lab.b);
                s.weight.push_back(static_cast<float>(weight));
            }
        }
    };
    addPixels(resolution, -1.0, 1.0);
    const int Q = std::min(display.width, ringResolution);
    if (Q > resolution) {  // the rim the coarse pixels leave out, from a finer resolution
        addPixels(Q, limitR, static_cast<double>(resolution) * resolution / (static_cast<double>(Q) * Q));
    }
    s.count = s.n[0].size();
    s.sqrtWeight.resize(s.count);
    s.totalWeight = 0;
    s.target.resize(static_cast<Eigen::Index>(s.count), 3);
    for (std::size_t i = 0; i < s.count; ++i) {
        s.sqrtWeight[i] = std::sqrt(static_cast<double>(s.weight[i]));
        s.totalWeight += s.weight[i];
        for (int c = 0; c < 3; ++c) {
            s.target(static_cast<Eigen::Index>(i), c) = s.rgb[static_cast<std::size_t>(c)][i] * s.sqrtWeight[i];
        }
    }
    return s;
}

void layerArrays(const Samples& s, const LayerModel& L, double smooth, std::vector<float>& a, std::vector<float>& p) {
    a.resize(s.count);
    p.resize(s.count);
    const auto& d = L.specular ? s.r : s.n;
    const auto& dx = L.specular ? s.drx : s.dnx;
    const auto& dy = L.specular ? s.dry : s.dny;
    const double c = L.c;
    const bool hard = L.hard();
    const double gamma = hard ? 0.0 : intensityExponent(L.phi * c, c);
    const double sinHalfC = std::sin(c / 2);
    // With τ = 0 (what the fit writes), sin²(u/2) / sin²(c/2) = (1 - cos u) / (1 - cos c):
    // no sine per sample.
    const bool tau0 = L.tau == 0.0;
    const double inv1mCosC = 1.0 / std::max(1e-12, 2.0 * sinHalfC * sinHalfC);
    const float lx = static_cast<float>(L.l[0]), ly = static_cast<float>(L.l[1]), lz = static_cast<float>(L.l[2]);
    const auto profile = [&](double sr2) { return sr2 < 1 ? std::exp(gamma * std::log1p(-sr2)) : 0.0; };
    for (std::size_t i = 0; i < s.count; ++i) {
        const float cosang = std::clamp(d[0][i] * lx + d[1][i] * ly + d[2][i] * lz, -1.0f, 1.0f);
        const double ang = acosFast(cosang);
        const double u = std::clamp(ang - L.tau, 0.0, kPi);
        double w = smooth;
        if (hard) {
            const double sinang = std::max(1e-3, std::sqrt(std::max(0.0, 1.0 - static_cast<double>(cosang) * cosang)));
            const double gx = dx[0][i] * lx + dx[1][i] * ly + dx[2][i] * lz;
            const double gy = dy[0][i] * lx + dy[1][i] * ly + dy[2][i] * lz;
            w += (std::abs(gx) + std::abs(gy)) / sinang;
        }
        double I = 0;
        if (w > 0) {
            const double edge = std::clamp((c - u) / w + 0.5, 0.0, 1.0);
            if (edge > 0) {
                double q = 1.0;
                if (!hard) {
                    const double uc = std::max(0.0, std::min(u, c - w / 2));
                    double sr2;
                    if (tau0 && uc == u) {
                        sr2 = (1.0 - static_cast<double>(cosang)) * inv1mCosC;
                    } else {
                        const double sr = std::sin(uc / 2) / sinHalfC;
                        sr2 = sr * sr;
                    }
                    q = profile(sr2);
                }
                I = q * edge;
            }
        } else if (u < c) {
            double sr2;
            if (tau0) {
                sr2 = (1.0 - static_cast<double>(cosang)) * inv1mCosC;
            } else {
                const double sr = std::sin(u / 2) / sinHalfC;
                sr2 = sr * sr;
            }
            I = profile(sr2);
        }
        a[i] = static_cast<float>(I);
        p[i] = static_cast<float>(std::clamp(u / c, 0.0, 1.0));
    }
}

namespace {

// x^(1/3) for x >= 0 to float precision: a bit-level first guess and three Newton steps
// (libm's cbrtf was a fifth of the fit's time).
inline float cbrtFast(float v) {
    // v >= 0 here (linear light through a positive matrix); + 1e-30 keeps 0 off the guess
    // without a branch, which would stop the loop's vectorisation (cbrt(1e-30) is 1e-10).
    const float x = v + 1e-30f;
    const auto bits = std::bit_cast<std::uint32_t>(x);
    float y = std::bit_cast<float>(bits / 3u + 709921077u);
    y = (2.0f * y + x / (y * y)) * (1.0f / 3.0f);
    y = (2.0f * y + x / (y * y)) * (1.0f / 3.0f);
    y = (2.0f * y + x / (y * y)) * (1.0f / 3.0f);
    return y;
}

// OKLab x 100 of linear rgb minus the target's, planar out (N lightness, N a, N b): a loop
// the compiler vectorises (restrict: nothing aliases).
void oklabResidual(const float* __restrict lr, const float* __restrict lg, const float* __restrict lb,
                   const float* __restrict t0, const float* __restrict t1, const float* __restrict t2,
                   float* __restrict out, std::size_t N) {
    float* __restrict o0 = out;
    float* __restrict o1 = out + N;
    float* __restrict o2 = out + 2 * N;
    for (std::size_t i = 0; i < N; ++i) {
        const float r = lr[i], g = lg[i], b = lb[i];
        const float l_ = cbrtFast(0.4122214708f * r + 0.5363325363f * g + 0.0514459929f * b);
        const float m_ = cbrtFast(0.2119034982f * r + 0.6806995451f * g + 0.1073969566f * b);
        const float s_ = cbrtFast(0.0883024619f * r + 0.2817188376f * g + 0.6299787005f * b);
        o0[i] = 100.0f * (0.2104542553f * l_ + 0.7936177850f * m_ - 0.0040720468f * s_) - t0[i];
        o1[i] = 100.0f * (1.9779984951f * l_ - 2.4285922050f * m_ + 0.4505937099f * s_) - t1[i];
        o2[i] = 100.0f * (0.0259040371f * l_ + 0.7827717662f * m_ - 0.8086757660f * s_) - t2[i];
    }
}

}  // namespace

double solveColors(const Samples& s, Model& m, const std::vector<std::vector<float>>& a,
                   const std::vector<std::vector<float>>& p, SolveScratch& out, int replace,
                   const std::vector<float>* ra, const std::vector<float>* rp) {
    const int L = static_cast<int>(m.layers.size());
    // Each layer's first colour column: the base is column 0, then one per ramp stop.
    std::vector<int> first;
    first.reserve(static_cast<std::size_t>(L) + 1);
    int nc = 1;
    for (const LayerModel& layer : m.layers) {
        first.push_back(nc);
        nc += layer.stops;
    }
    first.push_back(nc);
    const std::size_t N = s.count;
    // A sample's row of the design matrix has at most K = 1 + 2L non-zero entries (the base,
    // then each layer's two stops around its ramp position): kept as K (column, value)
    // pairs, in ascending column order, zero values included.
    const std::size_t K = 1 + 2 * static_cast<std::size_t>(L);
    out.index.resize(N * K);
    out.value.resize(N * K);
    std::vector<const float*> as(static_cast<std::size_t>(L)), ps(static_cast<std::size_t>(L));
    std::vector<char> isAdd(static_cast<std::size_t>(L));
    std::vector<int> segments(static_cast<std::size_t>(L));
    for (int k = 0; k < L; ++k) {
        const auto uk = static_cast<std::size_t>(k);
        as[uk] = k == replace ? ra->data() : a[uk].data();
        ps[uk] = k == replace ? rp->data() : p[uk].data();
        isAdd[uk] = m.layers[uk].add ? 1 : 0;
        segments[uk] = m.layers[uk].stops - 1;
    }
    for (std::size_t i = 0; i < N; ++i) {
        int* idx = out.index.data() + i * K;
        double* val = out.value.data() + i * K;
        const double sw = s.sqrtWeight[i];
        double T = sw;
        for (int k = L - 1; k >= 0; --k) {
            const auto uk = static_cast<std::size_t>(k);
            const double ak = as[uk][i];
            const double pk = ps[uk][i];
            const double w = ak * T;
            const std::size_t slot = 1 + 2 * uk;
            if (segments[uk] == 1) {
                idx[slot] = first[uk];
                idx[slot + 1] = first[uk] + 1;
                val[slot] = w * (1.0 - pk);
                val[slot + 1] = w * pk;
            } else {  // hat functions of evenly spaced stops
                const int sg = segments[uk];
                const double seg = std::clamp(pk, 0.0, 1.0) * sg;
                const int j = std::min(static_cast<int>(seg), sg - 1);
                const double t = seg - j;
                idx[slot] = first[uk] + j;
                idx[slot + 1] = first[uk] + j + 1;
                val[slot] = w * (1.0 - t);
                val[slot + 1] = w * t;
            }
            if (isAdd[uk] == 0) {
                T *= 1.0 - ak;
            }
        }
        idx[0] = 0;
        val[0] = T;
    }
    // The normal equations C^T C and C^T target by hand, over each row's non-zero entries
    // (the zeros a dense row holds add nothing: the same sums, in the same order).
    const auto unc = static_cast<std::size_t>(nc);
    std::vector<double> acc(unc * unc + 3 * unc, 0.0);  // lower triangle row by row, then C^T target
    double* lower = acc.data();
    double* rhs = acc.data() + unc * unc;
    const double* t0 = s.target.col(0).data();
    const double* t1 = s.target.col(1).data();
    const double* t2 = s.target.col(2).data();
    // With two stops per layer the K entries are the columns 0 .. K - 1 themselves.
    const bool dense = unc == K;
    for (std::size_t i = 0; i < N; ++i) {
        const int* idx = out.index.data() + i * K;
        const double* val = out.value.data() + i * K;
        for (std::size_t e = 0; e < K; ++e) {
            const double rx = val[e];
            if (rx == 0.0) {
                continue;
            }
            const auto x = static_cast<std::size_t>(idx[e]);
            double* ax = lower + x * unc;
            if (dense) {
                for (std::size_t f = 0; f <= e; ++f) {
                    ax[f] += rx * val[f];
                }
            } else {
                for (std::size_t f = 0; f <= e; ++f) {
                    ax[idx[f]] += rx * val[f];
                }
            }
            rhs[3 * x] += rx * t0[i];
            rhs[3 * x + 1] += rx * t1[i];
            rhs[3 * x + 2] += rx * t2[i];
        }
    }
    Eigen::MatrixXd A(nc, nc);
    Eigen::MatrixXd B(nc, 3);
    for (std::size_t x = 0; x < unc; ++x) {
        for (std::size_t y = 0; y <= x; ++y) {
            A(static_cast<Eigen::Index>(x), static_cast<Eigen::Index>(y)) = lower[x * unc + y];
            A(static_cast<Eigen::Index>(y), static_cast<Eigen::Index>(x)) = lower[x * unc + y];
        }
        for (int c = 0; c < 3; ++c) {
            B(static_cast<Eigen::Index>(x), c) = rhs[3 * x + static_cast<std::size_t>(c)];
        }
    }
    const double ridge = 1e-6 * s.totalWeight + 1e-9;
    const double couple = 1e-3 * s.totalWeight;
    for (int x = 0; x < nc; ++x) {
        A(x, x) += ridge;
        B(x, 0) += ridge * 0.5;
        B(x, 1) += ridge * 0.5;
        B(x, 2) += ridge * 0.5;
    }
    for (int k = 0; k < L; ++k) {  // neighbouring stops alike unless the image says otherwise
        const auto uk = static_cast<std::size_t>(k);
        for (int i0 = first[uk]; i0 + 1 < first[uk + 1]; ++i0) {
            const int i1 = i0 + 1;
            A(i0, i0) += couple;
            A(i1, i1) += couple;
            A(i0, i1) -= couple;
            A(i1, i0) -= couple;
        }
    }
    Eigen::MatrixXd X = A.ldlt().solve(B);
    for (Eigen::Index v = 0; v < nc; ++v) {
        for (int c = 0; c < 3; ++c) {
            const double val = X(v, c);
            X(v, c) = std::isfinite(val) ? std::clamp(val, 0.0, 1.0) : 0.5;
        }
    }
    for (int c = 0; c < 3; ++c) {
        m.base[static_cast<std::size_t>(c)] = X(0, c);
    }
    for (int k = 0; k < L; ++k) {
        const auto uk = static_cast<std::size_t>(k);
        LayerModel& layer = m.layers[uk];
        const int i0 = first[uk];
        for (int c = 0; c < 3; ++c) {
            const auto uc = static_cast<std::size_t>(c);
            layer.k0[uc] = X(i0, c);
            for (int j = 1; j + 1 < layer.stops; ++j) {
                layer.inner[static_cast<std::size_t>(j - 1)][uc] = X(i0 + j, c);
            }
            layer.k1[uc] = X(i0 + layer.stops - 1, c);
        }
    }
    // The prediction C X (per sample, divided by its weight's root), decoded to linear light.
    out.residual.resize(3 * N);
    const SrgbTable& table = srgbTable();
    for (std::size_t c = 0; c < 3; ++c) {
        out.linear[c].resize(N);
    }
    std::vector<double> xs(3 * unc);  // X row by row
    for (std::size_t x = 0; x < unc; ++x) {
        for (int c = 0; c < 3; ++c) {
            xs[3 * x + static_cast<std::size_t>(c)] = X(static_cast<Eigen::Index>(x), c);
        }
    }
    for (std::size_t i = 0; i < N; ++i) {
        const int* idx = out.index.data() + i * K;
        const double* val = out.value.data() + i * K;
        double p0 = 0, p1 = 0, p2 = 0;
        for (std::size_t e = 0; e < K; ++e) {
            const auto x = static_cast<std::size_t>(idx[e]);
            p0 += val[e] * xs[3 * x];
            p1 += val[e] * xs[3 * x + 1];
            p2 += val[e] * xs[3 * x + 2];
        }
        const double inv = 1.0 / s.sqrtWeight[i];
        out.linear[0][i] = table(static_cast<float>(p0 * inv));
        out.linear[1][i] = table(static_cast<float>(p1 * inv));
        out.linear[2][i] = table(static_cast<float>(p2 * inv));
    }
    float* o0 = out.residual.data();
    const float* o1 = o0 + N;
    const float* o2 = o1 + N;
    oklabResidual(out.linear[0].data(), out.linear[1].data(), out.linear[2].data(), s.lab[0].data(), s.lab[1].data(),
                  s.lab[2].data(), o0, N);
    double loss = 0;
    for (std::size_t i = 0; i < N; ++i) {
        loss += s.weight[i] * (static_cast<double>(o0[i]) * o0[i] + static_cast<double>(o1[i]) * o1[i] +
                               static_cast<double>(o2[i]) * o2[i]);
    }
    return loss;
}

double evaluate(const Samples& s, Model& m, Workspace& ws, double smooth) {
    ws.a.resize(m.layers.size());
    ws.p.resize(m.layers.size());
    for (std::size_t k = 0; k < m.layers.size(); ++k) {
        layerArrays(s, m.layers[k], smooth, ws.a[k], ws.p[k]);
    }
    return solveColors(s, m, ws.a, ws.p, ws.solve);
}

double meanError(const Samples& s, const Workspace& ws) {
    double sum = 0;
    const std::vector<float>& res = ws.residual();
    const std::size_t N = s.count;
    for (std::size_t i = 0; i < N; ++i) {
        const double r0 = res[i], r1 = res[N + i], r2 = res[2 * N + i];
        sum += s.weight[i] * std::sqrt(r0 * r0 + r1 * r1 + r2 * r2);
    }
    return s.totalWeight > 0 ? sum / s.totalWeight : 0.0;
}

namespace {

// The free parameters of one layer around its current light (offsets 0).
struct LayerParams {
    std::array<double, 3> l, e1, e2;
};

LayerModel applied(const LayerModel& base, const LayerParams& lp, const double* x) {
    LayerModel L = base;
    L.l = normalize3({lp.l[0] + x[0] * lp.e1[0] + x[1] * lp.e2[0], lp.l[1] + x[0] * lp.e1[1] + x[1] * lp.e2[1],
                      lp.l[2] + x[0] * lp.e1[2] + x[1] * lp.e2[2]});
    L.c = x[2];
    L.phi = x[3];
    return L;
}

void clampParams(double* x) {
    x[2] = std::clamp(x[2], kCMin, kCMax);
    x[3] = std::clamp(x[3], kPhiMin, kPhiMax);
}

}  // namespace

double refine(const Samples& s, Model& m, const RefineOptions& o) {
    Workspace ws;
    const std::vector<int>& F = o.free;
    const int P = static_cast<int>(F.size()) * kParamsPerLayer;
    const std::size_t N = s.count;
    double loss = evaluate(s, m, ws, o.smooth);
    if (P == 0 || N == 0) {
        return loss;
    }
    double lambda = 1e-2;
    const int R = static_cast<int>(3 * N);
    Eigen::MatrixXd J(R, P);
    Eigen::VectorXd r0(R);
    for (int it = 0; it < o.iterations; ++it) {
        throwIfCancelled(o.cancel);
        // Current residual.
        for (std::size_t c = 0; c < 3; ++c) {
            for (std::size_t i = 0; i < N; ++i) {
                r0(static_cast<Eigen::Index>(c * N + i)) = ws.residual()[c * N + i] * s.sqrtWeight[i];
            }
        }
        std::vector<LayerParams> lps(F.size());
        std::vector<double> x0(static_cast<std::size_t>(P));
        for (std::size_t q = 0; q < F.size(); ++q) {
            const LayerModel& L = m.layers[static_cast<std::size_t>(F[q])];
            lps[q].l = L.l;
            tangentBasis(L.l, lps[q].e1, lps[q].e2);
            double* x = x0.data() + q * kParamsPerLayer;
            x[0] = 0;
            x[1] = 0;
            x[2] = L.c;
            x[3] = L.phi;
        }
        // Jacobian by forward differences, one layer's arrays recomputed per column (the
        // columns in parallel, each with its own scratch).
        tbb::parallel_for(0, P, [&](int col) {
            const std::size_t q = static_cast<std::size_t>(col / kParamsPerLayer);
            const int j = col % kParamsPerLayer;
            const int layer = F[q];
            std::vector<double> x(x0.begin() + static_cast<std::ptrdiff_t>(q * kParamsPerLayer),
                                  x0.begin() + static_cast<std::ptrdiff_t>((q + 1) * kParamsPerLayer));
            double h = j == 3 ? 4e-3 : 2e-3;
            if (j >= 2) {
                const double hi = j == 2 ? kCMax : kPhiMax;
                if (x[static_cast<std::size_t>(j)] + h > hi) {
                    h = -h;
                }
            }
            x[static_cast<std::size_t>(j)] += h;
            Model mm = m;
            mm.layers[static_cast<std::size_t>(layer)] =
                applied(m.layers[static_cast<std::size_t>(layer)], lps[q], x.data());
            std::vector<float> ta, tp;
            layerArrays(s, mm.layers[static_cast<std::size_t>(layer)], o.smooth, ta, tp);
            SolveScratch scratch;
            solveColors(s, mm, ws.a, ws.p, scratch, layer, &ta, &tp);
            const std::vector<float>& base = ws.residual();
            double* Jc = J.col(col).data();
            const double inv = 1.0 / h;
            for (std::size_t c = 0; c < 3; ++c) {
                for (std::size_t i = 0; i < N; ++i) {
                    Jc[c * N + i] = (scratch.residual[c * N + i] - base[c * N + i]) * s.sqrtWeight[i] * inv;
                }
            }
        });
        const Eigen::MatrixXd JtJ = J.transpose() * J;
        const Eigen::VectorXd g = J.transpose() * r0;
        bool accepted = false;
        for (int tries = 0; tries < 6 && !accepted; ++tries) {
            Eigen::MatrixXd Aug = JtJ;
            for (int d = 0; d < P; ++d) {
                Aug(d, d) += lambda * (JtJ(d, d) + 1e-6);
            }
            const Eigen::VectorXd delta = Aug.ldlt().solve(-g);
            if (!delta.allFinite()) {
                lambda *= 10;
                continue;
            }
            Model trial = m;
            for (std::size_t q = 0; q < F.size(); ++q) {
                std::vector<double> x(x0.begin() + static_cast<std::ptrdiff_t>(q * kParamsPerLayer),
                                      x0.begin() + static_cast<std::ptrdiff_t>((q + 1) * kParamsPerLayer));
                for (int j = 0; j < kParamsPerLayer; ++j) {
                    x[static_cast<std::size_t>(j)] += delta(static_cast<Eigen::Index>(q * kParamsPerLayer) + j);
                }
                clampParams(x.data());
                trial.layers[static_cast<std::size_t>(F[q])] =
                    applied(m.layers[static_cast<std::size_t>(F[q])], lps[q], x.data());
            }
            Workspace tws;
            const double tl = evaluate(s, trial, tws, o.smooth);
            if (tl < loss) {
                const double gain = (loss - tl) / std::max(loss, 1e-12);
                m = std::move(trial);
                ws = std::move(tws);
                loss = tl;
                lambda = std::max(1e-7, lambda * 0.3);
                accepted = true;
                if (gain < 1e-4) {
                    return loss;
                }
            } else {
                lambda *= 5;
            }
        }
        if (!accepted) {
            break;
        }
    }
    return loss;
}

}  // namespace primshade::fit::detail
