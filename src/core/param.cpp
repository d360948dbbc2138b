// Curves over a driver (SPEC §6).
#include "primshade/core/param.hpp"

#include <algorithm>
#include <cmath>

#include "primshade/core/assert.hpp"

namespace primshade {

// Contract: keys non-empty with strictly increasing x (parseStyle guarantees it). Beyond
// the first and last key the curve is constant; a NaN driver value gives the first key.
double Curve::evaluate(double x) const {
    PRIMSHADE_EXPECTS(!keys.empty(), "a curve has at least one key");
    if (keys.empty()) {
        return 0;
    }
    if (!(x > keys.front().x)) {  // also NaN
        return keys.front().y;
    }
    if (x >= keys.back().x) {
        return keys.back().y;
    }
    // keys[i].x <= x < keys[i + 1].x
    const auto next =
        std::upper_bound(keys.begin(), keys.end(), x, [](double value, const CurveKey& key) { return value < key.x; });
    const CurveKey& k1 = *next;
    const CurveKey& k0 = *(next - 1);
    const double t = (x - k0.x) / (k1.x - k0.x);
    switch (interpolation) {
        case Interpolation::Constant: return k0.y;
        case Interpolation::Smooth: return std::lerp(k0.y, k1.y, smoothWeight(t));
        case Interpolation::Linear: break;
    }
    return std::lerp(k0.y, k1.y, t);
}

}  // namespace primshade
