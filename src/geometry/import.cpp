// importMesh: Assimp behind an allow-list of formats, with header checks first.
//
// Contract (import.hpp): the extension picks the format and only the Assimp loaders that
// claim that extension stay registered, so Assimp never sniffs content into another
// loader. OFF, PLY and binary STL headers are checked against the file size and the mesh
// limits before Assimp opens the file (header_check.hpp).
#include "primshade/geometry/import.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>
#include <numbers>
#include <set>
#include <string_view>
#include <system_error>
#include <vector>

#include <assimp/BaseImporter.h>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/LogStream.hpp>

#include "header_check.hpp"
#include "isolate.hpp"
#include "materials.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/limits.hpp"
#include "primshade/core/text.hpp"
#include "primshade/geometry/preprocess.hpp"
#include "scene_import.hpp"
#include "topology.hpp"

namespace primshade::geometry {

namespace {

std::string lowerExtension(const std::filesystem::path& path) { return toLower(path.extension().string()); }

std::string acceptedList() {
    std::string s;
    for (const std::string& e : supportedMeshExtensions())
        s += (s.empty() ? "" : " ") + e;
    return s;
}

std::string readHead(const std::filesystem::path& path, std::uintmax_t size, const std::string& what) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw Error(what + ": cannot open file");
    std::string head(static_cast<std::size_t>(std::min<std::uintmax_t>(size, detail::kHeaderScanBytes)), '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    return head;
}

struct Instance {
    const aiMesh* mesh;
    aiMatrix4x4 transform;  // mesh to root node space
};

// Every (mesh, accumulated node transform) of the scene, depth first, without recursion.
std::vector<Instance> collectInstances(const aiScene& scene, const std::string& what) {
    std::vector<Instance> out;
    if (!scene.mRootNode)
        return out;
    std::vector<std::pair<const aiNode*, aiMatrix4x4>> stack{{scene.mRootNode, scene.mRootNode->mTransformation}};
    std::size_t vertices = 0, faces = 0;
    while (!stack.empty()) {
        auto [node, m] = stack.back();
        stack.pop_back();
        for (unsigned i = 0; i < node->mNumMeshes; ++i) {
            const unsigned id = node->mMeshes[i];
            if (id >= scene.mNumMeshes || !scene.mMeshes[id])
                throw Error(what + ": node references a missing mesh");
            const aiMesh* mesh = scene.mMeshes[id];
            if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE))
                continue;
            vertices += mesh->mNumVertices;
            faces += mesh->mNumFaces;
            if (vertices > limits::kMaxMeshVertices || faces > limits::kMaxMeshTriangles)
                throw Error(what + ": the scene has more than " + std::to_string(limits::kMaxMeshVertices) +
                            " vertices or " + std::to_string(limits::kMaxMeshTriangles) +
                            " triangles with its node instances (docs/LIMITS.md)");
            out.push_back({mesh, m});
        }
        for (unsigned c = node->mNumChildren; c-- > 0;) {
            if (node->mChildren[c])
                stack.emplace_back(node->mChildren[c], m * node->mChildren[c]->mTransformation);
        }
    }
    return out;
}

// Every face of every mesh has at least one index and every index names a vertex of its
// mesh; else Error. Run before Assimp's own post-processing sees the faces.
void checkFaces(const aiScene& scene, const std::string& what) {
    for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
        const aiMesh* mesh = scene.mMeshes[m];
        if (mesh == nullptr || (mesh->mNumFaces > 0 && mesh->mFaces == nullptr)) {
            throw Error(what + ": mesh " + std::to_string(m) + " has no face data");
        }
        for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
            const aiFace& face = mesh->mFaces[f];
            if (face.mNumIndices == 0 || face.mIndices == nullptr) {
                throw Error(what + ": mesh " + std::to_string(m) + " face " + std::to_string(f) + " has no vertices");
            }
            for (unsigned k = 0; k < face.mNumIndices; ++k) {
                if (face.mIndices[k] >= mesh->mNumVertices) {
                    throw Error(what + ": mesh " + std::to_string(m) + " face " + std::to_string(f) +
                                " refers to vertex " + std::to_string(face.mIndices[k]) + " of " +
                                std::to_string(mesh->mNumVertices));
                }
            }
        }
    }
}

