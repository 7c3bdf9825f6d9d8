// Readout (mss_readout.hpp): probes equal the engine's state and quantities computed here
// from it independently (in double), statistics equal those computed here over the same
// probed values, pmpd's tests (docs/pmpd-scenarios.md §S18) count and mask what they
// should, the driver leaves the network bit-identical, and malformed readout sections are
// refused.
#include "mss_readout.hpp"
#include "model_packer.hpp"
#include "test_helpers.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <initializer_list>
#include <random>
#include <vector>

using namespace mss_test;
using mss::Quantity;

namespace {

using Section = ReadoutSection;
constexpr float kNone = ReadoutSection::kNone;
constexpr float kNorm = ReadoutSection::kNorm;

// A network loaded from a packed model plus its readout, with their memory.
template <int Dim> struct Rig {
    Model<Dim> model;
    std::vector<char> memory;
    mss::Readout<Dim> ro;
    mss::readout::Counts counts;
    std::string error;
    int outlets;

    Rig(const Packer& p, int numOutlets): model(p.inlets, numOutlets, 1, makeCapacity(64, 256, 64)), outlets(numOutlets) {}

    bool load(const std::vector<float>& buf) {
        mss::Error err;
        if (!mss::loadModel(buf.data(), long(buf.size()), model.numInlets, outlets, model.net, err)) {
            error = err.text();
            return false;
        }
        mss::ModelHeader h;
        mss::readHeader(buf.data(), long(buf.size()), h, err);
        const float* sec = buf.data() + h.readoutOffset;
        // as the UGen does: counted, given memory, checked, loaded
        if (!mss::Readout<Dim>::measure(sec, h.readoutSize, h.counts, outlets, counts, err, {})) {
            error = err.text();
            return false;
        }
        memory.assign(mss::Readout<Dim>::bytesNeeded(counts, model.net.capacity().masses), 0);
        EXPECT_TRUE(ro.init(memory.data(), memory.size(), counts, model.net.capacity().masses));
        if (!ro.check(sec, h.readoutSize, h.counts, outlets, counts, err)) {
            error = err.text();
            return false;
        }
        EXPECT_TRUE(ro.load(sec, h.readoutSize, counts, model.net));
        return true;
    }

    // n samples through the network observed by the readout; outputs per outlet.
    Channels run(int n) {
        static const float zero = 0.f;
        std::vector<mss::Signal> in(std::size_t(model.numInlets), mss::Signal { &zero, 0 });
        Channels out(std::size_t(outlets), std::vector<float>(std::size_t(n), 0.f));
        std::vector<float*> ptr;
        for (auto& o : out)
            ptr.push_back(o.data());
        ro.process(model.net, in.data(), nullptr, 0, ptr.data(), outlets, n, 1);
        return out;
    }

    std::vector<float> slots() {
        std::vector<float> s(std::size_t(ro.numSlots()) + 2, 12345.f);
        ro.writeSlots(model.net, s.data(), ro.numSlots());
        return s;
    }
};

// A 2D random network: 8 masses (one fixed), a chain of links and NLlinks between
// random pairs, with damping; initial velocities so it moves from the start.
Packer randomNetwork2D(unsigned seed) {
    Packer p;
    p.dim = 2;
    p.inlets = 0;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1, 1);
    const int n = 8;
    for (int i = 0; i < n; ++i)
        p.mass(i == 0 ? 0.f : 1.f + 0.2f * float(i), { 2 * u(rng), 2 * u(rng) }, { 0.01f * u(rng), 0.01f * u(rng) },
               {}, 0.f, 0.f);
    for (int i = 0; i + 1 < n; ++i)
        p.links.push_back({ float(i), float(i + 1), 0.02f, 0.01f, 0.8f, 0.f });
    p.links.push_back({ 0, 5, 0.01f, 0.f, 1.5f, 0.f });
    p.nlLinks.push_back({ 1, 4, 0.03f, 0.02f, 1.5f, 1.0f, 0.f, 10.f, 0.f });
    p.nlLinks.push_back({ 2, 6, 0.01f, 0.f, 0.5f, 0.5f, 0.f, 10.f, 0.f });
    return p;
}

double len2(double x, double y) { return std::sqrt(x * x + y * y); }

