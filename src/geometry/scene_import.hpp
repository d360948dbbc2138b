// The animated part of an import (internal to primshade::geometry): read from Assimp's
// scene in the importer's child process, sent back as bytes, checked in the parent.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "primshade/geometry/animation.hpp"

struct aiScene;

namespace primshade::geometry::detail {

// Nodes, mesh parts in their own spaces (bones, weights, morph targets), the first
// animation's tracks and morph tracks, and the cameras. Throws Error beyond the limits.
// compactOf: scene material index to the mesh's material ids (empty: no ids).
AnimatedScene extractAnimatedScene(const aiScene& scene, const std::string& what,
                                   const std::vector<std::uint32_t>& compactOf = {});

std::string serializeAnimatedScene(const AnimatedScene& scene);
// Throws Error("<what>: the importer's answer is ...") when the bytes are truncated or
// inconsistent (an index out of range, sizes that disagree), so posing never reads out
// of bounds.
AnimatedScene deserializeAnimatedScene(std::string_view bytes, const std::string& what);

}  // namespace primshade::geometry::detail
