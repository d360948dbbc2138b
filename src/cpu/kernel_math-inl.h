// The SIMD engine's vector helpers and elementary functions (one definition per Highway
// target, included by kernel_steps-inl.h): loads and stores of partial vectors, dot
// products, the sRGB transfer, smoothstep, and the approximations the model's steps use in
// place of libm or Highway's contrib/math where they are cheaper at the same accuracy
// (acos, sin(u/2), ln(1 + x) on (-1, 0], exp on [-87, 0], tanh, 1/sqrt, 1/x). Their error
// bounds are tests (tests/cpu/kernel_test.cpp, ElementaryFunctionsStayWithinTheirBounds).

#include <cstddef>
#include <cstring>
#include <numbers>

// Per-target include guard (Highway's -inl.h convention).
#if defined(PRIMSHADE_CPU_KERNEL_MATH_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef PRIMSHADE_CPU_KERNEL_MATH_INL_H_
#undef PRIMSHADE_CPU_KERNEL_MATH_INL_H_
#else
#define PRIMSHADE_CPU_KERNEL_MATH_INL_H_
#endif

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace primshade::cpu::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<float>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;

// ---------------------------------------------------------------------------------------
// Vector helpers.

// Loads `count` (<= Lanes) floats; lanes beyond count read `fill`.
HWY_INLINE V loadPart(D d, const float* p, std::size_t count, float fill) {
    if (count == hn::Lanes(d)) {
        return hn::LoadU(d, p);
    }
    HWY_ALIGN float tmp[hn::MaxLanes(D())];
    for (std::size_t i = 0; i < hn::Lanes(d); ++i) {
        tmp[i] = i < count ? p[i] : fill;
    }
    return hn::Load(d, tmp);
}

// SPEC §3b (a model step, kept here beside loadPart): u' = u + strength s (π - u), the
// operations of shading.hpp's shadowedAngle unfused, s from `shadow` at offset o (`rem`
// lanes), 0 where the coverage cov[o] is 0 (uncovered pixels may hold anything); no plane: u.
// *moved: the lanes with s > 0, where u' may differ from u.
HWY_INLINE V shadowedAngleV(D d, float strength, const float* shadow, const float* cov, std::size_t o, std::size_t rem,
                            V u, M* moved = nullptr) {
    if (shadow == nullptr || strength == 0.0f) {
        return u;
    }
    const V s = hn::IfThenElseZero(hn::Gt(hn::Load(d, cov + o), hn::Zero(d)), loadPart(d, shadow + o, rem, 0.0f));
    if (moved != nullptr) {
        *moved = hn::Gt(s, hn::Zero(d));
    }
    const V toPi = hn::Sub(hn::Set(d, std::numbers::pi_v<float>), u);
    return hn::Add(u, hn::Mul(hn::Mul(hn::Set(d, strength), s), toPi));
}

HWY_INLINE void storePart(D d, V v, float* p, std::size_t count) {
    if (count == hn::Lanes(d)) {
        hn::StoreU(v, d, p);
        return;
    }
    HWY_ALIGN float tmp[hn::MaxLanes(D())];
    hn::Store(v, d, tmp);
    std::memcpy(p, tmp, count * sizeof(float));
}

HWY_INLINE V dot3(V ax, V ay, V az, V bx, V by, V bz) {
    return hn::MulAdd(ax, bx, hn::MulAdd(ay, by, hn::Mul(az, bz)));
}

HWY_INLINE V clampV(V x, V lo, V hi) { return hn::Min(hn::Max(x, lo), hi); }

// linearToSrgb of core/color.cpp (IEC 61966-2-1), vectorised: pow(x, 1/2.4) as
// exp(log(x) / 2.4), within a few float ulps of std::pow (kernel_encode.cpp's transfer).
HWY_INLINE V linearToSrgbV(D d, V x) {
    const V curve =
        hn::MulSub(hn::Set(d, 1.055f), hn::Exp(d, hn::Mul(hn::Log(d, x), hn::Set(d, 1.0f / 2.4f))), hn::Set(d, 0.055f));
    return hn::IfThenElse(hn::Le(x, hn::Set(d, 0.0031308f)), hn::Mul(x, hn::Set(d, 12.92f)), curve);
}

HWY_INLINE V smoothstepV(D d, V t) {
    return hn::Mul(hn::Mul(t, t), hn::NegMulAdd(hn::Set(d, 2.0f), t, hn::Set(d, 3.0f)));
}

