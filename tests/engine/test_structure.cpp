// pmpd's control objects' structure messages (mss_commands.hpp: delMass, delLink, addL,
// setPosSpherical). Expected values from pmpd's source (pmpd2d_core.c, pmpd3d_core.c:
// delMass removes every link with an end at the mass, then moves the later masses and
// links down one place, keeping their order; delLink likewise; pmpd*_set.c: addL,
// setPosSpherical), worked out by hand for the scenes below, and checked against a
// network built directly in the order pmpd leaves.
#include "test_helpers.hpp"

#include <cmath>
#include <limits>

using mss_test::Model;

namespace {

// Five masses in a row (x = 0, 1, 2, 3, 4 on the first axis, a little off it in 2D/3D so
// lengths differ), pmpd links 0-1, 1-2, 2-3, 3-4, 0-4, 1-3, each its own K.
template <int Dim> void fiveInARow(Model<Dim>& m) {
    m.net.setStepOrder(mss::StepOrder::Control);
    for (int i = 0; i < 5; ++i) {
        std::vector<float> args { 1.f + 0.25f * float(i) };
        for (int a = 0; a < Dim; ++a)
            args.push_back(a == 0 ? float(i) : 0.1f * float(i * i) * float(a));
        if (Dim > 1)
            args.push_back(0);
        m.msg("mass", args);
    }
    const int ends[6][2] = { { 0, 1 }, { 1, 2 }, { 2, 3 }, { 3, 4 }, { 0, 4 }, { 1, 3 } };
    for (int k = 0; k < 6; ++k)
        m.msg("pmpdLink", { float(ends[k][0]), float(ends[k][1]), 0.01f * float(k + 1), 0.001f });
}

// What pmpd leaves after delMass 2: masses 0 1 3 4 (now 0 1 2 3); links 0-1, 3-4 (now
// 2-3), 0-4 (now 0-3), 1-3 (now 1-2), in that order; 1-2 and 2-3 are gone.
template <int Dim> void afterDelMass2(Model<Dim>& m) {
    m.net.setStepOrder(mss::StepOrder::Control);
    for (int i : { 0, 1, 3, 4 }) {
        std::vector<float> args { 1.f + 0.25f * float(i) };
        for (int a = 0; a < Dim; ++a)
            args.push_back(a == 0 ? float(i) : 0.1f * float(i * i) * float(a));
        if (Dim > 1)
            args.push_back(0);
        m.msg("mass", args);
    }
    // K as fiveInARow computes it (0.01f * 5 is not the float nearest 0.05)
    m.msg("pmpdLink", { 0, 1, 0.01f * 1.f, 0.001f });
    m.msg("pmpdLink", { 2, 3, 0.01f * 4.f, 0.001f });
    m.msg("pmpdLink", { 0, 3, 0.01f * 5.f, 0.001f });
    m.msg("pmpdLink", { 1, 2, 0.01f * 6.f, 0.001f });
}

template <int Dim> void expectSameState(const mss::Network<Dim>& a, const mss::Network<Dim>& b) {
    ASSERT_EQ(a.numMasses(), b.numMasses());
    ASSERT_EQ(a.numXLinks(), b.numXLinks());
    for (int i = 0; i < a.numMasses(); ++i)
        for (int k = 0; k < Dim; ++k) {
            EXPECT_EQ(a.position(k, i), b.position(k, i)) << "mass " << i << " axis " << k;
            EXPECT_EQ(a.velocity(k, i), b.velocity(k, i)) << "mass " << i << " axis " << k;
        }
    for (int l = 0; l < a.numXLinks(); ++l) {
        EXPECT_EQ(a.xlink(l).a, b.xlink(l).a) << "xlink " << l;
        EXPECT_EQ(a.xlink(l).b, b.xlink(l).b) << "xlink " << l;
        EXPECT_EQ(a.xlink(l).K, b.xlink(l).K) << "xlink " << l;
    }
    for (int i = 0; i < a.numMasses(); ++i) {
        EXPECT_EQ(a.numLinksAt(i), b.numLinksAt(i)) << "degree of mass " << i;
    }
}

template <int Dim> void delMassKeepsPmpdOrder() {
    Model<Dim> m(0, 1), ref(0, 1);
    fiveInARow(m);
    m.run(3); // the masses move a little first: the state moves with them
    m.msg("delMass", { 2 });
    EXPECT_EQ(m.changes.count, 1);
    EXPECT_EQ(m.changes.items[0].record, mss::kRecordRemoved);
    EXPECT_EQ(m.changes.items[0].index, 2);
    ASSERT_EQ(m.net.numMasses(), 4);
    ASSERT_EQ(m.net.numXLinks(), 4);
    const int ends[4][2] = { { 0, 1 }, { 2, 3 }, { 0, 3 }, { 1, 2 } };
    const float K[4] = { 0.01f * 1.f, 0.01f * 4.f, 0.01f * 5.f, 0.01f * 6.f };
    for (int l = 0; l < 4; ++l) {
        EXPECT_EQ(m.net.xlink(l).a, ends[l][0]) << "xlink " << l;
        EXPECT_EQ(m.net.xlink(l).b, ends[l][1]) << "xlink " << l;
        EXPECT_EQ(m.net.xlink(l).K, K[l]) << "xlink " << l;
    }
    // masses 3 and 4 are now 2 and 3, with their state
    ref.net.setStepOrder(mss::StepOrder::Control);
    // the state after 3 steps, recomputed: the five-mass model run alone
    Model<Dim> five(0, 1);
    fiveInARow(five);
    five.run(3);
    const int from[4] = { 0, 1, 3, 4 };
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < Dim; ++k) {
            EXPECT_EQ(m.net.position(k, i), five.net.position(k, from[i]));
            EXPECT_EQ(m.net.velocity(k, i), five.net.velocity(k, from[i]));
        }
    EXPECT_FLOAT_EQ(m.net.massM(2), 1.75f);
    EXPECT_FLOAT_EQ(m.net.massM(3), 2.f);
}

