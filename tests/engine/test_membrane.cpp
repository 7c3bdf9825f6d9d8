// MSSMembrane's engine (plugins/engine/mss_membrane.hpp): the fast kernel against the
// equivalent MSS1D model (an mss::Network<1> built link by link), every sample over 1 s
// at 48 kHz, for every border combination, with bending, damping, force and position
// excitation at continuous (x, y) and bilinear pickups; tuning of the fundamental.
#include "regular_helpers.hpp"

#include <string>

using namespace mss_test;
using mss::regular::MembraneModel;
using mss::regular::Tuner;

namespace {

struct Point2 {
    float x, y;
};

// Network taps of a point: the four masses around it (fixed border masses: the
// network's fixed mass `fixedMass`, at 0), gains as the kernel weighs them.
Tap tap2(const Axis& ax, const Axis& ay, Point2 p, float gain, int fixedMass) {
    mss::regular::Point a = ax.locate(p.x), b = ay.locate(p.y);
    const int is[4] = { a.i0, a.i1, a.i0, a.i1 };
    const int js[4] = { b.i0, b.i0, b.i1, b.i1 };
    const float ws[4] = { (1.f - a.w) * (1.f - b.w), a.w * (1.f - b.w), (1.f - a.w) * b.w, a.w * b.w };
    Tap t;
    t.count = 0;
    for (int k = 0; k < 4; ++k) {
        bool in = is[k] >= 0 && is[k] < ax.n && js[k] >= 0 && js[k] < ay.n;
        t.mass[t.count] = in ? js[k] * ax.n + is[k] : fixedMass;
        t.gain[t.count] = ws[k] * gain;
        ++t.count;
    }
    return t;
}

Comparison compareMembrane(int w, int h, const Border* b, const StepCoeffs& c, int loops, Point2 excite,
                       bool positionExcite, int samples = kRate) {
    MembraneRig rig(w, h, b);
    EXPECT_TRUE(rig.ok);
    const Axis ax = rig.model.axisX(), ay = rig.model.axisY();
    const int n = w * h;
    // fixed masses: one per row end and per column end (each at 0), one ground
    const int rowLo = n, rowHi = n + h, colLo = n + 2 * h, colHi = n + 2 * h + w, ground = n + 2 * h + 2 * w;
    std::vector<LinkSpec> links;
    for (int j = 0; j < h; ++j)
        axisChainLinks(links, w, b[0], b[1], c, [=](int i) { return j * w + i; }, rowLo + j, rowHi + j);
    for (int i = 0; i < w; ++i)
        axisChainLinks(links, h, b[2], b[3], c, [=](int j) { return j * w + i; }, colLo + i, colHi + i);
    for (int j = 0; j < h; ++j)
        axisSecondLinks(links, w, b[0], b[1], c, [=](int i) { return j * w + i; }, rowLo + j, rowHi + j);
    for (int i = 0; i < w; ++i)
        axisSecondLinks(links, h, b[2], b[3], c, [=](int j) { return j * w + i; }, colLo + i, colHi + i);
    if (c.dg != 0.f)
        for (int m = 0; m < n; ++m)
            links.push_back({ m, ground, 0.f, c.dg });
    EquivNetwork eq;
    eq.build(n, 2 * h + 2 * w + 1, links, 8, 16);

    std::vector<float> sig;
    if (positionExcite) {
        sig.resize(std::size_t(samples));
        for (int i = 0; i < samples; ++i)
            sig[std::size_t(i)] = 0.3f * std::sin(0.02f * float(i)) * (i < samples / 2 ? 1.f : 0.f);
    } else {
        sig = burst(samples, 200, 0.05f, 7);
    }
    const Point2 picks[3] = { { 0.31f, 0.42f }, { 0.77f, 0.19f }, { 0.5f, 0.5f } };
    float one = 1.f;
    Exciter e;
    e.position = positionExcite;
    e.signal = { sig.data(), 1 };
    e.pos[0] = { &excite.x, 0 };
    e.pos[1] = { &excite.y, 0 };
    e.gate = { &one, 0 };
    std::vector<std::vector<float>> fast(3, std::vector<float>(static_cast<std::size_t>(samples)));
    Pickup pk[3];
    for (int p = 0; p < 3; ++p) {
        pk[p].velocity = p == 1;
        pk[p].pos[0] = { &picks[p].x, 0 };
        pk[p].pos[1] = { &picks[p].y, 0 };
    }
    for (int s = 0; s < samples; s += 64) {
        int len = std::min(64, samples - s);
        Exciter be = e;
        be.signal.data = sig.data() + s;
        for (int p = 0; p < 3; ++p)
            pk[p].out = fast[std::size_t(p)].data() + s;
        rig.model.process(len, loops, { &c, 0 }, &be, 1, pk, 3);
    }

    if (positionExcite) {
        Tap t = tap2(ax, ay, excite, 1.f, ground);
        int best = 0;
        for (int k = 1; k < t.count; ++k)
            if (t.gain[k] > t.gain[best])
                best = k;
        eq.posInput(0, t.mass[best]);
    } else {
        eq.forceTap(0, tap2(ax, ay, excite, 1.f, ground));
    }
    for (int p = 0; p < 3; ++p)
        eq.pickup(p, tap2(ax, ay, picks[p], 1.f, ground), p == 1);
    auto net = eq.run({ sig }, samples, loops);
    Comparison r;
    for (int p = 0; p < 3; ++p)
        r.add(fast[std::size_t(p)], net[std::size_t(p)]);
    return r;
}

std::string bordersName(const Border* b) {
    std::string s;
    for (int k = 0; k < 4; ++k)
        s += std::string(k ? "/" : "") + mss::regular::borderName(b[k]);
    return s;
}

void expectIdentical(const Comparison& r, const std::string& what) {
    EXPECT_GT(r.minPeak, 1e-7) << what << ": a pickup is silent, nothing was compared";
    EXPECT_EQ(r.worst, 0.0) << what << ": fast kernel vs MSS1D network, max difference / peak";
}

} // namespace

