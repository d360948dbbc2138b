// The files of one frame (the image, its AOVs and its G-buffer), written band by band as
// the frame is rendered (SceneRenderer::renderBands), so that no output is ever held
// whole in memory. `shade` writes its one band, `render` many, a sequence one per frame.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "primshade/core/file_io.hpp"
#include "primshade/core/style.hpp"
#include "primshade/image/format.hpp"
#include "primshade/image/row_writer.hpp"
#include "primshade/render/render.hpp"

namespace primshade::cli {

// What one frame writes.
struct FrameFileSpec {
    std::filesystem::path output;  // the image, of `format`
    image::ImageFormat format = image::ImageFormat::Png;
    image::ImageWriteOptions options;
    std::string aovDir;  // not empty: the AOVs of every enabled layer into this folder
    image::AovFormat aovFormat = image::AovFormat::Pfm;
    std::string gbufferOut;          // not empty: the G-buffer as OpenEXR
    bool lineAov = false;            // with aovDir: also the lines' alpha (lines.pfm, or channel "lines" of aovs.exr)
    std::filesystem::path linesSvg;  // not empty: the frame's strokes as SVG (render --lines-svg)
    std::string linesSvgText;        // for writeFrame (sequences): the SVG, made when the frame was rendered
    bool warnNoAlpha = true;         // print noAlphaWarning for a transparent frame in a format without alpha
};

// Each file is written to a temporary and renamed by commit(), the image last; a failure
// (or destruction before commit) leaves none of them. Errors name the user's paths.
class FrameFiles {
public:
    FrameFiles(FrameFileSpec spec, int width, int height);
    ~FrameFiles();
    FrameFiles(const FrameFiles&) = delete;
    FrameFiles& operator=(const FrameFiles&) = delete;

    // A band of the frame (its rows in order); the first one registers and opens the files.
    void band(const render::RenderBand& band);
    // A whole file of the frame (the SVG of its strokes), renamed with the others.
    void addFile(const std::filesystem::path& path, const std::string& bytes);
    // Completes every file and renames them onto their names.
    void commit();
    double writeMs() const { return writeMs_; }

private:
    void open(const FrameUniforms& frame);
    [[noreturn]] void rethrowWithUserNames(const std::exception& e) const;

    FrameFileSpec spec_;
    int width_, height_;
    // Declared before the writers: destroyed after them, so a failure closes every file
    // before its temporary is removed.
    OutputSet outputs_;
    std::vector<std::pair<std::string, std::string>> names_;  // temporary, the user's name
    std::vector<std::unique_ptr<image::RowWriter>> aovPfm_;   // u, I per layer (AovFormat::Pfm)
    std::unique_ptr<image::RowWriter> aovExr_;                // every layer's u and I (AovFormat::Exr)
    std::unique_ptr<image::RowWriter> linePfm_;               // the line AOV (AovFormat::Pfm)
    std::filesystem::path gbufferTemporary_;
    std::unique_ptr<image::GBufferRowWriter> gbuffer_;
    std::unique_ptr<image::RowWriter> image_;
    image::ImageF encoded_;  // one band's file values, reused
    image::ImageF aovBand_;  // one band of the multilayer AOV file, reused
    double writeMs_ = 0;
};

// The colour of a frame (RenderBand::color, ShadedImage::color: the blend space) as a file
// of `format` stores it, into `out`: display values for PNG and JPEG (RGBA over a
// transparent background), linear RGBA for EXR, linear RGB for PFM.
void encodeFor(image::ImageFormat format, const image::ImageF& color, const FrameUniforms& frame, image::ImageF& out);

// Renders one frame into the files of `spec`. The result has the frame, backend and
// timings (no image); writeMs: the time spent encoding and writing.
render::RenderResult renderToFiles(render::SceneRenderer& renderer, const Style& style,
                                   const render::RenderSettings& settings, const FrameFileSpec& spec, double& writeMs);

}  // namespace primshade::cli
