// MSS engine: pass 1 of the xlinks' two-pass kernel (issue 16 item 1, the third tier),
// one kernel per law (mss_laws.hpp), feeding the same pass 2 as the linear links and
// NLlinks (linkkernel::accumulate on the xlinks' own incidence).
//
// The operations are those of Network::xLinkForces, in its order, link by link (the
// one-link-at-a-time loop, kept as Kernel::Scalar): d = x_a - x_b, L = |d| (pmpd's
// sqrt((dy*dy + dx*dx) + dz*dz), exactly rounded; 1D the signed d), rate L - Lprev, the
// gate Lmin <= L < Lmax and L != 0, the velocity rate (0 + d_0 dv_0 + ...) / L, the
// law's force, the force bound, breaking and creep (mss_laws.hpp), then the shares
// (f_a -= F d_k / L is f_a + (-(F d_k) u), exactly). An inactive link, a link outside
// its gate and a link that breaks add -0, which leaves every sum as it is; an inactive
// link keeps its lPrev and force.
//
// The xlinks are plain structs (XLinkT, filled field by field by the commands and the
// model format), so each kernel takes its links in chunks of kXChunk: a gather of the
// fields it reads into arrays (scalar), the geometry (gathers of the positions,
// vectorised), the law (vectorised where the law is arithmetic: Power and TLink with
// Pow 1, or in float Pow 0.5, 1.5, 2, 3 through the rounding check of the NLlinks; Pluck,
// Clipped, Bow; one link at a time where it calls std::pow, std::tanh or reads tables;
// the hinge, whose angles call std::atan2, has its own kernel, xHingePass, below),
// the force bound and the shares (vectorised, stored contiguously: a law's links have
// consecutive share slots, Network::rebuildXKernel), then breaking and creep (scalar,
// only in a chunk where some link has them) and the write-back of lPrev and force.
// Links that break are marked in `broke` (by link index): Network queues them in link
// order, as the scalar loop does.
#pragma once

