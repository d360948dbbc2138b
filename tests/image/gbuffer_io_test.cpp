// G-buffer files (SPEC §7): EXR and PFM folder round trips, the OpenEXR variants a reader
// must take (HALF, tiled, data window offset), and every rejected input.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <Imath/half.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfMultiPartOutputFile.h>
#include <ImfOutputFile.h>
#include <ImfOutputPart.h>
#include <ImfPartType.h>
#include <ImfStringAttribute.h>
#include <ImfTiledOutputFile.h>

#include "image_test_util.hpp"
#include "primshade/image/gbuffer.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;
using test::readBytes;
using test::TempDir;
using test::writeBytes;
using test::writeTwoPartExr;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A w x h G-buffer: a disc (radius 4 pixels) of covered pixels (A = 1) on an uncovered background, every
// plane present, values exactly representable in half precision.
image::GBuffer makeGBuffer(int w, int h) {
    image::GBuffer g;
    g.width = w;
    g.height = h;
    const std::size_t n = g.pixelCount();
    for (auto* plane : {&g.nx, &g.ny, &g.nz, &g.px, &g.py, &g.pz, &g.tx, &g.ty, &g.tz, &g.k, &g.a}) {
        plane->assign(n, 0.0f);
    }
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const std::size_t i =
                static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
            const float u = static_cast<float>(x - w / 2) / 4.0f;
            const float v = static_cast<float>(h / 2 - y) / 4.0f;
            const bool in = u * u + v * v < 1.0f;
            g.nx[i] = in ? u : 0.0f;
            g.ny[i] = in ? v : 0.0f;
            g.nz[i] = in ? 1.0f : 0.0f;
            g.px[i] = u;
            g.py[i] = v;
            g.pz[i] = -4.0f - static_cast<float>(x % 4);
            g.tx[i] = 1.0f;
            g.ty[i] = static_cast<float>(y % 3);
            g.tz[i] = 0.0f;
            g.k[i] = static_cast<float>(x % 5) * 0.25f - 0.5f;
            g.a[i] = in ? 1.0f : (x % 2 == 0 ? 0.0f : 0.5f * (v * v + u * u < 5.0f));
        }
    }
    return g;
}

void expectSamePlanes(const image::GBuffer& a, const image::GBuffer& b) {
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    EXPECT_EQ(a.nx, b.nx);
    EXPECT_EQ(a.ny, b.ny);
    EXPECT_EQ(a.nz, b.nz);
    EXPECT_EQ(a.px, b.px);
    EXPECT_EQ(a.py, b.py);
    EXPECT_EQ(a.pz, b.pz);
    EXPECT_EQ(a.tx, b.tx);
    EXPECT_EQ(a.ty, b.ty);
    EXPECT_EQ(a.tz, b.tz);
    EXPECT_EQ(a.k, b.k);
    EXPECT_EQ(a.a, b.a);
}

struct ExrChannel {
    std::string name;
    Imf::PixelType type = Imf::FLOAT;
    std::vector<float> values;  // w * h, row 0 top
};

// Writes an EXR by hand: channels of any type, a data window at `origin`, optionally tiled.
void writeRawExr(const fs::path& p, int w, int h, const std::vector<ExrChannel>& channels, Imath::V2i origin = {0, 0},
                 bool tiled = false, const std::string& projection = "") {
    const Imath::Box2i dw(origin, origin + Imath::V2i(w - 1, h - 1));
    Imf::Header header(Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(w - 1, h - 1)), dw);
    std::vector<std::vector<half>> halves;
    std::vector<std::vector<unsigned>> uints;
    halves.reserve(channels.size());
    uints.reserve(channels.size());
    Imf::FrameBuffer fb;
    for (const ExrChannel& c : channels) {
        header.channels().insert(c.name, Imf::Channel(c.type));
        void* base = nullptr;
        if (c.type == Imf::HALF) {
            halves.emplace_back(c.values.begin(), c.values.end());
            base = halves.back().data();
        } else if (c.type == Imf::UINT) {
            auto& u = uints.emplace_back();
            for (float v : c.values) {
                u.push_back(static_cast<unsigned>(v));
            }
            base = u.data();
        } else {
            base = const_cast<float*>(c.values.data());
        }
        fb.insert(c.name, Imf::Slice::Make(c.type, base, dw));
    }
    if (!projection.empty()) {
        header.insert("primshade:projection", Imf::StringAttribute(projection));
    }
    if (tiled) {
        header.setTileDescription(Imf::TileDescription(5, 3, Imf::ONE_LEVEL));
        Imf::TiledOutputFile out(p.c_str(), header);
        out.setFrameBuffer(fb);
        out.writeTiles(0, out.numXTiles() - 1, 0, out.numYTiles() - 1);
    } else {
        Imf::OutputFile out(p.c_str(), header);
        out.setFrameBuffer(fb);
        out.writePixels(h);
    }
}

