// Normals, tangents and curvature (SPEC §5) on meshes with known answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "primshade/core/error.hpp"
#include "primshade/geometry/preprocess.hpp"
#include "primshade/geometry/shapes.hpp"
#include "test_util.hpp"

namespace primshade {
namespace {

using test::at;
using test::cross3;
using test::dot3;
using test::len3;
using test::sub3;
using test::unit3;
using test::V;

// The analytic mean curvature of a torus (centre circle radius R, tube r) at a point p,
// outward normals: H = (R + 2 r cos v) / (2 r (R + r cos v)), cos v = (ρ - R) / r.
double torusMeanCurvature(double major, double minor, V p) {
    const double rho = std::hypot(p[0], p[2]);
    const double cv = std::clamp((rho - major) / minor, -1.0, 1.0);
    return (major + 2 * minor * cv) / (2 * minor * (major + minor * cv));
}

void expectFrames(const geometry::Mesh& m, double tol) {
    ASSERT_EQ(m.normals.size(), m.positions.size());
    ASSERT_EQ(m.tangents.size(), m.positions.size());
    for (std::size_t i = 0; i < m.vertexCount(); ++i) {
        const V n = at(m.normals, i), t = at(m.tangents, i);
        ASSERT_NEAR(len3(n), 1.0, tol) << "normal " << i;
        ASSERT_NEAR(len3(t), 1.0, tol) << "tangent " << i;
        ASSERT_NEAR(dot3(n, t), 0.0, tol) << "vertex " << i;
    }
}

// A unit cube with 24 vertices (4 per face, face normals): hard edges everywhere.
geometry::Mesh splitCube() {
    geometry::Mesh m;
    const int axes[6][3] = {{0, 1, 2}, {0, 1, 2}, {1, 2, 0}, {1, 2, 0}, {2, 0, 1}, {2, 0, 1}};
    for (int f = 0; f < 6; ++f) {
        const double s = f % 2 ? -1 : 1;
        const int a = axes[f][0], b = axes[f][1], c = axes[f][2];
        const double corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        const auto base = static_cast<std::uint32_t>(m.vertexCount());
        for (const auto& uv : corners) {
            float p[3], n[3] = {0, 0, 0};
            p[c] = static_cast<float>(s);
            p[a] = static_cast<float>(uv[0] * s);
            p[b] = static_cast<float>(uv[1]);
            n[c] = static_cast<float>(s);
            m.positions.insert(m.positions.end(), p, p + 3);
            m.normals.insert(m.normals.end(), n, n + 3);
        }
        // Wind counter-clockwise seen from outside (checked below against the normal).
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        const V p0 = at(m.positions, m.indices[3 * t]), p1 = at(m.positions, m.indices[3 * t + 1]),
                p2 = at(m.positions, m.indices[3 * t + 2]);
        if (dot3(cross3(sub3(p1, p0), sub3(p2, p0)), at(m.normals, m.indices[3 * t])) < 0)
            std::swap(m.indices[3 * t + 1], m.indices[3 * t + 2]);
    }
    return m;
}

TEST(Curvature, SphereIsOneAtAnyRadius) {
    // Tolerance: every vertex within 2% of 1 on a 96 x 48 UV sphere (poles included).
    for (double radius : {0.01, 1.0, 250.0}) {
        const geometry::Mesh m = geometry::makeSphere(radius, 96, 48);
        ASSERT_EQ(m.curvature.size(), m.vertexCount());
        double worst = 0, mean = 0;
        for (float k : m.curvature) {
            worst = std::max(worst, std::abs(k - 1.0));
            mean += k;
        }
        mean /= static_cast<double>(m.curvature.size());
        EXPECT_NEAR(mean, 1.0, 0.005) << "radius " << radius;
        EXPECT_LT(worst, 0.02) << "radius " << radius;
    }
}

TEST(Curvature, InwardSphereIsMinusOne) {
    geometry::Mesh m = geometry::makeSphere(3.0, 64, 32);
    for (std::size_t t = 0; t < m.triangleCount(); ++t)
        std::swap(m.indices[3 * t + 1], m.indices[3 * t + 2]);
    geometry::computeCurvature(m);
    for (float k : m.curvature)
        ASSERT_NEAR(k, -1.0, 0.03);
}

TEST(Curvature, TorusMatchesAnalyticMeanCurvature) {
    // κ_exact = H × (R + r): the bounding-box centre is the origin, the farthest vertex at
    // R + r. Tolerance: mean |κ - κ_exact| below 2% of mean |κ_exact|, worst below 6%.
    struct Case {
        double major, minor;
    };
    for (const Case c : {Case{1.0, 0.6}, Case{2.0, 0.5}}) {
        const geometry::Mesh m = geometry::makeTorus(c.major, c.minor, 192, 96);
        const double scene = c.major + c.minor;
        double err = 0, ref = 0, worst = 0, innerMin = 1e9;
        for (std::size_t i = 0; i < m.vertexCount(); ++i) {
            const V p = at(m.positions, i);
            const double exact = torusMeanCurvature(c.major, c.minor, p) * scene;
            err += std::abs(m.curvature[i] - exact);
            ref += std::abs(exact);
            worst = std::max(worst, std::abs(m.curvature[i] - exact));
            if (std::hypot(p[0], p[2]) < c.major - 0.99 * c.minor)
                innerMin = std::min(innerMin, double{m.curvature[i]});
        }
        const double meanRef = ref / static_cast<double>(m.vertexCount());
        EXPECT_LT(err / ref, 0.02) << "R " << c.major << " r " << c.minor;
        EXPECT_LT(worst, 0.06 * meanRef) << "R " << c.major << " r " << c.minor;
        // Inner rim: H = (R - 2r) / (2r (R - r)): concave (negative) exactly when R < 2r.
        const double innerExact = (c.major - 2 * c.minor) / (2 * c.minor * (c.major - c.minor)) * scene;
        if (c.major < 2 * c.minor) {
            EXPECT_LT(innerMin, 0.0);
        } else {
            EXPECT_GT(innerMin, 0.0);
        }
        EXPECT_NEAR(innerMin, innerExact, 0.05 * std::abs(innerExact) + 0.01);
    }
}

// The shape operator on a torus (axis y, major R, minor r): along the tube the normal
// curvature is 1/r, along the parallels cos θ / (R + r cos θ) (θ = 0 outside), positive
// where convex; tolerance: mean error under 2% of 1/r, worst under 6%.
TEST(Curvature, ShapeOperatorsMatchTheTorusPrincipalCurvatures) {
    const double major = 2.0, minor = 0.5;
    const geometry::Mesh m = geometry::makeTorus(major, minor, 192, 96);
    const geometry::ShapeOperators ops = geometry::shapeOperators(m);
    ASSERT_EQ(ops.shape.size(), m.vertexCount());
    const auto normal = [](const std::array<double, 6>& s, double x, double y, double z) {
        return s[0] * x * x + s[3] * y * y + s[5] * z * z + 2 * (s[1] * x * y + s[2] * x * z + s[4] * y * z);
    };
    double err = 0, worst = 0;
    for (std::size_t i = 0; i < m.vertexCount(); ++i) {
        const V p = at(m.positions, i);
        const double phi = std::atan2(p[2], p[0]), rho = std::hypot(p[0], p[2]);
        const double cx = major * std::cos(phi), cz = major * std::sin(phi);
        const double nx = (p[0] - cx) / minor, ny = p[1] / minor, nz = (p[2] - cz) / minor;  // the outward normal
        const double ex = -std::sin(phi), ez = std::cos(phi);                                // along the parallel
        // Along the tube: n x e.
        const double tx = ny * ez, ty = nz * ex - nx * ez, tz = -ny * ex;
        const double cosTheta = (rho - major) / minor;
        const double kParallel = cosTheta / (major + minor * cosTheta), kTube = 1 / minor;
        const double e1 = std::abs(normal(ops.shape[i], ex, 0, ez) - kParallel);
        const double e2 = std::abs(normal(ops.shape[i], tx, ty, tz) - kTube);
        err += e1 + e2;
        worst = std::max({worst, e1, e2});
    }
    EXPECT_LT(err / (2.0 * static_cast<double>(m.vertexCount())), 0.02 / minor);
    EXPECT_LT(worst, 0.06 / minor);
}

TEST(Curvature, SplitVerticesShareTheWeldedValue) {
    // The UV seam duplicates positions; both copies get the same κ.
    const geometry::Mesh m = geometry::makeTorus(1.0, 0.3, 32, 16);
    std::map<std::array<float, 3>, float> first;
    for (std::size_t i = 0; i < m.vertexCount(); ++i) {
        const std::array<float, 3> key{m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]};
        auto [it, inserted] = first.emplace(key, m.curvature[i]);
        if (!inserted) {
            EXPECT_EQ(it->second, m.curvature[i]);
        }
    }
    EXPECT_LT(first.size(), m.vertexCount());
}

TEST(Normals, AngleWeightedCubeCornersAreDiagonal) {
    // Angle weighting gives each face 90° at a cube corner whatever the triangulation, so
    // smooth corner normals are exactly (±1, ±1, ±1)/√3 (area weighting would not be).
    geometry::Mesh m = splitCube();
    m.normals.clear();
    geometry::prepareMesh(m);
    for (std::size_t i = 0; i < m.vertexCount(); ++i) {
        const V p = at(m.positions, i), n = at(m.normals, i);
        for (int a = 0; a < 3; ++a)
            EXPECT_NEAR(n[a], p[a] / std::sqrt(3.0), 1e-6);
    }
}

TEST(Normals, AuthoredHardEdgesAreKept) {
    geometry::Mesh m = splitCube();
    const std::vector<float> given = m.normals;
    geometry::prepareMesh(m);
    EXPECT_EQ(m.normals, given);
    expectFrames(m, 1e-5);
}

TEST(Normals, CreaseAngleSplitsOnlySharpEdges) {
    geometry::Mesh cube = splitCube();
    cube.normals.clear();
    // Weld the cube to 8 vertices first, then split at creases over 60°.
    geometry::Mesh welded;
    std::map<std::array<float, 3>, std::uint32_t> ids;
    for (std::size_t i = 0; i < cube.vertexCount(); ++i) {
        const std::array<float, 3> key{cube.positions[3 * i], cube.positions[3 * i + 1], cube.positions[3 * i + 2]};
        if (ids.emplace(key, static_cast<std::uint32_t>(ids.size())).second)
            welded.positions.insert(welded.positions.end(), key.begin(), key.end());
    }
    for (std::uint32_t v : cube.indices) {
        const std::array<float, 3> key{cube.positions[3 * v], cube.positions[3 * v + 1], cube.positions[3 * v + 2]};
        welded.indices.push_back(ids[key]);
    }
    ASSERT_EQ(welded.vertexCount(), 8u);
    geometry::computeNormalsWithCreases(welded, 60);
    EXPECT_EQ(welded.vertexCount(), 24u);
    for (std::size_t t = 0; t < welded.triangleCount(); ++t) {
        const V p0 = at(welded.positions, welded.indices[3 * t]), p1 = at(welded.positions, welded.indices[3 * t + 1]),
                p2 = at(welded.positions, welded.indices[3 * t + 2]);
        const V fn = unit3(cross3(sub3(p1, p0), sub3(p2, p0)));
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(dot3(at(welded.normals, welded.indices[3 * t + k]), fn), 1.0, 1e-6);
    }
    // A sphere's facets meet at a few degrees: nothing splits.
    geometry::Mesh sphere = geometry::makeSphere(1, 32, 16);
    const std::size_t before = std::set<std::uint32_t>(sphere.indices.begin(), sphere.indices.end()).size();
    geometry::computeNormalsWithCreases(sphere, 60);
    EXPECT_EQ(sphere.vertexCount(), before);
}

TEST(Tangents, FramesAreUnitAndOrthogonal) {
    geometry::Mesh knot = geometry::makeTorusKnot(2, 3, 1.0, 0.25, 256, 24);
    expectFrames(knot, 1e-5);
    knot.uvs.clear();
    geometry::computeTangents(knot);
    expectFrames(knot, 1e-5);
    geometry::Mesh sphere = geometry::makeSphere(2.0, 48, 24);
    sphere.uvs.clear();
    geometry::computeTangents(sphere);
    expectFrames(sphere, 1e-5);  // poles included
}

TEST(Tangents, SphereFieldIsTheParallelsAndSmooth) {
    // No UVs: the sphere is umbilic everywhere, so the field is normalize(Y x n).
    geometry::Mesh m = geometry::makeSphere(5.0, 64, 32);
    m.uvs.clear();
    geometry::computeTangents(m);
    std::size_t checked = 0;
    for (std::size_t i = 0; i < m.vertexCount(); ++i) {
        const V n = at(m.normals, i);
        if (std::abs(n[1]) > 0.95)
            continue;
        const V par = unit3(cross3({0, 1, 0}, n));
        EXPECT_GT(std::abs(dot3(at(m.tangents, i), par)), 0.9999) << i;
        ++checked;
    }
    EXPECT_GT(checked, m.vertexCount() / 2);
    // Neighbours away from the poles: tangents nearly parallel (within 8°, the cell is 5.6°).
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        bool nearPole = false;
        for (int k = 0; k < 3; ++k)
            nearPole = nearPole || std::abs(at(m.normals, m.indices[3 * t + k])[1]) > 0.95;
        if (nearPole)
            continue;
        for (int k = 0; k < 3; ++k) {
            const V a = at(m.tangents, m.indices[3 * t + k]), b = at(m.tangents, m.indices[3 * t + (k + 1) % 3]);
            ASSERT_GT(std::abs(dot3(a, b)), std::cos(8 * std::numbers::pi / 180)) << "triangle " << t;
        }
    }
}

