// MSS engine, the generic network's fifth part: its SCHEMES (see mss_network.hpp).
//
// NetworkSchemes<Dim, Real> steps the state with the force laws: pmpd's step (audio or
// control order, pmpd's exact arithmetic) and the schemes with sub-steps (Scheme), each a
// sequence of force evaluations (evalForces), kicks (v += h F/M) and drifts (x += h v),
// then pmpd's bounds and the speed limits. The mass update's extensions (gravity,
// overdamp, speed limit, own bounds) are part of every scheme's kicks and mass updates.
// The schemes with sub-steps are policies over the state (namespace scheme): each says
// how many force evaluations its sub-step makes and what the sub-step is; schemeStep
// chooses one per step and runs the sub-steps with it. The implicit scheme's sub-step is
// a SubstepSolver's (mss_implicit.hpp's ImplicitSolver), attached through
// setImplicitStep; it steps the state through the public interface (positions(),
// velocities(), heldForces(), evalForces(), massExtrasForce() ...), and when it cannot
// step, the sub-step is pmpd's.
#pragma once

#include "mss_masskernel.hpp"
#include "mss_network_forces.hpp"

#include <cmath>

namespace mss {

// How the network is stepped (HelpSource/Guides/MSS_Speed_and_Accuracy.schelp).
//   Pmpd        pmpd~'s step (symplectic Euler: v += F/M, x += v), exact as pmpd~ with one sub-step
//   Verlet      velocity Verlet (kick-drift-kick), 2nd order, 2 force evaluations
//   ForestRuth  Forest-Ruth's 4th-order symplectic composition, 3 force evaluations
//   Implicit    trapezoidal (Newmark average acceleration) for the linear part, the rest
//               explicit (mss_implicit.hpp); needs a factor, else runs pmpd's step
// Every scheme solves the same continuous-time model M x'' = F(x, x') + f_in, time in
// steps (one step: one loop of one sample); sub-steps divide a step into n of h = 1/n.
enum class Scheme : int { Pmpd = 0, Verlet = 1, ForestRuth = 2, Implicit = 3, Count };

constexpr int kMaxSubsteps = 64;

// What the network sees of the implicit scheme's solver (mss_implicit.hpp), which it does
// not know: one sub-step of length h, false when the solver cannot step (no factor, or a
// stale one).
template <typename Real> class SubstepSolver {
public:
    virtual bool substep(Real h) = 0;

protected:
    ~SubstepSolver() = default;
};

// The schemes with sub-steps as policies over the network's state: `evaluations`, the
// force evaluations of one sub-step (creep and plasticity take a share of each), and
// substep(net, h), its evaluations, kicks (v += h F/M) and drifts (x += h v) in order
// (schemeStep then applies the bounds and the speed limits).
namespace scheme {
// pmpd's symplectic Euler with step h.
struct Euler {
    static constexpr int evaluations = 1;
    template <class Net, typename Real> static void substep(Net& n, Real h) {
        n.evalForces();
        n.kick(h);
        n.drift(h);
    }
};
// Velocity Verlet (kick-drift-kick).
struct Verlet {
    static constexpr int evaluations = 2;
    template <class Net, typename Real> static void substep(Net& n, Real h) {
        n.evalForces();
        n.kick(h / 2);
        n.drift(h);
        n.evalForces();
        n.kick(h / 2);
    }
};
// Forest-Ruth's 4th-order composition: theta = 1 / (2 - 2^(1/3)).
struct ForestRuth {
    static constexpr int evaluations = 3;
    template <class Net, typename Real> static void substep(Net& n, Real h) {
        const Real theta = Real(1.3512071919596576340476878089715);
        n.drift(theta * h / 2);
        n.evalForces();
        n.kick(theta * h);
        n.drift((1 - theta) * h / 2);
        n.evalForces();
        n.kick((1 - 2 * theta) * h);
        n.drift((1 - theta) * h / 2);
        n.evalForces();
        n.kick(theta * h);
        n.drift(theta * h / 2);
    }
};
// The attached solver's sub-step (two force evaluations: its explicit kicks), pmpd's
// where it cannot step.
struct Implicit {
    static constexpr int evaluations = 2;
    template <class Net, typename Real> static void substep(Net& n, Real h) {
        if (!n.implicitSolver()->substep(h))
            Euler::substep(n, h);
    }
};
} // namespace scheme

template <int Dim, typename Real = float> class NetworkSchemes : public ForceLaws<Dim, Real> {
    using Base = ForceLaws<Dim, Real>;

protected:
    // the parts below, by name (members of a dependent base need a using-declaration)
    using Base::applyInputs; using Base::clampTo; using Base::mDEnv; using Base::mDOff; using Base::mF;
    using Base::mFExt; using Base::mGravity; using Base::mHi; using Base::mInvM; using Base::mLA; using Base::mLB;
    using Base::mLPrev; using Base::mLifeWeight; using Base::mLinkKernel; using Base::mLo; using Base::mMassExtras; using Base::mMassM;
    using Base::mMax; using Base::mMin; using Base::mNA; using Base::mNB; using Base::mNL0; using Base::mNLStore;
    using Base::mNumLinks; using Base::mNumMasses; using Base::mNumNL; using Base::mNumX; using Base::mOrder;
    using Base::mOverdamp; using Base::mV; using Base::mVMax; using Base::mX; using Base::mXL;

public:
    using Base::currentLength; using Base::xLength;

    void setScheme(Scheme scheme, int substeps) {
        mScheme = scheme;
        mSubsteps = substeps < 1 ? 1 : (substeps > kMaxSubsteps ? kMaxSubsteps : substeps);
    }
    Scheme scheme() const { return mScheme; }
    int substeps() const { return mSubsteps; }

    // The implicit scheme's sub-step, attached by an ImplicitSolver (mss_implicit.hpp);
    // null: none (the implicit scheme then runs pmpd's step).
    void setImplicitStep(SubstepSolver<Real>* solver) { mImplicit = solver; }
    SubstepSolver<Real>* implicitSolver() const { return mImplicit; }

    // After a divergence, with the `clamp` choice: non-finite numbers become 0, positions
    // are brought inside the bounds (and |x| <= 1e6), velocities to |v| <= 1e6.
    void sanitize() {
        auto fix = [](Real q, Real lo, Real hi) { return q - q != 0 ? Real(0) : (q < lo ? lo : (q > hi ? hi : q)); };
        for (int k = 0; k < Dim; ++k) {
            Real lo = mMin[k] > kDefaultMin ? mMin[k] : kDefaultMin;
            Real hi = mMax[k] < kDefaultMax ? mMax[k] : kDefaultMax;
            for (int i = 0; i < mNumMasses; ++i) {
                mX[k][i] = fix(mX[k][i], lo > mLo[k][i] ? lo : mLo[k][i], hi < mHi[k][i] ? hi : mHi[k][i]);
                mV[k][i] = fix(mV[k][i], kDefaultMin, kDefaultMax);
                mF[k][i] = 0;
            }
        }
        for (int i = 0; i < mNumLinks; ++i)
            mLPrev[i] = Dim == 1 ? mX[0][mLA[i]] - mX[0][mLB[i]] : currentLength(mLA[i], mLB[i]);
        for (int i = 0; i < mNumNL; ++i)
            mNLStore[i] = Dim == 1 ? (mX[0][mNA[i]] - mX[0][mNB[i]]) - mNL0[i] : currentLength(mNA[i], mNB[i]);
        for (int i = 0; i < mNumX; ++i)
            mXL[i].lPrev = xLength(mXL[i]);
    }

    // One pmpd step. Audio order (§step): inputs, links, NLlinks, xlinks,
    // interactors, then masses. Control order (§control-step): inputs, masses, then the
    // links.
    void step(const Signal* in, int s) {
        applyInputs(in, s);
        mLifeWeight = 1;
        if (mOrder == StepOrder::Control) {
            controlMasses();
            this->template elementForces<Damping::Pmpd>(); // the masses' damping is in controlMasses
            return;
        }
        this->template accumulateForces<Damping::Pmpd>();
        updateMasses();
    }

    // One step of the chosen scheme in mSubsteps sub-steps. Forces from inputs and
    // commands (what the accumulators hold after the inputs) are held over the step.
    void schemeStep(const Signal* in, int s) {
        switch (mScheme) {
        case Scheme::Verlet: return schemeStepWith<scheme::Verlet>(in, s);
        case Scheme::ForestRuth: return schemeStepWith<scheme::ForestRuth>(in, s);
        case Scheme::Implicit:
            if (mImplicit)
                return schemeStepWith<scheme::Implicit>(in, s);
            [[fallthrough]];
        default: return schemeStepWith<scheme::Euler>(in, s);
        }
    }

    template <class Policy> void schemeStepWith(const Signal* in, int s) {
        applyInputs(in, s);
        for (int k = 0; k < Dim; ++k)
            for (int i = 0; i < mNumMasses; ++i)
                mFExt[k][i] = mF[k][i];
        const Real h = Real(1) / Real(mSubsteps);
        // creep and plasticity act per step: each force evaluation takes its share
        mLifeWeight = h / Real(Policy::evaluations);
        for (int j = 0; j < mSubsteps; ++j) {
            Policy::substep(*this, h);
            clampToBounds(h);
            if (mMassExtras)
                limitSpeeds(); // at the end of each sub-step (a kick may be negative: Forest-Ruth)
        }
        for (int k = 0; k < Dim; ++k)
            for (int i = 0; i < mNumMasses; ++i)
                mF[k][i] = 0;
    }

    // mF := the held input forces + every state-dependent force at the current state.
    void evalForces() {
        for (int k = 0; k < Dim; ++k)
            for (int i = 0; i < mNumMasses; ++i)
                mF[k][i] = mFExt[k][i];
        this->template accumulateForces<Damping::Velocity>();
    }

    // v += h F/M; with mass extras, F has gravity and overdamp, per mass.
    void kick(Real h) {
        if (mMassExtras) {
            for (int i = 0; i < mNumMasses; ++i) {
                Real f[3] = { 0, 0, 0 };
                for (int k = 0; k < Dim; ++k)
                    f[k] = mF[k][i];
                massExtrasForce(i, f);
                for (int k = 0; k < Dim; ++k)
                    mV[k][i] += h * (f[k] * mInvM[i]);
            }
            return;
        }
        for (int k = 0; k < Dim; ++k) {
            Real* __restrict v = mV[k];
            const Real* __restrict f = mF[k];
            for (int i = 0; i < mNumMasses; ++i)
                v[i] += h * (f[i] * mInvM[i]);
        }
    }

    void drift(Real h) {
        for (int k = 0; k < Dim; ++k) {
            Real* __restrict x = mX[k];
            const Real* __restrict v = mV[k];
            for (int i = 0; i < mNumMasses; ++i)
                x[i] += h * v[i];
        }
    }

    void limitSpeeds() {
        for (int i = 0; i < mNumMasses; ++i) {
            Real v[3] = { 0, 0, 0 };
            for (int k = 0; k < Dim; ++k)
                v[k] = mV[k][i];
            limitSpeed(i, v);
            for (int k = 0; k < Dim; ++k)
                mV[k][i] = v[k];
        }
    }

    // pmpd's bounds: a mass past a bound stops on it, its velocity what it really moved.
    void clampToBounds(Real h) {
        if (mMassExtras) { // the masses' own bounds too
            for (int k = 0; k < Dim; ++k)
                for (int i = 0; i < mNumMasses; ++i) {
                    Real c = clampTo(mX[k][i], k, i);
                    mV[k][i] -= (mX[k][i] - c) / h;
                    mX[k][i] = c;
                }
            return;
        }
        for (int k = 0; k < Dim; ++k) {
            Real* x = mX[k];
            Real* v = mV[k];
            const Real lo = mMin[k], hi = mMax[k];
            for (int i = 0; i < mNumMasses; ++i) {
                Real c = x[i] < lo ? lo : (x[i] > hi ? hi : x[i]);
                v[i] -= (x[i] - c) / h;
                x[i] = c;
            }
        }
    }

    // Gravity (M g for M > 0), then pmpd's overdamp, on the force about to move mass i
    // (the implicit scheme's explicit kick uses it too).
    void massExtrasForce(int i, Real* f) const {
        if (mMassM[i] > 0.f)
            for (int k = 0; k < Dim; ++k)
                if (mGravity[k] != 0.f)
                    f[k] += mMassM[i] * mGravity[k];
        const float od = mOverdamp[i];
        if (od != 0.f) {
            Real vf = 0;
            for (int k = 0; k < Dim; ++k)
                vf += mV[k][i] * f[k];
            Real g = 1 + od * (-vf > 0 ? -vf : Real(0));
            for (int k = 0; k < Dim; ++k)
                f[k] *= g;
        }
    }

protected:
    // pmpd's mass update (the forces, DEnv included, are already accumulated).
    void updateMasses() {
        if (mMassExtras) {
            updateMassesExtended();
            return;
        }
        masskernel::MassArgs<Dim, Real> p;
        p.n = mNumMasses;
        p.invM = mInvM;
        for (int k = 0; k < Dim; ++k) {
            p.x[k] = mX[k];
            p.v[k] = mV[k];
            p.f[k] = mF[k];
            p.lo[k] = mMin[k];
            p.hi[k] = mMax[k];
        }
        // the loop of mss_masskernel.hpp: inlined here for Kernel::Scalar (the path before
        // the kernels, baseline instruction set), else the link kernel's instruction set
        if (mLinkKernel == linkkernel::Kernel::Scalar)
            masskernel::update<Dim, Real>(p);
        else
            masskernel::update<Dim, Real>(mLinkKernel, p);
    }

    // The mass update with the MSS extensions (gravity, overdamp, speed limit): the same
    // operations as updateMasses for a mass that uses none of them.
    void updateMassesExtended() {
        for (int i = 0; i < mNumMasses; ++i) {
            Real v[3] = { 0, 0, 0 };
            newVelocity(i, v);
            for (int k = 0; k < Dim; ++k) {
                mF[k][i] = 0;
                Real xi = mX[k][i] + v[k];
                Real c = clampTo(xi, k, i);
                mV[k][i] = v[k] - (xi - c);
                mX[k][i] = c;
            }
        }
    }

    // Mass i's velocity after this step's force, with gravity, overdamp and speed limit.
    void newVelocity(int i, Real* v) const {
        Real f[3] = { 0, 0, 0 };
        for (int k = 0; k < Dim; ++k)
            f[k] = mF[k][i];
        massExtrasForce(i, f);
        for (int k = 0; k < Dim; ++k)
            v[k] = mV[k][i] + f[k] * mInvM[i];
        limitSpeed(i, v);
    }

    void limitSpeed(int i, Real* v) const {
        const float vMax = mVMax[i];
        if (!(vMax > 0.f))
            return;
        Real q = 0;
        for (int k = 0; k < Dim; ++k)
            q += v[k] * v[k];
        if (q > vMax * vMax) {
            Real g = vMax / std::sqrt(q);
            for (int k = 0; k < Dim; ++k)
                v[k] *= g;
        }
    }

    // pmpd/pmpd2d/pmpd3d bang, phase 1 (§control-step): only mobile masses move; a fixed
    // mass's force is never reset (it accumulates, as in pmpd). The new force starts with
    // the damping -D2 v (+ D2offset v/|v| in 2D/3D).
    void controlMasses() {
        for (int i = 0; i < mNumMasses; ++i) {
            if (mInvM[i] == 0.f)
                continue;
            Real v[3] = { 0, 0, 0 };
            newVelocity(i, v);
            Real q = 0;
            for (int k = 0; k < Dim; ++k) {
                Real xi = mX[k][i] + v[k];
                Real c = clampTo(xi, k, i);
                v[k] = v[k] - (xi - c);
                mX[k][i] = c;
                mV[k][i] = v[k];
                mF[k][i] = -mDEnv[i] * v[k];
                q += v[k] * v[k];
            }
            if (Dim > 1 && q != 0 && mDOff[i] != 0.f) {
                Real inv = 1 / std::sqrt(q);
                for (int k = 0; k < Dim; ++k)
                    mF[k][i] += mDOff[i] * v[k] * inv;
            }
        }
    }

    Scheme mScheme = Scheme::Pmpd;
    int mSubsteps = 1;
    SubstepSolver<Real>* mImplicit = nullptr;
};

} // namespace mss
