// MSS1D, MSS2D, MSS3D: the generic mass-spring network UGens (pmpd~, pmpd2d~, pmpd3d~).
//
// A thin wrapper over mss::ModelInstance (mss_instance.hpp) on the shared unit base
// (plugins/common/mss_unit_base.hpp): reads and validates the model Buffer at
// construction, takes all memory from one RTAlloc block, steps the network every
// sample (.ar) or every control block (.kr), and maps pmpd~'s messages to unit commands.
//
// Inputs: plugins/common/mss_ports.hpp (network(); mirrored in classes/MSSNetwork.sc).
// Unit commands (pmpd~'s messages, "reload", "integrator"), their replies and posts, what
// a new model in the Buffer does (MSSDef), the checks at construction, the outputs (the
// readout's, the status output) and what a divergence does: the engine's network host
// (mss_host.hpp, its header); this file reads the inputs, takes the memory, runs the calc
// function, posts and sends. Node replies and posts are budgeted per control period
// (mss_node_replies.hpp, mss_message_budget.hpp).

#include "SC_PlugIn.hpp"
#include "mss_counters.hpp"
#include "mss_host.hpp"

#include <algorithm>
#include <new>
#include <utility>

static InterfaceTable* ft;

#include "mss_node_replies.hpp"
#include "mss_step_clock.hpp"
#include "mss_unit_base.hpp"

