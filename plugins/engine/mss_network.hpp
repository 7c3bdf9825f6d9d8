// MSS engine: the generic mass-spring network of pmpd~, pmpd2d~ and pmpd3d~.
//
// One Network<Dim> holds masses, links, nonlinear links (NLlinks), input and output
// bindings and parameter bindings, as structure-of-arrays in memory handed in by the
// host. `process` steps it exactly as pmpd~ does (docs/pmpd-behaviour.md §step and
// §float32): float32 state, the same order of operations, the same rounding, so a scene
// built like a pmpd~ patch gives the same samples.
//
// Real is the type of the state (positions, velocities, forces, link memories):
// float (pmpd's, the default) or double. Element parameters stay float. Every stepping
// scheme computes forces through one function, accumulateForces(): links, NLlinks,
// xlinks (nonlinear laws, mss_laws.hpp), interactors (mss_interactors.hpp) and the
// masses' velocity damping; the mass extras (gravity, overdamp, speed limit) are part of
// every scheme's mass update.
//
// Plain C++17, no SuperCollider include: the UGens, the tests and the benchmarks
// all drive this same code.
#pragma once

#include "mss_arena.hpp"
#include "mss_base.hpp"
#include "mss_interactors.hpp"
#include "mss_laws.hpp"
#include "mss_linkkernel.hpp"
#include "mss_xlinkkernel.hpp"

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
    XK, // xlinks
    XD,
    XPow,
    XL,
    XLMin,
    XLMax,
    XMorph,
    XP0,
    XP1,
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
//   Implicit    trapezoidal (Newmark average acceleration) for the linear part, the rest
//               explicit (mss_implicit.hpp); needs a factor, else runs pmpd's step
// Every scheme solves the same continuous-time model M x'' = F(x, x') + f_in, time in
// steps (one step: one loop of one sample); sub-steps divide a step into n of h = 1/n.
enum class Scheme : int { Pmpd = 0, Verlet = 1, ForestRuth = 2, Implicit = 3, Count };

constexpr int kMaxSubsteps = 64;

template <int Dim, typename Real> class ImplicitSolver; // mss_implicit.hpp

inline bool isMassField(Field f) { return f <= Field::MassDEnvOffset; }
inline bool isLinkField(Field f) { return f >= Field::LinkK && f <= Field::LinkL; }
inline bool isNLField(Field f) { return f >= Field::NLK && f <= Field::NLLMax; }
inline bool isXField(Field f) { return f >= Field::XK && f <= Field::XP1; }

