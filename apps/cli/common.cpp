#include "apps/cli/common.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <system_error>

#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/core/presets.hpp"

namespace primshade::cli {

namespace fs = std::filesystem;

image::ImageFormat outputFormat(const fs::path& path) {
    try {
        return image::formatFor(path);
    } catch (const Error& e) {
        throw UsageError(e.what());
    }
}

image::AovFormat aovFormatArg(const std::string& aovDir, const std::string& aovFormat) {
    if (aovFormat != "pfm" && aovDir.empty()) {
        throw UsageError("--aov-format " + aovFormat + " is the format of --aov-dir's files: give --aov-dir DIR");
    }
    return aovFormat == "exr" ? image::AovFormat::Exr : image::AovFormat::Pfm;
}

void checkQuality(bool given, std::optional<image::ImageFormat> format) {
    if (given && format != image::ImageFormat::Jpeg) {
        throw UsageError("--quality is the JPEG quality: give an output name ending in .jpg");
    }
}

Style loadStyleArg(const std::string& arg) {
    try {
        return loadStyleOrPreset(arg);
    } catch (const UnknownPresetError& e) {
        throw UsageError(e.what());
    }
}

void checkDistinctOutputs(const fs::path& output, const std::string& gbufferOut, const std::string& aovDir,
                          image::AovFormat aovFormat) {
    const auto canonical = [](const fs::path& p) {
        std::error_code ec;
        const fs::path c = fs::weakly_canonical(resolveOutputPath(p), ec);
        return ec ? fs::absolute(p) : c;
    };
    const fs::path out = canonical(output);
    if (!gbufferOut.empty() && canonical(gbufferOut) == out) {
        throw UsageError("-o and --gbuffer-out name the same file " + output.string());
    }
    if (aovDir.empty()) {
        return;
    }
    const fs::path dir = canonical(aovDir);
    const auto check = [&](const fs::path& p, const char* option) {
        const fs::path c = canonical(p);
        if (c.parent_path() == dir && image::isAovFileName(c.filename().string(), aovFormat)) {
            throw UsageError(std::string(option) + " " + p.string() + " is also an AOV file of --aov-dir " + aovDir);
        }
    };
    check(output, "-o");
    if (!gbufferOut.empty()) {
        check(gbufferOut, "--gbuffer-out");
    }
}

render::SceneSource openScene(const std::vector<std::string>& meshes, render::SceneUp up,
                              std::optional<double> creaseAngle, bool flat) {
    geometry::ImportOptions options;
    if (flat) {
        options.creaseAngleDeg = 0.0;
    } else if (creaseAngle) {
        options.creaseAngleDeg = *creaseAngle;
    }
    return render::SceneSource(meshes, options, up,
                               [](const std::string& w) { std::cerr << "primshade: warning: " << w << "\n"; });
}

void checkTime(double time) {
    if (!std::isfinite(time)) {
        throw UsageError("--time must be a finite number of seconds");
    }
}

UsageError usageError(const render::SettingError& e) {
    std::string option = e.setting();
    std::replace(option.begin(), option.end(), '_', '-');
    std::string what = e.what();
    what = "--" + option + what.substr(std::min(what.size(), e.setting().size()));
    if (const auto at = what.find(" with samples "); at != std::string::npos) {
        what.replace(at, 14, " with --samples ");  // the pixel budget names both options
    }
    return UsageError(what);
}

}  // namespace primshade::cli
