// Internal to primshade::fit: how a fitted stack reads (fit.hpp's α readings, layer names
// and the style written): each layer's other reading, the prior between readings, names.
#pragma once

#include <string>
#include <vector>

#include "primshade/core/style.hpp"
#include "primshade/fit/fit.hpp"
#include "src/fit/model.hpp"

namespace primshade::fit::detail {

// Whether two layers both show at some sample (their order then matters).
bool overlap(const Samples& s, const LayerModel& a, const LayerModel& b);

// The other reading of a layer: α flipped, the centre carried over (a diffuse centre n
// is the highlight whose mirror direction is reflect(-v, n); a highlight's centre is the
// half vector); the caller re-fits it.
LayerModel flipped(const LayerModel& L);

// The prior between readings that reproduce alike: a small light spot is a highlight,
// unless it reflects something behind the sphere (a crescent at the silhouette: a rim light).
bool prefersSpecular(const Samples& s, const Model& m, std::size_t k);

// Names by what the layer is: a highlight (α = 1, lighter than what it covers), a rim
// (lit from behind), the key (the first large diffuse layer), shadows and fills.
std::vector<std::string> layerNames(const Samples& s, const Model& m);

// The style of a fitted stack, with view-space lights, each layer named and described.
Style toStyle(const Model& m, const MatcapInput& input, const std::vector<std::string>& names,
              const std::vector<std::string>& descriptions);

}  // namespace primshade::fit::detail
