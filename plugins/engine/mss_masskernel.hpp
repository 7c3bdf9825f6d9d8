// MSS engine: the masses' plain update and their DEnv velocity damping, compiled per
// instruction set (issue 16), chosen by the network's link kernel (linkkernel::Kernel).
//
// Each loop is written once, as an always-inline template; updateSse2 / updateAvx2 (and
// dampSse2 / dampAvx2) instantiate it for the baseline and for AVX2 (target("avx2")),
// and update(Kernel, ...) / damp(Kernel, ...) dispatch on the kernel the network already
// chose for its links (Network::setLinkKernel: no second CPU probe). The engine builds
// with -ffp-contract=off and without -ffast-math, so GCC vectorises these loops without
// contracting or reordering anything: every variant gives the same samples.
//
// update: pmpd's mass update, per axis, for a network without mass extras (gravity,
// overdamp, speed limit, own bounds): v += F invM, F = 0, x += v, then pmpd's bounds
// (a mass past a bound stops on it, its velocity what it really moved), branch-free.
// Kernel::Scalar (today's path) runs the same loop inlined in Network::updateMasses.
//
// damp: pmpd2d~/3d~'s DEnv, f += (-((|v| - Doff) DEnv) v) / |v|, with pmpd's |v|
// (sqrt((vx vx + vy vy) + vz vz)), for the masses with DEnv != 0 and v != 0, the others
// untouched: the operations of Network::velocityDamping's one-mass-at-a-time loop (kept
// for Kernel::Scalar), evaluated for every mass and selected, so the loop vectorises.
#pragma once

#include "mss_base.hpp"
#include "mss_linkkernel.hpp"

#include <cmath>
#include <cstdint>

namespace mss {
namespace masskernel {

using linkkernel::Kernel;

template <int Dim, typename Real> struct MassArgs {
    int n;
    const float* invM;
    Real* x[Dim];
    Real* v[Dim];
    Real* f[Dim];
    Real lo[Dim];
    Real hi[Dim];
};

// One axis of the mass update. Branch-free; inside the bounds the correction is exactly 0.
template <typename Real>
MSS_ALWAYS_INLINE void updateAxis(const int n, const float* __restrict invM, Real* __restrict x, Real* __restrict v,
                                  Real* __restrict f, const Real lo, const Real hi) {
    for (int i = 0; i < n; ++i) {
        Real vi = v[i] + f[i] * invM[i];
        f[i] = 0;
        Real xi = x[i] + vi;
        Real c = xi < lo ? lo : (xi > hi ? hi : xi);
        v[i] = vi - (xi - c);
        x[i] = c;
    }
}

template <int Dim, typename Real> MSS_ALWAYS_INLINE void update(const MassArgs<Dim, Real>& p) {
    for (int k = 0; k < Dim; ++k)
        updateAxis<Real>(p.n, p.invM, p.x[k], p.v[k], p.f[k], p.lo[k], p.hi[k]);
}

template <int Dim, typename Real> void updateSse2(const MassArgs<Dim, Real>& p) { update<Dim, Real>(p); }

#if MSS_LINK_X86_DISPATCH
template <int Dim, typename Real> __attribute__((target("avx2"))) void updateAvx2(const MassArgs<Dim, Real>& p) {
    update<Dim, Real>(p);
}
#endif

// Kernel::Scalar too takes the baseline variant here (Network::updateMasses inlines the
// loop for it instead).
template <int Dim, typename Real> void update(Kernel k, const MassArgs<Dim, Real>& p) {
#if MSS_LINK_X86_DISPATCH
    if (k == Kernel::Avx2)
        return updateAvx2<Dim, Real>(p);
#endif
    (void)k;
    updateSse2<Dim, Real>(p);
}

// ---- DEnv velocity damping (2D/3D, and 1D with mass extras) ----

template <int Dim, typename Real> struct DampArgs {
    int n;
    const float* dEnv;
    const float* dOff;
    const Real* v[Dim];
    Real* f[Dim];
};

template <int Dim, typename Real>
MSS_ALWAYS_INLINE void dampLoop(const int n, const float* __restrict dEnv, const float* __restrict dOff,
                                const Real* __restrict v0, const Real* __restrict v1, const Real* __restrict v2,
                                Real* __restrict f0, Real* __restrict f1, Real* __restrict f2) {
    for (int i = 0; i < n; ++i) {
        const float de = dEnv[i];
        Real q = v0[i] * v0[i];
        if (Dim > 1)
            q = q + v1[i] * v1[i];
        if (Dim == 3)
            q = q + v2[i] * v2[i];
        const bool on = (de != 0.f) & (q != 0); // (no short circuit: no branch)
        Real sp = std::sqrt(q);
        Real Fd = -((sp - dOff[i]) * de);
        Real inv = 1 / sp; // (inf at q = 0: not picked)
        const Real s0 = f0[i] + (Fd * v0[i]) * inv; // (computed for every mass, picked)
        f0[i] = linkkernel::blend(on, s0, f0[i]);
        if (Dim > 1) {
            const Real s1 = f1[i] + (Fd * v1[i]) * inv;
            f1[i] = linkkernel::blend(on, s1, f1[i]);
        }
        if (Dim == 3) {
            const Real s2 = f2[i] + (Fd * v2[i]) * inv;
            f2[i] = linkkernel::blend(on, s2, f2[i]);
        }
    }
}

template <int Dim, typename Real> MSS_ALWAYS_INLINE void damp(const DampArgs<Dim, Real>& p) {
    const int y = Dim > 1 ? 1 : 0, z = Dim - 1; // axes never read are passed as axis 0 (or 1)
    dampLoop<Dim, Real>(p.n, p.dEnv, p.dOff, p.v[0], p.v[y], p.v[z], p.f[0], Dim > 1 ? p.f[y] : nullptr,
                        Dim == 3 ? p.f[z] : nullptr);
}

template <int Dim, typename Real> void dampSse2(const DampArgs<Dim, Real>& p) { damp<Dim, Real>(p); }

#if MSS_LINK_X86_DISPATCH
template <int Dim, typename Real> __attribute__((target("avx2"))) void dampAvx2(const DampArgs<Dim, Real>& p) {
    damp<Dim, Real>(p);
}
#endif

template <int Dim, typename Real> void damp(Kernel k, const DampArgs<Dim, Real>& p) {
#if MSS_LINK_X86_DISPATCH
    if (k == Kernel::Avx2)
        return dampAvx2<Dim, Real>(p);
#endif
    (void)k;
    dampSse2<Dim, Real>(p);
}

} // namespace masskernel
} // namespace mss