std::vector<ExrChannel> normalChannels(const image::GBuffer& g, Imf::PixelType type) {
    return {{"N.X", type, g.nx}, {"N.Y", type, g.ny}, {"N.Z", type, g.nz}};
}

Mat4d testMatrix(double s) {
    Mat4d m{};
    for (std::size_t r = 0; r < 4; ++r) {
        for (std::size_t c = 0; c < 4; ++c) {
            m[r][c] = s * static_cast<double>(r * 4 + c) - 0.5;  // exact in float
        }
    }
    return m;
}

// ---- round trips ----------------------------------------------------------------------

TEST(GBufferIo, ExrRoundTripWithAttributes) {
    TempDir dir;
    image::GBuffer g = makeGBuffer(37, 23);
    g.worldToCamera = testMatrix(0.25);
    g.objectToWorld = testMatrix(2.0);
    g.projection = Projection::Perspective;
    g.depthRange = std::array<double, 2>{0.5, 12.25};
    image::writeGBufferExr(dir / "g.exr", g);
    const image::GBuffer back = image::readGBuffer(dir / "g.exr");
    expectSamePlanes(back, g);
    EXPECT_EQ(back.worldToCamera, g.worldToCamera);
    EXPECT_EQ(back.objectToWorld, g.objectToWorld);
    EXPECT_EQ(back.projection, g.projection);
    EXPECT_EQ(back.depthRange, g.depthRange);

    g.projection = Projection::Orthographic;
    image::writeGBufferExr(dir / "o.exr", g, image::ExrWriteOptions{image::ExrCompression::Zip});
    EXPECT_EQ(image::readGBuffer(dir / "o.exr").projection, Projection::Orthographic);
}

TEST(GBufferIo, ExrRoundTripMinimal) {
    TempDir dir;
    image::GBuffer g = makeGBuffer(8, 6);
    g.px.clear(), g.py.clear(), g.pz.clear(), g.tx.clear(), g.ty.clear(), g.tz.clear(), g.k.clear(), g.a.clear();
    image::writeGBufferExr(dir / "n.exr", g);
    const image::GBuffer back = image::readGBuffer(dir / "n.exr");
    expectSamePlanes(back, g);
    EXPECT_FALSE(back.hasCoverage());  // an absent A stays absent
    EXPECT_FALSE(back.worldToCamera || back.objectToWorld || back.projection || back.depthRange);
    EXPECT_FALSE(back.isPerspective());
    EXPECT_EQ(image::coverageAt(back, 4 * 8 + 4), 1.0f);  // centre: |N| > 0.5
    EXPECT_EQ(image::coverageAt(back, 0), 0.0f);          // corner: N = 0
    EXPECT_TRUE(image::isCovered(back, 4 * 8 + 4));
    EXPECT_FALSE(image::isCovered(back, 0));
}

