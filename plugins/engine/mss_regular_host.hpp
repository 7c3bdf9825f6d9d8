// MSS engine: the host side of the regular UGens (MSSString, MSSMembrane), what their
// wrapper decides without the server: their input layout (InputLayout<Dim>), the shape
// read from their init-time inputs and checked (readShape: every refusal's message, in the
// order the UGen checks them), and RegularHost<Dim>, which lays out one block of memory for a
// structure of the given shape (the model, its tuner in the physical mode, the link
// coefficients of a block, the inputs' ramps, the exciters and pickups, and the state
// writer's sums), builds the parts in the block the UGen took, runs a block (the model's
// own loop sums the squares when the state Buffer wants the amplitude), and writes the
// state (every mass's position, and its RMS displacement smoothed over about kStateTime
// seconds).
//
// Plain C++17, no SuperCollider include, no allocation: the UGens and the tests drive it.
#pragma once

#include "mss_arena.hpp"
#include "mss_membrane.hpp"
#include "mss_regular_coeffs.hpp"
#include "mss_string.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <new>
#include <type_traits>

namespace mss {
namespace regular {

constexpr double kMaxMasses = 16777216.0; // far beyond any real-time memory pool
constexpr float kStateTime = 0.1f;        // seconds: smoothing of the amplitude written to stateBuf

// What the UGen read from its init-time inputs.
struct RegularShape {
    int size[2] = { 1, 1 };   // masses along each axis (the string's: size[0])
    Border borders[4] = {};   // lo, hi of each axis
    bool physical = true;     // physical units (a Tuner) or per-step coefficients
    int loops = 1;
    int numEx = 0, numPk = 0;
    int numInputs = 0;        // every input of the UGen (each has a ramp)
    int bufferSize = 1;
    bool state = false;       // a state Buffer: room for the amplitude's sums

