// MSS engine: pass 1 of the linear links' two-pass kernel (issue 16), for any link list.
//
// Pass 1 computes every link's force from positions and velocities gathered by the
// link's mass indices, into two per-axis arrays: the share for mass a and the share for
// mass b. Pass 2 (Network::accumulateLinkShares) adds each mass's shares in link order,
// from an incidence list, so every mass's sum is done in the order of the one-link-at-
// a-time loop (Network::linkRange) and the samples are bit-identical to it. When the
// masses are numbered in an order poor for those lists, pass 2 instead adds the shares
// in link order, fused with pass 1 (Pass2, linkPassScatter): the same sums.
//
// The operations are linkRange's, in its order: pmpd's length sqrt((dy*dy + dx*dx) +
// dz*dz) with an exactly rounded square root, 1/L (0 at L = 0), K (L - L0) + D rate,
// (F d_k) / L per axis (§step, §float32). The engine builds with -ffp-contract=off and
// without -ffast-math, so GCC vectorises these loops without contracting or reordering
// anything; the SSE2 and AVX2 variants therefore give the same samples.
#pragma once

#include "mss_base.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#define MSS_LINK_X86_DISPATCH 1
#else
#define MSS_LINK_X86_DISPATCH 0
#endif

namespace mss {
namespace linkkernel {

// Which path computes the linear links' forces. Scalar is the one-link-at-a-time loop
// (with its chain runs), kept for the tests and the benchmark; the others are the
// two-pass kernel compiled for an instruction set.
enum class Kernel : int { Scalar = 0, Sse2 = 1, Avx2 = 2 };

inline bool supported(Kernel k) {
#if MSS_LINK_X86_DISPATCH
    if (k == Kernel::Avx2) {
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx2");
    }
    return true;
#else
    return k != Kernel::Avx2;
#endif
}

inline Kernel best() { return supported(Kernel::Avx2) ? Kernel::Avx2 : Kernel::Sse2; }

// c ? a : b on the bits, the same number: GCC 12 (with -ftrapping-math, the default) sinks
// the unused arm of a floating-point select into a branch, and then vectorises no loop with
// two such selects in it; it does vectorise this (the xlink kernels, the masses' DEnv).
template <typename R> MSS_ALWAYS_INLINE R blend(bool c, R a, R b) {
    using T = std::conditional_t<sizeof(R) == 4, std::uint32_t, std::uint64_t>;
    static_assert(sizeof(T) == sizeof(R), "float or double");
    T x, y;
    std::memcpy(&x, &a, sizeof x);
    std::memcpy(&y, &b, sizeof y);
    const T mask = T(0) - T(c);
    const T z = (x & mask) | (y & ~mask);
    R r;
    std::memcpy(&r, &z, sizeof r);
    return r;
}

// A stencil run (findStencilRuns): links [start, start + q len) where link start + t q + r
// joins masses m0 + t and m0 + t + s[r] (m0: the first link's mass a; t < len, r < q,
// q <= kMaxPhases). The builders make grids point by point, each point's links in axis
// order, so a row of a mesh is a run of q = 2 phases (s = 1, the row's stride) and a row
// of a lattice one of q = 3; a string, or a mesh built row by row, is a chain run (q = 1,
// s = 1). Pass 1 reads
// a run's masses contiguously, and writes its shares phase by phase, link start + t q + r
// in slot start + r len + t (stencilSlot): consecutive masses' shares are then in
// consecutive slots, and pass 2 reads its rows as vectors. Only slots move: each mass's
// shares are still added in link order, so the sums are the same.
//
// A fan (fan = 1, q = 1) is the other shape of run: link start + t joins mass m0 and mass
// m0 + s[0] + t, one mass linked to consecutive masses (the all-to-all networks, made
// mass by mass, and stars). Pass 1 reads mass m0 once and the others contiguously; its
// shares keep their own slots (for q = 1, stencilSlot is the link's own).
constexpr int kMaxPhases = 3;
constexpr int kFan = -1; // the kernels' Q for a fan

struct StencilRun {
    std::int32_t start, len, q, s[kMaxPhases];
    std::int32_t term[2 * kMaxPhases]; // the order of its shares on each mass (stencilTerms), set with it
    std::int32_t fan;                  // 1: a fan (q = 1), link start + t joining m0 and m0 + s[0] + t
};

inline std::int32_t stencilSlot(const StencilRun& r, std::int32_t link) {
    const std::int32_t rel = link - r.start, t = rel / r.q;
    return r.start + (rel - t * r.q) * r.len + t;
}

// One pass over links [0, n): a[i], b[i] their masses; shareA[k][i], shareB[k][i] what
// link i adds to mass a's and mass b's force along axis k. v is read only with
// velocity damping (Damping::Velocity) in 2D/3D, or for D in 1D.
template <int Dim, typename Real> struct PassArgs {
    int n;
    const std::int32_t* a;
    const std::int32_t* b;
    const Real* x[Dim];
    const Real* v[Dim];
    const float* K;
    const float* D;
    const float* L0;
    Real* lPrev;
    Real* shareA[Dim];
    Real* shareB[Dim];
    // stencil runs (Incidence, findStencilRuns): pass 1 reads their masses' arrays
    // contiguously, without index loads, and writes their shares phase by phase
    // (stencilSlot). runs = 0: every link gathered.
    int runs = 0;
    const StencilRun* run = nullptr;
};

// The kernels take their arrays as __restrict parameters: GCC 12 vectorises the gathers
// then, not through __restrict locals copied from a struct.
// Q = 0: links [0, n) gathered, link i joining masses A[i] and B[i], its shares in slot i.
// Q > 0: the n steps of a stencil run of Q phases (x, v offset to its first mass m0, K ..
// and lPrev to its first link): link t Q + r joins masses t and t + S[r], its shares in
// slot r stride + t (stencilSlot, stride = the run's steps: linkSegmentTo may take a run's
// steps in two calls); A and B are not read. The same operations in the same order either
// way. SavedLengths: the previous lengths are read from lIn instead of lPrev. Phase >= 0:
// only that phase's links.
template <typename Real, int Q>
MSS_ALWAYS_INLINE void linkPass1D(const int n, const int stride, const std::int32_t* __restrict A,
                                  const std::int32_t* __restrict B, const std::int32_t* S, const Real* __restrict x,
                                  const Real* __restrict v, const float* __restrict K, const float* __restrict D,
                                  const float* __restrict L0,
                                  Real* __restrict lPrev, Real* __restrict sa, Real* __restrict sb) {
    constexpr int P = Q > 0 ? Q : 1;
    int s[P];
    for (int r = 0; r < P; ++r)
        s[r] = Q != 0 ? S[r] : 0;
    MSS_INDEPENDENT_ITERATIONS
    for (int t = 0; t < n; ++t) {
#pragma GCC unroll 3
        for (int r = 0; r < P; ++r) {
            const int i = t * P + r, o = r * stride + t;
            const int a = Q == 0 ? A[i] : Q == kFan ? 0 : t, b = Q ? t + s[r] : B[i];
            Real L = x[a] - x[b];
            lPrev[i] = L;
            Real F = K[i] * (L - L0[i]);
            F = F + D[i] * (v[a] - v[b]);
            sa[o] = -F; // f[a] -= F is f[a] + (-F), exactly
            sb[o] = F;
        }
    }
}

template <int Dim, typename Real, bool VelocityDamping, int Q, bool SavedLengths = false, int Phase = -1>
MSS_ALWAYS_INLINE void
linkPassND(const int n, const int stride, const std::int32_t* __restrict A, const std::int32_t* __restrict B,
           const std::int32_t* S, const Real* __restrict x0, const Real* __restrict x1, const Real* __restrict x2,
           const Real* __restrict v0, const Real* __restrict v1, const Real* __restrict v2,
           const float* __restrict K, const float* __restrict D, const float* __restrict L0,
           const Real* __restrict lIn, Real* __restrict lPrev, Real* __restrict sa0, Real* __restrict sa1,
           Real* __restrict sa2, Real* __restrict sb0, Real* __restrict sb1, Real* __restrict sb2) {
    constexpr int P = Q > 0 ? Q : 1;
    int s[P];
    for (int r = 0; r < P; ++r)
        s[r] = Q != 0 ? S[r] : 0;
    MSS_INDEPENDENT_ITERATIONS
    for (int t = 0; t < n; ++t) {
#pragma GCC unroll 3
        for (int r = Phase < 0 ? 0 : Phase; r < (Phase < 0 ? P : Phase + 1); ++r) {
            const int i = t * P + r, o = r * stride + t;
            const int a = Q == 0 ? A[i] : Q == kFan ? 0 : t, b = Q ? t + s[r] : B[i];
            Real d0 = x0[b] - x0[a];
            Real d1 = x1[b] - x1[a];
            Real q = d1 * d1 + d0 * d0; // pmpd's order: y, x, then z
            Real d2 = 0;
            if (Dim == 3) {
                d2 = x2[b] - x2[a];
                q = q + d2 * d2;
            }
            Real L = std::sqrt(q);
            // 1/L, or 0 at L = 0, exactly, without a select on the quotient: GCC does not
            // if-convert that next to gathers (L + 0 is L and u * 1 is u, NaN and inf included)
            Real nonzero = L != 0 ? Real(1) : Real(0);
            Real safeL = L + (Real(1) - nonzero);
            Real u = (1 / safeL) * nonzero;
            Real rate;
            if (!VelocityDamping) {
                rate = L - (SavedLengths ? lIn[i] : lPrev[i]);
            } else { // Network::lengthRate's sum, from 0, in axis order
                Real w = 0;
                w += d0 * (v0[b] - v0[a]);
                w += d1 * (v1[b] - v1[a]);
                if (Dim == 3)
                    w += d2 * (v2[b] - v2[a]);
                rate = w * u;
            }
            Real F = K[i] * (L - L0[i]);
            F = F + D[i] * rate;
            lPrev[i] = L;
            Real F0 = (F * d0) * u;
            Real F1 = (F * d1) * u;
            sa0[o] = F0;
            sb0[o] = -F0; // f[b] -= Fk is f[b] + (-Fk), exactly
            sa1[o] = F1;
            sb1[o] = -F1;
            if (Dim == 3) {
                Real F2 = (F * d2) * u;
                sa2[o] = F2;
                sb2[o] = -F2;
            }
        }
    }
}

// Links [s, s + n) gathered (run null), or the stencil run `run` (s its first link, n its
// steps); their shares into sa[k][0 ..), sb[k][0 ..) (a run's phase by phase).
// A run's last steps past a multiple of kRunVector are not left to a scalar remainder:
// the last kRunVector steps are taken again, as full vectors. They compute the same
// values into the same places, from the previous lengths saved before the first call
// (the one input a step overwrites).
// SplitPhases: a run of 3 phases is taken phase by phase, each phase's fields read with
// stride 3 lane by lane. GCC 12 does not vectorise the interleaved loop of 3 phases for
// x86's baseline (SSE2: "relevant stmt not supported", the loads of lPrev), and the
// scalar loop it leaves costs twice the gathered one (4 against 1.9 ns per link in the
// benchmark's 3D lattices); with AVX2 the interleaved loop is the faster one (1.35
// against 3.3 ns).
template <typename Real> constexpr int kRunVector = 32 / int(sizeof(Real)); // an AVX2 register
#if (defined(__x86_64__) || defined(__i386__)) && !defined(__AVX2__)
constexpr bool kBaselineSplitsPhases = true;
#else
constexpr bool kBaselineSplitsPhases = false;
#endif
template <int Dim, typename Real, bool VelocityDamping, int Q, bool SplitPhases = false>
MSS_ALWAYS_INLINE void linkSegmentTo(const PassArgs<Dim, Real>& p, int s, int n, const StencilRun* run,
                                     Real* const* sa, Real* const* sb) {
    constexpr int W = kRunVector<Real>, P = Q > 0 ? Q : 1;
    const int m0 = Q ? p.a[s] : 0;
    const std::int32_t* S = Q ? run->s : nullptr;
    const bool again = Q > 0 && n > W && n % W != 0;
    const int head = again ? n - n % W : n;
    constexpr bool readsLengths = Dim > 1 && !VelocityDamping;
    Real saved[Q > 0 && readsLengths ? W * P : 1] = {}; // zeroed: GCC cannot see that it is read only when copied
    if (readsLengths && again)
        for (int i = 0; i < W * P; ++i)
            saved[i] = p.lPrev[s + (n - W) * P + i];
    // steps [t0, t0 + steps) of the segment
    auto steps = [&]([[maybe_unused]] auto fromSaved, int t0, int steps) MSS_LAMBDA_INLINE {
        const int m = m0 + t0, l = s + t0 * P;
        if constexpr (Dim == 1)
            linkPass1D<Real, Q>(steps, n, p.a + l, p.b + l, S, p.x[0] + m, p.v[0] + m, p.K + l, p.D + l, p.L0 + l,
                                p.lPrev + l, sa[0] + t0, sb[0] + t0);
        else {
            constexpr int d = Dim == 3 ? 2 : Dim - 1; // in 2D the third axis's arrays are never touched
            auto phase = [&](auto ph) MSS_LAMBDA_INLINE { // ph: one phase, or -1: all of them
                linkPassND<Dim, Real, VelocityDamping, Q, decltype(fromSaved)::value, decltype(ph)::value>(
                    steps, n, p.a + l, p.b + l, S, p.x[0] + m, p.x[1] + m, p.x[d] + m, p.v[0] + m, p.v[1] + m,
                    p.v[d] + m, p.K + l, p.D + l, p.L0 + l, saved, p.lPrev + l, sa[0] + t0, sa[1] + t0,
                    Dim == 3 ? sa[d] + t0 : nullptr, sb[0] + t0, sb[1] + t0, Dim == 3 ? sb[d] + t0 : nullptr);
            };
            if constexpr (Q == 3 && SplitPhases) {
                phase(std::integral_constant<int, 0>());
                phase(std::integral_constant<int, 1>());
                phase(std::integral_constant<int, 2>());
            } else
                phase(std::integral_constant<int, -1>());
        }
    };
    steps(std::false_type(), 0, head);
    if constexpr (Q > 0)
        if (again)
            steps(std::integral_constant<bool, readsLengths>(), n - W, W);
}

// The same, the shares into their slots from s of p.shareA and p.shareB.
template <int Dim, typename Real, bool VelocityDamping, int Q, bool SplitPhases>
MSS_ALWAYS_INLINE void linkSegment(const PassArgs<Dim, Real>& p, int s, int n, const StencilRun* run) {
    Real* sa[Dim];
    Real* sb[Dim];
    for (int k = 0; k < Dim; ++k) {
        sa[k] = p.shareA[k] + s;
        sb[k] = p.shareB[k] + s;
    }
    linkSegmentTo<Dim, Real, VelocityDamping, Q, SplitPhases>(p, s, n, run, sa, sb);
}

// Links [0, n) in link order, as segments: each stretch of gathered links between the
// runs, seg(Phases<0>, its first link, its links, nullptr), and each run,
// seg(Phases<q>, run.start, run.len steps, &run) (a fan: Phases<kFan>). The lambdas passed are MSS_LAMBDA_INLINE,
// so that they are compiled inside the caller's instruction-set variant.
template <int Q> using Phases = std::integral_constant<int, Q>;

template <typename Seg>
MSS_ALWAYS_INLINE void forEachSegment(int n, int runs, const StencilRun* run, Seg&& seg) {
    int i = 0;
    for (int r = 0; r < runs; ++r) {
        const StencilRun& R = run[r];
        if (R.start > i)
            seg(Phases<0>(), i, R.start - i, nullptr);
        if (R.fan)
            seg(Phases<kFan>(), R.start, R.len, &R);
        else if (R.q == 1)
            seg(Phases<1>(), R.start, R.len, &R);
        else if (R.q == 2)
            seg(Phases<2>(), R.start, R.len, &R);
        else
            seg(Phases<3>(), R.start, R.len, &R);
        i = R.start + R.q * R.len;
    }
    if (n > i)
        seg(Phases<0>(), i, n - i, nullptr);
}

// Every link: the gathered ones between the runs, each run by its number of phases.
template <int Dim, typename Real, bool VelocityDamping, bool SplitPhases>
MSS_ALWAYS_INLINE void linkPass(const PassArgs<Dim, Real>& p) {
    forEachSegment(p.n, p.runs, p.run, [&](auto q, int s, int n, const StencilRun* run) MSS_LAMBDA_INLINE {
        linkSegment<Dim, Real, VelocityDamping, decltype(q)::value, SplitPhases>(p, s, n, run);
    });
}

template <int Dim, typename Real, bool VelocityDamping> void linkPassSse2(const PassArgs<Dim, Real>& p) {
    linkPass<Dim, Real, VelocityDamping, kBaselineSplitsPhases>(p);
}

#if MSS_LINK_X86_DISPATCH
template <int Dim, typename Real, bool VelocityDamping>
__attribute__((target("avx2"))) void linkPassAvx2(const PassArgs<Dim, Real>& p) {
    linkPass<Dim, Real, VelocityDamping, false>(p);
}
#endif

template <int Dim, typename Real, bool VelocityDamping> void linkPass(Kernel k, const PassArgs<Dim, Real>& p) {
#if MSS_LINK_X86_DISPATCH
    if (k == Kernel::Avx2)
        return linkPassAvx2<Dim, Real, VelocityDamping>(p);
#endif
    (void)k;
    linkPassSse2<Dim, Real, VelocityDamping>(p);
}

// ---- pass 1 of the NLlinks (pmpd's nonlinear links: K, D, Pow, L0, Lmin, Lmax) ----
//
// The operations of Network::nlLinkForces, in its order, link by link: 1D e = (x_a -
// x_b) - L0 (the stored value), gated Lmin < e < Lmax, F = P(e) + D (v_a - v_b);
// 2D/3D d = x_b - x_a, L = |d| (stored), gated Lmin < L < Lmax, u = 1/L or 0,
// F = P(L - L0) + D rate, (F d_k) u per axis. P is pmpd's power, K |e|^Pow formed in
// double and rounded once, signed like e (law::powerProduct, mss_laws.hpp). A link outside its gate
// adds nothing: its shares are -0, which leaves every sum as it is.
//
// Links are taken in chunks of kNLChunk, each in four loops: the geometry (gathers,
// length, rate; vectorised), the powers
// that need no std::pow (float state, Pow 0.5, 1.5, 2, 3: nlFastPowers, vectorised), the
// other powers (std::pow, one link at a time, only in a chunk that has such a link: no
// SIMD pow gives glibc's results bit for bit), the forces and shares (vectorised). The selects in these loops are on the bits (blend): with ?:
// GCC 12 branched and ran the powers and the forces scalar. With
// Pow == 1 the power is K |e| in double, rounded once: pow(y, 1) is y for every double
// y glibc was given in the tests (every float, 1e9 random doubles, every binade's edges),
// so this is the same number without the call.
template <int Dim, typename Real> struct NLPassArgs {
    int n;
    const std::int32_t* a;
    const std::int32_t* b;
    const Real* x[Dim];
    const Real* v[Dim];
    const float* K;
    const float* D;
    const float* pow;
    const float* L0;
    const float* lMin;
    const float* lMax;
    Real* store; // 1D the last deformation, 2D/3D the last length
    Real* shareA[Dim];
    Real* shareB[Dim];
};

constexpr int kNLChunk = 128;

// K |e|^p in double, rounded once, signed like e (e < 0: negative), as law::powerProduct (mss_laws.hpp).
template <typename Real> inline Real nlPower(float K, Real e, float p) {
    Real f = static_cast<Real>(static_cast<double>(K) * std::pow(static_cast<double>(std::fabs(e)), static_cast<double>(p)));
    return e < 0 ? -f : f;
}

// float state, Pow 0.5, 1.5, 2 or 3: the power without std::pow, where that gives the
// same float. y = |e| (a float, so y^2 is exact in double and nothing under- or
// overflows); P' = sqrt(y), y sqrt(y), y^2 or y^2 y in double is within 2^-51 of y^Pow,
// and glibc's pow within 0.52-0.54 ulp (2^-52), so t' = K P' rounded is within about
// 2^-49 |t| of pmpd's t = K pow(y, Pow) rounded. Where t' - 2^-44 |t'| and t' + 2^-44 |t'|
// round to the same float, every number between them, t included, rounds to it too
// (rounding is monotone, FTZ included): that float is pmpd's. Elsewhere (about 2^-19 of
// the links, and NaN and inf arguments) ok is 0 and std::pow gives the power. The margin
// leaves room for a pow 30 times less accurate than glibc's.
template <typename Real>
MSS_ALWAYS_INLINE void nlFastPowers(const int n, const Real* __restrict e,
                                                        const float* __restrict K, const float* __restrict pw,
                                                        Real* __restrict Pf, std::int32_t* __restrict ok) {
    if constexpr (sizeof(Real) != sizeof(float)) { // double state: pmpd's t is a double, no margin to round into
        for (int i = 0; i < n; ++i)
            ok[i] = 0;
    } else {
        for (int i = 0; i < n; ++i) {
            const float p = pw[i];
            const double y = static_cast<double>(std::fabs(e[i]));
            const double s = std::sqrt(y), y2 = y * y, ys = y * s, y3 = y2 * y;
            // selects on the bits (blend): with ?: GCC branches here and vectorises nothing
            const double P = blend(p == 1.5f, ys, blend(p == 2.f, y2, blend(p == 3.f, y3, s)));
            const bool known = (p == 1.5f) | (p == 2.f) | (p == 3.f) | (p == 0.5f);
            const double t = static_cast<double>(K[i]) * P;
            const double m = std::fabs(t) * 0x1p-44;
            const float lo = static_cast<float>(t - m), hi = static_cast<float>(t + m), f = static_cast<float>(t);
            ok[i] = static_cast<std::int32_t>(known & (lo == hi));
            Pf[i] = blend(e[i] < 0, -f, f);
        }
    }
}

// The power for the chunk's links inside their gate with Pow != 1 that nlFastPowers did
// not give; 0 for the others.
template <typename Real>
MSS_ALWAYS_INLINE void nlPowers(const int n, const Real* __restrict g, const Real* __restrict e,
                                                    const float* __restrict K, const float* __restrict pw,
                                                    const float* __restrict lMin, const float* __restrict lMax,
                                                    const std::int32_t* __restrict ok, Real* __restrict P) {
    // which links need std::pow, first in SIMD: in most chunks none does
    int need = 0;
    for (int i = 0; i < n; ++i)
        need |= (lMin[i] < g[i]) & (g[i] < lMax[i]) & (pw[i] != 1.f) & (ok[i] == 0);
    if (!need) {
        for (int i = 0; i < n; ++i)
            P[i] = 0;
        return;
    }
    for (int i = 0; i < n; ++i)
        P[i] = (lMin[i] < g[i] && g[i] < lMax[i] && pw[i] != 1.f && !ok[i]) ? nlPower<Real>(K[i], e[i], pw[i])
                                                                           : Real(0);
}

// Both power loops for a chunk, skipped when every Pow in it is 1 (the forces then take
// K |e|; ok, Pf and P are zeroed, so no lane reads an unset value).
template <typename Real>
MSS_ALWAYS_INLINE void nlAllPowers(const int n, const Real* __restrict g, const Real* __restrict e,
                                                       const float* __restrict K, const float* __restrict pw,
                                                       const float* __restrict lMin, const float* __restrict lMax,
                                                       Real* __restrict Pf, std::int32_t* __restrict ok,
                                                       Real* __restrict P) {
    int other = 0;
    for (int i = 0; i < n; ++i)
        other |= pw[i] != 1.f;
    if (!other) {
        for (int i = 0; i < n; ++i) {
            ok[i] = 0;
            Pf[i] = 0;
            P[i] = 0;
        }
        return;
    }
    nlFastPowers<Real>(n, e, K, pw, Pf, ok);
    nlPowers<Real>(n, g, e, K, pw, lMin, lMax, ok, P);
}

template <typename Real>
MSS_ALWAYS_INLINE void
nlPass1D(const int n, const std::int32_t* __restrict A, const std::int32_t* __restrict B, const Real* __restrict x, const Real* __restrict v, const float* __restrict K, const float* __restrict D,
         const float* __restrict pw, const float* __restrict L0, const float* __restrict lMin,
         const float* __restrict lMax, Real* __restrict store, Real* __restrict sa, Real* __restrict sb) {
    alignas(64) Real e[kNLChunk], dv[kNLChunk], Pw[kNLChunk], Pf[kNLChunk];
    alignas(64) std::int32_t ok[kNLChunk];
    for (int l0 = 0; l0 < n; l0 += kNLChunk) {
        const int m = n - l0 < kNLChunk ? n - l0 : kNLChunk;
        const std::int32_t* __restrict a = A + l0;
        const std::int32_t* __restrict b = B + l0;
        const float* __restrict rest = L0 + l0;
        Real* __restrict st = store + l0;
        for (int i = 0; i < m; ++i) {
            const int ai = a[i], bi = b[i];
            const Real ei = (x[ai] - x[bi]) - rest[i];
            st[i] = ei;
            e[i] = ei;
            dv[i] = v[ai] - v[bi];
        }
        nlAllPowers<Real>(m, e, e, K + l0, pw + l0, lMin + l0, lMax + l0, Pf, ok, Pw);
        const float* __restrict k = K + l0;
        const float* __restrict d = D + l0;
        const float* __restrict p = pw + l0;
        const float* __restrict lo = lMin + l0;
        const float* __restrict hi = lMax + l0;
        Real* __restrict oa = sa + l0;
        Real* __restrict ob = sb + l0;
        for (int i = 0; i < m; ++i) {
            const Real ei = e[i];
            const Real f1 = static_cast<Real>(static_cast<double>(k[i]) * static_cast<double>(std::fabs(ei)));
            const Real p1 = blend(ei < 0, -f1, f1);
            Real F = blend(p[i] == 1.f, p1, blend(ok[i] != 0, Pf[i], Pw[i]));
            F = F + d[i] * dv[i];
            const bool in = (lo[i] < ei) & (ei < hi[i]);
            oa[i] = blend(in, -F, -Real(0)); // f[a] -= F is f[a] + (-F), exactly
            ob[i] = blend(in, F, -Real(0));
        }
    }
}

template <int Dim, typename Real, bool VelocityDamping>
MSS_ALWAYS_INLINE void
nlPassND(const int n, const std::int32_t* __restrict A, const std::int32_t* __restrict B, const Real* __restrict x0,
         const Real* __restrict x1, const Real* __restrict x2, const Real* __restrict v0, const Real* __restrict v1, const Real* __restrict v2, const float* __restrict K,
         const float* __restrict D, const float* __restrict pw, const float* __restrict L0,
         const float* __restrict lMin, const float* __restrict lMax, Real* __restrict store,
         Real* __restrict sa0, Real* __restrict sa1, Real* __restrict sa2, Real* __restrict sb0,
         Real* __restrict sb1, Real* __restrict sb2) {
    alignas(64) Real d0[kNLChunk], d1[kNLChunk], d2[kNLChunk], len[kNLChunk], e[kNLChunk], rt[kNLChunk],
        Pw[kNLChunk], Pf[kNLChunk];
    alignas(64) std::int32_t ok[kNLChunk];
    for (int l0 = 0; l0 < n; l0 += kNLChunk) {
        const int m = n - l0 < kNLChunk ? n - l0 : kNLChunk;
        const std::int32_t* __restrict a = A + l0;
        const std::int32_t* __restrict b = B + l0;
        const float* __restrict rest = L0 + l0;
        Real* __restrict st = store + l0;
        for (int i = 0; i < m; ++i) {
            const int ai = a[i], bi = b[i];
            const Real q0 = x0[bi] - x0[ai];
            const Real q1 = x1[bi] - x1[ai];
            Real q = q1 * q1 + q0 * q0; // pmpd's order: y, x, then z
            Real q2 = 0;
            if (Dim == 3) {
                q2 = x2[bi] - x2[ai];
                q = q + q2 * q2;
            }
            const Real L = std::sqrt(q);
            d0[i] = q0;
            d1[i] = q1;
            if (Dim == 3)
                d2[i] = q2;
            len[i] = L;
            e[i] = L - rest[i];
            if (!VelocityDamping) {
                rt[i] = L - st[i];
            } else { // Network::lengthRate's sum, from 0, in axis order (times u below)
                Real w = 0;
                w += q0 * (v0[bi] - v0[ai]);
                w += q1 * (v1[bi] - v1[ai]);
                if (Dim == 3)
                    w += q2 * (v2[bi] - v2[ai]);
                rt[i] = w;
            }
            st[i] = L;
        }
        nlAllPowers<Real>(m, len, e, K + l0, pw + l0, lMin + l0, lMax + l0, Pf, ok, Pw);
        const float* __restrict k = K + l0;
        const float* __restrict d = D + l0;
        const float* __restrict p = pw + l0;
        const float* __restrict lo = lMin + l0;
        const float* __restrict hi = lMax + l0;
        Real* __restrict oa0 = sa0 + l0;
        Real* __restrict oa1 = sa1 + l0;
        Real* __restrict ob0 = sb0 + l0;
        Real* __restrict ob1 = sb1 + l0;
        Real* __restrict oa2 = Dim == 3 ? sa2 + l0 : nullptr;
        Real* __restrict ob2 = Dim == 3 ? sb2 + l0 : nullptr;
        for (int i = 0; i < m; ++i) {
            const Real L = len[i], ei = e[i];
            // 1/L, or 0 at L = 0, exactly (as the linear kernel)
            const Real nonzero = L != 0 ? Real(1) : Real(0);
            const Real safeL = L + (Real(1) - nonzero);
            const Real u = (1 / safeL) * nonzero;
            const Real rate = VelocityDamping ? rt[i] * u : rt[i];
            const Real f1 = static_cast<Real>(static_cast<double>(k[i]) * static_cast<double>(std::fabs(ei)));
            const Real p1 = blend(ei < 0, -f1, f1);
            Real F = blend(p[i] == 1.f, p1, blend(ok[i] != 0, Pf[i], Pw[i]));
            F = F + d[i] * rate;
            const bool in = (lo[i] < L) & (L < hi[i]);
            const Real F0 = (F * d0[i]) * u;
            const Real F1 = (F * d1[i]) * u;
            oa0[i] = blend(in, F0, -Real(0));
            ob0[i] = blend(in, -F0, -Real(0)); // f[b] -= Fk is f[b] + (-Fk), exactly
            oa1[i] = blend(in, F1, -Real(0));
            ob1[i] = blend(in, -F1, -Real(0));
            if (Dim == 3) {
                const Real F2 = (F * d2[i]) * u;
                oa2[i] = blend(in, F2, -Real(0));
                ob2[i] = blend(in, -F2, -Real(0));
            }
        }
    }
}

// Every NLlink, gathered: reading the grids' stencil runs as the links' kernel does was
// measured slower here (the forces' loop then reads the chunk's link-order arrays with
// stride Q; bench/REPORT.md), and each Q is a large instantiation per instruction set.
template <int Dim, typename Real, bool VelocityDamping>
MSS_ALWAYS_INLINE void nlPass(const NLPassArgs<Dim, Real>& p) {
    if constexpr (Dim == 1)
        nlPass1D<Real>(p.n, p.a, p.b, p.x[0], p.v[0], p.K, p.D, p.pow, p.L0, p.lMin, p.lMax, p.store,
                          p.shareA[0], p.shareB[0]);
    else
        nlPassND<Dim, Real, VelocityDamping>(p.n, p.a, p.b, p.x[0], p.x[1], p.x[Dim - 1], p.v[0],
                                                p.v[1], p.v[Dim - 1], p.K, p.D, p.pow, p.L0, p.lMin, p.lMax,
                                                p.store, p.shareA[0], p.shareA[1],
                                                Dim == 3 ? p.shareA[Dim - 1] : nullptr, p.shareB[0], p.shareB[1],
                                                Dim == 3 ? p.shareB[Dim - 1] : nullptr);
}

template <int Dim, typename Real, bool VelocityDamping> void nlPassSse2(const NLPassArgs<Dim, Real>& p) {
    nlPass<Dim, Real, VelocityDamping>(p);
}

#if MSS_LINK_X86_DISPATCH
template <int Dim, typename Real, bool VelocityDamping>
__attribute__((target("avx2"))) void nlPassAvx2(const NLPassArgs<Dim, Real>& p) {
    nlPass<Dim, Real, VelocityDamping>(p);
}
#endif

template <int Dim, typename Real, bool VelocityDamping> void nlPass(Kernel k, const NLPassArgs<Dim, Real>& p) {
#if MSS_LINK_X86_DISPATCH
    if (k == Kernel::Avx2)
        return nlPassAvx2<Dim, Real, VelocityDamping>(p);
#endif
    (void)k;
    nlPassSse2<Dim, Real, VelocityDamping>(p);
}

// ---- pass 2: each mass's shares, in link order ----
//
// The incidence list is held twice. As lists per mass (CSR: start[m] .. start[m + 1] in
// inc), and as slices of kLanes consecutive masses (sliced ELLPACK): slice c holds
// width[c] rows of kLanes slots, row j the j-th share of each of its masses, a mass with
// fewer shares padded with the slot of a -0 (x + -0 is x for every x, -0 and NaN
// included, so padding changes no sum). A slice's masses are added side by side, with no
// branch on their degrees and, with AVX2, gathered in SIMD; each mass's own sum is still
// f + s1 + s2 + ... in link order. Slices whose padding would more than double them, and
// the last partial slice, use the lists (width -1).
constexpr int kLanes = 8;

template <int Dim, typename Real> struct AccumArgs {
    int masses;
    const std::int32_t* start; // CSR
    const std::int32_t* inc;
    const std::int32_t* sliceStart; // offset of slice c's rows in rows
    const std::int32_t* width;      // rows of slice c, or -1
    const std::int32_t* rows;
    const std::int32_t* contig = nullptr; // per row (rows / kLanes): 1 if its slots are r[0], r[0] + 1, ..
    const std::int32_t* stripe = nullptr; // per slice: 0, or every row contiguous (1), continuing slice c - 1 (2)
    const Real* share[Dim];
    Real* f[Dim];
};

template <int Dim, typename Real>
MSS_ALWAYS_INLINE void accumulateLists(int m0, int m1, const std::int32_t* __restrict start,
                                                           const std::int32_t* __restrict inc,
                                                           const Real* const* share, Real* const* force) {
    for (int m = m0; m < m1; ++m) {
        const int s = start[m], e = start[m + 1];
        for (int k = 0; k < Dim; ++k) {
            const Real* __restrict sh = share[k];
            Real f = force[k][m];
            for (int j = s; j < e; ++j)
                f += sh[inc[j]];
            force[k][m] = f;
        }
    }
}

// A row whose slots are consecutive (chain runs: mass m's share of link m - 1, then of
// link m, side by side for 8 masses) is read as one vector, without its indices; the
// same loads in the same lanes, so the same sums.
template <typename Real>
MSS_ALWAYS_INLINE void accumulateSlice(const int w, const std::int32_t* __restrict idx,
                                                           const std::int32_t* __restrict contig,
                                                           const Real* __restrict share, Real* __restrict f) {
    Real acc[kLanes];
    for (int l = 0; l < kLanes; ++l)
        acc[l] = f[l];
    for (int j = 0; j < w; ++j) {
        const std::int32_t* __restrict r = idx + j * kLanes;
        if (contig && contig[j]) {
            const Real* __restrict sh = share + r[0];
            for (int l = 0; l < kLanes; ++l)
                acc[l] += sh[l];
        } else {
            for (int l = 0; l < kLanes; ++l)
                acc[l] += share[r[l]];
        }
    }
    for (int l = 0; l < kLanes; ++l)
        f[l] = acc[l];
}

// A stripe: slices [c, c + n) whose rows are all contiguous and whose row j starts kLanes
// slots after the previous slice's row j (a chain run's masses: row 0 the shares of links
// m - 1, row 1 those of links m). Row by row over all its masses, with no index at all:
// f[m] += row 0's share, then f[m] += row 1's, .., each mass's sum in row order as in
// accumulateSlice (the partial sums are rounded to Real either way).
template <typename Real>
MSS_ALWAYS_INLINE void accumulateStripe(const int len, const Real* __restrict share, Real* __restrict f) {
    for (int m = 0; m < len; ++m)
        f[m] += share[m];
}

template <int Dim, typename Real> MSS_ALWAYS_INLINE void accumulate(const AccumArgs<Dim, Real>& p) {
    const int slices = p.masses / kLanes;
    for (int c = 0; c < slices; ++c) {
        const int w = p.width[c], m0 = c * kLanes;
        if (w < 0) {
            accumulateLists<Dim, Real>(m0, m0 + kLanes, p.start, p.inc, p.share, p.f);
            continue;
        }
        if (p.stripe && p.stripe[c]) {
            int n = 1;
            while (c + n < slices && p.stripe[c + n] == 2)
                ++n;
            const std::int32_t* idx = p.rows + p.sliceStart[c];
            for (int k = 0; k < Dim; ++k)
                for (int j = 0; j < w; ++j)
                    accumulateStripe<Real>(n * kLanes, p.share[k] + idx[j * kLanes], p.f[k] + m0);
            c += n - 1;
            continue;
        }
        const std::int32_t* idx = p.rows + p.sliceStart[c];
        const std::int32_t* cg = p.contig ? p.contig + p.sliceStart[c] / kLanes : nullptr;
        for (int k = 0; k < Dim; ++k)
            accumulateSlice<Real>(w, idx, cg, p.share[k], p.f[k] + m0);
    }
    accumulateLists<Dim, Real>(slices * kLanes, p.masses, p.start, p.inc, p.share, p.f);
}

template <int Dim, typename Real> void accumulateSse2(const AccumArgs<Dim, Real>& p) { accumulate<Dim, Real>(p); }

#if MSS_LINK_X86_DISPATCH
template <int Dim, typename Real> __attribute__((target("avx2"))) void accumulateAvx2(const AccumArgs<Dim, Real>& p) {
    accumulate<Dim, Real>(p);
}
#endif

template <int Dim, typename Real> void accumulate(Kernel k, const AccumArgs<Dim, Real>& p) {
#if MSS_LINK_X86_DISPATCH
    if (k == Kernel::Avx2)
        return accumulateAvx2<Dim, Real>(p);
#endif
    (void)k;
    accumulateSse2<Dim, Real>(p);
}

// ---- pass 2 in link order, for masses numbered in an arbitrary order (issue 16 item 4) ----
//
// The lists read the shares of consecutive masses; when the masses' numbering follows
// the links (the builders' grid order) those reads are a few streams the prefetchers
// follow, but in an arbitrary order they are random reads over all the shares (2 per
// link and axis: 2.3 MB for a 32^3 lattice in float, out of L2). Scatter instead adds
// each link's shares to its masses' forces one link at a time in link order, a's share
// then b's: the scalar loop's order, in which each mass's shares also come in link order,
// so every sum is the lists' (and pmpd's) and the samples are the same. It reads the
// shares sequentially and updates the forces at random, over the masses' force arrays
// alone (masses x Dim: 0.4 MB at 32^3). For the linear links it is fused with pass 1
// (linkPassScatter), for the NLlinks it follows their pass 1 (scatterShares). Which pass 2
// a tier takes: Auto (Incidence::measureOrder, at each merge of its lists: scatter when
// the order is poor and the shares are past kScatterBytes), or forced (the tests, the
// benchmark). The xlinks' shares are in law order: their pass 2 always reads the lists.
enum class Pass2 : int { Auto = 0, Lists = 1, Scatter = 2 };

// Consecutive links on the same mass a (a grid's links are made point by point: 2 or 3
// in a row from each mass) keep a's force in a register through their run instead of a
// store and a load per link (a chain through memory, store to load, that bound the plain
// loop): a's sum is still f + s1 + s2 + .. in link order, a b share on a itself (a
// self-link) joins it in its place, and the other b shares go to memory in link order.
template <int Dim, typename Real>
MSS_ALWAYS_INLINE void scatterRuns(const int n, const std::int32_t* __restrict A, const std::int32_t* __restrict B,
                                   const Real* const* share, const int off, Real* const* force) {
    const Real* __restrict sa0 = share[0];
    const Real* __restrict sa1 = share[Dim > 1 ? 1 : 0];
    const Real* __restrict sa2 = share[Dim - 1];
    Real* __restrict f0 = force[0];
    Real* __restrict f1 = force[Dim > 1 ? 1 : 0];
    Real* __restrict f2 = force[Dim - 1];
    int i = 0;
    while (i < n) {
        const int a = A[i];
        Real g0 = f0[a], g1 = Dim > 1 ? f1[a] : Real(0), g2 = Dim > 2 ? f2[a] : Real(0);
        do {
            const int b = B[i];
            g0 += sa0[i];
            if (Dim > 1)
                g1 += sa1[i];
            if (Dim > 2)
                g2 += sa2[i];
            if (b == a) {
                g0 += sa0[off + i];
                if (Dim > 1)
                    g1 += sa1[off + i];
                if (Dim > 2)
                    g2 += sa2[off + i];
            } else {
                f0[b] += sa0[off + i];
                if (Dim > 1)
                    f1[b] += sa1[off + i];
                if (Dim > 2)
                    f2[b] += sa2[off + i];
            }
            ++i;
        } while (i < n && A[i] == a);
        f0[a] = g0;
        if (Dim > 1)
            f1[a] = g1;
        if (Dim > 2)
            f2[a] = g2;
    }
}


// Pass 1 and the scatter fused: pass 1 (the same SIMD loops) kScatterChunk links or run
// steps at a time into a buffer that stays in L1, each chunk's shares then added before
// the next chunk, so the shares never go to memory. The chunks go in link order, and each
// chunk adds each mass's shares in link order, so each mass's sum is the scalar loop's.
// A gathered chunk is scattered link by link (scatterRuns). A stencil run's chunk is
// added as stripes (fusedStencil), with no index at all. This is pass 2 for the masses
// in an arbitrary order, and for networks made mostly of stencil runs (the grids).
// p.shareA and p.shareB are not written.
constexpr int kScatterChunk = 128;

template <int Dim, typename Real, bool VelocityDamping>
MSS_ALWAYS_INLINE void fusedSegment(const PassArgs<Dim, Real>& p, int s, int n, Real* const* force) {
    alignas(64) Real buf[Dim][2 * kScatterChunk];
    Real* sa[Dim];
    Real* sb[Dim];
    const Real* sh[Dim];
    for (int k = 0; k < Dim; ++k) {
        sa[k] = buf[k];
        sb[k] = buf[k] + kScatterChunk;
        sh[k] = buf[k];
    }
    for (int c = 0; c < n; c += kScatterChunk) {
        const int len = n - c < kScatterChunk ? n - c : kScatterChunk;
        linkSegmentTo<Dim, Real, VelocityDamping, 0>(p, s + c, len, nullptr, sa, sb);
        scatterRuns<Dim, Real>(len, p.a + s + c, p.b + s + c, sh, kScatterChunk, force);
    }
}

// The order in which a stencil run's shares reach each of its masses: mass m0 + u gets
// the a share of phase r from link (u, r) and the b share from link (u - s[r], r), and
// link (t, r) comes before (t', r') when t < t', or t = t' and r < r' (its index is
// t q + r), a's share before b's in one link. That order does not depend on u: the
// 2 q shares sorted by the step they come from (u - offset: the larger offset first),
// then by phase, then a before b. term = 2 r + (0: a, 1: b); returns the terms' count.
inline int stencilTerms(const StencilRun& run, std::int32_t* term) {
    const int n = 2 * run.q;
    for (int j = 0; j < n; ++j)
        term[j] = j;
    auto offset = [&](int j) { return j % 2 ? run.s[j / 2] : 0; };
    for (int j = 1; j < n; ++j) // insertion sort of at most 6: by offset descending, then j
        for (int i = j; i > 0 && (offset(term[i - 1]) < offset(term[i]) ||
                                  (offset(term[i - 1]) == offset(term[i]) && term[i - 1] > term[i]));
             --i) {
            const std::int32_t t = term[i];
            term[i] = term[i - 1];
            term[i - 1] = t;
        }
    return n;
}

// Steps [0, len) of a stencil run from its mass m0, their shares phase by phase (phase
// r's a shares at sa[k][r len + t], its b shares at sb[k][r len + t]): each of the 2 q
// shares, in stencilTerms' order, added to its masses as one stripe (f[m0 + offset + t]
// += share[t]), so each mass gets them in link order, one add at a time.
template <int Dim, typename Real>
MSS_ALWAYS_INLINE void addStencilStripes(const StencilRun& run, int m0, int len, const Real* const* sa,
                                         const Real* const* sb, Real* const* force) {
    for (int j = 0; j < 2 * run.q; ++j) {
        const int r = run.term[j] / 2, b = run.term[j] % 2;
        const int m = m0 + (b ? run.s[r] : 0);
        for (int k = 0; k < Dim; ++k)
            accumulateStripe<Real>(len, (b ? sb[k] : sa[k]) + r * len, force[k] + m);
    }
}

// A stencil run in the scatter order: each chunk of steps through pass 1 into a buffer
// (phase r's shares at r len), then each of the 2 q shares, in stencilTerms' order, added
// to its masses as one stripe (f[m0 + offset + t] += share[t], t < len). Each mass gets
// its shares of the chunk in link order, one add at a time, so its sum rounds as the
// scalar loop's does.
template <int Dim, typename Real, bool VelocityDamping, int Q, bool SplitPhases>
MSS_ALWAYS_INLINE void fusedStencil(const PassArgs<Dim, Real>& p, const StencilRun& run, Real* const* force) {
    alignas(64) Real buf[Dim][2 * Q * kScatterChunk];
    Real* sa[Dim];
    Real* sb[Dim];
    for (int k = 0; k < Dim; ++k) {
        sa[k] = buf[k];
        sb[k] = buf[k] + Q * kScatterChunk;
    }
    for (int c = 0; c < run.len; c += kScatterChunk) {
        const int len = run.len - c < kScatterChunk ? run.len - c : kScatterChunk;
        const int s = run.start + c * Q;
        linkSegmentTo<Dim, Real, VelocityDamping, Q, SplitPhases>(p, s, len, &run, sa, sb);
        addStencilStripes<Dim, Real>(run, p.a[s], len, sa, sb, force);
    }
}

// Pass 2 in link order from the shares pass 1 stored: links [0, n), a gathered link's
// shares in slots i (a's) and off + i (b's) of share[k], a stencil run's phase by phase
// from its first link's slots (stencilSlot), added as stripes (the NLlinks).
template <int Dim, typename Real>
void scatterShares(int n, const std::int32_t* A, const std::int32_t* B, int off, Real* const* share, int runs,
                   const StencilRun* run, Real* const* f) {
    forEachSegment(n, runs, run, [&](auto q, int s, int len, const StencilRun* R) MSS_LAMBDA_INLINE {
        const Real* sa[Dim];
        const Real* sb[Dim];
        for (int k = 0; k < Dim; ++k) {
            sa[k] = share[k] + s;
            sb[k] = share[k] + off + s;
        }
        if constexpr (decltype(q)::value <= 0) // gathered links and fans: their own slots
            scatterRuns<Dim, Real>(len, A + s, B + s, sa, off, f);
        else
            addStencilStripes<Dim, Real>(*R, A[s], len, sa, sb, f);
    });
}

template <int Dim, typename Real, bool VelocityDamping, bool SplitPhases>
MSS_ALWAYS_INLINE void linkPassScatter(const PassArgs<Dim, Real>& p, Real* const* force) {
    forEachSegment(p.n, p.runs, p.run, [&](auto q, int s, int n, const StencilRun* run) MSS_LAMBDA_INLINE {
        constexpr int Q = decltype(q)::value;
        if constexpr (Q <= 0) // gathered links and fans (their own slots), link by link
            fusedSegment<Dim, Real, VelocityDamping>(p, s, n, force);
        else
            fusedStencil<Dim, Real, VelocityDamping, Q, SplitPhases>(p, *run, force);
    });
}

template <int Dim, typename Real, bool VelocityDamping>
void linkPassScatterSse2(const PassArgs<Dim, Real>& p, Real* const* force) {
    linkPassScatter<Dim, Real, VelocityDamping, kBaselineSplitsPhases>(p, force);
}

#if MSS_LINK_X86_DISPATCH
template <int Dim, typename Real, bool VelocityDamping>
__attribute__((target("avx2"))) void linkPassScatterAvx2(const PassArgs<Dim, Real>& p, Real* const* force) {
    linkPassScatter<Dim, Real, VelocityDamping, false>(p, force);
}
#endif

template <int Dim, typename Real, bool VelocityDamping>
void linkPassScatter(Kernel k, const PassArgs<Dim, Real>& p, Real* const* force) {
#if MSS_LINK_X86_DISPATCH
    if (k == Kernel::Avx2)
        return linkPassScatterAvx2<Dim, Real, VelocityDamping>(p, force);
#endif
    (void)k;
    linkPassScatterSse2<Dim, Real, VelocityDamping>(p, force);
}

// How far, in links, the j-th shares of two consecutive masses may be apart for a read
// of the lists to count as near (the grid orders' lists: 1 to 3 links apart).
constexpr int kNearLinks = 32;
// The shares' size past which pass 2 scatters when the order is poor: 768 KiB, three
// quarters of one core's L2 on the machine measured (AMD EPYC, Zen 4 class; the masses'
// state and the links' fields share it). The size sweep puts the break-even between
// 0.55 MB (3D 20^3: a tie) and 1.04 MB (2D 181^2: the scatter 3 % faster).
constexpr std::size_t kScatterBytes = std::size_t(768) << 10;

// Slice c of the lists of masses (its 8 masses m0 = 8c ..), its rows from rows[pos];
// returns the position after them. A slice whose padding would more than double it gets
// width -1 (the lists) and no rows.
// contig (may be null): per row, whether its slots are consecutive.
inline int buildSlice(int c, const std::int32_t* start, const std::int32_t* inc, std::int32_t pad, int pos,
                      std::int32_t* sliceStart, std::int32_t* width, std::int32_t* rows,
                      std::int32_t* contig = nullptr, std::int32_t* stripe = nullptr) {
    const int m0 = c * kLanes;
    int maxDeg = 0;
    for (int l = 0; l < kLanes; ++l) {
        const int d = start[m0 + l + 1] - start[m0 + l];
        maxDeg = d > maxDeg ? d : maxDeg;
    }
    const int ends = start[m0 + kLanes] - start[m0];
    sliceStart[c] = pos;
    if (stripe)
        stripe[c] = 0;
    if (kLanes * maxDeg > 2 * ends + 2 * kLanes) {
        width[c] = -1;
        return pos;
    }
    width[c] = maxDeg;
    for (int j = 0; j < maxDeg; ++j) {
        const int row = pos;
        for (int l = 0; l < kLanes; ++l) {
            const int s = start[m0 + l], d = start[m0 + l + 1] - s;
            rows[pos++] = j < d ? inc[s + j] : pad;
        }
        if (contig) {
            bool consecutive = true;
            for (int l = 1; l < kLanes; ++l)
                consecutive = consecutive && rows[row + l] == rows[row] + l;
            contig[row / kLanes] = consecutive ? 1 : 0;
        }
    }
    if (contig && stripe && maxDeg > 0) { // every row contiguous: a stripe, or the next slice of one
        const int r0 = sliceStart[c] / kLanes;
        bool all = true;
        for (int j = 0; j < maxDeg; ++j)
            all = all && contig[r0 + j];
        bool continues = all && c > 0 && stripe[c - 1] != 0 && width[c - 1] == maxDeg;
        for (int j = 0; continues && j < maxDeg; ++j)
            continues = rows[sliceStart[c] + j * kLanes] == rows[sliceStart[c - 1] + j * kLanes] + kLanes;
        stripe[c] = !all ? 0 : continues ? 2 : 1;
    }
    return pos;
}

// Builds the slices from the lists of masses [0, masses): rows has room for
// 2 * ends + 2 * kLanes * (masses / kLanes + 1) entries (ends = 2 * links), the bound of
// slices padded at most to twice their shares plus 2 rows; pad is the -0 slot.
inline void buildSlices(int masses, const std::int32_t* start, const std::int32_t* inc, std::int32_t pad,
                        std::int32_t* sliceStart, std::int32_t* width, std::int32_t* rows,
                        std::int32_t* contig = nullptr, std::int32_t* stripe = nullptr) {
    int pos = 0;
    for (int c = 0; c < masses / kLanes; ++c)
        pos = buildSlice(c, start, inc, pad, pos, sliceStart, width, rows, contig, stripe);
}

// ---- stencil runs (issue 16 item 1: the chain kernel and the grids as cases of the two-pass kernel) ----
//
// The runs of StencilRun among a tier's links, found at each merge of its lists: at link
// i, the longest run of 1, 2 or 3 phases (the one that covers the most links), taken if
// it has at least kMinRunSteps steps and kMinRunLinks links; otherwise link i is gathered
// and the search goes on from i + 1. A chain run (q = 1, s = 1: strings, the rows of
// meshes built row by row) is one case; a reversed or jumping link ends a run.
constexpr int kMinRunSteps = 8;
constexpr int kMinRunLinks = 8;
constexpr int kLongRunSteps = 96; // runs this long are added as stripes (Incidence::measureOrder)

// The steps of the run of q phases from link i (0: links i .. i + q - 1 do not all start
// at one mass).
inline int stencilSteps(int i, int n, int q, const std::int32_t* A, const std::int32_t* B) {
    if (i + q > n)
        return 0;
    const int m0 = A[i];
    for (int r = 0; r < q; ++r)
        if (A[i + r] != m0)
            return 0;
    int len = 1;
    for (; i + (len + 1) * q <= n; ++len) {
        const int j = i + len * q;
        bool same = true;
        for (int r = 0; r < q; ++r)
            same = same && A[j + r] == m0 + len && B[j + r] - A[j + r] == B[i + r] - m0;
        if (!same)
            break;
    }
    return len;
}

// The steps of the fan from link i: links i + t joining A[i] and B[i] + t.
inline int fanSteps(int i, int n, const std::int32_t* A, const std::int32_t* B) {
    int len = 1;
    while (i + len < n && A[i + len] == A[i] && B[i + len] == B[i] + len)
        ++len;
    return len;
}

// The runs among links [from, n) into out (room for (n - from) / kMinRunLinks + 1);
// returns how many. A fan is taken where it covers more links than a stencil run would.
inline int findStencilRuns(int from, int n, const std::int32_t* A, const std::int32_t* B, StencilRun* out) {
    int runs = 0, i = from;
    while (i < n) {
        int q = 0, len = 0;
        for (int c = 1; c <= kMaxPhases; ++c) {
            const int l = stencilSteps(i, n, c, A, B);
            if (l >= kMinRunSteps && c * l >= kMinRunLinks && c * l > q * len) {
                q = c;
                len = l;
            }
        }
        const int fl = fanSteps(i, n, A, B);
        const bool fan = fl >= kMinRunSteps && fl >= kMinRunLinks && fl > q * len;
        if (fan) {
            q = 1;
            len = fl;
        }
        if (q == 0) {
            ++i;
            continue;
        }
        StencilRun& r = out[runs++];
        r.start = i;
        r.len = len;
        r.q = q;
        r.fan = fan;
        for (int k = 0; k < kMaxPhases; ++k)
            r.s[k] = k < q ? B[i + k] - A[i] : 0;
        stencilTerms(r, r.term);
        i += q * len;
    }
    return runs;
}

// ---- one tier's incidence, kept valid under live edits (issue 16 item 2) ----
//
// The lists cover the links [0, links) and the masses [0, masses); links added after
// them (the tail, [links, n)) are added after pass 2 one at a time in link order
// (addTail), which is where their shares come in each mass's sum, so the samples stay
// those of the one-link-at-a-time loop. Edits never rebuild everything on the real-time
// thread in one go:
//  - an added link joins the tail, O(1); when the tail passes 256 + links / 8 links it
//    is merged into the lists (merge: a sequential move of the lists plus a counting
//    sort of the tail alone, O(masses + ends) with no scattered pass over every link);
//  - a deleted mass (pmpd's delMass, with the links it takes along; it already moves
//    every later element down) has the lists rebuilt at the next step, a merge of every
//    link (about one step's work of the same network, bench/REPORT.md); renumbering the
//    lists in place was measured slower than that;
//  - the slices from the first one an edit touches are marked -1 (the lists) and rebuilt
//    kSliceBudget slices per step (buildSlicesStep): every slice is always either exact
//    or the lists, so pass 2 is exact at every step.
// The first build after a clear is a merge of every link as a tail.
constexpr int kSliceBudget = 128; // slices (of kLanes masses) rebuilt per step

struct Incidence {
    std::int32_t* start = nullptr; // masses + 1
    std::int32_t* inc = nullptr;
    std::int32_t* sliceStart = nullptr;
    std::int32_t* width = nullptr;
    std::int32_t* rows = nullptr;
    std::int32_t* contig = nullptr;   // per row of rows: consecutive slots (buildSlice)
    std::int32_t* stripe = nullptr;   // per slice: all its rows consecutive (1), continuing slice c - 1 (2)
    StencilRun* run = nullptr; // the stencil runs among the links the lists cover (merge with stencils)
    int runs = 0;
    int masses = 0;    // masses the lists cover
    int links = 0;     // links the lists cover; the others are the tail
    int sliceFrom = 0; // slices [sliceFrom, masses / kLanes) are -1 and being rebuilt
    bool valid = false;
    bool poorOrder = false; // the lists' reads are mostly far apart (measureOrder)
    bool scatter = false;   // pass 2 scatters (Pass2::Auto): poorOrder and the shares out of L2,
                            // or half the links or more in stencil runs (fusedStencil)

