// The GL programs: compiling, linking and caching them, and the source of each (the embedded
// GLSL with its defines and the generated prelude, prelude.hpp).
#include "programs.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <string>
#include <type_traits>
#include <vector>

#include "prelude.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/stopwatch.hpp"
#include "shader_sources.hpp"

namespace primshade::gl::detail {

namespace {

std::string firstLine(const std::string& log) {
    const auto end = log.find_first_of("\r\n");
    std::string line = log.substr(0, end);
    return line.empty() ? std::string("(no info log)") : line;
}

// The info log of a shader or program (getiv/getLog: glGetShaderiv and glGetShaderInfoLog,
// or the program pair).
template <typename GetIv, typename GetLog>
std::string infoLog(GLuint object, GetIv getiv, GetLog getLog) {
    GLint logLen = 0;
    getiv(object, GL_INFO_LOG_LENGTH, &logLen);
    std::string log(static_cast<std::size_t>(std::max(logLen, 1)), '\0');
    getLog(object, logLen, nullptr, log.data());
    log.resize(std::char_traits<char>::length(log.data()));  // up to the NUL GL writes
    return log;
}

GLuint compileShader(GLenum stage, std::string_view name, std::string_view defines) {
    const std::string text = shaderText(name, defines);
    const GLuint shader = glCreateShader(stage);
    const char* src = text.c_str();
    const GLint len = static_cast<GLint>(text.size());
    glShaderSource(shader, 1, &src, &len);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        const std::string log = infoLog(shader, glGetShaderiv, glGetShaderInfoLog);
        glDeleteShader(shader);
        throw Error("GL shader " + std::string(name) + " does not compile: " + firstLine(log));
    }
    return shader;
}

GLuint linkProgram(std::string_view vert, std::string_view frag, std::string_view defines = {}) {
    const GLuint vs = compileShader(GL_VERTEX_SHADER, vert, defines);
    GLuint fs = 0;
    try {
        fs = compileShader(GL_FRAGMENT_SHADER, frag, defines);
    } catch (...) {
        glDeleteShader(vs);
        throw;
    }
    const GLuint program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, fs);
    glLinkProgram(program);
    glDetachShader(program, vs);
    glDetachShader(program, fs);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = GL_FALSE;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
        const std::string log = infoLog(program, glGetProgramiv, glGetProgramInfoLog);
        glDeleteProgram(program);
        throw Error("GL program " + std::string(vert) + " + " + std::string(frag) +
                    " does not link: " + firstLine(log));
    }
    return program;
}

}  // namespace

std::string shaderText(std::string_view name, std::string_view defines) {
    for (const ShaderSource& s : shaderSources()) {
        if (s.name == name) {
            std::string text(s.text);
            if (const auto marker = text.find(kPreludeMarker); marker != std::string::npos) {
                text.replace(marker, kPreludeMarker.size(), glslPrelude());
            }
            if (!defines.empty()) {
                const auto eol = text.find('\n');
                text.insert(eol == std::string::npos ? text.size() : eol + 1, defines);
            }
            return text;
        }
    }
    throw Error("no embedded shader named " + std::string(name));
}

void ensurePrograms(ProgramCache& cache) {
    if (cache.compiled) {
        return;
    }
    // Only what every pass needs to know; each program compiles on its first use (a frame
    // compiles what it draws: a CPU-shaded frame with anti-aliased silhouettes never builds
    // the one-sample G-buffer or the screen-curvature program).
    GLint maxBlock = 0;
    glGetIntegerv(GL_MAX_UNIFORM_BLOCK_SIZE, &maxBlock);
    cache.uniformBlocksFit = maxBlock >= 65536;
    cache.compiled = true;
}

namespace {

// `slot`'s program, linked on first use; the link time goes to cache.compileMs.
GLuint linkedOnFirstUse(ProgramCache& cache, GLuint& slot, const char* vertex, const char* fragment) {
    if (slot == 0) {
        const auto start = SteadyClock::now();
        slot = linkProgram(vertex, fragment);
        cache.compileMs += msSince(start);
    }
    return slot;
}

}  // namespace

