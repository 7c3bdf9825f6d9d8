// MSS engine: the fast membrane (MSSMembrane). A grid of W x H masses M = 1 moving in
// one direction (transverse, as a pmpd~ 1D membrane), each linked to its four
// neighbours (K, D), optionally to its second neighbours along rows and columns (K2)
// and to the ground (Dg), with a border per edge (mss_regular.hpp): x runs along a row
// (left edge x = 0, right edge x = 1), y across rows (first row y = 0, last row y = 1).
//
// Equivalent MSS1D model, bit-identical (tests/engine/test_membrane.cpp): mass (i, j) =
// index j*W + i, M = 1, fixed masses at 0 beyond fixed edges; links created in this order:
//   1. every row j = 0..H-1: its chain links, as MSSString's (mss_string.hpp, group 1)
//   2. every column i = 0..W-1: its chain links, likewise
//   3. if K2 != 0: every row's second-neighbour links (MSSString's group 2), then
//   4. every column's
//   5. if Dg != 0: every mass to a fixed mass (K 0, D Dg)
// Exciters and pickups are bilinear over the four masses around (x, y), in the order
// (i0, j0), (i1, j0), (i0, j1), (i1, j1).
#pragma once

#include "mss_stencil.hpp"

namespace mss {
namespace regular {

class MembraneModel {
public:
    static std::size_t bytesNeeded(int w, int h) {
        if (w < 2 || h < 2 || w > (1 << 16) || h > (1 << 16))
            return 0;
        MembraneModel probe;
        Arena counter;
        probe.carve(counter, w, h);
        return counter.used();
    }

    // borders: left (x = 0), right (x = 1), first row (y = 0), last row (y = 1).
    bool init(void* memory, std::size_t bytes, int w, int h, const Border* borders, Isa isa = bestIsa()) {
        Axis ax, ay;
        ax.n = w;
        ax.lo = borders[0];
        ax.hi = borders[1];
        ay.n = h;
        ay.lo = borders[2];
        ay.hi = borders[3];
        if (!ax.valid() || !ay.valid() || bytesNeeded(w, h) == 0)
            return false;
        Arena arena = alignedArena(memory, bytes);
        carve(arena, w, h);
        if (arena.overflowed())
            return false;
        mAx = ax;
        mAy = ay;
        mKernels = rowKernels(isa);
        clear();
        return true;
    }

    void clear() {
        const std::size_t total = gridFloats(mAx.n, mAy.n);
        for (std::size_t i = 0; i < total; ++i) {
            mXBuf[i] = 0.f;
            mVBuf[i] = 0.f;
        }
        for (std::size_t i = 0; i < std::size_t(kRowBuffers) * std::size_t(mAx.n); ++i)
            mRows[i] = 0.f;
    }

    const Axis& axisX() const { return mAx; }
    const Axis& axisY() const { return mAy; }
    int width() const { return mAx.n; }
    int height() const { return mAy.n; }
    int size() const { return mAx.n * mAy.n; }
    Isa isa() const { return mKernels.isa; }

    float position(int i, int j) const { return mX[at(i, j)]; }
    float velocity(int i, int j) const { return mV[at(i, j)]; }
    void setPosition(int i, int j, float value) { mX[at(i, j)] = value; }
    void setVelocity(int i, int j, float value) { mV[at(i, j)] = value; }

    // Positions row by row (W * H values) into dst.
    void copyPositions(float* dst) const {
        for (int j = 0; j < mAy.n; ++j)
            for (int i = 0; i < mAx.n; ++i)
                dst[j * mAx.n + i] = mX[at(i, j)];
    }

    bool isFinite() const {
        float sum = 0.f;
        for (int j = 0; j < mAy.n; ++j) {
            const float* rx = mX + at(0, j);
            const float* rv = mV + at(0, j);
            for (int i = 0; i < mAx.n; ++i)
                sum += (rx[i] - rx[i]) + (rv[i] - rv[i]);
        }
        return sum == 0.f;
    }

    void step(const StepCoeffs& c) { subStep(c, nullptr, 0); }

