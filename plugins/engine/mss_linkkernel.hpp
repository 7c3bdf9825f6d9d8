// MSS engine: pass 1 of the linear links' two-pass kernel (issue 16), for any link list.
//
// Pass 1 computes every link's force from positions and velocities gathered by the
// link's mass indices, into two per-axis arrays: the share for mass a and the share for
// mass b. Pass 2 (Network::accumulateLinkShares) adds each mass's shares in link order,
// from an incidence list, so every mass's sum is done in the order of the one-link-at-
// a-time loop (Network::linkRange) and the samples are bit-identical to it.
//
// The operations are linkRange's, in its order: pmpd's length sqrt((dy*dy + dx*dx) +
// dz*dz) with an exactly rounded square root, 1/L (0 at L = 0), K (L - L0) + D rate,
// (F d_k) / L per axis (§step, §float32). The engine builds with -ffp-contract=off and
// without -ffast-math, so GCC vectorises these loops without contracting or reordering
// anything; the SSE2 and AVX2 variants therefore give the same samples.
#pragma once

#include <cmath>
#include <cstdint>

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
};

// The kernels take their arrays as __restrict parameters: GCC 12 vectorises the gathers
// then, not through __restrict locals copied from a struct.
template <typename Real>
inline __attribute__((always_inline)) void linkPass1D(const int n, const std::int32_t* __restrict A,
                                                      const std::int32_t* __restrict B, const Real* __restrict x,
                                                      const Real* __restrict v, const float* __restrict K,
                                                      const float* __restrict D, const float* __restrict L0,
                                                      Real* __restrict lPrev, Real* __restrict sa,
                                                      Real* __restrict sb) {
    for (int i = 0; i < n; ++i) {
        const int a = A[i], b = B[i];
        Real L = x[a] - x[b];
        lPrev[i] = L;
        Real F = K[i] * (L - L0[i]);
        F = F + D[i] * (v[a] - v[b]);
        sa[i] = -F; // f[a] -= F is f[a] + (-F), exactly
        sb[i] = F;
    }
}

template <int Dim, typename Real, bool VelocityDamping>
inline __attribute__((always_inline)) void
linkPassND(const int n, const std::int32_t* __restrict A, const std::int32_t* __restrict B, const Real* __restrict x0,
           const Real* __restrict x1, const Real* __restrict x2, const Real* __restrict v0, const Real* __restrict v1,
           const Real* __restrict v2, const float* __restrict K, const float* __restrict D,
           const float* __restrict L0, Real* __restrict lPrev, Real* __restrict sa0, Real* __restrict sa1,
           Real* __restrict sa2, Real* __restrict sb0, Real* __restrict sb1, Real* __restrict sb2) {
    for (int i = 0; i < n; ++i) {
        const int a = A[i], b = B[i];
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
            rate = L - lPrev[i];
        } else { // Network::lengthRate's sum, from 0, in axis order
            Real r = 0;
            r += d0 * (v0[b] - v0[a]);
            r += d1 * (v1[b] - v1[a]);
            if (Dim == 3)
                r += d2 * (v2[b] - v2[a]);
            rate = r * u;
        }
        Real F = K[i] * (L - L0[i]);
        F = F + D[i] * rate;
        lPrev[i] = L;
        Real F0 = (F * d0) * u;
        Real F1 = (F * d1) * u;
        sa0[i] = F0;
        sb0[i] = -F0; // f[b] -= Fk is f[b] + (-Fk), exactly
        sa1[i] = F1;
        sb1[i] = -F1;
        if (Dim == 3) {
            Real F2 = (F * d2) * u;
            sa2[i] = F2;
            sb2[i] = -F2;
        }
    }
}

template <int Dim, typename Real, bool VelocityDamping>
inline __attribute__((always_inline)) void linkPass(const PassArgs<Dim, Real>& p) {
    if constexpr (Dim == 1)
        linkPass1D<Real>(p.n, p.a, p.b, p.x[0], p.v[0], p.K, p.D, p.L0, p.lPrev, p.shareA[0], p.shareB[0]);
    else // in 2D the third axis's arrays are never touched
        linkPassND<Dim, Real, VelocityDamping>(p.n, p.a, p.b, p.x[0], p.x[1], p.x[Dim - 1], p.v[0], p.v[1],
                                               p.v[Dim - 1], p.K, p.D, p.L0, p.lPrev, p.shareA[0], p.shareA[1],
                                               Dim == 3 ? p.shareA[Dim - 1] : nullptr, p.shareB[0], p.shareB[1],
                                               Dim == 3 ? p.shareB[Dim - 1] : nullptr);
}

template <int Dim, typename Real, bool VelocityDamping> void linkPassSse2(const PassArgs<Dim, Real>& p) {
    linkPass<Dim, Real, VelocityDamping>(p);
}

#if MSS_LINK_X86_DISPATCH
template <int Dim, typename Real, bool VelocityDamping>
__attribute__((target("avx2"))) void linkPassAvx2(const PassArgs<Dim, Real>& p) {
    linkPass<Dim, Real, VelocityDamping>(p);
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

} // namespace linkkernel
} // namespace mss
