// MSSString, MSSMembrane: fast strings and membranes (plugins/engine/mss_string.hpp,
// mss_membrane.hpp), tuned in Hz and seconds or driven by per-step link coefficients,
// with any number of exciters and pickups at continuous positions.
//
// Inputs: plugins/common/mss_ports.hpp (regular(); mirrored in classes/MSSString.sc).
// Audio-rate inputs are read every sample; control-rate inputs are interpolated
// linearly across the block from their previous value; scalars hold.
//
// The engine's regular host (mss_regular_host.hpp) holds the input layout, reads and
// checks the init-time inputs (readShape), sizes and builds the structure's parts, runs
// the amplitude block and writes the state; the kernels' instruction set is chosen by
// mss_regular.hpp (bestIsa, forcedIsa). The wrapper reads the inputs, takes the memory,
// posts, and mutes a divergence (mss_unit_base.hpp).
// Real-time safety: one RTAlloc block made in the constructor (null-checked, sized from
// the init-time inputs), everything freed in the destructor, no allocation in the calc
// function or the unit command. The constructor writes the init sample (the pickups of
// the resting structure: 0). Nothing non-finite leaves the UGen: non-finite inputs are
// ignored (the previous value holds), and a structure that diverges anyway (per-step
// coefficients beyond stability) is muted and reported once with /mss_diverged; the
// unit command `reset` puts it back at rest and unmutes it.

#include "SC_PlugIn.hpp"
#include "mss_regular_host.hpp"

#include <cstdlib>

static InterfaceTable* ft;

#include "mss_unit_base.hpp"

// The kernels' instruction set, chosen once when the plugin loads: regular::bestIsa (AVX-512
// on cores where it costs no clock, else AVX2, else SSE2; short strings keep AVX2,
// regular::bestStringIsa), or MSS_ISA=sse2|avx2|avx512 from the server's environment for
// every structure (regular::forcedIsa). All give the same samples. Read-only after.
static mss::regular::Isa gIsa = mss::regular::Isa::Sse2;
static bool gIsaForced = false; // MSS_ISA given: every structure uses it

