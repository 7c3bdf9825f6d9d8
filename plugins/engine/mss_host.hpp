// MSS engine: the network host, what a generic network UGen (MSS1D, MSS2D, MSS3D)
// decides without the server: the UGen reads its inputs, takes the memory, sends and
// posts; NetworkHost<Dim> says what to take, what a command did and what to reply, and
// what a new model in the Buffer means.
//
//   Setup. plan() checks a parsed model against the UGen (its dimension, its status
//   output) and lays out one block of memory (the instance's counting pass,
//   mss_instance.hpp) for the model's counts or the larger capacity asked for; create()
//   builds the instance in the block the UGen took; load() loads a parsed model.
//
//   Commands. command() runs one of pmpd's messages (the table of mss_commands.hpp) on
//   the instance and says what happened: not run (no model, an argument that is not a
//   number: `ignored` says which), refused (err says why, `refusal` is the refused
//   reply's code), or done; doneReplies() then builds the done replies (one per element
//   the command made or changed: command row, record, index, the record as the Buffer
//   holds it) and the outcome the refused one (row, reason), for the UGen to send as
//   they are (mss_reply.hpp's /mss_done and /mss_refused). A query's answer is answer().
//
//   Redefinition (MSSDef). When the server's count of whole writes to the model Buffer
//   changed, the UGen parses it and take() says: not a model (zeros of a b_alloc, a
//   malformed one: the old model plays on), outgrown (another dimension, precision or
//   status output, or counts, readout or implicit factor beyond the memory held: the old
//   one plays on, the UGen says why and replies /mss_outgrown so that the language makes
//   the synth again), a load that failed (checked whole first: the old one plays on), or
//   loaded in place. `reload` and the reset after a divergence take the Buffer so too.
//
//   Unit commands: pmpd~'s message set (mss_commands.hpp), "reload", and "integrator
//   scheme [substeps]" (the UGen's own choice, overriding the model's until reload); the
//   texts the UGen posts of them (mss_base.hpp's Note). A command runs only if the reply queue has room
//   for all its done/refused replies; /mss_dropped says how many did not.
//
//   Outputs: as many as the SynthDef declares; outputs nobody binds stay at 0. The model's
//   readout section (mss_readout.hpp) adds its probes and statistics to their outputs.
//   With a status output (model header, mss_model_format.hpp) the last one is the state:
//   0 running, 1 muted after a divergence, 2 reset after one, 3 clamped after one
//   (divergeAction). The model header also chooses the stepping scheme, sub-steps, float
//   or double state (one mss::ModelInstance<Dim>, mss_instance.hpp). Force tables read
//   Buffers, bound every block; links that break are posted and replied (/mss_broken).
//   The implicit scheme reads its factor from the model Buffer (the mssImplicit BufGen
//   puts it there, plugins/MSSImplicit); without a valid one it says so once and runs
//   pmpd's step.
//
// Plain C++17, no SuperCollider include, no allocation: the UGens and the tests drive it.
#pragma once

#include "mss_instance.hpp"
#include "mss_port_counts.hpp"

#include <cmath>
#include <cstddef>

