// The unit base every MSS UGen wrapper shares: one failure path (a message, then
// silence), one rule for integer init-time inputs (mss_base.hpp's wholeInput; loops among
// them), one divergence policy (mute, reset or clamp; told once until the model runs
// finite again; the status output that says which) and one way to bind a Buffer input
// (found, locked, followed when it is written whole); the state writer, the signal table,
// the force tables' binding; and the unit commands' registration (members, rows of a
// command table). The model Buffer that a UGen follows: mss_model_follower.hpp.
//
// Include after SC_PlugIn.hpp and after the plugin's `static InterfaceTable* ft;`.
#pragma once

#include "mss_counters.hpp"
#include "mss_unit_support.hpp"

#include <cstddef>
#include <utility>

// The failure of a constructor (or a reload that replaces nothing): one post,
// "<name>: <what>; the UGen plays silence", and false. A macro, so that the format is one
// literal the server's Print formats (no snprintf of ours on the RT thread) and the post
// is one line, never interleaved.
#define MSS_UNIT_FAIL(name, fmt, ...) (Print("%s: " fmt "; the UGen plays silence\n", (name), ##__VA_ARGS__), false)

namespace mss::unit {

// An integer init-time input: a whole number from lo to hi, or refused (MSS_UNIT_FAIL,
// naming it and the value: mss_base.hpp's wholeInput, the engine hosts' rule too). NaN,
// Inf and fractions are refused, never cast.
inline bool integerInput(const char* name, const char* what, float v, int lo, int hi, int& out) {
    Error err;
    return wholeInput(what, v, lo, hi, out, err) || MSS_UNIT_FAIL(name, "%s", err.text());
}

// What a UGen does when its model diverges (nothing non-finite leaves it): the block is
// silent, the action taken is its status (1 muted, 2 reset, 3 clamped), and the user is
// told once (a post and /mss_diverged action) until the model runs finite again or is
// reset or reloaded.
class Divergence {
public:
    bool muted() const { return mMuted; }
    float status() const { return mStatus; }

