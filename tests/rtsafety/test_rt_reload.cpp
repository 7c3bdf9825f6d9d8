// MSS1D/2D/3D in the fake server (fake_server.hpp): what a reload promises, and what a
// flood of commands may cost (issue 19, items 5, 7 and 8).
//   - A reload recovers from a NaN control-rate parameter whatever the order of events:
//     after it the unit plays exactly what a new synth of the model plays.
//   - A reload that fails (a readout out of range or larger than the synth was built
//     for, a malformed network section, a new model beside a stale implicit factor)
//     changes nothing: the previous model plays on, sample for sample as without the
//     reload; one that succeeds plays as a new synth of the new model.
//   - However many commands arrive between two blocks, a unit sends at most
//     MessageBudget::kRepliesPerPeriod node replies and kPostsPerPeriod posts per control
//     period, spreads one query's answer over the next periods, and says what it dropped.
//   - The structure protocol's done and refused replies are never dropped: a flood of
//     creation commands larger than the unit's reply queue (MessageBudget::kStateEntries)
//     in one period is applied as far as the queue has room for the replies, without heap
//     use; every applied command's done reply comes, in order, over the next periods; the
//     others change nothing and are counted in /mss_dropped (and posted).
#include "fake_server.hpp"
#include "model_packer.hpp"
#include "mss_implicit_factor.hpp"
#include "mss_commands.hpp" // (Refusal)
#include "mss_message_budget.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

using fake::FakeSynth;

namespace {

const char* unitName(int dim) { return dim == 1 ? "MSS1D" : dim == 2 ? "MSS2D" : "MSS3D"; }

// A chain of 6 mobile masses between two fixed ones, driven at mass 3 by the signal
// input; a parameter scales link 0's K; two outputs (mass 2's and mass 4's position).
// stiffness: the links' K (another value: another model of the same size).
mss_test::Packer chainModel(int dim, float stiffness = 0.1f) {
    mss_test::Packer p;
    p.dim = dim;
    p.inlets = 1;
    p.outlets = 2;
    p.mass(0.f, { 0.f, 0.f, 0.f }, {}, {}, 0.f, 0.f);
    for (int i = 1; i <= 6; ++i)
        p.mass(1.f, { float(i), 0.1f * float(i % 2), 0.f }, {}, {}, 0.001f, 0.f);
    p.mass(0.f, { 7.f, 0.f, 0.f }, {}, {}, 0.f, 0.f);
    for (int i = 0; i < 7; ++i)
        p.links.push_back({ float(i), float(i + 1), stiffness, 0.001f, dim > 1 ? 0.8f : 0.f, 1.f });
    p.ins.push_back({ 1.f, 0.f, 0.f, 3.f, 0.1f });
    p.outs.push_back({ 0.f, 0.f, 0.f, 2.f, 1.f });
    p.outs.push_back({ 0.f, 0.f, 1.f, 4.f, 1.f });
    p.params.push_back(1.f);
    p.paramBindings.push_back({ 0.f, float(mss::Field::LinkK), 0.f, 0.1f });
    return p;
}

// A readout section (masses 1..n, their positions into slots), appended to a model.
std::vector<float> withReadout(std::vector<float> model, std::vector<int> masses) {
    mss_test::ReadoutSection r;
    r.selection(0, masses);
    r.probe(0, mss::Quantity::Pos, 0, -1, true);
    model.push_back(mss::format::kReadoutMarker);
    model.push_back(float(r.d.size()));
    model.insert(model.end(), r.d.begin(), r.d.end());
    return model;
}

// The implicit scheme (2 sub-steps) and its factor, as the mssImplicit BufGen writes it.
std::vector<float> withFactor(std::vector<float> model) {
    model[mss::format::HScheme] = float(int(mss::Scheme::Implicit));
    model[mss::format::HSubsteps] = 2.f;
    std::vector<float> out;
    mss::implicit::FactorSummary sum;
    mss::Error err;
    EXPECT_TRUE(mss::implicit::modelWithFactor(model.data(), long(model.size()), out, sum, err)) << err.text();
    return out;
}

// UGen inputs: bufnum, loops, 1 inlet, 1 parameter, capacity 16 each, state Buffer 1
// (recording nothing unless the model has slots), the signal, the parameter.
std::vector<float> inputs(float param = 1.f) {
    return { 0.f, 1.f, 1.f, 1.f, 16, 16, 16, 16, 16, 1.f, 0.f, 0.f, param };
}
constexpr int kParamInput = 12;

// A synth of `model` (Buffer 0; Buffer 1: 64 floats of state) at audio rate, its
// parameter at control rate.
struct Synth {
    std::vector<float> model;
    std::vector<float> state = std::vector<float>(64, 0.f);
    FakeSynth s;
    Synth(int dim, std::vector<float> m, float param = 1.f, std::vector<float> in = {})
        : model(std::move(m)),
          s(unitName(dim), in.empty() ? inputs(param) : in, { 11 }, 2, true,
            { { model.data(), 1, int(model.size()) }, { state.data(), 1, int(state.size()) } }) {
        s.wires[kParamInput].mCalcRate = calc_BufRate; // a control-rate parameter (ramped)
        s.construct();
    }
    ~Synth() { s.destroy(); }
    void setParam(float v) {
        s.inBufs[kParamInput][0] = v;
        s.wires[kParamInput].mScalarValue = v;
    }
    // The model Buffer holds another model now (as after b_alloc and b_setn).
    void replaceModel(std::vector<float> m) {
        model = std::move(m);
        SndBuf& b = s.buffers[0];
        b.data = model.data();
        b.frames = int(model.size());
        b.samples = b.frames;
    }
    // n blocks; every output sample of them, in order.
    std::vector<float> render(int blocks) {
        std::vector<float> got;
        for (int b = 0; b < blocks; ++b) {
            s.calc(1);
            for (const float* out : s.outBufs)
                got.insert(got.end(), out, out + s.unit->mBufLength);
        }
        return got;
    }
};

bool bitEqual(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](float x, float y) {
               return std::memcmp(&x, &y, sizeof(float)) == 0;
           });
}

