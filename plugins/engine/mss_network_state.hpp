// MSS engine, the generic network's first part: its STATE (see mss_network.hpp for the
// five parts and how they stack).
//
// NetworkState<Dim, Real> holds the masses as structure-of-arrays (positions,
// velocities, force accumulators, held input forces in Real; mass, inverse mass, DEnv,
// DEnvOffset, speed limit, overdamp, own bounds in float; each mass's link count), the
// global bounds, gravity, the step order and the grabbed mass, and the Capacity the
// whole network was made for. carveMasses() lays the mass arrays out in the memory the
// host hands in (the first block of Network's layout); clearMasses() is pmpd's reset
// for them; eraseMass() moves the masses after a deleted one down.
//
// Integrators outside the class (ImplicitSolver, mss_implicit.hpp) step the state through
// positions(), velocities(), forces() and heldForces(): the arrays themselves, per axis.
#pragma once

#include "mss_arena.hpp"
#include "mss_base.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace mss {

constexpr float kDefaultMin = -1e6f; // pmpd's default position bounds
constexpr float kDefaultMax = 1e6f;
constexpr float kNoBound = std::numeric_limits<float>::infinity(); // a mass's own bounds, unset

// How many elements of each kind a network can hold. Chosen when the UGen is made
// (like pmpd~'s maxMass, maxLink, maxIn, maxOut): creation messages can grow the
// network live up to these.
struct Capacity {
    int masses = 0;
    int links = 0;
    int nlLinks = 0;
    int inBindings = 0;
    int outBindings = 0;
    int params = 0;
    int paramBindings = 0;
    int xLinks = 0; // nonlinear-law links (mss_laws.hpp)
    int tables = 0; // force tables they read
    int interactors = 0; // persistent interactors (mss_interactors.hpp)
    int interMasses = 0; // the masses they act on, all lists together
};

// The order of one pmpd step. Audio: pmpd~/pmpd2d~/pmpd3d~ (inputs, links, masses: §step).
// Control: pmpd/pmpd2d/pmpd3d's bang (inputs, masses, then links: §control-step).
enum class StepOrder : int { Audio = 0, Control = 1, Count };

