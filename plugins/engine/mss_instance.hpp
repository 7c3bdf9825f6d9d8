// MSS engine: one playing model of the generic network UGens (MSS1D, MSS2D, MSS3D), as
// the host sees it.
//
// ParsedModel: a model Buffer read once (its header and sections, the readout's counts
// and the implicit factor's header), for sizing a new instance, checking that a new model
// fits an old one, and loading it: the wrapper parses each Buffer it looks at once.
//
// ModelInstance<Dim>: the network, its readout, the implicit solver and the host's
// scratch (the signal tables and the parameter ramps) in one block of memory handed in,
// laid out by one carve that first counts (Arena) and then takes. Instance<Dim, Real> is
// it for float (pmpd's) or double state; the host holds a ModelInstance<Dim>* and never
// names the state type.
//
// Plain C++17, no SuperCollider include, no allocation: the UGens and the tests drive it.
#pragma once

#include "mss_commands.hpp"
#include "mss_implicit.hpp"
#include "mss_readout.hpp"

#include <cstddef>
#include <new>

namespace mss {

// A model Buffer, read once. data points into the Buffer: valid while it is not replaced
// (the host holds the Buffer's lock from parse to load).
struct ParsedModel {
    const float* data = nullptr;
    long size = 0;
    ModelHeader header;
    readout::Counts readout; // what the readout's memory must hold (measure's counting pass)
    bool factorFound = false; // the model has an implicit-factor section
    bool factorValid = false; // and its header reads (factorError says why not)
    implicit::FactorHeader factor;
    long factorAt = 0, factorSize = 0;
    Error factorError;