TEST(Structure, DelMassRemovesItsLinksAndMovesTheRestDown1D) { delMassKeepsPmpdOrder<1>(); }
TEST(Structure, DelMassRemovesItsLinksAndMovesTheRestDown2D) { delMassKeepsPmpdOrder<2>(); }
TEST(Structure, DelMassRemovesItsLinksAndMovesTheRestDown3D) { delMassKeepsPmpdOrder<3>(); }

// Deleted at rest, the model then runs exactly as the one built in pmpd's resulting order.
template <int Dim> void delMassThenRunsAsBuilt() {
    Model<Dim> m(0, 1), ref(0, 1);
    fiveInARow(m);
    afterDelMass2(ref);
    m.msg("delMass", { 2 });
    // a push, so the links work (the rest lengths are the initial ones)
    m.msg("forceX", { 3, 0.5f });
    ref.msg("forceX", { 3, 0.5f });
    m.run(50);
    ref.run(50);
    expectSameState(m.net, ref.net);
}

TEST(Structure, DelMassThenRunsAsTheModelPmpdLeaves1D) { delMassThenRunsAsBuilt<1>(); }
TEST(Structure, DelMassThenRunsAsTheModelPmpdLeaves2D) { delMassThenRunsAsBuilt<2>(); }
TEST(Structure, DelMassThenRunsAsTheModelPmpdLeaves3D) { delMassThenRunsAsBuilt<3>(); }

// pmpd's delMass Id (every mass of the Id): the language sends delMass per mass, the last
// first, which leaves what pmpd's one pass leaves. Masses 1 and 3 of five: 0 2 4 remain,
// with link 0-4 (now 0-2) only.
template <int Dim> void delMassOfAnIdLastFirst() {
    Model<Dim> m(0, 1);
    fiveInARow(m);
    m.msg("delMass", { 3 });
    m.msg("delMass", { 1 });
    ASSERT_EQ(m.net.numMasses(), 3);
    ASSERT_EQ(m.net.numXLinks(), 1);
    EXPECT_EQ(m.net.xlink(0).a, 0);
    EXPECT_EQ(m.net.xlink(0).b, 2);
    EXPECT_EQ(m.net.xlink(0).K, 0.01f * 5.f);
    EXPECT_EQ(m.net.position(0, 1), 2.f);
    EXPECT_EQ(m.net.position(0, 2), 4.f);
    EXPECT_EQ(m.net.numLinksAt(0), 1);
    EXPECT_EQ(m.net.numLinksAt(1), 0);
}

TEST(Structure, DelMassOfAnIdLastFirst1D) { delMassOfAnIdLastFirst<1>(); }
TEST(Structure, DelMassOfAnIdLastFirst3D) { delMassOfAnIdLastFirst<3>(); }

template <int Dim> void delLinkMovesTheLaterOnesDown() {
    Model<Dim> m(0, 1);
    fiveInARow(m);
    m.msg("delLink", { 1 }); // 1-2
    EXPECT_EQ(m.changes.count, 1);
    EXPECT_EQ(m.changes.items[0].record, mss::kRecordRemoved);
    ASSERT_EQ(m.net.numXLinks(), 5);
    const float K[5] = { 0.01f * 1.f, 0.01f * 3.f, 0.01f * 4.f, 0.01f * 5.f, 0.01f * 6.f };
    for (int l = 0; l < 5; ++l) {
        EXPECT_EQ(m.net.xlink(l).K, K[l]) << "xlink " << l;
    }
    EXPECT_EQ(m.net.numLinksAt(2), 1); // 2-3 only
    EXPECT_EQ(m.net.numMasses(), 5);
}

