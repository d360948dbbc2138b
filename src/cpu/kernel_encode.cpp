// The encodings of primshade::cpu's SIMD engine: interleaved RGBA through the sRGB
// transfer functions (IEC 61966-2-1, core/color.cpp), premultiplied or not, into 3 or 4
// channels, with run-time target dispatch.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/cpu/kernel_encode.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

#include <cstring>

#include "src/cpu/kernel.hpp"

HWY_BEFORE_NAMESPACE();
namespace primshade::cpu::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

namespace {

using D = hn::ScalableTag<float>;
using V = hn::Vec<D>;

// The sRGB transfer functions of IEC 61966-2-1 (core/color.cpp), vectorised:
// pow(x, y) as exp(y log x), within a few float ulps of std::pow.
HWY_INLINE V transferV(D d, V x, Transfer transfer) {
    if (transfer == Transfer::SrgbToLinear) {
        const V curve = hn::Exp(
            d,
            hn::Mul(hn::Set(d, 2.4f), hn::Log(d, hn::Mul(hn::Add(x, hn::Set(d, 0.055f)), hn::Set(d, 1.0f / 1.055f)))));
        return hn::IfThenElse(hn::Le(x, hn::Set(d, 0.04045f)), hn::Div(x, hn::Set(d, 12.92f)), curve);
    }
    if (transfer == Transfer::LinearToSrgb) {
        const V curve = hn::MulSub(hn::Set(d, 1.055f), hn::Exp(d, hn::Mul(hn::Log(d, x), hn::Set(d, 1.0f / 2.4f))),
                                   hn::Set(d, 0.055f));
        return hn::IfThenElse(hn::Le(x, hn::Set(d, 0.0031308f)), hn::Mul(x, hn::Set(d, 12.92f)), curve);
    }
    return x;
}

}  // namespace

void EncodeSpan(const float* rgba, float* out, int channels, Transfer transfer, bool premultiply, std::size_t begin,
                std::size_t end) {
    const D d;
    const std::size_t N = hn::Lanes(d);
    const auto ch = static_cast<std::size_t>(channels);
    for (std::size_t i = begin; i < end; i += N) {
        const std::size_t rem = std::min(N, end - i);
        HWY_ALIGN float in[4 * hn::MaxLanes(D())] = {};
        std::memcpy(in, rgba + 4 * i, 4 * rem * sizeof(float));
        V r, g, b, a;
        hn::LoadInterleaved4(d, in, r, g, b, a);
        r = transferV(d, r, transfer);
        g = transferV(d, g, transfer);
        b = transferV(d, b, transfer);
        if (premultiply) {
            r = hn::Mul(r, a);
            g = hn::Mul(g, a);
            b = hn::Mul(b, a);
        }
        HWY_ALIGN float tmp[4 * hn::MaxLanes(D())];
        float* dst = rem == N ? out + ch * i : tmp;
        if (ch == 4) {
            hn::StoreInterleaved4(r, g, b, a, d, dst);
        } else {
            hn::StoreInterleaved3(r, g, b, d, dst);
        }
        if (rem != N) {
            std::memcpy(out + ch * i, tmp, ch * rem * sizeof(float));
        }
    }
}

}  // namespace primshade::cpu::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace primshade::cpu::detail {

HWY_EXPORT(EncodeSpan);

void encodeSpan(const float* rgba, float* out, int channels, Transfer transfer, bool premultiply, std::size_t begin,
                std::size_t end) {
    HWY_DYNAMIC_DISPATCH(EncodeSpan)(rgba, out, channels, transfer, premultiply, begin, end);
}

}  // namespace primshade::cpu::detail
#endif
