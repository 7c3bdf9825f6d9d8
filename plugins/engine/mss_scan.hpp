// MSS engine: scanned synthesis (Verplank, Mathews, Shaw 2000; the pmpd paper's
// "Scanned synthesis"). A 1D model (any Network<1>: string, ring, membrane, random
// network) runs at an update rate in Hz of its own; after every update its shape (mass
// positions, velocities, accelerations or link lengths along a trajectory) is taken as
// a table, which scanners read at audio rate. Reading interpolates along the table
// (linear or cubic) and, between the last two model states, in time, so updates make
// neither clicks nor zipper noise: the table a scanner reads moves continuously.
//
// Tables: the shape itself; the ordered shape (sorted, the masses' global activity);
// the spectrum (the shape's values as the magnitudes of harmonics 1..P of the scan
// frequency, turned into one period of a waveform by an inverse FFT).
// Scanners read forward (a closed loop: the last point joins the first), back and
// forth (an open path, first to last and back in one period), or at a phase given by
// a signal in [-1, 1] (waveshaper: -1 the first point, 1 the last).
//
// Interaction happens at updates: a trigger applies a hammer (a velocity bump) or a
// pluck (a position shape) built in or read from a Buffer; a force signal acts over a
// region; every mobile mass has a centring spring to its rest position (where the
// model placed it) and a damper to the ground; stiffness and mass scale the model's own.
//
// Plain C++17, no SuperCollider include, memory handed in (mss_arena.hpp).
#pragma once

#include "mss_counters.hpp"
#include "mss_model_format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace mss {
namespace scan {

enum class Quantity : int { Pos = 0, Vel, Acc, Length, Count };
enum class Table : int { Shape = 0, Ordered, Spectrum, Count };
enum class Read : int { Forward = 0, BackForth, Phase, Count };
enum class Interp : int { Linear = 0, Cubic, Count };
enum class Format : int { Plain = 0, Wavetable, Shaper, Count };
enum class Excite : int { Hammer = 0, Pluck, Count };

constexpr int kNumTableKinds = int(Quantity::Count) * int(Table::Count);
inline int tableKind(Quantity q, Table t) { return int(q) * int(Table::Count) + int(t); }

inline int nextPow2(int n) {
    int p = 1;
    while (p < n)
        p <<= 1;
    return p;
}

// Size of a spectrum table for P harmonics: a power of two with at least 4 samples per
// period of the highest harmonic, so interpolated reading stays clean.
inline int spectrumSize(int points) { return std::max(16, nextPow2(4 * (points + 1))); }

// An in-place radix-2 complex FFT on memory handed in (twiddles precomputed at init).
class Fft {
public:
    template <typename A> void carve(A& arena, int n) {
        mN = n;
        mCos = arena.template take<float>(std::size_t(n / 2));
        mSin = arena.template take<float>(std::size_t(n / 2));
    }
    void init() {
        for (int k = 0; k < mN / 2; ++k) {
            double w = 2.0 * kPi * k / mN;
            mCos[k] = float(std::cos(w));
            mSin[k] = float(std::sin(w));
        }
    }
    int size() const { return mN; }