GLuint gbufferProgram(ProgramCache& cache) {
    return linkedOnFirstUse(cache, cache.gbuffer, "gbuffer.vert.glsl", "gbuffer.frag.glsl");
}

GLuint screenCurvatureProgram(ProgramCache& cache) {
    return linkedOnFirstUse(cache, cache.screenCurvature, "fullscreen.vert.glsl", "screen_curvature.frag.glsl");
}

GLuint depthProgram(ProgramCache& cache) {
    return linkedOnFirstUse(cache, cache.viewDepth, "gbuffer.vert.glsl", "view_depth.frag.glsl");
}

GLuint displayProgram(ProgramCache& cache) {
    if (cache.display == 0) {
        cache.display = linkProgram("fullscreen.vert.glsl", "display.frag.glsl");
    }
    return cache.display;
}

void ensureCoveragePrograms(ProgramCache& cache, CoverageSource source) {
    if (source == CoverageSource::None) {
        return;
    }
    const bool counts = source == CoverageSource::Counts;
    const std::string countsDefine = counts ? "#define PRIMSHADE_COVERAGE_COUNTS 1\n" : "";
    if (!counts && cache.coverage == 0) {
        cache.coverage = linkProgram("gbuffer.vert.glsl", "coverage.frag.glsl");
    }
    GLuint& gbuffer = cache.gbufferCoverage[counts ? 1 : 0];
    if (gbuffer == 0) {
        gbuffer =
            linkProgram("gbuffer.vert.glsl", "gbuffer.frag.glsl", "#define PRIMSHADE_COVERAGE 1\n" + countsDefine);
    }
    GLuint& fill = cache.coverageFill[counts ? 1 : 0];
    if (fill == 0) {  // the counts' rim pass draws the rim pixels as points
        fill = linkProgram(counts ? "rim_points.vert.glsl" : "fullscreen.vert.glsl", "coverage_fill.frag.glsl",
                           countsDefine);
    }
}

void ensureShadowPrograms(ProgramCache& cache) {
    if (cache.shadowDepth == 0) {
        cache.shadowDepth = linkProgram("shadow_depth.vert.glsl", "shadow_depth.frag.glsl");
    }
}

GLuint shadowResolveProgram(ProgramCache& cache, int channels, unsigned softChannels) {
    GLuint& program = cache.shadowResolve[channels * 16 + static_cast<int>(softChannels & 15u)];
    if (program == 0) {
        program = linkProgram("fullscreen.vert.glsl", "shadow_resolve.frag.glsl",
                              "#define PRIMSHADE_SHADOW_CHANNELS " + std::to_string(channels) +
                                  "\n#define PRIMSHADE_SHADOW_SOFT " + std::to_string(softChannels & 15u) + "\n");
    }
    return program;
}

int shadowProgramIndex(const FrameUniforms& frame, const ShadowSource& shadows) {
    if (!castsShadows(frame)) {
        return 0;
    }
    if (shadows.kind == ShadowSource::Kind::Amounts) {
        return 1;
    }
    return shadows.softSlots == 0 ? 2 : 3;
}

namespace {

// The #define lines of a frame's shadows (shadowProgramIndex's variant); softSlots and the
// slots' lookup entries as constants (the specialized program) or the uniforms
// uShadowSoftSlots and uShadowEntry.
std::string shadowDefines(const FrameUniforms& frame, const ShadowSource& shadows, bool constantSoftSlots) {
    const int index = shadowProgramIndex(frame, shadows);
    std::string d = index > 0 ? "#define PRIMSHADE_SHADOWS 1\n" : "";
    if (index >= 2) {
        d += "#define PRIMSHADE_SHADOW_MAPS 1\n";
        if (index == 2 || constantSoftSlots) {
            d += "#define PRIMSHADE_SHADOW_SOFT_SLOTS " + std::to_string(shadows.softSlots) + "u\n";
        }
        if (constantSoftSlots && !shadows.entries.empty()) {
            d += "#define PRIMSHADE_SHADOW_ENTRIES " + shadows.entries + "\n";
        }
    }
    return d;
}

}  // namespace

bool castsShadows(const FrameUniforms& frame) {
    return std::any_of(frame.layers.begin(), frame.layers.end(),
                       [](const LayerUniforms& L) { return L.shadowSlot >= 0 && L.shadowStrength != 0.0f; });
}

