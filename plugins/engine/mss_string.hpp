// MSS engine: the fast string (MSSString). N masses M = 1 in a line, moving in one
// direction, with the links and borders described in mss_regular.hpp, excited by forces
// or imposed positions at continuous positions, heard through interpolated pickups.
//
// Equivalent MSS1D model, bit-identical (tests/engine/test_string.cpp builds it as an
// mss::Network<1> and compares every sample): masses 0..N-1 mobile (M = 1, x = 0) and
// fixed masses L, R (one per fixed end) and G (ground), all at 0; links created in this
// order (pmpd~ accumulates forces in link creation order, so the order matters):
//   1. [fixed left: (L, 0)], (0, 1), (1, 2), ..., (N-2, N-1), [fixed right: (N-1, R)],
//      [looped: (N-1, 0)]                                                      K, D
//   2. if K2 != 0: [fixed left: (L, 0) with 2 K2 (the hinge), (L, 1)], (0, 2), ...,
//      (N-3, N-1), [fixed right: (N-2, R), (N-1, R) with 2 K2], [looped: (N-2, 0),
//      (N-1, 1)]                                                               K2, D 0
//   3. if Dg != 0: (i, G) for every mobile mass i                              K 0, Dg
// A force exciter is inForce on the two masses around its position with gains (1 - w)
// and w (times gate); exciters in order, each its first mass then its second. A position
// exciter at a mass (gate 1) is that mass fixed (M = 0) and driven by inPos. A pickup is
// outPos (outSpeed) of the two masses around its position with gains (1 - w), w. There
// are no position bounds (pmpd~'s +-1e6 never matter at audio levels).
#pragma once

#include "mss_stencil.hpp"

namespace mss {
namespace regular {

class StringModel;

namespace detail {
// One call of the string kernel: a block of samples (StringModel::process's arguments).
struct StringBlock {
    int nSamples, loops;
    CoeffSignal coeffs;
    const Exciter* ex;
    int numEx;
    const Pickup* pk;
    int numPk;
    double* squares; // null, or the sums of squared displacements (process)
};
using StringBlockFn = void (*)(StringModel&, const StringBlock&);
struct StringKernels {
    StringBlockFn block[kStringVariants]; // by variantIndex
    Isa isa;
};
inline StringKernels stringKernels(Isa isa);
} // namespace detail

class StringModel {
public:
    static std::size_t bytesNeeded(int n) {
        if (n < 2)
            return 0;
        StringModel probe;
        Arena counter;
        probe.carve(counter, n);
        return counter.used();
    }

    bool init(void* memory, std::size_t bytes, int n, Border lo, Border hi, Isa isa = bestIsa()) {
        Axis a;
        a.n = n;
        a.lo = lo;
        a.hi = hi;
        if (!a.valid())
            return false;
        Arena arena = alignedArena(memory, bytes);
        carve(arena, n);
        if (arena.overflowed())
            return false;
        mAxis = a;
        mKernels = detail::stringKernels(isa);
        clear();
        return true;
    }

    // Every mass at rest at 0.
    void clear() {
        const int total = mAxis.n + 2 * kGhost;
        for (int i = 0; i < total; ++i) {
            mXBuf[i] = 0.f;
            mVBuf[i] = 0.f;
        }
    }

    const Axis& axis() const { return mAxis; }
    int size() const { return mAxis.n; }
    Isa isa() const { return mKernels.isa; }
    const float* positions() const { return mX; }
    const float* velocities() const { return mV; }
    float position(int i) const { return mX[i]; }
    float velocity(int i) const { return mV[i]; }
    void setPosition(int i, float value) { mX[i] = value; }
    void setVelocity(int i, float value) { mV[i] = value; }

    // True if no position or velocity is NaN or infinite.
    bool isFinite() const {
        float sum = 0.f;
        for (int i = 0; i < mAxis.n; ++i)
            sum += (mX[i] - mX[i]) + (mV[i] - mV[i]);
        return sum == 0.f;
    }

    // One step with no excitation.
    void step(const StepCoeffs& c) {
        mKernels.block[detail::variantIndex(c)](*this, { 1, 1, { &c, 0 }, nullptr, 0, nullptr, 0, nullptr });
    }