    int numMasses() const { return size[0] * size[1]; }
};

// The axes of a shape of `dim` axes; false (err) when a looped border is not looped at
// both ends of its axis.
inline bool axesOf(const RegularShape& s, int dim, Axis* axes, Error& err) {
    for (int k = 0; k < dim; ++k) {
        axes[k].n = s.size[k];
        axes[k].lo = s.borders[2 * k];
        axes[k].hi = s.borders[2 * k + 1];
        if (!axes[k].valid())
            return err.fail("a looped border must be looped at both ends of its axis");
    }
    return true;
}

// The inputs of MSSString (Dim 1) and MSSMembrane (Dim 2): plugins/common/mss_ports.hpp's
// regular() reads the same layout (mirrored in classes/MSSString.sc). Exciter e's input k
// from First, then pickup p's input k (exciterInput, pickupInput).
template <int Dim> struct InputLayout;
template <> struct InputLayout<1> {
    static constexpr const char* name = "MSSString";
    enum { Size0 = 0, Loops = 1, Mode = 2, Border0 = 3, NumEx = 5, NumPk = 6, StateBuf = 7, Param0 = 8, First = 12 };
    static constexpr int kBorders = 2, kExInputs = 4, kPkInputs = 2;
};
template <> struct InputLayout<2> {
    static constexpr const char* name = "MSSMembrane";
    enum { Size0 = 0, Loops = 2, Mode = 3, Border0 = 4, NumEx = 8, NumPk = 9, StateBuf = 10, Param0 = 11, First = 15 };
    static constexpr int kBorders = 4, kExInputs = 5, kPkInputs = 3;
};
template <int Dim> constexpr int exciterInput(int e, int k) {
    return InputLayout<Dim>::First + e * InputLayout<Dim>::kExInputs + k;
}
template <int Dim> constexpr int pickupInput(int numEx, int p, int k) {
    return exciterInput<Dim>(numEx, 0) + p * InputLayout<Dim>::kPkInputs + k;
}

// The shape from the UGen's init-time inputs (input(i): input i's value), checked in this
// order: the size (whole numbers from 2, at most kMaxMasses masses in all), loops, the
// mode (0 physical, 1 per-step), the borders (0 fixed, 1 open, 2 looped; a looped border
// at both ends of its axis), the counts of exciters and pickups and their types. The
// state, numInputs and bufferSize are the UGen's to set. False: err says what.
template <int Dim, typename In> bool readShape(In&& input, RegularShape& s, Error& err) {
    using L = InputLayout<Dim>;
    double total = 1.0;
    for (int k = 0; k < Dim; ++k) {
        const float v = input(L::Size0 + k);
        if (!wholeInput(Dim == 1 ? "numMasses" : (k == 0 ? "width" : "height"), v, 2, int(kMaxMasses), s.size[k], err))
            return false;
        total *= double(v);
    }
    if (total > kMaxMasses)
        return err.fail("%.0f masses is more than any real-time memory can hold", total);
    if (!loopsInput(input(L::Loops), s.loops, err))
        return false;
    const float mode = input(L::Mode);
    if (mode != 0.f && mode != 1.f)
        return err.fail("mode must be 0 (physical units) or 1 (per-step coefficients)");
    s.physical = mode == 0.f;
    for (int k = 0; k < L::kBorders; ++k)
        if (!borderFromFloat(input(L::Border0 + k), s.borders[k]))
            return err.fail("a border must be 0 (fixed), 1 (open) or 2 (looped)");
    Axis axes[2];
    if (!axesOf(s, Dim, axes, err))
        return false;
    if (!wholeInput("numExciters", input(L::NumEx), 0, kMaxExciters, s.numEx, err)
        || !wholeInput("numPickups", input(L::NumPk), 1, kMaxPickups, s.numPk, err))
        return false;
    for (int e = 0; e < s.numEx; ++e)
        if (input(exciterInput<Dim>(e, 0)) != 0.f && input(exciterInput<Dim>(e, 0)) != 1.f)
            return err.fail("an exciter type must be 0 (force) or 1 (position)");
    for (int p = 0; p < s.numPk; ++p)
        if (input(pickupInput<Dim>(s.numEx, p, 0)) != 0.f && input(pickupInput<Dim>(s.numEx, p, 0)) != 1.f)
            return err.fail("a pickup type must be 0 (position) or 1 (velocity)");
    return true;
}

template <int Dim> class RegularHost {
public:
    using Model = typename std::conditional<Dim == 1, StringModel, MembraneModel>::type;

    // The memory a structure of this shape needs (0 with err: an invalid size).
    std::size_t plan(const RegularShape& s, Error& err) {
        mShape = s;
        if (!axesOf(s, Dim, mAxes, err))
            return 0;
        mModelBytes = Dim == 1 ? StringModel::bytesNeeded(s.size[0]) : MembraneModel::bytesNeeded(s.size[0], s.size[1]);
        mTunerBytes = s.physical ? Tuner::bytesNeeded(mAxes, Dim) : 0;
        if (mModelBytes == 0) {
            err.fail("invalid size");
            return 0;
        }
        const std::size_t block = std::size_t(s.bufferSize);
        return sizeof(Model) + sizeof(Tuner) + 8 * Arena::kAlign + mModelBytes + mTunerBytes
            + sizeof(StepCoeffs) * (block + 1) + sizeof(float) * std::size_t(s.numInputs) * (block + 1)
            + sizeof(Exciter) * std::size_t(s.numEx + 1) + sizeof(Pickup) * std::size_t(s.numPk)
            + (s.state ? 2 * sizeof(double) * std::size_t(s.numMasses()) : 0);
    }

    // The parts in `memory` (what plan() said), the model at rest, its kernels' `isa`, the
    // tuner for `stepRate` steps a second (the sample rate times loops). input(i): every
    // input's current value (the ramps start there; param0: the first of the four
    // parameters). False (err) if the layout fails.
    template <typename Input>
    bool create(void* memory, std::size_t bytes, Isa isa, double stepRate, Input&& input, int param0, Error& err) {
        const RegularShape& s = mShape;
        const std::size_t block = std::size_t(s.bufferSize);
        Arena arena = alignedArena(memory, bytes);
        void* modelSpace = arena.take<Model>(1);
        void* tunerSpace = arena.take<Tuner>(1);
        void* modelMem = arena.take<char>(mModelBytes);
        void* tunerMem = s.physical ? arena.take<char>(mTunerBytes) : nullptr;
        StepCoeffs* coeffs = arena.take<StepCoeffs>(block + 1);
        ramp = arena.take<float>(std::size_t(s.numInputs) * (block + 1));
        ex = arena.take<Exciter>(std::size_t(s.numEx + 1));
        pk = arena.take<Pickup>(std::size_t(s.numPk));
        mAmp = s.state ? arena.take<double>(2 * std::size_t(s.numMasses())) : nullptr;
        if (!memory || arena.overflowed() || !modelSpace || !tunerSpace || !modelMem || !coeffs || !ramp || !ex || !pk)
            return err.fail("internal error: memory layout");
        model = new (modelSpace) Model();
        bool ok;
        if constexpr (Dim == 1)
            ok = model->init(modelMem, mModelBytes, s.size[0], s.borders[0], s.borders[1], isa);
        else
            ok = model->init(modelMem, mModelBytes, s.size[0], s.size[1], s.borders, isa);
        if (!ok)
            return err.fail("internal error: model layout");
        if (s.physical) {
            tuner = new (tunerSpace) Tuner();
            if (!tuner->init(tunerMem, mTunerBytes, mAxes, Dim, stepRate))
                return err.fail("internal error: tuner layout");
        }
        for (int e = 0; e < s.numEx; ++e)
            new (ex + e) Exciter();
        for (int p = 0; p < s.numPk; ++p)
            new (pk + p) Pickup();
        clearAmplitude();
        // control-rate inputs start their first ramp from their current value
        float* last = lastValues();
        for (int i = 0; i < s.numInputs; ++i)
            last[i] = finiteOr(input(i), 0.f);
        const float initial[4] = { last[param0], last[param0 + 1], last[param0 + 2], last[param0 + 3] };
        coefficients.init(coeffs, tuner, initial); // (tuner: null in the per-step mode)
        return true;
    }

    const RegularShape& shape() const { return mShape; }

    // What the physical mode's tuner made of the last block's parameters, to post (true),
    // once per synth each (warnedClamp, warnedShare): a freq above the limit (it plays the
    // limit, which includes the damping: the number MSSString.maxFreq / MSSMembrane.maxFreq
    // give), and an hfLoss the link dampers cannot carry (the rest goes to ground damping;
    // freq and T60 exact).
    bool clampNote(bool& warnedClamp, bool& warnedShare, Note& n) const {
        if (!mShape.physical)
            return false;
        const float freq = coefficients.param(0), hfLoss = coefficients.param(3);
        const double t60 = double(coefficients.param(1));
        if (tuner->clamped()) {
            if (warnedClamp)
                return false;
            warnedClamp = true;
            return n.set("freq %g Hz is above the highest stable fundamental of this structure with T60 %g s at this "
                         "inharmonicity and loops; it plays that, %g Hz, with that T60 and all of its loss as ground "
                         "damping. Raise loops, or use fewer masses", double(freq), t60, tuner->maxFreq(t60));
        }
        const double asked = double(hfLoss) < 1.0 ? double(hfLoss) : 1.0;
        if (warnedShare || tuner->linkShare() >= asked - 1e-3)
            return false;
        warnedShare = true;
        return n.set("hfLoss %g is more link damping than this structure can carry stably at %g Hz with T60 %g s; it "
                     "plays hfLoss %g, the rest as ground damping (freq and T60 stay exact)", double(hfLoss),
                     double(freq), t60, tuner->linkShare());
    }
    int numMasses() const { return mShape.numMasses(); }
    // The last value of every input (after their ramps).
    float* lastValues() const { return ramp + std::size_t(mShape.numInputs) * std::size_t(mShape.bufferSize); }
    float* rampOf(int input) const { return ramp + std::size_t(input) * std::size_t(mShape.bufferSize); }
    bool hasState() const { return mAmp != nullptr; }

    // Every mass at rest, the amplitude forgotten (the reset command).
    void reset() {
        model->clear();
        clearAmplitude();
    }

    // One block; with `amplitude`, the model's stepping loop also sums every mass's squared
    // displacement for the state writer. The exciters' and pickups' signals are set for
    // this block.
    void process(int nSamples, const CoeffSignal& c, bool amplitude) {
        double* sums = amplitude && mAmp ? mAmp + numMasses() : nullptr;
        if (sums)
            for (int i = 0; i < numMasses(); ++i)
                sums[i] = 0.0;
        model->process(nSamples, mShape.loops, c, ex, mShape.numEx, pk, mShape.numPk, sums);
    }

    // The state into a Buffer of `channels` interleaved channels (at least numMasses()
    // frames): channel 0 every mass's position at the block's end; channel 1 (amplitude,
    // with a second channel) its RMS displacement, smoothed over about kStateTime seconds.
    // Both finite, as the outputs (the state is, the RMS is at most the largest position:
    // in double, a mean of squares up to 1.2e77).
    void writeState(float* data, int channels, bool amplitude, int nSamples, double sampleRate) {
        constexpr double kFloatMax = double(std::numeric_limits<float>::max());
        amplitude = amplitude && channels >= 2 && mAmp;
        const int n = numMasses();
        const double a = 1.0 - std::exp(-double(nSamples) / (double(kStateTime) * sampleRate));
        for (int m = 0; m < n; ++m) {
            float x;
            if constexpr (Dim == 1)
                x = model->position(m);
            else
                x = model->position(m % model->width(), m / model->width());
            data[std::size_t(m) * channels] = x;
            if (amplitude) {
                const double ms = mAmp[n + m] / double(nSamples);
                mAmp[m] += (ms - mAmp[m]) * a;
                data[std::size_t(m) * channels + 1] = float(std::min(std::sqrt(mAmp[m]), kFloatMax));
            }
        }
    }

    Model* model = nullptr;
    Tuner* tuner = nullptr; // the physical mode's
    CoeffBlock coefficients;     // the link coefficients, block by block
    float* ramp = nullptr;  // numInputs ramps of bufferSize, then the last value of every input
    Exciter* ex = nullptr;
    Pickup* pk = nullptr;

private:
    void clearAmplitude() {
        if (mAmp)
            for (int i = 0; i < 2 * numMasses(); ++i)
                mAmp[i] = 0.0;
    }

    RegularShape mShape;
    Axis mAxes[2];
    std::size_t mModelBytes = 0, mTunerBytes = 0;
    double* mAmp = nullptr; // smoothed mean squares, then this block's sums (state only)
};

} // namespace regular
} // namespace mss