float peakOf(const std::vector<float>& v) {
    float p = 0.f;
    for (float x : v)
        p = std::isfinite(x) ? std::max(p, std::fabs(x)) : INFINITY;
    return p;
}

int timesPrinted(const char* text) {
    return int(std::count_if(fake::printed.begin(), fake::printed.end(),
                             [&](const std::string& s) { return s.find(text) != std::string::npos; }));
}

} // namespace

class Reload : public ::testing::TestWithParam<int> {
protected:
    void SetUp() override {
        fake::loadPlugin(MSS_PLUGIN_PATH);
        fake::resetState();
    }
};

// /n_set k NaN, k 0.05, then reload (and: NaN, reload while still NaN, 0.05, reload):
// after the last reload the unit plays what a new synth with k 0.05 plays, from its
// first block (before the fix the first block ramped from the NaN and diverged again).
TEST_P(Reload, RecoversFromNaNParameterWhateverTheOrder) {
    const int dim = GetParam();
    const std::vector<float> model = chainModel(dim).pack();
    Synth fresh(dim, model, 0.05f);
    const std::vector<float> expected = fresh.render(8);
    ASSERT_GT(peakOf(expected), 0.f);
    ASSERT_TRUE(std::isfinite(peakOf(expected)));
    for (bool reloadWhileNaN : { false, true }) {
        Synth synth(dim, model);
        synth.render(4);
        synth.setParam(NAN);
        EXPECT_EQ(peakOf(synth.render(3)), 0.f) << "a NaN parameter mutes";
        if (reloadWhileNaN) {
            synth.s.command("reload");
            EXPECT_EQ(peakOf(synth.render(3)), 0.f) << "still NaN: muted again";
        }
        synth.setParam(0.05f);
        EXPECT_EQ(peakOf(synth.render(3)), 0.f) << "muted until reload";
        synth.s.command("reload");
        const std::vector<float> got = synth.render(8);
        EXPECT_TRUE(bitEqual(got, expected))
            << (reloadWhileNaN ? "NaN, reload, 0.05, reload" : "NaN, 0.05, reload")
            << ": after the reload the unit plays as a new synth (peak " << peakOf(got) << ")";
    }
}