TEST(Tangents, TorusFieldFollowsTheMinimumCurvatureDirection) {
    // On a torus the smaller principal curvature is along the parallels (around Y).
    geometry::Mesh m = geometry::makeTorus(1.0, 0.35, 128, 48);
    m.uvs.clear();
    geometry::computeTangents(m);
    for (std::size_t i = 0; i < m.vertexCount(); ++i) {
        const V p = at(m.positions, i);
        const V around = unit3({-p[2], 0, p[0]});
        ASSERT_GT(std::abs(dot3(at(m.tangents, i), around)), 0.995) << i;
    }
}

TEST(Tangents, KnotFieldIsSmooth) {
    // Torus knot without UVs: neighbouring tangents within 30° on 99% of edges.
    geometry::Mesh m = geometry::makeTorusKnot(2, 3, 1.0, 0.25, 384, 32);
    m.uvs.clear();
    geometry::computeTangents(m);
    std::size_t edges = 0, rough = 0;
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        for (int k = 0; k < 3; ++k) {
            const V a = at(m.tangents, m.indices[3 * t + k]), b = at(m.tangents, m.indices[3 * t + (k + 1) % 3]);
            ++edges;
            if (std::abs(dot3(a, b)) < std::cos(30 * std::numbers::pi / 180))
                ++rough;
        }
    }
    EXPECT_LT(static_cast<double>(rough), 0.01 * static_cast<double>(edges));
}

