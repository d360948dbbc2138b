// Animated scenes: each test file moves as the file says. The oracle reads the same file
// with Assimp in this process and poses it with Assimp's own math (column-vector
// matrices, aiMatrix4x4's T*R*S from the keys): nothing shared with animation.cpp.
#include "primshade/geometry/animation.hpp"

#include <gtest/gtest.h>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "primshade/core/error.hpp"
#include "primshade/geometry/import.hpp"

namespace primshade {
namespace {

const std::string kModels = PRIMSHADE_ASSIMP_MODELS;

double ticksPerSecond(const aiAnimation& a) { return a.mTicksPerSecond > 0 ? a.mTicksPerSecond : 25.0; }

// Node transforms at `ticks` from the keys: a channel's key at exactly that time, else the
// node's own transform. The chosen times are key times, so no interpolation is needed.
struct Oracle {
    const aiScene* scene = nullptr;
    double ticks = 0;

    aiMatrix4x4 local(const aiNode* node) const {
        const aiAnimation& a = *scene->mAnimations[0];
        for (unsigned c = 0; c < a.mNumChannels; ++c) {
            const aiNodeAnim& ch = *a.mChannels[c];
            if (ch.mNodeName != node->mName) {
                continue;
            }
            const auto at = [&](const auto* keys, unsigned n) {
                unsigned best = 0;
                for (unsigned k = 0; k < n; ++k) {
                    if (keys[k].mTime <= ticks + 1e-9) {
                        best = k;
                    }
                }
                return keys[best].mValue;
            };
            const aiVector3D s = ch.mNumScalingKeys ? at(ch.mScalingKeys, ch.mNumScalingKeys) : aiVector3D(1, 1, 1);
            const aiQuaternion r = ch.mNumRotationKeys ? at(ch.mRotationKeys, ch.mNumRotationKeys) : aiQuaternion();
            const aiVector3D t = ch.mNumPositionKeys ? at(ch.mPositionKeys, ch.mNumPositionKeys) : aiVector3D();
            return aiMatrix4x4(s, r, t);
        }
        return node->mTransformation;
    }
    aiMatrix4x4 global(const aiNode* node) const {
        aiMatrix4x4 m = local(node);
        for (const aiNode* p = node->mParent; p != nullptr; p = p->mParent) {
            m = local(p) * m;
        }
        return m;
    }
    // Every vertex of every mesh instance, posed: keyed by its bind position.
    std::multimap<std::tuple<float, float, float>, aiVector3D> pose() const {
        std::multimap<std::tuple<float, float, float>, aiVector3D> out;
        std::vector<const aiNode*> stack{scene->mRootNode};
        while (!stack.empty()) {
            const aiNode* node = stack.back();
            stack.pop_back();
            for (unsigned c = 0; c < node->mNumChildren; ++c) {
                stack.push_back(node->mChildren[c]);
            }
            for (unsigned i = 0; i < node->mNumMeshes; ++i) {
                const aiMesh& m = *scene->mMeshes[node->mMeshes[i]];
                std::vector<aiVector3D> v(m.mVertices, m.mVertices + m.mNumVertices);
                // Morph targets (glTF): base + sum w (target - base), weights at the key.
                const aiAnimation& a = *scene->mAnimations[0];
                for (unsigned c = 0; c < a.mNumMorphMeshChannels; ++c) {
                    const aiMeshMorphAnim& ch = *a.mMorphMeshChannels[c];
                    if (std::string(ch.mName.C_Str()).rfind(node->mName.C_Str(), 0) != 0) {
                        continue;
                    }
                    unsigned key = 0;
                    for (unsigned k = 0; k < ch.mNumKeys; ++k) {
                        if (ch.mKeys[k].mTime <= ticks + 1e-9) {
                            key = k;
                        }
                    }
                    for (unsigned j = 0; j < ch.mKeys[key].mNumValuesAndWeights; ++j) {
                        const aiAnimMesh& target = *m.mAnimMeshes[ch.mKeys[key].mValues[j]];
                        for (unsigned k = 0; k < m.mNumVertices; ++k) {
                            v[k] +=
                                (target.mVertices[k] - m.mVertices[k]) * static_cast<float>(ch.mKeys[key].mWeights[j]);
                        }
                    }
                }
                std::vector<aiVector3D> posed(m.mNumVertices, aiVector3D());
                std::vector<float> total(m.mNumVertices, 0.0f);
                for (unsigned b = 0; b < m.mNumBones; ++b) {
                    const aiBone& bone = *m.mBones[b];
                    const aiMatrix4x4 skin = global(scene->mRootNode->FindNode(bone.mName)) * bone.mOffsetMatrix;
                    for (unsigned w = 0; w < bone.mNumWeights; ++w) {
                        const aiVertexWeight& vw = bone.mWeights[w];
                        posed[vw.mVertexId] += (skin * v[vw.mVertexId]) * vw.mWeight;
                        total[vw.mVertexId] += vw.mWeight;
                    }
                }
                const aiMatrix4x4 g = global(node);
                for (unsigned k = 0; k < m.mNumVertices; ++k) {
                    const aiVector3D p = total[k] > 0 ? posed[k] / total[k] : g * v[k];
                    out.emplace(std::make_tuple(m.mVertices[k].x, m.mVertices[k].y, m.mVertices[k].z), p);
                }
            }
        }
        return out;
    }
};

const aiScene* readForOracle(Assimp::Importer& importer, const std::string& file) {
    importer.SetPropertyBool(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, true);
    const aiScene* s = importer.ReadFile(file, aiProcess_Triangulate | aiProcess_SortByPType |
                                                   aiProcess_JoinIdenticalVertices | aiProcess_ValidateDataStructure);
    EXPECT_NE(s, nullptr) << importer.GetErrorString();
    return s;
}

// Four key times (ticks) of the file's busiest channel: first, a third, two thirds, last.
std::vector<double> keyTicks(const std::string& file) {
    Assimp::Importer importer;
    const aiScene* s = readForOracle(importer, file);
    std::vector<double> times;
    if (s == nullptr || s->mNumAnimations == 0) {
        return times;
    }
    const aiAnimation& a = *s->mAnimations[0];
    for (unsigned c = 0; c < a.mNumChannels; ++c) {
        const aiNodeAnim& ch = *a.mChannels[c];
        if (ch.mNumRotationKeys > times.size()) {
            times.clear();
            for (unsigned k = 0; k < ch.mNumRotationKeys; ++k) {
                times.push_back(ch.mRotationKeys[k].mTime);
            }
        }
    }
    for (unsigned c = 0; c < a.mNumMorphMeshChannels; ++c) {
        const aiMeshMorphAnim& ch = *a.mMorphMeshChannels[c];
        if (ch.mNumKeys > times.size()) {
            times.clear();
            for (unsigned k = 0; k < ch.mNumKeys; ++k) {
                times.push_back(ch.mKeys[k].mTime);
            }
        }
    }
    const std::size_t n = times.size();
    if (n < 4) {
        return times;
    }
    return {times[0], times[n / 3], times[2 * n / 3], times[n - 1]};
}

// Every posed vertex of ours matches an oracle vertex with the same bind position, within
// `tol` relative to the scene size. Returns the largest displacement from the bind pose.
double expectPoseMatches(const std::string& file, double ticks) {
    Assimp::Importer importer;
    const aiScene* s = readForOracle(importer, file);
    if (s == nullptr) {
        return 0;
    }
    const geometry::SceneImport imported = geometry::importScene(file);
    const geometry::AnimatedScene& scene = imported.scene;
    const double seconds = ticks / ticksPerSecond(*s->mAnimations[0]);
    const geometry::Mesh posed = geometry::poseMesh(scene, seconds);
    const geometry::Mesh rest = geometry::poseMesh(scene, -1e9);
    const auto expected = Oracle{s, ticks}.pose();
    const double size = geometry::animationBounds(scene).radius;
    double moved = 0;
    std::size_t checked = 0;
    for (std::size_t v = 0; v < scene.bindMesh.vertexCount(); ++v) {
        const auto key = std::make_tuple(scene.bindMesh.positions[3 * v], scene.bindMesh.positions[3 * v + 1],
                                         scene.bindMesh.positions[3 * v + 2]);
        const auto [lo, hi] = expected.equal_range(key);
        if (lo == hi) {
            ADD_FAILURE() << file << ": vertex " << v << " has no counterpart in Assimp's scene";
            continue;
        }
        double best = 1e300;
        for (auto it = lo; it != hi; ++it) {
            const double dx = posed.positions[3 * v] - it->second.x, dy = posed.positions[3 * v + 1] - it->second.y,
                         dz = posed.positions[3 * v + 2] - it->second.z;
            best = std::min(best, std::sqrt(dx * dx + dy * dy + dz * dz));
        }
        EXPECT_LE(best, 1e-4 * size) << file << " at " << seconds << " s, vertex " << v;
        double d2 = 0;
        for (int a = 0; a < 3; ++a) {
            const double d = posed.positions[3 * v + a] - rest.positions[3 * v + a];
            d2 += d * d;
        }
        moved = std::max(moved, std::sqrt(d2) / size);
        ++checked;
    }
    EXPECT_GT(checked, 0u);
    return moved;
}

TEST(Animation, ColladaNodeAnimationMovesAsTheKeysSay) {
    const std::string file = kModels + "/Collada/box_nested_animation.dae";
    const geometry::SceneImport imported = geometry::importScene(file);
    ASSERT_TRUE(imported.scene.animated());
    EXPECT_TRUE(imported.scene.deforms());  // the box is bound to the bone it moves with
    EXPECT_NEAR(imported.scene.duration, 1.6666, 1e-3);
    double moved = 0;
    const std::vector<double> ticks = keyTicks(file);
    ASSERT_EQ(ticks.size(), 4u);
    for (const double t : ticks) {
        moved = std::max(moved, expectPoseMatches(file, t));
    }
    EXPECT_GT(moved, 0.05);  // it does move
}

TEST(Animation, FbxSkinnedMeshFollowsItsBones) {
    const std::string file = kModels + "/FBX/animation_with_skeleton.fbx";
    const geometry::SceneImport imported = geometry::importScene(file);
    ASSERT_TRUE(imported.scene.deforms());
    EXPECT_GT(imported.scene.parts.at(0).bones.size(), 10u);
    double moved = 0;
    const std::vector<double> ticks = keyTicks(file);
    ASSERT_EQ(ticks.size(), 4u);
    for (const double t : ticks) {
        moved = std::max(moved, expectPoseMatches(file, t));
    }
    EXPECT_GT(moved, 0.01);
    // A deforming mesh is prepared per pose: curvature and tangents follow it.
    const geometry::Mesh a = geometry::posePrepared(imported.scene, 0), b = geometry::posePrepared(imported.scene, 0.5);
    ASSERT_EQ(a.curvature.size(), a.vertexCount());
    ASSERT_EQ(b.tangents.size(), b.positions.size());
    EXPECT_NE(a.normals, b.normals);
    // This file's mesh is faceted (every edge a crease), so κ is 0 at every pose (crease
    // edges split curvature, docs/SPEC_NOTES #23); the smooth skinned arm of huesitos.fbx
    // shows κ following the bones.
    const geometry::SceneImport arm = geometry::importScene(kModels + "/FBX/huesitos.fbx");
    ASSERT_TRUE(arm.scene.deforms());
    const geometry::Mesh c = geometry::posePrepared(arm.scene, 0), d = geometry::posePrepared(arm.scene, 1.0);
    ASSERT_EQ(c.curvature.size(), c.vertexCount());
    EXPECT_GT(*std::max_element(c.curvature.begin(), c.curvature.end()), 0.1f);
    EXPECT_NE(c.curvature, d.curvature);
    EXPECT_NE(c.normals, d.normals);
}

TEST(Animation, GltfMorphTargetsFollowTheirWeights) {
    const std::string file = kModels + "/glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf";
    const geometry::SceneImport imported = geometry::importScene(file);
    ASSERT_TRUE(imported.scene.animated());
    ASSERT_EQ(imported.scene.parts.at(0).morphTargets, 2);
    double moved = 0;
    const std::vector<double> ticks = keyTicks(file);
    ASSERT_EQ(ticks.size(), 4u);
    for (const double t : ticks) {
        moved = std::max(moved, expectPoseMatches(file, t));
    }
    EXPECT_GT(moved, 0.05);
}

TEST(Animation, ThreeDsCameraMovesAsItsKeysSay) {
    const std::string file = kModels + "/3DS/TargetCameraAnim.3ds";
    Assimp::Importer importer;
    const aiScene* s = readForOracle(importer, file);
    ASSERT_NE(s, nullptr);
    const geometry::SceneImport imported = geometry::importScene(file);
    ASSERT_EQ(imported.scene.cameras.size(), 1u);
    const aiAnimation& anim = *s->mAnimations[0];
    const aiCamera& cam = *s->mCameras[0];
    const aiNode* node = s->mRootNode->FindNode(cam.mName);
    ASSERT_NE(node, nullptr);
    for (unsigned k = 0; k < anim.mChannels[0]->mNumPositionKeys; ++k) {
        const double ticks = anim.mChannels[0]->mPositionKeys[k].mTime;
        const aiVector3D eye = Oracle{s, ticks}.global(node) * cam.mPosition;
        const ViewParams view = geometry::sceneCameraAt(imported.scene, 0, ticks / ticksPerSecond(anim), 4.0 / 3.0);
        EXPECT_NEAR(view.eye[0], eye.x, 1e-3) << "key " << k;
        EXPECT_NEAR(view.eye[1], eye.y, 1e-3) << "key " << k;
        EXPECT_NEAR(view.eye[2], eye.z, 1e-3) << "key " << k;
    }
    // Between keys 0 (t = 0) and 1 (30 ticks) the position moves linearly.
    const ViewParams a = geometry::sceneCameraAt(imported.scene, 0, 0, 1),
                     b = geometry::sceneCameraAt(imported.scene, 0, 0.6, 1),
                     c = geometry::sceneCameraAt(imported.scene, 0, 1.2, 1);
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(b.eye[i], 0.5 * (a.eye[i] + c.eye[i]), 1e-6);
    }
    EXPECT_GT(std::abs(c.eye[1] - a.eye[1]), 80.0);  // 85.4 units along the file's Z, world Y here
}

TEST(Animation, StillFilesAreNotAnimatedAndKeepTheirMesh) {
    const geometry::SceneImport still = geometry::importScene(kModels + "/OBJ/spider.obj");
    EXPECT_FALSE(still.scene.animated());
    EXPECT_EQ(still.mesh.positions, geometry::importMesh(kModels + "/OBJ/spider.obj").positions);
}

TEST(Animation, PosesBetweenKeysInterpolateAndHoldAtTheEnds) {
    geometry::AnimatedScene s;
    s.bindMesh.positions = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    s.bindMesh.indices = {0, 1, 2};
    s.nodes.resize(1);
    geometry::ScenePart part;
    part.vertexCount = 3;
    part.indexCount = 3;
    s.parts.push_back(part);
    geometry::NodeTrack t;
    t.positions = {{1.0, {0, 0, 0}}, {3.0, {4, 0, 0}}};
    const double h = std::sqrt(0.5);
    t.rotations = {{1.0, {1, 0, 0, 0}}, {3.0, {h, 0, h, 0}}};  // 90 degrees about +Y
    s.tracks.push_back(t);
    s.duration = 3;
    const geometry::Mesh mid = geometry::poseMesh(s, 2.0);  // halfway: translated by 2, turned by 45 degrees
    EXPECT_NEAR(mid.positions[0], 2 + h, 1e-6);
    EXPECT_NEAR(mid.positions[2], -h, 1e-6);
    const geometry::Mesh before = geometry::poseMesh(s, 0.0), first = geometry::poseMesh(s, 1.0);
    EXPECT_EQ(before.positions, first.positions);
    const geometry::Mesh after = geometry::poseMesh(s, 10.0), last = geometry::poseMesh(s, 3.0);
    EXPECT_EQ(after.positions, last.positions);
    EXPECT_NEAR(last.positions[0], 4, 1e-6);
    EXPECT_NEAR(last.positions[2], -1, 1e-6);
}

}  // namespace
}  // namespace primshade
