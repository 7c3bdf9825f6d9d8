// MSS1D, MSS2D, MSS3D: the generic mass-spring network UGens (pmpd~, pmpd2d~, pmpd3d~).
//
// A thin wrapper over mss::ModelInstance (mss_instance.hpp): takes all memory from one
// RTAlloc block, steps the network every sample (.ar) or every control block (.kr, or at
// each step trigger: mss_step_clock.hpp), and maps pmpd~'s messages to unit commands.
//
// Inputs: plugins/common/mss_ports.hpp (network(); mirrored in classes/MSSNetwork.sc).
// What the UGen decides (the checks at construction, the commands and their replies, what
// a new model in the Buffer means, the divergence action): the engine's network host
// (mss_host.hpp, its header). The SC side it shares: the model Buffer parsed, taken and
// followed (MSSDef) in plugins/common/mss_model_follower.hpp; the failure path, the
// status output and the divergence policy in mss_unit_base.hpp; node replies and posts,
// budgeted per control period, in mss_node_replies.hpp. This file reads the inputs, takes
// the memory and runs the calc function.

#include "SC_PlugIn.hpp"
#include "mss_counters.hpp"
#include "mss_host.hpp"

#include <utility>

static InterfaceTable* ft;

#include "mss_model_follower.hpp"
#include "mss_step_clock.hpp"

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
        mTableWarned = false;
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
        mHost.instance()->writeOutputs(outs, outputPointers(outs, mHost.numOutlets())); // (not the status output)
        writeStatus(1); // (mss_unit_base.hpp)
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
        // a long answer still goes out from the storage this query would answer into
        if (roleOf(cmd.op) == Role::Query && mReplies.busy())
            return mReplies.refuseBusy(cmd.name, Host::rowOf(cmd), float(int(Refusal::Busy)));
        float argv[host::kMaxCommandArgs];
        int argc;
        const bool numeric = unit::numberArgs(args, argv, host::kMaxCommandArgs, argc);
        Error err;
        const host::CommandOutcome r = mHost.command(cmd, argv, argc, numeric, err);
        mReplies.tell(mHost, cmd, r, err); // posts, the done or refused replies, a query's answer
        if (r.recovered)
            recovered();
        if (r.ran)
            bindTables(); // a command may have named new tables (tabLink, iMatrix)
    }

    // /u_cmd ... "reload": read the model Buffer again (after b_setn, or to recover).
    // One that fails changes nothing: the model plays on (or stays muted) as it was.
    void reload() {
        Error err;
        const bool tried = mHost.instance() != nullptr;
        Note n;
        if (mHost.reloadNote(tried, tried ? take(err) : host::Take::NotAModel, err, n))
            post("%s: %s\n", mName, n.text());
    }

    // /u_cmd ... "answerAck" n: the language handled n more replies of a long answer
    // (MSSController sends it per reply): the next ones may go.
    void answerAck(sc_msg_iter* args) { mReplies.acknowledge(args->geti(1)); }

    // /u_cmd ... "integrator" scheme [substeps] (mss_host.hpp): this UGen steps its model
    // with another scheme and sub-steps until reload; the implicit one needs its factor.
    void integrator(sc_msg_iter* args) {
        Note n;
        const float code = args->getf(-1.f);
        if (!mHost.integrator(code, args->getf(float(mHost.substeps())), n)) {
            post("%s: %s\n", mName, n.text());
            return;
        }
        mModel.reattach(mHost);
    }

