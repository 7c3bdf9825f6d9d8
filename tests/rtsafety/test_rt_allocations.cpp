// Real-time safety of MSS1D/2D/3D, proven: in the fake server of fake_server.hpp, no
// heap allocation or free while a UGen is constructed, calculates, handles every unit
// command (good and bad arguments) and is destroyed, at audio and control rate, on the
// failure paths, when the model diverges and when its Buffer is redefined (MSSDef); every
// RTAlloc block is given back.
#include "fake_server.hpp"
#include "model_packer.hpp"
#include "mss_commands.hpp"
#include "mss_implicit_factor.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

using fake::FakeSynth;

namespace {

std::vector<float> testModel(int dim) {
    mss_test::Packer p;
    p.dim = dim;
    p.inlets = 1;
    p.outlets = 2;
    p.mass(0.f, { 0.f, 0.f, 0.f }, {}, {}, 0.f, 0.f);
    for (int i = 1; i <= 6; ++i)
        p.mass(1.f, { float(i), 0.1f * float(i % 2), 0.f }, {}, {}, dim > 1 ? 0.001f : 0.f, 0.f);
    p.mass(0.f, { 7.f, 0.f, 0.f }, {}, {}, 0.f, 0.f);
    for (int i = 0; i < 7; ++i) // a chain (vectorised kernel) ...
        p.links.push_back({ float(i), float(i + 1), 0.1f, 0.001f, dim > 1 ? 0.8f : 0.f, 1.f });
    p.links.push_back({ 1.f, 5.f, 0.02f, 0.f, dim > 1 ? 3.5f : 0.f, 4.f }); // ... and a lone link
    p.nlLinks.push_back({ 2.f, 4.f, 0.01f, 0.001f, 1.5f, dim > 1 ? 2.f : 0.5f, -10.f, 10.f, 0.f });
    p.ins.push_back({ 1.f, 0.f, 0.f, 3.f, 0.1f });
    p.outs.push_back({ 0.f, 0.f, 0.f, 2.f, 1.f });
    p.outs.push_back({ 2.f, 0.f, 1.f, 4.f, 1.f });
    p.params.push_back(0.1f);
    p.paramBindings.push_back({ 0.f, float(mss::Field::LinkK), 0.f, 1.f });
    return p.pack();
}

// testModel with the implicit scheme (2 sub-steps; in 2D/3D the lone link has rest length 0,
// so it is implicit there too) and its factor after it, as the mssImplicit BufGen writes it.
std::vector<float> implicitModel(int dim, float precision = 32.f, float substeps = 2.f) {
    std::vector<float> model = testModel(dim);
    model[mss::format::HScheme] = float(int(mss::Scheme::Implicit));
    model[mss::format::HSubsteps] = substeps;
    model[mss::format::HPrecision] = precision;
    const int lone = mss::format::kHeaderSize + mss::format::kBoundsSize + 8 * mss::format::massSize(dim)
        + 7 * mss::format::kLinkSize;
    model[std::size_t(lone + 4)] = 0.f;
    std::vector<float> out;
    mss::implicit::FactorSummary sum;
    mss::Error err;
    EXPECT_TRUE(mss::implicit::modelWithFactor(model.data(), long(model.size()), out, sum, err)) << err.text();
    EXPECT_GT(sum.links, 0);
    return out;
}

int timesPrinted(const char* text) {
    return int(std::count_if(fake::printed.begin(), fake::printed.end(),
                             [&](const std::string& s) { return s.find(text) != std::string::npos; }));
}

const char* unitName(int dim) { return dim == 1 ? "MSS1D" : dim == 2 ? "MSS2D" : "MSS3D"; }

// UGen inputs: bufnum, loops, numInlets, numParams, 5 capacities, stateBuf, stateEvery,
// 1 signal, 1 parameter.
std::vector<float> inputsFor(float bufnum, float loops = 1.f, float capacity = 16.f, float stateBuf = -1.f,
                             float stateEvery = 0.f) {
    return { bufnum, loops, 1.f, 1.f, capacity, capacity, capacity, capacity, capacity, stateBuf, stateEvery, 0.f, 0.1f };
}

// A whole life cycle with every command; returns the allocations + frees seen.
long countedLifeCycle(FakeSynth& synth) {
    return fake::counted([&] {
        synth.construct();
        synth.calc(20);
        for (const mss::CommandSpec& c : mss::kCommands) {
            synth.command(c.name, { 1.f, 2.f, 0.5f, 0.25f, 1.f }); // good or bad: both must be RT-safe
            synth.command(c.name, { 99.f, -1.f });                 // out of range
            synth.command(c.name, {}, "aGroupName");               // a symbol: refused
            synth.calc(1);
        }
        synth.command("reload");
        synth.calc(5);
        synth.command("reset");
        synth.calc(5);
        synth.destroy();
    }).total();
}

// Buffer 0 holds the model; buffer 1 exists but is not allocated.
std::vector<fake::BufferSpec> modelBuffers(std::vector<float>& model) {
    return { { model.data(), 1, int(model.size()) }, { nullptr, 1, 0 } };
}

} // namespace

class RTSafety : public ::testing::TestWithParam<int> {
protected:
    void SetUp() override {
        fake::loadPlugin(MSS_PLUGIN_PATH);
        fake::resetState();
    }
};

