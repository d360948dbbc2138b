#include "primshade/editor/snap.hpp"

#include "primshade/core/error.hpp"

namespace primshade::editor {

namespace {

// The anchored light's direction in its own space for the camera of ctx.
Vec3d solvedDirection(const Layer& layer, const FrameContext& ctx) {
    const LightAnchor& anchor = *layer.light.anchor;
    const Vec3d p = objectPointToView(anchor.point, ctx);
    const Vec3d n = anchor.normal ? objectNormalToView(*anchor.normal, ctx) : Vec3d{0, 0, 1};
    const Vec3d t = anchor.tangent ? objectDirectionToView(*anchor.tangent, ctx) : Vec3d{0, 0, 0};
    const AnchorSurface at = anchorSurfaceAt(p, n, t, ctx.orthographic);
    const double specularity = layer.specularity.isConstant() ? layer.specularity.constant() : 0.0;
    const double anisotropy = layer.anisotropy.isConstant() ? layer.anisotropy.constant() : 0.0;
    const AnchorSolution s = solveAnchorLight(at, specularity, anisotropy);
    return viewDirectionToLightSpace(s.light, layer.light.space, ctx);
}

}  // namespace

SnapResult snapLayer(Document& doc, int index, const FrameContext& ctx, const Vec3d& viewPoint, const Vec3d& viewNormal,
                     const Vec3d& viewTangent, bool keepAnchor) {
    if (index < 0 || index >= static_cast<int>(doc.layerStyle().layers.size())) {
        throw Error("snap: no layer selected");
    }
    Layer layer = doc.layerStyle().layers[static_cast<std::size_t>(index)];
    SnapResult result = snapLight(layer, ctx, viewPoint, viewNormal, viewTangent);
    if (!keepAnchor) {
        layer.light.anchor.reset();
    }
    doc.edit(keepAnchor ? "auto snap" : "snap", [&](Style& s) { s.layers[static_cast<std::size_t>(index)] = layer; });
    return result;
}

void releaseAnchor(Document& doc, int index, const FrameContext& ctx) {
    if (index < 0 || index >= static_cast<int>(doc.layerStyle().layers.size())) {
        return;
    }
    Layer layer = doc.layerStyle().layers[static_cast<std::size_t>(index)];
    if (!layer.light.anchor) {
        return;
    }
    setLightDirection(layer.light, solvedDirection(layer, ctx));
    layer.light.anchor.reset();
    doc.edit("auto snap off", [&](Style& s) { s.layers[static_cast<std::size_t>(index)] = layer; });
}

Style withAnchorsSolved(const Style& style, const FrameContext& ctx) {
    Style out = style;
    for (Layer& layer : out.layers) {
        if (layer.light.anchor) {
            setLightDirection(layer.light, solvedDirection(layer, ctx));
            layer.light.anchor.reset();
        }
    }
    return out;
}

}  // namespace primshade::editor
