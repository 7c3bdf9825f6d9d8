// MSS1D, MSS2D, MSS3D: the generic mass-spring network UGens (pmpd~, pmpd2d~, pmpd3d~).
//
// A thin wrapper over mss::Network: reads and validates the model Buffer at
// construction, takes all memory from one RTAlloc block, steps the network every
// sample (.ar) or every control block (.kr), and maps pmpd~'s messages to unit commands.
//
// Inputs (mirror MSSNetwork.sc):
//   0 bufnum        ir  model Buffer (layout: plugins/engine/mss_model_format.hpp)
//   1 loops         ir  sub-steps per sample (nLoop), >= 1
//   2 numInlets     ir  how many signal inputs follow
//   3 numParams     ir  how many parameter inputs follow them
//   4..8 capacity   ir  masses, links, NLlinks, input and output bindings (0: the model's own);
//                       xlinks (nonlinear-law links) and force tables get 64 spare places for commands
//   9 stateBuf      ir  Buffer the readout slots go to every block (-1: none)
//   10 stateEvery   ir  0: the slots overwrite the Buffer's start (live state); n >= 1: record
//                       one frame (numChannels slots) every n blocks, frames in a ring
//   11..            signal inputs (any rate), then parameter inputs (any rate)
// Unit commands: pmpd~'s message set (mss_commands.hpp), "reload", and "integrator scheme
// [substeps]" (this UGen's own choice, overriding the model's until reload). A reload
// checks the whole Buffer before it replaces anything: one that fails keeps the playing
// model. Node replies and posts are budgeted per control period (mss_message_budget.hpp):
// the done/refused replies of the structure protocol are never dropped: they queue in a
// FIFO (its RT memory taken at construction), and a command runs only if the FIFO has room
// for all the replies it can send; one that has not is not run, and /mss_dropped nodeID
// ugenIndex replies posts notApplied (at most once a second) says how many were not.
// Outputs: as many as the SynthDef declares; outputs nobody binds stay at 0. The model's
// readout section (mss_readout.hpp) adds its probes and statistics to their outputs. With a
// status output (model header, mss_model_format.hpp) the last one is the state:
// 0 running, 1 muted after a divergence, 2 reset after one, 3 clamped after one.
//
// The model header also chooses the stepping scheme, sub-steps, float or double state
// (an mss::Network<Dim, float> or <Dim, double>, with a Readout of the same type) and
// what a divergence does. Force tables (table links, iMatrix) read Buffers, bound every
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
// when a model arrives. The mssDefine BufGen makes such a write:
//   /b_gen modelBuf "mssDefine" sourceBuf
//   copies the model in sourceBuf into modelBuf, in new memory of the larger of the two
//   sizes (zeros after the model), swapped in between two blocks: a playing UGen never
//   reads a half-written model.

#include "SC_PlugIn.hpp"
#include "mss_commands.hpp"
#include "mss_counters.hpp"
#include "mss_implicit.hpp"
#include "mss_message_budget.hpp"
#include "mss_readout.hpp"

#include <algorithm>
#include <cstring>
#include <new>
#include <utility>

static InterfaceTable* ft;

#include "mss_unit_support.hpp"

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
constexpr int kMaxLoops = 1024;

template <int Dim> struct UnitName;
template <> struct UnitName<1> { static constexpr const char* value = "MSS1D"; };
template <> struct UnitName<2> { static constexpr const char* value = "MSS2D"; };
template <> struct UnitName<3> { static constexpr const char* value = "MSS3D"; };

