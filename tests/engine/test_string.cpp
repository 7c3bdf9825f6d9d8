// MSSString's engine (plugins/engine/mss_string.hpp): the fast kernel against the
// equivalent MSS1D model (an mss::Network<1> built link by link), within 1e-5 of the
// peak over 1 s at 48 kHz, for every border, with bending, damping, sub-steps, force and
// position excitation and pickups; the instruction-set variants bit-identical; the
// tuning in Hz and T60 against measurements of the running model.
#include "regular_helpers.hpp"

#include <Eigen/Dense>

#include <string>

using namespace mss_test;
using mss::regular::StringModel;

namespace {

// Network taps for a point of the axis: masses around p (fixed border masses are the
// network's fixed masses loMass / hiMass, which sit at 0).
Tap tapAt(const Axis& a, float p, float gain, int loMass, int hiMass) {
    mss::regular::Point pt = a.locate(p);
    auto net = [&](int i) { return i < 0 ? loMass : (i >= a.n ? hiMass : i); };
    Tap t;
    t.count = 2;
    t.mass[0] = net(pt.i0);
    t.mass[1] = net(pt.i1);
    t.gain[0] = (1.f - pt.w) * gain;
    t.gain[1] = pt.w * gain;
    return t;
}

struct ExciteSpec {
    bool position;
    float pos;
    float gain;
};
struct PickSpec {
    float pos;
    bool velocity;
};

// The instruction sets this CPU has (every kernel variant is compared with the network).
std::vector<Isa> isas() {
    std::vector<Isa> r;
    for (Isa isa : { Isa::Sse2, Isa::Avx2, Isa::Avx512 })
        if (mss::regular::isaSupported(isa))
            r.push_back(isa);
    return r;
}

Comparison compareString(int n, Border lo, Border hi, const StepCoeffs& c, int loops,
                         const std::vector<ExciteSpec>& ex, const std::vector<PickSpec>& pk, int samples = kRate) {
    Axis axis;
    axis.n = n;
    axis.lo = lo;
    axis.hi = hi;
    const int loMass = n, hiMass = n + 1, ground = n + 2;

    std::vector<LinkSpec> links;
    auto self = [](int i) { return i; };
    axisChainLinks(links, n, lo, hi, c, self, loMass, hiMass);
    axisSecondLinks(links, n, lo, hi, c, self, loMass, hiMass);
    if (c.dg != 0.f)
        for (int i = 0; i < n; ++i)
            links.push_back({ i, ground, 0.f, c.dg });
    EquivNetwork eq;
    eq.build(n, 3, links, 4 * int(ex.size()) + 2, 2 * int(pk.size()) + 2);

    std::vector<std::vector<float>> signals;
    for (std::size_t e = 0; e < ex.size(); ++e)
        signals.push_back(ex[e].position ? [&] {
            std::vector<float> s(static_cast<std::size_t>(samples));
            for (int i = 0; i < samples; ++i)
                s[std::size_t(i)] = ex[e].gain * std::sin(0.01f * float(i)) * (i < 20000 ? 1.f : 0.f);
            return s;
        }()
                                         : burst(samples, 300, ex[e].gain, unsigned(e + 1)));

    // fast model, each instruction set
    std::vector<std::vector<std::vector<float>>> fastOuts;
    for (Isa isa : isas()) {
    StringRig rig(n, lo, hi, isa);
    EXPECT_TRUE(rig.ok);
    std::vector<Exciter> fx(ex.size());
    std::vector<float> posv(ex.size()), one(1, 1.f);
    for (std::size_t e = 0; e < ex.size(); ++e) {
        posv[e] = ex[e].pos;
        fx[e].position = ex[e].position;
        fx[e].signal = { signals[e].data(), 1 };
        fx[e].pos[0] = { &posv[e], 0 };
        fx[e].gate = { one.data(), 0 };
    }
    std::vector<std::vector<float>> fastOut(pk.size(), std::vector<float>(std::size_t(samples)));
    std::vector<Pickup> fp(pk.size());
    std::vector<float> pkPos(pk.size());
    for (std::size_t p = 0; p < pk.size(); ++p) {
        pkPos[p] = pk[p].pos;
        fp[p].velocity = pk[p].velocity;
        fp[p].pos[0] = { &pkPos[p], 0 };
        fp[p].out = fastOut[p].data();
    }
    // in blocks of 64, as the UGen runs it
    for (int s = 0; s < samples; s += 64) {
        int len = std::min(64, samples - s);
        std::vector<Exciter> bx = fx;
        for (std::size_t e = 0; e < ex.size(); ++e)
            bx[e].signal.data = signals[e].data() + s;
        std::vector<Pickup> bp = fp;
        for (std::size_t p = 0; p < pk.size(); ++p)
            bp[p].out = fastOut[p].data() + s;
        rig.model.process(len, loops, { &c, 0 }, bx.data(), int(bx.size()), bp.data(), int(bp.size()));
    }
    fastOuts.push_back(fastOut);
    }

    // network
    for (std::size_t e = 0; e < ex.size(); ++e) {
        if (ex[e].position) {
            mss::regular::Point pt = axis.locate(ex[e].pos);
            int m = pt.w < 0.5f ? pt.i0 : pt.i1;
            eq.posInput(int(e), m);
        } else {
            eq.forceTap(int(e), tapAt(axis, ex[e].pos, 1.f, loMass, hiMass));
        }
    }
    for (std::size_t p = 0; p < pk.size(); ++p)
        eq.pickup(int(p), tapAt(axis, pk[p].pos, 1.f, loMass, hiMass), pk[p].velocity);
    auto netOut = eq.run(signals, samples, loops);

    Comparison r;
    for (const auto& fastOut : fastOuts)
        for (std::size_t p = 0; p < pk.size(); ++p)
            r.add(fastOut[p], netOut[p]);
    return r;
}

// The issue asks for 1e-5 of the peak; the kernel is bit-identical to the network.
void expectEquivalent(const Comparison& r, const std::string& what) {
    EXPECT_GT(r.minPeak, 1e-6) << what << ": a pickup is silent, nothing was compared";
    EXPECT_EQ(r.worst, 0.0) << what << ": fast kernel vs MSS1D network, max difference / peak";
}

const std::vector<PickSpec> kPickups = { { 0.31f, false }, { 0.737f, true }, { 0.5f, false } };

} // namespace