// A 2D model of still masses {M, x, y}, without inlets.
Packer stillMasses2D(std::initializer_list<std::array<float, 3>> masses) {
    Packer p;
    p.dim = 2;
    p.inlets = 0;
    for (const auto& m : masses)
        p.mass(m[0], { m[1], m[2] }, {}, {}, 0, 0);
    return p;
}

// The first n values of v.
std::vector<float> head(const std::vector<float>& v, std::size_t n) { return std::vector<float>(v.begin(), v.begin() + long(n)); }

} // namespace

TEST(Readout, ProbesEqualEngineStateAndIndependentQuantities) {
    Packer p = randomNetwork2D(3);
    Section s;
    s.selection(0, { 0, 1, 2, 3, 4, 5, 6, 7 });
    s.selection(1, { 0, 1, 2, 3, 4, 5, 6, 7 });
    s.selection(2, { 0, 1 });
    s.probe(0, Quantity::Pos, 0, 0);  // outlets 0..7
    s.probe(0, Quantity::Pos, 1, 8);  // 8..15
    s.probe(0, Quantity::Vel, kNorm, 16); // 16..23
    s.probe(0, Quantity::Dist, kNorm, 24, false, 1.f, { 0.5f, -0.25f, 0 }); // 24..31
    s.probe(1, Quantity::Length, kNorm, 32); // 32..39
    s.probe(1, Quantity::Elong, 0, 40);      // 40..47
    s.probe(1, Quantity::LinkForce, 0, 48);  // 48..55
    s.probe(2, Quantity::Length, 0, 56);     // x_a - x_b: 56..57
    s.probe(0, Quantity::Force, 0, 58, true); // also slots 0..7
    s.probe(0, Quantity::Kinetic, 0, kNone, true); // slots 8..15
    p.readout = s.d;
    const int outlets = 66;
    // linear links first at their start length: the first p.links' Lprev must be what the
    // model holds (0 here: the first sample's damper sees the whole length; fine for the test)
    Rig<2> rig(p, outlets);
    ASSERT_TRUE(rig.load(p.pack())) << rig.error;
    EXPECT_EQ(rig.ro.numSlots(), 16);
    auto& net = rig.model.net;
    for (int step = 0; step < 50; ++step) {
        std::vector<float> vBefore[2];
        for (int a = 0; a < 2; ++a)
            for (int i = 0; i < 8; ++i)
                vBefore[a].push_back(net.velocity(a, i));
        Channels out = rig.run(1);
        std::vector<float> slots = rig.slots();
        for (int i = 0; i < 8; ++i) {
            const double x = net.position(0, i), y = net.position(1, i);
            const double vx = net.velocity(0, i), vy = net.velocity(1, i);
            EXPECT_EQ(out[std::size_t(i)][0], net.position(0, i)) << "pos x, mass " << i;
            EXPECT_EQ(out[std::size_t(8 + i)][0], net.position(1, i)) << "pos y, mass " << i;
            EXPECT_NEAR(out[std::size_t(16 + i)][0], len2(vx, vy), 1e-6) << "speed, mass " << i;
            EXPECT_NEAR(out[std::size_t(24 + i)][0], len2(x - 0.5, y + 0.25), 1e-5) << "distance, mass " << i;
            const double M = i == 0 ? 0.0 : 1.0 + 0.2 * i;
            EXPECT_NEAR(out[std::size_t(58 + i)][0], M * (vx - vBefore[0][std::size_t(i)]), 1e-6) << "force x " << i;
            EXPECT_EQ(slots[std::size_t(i)], out[std::size_t(58 + i)][0]) << "slot = output, force, mass " << i;
            EXPECT_NEAR(slots[std::size_t(8 + i)], 0.5 * M * (vx * vx + vy * vy), 1e-7) << "kinetic " << i;
        }
        EXPECT_EQ(slots[16], 12345.f) << "nothing written beyond the slots";
        for (int l = 0; l < 8; ++l) {
            const int a = int(p.links[std::size_t(l)][0]), b = int(p.links[std::size_t(l)][1]);
            const double dx = double(net.position(0, b)) - net.position(0, a);
            const double dy = double(net.position(1, b)) - net.position(1, a);
            const double L = len2(dx, dy), L0 = p.links[std::size_t(l)][4];
            EXPECT_NEAR(out[std::size_t(32 + l)][0], L, 1e-5) << "length, link " << l;
            EXPECT_NEAR(out[std::size_t(40 + l)][0], L - L0, 1e-5) << "elongation, link " << l;
            const double F = p.links[std::size_t(l)][2] * (L - L0) + p.links[std::size_t(l)][3] * (L - net.linkPrev(l));
            EXPECT_NEAR(out[std::size_t(48 + l)][0], F, 1e-6) << "force, link " << l;
        }
        for (int l = 0; l < 2; ++l) {
            const int a = int(p.nlLinks[std::size_t(l)][0]), b = int(p.nlLinks[std::size_t(l)][1]);
            EXPECT_EQ(out[std::size_t(56 + l)][0], net.position(0, a) - net.position(0, b)) << "NL length x " << l;
        }
    }
}

