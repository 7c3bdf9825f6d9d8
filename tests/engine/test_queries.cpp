// pmpd's queries (mss_queries.hpp through the commands): scenario S18's tests and
// statistics, closestMass, grabMass, link tests, and refusals (no reply host, bad codes).
#include "test_helpers.hpp"

using mss_test::Model;

namespace {

// Runs a query command with a reply buffer; returns the reply values.
template <int Dim> std::vector<float> ask(Model<Dim>& m, const char* name, std::vector<float> args, const char** replyName = nullptr) {
    mss::Reply r;
    mss::Error err;
    mss::CommandContext ctx { m.numInlets, m.numOutlets, &r };
    const mss::CommandSpec* c = mss::findCommand(name);
    EXPECT_NE(c, nullptr) << name;
    bool ok = c && mss::runCommand(m.net, *c, args.data(), int(args.size()), ctx, err);
    EXPECT_TRUE(ok) << name << ": " << err.text();
    if (replyName)
        *replyName = r.name;
    return std::vector<float>(r.values, r.values + r.count);
}

constexpr float PosXSup = float(int(mss::MassTest::PosSup)), PosXInf = float(int(mss::MassTest::PosInf));
constexpr float Mobile = float(int(mss::MassTest::Mobile));

// S18's masses: (0,0) a mobile, (3,0) b mobile, (5,1) a fixed
Model<2> s18() {
    Model<2> m;
    m.msg("mass", { 1, 0, 0 });
    m.msg("mass", { 1, 3, 0 });
    m.msg("mass", { 0, 5, 1 });
    return m;
}

} // namespace

TEST(Queries, S18_TestMass) {
    Model<2> m = s18();
    const char* name = nullptr;
    // posXSup 1 -> masses 2 and 1 (pmpd lists them from the last down; we give them ascending)
    EXPECT_EQ(ask(m, "testMass", { 7, PosXSup, 1 }, &name), (std::vector<float> { 7, 2, 1, 2 }));
    EXPECT_STREQ(name, "/mss_testMass");
    // posXInf 4 and mobile: mass 0 and 1; posXInf 4, fixed: none
    EXPECT_EQ(ask(m, "testMass", { 1, PosXInf, 4, Mobile, 1 }), (std::vector<float> { 1, 2, 0, 1 }));
    EXPECT_EQ(ask(m, "testMass", { 1, PosXInf, 4, Mobile, 0 }), (std::vector<float> { 1, 0 }));
    // a distance test: within 3.5 of (0, 0): masses 0 and 1
    EXPECT_EQ(ask(m, "testMass", { 2, float(int(mss::MassTest::DistanceInf)), 0, 0, 3.5f }), (std::vector<float> { 2, 2, 0, 1 }));
}

TEST(Queries, S18_Statistics) {
    Model<2> m;
    m.msg("mass", { 1, 0, 0 });
    m.msg("mass", { 1, 3, 4 });
    const char* name = nullptr;
    std::vector<float> mean = ask(m, "massPosMean", {}, &name);
    EXPECT_STREQ(name, "/mss_massPosMean");
    ASSERT_EQ(mean.size(), 3u);
    EXPECT_NEAR(mean[0], 1.5, 1e-6);
    EXPECT_NEAR(mean[1], 2, 1e-6);
    EXPECT_NEAR(mean[2], 2.5, 1e-6); // mean norm: (0 + 5) / 2
    std::vector<float> sd = ask(m, "massPosStd", {});
    EXPECT_NEAR(sd[0], 1.5, 1e-6);
    EXPECT_NEAR(sd[1], 2, 1e-6);
    EXPECT_NEAR(sd[2], 2.5, 1e-6);
    // speeds: v = (1, 0) and (3, 0): mean 2, std 1
    m.net.setVelocity(0, 0, 1);
    m.net.setVelocity(0, 1, 3);
    EXPECT_NEAR(ask(m, "massSpeedMean", {})[0], 2, 1e-6);
    EXPECT_NEAR(ask(m, "massSpeedStd", {})[0], 1, 1e-6);
    // 1D: the signed value only
    Model<1> one;
    one.msg("mass", { 1, -1 });
    one.msg("mass", { 1, 3 });
    EXPECT_EQ(ask(one, "massPosMean", {}), (std::vector<float> { 1 }));
}

TEST(Queries, ClosestAndGrab) {
    Model<2> m = s18();
    const char* name = nullptr;
    EXPECT_EQ(ask(m, "closestMass", { 2.9f, 0.5f }, &name), (std::vector<float> { 1, 3, 0 }));
    EXPECT_STREQ(name, "/mss_closestMass");
    // grab near (4.8, 1): mass 2; later calls move it; release
    EXPECT_EQ(ask(m, "grabMass", { 4.8f, 1, 1 }), (std::vector<float> { 2 }));
    EXPECT_EQ(m.net.position(0, 2), 5.f) << "2D: the picking call does not move it";
    ask(m, "grabMass", { 4, 2, 1 });
    EXPECT_EQ(m.net.position(0, 2), 4.f);
    EXPECT_EQ(m.net.position(1, 2), 2.f);
    ask(m, "grabMass", { 0, 0, 0 });
    EXPECT_EQ(m.net.grabbed(), -1);
    // 1D: absolute distance (not pmpd's signed quirk Q-C7): 2.9 is closest to the mass at 3
    Model<1> one;
    one.msg("mass", { 1, 0 });
    one.msg("mass", { 1, 3 });
    EXPECT_EQ(ask(one, "closestMass", { 2.9f })[0], 1.f);
}

