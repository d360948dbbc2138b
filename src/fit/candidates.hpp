// Internal to primshade::fit: where a new layer may start (fit.hpp's initialisations).
#pragma once

#include <optional>
#include <vector>

#include "src/fit/model.hpp"

namespace primshade::fit::detail {

// The OKLab lightness (x 100) levels halfway between the centres of k colour clusters of
// the target (k-means in OKLab, started at lightness quantiles), sorted.
std::vector<float> clusterLevels(const Samples& s, int k);

// Starting layers for the next greedy step, from the residual of the current model
// (Workspace::residual(): model - target, lightness first) and the target's cluster levels:
//  - band boundaries: the region brighter than each level fitted as a cap bounded by a
//    plane in normal space (diffuse, α = 0) and in mirror space (specular, α = 1), hard;
//    the darker side as a layer too (a shadow band);
//  - the residual's brightest and darkest extrema, as caps around the region's mean
//    direction in either space, hard and soft (specular highlights also as add);
//  - rim rings: the residual near the silhouette, lit from behind.
std::vector<LayerModel> candidateLayers(const Samples& s, const std::vector<float>& residual,
                                        const std::vector<float>& levels);

// A broad, low-contrast start for what a stack's radial profiles leave over (a glow
// brighter on one side): where the target is lighter than the model by more than a quarter
// of the most it is (the residual's brightest lobe), a fully soft, add-blended diffuse cap
// (a glow that lightens what it covers) around the lobe's mean normal weighted by that
// excess, as wide as twice the lobe's 80th percentile angle from it; none where the excess
// is under 1 ΔE_OK or the lobe under 8 samples.
std::optional<LayerModel> lobeLayer(const Samples& s, const std::vector<float>& residual);

}  // namespace primshade::fit::detail