void checkFinitePositions(const aiScene& scene, const std::string& what) {
    for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
        const aiMesh* mesh = scene.mMeshes[m];
        if (!mesh || !mesh->mVertices)
            continue;
        for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
            const aiVector3D& p = mesh->mVertices[v];
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                throw Error(what + ": vertex " + std::to_string(v) + " of mesh \"" + mesh->mName.C_Str() +
                            "\" has a non-finite position (NaN or infinity)");
        }
    }
}

bool finiteNonZero(const aiVector3D& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && (v.x != 0 || v.y != 0 || v.z != 0);
}

// Merges the instances into one mesh; `authored[v]` tells whether v got a usable normal.
// Vertex colours (the first set) and material ids (compactOf: scene material index to the
// mesh's, empty: none) go with the vertices.
Mesh mergeInstances(const std::vector<Instance>& instances, std::vector<char>& authored,
                    const std::vector<std::uint32_t>& compactOf, const std::string& what) {
    Mesh mesh;
    bool anyUv = false, anyColor = false;
    for (const Instance& in : instances) {
        anyUv = anyUv || (in.mesh->HasTextureCoords(0) && in.mesh->mNumUVComponents[0] >= 2);
        anyColor = anyColor || in.mesh->HasVertexColors(0);
    }
    for (const Instance& in : instances) {
        const aiMesh& m = *in.mesh;
        if (!m.mVertices)
            continue;
        const std::uint32_t base = static_cast<std::uint32_t>(mesh.vertexCount());
        aiMatrix3x3 normalMatrix(in.transform);
        const bool mirrored = normalMatrix.Determinant() < 0;
        normalMatrix.Inverse().Transpose();
        const std::uint32_t material = m.mMaterialIndex < compactOf.size() ? compactOf[m.mMaterialIndex] : 0;
        for (unsigned v = 0; v < m.mNumVertices; ++v) {
            const aiVector3D p = in.transform * m.mVertices[v];
            mesh.positions.insert(mesh.positions.end(), {p.x, p.y, p.z});
            aiVector3D n(0, 0, 0);
            if (m.mNormals && finiteNonZero(m.mNormals[v]))
                n = normalMatrix * m.mNormals[v];
            const bool ok = finiteNonZero(n);
            authored.push_back(ok ? 1 : 0);
            if (ok)
                n.Normalize();
            mesh.normals.insert(mesh.normals.end(), {n.x, n.y, n.z});
            if (anyUv) {
                const bool has = m.HasTextureCoords(0) && m.mNumUVComponents[0] >= 2;
                const aiVector3D uv = has ? m.mTextureCoords[0][v] : aiVector3D(0, 0, 0);
                mesh.uvs.insert(mesh.uvs.end(), {uv.x, uv.y});
            }
            if (anyColor) {
                const aiColor4D c = m.HasVertexColors(0) ? m.mColors[0][v] : aiColor4D(1, 1, 1, 1);
                for (const float x : {c.r, c.g, c.b, c.a}) {
                    mesh.colors.push_back(std::isfinite(x) ? std::max(x, 0.0f) : 1.0f);
                }
            }
            if (!compactOf.empty()) {
                mesh.materialIds.push_back(material);
            }
        }
        for (unsigned f = 0; f < m.mNumFaces; ++f) {
            const aiFace& face = m.mFaces[f];
            if (face.mNumIndices != 3 || !face.mIndices)
                continue;  // points and lines
            std::uint32_t tri[3];
            for (int k = 0; k < 3; ++k) {
                if (face.mIndices[k] >= m.mNumVertices)
                    throw Error(what + ": face " + std::to_string(f) + " of mesh \"" + m.mName.C_Str() +
                                "\" references vertex " + std::to_string(face.mIndices[k]) + ", but the mesh has " +
                                plural(m.mNumVertices, "vertex", "vertices"));
                tri[k] = base + face.mIndices[k];
            }
            if (mirrored)
                std::swap(tri[1], tri[2]);  // keep counter-clockwise front faces
            mesh.indices.insert(mesh.indices.end(), tri, tri + 3);
        }
    }
    return mesh;
}

// Position-welds a mesh without shading attributes worth keeping (STL): one vertex per
// distinct position, numbered by first occurrence.
void weldPositions(Mesh& mesh) {
    const detail::Topology topo = detail::buildTopology(mesh);
    Mesh out;
    out.materials = std::move(mesh.materials);
    out.textures = std::move(mesh.textures);
    out.positions.resize(3 * topo.weldedCount());
    for (std::size_t w = 0; w < topo.weldedCount(); ++w)
        detail::store3(out.positions, w, topo.position(mesh, static_cast<std::uint32_t>(w)));
    out.indices = topo.triangles;
    mesh = std::move(out);
}

