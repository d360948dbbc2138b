#include "apps/cli/render_outputs.hpp"

#include <fstream>
#include <iostream>

#include "primshade/core/error.hpp"
#include "primshade/core/stopwatch.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/lines/lines.hpp"

namespace primshade::cli {

namespace fs = std::filesystem;

void encodeFor(image::ImageFormat format, const image::ImageF& color, const FrameUniforms& frame, image::ImageF& out) {
    if (image::storesDisplayValues(format)) {
        cpu::encodeDisplay(color, frame, out);
    } else {
        cpu::encodeLinear(color, frame, format == image::ImageFormat::Pfm ? 3 : 4, out);
    }
}

FrameFiles::FrameFiles(FrameFileSpec spec, int width, int height)
    : spec_(std::move(spec)), width_(width), height_(height) {}

FrameFiles::~FrameFiles() = default;

void FrameFiles::rethrowWithUserNames(const std::exception& e) const {
    // The user's names for the temporaries in the message.
    std::string message = e.what();
    for (const auto& [from, to] : names_) {
        for (std::size_t at = message.find(from); at != std::string::npos; at = message.find(from, at + to.size())) {
            message.replace(at, from.size(), to);
        }
    }
    throw Error(message);
}

// On the first band, when the frame is known: every output is registered, in the order
// they are renamed (AOVs, G-buffer, the image last).
void FrameFiles::open(const FrameUniforms& frame) {
    const auto add = [&](const fs::path& finalPath, bool createParent) {
        fs::path tmp = outputs_.add(finalPath, createParent);
        names_.emplace_back(tmp.string(), finalPath.string());
        return tmp;
    };
    if (spec_.warnNoAlpha && frame.transparent != 0) {
        if (const std::string w = image::noAlphaWarning(spec_.output); !w.empty()) {
            std::cerr << "primshade: warning: " << w << "\n";
        }
    }
    if (!spec_.aovDir.empty() && spec_.aovFormat == image::AovFormat::Pfm) {
        for (const LayerUniforms& layer : frame.layers) {
            for (const image::AovPlane plane : {image::AovPlane::U, image::AovPlane::Intensity}) {
                aovPfm_.push_back(image::openPfmRows(
                    add(fs::path(spec_.aovDir) / image::aovPfmFileName(layer.sourceIndex, plane), true), width_,
                    height_, 1));
            }
        }
        if (spec_.lineAov) {
            linePfm_ =
                image::openPfmRows(add(fs::path(spec_.aovDir) / lines::kLineAovPfmName, true), width_, height_, 1);
        }
    } else if (!spec_.aovDir.empty() && (!frame.layers.empty() || spec_.lineAov)) {
        std::vector<std::string> channels;
        for (const LayerUniforms& layer : frame.layers) {
            channels.push_back(image::aovChannelName(layer.sourceIndex, image::AovPlane::U));
            channels.push_back(image::aovChannelName(layer.sourceIndex, image::AovPlane::Intensity));
        }
        if (spec_.lineAov) {
            channels.emplace_back(lines::kLineAovChannel);
        }
        aovExr_ =
            image::openExrRows(add(fs::path(spec_.aovDir) / image::kAovExrFileName, true), width_, height_, channels);
    }
    if (!spec_.gbufferOut.empty()) {
        gbufferTemporary_ = add(spec_.gbufferOut, false);  // opened with the first G-buffer band
    }
    const bool transparent = frame.transparent != 0;
    const int channels =
        image::storesDisplayValues(spec_.format) ? (transparent ? 4 : 3) : image::fileChannels(spec_.format, true);
    image_ = image::openImageRows(add(spec_.output, false), spec_.format, width_, height_, channels, spec_.options);
}

void FrameFiles::band(const render::RenderBand& b) {
    const auto start = SteadyClock::now();
    try {
        const FrameUniforms& frame = *b.frame;
        if (!image_) {
            open(frame);
        }
        if (b.u != nullptr && b.intensity != nullptr) {
            const std::size_t layers = std::min(b.u->size(), b.intensity->size());
            for (std::size_t i = 0; i < aovPfm_.size() / 2 && i < layers; ++i) {
                aovPfm_[2 * i]->write((*b.u)[i], b.first, b.rows);
                aovPfm_[2 * i + 1]->write((*b.intensity)[i], b.first, b.rows);
            }
            const bool lineChannel = spec_.lineAov && b.lines != nullptr;
            if (linePfm_ && lineChannel) {
                linePfm_->write(*b.lines, b.first, b.rows);
            }
            if (aovExr_ && (layers > 0 || lineChannel)) {
                // Interleaved: layer<i>.u, layer<i>.I, ..., lines, in the order the writer was opened with.
                const int ch = static_cast<int>(2 * layers) + (lineChannel ? 1 : 0);
                if (aovBand_.width != width_ || aovBand_.height != b.rows || aovBand_.channels != ch) {
                    aovBand_ = image::ImageF(width_, b.rows, ch);
                }
                for (int y = 0; y < b.rows; ++y) {
                    float* dst = aovBand_.row(y);
                    for (std::size_t i = 0; i < layers; ++i) {
                        const float* u = (*b.u)[i].row(b.first + y);
                        const float* in = (*b.intensity)[i].row(b.first + y);
                        for (int x = 0; x < width_; ++x) {
                            dst[static_cast<std::size_t>(x) * ch + 2 * i] = u[x];
                            dst[static_cast<std::size_t>(x) * ch + 2 * i + 1] = in[x];
                        }
                    }
                    if (lineChannel) {
                        const float* l = b.lines->row(b.first + y);
                        for (int x = 0; x < width_; ++x) {
                            dst[static_cast<std::size_t>(x) * ch + 2 * layers] = l[x];
                        }
                    }
                }
                aovExr_->write(aovBand_, 0, b.rows);
            }
        }
        if (b.gbuffer != nullptr && !gbufferTemporary_.empty()) {
            if (!gbuffer_) {
                gbuffer_ = image::openGBufferExrRows(gbufferTemporary_, width_, height_, *b.gbuffer);
            }
            gbuffer_->write(*b.gbuffer, b.first, b.rows);
        }
        if (b.color != nullptr) {
            encodeFor(spec_.format, *b.color, frame, encoded_);
            image_->write(encoded_, b.first, b.rows);
        }
    } catch (const StyleError&) {
        throw;
    } catch (const Error& e) {
        rethrowWithUserNames(e);
    }
    writeMs_ += msSince(start);
}

void FrameFiles::addFile(const fs::path& path, const std::string& bytes) {
    const auto start = SteadyClock::now();
    try {
        outputs_.write(path, [&](const fs::path& tmp) {
            std::ofstream out(tmp, std::ios::binary);
            out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
            out.close();
            if (!out) {
                throw Error(tmp.string() + ": cannot write");
            }
        });
    } catch (const Error& e) {
        rethrowWithUserNames(e);
    }
    writeMs_ += msSince(start);
}

void FrameFiles::commit() {
    const auto start = SteadyClock::now();
    try {
        if (!image_) {
            throw Error(spec_.output.string() + ": no rows were rendered");
        }
        for (const auto& w : aovPfm_) {
            w->finish();
        }
        if (aovExr_) {
            aovExr_->finish();
        }
        if (linePfm_) {
            linePfm_->finish();
        }
        if (gbuffer_) {
            gbuffer_->finish();
        }
        image_->finish();
        outputs_.commit();
    } catch (const Error& e) {
        rethrowWithUserNames(e);
    }
    writeMs_ += msSince(start);
}

render::RenderResult renderToFiles(render::SceneRenderer& renderer, const Style& style,
                                   const render::RenderSettings& settings, const FrameFileSpec& spec, double& writeMs) {
    FrameFiles files(spec, settings.width, settings.height);
    render::RenderResult result =
        renderer.renderBands(style, settings, [&](const render::RenderBand& b) { files.band(b); });
    if (!spec.linesSvg.empty()) {
        files.addFile(spec.linesSvg, lines::strokesSvg(result.strokes, style, settings.width, settings.height));
    }
    files.commit();
    writeMs = files.writeMs();
    return result;
}

}  // namespace primshade::cli
