// MSSString, MSSMembrane: fast strings and membranes (plugins/engine/mss_string.hpp,
// mss_membrane.hpp), tuned in Hz and seconds or driven by per-step link coefficients,
// with any number of exciters and pickups at continuous positions.
//
// Inputs (mirror classes/MSSString.sc; the membrane's differ where marked):
//   MSSString                        MSSMembrane
//   0 numMasses        ir            0 width, 1 height          ir
//   1 loops            ir            2 loops                    ir
//   2 mode             ir            3 mode                     ir   0 physical (Hz, s), 1 per-step (K, D, K2, Dg)
//   3, 4 borders       ir            4..7 borders               ir   0 fixed, 1 open, 2 looped
//   5 numExciters      ir            8
//   6 numPickups       ir            9                               = number of outputs
//   7 stateBuf         ir            10                              -1: none
//   8..11 parameters   any rate      11..14                          freq, t60, inharm, hfLoss | k, d, k2, dg
//   then per exciter:  type (ir: 0 force, 1 position), signal, pos, gate       (membrane: signal, x, y, gate)
//   then per pickup:   type (ir: 0 position, 1 velocity), pos                  (membrane: x, y)
// Audio-rate inputs are read every sample; control-rate inputs are interpolated
// linearly across the block from their previous value; scalars hold.
//
// Real-time safety: one RTAlloc block made in the constructor (null-checked, sized from
// the init-time inputs), everything freed in the destructor, no allocation in the calc
// function or the unit command. The constructor writes the init sample (the pickups of
// the resting structure: 0). Nothing non-finite leaves the UGen: non-finite inputs are
// ignored (the previous value holds), and a structure that diverges anyway (per-step
// coefficients beyond stability) is muted and reported once with /mss_diverged; the
// unit command `reset` puts it back at rest and unmutes it.

#include "SC_PlugIn.hpp"
#include "mss_membrane.hpp"
#include "mss_regular_coeffs.hpp"
#include "mss_string.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>

static InterfaceTable* ft;

#include "mss_unit_base.hpp"

// The kernels' instruction set, chosen once when the plugin loads: regular::bestIsa (AVX-512
// on cores where it costs no clock, else AVX2, else SSE2; short strings keep AVX2,
// regular::bestStringIsa), or MSS_ISA=sse2|avx2|avx512 from the server's environment for
// every structure. All give the same samples. Read-only after.
static mss::regular::Isa gIsa = mss::regular::Isa::Sse2;
static bool gIsaForced = false; // MSS_ISA given: every structure uses it

