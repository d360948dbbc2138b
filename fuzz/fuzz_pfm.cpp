// libFuzzer target: PFM images (readPfm, readPfmPlanar) and a PFM G-buffer folder whose
// normal.pfm is the input (readGBuffer). The readers take paths, so each input is written
// to a scratch file first. Only primshade::Error may escape.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "primshade/core/error.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::filesystem::path folder = [] {
        auto f = primshade::fuzz::scratchFolder() / "gbuffer";
        std::filesystem::create_directories(f);
        return f;
    }();
    const std::filesystem::path file = folder / "normal.pfm";
    primshade::fuzz::writeInput(file, data, size);
    try {
        (void)primshade::image::readPfm(file);
    } catch (const primshade::Error&) {
    }
    try {
        (void)primshade::image::readPfmPlanar(file);
    } catch (const primshade::Error&) {
    }
    try {
        (void)primshade::image::readGBuffer(folder);
    } catch (const primshade::Error&) {
    }
    return 0;
}