// Drops triangles without area (two corners at one position, or all three on a line);
// Error when none is left.
void removeDegenerateTriangles(Mesh& mesh, const std::string& what) {
    std::vector<std::uint32_t> kept;
    kept.reserve(mesh.indices.size());
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const std::uint32_t* c = &mesh.indices[3 * t];
        const detail::V3 p0 = detail::load3(mesh.positions, c[0]), p1 = detail::load3(mesh.positions, c[1]),
                         p2 = detail::load3(mesh.positions, c[2]);
        const detail::V3 n = detail::cross(p1 - p0, p2 - p0);
        if (detail::dot(n, n) > 0)
            kept.insert(kept.end(), c, c + 3);
    }
    if (kept.empty())
        throw Error(what + ": no renderable triangles (" +
                    (mesh.triangleCount() == 1
                         ? std::string("its one triangle has")
                         : "all its " + std::to_string(mesh.triangleCount()) + " triangles have") +
                    " no area)");
    mesh.indices = std::move(kept);
}

// What Assimp gives: the merged instances before validation and normals, which vertices
// have an authored normal, the file's up axis and Assimp's "out of range" complaints.
struct RawImport {
    Mesh mesh;
    std::vector<char> authored;
    std::vector<char> facts;      // [0]: FileUpAxis; [1..]: the first out-of-range message (text)
    std::vector<char> scene;      // serializeAnimatedScene's bytes, when asked for
    std::vector<char> materials;  // serializeMaterials' bytes
    std::vector<char> notes;      // warnings of the material import, one a line
};

// Collects what Assimp's loaders log about indices out of range (they clamp or drop
// such faces and go on). Installed in the child only: DefaultLogger is process-global.
class RangeLog : public Assimp::LogStream {
public:
    void write(const char* message) override {
        const std::string_view m(message);
        if (m.find("out of range") != std::string_view::npos ||
            m.find("Invalid face index") != std::string_view::npos) {
            if (count_++ == 0) {
                first_ = message;
                while (!first_.empty() && (first_.back() == '\n' || first_.back() == '\r')) {
                    first_.pop_back();
                }
                const auto colon = first_.find(", ");
                if (first_.rfind("Error, ", 0) == 0 || first_.rfind("Warn, ", 0) == 0) {
                    first_ = first_.substr(colon + 2);
                }
                const auto t = first_.find("T0: ");
                if (t != std::string::npos) {
                    first_ = first_.substr(t + 4);
                }
            }
        }
    }
    std::size_t count() const { return count_; }
    const std::string& first() const { return first_; }

private:
    std::size_t count_ = 0;
    std::string first_;
};

// Assimp's wordings of "nothing to render" (validation, OFF, OptimizeMeshes, SortByPType).
bool isNoFacesMessage(const std::string& why) {
    for (const char* m : {"contains no faces", "contains no vertices", "No meshes remaining", "no valid faces",
                          "no meshes", "No meshes", "mNumMeshes is 0"}) {
        if (why.find(m) != std::string::npos) {
            return true;
        }
    }
    return false;
}

FileUpAxis declaredUpAxis(const aiScene& scene, const std::string& ext) {
    if (ext == ".blend") {
        return FileUpAxis::Z;
    }
    if (ext == ".fbx" && scene.mMetaData != nullptr) {
        int axis = -1;
        if (scene.mMetaData->Get("UpAxis", axis)) {
            return axis == 2 ? FileUpAxis::Z : (axis == 1 ? FileUpAxis::Y : FileUpAxis::Unknown);
        }
    }
    if (ext == ".dae") {
        return FileUpAxis::Y;  // Assimp turns <up_axis>Z_UP</up_axis> to Y itself
    }
    return FileUpAxis::Unknown;
}

