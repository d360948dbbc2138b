// Ink lines through the real pipeline (SPEC §6b) on Mesa's llvmpipe: the G-buffer's depth
// decides visibility. A cube's visible edges are drawn and its hidden ones are not, GL
// and CPU shading get the same strokes, bands and supersampling do not move them, a style
// without lines pays nothing, and a turntable of the Collada duck keeps its strokes
// (a flicker figure, bounded).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "../lines/lines_support.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/geometry/preprocess.hpp"
#include "primshade/geometry/shapes.hpp"
#include "primshade/render/render.hpp"
#include "primshade/render/scene_source.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;

render::SceneRenderer& renderer() {
    static render::SceneRenderer r;
    return r;
}

using linetest::cube;

// White paper, a white base and no layers: only the lines are dark.
Style paperWith(const std::string& lineSets) {
    return parseStyle(R"({"primshade_style": 1, "base": "#ffffff", "background": "#ffffff", "layers": [], "lines": )" +
                      lineSets + "}");
}

render::RenderSettings settingsFor(render::ShadingBackend backend, int w = 240, int h = 180) {
    render::RenderSettings s;
    s.width = w;
    s.height = h;
    s.shading = backend;
    s.camera.azimuthDeg = 30;
    s.camera.elevationDeg = 20;
    return s;
}

std::array<double, 2> project(const Camera& camera, const Vec3d& p, int w, int h) {
    const Vec3d v = transformPoint(p, camera.worldToCamera);
    const Mat4d m = camera.projectionMatrix();
    double c[4];
    for (int j = 0; j < 4; ++j) {
        c[j] = v[0] * m[0][j] + v[1] * m[1][j] + v[2] * m[2][j] + m[3][j];
    }
    return {(c[0] / c[3] + 1) * 0.5 * w, (1 - c[1] / c[3]) * 0.5 * h};
}

double distanceToSegment(double px, double py, std::array<double, 2> a, std::array<double, 2> b) {
    const double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
    const double t = l2 > 0 ? std::clamp(((px - a[0]) * dx + (py - a[1]) * dy) / l2, 0.0, 1.0) : 0.0;
    return std::hypot(px - (a[0] + t * dx), py - (a[1] + t * dy));
}

// The darkness (1 - red, display values) at pixel (x, y).
double ink(const image::ImageF& display, int x, int y) {
    return 1.0 - display.row(y)[static_cast<std::size_t>(display.channels) * static_cast<std::size_t>(x)];
}

struct Edge {
    std::array<double, 2> a, b;
    bool visible;
};

// The cube's 12 edges in the image; from az 30, el 20 the faces +x, +y, +z are seen.
std::vector<Edge> cubeEdges(const Camera& camera, int w, int h) {
    std::vector<Edge> out;
    for (int axis = 0; axis < 3; ++axis) {
        for (int s1 : {-1, 1}) {
            for (int s2 : {-1, 1}) {
                Vec3d a{}, b{};
                a[axis] = -1, b[axis] = 1;
                a[(axis + 1) % 3] = b[(axis + 1) % 3] = s1;
                a[(axis + 2) % 3] = b[(axis + 2) % 3] = s2;
                out.push_back({project(camera, a, w, h), project(camera, b, w, h), s1 > 0 || s2 > 0});
            }
        }
    }
    return out;
}

