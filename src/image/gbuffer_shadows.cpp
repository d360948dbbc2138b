// The SPEC §3b shadow channels of G-buffer files (gbuffer_shadows.hpp).
#include "src/image/gbuffer_shadows.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <system_error>
#include <vector>

#include "primshade/core/error.hpp"
#include "primshade/core/limits.hpp"
#include "primshade/image/image.hpp"

namespace primshade::image::detail {

namespace fs = std::filesystem;

namespace {

std::optional<int> decimalIndex(std::string_view digits) {
    if (digits.empty() || digits.size() > 3 || (digits.size() > 1 && digits[0] == '0')) {
        return std::nullopt;
    }
    int value = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (ec != std::errc{} || end != digits.data() + digits.size() || value < 0 ||
        value >= static_cast<int>(limits::kMaxLayers)) {
        return std::nullopt;
    }
    return value;
}

}  // namespace

std::string shadowChannelName(int layer) {
    std::string name = "S";  // not "S" + ...: GCC 12 warns of a false overlap (-Wrestrict)
    name += std::to_string(layer);
    return name;
}

std::string shadowFileName(int layer) {
    std::string name = "shadow";
    name += std::to_string(layer);
    name += ".pfm";
    return name;
}

std::optional<int> shadowChannelLayer(std::string_view channel) {
    if (!channel.starts_with("S")) {
        return std::nullopt;
    }
    return decimalIndex(channel.substr(1));
}

std::optional<int> shadowFileLayer(std::string_view file) {
    constexpr std::string_view kPrefix = "shadow", kSuffix = ".pfm";
    if (file.size() <= kPrefix.size() + kSuffix.size() || !file.starts_with(kPrefix) || !file.ends_with(kSuffix)) {
        return std::nullopt;
    }
    return decimalIndex(file.substr(kPrefix.size(), file.size() - kPrefix.size() - kSuffix.size()));
}

std::vector<std::pair<int, std::unique_ptr<PfmFileRows>>> openShadowFiles(const fs::path& folder, int width,
                                                                          int height) {
    std::vector<std::pair<int, std::unique_ptr<PfmFileRows>>> files;
    std::error_code ec;
    for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec)) {
        const std::optional<int> layer = shadowFileLayer(entry.path().filename().string());
        if (!layer) {
            continue;
        }
        const std::string file = entry.path().string();
        auto img = std::make_unique<PfmFileRows>(entry.path());
        if (img->channels() != 1) {
            throw Error(file + ": has " + std::to_string(img->channels()) +
                        " channels (PF), expected 1 (Pf): a shadow amount per pixel");
        }
        if (img->width() != width || img->height() != height) {
            throw Error(folder.string() + ": " + entry.path().filename().string() + " is " +
                        std::to_string(img->width()) + "x" + std::to_string(img->height()) + " but normal.pfm is " +
                        std::to_string(width) + "x" + std::to_string(height) + " (all files need one size)");
        }
        files.emplace_back(*layer, std::move(img));
    }
    std::sort(files.begin(), files.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    return files;
}

void removeStaleShadowFiles(const fs::path& folder, const GBuffer& g) {
    std::error_code ec;
    std::vector<fs::path> stale;
    for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec)) {
        const std::optional<int> layer = shadowFileLayer(entry.path().filename().string());
        if (layer && !g.shadows.contains(*layer)) {
            stale.push_back(entry.path());
        }
    }
    for (const fs::path& p : stale) {
        fs::remove(p, ec);
    }
}

bool shadowsUsable(const GBuffer& g, std::size_t i, int& layer) {
    for (const auto& [index, plane] : g.shadows) {
        const float s = plane[i];
        if (!(s >= 0.0f && s <= 1.0f)) {  // also NaN
            layer = index;
            return false;
        }
    }
    return true;
}

void checkShadowPlanes(const GBuffer& g, const std::string& name) {
    for (const auto& [index, plane] : g.shadows) {
        if (index < 0 || index >= static_cast<int>(limits::kMaxLayers)) {
            throw Error(name + ": shadow plane of layer " + std::to_string(index) + " (layers are 0 to " +
                        std::to_string(limits::kMaxLayers - 1) + ")");
        }
        if (plane.size() != g.pixelCount()) {
            throw Error(name + ": G-buffer plane " + shadowChannelName(index) + " holds " +
                        std::to_string(plane.size()) + " values, expected " + std::to_string(g.pixelCount()));
        }
    }
}

}  // namespace primshade::image::detail
