// The GLSL files of src/shaders, embedded at build time by embed_shaders.cmake with their
// `#include "..."` lines expanded (internal to primshade::gl).
#pragma once

#include <string_view>
#include <vector>

namespace primshade::gl::detail {

struct ShaderSource {
    std::string_view name;  // file name in src/shaders, e.g. "shade.frag.glsl"
    std::string_view text;  // expanded source, starting with its #version line
};

const std::vector<ShaderSource>& shaderSources();

}  // namespace primshade::gl::detail