// Each kind of failed reload: the previous model plays on, sample for sample as a synth
// that got no reload; the state Buffer's slots as well.
TEST_P(Reload, FailedReloadKeepsThePreviousModelWhole) {
    const int dim = GetParam();
    struct Case {
        const char* what;
        std::vector<float> playing, replacement;
    };
    const std::vector<float> plain = chainModel(dim).pack(), other = chainModel(dim, 0.3f).pack();
    std::vector<float> badLink = other;
    badLink[std::size_t(mss::format::kHeaderSize + mss::format::kBoundsSize + 8 * mss::format::massSize(dim))] = 99.f;
    const std::vector<Case> cases = {
        { "readout element 99 out of range", withReadout(plain, { 1, 2 }), withReadout(other, { 1, 99 }) },
        { "readout larger than the synth was built for", withReadout(plain, { 1, 2 }),
          withReadout(other, { 1, 2, 3, 4, 5, 6 }) },
        { "a link to mass 99 (a bad network section)", plain, badLink },
        { "a new model with a malformed readout beside the playing model's implicit factor",
          withFactor(withReadout(plain, { 1, 2 })), withFactor(withReadout(other, { 1, 99 })) },
    };
    for (const Case& c : cases) {
        Synth reference(dim, c.playing), synth(dim, c.playing);
        reference.render(5);
        synth.render(5);
        fake::printed.clear();
        synth.replaceModel(c.replacement);
        synth.s.command("reload");
        EXPECT_EQ(timesPrinted("reload failed"), 1) << c.what << ": says so";
        const std::vector<float> expected = reference.render(20), got = synth.render(20);
        EXPECT_GT(peakOf(expected), 0.f) << c.what;
        EXPECT_TRUE(bitEqual(got, expected)) << c.what << ": the previous model must play on unchanged";
        EXPECT_TRUE(bitEqual(synth.state, reference.state)) << c.what << ": and write the same slots";
    }
}

// A reload that succeeds plays the new model as a new synth of it would, its implicit
// factor attached (the new model's, not the one it replaces).
TEST_P(Reload, SuccessfulReloadPlaysTheNewModelWithItsFactor) {
    const int dim = GetParam();
    const std::vector<float> first = withFactor(withReadout(chainModel(dim).pack(), { 1, 2 }));
    const std::vector<float> second = withFactor(withReadout(chainModel(dim, 0.3f).pack(), { 3, 4 }));
    Synth fresh(dim, second);
    const std::vector<float> expected = fresh.render(10);
    Synth synth(dim, first);
    synth.render(5);
    synth.replaceModel(second);
    fake::printed.clear();
    synth.s.command("reload");
    EXPECT_EQ(timesPrinted("reload failed"), 0);
    EXPECT_EQ(timesPrinted("pmpd's step instead"), 0) << "the new factor fits the new model";
    EXPECT_TRUE(bitEqual(synth.render(10), expected)) << "a reload plays as a new synth of the new model";
}

