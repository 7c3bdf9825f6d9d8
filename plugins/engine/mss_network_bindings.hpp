// MSS engine, the generic network's third part: its BINDINGS (see mss_network.hpp).
//
// NetworkBindings<Dim, Real> connects the network to the host's signals: input bindings
// (inPos / inForce: an inlet's signal times a gain sets a mass's position or adds to its
// force, before each step), output bindings (outPos / outSpeed / outSpeedNorm: the sum of
// the bound masses' quantities times their gains, after the step) and named parameters
// whose bindings drive element fields (field := factor * parameter, the Field
// vocabulary below), applied when a parameter's value changes. Bindings are kept in
// pmpd's evaluation order, so summed inputs and outputs round exactly as in pmpd.
// deletionBlocker() says which binding stops a deletion; the rest of this part follows
// the elements when a deletion moves them.
#pragma once

#include "mss_base.hpp"
#include "mss_network_links.hpp"

#include <cstddef>

namespace mss {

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

inline bool isMassField(Field f) { return f <= Field::MassDEnvOffset; }
inline bool isLinkField(Field f) { return f >= Field::LinkK && f <= Field::LinkL; }
inline bool isNLField(Field f) { return f >= Field::NLK && f <= Field::NLLMax; }
inline bool isXField(Field f) { return f >= Field::XK && f <= Field::XP1; }

template <int Dim, typename Real = float> class NetworkBindings : public LinkTable<Dim, Real> {
    using Base = LinkTable<Dim, Real>;

protected:
    // the parts below, by name (members of a dependent base need a using-declaration)
    using Base::mCap; using Base::mDOff; using Base::mF; using Base::mLA; using Base::mLB; using Base::mLD;
    using Base::mLK; using Base::mLL0; using Base::mNA; using Base::mNB; using Base::mND; using Base::mNK;
    using Base::mNL0; using Base::mNLMax; using Base::mNLMin; using Base::mNPow; using Base::mNumPool;
    using Base::mPool; using Base::mV; using Base::mX; using Base::mXL; using Base::speedNorm;

public:
    using Base::setDEnv; using Base::setMass; using Base::validLink; using Base::validMass; using Base::validNL;
    using Base::validXLink; using Base::xlinkTouches;
    int numInBindings() const { return mNumIn; }
    int numOutBindings() const { return mNumOut; }
    int numParamBindings() const { return mNumParamBindings; }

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

    const InBinding& inBinding(int k) const { return mIn[k]; }
    const OutBinding& outBinding(int k) const { return mOut[k]; }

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

    // Parameter bindings of fields first..last on element `from` now drive element `to`.
    void remapParams(Field first, Field last, int from, int to) {
        if (from == to)
            return;
        for (int k = 0; k < mNumParamBindings; ++k)
            if (mParamBinding[k].field >= first && mParamBinding[k].field <= last && mParamBinding[k].index == from)
                mParamBinding[k].index = to;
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

protected:
    template <typename T, typename Key> static void insertSorted(T* list, int& count, const T& e, Key key) {
        int pos = count;
        while (pos > 0 && key(list[pos - 1]) > key(e)) {
            list[pos] = list[pos - 1];
            --pos;
        }
        list[pos] = e;
        ++count;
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

    // A link of `tier` moved from slot `from` to `to`: the parameter bindings follow it.
    void remapTier(LinkTier tier, int from, int to) {
        if (tier == LinkTier::Links)
            remapParams(Field::LinkK, Field::LinkL, from, to);
        else if (tier == LinkTier::NLLinks)
            remapParams(Field::NLK, Field::NLLMax, from, to);
        else
            remapParams(Field::XK, Field::XP1, from, to);
    }

    // Xlink i was deleted: the parameter bindings of its fields go, those of the xlinks
    // after it follow them.
    void dropXLinkParams(int i) {
        int kept = 0;
        for (int k = 0; k < mNumParamBindings; ++k) {
            ParamBinding b = mParamBinding[k];
            if (isXField(b.field) && b.index == i)
                continue;
            if (isXField(b.field) && b.index > i)
                --b.index;
            mParamBinding[kept++] = b;
        }
        mNumParamBindings = kept;
    }

    // Mass m is going: the bindings that name a mass after it follow it (deletionBlocker
    // refuses the deletion of a mass a binding names).
    void shiftBoundMasses(int m) {
        auto shifted = [m](int q) { return q > m ? q - 1 : q; };
        for (int k = 0; k < mNumIn; ++k)
            mIn[k].mass = shifted(mIn[k].mass);
        for (int k = 0; k < mNumOut; ++k)
            mOut[k].mass = shifted(mOut[k].mass);
        for (int k = 0; k < mNumParamBindings; ++k)
            if (isMassField(mParamBinding[k].field))
                mParamBinding[k].index = shifted(mParamBinding[k].index);
    }

    // The bindings' arrays (Network's layout: after the NLlinks).
    template <typename A> void carveBindings(A& arena, const Capacity& cap) {
        mIn = arena.template take<InBinding>(static_cast<std::size_t>(cap.inBindings));
        mOut = arena.template take<OutBinding>(static_cast<std::size_t>(cap.outBindings));
        mParam = arena.template take<float>(static_cast<std::size_t>(cap.params));
        mParamBinding = arena.template take<ParamBinding>(static_cast<std::size_t>(cap.paramBindings));
    }

    // pmpd's reset, for the bindings: none left, every parameter 0.
    void clearBindings() {
        mNumIn = mNumOut = mNumParamBindings = 0;
        for (int p = 0; p < mCap.params; ++p)
            mParam[p] = 0.f;
    }

    int mNumIn = 0, mNumOut = 0, mNumParamBindings = 0;
    InBinding* mIn = nullptr;
    OutBinding* mOut = nullptr;
    float* mParam = nullptr;
    ParamBinding* mParamBinding = nullptr;
};

} // namespace mss
