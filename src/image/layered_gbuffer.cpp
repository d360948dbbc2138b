// Layered OpenEXR G-buffers (docs/blender.md, "Blender's passes"): Blender's multilayer EXR as it
// comes. Normal, Position and shader AOVs are world space; Blender filters Normal and the
// AOVs over the pixel (sums of the samples that hit, divided by all samples: premultiplied
// by coverage) but takes Depth and Position from the pixel's first sample only, so at a
// silhouette a covered pixel may have no position (0, 0, 0).
#include "src/image/layered_gbuffer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <ImfFrameBuffer.h>
#include <ImfInputPart.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "primshade/core/error.hpp"

namespace primshade::image::detail {

namespace {

constexpr std::string_view kNormalSuffix = "Normal.X";

// The view layers of a file: prefixes L of channels "L.Normal.X" ("" for "Normal.X").
std::set<std::string> viewLayers(const Imf::ChannelList& channels) {
    std::set<std::string> layers;
    for (auto c = channels.begin(); c != channels.end(); ++c) {
        const std::string_view n = c.name();
        if (n == kNormalSuffix) {
            layers.insert("");
        } else if (n.size() > kNormalSuffix.size() + 1 && n.ends_with(kNormalSuffix) &&
                   n[n.size() - kNormalSuffix.size() - 1] == '.') {
            layers.insert(std::string(n.substr(0, n.size() - kNormalSuffix.size() - 1)));
        }
    }
    return layers;
}

std::string joined(const std::set<std::string>& names) {
    std::string s;
    for (const std::string& n : names) {
        s += (s.empty() ? "\"" : ", \"") + n + "\"";
    }
    return s;
}

// The three channels of a vector pass: NAME.X .Y .Z, else NAME.R .G .B.
std::optional<std::array<std::string, 3>> vectorPass(const Imf::ChannelList& channels, const std::string& pass) {
    for (const char* comps : {"XYZ", "RGB"}) {
        std::array<std::string, 3> names;
        bool all = true;
        for (std::size_t i = 0; i < 3; ++i) {
            names[i] = pass + "." + comps[i];
            all = all && channels.findChannel(names[i]) != nullptr;
        }
        if (all) {
            return names;
        }
    }
    return std::nullopt;
}

// The channel of a scalar: NAME itself, else the only channel NAME.<c>.
std::optional<std::string> scalarChannel(const Imf::ChannelList& channels, const std::string& name,
                                         const std::string& file, const char* key) {
    if (channels.findChannel(name) != nullptr) {
        return name;
    }
    std::set<std::string> inside;
    const std::string prefix = name + ".";
    for (auto c = channels.begin(); c != channels.end(); ++c) {
        const std::string_view n = c.name();
        if (n.starts_with(prefix) && n.find('.', prefix.size()) == std::string_view::npos) {
            inside.insert(std::string(n));
        }
    }
    if (inside.size() > 1) {
        throw Error(file + ": " + key + " pass " + name + " has channels " + joined(inside) + ": name one (--channel " +
                    key + "=" + *inside.begin() + ")");
    }
    if (inside.size() == 1) {
        return *inside.begin();
    }
    return std::nullopt;
}

void checkChannel(const Imf::ChannelList& channels, const std::string& c, const std::string& file) {
    const Imf::Channel* ch = channels.findChannel(c);
    if (ch->type != Imf::HALF && ch->type != Imf::FLOAT) {
        throw Error(file + ": channel " + c + " is UINT, expected HALF or FLOAT");
    }
    if (ch->xSampling != 1 || ch->ySampling != 1) {
        throw Error(file + ": channel " + c + " is subsampled (" + std::to_string(ch->xSampling) + "x" +
                    std::to_string(ch->ySampling) + "), G-buffer channels need one sample a pixel");
    }
}

bool finiteMatrix(const Mat4d& m) {
    return std::all_of(m.begin(), m.end(), [](const auto& row) {
        return std::all_of(row.begin(), row.end(), [](double v) { return std::isfinite(v); });
    });
}

// Checks that m is an invertible affine map (last column 0, 0, 0, 1).
void checkCamera(const Mat4d& m, const std::string& file) {
    const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                       m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                       m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    if (!finiteMatrix(m) || m[0][3] != 0 || m[1][3] != 0 || m[2][3] != 0 || m[3][3] != 1 || std::abs(det) < 1e-12) {
        throw Error(file + ": worldToCamera is not an invertible affine matrix (last column 0 0 0 1)");
    }
}

// Blender's up axis is +Z; primshade's world is +Y up, as `render --up z` (object (x, y, z) ->
// world (x, z, -y)), so a style's world light rises toward Blender's +Z.
Mat4d zUpToYUp() {
    Mat4d m = identityMatrix();
    m[1][1] = 0;
    m[1][2] = -1;
    m[2][1] = 1;
    m[2][2] = 0;
    return m;
}

}  // namespace

bool isLayeredExr(const Imf::ChannelList& channels, const GBufferReadOptions& options) {
    if (channels.findChannel("N.X") != nullptr) {
        return false;
    }
    return options.channels.contains("normal") || !viewLayers(channels).empty();
}

void readLayeredExr(Imf::MultiPartInputFile& file, const Imf::Header& header, const GBufferReadOptions& options,
                    const std::string& name, GBuffer& g) {
    const Imf::ChannelList& channels = header.channels();
    for (const auto& entry : options.channels) {
        const std::string& key = entry.first;
        if (std::find(kGBufferChannelKeys.begin(), kGBufferChannelKeys.end(), key) == kGBufferChannelKeys.end()) {
            throw Error(name + ": unknown channel key \"" + key.substr(0, 32) +
                        "\" (layer, normal, position, tangent, coverage, curvature, albedo, material)");
        }
    }
    const auto mapped = [&](const char* key) -> std::optional<std::string> {
        const auto it = options.channels.find(key);
        return it == options.channels.end() ? std::nullopt : std::optional<std::string>(it->second);
    };

    // The view layer.
    const std::set<std::string> layers = viewLayers(channels);
    std::string layer;
    if (const auto l = mapped("layer")) {
        layer = *l;
        if (!layers.contains(layer) && !mapped("normal")) {
            throw Error(name + ": no view layer \"" + layer.substr(0, 64) + "\" with a Normal pass" +
                        (layers.empty() ? std::string() : " (layers: " + joined(layers) + ")"));
        }
    } else if (layers.size() > 1 && !mapped("normal")) {
        throw Error(name + ": has the view layers " + joined(layers) + ": pick one with --channel layer=NAME");
    } else if (layers.size() == 1) {
        layer = *layers.begin();
    }
    const std::string prefix = layer.empty() ? std::string() : layer + ".";

    // The channels of each quantity: mapped, else Blender's pass names.
    const auto vector = [&](const char* key, const char* pass) -> std::optional<std::array<std::string, 3>> {
        const auto m = mapped(key);
        auto names = vectorPass(channels, m ? *m : prefix + pass);
        if (m && !names) {
            throw Error(name + ": no " + key + " channels " + *m + ".X .Y .Z (or .R .G .B)");
        }
        return names;
    };
    const auto scalar = [&](const char* key, const char* pass) -> std::optional<std::string> {
        const auto m = mapped(key);
        auto c = scalarChannel(channels, m ? *m : prefix + pass, name, key);
        if (m && !c) {
            throw Error(name + ": no " + key + " channel " + *m);
        }
        return c;
    };
    const auto normal = vector("normal", "Normal");
    if (!normal) {
        throw Error(name + ": no normal pass " + prefix +
                    "Normal.X .Y .Z (Blender: View Layer Properties > Passes > Data > Normal)");
    }
    const auto position = vector("position", "Position");
    const auto tangent = vector("tangent", "Tangent");
    const auto coverage = scalar("coverage", "Combined.A");
    const auto curvature = scalar("curvature", "Curvature");
    const auto albedo = vector("albedo", "DiffCol");      // Blender's Diffuse Color pass
    const auto material = scalar("material", "IndexMA");  // Blender's Material Index pass

    // The camera: Blender writes none; the add-on adds OpenEXR's worldToCamera.
    const std::optional<Mat4d> camera = options.worldToCamera ? options.worldToCamera : g.worldToCamera;
    if (!camera) {
        throw Error(name +
                    ": Blender's passes are in world space and the file has no worldToCamera attribute: render with "
                    "primshade's Blender add-on (it writes one) or give the camera to shade with --world-to-camera "
                    "(16 numbers, OpenEXR's convention, docs/blender.md)");
    }
    checkCamera(*camera, name);
    if (g.projection && *g.projection == Projection::Perspective && !position) {
        throw Error(name +
                    ": projection is perspective but there is no Position pass (Cycles: View Layer "
                    "Properties > Passes > Data > Position)");
    }

    // Read the planes (world space, as Blender wrote them).
    const std::size_t n = g.pixelCount();
    const Imath::Box2i& dw = header.dataWindow();
    Imf::FrameBuffer fb;
    std::vector<std::vector<float>> planes;
    planes.reserve(15);
    const auto plane = [&](const std::string& c) -> std::vector<float>& {
        checkChannel(channels, c, name);
        planes.emplace_back(n, 0.0f);
        fb.insert(c, Imf::Slice::Make(Imf::FLOAT, planes.back().data(), dw));
        return planes.back();
    };
    std::array<std::vector<float>*, 3> N{}, P{}, T{}, C{};
    for (std::size_t i = 0; i < 3; ++i) {
        N[i] = &plane((*normal)[i]);
        if (position) {
            P[i] = &plane((*position)[i]);
        }
        if (tangent) {
            T[i] = &plane((*tangent)[i]);
        }
        if (albedo) {
            C[i] = &plane((*albedo)[i]);
        }
    }
    std::vector<float>* A = coverage ? &plane(*coverage) : nullptr;
    std::vector<float>* K = curvature ? &plane(*curvature) : nullptr;
    std::vector<float>* MA = material ? &plane(*material) : nullptr;
    Imf::InputPart part(file, 0);
    part.setFrameBuffer(fb);
    part.readPixels(dw.min.y, dw.max.y);

    // World -> view: OpenEXR's camera looks down +Z, primshade's view space down -Z.
    Mat4d worldToView = *camera;
    for (auto& row : worldToView) {
        row[2] = -row[2];
    }
    const Mat4d viewInverse = affineInverse(worldToView);  // normals: the inverse transpose
    g.objectToWorld = g.objectToWorld ? g.objectToWorld : zUpToYUp();
    g.worldToCamera = multiply(affineInverse(*g.objectToWorld), worldToView);

    g.nx.assign(n, 0.0f);
    g.ny.assign(n, 0.0f);
    g.nz.assign(n, 0.0f);
    g.a.assign(n, 0.0f);
    if (position) {
        g.px.assign(n, 0.0f);
        g.py.assign(n, 0.0f);
        g.pz.assign(n, 0.0f);
    }
    if (tangent) {
        g.tx.assign(n, 0.0f);
        g.ty.assign(n, 0.0f);
        g.tz.assign(n, 0.0f);
    }
    if (K != nullptr) {
        g.k.assign(n, 0.0f);
    }
    if (albedo) {
        g.cr.assign(n, 1.0f);
        g.cg.assign(n, 1.0f);
        g.cb.assign(n, 1.0f);
    }
    if (MA != nullptr) {
        g.m.assign(n, 0.0f);
    }
    std::vector<unsigned char> missingP(position ? n : 0, 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
            const Vec3d nw{(*N[0])[i], (*N[1])[i], (*N[2])[i]};
            const double len = std::sqrt(dot(nw, nw));
            // Coverage: Combined.A (a transparent film); without it, SPEC §7's |N| > 0.5 rule on
            // the filtered normal. Float noise just outside [0, 1] is clamped; NaN stays to be refused.
            float a = A != nullptr ? (*A)[i] : (len > 0.5 ? 1.0f : 0.0f);
            if (a < 0.0f && a > -1e-4f) {
                a = 0.0f;
            } else if (a > 1.0f && a < 1.0f + 1e-4f) {
                a = 1.0f;
            }
            g.a[i] = a;
            if (!std::isfinite(len)) {
                g.nx[i] = g.ny[i] = g.nz[i] = static_cast<float>(len);  // refused by validate where covered
                continue;
            }
            if (len > 1e-6) {
                // The filtered normal: an average of unit normals scaled by coverage; renormalised.
                Vec3d nv{};
                for (std::size_t c = 0; c < 3; ++c) {
                    nv[c] = nw[0] * viewInverse[c][0] + nw[1] * viewInverse[c][1] + nw[2] * viewInverse[c][2];
                }
                const double lv = std::sqrt(dot(nv, nv));
                g.nx[i] = static_cast<float>(nv[0] / lv);
                g.ny[i] = static_cast<float>(nv[1] / lv);
                g.nz[i] = static_cast<float>(nv[2] / lv);
            }
            if (position) {
                const Vec3d pw{(*P[0])[i], (*P[1])[i], (*P[2])[i]};
                missingP[i] = (pw[0] == 0 && pw[1] == 0 && pw[2] == 0) ? 1 : 0;
                const Vec3d pv = transformPoint(pw, worldToView);
                g.px[i] = static_cast<float>(pv[0]);
                g.py[i] = static_cast<float>(pv[1]);
                g.pz[i] = static_cast<float>(pv[2]);
            }
            if (tangent) {
                const Vec3d tv = transformDirection({(*T[0])[i], (*T[1])[i], (*T[2])[i]}, worldToView);
                g.tx[i] = static_cast<float>(tv[0]);
                g.ty[i] = static_cast<float>(tv[1]);
                g.tz[i] = static_cast<float>(tv[2]);
            }
            if (K != nullptr) {
                // A filtered AOV is premultiplied by coverage.
                g.k[i] = A != nullptr && a > 0.0f ? (*K)[i] / a : (*K)[i];
            }
            if (albedo) {  // DiffCol is filtered too
                const float scale = A != nullptr && a > 0.0f ? 1.0f / a : 1.0f;
                g.cr[i] = (*C[0])[i] * scale;
                g.cg[i] = (*C[1])[i] * scale;
                g.cb[i] = (*C[2])[i] * scale;
            }
            if (MA != nullptr) {  // an index pass: the nearest integer (NaN stays to be refused)
                g.m[i] = std::nearbyint((*MA)[i]);
            }
        }
    });

    // Positions Blender left empty (the first sample missed): the nearest covered pixel's
    // within 2 pixels, else the pixel is left uncovered (a sliver under 1/2 of the samples).
    if (position) {
        const int W = g.width, H = g.height;
        const auto shaded = [&](std::size_t i) {
            return g.a[i] > 0.0f && g.nx[i] * g.nx[i] + g.ny[i] * g.ny[i] + g.nz[i] * g.nz[i] > 0.5f;
        };
        for (std::size_t i = 0; i < n; ++i) {
            if (missingP[i] == 0 || !shaded(i)) {
                continue;
            }
            const int x = static_cast<int>(i % static_cast<std::size_t>(W));
            const int y = static_cast<int>(i / static_cast<std::size_t>(W));
            std::size_t best = n;
            int bestD = 1 << 30;
            for (int dy = -2; dy <= 2; ++dy) {
                for (int dx = -2; dx <= 2; ++dx) {
                    const int xx = x + dx, yy = y + dy;
                    const int d = dx * dx + dy * dy;
                    if (xx < 0 || yy < 0 || xx >= W || yy >= H || d >= bestD) {
                        continue;
                    }
                    const std::size_t j =
                        static_cast<std::size_t>(yy) * static_cast<std::size_t>(W) + static_cast<std::size_t>(xx);
                    if (missingP[j] == 0 && shaded(j)) {
                        best = j;
                        bestD = d;
                    }
                }
            }
            if (best == n) {
                g.a[i] = 0.0f;
            } else {
                g.px[i] = g.px[best];
                g.py[i] = g.py[best];
                g.pz[i] = g.pz[best];
            }
        }
    }
}

}  // namespace primshade::image::detail