TEST(Membrane, IdenticalToNetworkFixedEdges) {
    const Border b[4] = { Border::Fixed, Border::Fixed, Border::Fixed, Border::Fixed };
    StepCoeffs c { 0.1f, 0.0005f, 0.f, 0.f };
    expectIdentical(compareMembrane(12, 9, b, c, 1, { 0.23f, 0.61f }, false), "12x9 fixed, K, D");
    StepCoeffs all { 0.1f, 0.0005f, -0.004f, 0.00002f };
    expectIdentical(compareMembrane(12, 9, b, all, 1, { 0.23f, 0.61f }, false), "12x9 fixed, K, D, K2, Dg");
}

TEST(Membrane, IdenticalToNetworkEveryBorderCombination) {
    const Border kinds[3] = { Border::Fixed, Border::Open, Border::Looped };
    StepCoeffs c { 0.08f, 0.0004f, 0.f, 0.00001f };
    StepCoeffs bend { 0.08f, 0.0004f, -0.003f, 0.00001f };
    for (Border lx0 : kinds)
        for (Border lx1 : kinds)
            for (Border ly0 : kinds)
                for (Border ly1 : kinds) {
                    if ((lx0 == Border::Looped) != (lx1 == Border::Looped)
                        || (ly0 == Border::Looped) != (ly1 == Border::Looped))
                        continue;
                    const Border b[4] = { lx0, lx1, ly0, ly1 };
                    for (const StepCoeffs& cc : { c, bend })
                        expectIdentical(compareMembrane(11, 7, b, cc, 1, { 0.37f, 0.58f }, false, kRate / 10),
                                        "11x7 " + bordersName(b) + (cc.k2 != 0.f ? " K2" : ""));
                }
}

TEST(Membrane, IdenticalToNetworkSmallGridsAndSubSteps) {
    const Border fx[4] = { Border::Fixed, Border::Open, Border::Looped, Border::Looped };
    StepCoeffs c { 0.1f, 0.0003f, -0.004f, 0.00002f };
    for (int w : { 2, 3, 4 })
        for (int h : { 2, 3, 5 })
            expectIdentical(compareMembrane(w, h, fx, c, 2, { 0.4f, 0.3f }, false, 4800),
                            std::to_string(w) + "x" + std::to_string(h) + " " + bordersName(fx) + " loops 2");
}

TEST(Membrane, IdenticalToNetworkPositionExcitation) {
    const Border b[4] = { Border::Fixed, Border::Fixed, Border::Fixed, Border::Fixed };
    StepCoeffs c { 0.1f, 0.0005f, 0.f, 0.f };
    // 7x7 with fixed edges: (0.25, 0.5) is mass (1, 3) exactly
    expectIdentical(compareMembrane(7, 7, b, c, 1, { 0.25f, 0.5f }, true), "7x7 position excitation");
}

TEST(Membrane, LargeGridIdenticalToNetwork) {
    const Border b[4] = { Border::Fixed, Border::Fixed, Border::Open, Border::Fixed };
    StepCoeffs c { 0.2f, 0.0002f, 0.f, 0.f };
    expectIdentical(compareMembrane(64, 20, b, c, 1, { 0.3f, 0.3f }, false, kRate / 8), "64x20");
}

