// Initialisations of the greedy fit (candidates.hpp).
#include "src/fit/candidates.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include <Eigen/Dense>

namespace primshade::fit::detail {

namespace {

using V3 = std::array<double, 3>;

constexpr float kInside = 0.4f;  // n_z: the disc inside the silhouette's band

V3 unit(V3 v) {
    const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return len > 1e-12 ? V3{v[0] / len, v[1] / len, v[2] / len} : V3{0, 0, 1};
}

double dotAt(const std::array<std::vector<float>, 3>& X, std::size_t i, const V3& l) {
    return X[0][i] * l[0] + X[1][i] * l[1] + X[2][i] * l[2];
}

double percentile(std::vector<double> v, double q) {
    if (v.empty()) {
        return 0;
    }
    const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
}

LayerModel hardLayer(const V3& l, double c, bool specular) {
    LayerModel L;
    L.l = l;
    L.c = std::clamp(c, 0.05, 3.1);
    L.phi = 1.0;
    L.specular = specular;
    return L;
}

// A cap bounded by a plane X.l = t fitted to a region (inside[i]) in space X:
// the direction by least squares of ±1 on X, the threshold by the best
// agreement.
struct PlaneFit {
    V3 l{0, 0, 1};
    double t = 0;
    double agreement = 0;
};

PlaneFit fitPlane(const std::array<std::vector<float>, 3>& X, const std::vector<char>& inside) {
    const std::size_t N = inside.size();
    Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
    Eigen::Vector4d b = Eigen::Vector4d::Zero();
    for (std::size_t i = 0; i < N; ++i) {
        const Eigen::Vector4d x(X[0][i], X[1][i], X[2][i], 1.0);
        A += x * x.transpose();
        b += x * (inside[i] ? 1.0 : -1.0);
    }
    A.diagonal().array() += 1e-6 * static_cast<double>(N);
    const Eigen::Vector4d w = A.ldlt().solve(b);
    PlaneFit out;
    out.l = unit({w(0), w(1), w(2)});
    // Threshold: the best of the projections' quantiles.
    std::vector<double> proj(N);
    for (std::size_t i = 0; i < N; ++i) {
        proj[i] = dotAt(X, i, out.l);
    }
    std::vector<std::size_t> order(N);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t c) { return proj[a] < proj[c]; });
    // Agreement of "proj > t" for t between sorted projections: count inside
    // above plus outside below.
    std::size_t insideTotal = 0;
    for (char c : inside) {
        insideTotal += c ? 1 : 0;
    }
    std::size_t outsideBelow = 0, insideBelow = 0, best = 0;
    double bestT = -1;
    for (std::size_t k = 0; k <= N; ++k) {
        const std::size_t agree = outsideBelow + (insideTotal - insideBelow);
        if (agree > best) {
            best = agree;
            bestT = k == 0 ? proj[order[0]] - 1e-3
                           : (k == N ? proj[order[N - 1]] + 1e-3 : 0.5 * (proj[order[k - 1]] + proj[order[k]]));
        }
        if (k < N) {
            (inside[order[k]] ? insideBelow : outsideBelow) += 1;
        }
    }
    out.t = std::clamp(bestT, -0.999, 0.999);
    out.agreement = N > 0 ? static_cast<double>(best) / static_cast<double>(N) : 0;
    return out;
}

// A cap around the weighted mean direction of a region in space X, hard and
// soft.
void capsAround(const std::array<std::vector<float>, 3>& X, const std::vector<std::size_t>& region,
                const std::vector<double>& weight, bool specular, bool alsoAdd, std::vector<LayerModel>& out) {
    V3 m{0, 0, 0};
    for (std::size_t k = 0; k < region.size(); ++k) {
        const std::size_t i = region[k];
        for (int c = 0; c < 3; ++c) {
            m[static_cast<std::size_t>(c)] += weight[k] * X[static_cast<std::size_t>(c)][i];
        }
    }
    const V3 l = unit(m);
    std::vector<double> ang;
    ang.reserve(region.size());
    for (std::size_t i : region) {
        ang.push_back(std::acos(std::clamp(dotAt(X, i, l), -1.0, 1.0)));
    }
    const double cHard = std::max(0.06, percentile(ang, 0.9));
    out.push_back(hardLayer(l, cHard, specular));
    LayerModel soft = hardLayer(l, std::min(3.1, 2.0 * std::max(0.05, percentile(ang, 0.6))), specular);
    soft.phi = 0.5;
    out.push_back(soft);
    if (alsoAdd) {
        soft.add = true;
        out.push_back(soft);
    }
}

}  // namespace

