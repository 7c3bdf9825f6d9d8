// The conformance scenarios of docs/pmpd-scenarios.md (§S1 to §S12, the pmpd2d~ part of
// §S14), driven through the command layer with pmpd~ message names, against the analytic
// values and numbers given there; plus analytic checks of damping (S2, T60), of the
// normal modes of a longer string (S3 general formula) and of energy conservation with
// D = 0.
#include "test_helpers.hpp"

#include <algorithm>
#include <complex>
#include <random>

using mss_test::Channels;
using mss_test::maxAbsDiff;
using mss_test::Model;
using mss_test::releasedOscillator;

namespace {

constexpr double kPi = 3.14159265358979323846;

// S1's link K = 0.1 as the float the network holds; the analytic values use it exactly,
// so a 1e-9 parameter rounding does not eat into the 2e-6 tolerance over 512 samples.
const double kS1K = double(0.1f), kS2D = double(0.01f);
const double kS1Cos = 1 - kS1K / 2; // cos w = 1 - K/(2M) = 0.95

// 1 + a * shape: the oscillator of S1 around a rest position.
std::vector<double> offsetShape(double rest, double amp, double cosW, int n) {
    std::vector<double> y = releasedOscillator(cosW, n);
    for (double& v : y)
        v = rest + amp * v;
    return y;
}

// x_{n+1} = (2 - (K+D)/M) x_n - (1 - D/M) x_{n-1}, released at rest from x0 (§S2);
// y[n] = x_{n+1} (outlet sample n is after one update).
std::vector<double> dampedRecurrence(double K, double D, double M, double x0, int n) {
    std::vector<double> y(static_cast<std::size_t>(n));
    double prev = x0, cur = x0;
    for (int k = 0; k < n; ++k) {
        double next = (2 - (K + D) / M) * cur - (1 - D / M) * prev;
        prev = cur;
        cur = next;
        y[static_cast<std::size_t>(k)] = cur;
    }
    return y;
}

// ---- S1: harmonic oscillator ----

TEST(SpecScenarios, S1_HarmonicOscillator) {
    Model<1> m;
    m.msg("mass", { 0, 0 });
    m.msg("mass", { 1, 1 });
    m.msg("link", { 0, 1, 0.1f, 0 });
    m.msg("outPos", { 0, 1, 1 });
    std::vector<float> y = m.run(512)[0];
    EXPECT_NEAR(y[0], 0.9, 1e-6);
    EXPECT_NEAR(y[1], 0.71, 1e-6);
    EXPECT_NEAR(y[2], 0.449, 1e-6);
    EXPECT_NEAR(y[3], 0.14310, 1e-5);
    EXPECT_LT(maxAbsDiff(y, releasedOscillator(kS1Cos, 512)), 2e-6);
    float peak = *std::max_element(y.begin(), y.end());
    EXPECT_NEAR(peak, 1.012739, 1e-3); // 1/cos(w/2), reached to within the sampling of the peak
    EXPECT_LE(peak, 1.012739 + 2e-6);
}

// The design formulas of S1: f = SR acos(1 - K/(2M)) / 2pi and its inverse K = 4M sin^2(pi f/SR).
TEST(SpecScenarios, S1_FrequencyDesignFormula) {
    const double sr = 48000, M = 1000, f = 440;
    const double K = 4 * M * std::pow(std::sin(kPi * f / sr), 2);
    Model<1> m;
    m.msg("mass", { 0, 0 });
    m.msg("mass", { float(M), 1 });
    m.msg("link", { 0, 1, float(K), 0 });
    m.msg("outPos", { 0, 1, 1 });
    std::vector<float> y = m.run(48000)[0];
    // Count upward zero crossings over one second: 440 periods.
    int crossings = 0;
    for (std::size_t n = 1; n < y.size(); ++n)
        if (y[n - 1] < 0 && y[n] >= 0)
            ++crossings;
    EXPECT_NEAR(crossings, 440, 1);
    EXPECT_NEAR(sr * std::acos(1 - K / (2 * M)) / (2 * kPi), f, 1e-9);
}

// ---- S2: damped oscillator ----

TEST(SpecScenarios, S2_DampedOscillatorRecurrence) {
    Model<1> m;
    m.msg("mass", { 0, 0 });
    m.msg("mass", { 1, 1 });
    m.msg("link", { 0, 1, 0.1f, 0.01f });
    m.msg("outPos", { 0, 1, 1 });
    std::vector<float> y = m.run(512)[0];
    EXPECT_LT(maxAbsDiff(y, dampedRecurrence(kS1K, kS2D, 1, 1, 512)), 1e-6);

    // The recurrence itself is x_n = A r^n cos(wn + phi) with r = sqrt(1 - D/M) and
    // cos w = (2 - (K+D)/M) / (2r): check the closed form against it.
    const double r = std::sqrt(1 - kS2D), cosW = (2 - (kS1K + kS2D)) / (2 * r), w = std::acos(cosW);
    EXPECT_NEAR(r, 0.994987, 1e-6);
    std::vector<double> ref = dampedRecurrence(kS1K, kS2D, 1, 1, 512);
    // Fit A, phi to the release at rest, x_{-1} = x_0 = 1, with x_n = A r^n cos(wn + phi):
    // A cos(phi) = 1 and A r^-1 cos(phi - w) = 1 give tan(phi) = (r - cos w) / sin w.
    double phi = std::atan((r - std::cos(w)) / std::sin(w));
    double A = 1 / std::cos(phi);
    for (int n = 0; n < 512; ++n) {
        ASSERT_NEAR(ref[static_cast<std::size_t>(n)], A * std::pow(r, n + 1) * std::cos(w * (n + 1) + phi), 1e-9) << n;
    }
}

// T60 = 2 ln(1000) / (-ln(1 - D/M)) samples, measured from the decay of the peaks.
TEST(SpecScenarios, S2_T60Formula) {
    const float K = 0.1f, D = 0.01f;
    Model<1> m;
    m.msg("mass", { 0, 0 });
    m.msg("mass", { 1, 1 });
    m.msg("link", { 0, 1, K, D });
    m.msg("outPos", { 0, 1, 1 });
    std::vector<float> y = m.run(3000)[0];
    // Least-squares line through ln(peak) against the sample index.
    double sn = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t n = 1; n + 1 < y.size(); ++n)
        if (y[n] > 0 && y[n] > y[n - 1] && y[n] >= y[n + 1]) {
            double t = double(n), l = std::log(double(y[n]));
            sn += 1, sx += t, sy += l, sxx += t * t, sxy += t * l;
        }
    ASSERT_GT(sn, 50);
    double slope = (sn * sxy - sx * sy) / (sn * sxx - sx * sx);
    double t60Measured = std::log(1000.0) / -slope;
    double t60Formula = 2 * std::log(1000.0) / -std::log(1 - double(D) / 1);
    EXPECT_NEAR(t60Measured / t60Formula, 1.0, 0.01);
    EXPECT_NEAR(t60Formula, 13.8155 / double(D), 0.01 * t60Formula); // the ttod.pd approximation
}