void expectCube(render::ShadingBackend backend) {
    const geometry::Mesh m = cube();
    renderer().setMesh(m);
    const render::RenderSettings settings = settingsFor(backend);
    const Style style = paperWith(R"([{"kinds": ["silhouette", "crease"], "width": 2, "color": "#000000"}])");
    const render::RenderResult r = renderer().render(style, settings);
    const image::ImageF display = cpu::encodeDisplay(r.image, r.frame);
    const Camera camera = render::sceneCamera(geometry::boundingSphere(m), settings);
    const std::vector<Edge> edges = cubeEdges(camera, settings.width, settings.height);
    ASSERT_FALSE(r.strokes.empty());
    // Every stroke point within 1 px of a visible edge.
    for (const lines::Stroke& s : r.strokes) {
        for (const auto& p : s.points) {
            double best = std::numeric_limits<double>::infinity();
            for (const Edge& e : edges) {
                if (e.visible) {
                    best = std::min(best, distanceToSegment(p.x, p.y, e.a, e.b));
                }
            }
            EXPECT_LE(best, 1.0) << p.x << "," << p.y;
        }
    }
    // Along each visible edge the image is inked; along each hidden one (away from the
    // visible edges) it is paper.
    int inked = 0, paper = 0;
    for (const Edge& e : edges) {
        const double length = std::hypot(e.b[0] - e.a[0], e.b[1] - e.a[1]);
        for (double d = 4; d <= length - 4; d += 1) {
            const double x = e.a[0] + d / length * (e.b[0] - e.a[0]), y = e.a[1] + d / length * (e.b[1] - e.a[1]);
            const int px = static_cast<int>(x), py = static_cast<int>(y);
            // The darkest pixel within 1 px of the point.
            double darkest = 0;
            for (int j = py - 1; j <= py + 1; ++j) {
                for (int i = px - 1; i <= px + 1; ++i) {
                    darkest = std::max(darkest, ink(display, i, j));
                }
            }
            if (e.visible) {
                EXPECT_GT(darkest, 0.6) << "visible edge not inked at " << x << "," << y;
                ++inked;
                continue;
            }
            bool nearVisible = false;
            for (const Edge& o : edges) {
                nearVisible = nearVisible || (o.visible && distanceToSegment(x, y, o.a, o.b) < 5);
            }
            if (!nearVisible) {
                EXPECT_LT(darkest, 1.0 / 255) << "hidden edge inked at " << x << "," << y;
                ++paper;
            }
        }
    }
    EXPECT_GT(inked, 300);
    EXPECT_GT(paper, 60);
}

TEST(LinesRender, CubeVisibleEdgesInkedHiddenEdgesNotGl) { expectCube(render::ShadingBackend::Gl); }
TEST(LinesRender, CubeVisibleEdgesInkedHiddenEdgesNotCpu) { expectCube(render::ShadingBackend::Cpu); }

// Intersection lines through the G-buffer's depth: box B pokes out of the cube's face
// x = 1 in the rectangle y in [-0.45, 0.55], z in [-0.35, 0.4]; its sides y = 0.55 and
// z = 0.4 are seen (inked, every stroke point within 1 px of them), the other two are
// behind box B (paper).
TEST(LinesRender, IntersectionOfTwoBoxesInkedWhereSeen) {
    geometry::Mesh m = cube();
    geometry::appendMesh(m, linetest::box({0.4, -0.45, -0.35}, {1.6, 0.55, 0.4}));
    renderer().setMesh(m);
    const render::RenderSettings settings = settingsFor(render::ShadingBackend::Gl, 320, 240);
    const Style style = paperWith(R"([{"kinds": ["intersection"], "width": 2, "color": "#000000"}])");
    const render::RenderResult r = renderer().render(style, settings);
    EXPECT_TRUE(renderer().lineWarnings(style).empty());
    const image::ImageF display = cpu::encodeDisplay(r.image, r.frame);
    const Camera camera = render::sceneCamera(geometry::boundingSphere(m), settings);
    const auto at = [&](double y, double z) { return project(camera, {1, y, z}, 320, 240); };
    const std::vector<Edge> sides{{at(0.55, -0.35), at(0.55, 0.4), true},
                                  {at(-0.45, 0.4), at(0.55, 0.4), true},
                                  {at(-0.45, -0.35), at(-0.45, 0.4), false},
                                  {at(-0.45, -0.35), at(0.55, -0.35), false}};
    ASSERT_FALSE(r.strokes.empty());
    for (const lines::Stroke& s : r.strokes) {
        for (const auto& p : s.points) {
            EXPECT_LE(std::min(distanceToSegment(p.x, p.y, sides[0].a, sides[0].b),
                               distanceToSegment(p.x, p.y, sides[1].a, sides[1].b)),
                      1.0)
                << p.x << "," << p.y;
        }
    }
    int inked = 0, paper = 0;
    for (const Edge& e : sides) {
        const double length = std::hypot(e.b[0] - e.a[0], e.b[1] - e.a[1]);
        for (double d = 2; d <= length - 2; d += 1) {
            const double x = e.a[0] + d / length * (e.b[0] - e.a[0]), y = e.a[1] + d / length * (e.b[1] - e.a[1]);
            double darkest = 0;
            for (int j = static_cast<int>(y) - 1; j <= static_cast<int>(y) + 1; ++j) {
                for (int i = static_cast<int>(x) - 1; i <= static_cast<int>(x) + 1; ++i) {
                    darkest = std::max(darkest, ink(display, i, j));
                }
            }
            if (e.visible) {
                EXPECT_GT(darkest, 0.6) << "seen side not inked at " << x << "," << y;
                ++inked;
            } else if (distanceToSegment(x, y, sides[0].a, sides[0].b) > 5 &&
                       distanceToSegment(x, y, sides[1].a, sides[1].b) > 5) {
                EXPECT_LT(darkest, 1.0 / 255) << "hidden side inked at " << x << "," << y;
                ++paper;
            }
        }
    }
    EXPECT_GT(inked, 50);
    EXPECT_GT(paper, 20);
}

// The same strokes over either shading: the images differ by the shading's parity alone.
TEST(LinesRender, GlAndCpuShadingGetTheSameStrokes) {
    const geometry::Mesh m = cube();
    renderer().setMesh(m);
    Style style = parseStyle(R"({"primshade_style": 1, "base": "#203040", "layers": [
        {"light": {"direction": [0.3, 0.6, 0.7], "space": "view"}, "ramp": {"stops": [{"pos": 0, "color": "#f0d0a0"}]}}],
        "lines": [{"kinds": ["silhouette", "crease"], "width": 3, "color": "#101010", "taper": 0.3}]})");
    const auto gl = renderer().render(style, settingsFor(render::ShadingBackend::Gl));
    const auto cpu = renderer().render(style, settingsFor(render::ShadingBackend::Cpu));
    ASSERT_EQ(gl.strokes.size(), cpu.strokes.size());
    const image::ImageF a = cpu::encodeDisplay(gl.image, gl.frame), b = cpu::encodeDisplay(cpu.image, cpu.frame);
    double worst = 0, sum = 0;
    for (std::size_t i = 0; i < a.data.size(); ++i) {
        const double d = std::fabs(a.data[i] - b.data[i]) * 255;
        worst = std::max(worst, d);
        sum += d;
    }
    EXPECT_LT(sum / static_cast<double>(a.data.size()), 0.05);  // the parity tolerance of render_test
    EXPECT_LE(worst, 3.0);
}

