// `primshade submit slurm [OPTIONS] -- render ARGS...`: one sequence across a Slurm
// cluster (docs/farm.md). The render command is checked here as `render` would check it,
// its inputs read, its paths made absolute; then a job-array script (one task per chunk of
// frames, each `render ... --shard $SLURM_ARRAY_TASK_ID/N`, requeued when its node fails,
// a log per frame range) and, for a video, an encode job that runs once every task
// succeeded (afterok) are written next to the frames and submitted with sbatch.
//
// Assumed: every node sees the submitting machine's files at the same absolute paths (the
// primshade program, the meshes, the style, the frames' folder): a shared file system such
// as NFS or Lustre, or a one-node cluster. The submitter warns for paths on local file
// systems; each task checks on its node and fails with a clear line in its log otherwise.
#include <spawn.h>
#include <sys/statfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "apps/cli/commands.hpp"
#include "apps/cli/common.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/core/text.hpp"
#include "primshade/image/video.hpp"
#include "primshade/render/sequence.hpp"

extern char** environ;  // NOLINT(readability-redundant-declaration): POSIX, for posix_spawnp

namespace primshade::cli {

namespace fs = std::filesystem;

namespace {

using Kind = RenderWord::Kind;

fs::path absolutePath(const std::string& p) { return fs::absolute(fs::path(p)).lexically_normal(); }

// A word for bash: bare when it has only safe characters, else in single quotes.
std::string shellWord(const std::string& s) {
    const bool safe = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) != 0 || std::strchr("_-./:=,+@%", c) != nullptr;
    });
    if (safe) {
        return s;
    }
    std::string out = "'";
    for (const char c : s) {
        out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    }
    return out + "'";
}

// A literal path inside a printf or ffmpeg image2 pattern: '%' doubled.
std::string percentLiteral(const std::string& s) {
    std::string out;
    for (const char c : s) {
        out += c == '%' ? std::string("%%") : std::string(1, c);
    }
    return out;
}

bool hasSpace(const std::string& s) {
    return std::any_of(s.begin(), s.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; });
}

// The file system a path is on, and whether it is one that cluster nodes share (NFS,
// SMB, Lustre, GPFS, CephFS, BeeGFS, ...). Names from statfs(2)'s magic numbers.
struct FileSystem {
    std::string name;
    bool network = false;
};

FileSystem fileSystemOf(const fs::path& path) {
    struct statfs st {};
    fs::path p = path;
    while (::statfs(p.c_str(), &st) != 0 && p.has_parent_path() && p != p.parent_path()) {
        p = p.parent_path();  // a folder still to be made: its parent's
    }
    struct Known {
        std::uint64_t magic;
        const char* name;
        bool network;
    };
    static constexpr Known kKnown[] = {
        {0x6969, "nfs", true},        {0xFF534D42, "cifs", true},   {0xFE534D42, "smb2", true},
        {0x517B, "smb", true},        {0x0BD00BD0, "lustre", true}, {0x47504653, "gpfs", true},
        {0x00C36400, "ceph", true},   {0x19830326, "beegfs", true}, {0x5346414F, "afs", true},
        {0xAAD7AAEA, "panfs", true},  {0x01161970, "gfs2", true},   {0x7461636F, "ocfs2", true},
        {0x65735546, "fuse", true},   {0xEF53, "ext4", false},      {0x58465342, "xfs", false},
        {0x9123683E, "btrfs", false}, {0x01021994, "tmpfs", false}, {0x794C7630, "overlay", false},
        {0x2FC12FC1, "zfs", false},   {0x01021997, "9p", false},    {0xF15F, "ecryptfs", false},
    };
    const auto magic = static_cast<std::uint64_t>(static_cast<std::uint32_t>(st.f_type));
    for (const Known& k : kKnown) {
        if (k.magic == magic) {
            return {k.name, k.network};
        }
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, "type 0x%llx", static_cast<unsigned long long>(magic));
    return {buf, false};
}

// Whether `path` is a file this process can open for reading.
bool readable(const fs::path& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
        return false;
    }
    std::ifstream in(path, std::ios::binary);
    return in.good();
}

// The program on PATH, or empty.
fs::path findOnPath(const std::string& name) {
    const char* path = std::getenv("PATH");
    std::string dirs = path != nullptr ? path : "";
    std::size_t pos = 0;
    while (pos <= dirs.size()) {
        const std::size_t end = std::min(dirs.find(':', pos), dirs.size());
        const fs::path candidate = fs::path(end > pos ? dirs.substr(pos, end - pos) : ".") / name;
        if (::access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate)) {
            return fs::absolute(candidate);
        }
        pos = end + 1;
    }
    return {};
}

