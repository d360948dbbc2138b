// The SPEC §3b shadow pass of gl::Renderer (internal): one shadow map per casting layer of a
// frame, depth only, which the shading pass reads itself (shadow_lookup.glsl: s where it is
// used, no pass of its own); the G-buffer's S<i> are resolved from the maps only when they
// are read back (four casting layers a pass, packed into one RGBA target).
//
// Each map is an orthographic depth map along the layer's light, fit to the bounding sphere
// of the mesh's object-space box and built in object space (its axes from the light's
// object-space direction and the object's +Y): while the light is fixed relative to the
// model (object lights, world lights under an orbiting camera) the map is the same map,
// texel for texel, frame after frame, so edges do not crawl; a model turning under a light
// moves its shadows as they move on the model. Maps are kept while the mesh, the lights'
// object-space directions and the map size stay the same (bands of a frame, a camera orbit).
// The map size follows the output: about one texel per pixel of the frame at the scene's
// nearest depth, less for soft lights (their penumbrae span texels anyway), 256 to 2048.
#pragma once

#include <epoxy/gl.h>

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "primshade/core/camera.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/math.hpp"
#include "programs.hpp"

namespace primshade::gl::detail {

// What the pass reads of the renderer: the mesh and the current G-buffer.
struct ShadowScene {
    GLuint positions = 0, indices = 0;  // the mesh's buffers (3 floats a vertex; uint32 indices)
    GLsizei indexCount = 0;
    std::uint64_t meshGeneration = 0;               // changes with every setMesh
    std::array<float, 3> boundsMin{}, boundsMax{};  // object-space box of the positions
    Mat4d objectToView{};
    GLuint normalView = 0, tangentCover = 0, position = 0;  // G-buffer textures
    int width = 0, height = 0;                              // the G-buffer
    int targetWidth = 0, targetHeight = 0;                  // its textures
    GLuint emptyVao = 0;                                    // the full-screen triangle's
    double pixelsPerUnit = 0;  // frame pixels per view-space unit at the scene's nearest depth (0: unknown)
};

// Frame pixels per view-space unit at the nearest depth of the sphere around the object-space
// box [lo, hi] seen by `camera` (objectToView) in a frame of frameRows rows: ShadowScene's
// pixelsPerUnit; 0 where the eye is inside the sphere.
double shadowPixelsPerUnit(const float lo[3], const float hi[3], const Mat4d& objectToView, const Camera& camera,
                           int frameRows);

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

    // The maps of frame's casting layers (kept when unchanged), for the shading pass to look
    // s up in (source(): Maps); a frame of more than kMaxShadowMapSlots casting layers gets
    // its amounts resolved at once (source(): Amounts). A frame without casting layers does
    // nothing.
    void render(ProgramCache& programs, const FrameUniforms& frame, const ShadowScene& scene);
    // The planes of an external G-buffer (G-buffer rows, row 0 at the top) by the frame's
    // slots; a slot whose layer has no plane is fully lit (zeros).
    void upload(const FrameUniforms& frame, const std::map<int, std::vector<float>>& planes, int width, int height,
                int targetWidth, int targetHeight);
    // The amounts of the last render or upload as G-buffer planes keyed by layer index
    // (row 0 at the top), of the targets' texels in `window` ({x, y, w, h}, GL rows: w x h
    // values each); resolved from the maps first where the last render did not (the time
    // goes to the caller's read-back).
    void readBack(ProgramCache& programs, std::map<int, std::vector<float>>& into, const std::array<int, 4>& window);

    // What the shading program of a casting frame reads (shadeProgram's `shadows`).
    ShadowSource source() const;
    // Binds that for `program` (its uniforms and textures) where `casts`, and unbinds it
    // after the pass.
    void bind(GLuint program, bool casts) const;
    void unbind() const;

    bool empty() const { return layers_.empty(); }
    // Whether the amounts are those of frame's casting lights (the last render or upload).
    bool holds(const FrameUniforms& frame) const { return !layers_.empty() && lightsKey(frame) == lightsKey_; }
    void invalidate() {  // a new G-buffer: no amounts yet
        layers_.clear();
        lightsKey_.clear();
    }
    void release();
    double lastMs() const { return lastMs_; }
    int mapSize() const { return mapSize_; }  // texels a side of the current maps (0: none)

private:
    // The casting lights of a frame: direction, softness, layer and slot of each.
    static std::vector<float> lightsKey(const FrameUniforms& frame);
    void ensureAmounts(int slots, int targetWidth, int targetHeight);
    void ensureMaps(int slots, int size);
    void resolve(ProgramCache& programs);  // the maps' s per pixel into the amounts
    // The lookup's uniforms of slots first .. first + count - 1 as entries 0 .. count - 1.
    void setLookupUniforms(GLuint program, std::size_t first, int count) const;
    void bindMaps() const;  // units 5 (compare) and 4 (raw depth)
    void bindDepthVao(const ShadowScene& scene);

    GLuint amounts_ = 0, amountsFbo_ = 0;  // GL_TEXTURE_2D_ARRAY, RGBA32F: slot k in channel k % 4 of layer k / 4
    int amountSlots_ = 0, amountWidth_ = 0, amountHeight_ = 0;
    GLuint maps_ = 0, mapFbo_ = 0, compareSampler_ = 0, depthSampler_ = 0, depthVao_ = 0;
    int mapSlots_ = 0, mapSize_ = 0;
    std::vector<double> mapKey_;  // what the maps were rendered for
    // The last render's lookup: per slot view-to-map (GL columns) and (l, tan(softness / 2)).
    std::vector<std::array<float, 16>> viewToMap_;
    std::vector<std::array<float, 4>> lightUniforms_;
    std::vector<GLint> mapLayer_;  // per slot: its map's array layer (one map per light direction)
    std::vector<GLint> entries_;   // per slot: ShadowSource::entries
    std::string entriesText_;
    float texel_ = 0, depthTexel_ = 0, depthToView_ = 0;
    std::uint32_t softSlots_ = 0;
    bool fromMaps_ = false;         // the last render's (true) or upload's (false) amounts
    bool resolved_ = false;         // the amounts texture holds the maps' s
    ShadowScene scene_;             // of the last render (resolve reads its G-buffer)
    std::vector<int> layers_;       // per slot: the layer's index in the style (LayerUniforms::sourceIndex)
    std::vector<float> lightsKey_;  // lightsKey of the amounts' frame
    double lastMs_ = 0;
};

}  // namespace primshade::gl::detail