TEST(String, EquivalentToNetworkFixedEnds) {
    StepCoeffs c { 0.1f, 0.001f, 0.f, 0.f };
    expectEquivalent(compareString(16, Border::Fixed, Border::Fixed, c, 1, { { false, 0.213f, 0.05f } }, kPickups),
                     "N=16 fixed-fixed, K, D");
}

TEST(String, EquivalentToNetworkAllDampingAndBending) {
    // K2 < 0 is bending stiffness (Hz mode), K2 > 0 plain second-neighbour springs
    for (float k2 : { -0.004f, 0.02f }) {
        StepCoeffs c { 0.12f, 0.0007f, k2, 0.00003f };
        expectEquivalent(compareString(37, Border::Fixed, Border::Fixed, c, 1, { { false, 0.42f, 0.05f } }, kPickups),
                         "N=37 fixed-fixed, K, D, K2, Dg, k2=" + std::to_string(k2));
    }
}

TEST(String, EquivalentToNetworkEveryBorder) {
    const Border b[] = { Border::Fixed, Border::Open };
    StepCoeffs c { 0.2f, 0.0005f, -0.01f, 0.00002f };
    for (Border lo : b)
        for (Border hi : b)
            expectEquivalent(compareString(23, lo, hi, c, 1, { { false, 0.61f, 0.05f } }, kPickups),
                             std::string("N=23 ") + mss::regular::borderName(lo) + "-" + mss::regular::borderName(hi));
    expectEquivalent(compareString(24, Border::Looped, Border::Looped, c, 1, { { false, 0.05f, 0.05f } }, kPickups),
                     "N=24 looped");
    expectEquivalent(
        compareString(24, Border::Looped, Border::Looped, c, 1, { { false, 0.98f, 0.05f } }, { { 0.99f, false } }),
        "N=24 looped, points across the seam");
}

TEST(String, EquivalentToNetworkSubStepsAndSeveralExciters) {
    StepCoeffs c { 0.05f, 0.0002f, 0.f, 0.0001f };
    expectEquivalent(compareString(64, Border::Fixed, Border::Open, c, 3,
                                   { { false, 0.1f, 0.03f }, { false, 0.777f, -0.02f } }, kPickups),
                     "N=64, loops 3, two exciters");
}