namespace mss {
namespace regular {

constexpr double kMaxMasses = 16777216.0; // far beyond any real-time memory pool
constexpr float kStateTime = 0.1f;        // seconds: smoothing of the amplitude written to stateBuf
constexpr double kFloatMax = double(std::numeric_limits<float>::max());

template <int Dim> struct Layout;
template <> struct Layout<1> {
    static constexpr const char* name = "MSSString";
    enum { Size0 = 0, Loops = 1, Mode = 2, Border0 = 3, NumEx = 5, NumPk = 6, StateBuf = 7, Param0 = 8, First = 12 };
    static constexpr int kBorders = 2, kExInputs = 4, kPkInputs = 2;
};
template <> struct Layout<2> {
    static constexpr const char* name = "MSSMembrane";
    enum { Size0 = 0, Loops = 2, Mode = 3, Border0 = 4, NumEx = 8, NumPk = 9, StateBuf = 10, Param0 = 11, First = 15 };
    static constexpr int kBorders = 4, kExInputs = 5, kPkInputs = 3;
};

template <int Dim> class RegularUnit : public unit::UnitBase {
    using L = Layout<Dim>;
    using Model = typename std::conditional<Dim == 1, StringModel, MembraneModel>::type;

public:
    RegularUnit(): UnitBase(Layout<Dim>::name) {
        mMemory = nullptr;
        mModel = nullptr;
        mTuner = nullptr;
        mWarnedClamp = false;
        mWarnedShare = false;
        mNumEx = mNumPk = 0;
        if (!setUp()) {
            mModel = nullptr;
            failed();
            return;
        }
        mCalcFunc = make_calc_function<RegularUnit, &RegularUnit::next>();
        silence(1); // the init sample: the pickups of the structure at rest
    }

    ~RegularUnit() {
        if (mMemory)
            RTFree(mWorld, mMemory);
    }

    // /u_cmd nodeID ugenIndex "reset": every mass back at rest; ends a divergence mute.
    void reset() {
        if (!mModel)
            return;
        mModel->clear();
        if (mAmp)
            for (int i = 0; i < mNumMasses; ++i)
                mAmp[i] = 0.0;
        mDivergence.recovered();
    }

private:
    // ---- construction ----

    bool fail(const char* what) { return MSS_UNIT_FAIL(L::name, "%s", what); }

    bool setUp() {
        if (!unit::checkDeclaration<L::First>(this, L::name, [](const float* in) {
                return ports::regular({ L::First, L::NumEx, L::NumPk, L::kExInputs, L::kPkInputs, kMaxExciters,
                                        kMaxPickups }, in);
            }))
            return false;
        // sizes
        int size[2] = { 1, 1 };
        double total = 1.0;
        for (int k = 0; k < Dim; ++k) {
            float v = in0(L::Size0 + k);
            if (!unit::integerInput(L::name, Dim == 1 ? "numMasses" : (k == 0 ? "width" : "height"), v, 2,
                                    int(kMaxMasses), size[k]))
                return false;
            total *= double(v);
        }
        if (total > kMaxMasses)
            return MSS_UNIT_FAIL(L::name, "%.0f masses is more than any real-time memory can hold", total);
        mNumMasses = int(total);
        if (!unit::loopsInput(L::name, in0(L::Loops), mLoops))
            return false;
        float mode = in0(L::Mode);
        if (mode != 0.f && mode != 1.f)
            return fail("mode must be 0 (physical units) or 1 (per-step coefficients)");
        mPhysical = mode == 0.f;
        Border borders[4];
        for (int k = 0; k < L::kBorders; ++k)
            if (!borderFromFloat(in0(L::Border0 + k), borders[k]))
                return fail("a border must be 0 (fixed), 1 (open) or 2 (looped)");
        Axis axes[2];
        for (int k = 0; k < Dim; ++k) {
            axes[k].n = size[k];
            axes[k].lo = borders[2 * k];
            axes[k].hi = borders[2 * k + 1];
            if (!axes[k].valid())
                return fail("a looped border must be looped at both ends of its axis");
        }
        if (!unit::integerInput(L::name, "numExciters", in0(L::NumEx), 0, kMaxExciters, mNumEx)
            || !unit::integerInput(L::name, "numPickups", in0(L::NumPk), 1, kMaxPickups, mNumPk))
            return false;
        for (int e = 0; e < mNumEx; ++e) {
            float t = in0(exInput(e, 0));
            if (t != 0.f && t != 1.f)
                return fail("an exciter type must be 0 (force) or 1 (position)");
        }
        for (int p = 0; p < mNumPk; ++p) {
            float t = in0(pkInput(p, 0));
            if (t != 0.f && t != 1.f)
                return fail("a pickup type must be 0 (position) or 1 (velocity)");
        }

        // memory: one block
        const std::size_t modelBytes =
            Dim == 1 ? StringModel::bytesNeeded(size[0]) : MembraneModel::bytesNeeded(size[0], size[1]);
        const std::size_t tunerBytes = mPhysical ? Tuner::bytesNeeded(axes, Dim) : 0;
        const std::size_t block = std::size_t(bufferSize());
        const int nIn = int(numInputs());
        mStateBuf.bind(this, in0(L::StateBuf));
        const bool state = mStateBuf.given();
        const std::size_t bytes = sizeof(Model) + sizeof(Tuner) + 8 * Arena::kAlign + modelBytes + tunerBytes
            + sizeof(StepCoeffs) * (block + 1) + sizeof(float) * std::size_t(nIn) * (block + 1)
            + sizeof(Exciter) * std::size_t(mNumEx + 1) + sizeof(Pickup) * std::size_t(mNumPk)
            + (state ? 2 * sizeof(double) * std::size_t(mNumMasses) : 0);
        if (modelBytes == 0)
            return fail("invalid size");
        mMemory = RTAlloc(mWorld, bytes);
        if (!mMemory)
            return MSS_UNIT_FAIL(L::name, "not enough real-time memory for %d masses (%.1f KB needed); raise "
                                 "ServerOptions.memSize", mNumMasses, double(bytes) / 1024.0);
        Arena arena = alignedArena(mMemory, bytes);
        void* modelSpace = arena.take<Model>(1);
        void* tunerSpace = arena.take<Tuner>(1);
        void* modelMem = arena.take<char>(modelBytes);
        void* tunerMem = mPhysical ? arena.take<char>(tunerBytes) : nullptr;
        StepCoeffs* coeffs = arena.take<StepCoeffs>(block + 1);
        mRamp = arena.take<float>(std::size_t(nIn) * (block + 1));
        mEx = arena.take<Exciter>(std::size_t(mNumEx + 1));
        mPk = arena.take<Pickup>(std::size_t(mNumPk));
        mAmp = state ? arena.take<double>(2 * std::size_t(mNumMasses)) : nullptr;
        if (arena.overflowed() || !modelSpace || !tunerSpace || !modelMem || !coeffs || !mRamp || !mEx || !mPk)
            return fail("internal error: memory layout");
        mModel = new (modelSpace) Model();
        bool ok;
        if constexpr (Dim == 1)
            ok = mModel->init(modelMem, modelBytes, size[0], borders[0], borders[1],
                              gIsaForced ? gIsa : bestStringIsa(gIsa, size[0]));
        else
            ok = mModel->init(modelMem, modelBytes, size[0], size[1], borders, gIsa);
        if (!ok)
            return fail("internal error: model layout");
        if (mPhysical) {
            mTuner = new (tunerSpace) Tuner();
            if (!mTuner->init(tunerMem, tunerBytes, axes, Dim, double(sampleRate()) * double(mLoops)))
                return fail("internal error: tuner layout");
        }
        for (int e = 0; e < mNumEx; ++e)
            new (mEx + e) Exciter();
        for (int p = 0; p < mNumPk; ++p)
            new (mPk + p) Pickup();
        if (mAmp)
            for (int i = 0; i < 2 * mNumMasses; ++i)
                mAmp[i] = 0.0;
        // control-rate inputs start their first ramp from their current value
        float* last = mRamp + std::size_t(nIn) * block;
        for (int i = 0; i < nIn; ++i)
            last[i] = finiteOr(inputValue(i), 0.f);
        const float initial[4] = { last[L::Param0], last[L::Param0 + 1], last[L::Param0 + 2], last[L::Param0 + 3] };
        mCoeffs.init(coeffs, mTuner, initial); // (mTuner: null in the per-step mode)
        return true;
    }

    int exInput(int e, int k) const { return L::First + e * L::kExInputs + k; }
    int pkInput(int p, int k) const { return L::First + mNumEx * L::kExInputs + p * L::kPkInputs + k; }

    // ---- running ----

    // Input i's current scalar value (a T60 of +inf: undamped, CoeffBlock::input).
    float inputValue(int i) const {
        return i >= L::Param0 && i < L::Param0 + 4 ? CoeffBlock::input(mPhysical, i - L::Param0, in0(i)) : in0(i);
    }

    // Input i as a signal for this block: audio rate as is, control rate ramped.
    Signal signalOf(int i, int nSamples) {
        const std::size_t block = std::size_t(bufferSize());
        float* last = mRamp + std::size_t(numInputs()) * block;
        if (isAudioRateIn(i))
            return { in(i), 1 };
        if (isControlRateIn(i) && nSamples > 1) {
            float to = inputValue(i);
            return unit::rampedSignal(mRamp + std::size_t(i) * block, last[i], finite(to) ? to : last[i], nSamples);
        }
        float v = inputValue(i);
        if (finite(v))
            last[i] = v;
        return { last + i, 0 };
    }

    // The per-sample coefficients of this block (mss_regular_coeffs.hpp).
    CoeffSignal coefficients(int nSamples) {
        Signal p[4];
        bool audio = false;
        for (int k = 0; k < 4; ++k) {
            p[k] = signalOf(L::Param0 + k, nSamples);
            audio = audio || isAudioRateIn(L::Param0 + k);
        }
        const CoeffSignal c = mCoeffs.block(p, audio, nSamples);
        warnIfClamped();
        return c;
    }

    // Once per synth each: a freq above the limit (it plays the limit, which includes the
    // damping: the number MSSString.maxFreq / MSSMembrane.maxFreq give), and an hfLoss
    // the link dampers cannot carry (the rest goes to ground damping; freq and T60 exact).
    void warnIfClamped() {
        if (!mPhysical)
            return;
        const float freq = mCoeffs.param(0), hfLoss = mCoeffs.param(3);
        const double t60 = double(mCoeffs.param(1));
        if (mTuner->clamped()) {
            if (mWarnedClamp)
                return;
            mWarnedClamp = true;
            Print("%s: freq %g Hz is above the highest stable fundamental of this structure with T60 %g s at "
                  "this inharmonicity and loops; it plays that, %g Hz, with that T60 and all of its loss as ground "
                  "damping. Raise loops, or use fewer masses\n",
                  L::name, double(freq), t60, mTuner->maxFreq(t60));
            return;
        }
        const double asked = double(hfLoss) < 1.0 ? double(hfLoss) : 1.0;
        if (!mWarnedShare && mTuner->linkShare() < asked - 1e-3) {
            mWarnedShare = true;
            Print("%s: hfLoss %g is more link damping than this structure can carry stably at %g Hz with T60 %g s; "
                  "it plays hfLoss %g, the rest as ground damping (freq and T60 stay exact)\n",
                  L::name, double(hfLoss), double(freq), t60, mTuner->linkShare());
        }
    }

    void next(int nSamples) {
        unit::DenormalGuard flushDenormals;
        if (mDivergence.muted()) {
            silence(nSamples);
            return;
        }
        CoeffSignal c = coefficients(nSamples);
        for (int e = 0; e < mNumEx; ++e) {
            Exciter& x = mEx[e];
            x.position = in0(exInput(e, 0)) == 1.f;
            x.signal = signalOf(exInput(e, 1), nSamples);
            for (int k = 0; k < Dim; ++k)
                x.pos[k] = signalOf(exInput(e, 2 + k), nSamples);
            x.gate = signalOf(exInput(e, 2 + Dim), nSamples);
        }
        for (int p = 0; p < mNumPk; ++p) {
            Pickup& q = mPk[p];
            q.velocity = in0(pkInput(p, 0)) == 1.f;
            for (int k = 0; k < Dim; ++k)
                q.pos[k] = signalOf(pkInput(p, 1 + k), nSamples);
            q.out = out(p);
        }
        const bool amplitude = mAmp && stateChannels() >= 2;
        if (amplitude) {
            // sample by sample, summing every mass's squared displacement (in double: the
            // square of a float beyond 1.8e19 overflows float)
            double* acc = mAmp + mNumMasses;
            for (int i = 0; i < mNumMasses; ++i)
                acc[i] = 0.0;
            for (int s = 0; s < nSamples; ++s) {
                CoeffSignal cs { c.data + std::ptrdiff_t(s) * c.stride, 0 };
                mModel->process(1, mLoops, cs, mEx, mNumEx, mPk, mNumPk);
                accumulateSquares(acc);
                // the block's signals move on by one sample (they are set again next block)
                for (int e = 0; e < mNumEx; ++e) {
                    advance(mEx[e].signal);
                    advance(mEx[e].gate);
                    for (int k = 0; k < Dim; ++k)
                        advance(mEx[e].pos[k]);
                }
                for (int p = 0; p < mNumPk; ++p) {
                    ++mPk[p].out;
                    for (int k = 0; k < Dim; ++k)
                        advance(mPk[p].pos[k]);
                }
            }
        } else {
            mModel->process(nSamples, mLoops, c, mEx, mNumEx, mPk, mNumPk);
        }
        if (!unit::outputsFinite(this, nSamples) || !mModel->isFinite()) {
            mDivergence.diverged(this, L::name, 1.f, true,
                                 "Lower k, d or k2 (per-step coefficients beyond stability), then send 'reset'",
                                 nSamples);
            return;
        }
        if (mAmp)
            writeState(nSamples, amplitude);
    }

    static void advance(Signal& s) { s.data += s.stride; }

    void accumulateSquares(double* acc) {
        if constexpr (Dim == 1) {
            const float* x = mModel->positions();
            for (int i = 0; i < mNumMasses; ++i)
                acc[i] += double(x[i]) * double(x[i]);
        } else {
            const int w = mModel->width();
            for (int j = 0; j < mModel->height(); ++j)
                for (int i = 0; i < w; ++i) {
                    const double x = mModel->position(i, j);
                    acc[j * w + i] += x * x;
                }
        }
    }

    SndBuf* stateBuffer() { return mStateBuf.find(this); }

    int stateChannels() {
        SndBuf* b = stateBuffer();
        return b && b->data && b->frames >= mNumMasses ? b->channels : 0;
    }

    // Channel 0: every mass's position at the block's end; channel 1 (if the buffer has
    // it): its RMS displacement, smoothed over about kStateTime seconds. Both finite, as
    // the outputs (the state is, the RMS is at most the largest position: in double, a
    // mean of squares up to 1.2e77).
    void writeState(int nSamples, bool amplitude) {
        SndBuf* b = stateBuffer();
        if (!b)
            return;
        LOCK_SNDBUF(b);
        if (!b->data || b->frames < mNumMasses || b->channels < 1)
            return;
        const int ch = b->channels;
        amplitude = amplitude && ch >= 2; // the Buffer as it is now, under its lock
        float* data = b->data;
        const double a = 1.0 - std::exp(-double(nSamples) / (double(kStateTime) * sampleRate()));
        for (int m = 0; m < mNumMasses; ++m) {
            float x;
            if constexpr (Dim == 1)
                x = mModel->position(m);
            else
                x = mModel->position(m % mModel->width(), m / mModel->width());
            data[std::size_t(m) * ch] = x;
            if (amplitude) {
                const double ms = mAmp[mNumMasses + m] / double(nSamples);
                mAmp[m] += (ms - mAmp[m]) * a;
                data[std::size_t(m) * ch + 1] = float(std::min(std::sqrt(mAmp[m]), kFloatMax));
            }
        }
    }

    void* mMemory;
    Model* mModel;
    Tuner* mTuner;
    CoeffBlock mCoeffs; // the link coefficients, block by block
    float* mRamp; // numInputs ramps of bufferSize, then the last value of every input
    Exciter* mEx;
    Pickup* mPk;
    double* mAmp; // smoothed mean squares, then this block's sums (stateBuf only)
    unit::BoundBuffer mStateBuf;
    int mNumMasses;
    int mNumEx, mNumPk;
    int mLoops;
    bool mPhysical;
    bool mWarnedClamp;
    bool mWarnedShare;
};

template <int Dim> void resetCommand(Unit* unit, sc_msg_iter*) { static_cast<RegularUnit<Dim>*>(unit)->reset(); }

template <int Dim> void registerRegular() {
    registerUnit<RegularUnit<Dim>>(ft, Layout<Dim>::name, true);
    DefineUnitCmd(Layout<Dim>::name, "reset", &resetCommand<Dim>);
}

} // namespace regular
} // namespace mss

PluginLoad(MSSStringUGens) {
    ft = inTable;
    using mss::regular::Isa;
    gIsa = mss::regular::bestIsa();
    if (const char* want = getenv("MSS_ISA")) {
        Isa isa = gIsa;
        if (!strcmp(want, "sse2"))
            isa = Isa::Sse2;
        else if (!strcmp(want, "avx2"))
            isa = Isa::Avx2;
        else if (!strcmp(want, "avx512"))
            isa = Isa::Avx512;
        if (mss::regular::isaSupported(isa)) {
            gIsa = isa;
            gIsaForced = true;
        }
    }
    mss::regular::registerRegular<1>();
    mss::regular::registerRegular<2>();
}
