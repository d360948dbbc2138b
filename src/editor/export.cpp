#include "primshade/editor/export.hpp"

#include "primshade/editor/snap.hpp"

#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/core/limits.hpp"
#include "primshade/image/image.hpp"

namespace primshade::editor {

RenderSettings renderSettingsFor(const Document& doc, int width, int height) {
    RenderSettings s;
    s.width = width;
    s.height = height;
    s.camera = doc.view.camera;
    s.up = doc.view.upZ ? UpAxis::Z : UpAxis::Y;
    s.pan = doc.view.pan;
    s.samples = doc.view.samples;
    s.smooth = doc.view.smooth;
    s.time = doc.timeline.time();
    return s;
}

void exportPng(SceneRenderer& renderer, const Document& doc, const std::filesystem::path& path, int width, int height) {
    if (width < 1 || height < 1 ||
        static_cast<std::int64_t>(width) * height * doc.view.samples > limits::kMaxImagePixels) {
        throw Error("export: " + std::to_string(width) + "x" + std::to_string(height) + " is outside 1 to " +
                    std::to_string(limits::kMaxImagePixels) + " pixels");
    }
    const RenderSettings settings = renderSettingsFor(doc, width, height);
    Style style = doc.style();
    if (doc.mesh() != nullptr) {
        // Anchored lights solved for this camera, as the view shows them (core/anchor.hpp).
        const Camera camera = sceneCamera(boundingSphere(*doc.mesh()), settings);
        style = withAnchorsSolved(style, sceneFrameContext(camera, settings));
    }
    const RenderResult result = renderer.render(style, settings);
    OutputSet outputs;
    writePng(outputs.add(path), cpu::encodeDisplay(result.image, result.frame));
    outputs.commit();
}

}  // namespace primshade::editor