// 100 massInfo in one packet (8 masses: 100 answers of one packed reply each, 800
// records), then 1,000 bad commands: at most the budget per control period; the first 32
// answers whole at once, the 33rd waits for the next period, the 67 that come while it
// waits are refused (busy: they would answer into its storage), their refusals and posts
// within the budgets (the posts beyond it dropped and said so, once); afterwards queries
// answer again.
TEST_P(Reload, CommandFloodsStayWithinTheReplyAndPostBudget) {
    const int dim = GetParam();
    Synth synth(dim, chainModel(dim).pack());
    synth.s.world.mRealTime = true; // posts are budgeted on realtime servers (NRT keeps them all)
    synth.render(2);
    const int perPeriod = mss::MessageBudget::kRepliesPerPeriod;
    const std::size_t packed = std::size_t(1 + 8 * (dim == 1 ? 8 : dim == 2 ? 11 : 14)); // [size, 8 records]
    fake::replies = 0;
    fake::sent.clear();
    for (int k = 0; k < 100; ++k)
        synth.s.command("massInfo");
    EXPECT_EQ(fake::replies, perPeriod) << "replies in the control period of the flood";
    for (const fake::SentReply& r : fake::sent) {
        EXPECT_EQ(r.values.size(), packed) << "whole answers, one reply each";
    }
    for (int b = 0; b < 5; ++b) {
        const int before = fake::replies;
        synth.render(1);
        EXPECT_LE(fake::replies - before, perPeriod) << "block " << b;
    }
    int answers = 0, refused = 0;
    for (const fake::SentReply& r : fake::sent) {
        answers += r.path == "/mss_massInfo" ? 1 : 0;
        refused += r.path == "/mss_refused" && r.values.size() == 2u && r.values[1] == float(int(mss::Refusal::Busy)) ? 1 : 0;
    }
    EXPECT_EQ(answers, 33) << "32 at once, one in the next periods";
    EXPECT_EQ(refused, 67) << "the others refused, busy";
    EXPECT_EQ(timesPrinted("dropped"), 1) << "the posts dropped are told once";
    EXPECT_GE(timesPrinted("still going out"), 1);

    fake::printed.clear();
    for (int k = 0; k < 1000; ++k)
        synth.s.command("mass", { NAN });
    EXPECT_LE(int(fake::printed.size()), mss::MessageBudget::kPostsPerPeriod) << "posts in the flood's period";

    // a second later (drops are told at most once a second): the unit answers whole again
    synth.render(48000 / 64 + 2);
    fake::replies = 0;
    fake::sent.clear();
    fake::printed.clear();
    synth.s.command("massInfo");
    synth.render(1);
    ASSERT_EQ(fake::replies, 1) << "one answer, whole, once the flood is over";
    EXPECT_EQ(fake::sent[0].values.size(), packed);
}

// An answer of many replies (massInfo of 1,208 masses: 39 to 68 packed replies), without
// heap use: the first 32 at once, then no more until the language acknowledges them
// (answerAck), or 50 ms without one; a query meanwhile is refused (busy) and leaves the
// answer as it was; every record arrives once, in order (index and position).
TEST_P(Reload, LongAnswersGoAsTheLanguageAcknowledgesThem) {
    const int dim = GetParam();
    std::vector<float> in = inputs();
    in[4] = 2000.f; // the masses' capacity (input 4)
    Synth synth(dim, chainModel(dim).pack(), 1.f, in);
    synth.s.world.mRealTime = true;
    synth.render(2);
    const int added = 1200, masses = 8 + added, size = 5 + 3 * dim, per = 255 / size;
    const int replies = (masses + per - 1) / per, window = mss::MessageBudget::kAnswerWindow;
    for (int k = 0; k < added; k += 200) { // (within the reply queue: 200 per period)
        for (int j = 0; j < 200; ++j)
            synth.s.command("mass", { 0.f, float(k + j) / 4.f, 0.f, 0.f });
        synth.render(10);
    }
    ASSERT_GT(replies, window);
    fake::replies = 0;
    fake::sent.clear();
    fake::printed.clear();
    int ahead = 0, afterAck = 0;
    const fake::Count heap = fake::counted([&] {
        synth.s.command("massInfo");
        synth.s.calc(5);
        ahead = fake::replies;
        synth.s.command("testMassL", { 1.f }); // busy: refused
        synth.s.command("answerAck", { 4.f });
        synth.s.calc(5);
        afterAck = fake::replies;
        synth.s.calc(48000 / 64); // a second: the rest, a window per 50 ms without acks
    });
    EXPECT_EQ(heap.total(), 0) << "no heap use for a long answer";
    EXPECT_EQ(ahead, window) << "at most a window ahead of the acknowledgements";
    EXPECT_EQ(afterAck, window + 1 + 4) << "the refusal, then 4 more for 4 acknowledged";
    std::vector<float> records;
    int refusedBusy = 0;
    for (const fake::SentReply& r : fake::sent) {
        if (r.path == "/mss_refused") {
            refusedBusy += r.values.size() == 2u && r.values[1] == float(int(mss::Refusal::Busy)) ? 1 : 0;
            continue;
        }
        ASSERT_EQ(r.path, "/mss_massInfo");
        ASSERT_LE(r.values.size(), std::size_t(mss::Reply::kReplyFloats));
        ASSERT_EQ(r.values[0], float(size));
        records.insert(records.end(), r.values.begin() + 1, r.values.end());
    }
    EXPECT_EQ(refusedBusy, 1);
    EXPECT_EQ(timesPrinted("testMassL refused: the answer to an earlier query is still going out"), 1);
    ASSERT_EQ(int(records.size()), masses * size) << "every record, once";
    for (int i = 8; i < masses; ++i) {
        ASSERT_EQ(records[std::size_t(i * size)], float(i)) << "in order";
        ASSERT_EQ(records[std::size_t(i * size + 5)], float(i - 8) / 4.f) << "mass " << i << "'s position";
    }
}

