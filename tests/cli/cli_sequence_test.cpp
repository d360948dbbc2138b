// `primshade render --frames`: frame sequences and videos as a user runs them (headless GL:
// label "render").
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <thread>

#include "tests/cli/cli_harness.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;
using namespace clitest;

// A whole PNG ends with its IEND chunk (and its CRC).
bool isWholePng(const fs::path& p) {
    const std::string bytes = slurp(p);
    return bytes.size() > 20 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0 &&
           bytes.compare(bytes.size() - 8, 4, "IEND") == 0;
}

// Frames of a video as ffprobe counts them, or -1 when ffprobe cannot read it.
int videoFrames(const fs::path& p) {
    const fs::path out = p.string() + ".count";
    const std::string cmd =
        "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames "
        "-of default=nokey=1:noprint_wrappers=1 " +
        p.string() + " >" + out.string() + " 2>/dev/null";
    const int status = std::system(cmd.c_str());
    const std::string text = slurp(out);
    fs::remove(out);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || text.empty()) {
        return -1;
    }
    return std::atoi(text.c_str());
}

TEST_F(Cli, FramesWritesExactlyTheFramesAskedNamedAsAsked) {
    const std::string style = " -s " PRIMSHADE_SOURCE_DIR "/styles/default.json";
    const Result r = run("render --size 96x64 --frames 3:6 --fps 4 --turntable 2 --light-orbit 3 -o " +
                         path("f_####.png").string() + style);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(listing(), (std::vector<std::string>{"f_0003.png", "f_0004.png", "f_0005.png", "f_0006.png"}));
    // One line of progress per frame when stderr is not a terminal.
    EXPECT_EQ(lineCount(r.err), 4) << r.err;
    EXPECT_NE(r.err.find("frame 6 (4/4)"), std::string::npos) << r.err;
    // Every run of '#' is the padded number; numbers longer than the run are written in full.
    ASSERT_EQ(run("render --size 96x64 -q --frames 5:5 --fps 4 --turntable 2 --light-orbit 3 -o " +
                  path("a#_b###.png").string() + style)
                  .code,
              0);
    ASSERT_TRUE(fs::exists(path("a5_b005.png")));
    // The same frame alone is the same bytes as inside the run.
    EXPECT_EQ(slurp(path("a5_b005.png")), slurp(path("f_0005.png")));
    // The motions do move: consecutive frames differ.
    EXPECT_NE(slurp(path("f_0004.png")), slurp(path("f_0005.png")));
}

TEST_F(Cli, TurntableAtAWholeTurnIsTheStartAndLightOrbitMatchesATurnedLight) {
    // --turntable 2 at frame 8 of 4 fps (t = 2 s) is one whole turn: the frame-0 picture.
    ASSERT_EQ(run("render --size 80x60 -q --frames 0:0 --fps 4 --turntable 2 -o " + path("t_#.png").string()).code, 0);
    ASSERT_EQ(run("render --size 80x60 -q --frames 8:8 --fps 4 --turntable 2 -o " + path("t_#.png").string()).code, 0);
    EXPECT_EQ(slurp(path("t_0.png")), slurp(path("t_8.png")));
    // A world light at azimuth 20 orbited by 90 degrees (t = 1 of 4 s) is the light at azimuth 110.
    const auto style = [](int az) {
        return R"({"primshade_style": 1, "layers": [{"light": {"azimuth": )" + std::to_string(az) +
               R"(, "elevation": 30, "space": "world"}, "ramp": {"stops": [{"pos": 0, "color": "#ffcc88"}]}}]})";
    };
    write("a20.json", style(20));
    write("a110.json", style(110));
    ASSERT_EQ(run("render --size 80x60 -q --frames 4:4 --fps 4 --light-orbit 4 -o " + path("l_#.png").string() +
                  " -s " + path("a20.json").string())
                  .code,
              0);
    ASSERT_EQ(run("render --size 80x60 -q -o " + path("l110.png").string() + " -s " + path("a110.json").string()).code,
              0);
    ASSERT_EQ(run("render --size 80x60 -q -o " + path("l20.png").string() + " -s " + path("a20.json").string()).code,
              0);
    EXPECT_EQ(slurp(path("l_4.png")), slurp(path("l110.png")));
    EXPECT_NE(slurp(path("l20.png")), slurp(path("l110.png")));
}

TEST_F(Cli, FramesToVideos) {
    const Result mp4 =
        run("render --size 81x61 -q --frames 0:5 --fps 12 --light-orbit 0.5 -o " + path("v.mp4").string());
    ASSERT_EQ(mp4.code, 0) << mp4.err;
    EXPECT_EQ(mp4.err, "");  // --quiet: no progress
    EXPECT_EQ(videoFrames(path("v.mp4")), 6);
    ASSERT_EQ(run("render --size 80x60 -q --frames 0:3 --fps 12 --turntable 1 -o " + path("v.gif").string()).code, 0);
    EXPECT_EQ(videoFrames(path("v.gif")), 4);
    EXPECT_EQ(listing(), (std::vector<std::string>{"v.gif", "v.mp4"}));
}

