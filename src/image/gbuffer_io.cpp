// G-buffer files (SPEC §7): a one-part OpenEXR file or a folder of PFM files, read into
// the planar GBuffer (row 0 top, view space), checked, and written back.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputPart.h>
#include <ImfMatrixAttribute.h>
#include <ImfMultiPartInputFile.h>
#include <ImfOutputFile.h>
#include <ImfPartType.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <ImfStringVectorAttribute.h>
#include <ImfVecAttribute.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_group.h>
#include <nlohmann/json.hpp>

#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/core/limits.hpp"
#include "primshade/core/text.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/image/row_writer.hpp"
#include "src/image/detail.hpp"
#include "src/image/exr_header_check.hpp"
#include "src/image/gbuffer_shadows.hpp"
#include "src/image/layered_gbuffer.hpp"

namespace primshade::image {

namespace fs = std::filesystem;

namespace {

constexpr const char* kAttrObjectToWorld = "primshade:objectToWorld";
constexpr const char* kAttrProjection = "primshade:projection";
constexpr const char* kAttrDepthRange = "primshade:depthRange";

std::string sizeText(std::int64_t w, std::int64_t h) { return std::to_string(w) + "x" + std::to_string(h); }

std::string num(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

// One named plane of a GBuffer, for the loops below.
struct PlaneRef {
    const char* exrName;
    const char* pfmName;  // file of the PFM folder
    int pfmChannel;       // channel within that file
    std::vector<float> GBuffer::*member;
};

constexpr std::array<PlaneRef, 15> kPlanes{{
    {"N.X", "normal.pfm", 0, &GBuffer::nx},
    {"N.Y", "normal.pfm", 1, &GBuffer::ny},
    {"N.Z", "normal.pfm", 2, &GBuffer::nz},
    {"P.X", "position.pfm", 0, &GBuffer::px},
    {"P.Y", "position.pfm", 1, &GBuffer::py},
    {"P.Z", "position.pfm", 2, &GBuffer::pz},
    {"T.X", "tangent.pfm", 0, &GBuffer::tx},
    {"T.Y", "tangent.pfm", 1, &GBuffer::ty},
    {"T.Z", "tangent.pfm", 2, &GBuffer::tz},
    {"K", "curvature.pfm", 0, &GBuffer::k},
    {"A", "coverage.pfm", 0, &GBuffer::a},
    {"C.R", "albedo.pfm", 0, &GBuffer::cr},
    {"C.G", "albedo.pfm", 1, &GBuffer::cg},
    {"C.B", "albedo.pfm", 2, &GBuffer::cb},
    {"M", "material.pfm", 0, &GBuffer::m},
}};
// The first plane of each three-plane group (position, tangent, albedo: all three or none).
constexpr std::array<std::size_t, 3> kTriples{3, 6, 11};
constexpr std::array<const char*, 3> kTripleNames{"position", "tangent", "albedo"};

// The PFM folder's files: name, channels, first plane index in kPlanes, required.
struct PfmFile {
    const char* name;
    int channels;
    int firstPlane;
    bool required;
};
constexpr std::array<PfmFile, 7> kPfmFiles{{
    {"normal.pfm", 3, 0, true},
    {"position.pfm", 3, 3, false},
    {"tangent.pfm", 3, 6, false},
    {"curvature.pfm", 1, 9, false},
    {"coverage.pfm", 1, 10, false},
    {"albedo.pfm", 3, 11, false},
    {"material.pfm", 1, 14, false},
}};
// The material names of a PFM folder (SPEC §4c): a JSON array of strings.
constexpr const char* kMaterialsFile = "materials.json";
constexpr const char* kAttrMaterials = "primshade:materials";

void checkSize(std::int64_t w, std::int64_t h, const std::string& name) {
    if (w <= 0 || h <= 0) {
        throw Error(name + ": image size " + sizeText(w, h) + " is empty");
    }
    if (w > limits::kMaxImageSide || h > limits::kMaxImageSide) {
        throw Error(name + ": image is " + sizeText(w, h) + " pixels, more than the limit of " +
                    std::to_string(limits::kMaxImageSide) + " a side (docs/LIMITS.md)");
    }
    if (w * h > limits::kMaxImagePixels) {
        throw Error(name + ": image is " + sizeText(w, h) + " = " + std::to_string(w * h) +
                    " pixels, more than the limit of " + std::to_string(limits::kMaxImagePixels) + " (docs/LIMITS.md)");
    }
}

// The most pixel bytes each OpenEXR compression can pack into one byte of file (docs/LIMITS.md,
// "OpenEXR header checks"): exact for none, RLE (a 2-byte run of 128) and deflate (1032:1, ZIP, ZIPS and
// PXR24's 24-bit floats); generous bounds for the lossy and wavelet codecs.
double maxCompressionRatio(Imf::Compression c) {
    switch (c) {
        case Imf::NO_COMPRESSION: return 1;
        case Imf::RLE_COMPRESSION: return 64;
        case Imf::ZIPS_COMPRESSION:
        case Imf::ZIP_COMPRESSION: return 1100;
        case Imf::PXR24_COMPRESSION: return 1500;
        case Imf::B44_COMPRESSION:
        case Imf::B44A_COMPRESSION: return 12;
        default:  // PIZ, DWAA, DWAB
            return 10000;
    }
}

// A header that claims more pixel data than its file can hold at its compression's best
// ratio is refused before any plane (or OpenEXR's line and tile buffers) is allocated. What
// OpenEXR allocates while it reads the header itself, checkExrHeader bounds beforehand (a
// 938-byte file found by fuzz_exr made OpenEXR allocate 1.8 GB for one attribute).
void checkPlausibleSize(const Imf::Header& h, std::int64_t w, std::int64_t hh, std::uintmax_t fileSize,
                        const std::string& name) {
    double bytes = 0;
    for (auto c = h.channels().begin(); c != h.channels().end(); ++c) {
        const double xs = std::max(c.channel().xSampling, 1), ys = std::max(c.channel().ySampling, 1);
        bytes += (c.channel().type == Imf::HALF ? 2.0 : 4.0) * std::ceil(static_cast<double>(w) / xs) *
                 std::ceil(static_cast<double>(hh) / ys);
    }
    const double ratio = maxCompressionRatio(h.compression());
    if (bytes > static_cast<double>(fileSize) * ratio) {
        std::ostringstream msg;
        msg << name << ": header claims " << sizeText(w, hh) << " pixels (" << static_cast<std::uint64_t>(bytes)
            << " bytes of pixel data), more than a " << fileSize << "-byte file holds at its compression's best ratio ("
            << ratio << ":1); the file is truncated or corrupt (docs/LIMITS.md)";
        throw Error(msg.str());
    }
}

// ---- validation -----------------------------------------------------------------------

enum class Problem {
    None,
    CoverageRange,
    NonFiniteN,
    NonFiniteP,
    NonFiniteT,
    NonFiniteK,
    ZeroP,
    NonFiniteC,
    BadM,
    ShadowRange
};

// A material index: an integer as a float, exactly representable (|M| <= 2^24).
bool integralIndex(float m) { return std::isfinite(m) && std::trunc(m) == m && std::abs(m) <= 16777216.0f; }

bool finite3(float x, float y, float z) { return std::isfinite(x) && std::isfinite(y) && std::isfinite(z); }

// The check of SPEC §4/§7 for pixel i. A pixel is checked where it is covered: A > 0 when
// the A plane exists (then a non-finite N is an error, |N| <= 1e-6 is uncovered), else
// |N| > 0.5 (a NaN normal then counts as uncovered background).
Problem checkPixel(const GBuffer& g, std::size_t i, bool perspective) {
    const float nx = g.nx[i], ny = g.ny[i], nz = g.nz[i];
    const float n2 = nx * nx + ny * ny + nz * nz;
    if (g.hasCoverage()) {
        const float a = g.a[i];
        if (!(a >= 0.0f && a <= 1.0f)) {
            return Problem::CoverageRange;
        }
        if (a == 0.0f) {
            return Problem::None;
        }
        if (!finite3(nx, ny, nz)) {
            return Problem::NonFiniteN;
        }
        if (!(n2 > 1e-12f)) {
            return Problem::None;
        }
    } else {
        if (!(n2 > 0.25f)) {
            return Problem::None;
        }
        if (!finite3(nx, ny, nz)) {
            return Problem::NonFiniteN;
        }
    }
    if (g.hasPosition()) {
        if (!finite3(g.px[i], g.py[i], g.pz[i])) {
            return Problem::NonFiniteP;
        }
        if (perspective) {
            const double x = g.px[i], y = g.py[i], z = g.pz[i];
            if (x * x + y * y + z * z < 1e-24) {
                return Problem::ZeroP;
            }
        }
    }
    if (g.hasTangent() && !finite3(g.tx[i], g.ty[i], g.tz[i])) {
        return Problem::NonFiniteT;
    }
    if (g.hasCurvature() && !std::isfinite(g.k[i])) {
        return Problem::NonFiniteK;
    }
    if (g.hasAlbedo() && !finite3(g.cr[i], g.cg[i], g.cb[i])) {
        return Problem::NonFiniteC;
    }
    if (g.hasMaterial() && !integralIndex(g.m[i])) {
        return Problem::BadM;
    }
    int layer = 0;
    if (!detail::shadowsUsable(g, i, layer)) {
        return Problem::ShadowRange;
    }
    return Problem::None;
}

void checkMaterialNames(const std::vector<std::string>& names, const std::string& name) {
    if (names.size() > limits::kMaxMaterials) {
        throw Error(name + ": names " + std::to_string(names.size()) + " materials, more than the limit of " +
                    std::to_string(limits::kMaxMaterials) + " (docs/LIMITS.md)");
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (names[i].size() > limits::kMaxNameLength) {
            throw Error(name + ": material name " + std::to_string(i) + " is " + std::to_string(names[i].size()) +
                        " bytes long, more than the limit of " + std::to_string(limits::kMaxNameLength));
        }
    }
}

void validate(const GBuffer& g, const std::string& name) {
    checkMaterialNames(g.materials, name);
    const std::size_t n = g.pixelCount();
    if (g.projection && *g.projection == Projection::Perspective && !g.hasPosition()) {
        throw Error(name + ": projection is perspective but there is no position (P)");
    }
    const bool perspective = g.isPerspective();
    constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
    const std::size_t first = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, n, 16384), kNone,
        [&](const tbb::blocked_range<std::size_t>& r, std::size_t found) {
            if (found < r.begin()) {
                return found;
            }
            for (std::size_t i = r.begin(); i < r.end(); ++i) {
                if (checkPixel(g, i, perspective) != Problem::None) {
                    return std::min(found, i);
                }
            }
            return found;
        },
        [](std::size_t a, std::size_t b) { return std::min(a, b); });
    if (first == kNone) {
        return;
    }
    const std::size_t w = static_cast<std::size_t>(g.width);
    const std::string where = name + ": pixel (" + std::to_string(first % w) + ", " + std::to_string(first / w) + "): ";
    const auto vec = [&](const std::vector<float>& x, const std::vector<float>& y, const std::vector<float>& z) {
        return "(" + num(x[first]) + ", " + num(y[first]) + ", " + num(z[first]) + ")";
    };
    switch (checkPixel(g, first, perspective)) {
        case Problem::CoverageRange: throw Error(where + "coverage A = " + num(g.a[first]) + " is outside [0, 1]");
        case Problem::NonFiniteN:
            throw Error(where + "normal N = " + vec(g.nx, g.ny, g.nz) + " is not finite in a covered pixel");
        case Problem::NonFiniteP:
            throw Error(where + "position P = " + vec(g.px, g.py, g.pz) + " is not finite in a covered pixel");
        case Problem::NonFiniteT:
            throw Error(where + "tangent T = " + vec(g.tx, g.ty, g.tz) + " is not finite in a covered pixel");
        case Problem::NonFiniteK:
            throw Error(where + "curvature K = " + num(g.k[first]) + " is not finite in a covered pixel");
        case Problem::NonFiniteC:
            throw Error(where + "albedo C = " + vec(g.cr, g.cg, g.cb) + " is not finite in a covered pixel");
        case Problem::BadM:
            throw Error(where + "material index M = " + num(g.m[first]) +
                        " is not an integer (|M| <= 2^24) in a covered pixel");
        case Problem::ShadowRange: {
            int layer = 0;
            detail::shadowsUsable(g, first, layer);
            throw Error(where + "shadow " + detail::shadowChannelName(layer) + " = " + num(g.shadows.at(layer)[first]) +
                        " is outside [0, 1] in a covered pixel");
        }
        case Problem::ZeroP:
            throw Error(where + "position P = " + vec(g.px, g.py, g.pz) +
                        " is at the camera (|P| < 1e-12) in a perspective G-buffer");
        case Problem::None: break;
    }
}

// ---- PFM folder -----------------------------------------------------------------------

// materials.json: a JSON array of strings (none when the file is absent).
std::vector<std::string> readMaterialNames(const fs::path& file) {
    std::error_code ec;
    if (!fs::exists(file, ec)) {
        return {};
    }
    const std::string name = file.string();
    const std::string text = readFileLimited(file, limits::kMaxStyleFileBytes);
    nlohmann::json value;
    try {
        value = nlohmann::json::parse(text);
    } catch (const std::exception& e) {
        throw Error(name + ": not JSON: " + detail::firstLine(e.what()));
    }
    if (!value.is_array()) {
        throw Error(name + ": expected a JSON array of material names (strings)");
    }
    if (value.size() > limits::kMaxMaterials) {
        throw Error(name + ": names " + std::to_string(value.size()) + " materials, more than the limit of " +
                    std::to_string(limits::kMaxMaterials) + " (docs/LIMITS.md)");
    }
    std::vector<std::string> names;
    names.reserve(value.size());
    for (std::size_t i = 0; i < value.size(); ++i) {
        if (!value[i].is_string()) {
            throw Error(name + ": element " + std::to_string(i) + " is not a string (material names are strings)");
        }
        names.push_back(value[i].get<std::string>());
    }
    return names;
}

std::string materialNamesJson(const std::vector<std::string>& names) {
    nlohmann::json value = nlohmann::json::array();
    for (const std::string& n : names) {
        value.push_back(n);
    }
    return value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

GBuffer readPfmFolder(const fs::path& folder) {
    const std::string name = folder.string();
    std::array<std::optional<PlanarImageF>, kPfmFiles.size()> images;
    std::array<std::exception_ptr, kPfmFiles.size()> errors;
    {
        tbb::task_group tasks;
        for (std::size_t f = 0; f < kPfmFiles.size(); ++f) {
            const fs::path file = folder / kPfmFiles[f].name;
            std::error_code ec;
            if (!fs::exists(file, ec)) {
                if (kPfmFiles[f].required) {
                    throw Error(name + ": no " + kPfmFiles[f].name +
                                " (a PFM G-buffer folder needs normal.pfm; position, tangent, curvature, "
                                "coverage, albedo and material.pfm and materials.json are optional)");
                }
                continue;
            }
            tasks.run([&images, &errors, f, file] {
                try {
                    images[f] = readPfmPlanar(file);
                } catch (...) {
                    errors[f] = std::current_exception();
                }
            });
        }
        tasks.wait();
    }
    for (const auto& e : errors) {  // the first failing file, in a fixed order
        if (e) {
            std::rethrow_exception(e);
        }
    }
    GBuffer g;
    const PlanarImageF& normal = *images[0];
    g.width = normal.width;
    g.height = normal.height;
    for (std::size_t f = 0; f < kPfmFiles.size(); ++f) {
        if (!images[f]) {
            continue;
        }
        PlanarImageF& img = *images[f];
        const std::string file = (folder / kPfmFiles[f].name).string();
        const int channels = static_cast<int>(img.planes.size());
        if (channels != kPfmFiles[f].channels) {
            throw Error(file + ": has " + std::to_string(channels) +
                        (channels == 3 ? " channels (PF)" : " channel (Pf)") + ", expected " +
                        std::to_string(kPfmFiles[f].channels) + (kPfmFiles[f].channels == 3 ? " (PF)" : " (Pf)"));
        }
        if (img.width != g.width || img.height != g.height) {
            throw Error(name + ": " + kPfmFiles[f].name + " is " + sizeText(img.width, img.height) +
                        " but normal.pfm is " + sizeText(g.width, g.height) + " (all files need one size)");
        }
        for (int c = 0; c < channels; ++c) {
            g.*(kPlanes[static_cast<std::size_t>(kPfmFiles[f].firstPlane) + static_cast<std::size_t>(c)].member) =
                std::move(img.planes[static_cast<std::size_t>(c)]);
        }
    }
    g.materials = readMaterialNames(folder / kMaterialsFile);
    detail::readShadowFiles(folder, g);
    validate(g, name);
    return g;
}

// ---- OpenEXR --------------------------------------------------------------------------

Mat4d toMat4d(const auto& m) {
    Mat4d out{};
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) {
            out[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = static_cast<double>(m[r][c]);
        }
    }
    return out;
}

Imath::M44f toM44f(const Mat4d& m) {
    Imath::M44f out;
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) {
            out[r][c] = static_cast<float>(m[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)]);
        }
    }
    return out;
}

