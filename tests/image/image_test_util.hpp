// Helpers shared by the image tests: a fresh temporary folder per test, raw file bytes, a
// two-part OpenEXR file, and a check that a call throws primshade::Error whose message contains a substring.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <unistd.h>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfMultiPartOutputFile.h>
#include <ImfOutputPart.h>
#include <ImfPartType.h>

#include "primshade/core/error.hpp"

namespace primshade::test {

// A folder unique to the running test, removed at the end.
class TempDir {
public:
    TempDir() {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        path_ = std::filesystem::temp_directory_path() /
                ("primshade_image_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

inline void writeBytes(const std::filesystem::path& p, const std::string& bytes) {
    std::ofstream out(p, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline std::string readBytes(const std::filesystem::path& p) {
    std::string bytes(static_cast<std::size_t>(std::filesystem::file_size(p)), '\0');
    std::ifstream in(p, std::ios::binary);
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return bytes;
}

// The message of the primshade::Error that f throws ("" and a test failure otherwise).
inline std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        std::string what = e.what();
        EXPECT_EQ(what.find('\n'), std::string::npos) << "message is not one line: " << what;
        return what;
    } catch (const std::exception& e) {
        ADD_FAILURE() << "threw a non-primshade exception: " << e.what();
        return "";
    }
    ADD_FAILURE() << "did not throw";
    return "";
}

// A valid two-part 4x4 scanline OpenEXR file (parts "a" and "b", FLOAT N.X N.Y N.Z = 1).
inline void writeTwoPartExr(const std::filesystem::path& path) {
    std::vector<float> v(16, 1.0f);
    Imf::Header headers[2] = {Imf::Header(4, 4), Imf::Header(4, 4)};
    for (int i = 0; i < 2; ++i) {
        headers[i].setName(i == 0 ? "a" : "b");
        headers[i].setType(Imf::SCANLINEIMAGE);
        for (const char* c : {"N.X", "N.Y", "N.Z"}) {
            headers[i].channels().insert(c, Imf::Channel(Imf::FLOAT));
        }
    }
    Imf::MultiPartOutputFile out(path.c_str(), headers, 2);
    for (int i = 0; i < 2; ++i) {
        Imf::OutputPart part(out, i);
        Imf::FrameBuffer fb;
        for (const char* c : {"N.X", "N.Y", "N.Z"}) {
            fb.insert(c, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(v.data()), 4, 16));
        }
        part.setFrameBuffer(fb);
        part.writePixels(4);
    }
}

}  // namespace primshade::test

#define EXPECT_ERROR_CONTAINS(statement, substring)                                        \
    do {                                                                                   \
        const std::string message_ = ::primshade::test::errorOf([&] { statement; });       \
        EXPECT_NE(message_.find(substring), std::string::npos) << "message: " << message_; \
    } while (false)
