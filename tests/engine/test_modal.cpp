// Modal synthesis (mss_modal.hpp) against analytic references computed here: the
// eigenfrequencies of a fixed-fixed chain (1D, and a 2D chain under tension: its
// transverse and longitudinal families), the exact pluck response as a sum of modes,
// the step response of a damped oscillator, truncation by frequency and by coupling,
// and refusals of what is not linear.
#include "model_packer.hpp"
#include "mss_modal.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRate = 48000.0;

// n mobile masses (M = 1) between fixed ends, links K (D), spacing 1 on the x axis
// (rest length L0 in 2D); output: position of mass `pick` (axis `axis`).
mss_test::Packer chain(int dim, int n, float K, float D, float L0, int pick, int axis, std::vector<float> x0 = {}) {
    mss_test::Packer p;
    p.dim = dim;
    p.inlets = 1;
    p.outlets = 1;
    p.mass(0.f, { 0.f, 0.f, 0.f }, {}, {}, 0.f, 0.f);
    for (int i = 1; i <= n; ++i) {
        float y = x0.empty() ? 0.f : x0[std::size_t(i - 1)];
        if (dim == 1)
            p.mass(1.f, { y }, {}, {}, 0.f, 0.f);
        else
            p.mass(1.f, { float(i), y, 0.f }, {}, {}, 0.f, 0.f);
    }
    p.mass(0.f, { dim == 1 ? 0.f : float(n + 1), 0.f, 0.f }, {}, {}, 0.f, 0.f);
    for (int i = 0; i <= n; ++i)
        p.links.push_back({ float(i), float(i + 1), K, D, dim == 1 ? 0.f : L0, dim == 1 ? 0.f : 1.f });
    p.ins.push_back({ 1.f, float(axis), 0.f, float(pick), 1.f });
    p.outs.push_back({ 0.f, float(axis), 0.f, float(pick), 1.f });
    return p;
}

std::vector<float> modesOf(const std::vector<float>& model, mss::modal::Options opt, mss::modal::Summary& sum) {
    std::vector<float> out;
    mss::Error err;
    EXPECT_TRUE(mss::modal::computeModes(model.data(), long(model.size()), opt, out, sum, err)) << err.text();
    return out;
}

std::vector<double> hzOf(const std::vector<float>& modes) {
    mss::modal::ModesHeader h;
    mss::Error err;
    EXPECT_TRUE(mss::modal::readModesHeader(modes.data(), long(modes.size()), h, err)) << err.text();
    std::vector<double> hz;
    const int ms = mss::modal::modeSize(h.inlets, h.outlets);
    for (int k = 0; k < h.modes; ++k)
        hz.push_back(modes[std::size_t(mss::modal::kHeaderSize + h.outlets + k * ms + ms - 1)]);
    return hz;
}

// Runs the bank; inputs: one inlet holding `force` every sample.
std::vector<double> synth(const std::vector<float>& modes, int nSamples, float force = 0.f) {
    mss::modal::ModesHeader h;
    mss::Error err;
    EXPECT_TRUE(mss::modal::readModesHeader(modes.data(), long(modes.size()), h, err));
    std::vector<char> mem(mss::modal::ModalBank::bytesNeeded(h));
    mss::modal::ModalBank bank;
    EXPECT_TRUE(bank.init(mem.data(), mem.size(), modes.data(), h));
    std::vector<float> out(1);
    float* outs[1] = { out.data() };
    mss::Signal in[1] = { { &force, 0 } };
    std::vector<double> y;
    for (int s = 0; s < nSamples; ++s) {
        bank.process(in, outs, 1);
        y.push_back(out[0]);
    }
    return y;
}

} // namespace

TEST(Modal, ChainFrequenciesAreAnalytic) {
    const int n = 16;
    const double K = 0.25;
    mss::modal::Summary sum;
    std::vector<float> modes = modesOf(chain(1, n, float(K), 0.f, 0.f, 3, 0).pack(), {}, sum);
    std::vector<double> hz = hzOf(modes);
    ASSERT_EQ(sum.total, n);
    ASSERT_EQ(int(hz.size()), n) << "a pickup at mass 3 of 16 couples to every mode";
    for (int j = 1; j <= n; ++j) {
        double exact = 2 * std::sqrt(K) * std::sin(j * kPi / (2.0 * (n + 1))) * kRate / (2 * kPi);
        EXPECT_NEAR(hz[std::size_t(j - 1)], exact, 1e-6 * exact) << "mode " << j;
    }
}