// ---- S3: normal modes of a string ----

TEST(SpecScenarios, S3_TwoMassStringModes) {
    for (float sign : { 1.f, -1.f }) {
        Model<1> m(1, 2);
        m.msg("mass", { 0, 0 });
        m.msg("mass", { 1, 1 });
        m.msg("mass", { 1, sign });
        m.msg("mass", { 0, 0 });
        m.msg("link", { 0, 1, 0.2f, 0 });
        m.msg("link", { 1, 2, 0.2f, 0 });
        m.msg("link", { 2, 3, 0.2f, 0 });
        m.msg("outPos", { 0, 1, 1 });
        m.msg("outPos", { 1, 2, 1 });
        Channels out = m.run(512);
        const double K = double(0.2f); // the analytic model of the float parameter the network holds
        double cosW = sign > 0 ? 1 - K / 2 : 1 - 3 * K / 2;
        std::vector<double> shape = releasedOscillator(cosW, 512);
        EXPECT_LT(maxAbsDiff(out[0], shape), 2.2e-6) << "mode " << sign;
        for (double& v : shape)
            v *= sign;
        EXPECT_LT(maxAbsDiff(out[1], shape), 2.2e-6) << "mode " << sign;
    }
}

// A fixed-fixed string of N masses: mode k (x_j = sin(jk pi/(N+1))) oscillates with
// cos w = 1 - mu_k/2, mu_k = (4K/M) sin^2(k pi / (2(N+1))).
constexpr int kStringN = 8;
constexpr float kStringK = 0.3f;
constexpr double kStringM = 1.0;

double stringModeCos(int k) {
    double mu = 4 * double(kStringK) / kStringM * std::pow(std::sin(k * kPi / (2 * (kStringN + 1))), 2);
    return 1 - mu / 2;
}

void buildString(Model<1>& m, const std::vector<float>& x) {
    m.msg("mass", { 0, 0 });
    for (int j = 0; j < kStringN; ++j)
        m.msg("mass", { float(kStringM), x[static_cast<std::size_t>(j)] });
    m.msg("mass", { 0, 0 });
    for (int j = 0; j <= kStringN; ++j)
        m.msg("link", { float(j), float(j + 1), kStringK, 0 });
    for (int j = 0; j < kStringN; ++j)
        m.msg("outPos", { float(j), float(j + 1), 1 });
}

