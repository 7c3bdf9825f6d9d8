// MSS engine: the generic mass-spring network of pmpd~, pmpd2d~ and pmpd3d~.
//
// One Network<Dim> holds masses, links, nonlinear links (NLlinks), input and output
// bindings and parameter bindings, as structure-of-arrays in memory handed in by the
// host. `process` steps it exactly as pmpd~ does (pmpd-spec §1.4 and §4): float32
// state, the same order of operations, the same rounding, so a scene built like a
// pmpd~ patch gives the same samples.
//
// Real is the type of the state (positions, velocities, forces, link memories):
// float (pmpd's, the default) or double. Element parameters stay float. Every stepping
// scheme computes forces through one function, accumulateForces().
//
// Plain C++17, no SuperCollider include: the UGens, the tests and the benchmarks
// all drive this same code.
#pragma once

#include "mss_arena.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace mss {

constexpr float kDefaultMin = -1e6f; // pmpd's default position bounds
constexpr float kDefaultMax = 1e6f;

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
};

enum class InKind : int { Pos = 0, Force = 1, Count };
enum class OutKind : int { Pos = 0, Speed = 1, SpeedNorm = 2, Count };

struct InBinding {
    InKind kind;
    int axis;
    int inlet;
    int mass;
    float gain;
};

struct OutBinding {
    OutKind kind;
    int axis; // ignored for SpeedNorm
    int outlet;
    int mass;
    float gain;
};

// Element fields a named parameter can drive: field := factor * parameter.
enum class Field : int {
    MassM = 0,
    MassDEnv,
    MassDEnvOffset,
    LinkK,
    LinkD,
    LinkL,
    NLK,
    NLD,
    NLPow,
    NLL,
    NLLMin,
    NLLMax,
    Count
};

struct ParamBinding {
    int param;
    Field field;
    int index;
    float factor;
};

// How a link's damper measures the rate of change of its length. 1D: both use the
// velocity difference (as pmpd~). 2D/3D: pmpd2d~/3d~ take the length's change since
// the last step (L - Lprev, exact pmpd semantics); Velocity takes the relative velocity
// along the link (the continuous-time model's dL/dt), which schemes with several force
// evaluations per step need.
enum class Damping : int { Pmpd = 0, Velocity = 1 };

// How the network is stepped (HelpSource/Guides/MSS_Speed_and_Accuracy.schelp).
//   Pmpd        pmpd~'s step (symplectic Euler: v += F/M, x += v), exact as pmpd~ with one sub-step
//   Verlet      velocity Verlet (kick-drift-kick), 2nd order, 2 force evaluations
//   ForestRuth  Forest-Ruth's 4th-order symplectic composition, 3 force evaluations
// Every scheme solves the same continuous-time model M x'' = F(x, x') + f_in, time in
// steps (one step: one loop of one sample); sub-steps divide a step into n of h = 1/n.
enum class Scheme : int { Pmpd = 0, Verlet = 1, ForestRuth = 2, Count };

constexpr int kMaxSubsteps = 64;

// A signal the host hands in: sample s is data[s * stride] (stride 0 holds a value).
struct Signal {
    const float* data;
    int stride;
};

inline bool isMassField(Field f) { return f <= Field::MassDEnvOffset; }
inline bool isLinkField(Field f) { return f >= Field::LinkK && f <= Field::LinkL; }
inline bool isNLField(Field f) { return f >= Field::NLK && f <= Field::NLLMax; }