// A 2D chain under tension (L0 = 0.5 at spacing 1): transverse modes from the tension
// T = K (1 - L0) over the length, longitudinal ones from K.
TEST(Modal, TensionedChainHasBothFamilies2D) {
    const int n = 8;
    const double K = 0.1, T = K * 0.5;
    mss_test::Packer p = chain(2, n, float(K), 0.f, 0.5f, 2, 1);
    p.outs.push_back({ 0.f, 0.f, 0.f, 2.f, 1.f }); // and the x position, with an x force
    p.ins.push_back({ 1.f, 0.f, 0.f, 2.f, 1.f });
    p.outlets = 2;
    mss::modal::Summary sum;
    std::vector<double> hz = hzOf(modesOf(p.pack(), {}, sum));
    std::vector<double> exact;
    for (int j = 1; j <= n; ++j)
        for (double k : { K, T })
            exact.push_back(2 * std::sqrt(k) * std::sin(j * kPi / (2.0 * (n + 1))) * kRate / (2 * kPi));
    std::sort(exact.begin(), exact.end());
    ASSERT_EQ(hz.size(), exact.size());
    for (std::size_t k = 0; k < hz.size(); ++k)
        EXPECT_NEAR(hz[k], exact[k], 1e-6 * exact[k]) << k;
}

// The pluck response is the sum of the analytic modes, sample for sample, for a second.
TEST(Modal, PluckIsTheExactModalSum) {
    const int n = 12;
    const double K = double(0.2f); // the model holds floats
    std::vector<float> x0;
    for (int i = 1; i <= n; ++i)
        x0.push_back(float(i <= 4 ? i / 4.0 : (n + 1 - i) / double(n - 3)) * 0.1f);
    const int pick = 5;
    mss::modal::Summary sum;
    std::vector<double> y = synth(modesOf(chain(1, n, float(K), 0.f, 0.f, pick, 0, x0).pack(), {}, sum), 48000);
    double maxErr = 0;
    for (int s = 1; s <= 48000; ++s) {
        double q = 0;
        for (int j = 1; j <= n; ++j) {
            double a = 0, norm = 2.0 / (n + 1);
            for (int i = 1; i <= n; ++i)
                a += std::sin(j * i * kPi / (n + 1)) * double(x0[std::size_t(i - 1)]);
            double w = 2 * std::sqrt(K) * std::sin(j * kPi / (2.0 * (n + 1)));
            q += norm * a * std::sin(j * pick * kPi / (n + 1)) * std::cos(w * s);
        }
        maxErr = std::max(maxErr, std::fabs(y[std::size_t(s - 1)] - q));
    }
    EXPECT_LT(maxErr, 1e-6);
}

// A damped oscillator under a constant force F from t = 0 (held over each sample):
// x(t) = F/K (1 - e^(-zeta t) (cos wd t + zeta/wd sin wd t)), with 2 steps per sample.
TEST(Modal, DampedStepResponse) {
    const double K = 0.01, D = 0.002, F = 0.5;
    mss_test::Packer p;
    p.inlets = 1;
    p.outlets = 1;
    p.mass(0.f, { 0.f }, {}, {}, 0.f, 0.f);
    p.mass(1.f, { 0.f }, {}, {}, 0.f, 0.f);
    p.links.push_back({ 1.f, 0.f, float(K), float(D), 0.f, 0.f });
    p.ins.push_back({ 1.f, 0.f, 0.f, 1.f, 1.f });
    p.outs.push_back({ 0.f, 0.f, 0.f, 1.f, 1.f });
    mss::modal::Options opt;
    opt.stepsPerSample = 2;
    mss::modal::Summary sum;
    std::vector<double> y = synth(modesOf(p.pack(), opt, sum), 3000, float(F));
    const double zeta = double(float(D)) / 2, wd = std::sqrt(double(float(K)) - zeta * zeta);
    for (int s : { 10, 100, 1000, 2999 }) {
        double t = 2.0 * (s + 1);
        double exact = F / double(float(K)) * (1 - std::exp(-zeta * t) * (std::cos(wd * t) + zeta / wd * std::sin(wd * t)));
        EXPECT_NEAR(y[std::size_t(s)], exact, 1e-4 * F / K) << "sample " << s;
    }
}