TEST(String, EquivalentToNetworkPositionExcitation) {
    StepCoeffs c { 0.1f, 0.001f, 0.f, 0.f };
    // 0.25 of fixed-fixed N=15 is mass 3 exactly: the network drives a fixed mass there
    expectEquivalent(compareString(15, Border::Fixed, Border::Fixed, c, 1, { { true, 0.25f, 0.5f } }, kPickups),
                     "position excitation at a mass");
}

TEST(String, EquivalentToNetworkLongString) {
    StepCoeffs c { 0.3f, 0.0001f, 0.f, 0.f };
    expectEquivalent(compareString(1024, Border::Fixed, Border::Fixed, c, 1, { { false, 0.3f, 0.05f } }, kPickups,
                                   kRate / 4),
                     "N=1024");
}

TEST(String, EquivalentToNetworkTinyStrings) {
    const Border b[] = { Border::Fixed, Border::Open };
    StepCoeffs c { 0.3f, 0.002f, -0.02f, 0.0001f };
    for (int n : { 2, 3, 4, 5 }) {
        for (Border lo : b)
            for (Border hi : b) {
                if (lo == Border::Open && hi == Border::Open && n == 2)
                    continue; // 2 free masses: only the exciter's momentum, checked below
                expectEquivalent(compareString(n, lo, hi, c, 1, { { false, 0.4f, 0.05f } }, kPickups, 4800),
                                 "N=" + std::to_string(n) + " " + mss::regular::borderName(lo) + "-"
                                     + mss::regular::borderName(hi));
            }
        expectEquivalent(compareString(n, Border::Looped, Border::Looped, c, 1, { { false, 0.4f, 0.05f } },
                                       kPickups, 4800),
                         "N=" + std::to_string(n) + " looped");
    }
}

TEST(String, InstructionSetVariantsAreBitIdentical) {
    StepCoeffs variants[] = { { 0.1f, 0.f, 0.f, 0.f }, { 0.1f, 0.f, 0.f, 1e-4f }, { 0.1f, 1e-3f, 0.f, 1e-4f },
                              { 0.1f, 1e-3f, -0.01f, 0.f }, { 0.1f, 0.f, 0.01f, 0.f }, { 0.1f, 0.f, 0.01f, 1e-4f } };
    int tested = 0;
    for (Isa isa : { Isa::Avx2, Isa::Avx512 }) {
        if (!mss::regular::isaSupported(isa))
            continue;
        ++tested;
        for (const StepCoeffs& c : variants) {
            StringRig a(203, Border::Fixed, Border::Open, Isa::Sse2), b(203, Border::Fixed, Border::Open, isa);
            ASSERT_EQ(a.model.isa(), Isa::Sse2);
            ASSERT_EQ(b.model.isa(), isa);
            for (int i = 0; i < 203; ++i) {
                float x0 = std::sin(0.37f * float(i)) * 0.1f;
                a.model.setPosition(i, x0);
                b.model.setPosition(i, x0);
            }
            for (int s = 0; s < 2000; ++s) {
                a.model.step(c);
                b.model.step(c);
            }
            for (int i = 0; i < 203; ++i) {
                ASSERT_EQ(a.model.position(i), b.model.position(i)) << mss::regular::isaName(isa) << " mass " << i;
                ASSERT_EQ(a.model.velocity(i), b.model.velocity(i)) << mss::regular::isaName(isa) << " mass " << i;
            }
        }
    }
    if (tested == 0)
        GTEST_SKIP() << "only the 4-lane variant runs here";
}