template <int Dim, typename Real = float> class Network {
    static_assert(Dim >= 1 && Dim <= 3, "1D, 2D or 3D");

public:
    static constexpr int kDim = Dim;
    using RealType = Real;
    using XLinkType = XLinkT<Real>;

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
            || cap.params < 0 || cap.paramBindings < 0 || cap.xLinks < 0 || cap.tables < 0 || cap.interactors < 0
            || cap.interMasses < 0)
            return false;
        Arena arena = alignedArena(memory, bytes);
        carve(arena, cap);
        if (arena.overflowed())
            return false;
        mCap = cap;
        mLinkKernel = linkkernel::best();
        clear();
        return true;
    }

    // pmpd's `reset`: removes every element and binding, bounds back to ±1e6.
    void clear() {
        mNumMasses = mNumLinks = mNumNL = mNumIn = mNumOut = mNumParamBindings = 0;
        mNumX = mNumTables = mNumInter = mNumPool = 0;
        mRng = 0x1234567u;
        mNumBroken = mBrokenLost = 0;
        mMassExtras = false;
        mOrder = StepOrder::Audio;
        mGrabbed = -1;
        mNumRuns = 0;
        mChainLinks = 0;
        mRunsValid = true;
        mLInc.valid = false;
        mNInc.valid = false;
        mXValid = false;
        for (int a = 0; a < Dim; ++a) {
            mMin[a] = kDefaultMin;
            mMax[a] = kDefaultMax;
            mGravity[a] = 0.f;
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
    int numXLinks() const { return mNumX; }
    int numTables() const { return mNumTables; }
    int numInteractors() const { return mNumInter; }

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

    // lPrev: the length (1D: signed difference) the damper starts from; pmpd takes the
    // current one, which `currentLength` gives.
    int addLink(int a, int b, float K, float D, float L0, float lPrev) {
        if (mNumLinks >= mCap.links || !validMass(a) || !validMass(b))
            return -1;
        int i = mNumLinks++;
        mRunsValid = false; // the incidence lists take the new link as their tail
        ++mDegree[a];
        ++mDegree[b];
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
        ++mDegree[a];
        ++mDegree[b];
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

    // A link with a nonlinear law (mss_laws.hpp); masses and tables must exist (hinge:
    // 2D only). lPrev, active, broken and force are taken as given.
    int addXLink(const XLinkType& l) {
        if (mNumX >= mCap.xLinks || !validXLinkShape(l))
            return -1;
        mXL[mNumX] = l;
        if (l.kind != int(LawKind::Hinge))
            mXL[mNumX].c = -1;
        ++mDegree[l.a];
        ++mDegree[l.b];
        if (mXL[mNumX].c >= 0)
            ++mDegree[l.c];
        mXValid = false;
        return mNumX++;
    }

    bool validXLinkShape(const XLinkType& l) const {
        if (l.kind < 0 || l.kind >= int(LawKind::Count) || !validMass(l.a) || !validMass(l.b))
            return false;
        if (l.kind == int(LawKind::Hinge) && (Dim != 2 || !validMass(l.c)))
            return false;
        auto tablesOk = [this](int first, int count) {
            return count == 0 || (first >= 0 && count > 0 && first + count <= mNumTables);
        };
        return tablesOk(l.kTable, l.kCount) && tablesOk(l.dTable, l.dCount);
    }

    // A persistent interactor acting on `count` masses (count < 0: all masses, present and
    // future), every step. Returns its index, or -1 (full, or a mass or table missing).
    int addInteractor(const Interactor& it, const int* masses, int count) {
        return addInteractorWith(it, count, [masses](int k) { return masses[k]; });
    }
    // The same with the k-th mass given by massAt(k).
    template <typename MassAt> int addInteractorWith(const Interactor& it, int count, MassAt massAt) {
        if (mNumInter >= mCap.interactors || !validInteractor(it) || (count > 0 && mNumPool + count > mCap.interMasses))
            return -1;
        for (int k = 0; k < count; ++k)
            if (!validMass(massAt(k)))
                return -1;
        Interactor& e = mInter[mNumInter];
        e = it;
        e.first = mNumPool;
        e.count = count < 0 ? -1 : count;
        for (int k = 0; k < count; ++k)
            mPool[mNumPool++] = massAt(k);
        return mNumInter++;
    }
    Interactor& interactor(int i) { return mInter[i]; }
    const Interactor& interactor(int i) const { return mInter[i]; }
    bool validInteractorIndex(int i) const { return i >= 0 && i < mNumInter; }
    bool validInteractor(const Interactor& it) const {
        if (it.kind < 0 || it.kind >= int(InterKind::Count) || !inter::existsIn(InterKind(it.kind), Dim))
            return false;
        if (it.kind == int(InterKind::Matrix))
            return it.tableX >= 0 && it.tableX < mNumTables && it.tableY < mNumTables;
        return true;
    }

    // A one-shot interactor (pmpd's iCircle ... messages): its force on mass `mass` (-1:
    // every mass) goes into the force accumulator, consumed at the next step.
    void applyInteractorOnce(const Interactor& it, int mass) {
        if (mass >= 0)
            interactOne(it, mass);
        else
            for (int i = 0; i < mNumMasses; ++i)
                interactOne(it, i);
    }

    // A table named `source` (a buffer number for the UGen), unbound until bindTable;
    // -1 if full.
    int addTable(float source) {
        if (mNumTables >= mCap.tables)
            return -1;
        mTables[mNumTables] = Table {};
        mTables[mNumTables].source = source;
        return mNumTables++;
    }
    // The first table named `source`, added if there is none; -1 if full.
    int findOrAddTable(float source) {
        for (int t = 0; t < mNumTables; ++t)
            if (mTables[t].source == source)
                return t;
        return addTable(source);
    }
    const Table& table(int t) const { return mTables[t]; }
    // The host points a table at its data (every block: Buffers can change); null: missing.
    void bindTable(int t, const float* data, int size, int stride) {
        mTables[t].data = data;
        mTables[t].size = data ? size : 0;
        mTables[t].stride = stride;
    }

    // Bindings are kept in pmpd's evaluation order (kind, then axis, then creation
    // order), so summed inputs and outputs round exactly as in pmpd. A binding goes after
    // every binding of its key or lower: added in key order (loadModel), each is appended.
    static constexpr int kBindingKeys = 4 * (int(OutKind::Count) > int(InKind::Count) ? int(OutKind::Count)
                                                                                        : int(InKind::Count));
    static int bindingKey(const InBinding& b) { return int(b.kind) * 4 + b.axis; }
    static int bindingKey(const OutBinding& b) { return int(b.kind) * 4 + (b.kind == OutKind::SpeedNorm ? 0 : b.axis); }
    bool addInBinding(const InBinding& b) {
        if (mNumIn >= mCap.inBindings || !validMass(b.mass) || b.axis < 0 || b.axis >= Dim)
            return false;
        insertSorted(mIn, mNumIn, b, [](const InBinding& e) { return bindingKey(e); });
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
        insertSorted(mOut, mNumOut, e, [](const OutBinding& o) { return bindingKey(o); });
        return true;
    }

    bool addParamBinding(const ParamBinding& b) {
        if (mNumParamBindings >= mCap.paramBindings || b.param < 0 || b.param >= mCap.params)
            return false;
        bool ok = isMassField(b.field) ? validMass(b.index)
            : isLinkField(b.field)     ? validLink(b.index)
            : isNLField(b.field)       ? validNL(b.index)
            : isXField(b.field)        ? validXLink(b.index)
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
    bool validXLink(int i) const { return i >= 0 && i < mNumX; }

    // (an xlink's kind and masses change through addXLink, setXEnds and the deletions;
    // who changes them through this reference calls xlinksReshaped before the next step)
    XLinkType& xlink(int i) { return mXL[i]; }
    void xlinksReshaped() { mXValid = false; }
    const XLinkType& xlink(int i) const { return mXL[i]; }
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
    float dEnvOffset(int i) const { return mDOff[i]; }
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
    // The state in the network's own precision (a copy of another network's state; f:
    // the force accumulator, which holds the links' forces between steps in control order).
    void setStateExact(int axis, int mass, Real x, Real v, Real f) {
        mX[axis][mass] = x;
        mV[axis][mass] = v;
        mF[axis][mass] = f;
    }
    void setLinkPrev(int i, Real lPrev) { mLPrev[i] = lPrev; }
    void setNLStore(int i, Real store) { mNLStore[i] = store; }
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

    // Active/inactive (pmpd's setActive re-initialises the damper's length).
    void setXActive(int i, bool on) {
        XLinkType& l = mXL[i];
        if (on && !l.active)
            l.lPrev = xLength(l);
        l.active = on ? 1 : 0;
        if (on)
            l.broken = 0;
    }
    // Reconnects an xlink's ends (pmpd's setEnd1/setEnd2/setEnd); the damper restarts
    // from the new length. False if a mass does not exist or the ends coincide.
    bool setXEnds(int i, int a, int b) {
        if (!validMass(a) || !validMass(b) || a == b)
            return false;
        XLinkType& l = mXL[i];
        --mDegree[l.a];
        --mDegree[l.b];
        l.a = a;
        l.b = b;
        ++mDegree[a];
        ++mDegree[b];
        l.lPrev = xLength(l);
        mXValid = false;
        return true;
    }
    // pmpd's setLCurrent: L0 += p (Lprev - L0).
    void setXLCurrent(int i, float p) { mXL[i].L0 = float(mXL[i].L0 + p * (mXL[i].lPrev - mXL[i].L0)); }

    // ---- structure: pmpd's delLink and delMass (pmpd*_core.c) ----
    // Both keep the order of what remains: the elements after the deleted one move down by
    // one (pmpd shifts its arrays), and every index that pointed past it is lowered. Time
    // linear in the network's size; no allocation.

    // Why element `i` cannot be deleted (a binding, parameter or interactor names it: MSS
    // refuses rather than re-point or drop them), or null. Kind: 0 a mass, 1 an xlink.
    const char* deletionBlocker(int kind, int i) const {
        for (int k = 0; k < mNumParamBindings; ++k) {
            const ParamBinding& b = mParamBinding[k];
            if (kind == 0 && ((isMassField(b.field) && b.index == i)
                              || (isLinkField(b.field) && (mLA[b.index] == i || mLB[b.index] == i))
                              || (isNLField(b.field) && (mNA[b.index] == i || mNB[b.index] == i))
                              || (isXField(b.field) && xlinkTouches(mXL[b.index], i))))
                return "a parameter binding drives it or one of its links";
            if (kind == 1 && isXField(b.field) && b.index == i)
                return "a parameter binding drives it";
        }
        if (kind != 0)
            return nullptr;
        for (int k = 0; k < mNumIn; ++k)
            if (mIn[k].mass == i)
                return "an input binding (inPos/inForce) reads it";
        for (int k = 0; k < mNumOut; ++k)
            if (mOut[k].mass == i)
                return "an output binding (outPos/outSpeed) reads it";
        for (int k = 0; k < mNumPool; ++k)
            if (mPool[k] == i)
                return "a persistent interactor acts on it";
        return nullptr;
    }

    static bool xlinkTouches(const XLinkType& l, int m) { return l.a == m || l.b == m || (l.c >= 0 && l.c == m); }
    // Parameter bindings of fields first..last on element `from` now drive element `to`.
    void remapParams(Field first, Field last, int from, int to) {
        if (from == to)
            return;
        for (int k = 0; k < mNumParamBindings; ++k)
            if (mParamBinding[k].field >= first && mParamBinding[k].field <= last && mParamBinding[k].index == from)
                mParamBinding[k].index = to;
    }

    // pmpd's delLink: removes xlink i (false if there is none).
    bool removeXLink(int i) {
        if (!validXLink(i))
            return false;
        const XLinkType& l = mXL[i];
        --mDegree[l.a];
        --mDegree[l.b];
        if (l.c >= 0)
            --mDegree[l.c];
        for (int k = i + 1; k < mNumX; ++k)
            mXL[k - 1] = mXL[k];
        --mNumX;
        mXValid = false;
        int kept = 0; // links broken and not yet reported: the deleted one goes, the others follow
        for (int k = 0; k < mNumBroken; ++k)
            if (mBroken[k] != i)
                mBroken[kept++] = mBroken[k] > i ? mBroken[k] - 1 : mBroken[k];
        mNumBroken = kept;
        kept = 0;
        for (int k = 0; k < mNumParamBindings; ++k) {
            ParamBinding b = mParamBinding[k];
            if (isXField(b.field) && b.index == i)
                continue;
            if (isXField(b.field) && b.index > i)
                --b.index;
            mParamBinding[kept++] = b;
        }
        mNumParamBindings = kept;
        return true;
    }

    // pmpd's delMass: removes mass m and every link, NLlink and xlink (hinges too: m1, m2
    // or m3) attached to it; the masses after it move down. Bindings, interactors and the
    // grabbed mass that name a later mass follow it (the caller refuses the deletion of a
    // mass deletionBlocker names). False if there is no mass m.
    bool removeMass(int m) {
        if (!validMass(m))
            return false;
        auto shifted = [m](int q) { return q > m ? q - 1 : q; };
        int kept = 0;
        for (int k = 0; k < mNumLinks; ++k) {
            if (mLA[k] == m || mLB[k] == m) {
                --mDegree[mLA[k]];
                --mDegree[mLB[k]];
                continue;
            }
            mLA[kept] = shifted(mLA[k]);
            mLB[kept] = shifted(mLB[k]);
            mLK[kept] = mLK[k];
            mLD[kept] = mLD[k];
            mLL0[kept] = mLL0[k];
            mLPrev[kept] = mLPrev[k];
            remapParams(Field::LinkK, Field::LinkL, k, kept);
            ++kept;
        }
        mNumLinks = kept;
        kept = 0;
        for (int k = 0; k < mNumNL; ++k) {
            if (mNA[k] == m || mNB[k] == m) {
                --mDegree[mNA[k]];
                --mDegree[mNB[k]];
                continue;
            }
            mNA[kept] = shifted(mNA[k]);
            mNB[kept] = shifted(mNB[k]);
            mNK[kept] = mNK[k];
            mND[kept] = mND[k];
            mNPow[kept] = mNPow[k];
            mNL0[kept] = mNL0[k];
            mNLMin[kept] = mNLMin[k];
            mNLMax[kept] = mNLMax[k];
            mNLStore[kept] = mNLStore[k];
            remapParams(Field::NLK, Field::NLLMax, k, kept);
            ++kept;
        }
        mNumNL = kept;
        // xlinks: from the last, so that each removal shifts only what follows it
        for (int k = mNumX - 1; k >= 0; --k)
            if (xlinkTouches(mXL[k], m))
                removeXLink(k);
        for (int k = 0; k < mNumX; ++k) {
            mXL[k].a = shifted(mXL[k].a);
            mXL[k].b = shifted(mXL[k].b);
            if (mXL[k].c >= 0)
                mXL[k].c = shifted(mXL[k].c);
        }
        for (int k = 0; k < mNumIn; ++k)
            mIn[k].mass = shifted(mIn[k].mass);
        for (int k = 0; k < mNumOut; ++k)
            mOut[k].mass = shifted(mOut[k].mass);
        for (int k = 0; k < mNumPool; ++k)
            mPool[k] = shifted(mPool[k]);
        for (int k = 0; k < mNumParamBindings; ++k)
            if (isMassField(mParamBinding[k].field))
                mParamBinding[k].index = shifted(mParamBinding[k].index);
        mGrabbed = mGrabbed == m ? -1 : shifted(mGrabbed);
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
        mRunsValid = false;
        mLInc.valid = false; // rebuilt at the next step (linkkernel::Incidence)
        mNInc.valid = false;
        mXValid = false;
        return true;
    }

    // The length (hinge: the angle) an xlink measures now.
    Real xLength(const XLinkType& l) const {
        if (l.kind == int(LawKind::Hinge))
            return Dim == 2 ? hingeAngle(l) : Real(0);
        Real d[3] = { 0, 0, 0 };
        for (int k = 0; k < Dim; ++k)
            d[k] = mX[k][l.a] - mX[k][l.b];
        return Dim == 1 ? d[0] : length(d);
    }

    // Links broken since the last call, oldest first, into out (at most max); returns
    // how many. takeBrokenLost: how many did not fit the queue (reported as a count).
    int takeBroken(int* out, int max) {
        int n = mNumBroken < max ? mNumBroken : max;
        for (int k = 0; k < n; ++k)
            out[k] = mBroken[k];
        for (int k = n; k < mNumBroken; ++k)
            mBroken[k - n] = mBroken[k];
        mNumBroken -= n;
        return n;
    }
    int takeBrokenLost() {
        int n = mBrokenLost;
        mBrokenLost = 0;
        return n;
    }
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
            case Field::MassDEnv: setDEnv(i, v); break;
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
            case Field::XK: mXL[i].K = v; break;
            case Field::XD: mXL[i].D = v; break;
            case Field::XPow: mXL[i].pow = v; break;
            case Field::XL: mXL[i].L0 = v; break;
            case Field::XLMin: mXL[i].lMin = v; break;
            case Field::XLMax: mXL[i].lMax = v; break;
            case Field::XMorph: mXL[i].morph = v; break;
            case Field::XP0: mXL[i].p[0] = v; break;
            case Field::XP1: mXL[i].p[1] = v; break;
            default: break;
            }
        }
    }

    // ---- stepping scheme ----

    // How the linear links' forces are computed: the two-pass kernel (the best
    // instruction set by default) or Scalar, the one-link-at-a-time loop. Same samples.
    void setLinkKernel(linkkernel::Kernel k) { mLinkKernel = linkkernel::supported(k) ? k : linkkernel::Kernel::Sse2; }
    linkkernel::Kernel linkKernel() const { return mLinkKernel; }
    // Rebuilds the two-pass kernels' incidence lists now (the step does it by itself after
    // a structure change; the benchmark times it alone).
    void rebuildIncidence() {
        buildIncidence();
        buildNLIncidence();
    }

    void setScheme(Scheme scheme, int substeps) {
        mScheme = scheme;
        mSubsteps = substeps < 1 ? 1 : (substeps > kMaxSubsteps ? kMaxSubsteps : substeps);
    }
    Scheme scheme() const { return mScheme; }
    int substeps() const { return mSubsteps; }

    // The implicit scheme's sub-step, attached by an ImplicitSolver (mss_implicit.hpp):
    // it returns false when it cannot step (no factor, or a stale one), and the sub-step
    // falls back to pmpd's step.
    using SubstepFn = bool (*)(void* solver, Real h);
    void setImplicitStep(SubstepFn fn, void* solver) {
        mImplicitStep = fn;
        mImplicitSolver = solver;
    }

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

    // ---- running ----

    // Computes nSamples output samples. in[k]: signal of inlet k (numInlets of them);
    // params[p]: signal of parameter p (numParams of them, may be null if none);
    // out[o]: output buffers (numOutlets). Every output binding's outlet must be
    // < numOutlets and every input binding's inlet < numInlets (the loader checks).
    // Inputs are all read before outputs are written, so buffers may alias.
    // observer: what watches the stepping (Readout::Observer, mss_readout.hpp), called in
    // this one loop every sample: before(net, s) ahead of the sample's parameters and
    // steps, after(net, out, numOutlets, s) once its outputs are written. The default
    // does nothing: the plain loop, no call per sample.
    struct NoObserver {
        void before(const Network&, int) {}
        void after(const Network&, float* const*, int, int) {}
    };
    template <typename Observer = NoObserver>
    void process(const Signal* in, const Signal* params, int numParams, float* const* out,
                 int numOutlets, int nSamples, int loops, Observer&& observer = Observer()) {
        for (int s = 0; s < nSamples; ++s) {
            observer.before(*this, s);
            if (numParams > 0)
                updateParams(params, numParams < mCap.params ? numParams : mCap.params, s);
            for (int l = 0; l < loops; ++l) {
                if (mScheme == Scheme::Pmpd && mSubsteps == 1)
                    step(in, s);
                else
                    schemeStep(in, s);
            }
            writeOutputs(out, numOutlets, s);
            observer.after(*this, out, numOutlets, s);
        }
    }

    // One pmpd step. Audio order (§step): inputs, links, NLlinks, xlinks,
    // interactors, then masses. Control order (§control-step): inputs, masses, then the
    // links.
    void step(const Signal* in, int s) {
        applyInputs(in, s);
        mLifeWeight = 1;
        if (mOrder == StepOrder::Control) {
            controlMasses();
            elementForces<Damping::Pmpd>(); // the masses' damping is in controlMasses
            return;
        }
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
        // creep and plasticity act per step: each force evaluation takes its share
        const int evaluations = mScheme == Scheme::Verlet || (mScheme == Scheme::Implicit && mImplicitStep) ? 2
            : mScheme == Scheme::ForestRuth                                                     ? 3
                                                                                                : 1;
        mLifeWeight = h / Real(evaluations);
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
            case Scheme::Implicit:
                if (mImplicitStep && mImplicitStep(mImplicitSolver, h))
                    break;
                [[fallthrough]];
            default: // pmpd's symplectic Euler with step h
                evalForces();
                kick(h);
                drift(h);
                break;
            }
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
        accumulateForces<Damping::Velocity>();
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
    template <int, typename> friend class ImplicitSolver; // steps the state arrays directly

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
    // as C's promotion rules make pmpd compute it (§float32).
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
    // link k+1 joins j+1 and j+2, ...), the bulk of strings, take a two-pass kernel on
    // contiguous arrays (chainRun); any other link list takes the gathered two-pass kernel
    // (twoPassLinkForces). Both keep each mass's accumulation order, so the result is
    // bit-identical to the one-link-at-a-time loop. The chain case is chosen when chain
    // runs hold at least 90 % of the links (a string: 2.6x faster than the gathered
    // kernel, bench/REPORT.md), the rest then one at a time; Kernel::Scalar takes it always.
    template <Damping DM> void linkForces() {
        if (!mRunsValid)
            findChainRuns();
        if (mLinkKernel != linkkernel::Kernel::Scalar && 10 * mChainLinks < 9 * mNumLinks)
            return twoPassLinkForces<DM>();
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
        for (int k = 0; k < Dim; ++k) {
            p.x[k] = mX[k];
            p.v[k] = mV[k];
            p.shareA[k] = mScratch[k];
            p.shareB[k] = mScratch[k] + mCap.links;
        }
        p.K = mLK;
        p.D = mLD;
        p.L0 = mLL0;
        p.lPrev = mLPrev;
        linkkernel::linkPass<Dim, Real, DM == Damping::Velocity>(mLinkKernel, p);
        accumulateLinkShares();
    }

    // Pass 2 (linkkernel::accumulate): each mass's shares in link order (a link's a share
    // before its b share), the order in which linkRange adds them, so each sum rounds the
    // same way.
    void accumulateLinkShares() { accumulateShares(mLInc, mNumLinks, mLA, mLB, mCap.links, mScratch); }

    // The lists' sums, then the tail's links (those added since the lists were last
    // merged) one at a time in link order: each mass's shares in link order.
    void accumulateShares(const linkkernel::Incidence& t, int n, const std::int32_t* A, const std::int32_t* B,
                          int off, Real* const* share) {
        linkkernel::AccumArgs<Dim, Real> p;
        p.masses = t.masses;
        p.start = t.start;
        p.inc = t.inc;
        p.sliceStart = t.sliceStart;
        p.width = t.width;
        p.rows = t.rows;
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

    // The incidence lists: for mass m, entries inc[start[m] .. start[m + 1]), the slots
    // of its shares in link order (linkkernel::Incidence). Kept valid under live edits in
    // bounded work per step, without allocating (docs/guarantees.md): the first step after
    // a clear or a delMass merges every link (a counting sort, O(masses + links)), later
    // additions wait in the tail until it is long, and the slices are rebuilt
    // kSliceBudget per step.
    void updateIncidence() { updateTier(mLInc, mNumLinks, mLA, mLB, mCap.links, mScratch); }
    void updateNLIncidence() { updateTier(mNInc, mNumNL, mNA, mNB, mCap.nlLinks, mNScratch); }

    void updateTier(linkkernel::Incidence& t, int n, const std::int32_t* A, const std::int32_t* B, int off,
                    Real* const* share) {
        const int pad = 2 * off; // the -0 slot after both shares' ranges
        if (!t.valid) {
            t.reset();
            for (int k = 0; k < Dim; ++k)
                share[k][pad] = -Real(0);
        }
        if (t.links == 0 ? n > 0 : t.tailDue(n))
            t.merge(mNumMasses, n, A, B, off, mIncTmp);
        t.buildSlicesStep(linkkernel::kSliceBudget, pad);
    }

    // Everything at once (the benchmark: what one full build costs).
    void buildIncidence() {
        mLInc.valid = false;
        updateIncidence();
        mLInc.buildSlicesStep(1 << 30, 2 * mCap.links);
    }
    void buildNLIncidence() {
        mNInc.valid = false;
        updateNLIncidence();
        mNInc.buildSlicesStep(1 << 30, 2 * mCap.nlLinks);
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
        mChainLinks = 0;
        int i = 0;
        while (i < mNumLinks) {
            int n = 0;
            while (i + n < mNumLinks && mLB[i + n] == mLA[i + n] + 1 && (n == 0 || mLA[i + n] == mLB[i + n - 1]))
                ++n;
            if (n >= kMinChainRun) {
                mRunStart[mNumRuns] = i;
                mRunLen[mNumRuns] = n;
                ++mNumRuns;
                mChainLinks += n;
                i += n;
            } else {
                i += n > 0 ? n : 1;
            }
        }
        mRunsValid = true;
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

    template <Damping DM> void twoPassNLForces() {
        updateNLIncidence();
        linkkernel::NLPassArgs<Dim, Real> p;
        p.n = mNumNL;
        p.a = mNA;
        p.b = mNB;
        for (int k = 0; k < Dim; ++k) {
            p.x[k] = mX[k];
            p.v[k] = mV[k];
            p.shareA[k] = mNScratch[k];
            p.shareB[k] = mNScratch[k] + mCap.nlLinks;
        }
        p.K = mNK;
        p.D = mND;
        p.pow = mNPow;
        p.L0 = mNL0;
        p.lMin = mNLMin;
        p.lMax = mNLMax;
        p.store = mNLStore;
        linkkernel::nlPass<Dim, Real, DM == Damping::Velocity>(mLinkKernel, p);
        accumulateShares(mNInc, mNumNL, mNA, mNB, mCap.nlLinks, mNScratch);
    }

    // pmpd's mass update (the forces, DEnv included, are already accumulated).
    void updateMasses() {
        if (mMassExtras) {
            updateMassesExtended();
            return;
        }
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

    // pmpd2d~/3d~ DEnv: f += -(|v| - Doff) * Denv * v/|v|, from the pre-update velocity
    // (1D too, an MSS extension: pmpd~ has no DEnv).
    void velocityDamping() {
        for (int i = 0; i < mNumMasses; ++i) {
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

    // q inside the global bounds of its axis and mass i's own: pmpd's clamp of each, in turn.
    Real clampTo(Real q, int k, int i) const {
        Real c = q < mMin[k] ? Real(mMin[k]) : (q > mMax[k] ? Real(mMax[k]) : q);
        return c < mLo[k][i] ? Real(mLo[k][i]) : (c > mHi[k][i] ? Real(mHi[k][i]) : c);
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

    // Gravity (M g for M > 0), then pmpd's overdamp, on the force about to move mass i.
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
                    Fk = Fk * l.p[k]; // component-wise, as pmpd (quirk Q-C6)
                mF[k][l.a] -= Fk;
                mF[k][l.b] += Fk;
            }
        }
    }

    // The xlinks' two-pass kernel (mss_xlinkkernel.hpp): pass 1 law by law, each law's
    // links in link order with consecutive share slots (mXPerm, mXLawStart), then the
    // links that broke queued in link order, then pass 2 on the xlinks' incidence, after
    // the NLlinks' (each mass's sum: links, NLlinks, then xlinks, each in link order).
    // Hinges (three masses, two shares on the middle one) keep the scalar loop: a
    // network with a hinge takes it for every xlink.
    bool xKernelApplies() {
        if (!mXValid)
            rebuildXKernel();
        return mXHinges == 0;
    }

    // The law lists, the share slots and the incidence of the xlinks, from nothing: after
    // any change of their set or their ends (addXLink, delLink, setEnd, delMass, reset),
    // O(masses + xlinks), as a delMass rebuilds the other tiers (bench/REPORT.md).
    void rebuildXKernel() {
        constexpr int laws = int(LawKind::Count);
        mXValid = true;
        mXHinges = 0;
        int fill[laws] = {};
        for (int i = 0; i < mNumX; ++i) {
            const int k = mXL[i].kind;
            mXHinges += k == int(LawKind::Hinge);
            ++fill[k];
            mXBroke[i] = 0;
        }
        if (mXHinges)
            return;
        mXLawStart[0] = 0;
        for (int k = 0; k < laws; ++k) {
            mXLawStart[k + 1] = mXLawStart[k] + fill[k];
            fill[k] = mXLawStart[k];
        }
        for (int i = 0; i < mNumX; ++i) {
            const int slot = fill[mXL[i].kind]++;
            mXPerm[slot] = i;
            mXPos[i] = slot;
            mXA[i] = mXL[i].a;
            mXB[i] = mXL[i].b;
        }
        const int off = mCap.xLinks;
        linkkernel::Incidence& t = mXInc;
        t.reset();
        for (int k = 0; k < Dim; ++k)
            mXScratch[k][2 * off] = -Real(0);
        t.merge(mNumMasses, mNumX, mXA, mXB, off, mIncTmp);
        // the lists hold link ends (i: a's share, off + i: b's), in link order per mass:
        // each becomes its share slot
        for (int j = 0; j < 2 * mNumX; ++j) {
            const int e = t.inc[j];
            t.inc[j] = e < off ? mXPos[e] : off + mXPos[e - off];
        }
    }

    template <Damping DM> void twoPassXForces() {
        const int off = mCap.xLinks;
        mXInc.buildSlicesStep(linkkernel::kSliceBudget, 2 * off);
        int broke = 0;
        linkkernel::XPassArgs<Dim, Real> p;
        p.links = mXL;
        p.tables = mTables;
        for (int k = 0; k < Dim; ++k) {
            p.x[k] = mX[k];
            p.v[k] = mV[k];
            p.shareA[k] = mXScratch[k];
            p.shareB[k] = mXScratch[k] + off;
        }
        p.lifeWeight = mLifeWeight;
        p.broke = mXBroke;
        p.brokeCount = &broke;
        for (int law = 0; law < int(LawKind::Count); ++law) {
            p.n = mXLawStart[law + 1] - mXLawStart[law];
            if (p.n == 0)
                continue;
            p.slot0 = mXLawStart[law];
            p.idx = mXPerm + p.slot0;
            linkkernel::xPass<Dim, Real, DM == Damping::Velocity>(mLinkKernel, LawKind(law), p);
        }
        for (int i = 0; broke > 0 && i < mNumX; ++i) { // pmpd's order: link order
            if (!mXBroke[i])
                continue;
            mXBroke[i] = 0;
            --broke;
            if (mNumBroken < kBrokenQueue)
                mBroken[mNumBroken++] = i;
            else
                ++mBrokenLost;
        }
        accumulateShares(mXInc, mNumX, mXA, mXB, off, mXScratch);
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
            if (mNumBroken < kBrokenQueue)
                mBroken[mNumBroken++] = i;
            else
                ++mBrokenLost;
            return true;
        }
        if (l.creep != 0.f && (!(l.plastic > 0.f) || std::fabs(F) > l.plastic)) {
            const Real c = mLifeWeight == 1 ? Real(l.creep) : l.creep * mLifeWeight;
            l.L0 = float(l.L0 + c * (L - l.L0));
        }
        return false;
    }

    // pmpd2d's angle at m2 from m1 to m3 (from +Y, clockwise positive), wrapped.
    Real hingeAngle(const XLinkType& l) const {
        constexpr int Y = Dim > 1 ? 1 : 0;
        const Real x2 = mX[0][l.b], y2 = mX[Y][l.b];
        Real t1 = std::atan2(mX[0][l.a] - x2, mX[Y][l.a] - y2);
        Real t3 = std::atan2(mX[0][l.c] - x2, mX[Y][l.c] - y2);
        return law::wrapAngle(t3 - t1);
    }

    // pmpd2d hinge (§xlinks): torque tau at m2, turned into forces on m1 and m3
    // perpendicular to their arms; m2 takes the opposite of both. The angle's rate:
    // Pmpd its change since the last step, Velocity d(theta)/dt from the velocities.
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
        mVMax = arena.template take<float>(nm);
        mOverdamp = arena.template take<float>(nm);
        mDegree = arena.template take<std::int32_t>(nm);
        for (int a = 0; a < Dim; ++a) {
            mLo[a] = arena.template take<float>(nm);
            mHi[a] = arena.template take<float>(nm);
        }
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
            mScratch[a] = arena.template take<Real>(2 * nl + 1);
        mLInc.take(arena, nm, nl);
        mIncTmp = arena.template take<std::int32_t>(nm + 1);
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
        for (int a = 0; a < Dim; ++a)
            mNScratch[a] = arena.template take<Real>(2 * nn + 1);
        mNInc.take(arena, nm, nn);
        mIn = arena.template take<InBinding>(static_cast<std::size_t>(cap.inBindings));
        mOut = arena.template take<OutBinding>(static_cast<std::size_t>(cap.outBindings));
        mParam = arena.template take<float>(static_cast<std::size_t>(cap.params));
        mParamBinding = arena.template take<ParamBinding>(static_cast<std::size_t>(cap.paramBindings));
        mXL = arena.template take<XLinkType>(static_cast<std::size_t>(cap.xLinks));
        const std::size_t nx = static_cast<std::size_t>(cap.xLinks);
        mXPerm = arena.template take<std::int32_t>(nx);
        mXPos = arena.template take<std::int32_t>(nx);
        mXA = arena.template take<std::int32_t>(nx);
        mXB = arena.template take<std::int32_t>(nx);
        mXBroke = arena.template take<std::int32_t>(nx);
        for (int a = 0; a < Dim; ++a)
            mXScratch[a] = arena.template take<Real>(2 * nx + 1);
        mXInc.take(arena, nm, nx);
        mTables = arena.template take<Table>(static_cast<std::size_t>(cap.tables));
        mInter = arena.template take<Interactor>(static_cast<std::size_t>(cap.interactors));
        mPool = arena.template take<std::int32_t>(static_cast<std::size_t>(cap.interMasses));
    }

    Capacity mCap;
    int mNumMasses = 0, mNumLinks = 0, mNumNL = 0, mNumIn = 0, mNumOut = 0, mNumParamBindings = 0;

    Real* mX[Dim] = {};
    Real* mV[Dim] = {};
    Real* mF[Dim] = {};
    Real* mFExt[Dim] = {}; // input forces held over a step (schemes other than pmpd's exact step)
    Scheme mScheme = Scheme::Pmpd;
    int mSubsteps = 1;
    SubstepFn mImplicitStep = nullptr;
    void* mImplicitSolver = nullptr;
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
    Real mLifeWeight = 1; // creep's share per force evaluation (1: pmpd's step)

    std::int32_t* mLA = nullptr;
    std::int32_t* mLB = nullptr;
    float* mLK = nullptr;
    float* mLD = nullptr;
    float* mLL0 = nullptr;
    Real* mLPrev = nullptr;
    std::int32_t* mRunStart = nullptr; // chain runs: first link and length of each
    std::int32_t* mRunLen = nullptr;
    int mNumRuns = 0;
    int mChainLinks = 0; // links in chain runs
    bool mRunsValid = true;
    Real* mScratch[Dim] = {}; // per-link forces of a chain run, per axis; the two-pass kernel's shares (2 per link)
    linkkernel::Incidence mLInc; // the two-pass kernel's incidence lists and slices (buildIncidence)
    std::int32_t* mIncTmp = nullptr; // masses + 1: a merge's cursors
    linkkernel::Kernel mLinkKernel = linkkernel::Kernel::Sse2;

    std::int32_t* mNA = nullptr;
    std::int32_t* mNB = nullptr;
    float* mNK = nullptr;
    float* mND = nullptr;
    float* mNPow = nullptr;
    float* mNL0 = nullptr;
    float* mNLMin = nullptr;
    float* mNLMax = nullptr;
    Real* mNLStore = nullptr;
    Real* mNScratch[Dim] = {}; // the NLlinks' two-pass kernel: shares, incidence lists and slices
    linkkernel::Incidence mNInc;

    InBinding* mIn = nullptr;
    OutBinding* mOut = nullptr;
    float* mParam = nullptr;
    ParamBinding* mParamBinding = nullptr;

    XLinkType* mXL = nullptr;
    int mNumX = 0;
    // the xlinks' two-pass kernel (rebuildXKernel): link indices by law (mXPerm, law k's
    // from mXLawStart[k]), each link's share slot (mXPos), ends, marks of the links that
    // broke in this pass, shares and incidence
    std::int32_t* mXPerm = nullptr;
    std::int32_t* mXPos = nullptr;
    std::int32_t* mXA = nullptr;
    std::int32_t* mXB = nullptr;
    std::int32_t* mXBroke = nullptr;
    Real* mXScratch[Dim] = {};
    linkkernel::Incidence mXInc;
    int mXLawStart[int(LawKind::Count) + 1] = {};
    int mXHinges = 0;
    bool mXValid = false;
    Table* mTables = nullptr;
    int mNumTables = 0;
    Interactor* mInter = nullptr;
    int mNumInter = 0;
    std::int32_t* mPool = nullptr; // the interactors' mass lists
    int mNumPool = 0;
    std::uint32_t mRng = 0x1234567u; // ambient noise (deterministic)
    static constexpr int kBrokenQueue = 64;
    int mBroken[kBrokenQueue] = {};
    int mNumBroken = 0, mBrokenLost = 0;

    float mMin[Dim] = {};
    float mMax[Dim] = {};
};

} // namespace mss
