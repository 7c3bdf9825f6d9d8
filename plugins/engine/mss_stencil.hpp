// MSS engine: the row kernel of the regular structures (strings, membranes).
//
// A string is one row of masses; a membrane is H rows, each also linked to the rows
// above and below. One call of the row kernel computes one pmpd~ step of a whole row,
// in place, float32, from contiguous arrays, and is bit-identical to the equivalent
// MSS1D model (mss_string.hpp, mss_membrane.hpp define its link order): per mass i it
// forms, in pmpd~'s order of accumulation,
//   f  = F[i-1] - F[i]                       links along the row, F[j] = K(x[j]-x[j+1]) + D(v[j]-v[j+1])
//   f  = (f + Fy_above) - Fy_below           membranes: links to the rows above and below
//   f  = (f + G[i-2]) - G[i]                 second neighbours, G[j] = K2(x[j]-x[j+2])
//   f  = (f + Gy_above2) - Gy_below2         membranes: second neighbours across rows
//   f  = f - Dg v[i]                         ground damping (a link K = 0, D = Dg to a fixed mass)
//   v += f;  x += v                          (M = 1)
// An exciter's force e on mass i comes first, f = (e + F[i-1]) - F[i] ... (its lanes only).
// Each link force is computed once: F[i-1] comes from the previous lane by a vector
// shift (GCC vector extensions, no gather or scatter), the forces to the row below are
// kept in a row buffer for the next row. A term whose coefficient is 0 is left out (a
// template variant; it would add an exact 0).
//
// The kernel is compiled for SSE2 (4 lanes, the x86-64 floor), AVX2 (8) and AVX-512F
// (16) and chosen at run time (regular::bestIsa); elsewhere for 4 lanes (NEON on
// aarch64; plain arrays with compilers without GNU vectors, mss_regular.hpp). All
// variants do the same float operations in the same order (no FMA: -ffp-contract=off),
// so they are bit-identical to each other and to the MSS1D model; tests/engine/
// test_string.cpp checks both.
#pragma once

#include "mss_regular.hpp"

#include <algorithm>
#include <cstring>
#include <type_traits>
#include <utility>

