// The SPEC §3b shadow pass (shadow_pass.hpp): depth maps per casting light, looked up by the
// shading pass; s per pixel resolved for a read-back only.
#include "shadow_pass.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "gl_objects.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/stopwatch.hpp"

namespace primshade::gl::detail {

namespace {

constexpr int kShadowTaps = 24;                       // kShadowTaps of shadow_lookup.glsl (its uShadowTaps)
constexpr int kMinMapSize = 256, kMaxMapSize = 2048;  // texels a side of a shadow map
// Map texels per frame pixel across the scene: a shadow cast obliquely onto a receiver seen
// obliquely spreads a texel over more than a pixel. 1.5 keeps the hard outline of the sphere
// over a plane within one pixel at 512² (tests/gl/shadow_test.cpp; 1.0 does not).
constexpr double kTexelsPerPixel = 1.5;
// A soft light's map: its penumbra behind a blocker one scene radius away is about
// kSoftTexels texels wide (its PCF taps need no more; finer texels would only thin them out).
constexpr double kSoftTexels = 32;

// Texels a side for a map over a sphere of `diameter` view-space units: kTexelsPerPixel per
// frame pixel (pixelsPerUnit; 0: unknown, the largest), a soft light (tan(softness / 2) = tanHalf)
// at most 2 kSoftTexels / tanHalf, in steps of 64.
int mapSizeFor(double diameter, double pixelsPerUnit, double tanHalf) {
    double size = pixelsPerUnit > 0 ? kTexelsPerPixel * diameter * pixelsPerUnit : kMaxMapSize;
    if (tanHalf > 0) {
        size = std::min(size, 2 * kSoftTexels / tanHalf);
    }
    const int steps = static_cast<int>(std::ceil(std::min(size, 1e6) / 64));
    return std::clamp(64 * steps, kMinMapSize, kMaxMapSize);
}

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

double shadowPixelsPerUnit(const float lo[3], const float hi[3], const Mat4d& objectToView, const Camera& camera,
                           int frameRows) {
    // projection[1][1] is cot(fov / 2), or 2 / orthoHeight.
    const double scale = 0.5 * frameRows * camera.projectionMatrix()[1][1];
    if (camera.projection != Projection::Perspective) {
        return scale;
    }
    const Vec3d centre{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
    const Vec3d half{0.5 * (hi[0] - lo[0]), 0.5 * (hi[1] - lo[1]), 0.5 * (hi[2] - lo[2])};
    const Vec3d axis = transformDirection({1, 0, 0}, objectToView);
    const double radius = std::sqrt(dot(half, half)) * std::sqrt(dot(axis, axis));
    const double nearest = -transformPoint(centre, objectToView)[2] - radius;
    return nearest > 0.05 * radius ? scale / nearest : 0.0;
}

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
    if (depthVao_ != 0) {
        glDeleteVertexArrays(1, &depthVao_);
        depthVao_ = 0;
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
    lightsKey_.clear();
    fromMaps_ = resolved_ = false;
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
    glTextureStorage3D(amounts_, 1, GL_RGBA32F, targetWidth, targetHeight, (slots + 3) / 4);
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
    lightsKey_.clear();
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

    // One map size for the array: the largest any casting light needs.
    int size = kMinMapSize;
    softSlots_ = 0;
    for (std::size_t k = 0; k < casting.size(); ++k) {
        const double tanHalf = std::tan(0.5 * frame.layers[casting[k]].shadowSoftness);
        size = std::max(size, mapSizeFor(2 * radius * viewScale, scene.pixelsPerUnit, tanHalf));
        softSlots_ |= tanHalf > 0 && k < 32 ? (1u << k) : 0u;
    }
    size = std::min(size, static_cast<int>(maxSize));

    // The maps: rendered again only when the mesh, the size or a light's object-space
    // direction moved (ensureMaps clears the key of a new size).
    // Slots whose lights have one direction share one map (mapLayer_).
    std::vector<double> key{static_cast<double>(scene.meshGeneration), radius, centre[0], centre[1], centre[2]};
    std::vector<Mat4d> objectToMaps;  // per map
    std::vector<Vec3d> directions;    // per map
    mapLayer_.clear();
    for (const std::size_t l : casting) {
        const LayerUniforms& L = frame.layers[l];
        const Vec3d lo3 = normalized(transformDirection({L.light[0], L.light[1], L.light[2]}, viewToObject));
        const auto same = std::find(directions.begin(), directions.end(), lo3);
        mapLayer_.push_back(static_cast<GLint>(same - directions.begin()));
        if (same == directions.end()) {
            directions.push_back(lo3);
            key.insert(key.end(), lo3.begin(), lo3.end());
            objectToMaps.push_back(objectToMap(lo3, centre, radius));
        }
    }
    const int maps = static_cast<int>(directions.size());
    ensureMaps(maps, size);
    if (key != mapKey_) {
        const GLuint program = programs.shadowDepth;
        glUseProgram(program);
        glBindFramebuffer(GL_FRAMEBUFFER, mapFbo_);  // depth only: no colour attachment
        glViewport(0, 0, size, size);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDepthMask(GL_TRUE);
        glDisable(GL_CULL_FACE);  // both faces cast
        glDisable(GL_BLEND);
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(1.0f, 2.0f);
        const Mat4d toClip{{{2, 0, 0, 0}, {0, 2, 0, 0}, {0, 0, 2, 0}, {-1, -1, -1, 1}}};
        const GLint objectToMapClip = location(program, "uObjectToMapClip");
        bindDepthVao(scene);
        for (int k = 0; k < maps; ++k) {
            glNamedFramebufferTextureLayer(mapFbo_, GL_DEPTH_ATTACHMENT, maps_, 0, k);
            if (glCheckNamedFramebufferStatus(mapFbo_, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
                throw Error("GL shadow map framebuffer of " + std::to_string(size) + "x" + std::to_string(size) +
                            " is incomplete");
            }
            const float one = 1.0f;
            glClearNamedFramebufferfv(mapFbo_, GL_DEPTH, 0, &one);
            const std::array<float, 16> m = glMatrix(multiply(objectToMaps[static_cast<std::size_t>(k)], toClip));
            glUniformMatrix4fv(objectToMapClip, 1, GL_FALSE, m.data());
            if (scene.positions != 0 && scene.indexCount > 0) {
                glDrawElements(GL_TRIANGLES, scene.indexCount, GL_UNSIGNED_INT, nullptr);
            }
        }
        glDisable(GL_POLYGON_OFFSET_FILL);
        glDisable(GL_DEPTH_TEST);
        mapKey_ = key;
    }

    // The lookup's uniforms (shadow_lookup.glsl), for the shading pass and resolve().
    viewToMap_.clear();
    lightUniforms_.clear();
    for (std::size_t k = 0; k < casting.size(); ++k) {
        const LayerUniforms& L = frame.layers[casting[k]];
        viewToMap_.push_back(glMatrix(multiply(viewToObject, objectToMaps[static_cast<std::size_t>(mapLayer_[k])])));
        lightUniforms_.push_back({L.light[0], L.light[1], L.light[2], std::tan(0.5f * L.shadowSoftness)});
        layers_.push_back(L.sourceIndex);
    }
    entries_.clear();  // per slot: the first slot of the same light, softness and map
    std::string entries;
    for (std::size_t k = 0; k < casting.size(); ++k) {
        std::size_t j = 0;
        while (lightUniforms_[j] != lightUniforms_[k] || mapLayer_[j] != mapLayer_[k]) {
            ++j;
        }
        entries_.push_back(static_cast<GLint>(j));
        entries += (k == 0 ? "" : ",") + std::to_string(j);
    }
    entriesText_ = entries;
    texel_ = static_cast<float>(2.0 * radius / size * viewScale);
    depthTexel_ = 1.0f / static_cast<float>(size);
    depthToView_ = static_cast<float>(2.0 * radius * viewScale);
    scene_ = scene;
    fromMaps_ = true;
    resolved_ = false;
    lightsKey_ = lightsKey(frame);
    if (casting.size() > kMaxShadowMapSlots) {
        resolve(programs);  // more than the shading pass looks up: it reads the amounts
    }
    lastMs_ = msSince(start);
}

void ShadowPass::bindDepthVao(const ShadowScene& scene) {
    if (depthVao_ == 0) {  // positions only (the depth program's one input), the mesh's indices
        glCreateVertexArrays(1, &depthVao_);
        glVertexArrayAttribFormat(depthVao_, 0, 3, GL_FLOAT, GL_FALSE, 0);
        glVertexArrayAttribBinding(depthVao_, 0, 0);
        glEnableVertexArrayAttrib(depthVao_, 0);
    }
    glVertexArrayVertexBuffer(depthVao_, 0, scene.positions, 0, 3 * static_cast<GLsizei>(sizeof(float)));
    glVertexArrayElementBuffer(depthVao_, scene.indices);
    glBindVertexArray(depthVao_);
}

ShadowSource ShadowPass::source() const {
    if (fromMaps_ && layers_.size() <= kMaxShadowMapSlots) {
        return {ShadowSource::Kind::Maps, softSlots_, entriesText_};
    }
    return {ShadowSource::Kind::Amounts, 0, {}};
}

void ShadowPass::setLookupUniforms(GLuint program, std::size_t first, int count) const {
    glProgramUniformMatrix4fv(program, location(program, "uShadowViewToMap"), count, GL_FALSE,
                              viewToMap_[first].data());
    glProgramUniform4fv(program, location(program, "uShadowLight"), count, lightUniforms_[first].data());
    glProgramUniform1iv(program, location(program, "uShadowLayer"), count, mapLayer_.data() + first);
    glProgramUniform1f(program, location(program, "uShadowTexel"), texel_);
    glProgramUniform1f(program, location(program, "uShadowDepthTexel"), depthTexel_);
    glProgramUniform1f(program, location(program, "uShadowDepthToView"), depthToView_);
    glProgramUniform1f(program, location(program, "uShadowMapSize"), static_cast<float>(mapSize_));
    glProgramUniform1i(program, location(program, "uShadowTaps"), kShadowTaps);
}

void ShadowPass::bindMaps() const {  // NOLINT(readability-make-member-function-const): GL state
    glBindTextureUnit(5, maps_);
    glBindSampler(5, compareSampler_);
    glBindTextureUnit(4, maps_);
    glBindSampler(4, depthSampler_);
}

void ShadowPass::bind(GLuint program, bool casts) const {
    if (!casts || layers_.empty()) {
        return;
    }
    if (source().kind == ShadowSource::Kind::Amounts) {
        glBindTextureUnit(6, amounts_);
        return;
    }
    setLookupUniforms(program, 0, static_cast<int>(layers_.size()));
    glProgramUniform1ui(program, location(program, "uShadowSoftSlots"), softSlots_);
    glProgramUniform1iv(program, location(program, "uShadowEntry"), static_cast<GLsizei>(entries_.size()),
                        entries_.data());
    bindMaps();
}

void ShadowPass::unbind() const {  // NOLINT(readability-convert-member-functions-to-static): GL state
    glBindSampler(4, 0);
    glBindSampler(5, 0);
    glBindTextureUnit(4, 0);
    glBindTextureUnit(5, 0);
    glBindTextureUnit(6, 0);
}

void ShadowPass::resolve(ProgramCache& programs) {
    const int slots = static_cast<int>(layers_.size());
    ensureAmounts(slots, scene_.targetWidth, scene_.targetHeight);
    glBindTextureUnit(0, scene_.normalView);
    glBindTextureUnit(1, scene_.tangentCover);
    glBindTextureUnit(2, scene_.position);
    bindMaps();
    GLint maxViewport[2] = {0, 0};
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, maxViewport);
    glBindFramebuffer(GL_FRAMEBUFFER, amountsFbo_);
    glViewport(0, 0, std::min(2 * scene_.width, maxViewport[0]), std::min(2 * scene_.height, maxViewport[1]));
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_SCISSOR_TEST);
    glBindVertexArray(scene_.emptyVao);
    // Four slots a pass into one RGBA layer: the pass's slots' uniforms as entries 0 to 3.
    for (int first = 0; first < slots; first += 4) {
        const int channels = std::min(4, slots - first);
        const unsigned soft = (first < 32 ? softSlots_ >> first : 0u) & 15u;
        const GLuint program = shadowResolveProgram(programs, channels, soft);
        glUseProgram(program);
        setLookupUniforms(program, static_cast<std::size_t>(first), channels);
        glNamedFramebufferTextureLayer(amountsFbo_, GL_COLOR_ATTACHMENT0, amounts_, 0, first / 4);
        glDrawArrays(GL_TRIANGLES, 0, 3);
    }
    unbind();
    resolved_ = true;
}

void ShadowPass::upload(const FrameUniforms& frame, const std::map<int, std::vector<float>>& planes, int width,
                        int height, int targetWidth, int targetHeight) {
    const std::vector<std::size_t> casting = frame.shadowLayers();
    layers_.clear();
    lightsKey_.clear();
    fromMaps_ = resolved_ = false;
    if (casting.empty()) {
        return;
    }
    const int slots = static_cast<int>(casting.size());
    ensureAmounts(slots, targetWidth, targetHeight);
    const std::size_t w = static_cast<std::size_t>(width), h = static_cast<std::size_t>(height), n = w * h;
    std::vector<float> texels(4 * n);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    for (int first = 0; first < slots; first += 4) {  // four slots a layer, slot k in channel k % 4
        std::fill(texels.begin(), texels.end(), 0.0f);
        for (int c = 0; c < 4 && first + c < slots; ++c) {
            const int layer =
                frame.layers[casting[static_cast<std::size_t>(first) + static_cast<std::size_t>(c)]].sourceIndex;
            layers_.push_back(layer);
            const auto it = planes.find(layer);
            if (it == planes.end() || it->second.size() != n) {
                continue;  // fully lit
            }
            for (std::size_t y = 0; y < h; ++y) {  // GL rows: row 0 at the bottom
                const float* from = it->second.data() + y * w;
                float* to = texels.data() + 4 * (h - 1 - y) * w + static_cast<std::size_t>(c);
                for (std::size_t x = 0; x < w; ++x) {
                    to[4 * x] = from[x];
                }
            }
        }
        glTextureSubImage3D(amounts_, 0, 0, 0, first / 4, width, height, 1, GL_RGBA, GL_FLOAT, texels.data());
    }
    lightsKey_ = lightsKey(frame);
}

void ShadowPass::readBack(ProgramCache& programs, std::map<int, std::vector<float>>& into,
                          const std::array<int, 4>& window) {
    into.clear();
    if (layers_.empty()) {
        return;
    }
    if (fromMaps_ && !resolved_) {
        resolve(programs);
    }
    const std::size_t w = static_cast<std::size_t>(window[2]), h = static_cast<std::size_t>(window[3]), n = w * h;
    std::vector<float> texels(4 * n);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    for (std::size_t first = 0; first < layers_.size(); first += 4) {  // one read-back per four slots
        if (n > 0) {
            glGetTextureSubImage(amounts_, 0, window[0], window[1], static_cast<GLint>(first / 4), window[2], window[3],
                                 1, GL_RGBA, GL_FLOAT, static_cast<GLsizei>(texels.size() * sizeof(float)),
                                 texels.data());
        }
        for (std::size_t c = 0; c < 4 && first + c < layers_.size(); ++c) {
            std::vector<float>& plane = into[layers_[first + c]];
            plane.resize(n);
            for (std::size_t y = 0; y < h; ++y) {
                const float* from = texels.data() + 4 * (h - 1 - y) * w + c;
                float* to = plane.data() + y * w;
                for (std::size_t x = 0; x < w; ++x) {
                    to[x] = from[4 * x];
                }
            }
        }
    }
}

}  // namespace primshade::gl::detail
