// G-buffer files (SPEC §7) read: a one-part OpenEXR file or a folder of PFM files, into the
// planar GBuffer (row 0 top, view space), checked. Every header is read and checked first
// (GBufferRows), the pixels after, whole (readGBuffer) or band by band (openGBufferRows).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <exception>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputPart.h>
#include <ImfMatrixAttribute.h>
#include <ImfMultiPartInputFile.h>
#include <ImfPartType.h>
#include <ImfStringAttribute.h>
#include <ImfStringVectorAttribute.h>
#include <ImfVecAttribute.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>
#include <nlohmann/json.hpp>

#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/core/limits.hpp"
#include "primshade/core/text.hpp"
#include "primshade/image/gbuffer.hpp"
#include "src/image/detail.hpp"
#include "src/image/exr_header_check.hpp"
#include "src/image/gbuffer_detail.hpp"
#include "src/image/gbuffer_shadows.hpp"
#include "src/image/layered_gbuffer.hpp"
#include "src/image/pfm_rows.hpp"

namespace primshade::image {

namespace fs = std::filesystem;

using detail::checkSize;
using detail::kAttrDepthRange;
using detail::kAttrMaterials;
using detail::kAttrObjectToWorld;
using detail::kAttrProjection;
using detail::kMaterialsFile;
using detail::kPfmFiles;
using detail::kPlanes;
using detail::kTripleNames;
using detail::kTriples;
using detail::sizeText;

namespace {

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

void checkRows(int top, int count, int at, const GBuffer& g, int height, const std::string& name) {
    if (top < 0 || count < 0 || top + count > height || at < 0 || at + count > g.height) {
        throw Error(name + ": rows " + std::to_string(top) + " to " + std::to_string(top + count) +
                    " do not fit the G-buffer's " + std::to_string(height) + " or the " + std::to_string(g.height) +
                    " rows read into");
    }
}

// The first value of row `at` of a plane.
float* rowOf(std::vector<float>& plane, int at, int width) {
    return plane.data() + static_cast<std::size_t>(at) * static_cast<std::size_t>(width);
}

// ---- PFM folder -----------------------------------------------------------------------

// Every file of the folder opened and its header checked (sizes, channels, one size for
// all) when it is constructed, in the order readGBuffer has always reported them; the
// pixels of any rows later.
class PfmFolderRows final : public GBufferRows {
public:
    explicit PfmFolderRows(const fs::path& folder) : name_(folder.string()) {
        for (std::size_t f = 0; f < kPfmFiles.size(); ++f) {
            const fs::path file = folder / kPfmFiles[f].name;
            std::error_code ec;
            if (!fs::exists(file, ec)) {
                if (kPfmFiles[f].required) {
                    throw Error(name_ + ": no " + kPfmFiles[f].name +
                                " (a PFM G-buffer folder needs normal.pfm; position, tangent, curvature, "
                                "coverage, albedo and material.pfm and materials.json are optional)");
                }
                continue;
            }
            files_[f] = std::make_unique<detail::PfmFileRows>(file);
        }
        header_.width = files_[0]->width();
        header_.height = files_[0]->height();
        for (std::size_t f = 0; f < kPfmFiles.size(); ++f) {
            if (!files_[f]) {
                continue;
            }
            const detail::PfmFileRows& img = *files_[f];
            const std::string file = (folder / kPfmFiles[f].name).string();
            const int channels = img.channels();
            if (channels != kPfmFiles[f].channels) {
                throw Error(file + ": has " + std::to_string(channels) +
                            (channels == 3 ? " channels (PF)" : " channel (Pf)") + ", expected " +
                            std::to_string(kPfmFiles[f].channels) + (kPfmFiles[f].channels == 3 ? " (PF)" : " (Pf)"));
            }
            if (img.width() != header_.width || img.height() != header_.height) {
                throw Error(name_ + ": " + kPfmFiles[f].name + " is " + sizeText(img.width(), img.height()) +
                            " but normal.pfm is " + sizeText(header_.width, header_.height) +
                            " (all files need one size)");
            }
            for (int c = 0; c < channels; ++c) {
                present_[static_cast<std::size_t>(kPfmFiles[f].firstPlane) + static_cast<std::size_t>(c)] = true;
            }
        }
        header_.materials = readMaterialNames(folder / kMaterialsFile);
        shadows_ = detail::openShadowFiles(folder, header_.width, header_.height);
        for (const auto& s : shadows_) {
            shadowLayers_.push_back(s.first);
        }
        detail::validateHeader(header_, name_, present_[3]);
    }