std::string wrongType(const std::string& name, const char* attr, const Imf::Header& h, const char* expected) {
    return name + ": attribute " + attr + " has type " + h[attr].typeName() + ", expected " + expected;
}

std::optional<Mat4d> readMatrixAttribute(const Imf::Header& h, const char* attr, const std::string& name) {
    if (const auto* f = h.findTypedAttribute<Imf::M44fAttribute>(attr)) {
        return toMat4d(f->value());
    }
    if (const auto* d = h.findTypedAttribute<Imf::M44dAttribute>(attr)) {
        return toMat4d(d->value());
    }
    if (h.find(attr) != h.end()) {
        throw Error(wrongType(name, attr, h, "m44f"));
    }
    return std::nullopt;
}

void readAttributes(const Imf::Header& h, GBuffer& g, const std::string& name) {
    g.worldToCamera = readMatrixAttribute(h, "worldToCamera", name);
    g.objectToWorld = readMatrixAttribute(h, kAttrObjectToWorld, name);
    if (const auto* s = h.findTypedAttribute<Imf::StringAttribute>(kAttrProjection)) {
        if (s->value() == "perspective") {
            g.projection = Projection::Perspective;
        } else if (s->value() == "orthographic") {
            g.projection = Projection::Orthographic;
        } else {
            throw Error(name + ": attribute " + kAttrProjection + " is \"" + s->value().substr(0, 64) +
                        "\", expected \"perspective\" or \"orthographic\"");
        }
    } else if (h.find(kAttrProjection) != h.end()) {
        throw Error(wrongType(name, kAttrProjection, h, "string"));
    }
    if (const auto* f = h.findTypedAttribute<Imf::V2fAttribute>(kAttrDepthRange)) {
        g.depthRange = std::array<double, 2>{f->value().x, f->value().y};
    } else if (const auto* d = h.findTypedAttribute<Imf::V2dAttribute>(kAttrDepthRange)) {
        g.depthRange = std::array<double, 2>{d->value().x, d->value().y};
    } else if (h.find(kAttrDepthRange) != h.end()) {
        throw Error(wrongType(name, kAttrDepthRange, h, "v2f"));
    }
    if (const auto* m = h.findTypedAttribute<Imf::StringVectorAttribute>(kAttrMaterials)) {
        g.materials = m->value();
    } else if (h.find(kAttrMaterials) != h.end()) {
        throw Error(wrongType(name, kAttrMaterials, h, "stringvector"));
    }
}

