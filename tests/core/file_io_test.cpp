// readFileLimited at and past its limit, and OutputSet's cleanup (file_io.hpp).
// Kills a size check off by one (a file one byte over the limit read anyway) and a removed
// cleanup of uncommitted temporaries.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;

class FileIo : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("primshade_file_io_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
                "_" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path file(const std::string& name, std::size_t bytes) const {
        const fs::path p = dir_ / name;
        std::ofstream(p, std::ios::binary) << std::string(bytes, 'x');
        return p;
    }
    std::size_t entries() const {
        return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
    }
    fs::path dir_;
};

TEST_F(FileIo, ReadFileLimitedAtAndPastTheLimit) {
    EXPECT_EQ(readFileLimited(file("at.txt", 10), 10), std::string(10, 'x'));
    EXPECT_EQ(readFileLimited(file("empty.txt", 0), 10), "");
    try {
        (void)readFileLimited(file("over.txt", 11), 10);
        ADD_FAILURE() << "an 11-byte file read with a 10-byte limit";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("11 bytes, more than the limit of 10"), std::string::npos) << e.what();
    }
}

TEST(FileIoNames, ATemporaryNamesTheFileItWasToBecome) {
    const fs::path tmp = temporaryPathFor("out/f_0003.png");
    EXPECT_EQ(tmp.parent_path(), fs::path("out"));
    EXPECT_EQ(finalNameOfTemporary(tmp.filename().string()), "f_0003.png");
    EXPECT_EQ(finalNameOfTemporary(".a.b.primshade-12-0.tmp"), "a.b");
    for (const char* other : {"f_0003.png", ".f.primshade-12.tmp", ".f.primshade-x-0.tmp", ".f.primshade-1-2.tm",
                              "f.primshade-1-2.tmp", "..primshade-1-2.tmp", ".f.primshade--2.tmp"}) {
        EXPECT_EQ(finalNameOfTemporary(other), "") << other;
    }
}

TEST_F(FileIo, UncommittedOutputSetRemovesItsTemporaries) {
    {
        OutputSet set;
        for (const char* name : {"a.pfm", "b.exr", "c.png"}) {
            std::ofstream(set.add(dir_ / name), std::ios::binary) << "partial";
        }
        EXPECT_EQ(entries(), 3u);  // the temporaries exist while the command runs
    }
    EXPECT_EQ(entries(), 0u) << "temporaries left after a failed command";
}

TEST_F(FileIo, CommittedOutputSetRenamesEveryTemporary) {
    {
        OutputSet set;
        for (const char* name : {"a.pfm", "b.exr"}) {
            std::ofstream(set.add(dir_ / name), std::ios::binary) << name;
        }
        set.commit();
    }
    EXPECT_EQ(entries(), 2u);
    std::ifstream in(dir_ / "b.exr");
    std::string text;
    in >> text;
    EXPECT_EQ(text, "b.exr");
}

}  // namespace
}  // namespace primshade
