// libFuzzer target: style files (parseStyle), then what a valid style goes through in
// `primshade shade`: the canonical writer round trip, resolveFrame and both CPU shading
// paths on a tiny analytic G-buffer. Only primshade::Error (StyleError) may escape the
// library; anything else, a round trip that changes the style, or a sanitizer report is a
// finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "primshade/core/error.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/cpu/analytic_gbuffer.hpp"
#include "primshade/cpu/shade.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const primshade::image::GBuffer gbuffer = primshade::cpu::analyticGBuffer(8, 6);
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    primshade::Style style;
    try {
        style = primshade::parseStyle(text, "fuzz.json");
    } catch (const primshade::Error&) {
        return 0;  // a clean rejection
    }
    const std::string canonical = primshade::serializeStyle(style);
    primshade::Style again;
    try {
        again = primshade::parseStyle(canonical, "canonical.json");
    } catch (const primshade::Error& e) {
        std::fprintf(stderr, "canonical form of a valid style is rejected: %s\n%s\n", e.what(), canonical.c_str());
        std::abort();
    }
    if (!(again == style)) {
        std::fprintf(stderr, "round trip changed the style:\n%s\n", canonical.c_str());
        std::abort();
    }
    for (const double time : {0.0, 0.75, 1e6}) {
        primshade::FrameContext context = primshade::cpu::frameContextFor(gbuffer, time);
        context.distance = 3.0;
        try {
            const primshade::FrameUniforms frame = primshade::resolveFrame(style, context);
            primshade::cpu::checkShadeable(gbuffer, frame);
            primshade::cpu::ShadeOptions options;
            options.threads = 1;
            options.aovs = true;
            const auto shaded = primshade::cpu::shade(gbuffer, frame, options);
            const auto reference = primshade::cpu::shadeReference(gbuffer, frame, options);
            (void)primshade::cpu::encodeDisplay(shaded, frame);
            (void)primshade::cpu::encodeLinear(reference, frame, 3);
        } catch (const primshade::Error&) {
            // e.g. a per-pixel driver this frame cannot evaluate: a clean rejection
        }
    }
    return 0;
}
