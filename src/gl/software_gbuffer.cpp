// The G-buffer pass on the CPU (software_gbuffer.hpp).
#include "software_gbuffer.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "appearance.hpp"
#include "gbuffer_pack.hpp"
#include "packing.hpp"

namespace primshade::gl::detail {

namespace {

// m (GL column-major 3x3) times (x, y, z), as the GLSL `m * v`.
std::array<float, 3> times3(const float* m, int stride, float x, float y, float z) {
    std::array<float, 3> r{};
    for (int row = 0; row < 3; ++row) {
        r[static_cast<std::size_t>(row)] =
            (m[0 * stride + row] * x + m[1 * stride + row] * y) + m[2 * stride + row] * z;
    }
    return r;
}

// The GLSL normalize of (x, y, z) (NaN for a zero vector, as on the GPU).
std::array<float, 3> normalized(float x, float y, float z) {
    const float inv = 1.0f / std::sqrt(x * x + y * y + z * z);
    return {x * inv, y * inv, z * inv};
}

constexpr std::size_t kViewFloats = 9;  // P, N, T of a vertex in view space

}  // namespace

bool SoftwareGBufferPass::applies(const std::string& renderer, int samples) {
    const bool llvmpipe = renderer.find("llvmpipe") != std::string::npos;
    if (!(llvmpipe && samples == 1) && !SoftwareCoveragePass::applies(renderer, samples)) {
        return false;
    }
    const char* choice = std::getenv("PRIMSHADE_GL_GBUFFER");
    return choice == nullptr || std::string(choice) != "gl";
}

void SoftwareGBufferPass::setMesh(const geometry::Mesh& mesh) {
    const std::size_t n = mesh.vertexCount();
    positions_ = mesh.positions;
    // Absent attributes are zeros, as Renderer::setMesh uploads them.
    normals_ = mesh.normals.size() == 3 * n ? mesh.normals : std::vector<float>(3 * n, 0.0f);
    tangents_ = mesh.tangents.size() == 3 * n ? mesh.tangents : std::vector<float>(3 * n, 0.0f);
    curvature_ = mesh.curvature.size() == n ? mesh.curvature : std::vector<float>(n, 0.0f);
    // SPEC §4c, as MeshAppearance::set uploads it: textures (reproduced only by the GL pass)
    // where the mesh has UVs and a material names one; the triangles sorted by material.
    appearance_ = mesh.hasAppearance();
    textured_ = false;
    const bool uvs = mesh.uvs.size() == 2 * n;
    const auto valid = [&](std::int32_t t) { return t >= 0 && static_cast<std::size_t>(t) < mesh.textures.size(); };
    for (const geometry::MeshMaterial& m : mesh.materials) {
        textured_ = textured_ || (uvs && (valid(m.baseColorTexture) || valid(m.normalTexture)));
    }
    indices_ = mesh.indices;
    colors_.clear(), baseColors_.clear(), triangleMaterial_.clear();
    if (!appearance_) {
        closed_ = geometry::closedOrientation(positions_, indices_);
        return;
    }
    colors_.assign(3 * n, 1.0f);
    if (mesh.colors.size() == 4 * n) {
        for (std::size_t v = 0; v < n; ++v) {
            std::copy_n(mesh.colors.data() + 4 * v, 3, colors_.data() + 3 * v);
        }
    }
    const std::size_t count = std::max<std::size_t>(mesh.materials.size(), 1);
    baseColors_.assign(3 * count, 1.0f);
    for (std::size_t m = 0; m < mesh.materials.size(); ++m) {
        std::copy_n(mesh.materials[m].baseColor, 3, baseColors_.data() + 3 * m);
    }
    MaterialOrder order = materialOrder(mesh);  // MeshAppearance's drawing order
    indices_ = std::move(order.indices);
    triangleMaterial_.resize(indices_.size() / 3);
    for (std::size_t m = 0; m + 1 < order.first.size(); ++m) {
        std::fill(triangleMaterial_.begin() + static_cast<std::ptrdiff_t>(order.first[m]),
                  triangleMaterial_.begin() + static_cast<std::ptrdiff_t>(order.first[m + 1]),
                  static_cast<std::uint32_t>(m));
    }
    closed_ = geometry::closedOrientation(positions_, indices_);
}

bool SoftwareGBufferPass::draw(SoftwareGBufferInput in, const PixelRect& meshRect, int width, int height) {
    // Widened to whole 2x2 quads of the targets (the rectangle a viewer of the mesh's pixels
    // shades), so that lend() serves it as it is.
    const PixelRect rect = image::quadAligned(meshRect, width, height);
    SoftwareCoverageInput& c = in.coverage;
    c.positions = positions_.data();
    c.vertexCount = positions_.size() / 3;
    c.indices = indices_.data();
    c.indexCount = indices_.size() - indices_.size() % 3;
    c.unclippedSides = true;  // close-ups too (software_coverage.hpp: a sample near a cut edge may differ)
    // The faces of closed parts turned away from the viewer skipped (software_coverage.hpp);
    // PRIMSHADE_GL_GBUFFER_CULL=0 draws them (for comparisons).
    const char* cull = std::getenv("PRIMSHADE_GL_GBUFFER_CULL");
    c.closed =
        closed_.size() == c.indexCount / 3 && (cull == nullptr || std::string(cull) != "0") ? closed_.data() : nullptr;
    c.frontIsClockwise = in.frontIsClockwise;
    if (!softwareVisibility(c, rect, visibility_, work_)) {
        return false;
    }
    rect_ = rect;
    const int w = visibility_.width, h = visibility_.height;
    const std::size_t pixels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    if (pixels == 0) {
        local_.width = local_.height = 0;
        return true;
    }

    // The vertex stage (gbuffer.vert.glsl), in float.
    view_.resize(kViewFloats * c.vertexCount);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, c.vertexCount, 4096),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                          for (std::size_t v = range.begin(); v < range.end(); ++v) {
                              float* out = view_.data() + kViewFloats * v;
                              const float* p = positions_.data() + 3 * v;
                              const std::array<float, 4> P = glslTransform(c.objectToView, p[0], p[1], p[2], 1.0f);
                              const float* n = normals_.data() + 3 * v;
                              const std::array<float, 3> N = times3(in.normalMatrix, 3, n[0], n[1], n[2]);
                              const float* t = tangents_.data() + 3 * v;
                              const std::array<float, 3> T = times3(c.objectToView, 4, t[0], t[1], t[2]);
                              std::copy_n(P.begin(), 3, out);
                              std::copy_n(N.begin(), 3, out + 3);
                              std::copy_n(T.begin(), 3, out + 6);
                          }
                      });

    // The fragment stage (gbuffer.frag.glsl) at each covered centre: the triangle's
    // attributes interpolated perspective-correct at (px + 0.5, py + 0.5), into planes of
    // the rectangle (row 0 its top) as the read-back unpacks them (image::GBuffer's planes).
    image::GBuffer& g = local_;
    g.width = w, g.height = h;
    g.projection = in.perspective ? Projection::Perspective : Projection::Orthographic;
    const auto planes = g.planes();
    // The geometry planes, and SPEC §4c's albedo and material with an appearance.
    const std::size_t planeCount = appearance_ ? planes.size() : image::GBuffer::kGeometryPlanes;
    for (std::size_t p = 0; p < planes.size(); ++p) {
        if (p < planeCount) {
            planes[p]->resize(pixels);
        } else {
            planes[p]->clear();
        }
    }
    // The planes' memory (pointers held once: the stores below need no reload of a vector).
    std::array<float*, 15> out{};
    for (std::size_t p = 0; p < planeCount; ++p) {
        out[p] = planes[p]->data();
    }
    float *outNx = out[0], *outNy = out[1], *outNz = out[2], *outPx = out[3], *outPy = out[4], *outPz = out[5];
    float *outTx = out[6], *outTy = out[7], *outTz = out[8], *outK = out[9], *outA = out[10];
    float *outCr = out[11], *outCg = out[12], *outCb = out[13], *outM = out[14];
    const std::vector<float>&wx = work_.windowX, &wy = work_.windowY, &iw = work_.inverseW;
    // A triangle's perspective-correct barycentric weights before their normalisation, as
    // planes in window x, y: q_i = λ_i / w_i (λ the screen-space barycentrics).
    struct Interpolation {
        std::uint32_t triangle = SoftwareVisibility::kNone;
        const std::uint32_t* v = nullptr;
        double q[3][3] = {};
        double area = 0;
    };
    const auto interpolation = [&](std::uint32_t tri) {
        Interpolation r;
        r.triangle = tri;
        r.v = indices_.data() + 3 * static_cast<std::size_t>(tri);
        const std::uint32_t* v = r.v;
        const double x0 = wx[v[0]], y0 = wy[v[0]];
        const double ax = wx[v[1]] - x0, ay = wy[v[1]] - y0, bx = wx[v[2]] - x0, by = wy[v[2]] - y0;
        r.area = ax * by - bx * ay;
        if (r.area == 0.0) {  // no area in float: the first vertex's attributes
            r.q[0][0] = 1.0;
            return r;
        }
        // λ1 = ((X - x0) by - bx (Y - y0)) / area, λ2 = (ax (Y - y0) - (X - x0) ay) / area.
        const double l1[3] = {(bx * y0 - x0 * by) / r.area, by / r.area, -bx / r.area};
        const double l2[3] = {(x0 * ay - ax * y0) / r.area, -ay / r.area, ax / r.area};
        const double l0[3] = {1.0 - l1[0] - l2[0], -l1[1] - l2[1], -l1[2] - l2[2]};
        for (std::size_t k = 0; k < 3; ++k) {
            r.q[0][k] = l0[k] * iw[v[0]], r.q[1][k] = l1[k] * iw[v[1]], r.q[2][k] = l2[k] * iw[v[2]];
        }
        return r;
    };
    tbb::parallel_for(0, h, [&](int y) {
        Interpolation planes3;  // the last pixel's triangle's (neighbouring pixels share one)
        const int glRow = rect[1] + h - 1 - y;
        const double Y = glRow + 0.5;
        const std::size_t visibilityRow = static_cast<std::size_t>(glRow - rect[1]) * static_cast<std::size_t>(w);
        for (int x = 0; x < w; ++x) {
            const std::size_t i =
                static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
            const std::size_t vi = visibilityRow + static_cast<std::size_t>(x);
            const std::uint32_t tri = visibility_.triangle[vi];
            if (tri == SoftwareVisibility::kNone) {  // uncovered: every plane 0 (SPEC §7 read-back)
                for (std::size_t p = 0; p < planeCount; ++p) {
                    out[p][i] = 0.0f;
                }
                continue;
            }
            if (tri != planes3.triangle) {
                planes3 = interpolation(tri);
            }
            const double X = rect[0] + x + 0.5;
            std::array<double, 3> b{};
            for (std::size_t k = 0; k < 3; ++k) {
                b[k] = planes3.q[k][0] + planes3.q[k][1] * X + planes3.q[k][2] * Y;
            }
            const double inverse = 1.0 / (b[0] + b[1] + b[2]);
            // The weights in float from here (as the GPU interpolates; the sum of three
            // products rounds within the measured bounds of software_gbuffer_test.cpp).
            const auto b0 = static_cast<float>(b[0] * inverse), b1 = static_cast<float>(b[1] * inverse),
                       b2 = static_cast<float>(b[2] * inverse);
            const std::uint32_t* v = planes3.v;
            const float* a0 = view_.data() + kViewFloats * v[0];
            const float* a1 = view_.data() + kViewFloats * v[1];
            const float* a2 = view_.data() + kViewFloats * v[2];
            std::array<float, kViewFloats> a{};
            for (std::size_t k = 0; k < kViewFloats; ++k) {
                a[k] = b0 * a0[k] + b1 * a1[k] + b2 * a2[k];
            }
            const double area = planes3.area;
            // Counter-clockwise in GL window coordinates (y up) is a positive area.
            const bool front = (area >= 0.0) != in.frontIsClockwise;
            std::array<float, 3> n = normalized(a[3], a[4], a[5]);
            if (!front) {
                n = {-n[0], -n[1], -n[2]};
            }
            const float tLength = std::sqrt(a[6] * a[6] + a[7] * a[7] + a[8] * a[8]);
            const float tScale = tLength > 0.0f ? 1.0f / tLength : 0.0f;  // T = 0: no tangent
            const int hits = in.samples == 1 ? 4 : coveredSamples(visibility_.samples[vi]);
            outNx[i] = n[0], outNy[i] = n[1], outNz[i] = n[2];
            outPx[i] = a[0], outPy[i] = a[1], outPz[i] = a[2];
            outTx[i] = a[6] * tScale, outTy[i] = a[7] * tScale, outTz[i] = a[8] * tScale;
            outK[i] = b0 * curvature_[v[0]] + b1 * curvature_[v[1]] + b2 * curvature_[v[2]];
            outA[i] = static_cast<float>(std::max(hits, 1)) / 4.0f;
            if (appearance_) {  // uBaseColor.rgb x vColor.rgb, the material index
                const std::uint32_t material = triangleMaterial_[tri];
                float* albedo[3] = {&outCr[i], &outCg[i], &outCb[i]};
                for (std::size_t ch = 0; ch < 3; ++ch) {
                    const float vertex =
                        b0 * colors_[3 * v[0] + ch] + b1 * colors_[3 * v[1] + ch] + b2 * colors_[3 * v[2] + ch];
                    *albedo[ch] = baseColors_[3 * material + ch] * vertex;
                }
                outM[i] = static_cast<float>(material);
            }
        }
    });
    if (in.samples == 1) {
        return true;  // one sample: no rim (A = 1 at every covered centre)
    }

    // The rim (coverage_fill.frag.glsl): a pixel with samples covered and no centre takes
    // the attributes of its nearest covered neighbour (an edge neighbour before a corner
    // one, the nearest to the camera among equals), with A = its samples' mean.
    static constexpr std::array<std::array<int, 2>, 8> kOffsets{
        {{-1, 0}, {1, 0}, {0, -1}, {0, 1}, {-1, -1}, {1, -1}, {-1, 1}, {1, 1}}};
    const std::vector<std::int32_t>& rim = work_.rim;
    // The plane index of GL pixel (x, y) of the rectangle.
    const auto planeIndex = [&](int x, int y) {
        return static_cast<std::size_t>(rect[1] + h - 1 - y) * static_cast<std::size_t>(w) +
               static_cast<std::size_t>(x - rect[0]);
    };
    const auto visibilityIndex = [&](int x, int y) {
        return static_cast<std::size_t>(y - rect[1]) * static_cast<std::size_t>(w) +
               static_cast<std::size_t>(x - rect[0]);
    };
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, rim.size() / 2, 1024), [&](const tbb::blocked_range<std::size_t>& range) {
            for (std::size_t r = range.begin(); r < range.end(); ++r) {
                const int px = rim[2 * r], py = rim[2 * r + 1];
                int bestX = -1, bestY = -1;
                float bestDepth = 2.0f;
                for (std::size_t k = 0; k < kOffsets.size(); ++k) {
                    if (k == 4 && bestX >= 0) {
                        break;
                    }
                    const int qx = px + kOffsets[k][0], qy = py + kOffsets[k][1];
                    if (qx < 0 || qy < 0 || qx >= width || qy >= height || qx < rect[0] || qy < rect[1] ||
                        qx >= rect[0] + w || qy >= rect[1] + h) {
                        continue;  // beyond the G-buffer, or outside the rectangle: uncovered
                    }
                    const std::size_t j = visibilityIndex(qx, qy);
                    if (visibility_.triangle[j] != SoftwareVisibility::kNone && visibility_.depth[j] < bestDepth) {
                        bestX = qx, bestY = qy, bestDepth = visibility_.depth[j];
                    }
                }
                if (bestX < 0) {
                    continue;
                }
                const std::size_t i = planeIndex(px, py), q = planeIndex(bestX, bestY);
                for (std::size_t p = 0; p < planeCount; ++p) {
                    out[p][i] = out[p][q];
                }
                const int hits = coveredSamples(visibility_.samples[visibilityIndex(px, py)]);
                outA[i] = static_cast<float>(hits) / 4.0f;
            }
        });
    return true;
}

