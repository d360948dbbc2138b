// The editor's renders through `primshade render`'s code path (SceneRenderer).
#pragma once

#include <filesystem>

#include "primshade/editor/document.hpp"
#include "primshade/render/render.hpp"

namespace primshade::editor {

// The RenderSettings of the document's camera and view settings at width x height
// (what `primshade render --size WxH --camera AZ,EL,D` would use).
render::RenderSettings renderSettingsFor(const Document& doc, int width, int height);

// Renders the document's style (not the solo view) at width x height with `renderer`
// (its mesh set to the document's pose: setMesh(*doc.mesh(), doc.framing())) and writes a
// PNG atomically, as `primshade render --time <the timeline's time>` writes one. The
// settings are checked by render::validate (Error "export: <setting>...").
void exportPng(render::SceneRenderer& renderer, const Document& doc, const std::filesystem::path& path, int width,
               int height);

}  // namespace primshade::editor