TEST(GBufferIo, PfmFolderRoundTrip) {
    TempDir dir;
    const image::GBuffer g = makeGBuffer(41, 19);
    image::writeGBufferPfm(dir / "gb", g);
    for (const char* f : {"normal.pfm", "position.pfm", "tangent.pfm", "curvature.pfm", "coverage.pfm"}) {
        EXPECT_TRUE(fs::exists(dir / "gb" / f)) << f;
    }
    EXPECT_EQ(readBytes(dir / "gb" / "curvature.pfm").substr(0, 2), "Pf");
    EXPECT_EQ(readBytes(dir / "gb" / "position.pfm").substr(0, 2), "PF");
    const image::GBuffer back = image::readGBuffer(dir / "gb");
    expectSamePlanes(back, g);
    EXPECT_TRUE(back.isPerspective());

    // Rewriting with fewer planes leaves no stale files behind.
    image::GBuffer fewer = g;
    fewer.tx.clear(), fewer.ty.clear(), fewer.tz.clear(), fewer.a.clear();
    image::writeGBufferPfm(dir / "gb", fewer);
    EXPECT_FALSE(fs::exists(dir / "gb" / "tangent.pfm"));
    EXPECT_FALSE(fs::exists(dir / "gb" / "coverage.pfm"));
    expectSamePlanes(image::readGBuffer(dir / "gb"), fewer);
    for (const auto& e : fs::directory_iterator(dir / "gb")) {
        EXPECT_EQ(e.path().extension(), ".pfm") << "left a temporary: " << e.path();
    }
}

TEST(GBufferIo, PfmFolderRowOrderAndBigEndian) {
    TempDir dir;
    fs::create_directories(dir / "gb");
    // normal.pfm written by hand, big endian: file row 0 (bottom) has N = (0,0,1), file row
    // 1 (top) has N = (1,0,0).
    auto be = [](float v) {
        std::uint32_t u = __builtin_bswap32(std::bit_cast<std::uint32_t>(v));
        std::string s(4, '\0');
        std::memcpy(s.data(), &u, 4);
        return s;
    };
    std::string bytes = "PF\n1 2\n1\n";
    bytes += be(0) + be(0) + be(1);
    bytes += be(1) + be(0) + be(0);
    writeBytes(dir / "gb" / "normal.pfm", bytes);
    const image::GBuffer g = image::readGBuffer(dir / "gb");
    ASSERT_EQ(g.width, 1);
    ASSERT_EQ(g.height, 2);
    EXPECT_EQ(g.nx[0], 1.0f);  // row 0 = top = last in the file
    EXPECT_EQ(g.nz[1], 1.0f);
    EXPECT_FALSE(g.hasPosition());
}

// ---- OpenEXR variants -----------------------------------------------------------------

TEST(GBufferIo, ExrHalfChannelsReadAsFloat) {
    TempDir dir;
    const image::GBuffer g = makeGBuffer(16, 9);
    std::vector<ExrChannel> ch = normalChannels(g, Imf::HALF);
    ch.push_back({"P.X", Imf::HALF, g.px});
    ch.push_back({"P.Y", Imf::FLOAT, g.py});  // mixed types are fine
    ch.push_back({"P.Z", Imf::HALF, g.pz});
    ch.push_back({"K", Imf::HALF, g.k});
    ch.push_back({"A", Imf::HALF, g.a});
    ch.push_back({"RGB.R", Imf::UINT, g.a});  // unknown channels are ignored, even UINT
    writeRawExr(dir / "h.exr", 16, 9, ch);
    const image::GBuffer back = image::readGBuffer(dir / "h.exr");
    EXPECT_EQ(back.nx, g.nx);
    EXPECT_EQ(back.nz, g.nz);
    EXPECT_EQ(back.px, g.px);
    EXPECT_EQ(back.py, g.py);
    EXPECT_EQ(back.pz, g.pz);
    EXPECT_EQ(back.k, g.k);
    EXPECT_EQ(back.a, g.a);
    EXPECT_FALSE(back.hasTangent());
}