    const float* readoutSection() const { return data + header.readoutOffset; }
};

enum class Parsed { NoModel, BadReadout, Ok };

// Parses the Buffer's model: NoModel (no header: missing, zeros, malformed; err says
// why), BadReadout (the readout section's counting pass failed, err says why), Ok. The
// readout is measured for a UGen of `dim` with `numOutputs` outputs (its status output,
// if the model asks for one, not among them), only when the model has that dimension.
inline Parsed parseModel(const float* data, long size, int dim, int numOutputs, ParsedModel& m, Error& err) {
    m = ParsedModel();
    m.data = data;
    m.size = size;
    if (!data || !readHeader(data, size, m.header, err))
        return Parsed::NoModel;
    const ModelHeader& h = m.header;
    m.factorFound = implicit::findFactor(h, m.factorAt, m.factorSize);
    if (m.factorFound)
        m.factorValid = implicit::readFactorHeader(data + m.factorAt, m.factorSize, m.factor, m.factorError);
    if (h.dim == dim) {
        const int outlets = numOutputs - (h.statusOutput ? 1 : 0);
        bool ok = false;
        switch (dim) {
        case 1: ok = Readout<1>::measure(m.readoutSection(), h.readoutSize, h.counts, outlets, m.readout, err, {}); break;
        case 2: ok = Readout<2>::measure(m.readoutSection(), h.readoutSize, h.counts, outlets, m.readout, err, {}); break;
        default: ok = Readout<3>::measure(m.readoutSection(), h.readoutSize, h.counts, outlets, m.readout, err, {}); break;
        }
        if (!ok)
            return Parsed::BadReadout;
    }
    return Parsed::Ok;
}

// The capacity of a network UGen for a model: its own counts, or the larger ones asked
// for (masses, links, NLlinks, input and output bindings: 0 or less asks nothing), a fixed
// spare of xlinks and tables for the commands that create them (so that the links'
// capacity does not multiply into xlink memory), and at least numParams parameters.
inline Capacity capacityFor(const ModelHeader& h, const float (&asked)[5], int numParams) {
    Capacity cap = h.counts;
    int* counts[5] = { &cap.masses, &cap.links, &cap.nlLinks, &cap.inBindings, &cap.outBindings };
    for (int k = 0; k < 5; ++k)
        if (asked[k] > float(*counts[k]) && asked[k] < float(format::kMaxCount))
            *counts[k] = int(asked[k]);
    cap.xLinks += kSpareXLinks;
    cap.tables += kSpareTables;
    if (numParams > cap.params)
        cap.params = numParams;
    return cap;
}

// What attaching the implicit scheme's solver did.
enum class Attach {
    NotImplicit, // another scheme runs: nothing to attach
    Attached,
    AttachedOld, // attached, but made for other K, D or M values (their differences run explicitly)
    Failed       // no valid factor: pmpd's step runs (err says why)
};

template <int Dim> class ModelInstance {
public:
    // What the instance's memory holds: the network's capacity, the readout's counts, the
    // implicit factor (0: none), and the host's scratch: a signal table of `signals`
    // entries and `scratchFloats` floats.
    struct Layout {
        Capacity cap;
        readout::Counts readout;
        const implicit::FactorHeader* factor = nullptr;
        int signals = 0;
        std::size_t scratchFloats = 0;
    };

    virtual ~ModelInstance() = default;

    virtual bool isDouble() const = 0;
    virtual const Capacity& capacity() const = 0;

    // Whether the parsed model fits this instance's memory (err says why not): counts,
    // readout and implicit factor.
    virtual bool fits(const ParsedModel& m, int numOutlets, Error& err) const = 0;
    // Loads a parsed model: all of it checked before anything is replaced, so that one
    // that fails leaves the playing model whole; then its own factor is attached (implicit:
    // what that did, implicitErr why it failed).
    virtual bool load(const ParsedModel& m, int numInlets, int numOutlets, Error& err, Attach& implicit,
                      Error& implicitErr) = 0;
    // With the implicit scheme: the factor of m (null: none) checked and hooked in.
    virtual Attach attachImplicit(const ParsedModel* m, Error& err) = 0;
    virtual void setScheme(Scheme scheme, int substeps) = 0;
    virtual int substeps() const = 0;

    // The outputs of the state as it is (the init sample).
    virtual void writeOutputs(float* const* outs, int numOutlets) = 0;
    // One block (readout included); false if the state is no longer finite.
    virtual bool process(int numInlets, int numParams, float* const* outs, int numOutlets, int nSamples,
                         int loops) = 0;
    virtual bool runCommand(const CommandSpec& cmd, const float* argv, int argc, const CommandContext& ctx,
                            Error& err) = 0;
    virtual int recordOf(int record, int index, float* out) const = 0;
    virtual void sanitize() = 0;

    // Force tables: their sources (Buffer numbers) and where they are now.
    virtual int numTables() const = 0;
    virtual float tableSource(int t) const = 0;
    virtual void bindTable(int t, const float* data, int size, int stride) = 0;
    // Table outputs queued for the end of this step (out::TableWrites): their Buffers, the
    // floats each needs now, their command; the host binds each (null: dropped, unwritten).
    virtual int numTableWrites() const { return 0; }
    virtual float tableWriteSource(int) const { return -1.f; }
    virtual int tableWriteNeeds(int) const { return 0; }
    virtual const char* tableWriteName(int) const { return ""; }
    virtual bool tableWriteLive(int) const { return false; }
    virtual void bindTableWrite(int, float*, int, int) {}
    // After process(): write t (bound, under its Buffer's lock), then forget them all.
    virtual void performTableWrite(int) {}
    virtual void clearTableWrites() {}
    virtual int takeBroken(int* out, int max) = 0;
    virtual int takeBrokenLost() = 0;
    // True once when the attached factor went stale (masses made fixed or mobile,
    // created or removed), again only after it fitted once more.
    virtual bool staleNews() = 0;

    virtual bool readoutActive() const = 0;
    virtual int numSlots() const = 0;
    virtual void writeSlots(float* dest, int n) = 0;

    // The host's scratch, laid out with the rest.
    Signal* signals = nullptr; // the block's signal inputs, then its parameters
    float* scratch = nullptr;
    // A query's answer, replyFloats of it: the largest answer of the capacity
    // (answerFloats). The host's budget sends a long one from here over several periods.
    float* answer = nullptr;
    int replyFloats = 0;
};

template <int Dim, typename Real> class Instance final : public ModelInstance<Dim> {
public:
    using Base = ModelInstance<Dim>;
    using Layout = typename Base::Layout;
    using Net = Network<Dim, Real>;
    using Solver = ImplicitSolver<Dim, Real>;

    // Bytes of memory `create` needs for this layout: the same carve, counting.
    static std::size_t bytesNeeded(const Layout& l) {
        Arena counter;
        Parts p;
        carve(counter, l, p);
        return counter.used();
    }

    // The instance in `memory` (bytesNeeded(l) bytes), empty, or null if it does not fit.
    static Instance* create(void* memory, std::size_t bytes, const Layout& l) {
        Arena arena = alignedArena(memory, bytes);
        Parts p;
        carve(arena, l, p);
        if (arena.overflowed() || !p.self)
            return nullptr;
        Instance* in = new (p.self) Instance();
        if (!in->mNet.init(p.net, p.netBytes, l.cap) || !in->mReadout.init(p.readout, p.readoutBytes, l.readout, l.cap.masses))
            return nullptr;
        in->mSolverSpace = p.solver;
        in->mSolverArrays = p.solverArrays;
        in->mSolverBytes = p.solverBytes;
        in->signals = p.signals;
        in->scratch = p.scratch;
        in->answer = p.answer;
        in->replyFloats = p.replyFloats;
        return in;
    }

    bool isDouble() const override { return sizeof(Real) == sizeof(double); }
    const Capacity& capacity() const override { return mNet.capacity(); }

    bool fits(const ParsedModel& m, int, Error& err) const override {
        const Capacity& cap = mNet.capacity();
        const Capacity& n = m.header.counts;
        const bool roomy = n.masses <= cap.masses && n.links <= cap.links && n.nlLinks <= cap.nlLinks
            && n.inBindings <= cap.inBindings && n.outBindings <= cap.outBindings && n.params <= cap.params
            && n.paramBindings <= cap.paramBindings && n.xLinks <= cap.xLinks && n.tables <= cap.tables
            && n.interactors <= cap.interactors && n.interMasses <= cap.interMasses;
        if (!roomy)
            return err.fail("%d masses, %d links, %d NLlinks, %d/%d bindings exceed its capacity (%d, %d, %d, %d/%d)",
                            n.masses, n.links, n.nlLinks, n.inBindings, n.outBindings, cap.masses, cap.links,
                            cap.nlLinks, cap.inBindings, cap.outBindings);
        if (!mReadout.holds(m.readout))
            return err.fail("the model's readout grew beyond what the UGen was built with");
        if (m.factorValid && Solver::bytesNeeded(m.factor) > mSolverBytes)
            return err.fail("its implicit factor needs more room than the UGen holds");
        return true;
    }

    bool load(const ParsedModel& m, int numInlets, int numOutlets, Error& err, Attach& implicit,
              Error& implicitErr) override {
        implicit = Attach::NotImplicit;
        const ModelHeader& h = m.header;
        if (h.dim != Dim)
            return err.fail("model is %dD but this UGen is %dD", h.dim, Dim);
        if (!fits(m, numOutlets, err))
            return false;
        readout::Counts counts;
        if (!mReadout.check(m.readoutSection(), h.readoutSize, h.counts, numOutlets, counts, err))
            return false;
        if (!loadModel(m.data, m.size, numInlets, numOutlets, mNet, err))
            return false;
        mReadout.load(m.readoutSection(), h.readoutSize, counts, mNet); // checked above: it fits
        implicit = attachImplicit(&m, implicitErr);
        return true;
    }

    Attach attachImplicit(const ParsedModel* m, Error& err) override {
        Solver::detach(mNet);
        mSolver = nullptr;
        mStaleReported = false;
        if (mNet.scheme() != Scheme::Implicit)
            return Attach::NotImplicit;
        if (!m || !m->data || !m->factorFound) {
            err.fail("the model has no implicit factor (run the mssImplicit BufGen on it before the Synth starts: "
                     "MSSModel's load and bufferMessages do)");
            return Attach::Failed;
        }
        if (!m->factorValid) {
            err.fail("%s", m->factorError.text());
            return Attach::Failed;
        }
        if (Solver::bytesNeeded(m->factor) > mSolverBytes || !mSolverSpace) {
            err.fail("the implicit factor grew beyond what the UGen was built with; rebuild the Synth");
            return Attach::Failed;
        }
        Solver* s = new (mSolverSpace) Solver();
        if (!s->init(mSolverArrays, mSolverBytes, m->data + m->factorAt, m->factor, mNet, err))
            return Attach::Failed;
        s->attach(mNet);
        mSolver = s;
        return s->valuesCurrent() ? Attach::Attached : Attach::AttachedOld;
    }

    void setScheme(Scheme scheme, int substeps) override { mNet.setScheme(scheme, substeps); }
    int substeps() const override { return mNet.substeps(); }

    void writeOutputs(float* const* outs, int numOutlets) override {
        mNet.writeOutputs(outs, numOutlets, 0);
        if (mReadout.active())
            mReadout.writeOutputs(mNet, outs, numOutlets, 0);
    }

    bool process(int numInlets, int numParams, float* const* outs, int numOutlets, int nSamples,
                 int loops) override {
        const Signal* in = this->signals;
        // observed by the readout in the one stepping loop when it reads every sample
        mReadout.process(mNet, in, in + numInlets, numParams, outs, numOutlets, nSamples, loops);
        // (the table outputs are written after the step by the host: performTableWrite)
        return mNet.isFinite();
    }

    bool runCommand(const CommandSpec& cmd, const float* argv, int argc, const CommandContext& ctx,
                    Error& err) override {
        CommandContext mine = ctx;
        mine.tables = &mWrites;
        return mss::runCommand(mNet, cmd, argv, argc, mine, err);
    }
    int numTableWrites() const override { return mWrites.count; }
    float tableWriteSource(int t) const override { return mWrites.w[t].buffer; }
    int tableWriteNeeds(int t) const override { return out::needs(mNet, mWrites.w[t]); }
    const char* tableWriteName(int t) const override { return mWrites.w[t].name; }
    bool tableWriteLive(int t) const override { return mWrites.w[t].live; }
    void bindTableWrite(int t, float* data, int size, int stride) override {
        out::TableWrite& w = mWrites.w[t];
        w.data = data;
        w.size = data ? size : 0;
        w.stride = stride;
        if (!data)
            w.live = false;
    }
    void performTableWrite(int t) override { out::performWrite(mNet, mWrites.w[t]); }
    void clearTableWrites() override { mWrites.count = 0; }
    int recordOf(int record, int index, float* out) const override { return mss::recordOf(mNet, record, index, out); }
    void sanitize() override { mNet.sanitize(); }

    int numTables() const override { return mNet.numTables(); }
    float tableSource(int t) const override { return mNet.table(t).source; }
    void bindTable(int t, const float* data, int size, int stride) override { mNet.bindTable(t, data, size, stride); }
    int takeBroken(int* out, int max) override { return mNet.takeBroken(out, max); }
    int takeBrokenLost() override { return mNet.takeBrokenLost(); }
    bool staleNews() override {
        if (!mSolver)
            return false;
        if (!mSolver->stale()) {
            mStaleReported = false;
            return false;
        }
        mSolver->clearStale();
        const bool news = !mStaleReported;
        mStaleReported = true;
        return news;
    }

    bool readoutActive() const override { return mReadout.active(); }
    int numSlots() const override { return mReadout.numSlots(); }
    void writeSlots(float* dest, int n) override { mReadout.writeSlots(mNet, dest, n); }

private:
    Instance() = default;

    struct Parts {
        void* self = nullptr;
        void* net = nullptr;
        std::size_t netBytes = 0;
        void* readout = nullptr;
        std::size_t readoutBytes = 0;
        void* solver = nullptr;
        void* solverArrays = nullptr;
        std::size_t solverBytes = 0;
        Signal* signals = nullptr;
        float* scratch = nullptr;
        float* answer = nullptr;
        int replyFloats = 0;
    };

    // The one layout: counted (an Arena without memory) or taken. The parts' own sizes
    // come from their counting passes (Network, Readout and ImplicitSolver::bytesNeeded).
    static void carve(Arena& a, const Layout& l, Parts& p) {
        p.self = a.take<Instance>(1);
        p.netBytes = Net::bytesNeeded(l.cap);
        p.net = a.take<char>(p.netBytes);
        p.readoutBytes = Readout<Dim, Real>::bytesNeeded(l.readout, l.cap.masses);
        p.readout = a.take<char>(p.readoutBytes);
        p.solverBytes = l.factor ? Solver::bytesNeeded(*l.factor) : 0;
        p.solver = a.take<Solver>(1);
        p.solverArrays = p.solverBytes > 0 ? a.take<char>(p.solverBytes) : nullptr;
        const std::size_t signals = std::size_t(l.signals > 0 ? l.signals : 1);
        p.signals = a.take<Signal>(signals);
        p.scratch = a.take<float>(l.scratchFloats);
        const long reply = answerFloats<Dim>(l.cap);
        p.replyFloats = reply < long(1) << 30 ? int(reply) : 1 << 30;
        p.answer = a.take<float>(std::size_t(p.replyFloats));
    }

    Net mNet;
    out::TableWrites mWrites; // table outputs waiting for the end of the step
    Readout<Dim, Real> mReadout;
    Solver* mSolver = nullptr; // when attached
    void* mSolverSpace = nullptr;
    void* mSolverArrays = nullptr;
    std::size_t mSolverBytes = 0;
    bool mStaleReported = false;
};

// The bytes and the instance for a model of either state type.
template <int Dim> std::size_t instanceBytes(bool isDouble, const typename ModelInstance<Dim>::Layout& l) {
    return isDouble ? Instance<Dim, double>::bytesNeeded(l) : Instance<Dim, float>::bytesNeeded(l);
}
template <int Dim>
ModelInstance<Dim>* createInstance(bool isDouble, void* memory, std::size_t bytes,
                                   const typename ModelInstance<Dim>::Layout& l) {
    if (isDouble)
        return Instance<Dim, double>::create(memory, bytes, l);
    return Instance<Dim, float>::create(memory, bytes, l);
}

// What a model Buffer holds for a playing instance (null: none could start yet): no model
// (missing, zeros of a b_alloc, malformed), one its memory holds, or one it does not
// (another dimension, precision or status output, larger). err says why it is not Fits.
enum class Held { None, Fits, Outgrown };
template <int Dim>
Held classify(const ModelInstance<Dim>* inst, Parsed p, const ParsedModel& m, bool isDouble, bool hasStatus,
              int numOutlets, Error& err) {
    if (p == Parsed::NoModel)
        return Held::None;
    const ModelHeader& h = m.header;
    if (h.dim != Dim) {
        err.fail("model is %dD but this UGen is %dD", h.dim, Dim);
        return Held::Outgrown;
    }
    if (h.doublePrecision != isDouble || h.statusOutput != hasStatus) {
        err.fail("its precision or status output changed");
        return Held::Outgrown;
    }
    // a malformed readout (its counting pass failed) is a model, not one that fits
    if (p == Parsed::BadReadout || !inst)
        return Held::Outgrown;
    return inst->fits(m, numOutlets, err) ? Held::Fits : Held::Outgrown;
}

} // namespace mss
