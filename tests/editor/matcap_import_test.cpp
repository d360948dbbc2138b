// File > Import MatCap without a window (editor/matcap_import.hpp): a MatCap baked from a
// known style is fitted on the worker thread while the caller polls, and opens as a new
// untitled document with unsaved changes that reproduces it (one undo step); cancel leaves
// the document as it was; a file that is no MatCap is an error before anything starts.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "primshade/core/error.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/editor/document.hpp"
#include "primshade/editor/matcap_import.hpp"
#include "primshade/fit/matcap.hpp"
#include "primshade/image/image.hpp"

namespace fs = std::filesystem;
using namespace primshade;
using namespace primshade::editor;

namespace {

fs::path tempDir(const std::string& name) {
    const fs::path d = fs::path(testing::TempDir()) / ("primshade_matcap_import_" + name);
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

// A toon MatCap: a hard key over a dark base and a small highlight (α = 1).
Style toonStyle() {
    Style st;
    st.base = Color{0.15, 0.1, 0.25};
    Layer key;
    key.name = "key";
    key.light.space = LightSpace::View;
    key.light.direction = normalized(Vec3d{0.3, 0.5, 0.8});
    key.cutoff = Param{70.0};
    key.falloff = Param{70.0};
    key.ramp = Ramp{{RampStop{0, Color{0.9, 0.6, 0.3}, 1}}};
    Layer spot = key;
    spot.name = "spot";
    spot.specularity = Param{1.0};
    spot.cutoff = Param{20.0};
    spot.falloff = Param{20.0};
    spot.ramp = Ramp{{RampStop{0, Color{1, 1, 0.95}, 1}}};
    st.layers = {key, spot};
    return st;
}

fs::path bakeToon(const fs::path& dir, int size) {
    const fs::path file = dir / "toon.png";
    image::writePng(file, fit::bakeMatcap(toonStyle(), size).display());
    return file;
}

// Polls as the editor does (once a frame) until the fit is done; fails after a minute.
void pollUntilDone(const MatcapImport& job) {
    const auto start = std::chrono::steady_clock::now();
    while (job.running()) {
        ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::minutes(1)) << "the fit never ended";
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
}

}  // namespace

TEST(MatcapImport, FitsInTheBackgroundAndOpensAsAnUntitledUnsavedDocument) {
    const fs::path dir = tempDir("fit");
    const fs::path file = bakeToon(dir, 96);
    Document doc;
    saveStyle(doc.style(), dir / "before.json");
    doc.open(dir / "before.json");
    const Style before = doc.style();
    ASSERT_FALSE(doc.dirty());

    MatcapImport job;
    EXPECT_EQ(job.state(), MatcapImport::State::Idle);
    job.start(file, {4, 96});
    EXPECT_EQ(job.state(), MatcapImport::State::Running);  // start returns at once
    EXPECT_THROW(job.start(file, {4, 96}), Error);         // one fit at a time
    EXPECT_THROW(job.apply(doc), Error);                   // not before it ends
    double last = 0;
    bool monotone = true;
    const auto start = std::chrono::steady_clock::now();
    while (job.running()) {
        ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::minutes(1));
        const double f = job.progress();
        monotone = monotone && f >= last;
        last = f;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    EXPECT_TRUE(monotone);
    ASSERT_EQ(job.state(), MatcapImport::State::Finished);
    EXPECT_DOUBLE_EQ(job.progress(), 1.0);
    EXPECT_EQ(doc.style(), before);  // nothing changes until apply

    const std::string message = job.apply(doc);
    EXPECT_EQ(job.state(), MatcapImport::State::Idle);
    EXPECT_EQ(message.rfind("imported toon.png: ", 0), 0u) << message;
    EXPECT_NE(message.find("reproduction ΔE_OK mean"), std::string::npos) << message;
    EXPECT_TRUE(doc.untitled());
    EXPECT_TRUE(doc.dirty());  // never saved: Save asks for a name, quitting asks first
    EXPECT_EQ(doc.style().name, "toon (fitted MatCap)");
    ASSERT_FALSE(doc.style().layers.empty());
    for (const Layer& L : doc.style().layers) {
        EXPECT_NE(L.description.find("moves with the"), std::string::npos) << L.name;
    }
    // The document's style reproduces the MatCap (the fit's own bar: mean ΔE_OK <= 1).
    const fit::DiscError err =
        fit::discError(fit::bakeMatcap(toonStyle(), 96).display(), fit::bakeMatcap(doc.style(), 96).display());
    EXPECT_LE(err.mean, 1.0);
    // One undo step brings the style that was open back.
    ASSERT_TRUE(doc.undo());
    EXPECT_EQ(doc.style(), before);
    // A second import may start once the first was applied.
    job.start(file, {1, 64});
    pollUntilDone(job);
    EXPECT_EQ(job.state(), MatcapImport::State::Finished);
}

TEST(MatcapImport, CancelStopsTheFitAndChangesNothing) {
    const fs::path dir = tempDir("cancel");
    const fs::path file = bakeToon(dir, 256);
    Document doc;
    const Style before = doc.style();
    MatcapImport job;
    job.start(file, {6, 256});
    // Cancel once it is under way (the fit checks the flag between its steps).
    const auto start = std::chrono::steady_clock::now();
    while (job.running() && job.progress() <= 0.0) {
        ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::minutes(1));
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    const auto cancelled = std::chrono::steady_clock::now();
    job.cancel();
    pollUntilDone(job);
    // It stops promptly, not at the end of the fit (generous: the VM is shared).
    EXPECT_LT(std::chrono::steady_clock::now() - cancelled, std::chrono::seconds(3));
    ASSERT_EQ(job.state(), MatcapImport::State::Cancelled);
    EXPECT_EQ(job.apply(doc), "import of toon.png cancelled: nothing changed");
    EXPECT_EQ(doc.style(), before);
    EXPECT_FALSE(doc.dirty());
    EXPECT_EQ(job.state(), MatcapImport::State::Idle);
}

TEST(MatcapImport, ANonMatcapIsAnErrorBeforeAnythingStarts) {
    const fs::path dir = tempDir("bad");
    image::ImageF wide(80, 40, 3);
    image::writePng(dir / "wide.png", wide);
    image::ImageF black(64, 64, 3);
    image::writePng(dir / "black.png", black);
    MatcapImport job;
    const auto message = [&](const fs::path& p, MatcapImportSettings s = {}) {
        try {
            job.start(p, s);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("started");
    };
    EXPECT_NE(message(dir / "wide.png").find("not square"), std::string::npos);
    EXPECT_NE(message(dir / "black.png").find("all black"), std::string::npos);
    EXPECT_NE(message(dir / "missing.png").find("missing.png"), std::string::npos);
    EXPECT_NE(message(dir / "black.png", {0, 256}).find("layers 0"), std::string::npos);
    EXPECT_EQ(job.state(), MatcapImport::State::Idle);
    Document doc;
    EXPECT_THROW(job.apply(doc), Error);  // nothing to apply
}

TEST(MatcapImport, DestroyingARunningImportCancelsIt) {
    const fs::path dir = tempDir("destroy");
    const fs::path file = bakeToon(dir, 256);
    const auto start = std::chrono::steady_clock::now();
    {
        MatcapImport job;
        job.start(file, {6, 256});
    }  // the editor quits while it fits: the destructor stops and joins the thread
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}