TEST(SpecScenarios, S3_GeneralStringModeFormula) {
    for (int k = 1; k <= kStringN; ++k) {
        std::vector<float> x;
        for (int j = 1; j <= kStringN; ++j)
            x.push_back(float(std::sin(j * k * kPi / (kStringN + 1))));
        Model<1> m(1, kStringN);
        buildString(m, x);
        Channels out = m.run(512);
        std::vector<double> shape = releasedOscillator(stringModeCos(k), 512);
        for (int j = 0; j < kStringN; ++j) {
            std::vector<double> expect = shape;
            for (double& v : expect)
                v *= x[static_cast<std::size_t>(j)];
            EXPECT_LT(maxAbsDiff(out[static_cast<std::size_t>(j)], expect), 6e-6) << "mode " << k << " mass " << j;
        }
    }
}

// In-place radix-2 FFT (size a power of two).
void fft(std::vector<std::complex<double>>& a) {
    const std::size_t n = a.size();
    for (std::size_t i = 1, j = 0; i < n; ++i) {
        std::size_t bit = n >> 1;
        for (; j & bit; bit >>= 1)
            j ^= bit;
        j ^= bit;
        if (i < j)
            std::swap(a[i], a[j]);
    }
    for (std::size_t len = 2; len <= n; len <<= 1) {
        std::complex<double> wl = std::polar(1.0, -2 * kPi / double(len));
        for (std::size_t i = 0; i < n; i += len) {
            std::complex<double> w = 1;
            for (std::size_t j = 0; j < len / 2; ++j) {
                std::complex<double> u = a[i + j], v = a[i + j + len / 2] * w;
                a[i + j] = u + v;
                a[i + j + len / 2] = u - v;
                w *= wl;
            }
        }
    }
}

// The mode frequencies of an 8-mass string, read from the spectrum of a long free run
// (one mass plucked, so every mode is present): the peaks must sit at acos(1 - mu_k/2).
TEST(SpecScenarios, S3_StringModeFrequenciesFromSpectrum) {
    const int n = 1 << 16;
    std::vector<float> x(kStringN, 0.f);
    x[0] = 1.f;
    Model<1> m(1, kStringN);
    buildString(m, x);
    std::vector<float> y = m.run(n)[0];

    std::vector<std::complex<double>> spec(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) // Hann window
        spec[static_cast<std::size_t>(i)] = double(y[static_cast<std::size_t>(i)]) * 0.5 * (1 - std::cos(2 * kPi * i / n));
    fft(spec);
    std::vector<double> mag(std::size_t(n / 2));
    for (int i = 0; i < n / 2; ++i)
        mag[static_cast<std::size_t>(i)] = std::log(std::abs(spec[static_cast<std::size_t>(i)]) + 1e-300);

    // The kStringN strongest local maxima, refined by a parabola through log magnitudes.
    std::vector<std::pair<double, double>> peaks; // (log magnitude, frequency in rad/sample)
    for (int i = 2; i < n / 2 - 1; ++i) {
        double a = mag[std::size_t(i - 1)], b = mag[static_cast<std::size_t>(i)], c = mag[std::size_t(i + 1)];
        if (b > a && b >= c) {
            double delta = 0.5 * (a - c) / (a - 2 * b + c);
            peaks.push_back({ b, 2 * kPi * (i + delta) / n });
        }
    }
    ASSERT_GE(peaks.size(), static_cast<std::size_t>(kStringN));
    std::sort(peaks.begin(), peaks.end(), [](auto& p, auto& q) { return p.first > q.first; });
    std::vector<double> found;
    for (int k = 0; k < kStringN; ++k)
        found.push_back(peaks[static_cast<std::size_t>(k)].second);
    std::sort(found.begin(), found.end());
    const double bin = 2 * kPi / n;
    for (int k = 1; k <= kStringN; ++k) {
        EXPECT_NEAR(found[std::size_t(k - 1)], std::acos(stringModeCos(k)), 0.1 * bin) << "mode " << k;
    }
}

// ---- S4: inPos pass-through, no latency ----

TEST(SpecScenarios, S4_InPosPassThrough) {
    Model<1> m;
    m.msg("mass", { 0, 0 });
    m.msg("inPos", { 0, 0, 2 });
    m.msg("outPos", { 0, 0, 1 });
    std::mt19937 rng(4);
    std::uniform_real_distribution<float> u(-1, 1);
    std::vector<float> in(256);
    for (float& v : in)
        v = u(rng);
    std::vector<float> y = m.run(256, { in })[0];
    for (std::size_t n = 0; n < in.size(); ++n) {
        ASSERT_EQ(y[n], 2 * in[n]) << n;
    }
}