// The link forces read at one state are the forces the next step applies: summed on
// each mass, they give M times its next velocity change (no bounds, no DEnv here).
TEST(Readout, LinkForcesPredictTheNextStep) {
    Packer p = randomNetwork2D(5);
    Section s;
    s.selection(1, { 0, 1, 2, 3, 4, 5, 6, 7 });
    s.selection(2, { 0, 1 });
    s.selection(0, { 0, 1, 2, 3, 4, 5, 6, 7 });
    s.probe(0, Quantity::LinkForce, 0, 0);  // 0..7
    s.probe(1, Quantity::LinkForce, 0, 8);  // 8..9
    s.probe(2, Quantity::Force, 0, 11);     // 11..18 x
    s.probe(2, Quantity::Force, 1, 19);     // 19..26 y
    p.readout = s.d;
    Rig<2> rig(p, 27);
    ASSERT_TRUE(rig.load(p.pack())) << rig.error;
    auto& net = rig.model.net;
    Channels prev = rig.run(1);
    for (int step = 0; step < 40; ++step) {
        // expected force on each mass from the link force readouts of the previous state
        std::vector<double> fx(8, 0.0), fy(8, 0.0);
        std::vector<float> x0(8), y0(8);
        for (int i = 0; i < 8; ++i) {
            x0[std::size_t(i)] = net.position(0, i);
            y0[std::size_t(i)] = net.position(1, i);
        }
        auto addLink = [&](int a, int b, double F) {
            double dx = double(x0[std::size_t(b)]) - x0[std::size_t(a)], dy = double(y0[std::size_t(b)]) - y0[std::size_t(a)];
            double L = len2(dx, dy);
            fx[std::size_t(a)] += F * dx / L;
            fy[std::size_t(a)] += F * dy / L;
            fx[std::size_t(b)] -= F * dx / L;
            fy[std::size_t(b)] -= F * dy / L;
        };
        for (int l = 0; l < 8; ++l)
            addLink(int(p.links[std::size_t(l)][0]), int(p.links[std::size_t(l)][1]), prev[std::size_t(l)][0]);
        for (int l = 0; l < 2; ++l)
            addLink(int(p.nlLinks[std::size_t(l)][0]), int(p.nlLinks[std::size_t(l)][1]), prev[std::size_t(8 + l)][0]);
        Channels out = rig.run(1);
        for (int i = 1; i < 8; ++i) { // mass 0 is fixed: its force reads 0
            EXPECT_NEAR(out[std::size_t(11 + i)][0], fx[std::size_t(i)], 2e-6) << "step " << step << " mass " << i;
            EXPECT_NEAR(out[std::size_t(19 + i)][0], fy[std::size_t(i)], 2e-6) << "step " << step << " mass " << i;
        }
        EXPECT_EQ(out[11][0], 0.f);
        prev = out;
    }
}

