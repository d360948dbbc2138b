// libFuzzer target: OpenEXR G-buffers (readGBuffer on an .exr file). OpenEXR's thread
// pool is set to 0 threads so every iteration is one deterministic thread. Only
// primshade::Error may escape.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "primshade/core/error.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    primshade::image::setExrThreadCount(0);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::filesystem::path file = primshade::fuzz::scratchFolder() / "g.exr";
    primshade::fuzz::writeInput(file, data, size);
    try {
        (void)primshade::image::readGBuffer(file);
    } catch (const primshade::Error&) {
    }
    return 0;
}