// Runs `args` (args[0] found on PATH) and returns its exit status and what it printed on
// stdout and stderr together.
std::pair<int, std::string> runProgram(const std::vector<std::string>& args) {
    int fds[2];
    if (::pipe(fds) != 0) {
        throw Error(std::string("cannot create a pipe: ") + std::strerror(errno));
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    posix_spawn_file_actions_addclose(&actions, fds[1]);
    std::vector<std::string> copy = args;
    std::vector<char*> argv;
    argv.reserve(copy.size() + 1);
    for (std::string& a : copy) {
        argv.push_back(a.data());
    }
    argv.push_back(nullptr);
    pid_t pid = -1;
    const int rc = ::posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[1]);
    if (rc != 0) {
        ::close(fds[0]);
        throw Error(args[0] + ": cannot run: " + std::strerror(rc));
    }
    std::string out;
    char buf[4096];
    for (ssize_t n = 0; (n = ::read(fds[0], buf, sizeof buf)) != 0;) {
        if (n < 0) {
            if (errno == EINTR) {
                continue;
            }
            break;
        }
        out.append(buf, static_cast<std::size_t>(n));
    }
    ::close(fds[0]);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0), out};
}

// sbatch --parsable SCRIPT (with `extra` before it): the job id, or Error with sbatch's words.
std::string sbatch(const fs::path& program, const std::vector<std::string>& extra, const fs::path& script,
                   const std::string& what) {
    std::vector<std::string> args = {program.string(), "--parsable"};
    args.insert(args.end(), extra.begin(), extra.end());
    args.push_back(script.string());
    const auto [status, out] = runProgram(args);
    // --parsable prints "ID" or "ID;CLUSTER" as its last line, after any warnings.
    std::string last, first;
    std::size_t pos = 0;
    while (pos < out.size()) {
        const std::size_t end = std::min(out.find('\n', pos), out.size());
        const std::string line = out.substr(pos, end - pos);
        if (!line.empty()) {
            last = line;
            if (first.empty()) {
                first = line;
            }
        }
        pos = end + 1;
    }
    std::string id = last.substr(0, last.find(';'));
    const bool numeric = !id.empty() && std::all_of(id.begin(), id.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (status != 0 || !numeric) {
        throw Error("sbatch refused " + what + ": " +
                    (first.empty() ? "exit status " + std::to_string(status) : first));
    }
    return id;
}

// The largest divisor of n that is at most 10.
int defaultChunk(int n) {
    for (int k = std::min(n, 10); k > 1; --k) {
        if (n % k == 0) {
            return k;
        }
    }
    return 1;
}

std::string divisorsText(int n) {
    std::vector<int> d;
    for (int k = 1; k <= n && d.size() < 12; ++k) {
        if (n % k == 0) {
            d.push_back(k);
        }
    }
    std::string s;
    for (const int k : d) {
        s += (s.empty() ? "" : ", ") + std::to_string(k);
    }
    return s + (d.size() == 12 && d.back() != n ? ", ..." : "");
}

int digits(int n) { return static_cast<int>(std::to_string(n).size()); }

// What the scripts are made of.
struct Plan {
    render::FrameRange range;
    int chunk = 1;
    int tasks = 1;
    fs::path program;  // this primshade, absolute
    fs::path output;   // the user's -o, absolute
    bool video = false;
    fs::path framesFolder;               // where the tasks write frames
    fs::path framesPattern;              // their '#' name (the user's, or the video's frames)
    fs::path jobFolder;                  // scripts and logs: framesFolder/slurm
    std::string name;                    // the jobs' name
    std::vector<std::string> taskWords;  // the tasks' render arguments, absolute paths, no --shard
    std::vector<fs::path> inputs;        // what each node must read
    bool userSkips = false;              // --skip-existing in the render command
    image::VideoOptions videoOptions;
    bool straightAlpha = false;  // the frames carry alpha (a transparent background)
    double fps = 24;
};

std::string sbatchLines(const SubmitSlurmArgs& a, bool renderJob) {
    std::string s;
    if (!a.partition.empty()) {
        s += "#SBATCH --partition=" + a.partition + "\n";
    }
    if (!a.time.empty()) {
        s += "#SBATCH --time=" + a.time + "\n";
    }
    if (renderJob && a.gpusPerTask) {
        s += "#SBATCH --gpus-per-task=" + std::to_string(*a.gpusPerTask) + "\n";
    }
    for (const std::string& arg : a.sbatchArgs) {
        s += "#SBATCH " + arg + "\n";
    }
    return s;
}

std::string renderScript(const SubmitSlurmArgs& a, const Plan& p) {
    const int w = std::max(4, digits(p.range.last));
    std::string s = "#!/bin/bash\n";
    s += "# primshade submit slurm: frames " + std::to_string(p.range.first) + ":" + std::to_string(p.range.last) +
         " of " + p.framesPattern.string() + " in " + std::to_string(p.tasks) + " tasks of " +
         plural(static_cast<std::uint64_t>(p.chunk), "frame", "frames") + " (docs/farm.md).\n";
    s += "# Every node sees these paths as the submitting machine does (a shared file system).\n";
    s += "#SBATCH --job-name=" + p.name + "\n";
    s += "#SBATCH --array=0-" + std::to_string(p.tasks - 1) + "\n";
    s += "#SBATCH --ntasks=1\n#SBATCH --requeue\n#SBATCH --open-mode=append\n";
    s += "#SBATCH --chdir=" + shellWord(p.jobFolder.string()) + "\n";
    s += "#SBATCH --output=" + shellWord((p.jobFolder / "slurm-%A_%a.out").string()) + "\n";
    s += sbatchLines(a, true);
    s += "set -euo pipefail\n";
    s += "task=${SLURM_ARRAY_TASK_ID:?a Slurm job array task: submit this script with sbatch}\n";
    s += "first=$((" + std::to_string(p.range.first) + " + task * " + std::to_string(p.chunk) + "))\n";
    s += "last=$((first + " + std::to_string(p.chunk - 1) + "))\n";
    s += "printf -v log " +
         shellWord(percentLiteral(p.jobFolder.string()) + "/frames_%0" + std::to_string(w) + "d-%0" +
                   std::to_string(w) + "d.log") +
         " \"$first\" \"$last\"\n";
    s += "exec >>\"$log\" 2>&1\n";
    s += "attempt=$((${SLURM_RESTART_COUNT:-0} + 1))\n";
    s += "echo \"== $(date -u +%FT%T.%3NZ) job ${SLURM_ARRAY_JOB_ID}_$task on $(hostname): frames $first:$last, "
         "attempt $attempt\"\n";
    s += "for input in";
    for (const fs::path& in : p.inputs) {
        s += " " + shellWord(in.string());
    }
    s += "; do\n    [[ -r $input ]] || { echo \"primshade: $input cannot be read on $(hostname): the nodes must "
         "share the submitting machine's files at the same paths (docs/farm.md)\"; exit 1; }\ndone\n";
    const std::string folder = shellWord(p.framesFolder.string());
    s += "[[ -d " + folder + " && -w " + folder + " ]] || { echo \"primshade: " + p.framesFolder.string() +
         " is no writable folder on $(hostname): the nodes must share it (docs/farm.md)\"; exit 1; }\n";
    s += "resume=()\n";
    if (!p.userSkips) {
        s += "# A requeued task (its node failed) keeps the frames it finished.\n";
        s += "if ((attempt > 1)); then resume=(--skip-existing); fi\n";
    }
    s += shellWord(p.program.string()) + " render --shard \"$task/" + std::to_string(p.tasks) + "\" \"${resume[@]}\"";
    for (const std::string& word : p.taskWords) {
        s += " " + shellWord(word);
    }
    s += "\n";
    s += "echo \"== $(date -u +%FT%T.%3NZ) frames $first:$last done\"\n";
    return s;
}

std::string encodeScript(const SubmitSlurmArgs& a, const Plan& p) {
    const int w = std::max(4, digits(p.range.last));
    const std::string stem =
        p.framesPattern.filename().string().substr(0, p.framesPattern.filename().string().find('#'));
    const std::string frame = percentLiteral((p.framesFolder / stem).string()) + "%0" + std::to_string(w) + "d.png";
    const fs::path temporary = p.output.parent_path() / ("." + p.output.filename().string() + ".primshade-slurm.tmp");
    std::string s = "#!/bin/bash\n";
    s += "# primshade submit slurm: encodes frames " + std::to_string(p.range.first) + ":" +
         std::to_string(p.range.last) + " into " + p.output.string() + " once the render job succeeded.\n";
    s += "#SBATCH --job-name=" + p.name + "-encode\n";
    s += "#SBATCH --ntasks=1\n#SBATCH --requeue\n#SBATCH --open-mode=append\n";
    s += "#SBATCH --chdir=" + shellWord(p.jobFolder.string()) + "\n";
    s += "#SBATCH --output=" + shellWord((p.jobFolder / "encode.log").string()) + "\n";
    s += sbatchLines(a, false);
    s += "set -euo pipefail\n";
    s +=
        "echo \"== $(date -u +%FT%T.%3NZ) job ${SLURM_JOB_ID:-} on $(hostname): encoding " + p.output.string() + "\"\n";
    s += "ffmpeg=${PRIMSHADE_FFMPEG:-ffmpeg}\n";
    s += "command -v \"$ffmpeg\" >/dev/null || { echo \"primshade: $ffmpeg is not installed on $(hostname): the "
         "encode job needs it (Debian: ffmpeg), or PRIMSHADE_FFMPEG naming it\"; exit 1; }\n";
    s += "for ((f = " + std::to_string(p.range.first) + "; f <= " + std::to_string(p.range.last) + "; f++)); do\n";
    s += "    printf -v frame " + shellWord(frame) + " \"$f\"\n";
    s += "    [[ -s $frame ]] || { echo \"primshade: $frame is missing: submit again with --skip-existing\"; exit 1; "
         "}\n";
    s += "done\n";
    s += "tmp=" + shellWord(temporary.string()) + "\n";
    s += "trap 'rm -f \"$tmp\"' EXIT\n";
    std::vector<std::string> ffmpeg = {"-nostdin",
                                       "-hide_banner",
                                       "-loglevel",
                                       "error",
                                       "-y",
                                       "-framerate",
                                       image::videoRateText(p.fps),
                                       "-start_number",
                                       std::to_string(p.range.first),
                                       "-i",
                                       frame,
                                       "-frames:v",
                                       std::to_string(p.range.count())};
    const image::VideoFormat format = *image::videoFormatFor(p.output);
    for (const std::string& arg : image::videoEncoderArgs(format, p.videoOptions, p.straightAlpha)) {
        ffmpeg.push_back(arg);
    }
    s += "\"$ffmpeg\"";
    for (const std::string& arg : ffmpeg) {
        s += " " + shellWord(arg);
    }
    s += " \"$tmp\"\n";
    s += "mv -f \"$tmp\" " + shellWord(p.output.string()) + "\n";
    s += "echo \"== $(date -u +%FT%T.%3NZ) wrote " + p.output.string() + " (" +
         plural(static_cast<std::uint64_t>(p.range.count()), "frame", "frames") + ")\"\n";
    return s;
}

// The render words for the tasks: paths absolute; for a video, frames instead of -o and
// no --crf (the encode job's).
std::vector<std::string> taskWords(const std::vector<RenderWord>& words, const Plan& p, bool& userSkips) {
    std::vector<std::string> out;
    userSkips = false;
    for (std::size_t i = 0; i < words.size(); ++i) {
        const RenderWord& w = words[i];
        if (w.kind == Kind::Positional) {
            out.push_back(w.text.rfind(std::string(kBuiltin), 0) == 0 ? w.text : absolutePath(w.text).string());
            continue;
        }
        if (w.kind == Kind::Name) {
            if (w.option == "--skip-existing") {
                userSkips = true;
            }
            const bool dropped = p.video && w.option == "--crf";
            if (dropped) {
                ++i;  // and its value
                continue;
            }
            out.push_back(w.text);
            continue;
        }
        if (w.option == "--output") {
            out.push_back(p.framesPattern.string());
        } else if (w.option == "--style" && w.text.rfind(std::string(kBuiltin), 0) != 0) {
            out.push_back(absolutePath(w.text).string());
        } else {
            out.push_back(w.text);
        }
    }
    return out;
}

}  // namespace

