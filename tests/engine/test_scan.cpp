// Scanned synthesis (plugins/engine/mss_scan.hpp), checked against numbers computed
// here independently: the scan frequency (a DFT peak search, 1 cent), the spectra of
// back-and-forth and spectrum readings (DFT amplitudes at the harmonics), the
// discrete-time solution of a ring mode (the state the shape writer writes), and the
// analytic frequency of one mass between two springs (stiffness, mass and centring).
#include "mss_scan.hpp"
#include "model_packer.hpp"
#include "regular_helpers.hpp" // dftMag, peakFrequency, cents

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

namespace {

using namespace mss::scan;
using mss_test::cents;
using mss_test::Packer;
using mss_test::peakFrequency;
constexpr double kSR = 48000.0;

// A ring of n masses (mass M) at rest at `rest` (links rest there), displaced to `start`.
std::vector<float> ringModel(const std::vector<float>& rest, const std::vector<float>& start, float K, float D = 0.f,
                             float M = 1.f) {
    Packer p;
    p.inlets = 0;
    p.outlets = 1;
    const int n = int(rest.size());
    for (int i = 0; i < n; ++i)
        p.mass(M, { start[i] }, { 0 }, { 0 }, 0, 0);
    for (int i = 0; i < n; ++i) {
        int j = (i + 1) % n;
        p.links.push_back({ float(i), float(j), K, D, rest[i] - rest[j], start[i] - start[j] });
    }
    return p.pack();
}

std::vector<float> shapeOf(int n, double (*f)(double)) {
    std::vector<float> s(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
        s[i] = float(f(double(i) / n));
    return s;
}

// A Scanner with its own memory, driven with constant or per-sample signals.
struct Rig {
    std::vector<char> memory;
    std::vector<ScannerSpec> specs;
    Scanner scan;
    mss::Error err;
    // controls (constant unless a vector is given)
    float rate = 1000.f, trig = 0.f, exPos = 0.5f, exWidth = 0.2f, exAmp = 0.f;
    float force = 0.f, forcePos = 0.5f, forceWidth = 0.2f, stiff = 1.f, damp = 0.f, mass = 1.f, centre = 0.f;
    std::vector<float> freqs;                 // per scanner, constant
    std::vector<std::vector<float>> signals;  // per scanner, per sample (overrides freqs when not empty)
    std::vector<float> trigSignal;

    Rig(const std::vector<float>& model, std::vector<ScannerSpec> s, Interp interp = Interp::Cubic,
        int writerKind = -1, int massPoints = 0, Excite excite = Excite::Hammer)
        : specs(std::move(s)) {
        mss::ModelHeader h;
        EXPECT_TRUE(mss::readHeader(model.data(), long(model.size()), h, err)) << err.text();
        Config c;
        c.counts = h.counts;
        c.massPoints = massPoints;
        c.interp = interp;
        c.numScanners = int(specs.size());
        c.scanners = specs.data();
        c.writerKind = writerKind;
        c.excite = excite;
        EXPECT_TRUE(Scanner::check(c, err)) << err.text();
        memory.resize(Scanner::bytesNeeded(c));
        EXPECT_TRUE(scan.init(memory.data(), memory.size(), c));
        EXPECT_TRUE(scan.load(model.data(), long(model.size()), err)) << err.text();
        freqs.assign(specs.size(), 220.f);
    }

    // Runs n samples, one at a time, calling back after each update with the sample index.
    template <typename F> std::vector<std::vector<float>> run(int n, F onUpdate) {
        const std::size_t ns = specs.size();
        std::vector<std::vector<float>> out(ns, std::vector<float>(static_cast<std::size_t>(n)));
        auto k = [](const float& v) { return mss::Signal { &v, 0 }; };
        std::vector<mss::Signal> sig(ns);
        std::vector<float*> o(ns);
        Inputs in;
        in.updateRate = k(rate);
        in.excitePos = k(exPos);
        in.exciteWidth = k(exWidth);
        in.exciteAmp = k(exAmp);
        in.force = k(force);
        in.forcePos = k(forcePos);
        in.forceWidth = k(forceWidth);
        in.stiff = k(stiff);
        in.damp = k(damp);
        in.mass = k(mass);
        in.centre = k(centre);
        in.scan = sig.data();
        float t = trig;
        in.trig = k(t);
        for (int i = 0; i < n; ++i) {
            if (!trigSignal.empty())
                t = trigSignal[std::min<std::size_t>(std::size_t(i), trigSignal.size() - 1)];
            for (std::size_t s = 0; s < ns; ++s) {
                sig[s] = signals.empty() ? k(freqs[s]) : k(signals[s][std::size_t(i)]);
                o[s] = out[s].data() + i;
            }
            if (scan.process(in, o.data(), 1, kSR) > 0)
                onUpdate(i);
        }
        return out;
    }
    std::vector<std::vector<float>> run(int n) {
        return run(n, [](int) {});
    }

    std::vector<float> written(Format fmt, int frames) {
        std::vector<float> b(static_cast<std::size_t>(frames), -999.f);
        scan.writeShape(fmt, b.data(), frames, 1);
        return b;
    }
};

// Amplitude of the partial at f Hz in x[from .. from + len), a rectangular window over
// whole periods (a sine of amplitude A gives A).
double amplitude(const std::vector<float>& x, int from, int len, double f) {
    std::complex<double> acc = 0;
    for (int n = 0; n < len; ++n)
        acc += double(x[from + n]) * std::polar(1.0, -2 * mss::kPi * f * n / kSR);
    return 2.0 * std::abs(acc) / len;
}

double restShape(double u) { return std::cos(2 * mss::kPi * u) + 0.3 * std::cos(4 * mss::kPi * u + 1.0); }

} // namespace

TEST(Scan, FundamentalIsTheScanFrequencyAtEveryUpdateRate) {
    const int n = 32;
    auto rest = shapeOf(n, restShape);
    for (float rate : { 50.f, 441.f, 1000.f, 3000.f, 20000.f }) {
        for (float f : { 220.f, 261.63f }) {
            Rig rig(ringModel(rest, rest, 0.05f, 0.001f), { { Quantity::Pos, Table::Shape, Read::Forward } });
            rig.rate = rate;
            rig.freqs = { f };
            rig.trigSignal = { 1.f, 0.f }; // a hammer at the start: the shape moves
            rig.exAmp = 0.05f;
            rig.centre = 0.002f;
            auto out = rig.run(int(kSR / 2));
            double peak = peakFrequency(out[0], kSR, f - 30, f + 30);
            EXPECT_LT(std::fabs(cents(peak, f)), 1.0) << "update rate " << rate << " Hz, scan " << f << " Hz: peak "
                                                     << peak;
        }
    }
}

TEST(Scan, NoDiscontinuityAtUpdateBoundaries) {
    const int n = 32;
    auto rest = shapeOf(n, restShape);
    for (Interp interp : { Interp::Linear, Interp::Cubic }) {
        Rig rig(ringModel(rest, rest, 0.3f), { { Quantity::Pos, Table::Shape, Read::Forward } }, interp,
                tableKind(Quantity::Pos, Table::Shape));
        rig.rate = 100.f; // 480 samples between updates: each one moves the shape a lot
        rig.freqs = { 40.f };
        rig.trigSignal = { 1.f, 0.f };
        rig.exAmp = 0.3f;
        rig.exWidth = 0.3f;
        std::vector<int> boundaries;
        double maxTableChange = 0;
        std::vector<float> last = rig.written(Format::Plain, n);
        auto out = rig.run(int(kSR / 2), [&](int i) {
            boundaries.push_back(i);
            auto now = rig.written(Format::Plain, n);
            for (int k = 0; k < n; ++k)
                maxTableChange = std::max(maxTableChange, double(std::fabs(now[k] - last[k])));
            last = now;
        });
        ASSERT_GT(boundaries.size(), 40u);
        const auto& y = out[0];
        double atBoundary = 0, elsewhere = 0;
        std::vector<bool> isBoundary(y.size(), false);
        for (int b : boundaries)
            isBoundary[std::size_t(b)] = true;
        for (std::size_t i = 1; i < y.size(); ++i) {
            double jump = std::fabs(y[i] - y[i - 1]);
            double& worst = isBoundary[i] || isBoundary[i - 1] ? atBoundary : elsewhere;
            worst = std::max(worst, jump);
        }
        EXPECT_LT(atBoundary, 1.5 * elsewhere) << "a step at an update";
        // the test could fail: without time interpolation a jump would be as large as a table change
        EXPECT_GT(maxTableChange, 10 * elsewhere);
    }
}

TEST(Scan, ChordHasAPeakAtEveryFrequency) {
    const int n = 32;
    auto rest = shapeOf(n, restShape);
    const std::vector<float> chord = { 220.f, 277.18f, 329.63f, 440.f };
    std::vector<ScannerSpec> specs(chord.size(), { Quantity::Pos, Table::Shape, Read::Forward });
    Rig rig(ringModel(rest, rest, 0.05f, 0.001f), specs);
    rig.freqs = chord;
    rig.trigSignal = { 1.f, 0.f };
    rig.exAmp = 0.05f;
    auto out = rig.run(int(kSR / 2));
    std::vector<float> sum(out[0].size(), 0.f);
    for (const auto& ch : out)
        for (std::size_t i = 0; i < sum.size(); ++i)
            sum[i] += ch[i];
    for (std::size_t k = 0; k < chord.size(); ++k) {
        double at = mss_test::dftMag(sum, 0, sum.size(), kSR, chord[k]);
        double between = mss_test::dftMag(sum, 0, sum.size(), kSR, chord[k] + 20.0);
        EXPECT_GT(at, 20 * between) << chord[k] << " Hz";
        EXPECT_LT(std::fabs(cents(peakFrequency(out[k], kSR, chord[k] - 15, chord[k] + 15), chord[k])),
                  1.0)
            << "channel " << k;
    }
}

TEST(Scan, OrderedModeReadsTheSortedShape) {
    const int n = 24;
    auto rest = shapeOf(n, restShape);
    auto model = ringModel(rest, rest, 0.1f, 0.002f);
    // two identical runs (deterministic), writing the shape and the ordered shape
    Rig plain(model, { { Quantity::Pos, Table::Shape, Read::Phase } }, Interp::Linear,
              tableKind(Quantity::Pos, Table::Shape));
    Rig ordered(model, { { Quantity::Pos, Table::Ordered, Read::Phase } }, Interp::Linear,
                tableKind(Quantity::Pos, Table::Ordered));
    for (Rig* r : { &plain, &ordered }) {
        r->trigSignal = { 1.f, 0.f };
        r->exAmp = 0.2f;
        r->signals = { std::vector<float>(4801, 0.f) };
        r->run(4801);
    }
    auto a = plain.written(Format::Plain, n), b = ordered.written(Format::Plain, n);
    EXPECT_FALSE(std::is_sorted(a.begin(), a.end())) << "the shape itself is not sorted";
    std::sort(a.begin(), a.end());
    EXPECT_EQ(a, b) << "the ordered table is the sorted shape";
    // a phase ramp from -1 to 1 over 960 samples reads a rising curve, also while the model moves
    std::vector<float> ramp(960);
    for (int i = 0; i < 960; ++i)
        ramp[std::size_t(i)] = -1.f + 2.f * i / 959.f;
    for (float rate : { 0.f, 1000.f }) {
        ordered.rate = rate;
        ordered.signals = { ramp };
        auto y = ordered.run(960)[0];
        for (int i = 1; i < 960; ++i) {
            ASSERT_GE(y[i], y[i - 1] - (rate > 0 ? 1e-3f : 0.f)) << "sample " << i << ", update rate " << rate;
        }
        EXPECT_GT(y[959] - y[0], 0.1f);
    }
}

TEST(Scan, BackAndForthOfASymmetricShapeHasEvenHarmonicsOnly) {
    const int n = 33;
    std::vector<float> sym(n); // exactly symmetric: s[i] = s[n - 1 - i]
    for (int i = 0; i < n; ++i)
        sym[std::size_t(i)] = float(std::exp(-std::pow((i - 16.0) / 5.0, 2.0)) + 0.3 * std::cos(2 * mss::kPi * (i - 16) / 32.0));
    auto model = ringModel(sym, sym, 0.f); // K = 0: the shape stays
    const double f = 250.0;                 // 192 samples a period
    for (Interp interp : { Interp::Linear, Interp::Cubic }) {
        Rig rig(model,
                { { Quantity::Pos, Table::Shape, Read::BackForth }, { Quantity::Pos, Table::Shape, Read::Forward } },
                interp);
        rig.freqs = { float(f), float(f) };
        auto out = rig.run(19200);
        for (int h = 1; h <= 8; ++h) {
            double back = amplitude(out[0], 0, 19200, h * f), fwd = amplitude(out[1], 0, 19200, h * f);
            if (h % 2) {
                EXPECT_LT(back, 1e-5) << "odd harmonic " << h << " of a back-and-forth reading";
            } else if (h <= 4) {
                EXPECT_GT(back, 0.01) << "even harmonic " << h;
            }
            if (h <= 3) {
                EXPECT_GT(fwd, 0.01) << "the forward reading has harmonic " << h;
            }
        }
    }
}

TEST(Scan, SpectrumModeGivesTheShapeAsHarmonicAmplitudes) {
    const std::vector<float> shape = { 0.5f, -0.25f, 0.125f, 0.f, 0.3f, 0.05f, -0.1f, 0.2f };
    const int P = int(shape.size());
    const int M = spectrumSize(P);
    ASSERT_EQ(M, 64);
    Rig rig(ringModel(shape, shape, 0.f), { { Quantity::Pos, Table::Spectrum, Read::Forward } }, Interp::Cubic,
            tableKind(Quantity::Pos, Table::Spectrum));
    const double f = kSR / M; // one table point a sample
    rig.freqs = { float(f) };
    auto y = rig.run(M * 40)[0];
    for (int h = 1; h <= P + 3; ++h) {
        double expected = h <= P ? std::fabs(shape[h - 1]) : 0.0;
        EXPECT_NEAR(amplitude(y, 0, M * 40, h * f), expected, 1e-5) << "harmonic " << h;
    }
    auto table = rig.written(Format::Plain, M);
    for (int j = 0; j < M; ++j) { // the table is the sum of cosines (Schroeder phases)
        double v = 0;
        for (int k = 0; k < P; ++k)
            v += std::fabs(shape[k]) * std::cos(2 * mss::kPi * (k + 1) * j / M + mss::kPi * (k + 1) * (k + 1) / P);
        EXPECT_NEAR(table[j], v, 1e-5);
    }
}

TEST(Scan, WaveshaperReadsAtThePhaseSignal) {
    const int n = 16;
    auto s = shapeOf(n, restShape);
    Rig rig(ringModel(s, s, 0.f), { { Quantity::Pos, Table::Shape, Read::Phase } });
    std::vector<float> phase;
    for (int j = 0; j < n; ++j)
        phase.push_back(-1.f + 2.f * j / (n - 1));
    phase.push_back(NAN);
    phase.push_back(5.f);
    rig.signals = { phase };
    auto y = rig.run(int(phase.size()))[0];
    for (int j = 0; j < n; ++j) {
        EXPECT_NEAR(y[j], s[j], 1e-5) << "point " << j;
    }
    EXPECT_NEAR(y[n], 0.5f * (s[7] + s[8]) + 0.f, 0.2f) << "NaN reads the middle";
    EXPECT_TRUE(std::isfinite(y[n]));
    EXPECT_NEAR(y[n + 1], s[n - 1], 1e-6) << "beyond 1: the last point";
}

TEST(Scan, ShapeWriterWritesTheModelState) {
    // a ring mode: x_i(t) = A (cos(theta t) + c sin(theta t)) sin(2 pi k i / n), from the
    // discrete recurrence of pmpd's integrator (x[t+1] = (2 - lambda) x[t] - x[t-1])
    const int n = 32, k = 3;
    const double A = 0.5, K = 0.05;
    std::vector<float> flat(n, 0.f), start(n);
    for (int i = 0; i < n; ++i)
        start[i] = float(A * std::sin(2 * mss::kPi * k * i / n));
    Rig rig(ringModel(flat, start, float(K)), { { Quantity::Pos, Table::Shape, Read::Forward } }, Interp::Cubic,
            tableKind(Quantity::Pos, Table::Shape));
    rig.rate = 3000.f; // an update every 16 samples
    int updates = 0;
    rig.run(1600, [&](int) { ++updates; });
    ASSERT_EQ(updates, 100);
    const double lambda = 4 * K * std::pow(std::sin(mss::kPi * k / n), 2);
    const double theta = std::acos(1 - lambda / 2), c = -lambda / (2 * std::sin(theta));
    const double amp = A * (std::cos(theta * updates) + c * std::sin(theta * updates));
    auto plain = rig.written(Format::Plain, n);
    for (int i = 0; i < n; ++i) {
        EXPECT_EQ(plain[i], rig.scan.network().position(0, i)) << "mass " << i;
        EXPECT_NEAR(plain[i], amp / A * start[i], 2e-5) << "mass " << i << " against the analytic mode";
    }
    // wavetable format: pairs (2a - b, b - a) whose sum is the table (n points around the loop)
    auto wt = rig.written(Format::Wavetable, 2 * n);
    for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(wt[2 * i] + wt[2 * i + 1], plain[i], 1e-6);
        EXPECT_NEAR(wt[2 * i] + 2 * wt[2 * i + 1], plain[(i + 1) % n], 1e-6);
    }
    // Shaper format: n/2 + 1 points from the first to the last
    auto sh = rig.written(Format::Shaper, 2 * (n - 1));
    for (int i = 0; i < n - 1; ++i) {
        EXPECT_NEAR(sh[2 * i] + sh[2 * i + 1], plain[i], 1e-6);
        EXPECT_NEAR(sh[2 * i] + 2 * sh[2 * i + 1], plain[i + 1], 1e-6);
    }
    // velocity and link length tables of the same state
    Rig vel(ringModel(flat, start, float(K)), { { Quantity::Vel, Table::Shape, Read::Forward } }, Interp::Cubic,
            tableKind(Quantity::Length, Table::Shape));
    vel.rate = 3000.f;
    vel.run(1600);
    auto len = vel.written(Format::Plain, n);
    for (int i = 0; i < n; ++i) {
        EXPECT_EQ(len[i], vel.scan.network().position(0, i) - vel.scan.network().position(0, (i + 1) % n));
    }
}

