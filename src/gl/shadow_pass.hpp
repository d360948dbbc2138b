// The SPEC §3b shadow pass of gl::Renderer (internal): one shadow map per casting layer of a
// frame, and from them the shadow amount s of every G-buffer pixel per casting layer (the
// G-buffer's S<i>), which the shading pass reads.
//
// Each map is an orthographic depth map along the layer's light, fit to the bounding sphere
// of the mesh's object-space box and built in object space (its axes from the light's
// object-space direction and the object's +Y): while the light is fixed relative to the
// model (object lights, world lights under an orbiting camera) the map is the same map,
// texel for texel, frame after frame, so edges do not crawl; a model turning under a light
// moves its shadows as they move on the model. Maps are kept while the mesh and the
// lights' object-space directions stay the same (bands of a frame, a camera orbit).
#pragma once

#include <epoxy/gl.h>

#include <array>
#include <cstdint>
#include <map>
#include <vector>

#include "primshade/core/frame.hpp"
#include "primshade/core/math.hpp"
#include "programs.hpp"

namespace primshade::gl::detail {

// What the pass reads of the renderer: the mesh and the current G-buffer.
struct ShadowScene {
    GLuint vao = 0;
    GLsizei indexCount = 0;
    std::uint64_t meshGeneration = 0;               // changes with every setMesh
    std::array<float, 3> boundsMin{}, boundsMax{};  // object-space box of the positions
    Mat4d objectToView{};
    GLuint normalView = 0, tangentCover = 0, position = 0;  // G-buffer textures
    int width = 0, height = 0;                              // the G-buffer
    int targetWidth = 0, targetHeight = 0;                  // its textures
    GLuint emptyVao = 0;                                    // the full-screen triangle's
};

// A per-material style's frame (SPEC §4c) on the top level's amounts: each casting layer
// reads the top-level casting layer of its own index in the style (shadowSlot remapped;
// none there: the layer is shaded fully lit), as cpu::shade reads the G-buffer's S<i>.
FrameUniforms withShadowSlotsOf(const FrameUniforms& material, const FrameUniforms& top);

class ShadowPass {
public:
    ShadowPass() = default;
    ~ShadowPass() = default;  // release() with the context current
    ShadowPass(const ShadowPass&) = delete;
    ShadowPass& operator=(const ShadowPass&) = delete;

    // The maps of frame's casting layers (kept when unchanged) and s per pixel for each
    // (array layer k = shadow slot k). A frame without casting layers does nothing.
    void render(ProgramCache& programs, const FrameUniforms& frame, const ShadowScene& scene);
    // The planes of an external G-buffer (G-buffer rows, row 0 at the top) by the frame's
    // slots; a slot whose layer has no plane is fully lit (zeros).
    void upload(const FrameUniforms& frame, const std::map<int, std::vector<float>>& planes, int width, int height,
                int targetWidth, int targetHeight);
    // The amounts of the last render or upload as G-buffer planes keyed by layer index
    // (row 0 at the top), width x height each.
    void readBack(std::map<int, std::vector<float>>& into, int width, int height) const;

    GLuint amounts() const { return amounts_; }  // GL_TEXTURE_2D_ARRAY, R32F
    bool empty() const { return layers_.empty(); }
    // Whether the amounts are those of frame's casting lights (the last render or upload).
    bool holds(const FrameUniforms& frame) const { return !layers_.empty() && lightsKey(frame) == lightsKey_; }
    void invalidate() {  // a new G-buffer: no amounts yet
        layers_.clear();
        lightsKey_.clear();
    }
    void release();
    double lastMs() const { return lastMs_; }

private:
    // The casting lights of a frame: direction, softness, layer and slot of each.
    static std::vector<float> lightsKey(const FrameUniforms& frame);
    void ensureAmounts(int slots, int targetWidth, int targetHeight);
    void ensureMaps(int slots, int size);

    GLuint amounts_ = 0, amountsFbo_ = 0;
    int amountSlots_ = 0, amountWidth_ = 0, amountHeight_ = 0;
    GLuint maps_ = 0, mapFbo_ = 0, compareSampler_ = 0, depthSampler_ = 0;
    int mapSlots_ = 0, mapSize_ = 0;
    std::vector<double> mapKey_;      // what the maps were rendered for
    std::vector<Mat4d> objectToMap_;  // per slot
    std::vector<int> layers_;         // per slot: the layer's index in the style (LayerUniforms::sourceIndex)
    std::vector<float> lightsKey_;    // lightsKey of the amounts' frame
    double lastMs_ = 0;
};

}  // namespace primshade::gl::detail
