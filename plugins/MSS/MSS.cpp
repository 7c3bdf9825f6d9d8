// MSS1D, MSS2D, MSS3D: the generic mass-spring network UGens (pmpd~, pmpd2d~, pmpd3d~).
//
// A thin wrapper over mss::ModelInstance (mss_instance.hpp) on the shared unit base
// (plugins/common/mss_unit_base.hpp): reads and validates the model Buffer at
// construction, takes all memory from one RTAlloc block, steps the network every
// sample (.ar) or every control block (.kr), and maps pmpd~'s messages to unit commands.
//
// Inputs (mirror MSSNetwork.sc):
//   0 bufnum        ir  model Buffer (layout: plugins/engine/mss_model_format.hpp)
//   1 loops         ir  sub-steps per sample (nLoop), an integer from 1 to 1024
//   2 numInlets     ir  how many signal inputs follow
//   3 numParams     ir  how many parameter inputs follow them
//   4..8 capacity   ir  masses, links, NLlinks, input and output bindings (0: the model's own);
//                       xlinks (nonlinear-law links) and force tables get 64 spare places for commands
//   9 stateBuf      ir  Buffer the readout slots go to every block (-1: none)
//   10 stateEvery   ir  0: the slots overwrite the Buffer's start (live state); n >= 1: record
//                       one frame (numChannels slots) every n blocks, frames in a ring
//   11..            signal inputs (any rate), then parameter inputs (any rate), then (.kr,
//                   optional) the step trigger of pmpd's clock (mss_step_clock.hpp)
// Unit commands: pmpd~'s message set (mss_commands.hpp), "reload", and "integrator scheme
// [substeps]" (this UGen's own choice, overriding the model's until reload). A reload
// checks the whole Buffer before it replaces anything: one that fails keeps the playing
// model. Node replies and posts are budgeted per control period (mss_node_replies.hpp,
// mss_message_budget.hpp): done/refused replies are never dropped (a command runs only if
// the reply queue has room for all of them; /mss_dropped says how many did not).
// Outputs: as many as the SynthDef declares; outputs nobody binds stay at 0. The model's
// readout section (mss_readout.hpp) adds its probes and statistics to their outputs. With a
// status output (model header, mss_model_format.hpp) the last one is the state:
// 0 running, 1 muted after a divergence, 2 reset after one, 3 clamped after one.
//
// The model header also chooses the stepping scheme, sub-steps, float or double state
// (one mss::ModelInstance<Dim>: a Network, Readout and ImplicitSolver of that state type,
// mss_instance.hpp) and what a divergence does. Each Buffer the UGen looks at is parsed
// once (mss::ParsedModel), for its memory and its load. Force tables (table links, iMatrix) read Buffers, bound every
// block; links that break are posted and replied (/mss_broken); queries reply /mss_<query>.
// The implicit scheme reads its factor from the model Buffer (the mssImplicit BufGen puts
// it there, plugins/MSSImplicit); without a valid one it says so once and runs pmpd's step.
//
// Following a redefinition (MSSDef): every block the UGen compares the server's count of
// whole writes to its model Buffer (b_alloc, b_gen, not b_setn). When it changed and the
// Buffer holds a model, the UGen reloads it in place if it fits the memory it holds (same
// dimension, precision and status output; counts within its capacity, readout and implicit
// factor within their room); otherwise it keeps playing the old model, says why, and
// replies /mss_outgrown nodeID ugenIndex bufnum, so that the language can make the synth
// again. A UGen that could not start (e.g. its Buffer held no model yet) replies the same
// when a model arrives. The mssDefine BufGen (MSSDefine.cpp) makes such a write.

#include "SC_PlugIn.hpp"
#include "mss_counters.hpp"
#include "mss_instance.hpp"

#include <algorithm>
#include <new>
#include <utility>

static InterfaceTable* ft;

#include "mss_node_replies.hpp"
#include "mss_step_clock.hpp"
#include "mss_unit_base.hpp"

