// The GL programs of primshade::gl, compiled once per context (internal).
#pragma once

#include <epoxy/gl.h>

#include <string_view>

namespace primshade::gl::detail {

struct ProgramCache {
    bool compiled = false;
    GLuint gbuffer = 0;          // gbuffer.vert + gbuffer.frag
    GLuint screenCurvature = 0;  // fullscreen.vert + screen_curvature.frag
    GLuint shade = 0;            // fullscreen.vert + shade.frag
    GLuint shadeSmooth = 0;      // the same with PRIMSHADE_SMOOTH (SPEC §4b)
    double compileMs = 0;        // wall time of the compilation, milliseconds
};

// Compiles and links every program into `cache` unless it already holds them. Needs the
// cache's context current. Throws primshade::Error naming the shader and the first line
// of the info log.
void ensurePrograms(ProgramCache& cache);

// The embedded source of `name` with `defines` ("#define X 1\n" lines) inserted after
// its #version line. Throws Error for an unknown name.
std::string shaderText(std::string_view name, std::string_view defines = {});

}  // namespace primshade::gl::detail
