// pmpd's clock for the control-rate networks (MSS1D/2D/3D.kr with a trigger): a pmpd object
// steps once per bang (a [metro] drives it); such a UGen steps once per trigger instead of
// once per control block. A trigger is a rise of the input from <= 0 (or NaN) to > 0, as
// SuperCollider's triggers. At most one step per control block: several rises within one
// block (an audio-rate trigger faster than the control rate) make one step. Without a
// trigger input: every block steps, as before. Free of SuperCollider (tests drive it).
#pragma once

namespace mss::unit {

class StepClock {
public:
    // The steps (sub-step loops) for this block: `loops` when trig[0 .. n) rises (once at
    // most), else 0. trig null: no trigger input, every block steps.
    int loops(const float* trig, int n, int loops) {
        if (!trig)
            return loops;
        bool rose = false;
        for (int s = 0; s < n; ++s) {
            const bool high = trig[s] > 0.f; // NaN: low
            rose = rose || (high && !mHigh);
            mHigh = high;
        }
        return rose ? loops : 0;
    }

private:
    bool mHigh = false; // a trigger high from the start steps at the first block
};

} // namespace mss::unit
