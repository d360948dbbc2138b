// The GL programs of primshade::gl, compiled once per context (internal).
#pragma once

#include <epoxy/gl.h>

#include <string_view>

namespace primshade::gl::detail {

struct ProgramCache {
    bool compiled = false;
    GLuint gbuffer = 0;          // gbuffer.vert + gbuffer.frag
    GLuint screenCurvature = 0;  // fullscreen.vert + screen_curvature.frag
    // fullscreen.vert + shade.frag: [storage][smooth], storage = PRIMSHADE_STORAGE_BUFFERS
    // (layers and stops in shader storage buffers; else uniform blocks), smooth =
    // PRIMSHADE_SMOOTH (SPEC §4b). The uniform-block programs are 0 where the context's
    // GL_MAX_UNIFORM_BLOCK_SIZE is below their 64 KiB.
    GLuint shade[2][2] = {{0, 0}, {0, 0}};
    double compileMs = 0;  // wall time of the compilation, milliseconds
};

// Compiles and links every program into `cache` unless it already holds them. Needs the
// cache's context current. Throws primshade::Error naming the shader and the first line
// of the info log.
void ensurePrograms(ProgramCache& cache);

// The embedded source of `name` with `defines` ("#define X 1\n" lines) inserted after
// its #version line. Throws Error for an unknown name.
std::string shaderText(std::string_view name, std::string_view defines = {});

}  // namespace primshade::gl::detail
