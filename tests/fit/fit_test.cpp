// primshade::fit: the MatCap bake's known answers, the fit's acceptance on styles with a
// known answer (bake a random 2-4 layer style, fit it, relight both), and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "primshade/core/color.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/fit/fit.hpp"
#include "primshade/fit/matcap.hpp"
#include "src/fit/candidates.hpp"
#include "src/fit/model.hpp"

namespace primshade::fit {
namespace {

Layer layerOf(Vec3d l, double alpha, double c, double f, Color color, BlendMode blend = BlendMode::Over) {
    Layer L;
    L.light.direction = normalized(l);
    L.light.space = LightSpace::View;
    L.specularity = Param{alpha};
    L.cutoff = Param{c};
    L.falloff = Param{f};
    L.blend = blend;
    L.ramp = Ramp{{RampStop{0, color, 1}}};
    return L;
}

const float* pixel(const image::ImageF& img, int x, int y) {
    return img.row(y) + static_cast<std::size_t>(x) * img.channels;
}

TEST(MatcapBake, SphereGBufferIsTheViewSpaceUnitSphere) {
    const image::GBuffer g = matcapGBuffer(64);
    ASSERT_EQ(g.width, 64);
    EXPECT_EQ(*g.projection, Projection::Orthographic);
    // Pixel (32, 31): centre at x = 0.5/32, y = 0.5/32, n = (x, y, sqrt(1 - x² - y²)).
    const std::size_t c = 31 * 64 + 32;
    EXPECT_NEAR(g.nx[c], 0.5 / 32, 1e-6);
    EXPECT_NEAR(g.ny[c], 0.5 / 32, 1e-6);
    EXPECT_NEAR(g.nz[c], std::sqrt(1 - 2 * std::pow(0.5 / 32, 2)), 1e-6);
    EXPECT_FLOAT_EQ(g.a[c], 1.0f);
    EXPECT_FLOAT_EQ(g.a[0], 0.0f);  // the corner is background
    EXPECT_FLOAT_EQ(g.k[c], 1.0f);
}

TEST(MatcapBake, LambertLayerGivesNDotL) {
    // α = 0, c = 90°, f = 60° is Lambert (SPEC §2): white over black gives n.l per pixel
    // in the sRGB blend space's encoded values.
    Style st;
    st.base = kBlack;
    st.background.color = Color{0, 0, 1};
    st.layers.push_back(layerOf({0, 0, 1}, 0, 90, 60, kWhite));
    const image::ImageF img = bakeMatcap(st, 64).display();
    ASSERT_EQ(img.channels, 3);
    for (int x : {32, 40, 50, 58}) {
        const double nx = -1.0 + (x + 0.5) / 32.0, ny = 1.0 - (31 + 0.5) / 32.0;
        const double nz = std::sqrt(1 - nx * nx - ny * ny);
        EXPECT_NEAR(pixel(img, x, 31)[0], nz, 2e-3) << x;
    }
    EXPECT_FLOAT_EQ(pixel(img, 0, 0)[2], 1.0f);  // the background outside the disc
    EXPECT_FLOAT_EQ(pixel(img, 0, 0)[0], 0.0f);
}

TEST(MatcapBake, WarningsNameTheLayerAndWhatIsLost) {
    Style st;
    Layer a = layerOf({0, 0, 1}, 0, 90, 60, kWhite);
    a.name = "key";
    a.light.space = LightSpace::World;
    Layer b = layerOf({0, 0, 1}, 1, 20, 20, kWhite);
    b.name = "sheen";
    b.anisotropy = Param{0.5};
    b.light.space = LightSpace::View;
    Layer c = layerOf({0, 0, 1}, 0, 90, 60, kWhite);
    c.name = "accent";
    c.enhancement = Param{20.0};
    st.layers = {a, b, c};
    const std::vector<std::string> w = bakeWarnings(st);
    ASSERT_EQ(w.size(), 3u);
    EXPECT_NE(w[0].find("layers[0] 'key'"), std::string::npos);
    EXPECT_NE(w[0].find("world-space"), std::string::npos);
    EXPECT_NE(w[1].find("layers[1] 'sheen'"), std::string::npos);
    EXPECT_NE(w[1].find("anisotropy"), std::string::npos);
    EXPECT_NE(w[2].find("κ"), std::string::npos);
    // A world-space light bakes as the same light in view space; anisotropy as 0.
    Style view = st;
    view.layers[0].light.space = LightSpace::View;
    view.layers[1].anisotropy = Param{0.0};
    EXPECT_EQ(bakeMatcap(st, 32).display().data, bakeMatcap(view, 32).display().data);
}

TEST(MatcapBake, RelightTurnsLightsAboutViewAxes) {
    Style st;
    st.layers.push_back(layerOf({0, 0, 1}, 0, 90, 60, kWhite));
    const Vec3d x = std::get<Vec3d>(relight(st, 'x', 90).layers[0].light.direction);
    EXPECT_NEAR(x[1], -1.0, 1e-12);  // +Z turns toward -Y about +X
    const Vec3d y = std::get<Vec3d>(relight(st, 'y', 90).layers[0].light.direction);
    EXPECT_NEAR(y[0], 1.0, 1e-12);  // +Z toward +X about +Y
}

TEST(MatcapBake, OklabKnownValues) {
    const Oklab white = oklabFromLinear(1, 1, 1);
    EXPECT_NEAR(white.L, 1.0, 1e-4);
    EXPECT_NEAR(white.a, 0.0, 1e-4);
    EXPECT_NEAR(white.b, 0.0, 1e-4);
    const Oklab red = oklabFromLinear(1, 0, 0);  // Ottosson's table: 0.6280, 0.2249, 0.1258
    EXPECT_NEAR(red.L, 0.6280, 1e-3);
    EXPECT_NEAR(red.a, 0.2249, 1e-3);
    EXPECT_NEAR(red.b, 0.1258, 1e-3);
}

Color randomColor(std::mt19937& rng, double lo, double hi) {
    std::uniform_real_distribution<double> u(lo, hi);
    return Color{u(rng), u(rng), u(rng)};
}

Vec3d randomDirection(std::mt19937& rng, double zmin, double zmax) {
    std::uniform_real_distribution<double> u(0, 1);
    const double z = zmin + (zmax - zmin) * u(rng);
    const double phi = 2 * M_PI * u(rng);
    const double r = std::sqrt(1 - z * z);
    return {r * std::cos(phi), r * std::sin(phi), z};
}

// A random style of the kind a MatCap holds: a key (hard or soft), then shadow bands,
// fills, rims and highlights (α = 1, over or add), view-space lights.
Style randomStyle(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    Style st;
    st.base = randomColor(rng, 0.05, 0.35);
    st.background.color = kWhite;
    const int count = 2 + static_cast<int>(rng() % 3);
    const double keyC = 50 + 50 * u(rng);
    st.layers.push_back(layerOf(randomDirection(rng, 0.35, 0.9), 0, keyC, u(rng) < 0.5 ? keyC : 0.55 * keyC,
                                randomColor(rng, 0.45, 0.95)));
    for (int k = 1; k < count; ++k) {
        const int kind = static_cast<int>(rng() % 3);
        if (kind == 0) {  // highlight
            const double c = 10 + 20 * u(rng);
            st.layers.push_back(layerOf(randomDirection(rng, 0.5, 0.95), 1, c, u(rng) < 0.5 ? c : 0.6 * c,
                                        randomColor(rng, 0.85, 1.0), u(rng) < 0.5 ? BlendMode::Over : BlendMode::Add));
        } else if (kind == 1) {  // rim
            const double c = 55 + 20 * u(rng);
            st.layers.push_back(layerOf(randomDirection(rng, -0.8, -0.45), 0, c, c, randomColor(rng, 0.5, 1.0)));
        } else {  // a band of the key's light
            const Vec3d l = std::get<Vec3d>(st.layers[0].light.direction);
            const double c = 20 + 0.4 * keyC * u(rng);
            st.layers.push_back(layerOf(l, 0, c, c, randomColor(rng, 0.5, 1.0)));
        }
    }
    return st;
}

MatcapInput inputOf(const image::ImageF& display, int size) {
    image::LoadedImage img;
    img.image = image::ImageF(display.width, display.height, 4);
    for (std::size_t i = 0; i < static_cast<std::size_t>(display.width) * display.height; ++i) {
        for (int c = 0; c < 3; ++c) {
            img.image.data[i * 4 + c] = display.data[i * display.channels + c];
        }
        img.image.data[i * 4 + 3] = 1;
    }
    return prepareMatcap(img, size, "test.png");
}

class KnownAnswer : public ::testing::TestWithParam<unsigned> {};

TEST_P(KnownAnswer, FitReproducesAndRelightsLikeTheStyle) {
    constexpr int kSize = 128;
    const Style truth = randomStyle(GetParam());
    const image::ImageF target = bakeMatcap(truth, kSize).display();
    FitOptions options;
    options.size = kSize;
    const FitResult fit = fitMatcap(inputOf(target, kSize), options);
    std::printf("seed %u: %zu true layers, %s\n", GetParam(), truth.layers.size(), fit.summary.c_str());
    if (const char* dump = std::getenv("PRIMSHADE_FIT_TEST_DUMP")) {  // a folder to look at the styles in
        saveStyle(truth, std::string(dump) + "/truth" + std::to_string(GetParam()) + ".json");
        saveStyle(fit.style, std::string(dump) + "/fit" + std::to_string(GetParam()) + ".json");
    }
    EXPECT_LE(fit.meanError, 1.0) << serializeStyle(fit.style);
    EXPECT_TRUE(fit.expressible);
    for (char axis : {'x', 'y'}) {
        for (double deg : {30.0, -30.0}) {
            const DiscError e = discError(bakeMatcap(relight(truth, axis, deg), kSize).display(),
                                          bakeMatcap(relight(fit.style, axis, deg), kSize).display());
            std::printf("  relit %c %+.0f: mean %.2f p95 %.2f\n", axis, deg, e.mean, e.p95);
            EXPECT_LE(e.p95, 3.0) << axis << deg << "\n" << serializeStyle(fit.style);
        }
    }
    // The style is a valid file: it reads back as itself.
    EXPECT_EQ(parseStyle(serializeStyle(fit.style)), fit.style);
    for (const Layer& L : fit.style.layers) {
        EXPECT_FALSE(L.name.empty());
        EXPECT_NE(L.description.find("moves with the"), std::string::npos);
    }
}

// Seeds 1-7 of the generator, and 11 and 17: a regression check. 7 holds two rims whose
// slivers meet (the greedy steps find one between them; splitting it in two finds both), 11
// a rim that a specular reading from behind reproduces as well (the prior reads it as a rim
// light), 17 a rim visible only near the silhouette (the ring sampled at twice the
// resolution finds it). docs/fit.md gives the pass rate over 24 seeds
// (tools/docs/fit-known-answers.sh): 22 of 24.
INSTANTIATE_TEST_SUITE_P(RandomStyles, KnownAnswer, ::testing::Values(1u, 2u, 3u, 4u, 5u, 6u, 7u, 11u, 17u));

// Not run by CTest: the acceptance over many seeds, for docs/fit.md
// (tools/docs/fit-known-answers.sh: PRIMSHADE_FIT_SEEDS=N, default 40).
TEST(KnownAnswerSurvey, DISABLED_ManySeeds) {
    // PRIMSHADE_FIT_SEEDS: N (seeds 1 to N) or a comma-separated list of seeds.
    const char* env = std::getenv("PRIMSHADE_FIT_SEEDS");
    std::vector<unsigned> list;
    const std::string spec = env != nullptr ? env : "40";
    if (spec.find(',') == std::string::npos) {
        for (unsigned seed = 1; seed <= static_cast<unsigned>(std::stoul(spec)); ++seed) {
            list.push_back(seed);
        }
    } else {
        for (std::size_t at = 0; at < spec.size();) {
            const std::size_t end = std::min(spec.find(',', at), spec.size());
            list.push_back(static_cast<unsigned>(std::stoul(spec.substr(at, end - at))));
            at = end + 1;
        }
    }
    const auto seeds = static_cast<unsigned>(list.size());
    const char* dump = std::getenv("PRIMSHADE_FIT_TEST_DUMP");
    int pass = 0;
    for (const unsigned seed : list) {
        constexpr int kSize = 128;
        const Style truth = randomStyle(seed);
        FitOptions options;
        options.size = kSize;
        const FitResult fit = fitMatcap(inputOf(bakeMatcap(truth, kSize).display(), kSize), options);
        double worst = 0;
        for (char axis : {'x', 'y'}) {
            for (double deg : {30.0, -30.0}) {
                worst = std::max(worst, discError(bakeMatcap(relight(truth, axis, deg), kSize).display(),
                                                  bakeMatcap(relight(fit.style, axis, deg), kSize).display())
                                            .p95);
            }
        }
        if (dump != nullptr) {
            saveStyle(truth, std::string(dump) + "/truth" + std::to_string(seed) + ".json");
            saveStyle(fit.style, std::string(dump) + "/fit" + std::to_string(seed) + ".json");
        }
        const bool ok = fit.meanError <= 1.0 && worst <= 3.0;
        pass += ok ? 1 : 0;
        // How visible the truth's least visible layer is in the MatCap: where removing it
        // hardly changes the picture, no fit of the picture can know it.
        const image::ImageF full = bakeMatcap(truth, kSize).display();
        double hidden = 1e9;
        for (std::size_t k = 0; k < truth.layers.size(); ++k) {
            Style without = truth;
            without.layers.erase(without.layers.begin() + static_cast<std::ptrdiff_t>(k));
            hidden = std::min(hidden, discError(full, bakeMatcap(without, kSize).display()).mean);
        }
        std::printf("| %u | %zu | %zu | %.2f | %.2f | %.2f | %s |\n", seed, truth.layers.size(),
                    fit.style.layers.size(), fit.meanError, worst, hidden, ok ? "pass" : "FAIL");
    }
    std::printf("passed %d of %u\n", pass, seeds);
}

image::LoadedImage flat(int w, int h, float r, float g, float b) {
    image::LoadedImage img;
    img.image = image::ImageF(w, h, 4);
    for (std::size_t i = 0; i < img.image.data.size(); i += 4) {
        img.image.data[i] = r;
        img.image.data[i + 1] = g;
        img.image.data[i + 2] = b;
        img.image.data[i + 3] = 1;
    }
    return img;
}

std::string errorOf(const image::LoadedImage& img) {
    try {
        prepareMatcap(img, 64, "in.exr");
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(FitInput, BadInputIsAClearError) {
    EXPECT_NE(errorOf(flat(100, 80, 0.5f, 0.5f, 0.5f)).find("not square"), std::string::npos);
    EXPECT_NE(errorOf(flat(64, 64, 0, 0, 0)).find("all black"), std::string::npos);
    EXPECT_NE(errorOf(flat(64, 64, 0.3f, 0.6f, 0.2f)).find("one flat colour"), std::string::npos);
    EXPECT_NE(errorOf(flat(8, 8, 0.3f, 0.6f, 0.2f)).find("too small"), std::string::npos);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    EXPECT_NE(errorOf(flat(64, 64, nan, 0, 0)).find("no usable pixel"), std::string::npos);
}

TEST(FitInput, SomeNonFinitePixelsAreIgnoredWithAWarning) {
    Style st;
    st.layers.push_back(layerOf({0.3, 0.5, 0.8}, 0, 90, 60, Color{1, 0.8, 0.5}));
    const image::ImageF lin = bakeMatcap(st, 64).linear();
    image::LoadedImage img;
    img.linear = true;
    img.image = lin;
    img.image.data[(32 * 64 + 20) * 4] = std::numeric_limits<float>::infinity();
    img.image.data[(30 * 64 + 40) * 4 + 1] = std::numeric_limits<float>::quiet_NaN();
    const MatcapInput in = prepareMatcap(img, 64, "in.exr");
    ASSERT_FALSE(in.warnings.empty());
    EXPECT_NE(in.warnings[0].find("2 pixels hold NaN or infinite values"), std::string::npos);
    FitOptions options;
    options.maxLayers = 2;
    const FitResult fit = fitMatcap(in, options);
    EXPECT_LE(fit.meanError, 1.0);
}

TEST(FitInput, BusyCornersWarnThatItIsNoLitSphere) {
    image::LoadedImage img = flat(64, 64, 0.5f, 0.5f, 0.5f);
    std::mt19937 rng(3);
    for (float& v : img.image.data) {
        v = static_cast<float>(rng() % 1000) / 1000.0f;
    }
    const MatcapInput in = prepareMatcap(img, 64, "photo.png");
    ASSERT_FALSE(in.warnings.empty());
    EXPECT_NE(in.warnings.back().find("does not look like a lit sphere"), std::string::npos);
}

TEST(Fit, CancelThrowsAndProgressReachesOne) {
    Style st = randomStyle(7);
    const MatcapInput in = inputOf(bakeMatcap(st, 64).display(), 64);
    std::atomic<bool> cancel{false};
    FitOptions options;
    options.cancel = &cancel;
    double last = -1;
    bool monotone = true;
    options.progress = [&](double f, const std::string&) {
        monotone = monotone && f >= last;
        last = f;
    };
    fitMatcap(in, options);
    EXPECT_TRUE(monotone);
    EXPECT_DOUBLE_EQ(last, 1.0);
    options.progress = [&](double f, const std::string&) {
        if (f > 0.1) {
            cancel = true;
        }
    };
    EXPECT_THROW(fitMatcap(in, options), Cancelled);
}

// A thin rim brightest at the silhouette with a soft inner edge (Blender's check_rim_light
// has one), drawn with τ = 88°: τ moves the profile out to the ring (with τ = 0 only its
// tail shows there); among the rim starts is one with τ (candidates.cpp).
TEST(Fit, SoftSilhouetteRimReproduces) {
    Style st;
    st.base = Color{0.05, 0.05, 0.06};
    st.background.color = kWhite;
    st.layers.push_back(layerOf({0, 0.3, 1}, 0, 60, 20, Color{0.35, 0.35, 0.4}));
    Layer rim = layerOf({0, 0, -1}, 0, 30, 10, Color{0.95, 0.95, 0.95});
    rim.extent = Param{88.0};
    st.layers.push_back(rim);
    const MatcapInput in = inputOf(bakeMatcap(st, 128).display(), 128);
    FitOptions options;
    options.size = 128;
    const FitResult fit = fitMatcap(in, options);
    EXPECT_LE(fit.meanError, 1.0) << fit.summary << "\n" << serializeStyle(fit.style);
    // (Relit, the fit's rim need not be the truth's: τ and c trade off on so thin a ring.)
}

// The glow lobe's start (candidates.hpp: lobeLayer), a known answer: where the target is
// lighter than the model in a lobe around one direction (the residual model - target
// negative there), the start is a soft, add-blended diffuse cap lit from that direction; a
// residual lighter nowhere by 1 ΔE_OK gives none.
TEST(FitLobe, StartPointsAtTheResidualsBrightestLobe) {
    image::ImageF grey(64, 64, 3);
    std::fill(grey.data.begin(), grey.data.end(), 0.3f);
    const detail::Samples s = detail::makeSamples(grey, 64);
    ASSERT_GT(s.count, 1000u);
    const std::array<double, 3> d = [] {
        const double x = 0.45, y = -0.2, z = 0.85, n = std::sqrt(x * x + y * y + z * z);
        return std::array<double, 3>{x / n, y / n, z / n};
    }();
    std::vector<float> residual(3 * s.count, 0.0f);
    for (std::size_t i = 0; i < s.count; ++i) {
        const double cosang = s.n[0][i] * d[0] + s.n[1][i] * d[1] + s.n[2][i] * d[2];
        residual[i] = static_cast<float>(-6.0 * std::max(0.0, cosang - 0.6));  // lightness: the target lighter
        residual[s.count + i] = 0.5f;                                          // a and b do not steer it
    }
    const std::optional<detail::LayerModel> lobe = detail::lobeLayer(s, residual);
    ASSERT_TRUE(lobe.has_value());
    EXPECT_TRUE(lobe->add);
    EXPECT_FALSE(lobe->specular);
    EXPECT_LT(lobe->phi, 0.5);  // soft
    // Within 6° of d, and if off, toward the viewer: the disc's samples are evenly spaced in
    // the image, so denser (per solid angle) where the sphere faces the viewer (measured 4.8°).
    const double cosToD = lobe->l[0] * d[0] + lobe->l[1] * d[1] + lobe->l[2] * d[2];
    EXPECT_GT(cosToD, std::cos(6.0 * std::acos(-1.0) / 180.0)) << lobe->l[0] << " " << lobe->l[1] << " " << lobe->l[2];
    EXPECT_GE(lobe->l[2], d[2] - 1e-6);
    // The lobe reaches 53° from d (cos 0.6), the part above a quarter of its peak 46°: a cap
    // about twice as wide.
    EXPECT_GT(lobe->c, 1.2);
    EXPECT_LT(lobe->c, 2.0);
    std::vector<float> darker(3 * s.count, 0.0f);
    for (std::size_t i = 0; i < s.count; ++i) {
        darker[i] = std::abs(residual[i]) + 0.1f;  // the model lighter everywhere
    }
    EXPECT_FALSE(detail::lobeLayer(s, darker).has_value());
    std::vector<float> faint(3 * s.count, -0.9f);  // lighter by under 1 ΔE_OK
    EXPECT_FALSE(detail::lobeLayer(s, faint).has_value());
}

// A glow whose profile no one primitive follows: a soft layer over the view axis whose ramp
// goes light, dark, light across its cut-off (3 stops). The fit gives a ramp more stops
// where that reproduces better (a stack worse than mean 0.5 tries them): with two stops the
// one layer reproduces at mean 3.0 ("cannot express"), with nine at 0.72 (its cut-off stays
// where the two-stop search put it, 56° for the truth's 90°: the stops follow the profile).
TEST(Fit, ThreeStopGlowGetsARampOfMoreStops) {
    Style st;
    st.base = Color{0.02, 0.02, 0.03};
    st.background.color = kWhite;
    Layer glow = layerOf({0, 0, 1}, 0, 90, 90, kWhite);
    glow.ramp = Ramp{{RampStop{0, Color{0.7, 0.7, 0.75}, 1}, RampStop{0.5, Color{0.08, 0.08, 0.1}, 1},
                      RampStop{1, Color{0.6, 0.6, 0.6}, 1}}};
    st.layers.push_back(glow);
    const MatcapInput in = inputOf(bakeMatcap(st, 64).display(), 64);
    FitOptions options;
    options.size = 64;
    options.maxLayers = 1;
    const FitResult fit = fitMatcap(in, options);
    std::printf("%s, %zu ramp stops\n", fit.summary.c_str(), std::get<Ramp>(fit.style.layers.at(0).ramp).stops.size());
    ASSERT_EQ(fit.style.layers.size(), 1u) << fit.summary;
    EXPECT_GE(std::get<Ramp>(fit.style.layers[0].ramp).stops.size(), 5u) << serializeStyle(fit.style);
    EXPECT_LE(fit.meanError, 1.0) << fit.summary << "\n" << serializeStyle(fit.style);
    EXPECT_TRUE(fit.expressible);
    EXPECT_EQ(parseStyle(serializeStyle(fit.style)), fit.style);
}

// A picture no two primitives reproduce well (a colour gradient across the disc) gets the
// restarts; a budget spent before them skips them (and the later greedy steps) and the fit
// is still complete.
TEST(Fit, BudgetStopsTheRestartsAndKeepsTheBestFound) {
    image::ImageF grad(64, 64, 3);
    for (int j = 0; j < 64; ++j) {
        for (int i = 0; i < 64; ++i) {
            float* px = grad.row(j) + static_cast<std::size_t>(i) * 3;
            px[0] = 0.5f + 0.4f * (static_cast<float>(i) / 63.0f - 0.5f);
            px[1] = 0.5f - 0.4f * (static_cast<float>(j) / 63.0f - 0.5f);
            px[2] = 0.3f + 0.4f * static_cast<float>(i + j) / 126.0f;
        }
    }
    const MatcapInput in = inputOf(grad, 64);
    FitOptions options;
    options.maxLayers = 2;
    bool restarted = false;
    options.progress = [&](double, const std::string& stage) {
        restarted = restarted || stage.rfind("restarts", 0) == 0;
    };
    const FitResult full = fitMatcap(in, options);
    EXPECT_TRUE(restarted) << full.summary;
    restarted = false;
    options.budgetSeconds = 1e-9;
    const FitResult quick = fitMatcap(in, options);
    EXPECT_FALSE(restarted);
    EXPECT_FALSE(quick.style.layers.empty());
    EXPECT_EQ(quick.layers.size(), quick.style.layers.size());
    EXPECT_TRUE(std::isfinite(quick.meanError));
    EXPECT_LE(full.meanError, quick.meanError + 0.05) << full.summary << " / " << quick.summary;
}

// The budget holds the whole fit, the greedy steps too: a budget spent at once leaves the
// first layer's search (and the clean-up, the α readings) and says what it cut; a budget
// that is never reached changes nothing (no timing is asserted: both ends are
// deterministic).
TEST(Fit, BudgetCutsTheGreedyStepsAndSaysSo) {
    const MatcapInput in = inputOf(bakeMatcap(randomStyle(1), 64).display(), 64);
    FitOptions options;
    options.size = 64;
    options.maxLayers = 3;
    const FitResult unlimited = fitMatcap(in, options);
    ASSERT_GE(unlimited.style.layers.size(), 2u) << unlimited.summary;
    EXPECT_TRUE(unlimited.budgetNote.empty()) << unlimited.budgetNote;
    options.budgetSeconds = 1e9;
    const FitResult ample = fitMatcap(in, options);
    EXPECT_EQ(serializeStyle(ample.style), serializeStyle(unlimited.style));
    EXPECT_TRUE(ample.budgetNote.empty()) << ample.budgetNote;
    options.budgetSeconds = 1e-9;
    const FitResult cut = fitMatcap(in, options);
    ASSERT_EQ(cut.style.layers.size(), 1u) << cut.summary;
    EXPECT_EQ(cut.layers.size(), 1u);
    EXPECT_NE(cut.budgetNote.find("cut the fit short: stopped at 1 of up to 3 layers"), std::string::npos)
        << cut.budgetNote;
    EXPECT_NE(cut.style.description.find(cut.budgetNote), std::string::npos);
    EXPECT_NE(cut.style.layers[0].description.find("moves with the"), std::string::npos);
    EXPECT_EQ(parseStyle(serializeStyle(cut.style)), cut.style);
    EXPECT_TRUE(std::isfinite(cut.meanError));
    EXPECT_GT(cut.meanError, unlimited.meanError);
}

}  // namespace
}  // namespace primshade::fit
