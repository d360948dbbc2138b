// Header checks for OFF, PLY and binary STL (see header_check.hpp).
#include "header_check.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <optional>
#include <vector>

#include "primshade/core/error.hpp"
#include "primshade/core/limits.hpp"
#include "primshade/core/text.hpp"

namespace primshade::geometry::detail {
namespace {

constexpr std::uint64_t kHuge = ~std::uint64_t{0};

// A decimal count; values beyond 2^64 - 1 saturate. nullopt if not all digits.
std::optional<std::uint64_t> parseCount(std::string_view s) {
    if (s.empty() || s.size() > 40)
        return std::nullopt;
    std::uint64_t v = 0;
    for (char c : s) {
        if (c < '0' || c > '9')
            return std::nullopt;
        const std::uint64_t d = static_cast<std::uint64_t>(c - '0');
        v = v > (kHuge - d) / 10 ? kHuge : v * 10 + d;
    }
    return v;
}

// count x perElement, saturating.
std::uint64_t product(std::uint64_t count, std::uint64_t perElement) {
    if (perElement != 0 && count > kHuge / perElement)
        return kHuge;
    return count * perElement;
}

[[noreturn]] void fail(const std::string& what, const std::string& why) { throw Error(what + ": " + why); }

void checkLimit(const std::string& what, const char* format, const char* element, std::uint64_t count,
                std::size_t limit) {
    if (count > limit)
        fail(what, std::string(format) + " header declares " + std::to_string(count) + " " + element +
                       ", more than the limit of " + std::to_string(limit) + " (docs/LIMITS.md)");
}

void checkFits(const std::string& what, const char* format, std::uint64_t needed, std::uintmax_t available,
               const std::string& claim) {
    if (needed > available)
        fail(what, std::string(format) + " header declares " + claim + ", which needs at least " +
                       (needed == kHuge ? std::string("2^64") : std::to_string(needed)) +
                       " bytes, but the file holds " + std::to_string(available));
}

// Whitespace-separated tokens of `s`, skipping '#' comments to the end of their line.
std::vector<std::string_view> offTokens(std::string_view s, std::size_t maxTokens) {
    std::vector<std::string_view> out;
    std::size_t i = 0;
    while (i < s.size() && out.size() < maxTokens) {
        const unsigned char c = static_cast<unsigned char>(s[i]);
        if (std::isspace(c)) {
            ++i;
        } else if (c == '#') {
            while (i < s.size() && s[i] != '\n')
                ++i;
        } else {
            const std::size_t b = i;
            while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i])) && s[i] != '#')
                ++i;
            out.push_back(s.substr(b, i - b));
        }
    }
    return out;
}

}  // namespace

void checkOffHeader(std::string_view head, std::uintmax_t fileSize, const std::string& what) {
    const std::vector<std::string_view> tok = offTokens(head, 8);
    std::size_t k = 0;
    if (k < tok.size() && tok[k].size() >= 3 && tok[k].substr(tok[k].size() - 3) == "OFF") {
        const bool hasDimension = tok[k].find('n') != std::string_view::npos;  // nOFF: dimension follows
        ++k;
        if (hasDimension)
            ++k;
    }
    if (k + 1 >= tok.size())
        return;  // no counts: Assimp reports the format error
    if (!tok[k].empty() && tok[k][0] == '-')
        fail(what, "OFF header declares a negative vertex count");
    if (!tok[k + 1].empty() && tok[k + 1][0] == '-')
        fail(what, "OFF header declares a negative face count");
    // Counts as Assimp reads them (strtoul: the leading digits, trailing junk ignored), so
    // that "155555555555555A5" is checked as the number Assimp would allocate for.
    const auto leading = [](std::string_view t) {
        std::size_t n = 0;
        while (n < t.size() && t[n] >= '0' && t[n] <= '9')
            ++n;
        return parseCount(t.substr(0, n));
    };
    const auto vertices = leading(tok[k]);
    const auto faces = leading(tok[k + 1]);
    if (!vertices || !faces)
        return;
    checkLimit(what, "OFF", "vertices", *vertices, limits::kMaxMeshVertices);
    checkLimit(what, "OFF", "faces", *faces, limits::kMaxMeshTriangles);
    const std::uint64_t needed = product(*vertices, 6) + product(*faces, 2);
    checkFits(what, "OFF", needed, fileSize,
              plural(*vertices, "vertex", "vertices") + " and " + plural(*faces, "face", "faces"));
}