TEST(Membrane, InstructionSetVariantsAreBitIdentical) {
    const Border b[4] = { Border::Looped, Border::Looped, Border::Open, Border::Fixed };
    StepCoeffs c { 0.1f, 0.0004f, -0.003f, 0.00002f };
    int tested = 0;
    for (Isa isa : { Isa::Avx2, Isa::Avx512 }) {
        if (!mss::regular::isaSupported(isa))
            continue;
        ++tested;
        MembraneRig a(37, 13, b, Isa::Sse2), z(37, 13, b, isa);
        ASSERT_EQ(z.model.isa(), isa);
        for (int j = 0; j < 13; ++j)
            for (int i = 0; i < 37; ++i) {
                a.model.setPosition(i, j, 0.1f * std::sin(0.7f * float(i) + 0.3f * float(j * j)));
                z.model.setPosition(i, j, 0.1f * std::sin(0.7f * float(i) + 0.3f * float(j * j)));
            }
        for (int s = 0; s < 1000; ++s) {
            a.model.step(c);
            z.model.step(c);
        }
        for (int j = 0; j < 13; ++j)
            for (int i = 0; i < 37; ++i) {
                ASSERT_EQ(a.model.position(i, j), z.model.position(i, j)) << mss::regular::isaName(isa);
            }
    }
    if (tested == 0)
        GTEST_SKIP() << "only the 4-lane variant runs here";
}

TEST(Membrane, InitRefusesBadSizesAndBorders) {
    const Border ok[4] = { Border::Fixed, Border::Fixed, Border::Fixed, Border::Fixed };
    const Border half[4] = { Border::Fixed, Border::Fixed, Border::Looped, Border::Open };
    std::vector<char> mem(MembraneModel::bytesNeeded(8, 8));
    MembraneModel m;
    EXPECT_EQ(MembraneModel::bytesNeeded(1, 8), 0u);
    EXPECT_FALSE(m.init(mem.data(), mem.size(), 8, 1, ok));
    EXPECT_FALSE(m.init(mem.data(), mem.size(), 8, 8, half)) << "half a loop";
    EXPECT_FALSE(m.init(mem.data(), mem.size() / 2, 8, 8, ok)) << "too little memory";
    EXPECT_TRUE(m.init(mem.data(), mem.size(), 8, 8, ok));
}

TEST(MembraneTuning, FundamentalWithinACentAndT60Within5Percent) {
    struct Case {
        int w, h;
        Border b[4];
        double freq, t60, inharm, hfLoss;
    };
    const Case cases[] = {
        { 12, 12, { Border::Fixed, Border::Fixed, Border::Fixed, Border::Fixed }, 220.0, 1.0, 0.0, 0.5 },
        { 16, 10, { Border::Fixed, Border::Fixed, Border::Fixed, Border::Fixed }, 150.0, 1.0, 0.001, 1.0 },
        { 10, 14, { Border::Open, Border::Fixed, Border::Fixed, Border::Open }, 300.0, 0.8, 0.0, 0.5 },
        { 12, 12, { Border::Looped, Border::Looped, Border::Fixed, Border::Fixed }, 250.0, 1.0, 0.0, 0.3 },
        { 12, 8, { Border::Open, Border::Open, Border::Open, Border::Open }, 400.0, 1.0, 0.0, 0.5 },
    };
    for (const Case& k : cases) {
        MembraneRig rig(k.w, k.h, k.b);
        Axis axes[2] = { rig.model.axisX(), rig.model.axisY() };
        std::vector<char> tm(Tuner::bytesNeeded(axes, 2));
        Tuner t;
        ASSERT_TRUE(t.init(tm.data(), tm.size(), axes, 2, kRate));
        t.setInharm(k.inharm);
        StepCoeffs c = t.coeffs(k.freq, k.t60, k.hfLoss);
        std::vector<float> sig(static_cast<std::size_t>(2 * kRate), 0.f), y(sig.size());
        sig[0] = 1.f; // a doublet: no net momentum for the free (open, looped) cases
        sig[1] = -1.f;
        float one = 1.f, ex = 0.137f, ey = 0.291f, px = 0.861f, py = 0.733f;
        Exciter e;
        e.signal = { sig.data(), 1 };
        e.pos[0] = { &ex, 0 };
        e.pos[1] = { &ey, 0 };
        e.gate = { &one, 0 };
        Pickup p;
        p.pos[0] = { &px, 0 };
        p.pos[1] = { &py, 0 };
        p.out = y.data();
        rig.model.process(int(sig.size()), 1, { &c, 0 }, &e, 1, &p, 1);
        y = differenced(y);
        std::string what = std::to_string(k.w) + "x" + std::to_string(k.h) + " " + bordersName(k.b) + " "
            + std::to_string(k.freq) + " Hz";
        double f = peakFrequency(y, kRate, k.freq * 0.98, k.freq * 1.02, 0, kRate);
        EXPECT_LT(std::fabs(cents(f, k.freq)), 1.0) << what << ": " << f << " Hz";
        double t60 = measureT60(y, kRate, f, 2400, 9600, 8);
        EXPECT_LT(std::fabs(t60 / k.t60 - 1.0), 0.05) << what << ": T60 " << t60;
    }
}