namespace mss::host {

// The most numeric arguments a unit command carries (the rest are read and ignored).
constexpr int kMaxCommandArgs = 32;

// What command() did.
struct CommandOutcome {
    bool ran = false;               // it reached the model (refused or done)
    bool refused = false;           // a refused reply is due (refusal: its code)
    Refusal refusal = Refusal::BadArgument;
    float refusedReply[2] = {}; // the refused reply's values: command row, reason
    const char* ignored = nullptr;  // not run: why, to post as "<unit>: <command> ignored: <why>"
    bool recovered = false;         // a reset ran: the UGen is running again (divergence cleared)
    bool truncated = false;         // the query's answer was cut (beyond its storage: never within the capacity)
};

// What a model Buffer, taken, did to the playing model.
enum class Take { NotAModel, Outgrown, LoadFailed, Loaded };

// What a divergence does (the model header's onDiverge): the status output's value, and
// whether the UGen mutes, reloads its Buffer or clamps the state; advice, the post's end.
struct DivergeAction {
    float status;
    bool mute, reload, clamp;
    const char* advice;
};
inline DivergeAction divergeAction(format::OnDiverge d) {
    switch (d) {
    case format::OnDiverge::Reset: return { 2.f, false, true, false, "The model was reloaded." };
    case format::OnDiverge::Clamp: return { 3.f, false, false, true, "The state was clamped and runs on." };
    default: return { 1.f, true, false, false, "Send 'reset' or 'reload', or lower stiffness / raise mass" };
    }
}

// "integrator scheme [substeps]": a scheme code (mss::Scheme) and 1 to kMaxSubsteps
// sub-steps, both whole numbers; false otherwise.
inline bool integratorArgs(float code, float substeps, Scheme& scheme, int& n) {
    if (!(code >= 0.f && code < float(int(Scheme::Count)) && code == std::floor(code))
        || !(substeps >= 1.f && substeps <= float(kMaxSubsteps) && substeps == std::floor(substeps)))
        return false;
    scheme = Scheme(int(code));
    n = int(substeps);
    return true;
}

// The inputs of MSS1D/2D/3D (their layout: plugins/common/mss_ports.hpp, network()).
enum Input { BufNum = 0, Loops, NumInlets, NumParams, MaxMasses, MaxLinks, MaxNLLinks, MaxIn, MaxOut, StateBuf,
             StateEvery, FirstSignal };

// What setUp() reads of the server: the UGen's init-time inputs (0 .. StateEvery), its
// model Buffer (found or not; data null when it is not allocated), held under its lock
// during setUp(), and whether stateBuf names that same Buffer.
struct SetupInputs {
    const float* in;
    bool found;
    const float* data;
    long samples;
    bool stateIsModel;
};

template <int Dim> class NetworkHost {
public:
    using Instance = ModelInstance<Dim>;
    // (the types the wrappers' model follower names: plugins/common/mss_model_follower.hpp)
    using Take = host::Take;
    using Parsed = mss::Parsed;
    using ParsedModel = mss::ParsedModel;
    using Attach = mss::Attach;

    // The first model, in the order the UGen checks it: the counts of signal inputs and
    // parameters, loops, the model Buffer (parsed once, for the memory and for the load),
    // stateBuf, the plan; then alloc(bytes) takes the memory (null: none), the instance is
    // made in it and the model loaded. False: why says what failed (nothing runs).
    template <typename Alloc>
    bool setUp(const SetupInputs& s, Alloc&& alloc, Note& why, Attach& implicit, Error& implicitErr) {
        const float* in = s.in;
        const double bufnum = double(in[BufNum]);
        const int inlets = ports::countOf(in[NumInlets], ports::kMaxNetworkSignals);
        const int params = ports::countOf(in[NumParams], ports::kMaxNetworkSignals);
        if (inlets < 0 || params < 0)
            return !why.set("numInlets and numParams must be whole numbers from 0 to %d (got %g, %g); rebuild the "
                            "SynthDef", ports::kMaxNetworkSignals, double(in[NumInlets]), double(in[NumParams]));
        configure(mNumOutputs, inlets, params, mBufferSize);
        Error err;
        if (!loopsInput(in[Loops], mLoops, err))
            return !why.set("%s", err.text());
        if (!s.found)
            return !why.set("model buffer %g does not exist", bufnum);
        ParsedModel m;
        if (parse(s.data, s.samples, m, err) != Parsed::Ok)
            return !why.set("buffer %g: %s", bufnum, s.data ? err.text() : "not allocated");
        if (s.stateIsModel)
            return !why.set("stateBuf %g is the model Buffer itself (the state would overwrite the model); give it "
                            "a Buffer of its own", double(in[StateBuf]));
        const float asked[5] = { in[MaxMasses], in[MaxLinks], in[MaxNLLinks], in[MaxIn], in[MaxOut] };
        if (!plan(m, in[BufNum], asked, err))
            return !why.set("%s", err.text());
        void* memory = alloc(mBytes);
        if (!memory)
            return !why.set("not enough real-time memory for the model (%.1f KB needed); raise "
                            "ServerOptions.memSize", double(mBytes) / 1024.0);
        if (!create(memory, mBytes))
            return !why.set("internal error: memory layout");
        if (!load(m, err, implicit, implicitErr))
            return !why.set("buffer %g: %s", bufnum, err.text());
        return true;
    }
    int loops() const { return mLoops; }

    // What attaching the implicit solver did, to post (true): pmpd's step runs without a
    // valid factor.
    static bool attachNote(Attach a, const Error& err, float bufnum, Note& n) {
        if (a == Attach::AttachedOld)
            return n.set("the implicit factor was made for other K, D or M values; their differences run "
                         "explicitly (run mssImplicit again)");
        if (a == Attach::Failed)
            return n.set("buffer %g: %s; running pmpd's step instead", double(bufnum), err.text());
        return false;
    }

    // A new model in the Buffer (MSSDef) that did not load, to post (true): the old one
    // plays on (outgrown: until the synth is made again).
    static bool followNote(Take take, const Error& err, float bufnum, Note& n) {
        if (take == Take::Outgrown)
            return n.set("buffer %g: the new model does not fit this synth (%s); the old one plays until the synth "
                         "is made again (MSSDef does that)", double(bufnum), err.text());
        if (take == Take::LoadFailed)
            return n.set("buffer %g: the new model failed to load: %s; the old one plays on", double(bufnum),
                         err.text());
        return false;
    }

    // "reload" that did not load, to post (true): with no memory it is not tried (tried:
    // false), else the previous model plays on.
    bool reloadNote(bool tried, Take take, const Error& err, Note& n) const {
        if (!tried)
            return n.set("reload ignored: the UGen has no memory (see the error above)");
        return take != Take::Loaded && n.set("reload failed: %s; the previous model plays on", err.text());
    }

    // The model's implicit factor no longer fits it, to post (true) once each time it
    // stops fitting: pmpd's step runs until the masses match the factor again.
    bool staleNote(Note& n) {
        return mInst->staleNews()
            && n.set("the implicit factor no longer fits the model (masses made fixed or mobile, created or removed): "
                     "running pmpd's step; run mssImplicit on the model and reload");
    }

    // "integrator scheme [substeps]" (integratorArgs): the instance steps with them, until
    // reload; false: not set (n says why). The default sub-steps: substeps().
    bool integrator(float code, float substeps, Note& n) {
        if (!mInst)
            return !n.set("integrator ignored: no model is loaded (see the error above)");
        Scheme scheme;
        int k;
        if (!integratorArgs(code, substeps, scheme, k))
            return !n.set("integrator %g (sub-steps %g) ignored: 0 pmpd, 1 Verlet, 2 Forest-Ruth or 3 implicit, "
                          "with 1 to %d sub-steps", double(code), double(substeps), kMaxSubsteps);
        mInst->setScheme(scheme, k);
        return true;
    }
    int substeps() const { return mInst ? mInst->substeps() : 1; }

    // The UGen's declared shape: its outputs (a status output among them if the model has
    // one), signal inputs, parameters, and its block size (the parameter ramps' scratch).
    void configure(int numOutputs, int numInlets, int numParams, int bufferSize) {
        mNumOutputs = numOutputs;
        mNumOutlets = numOutputs;
        mNumInlets = numInlets;
        mNumParams = numParams;
        mBufferSize = bufferSize;
    }

    // The Buffer's model as this UGen reads it (mss_instance.hpp's parseModel).
    Parsed parse(const float* data, long samples, ParsedModel& m, Error& err) const {
        return parseModel(data, samples, Dim, mNumOutputs, m, err);
    }

    // The first model (parsed Ok): checked against the UGen (bufnum names the Buffer in
    // err) and the memory laid out for it, with the capacity asked for (masses, links,
    // NLlinks, input and output bindings: capacityFor). bytes(): what to take.
    bool plan(const ParsedModel& m, float bufnum, const float (&asked)[5], Error& err) {
        const ModelHeader& h = m.header;
        if (h.dim != Dim)
            return err.fail("buffer %g holds a %dD model; play it with MSS%dD", double(bufnum), h.dim, h.dim);
        mOnDiverge = h.onDiverge;
        mHasStatus = h.statusOutput;
        mDouble = h.doublePrecision;
        mNumOutlets = mNumOutputs - (mHasStatus ? 1 : 0);
        if (mNumOutlets < 0)
            return err.fail("the model asks for a status output but the UGen has no output");
        // one block: the network, its readout, the implicit solver of the model's factor
        // (if any), the input/parameter signal table (twice: the readout driver steps
        // sample by sample) and room for control-rate parameters ramped across a block
        mLayout = typename Instance::Layout();
        mLayout.cap = capacityFor(h, asked, mNumParams);
        mLayout.readout = m.readout;
        mLayout.factor = m.factorValid ? &m.factor : nullptr;
        mLayout.signals = mNumInlets + mNumParams;
        mLayout.scratchFloats = std::size_t(mNumParams) * std::size_t(mBufferSize + 1);
        mBytes = instanceBytes<Dim>(mDouble, mLayout);
        return true;
    }
    std::size_t bytes() const { return mBytes; }

    // The instance in the memory taken (bytes() of it); false if the layout does not fit.
    bool create(void* memory, std::size_t bytes) {
        mInst = memory ? createInstance<Dim>(mDouble, memory, bytes, mLayout) : nullptr;
        mLayout.factor = nullptr; // (it pointed into the parsed model)
        mReply.attach(mInst ? mInst->answer : nullptr, mInst ? mInst->replyFloats : 0);
        return mInst != nullptr;
    }
    // A UGen that could not start: no instance (commands are ignored, nothing runs).
    void clear() {
        mInst = nullptr;
        mReply.attach(nullptr, 0);
    }

    Instance* instance() const { return mInst; }
    int numInlets() const { return mNumInlets; }
    int numParams() const { return mNumParams; }
    // The step trigger of pmpd's clock, after the parameters, of a UGen of numInputs
    // inputs (-1: none, every block steps).
    int triggerInput(int numInputs) const {
        const int trigger = FirstSignal + mNumInlets + mNumParams;
        return numInputs > trigger ? trigger : -1;
    }
    int numOutlets() const { return mNumOutlets; } // the model's outputs (no status output)
    bool hasStatus() const { return mHasStatus; }
    format::OnDiverge onDiverge() const { return mOnDiverge; }

    // A parsed model into the instance, checked whole before anything is replaced (one
    // that fails leaves the playing model as it was); implicit, implicitErr: what
    // attaching its own factor did.
    bool load(const ParsedModel& m, Error& err, Attach& implicit, Error& implicitErr) {
        implicit = Attach::NotImplicit;
        if (!mInst->load(m, mNumInlets, mNumOutlets, err, implicit, implicitErr))
            return false;
        mOnDiverge = m.header.onDiverge;
        return true;
    }

    // What a parsed Buffer holds for this UGen (mss_instance.hpp's classify).
    Held classify(Parsed p, const ParsedModel& m, Error& err) const {
        return mss::classify<Dim>(mInst, p, m, mDouble, mHasStatus, mNumOutlets, err);
    }

    // A model Buffer taken (see the top): loaded in place only when it fits. err says why
    // not; implicit, implicitErr what attaching the factor did, when loaded.
    Take take(Parsed p, const ParsedModel& m, Error& err, Attach& implicit, Error& implicitErr) {
        implicit = Attach::NotImplicit;
        const Held held = classify(p, m, err);
        if (held == Held::None)
            return Take::NotAModel;
        if (held == Held::Outgrown)
            return Take::Outgrown;
        return load(m, err, implicit, implicitErr) ? Take::Loaded : Take::LoadFailed;
    }

    // One command (its row in kCommands) with its arguments (numeric: all of them were
    // numbers). A query's answer goes to answer(), the elements a structure command made
    // or changed to doneReplies().
    CommandOutcome command(const CommandSpec& cmd, const float* argv, int argc, bool numeric, Error& err) {
        CommandOutcome r;
        mChanges.count = 0;
        mReply.start(nullptr);
        if (!mInst || !numeric) {
            r.refused = true;
            r.refusal = !mInst ? Refusal::NoModel : Refusal::BadArgument;
            r.ignored = !mInst ? "no model is loaded (see the error above)"
                               : "arguments must be numbers (group names are resolved by MSSController)";
            return refuse(cmd, r);
        }
        r.ran = true;
        CommandContext ctx { mNumInlets, mNumOutlets, &mReply, &mChanges };
        if (!mInst->runCommand(cmd, argv, argc, ctx, err)) {
            r.refused = true;
            r.refusal = Refusal(err.reason());
            mChanges.count = 0;
            refuse(cmd, r);
        } else {
            r.recovered = cmd.op == Op::Reset;
        }
        r.truncated = mReply.truncated;
        return r;
    }

    // A query's answer (in the instance's storage: the UGen's budget sends a long one from
    // there over several periods, and the UGen runs no other query meanwhile).
    const Reply& answer() const { return mReply; }
    int replyFloats() const { return mInst ? mInst->replyFloats : 0; }


    // The done replies of the last command that ran: send(n, values) per element it made
    // or changed, in order: command row, record, index, the record (a binding's as given;
    // none for the reset's record -1, index -1).
    template <typename Send> void doneReplies(const CommandSpec& cmd, Send&& send) const {
        for (int k = 0; k < mChanges.count; ++k) {
            const Changes::Item& c = mChanges.items[k];
            float v[kMaxStateReplyFloats];
            v[0] = rowOf(cmd);
            v[1] = float(c.record);
            v[2] = float(c.index);
            int n = 0;
            if (c.record == format::RInBinding || c.record == format::ROutBinding) {
                n = c.record == format::RInBinding ? format::kInSize : format::kOutSize;
                for (int i = 0; i < n; ++i)
                    v[3 + i] = mChanges.binding[i];
            } else if (c.record >= 0) { // not kRecordAll, kRecordRemoved: no values
                n = mInst->recordOf(c.record, c.index, v + 3);
            }
            send(3 + n, static_cast<const float*>(v));
        }
    }
    int numDoneReplies() const { return mChanges.count; }

    static float rowOf(const CommandSpec& cmd) { return float(&cmd - kCommands); }

private:
    static CommandOutcome& refuse(const CommandSpec& cmd, CommandOutcome& r) {
        r.refusedReply[0] = rowOf(cmd);
        r.refusedReply[1] = float(int(r.refusal));
        return r;
    }

    Instance* mInst = nullptr; // in the UGen's memory
    typename Instance::Layout mLayout;
    std::size_t mBytes = 0;
    int mNumOutputs = 0, mNumOutlets = 0, mNumInlets = 0, mNumParams = 0, mBufferSize = 1, mLoops = 1;
    bool mDouble = false, mHasStatus = false;
    format::OnDiverge mOnDiverge = format::OnDiverge::Mute;
    Reply mReply;     // a query's answer
    Changes mChanges; // what the last command made or changed
};

} // namespace mss::host