TEST(Readout, StatisticsEqualTheirComputationOverTheProbedValues) {
    Packer p = randomNetwork2D(9);
    Section s;
    s.selection(0, { 1, 2, 3, 4, 5, 6, 7 });
    s.selection(1, { 0, 1, 2, 3, 4, 5, 6, 7 });
    const float qs[][2] = { { float(Quantity::Pos), 0 }, { float(Quantity::Pos), 1 }, { float(Quantity::Pos), kNorm },
                            { float(Quantity::Vel), kNorm }, { float(Quantity::Force), kNorm } };
    int outlet = 0;
    for (const auto& q : qs) {
        s.probe(0, Quantity(int(q[0])), q[1], float(outlet));
        outlet += 7;
    }
    s.probe(1, Quantity::Length, kNorm, float(outlet));
    outlet += 8;
    s.probe(1, Quantity::Potential, 0, float(outlet));
    outlet += 8;
    s.probe(0, Quantity::Kinetic, 0, float(outlet));
    outlet += 7;
    const int firstStat = outlet;
    for (const auto& q : qs)
        for (auto st : { mss::StatKind::Mean, mss::StatKind::Std, mss::StatKind::Min, mss::StatKind::Max })
            s.stat(0, Quantity(int(q[0])), q[1], st, float(outlet++));
    s.stat(1, Quantity::Length, kNorm, mss::StatKind::Mean, float(outlet++));
    s.stat(1, Quantity::Length, kNorm, mss::StatKind::Std, float(outlet++));
    s.stat(1, Quantity::Potential, 0, mss::StatKind::Sum, float(outlet++));
    s.stat(0, Quantity::Kinetic, 0, mss::StatKind::Sum, float(outlet++), kNone, true);
    p.readout = s.d;
    Rig<2> rig(p, outlet);
    ASSERT_TRUE(rig.load(p.pack())) << rig.error;
    auto stats = [](const std::vector<double>& v) {
        double m = 0, q = 0, lo = v[0], hi = v[0];
        for (double x : v) {
            m += x;
            lo = std::min(lo, x);
            hi = std::max(hi, x);
        }
        m /= double(v.size());
        for (double x : v)
            q += (x - m) * (x - m);
        return std::vector<double> { m, std::sqrt(q / double(v.size())), lo, hi };
    };
    for (int block = 0; block < 20; ++block) {
        Channels out = rig.run(16);
        for (int smp = 0; smp < 16; ++smp) {
            auto column = [&](int from, int n) {
                std::vector<double> v;
                for (int k = 0; k < n; ++k)
                    v.push_back(out[std::size_t(from + k)][std::size_t(smp)]);
                return v;
            };
            int o = firstStat;
            for (int q = 0; q < 5; ++q) {
                std::vector<double> want = stats(column(q * 7, 7));
                for (int k = 0; k < 4; ++k, ++o) {
                    EXPECT_NEAR(out[std::size_t(o)][std::size_t(smp)], want[std::size_t(k)],
                                1e-6 * (1 + std::fabs(want[std::size_t(k)])))
                        << "quantity " << q << " stat " << k;
                }
            }
            std::vector<double> L = stats(column(35, 8));
            EXPECT_NEAR(out[std::size_t(o++)][std::size_t(smp)], L[0], 1e-6);
            EXPECT_NEAR(out[std::size_t(o++)][std::size_t(smp)], L[1], 1e-6);
            double pot = 0, kin = 0;
            for (double v : column(43, 8))
                pot += v;
            for (double v : column(51, 7))
                kin += v;
            EXPECT_NEAR(out[std::size_t(o++)][std::size_t(smp)], pot, 1e-6 * (1 + pot));
            EXPECT_NEAR(out[std::size_t(o++)][std::size_t(smp)], kin, 1e-6 * (1 + kin));
        }
    }
    Channels last = rig.run(1);
    EXPECT_EQ(rig.slots()[0], last[std::size_t(outlet - 1)][0]) << "the slot holds the same statistic";
}

