// pmpd's queries (mss_queries.hpp through the commands): scenario §S18's tests and
// statistics, closestMass, grabMass, link tests, and refusals (no reply host, bad codes).
#include "test_helpers.hpp"
#include "mss_message_budget.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

using mss_test::Model;

namespace {

// Runs a query command with a reply buffer; returns the reply values.
template <int Dim> std::vector<float> ask(Model<Dim>& m, const char* name, std::vector<float> args, const char** replyName = nullptr) {
    mss_test::OwnedReply r(mss::answerFloats<Dim>(m.net.capacity()));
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

// Two xlinks from a fixed mass at 0: to -1 (L = 1, active) and to -3 (L = 3, inactive).
Model<1> twoLinks() {
    Model<1> m;
    m.msg("mass", { 0, 0 });
    m.msg("mass", { 1, -1 });
    m.msg("mass", { 1, -3 });
    m.msg("pmpdLink", { 0, 1, 0.1f, 0 });
    m.msg("pmpdLink", { 0, 2, 0.1f, 0 });
    m.msg("setInactive", { 1 });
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

// The standard deviation about the mean, as pmpd_stat.c's two passes: three masses one
// float step apart near 1e8, where sqrt(sum of squares / n - mean^2) is 0.8 % off even in
// double. The reference: the population deviation of the three floats, in long double.
TEST(Queries, StdDoesNotCancelALargeMean) {
    Model<2> m;
    const float x0 = 1e8f;
    const float x1 = std::nextafter(x0, 2e8f);
    const float x3 = std::nextafter(std::nextafter(x1, 2e8f), 2e8f);
    for (float x : { x0, x1, x3 })
        m.msg("mass", { 1, x, 0 });
    const long double mean = ((long double)x0 + x1 + x3) / 3;
    long double sq = 0;
    for (float x : { x0, x1, x3 })
        sq += ((long double)x - mean) * ((long double)x - mean);
    const double expected = double(std::sqrt(sq / 3));
    ASSERT_GT(expected, 1.0);
    std::vector<float> sd = ask(m, "massPosStd", {});
    ASSERT_EQ(sd.size(), 3u);
    EXPECT_NEAR(sd[0], expected, 1e-6 * expected);
    EXPECT_EQ(sd[1], 0.f);
    EXPECT_NEAR(sd[2], expected, 1e-6 * expected); // the norms are the x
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
    Model<1> m = twoLinks();
    const float LenSup = float(int(mss::LinkTest::LengthSup)), Active = float(int(mss::LinkTest::Active));
    const float Conn = float(int(mss::LinkTest::ConnectedTo));
    EXPECT_EQ(ask(m, "testLink", { 3, LenSup, 2 }), (std::vector<float> { 3, 1, 1 }));
    EXPECT_EQ(ask(m, "testLink", { 3, Active, 1 }), (std::vector<float> { 3, 1, 0 }));
    EXPECT_EQ(ask(m, "testLink", { 3, Conn, 0 }), (std::vector<float> { 3, 2, 0, 1 }));
    EXPECT_NEAR(ask(m, "linkLengthMean", {})[0], 2, 1e-6);
}

TEST(Queries, Refusals) {
    Model<2> m = s18();
    mss_test::OwnedReply r;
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

// pmpd's other test forms (docs/pmpd-behaviour.md §queries, docs/pmpd-scenarios.md §S18):
// the same conditions, the passing set as one flag per element (L), one element's flag
// (N), or the count (Number).
TEST(Queries, S18_TestMassForms) {
    Model<2> m = s18();
    const char* name = nullptr;
    EXPECT_EQ(ask(m, "testMassL", { 7, PosXSup, 1 }, &name), (std::vector<float> { 7, 0, 1, 1 }));
    EXPECT_STREQ(name, "/mss_testMassL");
    EXPECT_EQ(ask(m, "testMassNumber", { 7, PosXSup, 1 }, &name), (std::vector<float> { 7, 2 }));
    EXPECT_STREQ(name, "/mss_testMassNumber");
    EXPECT_EQ(ask(m, "testMassN", { 7, 1, PosXInf, 4 }, &name), (std::vector<float> { 7, 1, 1 }));
    EXPECT_STREQ(name, "/mss_testMassN");
    EXPECT_EQ(ask(m, "testMassN", { 7, 2, PosXInf, 4 }), (std::vector<float> { 7, 2, 0 }));
    EXPECT_EQ(ask(m, "testMassN", { 7, 2 }), (std::vector<float> { 7, 2, 1 })) << "no condition: every mass passes";
    // the forms agree with testMass's indices, condition by condition
    const std::vector<std::vector<float>> conditions = {
        { PosXInf, 4, Mobile, 1 }, { Mobile, 0 }, { float(int(mss::MassTest::DistanceInf)), 0, 0, 3.5f }, {}
    };
    for (const auto& c : conditions) {
        std::vector<float> args { 5 };
        args.insert(args.end(), c.begin(), c.end());
        const std::vector<float> indices = ask(m, "testMass", args);
        const std::vector<float> flags = ask(m, "testMassL", args);
        ASSERT_EQ(flags.size(), 4u);
        std::vector<float> fromFlags { 5, 0 };
        for (int i = 0; i < 3; ++i)
            if (flags[std::size_t(1 + i)] == 1.f)
                fromFlags.push_back(float(i));
        fromFlags[1] = float(fromFlags.size() - 2);
        EXPECT_EQ(fromFlags, indices);
        EXPECT_EQ(ask(m, "testMassNumber", args), (std::vector<float> { 5, indices[1] }));
        for (int i = 0; i < 3; ++i) {
            std::vector<float> one { 5, float(i) };
            one.insert(one.end(), c.begin(), c.end());
            EXPECT_EQ(ask(m, "testMassN", one), (std::vector<float> { 5, float(i), flags[std::size_t(1 + i)] }));
        }
    }
}

TEST(Queries, TestLinkForms) {
    Model<1> m = twoLinks();
    const float LenSup = float(int(mss::LinkTest::LengthSup)), Active = float(int(mss::LinkTest::Active));
    const float Conn = float(int(mss::LinkTest::ConnectedTo));
    const char* name = nullptr;
    EXPECT_EQ(ask(m, "testLinkL", { 3, LenSup, 2 }, &name), (std::vector<float> { 3, 0, 1 }));
    EXPECT_STREQ(name, "/mss_testLinkL");
    EXPECT_EQ(ask(m, "testLinkNumber", { 3, Conn, 0 }, &name), (std::vector<float> { 3, 2 }));
    EXPECT_STREQ(name, "/mss_testLinkNumber");
    EXPECT_EQ(ask(m, "testLinkNumber", { 3, Conn, 2 }), (std::vector<float> { 3, 1 }));
    EXPECT_EQ(ask(m, "testLinkN", { 3, 1, Active, 1 }, &name), (std::vector<float> { 3, 1, 0 }));
    EXPECT_STREQ(name, "/mss_testLinkN");
    EXPECT_EQ(ask(m, "testLinkN", { 3, 0, Active, 1 }), (std::vector<float> { 3, 0, 1 }));
}

// Each form refuses what testMass refuses (unknown keyword, missing value), plus a bad
// index for the N forms; a refused query leaves no reply.
TEST(Queries, TestFormsRefusals) {
    Model<2> m = s18();
    m.msg("pmpdLink", { 0, 1 });
    auto refused = [&](const char* name, std::vector<float> args) {
        const bool no = !m.tryMsg(name, args);
        EXPECT_EQ(m.reply.name, nullptr) << name << ": no reply when refused";
        return no;
    };
    for (const char* name : { "testMassL", "testMassNumber", "testLinkL", "testLinkNumber" }) {
        EXPECT_TRUE(refused(name, { 0, 99, 1 })) << name << ": unknown keyword";
        EXPECT_TRUE(refused(name, { 0, 1 })) << name << ": keyword without its value";
    }
    for (const char* name : { "testMassN", "testLinkN" }) {
        EXPECT_TRUE(refused(name, { 0, 0, 99, 1 })) << name << ": unknown keyword";
        EXPECT_TRUE(refused(name, { 0, 0, 1 })) << name << ": keyword without its value";
        EXPECT_TRUE(refused(name, { 0, -1, 1, 0 })) << name << ": negative index";
        EXPECT_TRUE(refused(name, { 0, 0.5f, 1, 0 })) << name << ": fractional index";
        EXPECT_TRUE(refused(name, { 0 })) << name << ": no index";
    }
    EXPECT_TRUE(refused("testMassN", { 0, 3, PosXSup, 0 })) << "3 masses";
    EXPECT_NE(m.lastError.find("no mass at index 3"), std::string::npos) << m.lastError;
    EXPECT_TRUE(refused("testLinkN", { 0, 1, 1, 0 })) << "1 xlink";
}

// A model larger than one node reply: every answer is whole in the Reply (the host splits
// it into node replies and sends them over several periods: AnswersSplitIntoNodeReplies):
// testMassL / testLinkL's flags and testMass's indices of every element too (they were
// refused, or cut, beyond 4,095 before).
TEST(Queries, AnswersLargerThanAReply) {
    const int n = 4096 + 40;
    Model<1> m(1, 1, 1, mss_test::makeCapacity(n, n));
    for (int i = 0; i < n; ++i)
        m.msg("mass", { 1, float(i) });
    for (int i = 0; i + 1 < n; ++i)
        m.msg("pmpdLink", { float(i), float(i + 1) });
    // x_i = i: posXSup 10 passes from mass 10 on
    std::vector<float> flags = ask(m, "testMassL", { 1, PosXSup, 10 });
    ASSERT_EQ(flags.size(), std::size_t(1 + n));
    for (int i = 0; i < n; ++i) {
        ASSERT_EQ(flags[std::size_t(1 + i)], i >= 10 ? 1.f : 0.f) << i;
    }
    ASSERT_TRUE(m.tryMsg("testMassL", { 1, PosXSup, 10 }));
    EXPECT_EQ(m.reply.lead, 1) << "split: the tag heads every node reply";
    EXPECT_EQ(ask(m, "testLinkL", { 1 }), std::vector<float>(std::size_t(n), 1.f)) << "tag 1, then n - 1 ones";
    // massInfo of every mass: whole, one record per mass, in order
    ASSERT_TRUE(m.tryMsg("massInfo")) << m.lastError;
    ASSERT_EQ(m.reply.count, n * mss::query::massInfoSize<1>());
    EXPECT_TRUE(m.reply.pack);
    for (int i = 0; i < n; i += 997) {
        EXPECT_EQ(m.reply.values[i * mss::query::massInfoSize<1>()], float(i));
    }
    EXPECT_EQ(ask(m, "testMassNumber", { 1, PosXSup, 10 }), (std::vector<float> { 1, float(n - 10) }));
    EXPECT_EQ(ask(m, "testLinkNumber", { 1 }), (std::vector<float> { 1, float(n - 1) }));
    EXPECT_EQ(ask(m, "testMassN", { 1, float(n - 1), PosXSup, 10 }), (std::vector<float> { 1, float(n - 1), 1 }));
    EXPECT_EQ(ask(m, "massInfo", { float(n - 1) })[0], float(n - 1));
    ASSERT_TRUE(m.tryMsg("testMass", { 1 }));
    EXPECT_FALSE(m.reply.truncated);
    ASSERT_EQ(m.reply.count, 2 + n);
    EXPECT_EQ(m.reply.values[1], float(n));
    EXPECT_EQ(m.reply.values[2 + n - 1], float(n - 1));
}

namespace {

// The node replies a budget sends of one answer, period by period until it is out (at
// most `periods`), at a control rate of `rate` periods per second; each reply's values,
// and the replies of each period. acks: the language acknowledges every reply of a
// period before the next (as MSSController does, answerAck per reply).
struct Sent {
    std::vector<std::vector<float>> replies;
    std::vector<int> perPeriod;
};
Sent sendAll(const mss::Reply& r, double rate, bool acks = true, int periods = 100000) {
    static mss::MessageBudget::StateReply fifo[mss::MessageBudget::kStateEntries];
    mss::MessageBudget budget;
    budget.attach(fifo);
    budget.setPeriodRate(rate);
    Sent out;
    int now = 0;
    auto send = [&](const char* name, int n, const float* v) {
        EXPECT_EQ(name, r.name);
        EXPECT_LE(n, mss::Reply::kReplyFloats) << "no node reply beyond 256 values";
        out.replies.emplace_back(v, v + n);
        ++now;
    };
    budget.startPeriod();
    budget.answer(r, send);
    out.perPeriod.push_back(now);
    for (int p = 0; p < periods && budget.answering(); ++p) {
        if (acks)
            budget.acknowledge(now);
        now = 0;
        budget.beginPeriod(send);
        out.perPeriod.push_back(now);
    }
    EXPECT_FALSE(budget.answering());
    EXPECT_EQ(int(out.replies.size()), mss::nodeReplies(r));
    return out;
}

// A split answer put together as the language does (MSSController.query): by each reply's
// first, after its lead; the lead of the first reply, then the values.
std::vector<float> join(const Sent& s, int lead) {
    std::vector<float> whole;
    int total = -1, got = 0;
    std::vector<std::vector<float>> parts;
    for (const auto& v : s.replies) {
        EXPECT_GE(int(v.size()), lead + 2);
        if (whole.empty())
            whole.assign(v.begin(), v.begin() + lead);
        EXPECT_EQ(std::vector<float>(v.begin(), v.begin() + lead), whole) << "every reply has the lead";
        const int first = int(v[std::size_t(lead)]);
        total = int(v[std::size_t(lead + 1)]);
        if (int(parts.size()) < total + 1)
            parts.resize(std::size_t(total + 1));
        parts[std::size_t(first)].assign(v.begin() + lead + 2, v.end());
        got += int(v.size()) - lead - 2;
    }
    EXPECT_EQ(got, total);
    for (const auto& part : parts)
        whole.insert(whole.end(), part.begin(), part.end());
    return whole;
}

// Packed records unpacked: [size, record, record ...] per reply.
std::vector<std::vector<float>> unpack(const Sent& s, int size) {
    std::vector<std::vector<float>> records;
    for (const auto& v : s.replies) {
        EXPECT_EQ(int(v[0]), size);
        EXPECT_EQ((int(v.size()) - 1) % size, 0);
        for (std::size_t k = 1; k + std::size_t(size) <= v.size(); k += std::size_t(size))
            records.emplace_back(v.begin() + long(k), v.begin() + long(k) + size);
    }
    return records;
}

// Mass i's position on axis a (exact in float): i / 4 - 500, -i / 8, i / 16 + 3.
float posOf(int i, int a) { return a == 0 ? float(i) / 4 - 500 : a == 1 ? -float(i) / 8 : float(i) / 16 + 3; }

// A model filled to its capacity (n masses, n xlinks: a chain and one more, 0 to n - 1),
// its answers sent by the budget as a live UGen does (paced at 48 kHz / 64), put
// together, against what the positions set here say: testMassL posXSup 0 (mass i from
// i / 4 >= 500), testMass's indices, testLinkL connectedTo 0 (xlinks 0 and n - 1),
// massInfo's and massPos's records, in order with their positions.
template <int Dim> void splitAtFullCapacity(int n) {
    Model<Dim> m(1, 1, 1, mss_test::makeCapacity(n, n));
    for (int i = 0; i < n; ++i) {
        std::vector<float> args { 0 };
        for (int a = 0; a < Dim; ++a)
            args.push_back(posOf(i, a));
        m.msg("mass", args);
    }
    for (int i = 0; i + 1 < n; ++i)
        m.msg("pmpdLink", { float(i), float(i + 1) });
    m.msg("pmpdLink", { 0, float(n - 1) });
    ASSERT_EQ(m.net.numMasses(), n);
    ASSERT_EQ(m.net.numXLinks(), n);
    const double rate = 48000.0 / 64;

    ASSERT_TRUE(m.tryMsg("testMassL", { 9, PosXSup, 0 })) << m.lastError;
    Sent s = sendAll(m.reply, rate);
    std::vector<float> want { 9 };
    for (int i = 0; i < n; ++i)
        want.push_back(i >= 2000 ? 1.f : 0.f);
    EXPECT_EQ(join(s, 1), want);
    EXPECT_EQ(int(s.replies.size()), (n + 253 - 1) / 253);
    // paced: a burst, then at most 2000 replies a second (2.7 per period)
    for (std::size_t p = 0; p < s.perPeriod.size(); ++p) {
        EXPECT_LE(s.perPeriod[p], p == 0 ? mss::MessageBudget::kAnswerBurst : 3) << "period " << p;
    }
    // without acknowledgements: a window, then the next 50 ms (37 periods) later
    const Sent unacked = sendAll(m.reply, rate, false);
    EXPECT_EQ(join(unacked, 1), want);
    const int window = mss::MessageBudget::kAnswerWindow;
    ASSERT_EQ(unacked.perPeriod[0], window);
    for (std::size_t p = 1; p < unacked.perPeriod.size(); ++p) {
        EXPECT_EQ(unacked.perPeriod[p], p == 37 ? int(s.replies.size()) - window : 0) << "period " << p;
    }

    ASSERT_TRUE(m.tryMsg("testMass", { 4, PosXSup, 0 })) << m.lastError;
    want = { 4, float(n - 2000) };
    for (int i = 2000; i < n; ++i)
        want.push_back(float(i));
    EXPECT_EQ(join(sendAll(m.reply, rate), 2), want);

    const float Conn = float(int(mss::LinkTest::ConnectedTo));
    ASSERT_TRUE(m.tryMsg("testLinkL", { 5, Conn, 0 })) << m.lastError;
    want = { 5 };
    for (int k = 0; k < n; ++k)
        want.push_back(k == 0 || k == n - 1 ? 1.f : 0.f);
    EXPECT_EQ(join(sendAll(m.reply, rate), 1), want);

    // massInfo: [i, n, mobile, M, D2, x.., v.., f..] per mass, packed
    const int size = mss::query::massInfoSize<Dim>();
    ASSERT_TRUE(m.tryMsg("massInfo")) << m.lastError;
    s = sendAll(m.reply, rate);
    EXPECT_EQ(int(s.replies.size()), (n + 255 / size - 1) / (255 / size));
    std::vector<std::vector<float>> records = unpack(s, size);
    ASSERT_EQ(int(records.size()), n);
    for (int i = 0; i < n; ++i) {
        ASSERT_EQ(records[std::size_t(i)][0], float(i));
        ASSERT_EQ(records[std::size_t(i)][1], float(n));
        for (int a = 0; a < Dim; ++a) {
            ASSERT_EQ(records[std::size_t(i)][std::size_t(5 + a)], posOf(i, a)) << i << " axis " << a;
        }
    }
    // massPos (pmpd's one-element output): [n, i, x..] per mass, packed
    ASSERT_TRUE(m.tryMsg("massPos")) << m.lastError;
    records = unpack(sendAll(m.reply, rate), 2 + Dim);
    ASSERT_EQ(int(records.size()), n);
    for (int i = 0; i < n; ++i) {
        ASSERT_EQ(records[std::size_t(i)][1], float(i));
        for (int a = 0; a < Dim; ++a) {
            ASSERT_EQ(records[std::size_t(i)][std::size_t(2 + a)], posOf(i, a));
        }
    }
}

} // namespace

TEST(Queries, AnswersSplitIntoNodeReplies1D) { splitAtFullCapacity<1>(10000); }
TEST(Queries, AnswersSplitIntoNodeReplies2D) { splitAtFullCapacity<2>(10000); }
TEST(Queries, AnswersSplitIntoNodeReplies3D) { splitAtFullCapacity<3>(10000); }

// One small answer goes at once, whole; without a rate only the period's budget limits.
TEST(Queries, SmallAnswersGoAtOnce) {
    Model<2> m = s18();
    ASSERT_TRUE(m.tryMsg("testMassL", { 7, PosXSup, 1 }));
    const Sent s = sendAll(m.reply, 750);
    ASSERT_EQ(s.replies.size(), 1u);
    EXPECT_EQ(s.replies[0], (std::vector<float> { 7, 0, 3, 0, 1, 1 })) << "tag, first, total, flags";
    ASSERT_EQ(s.perPeriod.size(), 1u);
    ASSERT_TRUE(m.tryMsg("massInfo"));
    const Sent r = sendAll(m.reply, 750);
    ASSERT_EQ(r.replies.size(), 1u) << "3 records, one reply";
    EXPECT_EQ(r.replies[0].size(), std::size_t(1 + 3 * mss::query::massInfoSize<2>()));
}

namespace {

// closestMassN's answer computed here independently: every mass's squared distance,
// sorted (ties by index), the first n; d = p - x in 1D, the squared distance in 2D/3D.
template <int Dim> std::vector<float> nearest(const Model<Dim>& m, const std::vector<float>& p, int n) {
    std::vector<std::pair<double, int>> all;
    for (int i = 0; i < m.net.numMasses(); ++i) {
        double q = 0;
        for (int a = 0; a < Dim; ++a)
            q += (double(m.net.position(a, i)) - p[std::size_t(a)]) * (double(m.net.position(a, i)) - p[std::size_t(a)]);
        all.push_back({ q, i });
    }
    std::sort(all.begin(), all.end());
    std::vector<float> v;
    for (int k = 0; k < n && k < int(all.size()); ++k) {
        const int i = all[std::size_t(k)].second;
        v.push_back(float(i));
        v.push_back(Dim == 1 ? float(p[0] - m.net.position(0, i)) : float(all[std::size_t(k)].first));
    }
    return v;
}

template <int Dim> void checkClosestMassN() {
    Model<Dim> m;
    std::uint32_t seed = 12345u;
    auto rnd = [&] { // a small LCG: the same masses every run
        seed = seed * 1664525u + 1013904223u;
        return float(seed >> 8) / float(1 << 24) * 8.f - 4.f;
    };
    for (int i = 0; i < 40; ++i) {
        std::vector<float> args { 1 };
        for (int a = 0; a < Dim; ++a)
            args.push_back(std::round(rnd() * 4.f) / 4.f); // a coarse grid: ties happen
        m.msg("mass", args);
    }
    // dyadic point and grid: every distance is exact, so ties are exact too (broken by index)
    const std::vector<float> p = { 0.375f, -0.625f, 1.125f };
    for (int n : { 1, 2, 7, 40, 100 }) {
        std::vector<float> args { float(n) };
        args.insert(args.end(), p.begin(), p.begin() + Dim);
        const char* name = nullptr;
        const std::vector<float> got = ask(m, "closestMassN", args, &name);
        EXPECT_STREQ(name, "/mss_closestMassN");
        const std::vector<float> want = nearest(m, std::vector<float>(p.begin(), p.begin() + Dim), n);
        ASSERT_EQ(got.size(), want.size()) << Dim << "D n " << n;
        for (std::size_t k = 0; k < got.size(); ++k) {
            EXPECT_NEAR(got[k], want[k], 1e-5) << Dim << "D n " << n << " at " << k;
        }
    }
    // the first of closestMassN is closestMass
    std::vector<float> args { 1 };
    args.insert(args.end(), p.begin(), p.begin() + Dim);
    EXPECT_EQ(ask(m, "closestMassN", args)[0], ask(m, "closestMass", std::vector<float>(p.begin(), p.begin() + Dim))[0]);
}

} // namespace

TEST(Queries, ClosestMassN) {
    checkClosestMassN<1>();
    checkClosestMassN<2>();
    checkClosestMassN<3>();
    // 1D by hand: masses at 0, 3, -1; the point 2.9: mass 1 (d = -0.1), mass 0 (2.9), mass 2 (3.9)
    Model<1> one;
    one.msg("mass", { 1, 0 });
    one.msg("mass", { 1, 3 });
    one.msg("mass", { 1, -1 });
    const std::vector<float> v = ask(one, "closestMassN", { 3, 2.9f });
    ASSERT_EQ(v.size(), 6u);
    EXPECT_EQ(v[0], 1.f);
    EXPECT_NEAR(v[1], -0.1, 1e-6);
    EXPECT_EQ(v[2], 0.f);
    EXPECT_NEAR(v[3], 2.9, 1e-6);
    EXPECT_EQ(v[4], 2.f);
    EXPECT_NEAR(v[5], 3.9, 1e-6);
    // refusals: n not a count in 1..kMaxClosest, an empty model
    for (float n : { 0.f, -1.f, 1.5f, float(mss::query::kMaxClosest + 1) }) {
        EXPECT_FALSE(one.tryMsg("closestMassN", { n, 0 })) << n;
        EXPECT_EQ(one.reply.name, nullptr);
    }
    EXPECT_TRUE(one.tryMsg("closestMassN", { float(mss::query::kMaxClosest), 0 }));
    EXPECT_EQ(one.reply.count, 6);
    Model<2> empty;
    EXPECT_FALSE(empty.tryMsg("closestMassN", { 1, 0, 0 }));
}

// massInfo [idx]: pmpd's idx Id mobile M D2 x.. v.. f.., one record per mass (the Id slot
// holds the number of masses: the engine knows no groups).
TEST(Queries, MassInfo) {
    Model<2> m;
    m.msg("mass", { 2, 1, 2, 0.3f });   // M 2 at (1, 2), DEnv 0.3
    m.msg("mass", { 0, 5, -1 });        // fixed
    m.net.setVelocity(0, 0, 0.25f);
    m.net.setVelocity(1, 0, -0.5f);
    m.msg("forceY", { 0, 0.125f });
    const char* name = nullptr;
    EXPECT_EQ(ask(m, "massInfo", { 0 }, &name), (std::vector<float> { 0, 2, 1, 2, 0.3f, 1, 2, 0.25f, -0.5f, 0, 0.125f }));
    EXPECT_STREQ(name, "/mss_massInfo");
    ASSERT_TRUE(m.tryMsg("massInfo", {}));
    EXPECT_EQ(m.reply.record, 11) << "one reply per mass";
    const std::vector<float> all(m.reply.values, m.reply.values + m.reply.count);
    EXPECT_EQ(all, (std::vector<float> { 0, 2, 1, 2, 0.3f, 1, 2, 0.25f, -0.5f, 0, 0.125f, //
                                         1, 2, 0, 0, 0, 5, -1, 0, 0, 0, 0 }));
    // 3D: 5 + 9 values
    Model<3> three;
    three.msg("mass", { 1, 1, 2, 3 });
    EXPECT_EQ(ask(three, "massInfo", { 0 }).size(), 14u);
    for (float bad : { 2.f, -1.f, 0.5f }) {
        EXPECT_FALSE(m.tryMsg("massInfo", { bad })) << bad;
        EXPECT_EQ(m.reply.name, nullptr);
    }
}

// linkInfo [idx]: pmpd's type idx Id active m1 m2 K D Pow L0 Lmin Lmax, then a tLink's
// direction (0 for the other kinds), one record per xlink.
TEST(Queries, LinkInfo) {
    Model<2> m;
    m.msg("mass", { 0, 0, 0 });
    m.msg("mass", { 1, 1, 0 });
    m.msg("mass", { 1, 0, 2 });
    m.msg("pmpdLink", { 0, 1, 0.5f, 0.1f, 1.5f, 0.2f, 3 }); // L0 = the current length, 1
    m.msg("tLink", { 0, 2, 0.3f, 0.05f, 3, 4 });            // V = (3, 4) / 5
    m.msg("setInactive", { 1 });
    const char* name = nullptr;
    const float power = float(int(mss::LawKind::Power)), tlink = float(int(mss::LawKind::TLink));
    EXPECT_EQ(ask(m, "linkInfo", { 0 }, &name), (std::vector<float> { power, 0, 2, 1, 0, 1, 0.5f, 0.1f, 1.5f, 1, 0.2f, 3, 0, 0 }));
    EXPECT_STREQ(name, "/mss_linkInfo");
    const std::vector<float> t = ask(m, "linkInfo", { 1 });
    ASSERT_EQ(t.size(), 14u);
    EXPECT_EQ(std::vector<float>(t.begin(), t.begin() + 9), (std::vector<float> { tlink, 1, 2, 0, 0, 2, 0.3f, 0.05f, 1 }));
    EXPECT_EQ(t[9], m.net.xlink(1).L0);
    EXPECT_EQ(t[10], 0.f) << "tLink's Lmin default";
    EXPECT_NEAR(t[12], 0.6, 1e-6);
    EXPECT_NEAR(t[13], 0.8, 1e-6);
    ASSERT_TRUE(m.tryMsg("linkInfo", {}));
    EXPECT_EQ(m.reply.record, 14);
    EXPECT_EQ(m.reply.count, 28);
    EXPECT_EQ(m.reply.values[14 + 1], 1.f) << "the second record is xlink 1";
    for (float bad : { 2.f, -1.f, 0.5f }) {
        EXPECT_FALSE(m.tryMsg("linkInfo", { bad })) << bad;
        EXPECT_EQ(m.reply.name, nullptr);
    }
    // more xlinks than the old fixed reply held (4096 floats): every record, in order
    const int n = 4096 / mss::query::linkInfoSize<1>() + 1;
    Model<1> big(1, 1, 1, mss_test::makeCapacity(n + 1, n));
    for (int i = 0; i <= n; ++i)
        big.msg("mass", { 1, float(i) });
    for (int i = 0; i < n; ++i)
        big.msg("pmpdLink", { float(i), float(i + 1) });
    ASSERT_TRUE(big.tryMsg("linkInfo", {})) << big.lastError;
    EXPECT_EQ(big.reply.count, n * mss::query::linkInfoSize<1>());
    EXPECT_EQ(big.reply.values[(n - 1) * mss::query::linkInfoSize<1>() + 1], float(n - 1));
    EXPECT_TRUE(big.tryMsg("linkInfo", { float(n - 1) }));
}