private:
    static constexpr int kMaxOutputsOnStack = ports::kMaxNetworkOutputs;

    // The first model, checked, parsed, planned, made and loaded by the host (its order).
    bool setUp() {
        if (!unit::checkDeclaration<FirstSignal>(this, mName, ports::network))
            return false;
        mModel.bind(this, mName, mReplies, in0(BufNum));
        mState.bind(this, in0(StateBuf), in0(StateEvery));
        float in[StateEvery + 1]; // the init-time inputs the host reads
        for (int i = 0; i <= StateEvery; ++i)
            in[i] = in0(i);
        Note why;
        Attach implicit;
        Error implicitErr;
        // the model is parsed once, under its lock, for the memory and the load
        if (!mModel.buffer().locked(this, [&](SndBuf* buf) {
                const bool stateIsModel = buf && mState.buffer.given() && mState.buffer.find(this) == buf;
                const host::SetupInputs s { in, buf != nullptr, buf ? buf->data : nullptr,
                                            buf ? long(buf->samples) : 0, stateIsModel };
                return mHost.setUp(s, [this](std::size_t bytes) { return mMemory = RTAlloc(mWorld, bytes); }, why,
                                   implicit, implicitErr);
            }))
            return MSS_UNIT_FAIL(mName, "%s", why.text());
        mTrigger = mHost.triggerInput(int(numInputs())); // (declared only at control rate: checkDeclaration)
        setStatusOutput(mHost.hasStatus() ? mHost.numOutlets() : -1);
        ModelInstance<Dim>& inst = *mHost.instance();
        mInputs = { inst.signals, inst.scratch, FirstSignal, mHost.numInlets(), mHost.numParams() };
        mModel.reportAttach(implicit, implicitErr);
        mInputs.restart(this); // the first ramp starts from the current value
        return true;
    }

    // The model Buffer taken (mss_model_follower.hpp). recover: the UGen runs again (not
    // in the reset after a divergence, which still reports it).
    host::Take take(Error& why, bool recover = true) {
        const host::Take taken = mModel.take(mHost, why);
        if (taken == host::Take::Loaded && recover)
            recovered();
        return taken;
    }

    void bindTables() { unit::bindTables(this, mName, *mHost.instance(), mTableWarned); }

    template <typename... Args> void post(const char* format, Args... args) { mReplies.post(format, args...); }

    void recovered() {
        mDivergence.recovered();
        // control-rate parameters ramp from their current value (not from what they were
        // before a mute: a NaN then would diverge the reloaded model again)
        mInputs.restart(this);
    }

    void run(int nSamples) {
        unit::DenormalGuard flushDenormals;
        mReplies.beginPeriod();
        if (mModel.follow(mHost)) // a new model in the Buffer (MSSDef), loaded in place
            recovered();
        if (mDivergence.muted()) {
            mInputs.restart(this); // muted: the ramps follow the parameters, keeping no NaN
            mutedBlock(nSamples);
            return;
        }
        ModelInstance<Dim>& inst = *mHost.instance();
        float* outs[kMaxOutputsOnStack];
        const int n = outputPointers(outs, mHost.numOutlets()); // the model's (not the status output)
        mInputs.prepare(this, nSamples);
        bindTables();
        const int loops = mClock.loops(mTrigger < 0 ? nullptr : in(mTrigger),
                                       mTrigger >= 0 && inRate(mTrigger) == calc_FullRate ? fullBufferSize() : 1,
                                       mHost.loops());
        const bool finite =
            inst.process(mHost.numInlets(), mHost.numParams(), outs, n, nSamples, loops);
        unit::writeTables(this, mName, inst); // the table outputs, at the end of the step, under their locks
        if (inst.readoutActive() && inst.numSlots() > 0) // the readout slots into stateBuf
            mState.write(this, mName, [&inst](float* dest, int k) { inst.writeSlots(dest, k); });
        unit::reportBroken(mReplies, mName, inst); // a post and a /mss_broken reply each
        Note stale;
        if (mHost.staleNote(stale)) // told once; pmpd's step runs until the masses match the factor again
            Print("%s: %s\n", mName, stale.text());
        // Never let NaN or Inf reach a bus: a block that is not finite is silent, then what
        // the user chose (mss_host.hpp's divergeAction), told once until it runs finite again.
        const host::DivergeAction a = host::divergeAction(mHost.onDiverge());
        finiteOr(finite, nSamples, a.status, a.advice, [&] {
            Error err;
            const bool mute = a.mute || (a.reload && take(err, false) != host::Take::Loaded);
            if (a.clamp)
                inst.sanitize();
            return mute;
        });
    }

    void next_a(int nSamples) { run(nSamples); }
    void next_k(int) { run(1); }

    // A UGen that could not start: silence, and a /mss_outgrown reply when a model arrives
    // in its Buffer (so that MSSDef makes the synth again, now that it can start).
    // (The budget its commands' posts and refusals take goes on.)
    void waitForModel(int nSamples) {
        mReplies.beginPeriod();
        silence(nSamples);
        mModel.wait(mHost);
    }

    Host mHost; // the model (an instance in mMemory) and what the UGen decides
    unit::ModelFollower<Host> mModel; // the model Buffer, followed (its whole writes)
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
    DefineUnitCmd(name, "answerAck", &unit::memberCommand<U, &U::answerAck>);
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
