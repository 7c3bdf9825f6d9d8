// MSS engine: readout. Per-element quantities (probes), statistics and pmpd-style tests
// over a network's state, delivered as UGen outputs (every sample) and as "slots": a
// flat float array the host writes into a state Buffer every block.
//
// Declared in the model buffer's readout section (after the parameter bindings: marker
// format::kReadoutMarker, size in floats, then the records; no marker: none). It is a
// sequence of records
// [type, size, payload...], size counting every float of the record:
//   1 selection  kind (0 masses, 1 links, 2 NLlinks, 3 xlinks), n, index[n]
//   2 probe      selection, quantity, axis, outlet (-1: none), gain, px, py, pz, slots (0/1)
//                one value per element of the selection: outlets outlet .. outlet+n-1
//   3 stat       selection, quantity, axis, outlet (-1: none), gain, px, py, pz, stat, test (-1), slots
//                one value over the selection (only the elements passing `test`, if >= 0)
//   4 test       selection, mask (0/1), nConds, then nConds x (quantity, axis, op, value, px, py, pz)
//                an element passes when every condition holds; mask 1 puts 0/1 per element in the slots
// Selections, probes, stats and tests are numbered in order of appearance, each kind on
// its own. Slots are handed out in record order (probe: n, stat: 1, test mask: n).
// axis: 0..dim-1 a component, 3 the norm (Euclidean length; |x| in 1D). Quantities that
// are scalars ignore it. (px, py, pz): the point of `Dist`.
//
// The quantities, components, comparisons and statistics are observing's one vocabulary
// (mss_observe.hpp, with pmpd's queries), each element's value computed there: from the
// state after the last step, with the step's own arithmetic, rounded to float here (before
// a test compares it or a statistic sums it). Acceleration is the velocity change over the
// last sample (v - v_before, all sub-steps), force is M times it (0 for fixed masses): the
// readout observes the network's stepping loop (Network::process's observer) to keep
// v_before.
#pragma once

#include "mss_model_format.hpp"
#include "mss_observe.hpp"

#include <cmath>
#include <cstdint>

