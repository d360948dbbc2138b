// Animated scenes: what an imported file says moves (node animation, cameras, skinned
// meshes, morph targets), as plain values, and the pose at a time t. No Assimp here: the
// importer (import.hpp, importScene) fills these in its child process and sends them back.
//
// Conventions: matrices are row vectors (math.hpp: p' = p * M); "object space" is the
// file's root node space (SPEC §1), so a node's global transform includes the root's.
// Times are seconds (the file's ticks divided by its ticks per second; 25 when the file
// gives none, as Assimp's own viewer does). Before a track's first key and after its last
// the first and last keys hold. Only the file's first animation plays.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "primshade/core/camera.hpp"
#include "primshade/core/math.hpp"
#include "primshade/geometry/mesh.hpp"

namespace primshade::geometry {

struct SceneNode {
    std::int32_t parent = -1;        // index in AnimatedScene::nodes (< this node's), -1 for the root
    Mat4d local = identityMatrix();  // bind transform relative to the parent
};

struct VectorKey {
    double time = 0;  // seconds
    Vec3d value{0, 0, 0};
};

struct RotationKey {
    double time = 0;                          // seconds
    std::array<double, 4> value{1, 0, 0, 0};  // unit quaternion (w, x, y, z)
};

// One node's animation: while it plays, the node's local transform is T * R * S of the
// interpolated keys (linear, spherical for rotations); a missing kind keeps the bind one.
struct NodeTrack {
    std::int32_t node = 0;
    std::vector<VectorKey> positions;
    std::vector<RotationKey> rotations;
    std::vector<VectorKey> scalings;
};

// Morph-target weights over time for every part hanging on `node` (glTF): at key k the
// weights of targets 0..targets-1 are weights[k * targets + i]; linear between keys.
struct MorphTrack {
    std::int32_t node = 0;
    std::int32_t targets = 0;
    std::vector<double> times;    // seconds, increasing
    std::vector<double> weights;  // times.size() * targets
};

struct Bone {
    std::int32_t node = 0;            // the node that moves it
    Mat4d offset = identityMatrix();  // the part's mesh space to the bone's space (bind pose)
};

struct BoneWeight {
    std::int32_t bone = 0;  // index in ScenePart::bones
    float weight = 0;
};

// One mesh instance: vertices [firstVertex, firstVertex + vertexCount) and indices
// [firstIndex, firstIndex + indexCount) of AnimatedScene::bindMesh, in the mesh's own space.
struct ScenePart {
    std::int32_t node = 0;  // where it hangs (its transform when not skinned)
    std::uint32_t firstVertex = 0;
    std::uint32_t vertexCount = 0;
    std::uint32_t firstIndex = 0;
    std::uint32_t indexCount = 0;
    // Skinning (linear blend): vertex v's weights are weights[weightStart[v] .. weightStart[v+1]).
    // A vertex without weights follows the part's node.
    std::vector<Bone> bones;
    std::vector<std::uint32_t> weightStart;  // vertexCount + 1 entries, or empty without bones
    std::vector<BoneWeight> weights;
    // Morph targets: absolute positions (and normals, or empty), targets * vertexCount * 3;
    // the morphed vertex is base + sum_i w_i (target_i - base).
    std::int32_t morphTargets = 0;
    std::vector<float> morphPositions;
    std::vector<float> morphNormals;
};

// A camera of the file: position, look direction and up in its node's space.
struct SceneCamera {
    std::int32_t node = 0;
    Vec3d position{0, 0, 0};
    Vec3d lookAt{0, 0, -1};
    Vec3d up{0, 1, 0};
    double horizontalFov = 0.785398;  // radians
    double aspect = 0;                // width / height, 0 when the file does not say
};

struct AnimatedScene {
    Mesh bindMesh;                 // every part in its own mesh space; normals when the file has them all, uvs
    std::vector<SceneNode> nodes;  // parents before children
    std::vector<ScenePart> parts;
    std::vector<NodeTrack> tracks;
    std::vector<MorphTrack> morphs;
    std::vector<SceneCamera> cameras;
    double duration = 0;  // seconds: the last key of any track

    bool empty() const { return parts.empty(); }
    // Whether anything moves: a track or a morph track.
    bool animated() const { return !tracks.empty() || !morphs.empty(); }
    // Whether the mesh changes shape (not only place): skinned or morphing parts.
    bool deforms() const;
};

// The normal matrix of an affine row-vector matrix: the transposed inverse of its linear part.
Mat4d transposedInverse3(const Mat4d& m);

// Every node's global transform (to object space) at `time`.
std::vector<Mat4d> nodeTransformsAt(const AnimatedScene& scene, double time);

// The scene's vertices in object space at `time`: positions, and normals where the bind
// mesh has them, triangles wound counter-clockwise (mirroring transforms swap them).
// Tangents and curvature are left empty (posePrepared fills them).
Mesh poseMesh(const AnimatedScene& scene, double time);

// poseMesh then prepareMesh (normals where the file has none, κ of SPEC §5 with this pose's
// R, tangents): what a frame renders. Throws Error when the pose is unusable (NaN).
Mesh posePrepared(const AnimatedScene& scene, double time);

// One framing sphere for the whole animation (object space): the bounding box of the
// poses at 33 times evenly over [0, duration] (and the bind pose), the radius to its
// farthest vertex. The same for every frame, so a sequence's camera does not follow the
// pose, and a frame renders the same alone or in any range.
BoundingSphere animationBounds(const AnimatedScene& scene);

// Camera `index` of the file at `time`, in object space: eye, unit forward and up, and
// the vertical field of view for an image of `aspect` (width / height) from the file's
// horizontal one. Precondition: index < cameras.size().
ViewParams sceneCameraAt(const AnimatedScene& scene, std::size_t index, double time, double aspect);

}  // namespace primshade::geometry