TEST_P(RTSafety, NoHeapUseInConstructorCalcCommandsDestructor) {
    const int dim = GetParam();
    for (bool audio : { true, false }) {
        std::vector<float> model = testModel(dim);
        FakeSynth synth(unitName(dim), inputsFor(0.f), audio ? std::vector<int> { 11, 12 } : std::vector<int> {}, 2,
                        audio, modelBuffers(model), fake::AudioIn::tone());
        EXPECT_EQ(countedLifeCycle(synth), 0) << (audio ? ".ar" : ".kr");
        EXPECT_TRUE(synth.outputsFinite());
        EXPECT_EQ(fake::rtLive, 0) << "every RTAlloc block is freed in the destructor";
        EXPECT_GT(fake::printed.size(), 0u) << "bad commands were reported";
    }
}

TEST_P(RTSafety, FailuresAreSilentAndRTSafe) {
    const int dim = GetParam();
    struct Case {
        const char* what;
        float bufnum;
        float loops;
        long budget;
        std::vector<float> model;
    };
    std::vector<float> corrupt = testModel(dim);
    corrupt[mss::format::kHeaderSize + mss::format::kBoundsSize] = NAN; // a mass with M = NaN
    std::vector<Case> cases = {
        { "missing buffer", 7.f, 1.f, 1L << 40, testModel(dim) },
        { "unallocated buffer", 1.f, 1.f, 1L << 40, testModel(dim) },
        { "corrupt model", 0.f, 1.f, 1L << 40, corrupt },
        { "wrong dimension", 0.f, 1.f, 1L << 40, testModel(dim == 1 ? 2 : 1) },
        { "loops out of range", 0.f, 0.f, 1L << 40, testModel(dim) },
        { "loops beyond the range of int (checked before the cast)", 0.f, 1e30f, 1L << 40, testModel(dim) },
        { "loops NaN", 0.f, NAN, 1L << 40, testModel(dim) },
        { "real-time memory exhausted", 0.f, 1.f, 64, testModel(dim) },
    };
    for (Case& c : cases) {
        fake::rtBudget = c.budget;
        fake::printed.clear();
        FakeSynth synth(unitName(dim), inputsFor(c.bufnum, c.loops), { 11 }, 2, true, modelBuffers(c.model));
        EXPECT_EQ(countedLifeCycle(synth), 0) << c.what;
        EXPECT_TRUE(synth.outputsFinite()) << c.what;
        EXPECT_EQ(synth.peak(), 0.f) << c.what << ": silence";
        EXPECT_FALSE(fake::printed.empty()) << c.what << ": says why";
        EXPECT_EQ(fake::rtLive, 0) << c.what;
    }
}

TEST_P(RTSafety, DivergenceIsMutedRepliedAndRTSafe) {
    const int dim = GetParam();
    mss_test::Packer p;
    p.dim = dim;
    p.inlets = 1;
    p.outlets = 1;
    for (int a = 0; a < 3; ++a) {
        p.bounds[a] = -1e38f;
        p.bounds[3 + a] = 1e38f;
    }
    p.mass(0.f, { 0.f, 0.f, 0.f }, {}, {}, 0.f, 0.f);
    p.mass(1.f, { 1.f, 0.f, 0.f }, {}, {}, 0.f, 0.f);
    p.links.push_back({ 0.f, 1.f, 50.f, 0.f, 0.f, 1.f }); // K/M = 50: explodes
    p.outs.push_back({ 0.f, 0.f, 0.f, 1.f, 1.f });
    std::vector<float> model = p.pack();
    FakeSynth synth(unitName(dim), { 0.f, 1.f, 1.f, 0.f, 0, 0, 0, 0, 0, -1.f, 0.f, 0.f }, { 11 }, 1, true, modelBuffers(model));
    EXPECT_EQ(fake::counted([&] {
                  synth.construct();
                  synth.calc(40);
              }).total(),
              0);
    EXPECT_TRUE(synth.outputsFinite());
    EXPECT_EQ(synth.outBufs[0][63], 0.f) << "muted";
    EXPECT_EQ(fake::replies, 1) << "one /mss_diverged reply";
    synth.destroy();
}

