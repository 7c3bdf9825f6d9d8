// MSS engine: the link coefficients of a regular structure (MSSString, MSSMembrane) for
// each sample of a block, from its four parameters: physical (freq in Hz, T60 in s,
// inharmonicity, hfLoss: tuned by a Tuner) or per-step (k, d, k2, dg as they are).
// Audio-rate parameters give coefficients per sample; control-rate and held ones give the
// coefficients of the block's last value, ramped linearly from the previous block's. A
// non-finite parameter value is ignored (the last finite one holds), except a T60 of +inf
// in the physical mode: undamped (t60Input, mss_regular.hpp). The inharmonicity
// (the Tuner's eigen data) follows once per block, from the block's last value.
#pragma once

#include "mss_regular.hpp"

#include <cstddef>

namespace mss {
namespace regular {

class CoeffBlock {
public:
    // storage: room for a block's coefficients (bufferSize + 1); tuner: the physical
    // mode's (null: per-step); initial: the parameters' first values (a non-finite one
    // reads as 0, except a T60 of +inf in the physical mode: undamped).
    void init(StepCoeffs* storage, Tuner* tuner, const float (&initial)[4]) {
        mCoeffs = storage;
        mTuner = tuner;
        for (int k = 0; k < 4; ++k)
            mParam[k] = finiteOr(input(k, initial[k]), 0.f);
        if (mTuner)
            mTuner->setInharm(double(mParam[2]));
        mLast = coefficientsFor(mParam[0], mParam[1], mParam[2], mParam[3]);
    }

    // This block's coefficients, from the four parameter signals (audio: one of them is
    // audio rate). Valid until the next block.
    CoeffSignal block(const Signal (&p)[4], bool audio, int nSamples) {
        auto value = [&](int k, int s) {
            const float v = input(k, p[k].data[std::ptrdiff_t(s) * p[k].stride]);
            if (finite(v))
                mParam[k] = v; // a non-finite value: the last finite one holds
            return mParam[k];
        };
        if (mTuner) // inharmonicity: once per block (its eigen data), from the block's last value
            mTuner->setInharm(double(value(2, nSamples - 1)));
        if (audio) {
            for (int s = 0; s < nSamples; ++s)
                mCoeffs[s] = coefficientsFor(value(0, s), value(1, s), value(2, s), value(3, s));
            mLast = mCoeffs[nSamples - 1];
            return { mCoeffs, 1 };
        }
        // control rate and scalars: coefficients at the block's end, ramped from the last
        const int e = nSamples - 1;
        const StepCoeffs to = coefficientsFor(value(0, e), value(1, e), value(2, e), value(3, e));
        const StepCoeffs from = mLast;
        mLast = to;
        if (from.k == to.k && from.d == to.d && from.k2 == to.k2 && from.dg == to.dg) {
            mCoeffs[0] = to;
            return { mCoeffs, 0 };
        }
        for (int s = 0; s < nSamples; ++s) {
            const float t = float(s + 1) / float(nSamples);
            StepCoeffs& c = mCoeffs[s];
            c.k = from.k + (to.k - from.k) * t;
            c.d = from.d + (to.d - from.d) * t;
            c.k2 = from.k2 + (to.k2 - from.k2) * t;
            c.dg = from.dg + (to.dg - from.dg) * t;
        }
        mCoeffs[nSamples - 1] = to;
        return { mCoeffs, 1 };
    }

    // The parameters as they hold now (the last finite values; an undamped T60: kUndampedT60).
    float param(int k) const { return mParam[k]; }

    // Parameter k's value v as this block reads it: in the physical mode a T60 (k = 1) of
    // +inf is undamped (kUndampedT60); anything else as it is. The unit applies the same
    // to a parameter input before it holds or ramps it (physical: whether a Tuner is used).
    static float input(bool physical, int k, float v) { return physical && k == 1 ? t60Input(v) : v; }

private:
    float input(int k, float v) const { return input(mTuner != nullptr, k, v); }

    StepCoeffs coefficientsFor(float p0, float p1, float p2, float p3) const {
        if (mTuner)
            return mTuner->coeffs(double(p0), double(p1), double(p3));
        StepCoeffs c;
        c.k = p0;
        c.d = p1;
        c.k2 = p2;
        c.dg = p3;
        return c;
    }

    StepCoeffs* mCoeffs = nullptr;
    Tuner* mTuner = nullptr;
    StepCoeffs mLast;
    float mParam[4] = {};
};

} // namespace regular
} // namespace mss
