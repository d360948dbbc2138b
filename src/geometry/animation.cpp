// Poses of animated scenes (animation.hpp): node tracks, linear-blend skinning and morph
// targets evaluated at a time, in double precision, deterministic (no threads).
#include "primshade/geometry/animation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "primshade/core/error.hpp"
#include "primshade/geometry/preprocess.hpp"

namespace primshade::geometry {

namespace {

// Index i with keys[i].time <= t < keys[i+1].time and the blend factor; holds the ends.
template <typename Key>
std::pair<std::size_t, double> bracket(const std::vector<Key>& keys, double t) {
    if (keys.size() == 1 || t <= keys.front().time) {
        return {0, 0.0};
    }
    if (t >= keys.back().time) {
        return {keys.size() - 1, 0.0};
    }
    const auto it = std::upper_bound(keys.begin(), keys.end(), t, [](double x, const Key& k) { return x < k.time; });
    const auto i = static_cast<std::size_t>(it - keys.begin()) - 1;
    const double span = keys[i + 1].time - keys[i].time;
    return {i, span > 0 ? (t - keys[i].time) / span : 0.0};
}

Vec3d interpolate(const std::vector<VectorKey>& keys, double t) {
    const auto [i, f] = bracket(keys, t);
    if (f == 0.0) {
        return keys[i].value;
    }
    const Vec3d& a = keys[i].value;
    const Vec3d& b = keys[i + 1].value;
    return {a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])};
}

std::array<double, 4> interpolate(const std::vector<RotationKey>& keys, double t) {
    const auto [i, f] = bracket(keys, t);
    std::array<double, 4> q = keys[i].value;
    if (f != 0.0) {
        const std::array<double, 4>& a = keys[i].value;
        std::array<double, 4> b = keys[i + 1].value;
        double c = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
        if (c < 0) {  // the shorter way round
            c = -c;
            for (double& x : b) {
                x = -x;
            }
        }
        double wa = 1 - f, wb = f;
        if (c < 0.9995) {
            const double angle = std::acos(std::min(c, 1.0));
            const double s = std::sin(angle);
            wa = std::sin((1 - f) * angle) / s;
            wb = std::sin(f * angle) / s;
        }
        for (std::size_t k = 0; k < 4; ++k) {
            q[k] = wa * a[k] + wb * b[k];
        }
    }
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (n > 0) {
        for (double& x : q) {
            x /= n;
        }
    }
    return q;
}

// Row-vector T * R * S (column-vector convention): p' = p * S * R * T.
Mat4d composeTrs(const Vec3d& t, const std::array<double, 4>& q, const Vec3d& s) {
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    // Column-vector rotation matrix r[row][col].
    const double r[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                            {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                            {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    Mat4d m = identityMatrix();
    for (std::size_t row = 0; row < 3; ++row) {
        for (std::size_t col = 0; col < 3; ++col) {
            m[row][col] = r[col][row] * s[row];  // transpose of R * S
        }
    }
    m[3][0] = t[0];
    m[3][1] = t[1];
    m[3][2] = t[2];
    return m;
}

// Translation, rotation and scale of an affine row-vector matrix without shear.
void decompose(const Mat4d& m, Vec3d& t, std::array<double, 4>& q, Vec3d& s) {
    t = {m[3][0], m[3][1], m[3][2]};
    double r[3][3];  // column-vector rotation
    for (std::size_t row = 0; row < 3; ++row) {
        s[row] = std::sqrt(m[row][0] * m[row][0] + m[row][1] * m[row][1] + m[row][2] * m[row][2]);
        for (std::size_t col = 0; col < 3; ++col) {
            r[col][row] = s[row] > 0 ? m[row][col] / s[row] : (row == col ? 1.0 : 0.0);
        }
    }
    const double det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) -
                       r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0]) +
                       r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
    if (det < 0) {  // a mirror: carry it in the scale
        s[0] = -s[0];
        for (auto& row : r) {
            row[0] = -row[0];
        }
    }
    const double trace = r[0][0] + r[1][1] + r[2][2];
    if (trace > 0) {
        const double k = 0.5 / std::sqrt(trace + 1);
        q = {0.25 / k, (r[2][1] - r[1][2]) * k, (r[0][2] - r[2][0]) * k, (r[1][0] - r[0][1]) * k};
    } else if (r[0][0] > r[1][1] && r[0][0] > r[2][2]) {
        const double k = 2 * std::sqrt(1 + r[0][0] - r[1][1] - r[2][2]);
        q = {(r[2][1] - r[1][2]) / k, 0.25 * k, (r[0][1] + r[1][0]) / k, (r[0][2] + r[2][0]) / k};
    } else if (r[1][1] > r[2][2]) {
        const double k = 2 * std::sqrt(1 + r[1][1] - r[0][0] - r[2][2]);
        q = {(r[0][2] - r[2][0]) / k, (r[0][1] + r[1][0]) / k, 0.25 * k, (r[1][2] + r[2][1]) / k};
    } else {
        const double k = 2 * std::sqrt(1 + r[2][2] - r[0][0] - r[1][1]);
        q = {(r[1][0] - r[0][1]) / k, (r[0][2] + r[2][0]) / k, (r[1][2] + r[2][1]) / k, 0.25 * k};
    }
}