// Readout: probes, statistics and a test with a mask, into outputs and a state Buffer
// (live, then recording frames), with every command, reload and reset: no heap use,
// finite outputs, and the state Buffer holds the engine's values.
TEST_P(RTSafety, ReadoutAndStateBuffersAreRTSafe) {
    const int dim = GetParam();
    std::vector<float> plain = testModel(dim); // the same model, plus a readout section
    mss_test::ReadoutSection r;
    using mss::Quantity;
    r.selection(0, { 0, 1, 2, 3, 4, 5, 6, 7 });
    r.selection(1, { 0, 1, 2, 3, 4, 5, 6, 7 });
    r.probe(0, Quantity::Pos, 0, 2, true);        // outlets 2..9, slots 0..7
    r.probe(0, Quantity::Force, 3, -1, true);     // slots 8..15
    r.probe(1, Quantity::LinkForce, 0, 10, true); // outlets 10..17, slots 16..23
    r.test(0, true, { { float(int(Quantity::Vel)), 3, 0, 0.001f, 0, 0, 0 } }); // mask: slots 24..31
    r.stat(0, Quantity::Kinetic, 0, mss::StatKind::Sum, 18, -1, true);   // slot 32
    r.stat(0, Quantity::Pos, 0, mss::StatKind::Count, 19, 0, true);      // slot 33
    std::vector<float> model = plain;
    model.push_back(mss::format::kReadoutMarker); // the readout section follows the model
    model.push_back(float(r.d.size()));
    model.insert(model.end(), r.d.begin(), r.d.end());
    const int numOut = 20, slots = 34;
    for (float precision : { 32.f, 64.f }) // float and double state: each with its own Readout
    for (float every : { 0.f, 2.f }) {
        model[mss::format::HPrecision] = precision;
        std::vector<float> live(slots + 4, 777.f), frames(std::size_t(slots) * 8, 777.f);
        std::vector<fake::BufferSpec> bufs = { { model.data(), 1, int(model.size()) },
                                               { nullptr, 1, 0 },
                                               every == 0.f ? fake::BufferSpec { live.data(), 1, int(live.size()) }
                                                            : fake::BufferSpec { frames.data(), slots, 8 } };
        for (bool audio : { true, false }) {
            FakeSynth synth(unitName(dim), inputsFor(0.f, 1.f, 16.f, 2.f, every),
                            audio ? std::vector<int> { 11, 12 } : std::vector<int> {}, numOut, audio, bufs, fake::AudioIn::tone());
            EXPECT_EQ(countedLifeCycle(synth), 0)
                << (audio ? ".ar" : ".kr") << " every " << every << " precision " << precision;
            EXPECT_TRUE(synth.outputsFinite());
            EXPECT_EQ(fake::rtLive, 0);
        }
        // a fresh synth, a few blocks: slot 0..7 hold the positions the outputs show
        std::fill(live.begin(), live.end(), 777.f);
        std::fill(frames.begin(), frames.end(), 777.f);
        FakeSynth synth(unitName(dim), inputsFor(0.f, 1.f, 16.f, 2.f, every), {}, numOut, false, bufs, fake::AudioIn::tone());
        synth.construct();
        synth.calc(5);
        const float* state = every == 0.f ? live.data() : frames.data() + 2 * slots; // blocks 0, 2, 4 -> frame 2
        for (int i = 0; i < 8; ++i) {
            EXPECT_EQ(state[i], synth.outBufs[std::size_t(2 + i)][0]) << "slot " << i << " = output " << 2 + i;
        }
        EXPECT_EQ(state[33], synth.outBufs[19][0]) << "the count slot = its output";
        if (every == 0.f) {
            EXPECT_EQ(live[std::size_t(slots)], 777.f) << "nothing written beyond the slots";
        } else {
            EXPECT_EQ(frames[std::size_t(3 * slots)], 777.f) << "frame 3 not written yet";
        }
        synth.destroy();
    }
}

// xlinks: a table link reading a Buffer (and one whose Buffer is missing), a link that
// breaks (a post and a /mss_broken reply), a hinge in 2D; mass extras and gravity.
TEST_P(RTSafety, XLinksTablesAndBreakingAreRTSafe) {
    const int dim = GetParam();
    mss_test::Packer p;
    p.dim = dim;
    p.inlets = 1;
    p.outlets = 1;
    p.mass(0.f, { 0.f, 0.f, 0.f }, {}, {}, 0.f, 0.f);
    p.mass(1.f, { 1.f, 0.2f, 0.f }, {}, {}, 0.f, 0.f);
    p.mass(1.f, { 2.f, -0.1f, 0.f }, {}, {}, 0.f, 0.f);
    p.tables = { { 2 }, { 9 } }; // buffer 2 holds a table, buffer 9 does not exist
    auto tab = mss_test::Packer::xlink(mss::LawKind::Table, 0, 1, 0.1f, 0.01f, 0.f, 1.f, dim);
    tab[22] = 0;
    tab[23] = 2; // morph between both tables
    tab[21] = 0.5f;
    p.xlinks.push_back(tab);
    auto brk = mss_test::Packer::xlink(mss::LawKind::Power, 1, 2, 0.2f, 0.f, 0.5f, 1.f, dim);
    brk[19] = 0.9f; // breaks at once: its length is about 1
    p.xlinks.push_back(brk);
    if (dim == 2) {
        auto hinge = mss_test::Packer::xlink(mss::LawKind::Hinge, 0, 1, 0.01f, 0.f, 0.5f, 0.5f, dim);
        hinge[3] = 2;
        hinge[8] = -4;
        hinge[9] = 4;
        p.xlinks.push_back(hinge);
    }
    p.massExtras = { { 0, 0 }, { 0.5f, 0.1f }, { 0, 0 } };
    // persistent interactors: ambient noise on every mass, and a circle (2D) / sphere (3D)
    // on masses 1 and 2
    std::vector<float> amb(std::size_t(mss::format::kInteractorSize), 0.f);
    amb[0] = float(int(mss::InterKind::Ambient));
    amb[2] = amb[3] = amb[4] = -1;
    amb[5 + 3] = 0.001f; // noise
    for (int k = 0; k < 3; ++k) {
        amb[5 + 7 + k] = -1e6f;
        amb[5 + 10 + k] = 1e6f;
    }
    p.interactors.push_back(amb);
    if (dim > 1) {
        std::vector<float> shape(std::size_t(mss::format::kInteractorSize), 0.f);
        shape[0] = float(int(dim == 2 ? mss::InterKind::Circle : mss::InterKind::Sphere));
        shape[1] = 0;
        shape[2] = 2;
        shape[3] = shape[4] = -1;
        shape[5 + 2 + (dim == 3)] = 1.5f;          // R
        shape[5 + 3 + (dim == 3)] = 0.01f;         // K
        shape[5 + (dim == 2 ? 8 : 7)] = 1e6f;      // Rmax
        p.interactors.push_back(shape);
        p.interMasses = { { 1 }, { 2 } };
    }
    p.options = { { 0.f, -0.0001f, 0.f, 0.f } };
    p.ins.push_back({ 1.f, 0.f, 0.f, 1.f, 0.1f });
    p.outs.push_back({ 0.f, 0.f, 0.f, 1.f, 1.f });
    std::vector<float> model = p.pack();
    std::vector<float> table { 0.f, 0.1f, 0.3f, 0.2f };
    std::vector<fake::BufferSpec> bufs = { { model.data(), 1, int(model.size()) }, { nullptr, 1, 0 }, { table.data(), 1, 4 } };
    for (bool audio : { true, false }) {
        fake::replies = 0;
        fake::printed.clear();
        FakeSynth synth(unitName(dim), inputsFor(0.f), audio ? std::vector<int> { 11, 12 } : std::vector<int> {}, 1,
                        audio, bufs, fake::AudioIn::tone());
        EXPECT_EQ(countedLifeCycle(synth), 0) << (audio ? ".ar" : ".kr");
        EXPECT_TRUE(synth.outputsFinite());
        EXPECT_EQ(fake::rtLive, 0);
        EXPECT_GE(fake::replies, 1) << "the breaking link was replied";
        bool toldBroken = false, toldMissing = false;
        for (const std::string& line : fake::printed) {
            toldBroken |= line.find("xlink 1 broke") != std::string::npos;
            toldMissing |= line.find("table buffer 9") != std::string::npos;
        }
        EXPECT_TRUE(toldBroken);
        EXPECT_TRUE(toldMissing);
    }
}