TEST(Scan, StiffnessMassAndCentringSetTheFrequency) {
    // one mobile mass between two fixed ones: lambda = (2 K stiff + centre) / (M mass)
    Packer p;
    p.inlets = 0;
    p.mass(0, { 0 }, { 0 }, { 0 }, 0, 0);
    p.mass(1, { 0.5f }, { 0 }, { 0 }, 0, 0);
    p.mass(0, { 0 }, { 0 }, { 0 }, 0, 0);
    p.links = { { 0, 1, 0.01f, 0, 0, -0.5f }, { 1, 2, 0.01f, 0, 0, 0.5f } };
    auto model = p.pack();
    struct Case {
        float stiff, mass, centre;
    };
    for (Case c : { Case { 1, 1, 0 }, Case { 4, 1, 0 }, Case { 1, 4, 0 }, Case { 1, 1, 0.06f }, Case { 2, 3, 0.01f } }) {
        Rig rig(model, { { Quantity::Pos, Table::Shape, Read::Forward } }, Interp::Cubic,
                tableKind(Quantity::Pos, Table::Shape));
        rig.rate = float(kSR);
        rig.stiff = c.stiff;
        rig.mass = c.mass;
        rig.centre = c.centre;
        const int steps = 300;
        rig.run(steps);
        // the rest position is 0.5: the centring spring pulls towards it, the links towards 0
        const double lambda = (2 * 0.01 * c.stiff + c.centre) / c.mass;
        const double eq = c.centre * 0.5 / (2 * 0.01 * c.stiff + c.centre); // where the forces balance
        const double theta = std::acos(1 - lambda / 2), cc = -lambda / (2 * std::sin(theta));
        const double x = eq + (0.5 - eq) * (std::cos(theta * steps) + cc * std::sin(theta * steps));
        EXPECT_NEAR(rig.scan.network().position(0, 1), x, 1e-4)
            << "stiff " << c.stiff << " mass " << c.mass << " centre " << c.centre;
    }
}