void ensureAlbedoPrograms(ProgramCache& cache, CoverageSource source) {
    const std::string albedo = "#define PRIMSHADE_ALBEDO 1\n";
    if (cache.gbufferAlbedo[0] == 0) {
        cache.gbufferAlbedo[0] = linkProgram("gbuffer.vert.glsl", "gbuffer.frag.glsl", albedo);
    }
    if (source == CoverageSource::None) {
        return;
    }
    ensureCoveragePrograms(cache, source);
    const bool counts = source == CoverageSource::Counts;
    const std::string countsDefine = counts ? "#define PRIMSHADE_COVERAGE_COUNTS 1\n" : "";
    GLuint& gbuffer = cache.gbufferAlbedo[static_cast<int>(source)];
    if (gbuffer == 0) {
        gbuffer = linkProgram("gbuffer.vert.glsl", "gbuffer.frag.glsl",
                              albedo + "#define PRIMSHADE_COVERAGE 1\n" + countsDefine);
    }
    GLuint& fill = cache.coverageFillAlbedo[counts ? 1 : 0];
    if (fill == 0) {
        fill = linkProgram(counts ? "rim_points.vert.glsl" : "fullscreen.vert.glsl", "coverage_fill.frag.glsl",
                           albedo + countsDefine);
    }
}

void uploadFrameBlocks(ShadingProgram kind, const FrameUniforms& frame, GLuint program, const GLuint* buffers) {
    // FrameUniforms::layers and ::stops as they are (std430 bytes; std140 reads them
    // the same); the uniform blocks are always uploaded whole.
    const bool storage = kind == ShadingProgram::Storage;
    const GLenum target = storage ? GL_SHADER_STORAGE_BUFFER : GL_UNIFORM_BUFFER;
    // A block of `uniformCount` entries (at least one in a storage buffer), `values` first.
    const auto upload = [storage](GLuint buffer, const auto& values, std::size_t uniformCount) {
        const std::size_t entry = sizeof(values[0]);
        const std::size_t bytes = (storage ? std::max<std::size_t>(values.size(), 1) : uniformCount) * entry;
        glNamedBufferData(buffer, static_cast<GLsizeiptr>(bytes), nullptr, GL_STREAM_DRAW);
        glNamedBufferSubData(buffer, 0, static_cast<GLsizeiptr>(values.size() * entry), values.data());
    };
    upload(buffers[0], frame.layers, kMaxUniformLayers);
    upload(buffers[1], frame.stops, kMaxUniformStops);
    // Per-pixel curves and keys (SPEC §6), bound even when empty (the blocks are declared).
    upload(buffers[2], frame.curves, kMaxUniformCurves);
    upload(buffers[3], frame.keys, kMaxUniformKeys);
    glBindBufferBase(target, 0, buffers[0]);
    glBindBufferBase(target, 1, buffers[1]);
    glBindBufferBase(target, 2, buffers[2]);
    glBindBufferBase(target, 3, buffers[3]);
    glUniform1i(glGetUniformLocation(program, "uLayerCount"), static_cast<GLint>(frame.layers.size()));
}

bool canSpecialize(const FrameUniforms& frame) {
    return frame.layers.size() <= kMaxSpecializedLayers && frame.stops.size() <= kMaxSpecializedStops &&
           frame.keys.size() <= kMaxSpecializedKeys;
}

ShadingProgram usableProgram(const ProgramCache& cache, ShadingProgram asked, const FrameUniforms& frame) {
    if (asked == ShadingProgram::Specialized && !canSpecialize(frame)) {
        asked = ShadingProgram::Uniform;
    }
    if (asked == ShadingProgram::Uniform &&
        (!cache.uniformBlocksFit || frame.layers.size() > kMaxUniformLayers || frame.stops.size() > kMaxUniformStops ||
         frame.curves.size() > kMaxUniformCurves || frame.keys.size() > kMaxUniformKeys)) {
        asked = ShadingProgram::Storage;
    }
    return asked;
}