// The implicit scheme, float and double state, .ar and .kr, every command, reload and
// reset: no heap use, every block freed.
TEST_P(RTSafety, ImplicitSchemeIsRTSafe) {
    const int dim = GetParam();
    for (float precision : { 32.f, 64.f })
        for (bool audio : { true, false }) {
            std::vector<float> model = implicitModel(dim, precision);
            fake::printed.clear();
            FakeSynth synth(unitName(dim), inputsFor(0.f), audio ? std::vector<int> { 11, 12 } : std::vector<int> {},
                            2, audio, modelBuffers(model), fake::AudioIn::tone());
            EXPECT_EQ(countedLifeCycle(synth), 0) << precision << (audio ? " .ar" : " .kr");
            EXPECT_TRUE(synth.outputsFinite());
            EXPECT_EQ(fake::rtLive, 0);
            EXPECT_EQ(timesPrinted("instead"), 0) << "the factor was accepted";
        }
}

// A missing, corrupted or stale factor is told once and the model runs pmpd's step: the
// same samples as the model set to pmpd's step with the same sub-steps. With its factor
// it runs the implicit scheme (other samples). A mass made fixed while playing makes the
// factor stale: told once, pmpd's step again.
TEST_P(RTSafety, ImplicitSchemeWithoutItsFactorRunsPmpdStep) {
    const int dim = GetParam();
    const std::vector<float> good = implicitModel(dim);
    mss::ModelHeader h;
    mss::Error err;
    ASSERT_TRUE(mss::readHeader(good.data(), long(good.size()), h, err));
    long at = 0, n = 0; // the factor's section is the last: marker, size, record size, factor
    ASSERT_TRUE(mss::implicit::findFactor(h, at, n));
    ASSERT_EQ(at + n, long(good.size()));
    std::vector<float> missing(good.begin(), good.begin() + at - 3), corrupt = good, stale = good;
    std::vector<float> pmpd = missing;
    pmpd[mss::format::HScheme] = 0.f;
    mss::implicit::FactorHeader fh;
    ASSERT_TRUE(mss::implicit::readFactorHeader(good.data() + at, n, fh, err));
    const mss::implicit::FactorOffsets o(fh);
    mss::implicit::encodeDouble(-2.0, &corrupt[std::size_t(at + o.dValue)]); // a negative pivot
    stale[std::size_t(at + mss::implicit::HSubsteps)] = 1.f;                   // made for 1 sub-step
    // 12 blocks of output 0 into `blocks`; returns the heap use of construction, command and calculation.
    auto run = [&](std::vector<float>& model, std::vector<float>& blocks, std::initializer_list<float> integrator = {}) {
        FakeSynth synth(unitName(dim), inputsFor(0.f), { 11 }, 2, true, modelBuffers(model), fake::AudioIn::constant(0.01f));
        blocks.assign(12 * 64, 0.f);
        long heap = fake::counted([&] {
                        synth.construct();
                        if (integrator.size() > 0)
                            synth.command("integrator", integrator);
                        for (int b = 0; b < 12; ++b) {
                            synth.calc(1);
                            std::copy(synth.outBufs[0], synth.outBufs[0] + 64, blocks.begin() + b * 64);
                        }
                    }).total();
        synth.destroy();
        return heap;
    };
    std::vector<float> reference;
    run(pmpd, reference);
    struct Case {
        const char* what;
        std::vector<float>* model;
        const char* says;
    };
    for (Case c : { Case { "missing", &missing, "no implicit factor" }, Case { "corrupt", &corrupt, "pivot" },
                    Case { "stale", &stale, "sub-steps" } }) {
        fake::printed.clear();
        std::vector<float> blocks;
        EXPECT_EQ(run(*c.model, blocks), 0) << c.what;
        EXPECT_EQ(blocks, reference) << c.what;
        EXPECT_EQ(timesPrinted("running pmpd's step instead"), 1) << c.what;
        EXPECT_EQ(timesPrinted(c.says), 1) << c.what;
    }
    fake::printed.clear();
    std::vector<float> model = good;
    std::vector<float> blocks;
    EXPECT_EQ(run(model, blocks), 0);
    EXPECT_NE(blocks, reference) << "the implicit scheme is not pmpd's step";
    EXPECT_TRUE(fake::printed.empty());

    // The integrator command: the model set to pmpd's step (its factor in the Buffer),
    // switched to the implicit scheme by this UGen, plays the implicit model's samples;
    // and the implicit model switched to pmpd's step plays pmpd's. No heap use.
    std::vector<float> switched = good;
    switched[mss::format::HScheme] = 0.f;
    std::vector<float> viaCommand, back;
    EXPECT_EQ(run(switched, viaCommand, { 3.f, 2.f }), 0);
    EXPECT_EQ(viaCommand, blocks);
    run(model, back, { 0.f });
    EXPECT_EQ(back, reference);
    fake::printed.clear();
    std::vector<float> ignored;
    run(model, ignored, { 7.f });
    run(model, ignored, { 3.f, 1.f }); // the factor is for 2 sub-steps
    EXPECT_EQ(timesPrinted("ignored"), 1);
    EXPECT_EQ(timesPrinted("running pmpd's step instead"), 1);

    FakeSynth synth(unitName(dim), inputsFor(0.f), { 11 }, 2, true, modelBuffers(model), fake::AudioIn::constant(0.01f));
    synth.construct();
    synth.calc(2);
    synth.command("setM", { 3.f, 0.f });
    synth.calc(5);
    EXPECT_EQ(timesPrinted("no longer fits"), 1);
    EXPECT_TRUE(synth.outputsFinite());
    synth.command("setM", { 3.f, 1.f }); // the factor fits again
    synth.calc(2);
    synth.command("setM", { 3.f, 0.f });
    synth.calc(2);
    EXPECT_EQ(timesPrinted("no longer fits"), 2) << "told again after it fitted";
    synth.destroy();
}

