// Mesh import through Assimp, for an allow-list of formats chosen by file extension.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "primshade/core/limits.hpp"
#include "primshade/geometry/animation.hpp"
#include "primshade/geometry/mesh.hpp"

namespace primshade::geometry {

// Extensions accepted by importMesh (lower case, with the dot): .obj .ply .stl .off
// .gltf .glb .fbx .dae .3ds .blend
const std::vector<std::string>& supportedMeshExtensions();

// Loads every mesh of the file into one Mesh with node transforms applied (normals by the
// inverse transpose; mirroring transforms keep counter-clockwise front faces), triangulated
// and welded (vertices identical in every attribute merged), then prepares it
// (prepareMesh). Points and lines are dropped. Authored normals are kept; a mesh without
// them is position-welded and gets angle-weighted normals with hard edges where faces meet
// at more than the crease angle (ImportOptions; STL facet normals count as none); vertices
// with a normal among some without keep theirs, the others get smooth ones. UVs: the first set; meshes without UVs in a
// file with some get (0, 0). Before Assimp sees the file: the extension must be on the allow-list (no content
// sniffing), the file size within the limits, and for OFF and PLY the declared element counts must fit in the file and
// the mesh limits. Throws Error with one line "<file>: <cause>" (unsupported extension, listing the accepted ones;
// missing or empty file; a folder; no triangles or only degenerate ones: "no renderable triangles"; NaN or infinite
// positions; out-of-range indices; a limit exceeded; Assimp's own message). Checks and limits: docs/LIMITS.md,
// "Meshes". Thread-safe: one Assimp importer per call.
//
// Assimp runs in a child process (ImportOptions::isolate), because Debian's Assimp has
// faults that malformed files reach (docs/KNOWN_ISSUES.md): a file that crashes it, makes
// it abort, loop or allocate beyond the limits gives an Error here, and this process goes
// on. The child is made with fork(): call importMesh before starting threads that hold
// locks the importer needs (the CLI imports first), or with isolate = false.
// Faces meeting at more than this (between their normals) are hard edges when normals are
// computed: a cube stays flat, a sphere of 12 or more segments smooth (Blender's "auto
// smooth"). The same for every format.
constexpr double kDefaultCreaseAngleDeg = 60;

struct ImportOptions {
    // Normals: absent keeps the file's normals and computes the missing ones with
    // kDefaultCreaseAngleDeg; a value recomputes every normal with that crease angle in
    // degrees (0: flat, every face its own; 180: smooth everywhere).
    std::optional<double> creaseAngleDeg;
    bool isolate = true;                                      // false: Assimp in this process
    double timeoutSeconds = limits::kMaxImportSeconds;        // the child is stopped beyond it
    std::size_t memoryBytes = limits::kMaxImportMemoryBytes;  // the child's address space beyond the parent's
};

// The up axis a file declares: FBX's UpAxis metadata, Blender files (Z up); Collada's
// <up_axis> Assimp applies itself (so Y). Unknown: the format says nothing (Y assumed).
enum class FileUpAxis { Unknown, Y, Z };

// What an import found besides the mesh.
struct ImportReport {
    FileUpAxis up = FileUpAxis::Unknown;
    // One line each, "<file>: ...", for things the user should know that are no error
    // (faces whose vertex index was out of range, dropped or clamped by the reader).
    std::vector<std::string> warnings;
};

Mesh importMesh(const std::filesystem::path& path, const ImportOptions& options = {}, ImportReport* report = nullptr);

// The message for a file without a face to render, whatever the reader said.
std::string noTrianglesMessage(const std::string& what);

// importMesh, and what the file says moves: its nodes, first animation (node tracks, bones
// and weights, morph targets and their weights) and cameras (animation.hpp), read by the
// same child process. `scene.animated()` is false for a still file (then `mesh` is all
// there is, and `scene` still holds the file's cameras and nodes for --camera-from-file).
// Extra checks: morph targets within 64 Mi numbers, animations within 8 Mi keys; the
// answer is checked index by index before anything is posed.
struct SceneImport {
    Mesh mesh;            // as importMesh gives it (the bind pose, prepared)
    AnimatedScene scene;  // parts in their own spaces, posed with posePrepared
};
SceneImport importScene(const std::filesystem::path& path, const ImportOptions& options = {},
                        ImportReport* report = nullptr);

}  // namespace primshade::geometry