// sin(u / 2) for u in [0, π]: the Taylor series of sin to x^11 on [0, π/2] (absolute error
// below 6e-8, relative error far smaller near 0), cheaper than a range-reducing sin.
HWY_INLINE V sinHalf(D d, V u) {
    const V x = hn::Mul(hn::Set(d, 0.5f), u);
    const V x2 = hn::Mul(x, x);
    V p = hn::Set(d, -1.0f / 39916800.0f);
    p = hn::MulAdd(p, x2, hn::Set(d, 1.0f / 362880.0f));
    p = hn::MulAdd(p, x2, hn::Set(d, -1.0f / 5040.0f));
    p = hn::MulAdd(p, x2, hn::Set(d, 1.0f / 120.0f));
    p = hn::MulAdd(p, x2, hn::Set(d, -1.0f / 6.0f));
    return hn::MulAdd(hn::Mul(p, x2), x, x);
}

// acos(x) for x in [-1, 1]: sqrt(1 - |x|) times a degree-7 polynomial in |x| (Abramowitz
// and Stegun 4.4.46, |error| <= 2e-8 in exact arithmetic; in float within 3e-7 of the double
// acos, tests/cpu/kernel_test.cpp), mirrored as π - acos(-x) below 0. Cheaper than Highway's
// Acos (no second range, no select chain).
HWY_INLINE V acosV(D d, V x) {
    const V ax = hn::Abs(x);
    V p = hn::Set(d, -0.0012624911f);
    p = hn::MulAdd(p, ax, hn::Set(d, 0.0066700901f));
    p = hn::MulAdd(p, ax, hn::Set(d, -0.0170881256f));
    p = hn::MulAdd(p, ax, hn::Set(d, 0.0308918810f));
    p = hn::MulAdd(p, ax, hn::Set(d, -0.0501743046f));
    p = hn::MulAdd(p, ax, hn::Set(d, 0.0889789874f));
    p = hn::MulAdd(p, ax, hn::Set(d, -0.2145988016f));
    p = hn::MulAdd(p, ax, hn::Set(d, 1.5707963050f));
    const V r = hn::Mul(hn::Sqrt(hn::Sub(hn::Set(d, 1.0f), ax)), p);
    const M negative = hn::Lt(x, hn::Zero(d));
    return hn::IfThenElse(negative, hn::Sub(hn::Set(d, std::numbers::pi_v<float>), r), r);
}

// ln(1 + x) for x in (-1, 0] without a division: y = 1 + x rounded, ln y from its exponent
// and a degree-8 polynomial of the mantissa in [sqrt(1/2), sqrt(2)) (Cephes logf), plus the
// rounding error c = x - (y - 1) of y (ln(y + c) = ln y + c / y, and c / y is c within
// 2^-25 |x| / y of it, far below |ln(1 + x)|). Relative error about 1e-7, also for tiny x
// (where y = 1 and the result is c = x).
HWY_INLINE V log1pNegV(D d, V x) {
    const hn::RebindToSigned<D> di;
    const V one = hn::Set(d, 1.0f);
    const V y = hn::Add(one, x);
    const V c = hn::Sub(x, hn::Sub(y, one));
    const auto bits = hn::Add(hn::BitCast(di, y), hn::Set(di, 0x3F800000 - 0x3F3504F3));
    const V e = hn::ConvertTo(d, hn::Sub(hn::ShiftRight<23>(bits), hn::Set(di, 127)));
    const V f = hn::Sub(hn::BitCast(d, hn::Add(hn::And(bits, hn::Set(di, 0x7FFFFF)), hn::Set(di, 0x3F3504F3))), one);
    V p = hn::Set(d, 7.0376836292e-2f);
    p = hn::MulAdd(p, f, hn::Set(d, -1.1514610310e-1f));
    p = hn::MulAdd(p, f, hn::Set(d, 1.1676998740e-1f));
    p = hn::MulAdd(p, f, hn::Set(d, -1.2420140846e-1f));
    p = hn::MulAdd(p, f, hn::Set(d, 1.4249322787e-1f));
    p = hn::MulAdd(p, f, hn::Set(d, -1.6668057665e-1f));
    p = hn::MulAdd(p, f, hn::Set(d, 2.0000714765e-1f));
    p = hn::MulAdd(p, f, hn::Set(d, -2.4999993993e-1f));
    p = hn::MulAdd(p, f, hn::Set(d, 3.3333331174e-1f));
    const V f2 = hn::Mul(f, f);
    // ln(1 + f) = f - f^2/2 + f^3 p(f); e ln 2 in two parts
    V r = hn::MulAdd(hn::Mul(f2, f), p, hn::MulAdd(e, hn::Set(d, -2.12194440e-4f), c));
    r = hn::Add(hn::NegMulAdd(hn::Set(d, 0.5f), f2, r), f);
    return hn::MulAdd(e, hn::Set(d, 0.693359375f), r);
}