// docs/pmpd-scenarios.md §S18: masses (0,0) a mobile, (3,0) b mobile, (5,1) a fixed.
TEST(Readout, PmpdTestsCountAndMask) {
    Packer p = stillMasses2D({ { 1, 0, 0 }, { 1, 3, 0 }, { 0, 5, 1 } });
    p.links.push_back({ 0, 1, 0, 0, 3, 3 }); // probes: K = D = 0
    p.links.push_back({ 0, 2, 0, 0, 0, 0 });
    const float Ge = 0, Lt = 1, Eq = 2, Gt = 3;
    Section s;
    s.selection(0, { 0, 1, 2 }); // all
    s.selection(0, { 0, 2 });    // group a
    s.test(0, true, { { float(Quantity::Pos), 0, Ge, 1, 0, 0, 0 } });                           // test 0 posXSup 1
    s.test(1, true, { { float(Quantity::Mobile), 0, Eq, 1, 0, 0, 0 } });                        // test 1 Id a mobile 1
    s.test(0, false, { { float(Quantity::Pos), 0, Lt, 4, 0, 0, 0 } });                          // test 2 posXInf 4
    s.test(0, false, { { float(Quantity::NumLinks), 0, Gt, 1, 0, 0, 0 } });                     // test 3 nbLinkSup 1
    s.test(0, false, { { float(Quantity::Dist), kNorm, Lt, 3.5f, 3, 1, 0 },                     // test 4 combined
                       { float(Quantity::Mass), 0, Gt, 0, 0, 0, 0 } });
    s.stat(0, Quantity::Pos, 0, mss::StatKind::Count, 0, 0);
    s.stat(1, Quantity::Pos, 0, mss::StatKind::Count, 1, 1);
    s.stat(0, Quantity::Pos, 0, mss::StatKind::Count, 2, 2);
    s.stat(0, Quantity::Pos, 0, mss::StatKind::Count, 3, 3);
    s.stat(0, Quantity::Pos, 0, mss::StatKind::Count, 4, 4);
    s.stat(0, Quantity::Pos, 0, mss::StatKind::Mean, 5, 0); // mean x of those passing test 0
    p.readout = s.d;
    Rig<2> rig(p, 6);
    ASSERT_TRUE(rig.load(p.pack())) << rig.error;
    std::vector<float> slots = rig.slots();
    ASSERT_EQ(rig.ro.numSlots(), 5);
    EXPECT_EQ(head(slots, 5), (std::vector<float> { 0, 1, 1, 1, 0 }))
        << "masks: posXSup 1 over all, mobile over group a";
    // the readout values before any step (the init sample's view)
    std::vector<float*> ptr;
    Channels out(6, std::vector<float>(1, 0.f));
    for (auto& o : out)
        ptr.push_back(o.data());
    rig.ro.writeOutputs(rig.model.net, ptr.data(), 6, 0);
    EXPECT_EQ(out[0][0], 2.f) << "posXSup 1";
    EXPECT_EQ(out[1][0], 1.f) << "Id a mobile 1";
    EXPECT_EQ(out[2][0], 2.f) << "posXInf 4";
    EXPECT_EQ(out[3][0], 1.f) << "nbLinkSup 1: only mass 0 has 2 links";
    EXPECT_EQ(out[4][0], 2.f) << "within 3.5 of (3, 1) and mobile: masses 0 and 1 (2 is fixed)";
    EXPECT_EQ(out[5][0], 4.f) << "mean x of masses 1 and 2";
}

TEST(Readout, S18MeanAndStd) {
    Packer p = stillMasses2D({ { 1, 0, 0 }, { 1, 3, 4 } });
    Section s;
    s.selection(0, { 0, 1 });
    for (float axis : { 0.f, 1.f, kNorm })
        for (auto st : { mss::StatKind::Mean, mss::StatKind::Std })
            s.stat(0, Quantity::Pos, axis, st, kNone, kNone, true);
    p.readout = s.d;
    Rig<2> rig(p, 1);
    ASSERT_TRUE(rig.load(p.pack())) << rig.error;
    std::vector<float> slots = rig.slots();
    EXPECT_EQ(head(slots, 6), (std::vector<float> { 1.5f, 1.5f, 2, 2, 2.5f, 2.5f }))
        << "massPosMean 1.5 2 2.5, massPosStd 1.5 2 2.5";
}