// ---- S5: force impulse on a free mass ----

TEST(SpecScenarios, S5_ForceImpulse) {
    Model<1> m(1, 2);
    m.msg("mass", { 4, 0 });
    m.msg("inForce", { 0, 0, 1 });
    m.msg("outPos", { 0, 0, 1 });
    m.msg("outSpeed", { 1, 0, 1 });
    std::vector<float> impulse(100, 0.f);
    impulse[0] = 1;
    Channels out = m.run(100, { impulse });
    for (int n = 0; n < 100; ++n) {
        ASSERT_EQ(out[0][static_cast<std::size_t>(n)], (n + 1) / 4.f) << n;
        ASSERT_EQ(out[1][static_cast<std::size_t>(n)], 0.25f) << n;
    }
}

// ---- S6: oversampling ----

TEST(SpecScenarios, S6_Oversampling) {
    Model<1> m(1, 1, 3);
    m.msg("mass", { 0, 0 });
    m.msg("mass", { 1, 1 });
    m.msg("link", { 0, 1, 0.1f, 0 });
    m.msg("outPos", { 0, 1, 1 });
    std::vector<float> y = m.run(512)[0];
    std::vector<double> expect = releasedOscillator(kS1Cos, 512, 3);
    EXPECT_LT(maxAbsDiff(y, expect), 4.3e-6);
    // and it is not the unoversampled signal
    EXPECT_GT(maxAbsDiff(y, releasedOscillator(kS1Cos, 512)), 0.1);
}

// ---- S7: position bounds ----

TEST(SpecScenarios, S7_PositionBound) {
    for (float sign : { 1.f, -1.f }) {
        Model<1> m(1, 2);
        m.msg("mass", { 1, 0 });
        m.msg("inForce", { 0, 0, 1 });
        m.msg("outPos", { 0, 0, 1 });
        m.msg("outSpeed", { 1, 0, 1 });
        m.msg(sign > 0 ? "max" : "min", { 2 * sign });
        Channels out = m.run(10, { { 0.1f * sign } });
        const double pos[] = { 0.1, 0.3, 0.6, 1.0, 1.5, 2, 2, 2, 2, 2 };
        const double speed[] = { 0.1, 0.2, 0.3, 0.4, 0.5, 0.5, 0, 0, 0, 0 };
        for (int n = 0; n < 10; ++n) {
            EXPECT_NEAR(out[0][static_cast<std::size_t>(n)], sign * pos[n], 1e-6) << n;
            EXPECT_NEAR(out[1][static_cast<std::size_t>(n)], sign * speed[n], 1e-6) << n;
        }
    }
}

// 2D: only the axis that leaves the bounds is corrected (velocity = c - x_prev there).
TEST(SpecScenarios, S7_BoundOnOneAxisOnly2D) {
    Model<2> m(1, 4);
    m.msg("mass", { 1, 0, 0 });
    m.msg("inForceX", { 0, 0, 1 });
    m.msg("inForceY", { 0, 0, 1 });
    m.msg("maxX", { 2 });
    m.msg("outPosX", { 0, 0, 1 });
    m.msg("outPosY", { 1, 0, 1 });
    m.msg("outSpeedX", { 2, 0, 1 });
    m.msg("outSpeedY", { 3, 0, 1 });
    Channels out = m.run(10, { { 0.1f } });
    const double pos[] = { 0.1, 0.3, 0.6, 1.0, 1.5, 2, 2, 2, 2, 2 };
    const double speed[] = { 0.1, 0.2, 0.3, 0.4, 0.5, 0.5, 0, 0, 0, 0 };
    for (int n = 0; n < 10; ++n) {
        double freeY = 0.1 * (n + 1) * (n + 2) / 2;
        EXPECT_NEAR(out[0][static_cast<std::size_t>(n)], pos[n], 1e-6) << n;
        EXPECT_NEAR(out[2][static_cast<std::size_t>(n)], speed[n], 1e-6) << n;
        EXPECT_NEAR(out[1][static_cast<std::size_t>(n)], freeY, 1e-5) << n;
        EXPECT_NEAR(out[3][static_cast<std::size_t>(n)], 0.1 * (n + 1), 1e-6) << n;
    }
}

// ---- S8: quirk Q-A1, the clamp gives fixed masses a velocity ----