void checkPlyHeader(std::string_view head, std::uintmax_t fileSize, const std::string& what) {
    // Lines of the header, up to end_header.
    std::size_t pos = 0;
    std::optional<std::size_t> dataStart;
    std::vector<std::vector<std::string_view>> lines;
    while (pos < head.size()) {
        std::size_t eol = head.find('\n', pos);
        if (eol == std::string_view::npos)
            break;
        std::string_view line = head.substr(pos, eol - pos);
        pos = eol + 1;
        std::vector<std::string_view> words;
        std::size_t i = 0;
        while (i < line.size()) {
            while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i])))
                ++i;
            const std::size_t b = i;
            while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i])))
                ++i;
            if (i > b)
                words.push_back(line.substr(b, i - b));
        }
        if (!words.empty() && words[0] == "end_header") {
            dataStart = pos;
            break;
        }
        lines.push_back(std::move(words));
    }
    if (lines.empty() || lines[0].empty() || lines[0][0] != "ply")
        fail(what, "not a PLY file (no \"ply\" signature)");
    if (!dataStart)
        fail(what, "PLY header has no end_header line within its first " + std::to_string(kHeaderScanBytes) + " bytes");
    bool ascii = true;
    struct Element {
        std::string name;
        std::uint64_t count = 0;
        std::uint64_t minBytes = 0;
    };
    std::vector<Element> elements;
    const auto scalarSize = [](std::string_view t) -> std::uint64_t {
        if (t == "char" || t == "uchar" || t == "int8" || t == "uint8")
            return 1;
        if (t == "short" || t == "ushort" || t == "int16" || t == "uint16")
            return 2;
        if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32")
            return 4;
        if (t == "double" || t == "float64")
            return 8;
        return 1;  // unknown type: Assimp rejects it; 1 keeps the bound conservative
    };
    // A strict reading of the lines Assimp interprets: Debian's Assimp crashes on some
    // malformed PLY headers that its lenient parser half-accepts (docs/KNOWN_ISSUES.md), so
    // format, element and property lines must be well formed and no header line may hold
    // control bytes. Other lines are free text (real files carry unmarked comments, e.g.
    // Blender's "Created by Blender3D ...").
    const auto knownType = [](std::string_view t) {
        for (const char* k : {"char", "uchar", "int8", "uint8", "short", "ushort", "int16", "uint16", "int", "uint",
                              "int32", "uint32", "float", "float32", "double", "float64"}) {
            if (t == k)
                return true;
        }
        return false;
    };
    const auto textual = [](std::string_view word) {
        return std::none_of(word.begin(), word.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; });
    };
    for (std::size_t n = 1; n < lines.size(); ++n) {
        const auto& w = lines[n];
        if (w.empty())
            continue;
        const bool keyword = w[0] == "format" || w[0] == "element" || w[0] == "property";
        const bool wellFormed =
            std::all_of(w.begin(), w.end(), textual) &&
            (!keyword ||
             (w[0] == "format" && w.size() == 3 &&
              (w[1] == "ascii" || w[1] == "binary_little_endian" || w[1] == "binary_big_endian")) ||
             (w[0] == "element" && w.size() == 3) || (w[0] == "property" && w.size() == 3 && knownType(w[1])) ||
             (w[0] == "property" && w.size() == 5 && w[1] == "list" && knownType(w[2]) && knownType(w[3])));
        if (!wellFormed)
            fail(what, "PLY header line " + std::to_string(n + 1) + " is malformed");
    }
    for (const auto& w : lines) {
        if (w.empty())
            continue;
        if (w[0] == "format" && w.size() >= 2) {
            ascii = w[1] == "ascii";
        } else if (w[0] == "element" && w.size() >= 3) {
            if (!w[2].empty() && w[2][0] == '-')
                fail(what, "PLY header declares a negative count for element \"" + std::string(w[1]) + "\"");
            const auto count = parseCount(w[2]);
            if (!count)
                fail(what, "PLY header: element \"" + std::string(w[1]) + "\" has no valid count");
            elements.push_back({std::string(w[1]), *count, 0});
        } else if (w[0] == "property" && !elements.empty()) {
            std::uint64_t size = 2;  // ascii: a digit and a separator
            if (!ascii)
                size = w.size() >= 3 && w[1] == "list" ? scalarSize(w[2]) : (w.size() >= 2 ? scalarSize(w[1]) : 1);
            elements.back().minBytes += size;
        }
    }
    const std::uintmax_t available = fileSize - std::min<std::uintmax_t>(fileSize, *dataStart);
    std::uint64_t needed = 0;
    for (const Element& e : elements) {
        if (e.name == "vertex")
            checkLimit(what, "PLY", "vertices", e.count, limits::kMaxMeshVertices);
        if (e.name == "face")
            checkLimit(what, "PLY", "faces", e.count, limits::kMaxMeshTriangles);
        const std::uint64_t bytes = product(e.count, std::max<std::uint64_t>(1, e.minBytes));
        needed = needed > kHuge - bytes ? kHuge : needed + bytes;
        checkFits(what, "PLY", needed, available,
                  plural(e.count, "element", "elements") + " \"" + e.name + "\" (" +
                      std::to_string(std::max<std::uint64_t>(1, e.minBytes)) + " bytes or more each" +
                      (elements.size() > 1 ? ", with the elements before it" : "") + ")");
    }
}

void checkStlHeader(std::string_view head, std::uintmax_t fileSize, const std::string& what) {
    if (head.size() >= 5 && head.substr(0, 5) == "solid")
        return;  // ASCII STL
    if (head.size() < 84)
        return;  // Assimp reports it
    std::uint32_t count = 0;
    const unsigned char* p = reinterpret_cast<const unsigned char*>(head.data()) + 80;
    count = static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
            (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
    checkLimit(what, "binary STL", "triangles", count, limits::kMaxMeshTriangles);
    checkFits(what, "binary STL", 84 + product(count, 50), fileSize, plural(count, "triangle", "triangles"));
}

void checkGlbHeader(std::string_view head, std::uintmax_t fileSize, const std::string& what) {
    // Binary glTF: "glTF", version, total length, then chunks of (length, type, data). Debian's
    // Assimp allocates a chunk's declared length before reading it (docs/KNOWN_ISSUES.md).
    if (head.size() < 12 || head.substr(0, 4) != "glTF")
        return;  // Assimp reports it
    const auto u32 = [&](std::size_t at) {
        const unsigned char* p = reinterpret_cast<const unsigned char*>(head.data()) + at;
        return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
               (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
    };
    checkFits(what, "GLB", u32(8), fileSize, "a total length of " + std::to_string(u32(8)) + " bytes");
    if (head.size() >= 20) {
        checkFits(what, "GLB", 20 + static_cast<std::uint64_t>(u32(12)), fileSize,
                  "a first chunk of " + std::to_string(u32(12)) + " bytes");
    }
}

}  // namespace primshade::geometry::detail
