// The output-format dispatch (format.hpp): extension to format, the writers of each
// format, the no-alpha warning and the AOV file names.
#include "primshade/image/format.hpp"

#include <cctype>
#include <string>
#include <system_error>
#include <utility>

#include "primshade/core/error.hpp"
#include "primshade/core/text.hpp"
#include "primshade/image/video.hpp"

namespace primshade::image {

namespace fs = std::filesystem;

std::optional<ImageFormat> imageFormatFor(const fs::path& path) {
    const std::string ext = toLower(path.extension().string());
    if (ext == ".png") {
        return ImageFormat::Png;
    }
    if (ext == ".jpg" || ext == ".jpeg") {
        return ImageFormat::Jpeg;
    }
    if (ext == ".exr") {
        return ImageFormat::Exr;
    }
    if (ext == ".pfm") {
        return ImageFormat::Pfm;
    }
    return std::nullopt;
}

std::string notAnImageFileMessage(const fs::path& path) {
    const std::string name = path.string();
    std::error_code ec;
    if (!name.empty() && (name.back() == '/' || fs::is_directory(path, ec))) {
        return name + ": is a folder; give an image file name in it, e.g. " +
               (fs::path(name.back() == '/' ? name : name + "/") / "out.png").string();
    }
    const std::string ext = path.extension().string();
    return name + ": unknown image extension " + (ext.empty() ? std::string("(none)") : "\"" + ext + "\"") + " (use " +
           kImageExtensions + ")";
}

ImageFormat formatFor(const fs::path& path) {
    const auto f = imageFormatFor(path);
    if (!f || path.string().ends_with('/')) {
        throw Error(notAnImageFileMessage(path));
    }
    return *f;
}

const char* formatName(ImageFormat format) {
    switch (format) {
        case ImageFormat::Png: return "PNG";
        case ImageFormat::Jpeg: return "JPEG";
        case ImageFormat::Exr: return "OpenEXR";
        case ImageFormat::Pfm: return "PFM";
    }
    return "?";
}

bool storesDisplayValues(ImageFormat format) { return format == ImageFormat::Png || format == ImageFormat::Jpeg; }

bool storesAlpha(ImageFormat format) { return format == ImageFormat::Png || format == ImageFormat::Exr; }

int fileChannels(ImageFormat format, bool transparent) {
    switch (format) {
        case ImageFormat::Png: return transparent ? 4 : 3;
        case ImageFormat::Exr: return 4;
        case ImageFormat::Jpeg:
        case ImageFormat::Pfm: return 3;
    }
    return 3;
}

std::string noAlphaWarning(const fs::path& path) {
    const std::string name = path.string();
    if (videoFormatFor(path)) {
        return name +
               ": videos have no alpha channel; the transparent background is composited over black; use PNG or "
               "EXR frames ('#' in the name) to keep alpha";
    }
    const auto format = imageFormatFor(path);
    if (!format || storesAlpha(*format)) {
        return {};
    }
    const std::string instead =
        *format == ImageFormat::Pfm ? "written as premultiplied RGB (black where uncovered)" : "composited over black";
    return name + ": " + formatName(*format) + " has no alpha channel; the transparent background is " + instead +
           "; use .png or .exr to keep alpha";
}

namespace {

// PFM holds 1 or 3 channels: RGBA loses its alpha.
ImageF withoutAlpha(const ImageF& image) {
    ImageF rgb(image.width, image.height, 3);
    for (std::size_t i = 0; i < rgb.data.size() / 3; ++i) {
        for (std::size_t c = 0; c < 3; ++c) {
            rgb.data[3 * i + c] = image.data[4 * i + c];
        }
    }
    return rgb;
}

}  // namespace

void writeImage(const fs::path& path, const ImageF& image, ImageFormat format, const ImageWriteOptions& options) {
    switch (format) {
        case ImageFormat::Png: writePng(path, image); return;
        case ImageFormat::Jpeg: writeJpeg(path, image, options.jpegQuality); return;
        case ImageFormat::Exr: writeExr(path, image, options.exr); return;
        case ImageFormat::Pfm:
            if (image.channels == 4 && image.data.size() == static_cast<std::size_t>(image.width) *
                                                                static_cast<std::size_t>(image.height) * 4) {
                writePfm(path, withoutAlpha(image));
            } else {
                writePfm(path, image);
            }
            return;
    }
}

std::unique_ptr<RowWriter> openImageRows(const fs::path& path, ImageFormat format, int width, int height, int channels,
                                         const ImageWriteOptions& options) {
    switch (format) {
        case ImageFormat::Png: return openPngRows(path, width, height, channels);
        case ImageFormat::Jpeg: return openJpegRows(path, width, height, channels, options.jpegQuality);
        case ImageFormat::Exr: return openExrRows(path, width, height, channels, options.exr);
        case ImageFormat::Pfm: return openPfmRows(path, width, height, channels);
    }
    throw Error(path.string() + ": unknown image format");
}

std::string aovChannelName(int sourceIndex, AovPlane plane) {
    return "layer" + std::to_string(sourceIndex) + (plane == AovPlane::U ? ".u" : ".I");
}

std::string aovPfmFileName(int sourceIndex, AovPlane plane) { return aovChannelName(sourceIndex, plane) + ".pfm"; }

bool isAovFileName(const std::string& name, AovFormat format) {
    if (format == AovFormat::Exr) {
        return name == kAovExrFileName;
    }
    // layer<i>.u.pfm or layer<i>.I.pfm
    if (!name.starts_with("layer")) {
        return false;
    }
    std::size_t i = 5;
    while (i < name.size() && std::isdigit(static_cast<unsigned char>(name[i])) != 0) {
        ++i;
    }
    const std::string rest = name.substr(i);
    return i > 5 && (rest == ".u.pfm" || rest == ".I.pfm");
}

}  // namespace primshade::image