// Bands and supersampling: the strokes are the frame's, drawn at the output size.
TEST(LinesRender, BandsAndSamplesKeepTheStrokes) {
    const geometry::Mesh m = cube();
    renderer().setMesh(m);
    const Style style = paperWith(R"([{"kinds": ["silhouette", "crease"], "width": 2.5, "taper": 0.2}])");
    render::RenderSettings one = settingsFor(render::ShadingBackend::Cpu);
    const auto whole = renderer().render(style, one);
    render::RenderSettings banded = one;
    banded.maxBandPixels = 240 * 16;  // 16-row bands
    const auto bands = renderer().render(style, banded);
    ASSERT_EQ(whole.image.color.data.size(), bands.image.color.data.size());
    double worst = 0;
    for (std::size_t i = 0; i < whole.image.color.data.size(); ++i) {
        worst = std::max(worst, static_cast<double>(std::fabs(whole.image.color.data[i] - bands.image.color.data[i])));
    }
    EXPECT_LT(worst * 255, 1.0) << "bands draw the frame's strokes";
    render::RenderSettings ss = one;
    ss.samples = 4;
    const auto sampled = renderer().render(style, ss);
    ASSERT_EQ(sampled.strokes.size(), whole.strokes.size());
    ASSERT_EQ(sampled.image.color.width, 240);
}

// Lines off costs nothing: no strokes, no time, and the pixels of a style with its line set
// disabled are the pixels of the style without the key.
TEST(LinesRender, NoLinesNoCost) {
    renderer().setMesh(cube());
    const Style plain = parseStyle(R"({"primshade_style": 1, "layers": [{"light": {"direction": [0, 0, 1]}}]})");
    Style disabled = plain;
    disabled.lines.push_back(LineSet{});
    disabled.lines.back().enabled = false;
    const auto a = renderer().render(plain, settingsFor(render::ShadingBackend::Cpu));
    const auto b = renderer().render(disabled, settingsFor(render::ShadingBackend::Cpu));
    EXPECT_TRUE(a.strokes.empty());
    EXPECT_EQ(a.timings.linesMs, 0.0);
    EXPECT_EQ(b.timings.linesMs, 0.0);
    EXPECT_EQ(a.image.color.data, b.image.color.data);
}

