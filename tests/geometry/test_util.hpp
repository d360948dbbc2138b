// Helpers shared by the geometry tests.
#pragma once

#include <unistd.h>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <string_view>

#include "primshade/geometry/mesh.hpp"

namespace primshade::test {

using V = std::array<double, 3>;

inline V at(const std::vector<float>& a, std::size_t i) { return {a[3 * i], a[3 * i + 1], a[3 * i + 2]}; }
inline double dot3(V a, V b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline V sub3(V a, V b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline V cross3(V a, V b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
inline double len3(V a) { return std::sqrt(dot3(a, a)); }
inline V unit3(V a) {
    const double l = len3(a);
    return {a[0] / l, a[1] / l, a[2] / l};
}

// A fresh folder under the system temporary folder, removed with the object.
class TempDir {
public:
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    TempDir(TempDir&&) = delete;
    TempDir& operator=(TempDir&&) = delete;
    TempDir() {
        static int counter = 0;
        path_ = std::filesystem::temp_directory_path() /
                ("primshade_geometry_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
        std::filesystem::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    std::filesystem::path write(const std::string& name, std::string_view bytes) const {
        const auto p = path_ / name;
        std::ofstream(p, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        return p;
    }
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

// Number of distinct positions (the position-welded vertex count).
inline std::size_t distinctPositions(const geometry::Mesh& m) {
    std::map<std::array<float, 3>, int> seen;
    for (std::size_t i = 0; i < m.vertexCount(); ++i)
        seen[{m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]}] = 1;
    return seen.size();
}

}  // namespace primshade::test