TEST(Scan, HammerPluckAndForceActWhereAsked) {
    const int n = 21;
    std::vector<float> flat(n, 0.f);
    // hammer at 0.25: velocities near mass 5, none near mass 15
    Rig hammer(ringModel(flat, flat, 0.f), { { Quantity::Vel, Table::Shape, Read::Forward } }, Interp::Cubic,
               tableKind(Quantity::Vel, Table::Shape), 0, Excite::Hammer);
    hammer.exPos = 0.25f;
    hammer.exWidth = 0.2f;
    hammer.exAmp = 0.1f;
    hammer.trigSignal = { 0.f, 1.f, 1.f, 0.f, 1.f, 0.f }; // two triggers (rising edges)
    hammer.rate = float(kSR);                              // an update every sample: both apply
    hammer.run(200);
    auto v = hammer.written(Format::Plain, n);
    EXPECT_NEAR(v[5], 0.2f, 1e-6) << "two hammers of 0.1 at the centre";
    EXPECT_EQ(v[15], 0.f);
    EXPECT_GT(v[4], 0.f);
    EXPECT_LT(v[4], v[5]);
    // pluck: a triangle of half-width 0.1 at 0.5 (the masses move by one step only: K = 0)
    Rig pluck(ringModel(flat, flat, 0.f), { { Quantity::Pos, Table::Shape, Read::Forward } }, Interp::Cubic,
              tableKind(Quantity::Pos, Table::Shape), 0, Excite::Pluck);
    pluck.exPos = 0.5f;
    pluck.exWidth = 0.2f;
    pluck.exAmp = 1.f;
    pluck.trigSignal = { 1.f, 0.f };
    pluck.run(100);
    auto x = pluck.written(Format::Plain, n);
    for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(x[i], std::max(0.0, 1.0 - std::fabs(i / 20.0 - 0.5) / 0.1), 1e-6) << "mass " << i;
    }
    // a constant force over [0.7 +- 0.1] for 100 steps: those masses move, the others not
    Rig push(ringModel(flat, flat, 0.f), { { Quantity::Pos, Table::Shape, Read::Forward } }, Interp::Cubic,
             tableKind(Quantity::Pos, Table::Shape));
    push.rate = 3000.f;
    push.force = 1e-4f;
    push.forcePos = 0.7f;
    push.forceWidth = 0.2f;
    push.run(1600); // 100 updates
    auto y = push.written(Format::Plain, n);
    EXPECT_NEAR(y[14], 1e-4 * 100 * 101 / 2, 1e-5) << "x = F t (t + 1) / 2 at the centre";
    EXPECT_EQ(y[5], 0.f);
}