// The driver only adds outputs: the network and its bindings run bit-identically.
TEST(Readout, DriverKeepsTheNetworkBitIdentical) {
    Packer p = randomNetwork2D(21);
    p.outs.push_back({ 0, 0, 0, 3, 1 });
    p.outs.push_back({ 1, 1, 1, 5, 2 });
    Packer q = p;
    Section s;
    s.selection(0, { 0, 1, 2, 3, 4, 5, 6, 7 });
    s.probe(0, Quantity::Accel, kNorm, 2, true);
    q.readout = s.d;
    Rig<2> plain(p, 10), read(q, 10);
    ASSERT_TRUE(plain.load(p.pack())) << plain.error;
    ASSERT_TRUE(read.load(q.pack())) << read.error;
    Channels a = plain.model.run(300), b = read.run(300);
    for (int o = 0; o < 2; ++o)
        for (int smp = 0; smp < 300; ++smp) {
            ASSERT_TRUE(Snapshot::bitEqual({ a[std::size_t(o)][std::size_t(smp)] }, { b[std::size_t(o)][std::size_t(smp)] }));
        }
    EXPECT_TRUE(snapshot(plain.model.net) == snapshot(read.model.net));
}

namespace {

// Each case: a section that must be refused, and why.
struct MalformedCase {
    const char* why;
    Section (*make)();
};

Section okSection() {
    Section s;
    s.selection(0, { 0, 1 });
    s.probe(0, Quantity::Pos, 0, 0);
    return s;
}

const MalformedCase kMalformed[] = {
    // clang-format off
    { "mass index out of range", [] { Section s; s.selection(0, { 0, 99 }); return s; } },
    { "a link quantity on masses", [] { Section s; s.selection(0, { 0 }); s.probe(0, Quantity::Length, 0, 0); return s; } },
    { "outlets 2..4 of 4", [] { Section s; s.selection(0, { 0, 1, 2 }); s.probe(0, Quantity::Pos, 0, 2); return s; } },
    { "selection not declared", [] { Section s; s.probe(0, Quantity::Pos, 0, 0); return s; } },
    { "truncated", [] { Section s = okSection(); s.d.pop_back(); return s; } },
    { "axis z in 2D", [] { Section s; s.selection(0, { 0 }); s.probe(0, Quantity::Pos, 2, 0); return s; } },
    { "a stat with a test of another selection", [] {
          Section s;
          s.selection(0, { 0, 1 });
          s.selection(0, { 2 });
          s.test(0, false, { { 0, 0, 0, 1, 0, 0, 0 } });
          s.stat(1, Quantity::Pos, 0, mss::StatKind::Count, 0, 0);
          return s;
      } },
    { "non-finite", [] { Section s = okSection(); s.d[4] = NAN; return s; } },
    { "unknown record type", [] { Section s; s.record(7, { 1, 2 }); return s; } },
    // clang-format on
};

bool refused(const Section& s, int outlets = 4) {
    Packer p = randomNetwork2D(1);
    p.readout = s.d;
    Rig<2> rig(p, outlets);
    return !rig.load(p.pack());
}

} // namespace

TEST(Readout, MalformedSectionsAreRefused) {
    EXPECT_FALSE(refused(okSection())) << "the well-formed section the cases break";
    for (const MalformedCase& c : kMalformed) {
        EXPECT_TRUE(refused(c.make())) << c.why;
    }
}

// Elements removed live (reset) read 0, never stale memory.
TEST(Readout, RemovedElementsReadZero) {
    Packer p = randomNetwork2D(2);
    Section s;
    s.selection(0, { 3, 4 });
    s.probe(0, Quantity::Pos, 0, 0, true);
    s.stat(0, Quantity::Pos, 0, mss::StatKind::Count, 2);
    p.readout = s.d;
    Rig<2> rig(p, 3);
    ASSERT_TRUE(rig.load(p.pack())) << rig.error;
    rig.model.msg("reset");
    Channels out = rig.run(4);
    for (int o = 0; o < 3; ++o) {
        EXPECT_EQ(out[std::size_t(o)][3], 0.f);
    }
    EXPECT_EQ(rig.slots()[0], 0.f);
}