    // x[n] = sum_k X[k] e^{+2 pi i k n / N} (unnormalised inverse transform).
    void inverse(float* re, float* im) const {
        const int n = mN;
        for (int i = 1, j = 0; i < n; ++i) { // bit reversal
            int bit = n >> 1;
            for (; j & bit; bit >>= 1)
                j ^= bit;
            j ^= bit;
            if (i < j) {
                std::swap(re[i], re[j]);
                std::swap(im[i], im[j]);
            }
        }
        for (int len = 2; len <= n; len <<= 1) {
            const int half = len / 2, stride = n / len;
            for (int s = 0; s < n; s += len)
                for (int k = 0; k < half; ++k) {
                    const float wr = mCos[k * stride], wi = mSin[k * stride];
                    const int a = s + k, b = a + half;
                    const float tr = re[b] * wr - im[b] * wi;
                    const float ti = re[b] * wi + im[b] * wr;
                    re[b] = re[a] - tr;
                    im[b] = im[a] - ti;
                    re[a] += tr;
                    im[a] += ti;
                }
        }
    }

private:
    int mN = 0;
    float* mCos = nullptr;
    float* mSin = nullptr;
};

// What a scanner reads and how.
struct ScannerSpec {
    Quantity quantity = Quantity::Pos;
    Table table = Table::Shape;
    Read read = Read::Forward;
};

// Fixed at construction: the model's counts, trajectory lengths, the scanners and the
// shape writer's table (writerKind -1: none).
struct Config {
    Capacity counts;    // the model's element counts (ModelHeader::counts)
    int massPoints = 0; // trajectory points over masses (0: every mass, in order)
    int linkPoints = 0; // trajectory points over links (0: every link, in order)
    Interp interp = Interp::Cubic;
    int numScanners = 0;
    const ScannerSpec* scanners = nullptr;
    int writerKind = -1; // tableKind of the table the shape writer writes
    Excite excite = Excite::Hammer;
};

// The signals the host hands in for one block (Signal: data[s * stride]).
struct Inputs {
    Signal updateRate;                           // Hz, model steps per second
    Signal trig, excitePos, exciteWidth, exciteAmp; // excitation: trigger, centre (0..1), width (0..1), amount
    Signal force, forcePos, forceWidth;          // force over a region
    Signal stiff, damp, mass, centre;            // stiffness and mass factors, ground damping, centring
    const Signal* scan = nullptr;                // per scanner: frequency (Hz) or phase (-1..1)
    const float* exciteShape = nullptr;          // a shape Buffer (nullptr: built in), frames, channels
    int exciteFrames = 0;
    int exciteChannels = 1;
};

class Scanner {
public:
    // Checks the configuration; false with a message if it cannot run.
    static bool check(const Config& c, Error& err) {
        if (c.counts.masses < 2)
            return err.fail("the model has %d masses; scanning needs at least 2", c.counts.masses);
        if (c.numScanners < 0 || (c.numScanners > 0 && !c.scanners))
            return err.fail("bad scanner list");
        if (c.massPoints == 1 || c.linkPoints == 1)
            return err.fail("a trajectory needs at least 2 points");
        for (int s = 0; s < c.numScanners; ++s) {
            const ScannerSpec& sp = c.scanners[s];
            if (sp.quantity == Quantity::Length && points(c, Quantity::Length) < 2)
                return err.fail("scanner %d reads link lengths, but the model has fewer than 2 links", s);
        }
        if (c.writerKind >= kNumTableKinds)
            return err.fail("bad shape writer table");
        if (c.writerKind >= 0 && Quantity(c.writerKind / int(Table::Count)) == Quantity::Length
            && points(c, Quantity::Length) < 2)
            return err.fail("the shape writer reads link lengths, but the model has fewer than 2 links");
        return true;
    }

    static std::size_t bytesNeeded(const Config& c) {
        Scanner probe;
        Arena counter;
        probe.carve(counter, c);
        return counter.used();
    }

    // Lays everything out in `memory` (bytesNeeded(c) bytes); call load() next.
    bool init(void* memory, std::size_t bytes, const Config& c) {
        Arena arena = alignedArena(memory, bytes);
        carve(arena, c);
        if (arena.overflowed() || !mNet.init(mNetMemory, mNetBytes, c.counts))
            return false;
        mInterp = c.interp;
        mNumScanners = c.numScanners;
        for (int s = 0; s < c.numScanners; ++s) {
            mSpecs[s] = c.scanners[s];
            mPhase[s] = 0.0;
        }
        mWriterKind = c.writerKind;
        mExcite = c.excite;
        if (mFft.size() > 0)
            mFft.init();
        for (int k = 0; k < mSpecPoints; ++k) { // Schroeder phases: a low crest factor for any magnitudes
            double ph = kPi * double(k + 1) * double(k + 1) / double(mSpecPoints);
            mSpecCos[k] = float(std::cos(ph));
            mSpecSin[k] = float(std::sin(ph));
        }
        for (int j = 0; j < mMassPoints; ++j)
            mTrajM[j] = j % c.counts.masses;
        for (int j = 0; j < mLinkPoints; ++j)
            mTrajL[j] = c.counts.links > 0 ? j % c.counts.links : 0;
        return true;
    }