TEST(GBufferIo, ExrTiledWithDataWindowOffset) {
    TempDir dir;
    const image::GBuffer g = makeGBuffer(17, 11);
    std::vector<ExrChannel> ch = normalChannels(g, Imf::FLOAT);
    ch.push_back({"A", Imf::FLOAT, g.a});
    writeRawExr(dir / "t.exr", 17, 11, ch, Imath::V2i(-7, 30), true);
    const image::GBuffer back = image::readGBuffer(dir / "t.exr");
    EXPECT_EQ(back.width, 17);
    EXPECT_EQ(back.height, 11);
    EXPECT_EQ(back.nx, g.nx);
    EXPECT_EQ(back.ny, g.ny);
    EXPECT_EQ(back.a, g.a);
}

TEST(GBufferIo, ExrScanlineDataWindowOffset) {
    TempDir dir;
    const image::GBuffer g = makeGBuffer(12, 10);
    writeRawExr(dir / "o.exr", 12, 10, normalChannels(g, Imf::FLOAT), Imath::V2i(100, 2000));
    const image::GBuffer back = image::readGBuffer(dir / "o.exr");
    EXPECT_EQ(back.width, 12);
    EXPECT_EQ(back.height, 10);
    EXPECT_EQ(back.nx, g.nx);  // the data window's first pixel is pixel (0, 0)
    EXPECT_EQ(back.ny, g.ny);
}

// ---- rejected OpenEXR files -----------------------------------------------------------

TEST(GBufferIo, ExrMultipartRejected) {
    TempDir dir;
    writeTwoPartExr(dir / "m.exr");
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "m.exr"),
                          "m.exr: OpenEXR file has 2 parts, a G-buffer has exactly one");
}

TEST(GBufferIo, ExrMissingOrPartialChannels) {
    TempDir dir;
    const image::GBuffer g = makeGBuffer(6, 5);
    writeRawExr(dir / "n.exr", 6, 5, {{"N.X", Imf::FLOAT, g.nx}, {"N.Y", Imf::FLOAT, g.ny}});
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "n.exr"), "n.exr: no normal: channel N.Z missing");
    writeRawExr(dir / "rgb.exr", 6, 5, {{"R", Imf::FLOAT, g.nx}, {"G", Imf::FLOAT, g.ny}, {"B", Imf::FLOAT, g.nz}});
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "rgb.exr"), "channels N.X N.Y N.Z missing");

    std::vector<ExrChannel> ch = normalChannels(g, Imf::FLOAT);
    ch.push_back({"P.X", Imf::FLOAT, g.px});
    ch.push_back({"P.Z", Imf::FLOAT, g.pz});
    writeRawExr(dir / "p.exr", 6, 5, ch);
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "p.exr"),
                          "partial position: has P.X P.Z, needs P.X P.Y P.Z or none");

    ch = normalChannels(g, Imf::FLOAT);
    ch.push_back({"T.Y", Imf::HALF, g.ty});
    writeRawExr(dir / "t.exr", 6, 5, ch);
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "t.exr"), "partial tangent");

    ch = normalChannels(g, Imf::FLOAT);
    ch[1].type = Imf::UINT;
    writeRawExr(dir / "u.exr", 6, 5, ch);
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "u.exr"), "channel N.Y is UINT, expected HALF or FLOAT");
}

TEST(GBufferIo, ExrBadAttributes) {
    TempDir dir;
    const image::GBuffer g = makeGBuffer(6, 5);
    writeRawExr(dir / "f.exr", 6, 5, normalChannels(g, Imf::FLOAT), {0, 0}, false, "fisheye");
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "f.exr"),
                          "primshade:projection is \"fisheye\", expected \"perspective\" or \"orthographic\"");
    writeRawExr(dir / "p.exr", 6, 5, normalChannels(g, Imf::FLOAT), {0, 0}, false, "perspective");
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "p.exr"), "projection is perspective but there is no position");
}