    // As StringModel::process; exciters and pickups take x (pos[0]) and y (pos[1]);
    // squares row by row (mass (i, j) at j * width() + i).
    void process(int nSamples, int loops, CoeffSignal coeffs, const Exciter* ex, int numEx, const Pickup* pk,
                 int numPk, double* squares = nullptr) {
        if (numEx > kMaxExciters)
            numEx = kMaxExciters;
        if (numPk > kMaxPickups)
            numPk = kMaxPickups;
        ExciteNow now[kMaxExciters];
        // points that do not move in this block are located once
        PointXY exAt[kMaxExciters], pkAt[kMaxPickups];
        for (int e = 0; e < numEx; ++e)
            exAt[e] = locate(ex[e].pos, 0);
        for (int p = 0; p < numPk; ++p)
            pkAt[p] = locate(pk[p].pos, 0);
        for (int s = 0; s < nSamples; ++s) {
            const StepCoeffs& c = coeffs.data[std::ptrdiff_t(s) * coeffs.stride];
            for (int e = 0; e < numEx; ++e)
                now[e] = sample(ex[e], s, steady(ex[e].pos) ? exAt[e] : locate(ex[e].pos, s));
            for (int l = 0; l < loops; ++l)
                subStep(c, now, numEx);
            for (int p = 0; p < numPk; ++p) {
                const Pickup& q = pk[p];
                q.out[s] = readPoint(steady(q.pos) ? pkAt[p] : locate(q.pos, s), q.velocity);
            }
            if (squares)
                for (int j = 0; j < mAy.n; ++j) {
                    const float* x = mX + at(0, j);
                    double* sq = squares + std::ptrdiff_t(j) * mAx.n;
                    for (int i = 0; i < mAx.n; ++i)
                        sq[i] += double(x[i]) * double(x[i]);
                }
        }
    }

    float readAt(float px, float py, bool velocity) const { return readPoint({ mAx.locate(px), mAy.locate(py) }, velocity); }

private:
    struct PointXY {
        Point a, b;
    };
    static bool steady(const Signal* pos) { return pos[0].stride == 0 && pos[1].stride == 0; }
    PointXY locate(const Signal* pos, int s) const {
        return { mAx.locate(pos[0].data[std::ptrdiff_t(s) * pos[0].stride]),
                 mAy.locate(pos[1].data[std::ptrdiff_t(s) * pos[1].stride]) };
    }

    float readPoint(const PointXY& pt, bool velocity) const {
        const Point& a = pt.a;
        const Point& b = pt.b;
        const float* q = velocity ? mV : mX;
        auto val = [&](int i, int j) { return inside(i, j) ? q[at(i, j)] : 0.f; };
        // summed as MSS1D sums four outPos bindings with these gains
        float acc = val(a.i0, b.i0) * ((1.f - a.w) * (1.f - b.w));
        acc += val(a.i1, b.i0) * (a.w * (1.f - b.w));
        acc += val(a.i0, b.i1) * ((1.f - a.w) * b.w);
        acc += val(a.i1, b.i1) * (a.w * b.w);
        return acc;
    }

    // fy, gy (2 rows), the substitute rows below the last rows (x, v of the first; x of
    // two more), a row of zeros
    static constexpr int kRowBuffers = 9;

    struct ExciteNow {
        bool position;
        float u;
        int i[4], j[4];
        float w[4];
    };

    static int strideFor(int w) { return w + 2; } // two ghost cells per row
    static std::size_t gridFloats(int w, int h) { return std::size_t(strideFor(w)) * std::size_t(h) + 16; }
    std::ptrdiff_t at(int i, int j) const { return std::ptrdiff_t(j) * mStride + i; }
    bool inside(int i, int j) const { return i >= 0 && i < mAx.n && j >= 0 && j < mAy.n; }
    float* row(int k) { return mRows + std::ptrdiff_t(k) * mAx.n; }

    ExciteNow sample(const Exciter& e, int s, const PointXY& pt) const {
        ExciteNow now;
        const float g = exciterGate(e, s, now);
        const Point& a = pt.a;
        const Point& b = pt.b;
        const int is[4] = { a.i0, a.i1, a.i0, a.i1 };
        const int js[4] = { b.i0, b.i0, b.i1, b.i1 };
        const float ws[4] = { (1.f - a.w) * (1.f - b.w), a.w * (1.f - b.w), (1.f - a.w) * b.w, a.w * b.w };
        for (int k = 0; k < 4; ++k) {
            bool in = inside(is[k], js[k]);
            now.i[k] = in ? is[k] : 0;
            now.j[k] = in ? js[k] : 0;
            now.w[k] = in ? ws[k] * g : 0.f;
        }
        return now;
    }