    // Loads the model (a model buffer, mss_model_format.hpp) and takes the first
    // snapshot; phases and update clock start again.
    bool load(const float* data, long size, Error& err) {
        mLoaded = false;
        if (!loadModel(data, size, 0, 1 << 30, mNet, err))
            return false;
        // the trajectory and the tables were sized for the counts given to init: a model
        // of another size (a reload) would leave them pointing at elements it lacks
        const Capacity& cap = mNet.capacity();
        if (mNet.numMasses() != cap.masses || mNet.numLinks() != cap.links) {
            const int m = mNet.numMasses(), l = mNet.numLinks();
            mNet.clear();
            return err.fail("the model has %d masses and %d links, the UGen was built for %d and %d; rebuild the "
                            "Synth",
                            m, l, cap.masses, cap.links);
        }
        if (mNet.numMasses() < 2)
            return err.fail("the model has %d masses; scanning needs at least 2", mNet.numMasses());
        const int n = mNet.numMasses();
        for (int i = 0; i < n; ++i) {
            mRestX[i] = mNet.position(0, i);
            mBaseM[i] = mNet.massM(i);
            mPrevV[i] = mNet.velocity(0, i);
        }
        for (int i = 0; i < mNet.numLinks(); ++i)
            mBaseK[i] = mNet.linkK(i);
        mStiff = mMassFactor = 1.f;
        mUpdatePhase = 0.0;
        mLastTrig = 0.f;
        mPending = false;
        mForceSum = 0.0;
        mForceCount = counterStart(); // 0 (tests: near a 32-bit limit)
        for (int k = 0; k < kNumTableKinds; ++k)
            if (mTables[k].size > 0) {
                fill(k, mTables[k].cur);
                copy(mTables[k].cur, mTables[k].prev, mTables[k].size);
            }
        mLoaded = true;
        return true;
    }

    bool loaded() const { return mLoaded; }
    const Network<1>& network() const { return mNet; }
    int massPoints() const { return mMassPoints; }
    int linkPoints() const { return mLinkPoints; }
    int tableSize(int kind) const { return mTables[kind].size; }
    const float* currentTable(int kind) const { return mTables[kind].cur; }

    // Takes trajectory indices from a Buffer (channel 0 of `frames` frames): entry j is
    // the element of point j. Entries beyond the trajectory are ignored, missing ones
    // keep their value; an entry that is not a valid index keeps its previous value and
    // makes this return false (report it once).
    bool setTrajectory(const float* data, int frames, int channels) {
        bool ok = true;
        if (mUsesMasses)
            ok &= readIndices(mTrajM, mMassPoints, mNet.numMasses(), data, frames, channels);
        if (mUsesLinks)
            ok &= readIndices(mTrajL, mLinkPoints, mNet.numLinks(), data, frames, channels);
        return ok;
    }