namespace mss {

enum Input {
    BufNum = 0,
    Loops,
    NumInlets,
    NumParams,
    MaxMasses,
    MaxLinks,
    MaxNLLinks,
    MaxIn,
    MaxOut,
    StateBuf,
    StateEvery,
    FirstSignal
};

static_assert(FirstSignal == ports::kNetworkFixed, "mss_ports.hpp reads the same layout");

constexpr int kMaxCommandArgs = 32;

template <int Dim> struct UnitName;
template <> struct UnitName<1> { static constexpr const char* value = "MSS1D"; };
template <> struct UnitName<2> { static constexpr const char* value = "MSS2D"; };
template <> struct UnitName<3> { static constexpr const char* value = "MSS3D"; };

template <int Dim> class MSSUnit : public unit::UnitBase {
public:
    using Instance = ModelInstance<Dim>;

    MSSUnit(): UnitBase(UnitName<Dim>::value) {
        mInst = nullptr;
        mMemory = nullptr;
        mNumOutlets = int(numOutputs());
        mState.block = counterStart(); // 0 (tests: near a 32-bit limit)
        mState.frame = counterStart();
        mNumInlets = 0;
        mNumParams = 0;
        mTableWarned = false;
        mDouble = false;
        mHasStatus = false;
        mDeclared = false; // (setUp checks the declaration before any input is read)
        // the state-reply queue: here, once, even for a UGen that fails (its refusals)
        if (!mReplies.attach(this, mName) || !setUp()) {
            mInst = nullptr; // a failed model plays silence; the destructor still frees memory
            failed();        // and waits for a model it can start with
            mCalcFunc = make_calc_function<MSSUnit, &MSSUnit::waitForModel>();
            return;
        }
        if (mCalcRate == calc_FullRate)
            mCalcFunc = make_calc_function<MSSUnit, &MSSUnit::next_a>();
        else
            mCalcFunc = make_calc_function<MSSUnit, &MSSUnit::next_k>();
        // Init sample: the outputs of the initial state, without stepping it, so the first
        // real sample is still the first step (as pmpd~'s first sample after DSP starts).
        float* outs[kMaxOutputsOnStack];
        int n = collectOutputs(outs);
        mInst->writeOutputs(outs, n);
        writeStatus(1);
    }

    ~MSSUnit() {
        if (mMemory)
            RTFree(mWorld, mMemory);
        mReplies.release();
    }

    // One pmpd message, from /u_cmd nodeID ugenIndex "name" args... Structure commands
    // answer done per element they made or changed, refused commands refused (the
    // protocol: mss_commands.hpp's kDoneReply, kRefusedReply).
    // A command is run only when the reply queue has room for all the state replies it can
    // send (mss_message_budget.hpp): otherwise it is not run at all, and counted (the
    // /mss_dropped report says how many), so that the language, which changes its model
    // only from those replies, agrees with the server either way.
    void command(const CommandSpec& cmd, sc_msg_iter* args) {
        const float row = float(&cmd - kCommands);
        if (!mReplies.admit(maxStateReplies(cmd.op)))
            return;
        if (!mInst) {
            post("%s: %s ignored: no model is loaded (see the error above)\n", UnitName<Dim>::value, cmd.name);
            refused(row, Refusal::NoModel);
            return;
        }
        float argv[kMaxCommandArgs];
        int argc;
        if (!unit::numberArgs(args, argv, kMaxCommandArgs, argc)) {
            post("%s: %s ignored: arguments must be numbers (group names are resolved by MSSController)\n",
                 UnitName<Dim>::value, cmd.name);
            refused(row, Refusal::BadArgument);
            return;
        }
        Error err;
        mReply.start(nullptr);
        mChanges.count = 0;
        CommandContext ctx { mNumInlets, mNumOutlets, &mReply, &mChanges };
        if (!mInst->runCommand(cmd, argv, argc, ctx, err)) {
            post("%s: %s\n", UnitName<Dim>::value, err.text());
            refused(row, Refusal(err.reason()));
        } else {
            if (cmd.op == Op::Reset)
                recovered();
            replyChanges(row);
            if (!mWorld->mRealTime)
                printAnswer(mReply); // NRT: nobody hears the node replies (scsynth drops them)
            mReplies.answer(mReply); // a query's answer: /mss_<query> nodeID ugenIndex values...
        }
        if (mReply.truncated)
            post("%s: %s: the reply was cut to %d values\n", UnitName<Dim>::value, cmd.name, Reply::kMaxReply);
        bindTables(); // a command may have named new tables (tabLink, iMatrix)
    }

    // In NRT no node reply reaches anyone: a query's answer is also posted, whole and at
    // once (NRT posts go straight to the output, through no queue), one line per reply:
    //   mss_answer <block> <nodeID> <ugenIndex> /mss_<query> <n> v1 ... vn
    // block: the control block the command ran before (a Score event's block); values with
    // 9 significant digits (a float's exact value). bin/mss-pmpd --control reads these.
    void printAnswer(const Reply& r) {
        if (!r.name)
            return;
        const int size = r.record > 0 ? r.record : r.count;
        for (int first = 0; first < r.count || (first == 0 && r.count == 0); first += size > 0 ? size : 1) {
            const int n = size < r.count - first ? size : r.count - first;
            Print("mss_answer %d %d %d %s %d", int(mWorld->mBufCounter), int(mParent->mNode.mID), int(mParentIndex),
                  r.name, n);
            for (int k = 0; k < n; ++k)
                Print(" %.9g", double(r.values[first + k]));
            Print("\n");
            if (size <= 0)
                break;
        }
    }

    void refused(float row, Refusal why) {
        const float v[2] = { row, float(int(why)) };
        mReplies.state(kRefusedReply, 2, v);
    }

    // One done reply per element the command made or changed: command, record, index, the record.
    void replyChanges(float row) {
        for (int k = 0; k < mChanges.count; ++k) {
            const Changes::Item& c = mChanges.items[k];
            float v[3 + format::kXLinkSize];
            v[0] = row;
            v[1] = float(c.record);
            v[2] = float(c.index);
            int n = 0;
            if (c.record == format::RInBinding || c.record == format::ROutBinding) {
                n = c.record == format::RInBinding ? format::kInSize : format::kOutSize;
                std::copy(mChanges.binding, mChanges.binding + n, v + 3);
            } else if (c.record >= 0) // not kRecordAll, kRecordRemoved: no values
                n = mInst->recordOf(c.record, c.index, v + 3);
            mReplies.state(kDoneReply, 3 + n, v);
        }
    }

    // /u_cmd ... "reload": read the model Buffer again (after b_setn, or to recover).
    // One that fails changes nothing: the model plays on (or stays muted) as it was.
    void reload() {
        if (!mInst) {
            post("%s: reload ignored: the UGen has no memory (see the error above)\n", UnitName<Dim>::value);
            return;
        }
        withModel([&](Parsed p, const ParsedModel& m, Error& err) {
            if (classify(p, m, err) != Held::Fits || !load(m, err)) {
                post("%s: reload failed: %s; the previous model plays on\n", UnitName<Dim>::value, err.text());
                return false;
            }
            recovered();
            return true;
        });
    }

    // /u_cmd ... "integrator" scheme [substeps]: this UGen steps its model with another
    // scheme (mss::Scheme's codes) and sub-steps (default: as they are), until reload.
    // The implicit scheme needs a factor for those sub-steps in the model Buffer.
    void integrator(sc_msg_iter* args) {
        const char* name = UnitName<Dim>::value;
        if (!mInst) {
            post("%s: integrator ignored: no model is loaded (see the error above)\n", name);
            return;
        }
        const float code = args->getf(-1.f);
        const float substeps = args->getf(float(mInst->substeps()));
        if (!(code >= 0.f && code < float(int(Scheme::Count)) && code == std::floor(code))
            || !(substeps >= 1.f && substeps <= float(kMaxSubsteps) && substeps == std::floor(substeps))) {
            post("%s: integrator %g (sub-steps %g) ignored: 0 pmpd, 1 Verlet, 2 Forest-Ruth or 3 implicit, "
                 "with 1 to %d sub-steps\n", name, double(code), double(substeps), kMaxSubsteps);
            return;
        }
        mInst->setScheme(Scheme(int(code)), int(substeps));
        withModel([&](Parsed p, const ParsedModel& m, Error&) {
            Error err;
            reportAttach(mInst->attachImplicit(p != Parsed::NoModel ? &m : nullptr, err), err);
            return true;
        });
    }

private:
    static constexpr int kMaxOutputsOnStack = ports::kMaxNetworkOutputs;

    bool setUp() {
        Error err;
        const char* name = UnitName<Dim>::value;
        if (!unit::checkDeclaration<FirstSignal>(this, name, ports::network))
            return false;
        mDeclared = true;
        mModelBuf.bind(this, in0(BufNum));
        // init-time numbers are checked as floats before becoming ints (a cast of NaN or of
        // a float beyond int's range is undefined)
        const int inlets = ports::countOf(in0(NumInlets), ports::kMaxNetworkSignals);
        const int params = ports::countOf(in0(NumParams), ports::kMaxNetworkSignals);
        if (inlets < 0 || params < 0)
            return MSS_UNIT_FAIL(name, "numInlets and numParams must be whole numbers from 0 to %d (got %g, %g); "
                                 "rebuild the SynthDef", ports::kMaxNetworkSignals, double(in0(NumInlets)),
                                 double(in0(NumParams)));
        mNumInlets = inlets;
        mNumParams = params;
        const int trigger = FirstSignal + inlets + params; // pmpd's clock: the .kr step trigger, if given
        mTrigger = int(numInputs()) > trigger && mCalcRate != calc_FullRate ? trigger : -1;
        if (!unit::loopsInput(name, in0(Loops), mLoops))
            return false;

        SndBuf* buf = mModelBuf.find(this);
        if (!buf)
            return MSS_UNIT_FAIL(name, "model buffer %g does not exist", double(in0(BufNum)));
        // The Buffer is parsed once, here, for the memory and for the load (under its lock).
        LOCK_SNDBUF_SHARED(buf);
        ParsedModel m;
        const Parsed parsed = parseModel(buf->data, long(buf->samples), Dim, int(numOutputs()), m, err);
        if (parsed != Parsed::Ok)
            return MSS_UNIT_FAIL(name, "buffer %g: %s", double(in0(BufNum)), buf->data ? err.text() : "not allocated");
        const ModelHeader& header = m.header;
        mState.buffer.bind(this, in0(StateBuf));
        if (mState.buffer.given() && mState.buffer.find(this) == buf)
            return MSS_UNIT_FAIL(name, "stateBuf %g is the model Buffer itself (the state would overwrite the "
                                 "model); give it a Buffer of its own", double(mState.buffer.number()));
        mState.every = in0(StateEvery) >= 1.f && in0(StateEvery) < 1e6f ? int(in0(StateEvery)) : 0;
        if (header.dim != Dim)
            return MSS_UNIT_FAIL(name, "buffer %g holds a %dD model; play it with MSS%dD", double(in0(BufNum)),
                                 header.dim, header.dim);
        mOnDiverge = header.onDiverge;
        mHasStatus = header.statusOutput;
        mDouble = header.doublePrecision;
        mNumOutlets = int(numOutputs()) - (mHasStatus ? 1 : 0);
        if (mNumOutlets < 0)
            return MSS_UNIT_FAIL(name, "the model asks for a status output but the UGen has no output");

        // Capacity: the model's own counts, or more, for live creation messages.
        const float asked[5] = { in0(MaxMasses), in0(MaxLinks), in0(MaxNLLinks), in0(MaxIn), in0(MaxOut) };
        const Capacity cap = capacityFor(header, asked, mNumParams);

        // One block, sized by one counting pass (mss_instance.hpp): the network, its
        // readout, the implicit solver of the model's factor (if any), the input/parameter
        // signal table (twice: the readout driver steps sample by sample) and room for
        // control-rate parameters ramped across a block.
        typename Instance::Layout layout;
        layout.cap = cap;
        layout.readout = m.readout;
        layout.factor = m.factorValid ? &m.factor : nullptr;
        layout.signals = mNumInlets + mNumParams;
        layout.scratchFloats = std::size_t(mNumParams) * (bufferSize() + 1);
        const std::size_t total = instanceBytes<Dim>(mDouble, layout);
        mMemory = RTAlloc(mWorld, total);
        if (!mMemory)
            return MSS_UNIT_FAIL(name, "not enough real-time memory for the model (%.1f KB needed); raise "
                                 "ServerOptions.memSize", double(total) / 1024.0);
        mInst = createInstance<Dim>(mDouble, mMemory, total, layout);
        if (!mInst)
            return MSS_UNIT_FAIL(name, "internal error: memory layout");
        mInputs = { mInst->signals, mInst->scratch, FirstSignal, mNumInlets, mNumParams };
        if (!load(m, err))
            return MSS_UNIT_FAIL(name, "buffer %g: %s", double(in0(BufNum)), err.text());
        mInputs.restart(this); // the first ramp starts from the current value
        return true;
    }

    // Parses the model Buffer once, under its lock, and hands f what it holds (f returns
    // a bool, returned here; m.data is valid only inside f).
    template <typename F> bool withModel(F&& f) {
        Error err;
        ParsedModel m;
        bool result = false;
        const bool read = mModelBuf.read(this, err, [&](const float* data, long samples) {
            result = f(parseModel(data, samples, Dim, int(numOutputs()), m, err), m, err);
            return true;
        });
        return read ? result : f(Parsed::NoModel, m, err);
    }

    // What a parsed Buffer holds for this UGen (mss_instance.hpp).
    Held classify(Parsed p, const ParsedModel& m, Error& err) {
        return mss::classify<Dim>(mInst, p, m, mDouble, mHasStatus, mNumOutlets, err);
    }

    // Whether the model Buffer was written whole since the last look (see the top).
    bool bufferRewritten() { return mModelBuf.rewritten(this); }

    void replyOutgrown() {
        float bufnum = in0(BufNum);
        mReplies.send("/mss_outgrown", 1, &bufnum);
    }

    // A new model in the Buffer (MSSDef): reloaded in place when it fits, otherwise the
    // old one plays on and the language is told (/mss_outgrown) to make the synth again.
    void followBuffer() {
        if (!bufferRewritten())
            return;
        withModel([&](Parsed p, const ParsedModel& m, Error& err) {
            const Held held = classify(p, m, err);
            if (held == Held::None)
                return false; // not (yet) a model: the old one plays on
            if (held == Held::Outgrown) {
                Print("%s: buffer %g: the new model does not fit this synth (%s); the old one plays until the "
                      "synth is made again (MSSDef does that)\n", UnitName<Dim>::value, double(in0(BufNum)),
                      err.text());
                replyOutgrown();
                return false;
            }
            if (!load(m, err)) {
                Print("%s: buffer %g: the new model failed to load: %s; the old one plays on\n",
                      UnitName<Dim>::value, double(in0(BufNum)), err.text());
                return false; // checked before anything was replaced: the old model plays on
            }
            recovered();
            return true;
        });
    }

    // A parsed model into the instance (checked whole before anything is replaced: one
    // that fails leaves the playing model as it was); its own factor attached.
    bool load(const ParsedModel& m, Error& err) {
        Attach implicit;
        Error implicitErr;
        if (!mInst->load(m, mNumInlets, mNumOutlets, err, implicit, implicitErr))
            return false;
        reportAttach(implicit, implicitErr);
        mOnDiverge = m.header.onDiverge;
        return true;
    }

    // The model Buffer again, when it fits (the reset after a divergence).
    bool loadFromBuffer() {
        return withModel([&](Parsed p, const ParsedModel& m, Error& err) {
            return classify(p, m, err) == Held::Fits && load(m, err);
        });
    }

    // What attaching the implicit solver did, told: pmpd's step runs without a valid factor.
    void reportAttach(Attach a, const Error& err) {
        if (a == Attach::AttachedOld)
            post("%s: the implicit factor was made for other K, D or M values; their differences run "
                 "explicitly (run mssImplicit again)\n", UnitName<Dim>::value);
        else if (a == Attach::Failed)
            post("%s: buffer %g: %s; running pmpd's step instead\n", UnitName<Dim>::value, double(in0(BufNum)),
                 err.text());
    }

    // A factor gone stale while playing (masses made fixed or mobile, created or removed):
    // told once; pmpd's step runs until the masses match it again.
    void checkStale() {
        if (mInst->staleNews())
            Print("%s: the implicit factor no longer fits the model (masses made fixed or mobile, created or "
                  "removed): running pmpd's step; run mssImplicit on the model and reload\n", UnitName<Dim>::value);
    }

    // The readout slots into the state Buffer: live (overwrite its start) or recording
    // (one frame of numChannels slots every stateEvery blocks, frames in a ring).
    void writeState() {
        if (mInst->numSlots() > 0)
            mState.write(this, mName, [this](float* dest, int n) { mInst->writeSlots(dest, n); });
    }

    void bindTables() { unit::bindTables(this, mName, *mInst, mTableWarned); }

    // Links that broke this block: a post and a /mss_broken reply (link index) each, as
    // far as the period's budget goes (the rest counted as dropped).
    void reportBroken() {
        int broken[8];
        int n;
        while ((n = mInst->takeBroken(broken, 8)) > 0)
            for (int k = 0; k < n; ++k) {
                float idx = float(broken[k]);
                post("%s: xlink %d broke\n", UnitName<Dim>::value, broken[k]);
                mReplies.reply("/mss_broken", 1, &idx);
            }
        if (int lost = mInst->takeBrokenLost())
            post("%s: %d more xlinks broke (not listed)\n", UnitName<Dim>::value, lost);
    }

    template <typename... Args> void post(const char* format, Args... args) { mReplies.post(format, args...); }
    void beginPeriod() { mReplies.beginPeriod(); }

    // The model's outputs (the status output, if any, is not one of them).
    int collectOutputs(float** outs) {
        for (int o = 0; o < mNumOutlets; ++o)
            outs[o] = out(o);
        return mNumOutlets;
    }

    void writeStatus(int nSamples) {
        if (!mHasStatus)
            return;
        float* p = out(mNumOutlets);
        for (int s = 0; s < nSamples; ++s)
            p[s] = mDivergence.status();
    }

    void recovered() {
        mDivergence.recovered();
        // control-rate parameters ramp from their current value (not from what they were
        // before a mute: a NaN then would diverge the reloaded model again)
        mInputs.restart(this);
    }

    void run(int nSamples) {
        unit::DenormalGuard flushDenormals;
        beginPeriod();
        followBuffer();
        if (mDivergence.muted()) {
            mInputs.restart(this); // muted: the ramps follow the parameters, keeping no NaN
            silence(nSamples);
            writeStatus(nSamples);
            return;
        }
        float* outs[kMaxOutputsOnStack];
        int n = collectOutputs(outs);
        mInputs.prepare(this, nSamples);
        bindTables();
        float* sampleOuts[kMaxOutputsOnStack];
        const int loops = mClock.loops(mTrigger < 0 ? nullptr : in(mTrigger),
                                       mTrigger >= 0 && inRate(mTrigger) == calc_FullRate ? fullBufferSize() : 1, mLoops);
        const bool finite = mInst->process(mNumInlets, mNumParams, outs, n, nSamples, loops, sampleOuts);
        if (mInst->readoutActive())
            writeState();
        reportBroken();
        checkStale();
        writeStatus(nSamples); // before the check: the check reads every output
        if (!unit::outputsFinite(this, nSamples) || !finite)
            diverged(nSamples);
        else
            mDivergence.finite(); // a reset or clamped model runs finite again
        writeStatus(nSamples);
    }

    // Never let NaN or Inf reach a bus: this block is silent, then what the user chose.
    // Told once (a post and a /mss_diverged reply) until the model runs finite again.
    void diverged(int nSamples) {
        switch (mOnDiverge) {
        case format::OnDiverge::Reset:
            mDivergence.diverged(this, mName, 2.f, !loadFromBuffer(), "The model was reloaded.", nSamples);
            break;
        case format::OnDiverge::Clamp:
            mInst->sanitize();
            mDivergence.diverged(this, mName, 3.f, false, "The state was clamped and runs on.", nSamples);
            break;
        default:
            mDivergence.diverged(this, mName, 1.f, true, "Send 'reset' or 'reload', or lower stiffness / raise mass",
                                 nSamples);
            break;
        }
    }

    void next_a(int nSamples) { run(nSamples); }
    void next_k(int) { run(1); }

    // A UGen that could not start: silence, and a /mss_outgrown reply when a model arrives
    // in its Buffer (so that MSSDef makes the synth again, now that it can start).
    // (The budget its commands' posts and refusals take goes on.)
    void waitForModel(int nSamples) {
        beginPeriod();
        silence(nSamples);
        if (mDeclared && bufferRewritten()
            && withModel([](Parsed p, const ParsedModel&, Error&) { return p != Parsed::NoModel; }))
            replyOutgrown();
    }

    Instance* mInst; // the model: network, readout, solver and scratch (in mMemory)
    unit::BoundBuffer mModelBuf; // the model Buffer, followed (its whole writes)
    bool mDeclared;            // the SynthDef declares the inputs and outputs this UGen uses
    void* mMemory;
    unit::SignalTable mInputs; // the signal inputs, then the parameters (ramped), in the instance's scratch
    unit::StateWriter mState; // the readout slots into stateBuf
    int mNumInlets;
    int mNumParams;
    int mLoops;
    int mTrigger = -1; // the step trigger's input (-1: none, every block steps)
    unit::StepClock mClock;
    int mNumOutlets; // the model's outputs (without the status output)
    bool mDouble;
    bool mHasStatus;
    format::OnDiverge mOnDiverge;
    bool mTableWarned;
    Reply mReply; // a query's answer, sent as a node reply
    Changes mChanges; // what a structure command made or changed, replied done
    unit::NodeReplies mReplies; // node replies and posts per control period (the budget)
};

template <int Dim, int C> void unitCommand(Unit* unit, sc_msg_iter* args) {
    static_cast<MSSUnit<Dim>*>(unit)->command(kCommands[C], args);
}

template <int Dim> void reloadCommand(Unit* unit, sc_msg_iter*) { static_cast<MSSUnit<Dim>*>(unit)->reload(); }

template <int Dim> void integratorCommand(Unit* unit, sc_msg_iter* args) {
    static_cast<MSSUnit<Dim>*>(unit)->integrator(args);
}

template <int Dim, std::size_t... C> void registerCommands(std::index_sequence<C...>) {
    (DefineUnitCmd(UnitName<Dim>::value, kCommands[C].name, &unitCommand<Dim, int(C)>), ...);
    DefineUnitCmd(UnitName<Dim>::value, "reload", &reloadCommand<Dim>);
    DefineUnitCmd(UnitName<Dim>::value, "integrator", &integratorCommand<Dim>);
}

void registerDefine(InterfaceTable* table); // MSSDefine.cpp

template <int Dim> void registerNetwork() {
    registerUnit<MSSUnit<Dim>>(ft, UnitName<Dim>::value, true);
    registerCommands<Dim>(std::make_index_sequence<kNumCommands> {});
}

} // namespace mss

PluginLoad(MSSUGens) {
    ft = inTable;
    mss::readCounterStart();
    mss::registerNetwork<1>();
    mss::registerNetwork<2>();
    mss::registerNetwork<3>();
    mss::registerDefine(inTable);
}