TEST(Scan, TrajectoryAndBadInput) {
    const int n = 16;
    auto s = shapeOf(n, restShape);
    Rig rig(ringModel(s, s, 0.01f), { { Quantity::Pos, Table::Shape, Read::Phase } }, Interp::Linear,
            tableKind(Quantity::Pos, Table::Shape));
    std::vector<float> reversed;
    for (int j = 0; j < n; ++j)
        reversed.push_back(float(n - 1 - j));
    EXPECT_TRUE(rig.scan.setTrajectory(reversed.data(), n, 1));
    rig.rate = 48000.f;
    rig.signals = { { -1.f } };
    rig.run(1);
    auto t = rig.written(Format::Plain, n);
    for (int j = 0; j < n; ++j) {
        EXPECT_EQ(t[j], rig.scan.network().position(0, n - 1 - j));
    }
    std::vector<float> bad = reversed;
    bad[3] = 99;
    bad[4] = NAN;
    bad[5] = 1.5f;
    EXPECT_FALSE(rig.scan.setTrajectory(bad.data(), n, 1)) << "invalid indices are refused (and reported)";
    // non-finite controls: ignored, the output stays finite
    rig.rate = NAN;
    rig.stiff = INFINITY;
    rig.mass = NAN;
    rig.damp = NAN;
    rig.centre = NAN;
    rig.force = NAN;
    rig.signals = { std::vector<float>(100, NAN) };
    auto y = rig.run(100)[0];
    for (float v : y) {
        ASSERT_TRUE(std::isfinite(v));
    }
    EXPECT_TRUE(rig.scan.isFinite());
    // configurations that cannot run
    Config c;
    mss::Error err;
    c.counts.masses = 1;
    EXPECT_FALSE(Scanner::check(c, err));
    c.counts.masses = 8;
    c.counts.links = 0;
    ScannerSpec len { Quantity::Length, Table::Shape, Read::Forward };
    c.numScanners = 1;
    c.scanners = &len;
    EXPECT_FALSE(Scanner::check(c, err)) << "link lengths of a model without links";
    EXPECT_NE(std::string(err.text()).find("links"), std::string::npos);
}

