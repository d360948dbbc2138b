#include "programs.hpp"

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "primshade/core/error.hpp"
#include "shader_sources.hpp"

namespace primshade::gl::detail {

namespace {

std::string firstLine(const std::string& log) {
    const auto end = log.find_first_of("\r\n");
    std::string line = log.substr(0, end);
    return line.empty() ? std::string("(no info log)") : line;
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
        GLint logLen = 0;
        glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &logLen);
        std::string log(static_cast<std::size_t>(std::max(logLen, 1)), '\0');
        glGetShaderInfoLog(shader, logLen, nullptr, log.data());
        log.resize(std::char_traits<char>::length(log.data()));  // up to the NUL GL writes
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
        GLint logLen = 0;
        glGetProgramiv(program, GL_INFO_LOG_LENGTH, &logLen);
        std::string log(static_cast<std::size_t>(std::max(logLen, 1)), '\0');
        glGetProgramInfoLog(program, logLen, nullptr, log.data());
        log.resize(std::char_traits<char>::length(log.data()));  // up to the NUL GL writes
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
    const auto start = std::chrono::steady_clock::now();
    std::vector<GLuint> made;
    try {
        cache.gbuffer = linkProgram("gbuffer.vert.glsl", "gbuffer.frag.glsl");
        made.push_back(cache.gbuffer);
        cache.screenCurvature = linkProgram("fullscreen.vert.glsl", "screen_curvature.frag.glsl");
        made.push_back(cache.screenCurvature);
        GLint maxBlock = 0;
        glGetIntegerv(GL_MAX_UNIFORM_BLOCK_SIZE, &maxBlock);
        for (int storage = 0; storage < 2; ++storage) {
            if (storage == 0 && maxBlock < 65536) {
                continue;
            }
            for (int smooth = 0; smooth < 2; ++smooth) {
                std::string defines;
                defines += storage != 0 ? "#define PRIMSHADE_STORAGE_BUFFERS 1\n" : "";
                defines += smooth != 0 ? "#define PRIMSHADE_SMOOTH 1\n" : "";
                cache.shade[storage][smooth] = linkProgram("fullscreen.vert.glsl", "shade.frag.glsl", defines);
                made.push_back(cache.shade[storage][smooth]);
            }
        }
    } catch (...) {
        for (GLuint p : made) {
            glDeleteProgram(p);
        }
        cache = ProgramCache{};
        throw;
    }
    cache.compileMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    cache.compiled = true;
}

}  // namespace primshade::gl::detail