GBuffer readExrGBuffer(const fs::path& path, const GBufferReadOptions& options) {
    const std::string name = path.string();
    const int threads = exrThreadCount();
    try {
        // OpenEXR trusts the sizes and counts in a header; check them first (docs/LIMITS.md).
        detail::checkExrHeader(path, name);
        Imf::MultiPartInputFile file(path.c_str(), threads);
        if (file.parts() != 1) {
            throw Error(name + ": OpenEXR file has " + std::to_string(file.parts()) +
                        " parts, a G-buffer has exactly one");
        }
        const Imf::Header& h = file.header(0);
        if (h.hasType() && Imf::isDeepData(h.type())) {
            throw Error(name + ": deep OpenEXR data is not supported, a G-buffer is flat");
        }
        const Imath::Box2i dw = h.dataWindow();
        const std::int64_t w = std::int64_t{dw.max.x} - dw.min.x + 1;
        const std::int64_t hh = std::int64_t{dw.max.y} - dw.min.y + 1;
        checkSize(w, hh, name);
        std::error_code sizeError;
        const std::uintmax_t fileSize = fs::file_size(path, sizeError);
        if (!sizeError) {
            checkPlausibleSize(h, w, hh, fileSize, name);
        }

        const Imf::ChannelList& channels = h.channels();
        if (detail::isLayeredExr(channels, options)) {  // Blender's passes (docs/blender.md)
            GBuffer g;
            g.width = static_cast<int>(w);
            g.height = static_cast<int>(hh);
            readAttributes(h, g, name);
            detail::readLayeredExr(file, h, options, name, g);
            validate(g, name);
            return g;
        }
        if (!options.empty()) {
            throw Error(name +
                        ": has primshade's own channels (N.X ...): --channel and --world-to-camera apply to "
                        "layered files such as Blender's passes");
        }
        std::array<bool, kPlanes.size()> present{};
        for (std::size_t p = 0; p < kPlanes.size(); ++p) {
            const Imf::Channel* c = channels.findChannel(kPlanes[p].exrName);
            if (c == nullptr) {
                continue;
            }
            if (c->type != Imf::HALF && c->type != Imf::FLOAT) {
                throw Error(name + ": channel " + kPlanes[p].exrName + " is UINT, expected HALF or FLOAT");
            }
            if (c->xSampling != 1 || c->ySampling != 1) {
                throw Error(name + ": channel " + kPlanes[p].exrName + " is subsampled (" +
                            std::to_string(c->xSampling) + "x" + std::to_string(c->ySampling) +
                            "), G-buffer channels need one sample a pixel");
            }
            present[p] = true;
        }
        if (!present[0] || !present[1] || !present[2]) {
            std::string missing;
            for (std::size_t p = 0; p < 3; ++p) {
                if (!present[p]) {
                    missing += missing.empty() ? "" : " ";
                    missing += kPlanes[p].exrName;
                }
            }
            throw Error(name + ": no normal: channel" + (missing.size() > 3 ? "s " : " ") + missing +
                        " missing (N.X N.Y N.Z are required)");
        }
        for (std::size_t t = 0; t < kTriples.size(); ++t) {
            const std::size_t p0 = kTriples[t];
            const int count = int{present[p0]} + int{present[p0 + 1]} + int{present[p0 + 2]};
            if (count != 0 && count != 3) {
                std::string have;
                for (std::size_t p = p0; p < p0 + 3; ++p) {
                    if (present[p]) {
                        have += have.empty() ? "" : " ";
                        have += kPlanes[p].exrName;
                    }
                }
                throw Error(name + ": partial " + kTripleNames[t] + ": has " + have + ", needs " + kPlanes[p0].exrName +
                            " " + kPlanes[p0 + 1].exrName + " " + kPlanes[p0 + 2].exrName + " or none");
            }
        }

        GBuffer g;
        g.width = static_cast<int>(w);
        g.height = static_cast<int>(hh);
        readAttributes(h, g, name);
        Imf::FrameBuffer fb;
        const std::size_t count = g.pixelCount();
        for (std::size_t p = 0; p < kPlanes.size(); ++p) {
            if (!present[p]) {
                continue;
            }
            std::vector<float>& plane = g.*(kPlanes[p].member);
            plane.resize(count);
            // Slice::Make offsets the base pointer by the data window origin safely.
            fb.insert(kPlanes[p].exrName, Imf::Slice::Make(Imf::FLOAT, plane.data(), dw));
        }
        for (auto c = channels.begin(); c != channels.end(); ++c) {  // SPEC §3b S<i>
            const std::optional<int> layer = detail::shadowChannelLayer(c.name());
            if (!layer) {
                continue;
            }
            if (c.channel().type != Imf::HALF && c.channel().type != Imf::FLOAT) {
                throw Error(name + ": channel " + c.name() + " is UINT, expected HALF or FLOAT");
            }
            if (c.channel().xSampling != 1 || c.channel().ySampling != 1) {
                throw Error(name + ": channel " + c.name() +
                            " is subsampled, G-buffer channels need one sample a pixel");
            }
            std::vector<float>& plane = g.shadows[*layer];
            plane.resize(count);
            fb.insert(c.name(), Imf::Slice::Make(Imf::FLOAT, plane.data(), dw));
        }
        Imf::InputPart part(file, 0);
        part.setFrameBuffer(fb);
        part.readPixels(dw.min.y, dw.max.y);
        validate(g, name);
        return g;
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        throw Error(name + ": cannot read OpenEXR: " + detail::firstLine(e.what()));
    }
}

