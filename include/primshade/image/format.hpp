// The image file formats primshade writes, chosen by the file name's extension, in one
// place: which format a name means, what it stores (display or linear values, alpha or
// not), the whole-image and row writers for it, and the AOV files' names. `primshade
// shade`, `render`, sequences and Python write through these, so a new format is one
// change here.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "primshade/image/image.hpp"
#include "primshade/image/row_writer.hpp"

namespace primshade::image {

enum class ImageFormat {
    Png,   // 8-bit, display (sRGB-encoded) values, RGB or RGBA (straight alpha)
    Jpeg,  // 8-bit baseline JPEG (stb_image_write), display values, RGB: no alpha
    Exr,   // OpenEXR FLOAT, linear values, RGBA (premultiplied)
    Pfm,   // PFM, linear values, RGB: no alpha
};

// The extensions of imageFormatFor, as messages list them: ".png, .jpg, .exr or .pfm".
inline constexpr const char* kImageExtensions = ".png, .jpg, .exr or .pfm";

// The format of a file name's extension (any case): .png, .jpg or .jpeg, .exr, .pfm; or
// nothing for any other extension or none.
std::optional<ImageFormat> imageFormatFor(const std::filesystem::path& path);

// Why `path` names no image file, in one line starting with the path: a folder (a name
// ending in '/' or an existing folder) or an unknown extension, listing the known ones.
// What formatFor throws.
std::string notAnImageFileMessage(const std::filesystem::path& path);

// imageFormatFor, or throws Error(notAnImageFileMessage(path)) for a name without a known
// extension or ending in '/'. (An existing folder under an image name, out.png/, is the
// writer's error, as any file that cannot be written.)
ImageFormat formatFor(const std::filesystem::path& path);

// "PNG", "JPEG", "OpenEXR", "PFM".
const char* formatName(ImageFormat format);

// PNG and JPEG store display (sRGB-encoded) values; EXR and PFM linear light (SPEC §4).
bool storesDisplayValues(ImageFormat format);
// Whether the file keeps an alpha channel (PNG, EXR).
bool storesAlpha(ImageFormat format);
// The channels primshade writes into a file of `format` for a frame with (`transparent`)
// or without a transparent background: PNG 4 or 3, EXR 4, JPEG and PFM 3.
int fileChannels(ImageFormat format, bool transparent);

// The warning for a transparent background written where alpha cannot go: `path` (an
// image of a format without alpha, or a video) and what is written instead, e.g.
// "out.pfm: PFM has no alpha channel; the transparent background is written as
// premultiplied RGB (black where uncovered); use .png or .exr to keep alpha". Empty for a
// name whose format keeps alpha (or that is no known format).
std::string noAlphaWarning(const std::filesystem::path& path);

struct ImageWriteOptions {
    int jpegQuality = 90;  // 1 (smallest) to 100 (best)
    ExrWriteOptions exr;
};

// Writes `image` as `format` (exactly `path`; use OutputSet for atomic outputs). Values as
// the format stores them (storesDisplayValues). PNG and EXR take 1, 3 or 4 channels; PFM
// 1 or 3 (4: the alpha is dropped); JPEG 1, 3 or 4 (4: composited over black, as
// videos). Throws Error naming `path`.
void writeImage(const std::filesystem::path& path, const ImageF& image, ImageFormat format,
                const ImageWriteOptions& options = {});

// The row writer of `format` (row_writer.hpp), channels as writeImage takes them (PFM: 1
// or 3). A JPEG is encoded at finish(): it holds the image's 8-bit pixels until then.
std::unique_ptr<RowWriter> openImageRows(const std::filesystem::path& path, ImageFormat format, int width, int height,
                                         int channels, const ImageWriteOptions& options = {});

// JPEG through stb_image_write (whole image; 1, 3 or 4 channels, see writeImage).
void writeJpeg(const std::filesystem::path& path, const ImageF& image, int quality = 90);
std::unique_ptr<RowWriter> openJpegRows(const std::filesystem::path& path, int width, int height, int channels,
                                        int quality = 90);

// ---- AOVs (per enabled layer: u, the angle, and I, the intensity; SPEC §7) ----------------

enum class AovFormat {
    Pfm,  // one 1-channel PFM per layer and plane: layer<i>.u.pfm, layer<i>.I.pfm
    Exr,  // one multilayer OpenEXR, aovs.exr, with FLOAT channels layer<i>.u and layer<i>.I
};
enum class AovPlane { U, Intensity };

// "layer3.u", "layer3.I": layer `sourceIndex` of the style (the EXR channel, the PFM's stem).
std::string aovChannelName(int sourceIndex, AovPlane plane);
// "layer3.u.pfm", "layer3.I.pfm".
std::string aovPfmFileName(int sourceIndex, AovPlane plane);
// The multilayer file of AovFormat::Exr in the AOV folder.
inline constexpr const char* kAovExrFileName = "aovs.exr";
// Whether a file name is one the AOV writers of `format` write into their folder.
bool isAovFileName(const std::string& name, AovFormat format);

}  // namespace primshade::image