double determinant3(const Mat4d& m) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

// The morph weights of `node` at t (empty when no track drives it).
std::vector<double> morphWeightsAt(const AnimatedScene& scene, std::int32_t node, double t) {
    for (const MorphTrack& m : scene.morphs) {
        if (m.node != node || m.times.empty() || m.targets <= 0) {
            continue;
        }
        const auto targets = static_cast<std::size_t>(m.targets);
        std::size_t i = 0;
        double f = 0;
        if (t >= m.times.back()) {
            i = m.times.size() - 1;
        } else if (t > m.times.front()) {
            i = static_cast<std::size_t>(std::upper_bound(m.times.begin(), m.times.end(), t) - m.times.begin()) - 1;
            const double span = m.times[i + 1] - m.times[i];
            f = span > 0 ? (t - m.times[i]) / span : 0.0;
        }
        std::vector<double> w(targets);
        for (std::size_t k = 0; k < targets; ++k) {
            const double a = m.weights[i * targets + k];
            w[k] = f == 0.0 ? a : a + f * (m.weights[(i + 1) * targets + k] - a);
        }
        return w;
    }
    return {};
}

// Positions (and normals when `withNormals`) of the pose at t, object space.
void pose(const AnimatedScene& scene, double t, bool withNormals, Mesh& out) {
    const std::vector<Mat4d> globals = nodeTransformsAt(scene, t);
    const Mesh& bind = scene.bindMesh;
    out.positions.assign(bind.positions.size(), 0.0f);
    const bool normals = withNormals && bind.normals.size() == bind.positions.size();
    out.normals.assign(normals ? bind.normals.size() : 0, 0.0f);
    std::vector<Mat4d> skin;
    for (const ScenePart& part : scene.parts) {
        const Mat4d& nodeMatrix = globals[static_cast<std::size_t>(part.node)];
        const Mat4d nodeNormal = transposedInverse3(nodeMatrix);
        skin.clear();
        for (const Bone& b : part.bones) {
            skin.push_back(multiply(b.offset, globals[static_cast<std::size_t>(b.node)]));
        }
        const std::vector<double> w =
            part.morphTargets > 0 ? morphWeightsAt(scene, part.node, t) : std::vector<double>{};
        const std::size_t first = part.firstVertex;
        for (std::size_t v = 0; v < part.vertexCount; ++v) {
            const std::size_t g = first + v;
            Vec3d p{bind.positions[3 * g], bind.positions[3 * g + 1], bind.positions[3 * g + 2]};
            Vec3d n{0, 0, 0};
            if (normals) {
                n = {bind.normals[3 * g], bind.normals[3 * g + 1], bind.normals[3 * g + 2]};
            }
            for (std::size_t k = 0; k < w.size() && k < static_cast<std::size_t>(part.morphTargets); ++k) {
                if (w[k] == 0.0) {
                    continue;
                }
                const std::size_t o = (k * part.vertexCount + v) * 3;
                for (std::size_t a = 0; a < 3; ++a) {
                    p[a] += w[k] * (part.morphPositions[o + a] - bind.positions[3 * g + a]);
                    if (normals && !part.morphNormals.empty()) {
                        n[a] += w[k] * (part.morphNormals[o + a] - bind.normals[3 * g + a]);
                    }
                }
            }
            Vec3d q{0, 0, 0}, m{0, 0, 0};
            double total = 0;
            if (!part.weightStart.empty()) {
                for (std::uint32_t k = part.weightStart[v]; k < part.weightStart[v + 1]; ++k) {
                    const BoneWeight& bw = part.weights[k];
                    const Mat4d& s = skin[static_cast<std::size_t>(bw.bone)];
                    const Vec3d sp = transformPoint(p, s);
                    const Vec3d sn = transformDirection(n, s);  // rigid bones: the linear part
                    for (std::size_t a = 0; a < 3; ++a) {
                        q[a] += bw.weight * sp[a];
                        m[a] += bw.weight * sn[a];
                    }
                    total += bw.weight;
                }
            }
            if (total > 0) {
                for (std::size_t a = 0; a < 3; ++a) {
                    q[a] /= total;
                }
            } else {
                q = transformPoint(p, nodeMatrix);
                m = transformDirection(n, nodeNormal);
            }
            for (std::size_t a = 0; a < 3; ++a) {
                out.positions[3 * g + a] = static_cast<float>(q[a]);
            }
            if (normals) {
                const double len = std::sqrt(dot(m, m));
                for (std::size_t a = 0; a < 3; ++a) {
                    out.normals[3 * g + a] = len > 0 ? static_cast<float>(m[a] / len) : 0.0f;
                }
            }
        }
    }
}

}  // namespace

Mat4d transposedInverse3(const Mat4d& m) {
    // The normal matrix of an affine row-vector matrix: (M3^-1)^T, translation dropped.
    Mat4d inv = affineInverse(m);
    Mat4d n = identityMatrix();
    for (std::size_t r = 0; r < 3; ++r) {
        for (std::size_t c = 0; c < 3; ++c) {
            n[r][c] = inv[c][r];
        }
    }
    return n;
}