TEST(Tangents, UvTangentsFollowU) {
    // A tilted plane whose u runs along d = (cos 30°, 0.5, sin 30°) (not a grid axis).
    geometry::Mesh m;
    const V d = unit3({std::cos(0.5236), 0.5, std::sin(0.5236)});
    const V e = unit3(cross3(d, {0, 1, 0}));
    for (int j = 0; j <= 4; ++j) {
        for (int i = 0; i <= 4; ++i) {
            const double u = i / 4.0, v = j / 4.0;
            for (int a = 0; a < 3; ++a)
                m.positions.push_back(static_cast<float>(2 * u * d[a] + 3 * v * e[a]));
            m.uvs.insert(m.uvs.end(), {static_cast<float>(u), static_cast<float>(v)});
        }
    }
    for (std::uint32_t j = 0; j < 4; ++j) {
        for (std::uint32_t i = 0; i < 4; ++i) {
            const std::uint32_t a = j * 5 + i;
            m.indices.insert(m.indices.end(), {a, a + 1, a + 6, a, a + 6, a + 5});
        }
    }
    geometry::prepareMesh(m);
    for (std::size_t i = 0; i < m.vertexCount(); ++i)
        EXPECT_GT(dot3(at(m.tangents, i), d), 0.99999) << i;
    // The built-in sphere's UVs: u along the parallels (within 0.8° inside, within half a cell,
    // 5.6°, on the seam where only one side's triangles contribute).
    const geometry::Mesh s = geometry::makeSphere(1.0, 32, 16);
    for (std::size_t i = 0; i < s.vertexCount(); ++i) {
        const V n = at(s.normals, i);
        if (std::abs(n[1]) > 0.9)
            continue;  // rings next to the poles mix in the pole triangles
        const double along = std::abs(dot3(at(s.tangents, i), unit3(cross3({0, 1, 0}, n))));
        const bool seam = s.uvs[2 * i] == 0.0f || s.uvs[2 * i] == 1.0f;
        EXPECT_GT(along, seam ? 0.995 : 0.9999) << i;
    }
}