// The line AOV holds the lines' alpha where they are drawn.
TEST(LinesRender, LineAovIsTheStrokesAlpha) {
    renderer().setMesh(cube());
    const Style style = paperWith(R"([{"kinds": ["silhouette"], "width": 3, "color": "#000000"}])");
    const render::RenderSettings settings = [] {
        auto s = settingsFor(render::ShadingBackend::Cpu);
        s.aovs = true;
        return s;
    }();
    std::size_t checked = 0;
    renderer().renderBands(style, settings, [&](const render::RenderBand& band) {
        if (band.lines == nullptr || band.color == nullptr) {
            return;
        }
        for (int y = 0; y < band.rows; ++y) {
            const float* l = band.lines->row(band.first + y);
            const float* c = band.color->row(band.first + y);
            for (int x = 0; x < band.lines->width; ++x) {
                // Black over white in sRGB: the colour is 1 - alpha.
                EXPECT_NEAR(l[x], 1.0f - c[4 * x], 1e-4f);
                checked += l[x] > 0.5f ? 1 : 0;
            }
        }
    });
    EXPECT_GT(checked, 300u);
}

// A turntable of the Collada duck, 1° per frame: the strokes of one frame are found again
// in the next (within 2 px), so few appear or vanish between frames.
TEST(LinesRender, DuckTurntableFlickerIsBounded) {
    const fs::path duck = "/usr/share/assimp/models/Collada/duck.dae";
    ASSERT_TRUE(fs::exists(duck)) << "assimp-testmodels";
    const render::SceneSource source({duck.string()});
    renderer().setMesh(source.meshAt(0));
    const Style style = parseStyle(R"({"primshade_style": 1, "base": "#ffffff", "layers": [],
        "lines": [{"kinds": ["silhouette", "crease", "border"], "width": 2}]})");
    render::RenderSettings settings = settingsFor(render::ShadingBackend::Cpu, 320, 240);
    settings.up = source.up();
    std::vector<std::vector<lines::Stroke>> frames;
    for (int f = 0; f < 24; ++f) {
        settings.camera.azimuthDeg = 30 + f;
        frames.push_back(renderer().render(style, settings).strokes);
    }
    // Length of the stroke points of `b` (2 px apart) farther than 2 px from every point of `a`.
    const auto unmatched = [](const std::vector<lines::Stroke>& a, const std::vector<lines::Stroke>& b) {
        double total = 0, lost = 0;
        for (const auto& sb : b) {
            for (const auto& p : sb.points) {
                total += 1;
                bool found = false;
                for (const auto& sa : a) {
                    for (const auto& q : sa.points) {
                        if (std::hypot(p.x - q.x, p.y - q.y) <= 2.0) {
                            found = true;
                            break;
                        }
                    }
                    if (found) {
                        break;
                    }
                }
                lost += found ? 0 : 1;
            }
        }
        return total > 0 ? lost / total : 0.0;
    };
    double worst = 0, mean = 0;
    for (std::size_t f = 0; f + 1 < frames.size(); ++f) {
        const double flicker = std::max(unmatched(frames[f], frames[f + 1]), unmatched(frames[f + 1], frames[f]));
        worst = std::max(worst, flicker);
        mean += flicker / static_cast<double>(frames.size() - 1);
    }
    std::printf(
        "duck turntable, 1 deg/frame, 320x240: flicker (stroke length appearing or vanishing between "
        "frames) mean %.2f%%, worst %.2f%%\n",
        100 * mean, 100 * worst);
    RecordProperty("flicker_mean_percent", std::to_string(100 * mean));
    RecordProperty("flicker_worst_percent", std::to_string(100 * worst));
    // Measured (llvmpipe, 24 frames): mean 0.53%, worst 2.69% (docs/PERFORMANCE.md, "Ink lines").
    EXPECT_LT(worst, 0.06);
    EXPECT_LT(mean, 0.02);
}

}  // namespace
}  // namespace primshade