// Queries answer with node replies and no heap use: massInfo without an index its 8
// records packed in one reply, with one one; the test forms and closestMassN one each; a
// refused one its /mss_refused.
TEST_P(RTSafety, QueriesReplyWithoutHeapUse) {
    const int dim = GetParam();
    std::vector<float> model = testModel(dim);
    FakeSynth synth(unitName(dim), inputsFor(0.f), { 11, 12 }, 2, true, modelBuffers(model));
    synth.world.mRealTime = true; // (in NRT the answers are posted, not sent)
    int afterAll = 0, afterOne = 0, afterForms = 0, afterRefused = 0;
    EXPECT_EQ(fake::counted([&] {
                  synth.construct();
                  synth.calc(2);
                  fake::replies = 0;
                  synth.command("massInfo", {});
                  afterAll = fake::replies;
                  synth.command("massInfo", { 3.f });
                  afterOne = fake::replies;
                  synth.command("testMassL", { 1.f, 1.f, 2.f });
                  synth.command("testMassN", { 2.f, 7.f, 0.f, 1.f });
                  synth.command("testMassNumber", { 3.f, 0.f, 1.f });
                  synth.command("closestMassN", { 3.f, 1.f, 0.f, 0.f });
                  afterForms = fake::replies;
                  synth.command("testMassN", { 2.f, 8.f }); // no mass 8
                  afterRefused = fake::replies;
                  synth.calc(2);
                  synth.destroy();
              }).total(),
              0);
    EXPECT_EQ(afterAll, 1) << "8 records packed in one reply";
    EXPECT_EQ(afterOne, 2);
    EXPECT_EQ(afterForms, 6);
    EXPECT_EQ(afterRefused, 7) << "a refused query answers /mss_refused only";
    EXPECT_EQ(timesPrinted("no mass at index 8"), 1);
}

// pmpd's control outputs: a list (massPosXL: one reply, first total values...) and a
// table (massPosXT into Buffer 2, written at the end of the block's step), without heap
// use; a table Buffer too small (3) or not allocated (1) is said and left as it was.
TEST_P(RTSafety, OutputListsAndTablesWithoutHeapUse) {
    const int dim = GetParam();
    std::vector<float> model = testModel(dim);
    std::vector<float> table(16, -7.f), small(2, -7.f);
    std::vector<fake::BufferSpec> buffers = modelBuffers(model);
    buffers.push_back({ table.data(), 1, int(table.size()) });
    buffers.push_back({ small.data(), 1, int(small.size()) });
    FakeSynth synth(unitName(dim), inputsFor(0.f), { 11, 12 }, 2, true, buffers);
    synth.world.mRealTime = true; // (in NRT the answers are posted, not sent)
    // room reserved: copying into them inside the counted block allocates nothing
    std::vector<float> list, after, afterCommand;
    list.reserve(2 * mss::out::kChunkRecord);
    after.reserve(2 * mss::out::kChunkRecord);
    afterCommand.reserve(table.size());
    int replies = 0;
    EXPECT_EQ(fake::counted([&] {
                  synth.construct();
                  synth.calc(2);
                  fake::replies = 0;
                  fake::sent.clear();
                  synth.command("massPosXL", {});
                  replies = fake::replies;
                  if (!fake::sent.empty())
                      list.assign(fake::sent.back().values.begin(), fake::sent.back().values.end());
                  synth.command("massPosXT", { 2.f });
                  synth.command("massPosXT", { 3.f }); // 2 frames: 8 masses do not fit
                  synth.command("massPosXT", { 1.f }); // not allocated
                  afterCommand.assign(table.begin(), table.end());
                  synth.calc(1);
                  synth.command("massPosXL", {}); // the state the table was written from
                  if (!fake::sent.empty())
                      after.assign(fake::sent.back().values.begin(), fake::sent.back().values.end());
                  synth.destroy();
              }).total(),
              0);
    EXPECT_EQ(replies, 1) << "8 values: one reply";
    ASSERT_EQ(int(list.size()), mss::out::kChunkRecord); // first, total, the values, padding
    EXPECT_EQ(list[0], 0.f);
    EXPECT_EQ(list[1], 8.f);
    EXPECT_EQ(list[2], 0.f); // mass 0 at x 0, mass 7 at 7 (both fixed)
    EXPECT_EQ(list[9], 7.f);
    EXPECT_EQ(afterCommand, std::vector<float>(16, -7.f)) << "written at the end of the step, not at once";
    ASSERT_EQ(int(after.size()), mss::out::kChunkRecord);
    for (int i = 0; i < 8; ++i) {
        EXPECT_EQ(table[std::size_t(i)], after[std::size_t(2 + i)]) << "mass " << i;
    }
    EXPECT_EQ(table[0], 0.f);
    EXPECT_EQ(table[7], 7.f);
    EXPECT_EQ(table[8], -7.f);
    EXPECT_EQ(small, std::vector<float>(2, -7.f));
    EXPECT_EQ(timesPrinted("the output needs 8: nothing written"), 1);
    EXPECT_EQ(timesPrinted("missing or freed: nothing written"), 1);
}

