// Internal: the SPEC §3b shadow channels of a G-buffer (S<i> in OpenEXR, shadow<i>.pfm in a
// PFM folder; i = the casting layer's index in the style), for gbuffer_io.cpp.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "primshade/image/gbuffer.hpp"
#include "src/image/pfm_rows.hpp"

namespace primshade::image::detail {

std::string shadowChannelName(int layer);  // "S3"
std::string shadowFileName(int layer);     // "shadow3.pfm"
// The layer index of a channel "S<i>" / a file "shadow<i>.pfm" (i decimal, no sign or
// leading zero, below limits::kMaxLayers), else nullopt.
std::optional<int> shadowChannelLayer(std::string_view channel);
std::optional<int> shadowFileLayer(std::string_view file);

// Opens every shadow<i>.pfm of `folder` and checks its header (one channel, width x height):
// (i, the file) by i; errors name the file.
std::vector<std::pair<int, std::unique_ptr<PfmFileRows>>> openShadowFiles(const std::filesystem::path& folder,
                                                                          int width, int height);
// The shadow<i>.pfm files of `folder` with no plane in g (stale, from an older G-buffer).
void removeStaleShadowFiles(const std::filesystem::path& folder, const GBuffer& g);

// Whether pixel i's shadow amounts are usable (finite, in [0, 1]); else the first layer
// index that is not, in `layer`.
bool shadowsUsable(const GBuffer& g, std::size_t i, int& layer);

// Plane sizes and keys (checkWritable): throws Error naming `name`.
void checkShadowPlanes(const GBuffer& g, const std::string& name);

}  // namespace primshade::image::detail