image::GBuffer& SoftwareGBufferPass::lend(float& zMin, float& zMax) {
    const std::size_t n = local_.pixelCount();
    const auto range = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, n, 16384),
        std::array<float, 2>{std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()},
        [&](const tbb::blocked_range<std::size_t>& r, std::array<float, 2> acc) {
            for (std::size_t i = r.begin(); i < r.end(); ++i) {
                if (local_.a[i] > 0.0f) {
                    acc[0] = std::min(acc[0], -local_.pz[i]);
                    acc[1] = std::max(acc[1], -local_.pz[i]);
                }
            }
            return acc;
        },
        [](const std::array<float, 2>& a, const std::array<float, 2>& b) {
            return std::array<float, 2>{std::min(a[0], b[0]), std::max(a[1], b[1])};
        });
    zMin = std::min(zMin, range[0]);
    zMax = std::max(zMax, range[1]);
    return local_;
}

void SoftwareGBufferPass::readBack(const PixelRect& window, image::GBuffer& g, float& zMin, float& zMax) const {
    if (window[2] <= 0 || window[3] <= 0) {
        return;
    }
    // g's rows in parallel: the rectangle's pixels copied from its planes, every other pixel
    // uncovered (0). The depth range reduces per row (min and max are exact).
    const PixelRect r = intersect(rect_, window);
    const auto to = g.planes();
    const std::array<const std::vector<float>*, 15> from{&local_.nx, &local_.ny, &local_.nz, &local_.px, &local_.py,
                                                         &local_.pz, &local_.tx, &local_.ty, &local_.tz, &local_.k,
                                                         &local_.a,  &local_.cr, &local_.cg, &local_.cb, &local_.m};
    // The albedo and material planes where both have them (the renderer sizes g's as
    // this G-buffer's).
    const std::size_t planeCount = !local_.cr.empty() && !g.cr.empty() ? from.size() : image::GBuffer::kGeometryPlanes;
    std::vector<float> rowMin(static_cast<std::size_t>(window[3]), std::numeric_limits<float>::infinity());
    std::vector<float> rowMax(static_cast<std::size_t>(window[3]), -std::numeric_limits<float>::infinity());
    const std::size_t W = static_cast<std::size_t>(window[2]);
    tbb::parallel_for(0, window[3], [&](int y) {
        const int glRow = window[1] + window[3] - 1 - y;
        const std::size_t out = static_cast<std::size_t>(y) * W;
        const bool inside = r[2] > 0 && glRow >= r[1] && glRow < r[1] + r[3];
        // Columns [c0, c1) of the window are the rectangle's.
        const std::size_t c0 = inside ? static_cast<std::size_t>(r[0] - window[0]) : W;
        const std::size_t c1 = inside ? c0 + static_cast<std::size_t>(r[2]) : W;
        const std::size_t in =
            inside ? static_cast<std::size_t>(rect_[1] + rect_[3] - 1 - glRow) * static_cast<std::size_t>(rect_[2]) +
                         static_cast<std::size_t>(r[0] - rect_[0])
                   : 0;
        for (std::size_t p = 0; p < planeCount; ++p) {
            float* dst = to[p]->data() + out;
            std::fill(dst, dst + c0, 0.0f);
            if (inside) {
                std::copy_n(from[p]->data() + in, c1 - c0, dst + c0);
            }
            std::fill(dst + c1, dst + W, 0.0f);
        }
        float lo = std::numeric_limits<float>::infinity(), hi = -lo;
        for (std::size_t x = c0; x < c1; ++x) {
            if (g.a[out + x] > 0.0f) {
                lo = std::min(lo, -g.pz[out + x]);
                hi = std::max(hi, -g.pz[out + x]);
            }
        }
        rowMin[static_cast<std::size_t>(y)] = lo;
        rowMax[static_cast<std::size_t>(y)] = hi;
    });
    zMin = std::min(zMin, *std::min_element(rowMin.begin(), rowMin.end()));
    zMax = std::max(zMax, *std::max_element(rowMax.begin(), rowMax.end()));
}

void SoftwareGBufferPass::upload(GLuint t0, GLuint t1, GLuint position, GLuint albedo) const {
    if (rect_[2] <= 0 || rect_[3] <= 0) {
        return;
    }
    // What the GL pass writes: packing.glsl's texels of the same planes (packGBuffer: rows
    // in GL order, v from P, the tangent's marker where T = 0).
    const PackedGBuffer packed = packGBuffer(local_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage2D(t0, 0, rect_[0], rect_[1], rect_[2], rect_[3], GL_RGBA, GL_FLOAT, packed.t0.data());
    glTextureSubImage2D(t1, 0, rect_[0], rect_[1], rect_[2], rect_[3], GL_RGBA, GL_FLOAT, packed.t1.data());
    glTextureSubImage2D(position, 0, rect_[0], rect_[1], rect_[2], rect_[3], GL_RGBA, GL_FLOAT, packed.position.data());
    if (albedo != 0 && !packed.albedo.empty()) {
        glTextureSubImage2D(albedo, 0, rect_[0], rect_[1], rect_[2], rect_[3], GL_RGBA, GL_FLOAT, packed.albedo.data());
    }
}

}  // namespace primshade::gl::detail