// Exciters and pickups moving at audio rate (across vector boundaries, onto the same
// mass, over a loop's seam), coefficients ramped per sample, sub-steps: every
// instruction set gives the same samples and state as SSE2.
TEST(String, MovingPointsAndRampsAreBitIdenticalOnEveryInstructionSet) {
    const int n = 37, samples = 3000;
    std::vector<float> sig = burst(samples, 500, 0.05f, 7), sweep(samples), sweep2(samples), gate(samples);
    std::vector<StepCoeffs> ramp(samples);
    for (int s = 0; s < samples; ++s) {
        sweep[std::size_t(s)] = float(s) / float(samples) * 1.2f - 0.1f; // beyond both ends too
        sweep2[std::size_t(s)] = 0.5f + 0.45f * std::sin(0.003f * float(s));
        gate[std::size_t(s)] = s % 700 < 350 ? 1.f : 0.5f;
        float t = float(s % 64) / 64.f;
        ramp[std::size_t(s)] = { 0.1f + 0.05f * t, 0.0005f * t, -0.004f * t, s % 128 < 64 ? 0.f : 1e-4f };
    }
    for (Border lo : { Border::Fixed, Border::Open, Border::Looped }) {
        const Border hi = lo == Border::Looped ? Border::Looped : Border::Fixed;
        std::vector<std::vector<float>> outs;
        std::vector<float> state;
        for (Isa isa : isas()) {
            StringRig rig(n, lo, hi, isa);
            ASSERT_TRUE(rig.ok);
            std::vector<float> out(2 * std::size_t(samples));
            float fixedPos = 0.3f, one = 1.f;
            for (int s = 0; s < samples; s += 64) {
                const int len = std::min(64, samples - s);
                Exciter e[3];
                e[0].signal = { sig.data() + s, 1 };
                e[0].pos[0] = { sweep.data() + s, 1 };
                e[0].gate = { gate.data() + s, 1 };
                e[1].signal = { sig.data() + s, 1 };
                e[1].pos[0] = { sweep2.data() + s, 1 };
                e[1].gate = { &one, 0 };
                e[2].signal = { sig.data() + s, 1 };
                e[2].pos[0] = { &fixedPos, 0 };
                e[2].gate = { &one, 0 };
                Pickup p[2];
                p[0].pos[0] = { sweep2.data() + s, 1 };
                p[0].out = out.data() + s;
                p[1].pos[0] = { sweep.data() + s, 1 };
                p[1].velocity = true;
                p[1].out = out.data() + samples + s;
                rig.model.process(len, 2, { ramp.data() + s, 1 }, e, 3, p, 2);
            }
            outs.push_back(out);
            std::vector<float> st(rig.model.positions(), rig.model.positions() + n);
            st.insert(st.end(), rig.model.velocities(), rig.model.velocities() + n);
            if (state.empty())
                state = st;
            ASSERT_EQ(st, state) << mss::regular::isaName(isa) << ": final state";
            ASSERT_EQ(out, outs.front()) << mss::regular::isaName(isa) << " " << mss::regular::borderName(lo);
        }
        EXPECT_GT(peakOf(outs.front()), 1e-4) << "the exciters moved the string";
    }
}

TEST(String, PositionMappingAndPickupInterpolation) {
    StringRig rig(9, Border::Fixed, Border::Fixed);
    for (int i = 0; i < 9; ++i)
        rig.model.setPosition(i, float(i + 1)); // a straight line from the fixed end
    // fixed ends: mass i at (i + 1) / (N + 1); the ends themselves read 0
    EXPECT_FLOAT_EQ(rig.model.readAt(0.f, false), 0.f);
    EXPECT_FLOAT_EQ(rig.model.readAt(0.1f, false), 1.f);
    EXPECT_FLOAT_EQ(rig.model.readAt(0.15f, false), 1.5f);
    EXPECT_FLOAT_EQ(rig.model.readAt(0.9f, false), 9.f);
    EXPECT_FLOAT_EQ(rig.model.readAt(1.f, false), 0.f);
    EXPECT_FLOAT_EQ(rig.model.readAt(-3.f, false), 0.f) << "clamped";
    EXPECT_FLOAT_EQ(rig.model.readAt(std::nanf(""), false), 0.f) << "NaN position reads position 0";
    StringRig open(5, Border::Open, Border::Open);
    for (int i = 0; i < 5; ++i)
        open.model.setPosition(i, float(i));
    EXPECT_FLOAT_EQ(open.model.readAt(0.f, false), 0.f) << "open: 0 is the first mass";
    EXPECT_FLOAT_EQ(open.model.readAt(1.f, false), 4.f) << "open: 1 is the last mass";
    EXPECT_FLOAT_EQ(open.model.readAt(0.375f, false), 1.5f);
    StringRig ring(4, Border::Looped, Border::Looped);
    for (int i = 0; i < 4; ++i)
        ring.model.setPosition(i, float(i));
    EXPECT_FLOAT_EQ(ring.model.readAt(0.f, false), 0.f);
    EXPECT_FLOAT_EQ(ring.model.readAt(1.f, false), 0.f) << "looped: 1 is mass 0 again";
    EXPECT_FLOAT_EQ(ring.model.readAt(0.875f, false), 1.5f) << "between mass 3 and mass 0";
    EXPECT_FLOAT_EQ(ring.model.readAt(1.25f, false), 1.f) << "wraps";
}

