// mss_host.hpp: the network host a generic network UGen drives: setup (the plan's
// checks and memory), command dispatch (what ran, what was refused and why), the done
// and refused replies' contents, and what a new model in the Buffer does (loaded in
// place, outgrown, not a model, a load that failed).
#include "mss_host.hpp"
#include "model_packer.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

namespace {

using mss_test::Packer;
using mss::host::NetworkHost;
using mss::host::Take;

// A 1D chain: a fixed mass, n mobile ones at x = 1..n, a fixed one; links of stiffness K;
// one output (mass 1's position).
Packer chain(int n, float K, int dim = 1) {
    Packer p;
    p.dim = dim;
    p.inlets = 0;
    p.outlets = 1;
    p.mass(0.f, { 0.f }, { 0.f }, { 0.f }, 0.f, 0.f);
    for (int i = 0; i < n; ++i)
        p.mass(1.f, { float(i + 1) }, { 0.f }, { 0.f }, 0.f, 0.f);
    p.mass(0.f, { float(n + 1) }, { 0.f }, { 0.f }, 0.f, 0.f);
    for (int i = 0; i <= n; ++i)
        p.links.push_back({ float(i), float(i + 1), K, 0.01f, 1.f, 1.f });
    p.outs.push_back({ 0.f, 0.f, 0.f, 1.f, 1.f });
    return p;
}

const mss::CommandSpec& spec(const char* name) {
    for (int c = 0; c < mss::kNumCommands; ++c)
        if (!std::strcmp(mss::kCommands[c].name, name))
            return mss::kCommands[c];
    ADD_FAILURE() << "no command " << name;
    return mss::kCommands[0];
}

// A host with its memory, started on a packed model as a UGen with `outputs` outputs
// asking for `asked` (masses, links, NLlinks, in, out bindings) would be.
struct Started {
    NetworkHost<1> host;
    std::vector<char> memory;

    bool start(const std::vector<float>& buf, std::vector<float> asked = { 0, 0, 0, 0, 0 }, int outputs = 1) {
        host.configure(outputs, 0, 0, 64);
        mss::ParsedModel m;
        mss::Error err;
        if (host.parse(buf.data(), long(buf.size()), m, err) != mss::Parsed::Ok)
            return false;
        const float a[5] = { asked[0], asked[1], asked[2], asked[3], asked[4] };
        if (!host.plan(m, 7.f, a, err))
            return false;
        memory.assign(host.bytes(), 0);
        if (!host.create(memory.data(), memory.size()))
            return false;
        mss::Attach implicit;
        mss::Error ierr;
        return host.load(m, err, implicit, ierr);
    }

    // What the host makes of a new model in the Buffer.
    Take take(const std::vector<float>& buf, std::string* why = nullptr) {
        mss::ParsedModel m;
        mss::Error err, ierr;
        mss::Attach implicit;
        const mss::Parsed p = host.parse(buf.data(), long(buf.size()), m, err);
        const Take t = host.take(p, m, err, implicit, ierr);
        if (why)
            *why = err.text();
        return t;
    }

    // Runs a command; its done replies collected (each one's values).
    mss::host::CommandOutcome run(const char* name, std::vector<float> args, std::vector<std::vector<float>>* done,
                                  bool numeric = true, std::string* why = nullptr) {
        mss::Error err;
        const mss::CommandSpec& cmd = spec(name);
        const mss::host::CommandOutcome r = host.command(cmd, args.data(), int(args.size()), numeric, err);
        if (why)
            *why = err.text();
        if (done) {
            done->clear();
            if (!r.refused)
                host.doneReplies(cmd, [&](int n, const float* v) { done->emplace_back(v, v + n); });
        }
        return r;
    }