void checkWritable(const GBuffer& g, const std::string& name) {
    if (g.width <= 0 || g.height <= 0) {
        throw Error(name + ": cannot write an empty " + sizeText(g.width, g.height) + " G-buffer");
    }
    const std::size_t n = g.pixelCount();
    for (const PlaneRef& p : kPlanes) {
        const std::vector<float>& plane = g.*(p.member);
        const bool required = p.member == &GBuffer::nx || p.member == &GBuffer::ny || p.member == &GBuffer::nz;
        if ((required || !plane.empty()) && plane.size() != n) {
            throw Error(name + ": G-buffer plane " + p.exrName + " holds " + std::to_string(plane.size()) +
                        " values, expected " + std::to_string(n) + " (" + sizeText(g.width, g.height) + ")");
        }
    }
    for (const auto& [a, b, c] :
         {std::array{&GBuffer::px, &GBuffer::py, &GBuffer::pz}, std::array{&GBuffer::tx, &GBuffer::ty, &GBuffer::tz},
          std::array{&GBuffer::cr, &GBuffer::cg, &GBuffer::cb}}) {
        if ((g.*a).empty() != (g.*b).empty() || (g.*a).empty() != (g.*c).empty()) {
            throw Error(name + ": G-buffer has a partial position, tangent or albedo (all three planes or none)");
        }
    }
    detail::checkShadowPlanes(g, name);
}

}  // namespace

