// primshade::gl for interactive hosts (the editor): textures a host draws (an ImGui
// image) and the wireframe overlay of a mesh on the view's camera. No GL header here.
#pragma once

#include <memory>
#include <vector>

#include "primshade/core/camera.hpp"
#include "primshade/core/math.hpp"
#include "primshade/geometry/mesh.hpp"

namespace primshade::gl {

class Context;

// An RGBA8 texture filled from the CPU (the editor's BADF grid, the inspection image).
class Texture {
public:
    explicit Texture(Context& context);  // the context must outlive the texture
    ~Texture();
    Texture(const Texture&) = delete;
    Texture& operator=(const Texture&) = delete;
    // width x height x 4 bytes, row 0 first (the host chooses which row it shows on top).
    // `smooth`: linear filtering when drawn scaled, else nearest (pixels stay pixels).
    void upload(const unsigned char* rgba, int width, int height, bool smooth = true);
    unsigned name() const;  // the GL texture name (0 before the first upload)
    int width() const;
    int height() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// The edges of a mesh's triangles as lines, hidden lines removed (a depth pass of the
// triangles first, pushed back by a polygon offset), into an RGBA8 texture: transparent
// where no line is, GL rows (row 0 at the bottom) like Renderer::displayTexture.
class WireframeOverlay {
public:
    explicit WireframeOverlay(Context& context);
    ~WireframeOverlay();
    WireframeOverlay(const WireframeOverlay&) = delete;
    WireframeOverlay& operator=(const WireframeOverlay&) = delete;

    void setMesh(const geometry::Mesh& mesh);
    // Draws the mesh seen by `camera` (objectToWorld first) at width x height in `rgba`
    // (straight alpha). Precondition: a mesh was set.
    void render(const Camera& camera, const Mat4d& objectToWorld, int width, int height, const float rgba[4]);
    unsigned texture() const;
    // The last render's pixels, RGBA8, GL rows (row 0 at the bottom): tests.
    std::vector<unsigned char> readPixels() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Blending off or on in the current context: a UI draws an opaque image (the editor's view)
// without blending, which on a software rasteriser (llvmpipe) saves reading back every
// pixel it covers. Dear ImGui's OpenGL backend turns blending on again for what follows
// (ImDrawCallback_ResetRenderState).
void setBlending(bool on);

}  // namespace primshade::gl