// Reads the file with Assimp, with only the loaders that claim `ext` registered. Runs in
// the importer's child process (isolate.hpp): no TBB, no shared state.
RawImport readWithAssimp(const std::filesystem::path& path, const std::string& ext, const std::string& what,
                         bool withScene) {
    // One importer per call (no global state). Only the loaders claiming this extension
    // stay registered; the others are unregistered (which does not delete them) and
    // deleted here.
    Assimp::Importer importer;
    struct LoggerScope {
        RangeLog* log = new RangeLog;  // owned by the logger once attached
        LoggerScope() {
            Assimp::DefaultLogger::create("", Assimp::Logger::NORMAL, 0);
            Assimp::DefaultLogger::get()->attachStream(log, Assimp::Logger::Warn | Assimp::Logger::Err);
        }
        LoggerScope(const LoggerScope&) = delete;
        LoggerScope& operator=(const LoggerScope&) = delete;
        ~LoggerScope() { Assimp::DefaultLogger::kill(); }
    } logger;
    std::vector<std::unique_ptr<Assimp::BaseImporter>> removed;
    for (std::size_t i = importer.GetImporterCount(); i-- > 0;) {
        Assimp::BaseImporter* loader = importer.GetImporter(i);
        if (!loader)
            continue;
        std::set<std::string> exts;
        loader->GetExtensionList(exts);
        if (exts.count(ext.substr(1)))
            continue;
        importer.UnregisterLoader(loader);
        removed.emplace_back(loader);
    }
    if (importer.GetImporterIndex(ext.c_str()) == static_cast<std::size_t>(-1))
        throw Error(what + ": this Assimp build has no loader for \"" + ext + "\"");

    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    importer.SetPropertyBool(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, true);
    // Positions are checked before welding: JoinIdenticalVertices would merge a NaN
    // vertex into another one and hide it.
    // Faces are checked before triangulation: Debian's Assimp asserts (and aborts) in its
    // Triangulate step on faces that its loaders let through (docs/KNOWN_ISSUES.md).
    const aiScene* scene = nullptr;
    try {
        scene = importer.ReadFile(path.string(), aiProcess_ValidateDataStructure);
        if (scene)
            checkFaces(*scene, what);
        if (scene)
            scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_SortByPType);
        if (scene)
            checkFinitePositions(*scene, what);
        if (scene)
            scene = importer.ApplyPostProcessing(aiProcess_JoinIdenticalVertices);
    } catch (const Error&) {
        throw;
    } catch (const std::exception&) {
        throw Error(what + ": not a readable " + ext + " file (damaged, truncated or in another format)");
    }
    if (!scene) {
        std::string why = importer.GetErrorString();
        std::replace(why.begin(), why.end(), '\n', ' ');
        if (isNoFacesMessage(why)) {
            throw Error(noTrianglesMessage(what));
        }
        // The loader's own words (a parser's token names, Assimp's structure checks) mean
        // nothing to the user: the file is not what its extension says, or it is damaged.
        throw Error(what + ": not a readable " + ext + " file (damaged, truncated or in another format)");
    }

    RawImport raw;
    const std::vector<Instance> instances = collectInstances(*scene, what);
    std::vector<char> used(scene->mNumMaterials, 0);
    for (const Instance& in : instances) {
        if (in.mesh->mMaterialIndex < scene->mNumMaterials) {
            used[in.mesh->mMaterialIndex] = 1;
        }
    }
    detail::MaterialImport materials = detail::extractMaterials(*scene, used, path, what);
    // Assimp's stand-in for a file without materials names nothing of the file's.
    if (materials.materials.size() == 1 && materials.materials[0].name == AI_DEFAULT_MATERIAL_NAME &&
        materials.materials[0].baseColorTexture < 0 && materials.materials[0].normalTexture < 0) {
        materials.materials.clear();
    }
    // One material: its name and colour, no per-vertex ids (all 0).
    const std::vector<std::uint32_t> noIds;
    raw.mesh =
        mergeInstances(instances, raw.authored, materials.materials.size() > 1 ? materials.compactOf : noIds, what);
    {
        const std::string bytes = detail::serializeMaterials(materials.materials, materials.textures);
        raw.materials.assign(bytes.begin(), bytes.end());
        for (const std::string& w : materials.warnings) {
            raw.notes.insert(raw.notes.end(), w.begin(), w.end());
            raw.notes.push_back('\n');
        }
    }
    raw.facts.push_back(static_cast<char>(declaredUpAxis(*scene, ext)));
    if (logger.log->count() > 0) {
        const std::string note = logger.log->first() + " (" + std::to_string(logger.log->count()) +
                                 (logger.log->count() == 1 ? " time" : " times") + ")";
        raw.facts.insert(raw.facts.end(), note.begin(), note.end());
    }
    if (withScene) {
        const std::string bytes = detail::serializeAnimatedScene(
            detail::extractAnimatedScene(*scene, what, materials.materials.size() > 1 ? materials.compactOf : noIds));
        raw.scene.assign(bytes.begin(), bytes.end());
    }
    return raw;
}