void validateGBuffer(const GBuffer& gbuffer, const std::string& name) {
    checkSize(gbuffer.width, gbuffer.height, name);
    checkWritable(gbuffer, name);
    validate(gbuffer, name);
}

GBuffer readGBuffer(const fs::path& path) { return readGBuffer(path, GBufferReadOptions{}); }

GBuffer readGBuffer(const fs::path& path, const GBufferReadOptions& options) {
    const std::string name = path.string();
    std::error_code ec;
    const auto status = fs::status(path, ec);
    if (ec || !fs::exists(status)) {
        throw Error(name + ": no such file or folder");
    }
    if (fs::is_directory(status)) {
        if (!options.empty()) {
            throw Error(name + ": --channel and --world-to-camera apply to layered OpenEXR files, not PFM folders");
        }
        return readPfmFolder(path);
    }
    const std::string ext = toLower(path.extension().string());
    if (ext == ".exr") {
        return readExrGBuffer(path, options);
    }
    throw Error(name + ": not a G-buffer (expected an .exr file or a folder of PFM files)");
}

void writeGBufferExr(const fs::path& path, const GBuffer& gbuffer) {
    writeGBufferExr(path, gbuffer, ExrWriteOptions{});
}

namespace {

// The EXR header of a width x height G-buffer with g's planes (FLOAT) and attributes.
Imf::Header gbufferHeader(const GBuffer& g, int width, int height, const ExrWriteOptions& options) {
    Imf::Header header(width, height);
    header.compression() = detail::toImf(options.compression);
    for (const PlaneRef& p : kPlanes) {
        if (!(g.*(p.member)).empty()) {
            header.channels().insert(p.exrName, Imf::Channel(Imf::FLOAT));
        }
    }
    for (const auto& shadow : g.shadows) {
        header.channels().insert(detail::shadowChannelName(shadow.first), Imf::Channel(Imf::FLOAT));
    }
    if (g.worldToCamera) {
        Imf::addWorldToCamera(header, toM44f(*g.worldToCamera));
    }
    if (g.objectToWorld) {
        header.insert(kAttrObjectToWorld, Imf::M44fAttribute(toM44f(*g.objectToWorld)));
    }
    if (g.projection) {
        header.insert(kAttrProjection,
                      Imf::StringAttribute(*g.projection == Projection::Perspective ? "perspective" : "orthographic"));
    }
    if (g.depthRange) {
        header.insert(kAttrDepthRange, Imf::V2fAttribute(Imath::V2f(static_cast<float>((*g.depthRange)[0]),
                                                                    static_cast<float>((*g.depthRange)[1]))));
    }
    if (!g.materials.empty()) {
        header.insert(kAttrMaterials, Imf::StringVectorAttribute(g.materials));
    }
    return header;
}

// Slices of g's present planes, rows [first, first + count) of g as file rows from y.
Imf::FrameBuffer gbufferSlices(const GBuffer& g, int first, int count, int y) {
    Imf::FrameBuffer fb;
    const std::size_t yStride = sizeof(float) * static_cast<std::size_t>(g.width);
    for (const PlaneRef& p : kPlanes) {
        const std::vector<float>& plane = g.*(p.member);
        if (plane.empty()) {
            continue;
        }
        // OpenEXR's Slice takes a non-const pointer but only reads it when writing.
        const float* at = plane.data() + static_cast<std::size_t>(first) * static_cast<std::size_t>(g.width);
        fb.insert(p.exrName,
                  Imf::Slice::Make(Imf::FLOAT, at, Imath::V2i(0, y), g.width, count, sizeof(float), yStride));
    }
    for (const auto& [layer, plane] : g.shadows) {
        const float* at = plane.data() + static_cast<std::size_t>(first) * static_cast<std::size_t>(g.width);
        fb.insert(detail::shadowChannelName(layer),
                  Imf::Slice::Make(Imf::FLOAT, at, Imath::V2i(0, y), g.width, count, sizeof(float), yStride));
    }
    return fb;
}

class GBufferExrRowWriter final : public GBufferRowWriter {
public:
    GBufferExrRowWriter(const fs::path& path, int width, int height, const GBuffer& layout,
                        const ExrWriteOptions& options)
        : name_(path.string()), width_(width), height_(height) {
        for (std::size_t p = 0; p < kPlanes.size(); ++p) {
            present_[p] = !(layout.*(kPlanes[p].member)).empty();
        }
        for (const auto& shadow : layout.shadows) {
            shadowLayers_.push_back(shadow.first);
        }
        if (width <= 0 || height <= 0 || !present_[0] || !present_[1] || !present_[2]) {
            throw Error(name_ + ": cannot write an empty G-buffer or one without normals");
        }
        file_.emplace(path, gbufferHeader(layout, width, height, options), exrThreadCount());
    }

