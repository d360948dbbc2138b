// Files written band by band (row_writer.hpp) are byte for byte the files the whole-image
// writers make, whatever the bands, and a writer refuses rows that do not fit.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "image_test_util.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"
#include "primshade/image/row_writer.hpp"

namespace primshade {
namespace {

// A w x h x c image of distinct values in [-0.1, 1.1] (every byte value, NaN-free).
image::ImageF pattern(int w, int h, int c) {
    image::ImageF image(w, h, c);
    for (std::size_t i = 0; i < image.data.size(); ++i) {
        image.data[i] = -0.1f + 1.2f * static_cast<float>((i * 2654435761u) % 1000u) / 999.0f;
    }
    return image;
}

// Rows [y0, y0 + rows) of `image` as a band with `margin` rows of garbage above and below
// (what a render hands over: a band computed with margins).
image::ImageF bandOf(const image::ImageF& image, int y0, int rows, int margin) {
    image::ImageF band(image.width, rows + 2 * margin, image.channels);
    for (float& v : band.data) {
        v = 0.5f;
    }
    for (int y = 0; y < rows; ++y) {
        std::copy_n(image.row(y0 + y), static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.channels),
                    band.row(margin + y));
    }
    return band;
}

// Writes `image` through `writer` in bands of the given heights (top to bottom).
void writeInBands(image::RowWriter& writer, const image::ImageF& image, const std::vector<int>& heights) {
    int y = 0;
    for (const int rows : heights) {
        const int margin = rows % 3;
        writer.write(bandOf(image, y, rows, margin), margin, rows);
        y += rows;
    }
    writer.finish();
}

TEST(RowWriter, FilesAreTheWholeImageWritersFiles) {
    const test::TempDir dir;
    const std::vector<int> bands{1, 6, 2, 10, 4};  // 23 rows
    for (const int channels : {1, 3, 4}) {
        SCOPED_TRACE("channels " + std::to_string(channels));
        const image::ImageF image = pattern(17, 23, channels);
        image::writePng(dir / "whole.png", image);
        writeInBands(*image::openPngRows(dir / "bands.png", 17, 23, channels), image, bands);
        EXPECT_EQ(test::readBytes(dir / "whole.png"), test::readBytes(dir / "bands.png"));

        image::writeExr(dir / "whole.exr", image);
        writeInBands(*image::openExrRows(dir / "bands.exr", 17, 23, channels), image, bands);
        EXPECT_EQ(test::readBytes(dir / "whole.exr"), test::readBytes(dir / "bands.exr"));
        const image::ExrWriteOptions zip{image::ExrCompression::Zip};  // 16-row blocks across the bands
        image::writeExr(dir / "whole_zip.exr", image, zip);
        writeInBands(*image::openExrRows(dir / "bands_zip.exr", 17, 23, channels, zip), image, bands);
        EXPECT_EQ(test::readBytes(dir / "whole_zip.exr"), test::readBytes(dir / "bands_zip.exr"));

        if (channels != 4) {
            image::writePfm(dir / "whole.pfm", image);
            writeInBands(*image::openPfmRows(dir / "bands.pfm", 17, 23, channels), image, bands);
            EXPECT_EQ(test::readBytes(dir / "whole.pfm"), test::readBytes(dir / "bands.pfm"));
        }
    }
}

TEST(RowWriter, GBufferFileIsTheWholeWritersFile) {
    const test::TempDir dir;
    image::GBuffer g;
    g.width = 9;
    g.height = 13;
    const std::size_t n = g.pixelCount();
    for (auto plane : {&image::GBuffer::nx, &image::GBuffer::ny, &image::GBuffer::nz, &image::GBuffer::px,
                       &image::GBuffer::py, &image::GBuffer::pz, &image::GBuffer::k, &image::GBuffer::a}) {
        (g.*plane).resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            (g.*plane)[i] = std::sin(static_cast<float>(i) * 0.37f + static_cast<float>(plane == &image::GBuffer::k));
        }
    }
    for (float& a : g.a) {
        a = 0.5f + 0.5f * a;  // coverage in [0, 1]
    }
    Mat4d m = identityMatrix();
    m[3][2] = -4.0;
    g.worldToCamera = m;
    g.objectToWorld = identityMatrix();
    g.projection = Projection::Perspective;
    g.depthRange = std::array<double, 2>{2.5, 5.5};
    image::writeGBufferExr(dir / "whole.exr", g);

    auto writer = image::openGBufferExrRows(dir / "bands.exr", 9, 13, g);
    // Bands with margins: rows [y0 - m, y0 + rows + m) of the frame, as a render hands them over.
    int y0 = 0;
    for (const int rows : {5, 2, 6}) {
        const int lo = std::max(0, y0 - 2), hi = std::min(13, y0 + rows + 2);
        image::GBuffer band = g;
        band.height = hi - lo;
        for (auto plane : {&image::GBuffer::nx, &image::GBuffer::ny, &image::GBuffer::nz, &image::GBuffer::px,
                           &image::GBuffer::py, &image::GBuffer::pz, &image::GBuffer::k, &image::GBuffer::a}) {
            std::vector<float>& p = band.*plane;
            p.assign((g.*plane).begin() + lo * 9, (g.*plane).begin() + hi * 9);
        }
        writer->write(band, y0 - lo, rows);
        y0 += rows;
    }
    writer->finish();
    EXPECT_EQ(test::readBytes(dir / "whole.exr"), test::readBytes(dir / "bands.exr"));
    const image::GBuffer back = image::readGBuffer(dir / "bands.exr");
    EXPECT_EQ(back.k, g.k);
    EXPECT_FALSE(back.hasTangent());
    EXPECT_EQ(back.depthRange, g.depthRange);
}

TEST(RowWriter, RowsThatDoNotFitAreErrors) {
    const test::TempDir dir;
    const image::ImageF image = pattern(8, 4, 3);
    for (const char* name : {"x.png", "x.exr", "x.pfm"}) {
        SCOPED_TRACE(name);
        const auto path = dir / name;
        const std::string ext = path.extension().string();
        const auto open = [&](int w, int h) {
            return ext == ".png"   ? image::openPngRows(path, w, h, 3)
                   : ext == ".exr" ? image::openExrRows(path, w, h, 3)
                                   : image::openPfmRows(path, w, h, 3);
        };
        auto w = open(8, 4);
        EXPECT_ERROR_CONTAINS(w->write(pattern(7, 4, 3), 0, 4), "do not fit");  // another width
        EXPECT_ERROR_CONTAINS(w->write(image, 2, 3), "do not fit");             // beyond the band
        w->write(image, 0, 3);
        EXPECT_ERROR_CONTAINS(w->write(image, 0, 2), "do not fit");  // beyond the file's height
        EXPECT_ERROR_CONTAINS(w->finish(), "3 of 4 rows written");
        EXPECT_ERROR_CONTAINS((void)open(0, 4), "empty");
    }
    EXPECT_ERROR_CONTAINS((void)image::openPngRows(dir / "none" / "x.png", 8, 4, 3), "cannot write");
    EXPECT_ERROR_CONTAINS((void)image::openPfmRows(dir / "x4.pfm", 8, 4, 4), "1 or 3 channels");
}

}  // namespace
}  // namespace primshade