int runSubmitSlurm(const SubmitSlurmArgs& a) {
    const RenderArgs& r = a.render;
    // Misuse first (exit 2), as `render` would say it.
    if (!r.frames) {
        throw UsageError("submit slurm: the render command needs --frames FIRST:LAST, the frames to spread over tasks");
    }
    if (r.shard) {
        throw UsageError(
            "submit slurm: each task renders its own --shard I/N: leave --shard out of the render command");
    }
    const render::FrameRange range = *r.frames;
    const int count = range.count();
    const int chunk = a.chunk ? *a.chunk : defaultChunk(count);
    if (chunk > count || count % chunk != 0) {
        throw UsageError("--chunk " + std::to_string(chunk) + " does not divide the " + std::to_string(count) +
                         " frames of --frames " + std::to_string(range.first) + ":" + std::to_string(range.last) +
                         ": give one of " + divisorsText(count) + ", or a range of a multiple of " +
                         std::to_string(chunk) + " frames");
    }
    for (const std::string& arg : a.sbatchArgs) {
        if (arg.size() < 2 || arg[0] != '-' || hasSpace(arg)) {
            throw UsageError("--sbatch-arg \"" + arg +
                             "\": one sbatch option with its value, written --sbatch-arg=--mem=2G (no spaces)");
        }
    }
    if (hasSpace(a.partition) || hasSpace(a.time)) {
        throw UsageError("--partition and --time take one word each (sbatch's)");
    }
    // The render command's own checks, before anything is submitted: as given (less
    // --skip-existing, which a video takes here), and as each task runs it.
    RenderArgs asGiven = r;
    asGiven.skipExisting = false;
    (void)checkedRenderSettings(asGiven);
    Plan p;
    p.range = range;
    p.chunk = chunk;
    p.tasks = count / chunk;
    p.fps = r.fps;
    p.output = absolutePath(r.output);
    p.video = image::videoFormatFor(p.output).has_value();
    if (p.video) {
        std::string stem = p.output.stem().string();
        p.framesFolder = p.output.parent_path() / (stem + ".frames");
        p.framesPattern = p.framesFolder / (stem + "_" + std::string(std::max(4, digits(range.last)), '#') + ".png");
        if (r.crf) {
            p.videoOptions.crf = *r.crf;
        }
    } else {
        p.framesFolder = p.output.parent_path();
        p.framesPattern = p.output;
    }
    p.jobFolder = p.framesFolder / "slurm";
    RenderArgs asTask = r;
    asTask.output = p.framesPattern.string();
    asTask.crf.reset();
    asTask.shard = render::Shard{0, p.tasks};
    (void)checkedRenderSettings(asTask);
    std::string name = p.output.stem().string();
    name.erase(std::remove(name.begin(), name.end(), '#'), name.end());
    while (!name.empty() && std::strchr("_-. ", name.back()) != nullptr) {
        name.pop_back();
    }
    std::replace_if(
        name.begin(), name.end(),
        [](char c) { return std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '-' && c != '_'; }, '_');
    p.name = "primshade-" + (name.empty() ? std::string("frames") : name);

    fs::path sbatchProgram;
    if (!a.dryRun) {
        sbatchProgram = findOnPath("sbatch");
        if (sbatchProgram.empty()) {
            throw Error(
                "submit slurm: sbatch is not on PATH: run this on a machine of the cluster (a login node) with "
                "Slurm's client commands (Debian: slurm-client), or add --dry-run to print the scripts");
        }
    }
    // What the nodes will read must be readable here: the style (loaded, so a bad one is
    // an error now), the meshes, this program.
    std::error_code ec;
    p.program = fs::canonical("/proc/self/exe", ec);
    if (ec) {
        throw Error("submit slurm: cannot find this primshade program's path: " + ec.message());
    }
    p.inputs.push_back(p.program);
    // Started by the launcher beside it (launcher.cpp): the tasks run the launcher too.
    if (const fs::path launcher = p.program.parent_path() / "primshade";
        p.program.filename() == "primshade-cli" && ::access(launcher.c_str(), X_OK) == 0) {
        p.program = launcher;
        p.inputs.push_back(p.program);
    }
    const Style style = loadStyleArg(r.style.empty() ? "builtin:default" : r.style);
    p.straightAlpha = style.background.transparent;
    if (!r.style.empty() && r.style.rfind(std::string(kBuiltin), 0) != 0) {
        p.inputs.push_back(absolutePath(r.style));
    }
    for (const std::string& mesh : r.meshes) {
        if (mesh.rfind(std::string(kBuiltin), 0) == 0) {
            continue;
        }
        const fs::path abs = absolutePath(mesh);
        if (!readable(abs)) {
            throw Error(mesh + ": cannot read the mesh here; the nodes read it at " + abs.string() +
                        " (a shared file system)");
        }
        p.inputs.push_back(abs);
    }
    const fs::path outFolder = p.output.parent_path();
    if (!fs::is_directory(outFolder, ec)) {
        throw Error(r.output + ": the folder " + outFolder.string() +
                    " does not exist; make it on the storage the nodes share");
    }
    if (::access(outFolder.c_str(), W_OK) != 0) {
        throw Error(r.output + ": cannot write into " + outFolder.string());
    }
    p.taskWords = taskWords(a.words, p, p.userSkips);

    // Shared storage: said, not guessed away (a one-node cluster shares a local disk).
    std::vector<fs::path> shared = p.inputs;
    shared.push_back(p.framesFolder);
    std::string local;
    for (const fs::path& path : shared) {
        const FileSystem f = fileSystemOf(path);
        if (!f.network) {
            local += (local.empty() ? "" : ", ") + path.string() + " (" + f.name + ")";
        }
    }
    if (!local.empty()) {
        std::cerr << "primshade: warning: on local file systems, so every node must see them at these same paths "
                     "(a one-node cluster, or the same folders mounted; docs/farm.md): "
                  << local << "\n";
    }

    const fs::path renderPath = p.jobFolder / "render.sbatch";
    const fs::path encodePath = p.jobFolder / "encode.sbatch";
    const std::string render = renderScript(a, p);
    const std::string encode = p.video ? encodeScript(a, p) : std::string();
    if (a.dryRun) {
        std::cout << "# " << renderPath.string() << "\n" << render;
        if (p.video) {
            std::cout << "\n# " << encodePath.string() << "\n" << encode;
        }
        std::cout << "\n# submitted with:\n# sbatch --parsable " << shellWord(renderPath.string()) << "\n";
        if (p.video) {
            std::cout << "# sbatch --parsable --dependency=afterok:RENDER_JOB_ID --kill-on-invalid-dep=yes "
                      << shellWord(encodePath.string()) << "\n";
        }
        return 0;
    }
    // Folders made here, deepest last: removed again (when empty) if nothing is submitted.
    std::vector<fs::path> made;
    for (fs::path f = p.jobFolder; !fs::exists(f, ec) && f != outFolder; f = f.parent_path()) {
        made.insert(made.begin(), f);
    }
    fs::create_directories(p.jobFolder, ec);
    if (ec) {
        throw Error(p.jobFolder.string() + ": cannot make the folder for the job scripts and logs: " + ec.message());
    }
    std::string renderJob;
    try {
        writeFileAtomic(renderPath, render);
        if (p.video) {
            writeFileAtomic(encodePath, encode);
        }
        renderJob = sbatch(sbatchProgram, {}, renderPath, "the render job " + renderPath.string());
    } catch (const Error&) {
        fs::remove(renderPath, ec);
        fs::remove(encodePath, ec);
        for (auto it = made.rbegin(); it != made.rend(); ++it) {
            fs::remove(*it, ec);  // only when empty
        }
        throw;
    }
    std::string encodeJob;
    if (p.video) {
        try {
            encodeJob = sbatch(sbatchProgram, {"--dependency=afterok:" + renderJob, "--kill-on-invalid-dep=yes"},
                               encodePath, "the encode job " + encodePath.string());
        } catch (const Error& e) {
            throw Error(std::string(e.what()) + " (the render job " + renderJob + " is submitted: scancel " +
                        renderJob + ", or encode its frames with sbatch --dependency=afterok:" + renderJob + " " +
                        encodePath.string() + ")");
        }
    }
    const std::string jobs = renderJob + (p.video ? "," + encodeJob : std::string());
    std::cout << "submitted job " << renderJob << ": frames " << range.first << ":" << range.last << " of "
              << p.framesPattern.string() << " in " << p.tasks << (p.tasks == 1 ? " task" : " tasks") << " of "
              << plural(static_cast<std::uint64_t>(chunk), "frame", "frames") << " (array 0-" << p.tasks - 1
              << ", requeued when a node fails)\n";
    if (p.video) {
        std::cout << "submitted job " << encodeJob << ": encodes " << p.output.string() << " once job " << renderJob
                  << " succeeded\n";
    }
    std::cout << "watch:  squeue -j " << jobs << "\n"
              << "after:  sacct -j " << jobs << " --format=JobID,JobName,State,Elapsed,NodeList\n"
              << "logs:   " << (p.jobFolder / "frames_*.log").string()
              << (p.video ? ", " + (p.jobFolder / "encode.log").string() : std::string()) << "\n"
              << "resume: the same command with --skip-existing in the render command renders only missing frames"
              << (p.video ? " (scancel " + encodeJob + " first if it still waits)" : std::string()) << "\n";
    return 0;
}

}  // namespace primshade::cli