TEST(SpecScenarios, S8_FixedMassOutsideBounds) {
    Model<1> m(1, 2);
    m.msg("mass", { 0, 5 });
    m.msg("max", { 3 });
    m.msg("outPos", { 0, 0, 1 });
    m.msg("outSpeed", { 1, 0, 1 });
    Channels out = m.run(6);
    const float pos[] = { 3, 1, -1, -3, -5, -7 };
    for (int n = 0; n < 6; ++n) {
        EXPECT_EQ(out[0][static_cast<std::size_t>(n)], pos[n]) << n;
        EXPECT_EQ(out[1][static_cast<std::size_t>(n)], -2.f) << n;
    }
}

TEST(SpecScenarios, S8_InPosDrivenBeyondBound) {
    Model<1> m;
    m.msg("mass", { 0, 0 });
    m.msg("inPos", { 0, 0, 1 });
    m.msg("outPos", { 0, 0, 1 });
    m.msg("max", { 3 });
    std::vector<float> in(8, 0.f);
    in[2] = 5;
    std::vector<float> y = m.run(8, { in })[0];
    const float expect[] = { 0, 0, 3, -2, -2, -2, -2, -2 };
    for (int n = 0; n < 8; ++n) {
        EXPECT_EQ(y[static_cast<std::size_t>(n)], expect[n]) << n;
    }
}

// ---- S9: a float adds a force to every mass (pmpd~ only) ----

TEST(SpecScenarios, S9_FloatMessage) {
    Model<1> m(1, 2);
    m.msg("mass", { 2, 0 });
    m.msg("mass", { 1, 0 });
    m.msg("outPos", { 0, 1, 1 });
    m.msg("outPos", { 1, 0, 1 });
    m.msg("float", { 0.5f });
    Channels out = m.run(6);
    for (int n = 0; n < 6; ++n) {
        EXPECT_EQ(out[0][static_cast<std::size_t>(n)], 0.5f * (n + 1)) << n;
        EXPECT_EQ(out[1][static_cast<std::size_t>(n)], 0.25f * (n + 1)) << n;
    }
}

// ---- S10: 1D NLlink rest offset, gate, cubic ----

TEST(SpecScenarios, S10_NLlinkRestOffset) {
    Model<1> m;
    m.msg("mass", { 0, 0 });
    m.msg("mass", { 1, 1.5f });
    m.msg("NLlink", { 0, 1, 0.1f, 0, 1, -1 });
    m.msg("outPos", { 0, 1, 1 });
    std::vector<float> y = m.run(512)[0];
    EXPECT_LT(maxAbsDiff(y, offsetShape(1, 0.5, kS1Cos, 512)), 2e-6);
}

TEST(SpecScenarios, S10_NLlinkGateOnDeformation) {
    // deformation -2 outside (-1, 1): no force at all
    Model<1> m;
    m.msg("mass", { 0, 0 });
    m.msg("mass", { 1, 2 });
    m.msg("NLlink", { 0, 1, 0.1f, 0, 1, 0, -1, 1 });
    m.msg("outPos", { 0, 1, 1 });
    Channels still = m.run(100);
    for (float v : still[0]) {
        ASSERT_EQ(v, 2.f);
    }

    // the gate is strict: deformation exactly -1 gives no force, -0.999 does
    Model<1> edge(1, 2);
    edge.msg("mass", { 0, 0 });
    edge.msg("mass", { 1, 1 });
    edge.msg("mass", { 1, 0.999f });
    edge.msg("NLlink", { 0, 1, 0.1f, 0, 1, 0, -1, 1 });
    edge.msg("NLlink", { 0, 2, 0.1f, 0, 1, 0, -1, 1 });
    edge.msg("outPos", { 0, 1, 1 });
    edge.msg("outPos", { 1, 2, 1 });
    Channels out = edge.run(2);
    EXPECT_EQ(out[0][0], 1.f);
    EXPECT_LT(out[1][0], 0.999f);
}

TEST(SpecScenarios, S10_NLlinkCubic) {
    Model<1> m;
    m.msg("mass", { 0, 0 });
    m.msg("mass", { 1, 0.5f });
    m.msg("NLlink", { 0, 1, 2, 0, 3 });
    m.msg("outPos", { 0, 1, 1 });
    std::vector<float> y = m.run(3)[0];
    EXPECT_NEAR(y[0], 0.25, 1e-7);
    EXPECT_NEAR(y[1], -0.03125, 1e-7);
    EXPECT_NEAR(y[2], -0.312439, 1e-6);
}

// ---- S11: 2D/3D reduce to 1D ----

