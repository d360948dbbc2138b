// The editor's Export: `primshade render`'s settings, checks and PNG (export.hpp).
#include "primshade/editor/export.hpp"

#include "primshade/editor/snap.hpp"

#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/image/image.hpp"
#include "primshade/render/validate.hpp"

namespace primshade::editor {

render::RenderSettings renderSettingsFor(const Document& doc, int width, int height) {
    render::RenderSettings s;
    s.width = width;
    s.height = height;
    s.camera = doc.viewport().camera;
    s.up = doc.viewport().upZ ? render::UpAxis::Z : render::UpAxis::Y;
    s.pan = doc.viewport().pan;
    s.samples = doc.viewport().samples;
    s.smooth = doc.viewport().smooth;
    s.normalMaps = doc.viewport().normalMaps;
    s.time = doc.timeline().time();
    return s;
}

void exportPng(render::SceneRenderer& renderer, const Document& doc, const std::filesystem::path& path, int width,
               int height) {
    const render::RenderSettings settings = renderSettingsFor(doc, width, height);
    try {
        render::validate(settings);  // the checks of `primshade render` and Python
    } catch (const Error& e) {
        throw Error(std::string("export: ") + e.what());
    }
    Style style = doc.style();
    if (doc.mesh() != nullptr) {
        // Anchored lights solved for this camera, as the view shows them (core/anchor.hpp).
        const Camera camera = render::sceneCamera(doc.framing(), settings);
        style = withAnchorsSolved(style, render::sceneFrameContext(camera, settings));
    }
    const render::RenderResult result = renderer.render(style, settings);
    OutputSet outputs;
    image::writePng(outputs.add(path), cpu::encodeDisplay(result.image, result.frame));
    outputs.commit();
}

}  // namespace primshade::editor
