// libFuzzer target: mesh import (importMesh). The first input byte picks the file's
// extension from kExtensions (byte modulo their count: the allow-list of import.hpp, then
// names that must be refused), the rest is the file. Only primshade::Error may escape.
// Assimp runs in importMesh's child process, as it does for users: a fault inside Debian's
// Assimp (docs/KNOWN_ISSUES.md) ends in an Error here, so a finding of this target is in
// primshade's code (header checks, the parent's validation and preparation, the child's
// answer). The child's time limit is under libFuzzer's -timeout.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_util.hpp"
#include "primshade/core/error.hpp"
#include "primshade/geometry/import.hpp"

namespace {

// Indices are part of the seed corpus (fuzz/make_seeds.py): append, never reorder.
constexpr std::array<std::string_view, 14> kExtensions = {
    ".obj",  ".ply", ".stl", ".off", ".gltf", ".glb", ".fbx", ".dae", ".3ds", ".blend",  // allowed
    ".ogex", ".x",   "",     ".OBJ",  // not on the list (or another case): refused or loaded, never a crash
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) {
        return 0;
    }
    const std::string ext(kExtensions[data[0] % kExtensions.size()]);
    const std::filesystem::path file = primshade::fuzz::scratchFolder() / ("mesh" + ext);
    primshade::fuzz::writeInput(file, data + 1, size - 1);
    try {
        primshade::geometry::ImportOptions options;
        options.timeoutSeconds = 10;
        (void)primshade::geometry::importMesh(file, options);
    } catch (const primshade::Error&) {
    }
    std::error_code ec;
    std::filesystem::remove(file, ec);
    return 0;
}