// exp(x) for x in [-87, 0]: 2^n e^r with n = round(x / ln 2) and r = x - n ln 2 in two
// parts (Cody and Waite), |r| <= ln(2)/2, e^r = 1 + r + r² P(r) (Cephes expf; relative
// error about 1e-7); the caller keeps x in range (2^n stays a normal float).
HWY_INLINE V expNegV(D d, V x) {
    const hn::RebindToSigned<D> di;
    const V n = hn::Round(hn::Mul(x, hn::Set(d, 1.44269504088896341f)));
    V r = hn::NegMulAdd(n, hn::Set(d, 0.693359375f), x);
    r = hn::NegMulAdd(n, hn::Set(d, -2.12194440e-4f), r);
    V p = hn::Set(d, 1.9875691500e-4f);
    p = hn::MulAdd(p, r, hn::Set(d, 1.3981999507e-3f));
    p = hn::MulAdd(p, r, hn::Set(d, 8.3334519073e-3f));
    p = hn::MulAdd(p, r, hn::Set(d, 4.1665795894e-2f));
    p = hn::MulAdd(p, r, hn::Set(d, 1.6666665459e-1f));
    p = hn::MulAdd(p, r, hn::Set(d, 5.0000001201e-1f));
    const V er = hn::Add(hn::MulAdd(hn::Mul(r, r), p, r), hn::Set(d, 1.0f));
    const auto scale = hn::ShiftLeft<23>(hn::Add(hn::ConvertTo(di, n), hn::Set(di, 127)));
    return hn::Mul(er, hn::BitCast(d, scale));
}

// tanh(x) as a (13, 6) rational function on |x| <= 7.905 (Eigen's float tanh; within a
// few float ulps), clamped to ±1 beyond; one division against Highway's Expm1 and division.
HWY_INLINE V tanhV(D d, V x) {
    const V limit = hn::Set(d, 7.90531110763549805f);
    const V c = clampV(x, hn::Neg(limit), limit);
    const V x2 = hn::Mul(c, c);
    V p = hn::Set(d, -2.76076847742355e-16f);
    p = hn::MulAdd(p, x2, hn::Set(d, 2.00018790482477e-13f));
    p = hn::MulAdd(p, x2, hn::Set(d, -8.60467152213735e-11f));
    p = hn::MulAdd(p, x2, hn::Set(d, 5.12229709037114e-08f));
    p = hn::MulAdd(p, x2, hn::Set(d, 1.48572235717979e-05f));
    p = hn::MulAdd(p, x2, hn::Set(d, 6.37261928875436e-04f));
    p = hn::MulAdd(p, x2, hn::Set(d, 4.89352455891786e-03f));
    p = hn::Mul(p, c);
    V q = hn::Set(d, 1.19825839466702e-06f);
    q = hn::MulAdd(q, x2, hn::Set(d, 1.18534705686654e-04f));
    q = hn::MulAdd(q, x2, hn::Set(d, 2.26843463243900e-03f));
    q = hn::MulAdd(q, x2, hn::Set(d, 4.89352518554385e-03f));
    return hn::Div(p, q);
}

// 1 / sqrt(x) for x > 0: the hardware estimate and one Newton step (relative error within
// 2e-7 with the 14-bit estimate of AVX-512 and the 12-bit one of SSE/AVX2).
HWY_INLINE V rsqrtV(D d, V x) {
#if HWY_TARGET == HWY_SCALAR || HWY_TARGET == HWY_EMU128
    return hn::Div(hn::Set(d, 1.0f), hn::Sqrt(x));  // no hardware estimate: a coarse bit trick
#endif
    const V y = hn::ApproximateReciprocalSqrt(x);
    // y (3 - x y^2) / 2
    return hn::Mul(hn::Mul(hn::Set(d, 0.5f), y), hn::NegMulAdd(hn::Mul(x, y), y, hn::Set(d, 3.0f)));
}

// 1 / x for finite x != 0 with |x| >= 2^-126, without a division: the hardware estimate
// and one Newton step (within 2 ulp of 1 / x with the 14-bit estimate of AVX-512 and the
// 12-bit one of SSE/AVX2).
HWY_INLINE V reciprocalV(D d, V x) {
#if HWY_TARGET == HWY_SCALAR || HWY_TARGET == HWY_EMU128
    return hn::Div(hn::Set(d, 1.0f), x);
#else
    const V y = hn::ApproximateReciprocal(x);
    return hn::Mul(y, hn::NegMulAdd(x, y, hn::Set(d, 2.0f)));  // y (2 - x y)
#endif
}

// a / b from r = reciprocalV(b) without a division: q = a r corrected by its residual,
// q + r (a - q b) (about the division's rounding; q alone may be 2 ulp off).
HWY_INLINE V quotientV(V a, V b, V r) {
    const V q = hn::Mul(a, r);
    return hn::MulAdd(hn::NegMulAdd(q, b, a), r, q);
}

}  // namespace primshade::cpu::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // per-target include guard