TEST(GBufferIo, ExrTruncatedFilesNeverCrash) {
    TempDir dir;
    const image::GBuffer g = makeGBuffer(64, 48);
    for (image::ExrCompression c : {image::ExrCompression::None, image::ExrCompression::Zip}) {
        image::writeGBufferExr(dir / "full.exr", g, image::ExrWriteOptions{c});
        const std::string bytes = readBytes(dir / "full.exr");
        for (std::size_t len : {std::size_t{0}, std::size_t{3}, std::size_t{40}, std::size_t{300}, bytes.size() / 4,
                                bytes.size() / 2, bytes.size() - 100, bytes.size() - 1}) {
            writeBytes(dir / "cut.exr", bytes.substr(0, len));
            const std::string message = test::errorOf([&] { image::readGBuffer(dir / "cut.exr"); });
            EXPECT_NE(message.find("cut.exr: "), std::string::npos) << len << ": " << message;
        }
    }
    writeBytes(dir / "garbage.exr", std::string(5000, 'x'));
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "garbage.exr"), "garbage.exr: cannot read OpenEXR: ");
    writeBytes(dir / "empty.exr", "");
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "empty.exr"), "empty.exr: cannot read OpenEXR: ");
}

TEST(GBufferIo, ExrAbsurdDataWindowFailsBeforeReadingPixels) {
    TempDir dir;
    // A header that claims 100000 x 20 (over the side limit) and holds almost no pixels.
    {
        Imf::Header header(Imath::Box2i({0, 0}, {99999, 19}), Imath::Box2i({0, 0}, {99999, 19}));
        for (const char* c : {"N.X", "N.Y", "N.Z"}) {
            header.channels().insert(c, Imf::Channel(Imf::HALF));
        }
        Imf::OutputFile out((dir / "big.exr").c_str(), header);  // no pixels written
    }
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "big.exr"), "100000x20 pixels, more than the limit of 16384 a side");
}

// ---- rejected PFM folders -------------------------------------------------------------

TEST(GBufferIo, PfmFolderErrors) {
    TempDir dir;
    fs::create_directories(dir / "empty");
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "empty"), "empty: no normal.pfm");

    const image::GBuffer g = makeGBuffer(4, 3);
    image::writeGBufferPfm(dir / "gb", g);
    const image::GBuffer other = makeGBuffer(4, 4);
    image::writeGBufferPfm(dir / "other", other);
    fs::copy_file(dir / "other" / "position.pfm", dir / "gb" / "position.pfm", fs::copy_options::overwrite_existing);
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "gb"), "position.pfm is 4x4 but normal.pfm is 4x3");

    image::writeGBufferPfm(dir / "gb", g);
    fs::copy_file(dir / "gb" / "tangent.pfm", dir / "gb" / "curvature.pfm", fs::copy_options::overwrite_existing);
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "gb"), "curvature.pfm: has 3 channels (PF), expected 1 (Pf)");

    image::writeGBufferPfm(dir / "gb", g);
    fs::copy_file(dir / "gb" / "coverage.pfm", dir / "gb" / "normal.pfm", fs::copy_options::overwrite_existing);
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "gb"), "normal.pfm: has 1 channel (Pf), expected 3 (PF)");

    image::writeGBufferPfm(dir / "gb", g);
    writeBytes(dir / "gb" / "tangent.pfm", "PF\n4 3\n-1\n" + std::string(10, '\0'));
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "gb"), "tangent.pfm: truncated");

    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "nothing"), "nothing: no such file or folder");
    writeBytes(dir / "g.txt", "hello");
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "g.txt"), "not a G-buffer");
}

// ---- value checks ---------------------------------------------------------------------

TEST(GBufferIo, NaNInCoveredPixelIsAnErrorNamingIt) {
    TempDir dir;
    image::GBuffer g = makeGBuffer(16, 16);
    const std::size_t i = 7 * 16 + 9;  // covered: inside the disc
    ASSERT_EQ(g.a[i], 1.0f);
    g.ty[i] = kNaN;
    image::writeGBufferExr(dir / "t.exr", g);
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "t.exr"),
                          "t.exr: pixel (9, 7): tangent T = (1, nan, 0) is not finite");
    g.ty[i] = 0.0f;
    g.nx[i] = std::numeric_limits<float>::infinity();
    image::writeGBufferPfm(dir / "gb", g);
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "gb"), "pixel (9, 7): normal N = (inf, ");
    g.nx[i] = 0.0f;
    g.k[i + 1] = kNaN;
    image::writeGBufferExr(dir / "k.exr", g);
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "k.exr"), "pixel (10, 7): curvature K = nan");
    g.k[i + 1] = 0.0f;
    g.pz[i + 2] = -kNaN;
    image::writeGBufferExr(dir / "p.exr", g);
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "p.exr"), "pixel (11, 7): position P");
}