    // Computes nSamples samples of every scanner (out[s]). sampleRate: of this unit.
    // Returns the number of model updates made (the shape writer writes after any).
    // Silence while no model is loaded (a reload failed).
    int process(const Inputs& in, float* const* out, int nSamples, double sampleRate) {
        if (!mLoaded) {
            for (int s = 0; s < mNumScanners; ++s)
                for (int i = 0; i < nSamples; ++i)
                    out[s][i] = 0.f;
            return 0;
        }
        int updates = 0;
        const double dt = 1.0 / sampleRate;
        for (int i = 0; i < nSamples; ++i) {
            // interaction signals between updates: triggers latch, the force averages
            float trig = at(in.trig, i);
            if (trig > 0.f && !(mLastTrig > 0.f)) {
                mPending = true;
                mExPos = finiteOr(at(in.excitePos, i), 0.5f);
                mExWidth = finiteOr(at(in.exciteWidth, i), 0.f);
                mExAmp = finiteOr(at(in.exciteAmp, i), 0.f);
            }
            mLastTrig = trig;
            float f = at(in.force, i);
            if (std::isfinite(f)) {
                mForceSum += f;
                ++mForceCount;
            }
            double rate = at(in.updateRate, i);
            if (!(rate > 0.0))
                rate = 0.0; // also NaN: the model holds still
            mUpdatePhase += std::min(rate * dt, 1.0);
            if (mUpdatePhase >= 1.0) {
                mUpdatePhase -= 1.0;
                update(in, i);
                ++updates;
            }
            const float frac = float(mUpdatePhase);
            for (int s = 0; s < mNumScanners; ++s)
                out[s][i] = readScanner(s, at(in.scan[s], i), dt, frac);
        }
        return updates;
    }

    // True if the model state is finite (the host mutes and reports when not).
    bool isFinite() const { return mNet.isFinite(); }

    // Writes the shape writer's table (its latest state) into channel 0 of a Buffer:
    // Plain: resampled to `frames` points around the closed loop (exact values when
    // frames equals the table size); Wavetable: SuperCollider's wavetable format for
    // Osc/VOsc/COsc (frames/2 points around the loop); Shaper: the same format without
    // wrap, for Shaper (frames/2 + 1 points from the first to the last).
    //
    // Every value written is finite: the interpolation and the wavetable format's 2a - b
    // run in double (float overflows past about 1.4e38) and saturate at float's largest,
    // as does a table value that overflowed to Inf. A table holding NaN (a diverging
    // model's last update) writes zeros instead and returns false: the host mutes and says so.
    bool writeShape(Format fmt, float* data, int frames, int channels) const {
        if (mWriterKind < 0 || !data || frames < 1 || channels < 1)
            return true;
        const TableState& t = mTables[mWriterKind];
        const int K = t.size;
        const bool spectrum = Table(mWriterKind % int(Table::Count)) == Table::Spectrum;
        bool hasNaN = false;
        for (int k = 0; k < K; ++k)
            hasNaN |= std::isnan(t.cur[k]);
        if (hasNaN) {
            for (int j = 0; j < frames; ++j)
                data[std::size_t(j) * channels] = 0.f;
            return false;
        }
        if (fmt == Format::Plain) {
            for (int j = 0; j < frames; ++j)
                data[std::size_t(j) * channels] = saturated(sample<double>(t.cur, K, double(j) * K / frames, true));
            return true;
        }
        const int L = frames / 2;
        if (L < 1)
            return true;
        const bool wrap = fmt == Format::Wavetable || spectrum;
        auto point = [&](int j) {
            return wrap ? sample<double>(t.cur, K, double(j % L) * K / L, true)
                        : sample<double>(t.cur, K, double(j) * (K - 1) / L, false);
        };
        double a = point(0);
        for (int j = 0; j < L; ++j) {
            double b = point(j + 1);
            data[std::size_t(2 * j) * channels] = saturated(2.0 * a - b);
            data[std::size_t(2 * j + 1) * channels] = saturated(b - a);
            a = b;
        }
        return true;
    }

private:
    struct TableState {
        float* prev = nullptr;
        float* cur = nullptr;
        int size = 0;
        int points = 0; // trajectory points behind it (the spectrum's harmonics)
    };

