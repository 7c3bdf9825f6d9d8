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
        mKernels = rowKernels(isa);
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
    void step(const StepCoeffs& c) { subStep(c, nullptr, 0); }

    // nSamples samples of `loops` steps each. Exciters act in every step of a sample
    // (the same input sample, as pmpd~'s inlets); pickups are read after the last step
    // of each sample. Inputs are all read before a sample's outputs are written, so
    // pickup buffers may alias input buffers.
    void process(int nSamples, int loops, CoeffSignal coeffs, const Exciter* ex, int numEx, const Pickup* pk,
                 int numPk) {
        if (numEx > kMaxExciters)
            numEx = kMaxExciters;
        if (numPk > kMaxPickups)
            numPk = kMaxPickups;
        ExciteNow now[kMaxExciters];
        // points that do not move in this block are located once
        Point exAt[kMaxExciters], pkAt[kMaxPickups];
        for (int e = 0; e < numEx; ++e)
            exAt[e] = ex[e].pos[0].stride == 0 ? mAxis.locate(ex[e].pos[0].data[0]) : Point { 0, 0, 0.f };
        for (int p = 0; p < numPk; ++p)
            pkAt[p] = pk[p].pos[0].stride == 0 ? mAxis.locate(pk[p].pos[0].data[0]) : Point { 0, 0, 0.f };
        for (int s = 0; s < nSamples; ++s) {
            const StepCoeffs& c = coeffs.data[std::ptrdiff_t(s) * coeffs.stride];
            for (int e = 0; e < numEx; ++e)
                now[e] = sample(ex[e], s, ex[e].pos[0].stride == 0 ? exAt[e] : mAxis.locate(ex[e].pos[0].data[std::ptrdiff_t(s) * ex[e].pos[0].stride]));
            for (int l = 0; l < loops; ++l)
                subStep(c, now, numEx);
            for (int p = 0; p < numPk; ++p) {
                const Pickup& q = pk[p];
                q.out[s] = readPoint(q.pos[0].stride == 0 ? pkAt[p] : mAxis.locate(q.pos[0].data[std::ptrdiff_t(s) * q.pos[0].stride]), q.velocity);
            }
        }
    }

    // The interpolated position (or velocity) at p (0..1); fixed border masses read 0.
    float readAt(float p, bool velocity) const { return readPoint(mAxis.locate(p), velocity); }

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
        now.position = e.position;
        now.u = finiteOr(e.signal.data[std::ptrdiff_t(s) * e.signal.stride], 0.f);
        float g = finiteOr(e.gate.data[std::ptrdiff_t(s) * e.gate.stride], 0.f);
        if (e.position)
            g = g < 0.f ? 0.f : (g > 1.f ? 1.f : g);
        now.i[0] = inside(pt.i0) ? pt.i0 : 0;
        now.i[1] = inside(pt.i1) ? pt.i1 : 0;
        now.w[0] = inside(pt.i0) ? (1.f - pt.w) * g : 0.f;
        now.w[1] = inside(pt.i1) ? pt.w * g : 0.f;
        return now;
    }

    // Imposed positions (a position exciter holds its masses with weight w).
    void hold(const ExciteNow* now, int numEx) {
        for (int e = 0; e < numEx; ++e) {
            if (!now[e].position)
                continue;
            for (int j = 0; j < 2; ++j) {
                float w = now[e].w[j];
                if (w == 0.f)
                    continue;
                int i = now[e].i[j];
                mX[i] = mX[i] * (1.f - w) + now[e].u * w;
                mV[i] = mV[i] * (1.f - w);
            }
        }
    }

    struct Special {
        int i;
        float e, x, v;
    };

    // The force on mass i in the model's order of accumulation, from the old state.
    float referenceForce(int i, float e, const StepCoeffs& c) const {
        const float* px = mX;
        const float* pv = mV;
        const int n = mAxis.n;
        if (i >= 2 && i + 2 < n) { // away from the borders and the loop's seam: the neighbours themselves
            float f = (e + detail::linkForce(c.k, c.d, px[i - 1], px[i], pv[i - 1], pv[i]))
                - detail::linkForce(c.k, c.d, px[i], px[i + 1], pv[i], pv[i + 1]);
            if (c.k2 != 0.f)
                f = (f + c.k2 * (px[i - 2] - px[i])) - c.k2 * (px[i] - px[i + 2]);
            if (c.dg != 0.f)
                f = f - c.dg * pv[i];
            return f;
        }
        auto X = [px](int j) { return px[j]; };
        auto Vv = [pv](int j) { return pv[j]; };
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
            f = f - c.dg * pv[i];
        return f;
    }

    void subStep(const StepCoeffs& c, const ExciteNow* now, int numEx) {
        const int n = mAxis.n;
        float* x = mX;
        float* v = mV;
        hold(now, numEx);
        const bool k2 = c.k2 != 0.f;
        // masses pushed by a force exciter: computed apart, in the model's order
        Special sp[2 * kMaxExciters];
        int numSp = 0;
        for (int e = 0; e < numEx; ++e) {
            if (now[e].position)
                continue;
            for (int j = 0; j < 2; ++j) {
                // a zero force changes nothing: the kernel's order is then the model's
                if (now[e].w[j] == 0.f || now[e].u == 0.f)
                    continue;
                int i = now[e].i[j];
                int s = 0;
                while (s < numSp && sp[s].i != i)
                    ++s;
                if (s == numSp)
                    sp[numSp++] = { i, 0.f, 0.f, 0.f };
                sp[s].e += now[e].u * now[e].w[j];
            }
        }
        for (int s = 0; s < numSp; ++s) {
            int i = sp[s].i;
            float vv = v[i] + referenceForce(i, sp[s].e, c);
            sp[s].v = vv;
            sp[s].x = x[i] + vv;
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
        if (k2) {
            a.gl2 = detail::secondLink(mAxis, -2, X, c.k2);
            a.gl1 = detail::secondLink(mAxis, -1, X, c.k2);
            a.gr2 = detail::secondLink(mAxis, n - 2, X, c.k2);
            a.gr1 = detail::secondLink(mAxis, n - 1, X, c.k2);
        }
        switch (mAxis.hi) {
        case Border::Fixed:
            x[n] = 0.f;
            v[n] = 0.f;
            x[n + 1] = -x[n - 1]; // the hinge's mirror image
            break;
        case Border::Open:
            x[n] = x[n - 1];
            v[n] = v[n - 1];
            x[n + 1] = x[n - 1];
            break;
        case Border::Looped:
            x[n] = x[0];
            v[n] = v[0];
            x[n + 1] = x[1];
            break;
        }
        a.prologue = mAxis.looped() && k2 ? 2 : 0;
        a.vecEnd = mAxis.hi == Border::Open && k2 ? n - 2 : n;
        mKernels.string[detail::variantIndex(c)](a);
        for (int s = 0; s < numSp; ++s) {
            x[sp[s].i] = sp[s].x;
            v[sp[s].i] = sp[s].v;
        }
        hold(now, numEx);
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
    RowKernels mKernels;
    float* mXBuf = nullptr;
    float* mVBuf = nullptr;
    float* mX = nullptr;
    float* mV = nullptr;
};

} // namespace regular
} // namespace mss