// The section follows the model behind a marker and its size: buffers without one (older
// ones, or a model in a larger Buffer of zeros) load with no readout; a bad size is refused.
TEST(Readout, SectionFramingIsValidated) {
    Packer p = randomNetwork2D(5);
    auto header = [](const std::vector<float>& b, mss::ModelHeader& h, std::string& msg) {
        mss::Error err;
        const bool ok = mss::readHeader(b.data(), long(b.size()), h, err);
        msg = ok ? std::string() : std::string(err.text());
        return ok;
    };
    mss::ModelHeader h;
    std::string msg;
    std::vector<float> plain = p.pack();
    std::vector<float> padded = plain;
    padded.resize(plain.size() + 64, 0.f);
    ASSERT_TRUE(header(padded, h, msg)) << msg;
    EXPECT_EQ(h.readoutSize, 0);
    EXPECT_EQ(h.totalSize, long(plain.size()));

    Section s;
    s.selection(0, { 0, 1 });
    s.probe(0, Quantity::Pos, 0, 0);
    p.readout = s.d;
    std::vector<float> with = p.pack();
    ASSERT_EQ(with.size(), plain.size() + 2 + s.d.size());
    ASSERT_TRUE(header(with, h, msg)) << msg;
    EXPECT_EQ(h.readoutOffset, long(plain.size()) + 2);
    EXPECT_EQ(h.readoutSize, int(s.d.size()));
    const int at = p.readoutMarkerOffset();
    EXPECT_EQ(with[std::size_t(at)], mss::format::kReadoutMarker);

    std::vector<float> cut(with.begin(), with.end() - 1);
    EXPECT_FALSE(header(cut, h, msg)) << "records cut off";
    EXPECT_NE(msg.find("readout"), std::string::npos) << msg;
    std::vector<float> noSize(with.begin(), with.begin() + at + 1);
    EXPECT_FALSE(header(noSize, h, msg)) << "marker without a size";
    EXPECT_NE(msg.find("readout"), std::string::npos) << msg;
    for (float bad : { -1.f, 2.5f, float(NAN), float(INFINITY), 1e9f }) {
        std::vector<float> b = with;
        b[std::size_t(at) + 1] = bad;
        EXPECT_FALSE(header(b, h, msg)) << "size " << bad;
        EXPECT_NE(msg.find("readout"), std::string::npos) << msg;
    }
}

// A double state (model precision 64) has a double readout: its values are the double
// state's, computed here from that state.
TEST(Readout, DoubleStateReadsItsOwnState) {
    Packer p = randomNetwork2D(7);
    p.precision = 64.f;
    Section s;
    s.selection(0, { 0, 1, 2, 3, 4, 5, 6, 7 });
    s.selection(1, { 0, 1, 2, 3, 4, 5, 6, 7 });
    s.probe(0, Quantity::Pos, 0, 0);                // outlets 0..7
    s.probe(1, Quantity::Length, kNorm, 8);          // 8..15
    s.probe(0, Quantity::Kinetic, 0, kNone, true);   // slots 0..7
    p.readout = s.d;
    const int outlets = 16;
    const std::vector<float> buf = p.pack();
    mss::ModelHeader h;
    mss::Error err;
    ASSERT_TRUE(mss::readHeader(buf.data(), long(buf.size()), h, err)) << err.text();
    ASSERT_TRUE(h.doublePrecision);
    const mss::Capacity cap = makeCapacity(64, 256, 64);
    std::vector<char> netMemory(mss::Network<2, double>::bytesNeeded(cap));
    mss::Network<2, double> net;
    ASSERT_TRUE(net.init(netMemory.data(), netMemory.size(), cap));
    ASSERT_TRUE(mss::loadModel(buf.data(), long(buf.size()), 0, outlets, net, err)) << err.text();
    mss::readout::Counts counts;
    const float* sec = buf.data() + h.readoutOffset;
    ASSERT_TRUE((mss::Readout<2, double>::measure(sec, h.readoutSize, h.counts, outlets, counts, err, {})));
    std::vector<char> roMemory(mss::Readout<2, double>::bytesNeeded(counts, cap.masses));
    mss::Readout<2, double> ro;
    ASSERT_TRUE(ro.init(roMemory.data(), roMemory.size(), counts, cap.masses));
    ASSERT_TRUE(ro.check(sec, h.readoutSize, h.counts, outlets, counts, err)) << err.text();
    ASSERT_TRUE(ro.load(sec, h.readoutSize, counts, net));
    Channels out(std::size_t(outlets), std::vector<float>(1, 0.f));
    std::vector<float*> ptr;
    for (int step = 0; step < 50; ++step) {
        ptr.clear();
        for (auto& o : out) {
            o[0] = 0.f;
            ptr.push_back(o.data());
        }
        ro.process(net, nullptr, nullptr, 0, ptr.data(), outlets, 1, 1);
        std::vector<float> slots(8, 0.f);
        ro.writeSlots(net, slots.data(), 8);
        for (int i = 0; i < 8; ++i) {
            EXPECT_EQ(out[std::size_t(i)][0], float(net.position(0, i))) << "pos x, mass " << i;
            const double vx = net.velocity(0, i), vy = net.velocity(1, i);
            const double Mf = i == 0 ? 0.0 : double(1.f + 0.2f * float(i));
            const double kinetic = 0.5 * Mf * (vx * vx + vy * vy); // a slot holds it as a float
            EXPECT_NEAR(slots[std::size_t(i)], kinetic, 6e-8 * kinetic + 1e-30) << "kinetic " << i;
        }
        for (int l = 0; l < 8; ++l) {
            const int a = int(p.links[std::size_t(l)][0]), b = int(p.links[std::size_t(l)][1]);
            const double L = len2(net.position(0, b) - net.position(0, a), net.position(1, b) - net.position(1, a));
            EXPECT_NEAR(out[std::size_t(8 + l)][0], L, 1e-6 * (1.0 + L)) << "length, link " << l;
        }
    }
}

