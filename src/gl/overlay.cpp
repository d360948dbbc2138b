// Textures and the wireframe overlay for interactive hosts (include/primshade/gl/overlay.hpp).
#include "primshade/gl/overlay.hpp"

#include <epoxy/gl.h>

#include <array>
#include <string>

#include "primshade/core/error.hpp"
#include "primshade/gl/context.hpp"

namespace primshade::gl {

namespace {

constexpr const char* kVertex = R"(#version 450 core
layout(location = 0) in vec3 aPosition;
uniform mat4 uObjectToClip;
void main() { gl_Position = uObjectToClip * vec4(aPosition, 1.0); }
)";

constexpr const char* kFragment = R"(#version 450 core
uniform vec4 uColor;
out vec4 oColor;
void main() { oColor = uColor; }
)";

GLuint compile(GLenum stage, const char* source) {
    const GLuint s = glCreateShader(stage);
    glShaderSource(s, 1, &source, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (ok == 0) {
        std::array<char, 512> log{};
        glGetShaderInfoLog(s, static_cast<GLsizei>(log.size()), nullptr, log.data());
        glDeleteShader(s);
        throw Error(std::string("wireframe overlay shader: ") + log.data());
    }
    return s;
}

// Row-vector Mat4d (p' = p M) stored row by row is the column-major GL matrix Mᵀ.
std::array<float, 16> glMatrix(const Mat4d& m) {
    std::array<float, 16> out{};
    for (std::size_t r = 0; r < 4; ++r) {
        for (std::size_t c = 0; c < 4; ++c) {
            out[4 * r + c] = static_cast<float>(m[r][c]);
        }
    }
    return out;
}

}  // namespace

struct Texture::Impl {
    Context& context;
    GLuint texture = 0;
    int width = 0, height = 0;
};

Texture::Texture(Context& context) : impl_(std::make_unique<Impl>(Impl{context})) {}

Texture::~Texture() {
    if (impl_->texture != 0) {
        impl_->context.makeCurrent();
        glDeleteTextures(1, &impl_->texture);
    }
}