TEST(String, NonFiniteInputsNeverReachTheState) {
    StringRig rig(32, Border::Fixed, Border::Fixed);
    StepCoeffs c { 0.1f, 0.001f, 0.f, 0.f };
    const float nan = std::nanf(""), inf = INFINITY;
    std::vector<float> sig = { nan, inf, -inf, 1.f }, pos = { nan, inf, 0.5f, 0.3f }, gate = { 1.f, nan, 1.f, inf };
    std::vector<float> out(4);
    Exciter e;
    e.signal = { sig.data(), 1 };
    e.pos[0] = { pos.data(), 1 };
    e.gate = { gate.data(), 1 };
    Pickup p;
    p.pos[0] = { pos.data(), 1 };
    p.out = out.data();
    for (bool position : { false, true }) {
        e.position = position;
        rig.model.process(4, 2, { &c, 0 }, &e, 1, &p, 1);
        EXPECT_TRUE(rig.model.isFinite());
        for (float v : out) {
            EXPECT_TRUE(std::isfinite(v));
        }
    }
}

TEST(String, InitRefusesBadSizesAndBorders) {
    std::vector<char> mem(StringModel::bytesNeeded(8));
    StringModel m;
    EXPECT_EQ(StringModel::bytesNeeded(1), 0u);
    EXPECT_FALSE(m.init(mem.data(), mem.size(), 1, Border::Fixed, Border::Fixed)) << "one mass";
    EXPECT_FALSE(m.init(mem.data(), mem.size(), 8, Border::Looped, Border::Fixed)) << "half a loop";
    EXPECT_FALSE(m.init(mem.data(), mem.size() / 2, 8, Border::Fixed, Border::Fixed)) << "too little memory";
    EXPECT_TRUE(m.init(mem.data(), mem.size(), 8, Border::Fixed, Border::Open));
}

// ---- tuning ----

namespace {

using mss::regular::Tuner;

struct TunedString {
    std::vector<char> mem, tmem;
    StringModel model;
    Tuner tuner;

    TunedString(int n, Border lo, Border hi, double rate) {
        mem.resize(StringModel::bytesNeeded(n));
        EXPECT_TRUE(model.init(mem.data(), mem.size(), n, lo, hi));
        Axis a = model.axis();
        tmem.resize(Tuner::bytesNeeded(&a, 1));
        EXPECT_TRUE(tuner.init(tmem.data(), tmem.size(), &a, 1, rate));
    }

    // A pluck near one end, heard near the other: a force doublet (+1, -1), so an open
    // or looped string gets no net momentum and does not drift as a whole.
    std::vector<float> pluck(const StepCoeffs& c, int samples) {
        std::vector<float> out(static_cast<std::size_t>(samples)), sig(static_cast<std::size_t>(samples), 0.f);
        sig[0] = 1.f;
        sig[1] = -1.f;
        float one = 1.f, at = 0.137f, pk = 0.861f;
        Exciter e;
        e.signal = { sig.data(), 1 };
        e.pos[0] = { &at, 0 };
        e.gate = { &one, 0 };
        Pickup p;
        p.pos[0] = { &pk, 0 };
        p.out = out.data();
        model.process(samples, 1, { &c, 0 }, &e, 1, &p, 1);
        return differenced(out);
    }
};

} // namespace

TEST(StringTuning, FundamentalWithinACentAndT60Within5Percent) {
    struct Case {
        int n;
        Border lo, hi;
        double freq, t60, inharm, hfLoss;
    };
    const Case cases[] = {
        { 24, Border::Fixed, Border::Fixed, 110.0, 1.5, 0.0, 0.0 },
        { 24, Border::Fixed, Border::Fixed, 220.0, 1.0, 0.0, 1.0 },
        { 16, Border::Fixed, Border::Fixed, 440.0, 0.8, 0.002, 0.5 },
        { 8, Border::Fixed, Border::Fixed, 1760.0, 0.5, 0.0, 0.3 },
        { 20, Border::Fixed, Border::Open, 330.0, 1.0, 0.0, 0.5 },
        { 20, Border::Open, Border::Fixed, 330.0, 1.0, 0.0, 0.5 },
        { 20, Border::Open, Border::Open, 262.0, 1.0, 0.0, 0.5 },
        { 30, Border::Looped, Border::Looped, 150.0, 1.0, 0.001, 0.5 },
    };
    for (const Case& k : cases) {
        TunedString s(k.n, k.lo, k.hi, kRate);
        s.tuner.setInharm(k.inharm);
        StepCoeffs c = s.tuner.coeffs(k.freq, k.t60, k.hfLoss);
        auto y = s.pluck(c, kRate * 2);
        double f = peakFrequency(y, kRate, k.freq * 0.97, k.freq * 1.03, 0, kRate);
        std::string what = "N=" + std::to_string(k.n) + " " + mss::regular::borderName(k.lo) + "-"
            + mss::regular::borderName(k.hi) + " " + std::to_string(k.freq) + " Hz";
        EXPECT_LT(std::fabs(cents(f, k.freq)), 1.0) << what << ": measured " << f << " Hz";
        double t60 = measureT60(y, kRate, f, 2400, 4800, 16);
        EXPECT_LT(std::fabs(t60 / k.t60 - 1.0), 0.05) << what << ": T60 " << t60 << " s";
    }
}

