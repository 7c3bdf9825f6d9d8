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
#include <complex>
#include <string>
#include <utility>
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

// Runs the bank; inputs: every inlet holding `force` every sample; the outlets' samples, interleaved.
std::vector<double> synth(const std::vector<float>& modes, int nSamples, float force = 0.f) {
    mss::modal::ModesHeader h;
    mss::Error err;
    EXPECT_TRUE(mss::modal::readModesHeader(modes.data(), long(modes.size()), h, err));
    std::vector<char> mem(mss::modal::ModalBank::bytesNeeded(h));
    mss::modal::ModalBank bank;
    EXPECT_TRUE(bank.init(mem.data(), mem.size(), modes.data(), h));
    std::vector<float> out(std::size_t(std::max(h.outlets, 1)));
    std::vector<float*> outs;
    for (float& o : out)
        outs.push_back(&o);
    std::vector<mss::Signal> in(std::size_t(std::max(h.inlets, 1)), mss::Signal { &force, 0 });
    std::vector<double> y;
    for (int s = 0; s < nSamples; ++s) {
        bank.process(in.data(), outs.data(), 1);
        for (int o = 0; o < h.outlets; ++o)
            y.push_back(out[std::size_t(o)]);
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
    for (std::size_t k = 0; k < hz.size(); ++k) {
        EXPECT_NEAR(hz[k], exact[k], 1e-6 * exact[k]) << k;
    }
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

// The size caps (the decompositions' time grows as the cube of the mobile degrees of
// freedom): beyond the classical cap, refused before any matrix is made, with the count
// and the cap in the message; between the two caps, a model is decomposed if its damping
// is classical, refused with the general cap otherwise; one cap set (MSSModes's maxDofs)
// is the cap for both, a 2D model counts two per mass, and 0 is no cap.
TEST(Modal, RefusesModelsBeyondTheSizeCap) {
    using mss::modal::kDefaultMaxDofs;
    using mss::modal::kDefaultMaxDofsGeneral;
    static_assert(kDefaultMaxDofsGeneral < kDefaultMaxDofs, "the classical path's cap is the larger");
    mss::modal::Options opt;
    mss::modal::Summary sum;
    std::vector<float> out;
    mss::Error err;
    std::vector<float> model = chain(1, kDefaultMaxDofs + 1, 0.1f, 0.001f, 0.f, 2, 0).pack();
    EXPECT_FALSE(mss::modal::computeModes(model.data(), long(model.size()), opt, out, sum, err));
    std::string expected = "the model has " + std::to_string(kDefaultMaxDofs + 1)
        + " mobile degrees of freedom; the cap is " + std::to_string(kDefaultMaxDofs) + " (";
    EXPECT_NE(std::string(err.text()).find(expected), std::string::npos) << err.text();
    const int between = kDefaultMaxDofsGeneral + 1;
    model = chain(1, between, 0.1f, 0.001f, 0.f, 2, 0).pack(); // the same D/K everywhere: classical
    EXPECT_TRUE(mss::modal::computeModes(model.data(), long(model.size()), opt, out, sum, err)) << err.text();
    EXPECT_TRUE(sum.classical);
    EXPECT_EQ(sum.total, between);
    mss_test::Packer mixed = chain(1, between, 0.1f, 0.001f, 0.f, 2, 0);
    mixed.links[7][3] = 0.01f; // one damper ten times the others: not classical
    model = mixed.pack();
    EXPECT_FALSE(mss::modal::computeModes(model.data(), long(model.size()), opt, out, sum, err));
    expected = "the model has " + std::to_string(between) + " mobile degrees of freedom; the cap is "
        + std::to_string(kDefaultMaxDofsGeneral) + " for non-classical damping";
    EXPECT_NE(std::string(err.text()).find(expected), std::string::npos) << err.text();
    model = chain(2, 6, 0.1f, 0.f, 0.5f, 2, 1).pack(); // 6 masses x 2 axes
    opt.setCap(11);
    EXPECT_FALSE(mss::modal::computeModes(model.data(), long(model.size()), opt, out, sum, err));
    EXPECT_NE(std::string(err.text()).find("has 12 mobile degrees of freedom; the cap is 11 ("), std::string::npos)
        << err.text();
    opt.setCap(12);
    EXPECT_TRUE(mss::modal::computeModes(model.data(), long(model.size()), opt, out, sum, err)) << err.text();
    EXPECT_EQ(sum.total, 12); // 12 oscillating modes of 12 degrees of freedom
    opt.setCap(0); // no cap
    EXPECT_TRUE(mss::modal::computeModes(model.data(), long(model.size()), opt, out, sum, err)) << err.text();
}

namespace {

using Decomposition = mss::modal::detail::Modes;

Decomposition decompose(const std::vector<float>& model, bool classical, mss::modal::Summary& sum,
                        std::vector<float>* modes = nullptr) {
    mss::modal::Options opt;
    opt.classicalPath = classical;
    std::vector<float> out;
    mss::Error err;
    Decomposition d;
    EXPECT_TRUE(mss::modal::computeModes(model.data(), long(model.size()), opt, out, sum, err, &d)) << err.text();
    if (modes)
        *modes = out;
    return d;
}

// The two decompositions agree: the same eigenvalues, and per eigenvalue the same
// residues c_o b_i (input to output) and c_o q0 (initial state to output), which do not
// depend on how each path scales its modes. Eigenvalues closer than `cluster` (relative:
// degenerate modes, whose individual modes either path may mix) are compared as a group
// (the residues summed, the eigenvalues each against its sorted counterpart).
void expectSameModes(const Decomposition& a, const Decomposition& b, double cluster, double tol) {
    using cd = std::complex<double>;
    ASSERT_EQ(a.lam.size(), b.lam.size());
    const int no = int(a.c.rows()), ni = int(a.b.cols());
    struct Mode {
        cd lam;
        std::vector<cd> res; // c_o b_i, then c_o q0
        int from;
    };
    std::vector<Mode> all;
    double lamMax = 0, resMax = 0;
    for (const Decomposition* d : { &a, &b })
        for (std::size_t k = 0; k < d->lam.size(); ++k) {
            Mode m { d->lam[k], {}, d == &a ? 0 : 1 };
            for (int o = 0; o < no; ++o) {
                for (int i = 0; i < ni; ++i)
                    m.res.push_back(d->c(o, int(k)) * d->b(int(k), i));
                m.res.push_back(d->c(o, int(k)) * d->q0(int(k)));
            }
            lamMax = std::max(lamMax, std::abs(m.lam));
            for (const cd& r : m.res)
                resMax = std::max(resMax, std::abs(r));
            all.push_back(m);
        }
    ASSERT_GT(resMax, 0.0);
    std::sort(all.begin(), all.end(), [](const Mode& x, const Mode& y) {
        return x.lam.imag() != y.lam.imag() ? x.lam.imag() < y.lam.imag() : x.lam.real() < y.lam.real();
    });
    for (std::size_t s = 0; s < all.size();) {
        std::size_t e = s + 1;
        while (e < all.size() && std::abs(all[e].lam - all[e - 1].lam) <= cluster * lamMax)
            ++e;
        std::vector<cd> lamA, lamB, sum(all[s].res.size(), cd(0));
        for (std::size_t k = s; k < e; ++k) {
            (all[k].from == 0 ? lamA : lamB).push_back(all[k].lam);
            for (std::size_t r = 0; r < sum.size(); ++r)
                sum[r] += (all[k].from == 0 ? 1.0 : -1.0) * all[k].res[r];
        }
        ASSERT_EQ(lamA.size(), lamB.size()) << "eigenvalue " << all[s].lam;
        for (std::size_t k = 0; k < lamA.size(); ++k) {
            EXPECT_LE(std::abs(lamA[k] - lamB[k]), tol * std::abs(lamA[k])) << lamA[k] << " vs " << lamB[k];
        }
        for (const cd& r : sum) {
            EXPECT_LE(std::abs(r), tol * resMax) << "residues at eigenvalue " << all[s].lam;
        }
        s = e;
    }
}

// Two inlets (forces on masses 2 and n - 1) and two outlets (a position, a speed).
mss_test::Packer twoPorts(mss_test::Packer p, int n) {
    p.inlets = 2;
    p.outlets = 2;
    p.ins.push_back({ 1.f, 0.f, 1.f, float(n - 1), -0.5f });
    p.outs.push_back({ 1.f, 0.f, 1.f, float(n - 2), 2.f });
    return p;
}

} // namespace

// Classical damping (none; the same D/K on every link, with unequal masses; so strong that
// the upper modes are overdamped; a 2D chain under tension, undamped; a membrane, whose
// square shape repeats frequencies): the symmetric path gives what the general path does,
// and the MSSModal output of the two modes buffers is the same to float rounding.
TEST(Modal, ClassicalPathEqualsGeneral) {
    const int n = 24;
    std::vector<float> x0; // initial displacements, for up to 25 masses (the membrane below)
    for (int i = 1; i <= 25; ++i)
        x0.push_back(0.01f * float((i * 7) % 5) - 0.02f);
    std::vector<std::pair<const char*, mss_test::Packer>> models;
    models.push_back({ "undamped", chain(1, n, 0.2f, 0.f, 0.f, 5, 0, x0) });
    mss_test::Packer prop = twoPorts(chain(1, n, 0.25f, 0.01f, 0.f, 5, 0, x0), n);
    for (int i = 1; i <= n; ++i)
        prop.masses[std::size_t(i)][0] = 1.f + 0.25f * float(i % 4); // M (unequal masses keep C = (D/K) K)
    models.push_back({ "proportional, unequal masses", prop });
    models.push_back({ "partly overdamped", twoPorts(chain(1, n, 0.1f, 0.4f, 0.f, 5, 0, x0), n) });
    models.push_back({ "2D under tension", chain(2, 10, 0.1f, 0.f, 0.5f, 3, 1) });
    const int side = 5; // a 5 x 5 membrane between fixed masses 0 and 26
    mss_test::Packer grid = chain(1, side * side, 0.1f, 0.002f, 0.f, 7, 0, x0);
    grid.links.clear();
    for (int r = 0; r < side; ++r)
        for (int c = 0; c < side; ++c) {
            const int i = 1 + r * side + c;
            grid.links.push_back({ float(i), float(c + 1 < side ? i + 1 : 0), 0.1f, 0.002f, 0.f, 0.f });
            grid.links.push_back({ float(i), float(r + 1 < side ? i + side : side * side + 1), 0.1f, 0.002f, 0.f, 0.f });
        }
    models.push_back({ "membrane", grid });
    for (const auto& [name, p] : models) {
        SCOPED_TRACE(name);
        const std::vector<float> model = p.pack();
        mss::modal::Summary fast, general;
        std::vector<float> fastModes, generalModes;
        const Decomposition a = decompose(model, true, fast, &fastModes);
        const Decomposition b = decompose(model, false, general, &generalModes);
        EXPECT_TRUE(fast.classical);
        EXPECT_FALSE(general.classical);
        EXPECT_EQ(fast.total, general.total);
        EXPECT_EQ(fast.kept, general.kept);
        expectSameModes(a, b, 1e-7, 1e-9);
        const std::vector<double> ya = synth(fastModes, 4000, 0.01f), yb = synth(generalModes, 4000, 0.01f);
        double peak = 0, diff = 0;
        for (std::size_t s = 0; s < ya.size(); ++s) {
            peak = std::max(peak, std::fabs(yb[s]));
            diff = std::max(diff, std::fabs(ya[s] - yb[s]));
        }
        EXPECT_GT(peak, 0.0);
        EXPECT_LE(diff, 1e-5 * peak) << "rendered output";
    }
}

// Non-classical damping takes the general path: links with two D/K ratios, in 1D and in a
// 2D chain under tension. (A straight 2D chain whose dampers all have one D/K is
// classical: its longitudinal motion is damped as its stiffness, its transverse not at all.)
TEST(Modal, NonClassicalDampingTakesTheGeneralPath) {
    mss_test::Packer mixed = chain(1, 12, 0.2f, 0.004f, 0.f, 3, 0);
    mixed.links[4][3] = 0.02f;
    mss_test::Packer mixed2 = chain(2, 8, 0.1f, 0.003f, 0.5f, 2, 0);
    mixed2.links[3][3] = 0.001f;
    mss::modal::Summary sum;
    decompose(chain(2, 8, 0.1f, 0.003f, 0.5f, 2, 0).pack(), true, sum);
    EXPECT_TRUE(sum.classical) << "a straight 2D chain, one D/K";
    for (const mss_test::Packer& p : { mixed, mixed2 }) {
        const std::vector<float> model = p.pack();
        mss::modal::Summary general;
        const Decomposition a = decompose(model, true, sum);
        const Decomposition b = decompose(model, false, general);
        EXPECT_FALSE(sum.classical);
        expectSameModes(a, b, 0.0, 0.0); // the same computation
    }
}

// Two critically damped oscillators (D^2 = 4 K M exactly in floats: each a double
// eigenvalue with one eigenvector). The classical path leaves a mode within 1e-6 of
// critical to the general path, whose eigenvector test refuses this model as it always
// did; beyond the general cap the classical path refuses it itself. Just underdamped,
// both paths decompose it alike.
TEST(Modal, CriticalDampingGoesToTheGeneralPath) {
    mss_test::Packer p = chain(1, 2, 0.0625f, 0.f, 0.f, 1, 0);
    p.links = { { 1.f, 0.f, 0.0625f, 0.5f, 0.f, 0.f }, { 2.f, 3.f, 0.0625f, 0.5f, 0.f, 0.f } }; // K 1/16, D 1/2, M 1
    std::vector<float> model = p.pack();
    mss::modal::Summary a, b;
    std::vector<float> out;
    mss::Error err;
    for (int caps : { 0, 1, 2 }) {
        mss::modal::Options opt;
        opt.classicalPath = caps != 0; // 0: the general path alone
        if (caps == 2) {
            opt.maxDofs = 2;
            opt.maxDofsGeneral = 1;
        }
        err.fail("");
        EXPECT_FALSE(mss::modal::computeModes(model.data(), long(model.size()), opt, out, a, err)) << caps;
        EXPECT_NE(std::string(err.text()).find("degenerate"), std::string::npos) << caps << ": " << err.text();
    }
    for (auto& l : p.links)
        l[3] = 0.49f; // just underdamped
    model = p.pack();
    expectSameModes(decompose(model, true, a), decompose(model, false, b), 1e-7, 1e-9);
    EXPECT_TRUE(a.classical);
}

namespace {

// The impulse response (a unit force on every inlet for the first sample, then 0) of a
// modes buffer: the first outlet's samples.
std::vector<double> impulseResponse(const std::vector<float>& modes, int nSamples) {
    mss::modal::ModesHeader h;
    mss::Error err;
    EXPECT_TRUE(mss::modal::readModesHeader(modes.data(), long(modes.size()), h, err));
    std::vector<char> mem(mss::modal::ModalBank::bytesNeeded(h));
    mss::modal::ModalBank bank;
    EXPECT_TRUE(bank.init(mem.data(), mem.size(), modes.data(), h));
    std::vector<float> out(std::size_t(std::max(h.outlets, 1)));
    std::vector<float*> outs;
    for (float& o : out)
        outs.push_back(&o);
    float force = 1.f;
    std::vector<mss::Signal> in(std::size_t(std::max(h.inlets, 1)), mss::Signal { &force, 0 });
    std::vector<double> y;
    for (int s = 0; s < nSamples; ++s) {
        bank.process(in.data(), outs.data(), 1);
        y.push_back(out[0]);
        force = 0.f;
    }
    return y;
}

double relativeRms(const std::vector<double>& a, const std::vector<double>& ref) {
    double e = 0, r = 0;
    for (std::size_t i = 0; i < ref.size(); ++i) {
        e += (a[i] - ref[i]) * (a[i] - ref[i]);
        r += ref[i] * ref[i];
    }
    return std::sqrt(e / r);
}

} // namespace

// Reduction by the scene (issue 18, maxError): a fixed string of 15 masses (K 0.25, no
// loss) struck and heard at mass 4. Analytic: mode j's shape there is sin(4 j pi / 16), its
// frequency w_j = 2 sqrt(K) sin(j pi / 32) per step, and its energy in the output over a
// horizon (undamped: the same for every mode) sin^4(4 j pi / 16) / w_j^2. Dropping the
// weakest while the dropped share stays <= maxError^2 gives the kept set and the predicted
// error sqrt(dropped / total); the modes at the nodes (j = 4, 8, 12) carry nothing.
TEST(Modal, SceneReductionKeepsWhatTheSceneHearsAnalytic) {
    const int n = 15, pick = 4;
    const double K = 0.25;
    std::vector<double> e;
    double total = 0;
    for (int j = 1; j <= n; ++j) {
        const double phi = std::sin(pick * j * kPi / (n + 1)), w = 2 * std::sqrt(K) * std::sin(j * kPi / (2.0 * (n + 1)));
        e.push_back(std::pow(phi, 4) / (w * w));
        total += e.back();
    }
    for (double maxError : { 0.01, 0.05, 0.2 }) {
        std::vector<double> sorted = e;
        std::sort(sorted.begin(), sorted.end());
        double dropped = 0;
        int kept = n;
        for (int j = 0; j + 1 < n; ++j) {
            if (dropped + sorted[std::size_t(j)] > maxError * maxError * total)
                break;
            dropped += sorted[std::size_t(j)];
            --kept;
        }
        mss::modal::Options opt;
        opt.maxError = maxError;
        opt.seconds = 1.0;
        mss::modal::Summary sum;
        std::vector<double> hz = hzOf(modesOf(chain(1, n, float(K), 0.f, 0.f, pick, 0).pack(), opt, sum));
        EXPECT_EQ(sum.kept, kept) << maxError;
        EXPECT_NEAR(sum.predictedError, std::sqrt(dropped / total), 1e-6 * maxError) << maxError;
        EXPECT_LE(sum.predictedError, maxError);
        if (maxError >= 0.2) {
            EXPECT_LT(kept, 12) << "the reduction drops modes beyond the 3 at the nodes";
        }
        for (double f : hz) // never a mode at a node
            for (int j : { 4, 8, 12 }) {
                EXPECT_GT(std::abs(f - 2 * std::sqrt(K) * std::sin(j * kPi / 32.0) * kRate / (2 * kPi)), 1.0) << j;
            }
    }
}

// A string plucked at its middle (a symmetric triangle) and heard there: the even modes
// have a node at the middle, so with the coupling threshold off (minDb -1000) the scene
// reduction alone, at any maxError > 0, keeps only odd modes; all 8 of them at 1e-9.
TEST(Modal, PluckedAndHeardAtTheMiddleKeepsNoEvenModes) {
    const int n = 15, mid = 8;
    std::vector<float> x0;
    for (int i = 1; i <= n; ++i)
        x0.push_back(0.01f * float(i <= mid ? i : n + 1 - i) / float(mid));
    mss::modal::Options opt;
    opt.minDb = -1000;
    mss::modal::Summary sum;
    modesOf(chain(1, n, 0.25f, 0.f, 0.f, mid, 0, x0).pack(), opt, sum);
    EXPECT_GT(sum.kept, 8) << "without the reduction, the even modes' rounding-level couplings pass minDb -1000";
    opt.maxError = 1e-9;
    std::vector<double> hz = hzOf(modesOf(chain(1, n, 0.25f, 0.f, 0.f, mid, 0, x0).pack(), opt, sum));
    EXPECT_EQ(sum.kept, 8);
    for (double f : hz) {
        int best = 0;
        double gap = 1e300;
        for (int j = 1; j <= n; ++j) {
            const double fj = 2 * 0.5 * std::sin(j * kPi / 32.0) * kRate / (2 * kPi);
            if (std::abs(f - fj) < gap) {
                gap = std::abs(f - fj);
                best = j;
            }
        }
        EXPECT_LT(gap, 0.01) << f;
        EXPECT_EQ(best % 2, 1) << "mode " << best << " (" << f << " Hz) is even";
    }
}

// The predicted error against the measured one: the impulse response of the reduced modes
// against the full set's, over the horizon, for a lossless and a lossy string (the decay
// weights the energies), struck and heard off-centre. Within 15 % of the prediction (the
// prediction leaves out the modes' cross terms) and within maxError.
TEST(Modal, SceneReductionErrorAsPredictedMeasured) {
    for (float D : { 0.f, 0.002f }) {
        for (double maxError : { 0.03, 0.1, 0.3 }) {
            mss::modal::Options full, opt;
            full.seconds = opt.seconds = 1.0;
            opt.maxError = maxError;
            mss::modal::Summary sf, sr;
            const auto model = chain(1, 24, 0.2f, D, 0.f, 5, 0).pack();
            const std::vector<double> yf = impulseResponse(modesOf(model, full, sf), 48000);
            const std::vector<double> yr = impulseResponse(modesOf(model, opt, sr), 48000);
            const double measured = relativeRms(yr, yf);
            if (maxError >= 0.1) {
                EXPECT_LT(sr.kept, sf.kept) << D << " " << maxError;
            }
            if (sr.predictedError > 1e-3) {
                EXPECT_NEAR(measured, sr.predictedError, 0.15 * sr.predictedError) << "D " << D << ", maxError " << maxError
                                                                               << ": kept " << sr.kept << " of " << sf.kept;
            }
            EXPECT_LE(measured, 1.05 * maxError);
        }
    }
}