    void hold(const ExciteNow* now, int numEx) {
        holdPositions<4>(now, numEx, mX, mV, [this](const ExciteNow& n, int k) { return at(n.i[k], n.j[k]); });
    }

    // The force on mass (i, j) in the model's order of accumulation, from the old state.
    float referenceForce(int i, int j, float e, const StepCoeffs& c) const {
        const float* x = mX;
        const float* v = mV;
        const std::ptrdiff_t r = at(0, j), st = mStride;
        auto RX = [x, r](int q) { return x[r + q]; };
        auto RV = [v, r](int q) { return v[r + q]; };
        auto CX = [x, i, st](int q) { return x[std::ptrdiff_t(q) * st + i]; };
        auto CV = [v, i, st](int q) { return v[std::ptrdiff_t(q) * st + i]; };
        const bool lx = mAx.looped(), ly = mAy.looped();
        float f = e;
        float a = detail::chainLink(mAx, i - 1, RX, RV, c.k, c.d), b = detail::chainLink(mAx, i, RX, RV, c.k, c.d);
        f = (lx && i == 0) ? (f - b) + a : (f + a) - b;
        a = detail::chainLink(mAy, j - 1, CX, CV, c.k, c.d);
        b = detail::chainLink(mAy, j, CX, CV, c.k, c.d);
        f = (ly && j == 0) ? (f - b) + a : (f + a) - b;
        if (c.k2 != 0.f) {
            a = detail::secondLink(mAx, i - 2, RX, c.k2);
            b = detail::secondLink(mAx, i, RX, c.k2);
            f = (lx && i <= 1) ? (f - b) + a : (f + a) - b;
            a = detail::secondLink(mAy, j - 2, CX, c.k2);
            b = detail::secondLink(mAy, j, CX, c.k2);
            f = (ly && j <= 1) ? (f - b) + a : (f + a) - b;
        }
        if (c.dg != 0.f)
            f = f - c.dg * v[at(i, j)];
        return f;
    }

    struct Special {
        int i, j;
        float e, x, v;
    };