    static int points(const Config& c, Quantity q) {
        if (q == Quantity::Length)
            return c.linkPoints > 0 ? c.linkPoints : c.counts.links;
        return c.massPoints > 0 ? c.massPoints : c.counts.masses;
    }

    static float at(const Signal& s, int i) { return s.data ? s.data[i * s.stride] : 0.f; }
    static float finiteOr(float v, float d) { return std::isfinite(v) ? v : d; }
    static void copy(const float* from, float* to, int n) {
        for (int i = 0; i < n; ++i)
            to[i] = from[i];
    }

    static bool readIndices(std::int32_t* idx, int count, int limit, const float* data, int frames, int channels) {
        if (!data || count == 0 || limit < 1)
            return true;
        bool ok = true;
        const int n = std::min(count, frames);
        for (int j = 0; j < n; ++j) {
            float v = data[std::size_t(j) * channels];
            if (v >= 0.f && v < float(limit) && v == std::floor(v))
                idx[j] = std::int32_t(v);
            else
                ok = false;
        }
        return ok;
    }

    template <typename A> void carve(A& arena, const Config& c) {
        const int nm = std::max(c.counts.masses, 1), nl = std::max(c.counts.links, 1);
        mNetBytes = Network<1>::bytesNeeded(c.counts);
        mNetMemory = arena.template take<char>(mNetBytes);
        mRestX = arena.template take<float>(std::size_t(nm));
        mBaseM = arena.template take<float>(std::size_t(nm));
        mPrevV = arena.template take<float>(std::size_t(nm));
        mBaseK = arena.template take<float>(std::size_t(nl));
        mMassPoints = points(c, Quantity::Pos);
        mLinkPoints = c.counts.links > 0 ? points(c, Quantity::Length) : 0;
        mTrajM = arena.template take<std::int32_t>(std::size_t(std::max(mMassPoints, 1)));
        mTrajL = arena.template take<std::int32_t>(std::size_t(std::max(mLinkPoints, 1)));
        mPhase = arena.template take<double>(std::size_t(std::max(c.numScanners, 1)));
        mSpecs = arena.template take<ScannerSpec>(std::size_t(std::max(c.numScanners, 1)));
        // the tables the scanners and the writer read, each once
        bool used[kNumTableKinds] = {};
        for (int s = 0; s < c.numScanners; ++s)
            used[tableKind(c.scanners[s].quantity, c.scanners[s].table)] = true;
        if (c.writerKind >= 0 && c.writerKind < kNumTableKinds)
            used[c.writerKind] = true;
        mUsesMasses = mUsesLinks = false;
        for (int k = 0; k < kNumTableKinds; ++k)
            if (used[k])
                (Quantity(k / int(Table::Count)) == Quantity::Length ? mUsesLinks : mUsesMasses) = true;
        // spectrum tables all have the size of the largest (one FFT serves them all)
        mSpecPoints = 0;
        for (int k = 0; k < kNumTableKinds; ++k)
            if (used[k] && Table(k % int(Table::Count)) == Table::Spectrum)
                mSpecPoints = std::max(mSpecPoints, points(c, Quantity(k / int(Table::Count))));
        const int fftSize = mSpecPoints > 0 ? spectrumSize(mSpecPoints) : 0;
        for (int k = 0; k < kNumTableKinds; ++k) {
            TableState& t = mTables[k];
            t = TableState();
            if (!used[k])
                continue;
            t.points = points(c, Quantity(k / int(Table::Count)));
            t.size = Table(k % int(Table::Count)) == Table::Spectrum ? fftSize : t.points;
            t.prev = arena.template take<float>(std::size_t(t.size));
            t.cur = arena.template take<float>(std::size_t(t.size));
        }
        mFft.carve(arena, fftSize);
        mFftRe = arena.template take<float>(std::size_t(std::max(fftSize, 1)));
        mFftIm = arena.template take<float>(std::size_t(std::max(fftSize, 1)));
        mSpecCos = arena.template take<float>(std::size_t(std::max(mSpecPoints, 1)));
        mSpecSin = arena.template take<float>(std::size_t(std::max(mSpecPoints, 1)));
        mScratch = arena.template take<float>(std::size_t(std::max(std::max(mMassPoints, mLinkPoints), 1)));
    }

