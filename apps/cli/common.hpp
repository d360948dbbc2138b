// What the CLI's commands share: the exit-code mapping of library errors (UsageError for
// misuse), the style argument, output names and their formats, and the --timings clock.
#pragma once

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "apps/cli/args.hpp"
#include "primshade/core/stopwatch.hpp"
#include "primshade/core/style.hpp"
#include "primshade/image/format.hpp"
#include "primshade/render/scene_source.hpp"
#include "primshade/render/validate.hpp"

namespace primshade::cli {

inline constexpr std::string_view kBuiltin = "builtin:";

// -s: a style file or builtin:<preset>; an unknown preset is misuse.
Style loadStyleArg(const std::string& arg);

// The image format of an output name: a usage error for a folder or an unknown extension.
image::ImageFormat outputFormat(const std::filesystem::path& path);
// --aov-format (pfm or exr); misuse without --aov-dir.
image::AovFormat aovFormatArg(const std::string& aovDir, const std::string& aovFormat);
// --quality applies to JPEG: anything else is misuse (it would be ignored).
void checkQuality(bool given, std::optional<image::ImageFormat> format);

// The same file named by two outputs (-o, --gbuffer-out, an AOV in --aov-dir) is misuse:
// one would silently replace the other. Paths are compared after following links.
void checkDistinctOutputs(const std::filesystem::path& output, const std::string& gbufferOut, const std::string& aovDir,
                          image::AovFormat aovFormat);

// The scene of the mesh arguments of `render` and `export gltf`: --flat or --crease-angle
// for the normals, --up for the axis, the import's warnings on stderr.
render::SceneSource openScene(const std::vector<std::string>& meshes, render::SceneUp up,
                              std::optional<double> creaseAngle, bool flat);

// --time: a finite number of seconds.
void checkTime(double time);

// validate(RenderSettings)'s error as the command line's misuse, naming the option
// ("fov 175: ..." becomes "--fov 175: ...").
UsageError usageError(const render::SettingError& e);

// Wall-clock stages of one command, printed with --timings.
class StageClock {
public:
    void mark(const char* stage) {
        const auto now = SteadyClock::now();
        stages_.emplace_back(stage, std::chrono::duration<double, std::milli>(now - last_).count());
        last_ = now;
    }
    double totalMs() const { return msSince(start_); }
    std::string report() const {
        std::string s;
        char buf[64];
        for (const auto& [name, ms] : stages_) {
            std::snprintf(buf, sizeof buf, "%s%s %.1f ms", s.empty() ? "" : ", ", name, ms);
            s += buf;
        }
        return s;
    }

private:
    SteadyClock::time_point start_ = SteadyClock::now();
    SteadyClock::time_point last_ = start_;
    std::vector<std::pair<const char*, double>> stages_;
};

}  // namespace primshade::cli