bool AnimatedScene::deforms() const {
    return std::any_of(parts.begin(), parts.end(),
                       [](const ScenePart& p) { return !p.bones.empty() || p.morphTargets > 0; });
}

std::vector<Mat4d> nodeTransformsAt(const AnimatedScene& scene, double time) {
    std::vector<Mat4d> local(scene.nodes.size());
    for (std::size_t i = 0; i < scene.nodes.size(); ++i) {
        local[i] = scene.nodes[i].local;
    }
    for (const NodeTrack& track : scene.tracks) {
        const auto i = static_cast<std::size_t>(track.node);
        Vec3d t, s;
        std::array<double, 4> q{};
        decompose(local[i], t, q, s);
        if (!track.positions.empty()) {
            t = interpolate(track.positions, time);
        }
        if (!track.rotations.empty()) {
            q = interpolate(track.rotations, time);
        }
        if (!track.scalings.empty()) {
            s = interpolate(track.scalings, time);
        }
        local[i] = composeTrs(t, q, s);
    }
    std::vector<Mat4d> global(scene.nodes.size());
    for (std::size_t i = 0; i < scene.nodes.size(); ++i) {
        const std::int32_t parent = scene.nodes[i].parent;
        global[i] = parent < 0 ? local[i] : multiply(local[i], global[static_cast<std::size_t>(parent)]);
    }
    return global;
}

Mesh poseMesh(const AnimatedScene& scene, double time) {
    Mesh out;
    pose(scene, time, true, out);
    out.uvs = scene.bindMesh.uvs;
    out.colors = scene.bindMesh.colors;
    out.materialIds = scene.bindMesh.materialIds;
    out.materials = scene.bindMesh.materials;
    out.textures = scene.bindMesh.textures;
    out.indices = scene.bindMesh.indices;
    const std::vector<Mat4d> globals = nodeTransformsAt(scene, time);
    for (const ScenePart& part : scene.parts) {
        // Rigid parts under a mirroring transform keep counter-clockwise front faces.
        if (part.bones.empty() && determinant3(globals[static_cast<std::size_t>(part.node)]) < 0) {
            for (std::uint32_t i = part.firstIndex; i + 2 < part.firstIndex + part.indexCount; i += 3) {
                std::swap(out.indices[i + 1], out.indices[i + 2]);
            }
        }
    }
    return out;
}

Mesh posePrepared(const AnimatedScene& scene, double time) {
    Mesh mesh = poseMesh(scene, time);
    validateMesh(mesh, "the animated scene at " + std::to_string(time) + " s");
    prepareMesh(mesh);
    return mesh;
}

BoundingSphere animationBounds(const AnimatedScene& scene) {
    constexpr int kSamples = 33;
    double lo[3] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                    std::numeric_limits<double>::infinity()};
    double hi[3] = {-lo[0], -lo[1], -lo[2]};
    std::vector<Mesh> poses;
    for (int k = 0; k < kSamples; ++k) {
        Mesh m;
        pose(scene, scene.duration * k / (kSamples - 1), false, m);
        for (std::size_t i = 0; i < m.positions.size(); i += 3) {
            for (std::size_t a = 0; a < 3; ++a) {
                lo[a] = std::min(lo[a], double{m.positions[i + a]});
                hi[a] = std::max(hi[a], double{m.positions[i + a]});
            }
        }
        poses.push_back(std::move(m));
        if (!scene.animated()) {
            break;
        }
    }
    BoundingSphere s;
    s.center = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
    double r2 = 0;
    for (const Mesh& m : poses) {
        for (std::size_t i = 0; i < m.positions.size(); i += 3) {
            const double dx = m.positions[i] - s.center[0], dy = m.positions[i + 1] - s.center[1],
                         dz = m.positions[i + 2] - s.center[2];
            r2 = std::max(r2, dx * dx + dy * dy + dz * dz);
        }
    }
    s.radius = r2 > 0 && std::isfinite(r2) ? std::sqrt(r2) : 1.0;
    return s;
}

ViewParams sceneCameraAt(const AnimatedScene& scene, std::size_t index, double time, double aspect) {
    const SceneCamera& cam = scene.cameras.at(index);
    const Mat4d global = nodeTransformsAt(scene, time)[static_cast<std::size_t>(cam.node)];
    ViewParams view;
    view.eye = transformPoint(cam.position, global);
    const Vec3d f = transformDirection(cam.lookAt, global);
    const double len = std::sqrt(dot(f, f));
    view.forward = len > 0 ? Vec3d{f[0] / len, f[1] / len, f[2] / len} : Vec3d{0, 0, -1};
    view.up = transformDirection(cam.up, global);
    const double hfov = cam.horizontalFov > 0 && cam.horizontalFov < 3.1 ? cam.horizontalFov : 0.785398;
    view.fovY = 2 * std::atan(std::tan(hfov / 2) / aspect);
    return view;
}

}  // namespace primshade::geometry