// Structure commands answer /mss_done per element they made, refused commands
// /mss_refused, without heap use (testModel: 8 masses, capacities 16).
TEST_P(RTSafety, StructureCommandsReplyWithoutHeapUse) {
    const int dim = GetParam();
    std::vector<float> model = testModel(dim);
    FakeSynth synth(unitName(dim), inputsFor(0.f), { 11, 12 }, 2, true, modelBuffers(model));
    int afterMass = 0, afterFull = 0, afterLink = 0, afterReset = 0;
    EXPECT_EQ(fake::counted([&] {
                  synth.construct();
                  synth.calc(2);
                  fake::replies = 0;
                  synth.command("mass", { 1.f, 0.5f, 0.5f, 0.5f });
                  afterMass = fake::replies;
                  for (int k = 0; k < 8; ++k)
                      synth.command("mass", { 1.f, 0.f, 0.f, 0.f }); // the 17th does not fit
                  afterFull = fake::replies;
                  synth.command("link", { 0.f, 8.f, 0.1f, 0.f });
                  afterLink = fake::replies;
                  synth.command("reset");
                  afterReset = fake::replies;
                  synth.destroy();
              }).total(),
              0);
    EXPECT_EQ(afterMass, 1) << "one /mss_done";
    EXPECT_EQ(afterFull, 9) << "seven more done, one refused";
    EXPECT_EQ(afterLink, 10);
    EXPECT_EQ(afterReset, 11);
}

// MSSDef's redefinitions: the mssDefine BufGen copies a model into the playing Buffer
// (the server then counts a whole write), and the UGen looks at that count every block. A
// model that fits is reloaded in place: from then on the synth plays exactly what a synth
// started on it plays. One that does not fit (more masses than the capacity) is refused
// with one /mss_outgrown reply and one post, and the old model plays on. No heap use.
TEST_P(RTSafety, RedefinitionIsFollowedWithoutHeapUse) {
    const int dim = GetParam();
    std::vector<float> model = testModel(dim), moved = testModel(dim);
    moved[std::size_t(mss::format::kHeaderSize + mss::format::kBoundsSize + 2 * mss::format::massSize(dim) + 1)] = 2.5f;
    mss_test::Packer big;
    big.dim = dim;
    big.inlets = 1;
    big.outlets = 2;
    for (int i = 0; i < 20; ++i) // beyond the capacity of 16
        big.mass(0.f, { float(i), 0.f, 0.f }, {}, {}, 0.f, 0.f);
    big.outs.push_back({ 0.f, 0.f, 0.f, 3.f, 1.f });
    std::vector<float> bigModel = big.pack();
    const std::vector<fake::BufferSpec> specs = { { model.data(), 1, int(model.size()) },
                                                  { moved.data(), 1, int(moved.size()) },
                                                  { bigModel.data(), 1, int(bigModel.size()) } };
    const auto input = fake::AudioIn::constant(0.01f); // the same in both synths, block after block
    FakeSynth synth(unitName(dim), inputsFor(0.f), { 11, 12 }, 2, true, specs, input);
    FakeSynth fresh(unitName(dim), inputsFor(1.f), { 11, 12 }, 2, true, specs, input);
    std::vector<SndBufUpdates> updates(synth.buffers.size());
    synth.world.mSndBufUpdates = updates.data();
    synth.world.mSndBufsNonRealTimeMirror = synth.buffers.data(); // mssDefine reads the source there
    auto redefine = [&](float source) {
        synth.bufGen("mssDefine", 0, { source }); // the server's non-real-time thread
        ++updates[0].writes;                       // and its swap, between two blocks
    };
    auto same = [&] {
        for (int o = 0; o < 2; ++o)
            for (int k = 0; k < 64; ++k)
                if (synth.outBufs[o][k] != fresh.outBufs[o][k])
                    return false;
        return true;
    };
    long heap = fake::counted([&] {
                    synth.construct();
                    synth.calc(5);
                }).total();
    redefine(1.f);
    heap += fake::counted([&] { synth.calc(10); }).total();
    fresh.construct();
    fresh.calc(10);
    EXPECT_TRUE(same()) << "reloaded in place: the new model, from its initial state";
    EXPECT_EQ(fake::replies, 0);
    redefine(2.f);
    heap += fake::counted([&] { synth.calc(4); }).total();
    fresh.calc(4);
    EXPECT_TRUE(same()) << "a model that does not fit: the old one plays on";
    EXPECT_EQ(fake::replies, 1) << "one /mss_outgrown reply";
    EXPECT_EQ(timesPrinted("does not fit this synth"), 1);
    heap += fake::counted([&] { synth.destroy(); }).total();
    fresh.destroy();
    EXPECT_EQ(heap, 0);
    EXPECT_EQ(fake::rtLive, 0);
}