template <int Dim> class MSSUnit : public SCUnit {
public:
    MSSUnit() {
        mNet = nullptr;
        mNet64 = nullptr;
        mReadout = nullptr;
        mReadout64 = nullptr;
        mSolver = nullptr;
        mSolver64 = nullptr;
        mSolverSpace = nullptr;
        mSolverArrays = nullptr;
        mSolverBytes = 0;
        mStaleReported = false;
        mMemory = nullptr;
        mDiverged = false;
        mReported = false;
        mStatus = 0.f;
        mNumOutlets = int(numOutputs());
        mStateWarned = false;
        mStateBlock = counterStart(); // 0 (tests: near a 32-bit limit)
        mStateFrame = counterStart();
        mNumInlets = 0;
        mNumParams = 0;
        mTableWarned = false;
        mReadoutBytes = 0;
        mDouble = false;
        mHasStatus = false;
        mBufWrites = 0;
        mDeclared = false; // (setUp checks the declaration before any input is read)
        // the state-reply queue: here, once, even for a UGen that fails (its refusals)
        mStateReplies = RTAlloc(mWorld, MessageBudget::stateBytes());
        mBudget.attach(mStateReplies);
        if (!mStateReplies)
            Print("%s: not enough real-time memory for the reply queue (%.1f KB); raise ServerOptions.memSize\n",
                  UnitName<Dim>::value, double(MessageBudget::stateBytes()) / 1024.0);
        if (!mStateReplies || !setUp()) {
            mNet = nullptr; // a failed model plays silence; the destructor still frees memory
            mNet64 = nullptr;
            mCalcFunc = make_calc_function<MSSUnit, &MSSUnit::waitForModel>();
            silence(1);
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
        withNetAndReadout([&](auto& net, auto& ro) {
            net.writeOutputs(outs, n, 0);
            if (ro.active())
                ro.writeOutputs(net, outs, n, 0);
        });
        writeStatus(1);
    }

    ~MSSUnit() {
        if (mMemory)
            RTFree(mWorld, mMemory);
        if (mStateReplies)
            RTFree(mWorld, mStateReplies);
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
        if (!mBudget.admit(maxStateReplies(cmd.op)))
            return;
        if (!mNet && !mNet64) {
            post("%s: %s ignored: no model is loaded (see the error above)\n", UnitName<Dim>::value, cmd.name);
            refused(row, Refusal::NoModel);
            return;
        }
        float argv[kMaxCommandArgs];
        int argc = 0;
        while (args->remain() > 0 && args->tags && args->tags[args->count]) {
            char tag = args->nextTag();
            if (tag != 'f' && tag != 'i' && tag != 'd') {
                post("%s: %s ignored: arguments must be numbers (group names are resolved by MSSController)\n",
                     UnitName<Dim>::value, cmd.name);
                refused(row, Refusal::BadArgument);
                return;
            }
            float v = args->getf();
            if (argc < kMaxCommandArgs)
                argv[argc++] = v;
        }
        Error err;
        mReply.start(nullptr);
        mChanges.count = 0;
        CommandContext ctx { mNumInlets, mNumOutlets, &mReply, &mChanges };
        bool ok = false;
        withNet([&](auto& net) { ok = runCommand(net, cmd, argv, argc, ctx, err); });
        if (!ok) {
            post("%s: %s\n", UnitName<Dim>::value, err.text());
            refused(row, Refusal(err.reason()));
        } else {
            if (cmd.op == Op::Reset)
                recovered();
            replyChanges(row);
            if (!mWorld->mRealTime)
                printAnswer(mReply); // NRT: nobody hears the node replies (scsynth drops them)
            mBudget.answer(mReply, sender()); // a query's answer: /mss_<query> nodeID ugenIndex values...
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

    // Every node reply this UGen sends goes through here (the state replies and the
    // queries' answers through mBudget first).
    void sendNodeReply(const char* path, int n, const float* values) {
        SendNodeReply(&mParent->mNode, mParentIndex, path, n, values);
    }

    void refused(float row, Refusal why) {
        const float v[2] = { row, float(int(why)) };
        mBudget.state(kRefusedReply, 2, v, sender());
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
            } else if (c.record != kRecordAll)
                withNet([&](auto& net) { n = recordOf(net, c.record, c.index, v + 3); });
            mBudget.state(kDoneReply, 3 + n, v, sender());
        }
    }

    // /u_cmd ... "reload": read the model Buffer again (after b_setn, or to recover).
    // One that fails changes nothing: the model plays on (or stays muted) as it was.
    void reload() {
        if (!mNet && !mNet64) {
            post("%s: reload ignored: the UGen has no memory (see the error above)\n", UnitName<Dim>::value);
            return;
        }
        Error err;
        if (inspectBuffer(err) != BufferModel::Fits || !loadFromBuffer(err)) {
            post("%s: reload failed: %s; the previous model plays on\n", UnitName<Dim>::value, err.text());
            return;
        }
        recovered();
    }

    // /u_cmd ... "integrator" scheme [substeps]: this UGen steps its model with another
    // scheme (mss::Scheme's codes) and sub-steps (default: as they are), until reload.
    // The implicit scheme needs a factor for those sub-steps in the model Buffer.
    void integrator(sc_msg_iter* args) {
        const char* name = UnitName<Dim>::value;
        if (!mNet && !mNet64) {
            post("%s: integrator ignored: no model is loaded (see the error above)\n", name);
            return;
        }
        const float code = args->getf(-1.f);
        float substeps = -1.f;
        withNet([&](auto& net) { substeps = args->getf(float(net.substeps())); });
        if (!(code >= 0.f && code < float(int(Scheme::Count)) && code == std::floor(code))
            || !(substeps >= 1.f && substeps <= float(kMaxSubsteps) && substeps == std::floor(substeps))) {
            post("%s: integrator %g (sub-steps %g) ignored: 0 pmpd, 1 Verlet, 2 Forest-Ruth or 3 implicit, "
                 "with 1 to %d sub-steps\n", name, double(code), double(substeps), kMaxSubsteps);
            return;
        }
        SndBuf* buf = findBuffer();
        withNet([&](auto& net) {
            net.setScheme(Scheme(int(code)), int(substeps));
            ModelHeader h;
            Error err;
            if (!buf || !buf->data) {
                attachImplicit(net, nullptr, h);
                return;
            }
            LOCK_SNDBUF_SHARED(buf);
            if (readHeader(buf->data, long(buf->samples), h, err))
                attachImplicit(net, buf->data, h);
            else
                attachImplicit(net, nullptr, h);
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
        mBufWrites = unit::bufferWrites(this, in0(BufNum));
        // init-time numbers are checked as floats before becoming ints (a cast of NaN or of
        // a float beyond int's range is undefined)
        const int inlets = ports::countOf(in0(NumInlets), ports::kMaxNetworkSignals);
        const int params = ports::countOf(in0(NumParams), ports::kMaxNetworkSignals);
        if (inlets < 0 || params < 0) {
            Print("%s: numInlets and numParams must be whole numbers from 0 to %d (got %g, %g); rebuild the "
                  "SynthDef\n", name, ports::kMaxNetworkSignals, double(in0(NumInlets)), double(in0(NumParams)));
            return false;
        }
        mNumInlets = inlets;
        mNumParams = params;
        const float loops = in0(Loops);
        if (!(loops >= 1.f && loops <= float(kMaxLoops))) {
            Print("%s: loops must be between 1 and %d (got %g)\n", name, kMaxLoops, double(loops));
            return false;
        }
        mLoops = int(loops);

        SndBuf* buf = findBuffer();
        if (!buf) {
            Print("%s: model buffer %g does not exist\n", name, double(in0(BufNum)));
            return false;
        }
        ModelHeader header;
        readout::Counts readoutCounts;
        {
            LOCK_SNDBUF_SHARED(buf);
            if (!buf->data || !readHeader(buf->data, long(buf->samples), header, err)) {
                Print("%s: buffer %g: %s\n", name, double(in0(BufNum)), buf->data ? err.text() : "not allocated");
                return false;
            }
            // the readout's counts, for its memory (loadFromBuffer checks the rest)
            if (header.dim == Dim
                && !Readout<Dim>::measure(buf->data + header.readoutOffset, header.readoutSize, header.counts,
                                          int(numOutputs()) - (header.statusOutput ? 1 : 0), readoutCounts, err,
                                          {})) {
                Print("%s: buffer %g: %s\n", name, double(in0(BufNum)), err.text());
                return false;
            }
        }
        mStateBufNum = in0(StateBuf);
        if (mStateBufNum >= 0.f && unit::findBuffer(this, mStateBufNum) == buf) {
            Print("%s: stateBuf %g is the model Buffer itself (the state would overwrite the model); give it a "
                  "Buffer of its own\n", name, double(mStateBufNum));
            return false;
        }
        mStateEvery = in0(StateEvery) >= 1.f && in0(StateEvery) < 1e6f ? int(in0(StateEvery)) : 0;
        if (header.dim != Dim) {
            Print("%s: buffer %g holds a %dD model; play it with MSS%dD\n", name, double(in0(BufNum)), header.dim,
                  header.dim);
            return false;
        }
        mOnDiverge = header.onDiverge;
        mHasStatus = header.statusOutput;
        mDouble = header.doublePrecision;
        mNumOutlets = int(numOutputs()) - (mHasStatus ? 1 : 0);
        if (mNumOutlets < 0) {
            Print("%s: the model asks for a status output but the UGen has no output\n", name);
            return false;
        }

        // Capacity: the model's own counts, or more, for live creation messages.
        Capacity cap = header.counts;
        auto atLeast = [this](int& c, int input) {
            float v = in0(input);
            if (v > float(c) && v < float(format::kMaxCount))
                c = int(v);
        };
        atLeast(cap.masses, MaxMasses);
        atLeast(cap.links, MaxLinks);
        atLeast(cap.nlLinks, MaxNLLinks);
        atLeast(cap.inBindings, MaxIn);
        atLeast(cap.outBindings, MaxOut);
        // room for xlinks and tables created by commands (tabLink, pmpdLink...): a fixed
        // spare, so the links capacity does not multiply into xlink memory
        cap.xLinks += kSpareXLinks;
        cap.tables += kSpareTables;
        if (mNumParams > cap.params)
            cap.params = mNumParams;

        // The implicit scheme's factor, if the model has one (its solver's arrays go in the block).
        {
            LOCK_SNDBUF_SHARED(buf);
            mSolverBytes = solverBytes(buf->data, header); // (also for the integrator command)
        }

        // One block: the network object, its arrays, the input/parameter signal table
        // (twice: the readout driver steps sample by sample), room for control-rate
        // parameters ramped across a block, and the readout with its arrays.
        const std::size_t netBytes
            = mDouble ? Network<Dim, double>::bytesNeeded(cap) : Network<Dim>::bytesNeeded(cap);
        const std::size_t readoutBytes = readoutBytesFor(readoutCounts, cap.masses);
        mReadoutBytes = readoutBytes;
        const int nSignals = mNumInlets + mNumParams;
        const std::size_t signalBytes = sizeof(Signal) * std::size_t(nSignals > 0 ? nSignals : 1);
        const std::size_t rampBytes = sizeof(float) * std::size_t(mNumParams) * (bufferSize() + 1);
        const std::size_t total = sizeof(Network<Dim, double>) + Arena::kAlign + 2 * (signalBytes + Arena::kAlign)
            + rampBytes + Arena::kAlign + netBytes + sizeof(Readout<Dim, double>) + Arena::kAlign + readoutBytes
            + Arena::kAlign + sizeof(ImplicitSolver<Dim, double>) + Arena::kAlign + mSolverBytes + Arena::kAlign;
        mMemory = RTAlloc(mWorld, total);
        if (!mMemory) {
            Print("%s: not enough real-time memory for the model (%.1f KB needed); raise "
                  "ServerOptions.memSize\n",
                  name, double(total) / 1024.0);
            return false;
        }
        Arena arena = alignedArena(mMemory, total);
        void* netSpace = arena.take<Network<Dim, double>>(1); // room for either
        mSignals = arena.take<Signal>(std::size_t(nSignals > 0 ? nSignals : 1));
        mSampleSignals = arena.take<Signal>(std::size_t(nSignals > 0 ? nSignals : 1));
        mRamp = arena.take<float>(std::size_t(mNumParams) * (bufferSize() + 1));
        void* arrays = arena.take<char>(netBytes);
        void* readoutSpace = arena.take<Readout<Dim, double>>(1); // room for either
        void* readoutArrays = arena.take<char>(readoutBytes);
        mSolverSpace = arena.take<ImplicitSolver<Dim, double>>(1); // room for either
        mSolverArrays = mSolverBytes > 0 ? arena.take<char>(mSolverBytes) : nullptr;
        if (mDouble) {
            mNet64 = new (netSpace) Network<Dim, double>();
            mReadout64 = readoutSpace ? new (readoutSpace) Readout<Dim, double>() : nullptr;
        } else {
            mNet = new (netSpace) Network<Dim>();
            mReadout = readoutSpace ? new (readoutSpace) Readout<Dim>() : nullptr;
        }
        bool laidOut = false;
        withNetAndReadout([&](auto& net, auto& ro) {
            laidOut = arrays && net.init(arrays, netBytes, cap) && readoutArrays
                && ro.init(readoutArrays, readoutBytes, readoutCounts, cap.masses);
        });
        if (!laidOut) {
            Print("%s: internal error: memory layout\n", name);
            return false;
        }
        if (!loadFromBuffer(err)) {
            Print("%s: buffer %g: %s\n", name, double(in0(BufNum)), err.text());
            return false;
        }
        restartRamps(); // the first ramp starts from the current value
        return true;
    }

    SndBuf* findBuffer() { return unit::findBuffer(this, in0(BufNum)); }

    std::size_t readoutBytesFor(const readout::Counts& counts, int masses) const {
        return mDouble ? Readout<Dim, double>::bytesNeeded(counts, masses) : Readout<Dim>::bytesNeeded(counts, masses);
    }

    enum class BufferModel { None, Fits, Outgrown };

    // What the model Buffer holds now: no model (missing, zeros of a b_alloc, malformed),
    // a model this UGen's memory holds, or one it does not (loadModel clears the network
    // before it checks the counts: this is asked first). err says why it is not Fits.
    BufferModel inspectBuffer(Error& err) {
        SndBuf* buf = findBuffer();
        if (!buf) {
            err.fail("model buffer %g does not exist", double(in0(BufNum)));
            return BufferModel::None;
        }
        LOCK_SNDBUF_SHARED(buf);
        ModelHeader h;
        if (!buf->data || !readHeader(buf->data, long(buf->samples), h, err)) {
            if (!buf->data)
                err.fail("model buffer %g is not allocated", double(in0(BufNum)));
            return BufferModel::None;
        }
        if (h.dim != Dim) {
            err.fail("model is %dD but this UGen is %dD", h.dim, Dim);
            return BufferModel::Outgrown;
        }
        if (h.doublePrecision != mDouble || h.statusOutput != mHasStatus) {
            err.fail("its precision or status output changed");
            return BufferModel::Outgrown;
        }
        bool roomy = false;
        withNetAndReadout([&](auto& net, auto& ro) {
            const Capacity& cap = net.capacity();
            const Capacity& n = h.counts;
            roomy = n.masses <= cap.masses && n.links <= cap.links && n.nlLinks <= cap.nlLinks
                && n.inBindings <= cap.inBindings && n.outBindings <= cap.outBindings && n.params <= cap.params
                && n.paramBindings <= cap.paramBindings && n.xLinks <= cap.xLinks && n.tables <= cap.tables
                && n.interactors <= cap.interactors && n.interMasses <= cap.interMasses;
            if (!roomy)
                err.fail("%d masses, %d links, %d NLlinks, %d/%d bindings exceed its capacity (%d, %d, %d, %d/%d)",
                         n.masses, n.links, n.nlLinks, n.inBindings, n.outBindings, cap.masses, cap.links,
                         cap.nlLinks, cap.inBindings, cap.outBindings);
            readout::Counts rc;
            if (roomy)
                // counted (the checks that name earlier records are loadFromBuffer's: a
                // malformed readout is a failed load, not a larger model)
                roomy = Readout<Dim>::measure(buf->data + h.readoutOffset, h.readoutSize, h.counts, mNumOutlets,
                                              rc, err, {})
                    && (ro.holds(rc) || err.fail("the model's readout grew beyond what the UGen was built with"));
        });
        if (roomy && solverBytes(buf->data, h) > mSolverBytes)
            roomy = err.fail("its implicit factor needs more room than the UGen holds");
        return roomy ? BufferModel::Fits : BufferModel::Outgrown;
    }

    // Whether the model Buffer was written whole since the last look (see the top).
    bool bufferRewritten() {
        const int writes = unit::bufferWrites(this, in0(BufNum));
        if (writes == mBufWrites)
            return false;
        mBufWrites = writes;
        return true;
    }

    void replyOutgrown() {
        float bufnum = in0(BufNum);
        SendNodeReply(&mParent->mNode, mParentIndex, "/mss_outgrown", 1, &bufnum);
    }

    // A new model in the Buffer (MSSDef): reloaded in place when it fits, otherwise the
    // old one plays on and the language is told (/mss_outgrown) to make the synth again.
    void followBuffer() {
        if (!bufferRewritten())
            return;
        Error err;
        const BufferModel held = inspectBuffer(err);
        if (held == BufferModel::None)
            return; // not (yet) a model: the old one plays on
        if (held == BufferModel::Outgrown) {
            Print("%s: buffer %g: the new model does not fit this synth (%s); the old one plays until the "
                  "synth is made again (MSSDef does that)\n", UnitName<Dim>::value, double(in0(BufNum)), err.text());
            replyOutgrown();
            return;
        }
        if (!loadFromBuffer(err)) {
            Print("%s: buffer %g: the new model failed to load: %s; the old one plays on\n", UnitName<Dim>::value, double(in0(BufNum)),
                  err.text());
            return; // checked before anything was replaced: the old model plays on
        }
        recovered();
    }


    // The model Buffer into the network, its readout and the implicit solver: all of it
    // checked (the readout against the outputs and the memory the UGen has, the model by
    // loadModel's first pass) before anything is replaced, so that a Buffer that fails
    // leaves the playing model whole; once loaded, the model's own factor is attached.
    bool loadFromBuffer(Error& err) {
        SndBuf* buf = findBuffer();
        if (!buf)
            return err.fail("model buffer %g does not exist", double(in0(BufNum)));
        LOCK_SNDBUF_SHARED(buf);
        if (!buf->data)
            return err.fail("model buffer %g is not allocated", double(in0(BufNum)));
        bool ok = false;
        withNetAndReadout([&](auto& net, auto& ro) {
            ModelHeader h;
            readout::Counts counts;
            if (!readHeader(buf->data, long(buf->samples), h, err))
                return;
            const float* section = buf->data + h.readoutOffset;
            if (!ro.check(section, h.readoutSize, h.counts, mNumOutlets, counts, err))
                return;
            if (!loadModel(buf->data, long(buf->samples), mNumInlets, mNumOutlets, net, err))
                return;
            ro.load(section, h.readoutSize, counts, net); // checked above: it fits
            attachImplicit(net, buf->data, h);
            mOnDiverge = h.onDiverge;
            ok = true;
        });
        return ok;
    }

    // Bytes the solver of the factor in a model buffer needs (0: no valid factor header).
    static std::size_t solverBytes(const float* data, const ModelHeader& h) {
        Error err;
        implicit::FactorHeader fh;
        long at = 0, n = 0;
        if (!data || !implicit::findFactor(h, at, n) || !implicit::readFactorHeader(data + at, n, fh, err))
            return 0;
        return ImplicitSolver<Dim, double>::bytesNeeded(fh); // enough for either state type
    }

    ImplicitSolver<Dim, float>*& solverOf(Network<Dim, float>&) { return mSolver; }
    ImplicitSolver<Dim, double>*& solverOf(Network<Dim, double>&) { return mSolver64; }

    // With the implicit scheme: checks the model's factor section against the network just
    // loaded and hooks its solver in; otherwise (told once per load) pmpd's step runs.
    template <typename Net> void attachImplicit(Net& net, const float* data, const ModelHeader& h) {
        using Solver = ImplicitSolver<Dim, typename Net::RealType>;
        Solver::detach(net);
        auto& solver = solverOf(net);
        solver = nullptr;
        mStaleReported = false;
        if (net.scheme() != Scheme::Implicit)
            return;
        Error err;
        implicit::FactorHeader fh;
        long at = 0, n = 0;
        if (!data || !implicit::findFactor(h, at, n)) {
            err.fail("the model has no implicit factor (run the mssImplicit BufGen on it before the Synth starts: "
                     "MSSModel's load and bufferMessages do)");
        } else if (implicit::readFactorHeader(data + at, n, fh, err)) {
            if (Solver::bytesNeeded(fh) > mSolverBytes || !mSolverSpace) {
                err.fail("the implicit factor grew beyond what the UGen was built with; rebuild the Synth");
            } else {
                Solver* s = new (mSolverSpace) Solver();
                if (s->init(mSolverArrays, mSolverBytes, data + at, fh, net, err)) {
                    s->attach(net);
                    solver = s;
                    if (!s->valuesCurrent())
                        post("%s: the implicit factor was made for other K, D or M values; their differences run "
                              "explicitly (run mssImplicit again)\n", UnitName<Dim>::value);
                    return;
                }
            }
        }
        post("%s: buffer %g: %s; running pmpd's step instead\n", UnitName<Dim>::value, double(in0(BufNum)),
             err.text());
    }

    // A factor gone stale while playing (masses made fixed or mobile, created or removed):
    // told once; pmpd's step runs until the masses match it again.
    template <typename Net> void checkStale(Net& net) {
        auto* solver = solverOf(net);
        if (!solver)
            return;
        if (!solver->stale()) {
            mStaleReported = false;
            return;
        }
        solver->clearStale();
        if (!mStaleReported)
            Print("%s: the implicit factor no longer fits the model (masses made fixed or mobile, created or "
                  "removed): running pmpd's step; run mssImplicit on the model and reload\n", UnitName<Dim>::value);
        mStaleReported = true;
    }

    // The readout slots into the state Buffer: live (overwrite its start) or recording
    // (one frame of numChannels slots every mStateEvery blocks, frames in a ring).
    template <typename Net, typename R> void writeState(const Net& net, R& ro) {
        if (mStateBufNum < 0.f || ro.numSlots() == 0)
            return;
        SndBuf* buf = unit::findBuffer(this, mStateBufNum);
        if (!buf) {
            if (!mStateWarned)
                Print("%s: state buffer %g does not exist; readout slots not written\n", UnitName<Dim>::value,
                      double(mStateBufNum));
            mStateWarned = true;
            return;
        }
        LOCK_SNDBUF(buf);
        if (!buf->data || buf->samples <= 0)
            return;
        if (mStateEvery == 0) {
            ro.writeSlots(net, buf->data, buf->samples);
            return;
        }
        if (mStateBlock++ % mStateEvery != 0)
            return;
        const std::int64_t frame = mStateFrame++ % (buf->frames > 0 ? buf->frames : 1);
        ro.writeSlots(net, buf->data + std::size_t(frame) * std::size_t(buf->channels), buf->channels);
    }

    // Points every force table at its Buffer (they may be reallocated between blocks);
    // a missing one reads as the identity (pmpd's behaviour), reported once.
    template <typename Net> void bindTables(Net& net) {
        for (int t = 0; t < net.numTables(); ++t) {
            const float source = net.table(t).source;
            SndBuf* buf = unit::findBuffer(this, source);
            if (buf && buf->data && buf->frames > 0 && buf->channels > 0) {
                net.bindTable(t, buf->data, buf->frames, buf->channels);
                continue;
            }
            net.bindTable(t, nullptr, 0, 1);
            if (!mTableWarned) {
                Print("%s: table buffer %g is missing or empty: its table link reads the identity\n",
                      UnitName<Dim>::value, double(source));
                mTableWarned = true;
            }
        }
    }
    void bindTables() {
        withNet([&](auto& net) { bindTables(net); });
    }

    // Links that broke this block: a post and a /mss_broken reply (link index) each, as
    // far as the period's budget goes (the rest counted as dropped).
    template <typename Net> void reportBroken(Net& net) {
        int broken[8];
        int n;
        while ((n = net.takeBroken(broken, 8)) > 0)
            for (int k = 0; k < n; ++k) {
                float idx = float(broken[k]);
                post("%s: xlink %d broke\n", UnitName<Dim>::value, broken[k]);
                mBudget.reply("/mss_broken", 1, &idx, sender());
            }
        if (int lost = net.takeBrokenLost())
            post("%s: %d more xlinks broke (not listed)\n", UnitName<Dim>::value, lost);
    }

    // What sends this unit's node replies (for mBudget).
    auto sender() {
        return [this](const char* name, int n, const float* values) { sendNodeReply(name, n, values); };
    }
    // A post, within the period's budget on a realtime server (in NRT, posts are written
    // as they come, through no queue: every one is kept).
    template <typename... Args> void post(const char* format, Args... args) {
        if (!mWorld->mRealTime || mBudget.allowPost())
            Print(format, args...);
    }
    // Each control period: the budget again, a deferred answer's rest, and (at most once a
    // second) how much was dropped: a post and /mss_dropped replies posts.
    // The report goes before the queued replies, so that the budget always has room for it.
    void beginPeriod() {
        mBudget.startPeriod();
        report();
        mBudget.flush(sender());
    }
    void report() {
        int replies = 0, posts = 0, notApplied = 0;
        const int interval = mWorld->mBufRate.mSampleRate >= 1.0 ? int(mWorld->mBufRate.mSampleRate) : 1;
        if (!mBudget.reportDue(interval, replies, posts, notApplied))
            return;
        if (replies > 0 || posts > 0)
            Print("%s: %d node replies and %d posts dropped (at most %d replies and %d posts per control period "
                  "and unit; one query answer at a time spreads over several): send fewer queries at once\n",
                  UnitName<Dim>::value, replies, posts, MessageBudget::kRepliesPerPeriod,
                  MessageBudget::kPostsPerPeriod);
        if (notApplied > 0)
            post("%s: %d commands not applied: the server's reply queue was full; send fewer at once\n",
                 UnitName<Dim>::value, notApplied);
        const float dropped[3] = { float(replies), float(posts), float(notApplied) };
        mBudget.reply(kDroppedReply, 3, dropped, sender());
    }

    // Calls f with the network, whichever its state type.
    template <typename F> void withNet(F&& f) {
        if (mNet64)
            f(*mNet64);
        else if (mNet)
            f(*mNet);
    }
    // The same with the network's readout (both laid out together in setUp).
    template <typename F> void withNetAndReadout(F&& f) {
        if (mNet64 && mReadout64)
            f(*mNet64, *mReadout64);
        else if (mNet && mReadout)
            f(*mNet, *mReadout);
    }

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
            p[s] = mStatus;
    }

    void recovered() {
        mDiverged = false;
        mReported = false;
        mStatus = 0.f;
        restartRamps();
    }

    // Control-rate parameters ramp from their current value (not from what they were
    // before a mute: a NaN then would diverge the reloaded model again).
    void restartRamps() {
        float* last = mRamp + std::size_t(mNumParams) * bufferSize();
        for (int p = 0; p < mNumParams; ++p)
            last[p] = in0(FirstSignal + mNumInlets + p);
    }

    // Builds the per-block signal table: audio-rate inputs advance per sample,
    // control-rate parameters ramp linearly to their new value, the rest hold.
    void prepareSignals(int nSamples) {
        for (int k = 0; k < mNumInlets; ++k) {
            int idx = FirstSignal + k;
            mSignals[k] = { in(idx), isAudioRateIn(idx) && nSamples > 1 ? 1 : 0 };
        }
        float* last = mRamp + std::size_t(mNumParams) * bufferSize();
        for (int p = 0; p < mNumParams; ++p) {
            int idx = FirstSignal + mNumInlets + p;
            Signal& sig = mSignals[mNumInlets + p];
            if (isAudioRateIn(idx) && nSamples > 1) {
                sig = { in(idx), 1 };
            } else if (isControlRateIn(idx) && nSamples > 1) {
                if (!std::isfinite(last[p])) // never ramp from NaN or Inf: start at the new value
                    last[p] = in0(idx);
                sig = unit::rampedSignal(mRamp + std::size_t(p) * bufferSize(), last[p], in0(idx), nSamples);
                continue;
            } else {
                sig = { in(idx), 0 };
            }
            last[p] = in0(idx);
        }
    }

    void run(int nSamples) {
        unit::DenormalGuard flushDenormals;
        beginPeriod();
        followBuffer();
        if (mDiverged) {
            restartRamps(); // muted: the ramps follow the parameters, keeping no NaN
            silence(nSamples);
            writeStatus(nSamples);
            return;
        }
        float* outs[kMaxOutputsOnStack];
        int n = collectOutputs(outs);
        prepareSignals(nSamples);
        bool finite = true;
        withNetAndReadout([&](auto& net, auto& ro) {
            bindTables(net);
            if (ro.active()) {
                float* sampleOuts[kMaxOutputsOnStack];
                processWithReadout(net, ro, mSignals, mNumInlets, mSignals + mNumInlets, mNumParams, outs, n,
                                   nSamples, mLoops, mSampleSignals, sampleOuts);
                writeState(net, ro);
            } else {
                net.process(mSignals, mSignals + mNumInlets, mNumParams, outs, n, nSamples, mLoops);
            }
            reportBroken(net);
            checkStale(net);
            finite = net.isFinite();
        });
        writeStatus(nSamples); // before the check: the check reads every output
        if (!unit::outputsFinite(this, nSamples) || !finite) {
            diverged(nSamples);
        } else if (mStatus != 0.f) { // a reset or clamped model runs finite again
            mStatus = 0.f;
            mReported = false;
        }
        writeStatus(nSamples);
    }

    // Never let NaN or Inf reach a bus: this block is silent, then what the user chose.
    // Told once (a post and a /mss_diverged reply) until the model runs finite again.
    void diverged(int nSamples) {
        const char* name = UnitName<Dim>::value;
        switch (mOnDiverge) {
        case format::OnDiverge::Reset: {
            Error err;
            if (!loadFromBuffer(err))
                mDiverged = true;
            mStatus = 2.f;
            break;
        }
        case format::OnDiverge::Clamp:
            withNet([](auto& net) { net.sanitize(); });
            mStatus = 3.f;
            break;
        default:
            mDiverged = true;
            mStatus = 1.f;
            break;
        }
        if (mReported) {
            ClearUnitOutputs(this, nSamples);
            return;
        }
        mReported = true;
        const char* advice = mOnDiverge == format::OnDiverge::Reset ? "The model was reloaded."
            : mOnDiverge == format::OnDiverge::Clamp
            ? "The state was clamped and runs on."
            : "Send 'reset' or 'reload', or lower stiffness / raise mass";
        unit::reportDivergence(this, name, advice, nSamples, mStatus);
    }

    void next_a(int nSamples) { run(nSamples); }
    void next_k(int) { run(1); }

    void silence(int nSamples) { ClearUnitOutputs(this, nSamples); }
    // A UGen that could not start: silence, and a /mss_outgrown reply when a model arrives
    // in its Buffer (so that MSSDef makes the synth again, now that it can start).
    // (The budget its commands' posts and refusals take goes on.)
    void waitForModel(int nSamples) {
        beginPeriod();
        silence(nSamples);
        Error err;
        if (mDeclared && bufferRewritten() && inspectBuffer(err) != BufferModel::None)
            replyOutgrown();
    }

    Network<Dim>* mNet;            // float state (pmpd's), or
    Network<Dim, double>* mNet64;  // double state
    Readout<Dim>* mReadout;        // the readout of the same state type
    Readout<Dim, double>* mReadout64;
    ImplicitSolver<Dim, float>* mSolver; // the implicit scheme's, when attached
    ImplicitSolver<Dim, double>* mSolver64;
    void* mSolverSpace;  // room for either solver object
    void* mSolverArrays; // and its arrays (mSolverBytes)
    std::size_t mSolverBytes;
    bool mStaleReported;
    std::size_t mReadoutBytes; // room of the readout's arrays
    int mBufWrites;            // the model Buffer's whole-write count last seen
    bool mDeclared;            // the SynthDef declares the inputs and outputs this UGen uses
    void* mMemory;
    Signal* mSignals;
    Signal* mSampleSignals; // per-sample views of mSignals, for the readout driver
    float mStateBufNum;
    int mStateEvery;
    std::int64_t mStateBlock; // blocks and frames since the start: 64-bit, for any running time
    std::int64_t mStateFrame;
    bool mStateWarned;
    float* mRamp; // numParams ramps of bufferSize, then the last value of each parameter
    int mNumInlets;
    int mNumParams;
    int mLoops;
    int mNumOutlets; // the model's outputs (without the status output)
    bool mDiverged;  // muted until reset or reload
    bool mReported;  // the divergence was posted and replied
    bool mDouble;
    bool mHasStatus;
    float mStatus;
    format::OnDiverge mOnDiverge;
    bool mTableWarned;
    Reply mReply; // a query's answer, sent as a node reply
    Changes mChanges; // what a structure command made or changed, replied done
    MessageBudget mBudget; // node replies and posts per control period
    void* mStateReplies;   // mBudget's queue of state replies (RT memory, from construction)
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

// /b_gen modelBuf "mssDefine" sourceBuf (non-real-time thread; see the top).
void defineGen(World* world, SndBuf* buf, sc_msg_iter* msg) {
    const float source = msg->getf(-1.f);
    if (!(source >= 0.f) || source >= float(world->mNumSndBufs)) {
        Print("mssDefine: source buffer %g does not exist\n", double(source));
        return;
    }
    const SndBuf* from = world->mSndBufsNonRealTimeMirror + uint32(source);
    ModelHeader h;
    Error err;
    if (!from->data || !readHeader(from->data, long(from->samples), h, err)) {
        Print("mssDefine: buffer %g: %s\n", double(source), from->data ? err.text() : "not allocated");
        return;
    }
    const long size = h.totalSize;
    const long frames = buf->data && buf->samples > size ? long(buf->samples) : size;
    const float* data = from->data; // BufAlloc below replaces buf's data, never from's
    if (BufAlloc(buf, 1, int(frames), world->mSampleRate) != 0) {
        Print("mssDefine: cannot allocate %ld floats\n", frames);
        return;
    }
    std::memcpy(buf->data, data, sizeof(float) * std::size_t(size));
    std::memset(buf->data + size, 0, sizeof(float) * std::size_t(frames - size));
}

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
    DefineBufGen("mssDefine", &mss::defineGen);
}
