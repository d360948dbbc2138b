// NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
// The appearance of the renderer's mesh on the GPU (appearance.hpp; SPEC §4c).
// NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
#include "appearance.hpp"
// NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer

// NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
#include <algorithm>
// NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
#include <cmath>
// NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
#include <cstdint>
// NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
#include <iterator>
// NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer

// NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
namespace primshade::gl::detail {
// NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer

// NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
namespace {
// NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer

// NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
void upload(GLuint buffer, const void* data, std::size_t bytes) {
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    // A zero-sized store is valid GL; keep at least 4 bytes so the binding is usable.
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    static const float dummy = 0.0f;
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    glNamedBufferData(buffer, static_cast<GLsizeiptr>(std::max<std::size_t>(bytes, 4)), bytes > 0 ? data : &dummy,
                      // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
                      GL_STATIC_DRAW);
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
}
// NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer

// NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
}  // namespace
   // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer

// NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
void MeshAppearance::set(const geometry::Mesh& mesh, GLuint vao, GLuint indexBuffer) {
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    release();
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    active_ = mesh.hasAppearance();
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    for (GLuint i = 4; i < 6; ++i) {
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glDisableVertexArrayAttrib(vao, i);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    }
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    for (const geometry::MeshMaterial& mat : mesh.materials) {
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        names_.push_back(mat.name);  // the G-buffer names them with or without an appearance
                                     // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    }
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    if (!active_) {
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        return;
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    }
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    const std::size_t n = mesh.vertexCount();
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    glCreateBuffers(2, buffers_);
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    const bool colored = mesh.colors.size() == 4 * n;
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    const bool textured = mesh.uvs.size() == 2 * n;
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    upload(buffers_[0], mesh.colors.data(), colored ? 4 * n * sizeof(float) : 0);
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    upload(buffers_[1], mesh.uvs.data(), textured ? 2 * n * sizeof(float) : 0);
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    // Absent: the attribute's constant value (white, uv 0).
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    if (colored) {
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glVertexArrayVertexBuffer(vao, 4, buffers_[0], 0, 4 * sizeof(float));
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glVertexArrayAttribFormat(vao, 4, 4, GL_FLOAT, GL_FALSE, 0);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glVertexArrayAttribBinding(vao, 4, 4);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glEnableVertexArrayAttrib(vao, 4);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    }
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    if (textured) {
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glVertexArrayVertexBuffer(vao, 5, buffers_[1], 0, 2 * sizeof(float));
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glVertexArrayAttribFormat(vao, 5, 2, GL_FLOAT, GL_FALSE, 0);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glVertexArrayAttribBinding(vao, 5, 5);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glEnableVertexArrayAttrib(vao, 5);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    }
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    // Textures, each once per role it has.
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    std::vector<GLuint> srgb(mesh.textures.size(), 0), linear(mesh.textures.size(), 0);
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    GLint maxSize = 0;
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    const auto texture = [&](std::int32_t index, bool isSrgb) -> GLuint {
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        if (index < 0 || static_cast<std::size_t>(index) >= mesh.textures.size()) {
            // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
            return 0;
            // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        }
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        GLuint& t = (isSrgb ? srgb : linear)[static_cast<std::size_t>(index)];
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        const geometry::MeshTexture& img = mesh.textures[static_cast<std::size_t>(index)];
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        if (t != 0 || img.width > maxSize || img.height > maxSize) {
            // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
            return t;  // beyond this context's textures: shown without it
                       // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        }
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        const int levels = 1 + static_cast<int>(std::floor(std::log2(std::max(img.width, img.height))));
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glCreateTextures(GL_TEXTURE_2D, 1, &t);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glTextureStorage2D(t, levels, isSrgb ? GL_SRGB8_ALPHA8 : GL_RGBA8, img.width, img.height);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glTextureSubImage2D(t, 0, 0, 0, img.width, img.height, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glGenerateTextureMipmap(t);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glTextureParameteri(t, GL_TEXTURE_MIN_FILTER,
                            GL_LINEAR_MIPMAP_LINEAR);  // trilinear
                                                       // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte
                                                       // offset as a pointer
        glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glTextureParameteri(t, GL_TEXTURE_WRAP_S, GL_REPEAT);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glTextureParameteri(t, GL_TEXTURE_WRAP_T, GL_REPEAT);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        textures_.push_back(t);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        return t;
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    };
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    const std::size_t count = std::max<std::size_t>(mesh.materials.size(), 1);
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    materials_.resize(count);
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    for (std::size_t i = 0; i < mesh.materials.size(); ++i) {
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        const geometry::MeshMaterial& mat = mesh.materials[i];
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        std::copy(std::begin(mat.baseColor), std::end(mat.baseColor), materials_[i].baseColor);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        materials_[i].baseTexture = textured ? texture(mat.baseColorTexture, true) : 0;
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        materials_[i].normalTexture = textured ? texture(mat.normalTexture, false) : 0;
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    }
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    // Triangles grouped by material (stable: each material's triangles in mesh order).
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    const std::size_t tris = mesh.triangleCount();
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    const auto materialOf = [&](std::size_t t) {
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        return mesh.materialIds.size() == n
                   ? std::min<std::uint32_t>(
                         mesh.materialIds[mesh.indices[3 * t]],
                         // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
                         static_cast<std::uint32_t>(count - 1))
                   // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
                   : 0u;
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    };
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    std::vector<std::size_t> perMaterial(count + 1, 0);
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    for (std::size_t t = 0; t < tris; ++t) {
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        ++perMaterial[materialOf(t) + 1];
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    }
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    for (std::size_t i = 0; i < count; ++i) {
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        perMaterial[i + 1] += perMaterial[i];
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    }
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    std::vector<std::uint32_t> sorted(mesh.indices.size());
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    std::vector<std::size_t> next(perMaterial.begin(), perMaterial.end() - 1);
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    for (std::size_t t = 0; t < tris; ++t) {
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        const std::size_t at = 3 * next[materialOf(t)]++;
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        std::copy_n(&mesh.indices[3 * t], 3, &sorted[at]);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    }
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    upload(indexBuffer, sorted.data(), sorted.size() * sizeof(std::uint32_t));
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    for (std::size_t i = 0; i < count; ++i) {
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        if (perMaterial[i + 1] > perMaterial[i]) {
            // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
            runs_.push_back({static_cast<std::uint32_t>(i), static_cast<GLsizei>(3 * perMaterial[i]),
                             // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
                             static_cast<GLsizei>(3 * (perMaterial[i + 1] - perMaterial[i]))});
            // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        }
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    }
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
}
// NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer

// NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
void MeshAppearance::draw(GLuint program, bool normalMaps) const {
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    glVertexAttrib4f(4, 1, 1, 1,
                     1);  // the values of absent colours and UVs
                          // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    glVertexAttrib2f(5, 0, 0);
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    const GLint baseColor = glGetUniformLocation(program, "uBaseColor");
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    const GLint hasBase = glGetUniformLocation(program, "uHasBaseTexture");
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    const GLint hasNormal = glGetUniformLocation(program, "uHasNormalMap");
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    const GLint index = glGetUniformLocation(program, "uMaterialIndex");
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    for (const DrawRun& run : runs_) {
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        const Material& mat = materials_[run.material];
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glUniform4fv(baseColor, 1, mat.baseColor);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glUniform1i(hasBase, mat.baseTexture != 0 ? 1 : 0);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glUniform1i(hasNormal, normalMaps && mat.normalTexture != 0 ? 1 : 0);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glUniform1f(index, static_cast<float>(run.material));
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glBindTextureUnit(5, mat.baseTexture);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glBindTextureUnit(6, mat.normalTexture);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glDrawElements(
            // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
            GL_TRIANGLES, run.count, GL_UNSIGNED_INT,
            // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
            reinterpret_cast<const void*>(
                // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
                static_cast<std::uintptr_t>(run.first) *
                // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
                sizeof(std::uint32_t)));
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    }
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    glBindTextureUnit(5, 0);
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    glBindTextureUnit(6, 0);
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
}
// NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer

// NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
void MeshAppearance::release() {
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    if (!textures_.empty()) {
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glDeleteTextures(static_cast<GLsizei>(textures_.size()), textures_.data());
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    }
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    if (buffers_[0] != 0) {
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        glDeleteBuffers(2, buffers_);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
        buffers_[0] = buffers_[1] = 0;
        // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    }
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    textures_.clear();
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    materials_.clear();
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    runs_.clear();
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    names_.clear();
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
    active_ = false;
    // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
}
// NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer

// NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
}  // namespace primshade::gl::detail