// The vector helpers pass GCC vector types by value; they are always inlined into the
// target-specific kernels, so no call ever uses the ABI -Wpsabi warns about. GCC emits
// that note at the end of the translation unit, so it is silenced for the rest of it.
#if MSS_GNU_VECTORS
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace mss {
namespace regular {
namespace detail {

// One row step. x, v: the row (in place); x[w], x[w+1], v[w] are ghost cells holding
// the right border for the vector body (exact for fixed and looped ends, and for open
// ends without K2; otherwise vecEnd stops the vector body early and the scalar tail
// uses fr/gr2/gr1). Left border: the carries fl = F[-1], gl2 = G[-2], gl1 = G[-1].
struct RowArgs {
    int w = 0;
    float* x = nullptr;
    float* v = nullptr;
    // membranes: the old state of the row below and of the row two below, the forces of
    // the links to the row above (in; replaced by those to the row below) and the
    // second-neighbour forces from two rows above (in; replaced by those to two below)
    const float* xb1 = nullptr;
    const float* vb1 = nullptr;
    const float* xb2 = nullptr;
    float* fy = nullptr;
    float* gy = nullptr;
    float fl = 0.f, gl2 = 0.f, gl1 = 0.f; // left border forces
    float fr = 0.f, gr2 = 0.f, gr1 = 0.f; // right border forces (scalar tail)
    int prologue = 0;  // masses done first in scalar code with the loop seam's order (0 or 2)
    int vecEnd = 0;    // the vector body stops at or before this index
    float k = 0.f, d = 0.f, k2 = 0.f, dg = 0.f;
    // external forces (exciters) on masses injIdx[0] < injIdx[1] < ...: added where the
    // model adds them, first (e + F[i-1] = F[i-1] + e exactly), so the order stays the model's
    const int* injIdx = nullptr;
    const float* injVal = nullptr;
    int numInj = 0;
};

template <int W> struct Vec;
#if MSS_GNU_VECTORS
template <> struct Vec<4> {
    typedef float f __attribute__((vector_size(16)));
    typedef int i __attribute__((vector_size(16)));
};
template <> struct Vec<8> {
    typedef float f __attribute__((vector_size(32)));
    typedef int i __attribute__((vector_size(32)));
};
template <> struct Vec<16> {
    typedef float f __attribute__((vector_size(64)));
    typedef int i __attribute__((vector_size(64)));
};

// Lane-wise m ? a : b (m: lanes of -1 or 0, as vector comparisons give).
template <class M, class V> MSS_ALWAYS_INLINE V vselect(M m, V a, V b) { return m ? a : b; }
#else
// Portable lanes: what the GNU vector types do, lane by lane, in ISO C++.
template <class T, int W> struct Lanes {
    T l[W];
    T& operator[](int k) { return l[k]; }
    T operator[](int k) const { return l[k]; }
#define MSS_LANES_OP(OP)                                                                                            \
    friend Lanes operator OP(Lanes a, Lanes b) {                                                                   \
        for (int k = 0; k < W; ++k)                                                                                \
            a.l[k] = a.l[k] OP b.l[k];                                                                             \
        return a;                                                                                                  \
    }
    MSS_LANES_OP(+)
    MSS_LANES_OP(-)
    MSS_LANES_OP(*)
    MSS_LANES_OP(|)
#undef MSS_LANES_OP
    Lanes& operator|=(Lanes b) { return *this = *this | b; }
    friend Lanes operator+(Lanes a, T s) {
        for (int k = 0; k < W; ++k)
            a.l[k] = a.l[k] + s;
        return a;
    }
    friend Lanes<int, W> operator==(Lanes a, T s) {
        Lanes<int, W> m;
        for (int k = 0; k < W; ++k)
            m.l[k] = a.l[k] == s ? -1 : 0;
        return m;
    }
};
template <int W> struct Vec {
    typedef Lanes<float, W> f;
    typedef Lanes<int, W> i;
};
template <int W> MSS_ALWAYS_INLINE Lanes<float, W> vselect(Lanes<int, W> m, Lanes<float, W> a, Lanes<float, W> b) {
    for (int k = 0; k < W; ++k)
        a.l[k] = m.l[k] ? a.l[k] : b.l[k];
    return a;
}
#endif

template <int W> MSS_ALWAYS_INLINE typename Vec<W>::f vload(const float* p) {
    typename Vec<W>::f r;
    std::memcpy(&r, p, sizeof r);
    return r;
}
template <int W> MSS_ALWAYS_INLINE void vstore(float* p, typename Vec<W>::f v) { std::memcpy(p, &v, sizeof v); }
template <int W> MSS_ALWAYS_INLINE typename Vec<W>::f vsplat(float s) {
    typename Vec<W>::f r;
    for (int l = 0; l < W; ++l) // a broadcast ({} + s would be an addition: -0 + 0 is not -0)
        r[l] = s;
    return r;
}
template <int W> MSS_ALWAYS_INLINE typename Vec<W>::i viota() {
    typename Vec<W>::i r;
    for (int l = 0; l < W; ++l)
        r[l] = l;
    return r;
}

// [prev[W-S], ..., prev[W-1], cur[0], ..., cur[W-S-1]]: the vector of lane i - S.
template <int W, int S> MSS_ALWAYS_INLINE typename Vec<W>::f shiftIn(typename Vec<W>::f prev, typename Vec<W>::f cur) {
#if !MSS_GNU_VECTORS || (!defined(__clang__) && __GNUC__ < 12) // no __builtin_shufflevector
    typename Vec<W>::f r;
    for (int l = 0; l < W; ++l)
        r[l] = l < S ? prev[W - S + l] : cur[l - S];
    return r;
#else
    // __builtin_shufflevector: GCC >= 12 and clang (the fuzz harnesses build with clang)
    if constexpr (W == 4) {
        if constexpr (S == 1)
            return __builtin_shufflevector(prev, cur, 3, 4, 5, 6);
        else
            return __builtin_shufflevector(prev, cur, 2, 3, 4, 5);
    } else if constexpr (W == 8) {
        if constexpr (S == 1)
            return __builtin_shufflevector(prev, cur, 7, 8, 9, 10, 11, 12, 13, 14);
        else
            return __builtin_shufflevector(prev, cur, 6, 7, 8, 9, 10, 11, 12, 13);
    } else {
        if constexpr (S == 1)
            return __builtin_shufflevector(prev, cur, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30);
        else
            return __builtin_shufflevector(prev, cur, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29);
    }
#endif
}

// Rev (membranes with looped columns): bit 0, the first row (its link to the row above
// is the wrap link, created last in the model, so it is added last); bit 1, the first
// two rows' second-neighbour links across rows (likewise).
template <int W, bool HasY, bool HasD, bool HasDg, bool HasK2, int Rev>
MSS_ALWAYS_INLINE void rowStep(const RowArgs& a) {
    typedef typename Vec<W>::f V;
    float* __restrict x = a.x;
    float* __restrict v = a.v;
    const float* __restrict xb1 = a.xb1;
    const float* __restrict vb1 = a.vb1;
    const float* __restrict xb2 = a.xb2;
    float* __restrict fy = a.fy;
    float* __restrict gy = a.gy;
    const int w = a.w;
    const float k = a.k, d = a.d, k2 = a.k2, dg = a.dg;
    float fp = a.fl, g2 = a.gl2, g1 = a.gl1; // F[i-1], G[i-2], G[i-1]
    constexpr bool Str = !HasY; // strings: exciter lanes, right border from the carries
    const int* __restrict injIdx = a.injIdx;
    const float* __restrict injVal = a.injVal;
    const int numInj = Str ? a.numInj : 0;
    constexpr int kNone = 1 << 30;
    int ki = 0;
    int nextInj = numInj > 0 ? injIdx[0] : kNone;

    auto scalarMass = [&](int i, bool revGx) {
        const float xc = x[i], vc = v[i];
        float F;
        if (i == w - 1) {
            F = a.fr;
        } else {
            F = k * (xc - x[i + 1]);
            if (HasD)
                F = F + d * (vc - v[i + 1]);
        }
        float f = fp;
        if (i == nextInj) {
            f = f + injVal[ki++];
            nextInj = ki < numInj ? injIdx[ki] : kNone;
        }
        f = f - F;
        if constexpr (HasY) {
            float fb = k * (xc - xb1[i]);
            if (HasD)
                fb = fb + d * (vc - vb1[i]);
            if (Rev & 1)
                f = (f - fb) + fy[i];
            else
                f = (f + fy[i]) - fb;
            fy[i] = fb;
        }
        float G = 0.f;
        if constexpr (HasK2) {
            G = i == w - 2 ? a.gr2 : (i == w - 1 ? a.gr1 : k2 * (xc - x[i + 2]));
            if (revGx)
                f = (f - G) + g2;
            else
                f = (f + g2) - G;
            if constexpr (HasY) {
                float gb = k2 * (xc - xb2[i]);
                if (Rev & 2)
                    f = (f - gb) + gy[i];
                else
                    f = (f + gy[i]) - gb;
                gy[i] = gb;
            }
        }
        if (HasDg)
            f = f - dg * vc;
        const float vv = vc + f;
        v[i] = vv;
        x[i] = xc + vv;
        fp = F;
        g2 = g1;
        g1 = G;
    };

    int i = 0;
    const int prologue = a.prologue;
    const int vecEnd = a.vecEnd; // locals: the stores below could alias `a`
    for (; i < prologue && i < w; ++i)
        scalarMass(i, true);

    if (i + W <= vecEnd) {
        typedef typename Vec<W>::i I;
        const V K = vsplat<W>(k), D = vsplat<W>(d), K2 = vsplat<W>(k2), DG = vsplat<W>(dg);
        const I iota = viota<W>();
        V cf = {}, cg = {};
        cf[W - 1] = fp;
        cg[W - 2] = g2;
        cg[W - 1] = g1;
        // Strings (no HasY): from edgeFrom on a vector holds links of the right border,
        // which take the carries, not the ghost cells (the caller then need not rewrite
        // those every step: no store-forwarding stall on the next step's loads); and the
        // exciters' lanes. Vectors with neither run without checks.
        const int edgeFrom = Str ? w - (HasK2 ? 1 : 0) : kNone;
        auto vector = [&](auto checkTag) MSS_LAMBDA_INLINE {
            constexpr bool Check = decltype(checkTag)::value;
            const V xc = vload<W>(x + i);
            const V vc = vload<W>(v + i);
            const bool edge = Check && i + W >= edgeFrom;
            V F = K * (xc - vload<W>(x + i + 1));
            if (HasD)
                F = F + D * (vc - vload<W>(v + i + 1));
            if (Check && edge)
                F = vselect(iota + i == w - 1, vsplat<W>(a.fr), F);
            V f = shiftIn<W, 1>(cf, F);
            if (Check && i + W > nextInj) {
                V e = {};
                I lanes = {};
                for (; ki < numInj && injIdx[ki] < i + W; ++ki) {
                    const I here = iota + i == injIdx[ki];
                    e = vselect(here, vsplat<W>(injVal[ki]), e);
                    lanes |= here;
                }
                nextInj = ki < numInj ? injIdx[ki] : kNone;
                f = vselect(lanes, f + e, f);
            }
            f = f - F;
            cf = F;
            if constexpr (HasY) {
                V fb = K * (xc - vload<W>(xb1 + i));
                if (HasD)
                    fb = fb + D * (vc - vload<W>(vb1 + i));
                if (Rev & 1)
                    f = (f - fb) + vload<W>(fy + i);
                else
                    f = (f + vload<W>(fy + i)) - fb;
                vstore<W>(fy + i, fb);
            }
            if constexpr (HasK2) {
                V G = K2 * (xc - vload<W>(x + i + 2));
                if (Check && edge)
                    G = vselect(iota + i == w - 2, vsplat<W>(a.gr2), vselect(iota + i == w - 1, vsplat<W>(a.gr1), G));
                f = (f + shiftIn<W, 2>(cg, G)) - G;
                cg = G;
                if constexpr (HasY) {
                    V gb = K2 * (xc - vload<W>(xb2 + i));
                    if (Rev & 2)
                        f = (f - gb) + vload<W>(gy + i);
                    else
                        f = (f + vload<W>(gy + i)) - gb;
                    vstore<W>(gy + i, gb);
                }
            }
            if (HasDg)
                f = f - DG * vc;
            const V vv = vc + f;
            vstore<W>(v + i, vv);
            vstore<W>(x + i, xc + vv);
        };
        for (;;) {
            const int plainEnd = std::min(vecEnd, std::min(edgeFrom - 1, nextInj));
#if MSS_GNU_VECTORS
#pragma GCC unroll 2
#endif
            for (; i + W <= plainEnd; i += W)
                vector(std::false_type {});
            if (!Str || i + W > vecEnd)
                break;
            vector(std::true_type {});
            i += W;
        }
        fp = cf[W - 1];
        g2 = cg[W - 2];
        g1 = cg[W - 1];
    }
    for (; i < w; ++i)
        scalarMass(i, false);
}

using RowFn = void (*)(const RowArgs&);

constexpr int kStringVariants = 8;    // D, Dg, K2 (mss_string.hpp)
constexpr int kMembraneVariants = 32; // D, Dg, K2, Rev 0..3

// M(SUFFIX, ATTR, WIDTH) for every instruction-set variant of the kernels: the
// functions M defines are compiled for that instruction set, with WIDTH float lanes.
#if MSS_X86_DISPATCH
#define MSS_FOR_EACH_ISA(M)                                                                                            \
    M(sse2, inline, 4)                                                                                                 \
    M(avx2, inline __attribute__((target("avx2"))), 8)                                                                 \
    M(avx512, inline __attribute__((target("avx512f"))), 16)
#else
#define MSS_FOR_EACH_ISA(M) M(sse2, inline, 4)
#endif

#define MSS_ROW_ISA(SUFFIX, ATTR, WIDTH)                                                                             \
    template <bool HasY, bool HasD, bool HasDg, bool HasK2, int Rev> ATTR void rowStep_##SUFFIX(const RowArgs& a) { \
        rowStep<WIDTH, HasY, HasD, HasDg, HasK2, Rev>(a);                                                          \
    }                                                                                                              \
    template <std::size_t... I> inline void rowTable_##SUFFIX(RowFn* t, std::index_sequence<I...>) {                \
        ((t[I] = &rowStep_##SUFFIX<true, bool(I & 1), bool(I & 2), bool(I & 4), int(I >> 3)>), ...);              \
    }
MSS_FOR_EACH_ISA(MSS_ROW_ISA)
#undef MSS_ROW_ISA

inline int variantIndex(const StepCoeffs& c, int rev = 0) {
    return (c.d != 0.f ? 1 : 0) + (c.dg != 0.f ? 2 : 0) + (c.k2 != 0.f ? 4 : 0) + 8 * rev;
}

// A link force exactly as pmpd~ (and mss::Network<1>) computes it.
MSS_ALWAYS_INLINE float linkForce(float k, float d, float xa, float xb, float va, float vb) {
    float F = k * (xa - xb);
    return F + d * (va - vb);
}

// The forces of the chain link (i, i+1) (i in [-1, n-1]) and of the second-neighbour
// link (i, i+2) (i in [-2, n-1]) along an axis, with the border rules of
// mss_regular.hpp; x(j), v(j) give the old state of mass j of the axis.
template <typename X, typename Vf>
MSS_ALWAYS_INLINE float chainLink(const Axis& a, int i, X x, Vf v, float k, float d) {
    const int n = a.n;
    if (i < 0 || i >= n - 1) {
        Border b = i < 0 ? a.lo : a.hi;
        if (b == Border::Open)
            return 0.f;
        if (b == Border::Looped)
            return linkForce(k, d, x(n - 1), x(0), v(n - 1), v(0));
        return i < 0 ? linkForce(k, d, 0.f, x(0), 0.f, v(0)) : linkForce(k, d, x(n - 1), 0.f, v(n - 1), 0.f);
    }
    return linkForce(k, d, x(i), x(i + 1), v(i), v(i + 1));
}

template <typename X> MSS_ALWAYS_INLINE float secondLink(const Axis& a, int i, X x, float k2) {
    const int n = a.n;
    if (i >= 0 && i + 2 < n)
        return k2 * (x(i) - x(i + 2));
    const bool left = i < 0;
    const Border b = left ? a.lo : a.hi;
    if (b == Border::Open)
        return 0.f;
    const bool outer = left ? i == -2 : i == n - 1; // the link from / to the mirror image
    if (b == Border::Looped)
        return outer ? k2 * (left ? x(n - 2) - x(0) : x(n - 1) - x(1))
                     : k2 * (left ? x(n - 1) - x(1) : x(n - 2) - x(0));
    if (outer)
        return left ? (2.f * k2) * (0.f - x(0)) : (2.f * k2) * (x(n - 1) - 0.f);
    return left ? k2 * (0.f - x(1)) : k2 * (x(n - 2) - 0.f);
}

} // namespace detail

// The membrane's row kernels for an instruction set (SSE2 where it is not supported).
struct RowKernels {
    detail::RowFn membrane[detail::kMembraneVariants];
    Isa isa;
};

// The instruction set asked for, or SSE2 if this CPU does not have it.
inline Isa usableIsa(Isa isa) { return isaSupported(isa) ? isa : Isa::Sse2; }

inline RowKernels rowKernels(Isa isa) {
    RowKernels t;
    t.isa = isa = usableIsa(isa);
    auto seq = std::make_index_sequence<detail::kMembraneVariants> {};
#if MSS_X86_DISPATCH
    if (isa == Isa::Avx512)
        return detail::rowTable_avx512(t.membrane, seq), t;
    if (isa == Isa::Avx2)
        return detail::rowTable_avx2(t.membrane, seq), t;
#endif
    detail::rowTable_sse2(t.membrane, seq);
    return t;
}

} // namespace regular
} // namespace mss