TEST(SpecScenarios, S11_2DReducesTo1D) {
    Model<2> m(1, 2);
    m.msg("mass", { 0, 0, 0 });
    m.msg("mass", { 1, 1, 0 });
    m.msg("link", { 0, 1, 0.1f, 0, 0 });
    m.msg("outPosX", { 0, 1, 1 });
    m.msg("outPosY", { 1, 1, 1 });
    Channels out = m.run(512);
    EXPECT_LT(maxAbsDiff(out[0], releasedOscillator(kS1Cos, 512)), 2e-6);
    for (float v : out[1]) {
        ASSERT_EQ(v, 0.f);
    }
}

TEST(SpecScenarios, S11_2DRestLength) {
    Model<2> m(1, 2);
    m.msg("mass", { 0, 0, 0 });
    m.msg("mass", { 1, 1.5f, 0 });
    m.msg("link", { 0, 1, 0.1f, 0, 1 });
    m.msg("outPosX", { 0, 1, 1 });
    m.msg("outPosY", { 1, 1, 1 });
    Channels out = m.run(512);
    EXPECT_LT(maxAbsDiff(out[0], offsetShape(1, 0.5, kS1Cos, 512)), 2e-6);
    for (float v : out[1]) {
        ASSERT_EQ(v, 0.f);
    }
}

TEST(SpecScenarios, S11_3DRestLengthAlongZ) {
    Model<3> m(1, 3);
    m.msg("mass", { 0, 0, 0, 0 });
    m.msg("mass", { 1, 0, 0, 1.5f });
    m.msg("link", { 0, 1, 0.1f, 0, 1 });
    m.msg("outPosX", { 0, 1, 1 });
    m.msg("outPosY", { 1, 1, 1 });
    m.msg("outPosZ", { 2, 1, 1 });
    Channels out = m.run(512);
    EXPECT_LT(maxAbsDiff(out[2], offsetShape(1, 0.5, kS1Cos, 512)), 2e-6);
    for (int axis = 0; axis < 2; ++axis)
        for (float v : out[static_cast<std::size_t>(axis)]) {
            ASSERT_EQ(v, 0.f);
        }
}

// Along a diagonal the distance follows the same 1D motion and the direction holds.
TEST(SpecScenarios, S11_3DRestLengthDiagonal) {
    const float ux = 0.48f, uy = 0.6f, uz = 0.64f; // |u| = 1
    Model<3> m(1, 3);
    m.msg("mass", { 0, 0, 0, 0 });
    m.msg("mass", { 1, 1.5f * ux, 1.5f * uy, 1.5f * uz });
    m.msg("link", { 0, 1, 0.1f, 0, 1 });
    m.msg("outPosX", { 0, 1, 1 });
    m.msg("outPosY", { 1, 1, 1 });
    m.msg("outPosZ", { 2, 1, 1 });
    Channels out = m.run(512);
    std::vector<double> expect = offsetShape(1, 0.5, kS1Cos, 512);
    for (std::size_t n = 0; n < 512; ++n) {
        double x = out[0][n], y = out[1][n], z = out[2][n];
        double r = std::sqrt(x * x + y * y + z * z);
        ASSERT_NEAR(r, expect[n], 5e-6) << n;
        // the direction is not restored (no transverse stiffness at L < L0): rounding drifts it slowly
        ASSERT_NEAR(x / r, ux, 1e-4) << n;
        ASSERT_NEAR(y / r, uy, 1e-4) << n;
    }
}

// Length-rate damping: the radial motion follows the S2 recurrence.
TEST(SpecScenarios, S11_LengthRateDamping2DAnd3D) {
    std::vector<double> expect = dampedRecurrence(kS1K, kS2D, 1, 0.5, 512);
    for (double& v : expect)
        v += 1;
    Model<2> m2(1, 1);
    m2.msg("mass", { 0, 0, 0 });
    m2.msg("mass", { 1, 1.5f, 0 });
    m2.msg("link", { 0, 1, 0.1f, 0.01f, 1 });
    m2.msg("outPosX", { 0, 1, 1 });
    EXPECT_LT(maxAbsDiff(m2.run(512)[0], expect), 1e-6);

    Model<3> m3(1, 1);
    m3.msg("mass", { 0, 0, 0, 0 });
    m3.msg("mass", { 1, 0, 0, 1.5f });
    m3.msg("link", { 0, 1, 0.1f, 0.01f, 1 });
    m3.msg("outPosZ", { 0, 1, 1 });
    EXPECT_LT(maxAbsDiff(m3.run(512)[0], expect), 1e-6);

    // 1D: pmpd~ damps on the velocity difference, which is the same recurrence
    Model<1> m1;
    m1.msg("mass", { 0, 0 });
    m1.msg("mass", { 1, 0.5f });
    m1.msg("link", { 0, 1, 0.1f, 0.01f });
    m1.msg("outPos", { 0, 1, 1 });
    std::vector<double> expect1 = dampedRecurrence(kS1K, kS2D, 1, 0.5, 512);
    EXPECT_LT(maxAbsDiff(m1.run(512)[0], expect1), 1e-6);
}