std::vector<float> clusterLevels(const Samples& s, int k) {
    const std::size_t N = s.count;
    if (N == 0 || k < 2) {
        return {};
    }
    std::vector<float> L(s.lab[0]);
    std::vector<float> sorted = L;
    std::sort(sorted.begin(), sorted.end());
    std::vector<std::array<double, 3>> centre(static_cast<std::size_t>(k));
    for (int c = 0; c < k; ++c) {
        const std::size_t at = std::min(N - 1, static_cast<std::size_t>((c + 0.5) / k * static_cast<double>(N)));
        centre[static_cast<std::size_t>(c)] = {sorted[at], 0, 0};
    }
    std::vector<int> label(N, 0);
    for (int it = 0; it < 10; ++it) {
        std::vector<std::array<double, 4>> sum(static_cast<std::size_t>(k), {0, 0, 0, 0});
        for (std::size_t i = 0; i < N; ++i) {
            double best = 1e30;
            for (int c = 0; c < k; ++c) {
                const auto& m = centre[static_cast<std::size_t>(c)];
                const double d = (s.lab[0][i] - m[0]) * (s.lab[0][i] - m[0]) +
                                 (s.lab[1][i] - m[1]) * (s.lab[1][i] - m[1]) +
                                 (s.lab[2][i] - m[2]) * (s.lab[2][i] - m[2]);
                if (d < best) {
                    best = d;
                    label[i] = c;
                }
            }
            auto& acc = sum[static_cast<std::size_t>(label[i])];
            acc[0] += s.lab[0][i];
            acc[1] += s.lab[1][i];
            acc[2] += s.lab[2][i];
            acc[3] += 1;
        }
        for (int c = 0; c < k; ++c) {
            const auto& acc = sum[static_cast<std::size_t>(c)];
            if (acc[3] > 0) {
                centre[static_cast<std::size_t>(c)] = {acc[0] / acc[3], acc[1] / acc[3], acc[2] / acc[3]};
            }
        }
    }
    std::vector<double> Ls;
    Ls.reserve(centre.size());
    for (const auto& c : centre) {
        Ls.push_back(c[0]);
    }
    std::sort(Ls.begin(), Ls.end());
    std::vector<float> levels;
    for (std::size_t c = 1; c < Ls.size(); ++c) {
        if (Ls[c] - Ls[c - 1] > 1.0) {
            levels.push_back(static_cast<float>(0.5 * (Ls[c] + Ls[c - 1])));
        }
    }
    return levels;
}