// xlinks in the readout (selection kind 3): the length, its rate and the centre computed
// here from the positions, the force the engine's last step gave, and numLinks counting
// every kind of link.
TEST(Readout, XLinkQuantities) {
    Packer p;
    p.dim = 2;
    p.mass(0.f, { 0, 0 }, {}, {}, 0, 0);
    p.mass(1.f, { 0.6f, 0.8f }, { 0.01f, -0.02f }, {}, 0, 0);
    p.mass(1.f, { -0.5f, 0.3f }, {}, {}, 0, 0);
    p.links.push_back({ 0, 2, 0.05f, 0, 0.4f, 0.6f });
    p.xlinks.push_back(Packer::xlink(mss::LawKind::Power, 0, 1, 0.1f, 0.01f, 0.7f, 1.f, 2));
    p.xlinks.push_back(Packer::xlink(mss::LawKind::Power, 1, 2, 0.2f, 0.f, 1.f, 1.f, 2));
    Section s;
    s.selection(3, { 0, 1 });
    s.selection(0, { 0, 1, 2 });
    s.probe(0, Quantity::Length, kNorm, 0);     // outlets 0, 1
    s.probe(0, Quantity::LinkForce, 0, 2);      // 2, 3
    s.probe(0, Quantity::ElongSpeed, 0, 4);     // 4, 5
    s.probe(0, Quantity::Centre, 1, 6);         // 6, 7
    s.probe(1, Quantity::NumLinks, 0, 8);       // 8, 9, 10
    p.readout = s.d;
    Rig<2> rig(p, 11);
    ASSERT_TRUE(rig.load(p.pack())) << rig.error;
    for (int step = 0; step < 20; ++step) {
        Channels out = rig.run(1);
        const auto& net = rig.model.net;
        for (int x = 0; x < 2; ++x) {
            const int a = x == 0 ? 0 : 1, b = x == 0 ? 1 : 2;
            const double dx = double(net.position(0, a)) - net.position(0, b);
            const double dy = double(net.position(1, a)) - net.position(1, b);
            const double L = std::sqrt(dx * dx + dy * dy);
            EXPECT_NEAR(out[std::size_t(x)][0], L, 1e-6) << "length " << x;
            EXPECT_EQ(out[std::size_t(2 + x)][0], float(net.xlink(x).force)) << "force " << x;
            EXPECT_NEAR(out[std::size_t(4 + x)][0], L - double(net.xlink(x).lPrev), 1e-6) << "rate " << x;
            EXPECT_NEAR(out[std::size_t(6 + x)][0], 0.5 * (double(net.position(1, a)) + net.position(1, b)), 1e-6);
        }
        EXPECT_NE(out[2][0], 0.f) << "xlink 0 pulls";
    }
    Channels last = rig.run(1);
    EXPECT_EQ(last[8][0], 2.f) << "mass 0: a link and an xlink";
    EXPECT_EQ(last[9][0], 2.f) << "mass 1: two xlinks";
    EXPECT_EQ(last[10][0], 2.f) << "mass 2: a link and an xlink";
}