TEST(Structure, DelLinkMovesTheLaterOnesDown1D) { delLinkMovesTheLaterOnesDown<1>(); }
TEST(Structure, DelLinkMovesTheLaterOnesDown2D) { delLinkMovesTheLaterOnesDown<2>(); }
TEST(Structure, DelLinkMovesTheLaterOnesDown3D) { delLinkMovesTheLaterOnesDown<3>(); }

// A bound mass is not deleted (MSS's rule: pmpd has no bindings): refused, nothing changed.
TEST(Structure, DelMassOfABoundMassIsRefused) {
    Model<2> m(1, 1);
    fiveInARow(m);
    m.msg("outPosX", { 0, 2, 1 });
    const mss_test::Snapshot before = mss_test::snapshot(m.net);
    EXPECT_FALSE(m.tryMsg("delMass", { 2 }));
    EXPECT_NE(m.lastError.find("output binding"), std::string::npos) << m.lastError;
    EXPECT_TRUE(mss_test::snapshot(m.net) == before);
    m.msg("inForceX", { 0, 4, 1 });
    EXPECT_FALSE(m.tryMsg("delMass", { 4 }));
    EXPECT_NE(m.lastError.find("input binding"), std::string::npos) << m.lastError;
    // a mass below a bound one goes; the binding follows its mass down
    m.msg("delMass", { 1 });
    EXPECT_EQ(m.net.outBinding(0).mass, 1);
    EXPECT_EQ(m.net.inBinding(0).mass, 3);
    // an interactor's mass list: refused; the masses after a deleted one move down in it
    Model<2> p(0, 1);
    fiveInARow(p);
    mss::Interactor amb = mss::interactorFromArgs<2>(mss::InterKind::Ambient, nullptr, 0);
    const int list[2] = { 3, 4 };
    ASSERT_EQ(p.net.addInteractor(amb, list, 2), 0);
    EXPECT_FALSE(p.tryMsg("delMass", { 3 }));
    EXPECT_NE(p.lastError.find("interactor"), std::string::npos) << p.lastError;
    p.msg("delMass", { 0 });
    EXPECT_EQ(p.net.numMasses(), 4);
}

TEST(Structure, DeletionFaults) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    Model<3> m(0, 1);
    fiveInARow(m);
    const mss_test::Snapshot before = mss_test::snapshot(m.net);
    for (float bad : { 5.f, -1.f, 1.5f, nan }) {
        EXPECT_FALSE(m.tryMsg("delMass", { bad })) << bad;
    }
    for (float bad : { 6.f, -1.f, 1.5f, nan }) {
        EXPECT_FALSE(m.tryMsg("delLink", { bad })) << bad;
        EXPECT_FALSE(m.tryMsg("addL", { bad, 1 })) << bad;
    }
    EXPECT_FALSE(m.tryMsg("delMass"));
    EXPECT_FALSE(m.tryMsg("delLink"));
    EXPECT_FALSE(m.tryMsg("setPosSpherical", { 5, 1, 0, 0 }));
    EXPECT_FALSE(m.tryMsg("setPosSpherical", { 0, 1, 0 }));
    EXPECT_FALSE(m.tryMsg("setPosSpherical", { 0, nan, 0, 0 }));
    EXPECT_FALSE(m.tryMsg("addL", { 0, nan }));
    EXPECT_TRUE(mss_test::snapshot(m.net) == before);
    // a grabbed mass that goes is let go; one after it follows
    m.net.setGrabbed(4);
    m.msg("delMass", { 4 });
    EXPECT_EQ(m.net.grabbed(), -1);
    m.net.setGrabbed(3);
    m.msg("delMass", { 0 });
    EXPECT_EQ(m.net.grabbed(), 2);
    // every mass can go: the network ends empty and still runs
    while (m.net.numMasses() > 0)
        m.msg("delMass", { 0 });
    EXPECT_EQ(m.net.numXLinks(), 0);
    m.run(4);
}