    // The lists' memory for up to `maxMasses` masses and `maxLinks` links, from the
    // network's arena (its counting pass and its allocation alike).
    template <typename Arena> void take(Arena& arena, std::size_t maxMasses, std::size_t maxLinks) {
        const std::size_t slices = maxMasses / kLanes + 1;
        start = arena.template take<std::int32_t>(maxMasses + 1);
        inc = arena.template take<std::int32_t>(2 * maxLinks);
        sliceStart = arena.template take<std::int32_t>(slices);
        width = arena.template take<std::int32_t>(slices);
        rows = arena.template take<std::int32_t>(4 * maxLinks + 2 * kLanes * slices);
        contig = arena.template take<std::int32_t>((4 * maxLinks) / kLanes + 2 * slices);
        stripe = arena.template take<std::int32_t>(slices);
        run = arena.template take<StencilRun>(maxLinks / kMinRunLinks + 1);
    }

    void reset() {
        masses = links = sliceFrom = runs = 0;
        start[0] = 0;
        valid = true;
        poorOrder = scatter = false;
    }

    // After a merge, whether the masses' order is poor for the lists: the j-th entries of
    // consecutive masses' lists more than kNearLinks links apart for more than a quarter
    // of the pairs compared (an arbitrary numbering: nearly all; the grid orders: about
    // one row's end in W), on kOrderSamples pairs of masses spread over the lists (the
    // fraction is all that counts; every pair doubled the cost of a rebuild). off: the b
    // shares' slot offset; shareBytes: the bytes of one entry's shares (Dim values).
    // Scatter when the order is poor and the shares are more than kScatterBytes: below
    // that the lists' gathers hit L2 and their SIMD sums are faster (bench/REPORT.md, the
    // size sweep). Scatter too when half the links or more are in stencil runs of at least
    // kLongRunSteps steps: their stripes add the shares with no index and no slice, and
    // are faster than the lists once they are that long (bench/REPORT.md, "Stencil runs").
    void measureOrder(int off, std::size_t shareBytes) {
        constexpr int kOrderSamples = 2048;
        const int stride = masses / kOrderSamples > 1 ? masses / kOrderSamples : 1;
        long compared = 0, far = 0;
        for (int m = 1; m < masses; m += stride) {
            const int s0 = start[m - 1], s1 = start[m];
            const int d0 = s1 - s0, d1 = start[m + 1] - s1, d = d0 < d1 ? d0 : d1;
            for (int j = 0; j < d; ++j) {
                const int p = inc[s0 + j], q = inc[s1 + j];
                const int diff = (q < off ? q : q - off) - (p < off ? p : p - off);
                far += static_cast<unsigned>(diff + kNearLinks) > static_cast<unsigned>(2 * kNearLinks);
            }
            compared += d;
        }
        poorOrder = 4 * far > compared;
        long inLongRuns = 0;
        for (int r = 0; r < runs; ++r)
            inLongRuns += run[r].len >= kLongRunSteps && !run[r].fan ? long(run[r].q) * run[r].len : 0;
        scatter = (poorOrder && std::size_t(start[masses]) * shareBytes > kScatterBytes) || 2 * inLongRuns >= links;
    }

