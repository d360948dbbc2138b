#include "apps/cli/render_outputs.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <iostream>
#include <memory>
#include <utility>
#include <vector>

#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/image/row_writer.hpp"

namespace primshade::cli {

namespace fs = std::filesystem;

namespace {

enum class Kind { Png, Exr, Pfm };

Kind kindOf(const fs::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext == ".exr" ? Kind::Exr : ext == ".pfm" ? Kind::Pfm : Kind::Png;
}

}  // namespace

RenderResult renderToFiles(SceneRenderer& renderer, const Style& style, const RenderSettings& settings,
                           const fs::path& output, const std::string& aovDir, const std::string& gbufferOut,
                           double& writeMs) {
    const Kind kind = kindOf(output);
    const int W = settings.width, H = settings.height;
    // Declared before the writers: destroyed after them, so a failure closes every file
    // before its temporary is removed.
    OutputSet outputs;
    std::vector<std::pair<std::string, std::string>> names;  // temporary, the user's name
    std::vector<std::unique_ptr<RowWriter>> aovU, aovI;
    fs::path gbufferTemporary, imageTemporary;
    std::unique_ptr<GBufferRowWriter> gbuffer;
    std::unique_ptr<RowWriter> image;
    ImageF encoded;  // one band's file values, reused

    const auto add = [&](const fs::path& finalPath, bool createParent) {
        fs::path tmp = outputs.add(finalPath, createParent);
        names.emplace_back(tmp.string(), finalPath.string());
        return tmp;
    };
    // On the first band, when the frame is known: every output is registered, in the
    // order they are renamed (AOVs, G-buffer, the image last).
    const auto open = [&](const FrameUniforms& frame) {
        if (kind == Kind::Pfm && frame.transparent != 0) {
            std::cerr << "primshade: warning: " << output.string()
                      << ": PFM has no alpha channel; the transparent background is written as premultiplied RGB "
                         "(black where uncovered); use .exr or .png to keep alpha\n";
        }
        for (std::size_t i = 0; i < frame.layers.size() && !aovDir.empty(); ++i) {
            const std::string stem = "layer" + std::to_string(frame.layers[i].sourceIndex);
            aovU.push_back(openPfmRows(add(fs::path(aovDir) / (stem + ".u.pfm"), true), W, H, 1));
            aovI.push_back(openPfmRows(add(fs::path(aovDir) / (stem + ".I.pfm"), true), W, H, 1));
        }
        if (!gbufferOut.empty()) {
            gbufferTemporary = add(gbufferOut, false);  // opened with the first G-buffer band
        }
        imageTemporary = add(output, false);
        const int channels = kind == Kind::Pfm ? 3 : kind == Kind::Exr || frame.transparent != 0 ? 4 : 3;
        image = kind == Kind::Png   ? openPngRows(imageTemporary, W, H, channels)
                : kind == Kind::Exr ? openExrRows(imageTemporary, W, H, channels)
                                    : openPfmRows(imageTemporary, W, H, channels);
    };
    writeMs = 0;
    const auto band = [&](const RenderBand& b) {
        const auto start = std::chrono::steady_clock::now();
        const FrameUniforms& frame = *b.frame;
        if (!image) {
            open(frame);
        }
        if (b.u != nullptr && b.intensity != nullptr) {
            for (std::size_t i = 0; i < aovU.size() && i < b.u->size(); ++i) {
                aovU[i]->write((*b.u)[i], b.first, b.rows);
                aovI[i]->write((*b.intensity)[i], b.first, b.rows);
            }
        }
        if (b.gbuffer != nullptr && !gbufferTemporary.empty()) {
            if (!gbuffer) {
                gbuffer = openGBufferExrRows(gbufferTemporary, W, H, *b.gbuffer);
            }
            gbuffer->write(*b.gbuffer, b.first, b.rows);
        }
        if (b.color != nullptr) {
            switch (kind) {
                case Kind::Png: cpu::encodeDisplay(*b.color, frame, encoded); break;
                case Kind::Exr: cpu::encodeLinear(*b.color, frame, 4, encoded); break;
                case Kind::Pfm: cpu::encodeLinear(*b.color, frame, 3, encoded); break;
            }
            image->write(encoded, b.first, b.rows);
        }
        writeMs += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    };
    try {
        RenderResult result = renderer.renderBands(style, settings, band);
        const auto start = std::chrono::steady_clock::now();
        for (std::size_t i = 0; i < aovU.size(); ++i) {
            aovU[i]->finish();
            aovI[i]->finish();
        }
        if (gbuffer) {
            gbuffer->finish();
        }
        image->finish();
        outputs.commit();
        writeMs += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        return result;
    } catch (const StyleError&) {
        throw;
    } catch (const Error& e) {
        // The user's names for the temporaries in the message.
        std::string message = e.what();
        for (const auto& [from, to] : names) {
            for (std::size_t at = message.find(from); at != std::string::npos;
                 at = message.find(from, at + to.size())) {
                message.replace(at, from.size(), to);
            }
        }
        throw Error(message);
    }
}

}  // namespace primshade::cli