    // This block was not finite: `action` was taken (mute: the UGen stays silent until
    // recovered()). The block's outputs are cleared.
    void diverged(Unit* unit, const char* name, float action, bool mute, const char* advice, int nSamples) {
        mMuted = mMuted || mute;
        mStatus = action;
        if (mReported) {
            ClearUnitOutputs(unit, nSamples);
            return;
        }
        mReported = true;
        reportDivergence(unit, name, advice, nSamples, action);
    }
    // A block that ran finite: a reset or clamped model is running again.
    void finite() {
        if (mStatus != 0.f) {
            mStatus = 0.f;
            mReported = false;
        }
    }
    // reset, reload: running, nothing reported.
    void recovered() {
        mMuted = false;
        mReported = false;
        mStatus = 0.f;
    }

private:
    bool mMuted = false;
    bool mReported = false;
    float mStatus = 0.f;
};

// A Buffer input the UGen reads or writes (every wrapper's Buffer inputs are bound so,
// at construction: they are init-time inputs): found by number (global or LocalBuf; -1
// or any negative number: none), read under its shared lock, and followed: the server's
// count of whole writes (b_alloc, b_gen, ...) tells when it was replaced.
class BoundBuffer {
public:
    void bind(Unit* unit, float bufnum) {
        mNumber = bufnum;
        mWrites = bufferWrites(unit, bufnum);
    }
    float number() const { return mNumber; }
    // Whether the input names a Buffer at all (not -1: none).
    bool given() const { return mNumber >= 0.f; }
    SndBuf* find(Unit* unit) const { return findBuffer(unit, mNumber); }
    // Whether it was written whole since the last look.
    bool rewritten(Unit* unit) {
        const int writes = bufferWrites(unit, mNumber);
        if (writes == mWrites)
            return false;
        mWrites = writes;
        return true;
    }
    // f(data, samples) under the Buffer's shared lock; err (and f not called) when it does
    // not exist or is not allocated. Returns what f returns, or false.
    template <typename F> bool read(Unit* unit, Error& err, F&& f) const {
        SndBuf* buf = find(unit);
        if (!buf)
            return err.fail("model buffer %g does not exist", double(mNumber));
        LOCK_SNDBUF_SHARED(buf);
        if (!buf->data)
            return err.fail("model buffer %g is not allocated", double(mNumber));
        return f(static_cast<const float*>(buf->data), long(buf->samples));
    }
    // f(buf) with the Buffer found (null: none, nothing locked), under its shared lock.
    // Returns what f returns.
    template <typename F> bool locked(Unit* unit, F&& f) const {
        SndBuf* buf = find(unit);
        if (!buf)
            return f(buf);
        LOCK_SNDBUF_SHARED(buf);
        return f(buf);
    }
    // f(data, samples) as read() calls it, or f(nullptr, 0) (err says why) when the Buffer
    // does not exist or is not allocated. Returns what f returns.
    template <typename F> bool withData(Unit* unit, Error& err, F&& f) const {
        bool result = false;
        if (read(unit, err, [&](const float* data, long samples) { return (result = f(data, samples)), true; }))
            return result;
        return f(nullptr, 0);
    }

private:
    float mNumber = -1.f;
    int mWrites = 0;
};

// Points every force table of a model instance (numTables, tableSource, bindTable) at
// its Buffer every block (tables name their Buffers by command, and Buffers may be
// reallocated between blocks); a missing or empty one reads as the identity (pmpd's
// behaviour), told once (`warned`).
template <typename Instance> void bindTables(Unit* unit, const char* name, Instance& inst, bool& warned) {
    for (int t = 0; t < inst.numTables(); ++t) {
        const float source = inst.tableSource(t);
        SndBuf* buf = findBuffer(unit, source);
        if (buf && buf->data && buf->frames > 0 && buf->channels > 0) {
            inst.bindTable(t, buf->data, buf->frames, buf->channels);
            continue;
        }
        inst.bindTable(t, nullptr, 0, 1);
        if (!warned) {
            Print("%s: table buffer %g is missing or empty: its table link reads the identity\n", name,
                  double(source));
            warned = true;
        }
    }
}

// The table outputs queued this step (massPosXT buffer ...), after the step: each bound to
// its Buffer and written under the Buffer's lock (supernova: exclusive; scsynth: none), one
// at a time; a Buffer missing or too small is said and the write dropped (the Buffer is
// left as it was); then the queue is empty.
template <typename Instance> void writeTables(Unit* unit, const char* name, Instance& inst) {
    for (int t = 0; t < inst.numTableWrites(); ++t) {
        if (!inst.tableWriteLive(t))
            continue;
        const float source = inst.tableWriteSource(t);
        const int needs = inst.tableWriteNeeds(t);
        SndBuf* buf = findBuffer(unit, source);
        if (!buf) {
            Print("%s: %s: buffer %g is missing or freed: nothing written\n", name, inst.tableWriteName(t), double(source));
            continue;
        }
        int frames = 0;
        {
            LOCK_SNDBUF(buf);
            frames = int(buf->frames);
            const bool fits = buf->data && buf->channels > 0 && buf->frames >= needs;
            inst.bindTableWrite(t, fits ? buf->data : nullptr, fits ? int(buf->frames) : 0, fits ? int(buf->channels) : 1);
            if (fits)
                inst.performTableWrite(t);
            inst.bindTableWrite(t, nullptr, 0, 1); // (the pointer is not kept past the lock)
            if (fits)
                continue;
            if (!buf->data || buf->channels <= 0)
                frames = -1;
        }
        if (frames < 0)
            Print("%s: %s: buffer %g is missing or freed: nothing written\n", name, inst.tableWriteName(t), double(source));
        else
            Print("%s: %s: buffer %g has %d frames, the output needs %d: nothing written\n", name,
                  inst.tableWriteName(t), double(source), frames, needs);
    }
    inst.clearTableWrites();
}

// A block's signal inputs as a table of Signals: `plain` inputs from `first` as they are
// (audio rate advancing per sample, others held), then `ramped` inputs whose control-rate
// values ramp linearly across the block to their new value (never from NaN or Inf).
// `ramps` holds ramped * (bufferSize + 1) floats: a ramp per input, then their last values.
struct SignalTable {
    Signal* table = nullptr;
    float* ramps = nullptr;
    int first = 0, plain = 0, ramped = 0;