    void write(const GBuffer& band, int first, int count) override {
        bool fits = band.width == width_ && first >= 0 && first + count <= band.height && file_->fits(count);
        for (std::size_t p = 0; p < kPlanes.size() && fits; ++p) {
            const std::vector<float>& plane = band.*(kPlanes[p].member);
            fits = present_[p] ? plane.size() == band.pixelCount() : plane.empty();
        }
        fits = fits && band.shadows.size() == shadowLayers_.size();
        for (const int layer : shadowLayers_) {
            const std::vector<float>* plane = band.shadow(layer);
            fits = fits && plane != nullptr && plane->size() == band.pixelCount();
        }
        if (!fits) {
            throw Error(name_ + ": rows that do not fit the " + sizeText(width_, height_) + " G-buffer");
        }
        if (count == 0) {
            return;
        }
        file_->write(gbufferSlices(band, first, count, file_->next()), count);
    }

    void finish() override { file_->finish(); }

private:
    std::string name_;
    int width_, height_;
    std::array<bool, kPlanes.size()> present_{};
    std::vector<int> shadowLayers_;
    std::optional<detail::ExrScanlines> file_;
};

}  // namespace

void writeGBufferExr(const fs::path& path, const GBuffer& g, const ExrWriteOptions& options) {
    const std::string name = path.string();
    checkWritable(g, name);
    const int threads = exrThreadCount();
    try {
        Imf::OutputFile out(path.c_str(), gbufferHeader(g, g.width, g.height, options), threads);
        out.setFrameBuffer(gbufferSlices(g, 0, g.height, 0));
        out.writePixels(g.height);
    } catch (const std::exception& e) {
        std::error_code ec;
        fs::remove(path, ec);
        throw Error(name + ": cannot write OpenEXR: " + detail::firstLine(e.what()));
    }
}

