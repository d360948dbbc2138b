// The editor's `primshade render` command line (include/primshade/editor/command_line.hpp).
#include "primshade/editor/command_line.hpp"

#include <array>
#include <charconv>
#include <system_error>

#include "primshade/core/presets.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/editor/export.hpp"

namespace primshade::editor {

namespace fs = std::filesystem;

std::string shortestNumber(double value) {
    if (value == 0.0) {
        return "0";  // and -0
    }
    std::array<char, 32> buf{};
    const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), value);
    return ec == std::errc() ? std::string(buf.data(), end) : std::string("nan");
}

std::string shellQuote(const std::string& text) {
    static constexpr std::string_view kPlain =
        "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+./:,=@%^";
    if (!text.empty() && text.find_first_not_of(kPlain) == std::string::npos) {
        return text;
    }
    std::string out = "'";
    for (const char c : text) {
        if (c == '\'') {
            out += "'\\''";
        } else {
            out += c;
        }
    }
    return out + "'";
}

std::string renderCommandLine(const RenderCommand& c) {
    std::vector<std::string> words = {"primshade", "render"};
    for (const std::string& m : c.meshes) {
        words.push_back(shellQuote(m));
    }
    words.insert(words.end(), {"-s", shellQuote(c.style), "--size"});
    words.push_back(std::to_string(c.width).append("x").append(std::to_string(c.height)));
    words.emplace_back("--camera");
    words.push_back(shortestNumber(c.camera.azimuthDeg)
                        .append(",")
                        .append(shortestNumber(c.camera.elevationDeg))
                        .append(",")
                        .append(c.camera.distanceRadii ? shortestNumber(*c.camera.distanceRadii) : "auto"));
    words.emplace_back("--pan");
    words.push_back(shortestNumber(c.pan[0])
                        .append(",")
                        .append(shortestNumber(c.pan[1]))
                        .append(",")
                        .append(shortestNumber(c.pan[2])));
    if (c.camera.orthographic) {
        words.emplace_back("--ortho");
    } else if (c.camera.fovYDeg != OrbitParams{}.fovYDeg) {
        words.insert(words.end(), {"--fov", shortestNumber(c.camera.fovYDeg)});
    }
    if (!c.up.empty()) {
        words.insert(words.end(), {"--up", c.up});
    }
    if (c.samples != 1) {
        words.insert(words.end(), {"--samples", std::to_string(c.samples)});
    }
    if (!c.smooth) {
        words.emplace_back("--no-smooth");
    }
    if (!c.normalMaps) {
        words.emplace_back("--no-normal-maps");
    }
    if (c.time != 0.0) {
        words.insert(words.end(), {"--time", shortestNumber(c.time)});
    }
    words.insert(words.end(), {"-o", shellQuote(c.output)});
    std::string line;
    for (const std::string& w : words) {
        if (!line.empty()) {
            line.push_back(' ');
        }
        line.append(w);
    }
    return line;
}

RenderCommand renderCommandFor(const Document& doc, int width, int height, const std::string& output,
                               std::string* warning) {
    const render::RenderSettings s = renderSettingsFor(doc, width, height);
    RenderCommand c;
    c.width = width;
    c.height = height;
    c.camera = s.camera;
    c.pan = s.pan;
    // The files are read with their own up axes (`--up auto`, the CLI's default); --up only
    // where the view's "Z is up" differs from the scene's (the first file's) axis.
    const render::UpAxis sceneUp = doc.scene() != nullptr ? doc.scene()->up() : render::UpAxis::Y;
    if (s.up != sceneUp) {
        c.up.assign(1, s.up == render::UpAxis::Z ? 'z' : 'y');
    }
    c.samples = s.samples;
    c.smooth = s.smooth;
    c.normalMaps = s.normalMaps;
    c.time = s.time;
    c.output = output;
    std::string note;
    const auto addNote = [&](const std::string& text) {
        if (!note.empty()) {
            note.append("; ");
        }
        note.append(text);
    };
    const auto& sources = doc.meshSources();
    if (!sources.empty() && sources.front().rfind("builtin:", 0) == 0) {
        if (sources.front() != "builtin:scene") {
            addNote("primshade render has no " + sources.front().substr(8) +
                    ": the command renders the built-in scene");
        }
    } else {
        for (const std::string& m : sources) {
            std::error_code ec;
            const fs::path abs = fs::absolute(m, ec);
            c.meshes.push_back(ec ? m : abs.lexically_normal().string());
        }
    }
    if (!doc.untitled()) {
        std::error_code ec;
        const fs::path abs = fs::absolute(doc.stylePath(), ec);
        c.style = ec ? doc.stylePath().string() : abs.lexically_normal().string();
        if (doc.dirty()) {
            addNote("the style has unsaved changes: save it first, the command reads " + doc.displayName());
        }
    } else {
        for (const std::string& name : presetStyleNames()) {
            const auto json = presetStyleJson(name);
            if (json && parseStyle(*json, "builtin:" + name) == doc.style()) {
                c.style = "builtin:" + name;
                break;
            }
        }
        if (c.style.empty()) {
            c.style = "style.json";
            addNote("the style is untitled: save it (as style.json) first, the command reads it");
        }
    }
    if (warning != nullptr) {
        *warning = note;
    }
    return c;
}

}  // namespace primshade::editor
