// `primshade`, the launcher (apps/cli/launcher.cpp): it starts primshade-cli from its own
// folder in its place, with its arguments and exit code, and sets glibc's huge-page tunable
// for render and shade only. A stand-in primshade-cli (a shell script) records what it got.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/cli/cli_harness.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;
using namespace clitest;

class Launcher : public Cli {
protected:
    void SetUp() override {
        Cli::SetUp();
        fs::create_directories(path("bin"));
        fs::copy_file(PRIMSHADE_CLI, path("bin/primshade"));
        // The stand-in tool: its GLIBC_TUNABLES and arguments, one per line; exit code 7.
        write("bin/primshade-cli",
              "#!/bin/sh\n"
              "d=$(dirname \"$0\")\n"
              "printf '[%s]\\n' \"${GLIBC_TUNABLES-unset}\" >\"$d/env.txt\"\n"
              "printf '%s\\n' \"$@\" >\"$d/args.txt\"\n"
              "exit 7\n");
        fs::permissions(path("bin/primshade-cli"), fs::perms::owner_all);
    }

    // Runs bin/primshade ARGS with the environment variables ENV ("A=1 B=2", or empty).
    Result launch(const std::string& env, const std::string& args) const {
        const std::string cmd = "env -u GLIBC_TUNABLES -u PRIMSHADE_NO_HUGE_PAGES " + env + " " +
                                path("bin/primshade").string() + " " + args + " >" + path("out.txt").string() + " 2>" +
                                path("err.txt").string();
        const int status = std::system(cmd.c_str());
        Result r;
        r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        r.out = slurp(path("out.txt"));
        r.err = slurp(path("err.txt"));
        return r;
    }
    std::string tunables() const { return slurp(path("bin/env.txt")); }
};

TEST_F(Launcher, StartsTheToolBesideItWithItsArgumentsAndExitCode) {
    const Result r = launch("", "render 'a b' -o x.png");
    EXPECT_EQ(r.code, 7) << r.err;
    EXPECT_EQ(slurp(path("bin/args.txt")), "render\na b\n-o\nx.png\n");
    EXPECT_EQ(tunables(), "[glibc.malloc.hugetlb=1]\n");
}

TEST_F(Launcher, HugePagesOnlyForTheCommandsThatMakeFrames) {
    EXPECT_EQ(launch("", "shade g.exr -o x.png").code, 7);
    EXPECT_EQ(tunables(), "[glibc.malloc.hugetlb=1]\n");
    for (const char* args : {"presets", "fit m.png -o s.json", "--version", ""}) {
        EXPECT_EQ(launch("", args).code, 7) << args;
        EXPECT_EQ(tunables(), "[unset]\n") << args;
    }
}

TEST_F(Launcher, KeepsTheUsersTunablesAndTheirChoice) {
    EXPECT_EQ(launch("GLIBC_TUNABLES=glibc.malloc.check=0", "render").code, 7);
    EXPECT_EQ(tunables(), "[glibc.malloc.check=0:glibc.malloc.hugetlb=1]\n");
    EXPECT_EQ(launch("GLIBC_TUNABLES=glibc.malloc.hugetlb=0", "render").code, 7);
    EXPECT_EQ(tunables(), "[glibc.malloc.hugetlb=0]\n");
    EXPECT_EQ(launch("PRIMSHADE_NO_HUGE_PAGES=1", "render").code, 7);
    EXPECT_EQ(tunables(), "[unset]\n");
}

TEST_F(Launcher, WithoutTheToolOneLineAndExitOne) {
    fs::remove(path("bin/primshade-cli"));
    const Result r = launch("", "render");
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.err, "primshade: cannot run " + path("bin/primshade-cli").string() + ": No such file or directory\n");
}

}  // namespace
}  // namespace primshade