template <int Dim, typename Real = float> class Network {
    static_assert(Dim >= 1 && Dim <= 3, "1D, 2D or 3D");

public:
    static constexpr int kDim = Dim;
    using RealType = Real;

    // Bytes of memory `init` needs for this capacity.
    static std::size_t bytesNeeded(const Capacity& cap) {
        Network probe;
        Arena counter;
        probe.carve(counter, cap);
        return counter.used();
    }

    // Lays the network out in `memory`; false if it does not fit. Starts empty.
    bool init(void* memory, std::size_t bytes, const Capacity& cap) {
        if (cap.masses < 0 || cap.links < 0 || cap.nlLinks < 0 || cap.inBindings < 0 || cap.outBindings < 0
            || cap.params < 0 || cap.paramBindings < 0)
            return false;
        Arena arena = alignedArena(memory, bytes);
        carve(arena, cap);
        if (arena.overflowed())
            return false;
        mCap = cap;
        clear();
        return true;
    }

    // pmpd's `reset`: removes every element and binding, bounds back to ±1e6.
    void clear() {
        mNumMasses = mNumLinks = mNumNL = mNumIn = mNumOut = mNumParamBindings = 0;
        mNumRuns = 0;
        mRunsValid = true;
        for (int a = 0; a < Dim; ++a) {
            mMin[a] = kDefaultMin;
            mMax[a] = kDefaultMax;
        }
        for (int p = 0; p < mCap.params; ++p)
            mParam[p] = 0.f;
    }

    const Capacity& capacity() const { return mCap; }
    int numMasses() const { return mNumMasses; }
    int numLinks() const { return mNumLinks; }
    int numNLLinks() const { return mNumNL; }
    int numInBindings() const { return mNumIn; }
    int numOutBindings() const { return mNumOut; }
    int numParamBindings() const { return mNumParamBindings; }

    // ---- creation (each returns the new index, or -1 when the capacity is full) ----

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
        return i;
    }

    // lPrev: the length (1D: signed difference) the damper starts from; pmpd takes the
    // current one, which `currentLength` gives.
    int addLink(int a, int b, float K, float D, float L0, float lPrev) {
        if (mNumLinks >= mCap.links || !validMass(a) || !validMass(b))
            return -1;
        int i = mNumLinks++;
        mRunsValid = false;
        mLA[i] = a;
        mLB[i] = b;
        mLK[i] = K;
        mLD[i] = D;
        mLL0[i] = L0;
        mLPrev[i] = lPrev;
        return i;
    }

    // lStore: 1D the last deformation (x1 - x2 - L0), 2D/3D the last length.
    int addNLLink(int a, int b, float K, float D, float pow, float L0, float lMin, float lMax,
                  float lStore) {
        if (mNumNL >= mCap.nlLinks || !validMass(a) || !validMass(b))
            return -1;
        int i = mNumNL++;
        mNA[i] = a;
        mNB[i] = b;
        mNK[i] = K;
        mND[i] = D;
        mNPow[i] = pow;
        mNL0[i] = L0;
        mNLMin[i] = lMin;
        mNLMax[i] = lMax;
        mNLStore[i] = lStore;
        return i;
    }

    // Bindings are kept in pmpd's evaluation order (kind, then axis, then creation
    // order), so summed inputs and outputs round exactly as in pmpd.
    bool addInBinding(const InBinding& b) {
        if (mNumIn >= mCap.inBindings || !validMass(b.mass) || b.axis < 0 || b.axis >= Dim)
            return false;
        insertSorted(mIn, mNumIn, b, [](const InBinding& e) { return int(e.kind) * 4 + e.axis; });
        return true;
    }

    bool addOutBinding(const OutBinding& b) {
        if (mNumOut >= mCap.outBindings || !validMass(b.mass) || b.outlet < 0)
            return false;
        OutBinding e = b;
        if (e.kind == OutKind::SpeedNorm)
            e.axis = 0;
        else if (e.axis < 0 || e.axis >= Dim)
            return false;
        insertSorted(mOut, mNumOut, e, [](const OutBinding& o) { return int(o.kind) * 4 + o.axis; });
        return true;
    }

    bool addParamBinding(const ParamBinding& b) {
        if (mNumParamBindings >= mCap.paramBindings || b.param < 0 || b.param >= mCap.params)
            return false;
        bool ok = isMassField(b.field) ? validMass(b.index)
            : isLinkField(b.field)     ? validLink(b.index)
            : isNLField(b.field)       ? validNL(b.index)
                                       : false;
        if (!ok)
            return false;
        mParamBinding[mNumParamBindings++] = b;
        return true;
    }

    // ---- queries ----

    bool validMass(int i) const { return i >= 0 && i < mNumMasses; }
    bool validLink(int i) const { return i >= 0 && i < mNumLinks; }
    bool validNL(int i) const { return i >= 0 && i < mNumNL; }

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

    Real position(int axis, int mass) const { return mX[axis][mass]; }
    Real velocity(int axis, int mass) const { return mV[axis][mass]; }
    Real force(int axis, int mass) const { return mF[axis][mass]; }
    float linkRest(int i) const { return mLL0[i]; }
    float nlRest(int i) const { return mNL0[i]; }
    int linkA(int i) const { return mLA[i]; }
    int linkB(int i) const { return mLB[i]; }
    float linkK(int i) const { return mLK[i]; }
    float linkD(int i) const { return mLD[i]; }
    int nlA(int i) const { return mNA[i]; }
    int nlB(int i) const { return mNB[i]; }
    float nlK(int i) const { return mNK[i]; }
    float nlD(int i) const { return mND[i]; }
    float nlPow(int i) const { return mNPow[i]; }
    float invMass(int i) const { return mInvM[i]; }
    float dEnv(int i) const { return mDEnv[i]; }
    const InBinding& inBinding(int k) const { return mIn[k]; }
    const OutBinding& outBinding(int k) const { return mOut[k]; }
    float massM(int i) const { return mMassM[i]; } // <= 0: fixed

    // More read-only views of the elements, for readout (mss_readout.hpp).
    bool isMobile(int i) const { return mInvM[i] != 0.f; }
    Real linkPrev(int i) const { return mLPrev[i]; }
    float nlLMin(int i) const { return mNLMin[i]; }
    float nlLMax(int i) const { return mNLMax[i]; }
    Real nlStore(int i) const { return mNLStore[i]; }
    // The link step's own arithmetic, so readout measures exactly what the step uses.
    static Real lengthOf(const Real* d) { return length(d); }
    static Real powerLaw(float K, Real e, float pw) { return powerForce(K, e, pw); }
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

    // ---- the pmpd message set ----

    void setPosition(int axis, int mass, float value) { mX[axis][mass] = value; }
    void setVelocity(int axis, int mass, float value) { mV[axis][mass] = value; }
    void addForce(int axis, int mass, float value) { mF[axis][mass] += value; }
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
    void setDEnv(int i, float d) { mDEnv[i] = d; }
    void setDEnvOffset(int i, float d) { mDOff[i] = d; }
    void setLinkK(int i, float v) { mLK[i] = v; }
    void setLinkD(int i, float v) { mLD[i] = v; }
    void setLinkL(int i, float v) { mLL0[i] = v; }
    void setLinkLCurrent(int i, float p) { mLL0[i] += p * (mLPrev[i] - mLL0[i]); }
    void setNLK(int i, float v) { mNK[i] = v; }
    void setNLD(int i, float v) { mND[i] = v; }
    void setNLPow(int i, float v) { mNPow[i] = v; }
    void setNLL(int i, float v) { mNL0[i] = v; }
    void setNLLMin(int i, float v) { mNLMin[i] = v; }
    void setNLLMax(int i, float v) { mNLMax[i] = v; }
    // 1D keeps pmpd~'s quirk Q-A3: Lstore holds the deformation, not the length.
    void setNLLCurrent(int i, float p) { mNL0[i] += p * (mNLStore[i] - mNL0[i]); }
    void setMin(int axis, float v) { mMin[axis] = v; }
    void setMax(int axis, float v) { mMax[axis] = v; }

    // Sets a parameter's value without applying it (see applyParams).
    void setParamValue(int p, float value) { mParam[p] = value; }
    float paramValue(int p) const { return mParam[p]; }

    // field := factor * parameter, for every binding, in order (the last one wins).
    void applyParams() {
        for (int k = 0; k < mNumParamBindings; ++k) {
            const ParamBinding& b = mParamBinding[k];
            float v = b.factor * mParam[b.param];
            int i = b.index;
            switch (b.field) {
            case Field::MassM: setMass(i, v); break;
            case Field::MassDEnv: mDEnv[i] = v; break;
            case Field::MassDEnvOffset: mDOff[i] = v; break;
            case Field::LinkK: mLK[i] = v; break;
            case Field::LinkD: mLD[i] = v; break;
            case Field::LinkL: mLL0[i] = v; break;
            case Field::NLK: mNK[i] = v; break;
            case Field::NLD: mND[i] = v; break;
            case Field::NLPow: mNPow[i] = v; break;
            case Field::NLL: mNL0[i] = v; break;
            case Field::NLLMin: mNLMin[i] = v; break;
            case Field::NLLMax: mNLMax[i] = v; break;
            default: break;
            }
        }
    }

    // ---- stepping scheme ----

    void setScheme(Scheme scheme, int substeps) {
        mScheme = scheme;
        mSubsteps = substeps < 1 ? 1 : (substeps > kMaxSubsteps ? kMaxSubsteps : substeps);
    }
    Scheme scheme() const { return mScheme; }
    int substeps() const { return mSubsteps; }

    // After a divergence, with the `clamp` choice: non-finite numbers become 0, positions
    // are brought inside the bounds (and |x| <= 1e6), velocities to |v| <= 1e6.
    void sanitize() {
        auto fix = [](Real q, Real lo, Real hi) { return q - q != 0 ? Real(0) : (q < lo ? lo : (q > hi ? hi : q)); };
        for (int k = 0; k < Dim; ++k) {
            Real lo = mMin[k] > kDefaultMin ? mMin[k] : kDefaultMin;
            Real hi = mMax[k] < kDefaultMax ? mMax[k] : kDefaultMax;
            for (int i = 0; i < mNumMasses; ++i) {
                mX[k][i] = fix(mX[k][i], lo, hi);
                mV[k][i] = fix(mV[k][i], kDefaultMin, kDefaultMax);
                mF[k][i] = 0;
            }
        }
        for (int i = 0; i < mNumLinks; ++i)
            mLPrev[i] = Dim == 1 ? mX[0][mLA[i]] - mX[0][mLB[i]] : currentLength(mLA[i], mLB[i]);
        for (int i = 0; i < mNumNL; ++i)
            mNLStore[i] = Dim == 1 ? (mX[0][mNA[i]] - mX[0][mNB[i]]) - mNL0[i] : currentLength(mNA[i], mNB[i]);
    }

    // ---- running ----

    // Computes nSamples output samples. in[k]: signal of inlet k (numInlets of them);
    // params[p]: signal of parameter p (numParams of them, may be null if none);
    // out[o]: output buffers (numOutlets). Every output binding's outlet must be
    // < numOutlets and every input binding's inlet < numInlets (the loader checks).
    // Inputs are all read before outputs are written, so buffers may alias.
    void process(const Signal* in, const Signal* params, int numParams, float* const* out,
                 int numOutlets, int nSamples, int loops) {
        for (int s = 0; s < nSamples; ++s) {
            if (numParams > 0)
                updateParams(params, numParams < mCap.params ? numParams : mCap.params, s);
            for (int l = 0; l < loops; ++l) {
                if (mScheme == Scheme::Pmpd && mSubsteps == 1)
                    step(in, s);
                else
                    schemeStep(in, s);
            }
            writeOutputs(out, numOutlets, s);
        }
    }

    // One sub-step (pmpd-spec §1.4): inputs, links, NLlinks, then masses.
    void step(const Signal* in, int s) {
        applyInputs(in, s);
        accumulateForces<Damping::Pmpd>();
        updateMasses();
    }

    // One step of the chosen scheme in mSubsteps sub-steps. Forces from inputs and
    // commands (what the accumulators hold after the inputs) are held over the step.
    void schemeStep(const Signal* in, int s) {
        applyInputs(in, s);
        for (int k = 0; k < Dim; ++k)
            for (int i = 0; i < mNumMasses; ++i)
                mFExt[k][i] = mF[k][i];
        const Real h = Real(1) / Real(mSubsteps);
        // Forest-Ruth: theta = 1 / (2 - 2^(1/3))
        const Real theta = Real(1.3512071919596576340476878089715);
        for (int j = 0; j < mSubsteps; ++j) {
            switch (mScheme) {
            case Scheme::Verlet:
                evalForces();
                kick(h / 2);
                drift(h);
                evalForces();
                kick(h / 2);
                break;
            case Scheme::ForestRuth:
                drift(theta * h / 2);
                evalForces();
                kick(theta * h);
                drift((1 - theta) * h / 2);
                evalForces();
                kick((1 - 2 * theta) * h);
                drift((1 - theta) * h / 2);
                evalForces();
                kick(theta * h);
                drift(theta * h / 2);
                break;
            default: // pmpd's symplectic Euler with step h
                evalForces();
                kick(h);
                drift(h);
                break;
            }
            clampToBounds(h);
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
        accumulateForces<Damping::Velocity>();
    }

    void kick(Real h) {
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

    // pmpd's bounds: a mass past a bound stops on it, its velocity what it really moved.
    void clampToBounds(Real h) {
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

    // Adds every state-dependent force to the force accumulators, in pmpd's order:
    // links, NLlinks, then (2D/3D) the masses' DEnv velocity damping. The one force
    // model every stepping scheme shares; Damping::Pmpd is pmpd~'s exact arithmetic.
    template <Damping DM> void accumulateForces() {
        linkForces<DM>();
        nlLinkForces<DM>();
        if (Dim > 1)
            velocityDamping();
    }

    // The output bindings' sums for the current state, into out[o][s].
    void writeOutputs(float* const* out, int numOutlets, int s) const {
        for (int o = 0; o < numOutlets; ++o)
            out[o][s] = 0.f;
        for (int k = 0; k < mNumOut; ++k) {
            const OutBinding& b = mOut[k];
            Real q;
            switch (b.kind) {
            case OutKind::Pos: q = mX[b.axis][b.mass]; break;
            case OutKind::Speed: q = mV[b.axis][b.mass]; break;
            default: q = speedNorm(b.mass); break;
            }
            out[b.outlet][s] += float(q * b.gain);
        }
    }

private:
    template <typename T, typename Key> static void insertSorted(T* list, int& count, const T& e, Key key) {
        int pos = count;
        while (pos > 0 && key(list[pos - 1]) > key(e)) {
            list[pos] = list[pos - 1];
            --pos;
        }
        list[pos] = e;
        ++count;
    }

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

    // s * K * |e|^pow, with the product K * pow() formed in double and rounded once,
    // as C's promotion rules make pmpd compute it (pmpd-spec §4 item 1).
    static Real powerForce(float K, Real e, float pw) {
        Real f = static_cast<Real>(static_cast<double>(K) *
                                   std::pow(static_cast<double>(std::fabs(e)), static_cast<double>(pw)));
        return e < 0 ? -f : f;
    }

    void updateParams(const Signal* params, int numParams, int s) {
        bool changed = false;
        for (int p = 0; p < numParams; ++p) {
            float v = params[p].data[s * params[p].stride];
            if (v != mParam[p]) {
                mParam[p] = v;
                changed = true;
            }
        }
        if (changed)
            applyParams();
    }

    void applyInputs(const Signal* in, int s) {
        for (int k = 0; k < mNumIn; ++k) {
            const InBinding& b = mIn[k];
            Real u = b.gain * in[b.inlet].data[s * in[b.inlet].stride];
            if (b.kind == InKind::Pos)
                mX[b.axis][b.mass] = u;
            else
                mF[b.axis][b.mass] += u;
        }
    }

    // Links in creation order. Runs of "chain" links (link k joins masses j and j+1,
    // link k+1 joins j+1 and j+2, ...), the bulk of strings and meshes, take a
    // vectorised two-pass kernel; it keeps each mass's accumulation order, so the
    // result is bit-identical to the one-link-at-a-time loop.
    template <Damping DM> void linkForces() {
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

    static constexpr int kMinChainRun = 4; // shorter runs are not worth a second pass

    void findChainRuns() {
        mNumRuns = 0;
        int i = 0;
        while (i < mNumLinks) {
            int n = 0;
            while (i + n < mNumLinks && mLB[i + n] == mLA[i + n] + 1 && (n == 0 || mLA[i + n] == mLB[i + n - 1]))
                ++n;
            if (n >= kMinChainRun) {
                mRunStart[mNumRuns] = i;
                mRunLen[mNumRuns] = n;
                ++mNumRuns;
                i += n;
            } else {
                i += n > 0 ? n : 1;
            }
        }
        mRunsValid = true;
    }

    // Links [begin, end), one at a time (pmpd-spec §1.4).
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

    template <Damping DM> void nlLinkForces() {
        if (Dim == 1) {
            Real* x = mX[0];
            Real* v = mV[0];
            Real* f = mF[0];
            for (int i = 0; i < mNumNL; ++i) {
                int a = mNA[i], b = mNB[i];
                Real e = (x[a] - x[b]) - mNL0[i];
                mNLStore[i] = e;
                if (mNLMin[i] < e && e < mNLMax[i]) { // strict gate on the deformation
                    Real F = powerForce(mNK[i], e, mNPow[i]);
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
                Real F = powerForce(mNK[i], L - mNL0[i], mNPow[i]);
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

    // pmpd's mass update (the forces, DEnv included, are already accumulated).
    void updateMasses() {
        const float* invM = mInvM;
        for (int k = 0; k < Dim; ++k) {
            Real* x = mX[k];
            Real* v = mV[k];
            Real* f = mF[k];
            const Real lo = mMin[k], hi = mMax[k];
            // Branch-free so it vectorises; inside the bounds the correction is exactly 0.
            for (int i = 0; i < mNumMasses; ++i) {
                Real vi = v[i] + f[i] * invM[i];
                f[i] = 0;
                Real xi = x[i] + vi;
                Real c = xi < lo ? lo : (xi > hi ? hi : xi);
                v[i] = vi - (xi - c);
                x[i] = c;
            }
        }
    }

    // pmpd2d~/3d~ DEnv: f += -(|v| - Doff) * Denv * v/|v|, from the pre-update velocity.
    void velocityDamping() {
        for (int i = 0; i < mNumMasses; ++i) {
            float dEnv = mDEnv[i];
            if (dEnv == 0.f)
                continue;
            Real q = mV[0][i] * mV[0][i] + mV[1][i] * mV[1][i];
            if (Dim == 3)
                q = q + mV[2][i] * mV[2][i];
            if (q == 0)
                continue;
            Real sp = std::sqrt(q);
            Real Fd = -((sp - mDOff[i]) * dEnv);
            Real inv = 1 / sp;
            for (int k = 0; k < Dim; ++k)
                mF[k][i] += (Fd * mV[k][i]) * inv;
        }
    }

    template <typename A> void carve(A& arena, const Capacity& cap) {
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
        const std::size_t nl = static_cast<std::size_t>(cap.links);
        mLA = arena.template take<std::int32_t>(nl);
        mLB = arena.template take<std::int32_t>(nl);
        mLK = arena.template take<float>(nl);
        mLD = arena.template take<float>(nl);
        mLL0 = arena.template take<float>(nl);
        mLPrev = arena.template take<Real>(nl);
        mRunStart = arena.template take<std::int32_t>(nl);
        mRunLen = arena.template take<std::int32_t>(nl);
        for (int a = 0; a < Dim; ++a)
            mScratch[a] = arena.template take<Real>(nl);
        const std::size_t nn = static_cast<std::size_t>(cap.nlLinks);
        mNA = arena.template take<std::int32_t>(nn);
        mNB = arena.template take<std::int32_t>(nn);
        mNK = arena.template take<float>(nn);
        mND = arena.template take<float>(nn);
        mNPow = arena.template take<float>(nn);
        mNL0 = arena.template take<float>(nn);
        mNLMin = arena.template take<float>(nn);
        mNLMax = arena.template take<float>(nn);
        mNLStore = arena.template take<Real>(nn);
        mIn = arena.template take<InBinding>(static_cast<std::size_t>(cap.inBindings));
        mOut = arena.template take<OutBinding>(static_cast<std::size_t>(cap.outBindings));
        mParam = arena.template take<float>(static_cast<std::size_t>(cap.params));
        mParamBinding = arena.template take<ParamBinding>(static_cast<std::size_t>(cap.paramBindings));
    }

    Capacity mCap;
    int mNumMasses = 0, mNumLinks = 0, mNumNL = 0, mNumIn = 0, mNumOut = 0, mNumParamBindings = 0;

    Real* mX[Dim] = {};
    Real* mV[Dim] = {};
    Real* mF[Dim] = {};
    Real* mFExt[Dim] = {}; // input forces held over a step (schemes other than pmpd's exact step)
    Scheme mScheme = Scheme::Pmpd;
    int mSubsteps = 1;
    float* mInvM = nullptr;
    float* mMassM = nullptr;
    float* mDEnv = nullptr;
    float* mDOff = nullptr;

    std::int32_t* mLA = nullptr;
    std::int32_t* mLB = nullptr;
    float* mLK = nullptr;
    float* mLD = nullptr;
    float* mLL0 = nullptr;
    Real* mLPrev = nullptr;
    std::int32_t* mRunStart = nullptr; // chain runs: first link and length of each
    std::int32_t* mRunLen = nullptr;
    int mNumRuns = 0;
    bool mRunsValid = true;
    Real* mScratch[Dim] = {}; // per-link forces of a chain run, per axis

    std::int32_t* mNA = nullptr;
    std::int32_t* mNB = nullptr;
    float* mNK = nullptr;
    float* mND = nullptr;
    float* mNPow = nullptr;
    float* mNL0 = nullptr;
    float* mNLMin = nullptr;
    float* mNLMax = nullptr;
    Real* mNLStore = nullptr;

    InBinding* mIn = nullptr;
    OutBinding* mOut = nullptr;
    float* mParam = nullptr;
    ParamBinding* mParamBinding = nullptr;

    float mMin[Dim] = {};
    float mMax[Dim] = {};
};

} // namespace mss