std::vector<LayerModel> candidateLayers(const Samples& s, const std::vector<float>& residual,
                                        const std::vector<float>& levels) {
    std::vector<LayerModel> out;
    const std::size_t N = s.count;
    if (N == 0) {
        return out;
    }
    // Band boundaries.
    std::vector<char> inside(N);
    for (float level : levels) {
        std::size_t count = 0;
        for (std::size_t i = 0; i < N; ++i) {
            inside[i] = s.lab[0][i] > level ? 1 : 0;
            count += static_cast<std::size_t>(inside[i]);
        }
        if (count < 4 || count + 4 > N) {
            continue;
        }
        const PlaneFit diffuse = fitPlane(s.n, inside);
        const PlaneFit specular = fitPlane(s.r, inside);
        for (const PlaneFit* p : {&diffuse, &specular}) {
            const bool spec = p == &specular;
            const PlaneFit& other = spec ? diffuse : specular;
            const double c = std::acos(p->t);
            out.push_back(hardLayer(p->l, c, spec));  // the bright side
            if (p->agreement + 0.01 >= other.agreement) {
                out.push_back(hardLayer({-p->l[0], -p->l[1], -p->l[2]}, M_PI - c,
                                        spec));  // the dark side
            }
        }
    }
    // Residual extrema: where the model must get brighter (sign +1) or darker
    // (-1), over the whole disc and over its inside alone (a silhouette's line or
    // glow, which the extrema of the whole disc then are, must not hide what the
    // inside needs).
    for (int sign : {1, -1}) {
        for (const bool discInside : {false, true}) {
            double peak = 0;
            bool peakInside = true;
            for (std::size_t i = 0; i < N; ++i) {
                if (discInside && s.n[2][i] < kInside) {
                    continue;
                }
                const double v = -sign * static_cast<double>(residual[i]);
                if (v > peak) {
                    peak = v;
                    peakInside = s.n[2][i] >= kInside;
                }
            }
            if (peak < 1.0 || (discInside && !peakInside)) {
                continue;
            }
            std::vector<std::size_t> region;
            std::vector<double> weight;
            for (std::size_t i = 0; i < N; ++i) {
                const double v = -sign * static_cast<double>(residual[i]);
                if (v > 0.5 * peak && !(discInside && s.n[2][i] < kInside)) {
                    region.push_back(i);
                    weight.push_back(v);
                }
            }
            capsAround(s.n, region, weight, false, false, out);
            capsAround(s.r, region, weight, true, sign > 0, out);
            if (discInside) {
                continue;
            }
            // Rim rings: that part of the residual near the silhouette, lit from
            // behind.
            std::vector<std::size_t> rim;
            std::vector<double> rimWeight;
            double mx = 0, my = 0, wsum = 0;
            for (std::size_t k = 0; k < region.size(); ++k) {
                const std::size_t i = region[k];
                if (s.n[2][i] < 0.45f) {
                    rim.push_back(i);
                    rimWeight.push_back(weight[k]);
                    mx += weight[k] * s.n[0][i];
                    my += weight[k] * s.n[1][i];
                    wsum += weight[k];
                }
            }
            if (rim.size() >= 8 && wsum > 0) {
                mx /= wsum;
                my /= wsum;
                const double lateral = std::sqrt(mx * mx + my * my);
                const V3 l = lateral < 0.25 ? V3{0, 0, -1} : unit({mx / lateral * 0.6, my / lateral * 0.6, -0.8});
                std::vector<double> ang;
                ang.reserve(rim.size());
                for (std::size_t i : rim) {
                    ang.push_back(std::acos(std::clamp(dotAt(s.n, i, l), -1.0, 1.0)));
                }
                out.push_back(hardLayer(l, std::max(0.1, percentile(ang, 0.9)), false));
                LayerModel soft = hardLayer(l, std::min(3.1, percentile(ang, 0.9) + 0.3), false);
                soft.phi = 0.7;
                out.push_back(soft);
                // A thin rim brightest at the silhouette whose inner edge fades: the profile
                // moved out by τ to the ring's nearest angle, so that its whole fall-off lies
                // on the visible ring (with τ = 0 only the profile's tail would).
                const double nearest = percentile(ang, 0.02);
                const double width = percentile(ang, 0.95) - nearest;
                if (nearest > 0.5 && width > 0.02) {
                    LayerModel ring = hardLayer(l, std::min(3.1 - nearest, width + 0.05), false);
                    ring.tau = nearest - 0.02;
                    ring.phi = 0.3;
                    out.push_back(ring);
                }
            }
        }
    }
    return out;
}

std::optional<LayerModel> lobeLayer(const Samples& s, const std::vector<float>& residual) {
    const std::size_t N = s.count;
    double peak = 0;  // the most the target's lightness exceeds the model's
    for (std::size_t i = 0; i < N; ++i) {
        peak = std::max(peak, -static_cast<double>(residual[i]));
    }
    if (peak < 1.0) {
        return std::nullopt;
    }
    V3 m{0, 0, 0};
    std::vector<std::size_t> region;
    for (std::size_t i = 0; i < N; ++i) {
        const double v = -static_cast<double>(residual[i]);
        if (v > 0.25 * peak) {
            region.push_back(i);
            for (std::size_t c = 0; c < 3; ++c) {
                m[c] += v * s.n[c][i];
            }
        }
    }
    if (region.size() < 8) {
        return std::nullopt;
    }
    const V3 l = unit(m);
    std::vector<double> ang;
    ang.reserve(region.size());
    for (std::size_t i : region) {
        ang.push_back(std::acos(std::clamp(dotAt(s.n, i, l), -1.0, 1.0)));
    }
    LayerModel broad = hardLayer(l, std::min(3.1, 2.0 * std::max(0.1, percentile(ang, 0.8))), false);
    broad.phi = 0.1;
    broad.add = true;
    return broad;
}

}  // namespace primshade::fit::detail