    // ---- the model ----

    // Mass i's place along the model, 0 (first mass) to 1 (last), for excitation and force regions.
    float place(int i) const { return float(i) / float(mNet.numMasses() - 1); }

    // Raised-cosine weight of the region centred at p, `width` wide (at least the spacing of two masses).
    float regionWeight(int i, float p, float width) const {
        const float half = std::max(0.5f * width, 1.f / float(mNet.numMasses() - 1));
        const float d = std::fabs(place(i) - p);
        return d < half ? 0.5f * (1.f + std::cos(float(kPi) * d / half)) : 0.f;
    }

    // The excitation shape at mass i: from the Buffer (resampled), or built in: a raised
    // cosine (hammer) or a triangle (pluck) centred at mExPos, mExWidth wide.
    float exciteShape(const Inputs& in, Excite kind, int i) const {
        if (in.exciteShape && in.exciteFrames > 0) {
            double x = double(place(i)) * (in.exciteFrames - 1);
            int j = std::min(int(x), in.exciteFrames - 1), j2 = std::min(j + 1, in.exciteFrames - 1);
            float a = in.exciteShape[std::size_t(j) * in.exciteChannels];
            float b = in.exciteShape[std::size_t(j2) * in.exciteChannels];
            float v = a + float(x - j) * (b - a);
            return std::isfinite(v) ? v : 0.f;
        }
        if (kind == Excite::Hammer)
            return regionWeight(i, mExPos, mExWidth);
        const float half = std::max(0.5f * mExWidth, 1.f / float(mNet.numMasses() - 1));
        return std::max(0.f, 1.f - std::fabs(place(i) - mExPos) / half);
    }

    void applyFactors(const Inputs& in, int s) {
        float stiff = at(in.stiff, s), massF = at(in.mass, s);
        if (std::isfinite(stiff) && stiff >= 0.f && stiff != mStiff) {
            mStiff = stiff;
            for (int i = 0; i < mNet.numLinks(); ++i)
                mNet.setLinkK(i, mBaseK[i] * stiff);
        }
        if (std::isfinite(massF) && massF > 0.f && massF != mMassFactor) {
            mMassFactor = massF;
            for (int i = 0; i < mNet.numMasses(); ++i)
                if (mBaseM[i] > 0.f)
                    mNet.setMass(i, mBaseM[i] * massF);
        }
    }

    // One model update: interaction, one step, then the new state as every table.
    void update(const Inputs& in, int s) {
        applyFactors(in, s);
        const int n = mNet.numMasses();
        if (mPending) {
            mPending = false;
            const Excite kind = mExcite;
            for (int i = 0; i < n; ++i) {
                if (!(mBaseM[i] > 0.f))
                    continue; // fixed masses stay
                float w = exciteShape(in, kind, i);
                if (kind == Excite::Hammer) {
                    mNet.setVelocity(0, i, mNet.velocity(0, i) + mExAmp * w);
                } else if (w != 0.f || in.exciteShape) {
                    mNet.setPosition(0, i, mRestX[i] + mExAmp * w);
                    mNet.setVelocity(0, i, 0.f);
                }
            }
        }
        float damp = finiteOr(at(in.damp, s), 0.f), centre = finiteOr(at(in.centre, s), 0.f);
        float force = mForceCount > 0 ? float(mForceSum / double(mForceCount)) : 0.f;
        mForceSum = 0.0;
        mForceCount = 0;
        float fPos = finiteOr(at(in.forcePos, s), 0.5f), fWidth = finiteOr(at(in.forceWidth, s), 0.f);
        for (int i = 0; i < n; ++i) {
            mPrevV[i] = mNet.velocity(0, i);
            if (!(mBaseM[i] > 0.f))
                continue;
            float x = mNet.position(0, i), v = mPrevV[i];
            float f = -(centre * (x - mRestX[i])) - damp * v;
            if (force != 0.f)
                f += force * regionWeight(i, fPos, fWidth);
            if (f != 0.f)
                mNet.addForce(0, i, f);
        }
        mNet.step(nullptr, 0);
        for (int k = 0; k < kNumTableKinds; ++k) {
            TableState& t = mTables[k];
            if (t.size == 0)
                continue;
            std::swap(t.prev, t.cur);
            fill(k, t.cur);
        }
    }

