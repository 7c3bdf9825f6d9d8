// MSS engine, the generic network's fourth part: its FORCE LAWS (see mss_network.hpp).
//
// ForceLaws<Dim, Real> evaluates every state-dependent force into the masses' force
// accumulators, in pmpd's order: the links (chain runs, the gathered two-pass kernel of
// mss_linkkernel.hpp, or one at a time), the NLlinks (pmpd~'s power law, two-pass or one
// at a time), the xlinks (each law of mss_laws.hpp, two-pass per law through
// mss_xlinkkernel.hpp, hinges included, or one at a time; then force bound, breaking,
// creep and plasticity), the persistent interactors, and the masses' DEnv
// velocity damping. accumulateForces() is the one force model every scheme shares;
// Damping says how a damper measures its length's rate (pmpd's L - Lprev, or dL/dt from
// the velocities for schemes with several force evaluations per step). Each mass's sum is
// taken in pmpd's order whichever kernel runs, so the samples are the same.
#pragma once

#include "mss_interactors.hpp"
#include "mss_laws.hpp"
#include "mss_linkkernel.hpp"
#include "mss_masskernel.hpp"
#include "mss_network_bindings.hpp"
#include "mss_xlinkkernel.hpp"

#include <cmath>
#include <cstdint>

namespace mss {

// How a link's damper measures the rate of change of its length. 1D: both use the
// velocity difference (as pmpd~). 2D/3D: pmpd2d~/3d~ take the length's change since
// the last step (L - Lprev, exact pmpd semantics); Velocity takes the relative velocity
// along the link (the continuous-time model's dL/dt), which schemes with several force
// evaluations per step need.
enum class Damping : int { Pmpd = 0, Velocity = 1 };

template <int Dim, typename Real = float> class ForceLaws : public NetworkBindings<Dim, Real> {
    using Base = NetworkBindings<Dim, Real>;

protected:
    // the parts below, by name (members of a dependent base need a using-declaration)
    using Base::findChainRuns; using Base::hingeAngle; using Base::length; using Base::mCap;
    using Base::mChainLinks; using Base::mDEnv; using Base::mDOff; using Base::mF; using Base::mInter;
    using Base::mLA; using Base::mLB; using Base::mLD; using Base::mLInc; using Base::mLK; using Base::mLL0;
    using Base::mLPrev; using Base::mMassExtras; using Base::mNA; using Base::mNB; using Base::mND;
    using Base::mNInc; using Base::mNK; using Base::mNL0; using Base::mNLMax; using Base::mNLMin;
    using Base::mNLStore; using Base::mNPow; using Base::mNScratch; using Base::mNumInter; using Base::mNumLinks;
    using Base::mNumMasses; using Base::mNumNL; using Base::mNumRuns; using Base::mNumX; using Base::mPool;
    using Base::mRng; using Base::mRunLen; using Base::mRunStart; using Base::mRunsValid; using Base::mScratch;
    using Base::mTables; using Base::mV; using Base::mX; using Base::mXA; using Base::mXB; using Base::mXBroke;
    using Base::mXArms; using Base::mXInc; using Base::mXL; using Base::mXLawStart; using Base::mXPerm;
    using Base::mXScratch; using Base::mXSlotStart; using Base::xArmCap;
    using Base::queueBroken; using Base::updateIncidence; using Base::updateNLIncidence; using Base::xKernelApplies;

public:
    using XLinkType = XLinkT<Real>;

    // How the linear links' forces are computed: the two-pass kernel (the best
    // instruction set by default) or Scalar, the one-link-at-a-time loop. Same samples.
    void setLinkKernel(linkkernel::Kernel k) { mLinkKernel = linkkernel::supported(k) ? k : linkkernel::Kernel::Sse2; }
    linkkernel::Kernel linkKernel() const { return mLinkKernel; }
    // True if the step takes the xlinks through their two-pass kernel (hinges included;
    // false with Kernel::Scalar): for the tests and the benchmark. Brings the xlinks' law
    // lists and incidence up to date if they are stale (not for the real-time thread).
    bool xLinksTwoPass() { return mLinkKernel != linkkernel::Kernel::Scalar && xKernelApplies(); }
    // How pass 2 of the links' and NLlinks' kernels adds the shares: Auto (the default)
    // reads the incidence lists, or scatters in link order when the masses' numbering is
    // poor for the lists (linkkernel::Incidence::measureOrder, at each merge); Lists and
    // Scatter force one way (the tests and the benchmark). Same samples every way.
    void setPass2(linkkernel::Pass2 p) { mPass2 = p; }
    linkkernel::Pass2 pass2() const { return mPass2; }
    // Whether the links' pass 2 scatters now (the lists' order as last measured).
    bool linkPass2Scatters() const { return scatters(mLInc); }
    // Whether Auto scatters the links' pass 2 (their lists as last measured).
    bool linkAutoScatters() const { return mLInc.scatter; }
    // The stencil runs among the links the lists cover, and the links the lists cover (the
    // others wait in the tail): for the tests and the benchmark.
    int linkStencilRuns() const { return mLInc.runs; }
    int linksInLists() const { return mLInc.links; }
    int nlLinksInLists() const { return mNInc.links; }
    bool nlAutoScatters() const { return mNInc.scatter; }

    // A one-shot interactor (pmpd's iCircle ... messages): its force on mass `mass` (-1:
    // every mass) goes into the force accumulator, consumed at the next step.
    void applyInteractorOnce(const Interactor& it, int mass) {
        if (mass >= 0)
            interactOne(it, mass);
        else
            for (int i = 0; i < mNumMasses; ++i)
                interactOne(it, i);
    }

    // Adds every state-dependent force to the force accumulators, in pmpd's order:
    // links, NLlinks, xlinks, interactors, then (2D/3D, or 1D with DEnv) the masses'
    // DEnv velocity damping. The one force model every stepping scheme shares;
    // Damping::Pmpd is pmpd~'s exact arithmetic.
    template <Damping DM> void accumulateForces() {
        // (linksOnly below must say whether anything but links and DEnv is added here)
        elementForces<DM>();
        if (Dim > 1 || mMassExtras)
            velocityDamping();
    }

    // The forces of the links of every kind and of the interactors.
    template <Damping DM> void elementForces() {
        linkForces<DM>();
        nlLinkForces<DM>();
        xLinkForces<DM>();
        interactorForces();
    }

    // True if accumulateForces adds only the links' forces and DEnv, and kicks add nothing
    // (no mass extras): the implicit scheme then skips its explicit force evaluations when
    // every link is in its factor.
    bool linksOnly() const { return mNumNL == 0 && mNumX == 0 && mNumInter == 0 && !mMassExtras; }
    // True if the masses' DEnv acts (always in 2D/3D; in 1D, an MSS extension, with mass extras).
    bool dEnvActs() const { return Dim > 1 || mMassExtras; }

    // NLlinks' power law K |e|^Pow, rounded as the step rounds it (law::powerProduct), for
    // readout (mss_readout.hpp).
    static Real powerLaw(float K, Real e, float pw) { return law::powerProduct(K, e, pw); }

protected:
    // The arrays every link kernel reads and writes: positions, velocities, and the
    // shares of the tier whose scratch is `share` (off: where b's shares start). One
    // filler for linkkernel::PassArgs, NLPassArgs and XPassArgs.
    template <typename Args> void bindState(Args& p, Real* const* share, int off) const {
        for (int k = 0; k < Dim; ++k) {
            p.x[k] = mX[k];
            p.v[k] = mV[k];
            p.shareA[k] = share[k];
            p.shareB[k] = share[k] + off;
        }
    }

    // Links in creation order, through the two-pass kernel (twoPassLinkForces; the chain
    // runs, link k joining masses j and j+1 and link k+1 joining j+1 and j+2, and the rows
    // of grids are its stencil runs, linkkernel::findStencilRuns), bit-identical to the
    // one-link-at-a-time loop.
    // Kernel::Scalar (today's path before the kernel, kept for the tests and the
    // benchmark) takes that loop, with its own chain runs on contiguous arrays (chainRun).
    template <Damping DM> void linkForces() {
        if (mLinkKernel != linkkernel::Kernel::Scalar)
            return twoPassLinkForces<DM>();
        if (!mRunsValid)
            findChainRuns();
        int i = 0;
        for (int r = 0; r < mNumRuns; ++r) {
            linkRange<DM>(i, mRunStart[r]);
            chainRun<DM>(mRunStart[r], mRunLen[r]);
            i = mRunStart[r] + mRunLen[r];
        }
        linkRange<DM>(i, mNumLinks);
    }

    // The two-pass kernel (mss_linkkernel.hpp): pass 1 puts each link's share for its
    // masses a and b in mScratch[k][i] and mScratch[k][cap + i]; pass 2 adds them.
    template <Damping DM> void twoPassLinkForces() {
        if (mNumLinks == 0)
            return;
        updateIncidence();
        linkkernel::PassArgs<Dim, Real> p;
        p.n = mNumLinks;
        p.a = mLA;
        p.b = mLB;
        bindState(p, mScratch, mCap.links);
        p.K = mLK;
        p.D = mLD;
        p.L0 = mLL0;
        p.lPrev = mLPrev;
        p.runs = mLInc.runs;
        p.run = mLInc.run;
        if (scatters(mLInc)) // the masses in an arbitrary order, or long stencil runs: passes 1 and 2 fused
            return linkkernel::linkPassScatter<Dim, Real, DM == Damping::Velocity>(mLinkKernel, p, mF);
        linkkernel::linkPass<Dim, Real, DM == Damping::Velocity>(mLinkKernel, p);
        accumulateLinkShares();
    }

    // Pass 2 (linkkernel::accumulate): each mass's shares in link order (a link's a share
    // before its b share), the order in which linkRange adds them, so each sum rounds the
    // same way.
    void accumulateLinkShares() { accumulateShares(mLInc, mNumLinks, mLA, mLB, mCap.links, mScratch, true); }

    bool scatters(const linkkernel::Incidence& t) const {
        return mPass2 == linkkernel::Pass2::Scatter || (mPass2 == linkkernel::Pass2::Auto && t.scatter);
    }

    // The lists' sums, then the tail's links (those added since the lists were last
    // merged) one at a time in link order: each mass's shares in link order. Or, with
    // scatter (the links' and NLlinks' share slots i and off + i; the xlinks' slots are by
    // law), every link's shares in link order (linkkernel::scatterShares), the same sums.
    void accumulateShares(const linkkernel::Incidence& t, int n, const std::int32_t* A, const std::int32_t* B,
                          int off, Real* const* share, bool scatterable = false) {
        if (scatterable && scatters(t))
            return linkkernel::scatterShares<Dim, Real>(n, A, B, off, share, t.runs, t.run, mF);
        linkkernel::AccumArgs<Dim, Real> p;
        p.masses = t.masses;
        p.start = t.start;
        p.inc = t.inc;
        p.sliceStart = t.sliceStart;
        p.width = t.width;
        p.rows = t.rows;
        p.contig = t.contig;
        p.stripe = t.stripe;
        for (int k = 0; k < Dim; ++k) {
            p.share[k] = share[k];
            p.f[k] = mF[k];
        }
        linkkernel::accumulate<Dim, Real>(mLinkKernel, p);
        for (int i = t.links; i < n; ++i)
            for (int k = 0; k < Dim; ++k) {
                mF[k][A[i]] += share[k][i];
                mF[k][B[i]] += share[k][off + i];
            }
    }

    // 2D/3D: the rate of change of a link's length, L = |d| with d = x_b - x_a.
    // Pmpd: the change since the last step; Velocity: (d . (v_b - v_a)) / L.
    template <Damping DM> Real lengthRate(int a, int b, const Real* d, Real L, Real uInv, Real Lprev) const {
        if (DM == Damping::Pmpd)
            return L - Lprev;
        Real q = 0;
        for (int k = 0; k < Dim; ++k)
            q += d[k] * (mV[k][b] - mV[k][a]);
        return q * uInv;
    }

    // Links [begin, end), one at a time (§links).
    template <Damping DM> void linkRange(int begin, int end) {
        if (Dim == 1) {
            Real* x = mX[0];
            Real* v = mV[0];
            Real* f = mF[0];
            for (int i = begin; i < end; ++i) {
                int a = mLA[i], b = mLB[i];
                Real L = x[a] - x[b];
                mLPrev[i] = L;
                // pmpd~: F = K(x1 - x2) + D(v1 - v2); L0 (an MSS extension) subtracts exactly 0 by default
                Real F = mLK[i] * (L - mLL0[i]);
                F = F + mLD[i] * (v[a] - v[b]);
                f[a] -= F;
                f[b] += F;
            }
            return;
        }
        for (int i = begin; i < end; ++i) {
            int a = mLA[i], b = mLB[i];
            Real d[3] = { 0, 0, 0 };
            for (int k = 0; k < Dim; ++k)
                d[k] = mX[k][b] - mX[k][a];
            Real L = length(d);
            Real u = L != 0 ? 1 / L : 0;
            Real F = mLK[i] * (L - mLL0[i]);
            F = F + mLD[i] * lengthRate<DM>(a, b, d, L, u, mLPrev[i]);
            mLPrev[i] = L;
            for (int k = 0; k < Dim; ++k) {
                Real Fk = (F * d[k]) * u;
                mF[k][a] += Fk;
                mF[k][b] -= Fk;
            }
        }
    }

    static void chainForces1D(int n, const Real* __restrict x, const Real* __restrict v,
                              const float* __restrict K, const float* __restrict D, const float* __restrict L0,
                              Real* __restrict Lprev, Real* __restrict F) {
        for (int k = 0; k < n; ++k) {
            Real L = x[k] - x[k + 1];
            Lprev[k] = L;
            Real Fk = K[k] * (L - L0[k]);
            F[k] = Fk + D[k] * (v[k] - v[k + 1]);
        }
    }

    // 2D/3D: x2, v2 and F2 are only used in 3D; v only with Damping::Velocity.
    template <Damping DM>
    static void chainForces(int n, const Real* __restrict x0, const Real* __restrict x1, const Real* __restrict x2,
                            const Real* __restrict v0, const Real* __restrict v1, const Real* __restrict v2,
                            const float* __restrict K, const float* __restrict D, const float* __restrict L0,
                            Real* __restrict Lprev, Real* __restrict F0, Real* __restrict F1,
                            Real* __restrict F2) {
        for (int k = 0; k < n; ++k) {
            Real d0 = x0[k + 1] - x0[k];
            Real d1 = x1[k + 1] - x1[k];
            Real q = d1 * d1 + d0 * d0; // pmpd's order: y, x, then z
            Real d2 = 0;
            if (Dim == 3) {
                d2 = x2[k + 1] - x2[k];
                q = q + d2 * d2;
            }
            Real L = std::sqrt(q);
            // 1/L, or 0 at L = 0, without a conditional division (so it vectorises)
            Real safeL = L != 0 ? L : 1;
            Real u = 1 / safeL;
            u = L != 0 ? u : 0;
            Real rate;
            if (DM == Damping::Pmpd) {
                rate = L - Lprev[k];
            } else {
                Real r = d1 * (v1[k + 1] - v1[k]) + d0 * (v0[k + 1] - v0[k]);
                if (Dim == 3)
                    r = r + d2 * (v2[k + 1] - v2[k]);
                rate = r * u;
            }
            Real F = K[k] * (L - L0[k]);
            F = F + D[k] * rate;
            Lprev[k] = L;
            F0[k] = (F * d0) * u;
            F1[k] = (F * d1) * u;
            if (Dim == 3)
                F2[k] = (F * d2) * u;
        }
    }

    // A run of n chain links from link s, masses m0 .. m0 + n: pass 1 computes every
    // link's force from contiguous arrays, pass 2 adds them to the masses in the order
    // the one-at-a-time loop would (mass j: first link j-1's share, then link j's).
    template <Damping DM> void chainRun(int s, int n) {
        const int m0 = mLA[s];
        const float* __restrict K = mLK + s;
        const float* __restrict D = mLD + s;
        const float* __restrict L0 = mLL0 + s;
        Real* __restrict Lprev = mLPrev + s;
        if (Dim == 1) {
            chainForces1D(n, mX[0] + m0, mV[0] + m0, K, D, L0, Lprev, mScratch[0]);
            const Real* __restrict F = mScratch[0];
            Real* __restrict f = mF[0] + m0;
            f[0] -= F[0];
            for (int k = 1; k < n; ++k)
                f[k] = (f[k] + F[k - 1]) - F[k];
            f[n] += F[n - 1];
            return;
        }
        chainForces<DM>(n, mX[0] + m0, mX[1] + m0, Dim == 3 ? mX[Dim - 1] + m0 : nullptr, mV[0] + m0, mV[1] + m0,
                        Dim == 3 ? mV[Dim - 1] + m0 : nullptr, K, D, L0, Lprev, mScratch[0], mScratch[1],
                        Dim == 3 ? mScratch[Dim - 1] : nullptr);
        for (int c = 0; c < Dim; ++c) {
            const Real* __restrict F = mScratch[c];
            Real* __restrict f = mF[c] + m0;
            f[0] += F[0];
            for (int k = 1; k < n; ++k)
                f[k] = (f[k] - F[k - 1]) + F[k];
            f[n] -= F[n - 1];
        }
    }

    // NLlinks in creation order, after the linear links (each mass's sum: its linear
    // links' shares in link order, then its NLlinks' in NLlink order, as pmpd's objects
    // add them). The two-pass kernel (linkkernel::nlPass, then pass 2 on the NLlinks' own
    // incidence) gives the one-at-a-time loop's samples; Kernel::Scalar takes the loop.
    template <Damping DM> void nlLinkForces() {
        if (mLinkKernel != linkkernel::Kernel::Scalar && mNumNL > 0)
            return twoPassNLForces<DM>();
        if (Dim == 1) {
            Real* x = mX[0];
            Real* v = mV[0];
            Real* f = mF[0];
            for (int i = 0; i < mNumNL; ++i) {
                int a = mNA[i], b = mNB[i];
                Real e = (x[a] - x[b]) - mNL0[i];
                mNLStore[i] = e;
                if (mNLMin[i] < e && e < mNLMax[i]) { // strict gate on the deformation
                    Real F = law::powerProduct(mNK[i], e, mNPow[i]);
                    F = F + mND[i] * (v[a] - v[b]);
                    f[a] -= F;
                    f[b] += F;
                }
            }
            return;
        }
        for (int i = 0; i < mNumNL; ++i) {
            int a = mNA[i], b = mNB[i];
            Real d[3] = { 0, 0, 0 };
            for (int k = 0; k < Dim; ++k)
                d[k] = mX[k][b] - mX[k][a];
            Real L = length(d);
            if (mNLMin[i] < L && L < mNLMax[i]) { // strict gate on the length
                Real u = L != 0 ? 1 / L : 0;
                Real F = law::powerProduct(mNK[i], L - mNL0[i], mNPow[i]);
                F = F + mND[i] * lengthRate<DM>(a, b, d, L, u, mNLStore[i]);
                mNLStore[i] = L;
                for (int k = 0; k < Dim; ++k) {
                    Real Fk = (F * d[k]) * u;
                    mF[k][a] += Fk;
                    mF[k][b] -= Fk;
                }
            } else {
                mNLStore[i] = L;
            }
        }
    }

    template <Damping DM> void twoPassNLForces() {
        updateNLIncidence();
        linkkernel::NLPassArgs<Dim, Real> p;
        p.n = mNumNL;
        p.a = mNA;
        p.b = mNB;
        bindState(p, mNScratch, mCap.nlLinks);
        p.K = mNK;
        p.D = mND;
        p.pow = mNPow;
        p.L0 = mNL0;
        p.lMin = mNLMin;
        p.lMax = mNLMax;
        p.store = mNLStore;
        linkkernel::nlPass<Dim, Real, DM == Damping::Velocity>(mLinkKernel, p);
        accumulateShares(mNInc, mNumNL, mNA, mNB, mCap.nlLinks, mNScratch, true);
    }

    // pmpd2d~/3d~ DEnv: f += -(|v| - Doff) * Denv * v/|v|, from the pre-update velocity
    // (1D too, an MSS extension: pmpd~ has no DEnv).
    void velocityDamping() {
        // Most models damp no mass this way: a branch-free pass (it vectorises) finds out,
        // at a tenth of the cost of the loop's test per mass.
        int any = 0;
        for (int i = 0; i < mNumMasses; ++i)
            any |= mDEnv[i] != 0.f;
        if (!any)
            return;
        if (mLinkKernel != linkkernel::Kernel::Scalar) { // the same operations, vectorised (mss_masskernel.hpp)
            masskernel::DampArgs<Dim, Real> p;
            p.n = mNumMasses;
            p.dEnv = mDEnv;
            p.dOff = mDOff;
            for (int k = 0; k < Dim; ++k) {
                p.v[k] = mV[k];
                p.f[k] = mF[k];
            }
            return masskernel::damp<Dim, Real>(mLinkKernel, p);
        }
        for (int i = 0; i < mNumMasses; ++i) { // Kernel::Scalar: one mass at a time
            float dEnv = mDEnv[i];
            if (dEnv == 0.f)
                continue;
            constexpr int Y = Dim > 1 ? 1 : 0;
            Real q = mV[0][i] * mV[0][i];
            if (Dim > 1)
                q = q + mV[Y][i] * mV[Y][i];
            if (Dim == 3)
                q = q + mV[Dim - 1][i] * mV[Dim - 1][i];
            if (q == 0)
                continue;
            Real sp = std::sqrt(q);
            Real Fd = -((sp - mDOff[i]) * dEnv);
            Real inv = 1 / sp;
            for (int k = 0; k < Dim; ++k)
                mF[k][i] += (Fd * mV[k][i]) * inv;
        }
    }

    // The xlinks in creation order: the law gives the scalar force, then the force bound,
    // breaking, creep/plasticity, and the force goes to the two masses. The damper's rate:
    // Pmpd L - Lprev (pmpd's control objects), Velocity dL/dt from the velocities.
    template <Damping DM> void xLinkForces() {
        if (mLinkKernel != linkkernel::Kernel::Scalar && mNumX > 0 && xKernelApplies())
            return twoPassXForces<DM>();
        for (int i = 0; i < mNumX; ++i) {
            XLinkType& l = mXL[i];
            if (!l.active)
                continue;
            if (l.kind == int(LawKind::Hinge)) {
                if (Dim == 2)
                    hingeForce<DM>(i);
                continue;
            }
            Real d[3] = { 0, 0, 0 };
            for (int k = 0; k < Dim; ++k)
                d[k] = mX[k][l.a] - mX[k][l.b];
            const Real L = Dim == 1 ? d[0] : length(d);
            Real rate = L - l.lPrev;
            l.lPrev = L;
            l.force = 0;
            if (!(L >= l.lMin && L < l.lMax && L != 0)) // pmpd's gate: no force at all outside
                continue;
            if (DM == Damping::Velocity) {
                Real q = 0;
                for (int k = 0; k < Dim; ++k)
                    q += d[k] * (mV[k][l.a] - mV[k][l.b]);
                rate = q / L; // 1D: d = L, so v_a - v_b
            }
            Real norm = L;
            Real F = 0;
            switch (LawKind(l.kind)) {
            case LawKind::Table: F = law::tableLaw(l, mTables, L, rate); break;
            case LawKind::Power:
            case LawKind::TLink: F = law::powerLaw(l, L, rate); break;
            case LawKind::Pluck: F = law::pluckLaw(l, L, rate); break;
            case LawKind::Clipped: F = law::clippedLaw(l, L, rate); break;
            case LawKind::Saturating: F = law::saturatingLaw(l, L, rate); break;
            case LawKind::Bow: {
                // friction along the relative velocity, not along the link
                for (int k = 0; k < Dim; ++k)
                    d[k] = mV[k][l.a] - mV[k][l.b];
                norm = Dim == 1 ? d[0] : length(d);
                F = law::bowLaw(l, norm);
                break;
            }
            default: break;
            }
            if (l.fMax > 0.f && l.kind != int(LawKind::Saturating))
                F = F > l.fMax ? Real(l.fMax) : (F < -l.fMax ? Real(-l.fMax) : F);
            if (linkLife(i, L, F))
                continue;
            l.force = F;
            if (Dim == 1) {
                mF[0][l.a] -= F;
                mF[0][l.b] += F;
                continue;
            }
            if (norm == 0)
                continue;
            const Real u = 1 / norm;
            for (int k = 0; k < Dim; ++k) {
                Real Fk = (F * d[k]) * u;
                if (l.kind == int(LawKind::TLink))
                    Fk = Fk * l.param(tLinkDir(k)); // component-wise, as pmpd (quirk Q-C6)
                mF[k][l.a] -= Fk;
                mF[k][l.b] += Fk;
            }
        }
    }

    template <Damping DM> void twoPassXForces() {
        const int off = xArmCap();
        mXInc.buildSlicesStep(linkkernel::kSliceBudget, 2 * off);
        int broke = 0;
        linkkernel::XPassArgs<Dim, Real> p;
        p.links = mXL;
        p.tables = mTables;
        bindState(p, mXScratch, off);
        p.lifeWeight = mLifeWeight;
        p.broke = mXBroke;
        p.brokeCount = &broke;
        for (int law = 0; law < int(LawKind::Count); ++law) {
            p.n = mXLawStart[law + 1] - mXLawStart[law];
            if (p.n == 0)
                continue;
            p.slot0 = mXSlotStart[law];
            p.idx = mXPerm + mXLawStart[law];
            linkkernel::xPass<Dim, Real, DM == Damping::Velocity>(mLinkKernel, LawKind(law), p);
        }
        for (int i = 0; broke > 0 && i < mNumX; ++i) { // pmpd's order: link order
            if (!mXBroke[i])
                continue;
            mXBroke[i] = 0;
            --broke;
            queueBroken(i);
        }
        accumulateShares(mXInc, mXArms, mXA, mXB, off, mXScratch);
    }

    void interactOne(const Interactor& it, int i) {
        MassView<Real> v;
        Real f[3] = { 0, 0, 0 };
        for (int k = 0; k < 3; ++k) {
            v.x[k] = k < Dim ? mX[k < Dim ? k : 0][i] : Real(0);
            v.v[k] = k < Dim ? mV[k < Dim ? k : 0][i] : Real(0);
        }
        inter::force<Dim>(it, mTables, v, f, mRng);
        for (int k = 0; k < Dim; ++k)
            mF[k][i] += f[k];
    }

    // Persistent interactors, in creation order, on their masses.
    void interactorForces() {
        for (int n = 0; n < mNumInter; ++n) {
            const Interactor& it = mInter[n];
            if (it.count < 0)
                applyInteractorOnce(it, -1);
            else
                for (int k = 0; k < it.count; ++k)
                    interactOne(it, mPool[it.first + k]);
        }
    }

    // Breaking (true: the link just broke and gives no force) and creep / plasticity
    // (weighted by mLifeWeight: a step's share in schemes that evaluate forces more often).
    bool linkLife(int i, Real L, Real F) {
        XLinkType& l = mXL[i];
        if ((l.breakLength > 0.f && std::fabs(L) > l.breakLength) || (l.breakForce > 0.f && std::fabs(F) > l.breakForce)) {
            l.active = 0;
            l.broken = 1;
            l.force = 0;
            queueBroken(i);
            return true;
        }
        if (l.creep != 0.f && (!(l.plastic > 0.f) || std::fabs(F) > l.plastic)) {
            const Real c = mLifeWeight == 1 ? Real(l.creep) : l.creep * mLifeWeight;
            l.L0 = float(l.L0 + c * (L - l.L0));
        }
        return false;
    }

    // pmpd2d hinge (§xlinks): torque tau at m2, turned into forces on m1 and m3
    // perpendicular to their arms; m2 takes the opposite of both. The angle's rate:
    // Pmpd its change since the last step, Velocity d(theta)/dt from the velocities.
    // (The two-pass kernel's linkkernel::xHingePass does the same operations; pass 2 adds
    // arm 1's shares, then arm 3's, where this adds them.)
    template <Damping DM> void hingeForce(int i) {
        XLinkType& l = mXL[i];
        constexpr int Y = Dim > 1 ? 1 : 0;
        const Real th = hingeAngle(l);
        const Real prev = l.lPrev;
        l.lPrev = th;
        l.force = 0;
        if (!(th >= l.lMin && th < l.lMax && th != 0))
            return;
        const Real x1 = mX[0][l.a], y1 = mX[Y][l.a], x2 = mX[0][l.b], y2 = mX[Y][l.b];
        const Real x3 = mX[0][l.c], y3 = mX[Y][l.c];
        Real q1[3] = { x1 - x2, y1 - y2, 0 }, q3[3] = { x3 - x2, y3 - y2, 0 };
        const Real r1 = length(q1), r3 = length(q3);
        Real rate = law::wrapAngle(th - prev);
        if (DM == Damping::Velocity) {
            // d/dt atan2(dx, dy) = (dy dvx - dx dvy) / r^2, per arm
            auto armRate = [&](int m, const Real* q, Real r) {
                const Real dvx = mV[0][m] - mV[0][l.b], dvy = mV[Y][m] - mV[Y][l.b];
                return r != 0 ? (q[1] * dvx - q[0] * dvy) / (r * r) : Real(0);
            };
            rate = armRate(l.c, q3, r3) - armRate(l.a, q1, r1);
        }
        Real tau = l.D * rate + law::power(l.K, law::wrapAngle(th - l.L0), l.pow);
        if (l.fMax > 0.f)
            tau = tau > l.fMax ? Real(l.fMax) : (tau < -l.fMax ? Real(-l.fMax) : tau);
        if (linkLife(i, th, tau))
            return;
        l.force = tau;
        if (r1 != 0) {
            const Real g = (tau / r1) / r1;
            mF[0][l.a] += g * (y1 - y2);
            mF[Y][l.a] += g * (x2 - x1);
            mF[0][l.b] -= g * (y1 - y2);
            mF[Y][l.b] -= g * (x2 - x1);
        }
        if (r3 != 0) {
            const Real g = (tau / r3) / r3;
            mF[0][l.c] -= g * (y3 - y2);
            mF[Y][l.c] -= g * (x2 - x3);
            mF[0][l.b] += g * (y3 - y2);
            mF[Y][l.b] += g * (x2 - x3);
        }
    }

    linkkernel::Kernel mLinkKernel = linkkernel::Kernel::Sse2;
    linkkernel::Pass2 mPass2 = linkkernel::Pass2::Auto;
    Real mLifeWeight = 1; // creep's share per force evaluation (1: pmpd's step)
};

} // namespace mss
