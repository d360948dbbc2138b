// The geometry of the SIMD engine (SPEC §1, §4): per chunk of pixels, the unit n, v, t,
// b = n x t, κ and coverage that every layer shares, the depth and facing values of
// the per-pixel drivers (SPEC §6) and the albedo (SPEC §4c). One definition per Highway target; the passes in
// kernel_bands.cpp call the one of their own target.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/cpu/kernel_geometry.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "src/cpu/kernel_steps-inl.h"

HWY_BEFORE_NAMESPACE();
namespace primshade::cpu::detail::HWY_NAMESPACE {

void prepareAlbedo(const KernelPlanes& in, const FrameUniforms& frame, std::size_t start, std::size_t count,
                   Chunk& ch) {
    const D d;
    const std::size_t N = hn::Lanes(d);
    const V one = hn::Set(d, 1.0f);
    const bool srgb = static_cast<BlendSpace>(frame.blendSpace) == BlendSpace::Srgb;
    const float* planes[3] = {in.cr, in.cg, in.cb};
    for (std::size_t o = 0; o < kChunk; o += N) {
        const std::size_t rem = o < count ? std::min(N, count - o) : 0;
        for (int c = 0; c < 3; ++c) {
            V a = one;  // 1 where absent (and past count)
            if (planes[c] != nullptr && rem > 0) {
                a = loadPart(d, planes[c] + start + o, rem, 1.0f);
                a = srgb ? linearToSrgbV(d, a) : a;
            }
            hn::Store(a, d, ch.albedo[c] + o);
        }
    }
}

void prepareChunk(const KernelPlanes& in, const FrameUniforms& frame, bool needTangents, std::size_t start,
                  std::size_t count, Chunk& ch) {
    const float curvatureScale = frame.curvatureScale;
    const D d;
    const std::size_t N = hn::Lanes(d);
    const V zero = hn::Zero(d);
    const V one = hn::Set(d, 1.0f);
    for (std::size_t o = 0; o < kChunk; o += N) {
        const std::size_t rem = o < count ? std::min(N, count - o) : 0;
        const std::size_t g = start + o;
        V Nx = zero, Ny = zero, Nz = zero, A = zero;
        if (rem > 0) {
            Nx = loadPart(d, in.nx + g, rem, 0.0f);
            Ny = loadPart(d, in.ny + g, rem, 0.0f);
            Nz = loadPart(d, in.nz + g, rem, 0.0f);
        }
        const V len = hn::Sqrt(dot3(Nx, Ny, Nz, Nx, Ny, Nz));
        if (rem > 0) {
            A = in.coverage != nullptr ? loadPart(d, in.coverage + g, rem, 0.0f)
                                       : hn::IfThenElseZero(hn::Gt(len, hn::Set(d, 0.5f)), one);
        }
        const auto shaded = hn::And(hn::Gt(A, zero), hn::Gt(len, hn::Set(d, 1e-6f)));
        const V inv = hn::Div(one, hn::IfThenElse(shaded, len, one));
        const V nx = hn::IfThenElseZero(shaded, hn::Mul(Nx, inv));
        const V ny = hn::IfThenElseZero(shaded, hn::Mul(Ny, inv));
        const V nz = hn::IfThenElse(shaded, hn::Mul(Nz, inv), one);
        hn::Store(nx, d, ch.n[0] + o);
        hn::Store(ny, d, ch.n[1] + o);
        hn::Store(nz, d, ch.n[2] + o);
        hn::Store(hn::IfThenElseZero(shaded, A), d, ch.cov + o);

        V vx = zero, vy = zero, vz = one;
        if (in.px != nullptr && rem > 0) {
            const V Px = loadPart(d, in.px + g, rem, 0.0f);
            const V Py = loadPart(d, in.py + g, rem, 0.0f);
            const V Pz = loadPart(d, in.pz + g, rem, 1.0f);
            const V plen = hn::Sqrt(dot3(Px, Py, Pz, Px, Py, Pz));
            const auto ok = hn::And(shaded, hn::Gt(plen, zero));
            const V pinv = hn::Div(hn::Set(d, -1.0f), hn::IfThenElse(ok, plen, one));
            vx = hn::IfThenElse(ok, hn::Mul(Px, pinv), zero);
            vy = hn::IfThenElse(ok, hn::Mul(Py, pinv), zero);
            vz = hn::IfThenElse(ok, hn::Mul(Pz, pinv), one);
        }
        hn::Store(vx, d, ch.v[0] + o);
        hn::Store(vy, d, ch.v[1] + o);
        hn::Store(vz, d, ch.v[2] + o);
        if (frame.needsFacing) {
            hn::Store(dot3(nx, ny, nz, vx, vy, vz), d, ch.facing + o);
        }
        if (frame.needsDepth) {
            V depth = zero;
            if (in.depthZ != nullptr && rem > 0) {
                const V Pz = loadPart(d, in.depthZ + g, rem, 0.0f);
                depth = clampV(hn::Mul(hn::Sub(hn::Neg(Pz), hn::Set(d, frame.depthNear)), hn::Set(d, frame.depthScale)),
                               zero, one);
            }
            hn::Store(depth, d, ch.depth + o);
        }

        const V k = (in.kappa != nullptr && rem > 0)
                        ? hn::Mul(loadPart(d, in.kappa + g, rem, 0.0f), hn::Set(d, curvatureScale))
                        : zero;
        hn::Store(hn::IfThenElseZero(shaded, k), d, ch.kappa + o);

        if (needTangents) {
            V Tx = zero, Ty = zero, Tz = zero;
            if (in.tx != nullptr && rem > 0) {
                Tx = loadPart(d, in.tx + g, rem, 0.0f);
                Ty = loadPart(d, in.ty + g, rem, 0.0f);
                Tz = loadPart(d, in.tz + g, rem, 0.0f);
            }
            // SPEC §1 (orthonormalTangent): normalise, project, fall back below 1e-4.
            const V tlen = hn::Sqrt(dot3(Tx, Ty, Tz, Tx, Ty, Tz));
            const V tinv = hn::Div(one, hn::IfThenElse(hn::Gt(tlen, zero), tlen, one));
            Tx = hn::Mul(Tx, tinv);
            Ty = hn::Mul(Ty, tinv);
            Tz = hn::Mul(Tz, tinv);
            const V tn = dot3(Tx, Ty, Tz, nx, ny, nz);
            const V ux = hn::NegMulAdd(tn, nx, Tx);
            const V uy = hn::NegMulAdd(tn, ny, Ty);
            const V uz = hn::NegMulAdd(tn, nz, Tz);
            const V ulen = hn::Sqrt(dot3(ux, uy, uz, ux, uy, uz));
            const auto useX = hn::Gt(hn::Abs(ny), hn::Set(d, 0.9999f));
            const V ax = hn::IfThenElseZero(useX, one);
            const V ay = hn::IfThenZeroElse(useX, one);
            const V an = hn::IfThenElse(useX, nx, ny);  // axis . n
            const V fx = hn::NegMulAdd(an, nx, ax);
            const V fy = hn::NegMulAdd(an, ny, ay);
            const V fz = hn::NegMulAdd(an, nz, zero);
            const V finv = hn::Div(one, hn::Sqrt(dot3(fx, fy, fz, fx, fy, fz)));
            const auto proj = hn::Ge(ulen, hn::Set(d, 1e-4f));
            const V uinv = hn::Div(one, hn::IfThenElse(proj, ulen, one));
            const V tx = hn::IfThenElse(proj, hn::Mul(ux, uinv), hn::Mul(fx, finv));
            const V ty = hn::IfThenElse(proj, hn::Mul(uy, uinv), hn::Mul(fy, finv));
            const V tz = hn::IfThenElse(proj, hn::Mul(uz, uinv), hn::Mul(fz, finv));
            hn::Store(tx, d, ch.t[0] + o);
            hn::Store(ty, d, ch.t[1] + o);
            hn::Store(tz, d, ch.t[2] + o);
            // b = n x t
            hn::Store(hn::Sub(hn::Mul(ny, tz), hn::Mul(nz, ty)), d, ch.b[0] + o);
            hn::Store(hn::Sub(hn::Mul(nz, tx), hn::Mul(nx, tz)), d, ch.b[1] + o);
            hn::Store(hn::Sub(hn::Mul(nx, ty), hn::Mul(ny, tx)), d, ch.b[2] + o);
        }
    }
    if (frame.needsAlbedo) {
        prepareAlbedo(in, frame, start, count, ch);
    }
}

}  // namespace primshade::cpu::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