    void read(int top, int count, GBuffer& g, int at) override {
        checkRows(top, count, at, g, header_.height, name_);
        grow(g, at + count);
        std::array<std::exception_ptr, kPfmFiles.size()> errors;
        std::vector<std::exception_ptr> shadowErrors(shadows_.size());
        {
            tbb::task_group tasks;
            const auto planes = g.planes();
            for (std::size_t f = 0; f < kPfmFiles.size(); ++f) {
                if (!files_[f]) {
                    continue;
                }
                std::array<float*, 3> dst{};
                for (int c = 0; c < kPfmFiles[f].channels; ++c) {
                    dst[static_cast<std::size_t>(c)] =
                        rowOf(*planes[static_cast<std::size_t>(kPfmFiles[f].firstPlane) + static_cast<std::size_t>(c)],
                              at, g.width);
                }
                tasks.run([this, &errors, f, dst, top, count] {
                    try {
                        files_[f]->readPlanar(top, count, dst);
                    } catch (...) {
                        errors[f] = std::current_exception();
                    }
                });
            }
            for (std::size_t s = 0; s < shadows_.size(); ++s) {
                float* dst = rowOf(g.shadows.at(shadows_[s].first), at, g.width);
                tasks.run([this, &shadowErrors, s, dst, top, count] {
                    try {
                        shadows_[s].second->readPlanar(top, count, {dst, nullptr, nullptr});
                    } catch (...) {
                        shadowErrors[s] = std::current_exception();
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
        for (const auto& e : shadowErrors) {
            if (e) {
                std::rethrow_exception(e);
            }
        }
        detail::validateRows(g, name_, at, count, top - at);
    }

private:
    std::string name_;
    std::array<std::unique_ptr<detail::PfmFileRows>, kPfmFiles.size()> files_;
    std::vector<std::pair<int, std::unique_ptr<detail::PfmFileRows>>> shadows_;
};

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

// Runs f, with OpenEXR's exceptions (and the standard library's) as one line naming the file.
template <class F>
auto exrErrors(const std::string& name, F f) {
    try {
        return f();
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        throw Error(name + ": cannot read OpenEXR: " + detail::firstLine(e.what()));
    }
}

// A one-part OpenEXR G-buffer: its header read and checked when it is constructed (the
// checks in the order readGBuffer has always made them), the pixels of any rows later
// (primshade's own channels; a layered file, Blender's passes, is read whole by readLayered).
class ExrRows final : public GBufferRows {
public:
    ExrRows(const fs::path& path, const GBufferReadOptions& options) : name_(path.string()), options_(options) {
        exrErrors(name_, [&] { open(path); });
    }

    bool layered() const { return layered_; }
    bool tiled() const { return tiled_; }

    // The whole layered file (layered()).
    GBuffer readLayered() {
        return exrErrors(name_, [&] {
            GBuffer g = header_;
            detail::readLayeredExr(*file_, file_->header(0), options_, name_, g);
            detail::validate(g, name_);
            return g;
        });
    }

    void read(int top, int count, GBuffer& g, int at) override {
        checkRows(top, count, at, g, header_.height, name_);
        if (layered_) {
            throw Error(name_ + ": a layered OpenEXR G-buffer is read whole");
        }
        grow(g, at + count);
        exrErrors(name_, [&] {
            if (count == 0) {
                return;
            }
            Imf::FrameBuffer fb;
            const Imath::V2i origin(dw_.min.x, dw_.min.y + top);
            const std::size_t yStride = sizeof(float) * static_cast<std::size_t>(g.width);
            const auto planes = g.planes();
            const auto slice = [&](std::vector<float>& plane) {
                // Slice::Make offsets the base pointer by the rows' origin safely.
                return Imf::Slice::Make(Imf::FLOAT, rowOf(plane, at, g.width), origin, g.width, count, sizeof(float),
                                        yStride);
            };
            for (std::size_t p = 0; p < kPlanes.size(); ++p) {
                if (present_[p]) {
                    fb.insert(kPlanes[p].exrName, slice(*planes[p]));
                }
            }
            for (const auto& [channel, layer] : shadowChannels_) {
                fb.insert(channel, slice(g.shadows.at(layer)));
            }
            part_->setFrameBuffer(fb);
            part_->readPixels(origin.y, origin.y + count - 1);
        });
        detail::validateRows(g, name_, at, count, top - at);
    }

private:
    void open(const fs::path& path) {
        // OpenEXR trusts the sizes and counts in a header; check them first (docs/LIMITS.md).
        detail::checkExrHeader(path, name_);
        file_ = std::make_unique<Imf::MultiPartInputFile>(path.c_str(), exrThreadCount());
        if (file_->parts() != 1) {
            throw Error(name_ + ": OpenEXR file has " + std::to_string(file_->parts()) +
                        " parts, a G-buffer has exactly one");
        }
        const Imf::Header& h = file_->header(0);
        if (h.hasType() && Imf::isDeepData(h.type())) {
            throw Error(name_ + ": deep OpenEXR data is not supported, a G-buffer is flat");
        }
        dw_ = h.dataWindow();
        const std::int64_t w = std::int64_t{dw_.max.x} - dw_.min.x + 1;
        const std::int64_t hh = std::int64_t{dw_.max.y} - dw_.min.y + 1;
        checkSize(w, hh, name_);
        std::error_code sizeError;
        const std::uintmax_t fileSize = fs::file_size(path, sizeError);
        if (!sizeError) {
            checkPlausibleSize(h, w, hh, fileSize, name_);
        }
        header_.width = static_cast<int>(w);
        header_.height = static_cast<int>(hh);
        tiled_ = h.hasTileDescription();

        const Imf::ChannelList& channels = h.channels();
        if (detail::isLayeredExr(channels, options_)) {  // Blender's passes (docs/blender.md)
            layered_ = true;
            readAttributes(h, header_, name_);
            return;
        }
        if (!options_.empty()) {
            throw Error(name_ +
                        ": has primshade's own channels (N.X ...): --channel and --world-to-camera apply to "
                        "layered files such as Blender's passes");
        }
        for (std::size_t p = 0; p < kPlanes.size(); ++p) {
            const Imf::Channel* c = channels.findChannel(kPlanes[p].exrName);
            if (c == nullptr) {
                continue;
            }
            if (c->type != Imf::HALF && c->type != Imf::FLOAT) {
                throw Error(name_ + ": channel " + kPlanes[p].exrName + " is UINT, expected HALF or FLOAT");
            }
            if (c->xSampling != 1 || c->ySampling != 1) {
                throw Error(name_ + ": channel " + kPlanes[p].exrName + " is subsampled (" +
                            std::to_string(c->xSampling) + "x" + std::to_string(c->ySampling) +
                            "), G-buffer channels need one sample a pixel");
            }
            present_[p] = true;
        }
        if (!present_[0] || !present_[1] || !present_[2]) {
            std::string missing;
            for (std::size_t p = 0; p < 3; ++p) {
                if (!present_[p]) {
                    missing += missing.empty() ? "" : " ";
                    missing += kPlanes[p].exrName;
                }
            }
            throw Error(name_ + ": no normal: channel" + (missing.size() > 3 ? "s " : " ") + missing +
                        " missing (N.X N.Y N.Z are required)");
        }
        for (std::size_t t = 0; t < kTriples.size(); ++t) {
            const std::size_t p0 = kTriples[t];
            const int count = int{present_[p0]} + int{present_[p0 + 1]} + int{present_[p0 + 2]};
            if (count != 0 && count != 3) {
                std::string have;
                for (std::size_t p = p0; p < p0 + 3; ++p) {
                    if (present_[p]) {
                        have += have.empty() ? "" : " ";
                        have += kPlanes[p].exrName;
                    }
                }
                throw Error(name_ + ": partial " + kTripleNames[t] + ": has " + have + ", needs " +
                            kPlanes[p0].exrName + " " + kPlanes[p0 + 1].exrName + " " + kPlanes[p0 + 2].exrName +
                            " or none");
            }
        }
        readAttributes(h, header_, name_);
        for (auto c = channels.begin(); c != channels.end(); ++c) {  // SPEC §3b S<i>
            const std::optional<int> layer = detail::shadowChannelLayer(c.name());
            if (!layer) {
                continue;
            }
            if (c.channel().type != Imf::HALF && c.channel().type != Imf::FLOAT) {
                throw Error(name_ + ": channel " + c.name() + " is UINT, expected HALF or FLOAT");
            }
            if (c.channel().xSampling != 1 || c.channel().ySampling != 1) {
                throw Error(name_ + ": channel " + c.name() +
                            " is subsampled, G-buffer channels need one sample a pixel");
            }
            shadowChannels_.emplace_back(c.name(), *layer);
            shadowLayers_.push_back(*layer);
        }
        detail::validateHeader(header_, name_, present_[3]);
        part_ = std::make_unique<Imf::InputPart>(*file_, 0);
    }

    std::string name_;
    GBufferReadOptions options_;
    std::unique_ptr<Imf::MultiPartInputFile> file_;
    std::unique_ptr<Imf::InputPart> part_;
    Imath::Box2i dw_;
    bool layered_ = false;
    bool tiled_ = false;
    std::vector<std::pair<std::string, int>> shadowChannels_;  // S<i>, i
};

// What readGBuffer and openGBufferRows share: the file's kind and its header checks.
std::unique_ptr<GBufferRows> openRows(const fs::path& path, const GBufferReadOptions& options) {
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
        return std::make_unique<PfmFolderRows>(path);
    }
    const std::string ext = toLower(path.extension().string());
    if (ext == ".exr") {
        return std::make_unique<ExrRows>(path, options);
    }
    throw Error(name + ": not a G-buffer (expected an .exr file or a folder of PFM files)");
}

}  // namespace

namespace {

// Makes g a width x rows G-buffer with the header and (without values) every plane the file has.
template <class PlaneFn>
void shape(const GBuffer& header, const std::array<bool, 15>& present, const std::vector<int>& shadowLayers, int rows,
           GBuffer& g, PlaneFn planeFn) {
    g = GBuffer{};
    g.width = header.width;
    g.height = rows;
    copyHeader(header, g);
    std::vector<std::vector<float>*> planes;
    const auto all = g.planes();
    for (std::size_t p = 0; p < all.size(); ++p) {
        if (present[p]) {
            planes.push_back(all[p]);
        }
    }
    for (const int layer : shadowLayers) {
        planes.push_back(&g.shadows[layer]);
    }
    const std::size_t n = g.pixelCount();
    tbb::parallel_for(std::size_t{0}, planes.size(), [&](std::size_t i) { planeFn(*planes[i], n); });
}

}  // namespace

void GBufferRows::allocate(GBuffer& g, int rows) const {
    shape(header_, present_, shadowLayers_, rows, g, detail::allocatePlane);
}

void GBufferRows::reserve(GBuffer& g, int rows) const {
    shape(header_, present_, shadowLayers_, rows, g, detail::reservePlane);
}

void GBufferRows::grow(GBuffer& g, int rows) {
    const std::size_t n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(g.width);
    const auto all = g.planes();
    for (std::size_t p = 0; p < all.size(); ++p) {
        if (present_[p] && all[p]->size() < n) {
            all[p]->resize(n);
        }
    }
    for (auto& [layer, plane] : g.shadows) {
        if (plane.size() < n) {
            plane.resize(n);
        }
    }
}

GBuffer readGBuffer(const fs::path& path) { return readGBuffer(path, GBufferReadOptions{}); }

GBuffer readGBuffer(const fs::path& path, const GBufferReadOptions& options) {
    const std::unique_ptr<GBufferRows> rows = openRows(path, options);
    if (auto* exr = dynamic_cast<ExrRows*>(rows.get()); exr != nullptr && exr->layered()) {
        return exr->readLayered();
    }
    GBuffer g;
    rows->allocate(g, rows->height());
    rows->read(0, rows->height(), g, 0);
    return g;
}

std::unique_ptr<GBufferRows> openGBufferRows(const fs::path& path, const GBufferReadOptions& options) {
    std::unique_ptr<GBufferRows> rows = openRows(path, options);
    if (const auto* exr = dynamic_cast<const ExrRows*>(rows.get());
        exr != nullptr && (exr->layered() || exr->tiled())) {
        return nullptr;
    }
    return rows;
}

}  // namespace primshade::image