TEST(Modal, TruncationByFrequencyAndCoupling) {
    const int n = 15;
    const double K = 0.25;
    // A pickup (and input) at the centre does not couple to the even (antisymmetric) modes.
    mss::modal::Summary sum;
    modesOf(chain(1, n, float(K), 0.f, 0.f, 8, 0).pack(), {}, sum);
    EXPECT_EQ(sum.total, n);
    EXPECT_EQ(sum.kept, 8) << "the 8 odd modes";
    // Above 2 kHz dropped: count the analytic modes below.
    mss::modal::Options opt;
    opt.maxHz = 4000;
    std::vector<double> hz = hzOf(modesOf(chain(1, n, float(K), 0.f, 0.f, 3, 0).pack(), opt, sum));
    int below = 0;
    for (int j = 1; j <= n; ++j)
        below += 2 * std::sqrt(K) * std::sin(j * kPi / (2.0 * (n + 1))) * kRate / (2 * kPi) <= 4000;
    EXPECT_EQ(int(hz.size()), below);
    EXPECT_GT(below, 2);
    EXPECT_LT(below, n);
    // A coupling threshold keeps the strongest modes only, fewer as it rises.
    opt.maxHz = 0;
    int last = n + 1;
    for (double db : { -200.0, -30.0, -10.0, -1.0 }) {
        opt.minDb = db;
        modesOf(chain(1, n, float(K), 0.f, 0.f, 3, 0).pack(), opt, sum);
        EXPECT_LE(sum.kept, last) << db;
        EXPECT_GE(sum.kept, 1) << db;
        last = sum.kept;
    }
    EXPECT_LT(last, n);
}

TEST(Modal, RefusesWhatIsNotLinear) {
    mss::modal::Options opt;
    mss::modal::Summary sum;
    std::vector<float> out;
    mss::Error err;
    mss_test::Packer p = chain(1, 4, 0.1f, 0.f, 0.f, 2, 0);
    p.ins[0][0] = 0.f; // a position input
    std::vector<float> model = p.pack();
    EXPECT_FALSE(mss::modal::computeModes(model.data(), long(model.size()), opt, out, sum, err));
    EXPECT_NE(std::string(err.text()).find("force inputs"), std::string::npos) << err.text();
    mss_test::Packer free1 = chain(1, 4, 0.1f, 0.f, 0.f, 2, 0);
    free1.masses[0][0] = 1.f; // no fixed mass: the chain floats
    free1.masses.back()[0] = 1.f;
    model = free1.pack();
    EXPECT_FALSE(mss::modal::computeModes(model.data(), long(model.size()), opt, out, sum, err));
    EXPECT_NE(std::string(err.text()).find("freely"), std::string::npos) << err.text();
    std::vector<float> junk(20, 1.f);
    EXPECT_FALSE(mss::modal::computeModes(junk.data(), long(junk.size()), opt, out, sum, err));
    mss::modal::ModesHeader h;
    EXPECT_FALSE(mss::modal::readModesHeader(junk.data(), long(junk.size()), h, err));
}

// The size cap (the decomposition's time grows as the cube of the mobile degrees of
// freedom): refused before any matrix is made, with the count and the cap in the message;
// a raised cap (or none) decomposes the same model, and a 2D model counts two per mass.
TEST(Modal, RefusesModelsBeyondTheSizeCap) {
    mss::modal::Options opt;
    mss::modal::Summary sum;
    std::vector<float> out;
    mss::Error err;
    std::vector<float> model = chain(1, mss::modal::kDefaultMaxDofs + 1, 0.1f, 0.f, 0.f, 2, 0).pack();
    EXPECT_FALSE(mss::modal::computeModes(model.data(), long(model.size()), opt, out, sum, err));
    const std::string expected = "the model has " + std::to_string(mss::modal::kDefaultMaxDofs + 1)
        + " mobile degrees of freedom; the cap is " + std::to_string(mss::modal::kDefaultMaxDofs);
    EXPECT_NE(std::string(err.text()).find(expected), std::string::npos) << err.text();
    model = chain(2, 6, 0.1f, 0.f, 0.5f, 2, 1).pack(); // 6 masses x 2 axes
    opt.maxDofs = 11;
    EXPECT_FALSE(mss::modal::computeModes(model.data(), long(model.size()), opt, out, sum, err));
    EXPECT_NE(std::string(err.text()).find("has 12 mobile degrees of freedom; the cap is 11"), std::string::npos)
        << err.text();
    opt.maxDofs = 12;
    EXPECT_TRUE(mss::modal::computeModes(model.data(), long(model.size()), opt, out, sum, err)) << err.text();
    EXPECT_EQ(sum.total, 12); // 12 oscillating modes of 12 degrees of freedom
    opt.maxDofs = 0; // no cap
    EXPECT_TRUE(mss::modal::computeModes(model.data(), long(model.size()), opt, out, sum, err)) << err.text();
}
