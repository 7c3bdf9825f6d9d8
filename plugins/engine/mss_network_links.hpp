// MSS engine, the generic network's second part: its LINK TABLE (see mss_network.hpp).
//
// LinkTable<Dim, Real> holds what acts between the masses, in three tiers that the force
// pass evaluates in pmpd's order (LinkTier):
//   links    linear springs with dampers (mLA ...: K, D, L0 and the damper's last length)
//   NLlinks  pmpd~'s nonlinear links (mNA ...: K, D, Pow, L0, Lmin, Lmax, Lstore)
//   xlinks   links with a law of mss_laws.hpp (XLinkT records; hinges join three masses,
//            two arms in the two-pass kernel's incidence)
// and the elements they read or that act beside them: the force tables and the
// persistent interactors (mss_interactors.hpp) with their mass lists. It creates them,
// removes them (pmpd's delLink and delMass, keeping the order of what remains), keeps the
// queue of links that broke, and owns the structure the two-pass kernels need: the chain
// runs of the links, the incidence lists of each tier (linkkernel::Incidence) and the
// xlinks' law lists. Any change of the structure marks them stale (structureChanged,
// xlinksReshaped); the force pass brings them up to date in bounded work per step.
#pragma once

#include "mss_interactors.hpp"
#include "mss_laws.hpp"
#include "mss_linkkernel.hpp"
#include "mss_network_state.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace mss {

// The three kinds of link, in the order of the force pass.
enum class LinkTier : int { Links = 0, NLLinks = 1, XLinks = 2 };