    // nSamples samples of `loops` steps each. Exciters act in every step of a sample
    // (the same input sample, as pmpd~'s inlets); pickups are read after the last step
    // of each sample. Inputs are all read before a sample's outputs are written, so
    // pickup buffers may alias input buffers. The whole block runs in one call of the
    // kernel compiled for the instruction set (no per-sample dispatch); its variant
    // leaves out the terms whose coefficient is 0 in every sample of the block.
    // squares (null: none) observes the motion from inside that loop: after each sample,
    // every mass's squared displacement is added to squares[i], in double (the square of a
    // float beyond 1.8e19 overflows float).
    void process(int nSamples, int loops, CoeffSignal coeffs, const Exciter* ex, int numEx, const Pickup* pk,
                 int numPk, double* squares = nullptr) {
        if (nSamples <= 0)
            return;
        StepCoeffs any {};
        const int count = coeffs.stride == 0 ? 1 : nSamples;
        for (int s = 0; s < count; ++s) {
            const StepCoeffs& c = coeffs.data[std::ptrdiff_t(s) * coeffs.stride];
            any.d = c.d != 0.f ? 1.f : any.d;
            any.dg = c.dg != 0.f ? 1.f : any.dg;
            any.k2 = c.k2 != 0.f ? 1.f : any.k2;
        }
        detail::StringBlock b { nSamples, loops, coeffs, ex, numEx < kMaxExciters ? numEx : kMaxExciters, pk,
                                numPk < kMaxPickups ? numPk : kMaxPickups, squares };
        mKernels.block[detail::variantIndex(any)](*this, b);
    }

    // The interpolated position (or velocity) at p (0..1); fixed border masses read 0.
    float readAt(float p, bool velocity) const { return readPoint(mAxis.locate(p), velocity); }

    // The kernel (instantiated per instruction set by stringKernels): W float lanes,
    // the terms in use. Not for direct use.
    template <int W, bool HasD, bool HasDg, bool HasK2> MSS_ALWAYS_INLINE void run(const detail::StringBlock& b) {
        const int numEx = b.numEx, numPk = b.numPk;
        const Exciter* ex = b.ex;
        const Pickup* pk = b.pk;
        // per block: the points that do not move, and the weights of exciters whose
        // point and gate hold, so a sample only reads the exciters' signals
        ExciteNow now[kMaxExciters];
        bool steady[kMaxExciters];
        bool anyPosition = false;
        for (int e = 0; e < numEx; ++e) {
            steady[e] = ex[e].pos[0].stride == 0 && ex[e].gate.stride == 0;
            if (steady[e])
                now[e] = sample(ex[e], 0, mAxis.locate(ex[e].pos[0].data[0]));
            anyPosition = anyPosition || ex[e].position;
        }
        Point pkAt[kMaxPickups];
        for (int p = 0; p < numPk; ++p)
            if (pk[p].pos[0].stride == 0)
                pkAt[p] = mAxis.locate(pk[p].pos[0].data[0]);
        Injections inj;
        for (int s = 0; s < b.nSamples; ++s) {
            const StepCoeffs& c = b.coeffs.data[std::ptrdiff_t(s) * b.coeffs.stride];
            for (int e = 0; e < numEx; ++e) {
                const Exciter& x = ex[e];
                if (steady[e])
                    now[e].u = finiteOr(x.signal.data[std::ptrdiff_t(s) * x.signal.stride], 0.f);
                else
                    now[e] = sample(x, s, mAxis.locate(x.pos[0].data[std::ptrdiff_t(s) * x.pos[0].stride]));
            }
            gatherForces<HasK2>(now, numEx, inj);
            for (int l = 0; l < b.loops; ++l)
                stepOnce<W, HasD, HasDg, HasK2>(c, now, anyPosition ? numEx : 0, inj);
            for (int p = 0; p < numPk; ++p) {
                const Pickup& q = pk[p];
                const Signal& at = q.pos[0];
                q.out[s] = readPoint(at.stride == 0 ? pkAt[p] : mAxis.locate(at.data[std::ptrdiff_t(s) * at.stride]),
                                     q.velocity);
            }
            if (b.squares)
                for (int i = 0; i < mAxis.n; ++i)
                    b.squares[i] += double(mX[i]) * double(mX[i]);
        }
    }

private:
    float readPoint(const Point& pt, bool velocity) const {
        const float* q = velocity ? mV : mX;
        float a = inside(pt.i0) ? q[pt.i0] : 0.f;
        float b = inside(pt.i1) ? q[pt.i1] : 0.f;
        return a * (1.f - pt.w) + b * pt.w;
    }