namespace mss {
namespace regular {

template <int Dim> class RegularUnit : public unit::UnitBase {
    using L = InputLayout<Dim>; // (mss_regular_host.hpp)

public:
    RegularUnit(): UnitBase(L::name) {
        mMemory = nullptr;
        mReady = false;
        mWarnedClamp = false;
        mWarnedShare = false;
        if (!setUp()) {
            mReady = false;
            failed();
            return;
        }
        mReady = true;
        mCalcFunc = make_calc_function<RegularUnit, &RegularUnit::next>();
        silence(1); // the init sample: the pickups of the structure at rest
    }

    ~RegularUnit() {
        if (mMemory)
            RTFree(mWorld, mMemory);
    }

    // /u_cmd nodeID ugenIndex "reset": every mass back at rest; ends a divergence mute.
    void reset() {
        if (!mReady)
            return;
        mHost.reset();
        mDivergence.recovered();
    }

private:
    // ---- construction: the inputs read and checked (readShape), the parts laid out by the host ----

    bool fail(const char* what) { return MSS_UNIT_FAIL(L::name, "%s", what); }

    bool setUp() {
        if (!unit::checkDeclaration<L::First>(this, L::name, [](const float* in) {
                return ports::regular({ L::First, L::NumEx, L::NumPk, L::kExInputs, L::kPkInputs, kMaxExciters,
                                        kMaxPickups }, in);
            }))
            return false;
        RegularShape s;
        Error err;
        if (!readShape<Dim>([this](int i) { return in0(i); }, s, err))
            return fail(err.text());
        mStateBuf.bind(this, in0(L::StateBuf));
        s.state = mStateBuf.given();
        s.numInputs = int(numInputs());
        s.bufferSize = bufferSize();
        const std::size_t bytes = mHost.plan(s, err);
        if (bytes == 0)
            return fail(err.text());
        mMemory = RTAlloc(mWorld, bytes);
        if (!mMemory)
            return MSS_UNIT_FAIL(L::name, "not enough real-time memory for %d masses (%.1f KB needed); raise "
                                 "ServerOptions.memSize", s.numMasses(), double(bytes) / 1024.0);
        const Isa isa = Dim == 1 && !gIsaForced ? bestStringIsa(gIsa, s.size[0]) : gIsa;
        auto input = [this](int i) { return inputValue(i); };
        return mHost.create(mMemory, bytes, isa, double(sampleRate()) * double(s.loops), input, L::Param0, err)
            || fail(err.text());
    }

    int exInput(int e, int k) const { return exciterInput<Dim>(e, k); }
    int pkInput(int p, int k) const { return pickupInput<Dim>(mHost.shape().numEx, p, k); }

    // ---- running ----

    // Input i's current scalar value (a T60 of +inf: undamped, CoeffBlock::input).
    float inputValue(int i) const {
        const bool coefficient = i >= L::Param0 && i < L::Param0 + 4;
        return coefficient ? CoeffBlock::input(mHost.shape().physical, i - L::Param0, in0(i)) : in0(i);
    }

    // Input i as a signal for this block: audio rate as is, control rate ramped.
    Signal signalOf(int i, int nSamples) {
        float* last = mHost.lastValues();
        if (isAudioRateIn(i))
            return { in(i), 1 };
        if (isControlRateIn(i) && nSamples > 1) {
            float to = inputValue(i);
            return unit::rampedSignal(mHost.rampOf(i), last[i], finite(to) ? to : last[i], nSamples);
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
        const CoeffSignal c = mHost.coefficients.block(p, audio, nSamples);
        warnIfClamped();
        return c;
    }

    void warnIfClamped() {
        Note n;
        if (mHost.clampNote(mWarnedClamp, mWarnedShare, n))
            Print("%s: %s\n", L::name, n.text());
    }

    void next(int nSamples) {
        unit::DenormalGuard flushDenormals;
        if (mutedBlock(nSamples))
            return;
        CoeffSignal c = coefficients(nSamples);
        const RegularShape& s = mHost.shape();
        for (int e = 0; e < s.numEx; ++e) {
            Exciter& x = mHost.ex[e];
            x.position = in0(exInput(e, 0)) == 1.f;
            x.signal = signalOf(exInput(e, 1), nSamples);
            for (int k = 0; k < Dim; ++k)
                x.pos[k] = signalOf(exInput(e, 2 + k), nSamples);
            x.gate = signalOf(exInput(e, 2 + Dim), nSamples);
        }
        for (int p = 0; p < s.numPk; ++p) {
            Pickup& q = mHost.pk[p];
            q.velocity = in0(pkInput(p, 0)) == 1.f;
            for (int k = 0; k < Dim; ++k)
                q.pos[k] = signalOf(pkInput(p, 1 + k), nSamples);
            q.out = out(p);
        }
        const bool amplitude = mHost.hasState() && stateChannels() >= 2;
        mHost.process(nSamples, c, amplitude);
        if (!finiteOrMuted(mHost.model->isFinite(), nSamples,
                           "Lower k, d or k2 (per-step coefficients beyond stability), then send 'reset'"))
            return;
        if (mHost.hasState())
            writeState(nSamples, amplitude);
    }

    int stateChannels() {
        SndBuf* b = mStateBuf.find(this);
        return b && b->data && b->frames >= mHost.numMasses() ? b->channels : 0;
    }

    // The state into stateBuf (mss_regular_host.hpp), under its lock, as it is now.
    void writeState(int nSamples, bool amplitude) {
        SndBuf* b = mStateBuf.find(this);
        if (!b)
            return;
        LOCK_SNDBUF(b);
        if (!b->data || b->frames < mHost.numMasses() || b->channels < 1)
            return;
        mHost.writeState(b->data, b->channels, amplitude, nSamples, sampleRate());
    }

    RegularHost<Dim> mHost; // the structure and its parts (in mMemory)
    void* mMemory;
    unit::BoundBuffer mStateBuf;
    bool mReady; // the structure was made
    bool mWarnedClamp;
    bool mWarnedShare;
};

template <int Dim> void registerRegular() {
    registerUnit<RegularUnit<Dim>>(ft, InputLayout<Dim>::name, true);
    DefineUnitCmd(InputLayout<Dim>::name, "reset", &unit::plainCommand<RegularUnit<Dim>, &RegularUnit<Dim>::reset>);
}

} // namespace regular
} // namespace mss

PluginLoad(MSSStringUGens) {
    ft = inTable;
    gIsa = mss::regular::bestIsa();
    gIsaForced = mss::regular::forcedIsa(getenv("MSS_ISA"), gIsa);
    mss::regular::registerRegular<1>();
    mss::regular::registerRegular<2>();
}
