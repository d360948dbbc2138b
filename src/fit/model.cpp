// The fitted model and its refinement (model.hpp).
#include "src/fit/model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

Samples makeSamples(const image::ImageF& display, int resolution) {
    const image::ImageF img = display.width == resolution ? display : resampleSquare(display, resolution);
    Samples s;
    s.resolution = resolution;
    const double h = 2.0 / resolution;
    const double limit = 1.0 - 1.5 * h;
    for (int j = 0; j < resolution; ++j) {
        for (int i = 0; i < resolution; ++i) {
            const double x = -1.0 + (i + 0.5) * h, y = 1.0 - (j + 0.5) * h;
            if (std::sqrt(x * x + y * y) > limit) {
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
        }
    }
    s.count = s.n[0].size();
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
    const float lx = static_cast<float>(L.l[0]), ly = static_cast<float>(L.l[1]), lz = static_cast<float>(L.l[2]);
    for (std::size_t i = 0; i < s.count; ++i) {
        const float cosang = std::clamp(d[0][i] * lx + d[1][i] * ly + d[2][i] * lz, -1.0f, 1.0f);
        const double ang = std::acos(static_cast<double>(cosang));
        const double u = std::clamp(ang - L.tau, 0.0, kPi);
        double w = smooth;
        if (hard) {
            const double sinang = std::max(1e-3, std::sqrt(std::max(0.0, 1.0 - static_cast<double>(cosang) * cosang)));
            const double gx = dx[0][i] * lx + dx[1][i] * ly + dx[2][i] * lz;
            const double gy = dy[0][i] * lx + dy[1][i] * ly + dy[2][i] * lz;
            w += (std::abs(gx) + std::abs(gy)) / sinang;
        }
        double I;
        if (w > 0) {
            const double uc = std::max(0.0, std::min(u, c - w / 2));
            double q = 1.0;
            if (!hard) {
                const double sr = std::sin(uc / 2) / sinHalfC;
                q = sr < 1 ? std::exp(gamma * std::log1p(-sr * sr)) : 0.0;
            }
            I = q * std::clamp((c - u) / w + 0.5, 0.0, 1.0);
        } else {
            const double sr = std::sin(u / 2) / sinHalfC;
            I = sr < 1 ? std::exp(gamma * std::log1p(-sr * sr)) : 0.0;
        }
        a[i] = static_cast<float>(I);
        p[i] = static_cast<float>(std::clamp(u / c, 0.0, 1.0));
    }
}

double solveColors(const Samples& s, Model& m, Workspace& ws, int replace) {
    const int L = static_cast<int>(m.layers.size());
    const int nc = 1 + 2 * L;
    const std::size_t N = s.count;
    ws.cols.resize(N * static_cast<std::size_t>(nc));
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(nc, nc);
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(nc, 3);
    std::vector<double> col(static_cast<std::size_t>(nc));
    for (std::size_t i = 0; i < N; ++i) {
        double T = 1.0;
        for (int k = L - 1; k >= 0; --k) {
            const bool rep = k == replace;
            const float ak = rep ? ws.tmpA[i] : ws.a[static_cast<std::size_t>(k)][i];
            const float pk = rep ? ws.tmpP[i] : ws.p[static_cast<std::size_t>(k)][i];
            const double w = ak * T;
            const std::size_t at = 1 + 2 * static_cast<std::size_t>(k);
            col[at] = w * (1.0 - pk);
            col[at + 1] = w * pk;
            if (!m.layers[static_cast<std::size_t>(k)].add) {
                T *= 1.0 - ak;
            }
        }
        col[0] = T;
        double* dst = ws.cols.data() + i * static_cast<std::size_t>(nc);
        for (int x = 0; x < nc; ++x) {
            const double cx = col[static_cast<std::size_t>(x)];
            dst[x] = cx;
            if (cx == 0.0) {
                continue;
            }
            for (int y = x; y < nc; ++y) {
                A(x, y) += cx * col[static_cast<std::size_t>(y)];
            }
            B(x, 0) += cx * s.rgb[0][i];
            B(x, 1) += cx * s.rgb[1][i];
            B(x, 2) += cx * s.rgb[2][i];
        }
    }
    const double ridge = 1e-6 * static_cast<double>(N) + 1e-9;
    const double couple = 1e-3 * static_cast<double>(N);
    for (int x = 0; x < nc; ++x) {
        for (int y = 0; y < x; ++y) {
            A(x, y) = A(y, x);
        }
        A(x, x) += ridge;
        B(x, 0) += ridge * 0.5;
        B(x, 1) += ridge * 0.5;
        B(x, 2) += ridge * 0.5;
    }
    for (int k = 0; k < L; ++k) {  // the two stops alike unless the image says otherwise
        const int i0 = 1 + 2 * k, i1 = 2 + 2 * k;
        A(i0, i0) += couple;
        A(i1, i1) += couple;
        A(i0, i1) -= couple;
        A(i1, i0) -= couple;
    }
    const Eigen::MatrixXd X = A.ldlt().solve(B);
    std::vector<double> x(static_cast<std::size_t>(nc) * 3);
    for (int v = 0; v < nc; ++v) {
        for (int c = 0; c < 3; ++c) {
            const double val = X(v, c);
            x[static_cast<std::size_t>(v) * 3 + c] = std::isfinite(val) ? std::clamp(val, 0.0, 1.0) : 0.5;
        }
    }
    for (int c = 0; c < 3; ++c) {
        m.base[static_cast<std::size_t>(c)] = x[static_cast<std::size_t>(c)];
    }
    for (int k = 0; k < L; ++k) {
        for (int c = 0; c < 3; ++c) {
            m.layers[static_cast<std::size_t>(k)].k0[static_cast<std::size_t>(c)] =
                x[static_cast<std::size_t>(1 + 2 * k) * 3 + c];
            m.layers[static_cast<std::size_t>(k)].k1[static_cast<std::size_t>(c)] =
                x[static_cast<std::size_t>(2 + 2 * k) * 3 + c];
        }
    }
    ws.residual.resize(3 * N);
    double loss = 0;
    for (std::size_t i = 0; i < N; ++i) {
        const double* ci = ws.cols.data() + i * static_cast<std::size_t>(nc);
        double rgb[3] = {0, 0, 0};
        for (int v = 0; v < nc; ++v) {
            if (ci[v] != 0.0) {
                for (int c = 0; c < 3; ++c) {
                    rgb[c] += ci[v] * x[static_cast<std::size_t>(v) * 3 + c];
                }
            }
        }
        const Oklab lab = labOf(static_cast<float>(rgb[0]), static_cast<float>(rgb[1]), static_cast<float>(rgb[2]));
        const float r0 = 100.0f * lab.L - s.lab[0][i];
        const float r1 = 100.0f * lab.a - s.lab[1][i];
        const float r2 = 100.0f * lab.b - s.lab[2][i];
        ws.residual[3 * i] = r0;
        ws.residual[3 * i + 1] = r1;
        ws.residual[3 * i + 2] = r2;
        loss += static_cast<double>(r0) * r0 + static_cast<double>(r1) * r1 + static_cast<double>(r2) * r2;
    }
    return loss;
}

double evaluate(const Samples& s, Model& m, Workspace& ws, double smooth) {
    ws.a.resize(m.layers.size());
    ws.p.resize(m.layers.size());
    for (std::size_t k = 0; k < m.layers.size(); ++k) {
        layerArrays(s, m.layers[k], smooth, ws.a[k], ws.p[k]);
    }
    return solveColors(s, m, ws);
}

double meanError(const Samples& s, const Workspace& ws) {
    double sum = 0;
    for (std::size_t i = 0; i < s.count; ++i) {
        const float* r = ws.residual.data() + 3 * i;
        sum += std::sqrt(static_cast<double>(r[0]) * r[0] + static_cast<double>(r[1]) * r[1] +
                         static_cast<double>(r[2]) * r[2]);
    }
    return s.count > 0 ? sum / static_cast<double>(s.count) : 0.0;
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
        for (std::size_t i = 0; i < 3 * N; ++i) {
            r0(static_cast<Eigen::Index>(i)) = ws.residual[i];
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
        // Jacobian by forward differences, one layer's arrays recomputed per column.
        for (std::size_t q = 0; q < F.size(); ++q) {
            const int layer = F[q];
            for (int j = 0; j < kParamsPerLayer; ++j) {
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
                layerArrays(s, mm.layers[static_cast<std::size_t>(layer)], o.smooth, ws.tmpA, ws.tmpP);
                std::vector<float> keep = ws.residual;
                solveColors(s, mm, ws, layer);
                const Eigen::Index col = static_cast<Eigen::Index>(q * kParamsPerLayer + static_cast<std::size_t>(j));
                for (std::size_t i = 0; i < 3 * N; ++i) {
                    J(static_cast<Eigen::Index>(i), col) = (ws.residual[i] - keep[i]) / h;
                }
                ws.residual = std::move(keep);
            }
        }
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