TEST(Preprocess, IsDeterministic) {
    geometry::Mesh a = geometry::makeTorusKnot(3, 5, 1.0, 0.2, 512, 32);
    a.normals.clear();
    a.tangents.clear();
    a.curvature.clear();
    a.uvs.clear();
    geometry::Mesh b = a;
    geometry::prepareMesh(a);
    geometry::prepareMesh(b);
    EXPECT_EQ(a.normals, b.normals);
    EXPECT_EQ(a.tangents, b.tangents);
    EXPECT_EQ(a.curvature, b.curvature);
}

TEST(Validate, RejectsUnusableMeshes) {
    const geometry::Mesh good = geometry::makeSphere(1, 8, 4);
    EXPECT_NO_THROW(geometry::validateMesh(good, "good"));
    const auto expectError = [](const geometry::Mesh& m, const std::string& fragment) {
        try {
            geometry::validateMesh(m, "mesh.obj");
            ADD_FAILURE() << "no error for " << fragment;
        } catch (const Error& e) {
            const std::string what = e.what();
            EXPECT_EQ(what.rfind("mesh.obj: ", 0), 0u) << what;
            EXPECT_NE(what.find(fragment), std::string::npos) << what;
            EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        }
    };
    geometry::Mesh m = good;
    m.positions[4] = std::numeric_limits<float>::quiet_NaN();
    expectError(m, "vertex 1 has a non-finite position");
    m = good;
    m.positions[0] = std::numeric_limits<float>::infinity();
    expectError(m, "non-finite");
    m = good;
    m.indices[5] = 99;
    expectError(m, "triangle 1 references vertex 99");
    m = good;
    m.indices.clear();
    expectError(m, "no triangles");
    m = good;
    m.normals.pop_back();
    expectError(m, "normals");
}

}  // namespace
}  // namespace primshade
