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
// Every value is computed from the state after the last step, with the step's own
// arithmetic (Network::lengthOf, powerLaw): link force and elongation speed are what the
// next step's damper and spring would use. Acceleration is the velocity change over
// the last sample (v - v_before, all sub-steps), force is M times it (0 for fixed masses).
#pragma once

#include "mss_model_format.hpp"

#include <cmath>
#include <cstdint>

namespace mss {

enum class Quantity : int {
    // masses
    Pos = 0,
    Vel = 1,
    Force = 2,
    Accel = 3,
    Dist = 4, // to the point (px, py, pz)
    Kinetic = 5, // M |v|^2 / 2 (0 for fixed masses)
    Mass = 6,
    NumLinks = 7, // links of every kind attached (links, NLlinks, xlinks)
    Mobile = 8, // 1 mobile, 0 fixed
    // links and NLlinks
    Length = 16, // axis: x_a - x_b; norm: the length (1D: |x_a - x_b|)
    Elong = 17, // length - L0 (1D: x_a - x_b - L0)
    ElongSpeed = 18, // 1D v_a - v_b, 2D/3D L - L_prev (what the damper uses)
    LinkForce = 19, // the link's force along itself, > 0 pulling its ends together
    Potential = 20, // K e^2 / 2; NLlinks K |e|^(pow+1) / (pow+1) inside the gate
    Centre = 21 // (x_a + x_b) / 2
};

enum class StatKind : int { Mean = 0, Std, Sum, Count, Min, Max, NumKinds };
enum class CmpOp : int { Ge = 0, Lt, Eq, Gt, Le, Ne, NumOps }; // pmpd: Sup is >=, Inf is <

namespace readout {

constexpr int kSelection = 1, kProbe = 2, kStat = 3, kTest = 4;
constexpr int kProbeSize = 2 + 9, kStatSize = 2 + 11, kCondSize = 7;
constexpr int kNorm = 3;
enum ElementKind { Masses = 0, Links = 1, NLLinks = 2, XLinks = 3 };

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
struct Cond {
    int q, axis, op;
    float value;
    float p[3];
};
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