namespace mss {

using namespace host; // the inputs' names (Input)

static_assert(FirstSignal == ports::kNetworkFixed, "mss_ports.hpp reads the same layout");

template <int Dim> struct UnitName;
template <> struct UnitName<1> { static constexpr const char* value = "MSS1D"; };
template <> struct UnitName<2> { static constexpr const char* value = "MSS2D"; };
template <> struct UnitName<3> { static constexpr const char* value = "MSS3D"; };

template <int Dim> class MSSUnit : public unit::UnitBase {
public:
    using Host = host::NetworkHost<Dim>;

    MSSUnit(): UnitBase(UnitName<Dim>::value) {
        mMemory = nullptr;
        mState.block = counterStart(); // 0 (tests: near a 32-bit limit)
        mState.frame = counterStart();
        mTableWarned = false;
        mDeclared = false; // (setUp checks the declaration before any input is read)
        mHost.configure(int(numOutputs()), 0, 0, bufferSize());
        // the state-reply queue: here, once, even for a UGen that fails (its refusals)
        if (!mReplies.attach(this, mName) || !setUp()) {
            mHost.clear(); // a failed model plays silence; the destructor still frees memory
            failed();      // and waits for a model it can start with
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
        mHost.instance()->writeOutputs(outs, collectOutputs(outs));
        writeStatus(1);
    }

    ~MSSUnit() {
        if (mMemory)
            RTFree(mWorld, mMemory);
        mReplies.release();
    }

    // One pmpd message, from /u_cmd nodeID ugenIndex "name" args..., run by the host
    // (mss_host.hpp), its done or refused replies sent. It runs only when the reply queue
    // has room for all the state replies it can send (mss_message_budget.hpp): otherwise
    // not at all, and counted (/mss_dropped), so that the language, which changes its
    // model only from those replies, agrees with the server either way.
    void tableCommand(int row, sc_msg_iter* args) {
        const CommandSpec& cmd = kCommands[row];
        if (!mReplies.admit(maxStateReplies(cmd.op)))
            return;
        float argv[host::kMaxCommandArgs];
        int argc;
        const bool numeric = unit::numberArgs(args, argv, host::kMaxCommandArgs, argc);
        Error err;
        const host::CommandOutcome r = mHost.command(cmd, argv, argc, numeric, err);
        if (r.ignored)
            post("%s: %s ignored: %s\n", mName, cmd.name, r.ignored);
        else if (r.refused)
            post("%s: %s\n", mName, err.text());
        if (r.refused) {
            mReplies.state(kRefusedReply, 2, r.refusedReply);
        } else {
            if (r.recovered)
                recovered();
            mHost.doneReplies(cmd, [this](int n, const float* v) { mReplies.state(kDoneReply, n, v); });
            if (!mWorld->mRealTime)
                mReplies.printAnswer(mHost.answer()); // NRT: nobody hears the node replies (scsynth drops them)
            mReplies.answer(mHost.answer()); // a query's answer: /mss_<query> nodeID ugenIndex values...
        }
        if (!r.ran)
            return;
        if (r.truncated)
            post("%s: %s: the reply was cut to %d values\n", mName, cmd.name, Reply::kMaxSingle);
        bindTables(); // a command may have named new tables (tabLink, iMatrix)
    }

    // /u_cmd ... "reload": read the model Buffer again (after b_setn, or to recover).
    // One that fails changes nothing: the model plays on (or stays muted) as it was.
    void reload() {
        Error err;
        const bool tried = mHost.instance() != nullptr;
        Note n;
        if (mHost.reloadNote(tried, tried ? takeBuffer(err) : host::Take::NotAModel, err, n))
            post("%s: %s\n", mName, n.text());
    }

    // /u_cmd ... "integrator" scheme [substeps] (mss_host.hpp): this UGen steps its model
    // with another scheme and sub-steps until reload; the implicit one needs its factor.
    void integrator(sc_msg_iter* args) {
        Note n;
        const float code = args->getf(-1.f);
        if (!mHost.integrator(code, args->getf(float(mHost.substeps())), n)) {
            post("%s: %s\n", mName, n.text());
            return;
        }
        withModel([&](Parsed p, const ParsedModel& m, Error&) {
            Error err;
            reportAttach(mHost.instance()->attachImplicit(p != Parsed::NoModel ? &m : nullptr, err), err);
            return true;
        });
    }

private:
    static constexpr int kMaxOutputsOnStack = ports::kMaxNetworkOutputs;

    // The first model, checked, parsed, planned, made and loaded by the host (its order).
    bool setUp() {
        if (!unit::checkDeclaration<FirstSignal>(this, mName, ports::network))
            return false;
        mDeclared = true;
        mModelBuf.bind(this, in0(BufNum));
        mState.buffer.bind(this, in0(StateBuf));
        float in[StateEvery + 1]; // the init-time inputs the host reads
        for (int i = 0; i <= StateEvery; ++i)
            in[i] = in0(i);
        SndBuf* buf = mModelBuf.find(this);
        Note why;
        Attach implicit;
        Error implicitErr;
        auto setUp = [&] {
            const bool stateIsModel = buf && mState.buffer.given() && mState.buffer.find(this) == buf;
            const host::SetupInputs s { in, buf != nullptr, buf ? buf->data : nullptr, buf ? long(buf->samples) : 0,
                                        stateIsModel };
            return mHost.setUp(s, [this](std::size_t bytes) { return mMemory = RTAlloc(mWorld, bytes); }, why,
                               implicit, implicitErr);
        };
        bool ok = !buf && setUp(); // (no Buffer: refused, nothing to lock)
        if (buf) {
            LOCK_SNDBUF_SHARED(buf); // the model is parsed once, under its lock, for the memory and the load
            ok = setUp();
        }
        if (!ok)
            return MSS_UNIT_FAIL(mName, "%s", why.text());
        const int trigger = FirstSignal + mHost.numInlets() + mHost.numParams(); // pmpd's clock: the .kr step trigger
        mTrigger = int(numInputs()) > trigger && mCalcRate != calc_FullRate ? trigger : -1;
        mState.every = in0(StateEvery) >= 1.f && in0(StateEvery) < 1e6f ? int(in0(StateEvery)) : 0;
        ModelInstance<Dim>& inst = *mHost.instance();
        mInputs = { inst.signals, inst.scratch, FirstSignal, mHost.numInlets(), mHost.numParams() };
        reportAttach(implicit, implicitErr);
        mInputs.restart(this); // the first ramp starts from the current value
        mReplies.attachDeferred(mHost.deferredStorage(), mHost.replyFloats()); // (in mMemory)
        return true;
    }

    // Parses the model Buffer once, under its lock, and hands f what it holds (f returns
    // a bool, returned here; m.data is valid only inside f).
    template <typename F> bool withModel(F&& f) {
        Error err;
        ParsedModel m; // (no data: NoModel, err says why)
        return mModelBuf.withData(this, err, [&](const float* d, long n) { return f(mHost.parse(d, n, m, err), m, err); });
    }

    // The model Buffer, taken by the host (mss_host.hpp): loaded in place when it fits.
    // recover: the UGen runs again (not in the reset after a divergence, which still reports it).
    host::Take takeBuffer(Error& why, bool recover = true) {
        host::Take take = host::Take::NotAModel;
        withModel([&](Parsed p, const ParsedModel& m, Error& err) {
            Attach implicit;
            Error implicitErr;
            take = mHost.take(p, m, err, implicit, implicitErr);
            why = err;
            if (take == host::Take::Loaded)
                reportAttach(implicit, implicitErr);
            if (take == host::Take::Loaded && recover)
                recovered();
            return true;
        });
        return take;
    }

    // A new model in the Buffer (MSSDef): reloaded in place when it fits, otherwise the
    // old one plays on and the language is told (/mss_outgrown) to make the synth again.
    void followBuffer() {
        if (!mModelBuf.rewritten(this))
            return;
        Error err;
        const host::Take take = takeBuffer(err);
        Note n;
        if (Host::followNote(take, err, in0(BufNum), n))
            Print("%s: %s\n", mName, n.text());
        if (take == host::Take::Outgrown)
            replyOutgrown();
    }

    void replyOutgrown() {
        float bufnum = in0(BufNum);
        mReplies.send("/mss_outgrown", 1, &bufnum);
    }

    // What attaching the implicit solver did, told: pmpd's step runs without a valid factor.
    void reportAttach(Attach a, const Error& err) {
        Note n;
        if (Host::attachNote(a, err, in0(BufNum), n))
            post("%s: %s\n", mName, n.text());
    }

    void bindTables() { unit::bindTables(this, mName, *mHost.instance(), mTableWarned); }

    template <typename... Args> void post(const char* format, Args... args) { mReplies.post(format, args...); }

    // The model's outputs (the status output, if any, is not one of them).
    int collectOutputs(float** outs) {
        for (int o = 0; o < mHost.numOutlets(); ++o)
            outs[o] = out(o);
        return mHost.numOutlets();
    }

    void writeStatus(int nSamples) {
        if (!mHost.hasStatus())
            return;
        float* p = out(mHost.numOutlets());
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
        mReplies.beginPeriod();
        followBuffer();
        if (mDivergence.muted()) {
            mInputs.restart(this); // muted: the ramps follow the parameters, keeping no NaN
            silence(nSamples);
            writeStatus(nSamples);
            return;
        }
        ModelInstance<Dim>& inst = *mHost.instance();
        float* outs[kMaxOutputsOnStack];
        const int n = collectOutputs(outs);
        mInputs.prepare(this, nSamples);
        bindTables();
        float* sampleOuts[kMaxOutputsOnStack];
        const int loops = mClock.loops(mTrigger < 0 ? nullptr : in(mTrigger),
                                       mTrigger >= 0 && inRate(mTrigger) == calc_FullRate ? fullBufferSize() : 1,
                                       mHost.loops());
        const bool finite =
            inst.process(mHost.numInlets(), mHost.numParams(), outs, n, nSamples, loops, sampleOuts);
        unit::writeTables(this, mName, inst); // the table outputs, at the end of the step, under their locks
        if (inst.readoutActive() && inst.numSlots() > 0) // the readout slots into stateBuf
            mState.write(this, mName, [&inst](float* dest, int k) { inst.writeSlots(dest, k); });
        unit::reportBroken(mReplies, mName, inst); // a post and a /mss_broken reply each
        if (inst.staleNews()) // told once; pmpd's step runs until the masses match the factor again
            Print("%s: the implicit factor no longer fits the model (masses made fixed or mobile, created or "
                  "removed): running pmpd's step; run mssImplicit on the model and reload\n", mName);
        writeStatus(nSamples); // before the check: the check reads every output
        if (!unit::outputsFinite(this, nSamples) || !finite)
            diverged(inst, nSamples);
        else
            mDivergence.finite(); // a reset or clamped model runs finite again
        writeStatus(nSamples);
    }

    // Never let NaN or Inf reach a bus: this block is silent, then what the user chose
    // (mss_host.hpp's divergeAction). Told once (a post and a /mss_diverged reply) until
    // the model runs finite again.
    void diverged(ModelInstance<Dim>& inst, int nSamples) {
        const host::DivergeAction a = host::divergeAction(mHost.onDiverge());
        Error err;
        const bool mute = a.mute || (a.reload && takeBuffer(err, false) != host::Take::Loaded);
        if (a.clamp)
            inst.sanitize();
        mDivergence.diverged(this, mName, a.status, mute, a.advice, nSamples);
    }

    void next_a(int nSamples) { run(nSamples); }
    void next_k(int) { run(1); }

    // A UGen that could not start: silence, and a /mss_outgrown reply when a model arrives
    // in its Buffer (so that MSSDef makes the synth again, now that it can start).
    // (The budget its commands' posts and refusals take goes on.)
    void waitForModel(int nSamples) {
        mReplies.beginPeriod();
        silence(nSamples);
        if (mDeclared && mModelBuf.rewritten(this)
            && withModel([](Parsed p, const ParsedModel&, Error&) { return p != Parsed::NoModel; }))
            replyOutgrown();
    }

    Host mHost; // the model (an instance in mMemory) and what the UGen decides
    unit::BoundBuffer mModelBuf; // the model Buffer, followed (its whole writes)
    bool mDeclared;            // the SynthDef declares the inputs and outputs this UGen uses
    void* mMemory;
    unit::SignalTable mInputs; // the signal inputs, then the parameters (ramped), in the instance's scratch
    unit::StateWriter mState; // the readout slots into stateBuf
    int mTrigger = -1; // the step trigger's input (-1: none, every block steps)
    unit::StepClock mClock;
    bool mTableWarned;
    unit::NodeReplies mReplies; // node replies and posts per control period (the budget)
};

void registerDefine(InterfaceTable* table); // MSSDefine.cpp

template <int Dim> void registerNetwork() {
    registerUnit<MSSUnit<Dim>>(ft, UnitName<Dim>::value, true);
    using U = MSSUnit<Dim>;
    const char* name = UnitName<Dim>::value;
    unit::defineTableCommands<U>(name, [](int c) { return kCommands[c].name; },
                                 std::make_index_sequence<kNumCommands> {});
    DefineUnitCmd(name, "reload", &unit::plainCommand<U, &U::reload>);
    DefineUnitCmd(name, "integrator", &unit::memberCommand<U, &U::integrator>);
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