#include "mss_laws.hpp"
#include "mss_linkkernel.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace mss {
namespace linkkernel {

template <int Dim, typename Real> struct XPassArgs {
    int n;                   // links of this law
    const std::int32_t* idx; // their link indices, ascending
    int slot0;               // their share slots: slot0 .. slot0 + n
    XLinkT<Real>* links;
    const Table* tables;
    const Real* x[Dim];
    const Real* v[Dim];
    Real* shareA[Dim]; // mass a's share of slot s: shareA[k][s]; b's: shareB[k][s]
    Real* shareB[Dim];
    Real lifeWeight;         // creep's share per force evaluation (Network::mLifeWeight)
    std::int32_t* broke;     // per link index: set to 1 when the link breaks
    int* brokeCount;         // incremented for each
};

constexpr int kXChunk = 64;

// Comparisons that raise no exception (the values of <, <=, >).
template <typename A, typename B> MSS_ALWAYS_INLINE bool qLess(A a, B b) { return __builtin_isless(a, b); }
template <typename A, typename B> MSS_ALWAYS_INLINE bool qLessEq(A a, B b) { return __builtin_islessequal(a, b); }
template <typename A, typename B> MSS_ALWAYS_INLINE bool qGreater(A a, B b) { return __builtin_isgreater(a, b); }

// law::damping, branch-free (the same value: both forms are computed, one is kept).
template <typename Real> MSS_ALWAYS_INLINE Real xDamping(float D, Real rate, float v0) {
    const Real lin = D * rate;
    const Real m = D * (std::fabs(rate) - v0);
    const Real off = blend(rate == 0, Real(0), blend(qGreater(rate, Real(0)), m, -m));
    return blend(v0 == 0.f, lin, off);
}

// law::power's magnitude, m = pow(|z|, p) rounded to Real, without std::pow where that
// gives the same number: p == 1 (pow(y, 1) is y: linkkernel's NLlink tests), and in float
// p = 0.5, 1.5, 2, 3 in double with the NLlinks' rounding check (nlFastPowers, here with
// K = 1: pmpd's m is pow() rounded once to float). ok[j] = 0 where std::pow must give it.
template <typename Real>
MSS_ALWAYS_INLINE void xFastPowers(const int n, const Real* __restrict e, const float* __restrict pw,
                                   Real* __restrict mag, std::int32_t* __restrict ok) {
    for (int i = 0; i < n; ++i) {
        const float p = pw[i];
        const Real y = std::fabs(e[i]);
        if constexpr (sizeof(Real) != sizeof(float)) {
            mag[i] = y;
            ok[i] = p == 1.f;
        } else {
            const double yd = static_cast<double>(y);
            const double s = std::sqrt(yd), y2 = yd * yd;
            const double P = blend(p == 1.5f, yd * s, blend(p == 2.f, y2, blend(p == 3.f, y2 * yd, s)));
            const bool known = (p == 1.5f) | (p == 2.f) | (p == 3.f) | (p == 0.5f);
            const double m = std::fabs(P) * 0x1p-44;
            const float lo = static_cast<float>(P - m), hi = static_cast<float>(P + m), f = static_cast<float>(P);
            ok[i] = (p == 1.f) | (known & (lo == hi));
            mag[i] = blend(p == 1.f, y, f);
        }
    }
}

// xlink i's life after its force f at length L (a hinge: angle and torque), as
// Network::linkLife: it breaks (true: inactive from now, its force 0) when |L| >
// breakLength or |f| > breakForce; otherwise it creeps its rest length towards L (while
// |f| > plastic, if set), by its share of the step's force evaluations.
template <int Dim, typename Real> bool xLife(const XPassArgs<Dim, Real>& p, int i, Real L, Real f) {
    XLinkT<Real>& l = p.links[i];
    if ((l.breakLength > 0.f && std::fabs(L) > l.breakLength) || (l.breakForce > 0.f && std::fabs(f) > l.breakForce)) {
        l.active = 0;
        l.broken = 1;
        p.broke[i] = 1;
        ++*p.brokeCount;
        return true;
    }
    if (l.creep != 0.f && (!(l.plastic > 0.f) || std::fabs(f) > l.plastic)) {
        const Real c = p.lifeWeight == 1 ? Real(l.creep) : l.creep * p.lifeWeight;
        l.L0 = float(l.L0 + c * (L - l.L0));
    }
    return false;
}

// The write-back of a chunk of m xlinks (links idx[0..m)): each active one keeps the
// length (a hinge: the angle) its damper starts from next time, and its force (0 when
// gated off or broken), as Network::xlinkForces does.
template <int Dim, typename Real>
MSS_ALWAYS_INLINE void xStoreState(const XPassArgs<Dim, Real>& p, const std::int32_t* idx, int m, const std::int32_t* act,
                                   const std::int32_t* in, const Real* L, const Real* F) {
    for (int j = 0; j < m; ++j) {
        if (!act[j])
            continue;
        XLinkT<Real>& l = p.links[idx[j]];
        l.lPrev = L[j];
        l.force = in[j] ? F[j] : Real(0);
    }
}

static_assert(lawParamSlot(LawParam::Scale) == 0 && lawParamSlot(LawParam::KCubic) == 0
                  && lawParamSlot(LawParam::KMax) == 1,
              "xPass reads the laws' parameters by slot");

template <int Law, int Dim, typename Real, bool Velocity> MSS_ALWAYS_INLINE void xPass(const XPassArgs<Dim, Real>& p) {
    constexpr int C = kXChunk;
    constexpr bool kPower = Law == int(LawKind::Power) || Law == int(LawKind::TLink);
    constexpr bool kBow = Law == int(LawKind::Bow);
    alignas(64) std::int32_t A[C], B[C], act[C], life[C], in[C], ok[C];
    alignas(64) float K[C], D[C], L0[C], lMin[C], lMax[C], dOff[C], fMax[C], p0[C], p1[C], pw[C], tp[3][C];
    alignas(64) Real lp[C], d[3][C], L[C], rate[C], F[C], nrm[C], e[C], mag[C];
    const Real* __restrict x0 = p.x[0];
    const Real* __restrict x1 = p.x[Dim > 1 ? 1 : 0];
    const Real* __restrict x2 = p.x[Dim - 1];
    const Real* __restrict v0 = p.v[0];
    const Real* __restrict v1 = p.v[Dim > 1 ? 1 : 0];
    const Real* __restrict v2 = p.v[Dim - 1];
    for (int c0 = 0; c0 < p.n; c0 += C) {
        const int m = p.n - c0 < C ? p.n - c0 : C;
        const std::int32_t* idx = p.idx + c0;
        int anyLife = 0;
        for (int j = 0; j < m; ++j) { // the fields, from the structs
            const XLinkT<Real>& l = p.links[idx[j]];
            A[j] = l.a;
            B[j] = l.b;
            act[j] = l.active;
            lp[j] = l.lPrev;
            K[j] = l.K;
            D[j] = l.D;
            L0[j] = l.L0;
            lMin[j] = l.lMin;
            lMax[j] = l.lMax;
            dOff[j] = l.dOffset;
            fMax[j] = l.fMax;
            p0[j] = l.p[0]; // the law's parameters by slot (LawParam): Pluck's, Bow's scale,
            p1[j] = l.p[1]; // Clipped's kCubic and kMax
            pw[j] = l.pow;
            if (Law == int(LawKind::TLink))
                for (int k = 0; k < Dim; ++k)
                    tp[k][j] = l.param(tLinkDir(k));
            life[j] = l.breakLength > 0.f || l.breakForce > 0.f || l.creep != 0.f;
            anyLife |= life[j] & act[j];
        }
        for (int j = 0; j < m; ++j) { // the geometry (xLinkForces's, in its order)
            const int a = A[j], b = B[j];
            const Real q0 = x0[a] - x0[b];
            Real q1 = 0, q2 = 0, Lj;
            if (Dim == 1) {
                Lj = q0;
            } else {
                q1 = x1[a] - x1[b];
                Real q = q1 * q1 + q0 * q0; // pmpd's order: y, x, then z
                if (Dim == 3) {
                    q2 = x2[a] - x2[b];
                    q = q + q2 * q2;
                }
                Lj = std::sqrt(q);
            }
            d[0][j] = q0;
            d[1][j] = q1;
            d[2][j] = q2;
            L[j] = Lj;
            Real r = Lj - lp[j];
            in[j] = (act[j] != 0) & !qLess(Lj, Real(lMin[j])) & qLess(Lj, Real(lMax[j])) & (Lj != 0);
            if (Velocity || kBow) {
                const Real w0 = v0[a] - v0[b];
                const Real w1 = Dim > 1 ? v1[a] - v1[b] : Real(0);
                const Real w2 = Dim == 3 ? v2[a] - v2[b] : Real(0);
                if (Velocity) {
                    Real s = 0;
                    s += q0 * w0;
                    if (Dim > 1)
                        s += q1 * w1;
                    if (Dim == 3)
                        s += q2 * w2;
                    r = s / Lj; // 1D: d = L, so v_a - v_b
                }
                if (kBow) { // friction along the relative velocity, not along the link
                    d[0][j] = w0;
                    d[1][j] = w1;
                    d[2][j] = w2;
                    Real q = w1 * w1 + w0 * w0;
                    if (Dim == 3)
                        q = q + w2 * w2;
                    nrm[j] = Dim == 1 ? w0 : std::sqrt(q);
                }
            }
            rate[j] = r;
            e[j] = Lj - L0[j];
        }
        // the law
        if constexpr (kPower) {
            xFastPowers<Real>(m, e, pw, mag, ok);
            for (int j = 0; j < m; ++j)
                if (in[j] && !ok[j])
                    mag[j] = static_cast<Real>(
                        std::pow(static_cast<double>(e[j] > 0 ? e[j] : -e[j]), static_cast<double>(pw[j])));
            for (int j = 0; j < m; ++j) {
                const Real km = Real(K[j]) * mag[j];
                F[j] = xDamping<Real>(D[j], rate[j], dOff[j]) + blend(qGreater(e[j], Real(0)), km, -km);
            }
        } else if constexpr (Law == int(LawKind::Pluck)) {
            for (int j = 0; j < m; ++j) {
                const float scale = p0[j];
                const Real ej = L[j], ae = std::fabs(ej);
                const Real f1 = K[j] * ej;
                const Real f2 = K[j] * (blend(qGreater(ej, Real(0)), 0.5f, -0.5f) * scale - ej);
                const Real f = blend(qLessEq(ae, scale * 0.5f), f1, blend(qLessEq(ae, scale), f2, Real(0)));
                F[j] = f + xDamping<Real>(D[j], rate[j], dOff[j]);
            }
        } else if constexpr (Law == int(LawKind::Clipped)) {
            for (int j = 0; j < m; ++j) {
                const Real ej = e[j];
                const Real k = K[j] + p0[j] * ej * ej;
                const Real kc = blend(qGreater(p1[j], 0.f) & qGreater(k, Real(p1[j])), Real(p1[j]), k);
                F[j] = ej * kc + xDamping<Real>(D[j], rate[j], dOff[j]);
            }
        } else if constexpr (kBow) {
            for (int j = 0; j < m; ++j) {
                const float scale = p0[j];
                const Real s = nrm[j], as = std::fabs(s);
                const Real mid = (scale / 3.f) * D[j] - (D[j] / 4.f) * as;
                const Real f = blend(qLess(as, Real(scale / 3.f)), D[j] * s,
                                     blend(qLess(as, Real(scale)), blend(qGreater(s, Real(0)), mid, -mid), Real(0)));
                F[j] = f;
            }
        } else if constexpr (Law == int(LawKind::Saturating)) {
            for (int j = 0; j < m; ++j) {
                if (!in[j]) {
                    F[j] = 0;
                    continue;
                }
                const Real ej = e[j];
                const Real spring = fMax[j] > 0.f ? fMax[j] * std::tanh(K[j] * ej / fMax[j]) : K[j] * ej;
                F[j] = spring + law::damping(D[j], rate[j], dOff[j]);
            }
        } else { // Table
            for (int j = 0; j < m; ++j)
                F[j] = in[j] ? law::tableLaw(p.links[idx[j]], p.tables, L[j], rate[j]) : Real(0);
        }
        // the force bound, then the shares
        const int s0 = p.slot0 + c0;
        for (int j = 0; j < m; ++j) {
            Real f = F[j];
            if (Law != int(LawKind::Saturating)) {
                const float fm = fMax[j];
                const Real c = blend(qGreater(f, Real(fm)), Real(fm), blend(qLess(f, Real(-fm)), Real(-fm), f));
                f = blend(qGreater(fm, 0.f), c, f);
            }
            F[j] = f;
        }
        if constexpr (Dim == 1) {
            Real* __restrict sa = p.shareA[0] + s0;
            Real* __restrict sb = p.shareB[0] + s0;
            for (int j = 0; j < m; ++j) {
                const Real f = F[j];
                sa[j] = blend(in[j] != 0, -f, -Real(0)); // f[a] -= F is f[a] + (-F), exactly
                sb[j] = blend(in[j] != 0, f, -Real(0));
            }
        } else {
            Real* __restrict sa0 = p.shareA[0] + s0;
            Real* __restrict sb0 = p.shareB[0] + s0;
            Real* __restrict sa1 = p.shareA[1] + s0;
            Real* __restrict sb1 = p.shareB[1] + s0;
            Real* __restrict sa2 = p.shareA[Dim - 1] + s0;
            Real* __restrict sb2 = p.shareB[Dim - 1] + s0;
            for (int j = 0; j < m; ++j) {
                const Real nj = kBow ? nrm[j] : L[j];
                const Real nonzero = blend(nj != 0, Real(1), Real(0));
                const Real u = 1 / (nj + (Real(1) - nonzero)); // 1 / norm where it is not 0
                const bool live = (in[j] != 0) & (nj != 0);
                Real F0 = (F[j] * d[0][j]) * u;
                Real F1 = (F[j] * d[1][j]) * u;
                if (Law == int(LawKind::TLink)) { // component-wise, as pmpd (quirk Q-C6)
                    F0 = F0 * tp[0][j];
                    F1 = F1 * tp[1][j];
                }
                sa0[j] = blend(live, -F0, -Real(0));
                sb0[j] = blend(live, F0, -Real(0));
                sa1[j] = blend(live, -F1, -Real(0));
                sb1[j] = blend(live, F1, -Real(0));
                if (Dim == 3) {
                    Real F2 = (F[j] * d[2][j]) * u;
                    if (Law == int(LawKind::TLink))
                        F2 = F2 * tp[2][j];
                    sa2[j] = blend(live, -F2, -Real(0));
                    sb2[j] = blend(live, F2, -Real(0));
                }
            }
        }
        if (anyLife) // breaking and creep (Network::linkLife), one link at a time
            for (int j = 0; j < m; ++j) {
                if (!(life[j] && in[j]))
                    continue;
                if (xLife(p, idx[j], L[j], F[j])) {
                    in[j] = 0; // its force: 0
                    for (int k = 0; k < Dim; ++k)
                        p.shareA[k][s0 + j] = p.shareB[k][s0 + j] = -Real(0);
                }
            }
        xStoreState(p, idx, m, act, in, L, F);
    }
}

// law::wrapAngle without std::fmod where that gives the same number. With x = a + pi'
// (pi' = 3.1415926f) and y = 2 pi', fmod(x, y) is exact: x itself for |x| < y, and for
// y <= |x| < 2y x - y sgn(x), which is exact too (Sterbenz); at x = -y fmod gives -0 where
// x + y is +0, and both then become y (w <= 0). ok = 0 where |x| >= 2y, inf and NaN
// included: std::fmod there.
template <typename R> MSS_ALWAYS_INLINE R xWrap(R a, std::int32_t& ok) {
    const R pi = R(3.1415926f), y = 2 * pi;
    const R x = a + pi, ax = std::fabs(x);
    ok = qLess(ax, 2 * y);
    R w = blend(qLess(ax, y), x, x - std::copysign(y, x));
    w = blend(qLessEq(w, R(0)), w + y, w);
    return w - pi;
}

// ---- the hinge (pmpd2d, 2D): Network::hingeForce, chunk by chunk ----
//
// A hinge joins three masses: the angle at b from arm 1 (a - b) to arm 3 (c - b),
// th = wrap(atan2(x_c - x_b, y_c - y_b) - atan2(x_a - x_b, y_a - y_b)), gated lMin <= th <
// lMax and th != 0; the rate wrap(th - thPrev) (Velocity: the arms' d(theta)/dt from the
// velocities); the torque tau = D rate + K P(wrap(th - L0), Pow) with pmpd's power
// (law::power), bounded by fMax; breaking and creep on th and tau; then for each arm of
// length r != 0, g = (tau / r) / r and the forces g (y_m - y_b), g (x_b - x_m) on its
// outer mass, the opposite on b (arm 3: subtracted on c, added on b), hingeForce's
// expressions. The shares go to two slots per hinge, arm 1 at slot0 + j (A end a, B end
// b), arm 3 at slot0 + n + j (A end c, B end b): pass 2 adds them where hingeForce does.
// The angles call std::atan2 one hinge at a time (no SIMD atan2 gives glibc's results bit
// for bit); the wraps (xWrap, std::fmod where it cannot stand in), the gate, the lengths,
// the velocity rate, the power (the fast powers of xFastPowers) and the shares are
// vectorised.
template <typename Real, bool Velocity> MSS_ALWAYS_INLINE void xHingePass(const XPassArgs<2, Real>& p) {
    constexpr int C = kXChunk;
    alignas(64) std::int32_t A[C], B[C], Cm[C], act[C], life[C], in[C], ok[C];
    alignas(64) float K[C], D[C], pw[C], fMax[C], L0[C], lMin[C], lMax[C];
    alignas(64) Real th[C], rate[C], e[C], mag[C], F[C], r1[C], r3[C], px[3][C], py[3][C], t1[C], t3[C], lp[C];
    const Real* __restrict x0 = p.x[0];
    const Real* __restrict x1 = p.x[1];
    const Real* __restrict v0 = p.v[0];
    const Real* __restrict v1 = p.v[1];
    for (int c0 = 0; c0 < p.n; c0 += C) {
        const int m = p.n - c0 < C ? p.n - c0 : C;
        const std::int32_t* idx = p.idx + c0;
        int anyLife = 0;
        for (int j = 0; j < m; ++j) { // the fields and the positions (Network::hingeForce's), the atan2
            const XLinkT<Real>& l = p.links[idx[j]];
            const int a = l.a, b = l.b, c = l.c;
            A[j] = a;
            B[j] = b;
            Cm[j] = c;
            act[j] = l.active;
            K[j] = l.K;
            D[j] = l.D;
            pw[j] = l.pow;
            fMax[j] = l.fMax;
            life[j] = l.breakLength > 0.f || l.breakForce > 0.f || l.creep != 0.f;
            const Real xa = x0[a], ya = x1[a], xb = x0[b], yb = x1[b], xc = x0[c], yc = x1[c];
            px[0][j] = xa;
            py[0][j] = ya;
            px[1][j] = xb;
            py[1][j] = yb;
            px[2][j] = xc;
            py[2][j] = yc;
            lp[j] = l.lPrev;
            L0[j] = l.L0;
            lMin[j] = l.lMin;
            lMax[j] = l.lMax;
            // the angle's two atan2, one hinge at a time (inactive hinges: 0, unused)
            t1[j] = l.active ? std::atan2(xa - xb, ya - yb) : Real(0);
            t3[j] = l.active ? std::atan2(xc - xb, yc - yb) : Real(0);
        }
        for (int j = 0; j < m; ++j) { // the angle, the gate, the rate and the deformation, wrapped
            std::int32_t o1, o2, o3;
            Real t = xWrap(t3[j] - t1[j], o1);
            const bool g = (act[j] != 0) & qLessEq(Real(lMin[j]), t) & qLess(t, Real(lMax[j])) & (t != 0);
            th[j] = t;
            in[j] = g;
            rate[j] = xWrap(t - lp[j], o2);
            e[j] = xWrap(t - L0[j], o3);
            ok[j] = o1 & o2 & o3;
        }
        for (int j = 0; j < m; ++j) { // std::fmod where xWrap cannot stand in for it
            if (ok[j] || !act[j])
                continue;
            const Real t = law::wrapAngle(t3[j] - t1[j]);
            th[j] = t;
            in[j] = qLessEq(Real(lMin[j]), t) & qLess(t, Real(lMax[j])) & (t != 0);
            rate[j] = law::wrapAngle(t - lp[j]);
            e[j] = law::wrapAngle(t - L0[j]);
        }
        for (int j = 0; j < m; ++j) {
            if (!in[j])
                e[j] = 0; // (outside the gate no power is needed)
            anyLife |= life[j] & in[j];
        }
        for (int j = 0; j < m; ++j) { // the arms' lengths (pmpd's sqrt(dy*dy + dx*dx)) and rates
            const Real q1x = px[0][j] - px[1][j], q1y = py[0][j] - py[1][j];
            const Real q3x = px[2][j] - px[1][j], q3y = py[2][j] - py[1][j];
            const Real l1 = std::sqrt(q1y * q1y + q1x * q1x);
            const Real l3 = std::sqrt(q3y * q3y + q3x * q3x);
            r1[j] = l1;
            r3[j] = l3;
            if (Velocity) { // d/dt atan2(dx, dy) = (dy dvx - dx dvy) / r^2, per arm
                const int a = A[j], b = B[j], c = Cm[j];
                const Real w1x = v0[a] - v0[b], w1y = v1[a] - v1[b];
                const Real w3x = v0[c] - v0[b], w3y = v1[c] - v1[b];
                const Real s1 = (q1y * w1x - q1x * w1y) / (l1 * l1);
                const Real s3 = (q3y * w3x - q3x * w3y) / (l3 * l3);
                rate[j] = blend(l3 != 0, s3, Real(0)) - blend(l1 != 0, s1, Real(0));
            }
        }
        xFastPowers<Real>(m, e, pw, mag, ok);
        for (int j = 0; j < m; ++j)
            if (in[j] && !ok[j])
                mag[j] = static_cast<Real>(
                    std::pow(static_cast<double>(e[j] > 0 ? e[j] : -e[j]), static_cast<double>(pw[j])));
        for (int j = 0; j < m; ++j) { // the torque and its bound
            const Real km = Real(K[j]) * mag[j];
            Real f = D[j] * rate[j] + blend(qGreater(e[j], Real(0)), km, -km);
            const float fm = fMax[j];
            const Real cl = blend(qGreater(f, Real(fm)), Real(fm), blend(qLess(f, Real(-fm)), Real(-fm), f));
            F[j] = blend(qGreater(fm, 0.f), cl, f);
        }
        if (anyLife) // breaking and creep (Network::linkLife), on the angle and the torque
            for (int j = 0; j < m; ++j) {
                if (!(life[j] && in[j]))
                    continue;
                if (xLife(p, idx[j], th[j], F[j]))
                    in[j] = 0; // its torque: 0, no share
            }
        const int s1 = p.slot0 + c0, s3 = p.slot0 + p.n + c0;
        Real* __restrict a0 = p.shareA[0] + s1; // arm 1: a's shares; b's at b0, b1
        Real* __restrict a1 = p.shareA[1] + s1;
        Real* __restrict b0 = p.shareB[0] + s1;
        Real* __restrict b1 = p.shareB[1] + s1;
        Real* __restrict c0s = p.shareA[0] + s3; // arm 3: c's shares; b's at d0, d1
        Real* __restrict c1s = p.shareA[1] + s3;
        Real* __restrict d0 = p.shareB[0] + s3;
        Real* __restrict d1 = p.shareB[1] + s3;
        for (int j = 0; j < m; ++j) {
            const Real tau = F[j], l1 = r1[j], l3 = r3[j];
            const Real xb = px[1][j], yb = py[1][j];
            const bool live1 = (in[j] != 0) & (l1 != 0), live3 = (in[j] != 0) & (l3 != 0);
            const Real g1 = (tau / l1) / l1, g3 = (tau / l3) / l3;
            const Real f1x = g1 * (py[0][j] - yb), f1y = g1 * (xb - px[0][j]);
            const Real f3x = g3 * (py[2][j] - yb), f3y = g3 * (xb - px[2][j]);
            a0[j] = blend(live1, f1x, -Real(0));
            a1[j] = blend(live1, f1y, -Real(0));
            b0[j] = blend(live1, -f1x, -Real(0)); // f[b] -= g (..) is f[b] + (-(g (..))), exactly
            b1[j] = blend(live1, -f1y, -Real(0));
            c0s[j] = blend(live3, -f3x, -Real(0));
            c1s[j] = blend(live3, -f3y, -Real(0));
            d0[j] = blend(live3, f3x, -Real(0));
            d1[j] = blend(live3, f3y, -Real(0));
        }
        xStoreState(p, idx, m, act, in, th, F); // angle and torque
    }
}

template <int Dim, typename Real, bool Velocity> MSS_ALWAYS_INLINE void xPassLaw(LawKind law, const XPassArgs<Dim, Real>& p) {
    switch (law) {
    case LawKind::Table: return xPass<int(LawKind::Table), Dim, Real, Velocity>(p);
    case LawKind::Power: return xPass<int(LawKind::Power), Dim, Real, Velocity>(p);
    case LawKind::TLink: return xPass<int(LawKind::TLink), Dim, Real, Velocity>(p);
    case LawKind::Pluck: return xPass<int(LawKind::Pluck), Dim, Real, Velocity>(p);
    case LawKind::Bow: return xPass<int(LawKind::Bow), Dim, Real, Velocity>(p);
    case LawKind::Clipped: return xPass<int(LawKind::Clipped), Dim, Real, Velocity>(p);
    case LawKind::Saturating: return xPass<int(LawKind::Saturating), Dim, Real, Velocity>(p);
    case LawKind::Hinge:
        if constexpr (Dim == 2)
            xHingePass<Real, Velocity>(p);
        return; // (hinges exist only in 2D)
    default: return;
    }
}

template <int Dim, typename Real, bool Velocity> void xPassSse2(LawKind law, const XPassArgs<Dim, Real>& p) {
    xPassLaw<Dim, Real, Velocity>(law, p);
}

#if MSS_LINK_X86_DISPATCH
template <int Dim, typename Real, bool Velocity>
__attribute__((target("avx2"))) void xPassAvx2(LawKind law, const XPassArgs<Dim, Real>& p) {
    xPassLaw<Dim, Real, Velocity>(law, p);
}
#endif

template <int Dim, typename Real, bool Velocity> void xPass(Kernel k, LawKind law, const XPassArgs<Dim, Real>& p) {
#if MSS_LINK_X86_DISPATCH
    if (k == Kernel::Avx2)
        return xPassAvx2<Dim, Real, Velocity>(law, p);
#endif
    (void)k;
    xPassSse2<Dim, Real, Velocity>(law, p);
}

} // namespace linkkernel
} // namespace mss
