// `primshade fit` and `primshade bake matcap` end to end: outputs, warnings, bad input,
// Ctrl+C.

#include <csignal>
#include <limits>

#include <sys/wait.h>
#include <unistd.h>

#include "primshade/core/style_io.hpp"
#include "primshade/image/image.hpp"
#include "tests/cli/cli_harness.hpp"

namespace primshade::clitest {
namespace {

using FitCli = Cli;

image::ImageF flatImage(int w, int h, float v) {
    image::ImageF img(w, h, 3);
    std::fill(img.data.begin(), img.data.end(), v);
    return img;
}

TEST_F(FitCli, BakeWritesTheMatcapAndFitReadsItBack) {
    Result r = run("bake matcap builtin:cel -o " + path("cel.png").string() + " --size 96");
    ASSERT_EQ(r.code, 0) << r.err;
    const image::LoadedImage baked = image::readImage(path("cel.png"));
    EXPECT_EQ(baked.image.width, 96);
    EXPECT_EQ(baked.image.height, 96);
    EXPECT_FALSE(baked.linear);
    r = run("bake matcap builtin:cel -o " + path("cel.exr").string() + " --size 32 -q");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(image::readImage(path("cel.exr")).linear);

    r = run("fit " + path("cel.png").string() + " -o " + path("cel.json").string() + " --size 96 --preview " +
            path("preview.png").string() + " --layers 4");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("wrote "), std::string::npos);
    EXPECT_NE(r.err.find("100%"), std::string::npos) << "the progress on stderr";
    const Style st = loadStyle(path("cel.json"));
    EXPECT_GE(st.layers.size(), 2u);
    EXPECT_LE(st.layers.size(), 4u);
    for (const Layer& L : st.layers) {
        EXPECT_EQ(L.light.space, LightSpace::View);
        EXPECT_FALSE(L.description.empty());
    }
    const image::LoadedImage preview = image::readImage(path("preview.png"));
    EXPECT_EQ(preview.image.width, 7 * 96 + 6 * 4);
    EXPECT_EQ(preview.image.height, 96);
}

TEST_F(FitCli, BakeWarnsPerLayerAboutWhatAMatcapLoses) {
    write("s.json", R"({"primshade_style": 1, "layers": [
        {"name": "key", "light": {"direction": [0, 1, 1], "space": "world"}},
        {"name": "sheen", "light": {"direction": [0, 0, 1], "space": "view"}, "specularity": 1, "anisotropy": 0.5}]})");
    const Result r = run("bake matcap " + path("s.json").string() + " -o " + path("m.png").string() + " --size 32");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("layers[0] 'key': the world-space light"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("layers[1] 'sheen': anisotropy"), std::string::npos) << r.err;
}

TEST_F(FitCli, BadInputIsOneLineAndNoOutput) {
    image::writePng(path("wide.png"), flatImage(80, 60, 0.5f));
    image::writePng(path("flat.png"), flatImage(64, 64, 0.4f));
    image::writePng(path("black.png"), flatImage(64, 64, 0.0f));
    image::writeExr(path("nan.exr"), flatImage(64, 64, std::numeric_limits<float>::quiet_NaN()));
    write("not.png", "not a png");
    struct Case {
        std::string args;
        int code;
        std::string message;
    };
    const std::string out = " -o " + path("out.json").string();
    for (const Case& c : std::vector<Case>{
             {"fit " + path("wide.png").string() + out, 1, "not square"},
             {"fit " + path("flat.png").string() + out, 1, "one flat colour"},
             {"fit " + path("black.png").string() + out, 1, "all black"},
             {"fit " + path("nan.exr").string() + out, 1, "no usable pixel"},
             {"fit " + path("not.png").string() + out, 1, "cannot read PNG"},
             {"fit " + path("missing.png").string() + out, 1, "no such file"},
             {"fit " + path("flat.png").string() + " -o " + path("out.txt").string(), 2, ".json"},
             {"fit " + path("flat.png").string() + out + " --layers 0", 2, "--layers"},
             {"fit " + path("flat.png").string() + out + " --budget -1", 2, "--budget"},
             {"bake matcap builtin:cel -o " + path("m.jpg").string(), 2, ".png"},
         }) {
        const Result r = run(c.args);
        EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.err;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << c.args << "\n" << r.err;
        EXPECT_FALSE(fs::exists(path("out.json")));
    }
}

// A budget spent at once: a valid one-layer style and a warning that says the budget cut it.
TEST_F(FitCli, BudgetCutIsAWarningAndTheStyleIsWritten) {
    ASSERT_EQ(run("bake matcap builtin:cel -o " + path("cel.png").string() + " --size 64 -q").code, 0);
    const Result r =
        run("fit " + path("cel.png").string() + " -o " + path("cel.json").string() + " --size 64 --budget 1e-6 -q");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("warning: " + path("cel.png").string() + ": the time budget"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("cut the fit short: stopped at 1 of up to 6 layers"), std::string::npos) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_EQ(loadStyle(path("cel.json")).layers.size(), 1u);
}

TEST_F(FitCli, InterruptLeavesNoOutput) {
    ASSERT_EQ(run("bake matcap builtin:default -o " + path("m.png").string() + " --size 256 -q").code, 0);
    const std::string matcap = path("m.png").string(), style = path("fit.json").string(),
                      preview = path("p.png").string();
    // stderr through a pipe: the interrupt goes once the progress bar's first line shows
    // that the fit runs (a fixed delay raced the process start on a loaded machine, where
    // SIGINT then arrived before the handler and killed it).
    int err[2];
    ASSERT_EQ(::pipe(err), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        ::close(err[0]);
        ::dup2(err[1], 2);
        ::execl(PRIMSHADE_CLI, PRIMSHADE_CLI, "fit", matcap.c_str(), "-o", style.c_str(), "--preview", preview.c_str(),
                static_cast<char*>(nullptr));
        ::_exit(127);
    }
    ::close(err[1]);
    std::string seen;
    char buf[256];
    while (seen.find("fit:") == std::string::npos) {
        const ssize_t n = ::read(err[0], buf, sizeof buf);
        if (n <= 0) {
            break;  // the child ended (or failed to start): the checks below say how
        }
        seen.append(buf, static_cast<std::size_t>(n));
    }
    ::kill(pid, SIGINT);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ::close(err[0]);
    ASSERT_NE(seen.find("fit:"), std::string::npos) << seen;
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT);
    EXPECT_FALSE(fs::exists(style));
    EXPECT_FALSE(fs::exists(preview));
    EXPECT_EQ(listing(), std::vector<std::string>{"m.png"});
}

}  // namespace
}  // namespace primshade::clitest