TEST_F(Cli, TransparentSequencesWarnWhereAlphaIsLost) {
    // A video (and a PFM frame) has no alpha: one warning line, even with --quiet; PNG
    // frames keep alpha and say nothing.
    const std::string wrapped = " -s builtin:wrapped --size 32x24 -q --frames 0:1 --fps 12 -o ";
    const Result mp4 = run("render" + wrapped + path("w.mp4").string());
    ASSERT_EQ(mp4.code, 0) << mp4.err;
    EXPECT_EQ(lineCount(mp4.err), 1) << mp4.err;
    EXPECT_NE(mp4.err.find("w.mp4: videos have no alpha channel"), std::string::npos) << mp4.err;
    const Result pfm = run("render" + wrapped + path("w_#.pfm").string());
    ASSERT_EQ(pfm.code, 0) << pfm.err;
    EXPECT_EQ(lineCount(pfm.err), 1) << pfm.err;
    EXPECT_NE(pfm.err.find("PFM has no alpha channel"), std::string::npos) << pfm.err;
    const Result png = run("render" + wrapped + path("w_#.png").string());
    ASSERT_EQ(png.code, 0) << png.err;
    EXPECT_EQ(png.err, "");
    const Result opaque = run("render -s builtin:comic --size 32x24 -q --frames 0:1 -o " + path("c.mp4").string());
    ASSERT_EQ(opaque.code, 0) << opaque.err;
    EXPECT_EQ(opaque.err, "");
}

TEST_F(Cli, ASequenceThatCannotWriteNamesTheUsersFile) {
    // The frame is written on the writer thread; its error ends the run as a still's would:
    // one line naming the frame's own name (never the temporary), exit 1, nothing left.
    if (::geteuid() == 0) {
        // root writes into a read-only folder: a folder in the frame's place stops it.
        fs::create_directories(path("x_1.png"));
        const Result r = run("render --size 16x16 -q --frames 0:2 -o " + path("x_#.png").string());
        EXPECT_EQ(r.code, 1) << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
        EXPECT_NE(r.err.find(path("x_1.png").string()), std::string::npos) << r.err;
        EXPECT_EQ(r.err.find(".tmp"), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(path("x_2.png")));
        fs::remove(path("x_1.png"));
        fs::remove(path("x_0.png"));
    } else {
        fs::create_directories(path("ro"));
        fs::permissions(path("ro"), fs::perms::owner_read | fs::perms::owner_exec);
        const Result r = run("render --size 16x16 -q --frames 0:2 -o " + path("ro").string() + "/x_#.png");
        fs::permissions(path("ro"), fs::perms::owner_all);
        EXPECT_EQ(r.code, 1) << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
        EXPECT_NE(r.err.find("x_0.png"), std::string::npos) << r.err;
        EXPECT_EQ(r.err.find(".tmp"), std::string::npos) << r.err;
        EXPECT_TRUE(fs::is_empty(path("ro")));
        fs::remove(path("ro"));
    }
    EXPECT_EQ(listing(), std::vector<std::string>{});
}

TEST_F(Cli, SequenceMisuseAndMissingFfmpeg) {
    for (const std::string& args :
         {std::string("--frames 0:3 -o ") + path("a.png").string(), "--frames 3:1 -o " + path("a_#.png").string(),
          "--frames 0:x -o " + path("a_#.png").string(), "-o " + path("a_#.png").string(),
          "-o " + path("a.mp4").string(), "--frames 0:1 --time 1 -o " + path("a_#.png").string(),
          "--frames 0:1 --fps 0 -o " + path("a_#.png").string(), "--frames 0:1 -o " + path("d#").string() + "/a_#.png",
          "--frames 0:1 -o " + path("a_#.mp4").string(),
          "--frames 0:1 --aov-dir " + path("aov").string() + " -o " + path("a_#.png").string(),
          "--frames 0:1 --turntable -1 -o " + path("a_#.png").string()}) {
        const Result r = run("render --size 16x16 " + args);
        EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << args << "\n" << r.err;
    }
    const std::string cmd = "PRIMSHADE_FFMPEG=/nonexistent/ffmpeg " + std::string(PRIMSHADE_CLI) +
                            " render --size 16x16 --frames 0:1 -o " + path("b.mp4").string() + " 2>" +
                            path("err.txt").string();
    const int status = std::system(cmd.c_str());
    EXPECT_EQ(WEXITSTATUS(status), 1);
    const std::string err = slurp(path("err.txt"));
    EXPECT_EQ(lineCount(err), 1) << err;
    EXPECT_NE(err.find("ffmpeg"), std::string::npos) << err;
    fs::remove(path("err.txt"));
    EXPECT_EQ(listing(), std::vector<std::string>{});
}