    // The current state of quantity q along the trajectory, into dst (points values).
    void gather(Quantity q, float* dst) const {
        if (q == Quantity::Length) {
            for (int j = 0; j < mLinkPoints; ++j) {
                int l = mTrajL[j];
                dst[j] = mNet.currentLength(mNet.linkA(l), mNet.linkB(l));
            }
            return;
        }
        for (int j = 0; j < mMassPoints; ++j) {
            int m = mTrajM[j];
            dst[j] = q == Quantity::Pos ? mNet.position(0, m)
                : q == Quantity::Vel    ? mNet.velocity(0, m)
                                        : mNet.velocity(0, m) - mPrevV[m]; // F/M of the last step
        }
    }

    void fill(int kind, float* dst) {
        const Quantity q = Quantity(kind / int(Table::Count));
        const Table tk = Table(kind % int(Table::Count));
        const TableState& t = mTables[kind];
        if (tk == Table::Shape) {
            gather(q, dst);
        } else if (tk == Table::Ordered) {
            gather(q, dst);
            std::sort(dst, dst + t.size);
        } else {
            // harmonic k + 1 at magnitude |shape[k]|: X[k+1] = m/2 e^{i phi}, X[N-k-1] its conjugate
            gather(q, mScratch);
            const int N = t.size;
            for (int k = 0; k < N; ++k)
                mFftRe[k] = mFftIm[k] = 0.f;
            for (int k = 0; k < t.points; ++k) {
                float m = 0.5f * std::fabs(mScratch[k]);
                if (!std::isfinite(m))
                    m = 0.f;
                mFftRe[k + 1] = m * mSpecCos[k];
                mFftIm[k + 1] = m * mSpecSin[k];
                mFftRe[N - k - 1] = mFftRe[k + 1];
                mFftIm[N - k - 1] = -mFftIm[k + 1];
            }
            mFft.inverse(mFftRe, mFftIm);
            for (int k = 0; k < N; ++k)
                dst[k] = mFftRe[k];
        }
    }

    // ---- reading ----

    // v within float's finite range (NaN stays NaN: writeShape keeps it out).
    static float saturated(double v) {
        constexpr double kMax = double(std::numeric_limits<float>::max());
        return float(v > kMax ? kMax : v < -kMax ? -kMax : v);
    }

