// The appearance of the renderer's mesh on the GPU (internal to primshade::gl; SPEC §4c):
// vertex colours and UVs as attributes 4 and 5, the materials' factors and textures, and
// the index ranges of each material's triangles.
#pragma once

#include <epoxy/gl.h>

#include <cstdint>
#include <string>
#include <vector>

#include "primshade/geometry/mesh.hpp"

namespace primshade::gl::detail {

// The mesh's triangles grouped by material, as the G-buffer pass draws them (stable: each
// material's triangles in mesh order; materialIds of a triangle's first vertex, clamped to
// the materials, 0 without them): the sorted indices, and material m's triangles
// [first[m], first[m + 1]) of them (max(materials, 1) + 1 entries).
struct MaterialOrder {
    std::vector<std::uint32_t> indices;
    std::vector<std::size_t> first;
};
MaterialOrder materialOrder(const geometry::Mesh& mesh);

class MeshAppearance {
public:
    MeshAppearance() = default;
    ~MeshAppearance() = default;  // release() with the context current (Renderer's ~Impl)
    MeshAppearance(const MeshAppearance&) = delete;
    MeshAppearance& operator=(const MeshAppearance&) = delete;

    // The appearance of `mesh` (Mesh::hasAppearance; else none: active() is false and
    // attributes 4 and 5 of `vao` are disabled). Re-uploads `indexBuffer` (the mesh's
    // indices, already bound to `vao`) sorted by material; a texture object per texture
    // and role (sRGB base colour, linear normal map), mipmapped, trilinear, repeating; a
    // texture beyond GL_MAX_TEXTURE_SIZE is left out.
    void set(const geometry::Mesh& mesh, GLuint vao, GLuint indexBuffer);
    bool active() const { return active_; }
    // The mesh's material names (Mesh::materials; empty without materials), with or
    // without an appearance.
    const std::vector<std::string>& materialNames() const { return names_; }

    // The G-buffer pass's draws with `program` (gbuffer.frag with PRIMSHADE_ALBEDO) and
    // `vao` bound: each material's triangles with its factor, textures (units 5 and 6) and
    // index; normal maps only when `normalMaps`.
    void draw(GLuint program, bool normalMaps) const;

    void release();

private:
    struct Material {
        float baseColor[4] = {1, 1, 1, 1};
        GLuint baseTexture = 0;
        GLuint normalTexture = 0;
    };
    struct DrawRun {
        std::uint32_t material = 0;
        GLsizei first = 0;  // indices
        GLsizei count = 0;
    };
    bool active_ = false;
    GLuint buffers_[2] = {0, 0};  // colours (rgba), uvs
    std::vector<Material> materials_;
    std::vector<GLuint> textures_;  // every texture object of materials_
    std::vector<DrawRun> runs_;
    std::vector<std::string> names_;
};

}  // namespace primshade::gl::detail