    // The ramps start again from the inputs' current values (after a mute: never from a NaN).
    void restart(Unit* unit) {
        float* last = ramps + std::size_t(ramped) * unit->mBufLength;
        for (int p = 0; p < ramped; ++p)
            last[p] = IN0(first + plain + p);
    }
    void prepare(Unit* unit, int nSamples) {
        auto audio = [unit](int i) { return unit->mInput[i]->mCalcRate == calc_FullRate; };
        auto control = [unit](int i) { return unit->mInput[i]->mCalcRate == calc_BufRate; };
        for (int k = 0; k < plain; ++k) {
            const int idx = first + k;
            table[k] = { IN(idx), audio(idx) && nSamples > 1 ? 1 : 0 };
        }
        const std::size_t block = unit->mBufLength;
        float* last = ramps + std::size_t(ramped) * block;
        for (int p = 0; p < ramped; ++p) {
            const int idx = first + plain + p;
            Signal& sig = table[plain + p];
            if (audio(idx) && nSamples > 1) {
                sig = { IN(idx), 1 };
            } else if (control(idx) && nSamples > 1) {
                if (!std::isfinite(last[p])) // never ramp from NaN or Inf: start at the new value
                    last[p] = IN0(idx);
                sig = rampedSignal(ramps + std::size_t(p) * block, last[p], IN0(idx), nSamples);
                continue;
            } else {
                sig = { IN(idx), 0 };
            }
            last[p] = IN0(idx);
        }
    }
};

// State written into a Buffer every block: live (write(dest, n) overwrites its start) or,
// with every >= 1, recorded (one frame of numChannels values every `every` blocks, frames
// in a ring). Warned once when the Buffer does not exist.
struct StateWriter {
    BoundBuffer buffer; // none (-1) until bound
    int every = 0;
    std::int64_t block = 0, frame = 0; // since the start: 64-bit, for any running time
    bool warned = false;

    // At construction: the Buffer (-1: none) and every (0 live; 1 to 999999 blocks per
    // frame; anything else: live). The counters start at counterStart() (0; tests: near a
    // 32-bit limit).
    void bind(Unit* unit, float bufnum, float blocksPerFrame) {
        buffer.bind(unit, bufnum);
        every = blocksPerFrame >= 1.f && blocksPerFrame < 1e6f ? int(blocksPerFrame) : 0;
        block = frame = counterStart();
    }

    template <typename Write> void write(Unit* unit, const char* name, Write&& f) {
        if (!buffer.given())
            return;
        SndBuf* buf = buffer.find(unit);
        if (!buf) {
            if (!warned)
                Print("%s: state buffer %g does not exist; readout slots not written\n", name, double(buffer.number()));
            warned = true;
            return;
        }
        LOCK_SNDBUF(buf);
        if (!buf->data || buf->samples <= 0)
            return;
        if (every == 0) {
            f(buf->data, int(buf->samples));
            return;
        }
        if (block++ % every != 0)
            return;
        const std::int64_t at = frame++ % (buf->frames > 0 ? buf->frames : 1);
        f(buf->data + std::size_t(at) * std::size_t(buf->channels), int(buf->channels));
    }
};

// The base of every wrapper: its name, its divergence policy and status output, and the
// failed constructor's calc function (silence from then on). Not a template, so that the
// wrappers (templates on their dimension) name SCUnit's members without this->.
class UnitBase : public SCUnit {
public:
    const char* unitName() const { return mName; }

protected:
    explicit UnitBase(const char* name): mName(name) {}