    // Before the sub-steps of each sample: velocities, for acceleration and force.
    void beforeSample(const Net& net) {
        if (mNeedVPrev)
            rememberVelocities(net);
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

    // One quantity of one element (0 for an element the network no longer has).
    float value(const Net& net, int kind, int q, int axis, const float* pt, int i) const {
        if (kind == readout::Masses)
            return net.validMass(i) ? massValue(net, q, axis, pt, i) : 0.f;
        if (kind == readout::Links)
            return net.validLink(i) ? linkValue(net, false, q, axis, i) : 0.f;
        if (kind == readout::XLinks)
            return net.validXLink(i) ? xlinkValue(net, q, axis, i) : 0.f;
        return net.validNL(i) ? linkValue(net, true, q, axis, i) : 0.f;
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

    static float norm(const Real* c) {
        if (Dim == 1)
            return float(std::fabs(c[0]));
        return float(Net::lengthOf(c));
    }
    static float pick(const Real* c, int axis) { return axis == readout::kNorm ? norm(c) : float(c[axis]); }

    float massValue(const Net& net, int q, int axis, const float* pt, int i) const {
        Real c[3] = { 0, 0, 0 };
        switch (Quantity(q)) {
        case Quantity::Pos:
            for (int k = 0; k < Dim; ++k)
                c[k] = net.position(k, i);
            return pick(c, axis);
        case Quantity::Vel:
            if (axis == readout::kNorm)
                return float(net.speedOf(i));
            return float(net.velocity(axis, i));
        case Quantity::Accel:
        case Quantity::Force: {
            Real M = Quantity(q) == Quantity::Force ? (net.isMobile(i) ? Real(net.massM(i)) : Real(0)) : Real(1);
            for (int k = 0; k < Dim; ++k)
                c[k] = M * (net.velocity(k, i) - mVPrev[k][i]);
            return pick(c, axis);
        }
        case Quantity::Dist:
            for (int k = 0; k < Dim; ++k)
                c[k] = net.position(k, i) - pt[k];
            return pick(c, axis);
        case Quantity::Kinetic: {
            if (!net.isMobile(i))
                return 0.f;
            Real v = net.speedOf(i);
            return float(Real(0.5f) * Real(net.massM(i)) * (v * v));
        }
        case Quantity::Mass: return net.massM(i);
        case Quantity::NumLinks: return float(net.numLinksAt(i));
        case Quantity::Mobile: return net.isMobile(i) ? 1.f : 0.f;
        default: return 0.f;
        }
    }

    // The link's ends a, b and x_a - x_b per axis; returns the length the step measures
    // (1D: signed x_a - x_b).
    static Real geometry(const Net& net, int a, int b, Real* d) {
        for (int k = 0; k < Dim; ++k)
            d[k] = net.position(k, a) - net.position(k, b);
        if (Dim == 1)
            return d[0];
        Real e[3] = { 0, 0, 0 };
        for (int k = 0; k < Dim; ++k)
            e[k] = net.position(k, b) - net.position(k, a); // the step's own order of subtraction
        return Net::lengthOf(e);
    }

    float linkValue(const Net& net, bool nl, int q, int axis, int i) const {
        const int a = nl ? net.nlA(i) : net.linkA(i);
        const int b = nl ? net.nlB(i) : net.linkB(i);
        Real d[3] = { 0, 0, 0 };
        const Real L = geometry(net, a, b, d);
        const Real L0 = nl ? net.nlRest(i) : net.linkRest(i);
        const Real K = nl ? net.nlK(i) : net.linkK(i);
        const Real D = nl ? net.nlD(i) : net.linkD(i);
        const Real e = L - L0;
        // what the damper sees: 1D the velocity difference, 2D/3D the length change
        const Real speed = Dim == 1 ? net.velocity(0, a) - net.velocity(0, b)
                                    : L - Real(nl ? net.nlStore(i) : net.linkPrev(i));
        switch (Quantity(q)) {
        case Quantity::Length:
            if (axis == readout::kNorm)
                return float(std::fabs(L));
            return float(d[axis]);
        case Quantity::Elong: return float(e);
        case Quantity::ElongSpeed: return float(speed);
        case Quantity::LinkForce: {
            if (!nl) {
                Real F = K * e;
                return float(F + D * speed);
            }
            const Real gate = Dim == 1 ? e : L; // 1D gates the deformation, 2D/3D the length
            if (!(net.nlLMin(i) < gate && gate < net.nlLMax(i)))
                return 0.f;
            Real F = Net::powerLaw(float(K), e, net.nlPow(i));
            return float(F + D * speed);
        }
        case Quantity::Potential: {
            if (!nl)
                return float(Real(0.5f) * K * (e * e));
            const Real gate = Dim == 1 ? e : L;
            const float pw = net.nlPow(i);
            if (!(net.nlLMin(i) < gate && gate < net.nlLMax(i)) || !(pw > -1.f))
                return 0.f;
            return float(double(K) * std::pow(double(std::fabs(e)), double(pw) + 1.0) / (double(pw) + 1.0));
        }
        case Quantity::Centre: {
            Real c[3] = { 0, 0, 0 };
            for (int k = 0; k < Dim; ++k)
                c[k] = Real(0.5f) * (net.position(k, a) + net.position(k, b));
            return pick(c, axis);
        }
        default: return 0.f;
        }
    }

    // An xlink's quantities (hinge: the angle for the length): the length and its rate as
    // its damper measures them (L - Lprev), the force the last step gave (0 outside the
    // gate, inactive or broken); potential only for power laws.
    float xlinkValue(const Net& net, int q, int axis, int i) const {
        const auto& l = net.xlink(i);
        Real d[3] = { 0, 0, 0 };
        Real L = geometry(net, l.a, l.b, d);
        if (l.kind == int(LawKind::Hinge)) {
            L = net.xLength(l);
            for (int k = 0; k < Dim; ++k)
                d[k] = k == 0 ? L : 0;
        }
        const Real e = L - Real(l.L0);
        switch (Quantity(q)) {
        case Quantity::Length:
            if (axis == readout::kNorm)
                return float(std::fabs(L));
            return float(d[axis]);
        case Quantity::Elong: return float(e);
        case Quantity::ElongSpeed: return float(L - l.lPrev);
        case Quantity::LinkForce: return float(l.force);
        case Quantity::Potential: {
            const bool power = l.kind == int(LawKind::Power) || l.kind == int(LawKind::TLink);
            if (!power || !l.active || !(L >= l.lMin && L < l.lMax) || !(l.pow > -1.f))
                return 0.f;
            return float(double(l.K) * std::pow(double(std::fabs(e)), double(l.pow) + 1.0) / (double(l.pow) + 1.0));
        }
        case Quantity::Centre: {
            Real c[3] = { 0, 0, 0 };
            for (int k = 0; k < Dim; ++k)
                c[k] = Real(0.5f) * (net.position(k, l.a) + net.position(k, l.b));
            return pick(c, axis);
        }
        default: return 0.f;
        }
    }

    static bool compare(float x, int op, float v) {
        switch (CmpOp(op)) {
        case CmpOp::Ge: return x >= v;
        case CmpOp::Lt: return x < v;
        case CmpOp::Eq: return x == v;
        case CmpOp::Gt: return x > v;
        case CmpOp::Le: return x <= v;
        default: return x != v;
        }
    }

    bool passes(const Net& net, const readout::Test& t, int i) const {
        const int kind = mSel[t.sel].kind;
        for (int k = 0; k < t.numConds; ++k) {
            const readout::Cond& c = mCond[t.condStart + k];
            if (!compare(value(net, kind, c.q, c.axis, c.p, i), c.op, c.value))
                return false;
        }
        return true;
    }

    // Mean and std in double (two passes over the values, kept in mScratch), so they do
    // not depend on the element order beyond double rounding. An empty selection gives 0.
    float statValue(const Net& net, const readout::Stat& st) {
        const readout::Selection& sel = mSel[st.sel];
        const readout::Test* t = st.test >= 0 ? &mTest[st.test] : nullptr;
        double sum = 0.0, lo = 0.0, hi = 0.0;
        int n = 0;
        for (int e = 0; e < sel.count; ++e) {
            int i = mIdx[sel.start + e];
            if (!exists(net, sel.kind, i) || (t && !passes(net, *t, i)))
                continue;
            float v = value(net, sel.kind, st.q, st.axis, st.p, i);
            mScratch[n] = v;
            lo = n == 0 || v < lo ? v : lo;
            hi = n == 0 || v > hi ? v : hi;
            sum += v;
            ++n;
        }
        switch (StatKind(st.stat)) {
        case StatKind::Count: return float(n);
        case StatKind::Sum: return float(sum);
        case StatKind::Min: return float(lo);
        case StatKind::Max: return float(hi);
        case StatKind::Mean: return n > 0 ? float(sum / n) : 0.f;
        default: break;
        }
        if (n == 0)
            return 0.f;
        const double mean = sum / n;
        double sq = 0.0;
        for (int k = 0; k < n; ++k) {
            double dv = double(mScratch[k]) - mean;
            sq += dv * dv;
        }
        return float(std::sqrt(sq / n));
    }

    static bool exists(const Net& net, int kind, int i) {
        return kind == readout::Masses ? net.validMass(i)
            : kind == readout::Links   ? net.validLink(i)
            : kind == readout::XLinks  ? net.validXLink(i)
                                       : net.validNL(i);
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

// Network::process with readout: the same steps, sample by sample, with the readout's
// hook before each sample and its outputs after the bindings'. Bit-identical network
// state; only the outputs gain the readout's channels.
template <int Dim, typename Real>
void processWithReadout(Network<Dim, Real>& net, Readout<Dim, Real>& ro, const Signal* in, int numIn, const Signal* params,
                        int numParams, float* const* out, int numOutlets, int nSamples, int loops, Signal* scratch,
                        float** outScratch) {
    if (!ro.perSample()) { // only slots: the block at once
        net.process(in, params, numParams, out, numOutlets, nSamples, loops);
        return;
    }
    for (int s = 0; s < nSamples; ++s) {
        for (int k = 0; k < numIn; ++k)
            scratch[k] = { in[k].data + s * in[k].stride, in[k].stride };
        for (int p = 0; p < numParams; ++p)
            scratch[numIn + p] = { params[p].data + s * params[p].stride, params[p].stride };
        for (int o = 0; o < numOutlets; ++o)
            outScratch[o] = out[o] + s;
        ro.beforeSample(net);
        net.process(scratch, scratch + numIn, numParams, outScratch, numOutlets, 1, loops);
        ro.writeOutputs(net, outScratch, numOutlets, 0);
    }
}

} // namespace mss
