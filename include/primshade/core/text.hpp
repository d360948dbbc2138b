// Words in messages: counts with their nouns.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace primshade {

// "1 triangle", "2 triangles", "0 triangles": the count, then `one` for exactly one and
// `many` otherwise (English plurals, as every message prints them).
inline std::string plural(std::uint64_t n, std::string_view one, std::string_view many) {
    std::string s = std::to_string(n);
    s += ' ';
    s += n == 1 ? one : many;
    return s;
}

}  // namespace primshade