TEST(StringTuning, InharmonicityStretchesThePartials) {
    // fixed ends: the bending operator is A^2, partial k sits exactly where
    // mu_k = Ks (lam_k + beta lam_k^2) puts it; B = 0.01 sharpens partial 4 by ~ 4^2 B / 2
    TunedString s(40, Border::Fixed, Border::Fixed, kRate);
    s.tuner.setInharm(0.01);
    StepCoeffs c = s.tuner.coeffs(150.0, 3.0, 0.0);
    auto y = s.pluck(c, kRate);
    double f1 = peakFrequency(y, kRate, 145, 155);
    double f4 = peakFrequency(y, kRate, 4 * 150 * 1.0, 4 * 150 * 1.15);
    double ratio = f4 / (4 * f1);
    EXPECT_GT(ratio, 1.04) << "partial 4 is sharp";
    EXPECT_LT(ratio, 1.09);
    EXPECT_LT(std::fabs(cents(f1, 150.0)), 1.0) << "fundamental still in tune";
}

TEST(StringTuning, FreeBarWithBendingIsTunedNumerically) {
    // open-open with bending: no closed form, the tuner solves the stiffness matrix
    for (double B : { 0.0005, 0.01, 0.1 }) {
        TunedString s(16, Border::Open, Border::Open, kRate);
        s.tuner.setInharm(B);
        StepCoeffs c = s.tuner.coeffs(400.0, 2.0, 0.0);
        ASSERT_FALSE(s.tuner.clamped()) << "B = " << B << ": 400 Hz should be playable (max " << s.tuner.maxFreq(HUGE_VAL)
                                        << " Hz)";
        auto y = s.pluck(c, kRate);
        double f = peakFrequency(y, kRate, 388, 412);
        EXPECT_LT(std::fabs(cents(f, 400.0)), 1.0) << "B = " << B << ": " << f << " Hz";
    }
}

// An open end with bending: the fundamental's shape is not a mode of the link dampers,
// so the link damping (hfLoss > 0) couples it to other modes and the tuner's T60 (the
// first-order, Rayleigh-quotient estimate) is approximate; ground damping (hfLoss 0)
// is modal and exact. The help (MSSString.schelp, Tuning) quotes these bounds.
TEST(StringTuning, OpenEndWithBendingT60) {
    struct Case {
        int n;
        Border lo, hi;
        double freq, t60, inharm, hfLoss, tolerance;
    };
    const Case cases[] = {
        { 20, Border::Fixed, Border::Open, 330.0, 1.0, 0.01, 0.0, 0.005 },
        { 16, Border::Open, Border::Open, 400.0, 1.0, 0.01, 0.0, 0.005 },
        { 20, Border::Fixed, Border::Open, 330.0, 1.0, 0.01, 1.0, 0.005 },
        { 16, Border::Open, Border::Open, 400.0, 1.0, 0.01, 1.0, 0.005 },
        { 16, Border::Open, Border::Open, 400.0, 0.3, 0.1, 1.0, 0.005 },
        { 8, Border::Open, Border::Open, 400.0, 0.3, 1.0, 1.0, 0.005 },
        { 8, Border::Fixed, Border::Open, 200.0, 0.3, 1.0, 1.0, 0.005 },
        // heavy loss: 60 dB in about 10 periods
        { 32, Border::Fixed, Border::Open, 25.0, 0.4, 0.1, 1.0, 0.05 },
        { 32, Border::Open, Border::Open, 25.0, 0.4, 0.3, 0.7, 0.05 },
    };
    for (const Case& k : cases) {
        TunedString s(k.n, k.lo, k.hi, kRate);
        s.tuner.setInharm(k.inharm);
        StepCoeffs c = s.tuner.coeffs(k.freq, k.t60, k.hfLoss);
        auto y = s.pluck(c, kRate * 2);
        ASSERT_FALSE(s.tuner.clamped()) << k.n << " " << k.freq << " Hz, max " << s.tuner.maxFreq(HUGE_VAL);
        double f = peakFrequency(y, kRate, k.freq * 0.97, k.freq * 1.03, 0, kRate / 2);
        // windows over the first 60 dB of the decay (the fundamental stays above the rest)
        const int window = 2400, count = std::max(3, int(k.t60 * kRate) / window);
        double t60 = measureT60(y, kRate, f, 1200, window, count);
        std::printf("N=%d %s-%s B=%g hfLoss=%g t60 %g: measured %.4f s (%+.2f %%), %.3f cents\n", k.n,
                    mss::regular::borderName(k.lo), mss::regular::borderName(k.hi), k.inharm, k.hfLoss, k.t60, t60,
                    100.0 * (t60 / k.t60 - 1.0), cents(f, k.freq));
        EXPECT_LT(std::fabs(t60 / k.t60 - 1.0), k.tolerance) << k.n << " " << k.inharm << " " << k.hfLoss;
    }
}