std::unique_ptr<GBufferRowWriter> openGBufferExrRows(const fs::path& path, int width, int height, const GBuffer& layout,
                                                     const ExrWriteOptions& options) {
    return std::make_unique<GBufferExrRowWriter>(path, width, height, layout, options);
}

void writeGBufferPfm(const fs::path& folder, const GBuffer& g) {
    const std::string name = folder.string();
    checkWritable(g, name);
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec || !fs::is_directory(folder)) {
        throw Error(name + ": cannot create folder" + (ec ? ": " + ec.message() : std::string()));
    }
    OutputSet outputs;
    std::array<fs::path, kPfmFiles.size()> temporaries;
    for (std::size_t f = 0; f < kPfmFiles.size(); ++f) {
        if (!(g.*(kPlanes[static_cast<std::size_t>(kPfmFiles[f].firstPlane)].member)).empty()) {
            temporaries[f] = outputs.add(folder / kPfmFiles[f].name);
        }
    }
    if (!g.materials.empty()) {
        const fs::path names = outputs.add(folder / kMaterialsFile);
        writeFileAtomic(names, materialNamesJson(g.materials));
    }
    for (const auto& [layer, plane] : g.shadows) {  // SPEC §3b shadow<i>.pfm
        ImageF img(g.width, g.height, 1);
        img.data = plane;
        writePfm(outputs.add(folder / detail::shadowFileName(layer)), img);
    }
    std::array<std::exception_ptr, kPfmFiles.size()> errors;
    tbb::parallel_for(std::size_t{0}, kPfmFiles.size(), [&](std::size_t f) {
        if (temporaries[f].empty()) {
            return;
        }
        try {
            const int channels = kPfmFiles[f].channels;
            ImageF img(g.width, g.height, channels);
            const std::size_t n = g.pixelCount();
            for (int c = 0; c < channels; ++c) {
                const std::vector<float>& plane =
                    g.*
                    (kPlanes[static_cast<std::size_t>(kPfmFiles[f].firstPlane) + static_cast<std::size_t>(c)].member);
                float* dst = img.data.data() + c;
                for (std::size_t i = 0; i < n; ++i) {
                    dst[i * static_cast<std::size_t>(channels)] = plane[i];
                }
            }
            writePfm(temporaries[f], img);
        } catch (...) {
            errors[f] = std::current_exception();
        }
    });
    for (const auto& e : errors) {
        if (e) {
            std::rethrow_exception(e);
        }
    }
    outputs.commit();
    for (std::size_t f = 0; f < kPfmFiles.size(); ++f) {
        if (temporaries[f].empty()) {
            fs::remove(folder / kPfmFiles[f].name, ec);  // a stale plane from an older G-buffer
        }
    }
    if (g.materials.empty()) {
        fs::remove(folder / kMaterialsFile, ec);
    }
    detail::removeStaleShadowFiles(folder, g);
}

}  // namespace primshade::image
