// Reading pictures back (readImage, image.hpp): PNG through libpng's simplified API (display
// values), OpenEXR R G B [A] or Y through OpenEXR (linear light, read as float). Sizes are
// checked against the limits before any pixel is allocated; OpenEXR headers are walked by
// checkExrHeader first, as for G-buffers.
#include <cmath>
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputPart.h>
#include <ImfMultiPartInputFile.h>
#include <ImfPartType.h>
#include <png.h>

#include "primshade/core/error.hpp"
#include "primshade/core/limits.hpp"
#include "primshade/core/text.hpp"
#include "primshade/image/image.hpp"
#include "src/image/detail.hpp"
#include "src/image/exr_header_check.hpp"

namespace primshade::image {

namespace fs = std::filesystem;

namespace {

void checkReadSize(std::int64_t w, std::int64_t h, const std::string& name) {
    if (w <= 0 || h <= 0 || w > limits::kMaxImageSide || h > limits::kMaxImageSide || w * h > limits::kMaxImagePixels) {
        throw Error(name + ": image size " + std::to_string(w) + "x" + std::to_string(h) +
                    " is outside the limits (sides up to " + std::to_string(limits::kMaxImageSide) + ")");
    }
}

LoadedImage readPng(const fs::path& path) {
    const std::string name = path.string();
    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    if (png_image_begin_read_from_file(&png, path.c_str()) == 0) {
        const std::string why = png.message;
        png_image_free(&png);
        throw Error(name + ": cannot read PNG: " + why);
    }
    try {
        checkReadSize(png.width, png.height, name);
    } catch (...) {
        png_image_free(&png);
        throw;
    }
    png.format = PNG_FORMAT_RGBA;  // 8-bit sRGB, straight alpha, whatever the file holds
    std::vector<std::uint8_t> bytes(PNG_IMAGE_SIZE(png));
    if (png_image_finish_read(&png, nullptr, bytes.data(), 0, nullptr) == 0) {
        const std::string why = png.message;
        png_image_free(&png);
        throw Error(name + ": cannot read PNG: " + why);
    }
    LoadedImage out;
    out.linear = false;
    out.image = ImageF(static_cast<int>(png.width), static_cast<int>(png.height), 4);
    for (std::size_t i = 0; i < bytes.size(); ++i) {
        out.image.data[i] = static_cast<float>(bytes[i]) / 255.0f;
    }
    return out;
}

LoadedImage readExrImage(const fs::path& path) {
    const std::string name = path.string();
    try {
        detail::checkExrHeader(path, name);
        Imf::MultiPartInputFile file(path.c_str(), exrThreadCount());
        const Imf::Header& h = file.header(0);
        if (h.hasType() && Imf::isDeepData(h.type())) {
            throw Error(name + ": deep OpenEXR data is not supported");
        }
        const Imath::Box2i dw = h.dataWindow();
        const std::int64_t w = std::int64_t{dw.max.x} - dw.min.x + 1;
        const std::int64_t hh = std::int64_t{dw.max.y} - dw.min.y + 1;
        checkReadSize(w, hh, name);
        const Imf::ChannelList& channels = h.channels();
        const auto has = [&](const char* c) { return channels.findChannel(c) != nullptr; };
        const bool rgb = has("R") && has("G") && has("B");
        if (!rgb && !has("Y")) {
            throw Error(name + ": OpenEXR file has no R G B or Y channels (an image, not a G-buffer, is expected)");
        }
        for (auto it = channels.begin(); it != channels.end(); ++it) {
            if (it.channel().xSampling != 1 || it.channel().ySampling != 1) {
                throw Error(name + ": subsampled OpenEXR channels are not supported");
            }
        }
        LoadedImage out;
        out.linear = true;
        out.image = ImageF(static_cast<int>(w), static_cast<int>(hh), 4);
        float* base = out.image.data.data();
        const std::size_t xs = 4 * sizeof(float);
        const std::size_t ys = xs * static_cast<std::size_t>(w);
        // Offset so that the data window's origin lands on element 0 (OpenEXR's convention).
        const auto slice = [&](int c, double fill) {
            char* origin = reinterpret_cast<char*>(base + c) - static_cast<std::ptrdiff_t>(dw.min.x) * xs -
                           static_cast<std::ptrdiff_t>(dw.min.y) * ys;
            return Imf::Slice(Imf::FLOAT, origin, xs, ys, 1, 1, fill);
        };
        Imf::FrameBuffer fb;
        if (rgb) {
            fb.insert("R", slice(0, 0.0));
            fb.insert("G", slice(1, 0.0));
            fb.insert("B", slice(2, 0.0));
        } else {
            fb.insert("Y", slice(0, 0.0));
        }
        fb.insert("A", slice(3, 1.0));
        Imf::InputPart part(file, 0);
        part.setFrameBuffer(fb);
        part.readPixels(dw.min.y, dw.max.y);
        if (!rgb) {
            for (std::size_t i = 0; i < out.image.data.size(); i += 4) {
                out.image.data[i + 1] = out.image.data[i + 2] = out.image.data[i];
            }
        }
        return out;
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        throw Error(name + ": cannot read OpenEXR: " + detail::firstLine(e.what()));
    }
}

}  // namespace

LoadedImage readImage(const fs::path& path) {
    const std::string ext = toLower(path.extension().string());
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
        throw Error(path.string() + ": no such file");
    }
    if (ext == ".png") {
        return readPng(path);
    }
    if (ext == ".exr") {
        return readExrImage(path);
    }
    throw Error(path.string() + ": cannot read images of this kind; use .png or .exr");
}

}  // namespace primshade::image
