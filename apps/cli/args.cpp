#include "apps/cli/args.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "primshade/core/error.hpp"
#include "primshade/core/limits.hpp"

namespace primshade::cli {

ImageSize parseSize(const std::string& text) {
    const auto x = text.find_first_of("xX");
    int w = 0, h = 0;
    const auto parse = [](std::string_view s, int& v) {
        const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        return ec == std::errc() && p == s.data() + s.size();
    };
    if (x == std::string::npos || !parse(std::string_view(text).substr(0, x), w) ||
        !parse(std::string_view(text).substr(x + 1), h)) {
        throw UsageError("--size \"" + text + "\": expected WIDTHxHEIGHT, e.g. 1280x720");
    }
    if (w < 1 || h < 1 || w > limits::kMaxImageSide || h > limits::kMaxImageSide ||
        static_cast<std::int64_t>(w) * h > limits::kMaxImagePixels) {
        throw UsageError("--size " + text + ": each side must be 1 to " + std::to_string(limits::kMaxImageSide) +
                         " and the image at most " + std::to_string(limits::kMaxImagePixels) + " pixels");
    }
    return {w, h};
}

namespace {

// Comma-separated finite numbers ("1,2.5,-3"); nothing when a part is not one.
std::optional<std::vector<double>> parseNumbers(const std::string& text) {
    std::vector<double> out;
    std::size_t pos = 0;
    while (true) {
        const std::size_t end = std::min(text.find(',', pos), text.size());
        const std::string part = text.substr(pos, end - pos);
        char* stop = nullptr;
        const double v = std::strtod(part.c_str(), &stop);
        if (part.empty() || stop != part.c_str() + part.size() || !std::isfinite(v)) {
            return std::nullopt;
        }
        out.push_back(v);
        if (end == text.size()) {
            return out;
        }
        pos = end + 1;
    }
}

}  // namespace

OrbitParams parseCamera(const std::string& text) {
    OrbitParams params;
    const auto c1 = text.find(',');
    const auto c2 = c1 == std::string::npos ? std::string::npos : text.find(',', c1 + 1);
    const std::string dPart = c2 == std::string::npos ? "auto" : text.substr(c2 + 1);
    const auto angles = parseNumbers(text.substr(0, c2));
    const auto dist = dPart == "auto" ? std::optional<std::vector<double>>() : parseNumbers(dPart);
    if (!angles || angles->size() != 2 || (dPart != "auto" && (!dist || dist->size() != 1))) {
        throw UsageError("--camera \"" + text +
                         "\": expected AZ,EL or AZ,EL,D in degrees, degrees and radii (D may be auto)");
    }
    params.azimuthDeg = (*angles)[0];
    params.elevationDeg = (*angles)[1];  // the domains (and close-ups inside the sphere): render::validate
    if (dist) {
        params.distanceRadii = dist->front();
    }
    return params;
}

Vec3d parsePan(const std::string& text) {
    const auto v = parseNumbers(text);
    if (!v || v->size() != 3) {
        throw UsageError("--pan \"" + text + "\": expected X,Y,Z in world units (added to the orbit centre)");
    }
    return {(*v)[0], (*v)[1], (*v)[2]};
}

render::FrameRange parseFrames(const std::string& text) {
    try {
        return render::parseFrameRange(text);
    } catch (const Error& e) {
        throw UsageError(e.what());
    }
}

render::Shard parseShardArg(const std::string& text) {
    try {
        return render::parseShard(text);
    } catch (const Error& e) {
        throw UsageError(e.what());
    }
}

}  // namespace primshade::cli