TEST_F(Cli, AnimatedFilesPlayOnTheFramesClockAndFileCamerasLook) {
    const std::string dae = " /usr/share/assimp/models/Collada/box_nested_animation.dae";
    ASSERT_EQ(run("render" + dae + " --size 80x60 -q --frames 0:2 --fps 2 -o " + path("b_#.png").string()).code, 0);
    ASSERT_EQ(run("render" + dae + " --size 80x60 -q --frames 1:1 --fps 2 -o " + path("one_#.png").string()).code, 0);
    EXPECT_EQ(slurp(path("one_1.png")), slurp(path("b_1.png")));  // alone = in the run
    EXPECT_NE(slurp(path("b_0.png")), slurp(path("b_1.png")));    // the box moves
    // --time poses a single frame the same way (frame 1 at 2 fps is 0.5 s).
    ASSERT_EQ(run("render" + dae + " --size 80x60 -q --time 0.5 -o " + path("t.png").string()).code, 0);
    EXPECT_EQ(slurp(path("t.png")), slurp(path("b_1.png")));
    const std::string fbx = " /usr/share/assimp/models/FBX/animation_with_skeleton.fbx";
    ASSERT_EQ(run("render" + fbx + " --size 80x60 -q --camera-from-file -o " + path("c.png").string()).code, 0);
    ASSERT_EQ(run("render" + fbx + " --size 80x60 -q -o " + path("o.png").string()).code, 0);
    EXPECT_NE(slurp(path("c.png")), slurp(path("o.png")));
    const Result none = run("render --size 80x60 --camera-from-file -o " + path("n.png").string());
    EXPECT_EQ(none.code, 1);
    EXPECT_NE(none.err.find("has no camera"), std::string::npos) << none.err;
    EXPECT_EQ(run("render" + fbx + " --camera-from-file --turntable 2 -o " + path("n.png").string()).code, 2);
}

// Starts primshade with `args` (stdout and stderr to files in `dir`) and returns its pid.
pid_t spawn(const std::vector<std::string>& args, const fs::path& dir) {
    const pid_t pid = ::fork();
    if (pid == 0) {
        const std::string out = (dir / "stdout.txt").string(), err = (dir / "stderr.txt").string();
        if (std::freopen(out.c_str(), "w", stdout) == nullptr || std::freopen(err.c_str(), "w", stderr) == nullptr) {
            ::_exit(127);
        }
        std::vector<char*> argv;
        std::string program = PRIMSHADE_CLI;
        argv.push_back(program.data());
        std::vector<std::string> copy = args;
        for (std::string& a : copy) {
            argv.push_back(a.data());
        }
        argv.push_back(nullptr);
        ::execv(program.c_str(), argv.data());
        ::_exit(127);
    }
    return pid;
}

// Sends `sig` once `ready` holds (or after 60 s), and returns the exit status.
template <typename Ready>
int interruptWhen(pid_t pid, int sig, Ready ready) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!ready() && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ::kill(pid, sig);
    int status = 0;
    ::waitpid(pid, &status, 0);
    return status;
}

TEST_F(Cli, InterruptLeavesOnlyWholeFrames) {
    const fs::path frames = path("frames");
    fs::create_directories(frames);
    const pid_t pid = spawn({"render", "--size", "160x120", "--frames", "0:500", "--fps", "24", "--turntable", "4",
                             "-o", (frames / "f_###.png").string()},
                            dir_);
    const int status = interruptWhen(pid, SIGINT, [&] { return fs::exists(frames / "f_002.png"); });
    ASSERT_TRUE(WIFEXITED(status)) << "primshade died of signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT);
    const std::string err = slurp(path("stderr.txt"));
    EXPECT_NE(err.find("interrupted after"), std::string::npos) << err;
    int count = 0;
    for (const auto& e : fs::directory_iterator(frames)) {
        const std::string name = e.path().filename().string();
        EXPECT_EQ(name.size(), 9u) << name;  // f_NNN.png: no temporary left behind
        EXPECT_EQ(name.rfind("f_", 0), 0u) << name;
        EXPECT_TRUE(isWholePng(e.path())) << name;
        ++count;
    }
    EXPECT_GE(count, 3);
    EXPECT_LT(count, 501);
    // The frames are consecutive from the first.
    for (int i = 0; i < count; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "f_%03d.png", i);
        EXPECT_TRUE(fs::exists(frames / name)) << name;
    }
}

TEST_F(Cli, InterruptLeavesAPlayableOrNoVideo) {
    for (const int sig : {SIGINT, SIGTERM}) {
        const fs::path video = path(sig == SIGINT ? "int.mp4" : "term.mp4");
        fs::remove(path("stderr.txt"));
        const pid_t pid = spawn(
            {"render", "--size", "96x64", "--frames", "0:500", "--fps", "24", "--turntable", "4", "-o", video.string()},
            dir_);
        // Interrupt once frames are being encoded (progress lines on stderr).
        const int status = interruptWhen(pid, sig, [&] { return lineCount(slurp(path("stderr.txt"))) >= 3; });
        ASSERT_TRUE(WIFEXITED(status)) << "primshade died of signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
        EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
        if (fs::exists(video)) {
            const int n = videoFrames(video);
            EXPECT_GE(n, 3);
            EXPECT_LT(n, 501);
        }
        for (const auto& e : fs::directory_iterator(dir_)) {
            const std::string name = e.path().filename().string();
            EXPECT_TRUE(name.find(".tmp") == std::string::npos) << name;
        }
    }
}

}  // namespace
}  // namespace primshade