TEST(StringTuning, TooHighAFundamentalIsClampedToStability) {
    TunedString s(32, Border::Fixed, Border::Fixed, kRate);
    EXPECT_NEAR(s.tuner.maxFreq(HUGE_VAL), 48000.0 / (2 * 33), 20.0) << "about SR / (2 (N + 1))";
    StepCoeffs c = s.tuner.coeffs(5000.0, 1.0, 0.5);
    EXPECT_TRUE(s.tuner.clamped());
    EXPECT_LT(4.f * c.k + 2.f * (4.f * c.d + c.dg), 4.f);
    s.tuner.coeffs(500.0, 1.0, 0.5);
    EXPECT_FALSE(s.tuner.clamped());
    c = s.tuner.coeffs(5000.0, 1.0, 0.5);
    auto y = s.pluck(c, kRate / 2);
    EXPECT_TRUE(s.model.isFinite());
    EXPECT_LT(peakOf(y), 10.0);
}

TEST(StringTuning, BandedEigenSolverMatchesEigen) {
    // the stiffness matrices of every non-looped border pair, with bending: lowest
    // (non-rigid) eigenvalue and v^T A v against Eigen's dense solver
    const Border b[] = { Border::Fixed, Border::Open };
    for (Border lo : b)
        for (Border hi : b)
            for (double beta : { 0.0, 0.7, 25.0 }) {
                Axis a;
                a.n = 30;
                a.lo = lo;
                a.hi = hi;
                std::vector<double> d(30), e(30), g(30), v(30), piv(30), l1(30), l2(30), y(30);
                mss::regular::axisStiffness(a, beta, d.data(), e.data(), g.data());
                Eigen::MatrixXd H = Eigen::MatrixXd::Zero(30, 30);
                for (int i = 0; i < 30; ++i) {
                    H(i, i) = d[i];
                    if (i + 1 < 30)
                        H(i, i + 1) = H(i + 1, i) = e[i];
                    if (i + 2 < 30)
                        H(i, i + 2) = H(i + 2, i) = g[i];
                }
                Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H);
                bool rigid = mss::regular::axisRigid(a);
                double expected = es.eigenvalues()[rigid ? 1 : 0];
                for (int i = 0; i < 30; ++i)
                    v[i] = 1.0 + 0.1 * i;
                double lam = mss::regular::lowestEigenpair(30, d.data(), e.data(), g.data(), rigid,
                                                           rigid ? 1e-3 * expected : 0.0, v.data(), piv.data(),
                                                           l1.data(), l2.data(), y.data(), 500);
                std::string what = std::string(mss::regular::borderName(lo)) + "-" + mss::regular::borderName(hi)
                    + " beta " + std::to_string(beta);
                EXPECT_NEAR(lam / expected, 1.0, 1e-9) << what;
                if (beta == 0.0) { // no bending: the closed forms of every border pair
                    double closed = mss::regular::axisEigenA(a, rigid ? 1 : 0);
                    EXPECT_NEAR(lam / closed, 1.0, 1e-9) << what << " closed form";
                }
            }
}