    // A mass's position, as the network holds it.
    float position(int mass) {
        float r[mss::format::kXLinkSize];
        host.instance()->recordOf(mss::format::RMass, mass, r);
        return r[mss::format::rec::mass::at(mss::format::rec::mass::x, 1)];
    }
};

float rowOf(const char* name) { return float(&spec(name) - mss::kCommands); }

TEST(Host, PlanRefusesAnotherDimensionAndAStatusOutputWithoutOutputs) {
    std::vector<float> buf = chain(3, 0.1f, 2).pack();
    NetworkHost<1> host;
    host.configure(1, 0, 0, 64);
    mss::ParsedModel m;
    mss::Error err;
    ASSERT_EQ(host.parse(buf.data(), long(buf.size()), m, err), mss::Parsed::Ok) << err.text();
    const float none[5] = { 0, 0, 0, 0, 0 };
    EXPECT_FALSE(host.plan(m, 7.f, none, err));
    EXPECT_STREQ(err.text(), "buffer 7 holds a 2D model; play it with MSS2D");

    Packer s = chain(3, 0.1f);
    s.onDiverge = float(mss::format::kStatusOutputFlag); // mute, and a status output
    buf = s.pack();
    host.configure(0, 0, 0, 64);
    ASSERT_EQ(host.parse(buf.data(), long(buf.size()), m, err), mss::Parsed::Ok) << err.text();
    EXPECT_FALSE(host.plan(m, 7.f, none, err));
    EXPECT_NE(std::string(err.text()).find("status output"), std::string::npos) << err.text();
    // with one output, that output is the status: no model output is left
    host.configure(1, 0, 0, 64);
    ASSERT_TRUE(host.plan(m, 7.f, none, err)) << err.text();
    EXPECT_TRUE(host.hasStatus());
    EXPECT_EQ(host.numOutlets(), 0);
}

TEST(Host, PlanSizesTheMemoryForTheCapacityAsked) {
    const std::vector<float> buf = chain(3, 0.1f).pack();
    Started own, more;
    ASSERT_TRUE(own.start(buf));
    ASSERT_TRUE(more.start(buf, { 100, 100, 0, 0, 0 }));
    EXPECT_GT(more.host.bytes(), own.host.bytes());
    EXPECT_EQ(own.host.instance()->capacity().masses, 5);
    EXPECT_EQ(more.host.instance()->capacity().masses, 100);
    EXPECT_EQ(more.host.instance()->capacity().links, 100);
    // too little memory: no instance
    NetworkHost<1> h;
    h.configure(1, 0, 0, 64);
    mss::ParsedModel m;
    mss::Error err;
    ASSERT_EQ(h.parse(buf.data(), long(buf.size()), m, err), mss::Parsed::Ok);
    const float none[5] = { 0, 0, 0, 0, 0 };
    ASSERT_TRUE(h.plan(m, 0.f, none, err));
    std::vector<char> small(h.bytes() / 2);
    EXPECT_FALSE(h.create(small.data(), small.size()));
    EXPECT_EQ(h.instance(), nullptr);
}

TEST(Host, CommandWithoutModelOrWithSymbolsIsIgnoredAndRefused) {
    NetworkHost<1> idle;
    idle.configure(1, 0, 0, 64);
    mss::Error err;
    const float args[2] = { 1.f, 2.f };
    mss::host::CommandOutcome r = idle.command(spec("mass"), args, 2, true, err);
    EXPECT_FALSE(r.ran);
    EXPECT_TRUE(r.refused);
    EXPECT_EQ(r.refusal, mss::Refusal::NoModel);
    EXPECT_EQ(r.refusedReply[0], rowOf("mass"));
    EXPECT_EQ(r.refusedReply[1], float(int(mss::Refusal::NoModel)));
    ASSERT_NE(r.ignored, nullptr);
    EXPECT_NE(std::string(r.ignored).find("no model"), std::string::npos);

    Started s;
    ASSERT_TRUE(s.start(chain(3, 0.1f).pack(), { 10, 0, 0, 0, 0 }));
    std::vector<std::vector<float>> done;
    r = s.run("mass", { 1.f, 2.f }, &done, false);
    EXPECT_FALSE(r.ran);
    EXPECT_TRUE(r.refused);
    EXPECT_EQ(r.refusal, mss::Refusal::BadArgument);
    ASSERT_NE(r.ignored, nullptr);
    EXPECT_NE(std::string(r.ignored).find("numbers"), std::string::npos);
    // nothing was made
    EXPECT_EQ(s.run("mass", { 1.f, 2.f }, &done).refused, false);
    ASSERT_EQ(done.size(), 1u);
    EXPECT_EQ(done[0][2], 5.f); // the first new mass is still number 5
}

TEST(Host, DoneReplyCarriesTheServersRecord) {
    Started s;
    ASSERT_TRUE(s.start(chain(3, 0.1f).pack(), { 6, 5, 0, 0, 0 }));
    std::vector<std::vector<float>> done;
    // pmpd~'s mass M X: a mobile mass of M at X, at rest, the sixth (index 5)
    mss::host::CommandOutcome r = s.run("mass", { 2.5f, 7.f }, &done);
    EXPECT_TRUE(r.ran);
    EXPECT_FALSE(r.refused);
    EXPECT_EQ(r.ignored, nullptr);
    ASSERT_EQ(done.size(), 1u);
    namespace mf = mss::format::rec::mass;
    ASSERT_EQ(int(done[0].size()), 3 + mss::format::massSize(1));
    EXPECT_EQ(done[0][0], rowOf("mass"));
    EXPECT_EQ(done[0][1], float(mss::format::RMass));
    EXPECT_EQ(done[0][2], 5.f);
    EXPECT_EQ(done[0][3 + mf::at(mf::m, 1)], 2.5f);
    EXPECT_EQ(done[0][3 + mf::at(mf::x, 1)], 7.f);
    EXPECT_EQ(done[0][3 + mf::at(mf::v, 1)], 0.f);
    EXPECT_EQ(done[0][3 + mf::at(mf::f, 1)], 0.f);

    // link m1 m2 K D (1D): the fifth link (index 4), between masses 1 and 5
    r = s.run("link", { 1.f, 5.f, 0.25f, 0.5f }, &done);
    ASSERT_FALSE(r.refused);
    ASSERT_EQ(done.size(), 1u);
    namespace lf = mss::format::rec::link;
    EXPECT_EQ(done[0][0], rowOf("link"));
    EXPECT_EQ(done[0][1], float(mss::format::RLink));
    EXPECT_EQ(done[0][2], 4.f);
    EXPECT_EQ(done[0][3 + lf::m1], 1.f);
    EXPECT_EQ(done[0][3 + lf::m2], 5.f);
    EXPECT_EQ(done[0][3 + lf::k], 0.25f);
    EXPECT_EQ(done[0][3 + lf::d], 0.5f);
}

TEST(Host, RefusedReplyCarriesRowAndReason) {
    Started s;
    ASSERT_TRUE(s.start(chain(3, 0.1f).pack())); // capacity: the model's own 5 masses
    std::vector<std::vector<float>> done;
    std::string why;
    mss::host::CommandOutcome r = s.run("mass", { 1.f, 2.f }, &done, true, &why);
    EXPECT_TRUE(r.ran);
    EXPECT_TRUE(r.refused);
    EXPECT_EQ(r.ignored, nullptr);
    EXPECT_EQ(r.refusal, mss::Refusal::Capacity);
    EXPECT_NE(why.find("too many masses (capacity 5)"), std::string::npos) << why;
    EXPECT_TRUE(done.empty());
    EXPECT_EQ(s.host.numDoneReplies(), 0);
    EXPECT_EQ(r.refusedReply[0], rowOf("mass"));
    EXPECT_EQ(r.refusedReply[1], float(int(mss::Refusal::Capacity)));

    r = s.run("link", { 0.f, 9.f, 1.f, 0.f }, &done, true, &why); // no mass 9
    EXPECT_TRUE(r.refused);
    EXPECT_EQ(r.refusal, mss::Refusal::NoElement);
    EXPECT_EQ(r.refusedReply[0], rowOf("link"));
    EXPECT_EQ(r.refusedReply[1], float(int(mss::Refusal::NoElement)));
}

TEST(Host, ResetRecoversAndRepliesTheWholeModel) {
    Started s;
    ASSERT_TRUE(s.start(chain(3, 0.1f).pack()));
    std::vector<std::vector<float>> done;
    mss::host::CommandOutcome r = s.run("reset", {}, &done);
    EXPECT_TRUE(r.recovered);
    ASSERT_EQ(done.size(), 1u);
    ASSERT_EQ(done[0].size(), 3u);
    EXPECT_EQ(done[0][1], -1.f);
    EXPECT_EQ(done[0][2], -1.f);
    EXPECT_FALSE(s.run("setK", { 0.f, 0.2f }, &done).recovered);
}

TEST(Host, QueryAnswersAndSplitsIntoLines) {
    Started s;
    ASSERT_TRUE(s.start(chain(3, 0.1f).pack()));
    std::vector<std::vector<float>> done;
    ASSERT_FALSE(s.run("massInfo", {}, &done).refused);
    EXPECT_TRUE(done.empty()); // a query makes no done reply
    const mss::Reply& r = s.host.answer();
    ASSERT_NE(r.name, nullptr);
    EXPECT_STREQ(r.name, "/mss_massInfo");
    EXPECT_GT(r.record, 0);
    EXPECT_EQ(r.count, 5 * r.record);
    int lines = 0, values = 0;
    mss::forEachAnswerLine(r, [&](int first, int n) {
        EXPECT_EQ(first, values);
        values += n;
        ++lines;
    });
    EXPECT_EQ(values, r.count);
    EXPECT_EQ(lines, 5); // one per mass
    // a record per line
    float store[16];
    mss::Reply rec;
    rec.attach(store, 16);
    rec.start("/mss_x", 3);
    for (int k = 0; k < 7; ++k)
        rec.add(float(k));
    std::vector<int> sizes;
    mss::forEachAnswerLine(rec, [&](int, int n) { sizes.push_back(n); });
    EXPECT_EQ(sizes, (std::vector<int> { 3, 3, 1 }));
    // an empty answer is one empty line; no answer, none
    mss::Reply empty;
    empty.attach(store, 16);
    empty.start("/mss_y");
    sizes.clear();
    mss::forEachAnswerLine(empty, [&](int, int n) { sizes.push_back(n); });
    EXPECT_EQ(sizes, (std::vector<int> { 0 }));
    mss::Reply none;
    sizes.clear();
    mss::forEachAnswerLine(none, [&](int, int n) { sizes.push_back(n); });
    EXPECT_TRUE(sizes.empty());
}

TEST(Host, RedefinitionThatFitsLoadsInPlace) {
    Started s;
    ASSERT_TRUE(s.start(chain(3, 0.1f).pack(), { 8, 8, 0, 0, 0 }));
    // another model within the capacity: positions from the new one
    Packer p = chain(5, 0.3f);
    p.masses[1][1] = 4.5f; // mass 1 at 4.5 (M, x, v, f, dEnv, dEnvOffset)
    EXPECT_EQ(s.take(p.pack()), Take::Loaded);
    EXPECT_EQ(s.position(1), 4.5f);
    EXPECT_EQ(s.position(6), 6.f);
}

// The answers' memory follows the capacity asked for, not the first model: grown by live
// edits or replaced by a larger model within the capacity (MSSDef), every element's
// massInfo and massPosXL still answer whole; a larger model is outgrown (the synth is made
// again, with memory for it), never answered in part.
TEST(Host, AnswersFitAfterGrowthAndRedefinition) {
    Started s;
    ASSERT_TRUE(s.start(chain(3, 0.1f).pack(), { 2000, 2000, 0, 0, 0 }));
    const int floats = s.host.replyFloats();
    EXPECT_EQ(long(floats), mss::answerFloats<1>(s.host.instance()->capacity()));
    EXPECT_GE(floats, 2000 * mss::query::massInfoSize<1>());
    for (int i = 3; i < 1500; ++i) {
        ASSERT_FALSE(s.run("mass", { 1, float(i) }, nullptr).refused);
    }
    ASSERT_FALSE(s.run("massInfo", {}, nullptr).refused);
    EXPECT_EQ(s.host.answer().count, 1502 * mss::query::massInfoSize<1>()); // chain(3): 5 masses, + 1497
    EXPECT_EQ(s.take(chain(1998, 0.2f).pack()), Take::Loaded); // 2000 masses, 1999 links
    EXPECT_EQ(s.host.replyFloats(), floats) << "the same memory";
    ASSERT_FALSE(s.run("massPosXL", {}, nullptr).refused);
    EXPECT_EQ(s.host.answer().count, int(mss::out::listFloats(2000)));
    EXPECT_EQ(s.host.answer().values[1], 2000.f);
    ASSERT_FALSE(s.run("massInfo", {}, nullptr).refused);
    EXPECT_EQ(s.host.answer().count, 2000 * mss::query::massInfoSize<1>());
    std::string why;
    EXPECT_EQ(s.take(chain(1999, 0.2f).pack(), &why), Take::Outgrown) << why;
}

TEST(Host, RedefinitionThatDoesNotFitIsOutgrownAndChangesNothing) {
    Started s;
    ASSERT_TRUE(s.start(chain(3, 0.1f).pack()));
    std::string why;
    EXPECT_EQ(s.take(chain(4, 0.1f).pack(), &why), Take::Outgrown); // 6 masses > 5
    EXPECT_NE(why.find("exceed its capacity"), std::string::npos) << why;
    Packer dbl = chain(3, 0.1f);
    dbl.precision = 64.f;
    EXPECT_EQ(s.take(dbl.pack(), &why), Take::Outgrown);
    EXPECT_NE(why.find("precision"), std::string::npos) << why;
    EXPECT_EQ(s.take(chain(3, 0.1f, 2).pack(), &why), Take::Outgrown);
    EXPECT_NE(why.find("2D"), std::string::npos) << why;
    EXPECT_EQ(s.position(1), 1.f); // the old model plays on
}

TEST(Host, RedefinitionThatIsNoModelKeepsTheOldOne) {
    Started s;
    ASSERT_TRUE(s.start(chain(3, 0.1f).pack()));
    const std::vector<float> zeros(256, 0.f); // a b_alloc
    EXPECT_EQ(s.take(zeros), Take::NotAModel);
    EXPECT_EQ(s.position(1), 1.f);
}

TEST(Host, RedefinitionThatFailsToLoadKeepsTheOldOne) {
    Started s;
    ASSERT_TRUE(s.start(chain(3, 0.1f).pack(), { 8, 8, 0, 0, 0 }));
    Packer p = chain(3, 0.1f);
    p.links[1][1] = 40.f; // a link to a mass the model does not have: the network section is malformed
    p.masses[1][1] = 9.f;
    std::string why;
    EXPECT_EQ(s.take(p.pack(), &why), Take::LoadFailed);
    EXPECT_FALSE(why.empty());
    EXPECT_EQ(s.position(1), 1.f);
}

TEST(Host, DivergeActionFollowsTheHeader) {
    const mss::host::DivergeAction mute = mss::host::divergeAction(mss::format::OnDiverge::Mute);
    EXPECT_EQ(mute.status, 1.f);
    EXPECT_TRUE(mute.mute);
    EXPECT_FALSE(mute.reload || mute.clamp);
    const mss::host::DivergeAction reset = mss::host::divergeAction(mss::format::OnDiverge::Reset);
    EXPECT_EQ(reset.status, 2.f);
    EXPECT_TRUE(reset.reload);
    EXPECT_FALSE(reset.mute || reset.clamp);
    const mss::host::DivergeAction clamp = mss::host::divergeAction(mss::format::OnDiverge::Clamp);
    EXPECT_EQ(clamp.status, 3.f);
    EXPECT_TRUE(clamp.clamp);
    EXPECT_FALSE(clamp.mute || clamp.reload);
}

TEST(Host, IntegratorArgumentsAreWholeCodes) {
    mss::Scheme scheme = mss::Scheme::Pmpd;
    int n = 0;
    EXPECT_TRUE(mss::host::integratorArgs(1.f, 4.f, scheme, n));
    EXPECT_EQ(scheme, mss::Scheme::Verlet);
    EXPECT_EQ(n, 4);
    EXPECT_FALSE(mss::host::integratorArgs(1.5f, 1.f, scheme, n));
    EXPECT_FALSE(mss::host::integratorArgs(float(int(mss::Scheme::Count)), 1.f, scheme, n));
    EXPECT_FALSE(mss::host::integratorArgs(0.f, 0.f, scheme, n));
    EXPECT_FALSE(mss::host::integratorArgs(0.f, float(mss::kMaxSubsteps + 1), scheme, n));
    EXPECT_FALSE(mss::host::integratorArgs(-1.f, 1.f, scheme, n));
}

} // namespace