template <int Dim, typename Real = float> class LinkTable : public NetworkState<Dim, Real> {
    using Base = NetworkState<Dim, Real>;

protected:
    // the parts below, by name (members of a dependent base need a using-declaration)
    using Base::length; using Base::mCap; using Base::mDegree; using Base::mNumMasses; using Base::mX;

public:
    using Base::validMass;
    using XLinkType = XLinkT<Real>;

    int numLinks() const { return mNumLinks; }
    int numNLLinks() const { return mNumNL; }
    int numXLinks() const { return mNumX; }
    int numTables() const { return mNumTables; }
    int numInteractors() const { return mNumInter; }

    // ---- creation (each returns the new index, or -1 when the capacity is full) ----

    // lPrev: the length (1D: signed difference) the damper starts from; pmpd takes the
    // current one, which `currentLength` gives.
    int addLink(int a, int b, float K, float D, float L0, float lPrev) {
        if (mNumLinks >= mCap.links || !validMass(a) || !validMass(b))
            return -1;
        int i = mNumLinks++;
        mRunsValid = false; // the incidence lists take the new link as their tail
        ++mDegree[a];
        ++mDegree[b];
        mLA[i] = a;
        mLB[i] = b;
        mLK[i] = K;
        mLD[i] = D;
        mLL0[i] = L0;
        mLPrev[i] = lPrev;
        return i;
    }

    // lStore: 1D the last deformation (x1 - x2 - L0), 2D/3D the last length.
    int addNLLink(int a, int b, float K, float D, float pow, float L0, float lMin, float lMax,
                  float lStore) {
        if (mNumNL >= mCap.nlLinks || !validMass(a) || !validMass(b))
            return -1;
        int i = mNumNL++;
        ++mDegree[a];
        ++mDegree[b];
        mNA[i] = a;
        mNB[i] = b;
        mNK[i] = K;
        mND[i] = D;
        mNPow[i] = pow;
        mNL0[i] = L0;
        mNLMin[i] = lMin;
        mNLMax[i] = lMax;
        mNLStore[i] = lStore;
        return i;
    }

    // A link with a nonlinear law (mss_laws.hpp); masses and tables must exist (hinge:
    // 2D only). lPrev, active, broken and force are taken as given.
    int addXLink(const XLinkType& l) {
        if (mNumX >= mCap.xLinks || !validXLinkShape(l))
            return -1;
        mXL[mNumX] = l;
        if (l.kind != int(LawKind::Hinge))
            mXL[mNumX].c = -1;
        ++mDegree[l.a];
        ++mDegree[l.b];
        if (mXL[mNumX].c >= 0)
            ++mDegree[l.c];
        mXValid = false;
        return mNumX++;
    }

    bool validXLinkShape(const XLinkType& l) const {
        if (l.kind < 0 || l.kind >= int(LawKind::Count) || !validMass(l.a) || !validMass(l.b))
            return false;
        if (l.kind == int(LawKind::Hinge) && (Dim != 2 || !validMass(l.c)))
            return false;
        auto tablesOk = [this](int first, int count) {
            return count == 0 || (first >= 0 && count > 0 && first + count <= mNumTables);
        };
        return tablesOk(l.kTable, l.kCount) && tablesOk(l.dTable, l.dCount);
    }

    // A persistent interactor acting on `count` masses (count < 0: all masses, present and
    // future), every step. Returns its index, or -1 (full, or a mass or table missing).
    int addInteractor(const Interactor& it, const int* masses, int count) {
        return addInteractorWith(it, count, [masses](int k) { return masses[k]; });
    }
    // The same with the k-th mass given by massAt(k).
    template <typename MassAt> int addInteractorWith(const Interactor& it, int count, MassAt massAt) {
        if (mNumInter >= mCap.interactors || !validInteractor(it) || (count > 0 && mNumPool + count > mCap.interMasses))
            return -1;
        for (int k = 0; k < count; ++k)
            if (!validMass(massAt(k)))
                return -1;
        Interactor& e = mInter[mNumInter];
        e = it;
        e.first = mNumPool;
        e.count = count < 0 ? -1 : count;
        for (int k = 0; k < count; ++k)
            mPool[mNumPool++] = massAt(k);
        return mNumInter++;
    }
    Interactor& interactor(int i) { return mInter[i]; }
    const Interactor& interactor(int i) const { return mInter[i]; }
    bool validInteractorIndex(int i) const { return i >= 0 && i < mNumInter; }
    bool validInteractor(const Interactor& it) const {
        if (it.kind < 0 || it.kind >= int(InterKind::Count) || !inter::existsIn(InterKind(it.kind), Dim))
            return false;
        if (it.kind == int(InterKind::Matrix))
            return it.tableX >= 0 && it.tableX < mNumTables && it.tableY < mNumTables;
        return true;
    }

    // A table named `source` (a buffer number for the UGen), unbound until bindTable;
    // -1 if full.
    int addTable(float source) {
        if (mNumTables >= mCap.tables)
            return -1;
        mTables[mNumTables] = Table {};
        mTables[mNumTables].source = source;
        return mNumTables++;
    }
    // The first table named `source`, added if there is none; -1 if full.
    int findOrAddTable(float source) {
        for (int t = 0; t < mNumTables; ++t)
            if (mTables[t].source == source)
                return t;
        return addTable(source);
    }
    const Table& table(int t) const { return mTables[t]; }
    // The host points a table at its data (every block: Buffers can change); null: missing.
    void bindTable(int t, const float* data, int size, int stride) {
        mTables[t].data = data;
        mTables[t].size = data ? size : 0;
        mTables[t].stride = stride;
    }

    // ---- queries ----

    bool validLink(int i) const { return i >= 0 && i < mNumLinks; }
    bool validNL(int i) const { return i >= 0 && i < mNumNL; }
    bool validXLink(int i) const { return i >= 0 && i < mNumX; }

    // (an xlink's kind and masses change through addXLink, setXEnds and the deletions;
    // who changes them through this reference calls xlinksReshaped before the next step)
    XLinkType& xlink(int i) { return mXL[i]; }
    void xlinksReshaped() { mXValid = false; }
    const XLinkType& xlink(int i) const { return mXL[i]; }
    float linkRest(int i) const { return mLL0[i]; }
    float nlRest(int i) const { return mNL0[i]; }
    int linkA(int i) const { return mLA[i]; }
    int linkB(int i) const { return mLB[i]; }
    float linkK(int i) const { return mLK[i]; }
    float linkD(int i) const { return mLD[i]; }
    int nlA(int i) const { return mNA[i]; }
    int nlB(int i) const { return mNB[i]; }
    float nlK(int i) const { return mNK[i]; }
    float nlD(int i) const { return mND[i]; }
    float nlPow(int i) const { return mNPow[i]; }
    Real linkPrev(int i) const { return mLPrev[i]; }
    float nlLMin(int i) const { return mNLMin[i]; }
    float nlLMax(int i) const { return mNLMax[i]; }
    Real nlStore(int i) const { return mNLStore[i]; }

    // The length (hinge: the angle) an xlink measures now.
    Real xLength(const XLinkType& l) const {
        if (l.kind == int(LawKind::Hinge))
            return Dim == 2 ? hingeAngle(l) : Real(0);
        Real d[3] = { 0, 0, 0 };
        for (int k = 0; k < Dim; ++k)
            d[k] = mX[k][l.a] - mX[k][l.b];
        return Dim == 1 ? d[0] : length(d);
    }

    static bool xlinkTouches(const XLinkType& l, int m) { return l.a == m || l.b == m || (l.c >= 0 && l.c == m); }

    // Links broken since the last call, oldest first, into out (at most max); returns
    // how many. takeBrokenLost: how many did not fit the queue (reported as a count).
    int takeBroken(int* out, int max) {
        int n = mNumBroken < max ? mNumBroken : max;
        for (int k = 0; k < n; ++k)
            out[k] = mBroken[k];
        for (int k = n; k < mNumBroken; ++k)
            mBroken[k - n] = mBroken[k];
        mNumBroken -= n;
        return n;
    }
    int takeBrokenLost() {
        int n = mBrokenLost;
        mBrokenLost = 0;
        return n;
    }

    // ---- the pmpd message set: the links ----

    void setLinkPrev(int i, Real lPrev) { mLPrev[i] = lPrev; }
    void setNLStore(int i, Real store) { mNLStore[i] = store; }
    void setLinkK(int i, float v) { mLK[i] = v; }
    void setLinkD(int i, float v) { mLD[i] = v; }
    void setLinkL(int i, float v) { mLL0[i] = v; }
    void setLinkLCurrent(int i, float p) { mLL0[i] += p * (mLPrev[i] - mLL0[i]); }
    void setNLK(int i, float v) { mNK[i] = v; }
    void setNLD(int i, float v) { mND[i] = v; }
    void setNLPow(int i, float v) { mNPow[i] = v; }
    void setNLL(int i, float v) { mNL0[i] = v; }
    void setNLLMin(int i, float v) { mNLMin[i] = v; }
    void setNLLMax(int i, float v) { mNLMax[i] = v; }
    // 1D keeps pmpd~'s quirk Q-A3: Lstore holds the deformation, not the length.
    void setNLLCurrent(int i, float p) { mNL0[i] += p * (mNLStore[i] - mNL0[i]); }

    // Active/inactive (pmpd's setActive re-initialises the damper's length).
    void setXActive(int i, bool on) {
        XLinkType& l = mXL[i];
        if (on && !l.active)
            l.lPrev = xLength(l);
        l.active = on ? 1 : 0;
        if (on)
            l.broken = 0;
    }
    // Reconnects an xlink's ends (pmpd's setEnd1/setEnd2/setEnd); the damper restarts
    // from the new length. False if a mass does not exist or the ends coincide.
    bool setXEnds(int i, int a, int b) {
        if (!validMass(a) || !validMass(b) || a == b)
            return false;
        XLinkType& l = mXL[i];
        --mDegree[l.a];
        --mDegree[l.b];
        l.a = a;
        l.b = b;
        ++mDegree[a];
        ++mDegree[b];
        l.lPrev = xLength(l);
        mXValid = false;
        return true;
    }
    // pmpd's setLCurrent: L0 += p (Lprev - L0).
    void setXLCurrent(int i, float p) { mXL[i].L0 = float(mXL[i].L0 + p * (mXL[i].lPrev - mXL[i].L0)); }

    // Rebuilds the two-pass kernels' incidence lists now (the step does it by itself after
    // a structure change; the benchmark times it alone).
    void rebuildIncidence() {
        buildIncidence();
        buildNLIncidence();
    }

protected:
    // ---- removal (Network::removeXLink and removeMass put the parts together) ----

    // Xlink i's slot goes (its masses' link counts drop, the xlinks after it move down);
    // the broken links not yet reported follow it, the deleted one leaves the queue.
    void dropXLink(int i) {
        const XLinkType& l = mXL[i];
        --mDegree[l.a];
        --mDegree[l.b];
        if (l.c >= 0)
            --mDegree[l.c];
        for (int k = i + 1; k < mNumX; ++k)
            mXL[k - 1] = mXL[k];
        --mNumX;
        mXValid = false;
        int kept = 0; // links broken and not yet reported: the deleted one goes, the others follow
        for (int k = 0; k < mNumBroken; ++k)
            if (mBroken[k] != i)
                mBroken[kept++] = mBroken[k] > i ? mBroken[k] - 1 : mBroken[k];
        mNumBroken = kept;
    }

    // The links and NLlinks on mass m go, the others move down in order with their ends
    // renumbered (the masses after m move down); moved(tier, from, to) is told of each
    // link that moved, so the bindings that name it follow.
    template <typename Moved> void dropLinksAt(int m, Moved moved) {
        mNumLinks = compactTier(mNumLinks, mLA, mLB, m, [&](int k, int to) {
            mLK[to] = mLK[k];
            mLD[to] = mLD[k];
            mLL0[to] = mLL0[k];
            mLPrev[to] = mLPrev[k];
            moved(LinkTier::Links, k, to);
        });
        mNumNL = compactTier(mNumNL, mNA, mNB, m, [&](int k, int to) {
            mNK[to] = mNK[k];
            mND[to] = mND[k];
            mNPow[to] = mNPow[k];
            mNL0[to] = mNL0[k];
            mNLMin[to] = mNLMin[k];
            mNLMax[to] = mNLMax[k];
            mNLStore[to] = mNLStore[k];
            moved(LinkTier::NLLinks, k, to);
        });
    }

    // One tier of two-mass links (ends A, B; n of them) without the links on mass m: each
    // kept link k goes to the next slot, its ends renumbered, and move(k, slot) moves its
    // fields. A removed link's masses lose one link each. Returns how many are kept.
    template <typename Move> int compactTier(int n, std::int32_t* A, std::int32_t* B, int m, Move move) {
        auto shifted = [m](int q) { return q > m ? q - 1 : q; };
        int kept = 0;
        for (int k = 0; k < n; ++k) {
            if (A[k] == m || B[k] == m) {
                --mDegree[A[k]];
                --mDegree[B[k]];
                continue;
            }
            A[kept] = shifted(A[k]);
            B[kept] = shifted(B[k]);
            move(k, kept);
            ++kept;
        }
        return kept;
    }

    // Mass m is going: the xlinks' ends and the interactors' masses after it move down.
    void shiftMassRefs(int m) {
        auto shifted = [m](int q) { return q > m ? q - 1 : q; };
        for (int k = 0; k < mNumX; ++k) {
            mXL[k].a = shifted(mXL[k].a);
            mXL[k].b = shifted(mXL[k].b);
            if (mXL[k].c >= 0)
                mXL[k].c = shifted(mXL[k].c);
        }
        for (int k = 0; k < mNumPool; ++k)
            mPool[k] = shifted(mPool[k]);
    }

    // After a change of the masses (delMass): every tier's chain runs, incidence lists
    // and law lists are rebuilt at the next step.
    void structureChanged() {
        mRunsValid = false;
        mLInc.valid = false; // rebuilt at the next step (linkkernel::Incidence)
        mNInc.valid = false;
        mXValid = false;
    }

    // Link i broke: into the queue takeBroken reads, or counted when the queue is full.
    void queueBroken(int i) {
        if (mNumBroken < kBrokenQueue)
            mBroken[mNumBroken++] = i;
        else
            ++mBrokenLost;
    }

    // pmpd2d's angle at m2 from m1 to m3 (from +Y, clockwise positive), wrapped.
    Real hingeAngle(const XLinkType& l) const {
        constexpr int Y = Dim > 1 ? 1 : 0;
        const Real x2 = mX[0][l.b], y2 = mX[Y][l.b];
        Real t1 = std::atan2(mX[0][l.a] - x2, mX[Y][l.a] - y2);
        Real t3 = std::atan2(mX[0][l.c] - x2, mX[Y][l.c] - y2);
        return law::wrapAngle(t3 - t1);
    }

    // ---- the structure the two-pass kernels read ----

    // The incidence lists: for mass m, entries inc[start[m] .. start[m + 1]), the slots
    // of its shares in link order (linkkernel::Incidence). Kept valid under live edits in
    // bounded work per step, without allocating (docs/guarantees.md): the first step after
    // a clear or a delMass merges every link (a counting sort, O(masses + links)), later
    // additions wait in the tail until it is long, and the slices are rebuilt
    // kSliceBudget per step.
    // The links' pass 1 reads stencil runs (linkkernel::StencilRun); the NLlinks' (slower
    // with them, linkkernel::nlPass) and the xlinks' (law by law) do not.
    void updateIncidence() { updateTier(mLInc, mNumLinks, mLA, mLB, mCap.links, mScratch, true); }
    void updateNLIncidence() { updateTier(mNInc, mNumNL, mNA, mNB, mCap.nlLinks, mNScratch, false); }

    void updateTier(linkkernel::Incidence& t, int n, const std::int32_t* A, const std::int32_t* B, int off,
                    Real* const* share, bool stencils) {
        const int pad = 2 * off; // the -0 slot after both shares' ranges
        if (!t.valid) {
            t.reset();
            for (int k = 0; k < Dim; ++k)
                share[k][pad] = -Real(0);
        }
        if (t.links == 0 ? n > 0 : t.tailDue(n)) {
            t.merge(mNumMasses, n, A, B, off, mIncTmp, stencils);
            t.measureOrder(off, Dim * sizeof(Real));
        }
        t.buildSlicesStep(linkkernel::kSliceBudget, pad);
    }

    // Everything at once (the benchmark: what one full build costs).
    void buildIncidence() {
        mLInc.valid = false;
        updateIncidence();
        mLInc.buildSlicesStep(1 << 30, 2 * mCap.links);
    }
    void buildNLIncidence() {
        mNInc.valid = false;
        updateNLIncidence();
        mNInc.buildSlicesStep(1 << 30, 2 * mCap.nlLinks);
    }

    static constexpr int kMinChainRun = 4; // shorter runs are not worth a second pass

    void findChainRuns() {
        mNumRuns = 0;
        mChainLinks = 0;
        int i = 0;
        while (i < mNumLinks) {
            int n = 0;
            while (i + n < mNumLinks && mLB[i + n] == mLA[i + n] + 1 && (n == 0 || mLA[i + n] == mLB[i + n - 1]))
                ++n;
            if (n >= kMinChainRun) {
                mRunStart[mNumRuns] = i;
                mRunLen[mNumRuns] = n;
                ++mNumRuns;
                mChainLinks += n;
                i += n;
            } else {
                i += n > 0 ? n : 1;
            }
        }
        mRunsValid = true;
    }

    // The xlinks' two-pass kernel (mss_xlinkkernel.hpp): pass 1 law by law, each law's
    // links in link order with consecutive share slots (mXPerm, mXLawStart, mXSlotStart),
    // then the links that broke queued in link order, then pass 2 on the xlinks' incidence,
    // after the NLlinks' (each mass's sum: links, NLlinks, then xlinks, each in link order).
    // The incidence is over arms, not links: a two-mass xlink is one arm (a, b); a hinge is
    // two, arm 1 (a, b) then arm 3 (c, b), in that order at the hinge's place among the
    // xlinks, so pass 2 adds a's share, then the middle mass's share of arm 1 before its
    // share of arm 3, then c's, where hingeForce adds them. Hinges exist only in 2D; if one
    // is found elsewhere (no command or model makes one), the scalar loop takes the xlinks.
    bool xKernelApplies() {
        if (!mXValid)
            rebuildXKernel();
        return Dim == 2 || mXHinges == 0;
    }

    // The arms the xlinks' incidence and shares have room for: in 2D every xlink may be a
    // hinge (two arms), elsewhere one arm each. Mass a's share of slot s is
    // mXScratch[k][s], the b end's mXScratch[k][xArmCap() + s].
    static int xArmCap(const Capacity& cap) { return Dim == 2 ? 2 * cap.xLinks : cap.xLinks; }
    int xArmCap() const { return xArmCap(mCap); }

    // The law lists, the share slots and the incidence of the xlinks, from nothing: after
    // any change of their set or their ends (addXLink, delLink, setEnd, delMass, reset),
    // O(masses + xlinks), as a delMass rebuilds the other tiers (bench/REPORT.md). Law k's
    // links take slots from mXSlotStart[k], one each; the hinges two: hinge j of the law's
    // list arm 1 at mXSlotStart[Hinge] + j, arm 3 at mXSlotStart[Hinge] + hinges + j.
    void rebuildXKernel() {
        constexpr int laws = int(LawKind::Count);
        constexpr int H = int(LawKind::Hinge);
        mXValid = true;
        mXHinges = 0;
        int fill[laws] = {}, slotFill[laws] = {};
        for (int i = 0; i < mNumX; ++i) {
            const int k = mXL[i].kind;
            mXHinges += k == H;
            ++fill[k];
            mXBroke[i] = 0;
        }
        if (Dim != 2 && mXHinges)
            return;
        mXLawStart[0] = mXSlotStart[0] = 0;
        for (int k = 0; k < laws; ++k) {
            mXLawStart[k + 1] = mXLawStart[k] + fill[k];
            mXSlotStart[k + 1] = mXSlotStart[k] + (k == H ? 2 : 1) * fill[k];
            fill[k] = mXLawStart[k];
            slotFill[k] = mXSlotStart[k];
        }
        const int hinges = mXHinges;
        int arms = 0;
        for (int i = 0; i < mNumX; ++i) {
            const XLinkType& l = mXL[i];
            const int k = l.kind;
            mXPerm[fill[k]++] = i;
            const int slot = slotFill[k]++;
            mXA[arms] = l.a;
            mXB[arms] = l.b;
            mXPos[arms++] = slot;
            if (k == H) { // arm 3: c's share, then the middle mass's
                mXA[arms] = l.c;
                mXB[arms] = l.b;
                mXPos[arms++] = slot + hinges;
            }
        }
        mXArms = arms;
        const int off = xArmCap();
        linkkernel::Incidence& t = mXInc;
        t.reset();
        for (int k = 0; k < Dim; ++k)
            mXScratch[k][2 * off] = -Real(0);
        t.merge(mNumMasses, arms, mXA, mXB, off, mIncTmp);
        // the lists hold arm ends (j: the A end's share, off + j: the B end's), in arm
        // order per mass: each becomes its share slot
        for (int j = 0; j < 2 * arms; ++j) {
            const int e = t.inc[j];
            t.inc[j] = e < off ? mXPos[e] : off + mXPos[e - off];
        }
    }

    // The links' and NLlinks' arrays (Network's layout: after the masses).
    template <typename A> void carveLinkTiers(A& arena, const Capacity& cap) {
        const std::size_t nm = static_cast<std::size_t>(cap.masses);
        const std::size_t nl = static_cast<std::size_t>(cap.links);
        mLA = arena.template take<std::int32_t>(nl);
        mLB = arena.template take<std::int32_t>(nl);
        mLK = arena.template take<float>(nl);
        mLD = arena.template take<float>(nl);
        mLL0 = arena.template take<float>(nl);
        mLPrev = arena.template take<Real>(nl);
        mRunStart = arena.template take<std::int32_t>(nl);
        mRunLen = arena.template take<std::int32_t>(nl);
        for (int a = 0; a < Dim; ++a)
            mScratch[a] = arena.template take<Real>(2 * nl + 1);
        mLInc.take(arena, nm, nl);
        mIncTmp = arena.template take<std::int32_t>(nm + 1);
        const std::size_t nn = static_cast<std::size_t>(cap.nlLinks);
        mNA = arena.template take<std::int32_t>(nn);
        mNB = arena.template take<std::int32_t>(nn);
        mNK = arena.template take<float>(nn);
        mND = arena.template take<float>(nn);
        mNPow = arena.template take<float>(nn);
        mNL0 = arena.template take<float>(nn);
        mNLMin = arena.template take<float>(nn);
        mNLMax = arena.template take<float>(nn);
        mNLStore = arena.template take<Real>(nn);
        for (int a = 0; a < Dim; ++a)
            mNScratch[a] = arena.template take<Real>(2 * nn + 1);
        mNInc.take(arena, nm, nn);
    }

    // The xlinks', tables' and interactors' arrays (Network's layout: after the bindings).
    template <typename A> void carveXLinks(A& arena, const Capacity& cap) {
        const std::size_t nm = static_cast<std::size_t>(cap.masses);
        mXL = arena.template take<XLinkType>(static_cast<std::size_t>(cap.xLinks));
        const std::size_t nx = static_cast<std::size_t>(cap.xLinks);
        const std::size_t ne = static_cast<std::size_t>(xArmCap(cap)); // arms (hinges: two)
        mXPerm = arena.template take<std::int32_t>(nx);
        mXPos = arena.template take<std::int32_t>(ne);
        mXA = arena.template take<std::int32_t>(ne);
        mXB = arena.template take<std::int32_t>(ne);
        mXBroke = arena.template take<std::int32_t>(nx);
        for (int a = 0; a < Dim; ++a)
            mXScratch[a] = arena.template take<Real>(2 * ne + 1);
        mXInc.take(arena, nm, ne);
        mTables = arena.template take<Table>(static_cast<std::size_t>(cap.tables));
        mInter = arena.template take<Interactor>(static_cast<std::size_t>(cap.interactors));
        mPool = arena.template take<std::int32_t>(static_cast<std::size_t>(cap.interMasses));
    }

    // pmpd's reset, for the link table: no link, table or interactor left.
    void clearLinkTable() {
        mNumLinks = mNumNL = 0;
        mNumX = mNumTables = mNumInter = mNumPool = 0;
        mRng = 0x1234567u;
        mNumBroken = mBrokenLost = 0;
        mNumRuns = 0;
        mChainLinks = 0;
        mRunsValid = true;
        mLInc.valid = false;
        mNInc.valid = false;
        mXValid = false;
    }

    int mNumLinks = 0, mNumNL = 0;
    std::int32_t* mLA = nullptr;
    std::int32_t* mLB = nullptr;
    float* mLK = nullptr;
    float* mLD = nullptr;
    float* mLL0 = nullptr;
    Real* mLPrev = nullptr;
    std::int32_t* mRunStart = nullptr; // chain runs: first link and length of each
    std::int32_t* mRunLen = nullptr;
    int mNumRuns = 0;
    int mChainLinks = 0; // links in chain runs
    bool mRunsValid = true;
    Real* mScratch[Dim] = {}; // per-link forces of a chain run, per axis; the two-pass kernel's shares (2 per link)
    linkkernel::Incidence mLInc; // the two-pass kernel's incidence lists and slices (buildIncidence)
    std::int32_t* mIncTmp = nullptr; // masses + 1: a merge's cursors

    std::int32_t* mNA = nullptr;
    std::int32_t* mNB = nullptr;
    float* mNK = nullptr;
    float* mND = nullptr;
    float* mNPow = nullptr;
    float* mNL0 = nullptr;
    float* mNLMin = nullptr;
    float* mNLMax = nullptr;
    Real* mNLStore = nullptr;
    Real* mNScratch[Dim] = {}; // the NLlinks' two-pass kernel: shares, incidence lists and slices
    linkkernel::Incidence mNInc;

    XLinkType* mXL = nullptr;
    int mNumX = 0;
    // the xlinks' two-pass kernel (rebuildXKernel): link indices by law (mXPerm, law k's
    // from mXLawStart[k]), each arm's share slot (mXPos) and ends (mXA, mXB; a hinge has
    // two arms), marks of the links that broke in this pass (by link), shares and incidence
    std::int32_t* mXPerm = nullptr;
    std::int32_t* mXPos = nullptr;
    std::int32_t* mXA = nullptr;
    std::int32_t* mXB = nullptr;
    std::int32_t* mXBroke = nullptr;
    Real* mXScratch[Dim] = {};
    linkkernel::Incidence mXInc;
    int mXLawStart[int(LawKind::Count) + 1] = {};
    int mXSlotStart[int(LawKind::Count) + 1] = {}; // law k's first share slot
    int mXArms = 0;                                // arms in the incidence (xlinks + hinges)
    int mXHinges = 0;
    bool mXValid = false;
    Table* mTables = nullptr;
    int mNumTables = 0;
    Interactor* mInter = nullptr;
    int mNumInter = 0;
    std::int32_t* mPool = nullptr; // the interactors' mass lists
    int mNumPool = 0;
    std::uint32_t mRng = 0x1234567u; // ambient noise (deterministic)
    static constexpr int kBrokenQueue = 64;
    int mBroken[kBrokenQueue] = {};
    int mNumBroken = 0, mBrokenLost = 0;
};

} // namespace mss