    // Table T of K points (K >= 2) at index position x: periodic (a closed loop) or open
    // (clamped). In R: float for the scanners, double (table values saturated to float's
    // range first) for the shape writer.
    template <typename R = float> R sample(const float* T, int K, double x, bool periodic) const {
        int i0, i1, i2, i3;
        float f;
        if (periodic) {
            if (!(x >= 0.0 && x < double(K)))
                x -= std::floor(x / K) * K;
            i1 = int(x);
            if (i1 >= K) // x rounded up to K
                i1 = 0, x = 0.0;
            f = float(x - i1);
            i0 = i1 > 0 ? i1 - 1 : K - 1;
            i2 = i1 + 1 < K ? i1 + 1 : 0;
            i3 = i2 + 1 < K ? i2 + 1 : 0;
        } else {
            x = std::min(std::max(x, 0.0), double(K - 1));
            i1 = std::min(int(x), K - 2);
            f = float(x - i1);
            i0 = i1 > 0 ? i1 - 1 : 0;
            i2 = i1 + 1;
            i3 = std::min(i1 + 2, K - 1);
        }
        auto y = [&](int i) { return std::is_same<R, float>::value ? R(T[i]) : R(saturated(T[i])); };
        const R y1 = y(i1), y2 = y(i2), fr = R(f);
        if (mInterp == Interp::Linear)
            return y1 + fr * (y2 - y1);
        const R y0 = y(i0), y3 = y(i3);
        // 4-point, 3rd-order Hermite (Catmull-Rom), as SuperCollider's cubicinterp
        const R c1 = R(0.5) * (y2 - y0);
        const R c2 = y0 - R(2.5) * y1 + R(2) * y2 - R(0.5) * y3;
        const R c3 = R(0.5) * (y3 - y0) + R(1.5) * (y1 - y2);
        return ((c3 * fr + c2) * fr + c1) * fr + y1;
    }

    float readScanner(int s, float in, double dt, float frac) {
        const ScannerSpec& sp = mSpecs[s];
        const TableState& t = mTables[tableKind(sp.quantity, sp.table)];
        const int K = t.size;
        const bool spectrum = sp.table == Table::Spectrum; // one period of a waveform: always a loop
        double x;
        bool periodic;
        if (sp.read == Read::Phase) {
            float p = std::isfinite(in) ? std::min(std::max(in, -1.f), 1.f) : 0.f;
            double u = 0.5 * (double(p) + 1.0);
            periodic = spectrum;
            x = u * (spectrum ? K : K - 1);
        } else {
            double& ph = mPhase[s];
            const double pos = ph;
            if (std::isfinite(in))
                ph += double(in) * dt;
            ph -= std::floor(ph);
            if (sp.read == Read::Forward) {
                periodic = true;
                x = pos * K;
            } else {
                double tri = pos < 0.5 ? 2.0 * pos : 2.0 - 2.0 * pos;
                periodic = spectrum;
                x = tri * (spectrum ? K : K - 1);
            }
        }
        const float a = sample(t.prev, K, x, periodic);
        const float b = sample(t.cur, K, x, periodic);
        return a + frac * (b - a);
    }

    Network<1> mNet;
    char* mNetMemory = nullptr;
    std::size_t mNetBytes = 0;
    float* mRestX = nullptr; // rest positions (the model's), for centring and plucks
    float* mBaseM = nullptr; // the model's masses and stiffnesses, scaled by the factors
    float* mBaseK = nullptr;
    float* mPrevV = nullptr; // velocities before the last step (acceleration = dv)
    std::int32_t* mTrajM = nullptr;
    std::int32_t* mTrajL = nullptr;
    int mMassPoints = 0, mLinkPoints = 0;
    bool mUsesMasses = false, mUsesLinks = false; // which trajectories the tables read
    TableState mTables[kNumTableKinds];
    Fft mFft;
    float* mFftRe = nullptr;
    float* mFftIm = nullptr;
    float* mSpecCos = nullptr;
    float* mSpecSin = nullptr;
    int mSpecPoints = 0;
    float* mScratch = nullptr;
    double* mPhase = nullptr;
    ScannerSpec* mSpecs = nullptr;
    int mNumScanners = 0;
    int mWriterKind = -1;
    Interp mInterp = Interp::Cubic;
    Excite mExcite = Excite::Hammer;
    bool mLoaded = false;

    double mUpdatePhase = 0.0;
    float mStiff = 1.f, mMassFactor = 1.f;
    float mLastTrig = 0.f;
    bool mPending = false;
    float mExPos = 0.5f, mExWidth = 0.f, mExAmp = 0.f;
    double mForceSum = 0.0;
    std::int64_t mForceCount = 0; // samples since the last update: with updateRate 0, without end
};

} // namespace scan
} // namespace mss
