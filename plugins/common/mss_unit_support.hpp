// What every MSS UGen wrapper needs from the server side, in one place: finding a
// Buffer (global or LocalBuf), ramping a control-rate input across a block, checking
// the outputs for NaN/Inf, and muting and reporting a model that diverged.
//
// Include after SC_PlugIn.hpp and after the plugin's `static InterfaceTable* ft;`.
#pragma once

#include "mss_base.hpp" // mss::Signal
#include "mss_ports.hpp"

#include <cmath>
#include <cstdint>
#if defined(__SSE__) || defined(__x86_64__) || defined(_M_X64)
#define MSS_DENORMALS_MXCSR 1
#include <xmmintrin.h>
#elif defined(__aarch64__) && defined(__GNUC__)
#define MSS_DENORMALS_FPCR 1
#endif

namespace mss::unit {

// Flush-to-zero and denormals-are-zero while a UGen calculates (one at the top of every
// calc function). scsynth sets both on its audio thread and in NRT (sc_SetDenormalFlags);
// supernova 3.13 does not in NRT (measured: tests/faults/check_decay.py), where a decaying
// model's state would pass through the subnormal range, many times slower, and reach the
// outputs. The thread's own flags come back afterwards; where they are set already, this
// only reads them. x86: MXCSR's FTZ and DAZ; aarch64: FPCR.FZ (flushes both inputs and
// results, as the two x86 flags do).
class DenormalGuard {
public:
    DenormalGuard() {
#if MSS_DENORMALS_MXCSR
        mSaved = _mm_getcsr();
        if ((mSaved & kFlags) != kFlags)
            _mm_setcsr(mSaved | kFlags);
#elif MSS_DENORMALS_FPCR
        __asm__ __volatile__("mrs %0, fpcr" : "=r"(mSaved));
        if ((mSaved & kFlags) != kFlags)
            __asm__ __volatile__("msr fpcr, %0" : : "r"(mSaved | kFlags));
#endif
    }
    ~DenormalGuard() {
#if MSS_DENORMALS_MXCSR
        if ((mSaved & kFlags) != kFlags)
            _mm_setcsr(unsigned(mSaved));
#elif MSS_DENORMALS_FPCR
        if ((mSaved & kFlags) != kFlags)
            __asm__ __volatile__("msr fpcr, %0" : : "r"(mSaved));
#endif
    }
    DenormalGuard(const DenormalGuard&) = delete;
    DenormalGuard& operator=(const DenormalGuard&) = delete;

private:
#if MSS_DENORMALS_FPCR
    static constexpr std::uint64_t kFlags = std::uint64_t(1) << 24; // FPCR.FZ: inputs and results
    std::uint64_t mSaved = 0;
#else
    static constexpr unsigned kFlags = 0x8040; // MXCSR: FTZ (bit 15), DAZ (bit 6)
    unsigned mSaved = 0;
#endif
};

// The SynthDef's declared input and output counts against what the unit touches
// (mss_ports.hpp): first its `Fixed` inputs (its counts among them), then, from those,
// every input and output (the optional ones only at control rate: ports::fits). A misfit
// is posted, and the caller plays silence
// (ClearUnitOutputs touches only the outputs that exist). Counts that are not counts pass
// here: the wrapper refuses them with its own message. Call it before reading any input.
template <int Fixed, typename Need> bool checkDeclaration(Unit* unit, const char* name, Need need) {
    const int inputs = int(unit->mNumInputs), outputs = int(unit->mNumOutputs);
    if (inputs < Fixed) {
        Print("%s: the SynthDef declares %d input(s) and %d output(s); this UGen reads at least %d input(s). Write it "
              "with the class's own constructor; the UGen plays silence\n", name, inputs, outputs, Fixed);
        return false;
    }
    float fixed[Fixed];
    for (int k = 0; k < Fixed; ++k)
        fixed[k] = IN0(k);
    const ports::Ports p = need(fixed);
    if (ports::fits(p, inputs, outputs, unit->mCalcRate == calc_BufRate))
        return true;
    if (p.minOutputs == p.maxOutputs)
        Print("%s: the SynthDef declares %d input(s) and %d output(s); with its counts this UGen reads %d input(s) and "
              "writes %d output(s). Write it with the class's own constructor; the UGen plays silence\n", name, inputs,
              outputs, p.inputs, p.minOutputs);
    else
        Print("%s: the SynthDef declares %d input(s) and %d output(s); with its counts this UGen reads %d input(s) and "
              "writes from %d to %d outputs. Write it with the class's own constructor; the UGen plays silence\n",
              name, inputs, outputs, p.inputs, p.minOutputs, p.maxOutputs);
    return false;
}

// The SndBuf for a buffer number (global, then the synth's LocalBufs), or nullptr.
// (World_GetBuf is off by one at the end of the table, so this checks by itself.)
static inline SndBuf* findBuffer(Unit* unit, float bufnum) {
    if (!(bufnum >= 0.f) || bufnum >= 16777216.f)
        return nullptr;
    uint32 index = uint32(bufnum);
    World* world = unit->mWorld;
    if (index < world->mNumSndBufs)
        return world->mSndBufs + index;
    int local = int(index - world->mNumSndBufs);
    if (local < unit->mParent->localBufNum)
        return unit->mParent->mLocalSndBufs + local;
    return nullptr;
}

// The server's count of whole-Buffer writes (b_alloc, b_gen, b_read... and the mssDefine
// BufGen: not b_set/b_setn) of a global Buffer, or 0 for a LocalBuf or a bad number. A
// UGen that compares it every block follows a Buffer replaced under it (MSSDef).
static inline int bufferWrites(Unit* unit, float bufnum) {
    World* world = unit->mWorld;
    if (!(bufnum >= 0.f) || bufnum >= float(world->mNumSndBufs) || !world->mSndBufUpdates)
        return 0;
    return world->mSndBufUpdates[uint32(bufnum)].writes;
}

// A control-rate value as a per-sample signal for one block: a linear ramp from `last`
// to `to` ending exactly on `to` (written into `storage`, nSamples floats), or a held
// value when it does not change. `last` becomes `to`.
static inline Signal rampedSignal(float* storage, float& last, float to, int nSamples) {
    const float from = last;
    last = to;
    if (from == to || nSamples <= 1)
        return { &last, 0 };
    const float slope = (to - from) / float(nSamples);
    for (int s = 0; s < nSamples; ++s)
        storage[s] = from + slope * float(s + 1);
    storage[nSamples - 1] = to;
    return { storage, 1 };
}

// True if no output sample of this block is NaN or infinite (q - q is 0 only for finite q).
static inline bool outputsFinite(Unit* unit, int nSamples) {
    float sum = 0.f;
    for (uint32 o = 0; o < unit->mNumOutputs; ++o) {
        const float* p = unit->mOutBuf[o];
        for (int s = 0; s < nSamples; ++s)
            sum += p[s] - p[s];
    }
    return sum == 0.f;
}

// Mutes this block and tells the user (a post and a /mss_diverged reply whose value
// says what was done: 1 muted, 2 reset, 3 clamped).
static inline void reportDivergence(Unit* unit, const char* name, const char* advice, int nSamples,
                                    float action = 1.f) {
    ClearUnitOutputs(unit, nSamples);
    Print("%s: the model diverged (non-finite state); output muted. %s\n", name, advice);
    SendNodeReply(&unit->mParent->mNode, unit->mParentIndex, "/mss_diverged", 1, &action);
}

} // namespace mss::unit