// ---- S12: the damper couples an inPos-driven mass in 2D but not in 1D ----

std::vector<float> slowSine(int n) {
    std::vector<float> u(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k)
        u[static_cast<std::size_t>(k)] = float(std::sin(0.05 * k));
    return u;
}

TEST(SpecScenarios, S12_DamperCoupling1DNeverMoves) {
    Model<1> m;
    m.msg("mass", { 0, 0 });
    m.msg("mass", { 1, 1 });
    m.msg("link", { 0, 1, 0, 0.1f });
    m.msg("inPos", { 0, 0, 1 });
    m.msg("outPos", { 0, 1, 1 });
    Channels out = m.run(1000, { slowSine(1000) });
    for (float v : out[0]) {
        ASSERT_EQ(v, 1.f);
    }
}

TEST(SpecScenarios, S12_DamperCoupling2D) {
    Model<2> m;
    m.msg("mass", { 0, 0, 0 });
    m.msg("mass", { 1, 1, 0 });
    m.msg("link", { 0, 1, 0, 0.1f, 0 });
    m.msg("inPosX", { 0, 0, 1 });
    m.msg("outPosX", { 0, 1, 1 });
    std::vector<float> y = m.run(4, { slowSine(4) })[0];
    EXPECT_NEAR(y[0], 1.0, 1e-6);
    EXPECT_NEAR(y[1], 1.004998, 1e-6);
    EXPECT_NEAR(y[2], 1.014482, 1e-6);
    EXPECT_NEAR(y[3], 1.027977, 1e-6);
}

// ---- S14 (pmpd2d~ part): DEnv with an offset, terminal speed = offset ----

TEST(SpecScenarios, S14_DEnvOffset2D) {
    Model<2> m;
    m.msg("mass", { 1, 0, 0, 0.1f });
    m.msg("setDEnvOffset", { 0, 0.5f });
    m.msg("forceX", { 0, 1 });
    m.msg("outSpeedX", { 0, 0, 1 });
    std::vector<float> y = m.run(2000)[0];
    EXPECT_NEAR(y[0], 1, 1e-7);
    EXPECT_NEAR(y[1], 0.95, 1e-6);
    EXPECT_NEAR(y[2], 0.905, 1e-6);
    EXPECT_NEAR(y[3], 0.8645, 1e-6);
    for (int n = 1; n < 2000; ++n) { // v_{n+1} - 0.5 = 0.9 (v_n - 0.5)
        ASSERT_NEAR(y[static_cast<std::size_t>(n)], 0.5 + 0.5 * std::pow(0.9, n), 1e-6) << n;
    }
    EXPECT_NEAR(y.back(), 0.5, 1e-6);
}

// Same in 3D along a diagonal, read through the speed norm (`outSpeed`).
TEST(SpecScenarios, S14_DEnvOffset3DNorm) {
    Model<3> m(1, 2);
    m.msg("mass", { 1, 0, 0, 0, 0.1f });
    m.msg("setDEnvOffset", { 0, 0.5f });
    m.msg("forceX", { 0, 0.6f });
    m.msg("forceZ", { 0, 0.8f });
    m.msg("outSpeed", { 0, 0, 1 });
    m.msg("outSpeedY", { 1, 0, 1 });
    Channels out = m.run(200);
    for (int n = 0; n < 200; ++n) {
        ASSERT_NEAR(out[0][static_cast<std::size_t>(n)], 0.5 + 0.5 * std::pow(0.9, n), 2e-6) << n;
        ASSERT_EQ(out[1][static_cast<std::size_t>(n)], 0.f);
    }
}

// ---- energy conservation with D = 0 (symplectic Euler: oscillates, no drift) ----