// addL (pmpd*_set.c): `addL i v` adds v to L0; `addL i` adds the link's length: in 2D/3D
// the one the last step measured (pmpd's `distance`), in 1D x2 - x1 of now (pmpd_addL, the
// opposite sign of the link's own length: quirk Q-C2).
TEST(Structure, AddL) {
    Model<1> one(0, 1);
    fiveInARow(one);
    one.msg("setPosX", { 0, -0.5f }); // link 0 (masses 0, 1): x1 - x2 = -1.5 now
    const float L0 = one.net.xlink(0).L0; // -1, the length when it was made
    one.msg("addL", { 0, 0.25f });
    EXPECT_EQ(one.net.xlink(0).L0, L0 + 0.25f);
    one.msg("addL", { 0 });
    EXPECT_EQ(one.net.xlink(0).L0, L0 + 0.25f + (1.f - -0.5f));
    EXPECT_EQ(one.changes.items[0].record, mss::format::RXLink);

    Model<2> two(0, 1);
    fiveInARow(two);
    const float start = two.net.xlink(3).L0; // masses 3, 4: the length when made
    two.msg("setPosX", { 4, 10 }); // lPrev keeps the length the last step measured
    two.msg("addL", { 3 });
    EXPECT_EQ(two.net.xlink(3).L0, start + start);
    two.run(1);
    const float measured = float(two.net.xlink(3).lPrev);
    two.msg("addL", { 3 });
    EXPECT_EQ(two.net.xlink(3).L0, start + start + measured);
}

// setPosSpherical mass r theta phi (pmpd3d_set.c): x = r cos(theta),
// y = r sin(theta) cos(phi), z = r sin(theta) sin(phi); velocity and force 0.
TEST(Structure, SetPosSpherical) {
    Model<3> m(0, 1);
    fiveInARow(m);
    m.run(5);
    m.msg("setPosSpherical", { 2, 2, 0.5f, 1.25f });
    const double r = 2, th = 0.5, ph = 1.25;
    EXPECT_EQ(m.net.position(0, 2), float(r * std::cos(th)));
    EXPECT_EQ(m.net.position(1, 2), float(r * std::sin(th) * std::cos(ph)));
    EXPECT_EQ(m.net.position(2, 2), float(r * std::sin(th) * std::sin(ph)));
    for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(m.net.velocity(k, 2), 0.f);
        EXPECT_EQ(m.net.force(k, 2), 0.f);
    }
    // theta = 0: on the X axis whatever phi
    m.msg("setPosSpherical", { 0, 3, 0, 2 });
    EXPECT_EQ(m.net.position(0, 0), 3.f);
    EXPECT_EQ(m.net.position(1, 0), 0.f);
    Model<2> flat(0, 1);
    fiveInARow(flat);
    EXPECT_FALSE(flat.tryMsg("setPosSpherical", { 0, 1, 0, 0 }));
    EXPECT_EQ(flat.lastReason, int(mss::Refusal::NotInDimension));
}

} // namespace

// pmpd's clock (plugins/common/mss_step_clock.hpp): a step per rise from <= 0 to > 0, at
// most one per block; no trigger: every block.
#include "../../plugins/common/mss_step_clock.hpp"

namespace {

TEST(StepClock, OneStepPerRiseAtMostOnePerBlock) {
    mss::unit::StepClock c;
    EXPECT_EQ(c.loops(nullptr, 1, 3), 3) << "no trigger: every block, all its loops";
    const float low = 0.f, high = 1.f, nan = std::numeric_limits<float>::quiet_NaN(), neg = -1.f;
    EXPECT_EQ(c.loops(&high, 1, 2), 2) << "high from the start: the first block steps";
    EXPECT_EQ(c.loops(&high, 1, 2), 0) << "still high: no rise";
    EXPECT_EQ(c.loops(&low, 1, 2), 0);
    EXPECT_EQ(c.loops(&high, 1, 2), 2) << "a rise";
    EXPECT_EQ(c.loops(&nan, 1, 1), 0) << "NaN is low";
    EXPECT_EQ(c.loops(&high, 1, 1), 1) << "from NaN to high: a rise";
    EXPECT_EQ(c.loops(&neg, 1, 1), 0);
    // an audio-rate trigger: four rises in a block make one step; a rise at the block's
    // last sample counts; high across the boundary does not rise again
    std::vector<float> block(64, 0.f);
    for (int s : { 0, 16, 32, 48 })
        block[std::size_t(s)] = 1.f;
    EXPECT_EQ(c.loops(block.data(), 64, 1), 1);
    std::vector<float> last(64, 0.f);
    last[63] = 1.f;
    EXPECT_EQ(c.loops(last.data(), 64, 1), 1);
    std::vector<float> stay(64, 1.f);
    EXPECT_EQ(c.loops(stay.data(), 64, 1), 0);
    std::vector<float> none(64, 0.f);
    EXPECT_EQ(c.loops(none.data(), 64, 1), 0);
}

} // namespace
