// The SPEC §3b shadow pass (shadow_pass.hpp): depth maps per casting light, then s per pixel.
#include "shadow_pass.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "gl_objects.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/stopwatch.hpp"

namespace primshade::gl::detail {

namespace {

constexpr int kMapSize = 2048;  // texels a side of every shadow map

// The map of a light with object-space direction l (unit, toward the light) over the
// sphere (centre, radius): p_map = p_object * M with u, v in [0, 1] across the sphere and
// depth 0 at its point nearest the light, 1 at the farthest.
Mat4d objectToMap(const Vec3d& l, const Vec3d& centre, double radius) {
    const Vec3d up = std::abs(l[1]) > 0.99 ? Vec3d{1, 0, 0} : Vec3d{0, 1, 0};
    const Vec3d ex = normalized(cross(up, l));
    const Vec3d ey = cross(l, ex);
    const double k = 1.0 / (2.0 * radius);
    Mat4d m{};
    for (std::size_t r = 0; r < 3; ++r) {
        m[r][0] = ex[r] * k;
        m[r][1] = ey[r] * k;
        m[r][2] = -l[r] * k;
    }
    m[3][0] = 0.5 - dot(centre, ex) * k;
    m[3][1] = 0.5 - dot(centre, ey) * k;
    m[3][2] = 0.5 + dot(centre, l) * k;
    m[3][3] = 1;
    return m;
}

GLint location(GLuint program, const char* name) { return glGetUniformLocation(program, name); }

}  // namespace

FrameUniforms withShadowSlotsOf(const FrameUniforms& material, const FrameUniforms& top) {
    FrameUniforms out = material;
    for (LayerUniforms& L : out.layers) {
        if (L.shadowSlot < 0) {
            continue;
        }
        const auto it = std::find_if(top.layers.begin(), top.layers.end(), [&](const LayerUniforms& T) {
            return T.shadowSlot >= 0 && T.sourceIndex == L.sourceIndex;
        });
        L.shadowSlot = it != top.layers.end() ? it->shadowSlot : -1;
        L.shadowStrength = it != top.layers.end() ? L.shadowStrength : 0.0f;
    }
    return out;
}

std::vector<float> ShadowPass::lightsKey(const FrameUniforms& frame) {
    std::vector<float> key;
    for (const std::size_t l : frame.shadowLayers()) {
        const LayerUniforms& L = frame.layers[l];
        key.insert(key.end(), {L.light[0], L.light[1], L.light[2], L.shadowSoftness, static_cast<float>(L.sourceIndex),
                               static_cast<float>(L.shadowSlot)});
    }
    return key;
}

void ShadowPass::release() {
    for (GLuint* t : {&amounts_, &maps_}) {
        if (*t != 0) {
            glDeleteTextures(1, t);
            *t = 0;
        }
    }
    for (GLuint* f : {&amountsFbo_, &mapFbo_}) {
        if (*f != 0) {
            glDeleteFramebuffers(1, f);
            *f = 0;
        }
    }
    for (GLuint* s : {&compareSampler_, &depthSampler_}) {
        if (*s != 0) {
            glDeleteSamplers(1, s);
            *s = 0;
        }
    }
    amountSlots_ = amountWidth_ = amountHeight_ = mapSlots_ = mapSize_ = 0;
    mapKey_.clear();
    layers_.clear();
}

void ShadowPass::ensureAmounts(int slots, int targetWidth, int targetHeight) {
    if (amounts_ != 0 && amountSlots_ == slots && amountWidth_ == targetWidth && amountHeight_ == targetHeight) {
        return;
    }
    if (amounts_ != 0) {
        glDeleteTextures(1, &amounts_);
    }
    if (amountsFbo_ == 0) {
        glCreateFramebuffers(1, &amountsFbo_);
    }
    glCreateTextures(GL_TEXTURE_2D_ARRAY, 1, &amounts_);
    glTextureStorage3D(amounts_, 1, GL_R32F, targetWidth, targetHeight, slots);
    glTextureParameteri(amounts_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(amounts_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    amountSlots_ = slots, amountWidth_ = targetWidth, amountHeight_ = targetHeight;
}

void ShadowPass::ensureMaps(int slots, int size) {
    if (maps_ != 0 && mapSlots_ == slots && mapSize_ == size) {
        return;
    }
    if (maps_ != 0) {
        glDeleteTextures(1, &maps_);
    }
    if (mapFbo_ == 0) {
        glCreateFramebuffers(1, &mapFbo_);
        glNamedFramebufferDrawBuffer(mapFbo_, GL_NONE);
        glNamedFramebufferReadBuffer(mapFbo_, GL_NONE);
    }
    if (compareSampler_ == 0) {
        glCreateSamplers(1, &compareSampler_);
        glSamplerParameteri(compareSampler_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glSamplerParameteri(compareSampler_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glSamplerParameteri(compareSampler_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glSamplerParameteri(compareSampler_, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        glSamplerParameteri(compareSampler_, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
        glSamplerParameteri(compareSampler_, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
        glCreateSamplers(1, &depthSampler_);
        glSamplerParameteri(depthSampler_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glSamplerParameteri(depthSampler_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glSamplerParameteri(depthSampler_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glSamplerParameteri(depthSampler_, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    }
    glCreateTextures(GL_TEXTURE_2D_ARRAY, 1, &maps_);
    glTextureStorage3D(maps_, 1, GL_DEPTH_COMPONENT32F, size, size, slots);
    mapSlots_ = slots, mapSize_ = size;
    mapKey_.clear();
}

void ShadowPass::render(ProgramCache& programs, const FrameUniforms& frame, const ShadowScene& scene) {
    const std::vector<std::size_t> casting = frame.shadowLayers();
    layers_.clear();
    if (casting.empty()) {
        return;
    }
    const auto start = SteadyClock::now();
    ensureShadowPrograms(programs);
    const int slots = static_cast<int>(casting.size());
    GLint maxSize = 0, maxLayers = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
    glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &maxLayers);
    if (slots > maxLayers) {
        throw Error(std::to_string(slots) + " casting layers: this OpenGL holds at most " + std::to_string(maxLayers));
    }
    const int size = std::min(kMapSize, static_cast<int>(maxSize));
    ensureMaps(slots, size);
    ensureAmounts(slots, scene.targetWidth, scene.targetHeight);

    // The scene's bounding sphere in object space (the box's), a little larger so that the
    // normal offset stays inside the map.
    const Vec3d lo{scene.boundsMin[0], scene.boundsMin[1], scene.boundsMin[2]};
    const Vec3d hi{scene.boundsMax[0], scene.boundsMax[1], scene.boundsMax[2]};
    const Vec3d centre{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
    const Vec3d half{0.5 * (hi[0] - lo[0]), 0.5 * (hi[1] - lo[1]), 0.5 * (hi[2] - lo[2])};
    const double radius = std::max(std::sqrt(dot(half, half)), 1e-6) * 1.02;
    const Mat4d viewToObject = affineInverse(scene.objectToView);
    const double viewScale = std::sqrt(
        dot(transformDirection({1, 0, 0}, scene.objectToView), transformDirection({1, 0, 0}, scene.objectToView)));

    // The maps: rendered again only when the mesh or a light's object-space direction moved.
    std::vector<double> key{static_cast<double>(scene.meshGeneration), radius, centre[0], centre[1], centre[2]};
    std::vector<Vec3d> lights;
    for (const std::size_t l : casting) {
        const LayerUniforms& L = frame.layers[l];
        const Vec3d lv{L.light[0], L.light[1], L.light[2]};
        const Vec3d lo3 = normalized(transformDirection(lv, viewToObject));
        lights.push_back(lo3);
        key.insert(key.end(), lo3.begin(), lo3.end());
    }
    objectToMap_.resize(casting.size());
    for (std::size_t k = 0; k < casting.size(); ++k) {
        objectToMap_[k] = objectToMap(lights[k], centre, radius);
    }
    if (key != mapKey_) {
        const GLuint program = programs.shadowDepth;
        glUseProgram(program);
        glBindFramebuffer(GL_FRAMEBUFFER, mapFbo_);
        glViewport(0, 0, size, size);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDepthMask(GL_TRUE);
        glDisable(GL_CULL_FACE);  // both faces cast
        glDisable(GL_BLEND);
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(1.0f, 2.0f);
        const Mat4d toClip{{{2, 0, 0, 0}, {0, 2, 0, 0}, {0, 0, 2, 0}, {-1, -1, -1, 1}}};
        for (int k = 0; k < slots; ++k) {
            glNamedFramebufferTextureLayer(mapFbo_, GL_DEPTH_ATTACHMENT, maps_, 0, k);
            if (glCheckNamedFramebufferStatus(mapFbo_, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
                throw Error("GL shadow map framebuffer of " + std::to_string(size) + "x" + std::to_string(size) +
                            " is incomplete");
            }
            const float one = 1.0f;
            glClearNamedFramebufferfv(mapFbo_, GL_DEPTH, 0, &one);
            const std::array<float, 16> m = glMatrix(multiply(objectToMap_[static_cast<std::size_t>(k)], toClip));
            glUniformMatrix4fv(location(program, "uObjectToMapClip"), 1, GL_FALSE, m.data());
            if (scene.vao != 0 && scene.indexCount > 0) {
                glBindVertexArray(scene.vao);
                glDrawElements(GL_TRIANGLES, scene.indexCount, GL_UNSIGNED_INT, nullptr);
            }
        }
        glDisable(GL_POLYGON_OFFSET_FILL);
        glDisable(GL_DEPTH_TEST);
        mapKey_ = key;
    }

    // s per pixel, one full-screen pass per casting layer into its array layer.
    const GLuint program = programs.shadowResolve;
    glUseProgram(program);
    glBindTextureUnit(0, scene.normalView);
    glBindTextureUnit(1, scene.tangentCover);
    glBindTextureUnit(2, scene.position);
    glBindTextureUnit(5, maps_);
    glBindSampler(5, compareSampler_);
    glBindTextureUnit(6, maps_);
    glBindSampler(6, depthSampler_);
    const double texel = 2.0 * radius / size;
    glUniform1f(location(program, "uTexel"), static_cast<float>(texel * viewScale));
    glUniform1f(location(program, "uDepthTexel"), 1.0f / static_cast<float>(size));
    glUniform1f(location(program, "uDepthToView"), static_cast<float>(2.0 * radius * viewScale));
    glUniform1f(location(program, "uMapSize"), static_cast<float>(size));
    GLint maxViewport[2] = {0, 0};
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, maxViewport);
    glBindFramebuffer(GL_FRAMEBUFFER, amountsFbo_);
    glViewport(0, 0, std::min(2 * scene.width, maxViewport[0]), std::min(2 * scene.height, maxViewport[1]));
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glBindVertexArray(scene.emptyVao);
    for (int k = 0; k < slots; ++k) {
        const LayerUniforms& L = frame.layers[casting[static_cast<std::size_t>(k)]];
        glNamedFramebufferTextureLayer(amountsFbo_, GL_COLOR_ATTACHMENT0, amounts_, 0, k);
        const std::array<float, 16> m = glMatrix(multiply(viewToObject, objectToMap_[static_cast<std::size_t>(k)]));
        glUniformMatrix4fv(location(program, "uViewToMap"), 1, GL_FALSE, m.data());
        glUniform1i(location(program, "uSlot"), k);
        glUniform3f(location(program, "uLight"), L.light[0], L.light[1], L.light[2]);
        glUniform1f(location(program, "uTanHalf"), std::tan(0.5f * L.shadowSoftness));
        glDrawArrays(GL_TRIANGLES, 0, 3);
        layers_.push_back(L.sourceIndex);
    }
    glBindSampler(5, 0);
    glBindSampler(6, 0);
    glBindTextureUnit(5, 0);
    glBindTextureUnit(6, 0);
    lightsKey_ = lightsKey(frame);
    lastMs_ = msSince(start);
}

void ShadowPass::upload(const FrameUniforms& frame, const std::map<int, std::vector<float>>& planes, int width,
                        int height, int targetWidth, int targetHeight) {
    const std::vector<std::size_t> casting = frame.shadowLayers();
    layers_.clear();
    if (casting.empty()) {
        return;
    }
    ensureAmounts(static_cast<int>(casting.size()), targetWidth, targetHeight);
    std::vector<float> rows(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    for (std::size_t k = 0; k < casting.size(); ++k) {
        const int layer = frame.layers[casting[k]].sourceIndex;
        const auto it = planes.find(layer);
        std::fill(rows.begin(), rows.end(), 0.0f);
        if (it != planes.end() && it->second.size() == rows.size()) {
            for (int y = 0; y < height; ++y) {  // GL rows: row 0 at the bottom
                std::copy_n(it->second.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width), width,
                            rows.data() + static_cast<std::size_t>(height - 1 - y) * static_cast<std::size_t>(width));
            }
        }
        glTextureSubImage3D(amounts_, 0, 0, 0, static_cast<GLint>(k), width, height, 1, GL_RED, GL_FLOAT, rows.data());
        layers_.push_back(layer);
    }
    lightsKey_ = lightsKey(frame);
}

void ShadowPass::readBack(std::map<int, std::vector<float>>& into, int width, int height) const {
    into.clear();
    const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    std::vector<float> rows(n);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    for (std::size_t k = 0; k < layers_.size(); ++k) {
        glGetTextureSubImage(amounts_, 0, 0, 0, static_cast<GLint>(k), width, height, 1, GL_RED, GL_FLOAT,
                             static_cast<GLsizei>(n * sizeof(float)), rows.data());
        std::vector<float>& plane = into[layers_[k]];
        plane.resize(n);
        for (int y = 0; y < height; ++y) {
            std::copy_n(rows.data() + static_cast<std::size_t>(height - 1 - y) * static_cast<std::size_t>(width), width,
                        plane.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width));
        }
    }
}

}  // namespace primshade::gl::detail