// A jittered, triangulated lattice (2D 4x3, 3D 4x3x2) with random masses, stiffnesses
// and rest lengths (so it starts with potential energy), two corners fixed, D = 0.
// Random but rigid: a random graph folds, links pass through L = 0 where the potential
// 0.5 K (|L| - L0)^2 has a kink, and no integrator conserves energy across kinks.
template <int Dim> struct EnergyNetwork {
    struct Spring {
        int a, b;
        double K, L0;
    };
    Model<Dim> model { 1, 1, 1, mss_test::makeCapacity(64, 256) };
    std::vector<double> mass;
    std::vector<Spring> springs;

    explicit EnergyNetwork(unsigned seed) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<float> jitter(-0.15f, 0.15f), mDist(1, 2), kDist(0.005f, 0.02f),
            stretch(0.95f, 1.05f);
        const int nx = 4, ny = 3, nz = Dim == 3 ? 2 : 1;
        auto id = [&](int i, int j, int k) { return (k * ny + j) * nx + i; };
        for (int k = 0; k < nz; ++k)
            for (int j = 0; j < ny; ++j)
                for (int i = 0; i < nx; ++i) {
                    bool anchor = id(i, j, k) == 0 || id(i, j, k) == nx * ny * nz - 1;
                    float M = anchor ? 0.f : mDist(rng);
                    std::vector<float> args { M, i + jitter(rng), j + jitter(rng) };
                    if (Dim == 3)
                        args.push_back(k + jitter(rng));
                    model.msg("mass", args);
                    mass.push_back(M);
                }
        for (int k = 0; k < nz; ++k)
            for (int j = 0; j < ny; ++j)
                for (int i = 0; i < nx; ++i) {
                    std::vector<int> next;
                    if (i + 1 < nx)
                        next.push_back(id(i + 1, j, k));
                    if (j + 1 < ny)
                        next.push_back(id(i, j + 1, k));
                    if (i + 1 < nx && j + 1 < ny)
                        next.push_back(id(i + 1, j + 1, k));
                    if (i > 0 && j + 1 < ny)
                        next.push_back(id(i - 1, j + 1, k));
                    if (k + 1 < nz) {
                        next.push_back(id(i, j, k + 1));
                        if (i + 1 < nx)
                            next.push_back(id(i + 1, j, k + 1));
                        if (j + 1 < ny)
                            next.push_back(id(i, j + 1, k + 1));
                    }
                    int a = id(i, j, k);
                    for (int b : next) {
                        float K = kDist(rng), L0 = model.net.currentLength(a, b) * stretch(rng);
                        model.msg("link", { float(a), float(b), K, 0, L0 });
                        springs.push_back({ a, b, K, L0 });
                    }
                }
    }

    double length(const Spring& s) const {
        double q = 0;
        for (int a = 0; a < Dim; ++a) {
            double d = double(model.net.position(a, s.b)) - model.net.position(a, s.a);
            q += d * d;
        }
        return std::sqrt(q);
    }

    // Kinetic energy from the stored velocities plus 0.5 K (L - L0)^2 per link.
    double energy() const {
        double e = 0;
        for (int i = 0; i < int(mass.size()); ++i)
            for (int a = 0; a < Dim; ++a)
                e += 0.5 * mass[static_cast<std::size_t>(i)] * double(model.net.velocity(a, i)) * model.net.velocity(a, i);
        for (const Spring& s : springs) {
            double stretchL = length(s) - s.L0;
            e += 0.5 * s.K * stretchL * stretchL;
        }
        return e;
    }

    double shortestLink() const {
        double m = 1e30;
        for (const Spring& s : springs)
            m = std::min(m, length(s));
        return m;
    }
};

// The energy of symplectic Euler oscillates (the stored velocity is a half-step one) but
// does not drift: compare the means over the first and last 10% of 200000 steps. Over
// these seeds the difference stays below 3e-4; an explicit-Euler update grows it by
// orders of magnitude, any damping shrinks it by orders of magnitude.
template <int Dim> void checkNoEnergyDrift(unsigned seed) {
    EnergyNetwork<Dim> w(seed);
    const int steps = 200000, window = steps / 10;
    const float zero = 0.f;
    mss::Signal in { &zero, 0 };
    double first = 0, last = 0, e0 = w.energy(), shortest = 1e30;
    for (int s = 0; s < steps; ++s) {
        w.model.net.process(&in, nullptr, 0, nullptr, 0, 1, 1);
        double e = w.energy();
        if (s < window)
            first += e;
        else if (s >= steps - window)
            last += e;
        if (s % 1000 == 0)
            shortest = std::min(shortest, w.shortestLink());
    }
    first /= window;
    last /= window;
    ASSERT_TRUE(w.model.net.isFinite());
    EXPECT_GT(e0, 1e-5) << "the network starts with energy";
    EXPECT_GT(shortest, 0.2) << "the lattice folded: the test would measure kinks, not the integrator";
    EXPECT_LT(std::fabs(last - first) / first, 1e-3) << Dim << "D seed " << seed << ": " << first << " -> " << last;
}

TEST(SpecScenarios, EnergyConservation2D) {
    for (unsigned seed : { 1u, 2u })
        checkNoEnergyDrift<2>(seed);
}

TEST(SpecScenarios, EnergyConservation3D) {
    for (unsigned seed : { 1u, 2u })
        checkNoEnergyDrift<3>(seed);
}

} // namespace