void Texture::upload(const unsigned char* rgba, int width, int height, bool smooth) {
    Impl& m = *impl_;
    m.context.makeCurrent();
    if (m.texture == 0 || m.width != width || m.height != height) {
        if (m.texture != 0) {
            glDeleteTextures(1, &m.texture);
        }
        glCreateTextures(GL_TEXTURE_2D, 1, &m.texture);
        glTextureStorage2D(m.texture, 1, GL_RGBA8, width, height);
        glTextureParameteri(m.texture, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTextureParameteri(m.texture, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        m.width = width;
        m.height = height;
    }
    const GLint filter = smooth ? GL_LINEAR : GL_NEAREST;
    glTextureParameteri(m.texture, GL_TEXTURE_MIN_FILTER, filter);
    glTextureParameteri(m.texture, GL_TEXTURE_MAG_FILTER, filter);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    glTextureSubImage2D(m.texture, 0, 0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
}

unsigned Texture::name() const { return impl_->texture; }
int Texture::width() const { return impl_->width; }
int Texture::height() const { return impl_->height; }

struct WireframeOverlay::Impl {
    Context& context;
    GLuint program = 0;
    GLuint vao = 0;
    GLuint buffers[2] = {0, 0};
    GLsizei indexCount = 0;
    GLuint fbo = 0, color = 0, depth = 0;
    int width = 0, height = 0;
};

WireframeOverlay::WireframeOverlay(Context& context) : impl_(std::make_unique<Impl>(Impl{context})) {
    Impl& m = *impl_;
    m.context.makeCurrent();
    const GLuint vs = compile(GL_VERTEX_SHADER, kVertex);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, kFragment);
    m.program = glCreateProgram();
    glAttachShader(m.program, vs);
    glAttachShader(m.program, fs);
    glLinkProgram(m.program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(m.program, GL_LINK_STATUS, &ok);
    if (ok == 0) {
        glDeleteProgram(m.program);
        throw Error("wireframe overlay: the program does not link");
    }
    glCreateVertexArrays(1, &m.vao);
    glCreateBuffers(2, m.buffers);
}

WireframeOverlay::~WireframeOverlay() {
    Impl& m = *impl_;
    m.context.makeCurrent();
    glDeleteProgram(m.program);
    glDeleteVertexArrays(1, &m.vao);
    glDeleteBuffers(2, m.buffers);
    if (m.fbo != 0) {
        glDeleteFramebuffers(1, &m.fbo);
        glDeleteTextures(1, &m.color);
        glDeleteRenderbuffers(1, &m.depth);
    }
}

void WireframeOverlay::setMesh(const geometry::Mesh& mesh) {
    Impl& m = *impl_;
    m.context.makeCurrent();
    glNamedBufferData(m.buffers[0], static_cast<GLsizeiptr>(mesh.positions.size() * sizeof(float)),
                      mesh.positions.data(), GL_STATIC_DRAW);
    glNamedBufferData(m.buffers[1], static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
                      mesh.indices.data(), GL_STATIC_DRAW);
    glVertexArrayVertexBuffer(m.vao, 0, m.buffers[0], 0, 3 * static_cast<GLsizei>(sizeof(float)));
    glVertexArrayAttribFormat(m.vao, 0, 3, GL_FLOAT, GL_FALSE, 0);
    glVertexArrayAttribBinding(m.vao, 0, 0);
    glEnableVertexArrayAttrib(m.vao, 0);
    glVertexArrayElementBuffer(m.vao, m.buffers[1]);
    m.indexCount = static_cast<GLsizei>(mesh.indices.size());
}

void WireframeOverlay::render(const Camera& camera, const Mat4d& objectToWorld, int width, int height,
                              const float rgba[4]) {
    Impl& m = *impl_;
    m.context.makeCurrent();
    if (m.fbo == 0 || m.width != width || m.height != height) {
        if (m.fbo != 0) {
            glDeleteFramebuffers(1, &m.fbo);
            glDeleteTextures(1, &m.color);
            glDeleteRenderbuffers(1, &m.depth);
        }
        glCreateTextures(GL_TEXTURE_2D, 1, &m.color);
        glTextureStorage2D(m.color, 1, GL_RGBA8, width, height);
        glTextureParameteri(m.color, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTextureParameteri(m.color, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glCreateRenderbuffers(1, &m.depth);
        glNamedRenderbufferStorage(m.depth, GL_DEPTH_COMPONENT24, width, height);
        glCreateFramebuffers(1, &m.fbo);
        glNamedFramebufferTexture(m.fbo, GL_COLOR_ATTACHMENT0, m.color, 0);
        glNamedFramebufferRenderbuffer(m.fbo, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, m.depth);
        if (glCheckNamedFramebufferStatus(m.fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
            throw Error("wireframe overlay: incomplete framebuffer");
        }
        m.width = width;
        m.height = height;
    }
    const std::array<float, 16> mvp =
        glMatrix(multiply(multiply(objectToWorld, camera.worldToCamera), camera.projectionMatrix()));
    const float clear[4] = {0, 0, 0, 0};
    const float one = 1.0f;
    glClearNamedFramebufferfv(m.fbo, GL_COLOR, 0, clear);
    glClearNamedFramebufferfv(m.fbo, GL_DEPTH, 0, &one);
    glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
    glViewport(0, 0, width, height);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glDisable(GL_SCISSOR_TEST);
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_TRUE);
    glUseProgram(m.program);
    glUniformMatrix4fv(glGetUniformLocation(m.program, "uObjectToClip"), 1, GL_FALSE, mvp.data());
    glUniform4fv(glGetUniformLocation(m.program, "uColor"), 1, rgba);
    glBindVertexArray(m.vao);
    // The surface's depth, pushed back so that its own edges pass the test.
    glDepthFunc(GL_LESS);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
    glDrawElements(GL_TRIANGLES, m.indexCount, GL_UNSIGNED_INT, nullptr);
    glDisable(GL_POLYGON_OFFSET_FILL);
    // The edges.
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthFunc(GL_LEQUAL);
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    glDrawElements(GL_TRIANGLES, m.indexCount, GL_UNSIGNED_INT, nullptr);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glDepthFunc(GL_LESS);
    glDisable(GL_DEPTH_TEST);
    glBindVertexArray(0);
    glUseProgram(0);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

unsigned WireframeOverlay::texture() const { return impl_->color; }

std::vector<unsigned char> WireframeOverlay::readPixels() const {
    const Impl& m = *impl_;
    m.context.makeCurrent();
    std::vector<unsigned char> out(static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height) * 4);
    if (m.color != 0) {
        glPixelStorei(GL_PACK_ALIGNMENT, 4);
        glGetTextureImage(m.color, 0, GL_RGBA, GL_UNSIGNED_BYTE, static_cast<GLsizei>(out.size()), out.data());
    }
    return out;
}

void setBlending(bool on) {
    if (on) {
        glEnable(GL_BLEND);
    } else {
        glDisable(GL_BLEND);
    }
}

}  // namespace primshade::gl