TEST(GBufferIo, NaNInUncoveredPixelsIsIgnored) {
    TempDir dir;
    image::GBuffer g = makeGBuffer(16, 16);
    ASSERT_EQ(g.a[0], 0.0f);
    for (auto* plane : {&g.nx, &g.px, &g.tz, &g.k}) {
        (*plane)[0] = kNaN;
    }
    image::writeGBufferExr(dir / "a.exr", g);
    EXPECT_NO_THROW(image::readGBuffer(dir / "a.exr"));
    // Without a coverage plane a NaN normal is background (|N| > 0.5 is false).
    g.a.clear();
    image::writeGBufferPfm(dir / "gb", g);
    EXPECT_TRUE(std::isnan(image::readGBuffer(dir / "gb").nx[0]));
    // A > 0 with |N| = 0 is uncovered too (SPEC §4).
    g = makeGBuffer(16, 16);
    g.a[0] = 1.0f;
    g.px[0] = kNaN;
    image::writeGBufferExr(dir / "b.exr", g);
    EXPECT_NO_THROW(image::readGBuffer(dir / "b.exr"));
}

TEST(GBufferIo, CoverageOutsideZeroOneIsAnError) {
    TempDir dir;
    image::GBuffer g = makeGBuffer(8, 8);
    g.a[3] = 1.5f;
    image::writeGBufferExr(dir / "a.exr", g);
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "a.exr"), "pixel (3, 0): coverage A = 1.5 is outside [0, 1]");
    g.a[3] = -0.25f;
    image::writeGBufferPfm(dir / "gb", g);
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "gb"), "coverage A = -0.25 is outside [0, 1]");
    g.a[3] = kNaN;
    image::writeGBufferPfm(dir / "gb", g);
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "gb"), "coverage A = nan is outside [0, 1]");
}

TEST(GBufferIo, PositionAtCameraInPerspectiveIsAnError) {
    TempDir dir;
    image::GBuffer g = makeGBuffer(16, 16);
    const std::size_t i = 8 * 16 + 8;
    g.px[i] = g.py[i] = g.pz[i] = 0.0f;
    image::writeGBufferPfm(dir / "gb", g);  // P present: perspective
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "gb"), "pixel (8, 8): position P = (0, 0, 0) is at the camera");
    g.pz[i] = 1e-13f;
    image::writeGBufferExr(dir / "p.exr", g);
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "p.exr"), "|P| < 1e-12");
    g.pz[i] = 0.0f;
    g.projection = Projection::Orthographic;  // the header overrides the P rule
    image::writeGBufferExr(dir / "o.exr", g);
    EXPECT_NO_THROW(image::readGBuffer(dir / "o.exr"));
    g.projection.reset();
    g.a[i] = 0.0f;  // uncovered: anything goes
    image::writeGBufferExr(dir / "u.exr", g);
    EXPECT_NO_THROW(image::readGBuffer(dir / "u.exr"));
}

TEST(GBufferIo, WriteRejectsInconsistentGBuffers) {
    TempDir dir;
    image::GBuffer g = makeGBuffer(4, 4);
    g.k.resize(3);
    EXPECT_ERROR_CONTAINS(image::writeGBufferExr(dir / "a.exr", g), "plane K holds 3 values, expected 16");
    g = makeGBuffer(4, 4);
    g.pz.clear();
    EXPECT_ERROR_CONTAINS(image::writeGBufferPfm(dir / "gb", g), "partial position, tangent or albedo");
    EXPECT_ERROR_CONTAINS(image::writeGBufferExr(dir / "b.exr", image::GBuffer{}), "empty");
}

}  // namespace
}  // namespace primshade