// RawImport through the child's pipe: for each of positions, normals, uvs, indices and
// authored, a 64-bit element count and the elements' bytes (same process image, so the
// same layout and byte order).
template <typename T>
void put(std::string& out, const std::vector<T>& v) {
    const std::uint64_t n = v.size();
    out.append(reinterpret_cast<const char*>(&n), sizeof n);
    if (!v.empty()) {
        out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    }
}

template <typename T>
void take(std::string_view& in, std::vector<T>& v, const std::string& what) {
    std::uint64_t n = 0;
    if (in.size() < sizeof n) {
        throw Error(what + ": the importer's answer is truncated");
    }
    std::memcpy(&n, in.data(), sizeof n);
    in.remove_prefix(sizeof n);
    if (n > in.size() / sizeof(T)) {
        throw Error(what + ": the importer's answer is truncated");
    }
    v.resize(static_cast<std::size_t>(n));
    if (!v.empty()) {
        std::memcpy(v.data(), in.data(), v.size() * sizeof(T));
    }
    in.remove_prefix(v.size() * sizeof(T));
}

std::string serialize(const RawImport& raw) {
    std::string out;
    put(out, raw.mesh.positions);
    put(out, raw.mesh.normals);
    put(out, raw.mesh.uvs);
    put(out, raw.mesh.indices);
    put(out, raw.mesh.colors);
    put(out, raw.mesh.materialIds);
    put(out, raw.authored);
    put(out, raw.facts);
    put(out, raw.scene);
    put(out, raw.materials);
    put(out, raw.notes);
    return out;
}

RawImport deserialize(const std::string& bytes, const std::string& what) {
    std::string_view in(bytes);
    RawImport raw;
    take(in, raw.mesh.positions, what);
    take(in, raw.mesh.normals, what);
    take(in, raw.mesh.uvs, what);
    take(in, raw.mesh.indices, what);
    take(in, raw.mesh.colors, what);
    take(in, raw.mesh.materialIds, what);
    take(in, raw.authored, what);
    take(in, raw.facts, what);
    take(in, raw.scene, what);
    take(in, raw.materials, what);
    take(in, raw.notes, what);
    const std::size_t n = raw.mesh.positions.size() / 3;
    if (!in.empty() || raw.mesh.positions.size() % 3 != 0 || raw.mesh.normals.size() != raw.mesh.positions.size() ||
        raw.authored.size() != n || (!raw.mesh.uvs.empty() && raw.mesh.uvs.size() != n * 2) ||
        (!raw.mesh.colors.empty() && raw.mesh.colors.size() != n * 4) ||
        (!raw.mesh.materialIds.empty() && raw.mesh.materialIds.size() != n)) {
        throw Error(what + ": the importer's answer is inconsistent");
    }
    detail::deserializeMaterials(std::string_view(raw.materials.data(), raw.materials.size()), raw.mesh.materials,
                                 raw.mesh.textures, what);
    for (const std::uint32_t id : raw.mesh.materialIds) {
        if (id >= raw.mesh.materials.size()) {
            throw Error(what + ": the importer's answer is inconsistent");
        }
    }
    return raw;
}

// The largest answer a mesh within the limits gives (positions, normals, uvs, colours,
// material ids, authored per vertex; indices per triangle; the decoded textures), with
// room for the counts and the material names.
constexpr std::size_t kMaxAnswerBytes = limits::kMaxMeshVertices * (3 * 4 + 3 * 4 + 2 * 4 + 4 * 4 + 4 + 1) +
                                        limits::kMaxMeshTriangles * 3 * 4 + limits::kMaxTextureBytes +
                                        limits::kMaxMaterials * (limits::kMaxNameLength + 64) + 16384;

}  // namespace

const std::vector<std::string>& supportedMeshExtensions() {
    static const std::vector<std::string> kExtensions = {".obj", ".ply", ".stl", ".off", ".gltf",
                                                         ".glb", ".fbx", ".dae", ".3ds", ".blend"};
    return kExtensions;
}

std::string noTrianglesMessage(const std::string& what) {
    return what + ": no triangles to render (the file has no faces, or only points and lines)";
}