    void subStep(const StepCoeffs& c, const ExciteNow* now, int numEx) {
        const int w = mAx.n, h = mAy.n;
        float* x = mX;
        float* v = mV;
        hold(now, numEx);
        const bool k2 = c.k2 != 0.f;
        // masses pushed by a force exciter: computed apart, in the model's order
        Special sp[4 * kMaxExciters];
        int numSp = 0;
        for (int e = 0; e < numEx; ++e) {
            if (now[e].position)
                continue;
            for (int q = 0; q < 4; ++q) {
                if (now[e].w[q] == 0.f)
                    continue;
                int s = 0;
                while (s < numSp && (sp[s].i != now[e].i[q] || sp[s].j != now[e].j[q]))
                    ++s;
                if (s == numSp)
                    sp[numSp++] = { now[e].i[q], now[e].j[q], 0.f, 0.f, 0.f };
                sp[s].e += now[e].u * now[e].w[q];
            }
        }
        for (int s = 0; s < numSp; ++s) {
            std::ptrdiff_t p = at(sp[s].i, sp[s].j);
            float vv = v[p] + referenceForce(sp[s].i, sp[s].j, sp[s].e, c);
            sp[s].v = vv;
            sp[s].x = x[p] + vv;
        }

        // the border from the old state: ghost cells right of each row, the links above
        // the first row, the rows standing in below the last rows
        for (int j = 0; j < h; ++j) {
            float* rx = x + at(0, j);
            float* rv = v + at(0, j);
            switch (mAx.hi) {
            case Border::Fixed:
                rx[w] = 0.f;
                rv[w] = 0.f;
                rx[w + 1] = -rx[w - 1];
                break;
            case Border::Open:
                rx[w] = rx[w - 1];
                rv[w] = rv[w - 1];
                rx[w + 1] = rx[w - 1];
                break;
            case Border::Looped:
                rx[w] = rx[0];
                rv[w] = rv[0];
                rx[w + 1] = rx[1];
                break;
            }
        }
        float* fy = row(0);
        float* gy[2] = { row(1), row(2) };
        float* s1x = row(3);
        float* s1v = row(4);
        float* s2x = row(5);
        float* s3x = row(6);
        const float* zero = row(7); // never written
        for (int i = 0; i < w; ++i) {
            const std::ptrdiff_t st = mStride;
            auto CX = [x, i, st](int q) { return x[std::ptrdiff_t(q) * st + i]; };
            auto CV = [v, i, st](int q) { return v[std::ptrdiff_t(q) * st + i]; };
            fy[i] = detail::chainLink(mAy, -1, CX, CV, c.k, c.d);
            if (k2) {
                gy[0][i] = detail::secondLink(mAy, -2, CX, c.k2);
                gy[1][i] = detail::secondLink(mAy, -1, CX, c.k2);
            }
        }
        const float* b1x = zero;
        const float* b1v = zero;
        const float* b2x = zero;
        const float* b3x = s3x;
        const float* last = x + at(0, h - 1);
        switch (mAy.hi) {
        case Border::Fixed:
            if (k2)
                for (int i = 0; i < w; ++i)
                    s3x[i] = -last[i];
            break;
        case Border::Open:
            std::memcpy(s1x, last, sizeof(float) * std::size_t(w));
            std::memcpy(s1v, v + at(0, h - 1), sizeof(float) * std::size_t(w));
            std::memcpy(s2x, x + at(0, h - 2), sizeof(float) * std::size_t(w));
            b1x = s1x;
            b1v = s1v;
            b2x = s2x;
            b3x = s1x;
            break;
        case Border::Looped:
            std::memcpy(s1x, x + at(0, 0), sizeof(float) * std::size_t(w));
            std::memcpy(s1v, v + at(0, 0), sizeof(float) * std::size_t(w));
            std::memcpy(s3x, x + at(0, 1), sizeof(float) * std::size_t(w));
            b1x = s1x;
            b1v = s1v;
            b2x = s1x;
            b3x = s3x;
            break;
        }

        detail::RowArgs a;
        a.w = w;
        a.k = c.k;
        a.d = c.d;
        a.k2 = c.k2;
        a.dg = c.dg;
        a.fy = fy;
        a.prologue = mAx.looped() && k2 ? 2 : 0;
        a.vecEnd = mAx.hi == Border::Open && k2 ? w - 2 : w;
        const int base = detail::variantIndex(c);
        for (int j = 0; j < h; ++j) {
            float* rx = x + at(0, j);
            float* rv = v + at(0, j);
            auto RX = [rx](int q) { return rx[q]; };
            auto RV = [rv](int q) { return rv[q]; };
            a.x = rx;
            a.v = rv;
            a.xb1 = j + 1 < h ? x + at(0, j + 1) : b1x;
            a.vb1 = j + 1 < h ? v + at(0, j + 1) : b1v;
            a.xb2 = j + 2 < h ? x + at(0, j + 2) : (j + 2 == h ? b2x : b3x);
            a.gy = gy[j & 1];
            a.fl = detail::chainLink(mAx, -1, RX, RV, c.k, c.d);
            a.fr = detail::chainLink(mAx, w - 1, RX, RV, c.k, c.d);
            if (k2) {
                a.gl2 = detail::secondLink(mAx, -2, RX, c.k2);
                a.gl1 = detail::secondLink(mAx, -1, RX, c.k2);
                a.gr2 = detail::secondLink(mAx, w - 2, RX, c.k2);
                a.gr1 = detail::secondLink(mAx, w - 1, RX, c.k2);
            }
            int rev = 0;
            if (mAy.looped()) {
                if (j == 0)
                    rev |= 1;
                if (k2 && j <= 1)
                    rev |= 2;
            }
            mKernels.membrane[base + 8 * rev](a);
        }
        for (int s = 0; s < numSp; ++s) {
            std::ptrdiff_t p = at(sp[s].i, sp[s].j);
            x[p] = sp[s].x;
            v[p] = sp[s].v;
        }
        hold(now, numEx);
    }

    template <typename A> void carve(A& arena, int w, int h) {
        const std::size_t total = gridFloats(w, h);
        mStride = strideFor(w);
        mXBuf = arena.template take<float>(total);
        float* vb = arena.template take<float>(total + 16); // offset: no 4 KB aliasing
        mVBuf = vb ? vb + 16 : nullptr;
        float* rb = arena.template take<float>(std::size_t(kRowBuffers) * std::size_t(w) + 32);
        mRows = rb ? rb + 32 : nullptr;
        mX = mXBuf;
        mV = mVBuf;
    }

    Axis mAx, mAy;
    int mStride = 0;
    RowKernels mKernels;
    float* mXBuf = nullptr;
    float* mVBuf = nullptr;
    float* mRows = nullptr;
    float* mX = nullptr;
    float* mV = nullptr;
};

} // namespace regular
} // namespace mss
