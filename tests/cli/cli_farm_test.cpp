// Sequences past one machine (docs/farm.md): `render --shard I/N`, `--skip-existing`, and
// `submit slurm`'s checks and scripts without a cluster (--dry-run; the generated task
// script run by bash as a task would be). The real cluster: tests/farm.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <set>

#include "tests/cli/cli_harness.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;
using namespace clitest;

// Nanoseconds of a file's last change.
long long mtimeNs(const fs::path& p) {
    struct stat st {};
    if (::stat(p.c_str(), &st) != 0) {
        return -1;
    }
    return static_cast<long long>(st.st_mtim.tv_sec) * 1'000'000'000LL + st.st_mtim.tv_nsec;
}

std::string frameName(const char* pattern, int frame) {
    char buf[64];
    std::snprintf(buf, sizeof buf, pattern, frame);
    return buf;
}

TEST_F(Cli, ShardsRenderTheirChunkNamedAsInTheWholeRange) {
    const std::string args = "render --size 32x24 -q --frames 0:9 --turntable 2 -o ";
    fs::create_directories(path("all"));
    ASSERT_EQ(run(args + path("all/f_####.png").string()).code, 0);
    fs::create_directories(path("parts"));
    // 10 frames in 4 shards: 0-1, 2-4, 5-6, 7-9.
    const std::vector<std::vector<int>> expected = {{0, 1}, {2, 3, 4}, {5, 6}, {7, 8, 9}};
    for (int i = 0; i < 4; ++i) {
        const fs::path folder = path("parts/" + std::to_string(i));
        fs::create_directories(folder);
        const Result r = run(args + (folder / "f_####.png").string() + " --shard " + std::to_string(i) + "/4");
        ASSERT_EQ(r.code, 0) << r.err;
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(folder)) {
            names.push_back(e.path().filename().string());
        }
        std::sort(names.begin(), names.end());
        std::vector<std::string> want;
        for (const int f : expected[static_cast<std::size_t>(i)]) {
            want.push_back(frameName("f_%04d.png", f));
        }
        EXPECT_EQ(names, want) << "shard " << i;
        for (const std::string& n : names) {
            EXPECT_EQ(slurp(folder / n), slurp(path("all") / n)) << n << ": a frame is its number's, in any shard";
        }
    }
}

TEST_F(Cli, SkipExistingRendersOnlyTheMissingFramesAndRemovesTheirLeftovers) {
    const std::string cmd = "render --size 32x24 --frames 0:3 --light-orbit 2 -o " + path("f_##.png").string();
    ASSERT_EQ(run(cmd + " -q").code, 0);
    const std::string frame1 = slurp(path("f_01.png"));
    const long long kept0 = mtimeNs(path("f_00.png"));
    const long long kept3 = mtimeNs(path("f_03.png"));
    fs::remove(path("f_01.png"));
    write("f_02.png", "");                               // empty: not a frame
    write(".f_01.png.primshade-4242-0.tmp", "partial");  // a killed run's temporary of frame 1
    write(".f_03.png.primshade-4242-1.tmp", "partial");  // ... of a frame that is there: kept
    const Result r = run(cmd + " --skip-existing");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("(2 frames at 24 fps, 2 already there,"), std::string::npos) << r.out;
    EXPECT_EQ(lineCount(r.err), 2) << r.err;  // progress of the two frames rendered
    EXPECT_EQ(slurp(path("f_01.png")), frame1);
    EXPECT_GT(fs::file_size(path("f_02.png")), 0u);
    EXPECT_EQ(mtimeNs(path("f_00.png")), kept0);
    EXPECT_EQ(mtimeNs(path("f_03.png")), kept3);
    EXPECT_FALSE(fs::exists(path(".f_01.png.primshade-4242-0.tmp")));
    EXPECT_TRUE(fs::exists(path(".f_03.png.primshade-4242-1.tmp")));
    // Everything there: nothing rendered, no GL context made.
    const Result again = run(cmd + " --skip-existing");
    ASSERT_EQ(again.code, 0) << again.err;
    EXPECT_EQ(again.out, "nothing to render: " + path("f_00.png").string() +
                             " .. f_03.png (4 frames) already there (--skip-existing)\n");
    EXPECT_EQ(again.err, "");
}

