// G-buffer files (SPEC §7): the value checks of a G-buffer, and the writers of OpenEXR and
// PFM-folder G-buffers (the readers: gbuffer_read.cpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfMatrixAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <ImfStringVectorAttribute.h>
#include <ImfVecAttribute.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <nlohmann/json.hpp>

#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/core/limits.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/image/row_writer.hpp"
#include "src/image/detail.hpp"
#include "src/image/gbuffer_detail.hpp"
#include "src/image/gbuffer_shadows.hpp"

namespace primshade::image {

namespace fs = std::filesystem;

namespace detail {

namespace {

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

}  // namespace

void validateHeader(const GBuffer& g, const std::string& name, bool hasPosition) {
    checkMaterialNames(g.materials, name);
    if (g.projection && *g.projection == Projection::Perspective && !hasPosition) {
        throw Error(name + ": projection is perspective but there is no position (P)");
    }
}

void validateRows(const GBuffer& g, const std::string& name, int firstRow, int count, int yOffset) {
    const std::size_t w = static_cast<std::size_t>(g.width);
    const std::size_t begin = static_cast<std::size_t>(firstRow) * w;
    const std::size_t end = begin + static_cast<std::size_t>(count) * w;
    const bool perspective = g.isPerspective();
    constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
    const std::size_t first = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(begin, end, 16384), kNone,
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
    const std::string where = name + ": pixel (" + std::to_string(first % w) + ", " +
                              std::to_string(static_cast<std::int64_t>(first / w) + yOffset) + "): ";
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

}  // namespace detail

using detail::kAttrDepthRange;
using detail::kAttrMaterials;
using detail::kAttrObjectToWorld;
using detail::kAttrProjection;
using detail::kMaterialsFile;
using detail::kPfmFiles;
using detail::kPlanes;
using detail::PlaneRef;
using detail::sizeText;

namespace {

std::string materialNamesJson(const std::vector<std::string>& names) {
    nlohmann::json value = nlohmann::json::array();
    for (const std::string& n : names) {
        value.push_back(n);
    }
    return value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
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
    detail::checkSize(gbuffer.width, gbuffer.height, name);
    checkWritable(gbuffer, name);
    detail::validate(gbuffer, name);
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
