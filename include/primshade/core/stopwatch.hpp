// Wall-clock timing of the libraries' and programs' stages (RenderTimings, --timings, the
// editor's frame info, benchmarks): steady_clock, in milliseconds.
#pragma once

#include <chrono>

namespace primshade {

using SteadyClock = std::chrono::steady_clock;

// Milliseconds from `start` to now.
inline double msSince(SteadyClock::time_point start) {
    return std::chrono::duration<double, std::milli>(SteadyClock::now() - start).count();
}

}  // namespace primshade
