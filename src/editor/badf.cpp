// The BADF grid (include/primshade/editor/badf.hpp).
#include "primshade/editor/badf.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "primshade/core/error.hpp"
#include "primshade/cpu/shade.hpp"

namespace primshade::editor {

namespace {

constexpr double kDistance = 3.0;  // camera to the sphere's centre

double radians(double deg) { return deg * std::numbers::pi / 180.0; }

std::vector<double> sweep(int count, double from, double to) {
    std::vector<double> v(static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i) {
        v[static_cast<std::size_t>(i)] = count == 1 ? 0.0 : from + (to - from) * i / (count - 1);
    }
    return v;
}

// The light raised by `deg` about the reference camera's horizontal axis (+X): (0, 0, 1)
// turns toward +Y.
Vec3d raised(const Vec3d& l, double deg) {
    const double c = std::cos(radians(deg)), s = std::sin(radians(deg));
    return {l[0], c * l[1] + s * l[2], -s * l[1] + c * l[2]};
}

}  // namespace

image::GBuffer badfSphere(int size) {
    if (size < 1) {
        throw Error("badf: the cell size must be at least 1 pixel");
    }
    image::GBuffer g;
    g.allocate(size, size);
    const double radius = 0.45 * size;
    const double half = 0.5 * size;
    static constexpr std::array<std::array<double, 2>, 4> kSamples{
        {{0.375, 0.125}, {0.875, 0.375}, {0.625, 0.875}, {0.125, 0.625}}};
    const auto onSphere = [&](double x, double y, double& sx, double& sy) {
        sx = (x - half) / radius;
        sy = (half - y) / radius;
        return sx * sx + sy * sy < 1.0;
    };
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            const std::size_t i =
                static_cast<std::size_t>(y) * static_cast<std::size_t>(size) + static_cast<std::size_t>(x);
            int hits = 0;
            double sx = 0, sy = 0;
            for (const auto& s : kSamples) {
                hits += onSphere(x + s[0], y + s[1], sx, sy) ? 1 : 0;
            }
            if (hits == 0) {
                continue;
            }
            onSphere(x + 0.5, y + 0.5, sx, sy);
            const double r2 = std::min(sx * sx + sy * sy, 1.0);
            double nz = std::sqrt(1.0 - r2);
            if (r2 >= 1.0) {  // a partly covered pixel whose centre is outside: its silhouette normal
                const double len = std::sqrt(sx * sx + sy * sy);
                sx /= len;
                sy /= len;
                nz = 0;
            }
            g.nx[i] = static_cast<float>(sx);
            g.ny[i] = static_cast<float>(sy);
            g.nz[i] = static_cast<float>(nz);
            g.px[i] = static_cast<float>(sx);
            g.py[i] = static_cast<float>(sy);
            g.pz[i] = static_cast<float>(nz - kDistance);
            // The parallels around +Y: cross(+Y, n), normalised ((1, 0, 0) at the poles).
            const double tl = std::sqrt(nz * nz + sx * sx);
            g.tx[i] = tl > 1e-9 ? static_cast<float>(nz / tl) : 1.0f;
            g.tz[i] = tl > 1e-9 ? static_cast<float>(-sx / tl) : 0.0f;
            g.k[i] = 1.0f;  // mean curvature 1/r times R = r (SPEC §5)
            g.a[i] = static_cast<float>(hits) / 4.0f;
        }
    }
    g.worldToCamera = badfCamera(0).worldToCamera;
    g.objectToWorld = identityMatrix();
    g.projection = Projection::Orthographic;
    g.depthRange = std::array<double, 2>{kDistance - 1.0, kDistance + 1.0};
    return g;
}

FrameContext badfCamera(double viewDeg) {
    // view = R_y(-b) world, then 3 units back; row vectors (p_view = p_world M).
    const double c = std::cos(radians(viewDeg)), s = std::sin(radians(viewDeg));
    Mat4d m = identityMatrix();
    m[0][0] = c;
    m[0][2] = s;
    m[2][0] = -s;
    m[2][2] = c;
    m[3][2] = -kDistance;
    FrameContext ctx;
    ctx.worldToCamera = m;
    ctx.objectToWorld = identityMatrix();
    ctx.distance = kDistance;
    ctx.orthographic = true;
    ctx.depthRange = std::array<double, 2>{kDistance - 1.0, kDistance + 1.0};
    return ctx;
}

Style singleLayerStyle(const Style& style, int index) {
    if (index < 0 || index >= static_cast<int>(style.layers.size())) {
        throw Error("badf: no layer " + std::to_string(index));
    }
    Style out = style;
    out.layers = {style.layers[static_cast<std::size_t>(index)]};
    out.layers[0].enabled = true;
    return out;
}

BadfGrid computeBadf(const Style& style, const BadfSettings& settings, int onlyLayer) {
    if (settings.rows < 1 || settings.columns < 1 || settings.rows > 64 || settings.columns > 64 || settings.cell < 1 ||
        settings.cell > 1024) {
        throw Error("badf: 1 to 64 rows and columns of 1 to 1024 pixels");
    }
    const Style source = onlyLayer >= 0 ? singleLayerStyle(style, onlyLayer) : style;
    BadfGrid grid;
    grid.settings = settings;
    grid.lightDeg = sweep(settings.rows, settings.lightSweepDeg, -settings.lightSweepDeg);
    grid.viewDeg = sweep(settings.columns, -settings.viewSweepDeg, settings.viewSweepDeg);
    const int cell = settings.cell;
    grid.color = image::ImageF(settings.columns * cell, settings.rows * cell, 4);

    // Each layer's light in the reference camera's world (anchors: their direction now).
    FrameContext reference = badfCamera(0);
    reference.time = settings.time;
    std::vector<Vec3d> lights;
    for (const Layer& layer : source.layers) {
        Light l = layer.light;
        l.anchor.reset();
        lights.push_back(resolveLightDirection(l, reference));
    }
    const image::GBuffer sphere = badfSphere(cell);
    cpu::ShadeOptions options;
    options.smooth = settings.smooth;
    Style cellStyle = source;
    for (int r = 0; r < settings.rows; ++r) {
        for (std::size_t li = 0; li < lights.size(); ++li) {
            Light& l = cellStyle.layers[li].light;
            l.space = LightSpace::World;
            l.direction = raised(lights[li], grid.lightDeg[static_cast<std::size_t>(r)]);
            l.anchor.reset();
        }
        for (int c = 0; c < settings.columns; ++c) {
            FrameContext ctx = badfCamera(grid.viewDeg[static_cast<std::size_t>(c)]);
            ctx.time = settings.time;
            const FrameUniforms frame = resolveFrame(cellStyle, ctx);
            if (r == 0 && c == 0) {
                grid.frame = frame;  // blend space and background: the same in every cell
            }
            const cpu::ShadedImage shaded = cpu::shade(sphere, frame, options);
            for (int y = 0; y < cell; ++y) {
                const std::size_t width = static_cast<std::size_t>(cell);
                std::copy_n(shaded.color.row(y), 4 * width,
                            grid.color.row(r * cell + y) + 4 * static_cast<std::size_t>(c) * width);
            }
        }
    }
    return grid;
}

}  // namespace primshade::editor