    // The constructor failed (the message is posted): silence from now on, the init
    // sample included. The destructor still frees what was taken.
    void failed() {
        mCalcFunc = make_calc_function<UnitBase, &UnitBase::silence>();
        silence(1);
    }
    void silence(int nSamples) { ClearUnitOutputs(this, nSamples); }
    // The first n outputs' buffers, into outs; returns n.
    int outputPointers(float** outs, int n) {
        for (int o = 0; o < n; ++o)
            outs[o] = out(o);
        return n;
    }

    // Muted after a divergence: this block is silent (true; the status output says so),
    // until reset or reload.
    bool mutedBlock(int nSamples) {
        if (!mDivergence.muted())
            return false;
        silence(nSamples);
        writeStatus(nSamples);
        return true;
    }
    // The divergence policy: the block's outputs and the engine's state (engineFinite)
    // finite: true (a reset or clamped model runs on). Else act() takes the action whose
    // status is `status` (1 mute, 2 reset, 3 clamp: MSS1D/2D/3D's model chooses,
    // mss_host.hpp's divergeAction) and says whether the UGen mutes; the block is silent,
    // told once (a post ending with advice, /mss_diverged status): false. The status
    // output is written before the check (the check reads every output) and after.
    template <typename Act> bool finiteOr(bool engineFinite, int nSamples, float status, const char* advice, Act&& act) {
        writeStatus(nSamples);
        const bool finite = unit::outputsFinite(this, nSamples) && engineFinite;
        if (finite)
            mDivergence.finite();
        else
            mDivergence.diverged(this, mName, status, act(), advice, nSamples);
        writeStatus(nSamples);
        return finite;
    }
    // The policy of the wrappers that mute (MSSString, MSSMembrane, MSSModal): finiteOr,
    // muting.
    bool finiteOrMuted(bool engineFinite, int nSamples, const char* advice) {
        return finiteOr(engineFinite, nSamples, 1.f, advice, [] { return true; });
    }

    // The status output (MSS1D/2D/3D's model may ask for one, the last output): its
    // index, -1 none. writeStatus: the status (0 running, 1 muted, 2 reset, 3 clamped
    // after a divergence) into it, nSamples of it.
    void setStatusOutput(int index) { mStatusOutput = index; }
    void writeStatus(int nSamples) {
        if (mStatusOutput < 0)
            return;
        float* p = out(mStatusOutput);
        for (int s = 0; s < nSamples; ++s)
            p[s] = mDivergence.status();
    }

    const char* mName;
    Divergence mDivergence;

private:
    int mStatusOutput = -1;
};

// Unit commands as members: /u_cmd ... "<name>" args calls (U's F)(args), or F() for a
// command without arguments (reload, reset).
template <typename U, void (U::*F)(sc_msg_iter*)> void memberCommand(Unit* unit, sc_msg_iter* args) {
    (static_cast<U*>(unit)->*F)(args);
}
template <typename U, void (U::*F)()> void plainCommand(Unit* unit, sc_msg_iter*) { (static_cast<U*>(unit)->*F)(); }

// The rows of a command table, each a unit command of `unitName`: /u_cmd ... "<name of
// row C>" args calls U::tableCommand(C, args); names(C) gives row C's name.
template <typename U, int C> void tableRow(Unit* unit, sc_msg_iter* args) { static_cast<U*>(unit)->tableCommand(C, args); }
template <typename U, typename Names, std::size_t... C>
void defineTableCommands(const char* unitName, Names names, std::index_sequence<C...>) {
    (DefineUnitCmd(unitName, names(int(C)), &tableRow<U, int(C)>), ...);
}

} // namespace mss::unit
