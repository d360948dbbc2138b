// Mesh import through Assimp, for an allow-list of formats chosen by file extension.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "primshade/geometry/mesh.hpp"

namespace primshade {

// Extensions accepted by importMesh (lower case, with the dot): .obj .ply .stl .off
// .gltf .glb .fbx .dae .3ds .blend
const std::vector<std::string>& supportedMeshExtensions();

// Loads every mesh of the file into one Mesh with node transforms applied, triangulated
// and welded, then prepares it (prepareMesh). Before Assimp sees the file: the extension
// must be on the allow-list (no content sniffing), the file size within the limits, and
// for OFF and PLY the declared element counts must fit in the file and the mesh limits.
// Throws Error with one line naming the file and the cause (no triangles, NaN or infinite
// positions, out-of-range indices, a limit exceeded, Assimp's own message).
Mesh importMesh(const std::filesystem::path& path);

}  // namespace primshade