namespace mss {

namespace readout {

constexpr int kSelection = 1, kProbe = 2, kStat = 3, kTest = 4;
constexpr int kProbeSize = 2 + 9, kStatSize = 2 + 11, kCondSize = 7;
constexpr int kNorm = observe::kNorm;
using observe::ElementKind;
using observe::Masses;
using observe::Links;
using observe::NLLinks;
using observe::XLinks;

inline bool isMassQuantity(int q) { return q >= 0 && q <= int(Quantity::Mobile); }
inline bool isLinkQuantity(int q) { return q >= int(Quantity::Length) && q <= int(Quantity::Centre); }

struct Selection {
    int kind;
    int start; // into the index pool
    int count;
};
struct Probe {
    int sel, q, axis, outlet;
    float gain;
    float p[3];
    int slot; // first slot, or -1
};
struct Stat {
    int sel, q, axis, stat, outlet;
    float gain;
    float p[3];
    int test, slot;
};
using Cond = observe::Cond;
struct Test {
    int sel, condStart, numConds, slot;
};

// How much a readout section needs (measured while validating it).
struct Counts {
    int selections = 0, indices = 0, probes = 0, stats = 0, tests = 0, conds = 0, slots = 0, maxSelection = 0;
    bool fits(const Counts& c) const {
        return c.selections <= selections && c.indices <= indices && c.probes <= probes && c.stats <= stats
            && c.tests <= tests && c.conds <= conds && c.maxSelection <= maxSelection;
    }
};

} // namespace readout

template <int Dim, typename Real = float> class Readout {
public:
    using Counts = readout::Counts;
    using Net = Network<Dim, Real>; // float (pmpd's) or double state
    using Values = observe::Values<Dim, Real>;
    static constexpr const char* kGrew = "the model's readout grew beyond what the UGen was built with; rebuild the Synth";

    // What measure remembers of the records it has checked, for the later records that
    // name them: each selection's kind and size (2 ints), each test's selection, in ints
    // handed in (Readout::check hands in its own), so that checking stays linear in the
    // section's size without memory of its own. Empty (the default): measure only counts
    // what the memory must hold, and leaves the checks that name earlier records (and the
    // slot count) to a second call with notes.
    struct Notes {
        int* selections = nullptr; // [kind, count] per selection
        int* tests = nullptr;      // selection per test
        int maxSelections = 0, maxTests = 0;
        bool given = false;
    };
    // Notes in `ints` (noteInts(c) of them) for sections of at most c's selections and tests.
    static Notes notesFor(int* ints, const Counts& c) {
        return { ints, ints + 2 * c.selections, c.selections, c.tests, true };
    }
    static std::size_t noteInts(const Counts& c) { return std::size_t(2 * c.selections + c.tests); }

    // Validates a readout section against the model's element counts and the UGen's
    // outputs; fills `c` with what it needs. An empty section (size 0) is valid. With
    // notes too small for the section's selections or tests, it fails (the readout grew).
    static bool measure(const float* d, int size, const Capacity& n, int numOutlets, Counts& c, Error& err,
                        const Notes& notes) {
        using namespace readout;
        c = Counts();
        int pos = 0;
        const bool counting = !notes.given;
        auto selKind = [&](int sel) { return notes.selections[2 * sel]; };
        auto selCount = [&](int sel) { return notes.selections[2 * sel + 1]; };
        auto testSel = [&](int test) { return notes.tests[test]; };
        while (pos < size) {
            if (size - pos < 2)
                return err.fail("readout record %d is truncated", pos);
            int type, len;
            if (!detail::asIndex(d[pos], 5, type) || !detail::asIndex(d[pos + 1], size - pos + 1, len) || len < 2)
                return err.fail("readout record at %d: bad type %g or size %g", pos, double(d[pos]),
                                double(d[pos + 1]));
            const float* r = d + pos + 2;
            const int m = len - 2;
            if (!detail::allFinite(r, m))
                return err.fail("readout record at %d holds a non-finite number", pos);
            if (type == kSelection) {
                int kind, count;
                if (m < 2 || !detail::asIndex(r[0], 4, kind) || !detail::asIndex(r[1], m - 1, count) || count != m - 2)
                    return err.fail("readout selection %d: bad kind %g or count", c.selections, double(r[0]));
                int limit = kind == Masses ? n.masses : kind == Links ? n.links : kind == NLLinks ? n.nlLinks : n.xLinks;
                for (int k = 0; k < count; ++k) {
                    int idx;
                    if (!detail::asIndex(r[2 + k], limit, idx))
                        return err.fail("readout selection %d: element %g out of range (the model has %d)",
                                        c.selections, double(r[2 + k]), limit);
                }
                if (!counting) {
                    if (c.selections >= notes.maxSelections)
                        return err.fail("%s", kGrew);
                    notes.selections[2 * c.selections] = kind;
                    notes.selections[2 * c.selections + 1] = count;
                }
                c.selections++;
                c.indices += count;
                c.maxSelection = count > c.maxSelection ? count : c.maxSelection;
            } else if (type == kProbe || type == kStat) {
                bool probe = type == kProbe;
                if (m != (probe ? kProbeSize : kStatSize) - 2)
                    return err.fail("readout %s record at %d has size %d", probe ? "probe" : "stat", pos, len);
                int sel, q, axis;
                if (!detail::asIndex(r[0], c.selections, sel))
                    return err.fail("readout at %d uses selection %g, not declared before it", pos, double(r[0]));
                if (counting) { // the checks that name the selection come with notes
                    ++(probe ? c.probes : c.stats);
                    pos += len;
                    continue;
                }
                if (!validQuantity(r[1], selKind(sel), q) || !validAxis(r[2], axis))
                    return err.fail("readout at %d: quantity %g or axis %g invalid for its elements", pos, double(r[1]),
                                    double(r[2]));
                int count = probe ? selCount(sel) : 1;
                if (!validOutlet(r[3], count, numOutlets))
                    return err.fail("readout at %d writes outlets %g..%g, but the UGen has %d outputs", pos,
                                    double(r[3]), double(r[3]) + count - 1, numOutlets);
                if (probe) {
                    c.probes++;
                    if (r[8] != 0.f)
                        c.slots += count;
                } else {
                    int st;
                    if (!detail::asIndex(r[8], int(StatKind::NumKinds), st))
                        return err.fail("readout stat at %d: unknown statistic %g", pos, double(r[8]));
                    if (r[9] != -1.f) {
                        int test;
                        if (!detail::asIndex(r[9], c.tests, test) || testSel(test) != sel)
                            return err.fail("readout stat at %d: test %g must be declared before it, on the same "
                                            "selection",
                                            pos, double(r[9]));
                    }
                    c.stats++;
                    if (r[10] != 0.f)
                        c.slots += 1;
                }
            } else if (type == kTest) {
                int sel, nc;
                if (m < 3 || !detail::asIndex(r[0], c.selections, sel) || !detail::asIndex(r[2], 1 << 16, nc)
                    || m != 3 + nc * kCondSize)
                    return err.fail("readout test %d: bad selection %g or condition count", c.tests, double(r[0]));
                if (!counting && c.tests >= notes.maxTests)
                    return err.fail("%s", kGrew);
                for (int k = 0; !counting && k < nc; ++k) {
                    const float* cr = r + 3 + k * kCondSize;
                    int q, axis, op;
                    if (!validQuantity(cr[0], selKind(sel), q) || !validAxis(cr[1], axis)
                        || !detail::asIndex(cr[2], int(CmpOp::NumOps), op))
                        return err.fail("readout test %d, condition %d: bad quantity %g, axis %g or comparison %g",
                                        c.tests, k, double(cr[0]), double(cr[1]), double(cr[2]));
                }
                if (!counting) {
                    notes.tests[c.tests] = sel;
                    if (r[1] != 0.f)
                        c.slots += selCount(sel);
                }
                c.tests++;
                c.conds += nc;
            } else {
                return err.fail("readout record at %d: unknown type %d", pos, type);
            }
            pos += len;
        }
        return true;
    }

    // Bytes `init` needs for these counts and a network of `massCapacity` masses.
    static std::size_t bytesNeeded(const Counts& c, int massCapacity) {
        Readout probe;
        Arena counter;
        probe.carve(counter, c, massCapacity);
        return counter.used();
    }

    bool init(void* memory, std::size_t bytes, const Counts& c, int massCapacity) {
        Arena arena = alignedArena(memory, bytes);
        carve(arena, c, massCapacity);
        if (arena.overflowed())
            return false;
        mCap = c;
        mMassCap = massCapacity;
        clear();
        return true;
    }

    void clear() {
        mNumSel = mNumIdx = mNumProbes = mNumStats = mNumTests = mNumConds = mNumSlots = 0;
        mNeedVPrev = mPerSample = false;
    }

    // measure with this readout's own notes (sized for its capacity), touching nothing
    // the readout plays: a section that fails leaves the loaded one as it was. Also fails
    // when the section does not fit the capacity.
    bool check(const float* d, int size, const Capacity& n, int numOutlets, Counts& c, Error& err) const {
        if (!measure(d, size, n, numOutlets, c, err, notesFor(mNotes, mCap)))
            return false;
        return mCap.fits(c) || err.fail("%s", kGrew);
    }
    // Whether a section of these counts (measure's, without notes) fits this readout's memory.
    bool holds(const Counts& c) const { return mCap.fits(c); }

    // Loads a section `measure` accepted, into memory sized for at least its counts.
    // False (and empty) if it does not fit.
    bool load(const float* d, int size, const Counts& c, const Net& net) {
        using namespace readout;
        clear();
        if (!mCap.fits(c))
            return false;
        int pos = 0, slot = 0;
        while (pos < size) {
            int type = int(d[pos]), len = int(d[pos + 1]);
            const float* r = d + pos + 2;
            if (type == kSelection) {
                int count = int(r[1]);
                mSel[mNumSel++] = { int(r[0]), mNumIdx, count };
                for (int k = 0; k < count; ++k)
                    mIdx[mNumIdx++] = std::int32_t(r[2 + k]);
            } else if (type == kProbe) {
                Probe& p = mProbe[mNumProbes++];
                p = { int(r[0]), int(r[1]), int(r[2]), int(r[3]), r[4], { r[5], r[6], r[7] }, -1 };
                if (r[8] != 0.f) {
                    p.slot = slot;
                    slot += mSel[p.sel].count;
                }
                noteQuantity(p.q);
            } else if (type == kStat) {
                Stat& s = mStat[mNumStats++];
                s = { int(r[0]), int(r[1]), int(r[2]), int(r[8]), int(r[3]), r[4], { r[5], r[6], r[7] }, int(r[9]), -1 };
                if (r[10] != 0.f)
                    s.slot = slot++;
                noteQuantity(s.q);
            } else if (type == kTest) {
                Test& t = mTest[mNumTests++];
                t = { int(r[0]), mNumConds, int(r[2]), -1 };
                for (int k = 0; k < t.numConds; ++k) {
                    const float* cr = r + 3 + k * kCondSize;
                    mCond[mNumConds++] = { int(cr[0]), int(cr[1]), int(cr[2]), cr[3], { cr[4], cr[5], cr[6] } };
                    noteQuantity(int(cr[0]));
                }
                if (r[1] != 0.f) {
                    t.slot = slot;
                    slot += mSel[t.sel].count;
                }
            }
            pos += len;
        }
        mNumSlots = slot;
        mPerSample = mNeedVPrev;
        for (int k = 0; k < mNumProbes; ++k)
            mPerSample = mPerSample || mProbe[k].outlet >= 0;
        for (int k = 0; k < mNumStats; ++k)
            mPerSample = mPerSample || mStat[k].outlet >= 0;
        if (mNeedVPrev)
            rememberVelocities(net);
        return true;
    }

    bool active() const { return mNumProbes + mNumStats + mNumTests > 0; }
    int numSlots() const { return mNumSlots; }
    // Whether anything is read every sample (outputs, or velocities for force and
    // acceleration); if not, the network may run a whole block at once.
    bool perSample() const { return mPerSample; }

    // What watches the stepping for this readout (Network::process's observer, in its one
    // loop): before each sample's steps the velocities (for acceleration and force), after
    // its outputs every probe's and stat's value added into its outlets. Pass it only when
    // perSample(); otherwise the block runs unobserved and the slots are read after it.
    struct Observer {
        Readout& ro;
        void before(const Net& net, int) {
            if (ro.mNeedVPrev)
                ro.rememberVelocities(net);
        }
        void after(const Net& net, float* const* out, int numOutlets, int s) { ro.writeOutputs(net, out, numOutlets, s); }
    };
    Observer observer() { return Observer { *this }; }

    // One block of the network (Network::process's arguments), observed by this readout
    // when it reads anything every sample, else unobserved: the plain loop.
    void process(Net& net, const Signal* in, const Signal* params, int numParams, float* const* out, int numOutlets,
                 int nSamples, int loops) {
        if (mPerSample)
            net.process(in, params, numParams, out, numOutlets, nSamples, loops, observer());
        else
            net.process(in, params, numParams, out, numOutlets, nSamples, loops);
    }

    // Adds every probe's and stat's value (times its gain) into its outlets at sample s.
    void writeOutputs(const Net& net, float* const* out, int numOutlets, int s) {
        for (int k = 0; k < mNumProbes; ++k) {
            const readout::Probe& p = mProbe[k];
            if (p.outlet < 0)
                continue;
            const readout::Selection& sel = mSel[p.sel];
            for (int e = 0; e < sel.count && p.outlet + e < numOutlets; ++e)
                out[p.outlet + e][s] += p.gain * value(net, sel.kind, p.q, p.axis, p.p, mIdx[sel.start + e]);
        }
        for (int k = 0; k < mNumStats; ++k) {
            const readout::Stat& st = mStat[k];
            if (st.outlet >= 0 && st.outlet < numOutlets)
                out[st.outlet][s] += st.gain * statValue(net, st);
        }
    }

    // Writes slots 0 .. n-1 (values times gain; non-finite ones as 0) into dest.
    void writeSlots(const Net& net, float* dest, int n) {
        if (n > mNumSlots)
            n = mNumSlots;
        auto put = [&](int slot, float v) {
            if (slot >= 0 && slot < n)
                dest[slot] = (v - v) == 0.f ? v : 0.f;
        };
        for (int k = 0; k < mNumProbes; ++k) {
            const readout::Probe& p = mProbe[k];
            if (p.slot < 0)
                continue;
            const readout::Selection& sel = mSel[p.sel];
            for (int e = 0; e < sel.count && p.slot + e < n; ++e)
                put(p.slot + e, p.gain * value(net, sel.kind, p.q, p.axis, p.p, mIdx[sel.start + e]));
        }
        for (int k = 0; k < mNumStats; ++k)
            if (mStat[k].slot >= 0)
                put(mStat[k].slot, mStat[k].gain * statValue(net, mStat[k]));
        for (int k = 0; k < mNumTests; ++k) {
            const readout::Test& t = mTest[k];
            if (t.slot < 0)
                continue;
            const readout::Selection& sel = mSel[t.sel];
            for (int e = 0; e < sel.count && t.slot + e < n; ++e)
                put(t.slot + e, passes(net, t, mIdx[sel.start + e]) ? 1.f : 0.f);
        }
    }

    // One quantity of one element (0 for an element the network no longer has), as the
    // readout gives it: observe's value rounded to float.
    float value(const Net& net, int kind, int q, int axis, const float* pt, int i) const {
        return float(Values::value(net, kind, q, axis, pt, i, mVPrev));
    }

private:
    static bool validQuantity(float v, int kind, int& q) {
        if (!detail::asIndex(v, 32, q))
            return false;
        return kind == readout::Masses ? readout::isMassQuantity(q) : readout::isLinkQuantity(q);
    }
    static bool validAxis(float v, int& axis) {
        if (!detail::asIndex(v, 4, axis))
            return false;
        return axis < Dim || axis == readout::kNorm;
    }
    static bool validOutlet(float v, int count, int numOutlets) {
        if (v == -1.f)
            return true;
        int o;
        return detail::asIndex(v, numOutlets, o) && o + count <= numOutlets;
    }

    bool passes(const Net& net, const readout::Test& t, int i) const {
        const int kind = mSel[t.sel].kind;
        for (int k = 0; k < t.numConds; ++k) {
            const readout::Cond& c = mCond[t.condStart + k];
            if (!Values::template holds<float>(net, kind, c, i, mVPrev))
                return false;
        }
        return true;
    }

    // Mean and std in double (two passes over the values, kept in mScratch), so they do
    // not depend on the element order beyond double rounding. An empty selection gives 0.
    float statValue(const Net& net, const readout::Stat& st) {
        const readout::Selection& sel = mSel[st.sel];
        const readout::Test* t = st.test >= 0 ? &mTest[st.test] : nullptr;
        observe::Moments m;
        for (int e = 0; e < sel.count; ++e) {
            int i = mIdx[sel.start + e];
            if (!Values::exists(net, sel.kind, i) || (t && !passes(net, *t, i)))
                continue;
            float v = value(net, sel.kind, st.q, st.axis, st.p, i);
            mScratch[m.n] = v;
            m.add(v);
        }
        return float(observe::finish(StatKind(st.stat), m, mScratch));
    }

    void noteQuantity(int q) {
        if (q == int(Quantity::Force) || q == int(Quantity::Accel))
            mNeedVPrev = true;
    }

    void rememberVelocities(const Net& net) {
        const int n = net.numMasses() < mMassCap ? net.numMasses() : mMassCap;
        for (int k = 0; k < Dim; ++k)
            for (int i = 0; i < n; ++i)
                mVPrev[k][i] = net.velocity(k, i);
    }

    template <typename A> void carve(A& arena, const Counts& c, int massCapacity) {
        mSel = arena.template take<readout::Selection>(std::size_t(c.selections));
        mIdx = arena.template take<std::int32_t>(std::size_t(c.indices));
        mProbe = arena.template take<readout::Probe>(std::size_t(c.probes));
        mStat = arena.template take<readout::Stat>(std::size_t(c.stats));
        mTest = arena.template take<readout::Test>(std::size_t(c.tests));
        mCond = arena.template take<readout::Cond>(std::size_t(c.conds));
        for (int k = 0; k < Dim; ++k)
            mVPrev[k] = arena.template take<Real>(std::size_t(massCapacity));
        mScratch = arena.template take<float>(std::size_t(c.maxSelection));
        mNotes = arena.template take<int>(noteInts(c));
    }

    Counts mCap;
    int mMassCap = 0;
    int mNumSel = 0, mNumIdx = 0, mNumProbes = 0, mNumStats = 0, mNumTests = 0, mNumConds = 0, mNumSlots = 0;
    bool mNeedVPrev = false, mPerSample = false;
    readout::Selection* mSel = nullptr;
    std::int32_t* mIdx = nullptr;
    readout::Probe* mProbe = nullptr;
    readout::Stat* mStat = nullptr;
    readout::Test* mTest = nullptr;
    readout::Cond* mCond = nullptr;
    Real* mVPrev[Dim] = {};
    float* mScratch = nullptr; // a statistic's values (the largest selection)
    int* mNotes = nullptr;     // check's notes (noteInts of the capacity)
};

} // namespace mss