TEST(Queries, TestLink) {
    Model<1> m;
    m.msg("mass", { 0, 0 });
    m.msg("mass", { 1, -1 });
    m.msg("mass", { 1, -3 });
    m.msg("pmpdLink", { 0, 1, 0.1f, 0 }); // L = 1
    m.msg("pmpdLink", { 0, 2, 0.1f, 0 }); // L = 3
    m.msg("setInactive", { 1 });
    const float LenSup = float(int(mss::LinkTest::LengthSup)), Active = float(int(mss::LinkTest::Active));
    const float Conn = float(int(mss::LinkTest::ConnectedTo));
    EXPECT_EQ(ask(m, "testLink", { 3, LenSup, 2 }), (std::vector<float> { 3, 1, 1 }));
    EXPECT_EQ(ask(m, "testLink", { 3, Active, 1 }), (std::vector<float> { 3, 1, 0 }));
    EXPECT_EQ(ask(m, "testLink", { 3, Conn, 0 }), (std::vector<float> { 3, 2, 0, 1 }));
    EXPECT_NEAR(ask(m, "linkLengthMean", {})[0], 2, 1e-6);
}

TEST(Queries, Refusals) {
    Model<2> m = s18();
    mss::Reply r;
    mss::Error err;
    mss::CommandContext none { 1, 1 };
    float xy[2] = { 0, 0 };
    EXPECT_FALSE(mss::runCommand(m.net, *mss::findCommand("closestMass"), xy, 2, none, err)) << "no reply host";
    EXPECT_NE(std::string(err.text()).find("replies"), std::string::npos);
    mss::CommandContext ctx { 1, 1, &r };
    auto refused = [&](const char* name, std::vector<float> args) {
        return !mss::runCommand(m.net, *mss::findCommand(name), args.data(), int(args.size()), ctx, err);
    };
    EXPECT_TRUE(refused("testMass", { 0, 99, 1 })) << "unknown code";
    EXPECT_TRUE(refused("testMass", { 0, PosXSup })) << "missing value";
    EXPECT_TRUE(refused("testMass", { 0, float(int(mss::MassTest::PosSup)) + 4, 1 })) << "Z in 2D";
    EXPECT_TRUE(refused("testMass", { 0, 1.5f, 1 })) << "fractional code";
    EXPECT_TRUE(refused("testMass", { 0, -5.7e26f, 1 })) << "beyond int (UBSan: engine.sanitized; fuzz_commands)";
    EXPECT_TRUE(refused("testLink", { 0, 1e30f, 1 })) << "beyond int";
    Model<2> empty;
    EXPECT_FALSE(mss::runCommand(empty.net, *mss::findCommand("closestMass"), nullptr, 0, ctx, err));
}

// pmpd's nbLinkSup (strict >), nbLinkInf, nbLinkEqual count links of every kind attached
// (links, NLlinks, xlinks; a hinge touches three masses); numSup/numInf test the index.
TEST(Queries, NbLinkAndNumConditions) {
    Model<2> m;
    for (int i = 0; i < 5; ++i)
        m.msg("mass", { 1, float(i), 0 });
    m.msg("link", { 0, 1 });
    m.msg("link", { 1, 2 });
    m.msg("NLlink", { 1, 3 });
    m.msg("pmpdLink", { 3, 4 });
    m.msg("hinge", { 2, 3, 4 });
    // degrees counted here: 0:1, 1:3, 2:2, 3:3, 4:2
    const int degree[5] = { 1, 3, 2, 3, 2 };
    auto expected = [&](auto pass) {
        std::vector<float> v { 9, 0 };
        for (int i = 0; i < 5; ++i)
            if (pass(i))
                v.push_back(float(i));
        v[1] = float(v.size() - 2);
        return v;
    };
    const float Sup = float(int(mss::MassTest::NbLinkSup)), Inf = float(int(mss::MassTest::NbLinkInf)),
                Eq = float(int(mss::MassTest::NbLinkEqual)), NumSup = float(int(mss::MassTest::NumSup)),
                NumInf = float(int(mss::MassTest::NumInf));
    EXPECT_EQ(ask(m, "testMass", { 9, Sup, 2 }), expected([&](int i) { return degree[i] > 2; }));
    EXPECT_EQ(ask(m, "testMass", { 9, Inf, 3 }), expected([&](int i) { return degree[i] < 3; }));
    EXPECT_EQ(ask(m, "testMass", { 9, Eq, 2 }), expected([&](int i) { return degree[i] == 2; }));
    EXPECT_EQ(ask(m, "testMass", { 9, NumSup, 1, NumInf, 4, Eq, 3 }),
              expected([&](int i) { return i >= 1 && i < 4 && degree[i] == 3; }));
    // reconnecting an xlink moves its count
    m.msg("setEnd", { 0, 0, 2 }); // pmpdLink 3-4 now joins 0 and 2
    // degrees now 0: 2, 1: 3, 2: 3, 3: 2, 4: 1
    EXPECT_EQ(ask(m, "testMass", { 9, Eq, 2 }), expected([&](int i) { return i == 0 || i == 3; }));
    // link tests by index
    const float LNumSup = float(int(mss::LinkTest::NumSup)), LNumInf = float(int(mss::LinkTest::NumInf));
    EXPECT_EQ(ask(m, "testLink", { 4, LNumSup, 1, LNumInf, 2 }), (std::vector<float> { 4, 1, 1 }));
}