template <int Dim, typename Real = float> class NetworkState {
    static_assert(Dim >= 1 && Dim <= 3, "1D, 2D or 3D");

public:
    static constexpr int kDim = Dim;
    using RealType = Real;

    const Capacity& capacity() const { return mCap; }
    int numMasses() const { return mNumMasses; }

    // ---- creation (returns the new index, or -1 when the capacity is full) ----

    // M <= 0 makes the mass fixed (inverse mass 0), as in pmpd.
    int addMass(float M, const float* x, float dEnv = 0.f, float dEnvOffset = 0.f) {
        if (mNumMasses >= mCap.masses)
            return -1;
        int i = mNumMasses++;
        mMassM[i] = M;
        mInvM[i] = M > 0.f ? 1.f / M : 0.f;
        for (int a = 0; a < Dim; ++a) {
            mX[a][i] = x[a];
            mV[a][i] = 0.f;
            mF[a][i] = 0.f;
        }
        mDEnv[i] = dEnv;
        mDOff[i] = dEnvOffset;
        mVMax[i] = 0.f;
        mOverdamp[i] = 0.f;
        mDegree[i] = 0;
        for (int a = 0; a < Dim; ++a) {
            mLo[a][i] = -kNoBound;
            mHi[a][i] = kNoBound;
        }
        if (Dim == 1 && dEnv != 0.f)
            mMassExtras = true;
        return i;
    }

    bool validMass(int i) const { return i >= 0 && i < mNumMasses; }
    float speedLimit(int i) const { return mVMax[i]; }
    // Links of every kind attached to mass i (pmpd's nbLink).
    int numLinksAt(int i) const { return mDegree[i]; }
    // A mass's own bounds (±infinity: none); it moves within these and the global ones.
    float massMin(int axis, int i) const { return mLo[axis][i]; }
    float massMax(int axis, int i) const { return mHi[axis][i]; }
    void setMassMin(int axis, int i, float v) {
        mLo[axis][i] = v;
        mMassExtras = true;
    }
    void setMassMax(int axis, int i, float v) {
        mHi[axis][i] = v;
        mMassExtras = true;
    }
    float overdamp(int i) const { return mOverdamp[i]; }
    float gravity(int axis) const { return mGravity[axis]; }
    StepOrder stepOrder() const { return mOrder; }
    // grabMass: the mass being held (-1: none).
    int grabbed() const { return mGrabbed; }
    void setGrabbed(int m) { mGrabbed = m; }

    // The length pmpd measures between two masses: 1D signed x_a - x_b, 2D/3D Euclidean,
    // summed in pmpd's order (y, x, then z).
    float currentLength(int a, int b) const {
        if (Dim == 1)
            return float(mX[0][a] - mX[0][b]);
        Real d[3] = { 0, 0, 0 };
        for (int k = 0; k < Dim; ++k)
            d[k] = mX[k][b] - mX[k][a];
        return float(length(d));
    }

    float invMass(int i) const { return mInvM[i]; }
    float dEnv(int i) const { return mDEnv[i]; }
    float dEnvOffset(int i) const { return mDOff[i]; }
    float massM(int i) const { return mMassM[i]; } // <= 0: fixed
    bool isMobile(int i) const { return mInvM[i] != 0.f; }
    // The link step's own length, so readout measures exactly what the step uses.
    static Real lengthOf(const Real* d) { return length(d); }
    Real speedOf(int i) const { return speedNorm(i); }

    // True if no position, velocity or force is NaN or infinite.
    bool isFinite() const {
        // q - q is 0 for a finite q and NaN otherwise; a sum keeps any NaN (and vectorises).
        Real sum = 0;
        for (int a = 0; a < Dim; ++a)
            for (int i = 0; i < mNumMasses; ++i)
                sum += (mX[a][i] - mX[a][i]) + (mV[a][i] - mV[a][i]) + (mF[a][i] - mF[a][i]);
        return sum == 0;
    }

    // ---- the pmpd message set: the masses ----

    void setPosition(int axis, int mass, float value) { mX[axis][mass] = value; }
    // The state in the network's own precision (a copy of another network's state; f:
    // the force accumulator, which holds the links' forces between steps in control order).
    void setStateExact(int axis, int mass, Real x, Real v, Real f) {
        mX[axis][mass] = x;
        mV[axis][mass] = v;
        mF[axis][mass] = f;
    }
    void setVelocity(int axis, int mass, float value) { mV[axis][mass] = value; }
    void addForce(int axis, int mass, float value) { mF[axis][mass] += value; }
    void setForce(int axis, int mass, float value) { mF[axis][mass] = value; }
    void addPosition(int axis, int mass, float value) { mX[axis][mass] += value; }
    void clearForces() {
        for (int a = 0; a < Dim; ++a)
            for (int i = 0; i < mNumMasses; ++i)
                mF[a][i] = 0;
    }
    void addForceAll(float value) { // pmpd~'s float method
        for (int i = 0; i < mNumMasses; ++i)
            mF[0][i] += value;
    }
    void setMass(int i, float M) {
        mMassM[i] = M;
        mInvM[i] = M > 0.f ? 1.f / M : 0.f;
    }
    void setDEnv(int i, float d) {
        mDEnv[i] = d;
        if (Dim == 1 && d != 0.f)
            mMassExtras = true;
    }
    // |v| <= vMax after each update (0: no limit).
    void setSpeedLimit(int i, float vMax) {
        mVMax[i] = vMax;
        if (vMax != 0.f)
            mMassExtras = true;
    }
    // pmpd's overdamp: forces opposing the motion are amplified by 1 + od * max(0, -v.f).
    void setOverdamp(int i, float od) {
        mOverdamp[i] = od;
        if (od != 0.f)
            mMassExtras = true;
    }
    // A constant field of acceleration: every mass of M > 0 gets the force M g.
    void setGravity(int axis, float g) {
        mGravity[axis] = g;
        if (g != 0.f)
            mMassExtras = true;
    }
    void setStepOrder(StepOrder o) { mOrder = o; }
    void setDEnvOffset(int i, float d) { mDOff[i] = d; }
    void setMin(int axis, float v) { mMin[axis] = v; }
    void setMax(int axis, float v) { mMax[axis] = v; }

    // ---- the state as arrays, for integrators (mss_implicit.hpp) ----
    // Positions, velocities and force accumulators of one axis, masses 0 .. numMasses();
    // heldForces: the input and command forces a scheme holds over a step (schemeStep).
    Real* positions(int axis) { return mX[axis]; }
    Real* velocities(int axis) { return mV[axis]; }
    const Real* forces(int axis) const { return mF[axis]; }
    const Real* heldForces(int axis) const { return mFExt[axis]; }
    // True if some mass uses gravity, overdamp, a speed limit, its own bounds or (1D) DEnv.
    bool massExtras() const { return mMassExtras; }

protected:
    // pmpd's length: 2D sqrt(dy*dy + dx*dx), 3D sqrt((dy*dy + dx*dx) + dz*dz), in float.
    static Real length(const Real* d) {
        Real q = d[1] * d[1] + d[0] * d[0];
        if (Dim == 3)
            q = q + d[2] * d[2];
        return std::sqrt(q);
    }

    Real speedNorm(int i) const {
        if (Dim == 1)
            return std::fabs(mV[0][i]);
        Real q = mV[0][i] * mV[0][i] + mV[1][i] * mV[1][i];
        if (Dim == 3)
            q = q + mV[2][i] * mV[2][i];
        return std::sqrt(q);
    }

    // q inside the global bounds of its axis and mass i's own: pmpd's clamp of each, in turn.
    Real clampTo(Real q, int k, int i) const {
        Real c = q < mMin[k] ? Real(mMin[k]) : (q > mMax[k] ? Real(mMax[k]) : q);
        return c < mLo[k][i] ? Real(mLo[k][i]) : (c > mHi[k][i] ? Real(mHi[k][i]) : c);
    }

    // The masses' arrays (the first block of Network's memory layout).
    template <typename A> void carveMasses(A& arena, const Capacity& cap) {
        const std::size_t nm = static_cast<std::size_t>(cap.masses);
        for (int a = 0; a < Dim; ++a) {
            mX[a] = arena.template take<Real>(nm);
            mV[a] = arena.template take<Real>(nm);
            mF[a] = arena.template take<Real>(nm);
            mFExt[a] = arena.template take<Real>(nm);
        }
        mInvM = arena.template take<float>(nm);
        mMassM = arena.template take<float>(nm);
        mDEnv = arena.template take<float>(nm);
        mDOff = arena.template take<float>(nm);
        mVMax = arena.template take<float>(nm);
        mOverdamp = arena.template take<float>(nm);
        mDegree = arena.template take<std::int32_t>(nm);
        for (int a = 0; a < Dim; ++a) {
            mLo[a] = arena.template take<float>(nm);
            mHi[a] = arena.template take<float>(nm);
        }
    }

    // pmpd's reset, for the masses: none left, bounds back to ±1e6, no gravity.
    void clearMasses() {
        mNumMasses = 0;
        mMassExtras = false;
        mOrder = StepOrder::Audio;
        mGrabbed = -1;
        for (int a = 0; a < Dim; ++a) {
            mMin[a] = kDefaultMin;
            mMax[a] = kDefaultMax;
            mGravity[a] = 0.f;
        }
    }

    // Mass m's slot goes: the masses after it move down by one (pmpd's delMass).
    void eraseMass(int m) {
        for (int i = m + 1; i < mNumMasses; ++i) {
            for (int a = 0; a < Dim; ++a) {
                mX[a][i - 1] = mX[a][i];
                mV[a][i - 1] = mV[a][i];
                mF[a][i - 1] = mF[a][i];
                mFExt[a][i - 1] = mFExt[a][i];
                mLo[a][i - 1] = mLo[a][i];
                mHi[a][i - 1] = mHi[a][i];
            }
            mInvM[i - 1] = mInvM[i];
            mMassM[i - 1] = mMassM[i];
            mDEnv[i - 1] = mDEnv[i];
            mDOff[i - 1] = mDOff[i];
            mVMax[i - 1] = mVMax[i];
            mOverdamp[i - 1] = mOverdamp[i];
            mDegree[i - 1] = mDegree[i];
        }
        --mNumMasses;
    }

    Capacity mCap;
    int mNumMasses = 0;
    Real* mX[Dim] = {};
    Real* mV[Dim] = {};
    Real* mF[Dim] = {};
    Real* mFExt[Dim] = {}; // input forces held over a step (schemes other than pmpd's exact step)
    float* mInvM = nullptr;
    float* mMassM = nullptr;
    float* mDEnv = nullptr;
    float* mDOff = nullptr;
    float* mVMax = nullptr;
    float* mOverdamp = nullptr;
    std::int32_t* mDegree = nullptr; // links of every kind per mass
    float* mLo[Dim] = {}; // per-mass bounds (the global ones apply as well)
    float* mHi[Dim] = {};
    float mGravity[Dim] = {};
    bool mMassExtras = false; // some mass uses gravity, overdamp, a speed limit, own bounds or 1D DEnv
    StepOrder mOrder = StepOrder::Audio;
    int mGrabbed = -1;
    float mMin[Dim] = {};
    float mMax[Dim] = {};
};

} // namespace mss
