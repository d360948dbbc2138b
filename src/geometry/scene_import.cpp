// Animated scenes out of Assimp (scene_import.hpp). Assimp's matrices are column vectors
// (p' = M p, a1..d4 row-major); ours are row vectors, so each is transposed on the way.
#include "scene_import.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <type_traits>
#include <unordered_map>

#include <assimp/scene.h>

#include "primshade/core/error.hpp"
#include "primshade/core/limits.hpp"

namespace primshade::geometry::detail {

namespace {

// Morph-target floats and animation keys beyond these are refused (docs/LIMITS.md).
constexpr std::size_t kMaxMorphFloats = std::size_t{64} << 20;
constexpr std::size_t kMaxAnimationKeys = std::size_t{8} << 20;
constexpr double kDefaultTicksPerSecond = 25;

Mat4d toRowVector(const aiMatrix4x4& a) {
    Mat4d m{};
    for (unsigned r = 0; r < 4; ++r) {
        for (unsigned c = 0; c < 4; ++c) {
            m[r][c] = a[c][r];
        }
    }
    return m;
}

Vec3d vec(const aiVector3D& v) { return {v.x, v.y, v.z}; }

bool finiteNonZero(const aiVector3D& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && (v.x != 0 || v.y != 0 || v.z != 0);
}

}  // namespace

AnimatedScene extractAnimatedScene(const aiScene& scene, const std::string& what,
                                   const std::vector<std::uint32_t>& compactOf) {
    AnimatedScene out;
    if (scene.mRootNode == nullptr) {
        return out;
    }
    // Nodes in preorder (parents first), without recursion.
    std::vector<const aiNode*> nodes;
    std::unordered_map<std::string, std::int32_t> byName;
    std::vector<std::pair<const aiNode*, std::int32_t>> stack{{scene.mRootNode, -1}};
    while (!stack.empty()) {
        const auto [node, parent] = stack.back();
        stack.pop_back();
        const auto index = static_cast<std::int32_t>(nodes.size());
        nodes.push_back(node);
        SceneNode n;
        n.parent = parent;
        n.local = toRowVector(node->mTransformation);
        out.nodes.push_back(n);
        byName.emplace(node->mName.C_Str(), index);
        for (unsigned c = node->mNumChildren; c-- > 0;) {
            if (node->mChildren[c] != nullptr) {
                stack.emplace_back(node->mChildren[c], index);
            }
        }
        if (nodes.size() > limits::kMaxMeshVertices) {
            throw Error(what + ": more nodes than the limit of " + std::to_string(limits::kMaxMeshVertices));
        }
    }
    const auto nodeNamed = [&](const aiString& name) {
        const auto it = byName.find(name.C_Str());
        return it == byName.end() ? -1 : it->second;
    };

    // Parts: every (node, triangle mesh) in the mesh's own space.
    bool anyUv = false, anyColor = false, allNormals = true;
    for (const aiNode* node : nodes) {
        for (unsigned i = 0; i < node->mNumMeshes; ++i) {
            const unsigned id = node->mMeshes[i];
            if (id >= scene.mNumMeshes || scene.mMeshes[id] == nullptr) {
                throw Error(what + ": node references a missing mesh");
            }
            const aiMesh& m = *scene.mMeshes[id];
            anyUv = anyUv || (m.HasTextureCoords(0) && m.mNumUVComponents[0] >= 2);
            anyColor = anyColor || m.HasVertexColors(0);
        }
    }
    Mesh& bind = out.bindMesh;
    std::size_t morphFloats = 0;
    for (std::size_t ni = 0; ni < nodes.size(); ++ni) {
        const aiNode* node = nodes[ni];
        for (unsigned i = 0; i < node->mNumMeshes; ++i) {
            const aiMesh& m = *scene.mMeshes[node->mMeshes[i]];
            if ((m.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0 || m.mVertices == nullptr) {
                continue;
            }
            ScenePart part;
            part.node = static_cast<std::int32_t>(ni);
            part.firstVertex = static_cast<std::uint32_t>(bind.vertexCount());
            part.vertexCount = m.mNumVertices;
            part.firstIndex = static_cast<std::uint32_t>(bind.indices.size());
            if (bind.vertexCount() + m.mNumVertices > limits::kMaxMeshVertices) {
                throw Error(what + ": the scene has more than " + std::to_string(limits::kMaxMeshVertices) +
                            " vertices with its node instances (docs/LIMITS.md)");
            }
            const bool hasUv = m.HasTextureCoords(0) && m.mNumUVComponents[0] >= 2;
            for (unsigned v = 0; v < m.mNumVertices; ++v) {
                const aiVector3D& p = m.mVertices[v];
                bind.positions.insert(bind.positions.end(), {p.x, p.y, p.z});
                const aiVector3D n = m.mNormals != nullptr ? m.mNormals[v] : aiVector3D(0, 0, 0);
                allNormals = allNormals && finiteNonZero(n);
                bind.normals.insert(bind.normals.end(), {n.x, n.y, n.z});
                if (anyUv) {
                    const aiVector3D uv = hasUv ? m.mTextureCoords[0][v] : aiVector3D(0, 0, 0);
                    bind.uvs.insert(bind.uvs.end(), {uv.x, uv.y});
                }
                if (anyColor) {
                    const aiColor4D c = m.HasVertexColors(0) ? m.mColors[0][v] : aiColor4D(1, 1, 1, 1);
                    for (const float x : {c.r, c.g, c.b, c.a}) {
                        bind.colors.push_back(std::isfinite(x) ? std::max(x, 0.0f) : 1.0f);
                    }
                }
                if (!compactOf.empty()) {
                    bind.materialIds.push_back(m.mMaterialIndex < compactOf.size() ? compactOf[m.mMaterialIndex] : 0);
                }
            }
            for (unsigned f = 0; f < m.mNumFaces; ++f) {
                const aiFace& face = m.mFaces[f];
                if (face.mNumIndices != 3 || face.mIndices == nullptr) {
                    continue;
                }
                for (int k = 0; k < 3; ++k) {
                    if (face.mIndices[k] >= m.mNumVertices) {
                        throw Error(what + ": face " + std::to_string(f) + " refers to a missing vertex");
                    }
                    bind.indices.push_back(part.firstVertex + face.mIndices[k]);
                }
            }
            if (bind.indices.size() / 3 > limits::kMaxMeshTriangles) {
                throw Error(what + ": the scene has more than " + std::to_string(limits::kMaxMeshTriangles) +
                            " triangles with its node instances (docs/LIMITS.md)");
            }
            part.indexCount = static_cast<std::uint32_t>(bind.indices.size()) - part.firstIndex;
            // Bones and their weights.
            std::vector<std::vector<BoneWeight>> perVertex;
            for (unsigned b = 0; b < m.mNumBones; ++b) {
                const aiBone* bone = m.mBones[b];
                const std::int32_t boneNode = bone != nullptr ? nodeNamed(bone->mName) : -1;
                if (boneNode < 0) {
                    continue;  // a bone without a node cannot move
                }
                if (perVertex.empty()) {
                    perVertex.resize(m.mNumVertices);
                }
                const auto boneIndex = static_cast<std::int32_t>(part.bones.size());
                part.bones.push_back({boneNode, toRowVector(bone->mOffsetMatrix)});
                for (unsigned w = 0; w < bone->mNumWeights; ++w) {
                    const aiVertexWeight& vw = bone->mWeights[w];
                    if (vw.mVertexId < m.mNumVertices && std::isfinite(vw.mWeight) && vw.mWeight > 0) {
                        perVertex[vw.mVertexId].push_back({boneIndex, vw.mWeight});
                    }
                }
            }
            if (!part.bones.empty()) {
                part.weightStart.push_back(0);
                for (const auto& list : perVertex) {
                    part.weights.insert(part.weights.end(), list.begin(), list.end());
                    part.weightStart.push_back(static_cast<std::uint32_t>(part.weights.size()));
                }
            }
            // Morph targets (absolute positions and normals).
            bool morphNormals = m.mNumAnimMeshes > 0;
            for (unsigned a = 0; a < m.mNumAnimMeshes; ++a) {
                const aiAnimMesh* am = m.mAnimMeshes[a];
                if (am == nullptr || am->mVertices == nullptr || am->mNumVertices != m.mNumVertices) {
                    throw Error(what + ": morph target " + std::to_string(a) + " of mesh \"" + m.mName.C_Str() +
                                "\" does not match its mesh");
                }
                morphNormals = morphNormals && am->mNormals != nullptr;
            }
            morphFloats += std::size_t{m.mNumAnimMeshes} * m.mNumVertices * 3 * (morphNormals ? 2 : 1);
            if (morphFloats > kMaxMorphFloats) {
                throw Error(what + ": the morph targets hold more than " + std::to_string(kMaxMorphFloats) +
                            " numbers (docs/LIMITS.md)");
            }
            part.morphTargets = static_cast<std::int32_t>(m.mNumAnimMeshes);
            for (unsigned a = 0; a < m.mNumAnimMeshes; ++a) {
                const aiAnimMesh& am = *m.mAnimMeshes[a];
                for (unsigned v = 0; v < m.mNumVertices; ++v) {
                    part.morphPositions.insert(part.morphPositions.end(),
                                               {am.mVertices[v].x, am.mVertices[v].y, am.mVertices[v].z});
                    if (morphNormals) {
                        part.morphNormals.insert(part.morphNormals.end(),
                                                 {am.mNormals[v].x, am.mNormals[v].y, am.mNormals[v].z});
                    }
                }
            }
            out.parts.push_back(std::move(part));
        }
    }
    if (!allNormals) {
        bind.normals.clear();
        for (ScenePart& p : out.parts) {
            p.morphNormals.clear();
        }
    }

    // The first animation.
    std::size_t keys = 0;
    const auto countKeys = [&](std::size_t n) {
        keys += n;
        if (keys > kMaxAnimationKeys) {
            throw Error(what + ": the animation has more than " + std::to_string(kMaxAnimationKeys) +
                        " keys (docs/LIMITS.md)");
        }
    };
    if (scene.mNumAnimations > 0 && scene.mAnimations[0] != nullptr) {
        const aiAnimation& anim = *scene.mAnimations[0];
        const double tps = anim.mTicksPerSecond > 0 && std::isfinite(anim.mTicksPerSecond) ? anim.mTicksPerSecond
                                                                                           : kDefaultTicksPerSecond;
        const auto seconds = [&](double ticks) { return std::isfinite(ticks) ? ticks / tps : 0.0; };
        for (unsigned c = 0; c < anim.mNumChannels; ++c) {
            const aiNodeAnim* ch = anim.mChannels[c];
            const std::int32_t node = ch != nullptr ? nodeNamed(ch->mNodeName) : -1;
            if (node < 0) {
                continue;
            }
            countKeys(std::size_t{ch->mNumPositionKeys} + ch->mNumRotationKeys + ch->mNumScalingKeys);
            NodeTrack track;
            track.node = node;
            for (unsigned k = 0; k < ch->mNumPositionKeys; ++k) {
                track.positions.push_back({seconds(ch->mPositionKeys[k].mTime), vec(ch->mPositionKeys[k].mValue)});
            }
            for (unsigned k = 0; k < ch->mNumRotationKeys; ++k) {
                const aiQuaternion& q = ch->mRotationKeys[k].mValue;
                track.rotations.push_back({seconds(ch->mRotationKeys[k].mTime), {q.w, q.x, q.y, q.z}});
            }
            for (unsigned k = 0; k < ch->mNumScalingKeys; ++k) {
                track.scalings.push_back({seconds(ch->mScalingKeys[k].mTime), vec(ch->mScalingKeys[k].mValue)});
            }
            const auto byTime = [](const auto& a, const auto& b) { return a.time < b.time; };
            std::stable_sort(track.positions.begin(), track.positions.end(), byTime);
            std::stable_sort(track.rotations.begin(), track.rotations.end(), byTime);
            std::stable_sort(track.scalings.begin(), track.scalings.end(), byTime);
            for (const auto* keysOf : {&track.positions, &track.scalings}) {
                if (!keysOf->empty()) {
                    out.duration = std::max(out.duration, keysOf->back().time);
                }
            }
            if (!track.rotations.empty()) {
                out.duration = std::max(out.duration, track.rotations.back().time);
            }
            if (!track.positions.empty() || !track.rotations.empty() || !track.scalings.empty()) {
                out.tracks.push_back(std::move(track));
            }
        }
        for (unsigned c = 0; c < anim.mNumMorphMeshChannels; ++c) {
            const aiMeshMorphAnim* ch = anim.mMorphMeshChannels[c];
            if (ch == nullptr || ch->mNumKeys == 0) {
                continue;
            }
            // Assimp names a glTF morph channel after the node (older versions add "*<mesh>").
            std::string name = ch->mName.C_Str();
            if (const auto star = name.find('*'); star != std::string::npos) {
                name.resize(star);
            }
            const auto it = byName.find(name);
            if (it == byName.end()) {
                continue;
            }
            MorphTrack track;
            track.node = it->second;
            for (const ScenePart& p : out.parts) {
                if (p.node == track.node) {
                    track.targets = std::max(track.targets, p.morphTargets);
                }
            }
            if (track.targets == 0) {
                continue;
            }
            countKeys(std::size_t{ch->mNumKeys} * static_cast<std::size_t>(track.targets));
            std::vector<std::pair<double, std::vector<double>>> sorted;
            for (unsigned k = 0; k < ch->mNumKeys; ++k) {
                const aiMeshMorphKey& key = ch->mKeys[k];
                std::vector<double> w(static_cast<std::size_t>(track.targets), 0.0);
                for (unsigned j = 0; j < key.mNumValuesAndWeights; ++j) {
                    if (key.mValues[j] < w.size() && std::isfinite(key.mWeights[j])) {
                        w[key.mValues[j]] = key.mWeights[j];
                    }
                }
                sorted.emplace_back(seconds(key.mTime), std::move(w));
            }
            std::stable_sort(sorted.begin(), sorted.end(),
                             [](const auto& a, const auto& b) { return a.first < b.first; });
            for (auto& [t, w] : sorted) {
                track.times.push_back(t);
                track.weights.insert(track.weights.end(), w.begin(), w.end());
            }
            out.duration = std::max(out.duration, track.times.back());
            out.morphs.push_back(std::move(track));
        }
    }

    for (unsigned c = 0; c < scene.mNumCameras; ++c) {
        const aiCamera* cam = scene.mCameras[c];
        const std::int32_t node = cam != nullptr ? nodeNamed(cam->mName) : -1;
        if (node < 0) {
            continue;
        }
        SceneCamera sc;
        sc.node = node;
        sc.position = vec(cam->mPosition);
        sc.lookAt = vec(cam->mLookAt);
        sc.up = vec(cam->mUp);
        sc.horizontalFov = cam->mHorizontalFOV;
        sc.aspect = cam->mAspect;
        out.cameras.push_back(sc);
    }
    return out;
}

namespace {

class Writer {
public:
    template <typename T>
    void pod(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        out_.append(reinterpret_cast<const char*>(&v), sizeof v);
    }
    template <typename T>
    void list(const std::vector<T>& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        pod(static_cast<std::uint64_t>(v.size()));
        if (!v.empty()) {
            out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
        }
    }
    std::string take() { return std::move(out_); }

private:
    std::string out_;
};

class Reader {
public:
    Reader(std::string_view in, const std::string& what) : in_(in), what_(what) {}
    template <typename T>
    T pod() {
        T v{};
        need(sizeof v);
        std::memcpy(&v, in_.data(), sizeof v);
        in_.remove_prefix(sizeof v);
        return v;
    }
    template <typename T>
    std::vector<T> list() {
        const auto n = pod<std::uint64_t>();
        if (n > in_.size() / sizeof(T)) {
            fail("truncated");
        }
        std::vector<T> v(static_cast<std::size_t>(n));
        if (!v.empty()) {
            std::memcpy(v.data(), in_.data(), v.size() * sizeof(T));
        }
        in_.remove_prefix(v.size() * sizeof(T));
        return v;
    }
    std::uint64_t count(std::size_t minBytesEach) {
        const auto n = pod<std::uint64_t>();
        if (n > in_.size() / std::max<std::size_t>(minBytesEach, 1)) {
            fail("truncated");
        }
        return n;
    }
    bool done() const { return in_.empty(); }
    [[noreturn]] void fail(const char* why) const { throw Error(what_ + ": the importer's answer is " + why); }

private:
    void need(std::size_t n) const {
        if (in_.size() < n) {
            fail("truncated");
        }
    }
    std::string_view in_;
    const std::string& what_;
};

}  // namespace

std::string serializeAnimatedScene(const AnimatedScene& s) {
    Writer w;
    w.list(s.bindMesh.positions);
    w.list(s.bindMesh.normals);
    w.list(s.bindMesh.uvs);
    w.list(s.bindMesh.indices);
    w.list(s.bindMesh.colors);
    w.list(s.bindMesh.materialIds);
    w.list(s.nodes);
    w.pod(static_cast<std::uint64_t>(s.parts.size()));
    for (const ScenePart& p : s.parts) {
        w.pod(p.node);
        w.pod(p.firstVertex);
        w.pod(p.vertexCount);
        w.pod(p.firstIndex);
        w.pod(p.indexCount);
        w.list(p.bones);
        w.list(p.weightStart);
        w.list(p.weights);
        w.pod(p.morphTargets);
        w.list(p.morphPositions);
        w.list(p.morphNormals);
    }
    w.pod(static_cast<std::uint64_t>(s.tracks.size()));
    for (const NodeTrack& t : s.tracks) {
        w.pod(t.node);
        w.list(t.positions);
        w.list(t.rotations);
        w.list(t.scalings);
    }
    w.pod(static_cast<std::uint64_t>(s.morphs.size()));
    for (const MorphTrack& m : s.morphs) {
        w.pod(m.node);
        w.pod(m.targets);
        w.list(m.times);
        w.list(m.weights);
    }
    w.list(s.cameras);
    w.pod(s.duration);
    return w.take();
}

AnimatedScene deserializeAnimatedScene(std::string_view bytes, const std::string& what) {
    Reader r(bytes, what);
    AnimatedScene s;
    s.bindMesh.positions = r.list<float>();
    s.bindMesh.normals = r.list<float>();
    s.bindMesh.uvs = r.list<float>();
    s.bindMesh.indices = r.list<std::uint32_t>();
    s.bindMesh.colors = r.list<float>();
    s.bindMesh.materialIds = r.list<std::uint32_t>();
    s.nodes = r.list<SceneNode>();
    const std::size_t vertices = s.bindMesh.positions.size() / 3;
    const auto nodeOk = [&](std::int32_t n) { return n >= 0 && static_cast<std::size_t>(n) < s.nodes.size(); };
    if (s.bindMesh.positions.size() % 3 != 0 ||
        (!s.bindMesh.normals.empty() && s.bindMesh.normals.size() != s.bindMesh.positions.size()) ||
        (!s.bindMesh.uvs.empty() && s.bindMesh.uvs.size() != vertices * 2) || s.bindMesh.indices.size() % 3 != 0 ||
        (!s.bindMesh.colors.empty() && s.bindMesh.colors.size() != vertices * 4) ||
        (!s.bindMesh.materialIds.empty() && s.bindMesh.materialIds.size() != vertices)) {
        r.fail("inconsistent (mesh sizes)");
    }
    for (std::size_t i = 0; i < s.nodes.size(); ++i) {
        if (s.nodes[i].parent >= static_cast<std::int32_t>(i) || s.nodes[i].parent < -1) {
            r.fail("inconsistent (node order)");
        }
    }
    const std::uint64_t parts = r.count(5 * 4);
    for (std::uint64_t i = 0; i < parts; ++i) {
        ScenePart p;
        p.node = r.pod<std::int32_t>();
        p.firstVertex = r.pod<std::uint32_t>();
        p.vertexCount = r.pod<std::uint32_t>();
        p.firstIndex = r.pod<std::uint32_t>();
        p.indexCount = r.pod<std::uint32_t>();
        p.bones = r.list<Bone>();
        p.weightStart = r.list<std::uint32_t>();
        p.weights = r.list<BoneWeight>();
        p.morphTargets = r.pod<std::int32_t>();
        p.morphPositions = r.list<float>();
        p.morphNormals = r.list<float>();
        const std::size_t morphSize =
            static_cast<std::size_t>(std::max(p.morphTargets, 0)) * std::size_t{p.vertexCount} * 3;
        bool ok = nodeOk(p.node) && std::uint64_t{p.firstVertex} + p.vertexCount <= vertices &&
                  std::uint64_t{p.firstIndex} + p.indexCount <= s.bindMesh.indices.size() && p.morphTargets >= 0 &&
                  p.morphPositions.size() == morphSize &&
                  (p.morphNormals.empty() || p.morphNormals.size() == morphSize);
        ok = ok && (p.bones.empty() ? p.weightStart.empty() && p.weights.empty()
                                    : p.weightStart.size() == std::size_t{p.vertexCount} + 1 && p.weightStart[0] == 0 &&
                                          p.weightStart.back() == p.weights.size() &&
                                          std::is_sorted(p.weightStart.begin(), p.weightStart.end()));
        for (const Bone& b : p.bones) {
            ok = ok && nodeOk(b.node);
        }
        for (const BoneWeight& bw : p.weights) {
            ok = ok && bw.bone >= 0 && static_cast<std::size_t>(bw.bone) < p.bones.size() && std::isfinite(bw.weight);
        }
        for (std::uint32_t k = p.firstIndex; ok && k < p.firstIndex + p.indexCount; ++k) {
            ok = s.bindMesh.indices[k] >= p.firstVertex && s.bindMesh.indices[k] - p.firstVertex < p.vertexCount;
        }
        if (!ok) {
            r.fail("inconsistent (a mesh part)");
        }
        s.parts.push_back(std::move(p));
    }
    const std::uint64_t tracks = r.count(4 + 3 * 8);
    for (std::uint64_t i = 0; i < tracks; ++i) {
        NodeTrack t;
        t.node = r.pod<std::int32_t>();
        t.positions = r.list<VectorKey>();
        t.rotations = r.list<RotationKey>();
        t.scalings = r.list<VectorKey>();
        if (!nodeOk(t.node)) {
            r.fail("inconsistent (a track)");
        }
        s.tracks.push_back(std::move(t));
    }
    const std::uint64_t morphs = r.count(2 * 4 + 2 * 8);
    for (std::uint64_t i = 0; i < morphs; ++i) {
        MorphTrack m;
        m.node = r.pod<std::int32_t>();
        m.targets = r.pod<std::int32_t>();
        m.times = r.list<double>();
        m.weights = r.list<double>();
        if (!nodeOk(m.node) || m.targets <= 0 || m.times.empty() ||
            m.weights.size() != m.times.size() * static_cast<std::size_t>(m.targets)) {
            r.fail("inconsistent (a morph track)");
        }
        s.morphs.push_back(std::move(m));
    }
    s.cameras = r.list<SceneCamera>();
    for (const SceneCamera& c : s.cameras) {
        if (!nodeOk(c.node)) {
            r.fail("inconsistent (a camera)");
        }
    }
    s.duration = r.pod<double>();
    if (!r.done() || !std::isfinite(s.duration)) {
        r.fail("inconsistent (trailing bytes)");
    }
    return s;
}

}  // namespace primshade::geometry::detail
