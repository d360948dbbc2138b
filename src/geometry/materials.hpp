// Materials and textures out of Assimp (internal to primshade::geometry; SPEC §4c): read in
// the importer's child process (import.cpp), textures decoded there with stb_image, sent
// back as bytes and checked in the parent.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "primshade/geometry/mesh.hpp"

struct aiScene;

namespace primshade::geometry::detail {

struct MaterialImport {
    std::vector<MeshMaterial> materials;   // the materials the triangle meshes use, by scene index
    std::vector<MeshTexture> textures;     // each image once, whichever materials use it
    std::vector<std::uint32_t> compactOf;  // scene material index -> index in materials
    std::vector<std::string> warnings;     // "<file>: texture ... not found ..." and the like
};

// The materials that `used[i]` marks (scene material i), in scene order, with their
// base-colour factor and texture and their normal map. A texture that is missing,
// unreadable or beyond the limits (docs/LIMITS.md, "Textures") is a warning naming it,
// never an Error; the material keeps its factor. External files are looked up relative
// to `model`'s folder (then by file name there). Throws Error beyond kMaxMaterials.
MaterialImport extractMaterials(const aiScene& scene, const std::vector<char>& used, const std::filesystem::path& model,
                                const std::string& what);

std::string serializeMaterials(const std::vector<MeshMaterial>& materials, const std::vector<MeshTexture>& textures);
// Throws Error("<what>: the importer's answer is ...") for truncated or inconsistent bytes.
void deserializeMaterials(std::string_view bytes, std::vector<MeshMaterial>& materials,
                          std::vector<MeshTexture>& textures, const std::string& what);

}  // namespace primshade::geometry::detail