    struct ExciteNow {
        bool position;
        float u;
        int i[2];
        float w[2]; // 0 for a fixed border mass
    };

    bool inside(int i) const { return i >= 0 && i < mAxis.n; }

    ExciteNow sample(const Exciter& e, int s, const Point& pt) const {
        ExciteNow now;
        const float g = exciterGate(e, s, now);
        now.i[0] = inside(pt.i0) ? pt.i0 : 0;
        now.i[1] = inside(pt.i1) ? pt.i1 : 0;
        now.w[0] = inside(pt.i0) ? (1.f - pt.w) * g : 0.f;
        now.w[1] = inside(pt.i1) ? pt.w * g : 0.f;
        return now;
    }

    // Imposed positions (a position exciter holds its masses with weight w).
    void hold(const ExciteNow* now, int numEx) {
        holdPositions<2>(now, numEx, mX, mV, [](const ExciteNow& n, int k) { return std::ptrdiff_t(n.i[k]); });
    }

    struct Special {
        int i;
        float e, x, v;
    };

    // This sample's exciter forces per mass (summed in exciter order, as the model's
    // inlets): for the kernel, in ascending mass order; a mass on a loop's seam, whose
    // links the model adds in another order, is computed apart (special).
    struct Injections {
        int idx[2 * kMaxExciters];
        float val[2 * kMaxExciters];
        int count;
        Special sp[2 * kMaxExciters];
        int numSp;
    };

    template <bool HasK2> void gatherForces(const ExciteNow* now, int numEx, Injections& inj) const {
        int count = 0;
        for (int e = 0; e < numEx; ++e) {
            if (now[e].position || now[e].u == 0.f) // a zero force changes nothing
                continue;
            for (int j = 0; j < 2; ++j) {
                if (now[e].w[j] == 0.f)
                    continue;
                const int i = now[e].i[j];
                int k = 0;
                while (k < count && inj.idx[k] != i)
                    ++k;
                if (k == count) {
                    inj.idx[count] = i;
                    inj.val[count++] = 0.f;
                }
                inj.val[k] += now[e].u * now[e].w[j];
            }
        }
        inj.numSp = 0;
        const bool looped = mAxis.looped();
        int kept = 0;
        for (int k = 0; k < count; ++k) {
            const int i = inj.idx[k];
            const float val = inj.val[k];
            if (looped && (i == 0 || (HasK2 && i == 1))) {
                inj.sp[inj.numSp++] = { i, val, 0.f, 0.f };
                continue;
            }
            int at = kept++; // insertion sort: a few entries
            while (at > 0 && inj.idx[at - 1] > i) {
                inj.idx[at] = inj.idx[at - 1];
                inj.val[at] = inj.val[at - 1];
                --at;
            }
            inj.idx[at] = i;
            inj.val[at] = val;
        }
        inj.count = kept;
    }

    // The force on mass i in the model's order of accumulation, from the old state.
    float referenceForce(int i, float e, const StepCoeffs& c) const {
        auto X = [px = mX](int j) { return px[j]; };
        auto Vv = [pv = mV](int j) { return pv[j]; };
        const bool loop = mAxis.looped();
        float f = e;
        float fl = detail::chainLink(mAxis, i - 1, X, Vv, c.k, c.d);
        float fr = detail::chainLink(mAxis, i, X, Vv, c.k, c.d);
        f = (loop && i == 0) ? (f - fr) + fl : (f + fl) - fr;
        if (c.k2 != 0.f) {
            float gl = detail::secondLink(mAxis, i - 2, X, c.k2);
            float gr = detail::secondLink(mAxis, i, X, c.k2);
            f = (loop && i <= 1) ? (f - gr) + gl : (f + gl) - gr;
        }
        if (c.dg != 0.f)
            f = f - c.dg * mV[i];
        return f;
    }