// 400 "mass" commands in one period to a unit with room for 1,000 masses: the first 32
// done replies go at once (the period's budget), the queue holds kStateEntries more, so
// 32 + 256 commands are applied and 112 are not. Over the next periods every applied
// command's done reply arrives, in order (masses 8, 9, ...), at most the budget per
// period; /mss_dropped says 112 were not applied, and a post says so; a mass made later
// gets the next index (the unapplied ones made nothing). No heap use throughout.
TEST_P(Reload, CreationFloodBeyondTheReplyQueueIsAppliedOnlyAsFarAsItsRepliesFit) {
    const int dim = GetParam();
    std::vector<float> in = inputs();
    in[4] = 1000.f; // the masses' capacity (input 4)
    Synth synth(dim, chainModel(dim).pack(), 1.f, in);
    synth.s.world.mRealTime = true;
    synth.render(2);
    const int perPeriod = mss::MessageBudget::kRepliesPerPeriod, queue = mss::MessageBudget::kStateEntries;
    const int flood = 400, applied = perPeriod + queue, first = 8; // the model has 8 masses
    fake::replies = 0;
    fake::sent.clear();
    fake::printed.clear();
    const fake::Count heap = fake::counted([&] {
        for (int k = 0; k < flood; ++k)
            synth.s.command("mass", { 1.f, float(k % 7), 0.5f, 0.f, 0.f });
        EXPECT_EQ(fake::replies, perPeriod) << "the flood's period: its budget";
        for (int b = 0; b < 2 * queue / perPeriod; ++b) {
            const int before = fake::replies;
            synth.s.calc(1); // (render collects the outputs in a vector: the test's heap use)
            EXPECT_LE(fake::replies - before, perPeriod) << "block " << b;
        }
    });
    EXPECT_EQ(heap.total(), 0) << "no heap use for the flood and its replies";
    int done = 0, dropped = 0;
    for (const fake::SentReply& r : fake::sent) {
        if (r.path == "/mss_done") {
            ASSERT_GE(r.values.size(), 3u);
            EXPECT_EQ(r.values[0], 0.f) << "the mass command's row";
            EXPECT_EQ(int(r.values[1]), int(mss::format::RMass));
            EXPECT_EQ(int(r.values[2]), first + done) << "done replies in order";
            ++done;
        } else if (r.path == "/mss_dropped") {
            ASSERT_EQ(r.values.size(), 3u);
            EXPECT_EQ(r.values[0], 0.f);
            EXPECT_EQ(r.values[2], float(flood - applied)) << "commands not applied";
            ++dropped;
        } else
            ADD_FAILURE() << "unexpected reply " << r.path;
    }
    EXPECT_EQ(done, applied) << "every applied command answered";
    EXPECT_EQ(dropped, 1) << "the report, once";
    EXPECT_EQ(timesPrinted("112 commands not applied"), 1);
    // the unapplied commands made nothing: the next mass is the next index
    fake::sent.clear();
    synth.s.command("mass", { 1.f, 3.f, 0.5f, 0.f, 0.f });
    ASSERT_EQ(fake::sent.size(), 1u);
    EXPECT_EQ(fake::sent[0].path, "/mss_done");
    EXPECT_EQ(int(fake::sent[0].values[2]), first + applied);
}

INSTANTIATE_TEST_SUITE_P(Dims, Reload, ::testing::Values(1, 2, 3));