INSTANTIATE_TEST_SUITE_P(Dims, RTSafety, ::testing::Values(1, 2, 3));

// pmpd's structure commands (delMass, delLink, addL) and the step trigger of pmpd's clock
// (.kr, an audio-rate trigger: input 13), without heap use; each command answers once (done
// or refused). testModel: masses 0 .. 4 are named by bindings or by the parameter's link.
TEST_P(RTSafety, DeletionsAndTheStepClockWithoutHeapUse) {
    const int dim = GetParam();
    std::vector<float> model = testModel(dim);
    std::vector<float> in = inputsFor(0.f);
    in.push_back(0.f); // the trigger
    FakeSynth synth(unitName(dim), in, { 11, 12, 13 }, 2, false, modelBuffers(model));
    int replies = 0;
    EXPECT_EQ(fake::counted([&] {
                  synth.construct();
                  synth.calc(4);
                  fake::replies = 0;
                  synth.command("pmpdLink", { 5.f, 6.f, 0.1f, 0.f });
                  synth.command("pmpdLink", { 6.f, 7.f, 0.1f, 0.f });
                  synth.command("addL", { 0.f, 0.1f });
                  synth.command("addL", { 1.f });
                  synth.command("delLink", { 0.f });
                  synth.calc(2);
                  for (float m : { 7.f, 6.f, 5.f, 0.f, 99.f, -1.f }) {
                      synth.command("delMass", { m });
                      synth.calc(1);
                  }
                  synth.command("delLink", { 5.f });
                  replies = fake::replies;
                  synth.calc(4);
                  synth.destroy();
              }).total(),
              0);
    EXPECT_EQ(replies, 12) << "one done or refused reply per command";
    EXPECT_EQ(timesPrinted("is in use"), 1) << "mass 0: its link's parameter binding";
}

// A model of `masses` scattered masses (every ninth fixed) for the live-edit tests, one
// inlet and one outlet.
mss_test::Packer scatteredMasses(int dim, int masses) {
    mss_test::Packer p;
    p.dim = dim;
    p.inlets = 1;
    p.outlets = 1;
    for (int i = 0; i < masses; ++i)
        p.mass(i % 9 == 0 ? 0.f : 1.f, { float(i % 7), float(i % 5) * 0.5f, float(i % 3) * 0.25f }, {}, {}, 0.f,
               0.f);
    return p;
}

// Plays p (heard at mass 3) while edits(synth) sends its commands between calc calls,
// under the heap counter: no heap use, and it plays (a peak, finite outputs). The posts
// are left in fake::printed.
template <typename Edits> void expectEditsWithoutHeapUse(int dim, mss_test::Packer& p, Edits&& edits) {
    p.outs.push_back({ 0.f, 0.f, 0.f, 3.f, 1.f });
    std::vector<float> model = p.pack();
    std::vector<float> in = inputsFor(0.f, 1.f, 400.f);
    FakeSynth synth(unitName(dim), in, { 11, 12 }, 1, false, modelBuffers(model));
    fake::printed.clear();
    bool playing = false;
    EXPECT_EQ(fake::counted([&] {
                  synth.construct();
                  synth.calc(4);
                  edits(synth);
                  playing = synth.peak() > 0.f && synth.outputsFinite();
                  synth.destroy();
              }).total(),
              0);
    EXPECT_TRUE(playing) << "the model plays through the edits";
}

// The xlinks' two-pass kernel (every law; in 2D hinges too, through its hinge kernel and
// two arms each in the incidence) on a model of 40 masses with 80 xlinks (2D: and 20
// hinges), some breaking (replied), creep on some, while xlinks are added (pmpdLink,
// tLink, 2D hinge), deleted (delLink, delMass), reconnected (setEnd), switched off and on
// (setActive) and given a breaking length (setBreak) between calc calls: no heap use.
TEST_P(RTSafety, XLinkKernelWithLiveEditsWithoutHeapUse) {
    namespace x = mss::format::rec::xLink;
    const int dim = GetParam();
    const int masses = 40;
    mss_test::Packer p = scatteredMasses(dim, masses);
    const mss::LawKind laws[] = { mss::LawKind::Table, mss::LawKind::Power, mss::LawKind::TLink,
                                  mss::LawKind::Pluck, mss::LawKind::Bow,   mss::LawKind::Clipped,
                                  mss::LawKind::Saturating };
    for (int i = 0; i < 2 * masses; ++i) {
        const mss::LawKind law = laws[i % 7];
        auto r = mss_test::Packer::xlink(law, float(i % masses), float((i * 7 + 3) % masses), 0.03f, 0.001f, 0.8f,
                                         1.f, dim);
        r[x::xPow] = i % 3 == 0 ? 1.5f : 1.f;
        if (law == mss::LawKind::TLink)
            r[x::xP0] = r[x::xP1] = r[x::xP2] = 0.5f;
        if (law == mss::LawKind::Pluck || law == mss::LawKind::Bow)
            r[x::xP0] = 2.f;
        if (law == mss::LawKind::Saturating)
            r[x::fMax] = 0.05f;
        if (i % 11 == 4)
            r[x::breakLength] = 1.5f; // some break
        if (i % 5 == 2)
            r[x::creep] = 0.001f;
        p.xlinks.push_back(r);
        if (dim == 2 && i % 4 == 1) { // a hinge at mass i % masses between two others
            auto h = mss_test::Packer::xlink(mss::LawKind::Hinge, float((i + 1) % masses), float(i % masses),
                                             0.005f, 0.001f, 0.3f, 0.f, dim);
            h[x::m3] = float((i * 3 + 7) % masses);
            h[x::xLMin] = -4.f;
            h[x::xLMax] = 4.f;
            if (i % 12 == 5)
                h[x::breakLength] = 2.5f; // some may break (an angle past 2.5)
            if (i % 8 == 1)
                h[x::creep] = 0.001f;
            p.xlinks.push_back(h);
        }
    }
    expectEditsWithoutHeapUse(dim, p, [&](FakeSynth& synth) {
        for (int round = 0; round < 6; ++round) {
            synth.command("pmpdLink", { float(round + 5), float(round + 11), 0.02f, 0.f, 1.5f });
            if (dim > 1)
                synth.command("tLink", { float(round + 1), float(round + 20), 0.02f, 0.f, 1.f, 1.f, 1.f });
            if (dim == 2)
                synth.command("hinge", { float(round + 3), float(round + 14), float(round + 25), 0.01f, 0.001f });
            synth.calc(1);
            synth.command("setEnd", { float(round + 2), float(round + 3), float(round + 30) });
            synth.command("setActive", { float(round + 7) });
            synth.command("setBreak", { float(round + 9), 3.f });
            synth.calc(1);
            synth.command("delMass", { float(10 + round) });
            synth.calc(1);
            synth.command("delLink", { 0.f });
            synth.calc(2);
        }
    });
    int broke = 0;
    for (const std::string& s : fake::printed) {
        if (s.find("broke") != std::string::npos) {
            ++broke; // the xlinks that broke, posted
            continue;
        }
        EXPECT_EQ(s.find("link"), std::string::npos) << "a link command refused: " << s;
        EXPECT_EQ(s.find("hinge: "), std::string::npos) << "a hinge command refused: " << s;
    }
    EXPECT_GT(broke, 0) << "some xlinks broke";
}