    template <int W, bool HasD, bool HasDg, bool HasK2>
    MSS_ALWAYS_INLINE void stepOnce(const StepCoeffs& c, const ExciteNow* now, int numHeld, Injections& inj) {
        const int n = mAxis.n;
        float* x = mX;
        float* v = mV;
        hold(now, numHeld);
        for (int s = 0; s < inj.numSp; ++s) {
            Special& q = inj.sp[s];
            float vv = v[q.i] + referenceForce(q.i, q.e, c);
            q.v = vv;
            q.x = x[q.i] + vv;
        }
        // border forces and ghost cells from the old state
        auto X = [x](int j) { return x[j]; };
        auto Vv = [v](int j) { return v[j]; };
        detail::RowArgs a;
        a.w = n;
        a.x = x;
        a.v = v;
        a.k = c.k;
        a.d = c.d;
        a.k2 = c.k2;
        a.dg = c.dg;
        a.fl = detail::chainLink(mAxis, -1, X, Vv, c.k, c.d);
        a.fr = detail::chainLink(mAxis, n - 1, X, Vv, c.k, c.d);
        if (HasK2) {
            a.gl2 = detail::secondLink(mAxis, -2, X, c.k2);
            a.gl1 = detail::secondLink(mAxis, -1, X, c.k2);
            a.gr2 = detail::secondLink(mAxis, n - 2, X, c.k2);
            a.gr1 = detail::secondLink(mAxis, n - 1, X, c.k2);
        }
        // the ghost cells right of the string stay 0: the kernel takes the carries there
        a.prologue = mAxis.looped() && HasK2 ? 2 : 0;
        a.vecEnd = n;
        a.injIdx = inj.idx;
        a.injVal = inj.val;
        a.numInj = inj.count;
        detail::rowStep<W, false, HasD, HasDg, HasK2, 0>(a);
        for (int s = 0; s < inj.numSp; ++s) {
            x[inj.sp[s].i] = inj.sp[s].x;
            v[inj.sp[s].i] = inj.sp[s].v;
        }
        hold(now, numHeld);
    }

    template <typename A> void carve(A& arena, int n) {
        const std::size_t total = std::size_t(n) + 2 * kGhost;
        mXBuf = arena.template take<float>(total);
        // an odd offset between the arrays avoids 4 KB aliasing of loads and stores
        float* vb = arena.template take<float>(total + 16);
        mVBuf = vb ? vb + 16 : nullptr;
        mX = mXBuf ? mXBuf + kGhost : nullptr;
        mV = mVBuf ? mVBuf + kGhost : nullptr;
    }

    Axis mAxis;
    detail::StringKernels mKernels;
    float* mXBuf = nullptr;
    float* mVBuf = nullptr;
    float* mX = nullptr;
    float* mV = nullptr;
};

namespace detail {

#define MSS_STRING_ISA(SUFFIX, ATTR, WIDTH)                                                                          \
    template <bool HasD, bool HasDg, bool HasK2> ATTR void stringBlock_##SUFFIX(StringModel& m, const StringBlock& b) { \
        m.run<WIDTH, HasD, HasDg, HasK2>(b);                                                                         \
    }                                                                                                                \
    template <std::size_t... I> inline void stringTable_##SUFFIX(StringBlockFn* t, std::index_sequence<I...>) {      \
        ((t[I] = &stringBlock_##SUFFIX<bool(I & 1), bool(I & 2), bool(I & 4)>), ...);                              \
    }
MSS_FOR_EACH_ISA(MSS_STRING_ISA)
#undef MSS_STRING_ISA

inline StringKernels stringKernels(Isa isa) {
    StringKernels t;
    t.isa = isa = usableIsa(isa);
    auto seq = std::make_index_sequence<kStringVariants> {};
#if MSS_X86_DISPATCH
    if (isa == Isa::Avx512)
        return stringTable_avx512(t.block, seq), t;
    if (isa == Isa::Avx2)
        return stringTable_avx2(t.block, seq), t;
#endif
    stringTable_sse2(t.block, seq);
    return t;
}

} // namespace detail

} // namespace regular
} // namespace mss
