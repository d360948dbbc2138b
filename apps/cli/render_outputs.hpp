// `primshade render`'s files written band by band as the frame is rendered
// (SceneRenderer::renderBands), so that no output is ever held whole in memory.
#pragma once

#include <filesystem>
#include <string>

#include "primshade/core/style.hpp"
#include "primshade/render/render.hpp"

namespace primshade::cli {

// Renders one frame into the AOVs (into aovDir, when not empty: layer<i>.u.pfm and
// layer<i>.I.pfm), the G-buffer (gbufferOut, when not empty) and the image `output`
// (.png, .exr or .pfm, checked by the caller), each written to a temporary and renamed at
// the end, the image last; a failure leaves none of them. Errors name the user's paths.
// The result has the frame, backend and timings (no image); writeMs: the time spent encoding and
// writing.
RenderResult renderToFiles(SceneRenderer& renderer, const Style& style, const RenderSettings& settings,
                           const std::filesystem::path& output, const std::string& aovDir,
                           const std::string& gbufferOut, double& writeMs);

}  // namespace primshade::cli