TEST_F(Cli, ShardAndSkipExistingMisuse) {
    for (const std::string& args : std::vector<std::string>{
             "--shard 0/2 -o " + path("a.png").string(), "--skip-existing -o " + path("a.png").string(),
             "--frames 0:9 --shard 4/4 -o " + path("a_#.png").string(),
             "--frames 0:9 --shard 1 -o " + path("a_#.png").string(),
             "--frames 0:9 --shard 0/11 -o " + path("a_#.png").string(),
             "--frames 0:9 --shard 0/2 -o " + path("a.mp4").string(),
             "--frames 0:9 --skip-existing -o " + path("a.gif").string()}) {
        const Result r = run("render --size 16x16 " + args);
        EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << args << "\n" << r.err;
    }
    EXPECT_EQ(listing(), std::vector<std::string>{});
}

TEST_F(Cli, SubmitSlurmRefusesBeforeSubmitting) {
    write(
        "style.json",
        R"({"primshade_style": 1, "layers": [{"light": {"azimuth": 20, "elevation": 30}, "ramp": {"stops": [{"pos": 0, "color": "#88aaff"}]}}]})");
    const std::string out = " -o " + path("f_####.png").string();
    const std::string style = " -s " + path("style.json").string();
    // Misuse: exit 2, one line.
    for (const std::string& args : std::vector<std::string>{
             "--dry-run", "--dry-run -- shade x -o y.png", "--dry-run -- render" + out,
             "--dry-run --chunk 7 -- render --frames 0:23" + out,
             "--dry-run -- render --frames 0:23 -o " + path("plain.png").string(),
             "--dry-run -- render --frames 0:23 --shard 0/2" + out,
             "--dry-run --sbatch-arg=mem=2G -- render --frames 0:23" + out,
             "--dry-run --chunk 0 -- render --frames 0:23" + out, "--dry-run -- render --frames 0:23 --bogus" + out}) {
        const Result r = run("submit slurm " + args);
        EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << args << "\n" << r.err;
    }
    const Result divide = run("submit slurm --dry-run --chunk 7 -- render --frames 0:23" + out);
    EXPECT_NE(divide.err.find("--chunk 7 does not divide the 24 frames"), std::string::npos) << divide.err;
    EXPECT_NE(divide.err.find("1, 2, 3, 4, 6, 8, 12, 24"), std::string::npos) << divide.err;
    // What this machine cannot read, or no sbatch: exit 1, one line naming it.
    const auto fails = [&](const std::string& env, const std::string& args, const std::string& named) {
        const std::string cmd =
            env + " " + PRIMSHADE_CLI + " submit slurm " + args + " >/dev/null 2>" + path("err.txt").string();
        const int status = std::system(cmd.c_str());
        const std::string err = slurp(path("err.txt"));
        fs::remove(path("err.txt"));
        EXPECT_EQ(WEXITSTATUS(status), 1) << args << "\n" << err;
        EXPECT_EQ(lineCount(err), 1) << args << "\n" << err;
        EXPECT_NE(err.find(named), std::string::npos) << args << "\n" << err;
    };
    fails("PATH=/nonexistent", "-- render --frames 0:23" + out + style, "sbatch is not on PATH");
    fails("", "--dry-run -- render " + path("missing.obj").string() + " --frames 0:23" + out, "missing.obj");
    fails("", "--dry-run -- render -s " + path("missing.json").string() + " --frames 0:23" + out, "missing.json");
    fails("", "--dry-run -- render --frames 0:23 -o " + path("nofolder/f_#.png").string(), "nofolder");
    EXPECT_EQ(listing(), std::vector<std::string>{"style.json"});
}

TEST_F(Cli, SubmitSlurmSubmitsTheArrayThenTheEncodeJobAfterIt) {
    // A stand-in sbatch on PATH: records its arguments, answers job ids 41 then 42 (or, for
    // the refusing one, sbatch's error).
    fs::create_directories(path("bin"));
    write("bin/sbatch", "#!/bin/sh\necho \"$*\" >>" + path("calls.txt").string() + "\nn=$(wc -l <" +
                            path("calls.txt").string() + ")\necho $((40 + n))\n");
    fs::create_directories(path("refusing"));
    write("refusing/sbatch", "#!/bin/sh\necho 'sbatch: error: invalid partition specified: gpu' >&2\nexit 1\n");
    fs::permissions(path("bin/sbatch"), fs::perms::owner_all);
    fs::permissions(path("refusing/sbatch"), fs::perms::owner_all);
    fs::create_directories(path("out"));
    const std::string submit =
        " " + std::string(PRIMSHADE_CLI) + " submit slurm --chunk 2 -- render --size 16x16 --frames 0:3 -o " +
        path("out/v.gif").string() + " >" + path("stdout.txt").string() + " 2>" + path("stderr.txt").string();
    const int refused = std::system(("PATH=" + path("refusing").string() + ":$PATH" + submit).c_str());
    EXPECT_EQ(WEXITSTATUS(refused), 1);
    std::string why = slurp(path("stderr.txt"));
    if (why.rfind("primshade: warning: on local file systems", 0) == 0) {
        why.erase(0, why.find('\n') + 1);  // /tmp is on no network file system
    }
    EXPECT_EQ(lineCount(why), 1) << why;
    EXPECT_NE(why.find("sbatch refused the render job"), std::string::npos) << why;
    EXPECT_NE(why.find("invalid partition specified: gpu"), std::string::npos) << why;
    EXPECT_TRUE(fs::is_empty(path("out")));  // no scripts, no folders left
    const int status = std::system(("PATH=" + path("bin").string() + ":$PATH" + submit).c_str());
    const std::string out = slurp(path("stdout.txt"));
    ASSERT_EQ(WEXITSTATUS(status), 0) << slurp(path("stderr.txt"));
    const fs::path jobs = path("out/v.frames/slurm");
    EXPECT_NE(out.find("submitted job 41: frames 0:3 of " + path("out/v.frames/v_####.png").string() +
                       " in 2 tasks of 2 frames (array 0-1"),
              std::string::npos)
        << out;
    EXPECT_NE(out.find("submitted job 42: encodes " + path("out/v.gif").string() + " once job 41 succeeded"),
              std::string::npos)
        << out;
    EXPECT_NE(out.find("squeue -j 41,42"), std::string::npos) << out;
    EXPECT_NE(out.find("sacct -j 41,42"), std::string::npos) << out;
    EXPECT_EQ(slurp(path("calls.txt")), "--parsable " + (jobs / "render.sbatch").string() +
                                            "\n--parsable --dependency=afterok:41 --kill-on-invalid-dep=yes " +
                                            (jobs / "encode.sbatch").string() + "\n");
    EXPECT_NE(slurp(jobs / "render.sbatch").find("#SBATCH --array=0-1\n"), std::string::npos);
    EXPECT_NE(slurp(jobs / "encode.sbatch").find("palettegen"), std::string::npos);
}

// The dry run's scripts: "# PATH" then the script, up to the next blank line.
std::string scriptAfter(const std::string& out, const std::string& header) {
    const std::size_t at = out.find("# " + header + "\n");
    if (at == std::string::npos) {
        return {};
    }
    const std::size_t begin = out.find('\n', at) + 1;
    return out.substr(begin, out.find("\n\n", begin) - begin + 1);
}

TEST_F(Cli, SubmitSlurmDryRunPrintsTheArrayAndTheEncodeJob) {
    fs::create_directories(path("shot"));
    const Result r =
        run("submit slurm --dry-run --chunk 6 --partition gpu --time 30:00 --gpus-per-task 1 --sbatch-arg=--mem=2G "
            "-- render --size 32x24 --frames 0:23 -s builtin:comic --crf 20 -o " +
            path("shot/film.mp4").string());
    ASSERT_EQ(r.code, 0) << r.err;
    const fs::path jobs = path("shot/film.frames/slurm");
    const std::string render = scriptAfter(r.out, (jobs / "render.sbatch").string());
    const std::string encode = scriptAfter(r.out, (jobs / "encode.sbatch").string());
    ASSERT_FALSE(render.empty()) << r.out;
    ASSERT_FALSE(encode.empty()) << r.out;
    for (const std::string& line : std::vector<std::string>{
             "#SBATCH --array=0-3\n", "#SBATCH --requeue\n", "#SBATCH --partition=gpu\n", "#SBATCH --time=30:00\n",
             "#SBATCH --gpus-per-task=1\n", "#SBATCH --mem=2G\n",
             "#SBATCH --output=" + (jobs / "slurm-%A_%a.out").string(),
             "printf -v log " + jobs.string() + "/frames_%04d-%04d.log", " render --shard \"$task/4\" ",
             "-o '" + path("shot/film.frames/film_####.png").string() + "'"}) {
        EXPECT_NE(render.find(line), std::string::npos) << line << "\n" << render;
    }
    EXPECT_EQ(render.find("--crf"), std::string::npos) << render;  // the encode job's
    for (const std::string& line :
         std::vector<std::string>{"#SBATCH --partition=gpu\n", "#SBATCH --mem=2G\n", " -start_number 0 ",
                                  " -frames:v 24 ", " -crf 20 ", "mv -f \"$tmp\" " + path("shot/film.mp4").string()}) {
        EXPECT_NE(encode.find(line), std::string::npos) << line << "\n" << encode;
    }
    EXPECT_EQ(encode.find("--gpus-per-task"), std::string::npos) << encode;
    EXPECT_NE(r.out.find("--dependency=afterok:"), std::string::npos) << r.out;
    EXPECT_EQ(listing(), std::vector<std::string>{"shot"});  // a dry run writes nothing
}

TEST_F(Cli, SubmitSlurmTaskScriptRendersItsChunkFromAnyFolderName) {
    // A folder name that needs quoting, relative paths made absolute: the task script, run
    // by bash as Slurm would run task 1 of 3, renders frames 4-7 and logs them by range.
    const fs::path folder = path("it's a shot");
    fs::create_directories(folder / "slurm");
    write(
        "style.json",
        R"({"primshade_style": 1, "layers": [{"light": {"azimuth": 20, "elevation": 30}, "ramp": {"stops": [{"pos": 0, "color": "#88aaff"}]}}]})");
    const std::string cmd = "cd " + dir_.string() + " && " + PRIMSHADE_CLI +
                            " submit slurm --dry-run --chunk 4 -- render --size 32x24 --frames 0:11 -s style.json "
                            "--turntable 2 -o \"it's a shot/s_###.png\" >dry.txt 2>dry.err";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(path("dry.err"));
    const std::string script = scriptAfter(slurp(path("dry.txt")), (folder / "slurm/render.sbatch").string());
    ASSERT_FALSE(script.empty()) << slurp(path("dry.txt"));
    EXPECT_NE(script.find(path("style.json").string()), std::string::npos) << script;
    write("task.sh", script);
    const std::string task = "SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_JOB_ID=7 bash " + path("task.sh").string();
    ASSERT_EQ(std::system(task.c_str()), 0) << slurp(folder / "slurm/frames_0004-0007.log");
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(folder)) {
        names.insert(e.path().filename().string());
    }
    EXPECT_EQ(names, (std::set<std::string>{"s_004.png", "s_005.png", "s_006.png", "s_007.png", "slurm"}));
    const std::string log = slurp(folder / "slurm/frames_0004-0007.log");
    EXPECT_NE(log.find("job 7_1 on "), std::string::npos) << log;
    EXPECT_NE(log.find("frames 4:7 done"), std::string::npos) << log;
    // The same frame as a one-machine render of the whole range.
    ASSERT_EQ(run("render --size 32x24 --frames 5:5 -s " + path("style.json").string() + " --turntable 2 -q -o " +
                  path("one_###.png").string())
                  .code,
              0);
    EXPECT_EQ(slurp(folder / "s_005.png"), slurp(path("one_005.png")));
}

// A video's frames as 8-bit RGB, decoded by ffmpeg; empty when it cannot.
std::string decodedRgb(const fs::path& video) {
    const fs::path out = video.string() + ".rgb";
    const std::string cmd = "ffmpeg -v error -nostdin -y -i " + video.string() + " -f rawvideo -pix_fmt rgb24 " +
                            out.string() + " 2>/dev/null";
    const int status = std::system(cmd.c_str());
    std::string bytes = WIFEXITED(status) && WEXITSTATUS(status) == 0 ? slurp(out) : std::string();
    fs::remove(out);
    return bytes;
}

TEST_F(Cli, SubmitSlurmEncodeJobMakesTheVideoOfOneMachine) {
    // The tasks and the encode job run by bash as Slurm would run them, for a style with a
    // transparent background: the encode composites the PNG frames' alpha over black, as
    // `render -o v.mp4` does. Lossless H.264 (--crf 0): the two videos differ only where
    // 8-bit colour and alpha were rounded before compositing, through the YUV 4:2:0
    // conversion (measured: at most 4 of 255, mean 0.02); without the compositing the
    // silhouettes differ by up to 189, mean 3.3.
    fs::create_directories(path("farm/v.frames/slurm"));
    const std::string render = "render --size 64x48 --frames 0:3 --turntable 2 -s builtin:wrapped --crf 0 -o ";
    const std::string cmd = std::string(PRIMSHADE_CLI) + " submit slurm --dry-run --chunk 2 -- " + render +
                            path("farm/v.mp4").string() + " >" + path("dry.txt").string() + " 2>/dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    const std::string dry = slurp(path("dry.txt"));
    const fs::path jobs = path("farm/v.frames/slurm");
    write("render.sh", scriptAfter(dry, (jobs / "render.sbatch").string()));
    write("encode.sh", scriptAfter(dry, (jobs / "encode.sbatch").string()));
    for (const int task : {0, 1}) {
        const std::string run =
            "SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " SLURM_ARRAY_JOB_ID=9 bash " + path("render.sh").string();
        ASSERT_EQ(std::system(run.c_str()), 0) << task;
    }
    const std::string encode =
        "SLURM_JOB_ID=10 bash " + path("encode.sh").string() + " >" + path("encode.txt").string() + " 2>&1";
    ASSERT_EQ(std::system(encode.c_str()), 0) << slurp(path("encode.txt"));
    ASSERT_EQ(run(render + path("one.mp4").string() + " -q").code, 0);
    const std::string farm = decodedRgb(path("farm/v.mp4")), one = decodedRgb(path("one.mp4"));
    ASSERT_EQ(farm.size(), 4u * 64 * 48 * 3);
    ASSERT_EQ(one.size(), farm.size());
    int worst = 0;
    double sum = 0;
    for (std::size_t i = 0; i < one.size(); ++i) {
        const int d = std::abs(static_cast<unsigned char>(one[i]) - static_cast<unsigned char>(farm[i]));
        worst = std::max(worst, d);
        sum += d;
    }
    EXPECT_LE(worst, 8);
    EXPECT_LE(sum / static_cast<double>(one.size()), 0.1);
    EXPECT_FALSE(fs::exists(path("farm/.v.mp4.primshade-slurm.tmp")));
}

}  // namespace
}  // namespace primshade