TEST(Scan, FftInverseMatchesADirectSum) {
    for (int n : { 16, 64, 512 }) {
        std::vector<float> mem(size_t(n) * 2 + 64);
        mss::Arena arena(mem.data(), mem.size() * sizeof(float));
        Fft fft;
        fft.carve(arena, n);
        fft.init();
        std::vector<float> re(n), im(n);
        for (int k = 0; k < n; ++k) {
            re[k] = float(std::sin(0.37 * k * k + 1));
            im[k] = float(std::cos(1.3 * k));
        }
        std::vector<std::complex<double>> direct(n);
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k)
                direct[j] += std::complex<double>(re[k], im[k]) * std::polar(1.0, 2 * mss::kPi * k * j / n);
        fft.inverse(re.data(), im.data());
        for (int j = 0; j < n; ++j) {
            EXPECT_NEAR(re[j], direct[j].real(), 1e-4 * n);
            EXPECT_NEAR(im[j], direct[j].imag(), 1e-4 * n);
        }
    }
}

// The samples of force input between two updates are counted in 64 bits: with updateRate 0
// for 12 hours at 48 kHz (here: the count started near INT32_MAX, mss_counters.hpp) the
// average still pushes the way the force does.
TEST(Scan, ForceAveragePastInt32Samples) {
    const int n = 21;
    std::vector<float> flat(n, 0.f);
    mss::counterStart() = std::int64_t(INT32_MAX) - 100; // what load() starts the count at
    Rig push(ringModel(flat, flat, 0.f), { { Quantity::Vel, Table::Shape, Read::Forward } }, Interp::Cubic,
             tableKind(Quantity::Vel, Table::Shape));
    mss::counterStart() = 0;
    push.rate = 0.f; // the model holds still while the force is summed
    push.force = 1.f;
    push.forcePos = 0.7f;
    push.forceWidth = 0.2f;
    push.run(200); // the count passes INT32_MAX
    push.rate = float(kSR);
    push.run(1); // its sample is summed too, then one update: the average force acts
    auto v = push.written(Format::Plain, n);
    const double average = 201.0 / (double(INT32_MAX) - 100.0 + 201.0);
    EXPECT_GT(v[14], 0.f) << "pushed the way the force points";
    EXPECT_NEAR(v[14], average, average * 1e-3) << "v = F / M after one step, at the force's centre";
}