std::string specializedConstants(const FrameUniforms& frame, std::string_view separator) {
    // GLSL arrays cannot be empty: a frame without layers or stops gets one unused zero entry.
    std::string d = "const int uLayerCount = " + std::to_string(frame.layers.size()) + ";";
    // Every array as GLSL constructors of the structs' generated declarations (prelude.hpp).
    const auto appendArray = [&](const GlslStruct& type, const char* name, const auto& items) {
        using Item = typename std::decay_t<decltype(items)>::value_type;
        const Item none{};
        const std::size_t count = std::max<std::size_t>(items.size(), 1);
        d += separator;
        d += "const " + std::string(type.name) + " " + name + "[" + std::to_string(count) + "] = " + type.name + "[](";
        for (std::size_t i = 0; i < count; ++i) {
            d += i == 0 ? "" : ",";
            d += separator;
            d += separator.empty() || separator == " " ? "" : "    ";
            appendConstructor(d, type, i < items.size() ? &items[i] : &none);
        }
        d += ");";
    };
    appendArray(layerUniformsStruct(), "layers", frame.layers);
    appendArray(rampStopStruct(), "stops", frame.stops);
    // Per-pixel curves and their keys (SPEC §6).
    appendArray(curveStruct(), "curves", frame.curves);
    appendArray(curveKeyStruct(), "keys", frame.keys);
    return d;
}

std::string specializedDefines(const FrameUniforms& frame, bool smooth, const ShadowSource& shadows) {
    std::string d = "#define PRIMSHADE_SPECIALIZED " + specializedConstants(frame, " ") + "\n#define PRIMSHADE_LAYERS";
    for (std::size_t i = 0; i < frame.layers.size(); ++i) {
        d += " PRIMSHADE_LAYER(" + std::to_string(i) + ")";
    }
    d += "\n";
    if (smooth) {
        d += "#define PRIMSHADE_SMOOTH 1\n";
    }
    d += shadowDefines(frame, shadows, true);
    return d;
}

GLuint shadeProgram(ProgramCache& cache, ShadingProgram kind, const FrameUniforms& frame, bool smooth,
                    double* compileMs, bool materialStyles, const ShadowSource& shadows) {
    const std::string styles = materialStyles ? "#define PRIMSHADE_MATERIAL_STYLES 1\n" : "";
    const auto start = SteadyClock::now();
    const auto addTime = [&] {
        if (compileMs) {
            *compileMs += msSince(start);
        }
    };
    if (kind != ShadingProgram::Specialized) {
        const int storage = kind == ShadingProgram::Storage ? 1 : 0;
        const int shadowIndex = shadowProgramIndex(frame, shadows);
        GLuint& program = cache.shade[storage][smooth ? 1 : 0][materialStyles ? 1 : 0][shadowIndex];
        if (program == 0) {
            std::string defines = storage != 0 ? "#define PRIMSHADE_STORAGE_BUFFERS 1\n" : "";
            defines += smooth ? "#define PRIMSHADE_SMOOTH 1\n" : "";
            defines += styles;
            // maps, hard only: softSlots 0 as a constant; with soft lights: the uniform.
            defines +=
                shadowDefines(frame, shadowIndex == 2 ? ShadowSource{ShadowSource::Kind::Maps, 0, {}} : shadows, false);
            program = linkProgram("fullscreen.vert.glsl", "shade.frag.glsl", defines);
            addTime();
        }
        return program;
    }
    std::string defines = specializedDefines(frame, smooth, shadows) + styles;
    ++cache.useClock;
    for (ProgramCache::Specialized& s : cache.specialized) {
        if (s.defines == defines) {
            s.lastUse = cache.useClock;
            return s.program;
        }
    }
    const GLuint program = linkProgram("fullscreen.vert.glsl", "shade.frag.glsl", defines);
    if (cache.specialized.size() >= kMaxSpecializedPrograms) {
        auto oldest = std::min_element(cache.specialized.begin(), cache.specialized.end(),
                                       [](const auto& a, const auto& b) { return a.lastUse < b.lastUse; });
        glDeleteProgram(oldest->program);
        cache.specialized.erase(oldest);
    }
    cache.specialized.push_back({std::move(defines), program, cache.useClock});
    addTime();
    return program;
}

}  // namespace primshade::gl::detail