    int slices() const { return masses / kLanes; }

    void resetSlicesFrom(int c0) {
        if (c0 < sliceFrom)
            sliceFrom = c0;
        for (int c = sliceFrom; c < slices(); ++c) {
            width[c] = -1;
            stripe[c] = 0;
        }
    }

    bool tailDue(int n) const { return n - links > 256 + links / 8; }

    // The tail [links, n) into the lists, which then cover nm masses. tmp: nm + 1 ints.
    // off: the b shares' slot offset. stencils: the tail's stencil runs are found (the
    // runs before stay as they are: their slots are in the lists) and their links' shares
    // take their runs' slots (stencilSlot); otherwise link i's shares are in slots i and
    // off + i.
    void merge(int nm, int n, const std::int32_t* A, const std::int32_t* B, int off, std::int32_t* tmp,
               bool stencils = false) {
        const int nmOld = masses, l0 = links;
        const int oldEnd = start[nmOld];
        for (int m = 0; m < nm; ++m)
            tmp[m] = 0;
        int lowest = nmOld;
        for (int i = l0; i < n; ++i) {
            ++tmp[A[i]];
            ++tmp[B[i]];
            lowest = A[i] < lowest ? A[i] : lowest;
            lowest = B[i] < lowest ? B[i] : lowest;
        }
        const int tail = 2 * (n - l0);
        // from the last mass down: each list moves up by the tail ends of the masses before it
        int suffix = 0, oldNext = oldEnd;
        for (int m = nm - 1; m >= 0; --m) {
            const int oldS = m < nmOld ? start[m] : oldEnd;
            const int len = oldNext - oldS;
            suffix += tmp[m];
            const int newS = oldS + (tail - suffix);
            for (int j = len - 1; j >= 0; --j) // dest >= source: backwards
                inc[newS + j] = inc[oldS + j];
            tmp[m] = newS + len; // where mass m's tail entries go
            start[m] = newS;
            oldNext = oldS;
        }
        start[nm] = oldEnd + tail;
        int r = runs;
        if (stencils)
            runs += findStencilRuns(l0, n, A, B, run + runs);
        for (int i = l0; i < n; ++i) {
            while (r < runs && i >= run[r].start + run[r].q * run[r].len)
                ++r;
            const int slot = r < runs && i >= run[r].start ? stencilSlot(run[r], i) : i;
            inc[tmp[A[i]]++] = slot;
            inc[tmp[B[i]]++] = off + slot;
        }
        masses = nm;
        links = n;
        const int c0 = (lowest < nmOld ? lowest : nmOld) / kLanes;
        resetSlicesFrom(c0);
    }

    // Rebuilds up to budget slices of those marked for it; pad: the -0 slot.
    void buildSlicesStep(int budget, std::int32_t pad) {
        const int end = slices();
        if (sliceFrom >= end)
            return;
        int c = sliceFrom;
        int pos = c == 0 ? 0 : sliceStart[c - 1] + (width[c - 1] > 0 ? width[c - 1] * kLanes : 0);
        const int stop = end - c > budget ? c + budget : end;
        for (; c < stop; ++c)
            pos = buildSlice(c, start, inc, pad, pos, sliceStart, width, rows, contig, stripe);
        sliceFrom = c;
    }
};

} // namespace linkkernel
} // namespace mss