namespace {

Mesh importImpl(const std::filesystem::path& path, const ImportOptions& options, AnimatedScene* animated,
                ImportReport* report) {
    const std::string what = path.string();
    const std::string ext = lowerExtension(path);
    {
        std::error_code dirEc;
        if (std::filesystem::is_directory(path, dirEc))
            throw Error(what + ": is a folder, expected a mesh file");
    }
    const auto& allowed = supportedMeshExtensions();
    if (std::find(allowed.begin(), allowed.end(), ext) == allowed.end())
        throw Error(what + ": unsupported mesh format \"" + (ext.empty() ? std::string("(no extension)") : ext) +
                    "\"; accepted: " + acceptedList());

    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw Error(what + ": no such file");
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (ec)
        throw Error(what + ": cannot read file size: " + ec.message());
    if (size == 0)
        throw Error(what + ": file is empty");
    if (size > limits::kMaxMeshFileBytes)
        throw Error(what + ": file is " + std::to_string(size) + " bytes, more than the limit of " +
                    std::to_string(limits::kMaxMeshFileBytes) + " (docs/LIMITS.md)");
    if (ext == ".off" || ext == ".ply" || ext == ".stl" || ext == ".glb") {
        const std::string head = readHead(path, size, what);
        if (ext == ".off")
            detail::checkOffHeader(head, size, what);
        if (ext == ".ply")
            detail::checkPlyHeader(head, size, what);
        if (ext == ".stl")
            detail::checkStlHeader(head, size, what);
        if (ext == ".glb")
            detail::checkGlbHeader(head, size, what);
    }

    RawImport raw;
    if (options.isolate) {
        detail::IsolationLimits limits;
        limits.seconds = options.timeoutSeconds;
        limits.memoryBytes = options.memoryBytes;
        limits.maxAnswerBytes = kMaxAnswerBytes * (animated != nullptr ? 3 : 1);
        raw = deserialize(
            detail::runIsolated([&] { return serialize(readWithAssimp(path, ext, what, animated != nullptr)); }, limits,
                                what),
            what);
    } else {
        raw = readWithAssimp(path, ext, what, animated != nullptr);
    }
    if (animated != nullptr) {
        *animated = detail::deserializeAnimatedScene(std::string_view(raw.scene.data(), raw.scene.size()), what);
    }
    Mesh& mesh = raw.mesh;
    const std::vector<char>& authored = raw.authored;
    if (mesh.triangleCount() == 0)
        throw Error(noTrianglesMessage(what));
    validateMesh(mesh, what);
    removeDegenerateTriangles(mesh, what);
    if (report != nullptr && !raw.facts.empty()) {
        report->up = static_cast<FileUpAxis>(raw.facts[0]);
        if (raw.facts.size() > 1) {
            report->warnings.push_back(what + ": faces with a vertex index out of range were dropped or clamped by " +
                                       "the reader: " + std::string(raw.facts.begin() + 1, raw.facts.end()));
        }
    }
    if (report != nullptr) {
        std::string line;
        for (const char c : raw.notes) {
            if (c == '\n') {
                report->warnings.push_back(line);
                line.clear();
            } else {
                line += c;
            }
        }
    }

    const bool allAuthored = std::all_of(authored.begin(), authored.end(), [](char a) { return a != 0; });
    const bool noneAuthored = std::none_of(authored.begin(), authored.end(), [](char a) { return a != 0; });
    if (options.creaseAngleDeg || ext == ".stl" || noneAuthored) {
        // Normals from the geometry: position-welded (the file's split vertices and STL's
        // facet normals carry no smoothing groups), hard edges beyond the crease angle.
        if (mesh.uvs.empty() && mesh.colors.empty() && mesh.materialIds.empty()) {
            weldPositions(mesh);
        } else {
            mesh.normals.clear();
        }
        computeNormalsWithCreases(mesh, options.creaseAngleDeg.value_or(kDefaultCreaseAngleDeg));
    } else if (!allAuthored) {
        const std::vector<float> given = mesh.normals;
        computeNormals(mesh);
        for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
            if (authored[v])
                std::copy_n(&given[3 * v], 3, &mesh.normals[3 * v]);
        }
    }
    prepareMesh(mesh);
    return std::move(mesh);
}

}  // namespace

Mesh importMesh(const std::filesystem::path& path, const ImportOptions& options, ImportReport* report) {
    return importImpl(path, options, nullptr, report);
}

SceneImport importScene(const std::filesystem::path& path, const ImportOptions& options, ImportReport* report) {
    SceneImport out;
    out.mesh = importImpl(path, options, &out.scene, report);
    if (out.scene.animated() && !out.scene.bindMesh.indices.empty()) {
        out.scene.bindMesh.materials = out.mesh.materials;  // every pose shows them (poseMesh)
        out.scene.bindMesh.textures = out.mesh.textures;
        validateMesh(out.scene.bindMesh, path.string());
    }
    return out;
}

}  // namespace primshade::geometry
