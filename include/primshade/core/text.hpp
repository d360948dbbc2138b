// Words in messages (counts with their nouns) and small text helpers.
#pragma once

#include <algorithm>
#include <cctype>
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

// ASCII lower case (file extensions, option values); other bytes unchanged.
inline std::string toLower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

}  // namespace primshade
