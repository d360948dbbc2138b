// X-Toon lookup textures (xtoon.hpp): the style's composite over a grid of (n.l, D),
// evaluated with core's scalar reference (shading.hpp).
#include "primshade/cpu/xtoon.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "primshade/core/assert.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/layer_schema.hpp"
#include "primshade/core/shading.hpp"

namespace primshade::cpu {

namespace {

std::string layerWhere(const Style& style, std::size_t index) {
    const std::string& name = style.layers[index].name;
    return "layers[" + std::to_string(index) + "]" + (name.empty() ? "" : " (" + name + ")");
}

bool drivenBy(const Layer& layer, Driver d) {
    if (const auto* keyed = std::get_if<RampCurve>(&layer.ramp); keyed != nullptr && keyed->driver == d) {
        return true;
    }
    return std::any_of(kLayerParams.begin(), kLayerParams.end(), [&](const LayerParamInfo& p) {
        const Curve* c = (layer.*p.member).curve();
        return c != nullptr && c->driver == d;
    });
}

bool nonZero(const Param& p) { return !p.isConstant() || p.constant() != 0; }

// A light along the view, (0, 0, 1) in view space: its n.l is the facing n.v.
bool isViewLight(const LayerUniforms& L) { return L.light[2] > 1 - 1e-6f; }

// The LUT's light: the first layer's whose light is not the view direction.
const LayerUniforms* keyLight(const FrameUniforms& frame) {
    for (const LayerUniforms& L : frame.layers) {
        if (!isViewLight(L)) {
            return &L;
        }
    }
    return &frame.layers.front();
}

std::vector<std::string> losses(const Style& style, const FrameUniforms& frame, XtoonAxis axis, double time) {
    std::vector<std::string> w;
    std::size_t frameLayer = 0;  // this layer's index in frame.layers (the enabled ones)
    for (std::size_t i = 0; i < style.layers.size(); ++i) {
        const Layer& layer = style.layers[i];
        if (!layer.enabled) {
            continue;
        }
        const std::string at = layerWhere(style, i) + ": ";
        // One light: every layer's n.l is the texel's, so a layer lit from elsewhere moves;
        // a light along the view has n.l = n.v, the facing axis itself.
        const LayerUniforms& L = frame.layers[frameLayer++];
        if (isViewLight(L)) {
            w.push_back(at + (axis == XtoonAxis::Depth
                                  ? "its light is the view axis: baked at facing 1, v = n (the LUT's axis is depth)"
                                  : "its light is the view axis +Z: baked with n.l = n.v, exact only where v = +Z "
                                    "(an orthographic camera)"));
        } else if (const LayerUniforms* key = keyLight(frame);
                   key->light[0] * L.light[0] + key->light[1] * L.light[1] + key->light[2] * L.light[2] < 1 - 1e-6) {
            w.push_back(at + "its light is not " + layerWhere(style, static_cast<std::size_t>(key->sourceIndex)) +
                        "'s: X-Toon has one light, so this layer is baked as lit from it (approximate)");
        }
        if (layer.light.anchor) {
            w.push_back(at + "the anchored light is baked as written (its last snap)");
        }
        if (nonZero(layer.specularity)) {
            w.push_back(at +
                        "specularity > 0: a highlight depends on the view, not on n.l alone (baked with v = n on the "
                        "depth axis, v in the plane of n and +X on the facing axis: approximate)");
            if (nonZero(layer.anisotropy)) {
                w.push_back(at + "anisotropy needs the surface's tangents: lost");
            }
        }
        if (nonZero(layer.enhancement)) {
            w.push_back(at + "the curvature enhancement (κ) is lost: baked with κ = 0");
        }
        if (axis == XtoonAxis::Facing && drivenBy(layer, Driver::Depth)) {
            w.push_back(at + "its depth-driven curves are baked at depth 0 (the LUT's axis is facing)");
        }
        if (axis == XtoonAxis::Depth && drivenBy(layer, Driver::Facing)) {
            w.push_back(at + "its facing-driven curves are baked at facing 1, v = n (the LUT's axis is depth)");
        }
        if (drivenBy(layer, Driver::Time) || drivenBy(layer, Driver::Distance)) {
            w.push_back(at + "its time-driven curves are frozen at time " + std::to_string(time) + " s");
        }
    }
    return w;
}

}  // namespace

XtoonBake bakeXtoon(const Style& input, XtoonAxis axis, int width, int height, double time) {
    PRIMSHADE_EXPECTS(width >= 1 && height >= 1, "a LUT of at least one texel");
    Style style = input;
    for (Layer& layer : style.layers) {
        layer.light.anchor.reset();  // as written (warned below)
    }
    FrameContext ctx;
    ctx.time = time;
    if (!style.depthRange) {
        ctx.depthRange = std::array<double, 2>{0, 1};  // the texel's D is the driver value itself
    }
    FrameUniforms frame = resolveFrame(style, ctx);
    XtoonBake out;
    out.warnings = losses(input, frame, axis, time);
    std::vector<bool> viewLights;
    for (const LayerUniforms& L : frame.layers) {
        viewLights.push_back(isViewLight(L));
    }
    out.image = image::ImageF(width, height, 3);
    for (int j = 0; j < height; ++j) {
        const float d = (static_cast<float>(j) + 0.5f) / static_cast<float>(height);  // j = 0: the bottom row
        float* row = out.image.row(height - 1 - j);
        const float facing = axis == XtoonAxis::Facing ? d : 1.0f;
        const shading::Vec3f n{0, 0, 1};
        const shading::Vec3f v{std::sqrt(std::max(0.0f, 1 - facing * facing)), 0, facing};
        shading::Surface s = shading::makeSurface(n, v, {0, 0, 0}, 0.0f);
        s.depth = axis == XtoonAxis::Depth ? d : 0.0f;
        for (int i = 0; i < width; ++i) {
            const float ndl = -1.0f + 2.0f * (static_cast<float>(i) + 0.5f) / static_cast<float>(width);
            const float lightY = std::sqrt(std::max(0.0f, 1 - ndl * ndl));
            for (std::size_t k = 0; k < frame.layers.size(); ++k) {
                LayerUniforms& L = frame.layers[k];
                const bool alongView = viewLights[k];
                L.light[0] = alongView ? v.x : 0.0f;
                L.light[1] = alongView ? v.y : lightY;
                L.light[2] = alongView ? v.z : ndl;
            }
            const shading::Rgba c = shading::compositeLayers(frame, s);
            row[3 * i + 0] = c.r;
            row[3 * i + 1] = c.g;
            row[3 * i + 2] = c.b;
        }
    }
    return out;
}

}  // namespace primshade::cpu
