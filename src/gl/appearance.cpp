// The appearance of the renderer's mesh on the GPU (appearance.hpp; SPEC §4c).
#include "appearance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>

namespace primshade::gl::detail {

namespace {

void upload(GLuint buffer, const void* data, std::size_t bytes) {
    // A zero-sized store is valid GL; keep at least 4 bytes so the binding is usable.
    static const float dummy = 0.0f;
    glNamedBufferData(buffer, static_cast<GLsizeiptr>(std::max<std::size_t>(bytes, 4)), bytes > 0 ? data : &dummy,
                      GL_STATIC_DRAW);
}

}  // namespace

MaterialOrder materialOrder(const geometry::Mesh& mesh) {
    const std::size_t n = mesh.vertexCount();
    const std::size_t count = std::max<std::size_t>(mesh.materials.size(), 1);
    const std::size_t tris = mesh.triangleCount();
    const auto materialOf = [&](std::size_t t) {
        return mesh.materialIds.size() == n ? std::min<std::uint32_t>(mesh.materialIds[mesh.indices[3 * t]],
                                                                      static_cast<std::uint32_t>(count - 1))
                                            : 0u;
    };
    MaterialOrder order;
    order.first.assign(count + 1, 0);
    for (std::size_t t = 0; t < tris; ++t) {
        ++order.first[materialOf(t) + 1];
    }
    for (std::size_t i = 0; i < count; ++i) {
        order.first[i + 1] += order.first[i];
    }
    order.indices.resize(3 * tris);
    std::vector<std::size_t> next(order.first.begin(), order.first.end() - 1);
    for (std::size_t t = 0; t < tris; ++t) {
        const std::size_t at = 3 * next[materialOf(t)]++;
        std::copy_n(&mesh.indices[3 * t], 3, &order.indices[at]);
    }
    return order;
}

void MeshAppearance::set(const geometry::Mesh& mesh, GLuint vao, GLuint indexBuffer) {
    release();
    active_ = mesh.hasAppearance();
    for (GLuint i = 4; i < 6; ++i) {
        glDisableVertexArrayAttrib(vao, i);
    }
    for (const geometry::MeshMaterial& mat : mesh.materials) {
        names_.push_back(mat.name);  // the G-buffer names them with or without an appearance
    }
    if (!active_) {
        return;
    }
    const std::size_t n = mesh.vertexCount();
    glCreateBuffers(2, buffers_);
    const bool colored = mesh.colors.size() == 4 * n;
    const bool textured = mesh.uvs.size() == 2 * n;
    upload(buffers_[0], mesh.colors.data(), colored ? 4 * n * sizeof(float) : 0);
    upload(buffers_[1], mesh.uvs.data(), textured ? 2 * n * sizeof(float) : 0);
    // Absent: the attribute's constant value (white, uv 0).
    if (colored) {
        glVertexArrayVertexBuffer(vao, 4, buffers_[0], 0, 4 * sizeof(float));
        glVertexArrayAttribFormat(vao, 4, 4, GL_FLOAT, GL_FALSE, 0);
        glVertexArrayAttribBinding(vao, 4, 4);
        glEnableVertexArrayAttrib(vao, 4);
    }
    if (textured) {
        glVertexArrayVertexBuffer(vao, 5, buffers_[1], 0, 2 * sizeof(float));
        glVertexArrayAttribFormat(vao, 5, 2, GL_FLOAT, GL_FALSE, 0);
        glVertexArrayAttribBinding(vao, 5, 5);
        glEnableVertexArrayAttrib(vao, 5);
    }
    // Textures, each once per role it has.
    std::vector<GLuint> srgb(mesh.textures.size(), 0), linear(mesh.textures.size(), 0);
    GLint maxSize = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
    const auto texture = [&](std::int32_t index, bool isSrgb) -> GLuint {
        if (index < 0 || static_cast<std::size_t>(index) >= mesh.textures.size()) {
            return 0;
        }
        GLuint& t = (isSrgb ? srgb : linear)[static_cast<std::size_t>(index)];
        const geometry::MeshTexture& img = mesh.textures[static_cast<std::size_t>(index)];
        if (t != 0 || img.width > maxSize || img.height > maxSize) {
            return t;  // beyond this context's textures: shown without it
        }
        const int levels = 1 + static_cast<int>(std::floor(std::log2(std::max(img.width, img.height))));
        glCreateTextures(GL_TEXTURE_2D, 1, &t);
        glTextureStorage2D(t, levels, isSrgb ? GL_SRGB8_ALPHA8 : GL_RGBA8, img.width, img.height);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
        glTextureSubImage2D(t, 0, 0, 0, img.width, img.height, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
        glGenerateTextureMipmap(t);
        glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);  // trilinear
        glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTextureParameteri(t, GL_TEXTURE_WRAP_S, GL_REPEAT);
        glTextureParameteri(t, GL_TEXTURE_WRAP_T, GL_REPEAT);
        textures_.push_back(t);
        return t;
    };
    const std::size_t count = std::max<std::size_t>(mesh.materials.size(), 1);
    materials_.resize(count);
    for (std::size_t i = 0; i < mesh.materials.size(); ++i) {
        const geometry::MeshMaterial& mat = mesh.materials[i];
        std::copy(std::begin(mat.baseColor), std::end(mat.baseColor), materials_[i].baseColor);
        materials_[i].baseTexture = textured ? texture(mat.baseColorTexture, true) : 0;
        materials_[i].normalTexture = textured ? texture(mat.normalTexture, false) : 0;
    }
    const MaterialOrder order = materialOrder(mesh);
    const std::vector<std::size_t>& perMaterial = order.first;
    upload(indexBuffer, order.indices.data(), order.indices.size() * sizeof(std::uint32_t));
    for (std::size_t i = 0; i < count; ++i) {
        if (perMaterial[i + 1] > perMaterial[i]) {
            runs_.push_back({static_cast<std::uint32_t>(i), static_cast<GLsizei>(3 * perMaterial[i]),
                             static_cast<GLsizei>(3 * (perMaterial[i + 1] - perMaterial[i]))});
        }
    }
}

void MeshAppearance::draw(GLuint program, bool normalMaps) const {
    glVertexAttrib4f(4, 1, 1, 1, 1);  // the values of absent colours and UVs
    glVertexAttrib2f(5, 0, 0);
    const GLint baseColor = glGetUniformLocation(program, "uBaseColor");
    const GLint hasBase = glGetUniformLocation(program, "uHasBaseTexture");
    const GLint hasNormal = glGetUniformLocation(program, "uHasNormalMap");
    const GLint index = glGetUniformLocation(program, "uMaterialIndex");
    for (const DrawRun& run : runs_) {
        const Material& mat = materials_[run.material];
        glUniform4fv(baseColor, 1, mat.baseColor);
        glUniform1i(hasBase, mat.baseTexture != 0 ? 1 : 0);
        glUniform1i(hasNormal, normalMaps && mat.normalTexture != 0 ? 1 : 0);
        glUniform1f(index, static_cast<float>(run.material));
        glBindTextureUnit(5, mat.baseTexture);
        glBindTextureUnit(6, mat.normalTexture);
        glDrawElements(GL_TRIANGLES, run.count, GL_UNSIGNED_INT,
                       // NOLINTNEXTLINE(performance-no-int-to-ptr): GL takes the byte offset as a pointer
                       reinterpret_cast<const void*>(static_cast<std::uintptr_t>(run.first) * sizeof(std::uint32_t)));
    }
    glBindTextureUnit(5, 0);
    glBindTextureUnit(6, 0);
}

void MeshAppearance::release() {
    if (!textures_.empty()) {
        glDeleteTextures(static_cast<GLsizei>(textures_.size()), textures_.data());
    }
    if (buffers_[0] != 0) {
        glDeleteBuffers(2, buffers_);
        buffers_[0] = buffers_[1] = 0;
    }
    textures_.clear();
    materials_.clear();
    runs_.clear();
    names_.clear();
    active_ = false;
}

}  // namespace primshade::gl::detail