// Live structure with the two-pass link kernels on (issue 16 item 2): a network of links
// between scattered masses (no chain: the gathered kernel, not the chain runs) edited
// while it plays, mass, link, NLlink and xlink creation, a burst of links past the
// incidence tail's bound (merged into the lists), delMass and delLink, each between two
// blocks: no heap use, and the state stays finite.
// The links' pass 2 scattered in link order, fused with pass 1 (linkkernel::Pass2::Auto
// takes it for masses numbered in a poor order with the shares past 768 KiB: here 6,000
// masses with links between random pairs, 140,000 in 1D and 70,000 in 2D/3D, 1.1-1.7 MB
// of shares), with masses deleted (the lists rebuilt at the next step, the order measured
// again) and links added (the lists' tail) between calc calls: no heap use.
TEST_P(RTSafety, ScatteredPassTwoWithLiveEditsWithoutHeapUse) {
    const int dim = GetParam();
    const int masses = 6000, links = dim == 1 ? 140000 : 70000;
    mss_test::Packer p = scatteredMasses(dim, masses);
    std::uint32_t r = 12345u;
    auto next = [&r] { return r = r * 1664525u + 1013904223u, int(r >> 8); };
    for (int i = 0; i < links; ++i)
        p.links.push_back({ float(next() % masses), float(next() % masses), 0.0005f, 0.0001f, dim > 1 ? 1.f : 0.f, 1.f });
    expectEditsWithoutHeapUse(dim, p, [&](FakeSynth& synth) {
        for (int round = 0; round < 3; ++round) { // (the model fills its link capacity: a delMass makes room)
            synth.command("delMass", { float(100 + round) });
            synth.calc(2);
            for (int j = 0; j < 10; ++j)
                synth.command("link", { float(next() % 5000), float(next() % 5000), 0.0005f, 0.f, 1.f });
            synth.calc(1);
        }
    });
    for (const std::string& s : fake::printed) {
        EXPECT_EQ(s.find("link"), std::string::npos) << "a link command refused: " << s;
    }
}

TEST_P(RTSafety, LiveEditsWithTheLinkKernelsWithoutHeapUse) {
    const int dim = GetParam();
    const int masses = 40;
    mss_test::Packer p = scatteredMasses(dim, masses);
    for (int i = 0; i < masses; ++i) // every mass to two others, 7 and 13 along: no chain runs
        for (int step : { 7, 13 })
            p.links.push_back({ float(i), float((i + step) % masses), 0.05f, 0.001f, dim > 1 ? 1.f : 0.f, 1.f });
    p.nlLinks.push_back({ 2.f, 30.f, 0.01f, 0.001f, 1.5f, dim > 1 ? 2.f : 0.5f, -10.f, 10.f, 0.f });
    expectEditsWithoutHeapUse(dim, p, [&](FakeSynth& synth) {
        for (int round = 0; round < 6; ++round) {
            synth.command("mass", { 1.f, 0.5f, 0.5f, 0.5f });
            synth.calc(1);
            synth.command("link", { float(round), float(20 + round), 0.02f, 0.001f, 1.f });
            synth.command("NLlink", { float(round + 3), float(25 + round), 0.01f, 0.f, 1.5f, 1.f });
            synth.command("pmpdLink", { float(round + 5), float(round + 11), 0.02f, 0.f });
            synth.calc(1);
            synth.command("delMass", { float(10 + round) });
            synth.calc(1);
            synth.command("delLink", { 0.f });
            synth.calc(2);
        }
        for (int j = 0; j < 300; ++j) // past the tail's bound (256 + links / 8)
            synth.command("link", { float(j % 30), float((j * 7 + 3) % 30), 0.001f, 0.f, 1.f });
        synth.calc(4);
    });
    for (const std::string& s : fake::printed) {
        EXPECT_EQ(s.find("link"), std::string::npos) << "a link command refused: " << s;
    }
}
