// Real-time safety of MSSModal in the fake server (fake_server.hpp): no heap use while
// it is constructed, calculates, is reset and destroyed; bad buffers give a message and
// silence; a non-finite input (NaN, Inf, 1e30) is muted and replied once. The modes come
// from the engine's computeModes, and from the plugin's mssModes BufGen, which runs on
// the server's non-real-time thread (/b_gen's stage 2): it is the one part of the plugin
// that may allocate (Eigen, std::vector), and only because of where it runs.
#include "fake_server.hpp"
#include "model_packer.hpp"
#include "mss_modal.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using fake::FakeSynth;

namespace {

std::vector<float> stringModel() {
    mss_test::Packer p;
    p.inlets = 1;
    p.outlets = 2;
    p.mass(0.f, { 0.f }, {}, {}, 0.f, 0.f);
    for (int i = 1; i <= 8; ++i)
        p.mass(1.f, { 0.01f * float(i) }, {}, {}, 0.f, 0.f);
    p.mass(0.f, { 0.f }, {}, {}, 0.f, 0.f);
    for (int i = 0; i < 9; ++i)
        p.links.push_back({ float(i), float(i + 1), 0.2f, 0.001f, 0.f, 0.f });
    p.ins.push_back({ 1.f, 0.f, 0.f, 2.f, 1.f });
    p.outs.push_back({ 0.f, 0.f, 0.f, 3.f, 1.f });
    p.outs.push_back({ 1.f, 0.f, 1.f, 5.f, 1.f });
    return p.pack();
}

std::vector<float> modes() {
    std::vector<float> model = stringModel(), out;
    mss::modal::Summary sum;
    mss::Error err;
    EXPECT_TRUE(mss::modal::computeModes(model.data(), long(model.size()), {}, out, sum, err)) << err.text();
    return out;
}

// Construction, 10 blocks, reset, 10 blocks, destruction: the heap use seen.
long lifeCycle(FakeSynth& synth) {
    return fake::counted([&] {
        synth.construct();
        synth.calc(10);
        synth.command("reset");
        synth.calc(10);
        synth.destroy();
    }).total();
}

} // namespace

class RTModal : public ::testing::Test {
protected:
    void SetUp() override {
        fake::loadPlugin(MSS_MODAL_PLUGIN_PATH);
        fake::resetState();
    }
};

TEST_F(RTModal, NoHeapUseAndSound) {
    std::vector<float> m = modes();
    FakeSynth synth("MSSModal", { 0.f, 1.f, 0.f }, { 2 }, 2, true, { { m.data(), 1, int(m.size()) } },
                    fake::AudioIn::constant(0.f));
    EXPECT_EQ(lifeCycle(synth), 0);
    EXPECT_TRUE(synth.outputsFinite());
    EXPECT_GT(synth.peak(), 0.f) << "the initial state rings";
    EXPECT_EQ(fake::rtLive, 0);
}

TEST_F(RTModal, BadBuffersAndNonFiniteInputs) {
    std::vector<float> m = modes(), junk(16, 3.f), truncated(m.begin(), m.begin() + 20);
    for (std::vector<float>* b : { &junk, &truncated }) {
        fake::printed.clear();
        FakeSynth synth("MSSModal", { 0.f, 1.f, 0.f }, { 2 }, 2, true, { { b->data(), 1, int(b->size()) } },
                        fake::AudioIn::constant(0.f));
        EXPECT_EQ(fake::counted([&] {
                      synth.construct();
                      synth.calc(4);
                      synth.destroy();
                  }).total(),
                  0);
        EXPECT_EQ(synth.peak(), 0.f);
        EXPECT_FALSE(fake::printed.empty()) << "says why";
    }
    for (float bad : { NAN, INFINITY, 1e30f }) {
        fake::replies = 0;
        FakeSynth synth("MSSModal", { 0.f, 1.f, 0.f }, { 2 }, 2, true, { { m.data(), 1, int(m.size()) } },
                        fake::AudioIn::constant(bad));
        synth.construct();
        for (int b = 0; b < 20; ++b) {
            synth.calc(1);
            ASSERT_TRUE(synth.outputsFinite()) << bad;
        }
        EXPECT_LE(fake::replies, 1) << bad;
        if (bad != 1e30f) {
            EXPECT_EQ(fake::replies, 1) << bad;
        }
        synth.destroy();
    }
}

// The mssModes BufGen through the fake server: it writes what computeModes makes (its
// arguments reach it: maxHz truncates), MSSModal plays that without heap use; bad model
// Buffers and absurd arguments write a modes Buffer without modes (said once), which
// MSSModal plays as silence.
TEST_F(RTModal, BufGenArgumentsAndFailures) {
    std::vector<float> model = stringModel(), junk(40, 3.f), ports = model;
    ports[mss::format::HInlets] = 1048576.f; // a valid count, absurd for a decomposition (fuzz_modal found it slow)
    std::vector<fake::BufferSpec> bufs = { { model.data(), 1, int(model.size()) },
                                           { nullptr, 1, 0 },
                                           { junk.data(), 1, int(junk.size()) },
                                           { ports.data(), 1, int(ports.size()) } };
    FakeSynth synth("MSSModal", { 1.f, 1.f, 0.f }, { 2 }, 2, true, bufs, fake::AudioIn::constant(0.f));
    // /b_gen 1 mssModes 0 maxHz minDb loops: off the RT thread, allocating is allowed there
    long heap = fake::counted([&] { synth.bufGen("mssModes", 1, { 0.f, 0.f, -200.f, 1.f }); }).total();
    std::printf("mssModes: %ld heap allocations and frees (the server's NRT thread)\n", heap);
    std::vector<float> expect = modes();
    const SndBuf& written = synth.buffers[1];
    ASSERT_EQ(written.samples, int(expect.size()));
    for (std::size_t k = 0; k < expect.size(); ++k) {
        ASSERT_EQ(written.data[k], expect[k]) << "float " << k;
    }
    EXPECT_EQ(lifeCycle(synth), 0);
    EXPECT_GT(synth.peak(), 0.f);
    const int allModes = int(written.data[2]);
    synth.bufGen("mssModes", 1, { 0.f, 3000.f, -200.f, 1.f }); // modes above 3 kHz dropped
    EXPECT_GT(synth.buffers[1].data[2], 0.f);
    EXPECT_LT(synth.buffers[1].data[2], float(allModes));
    for (int k = 0; k < int(synth.buffers[1].data[2]); ++k) { // the mode records end with their frequency
        EXPECT_LE(synth.buffers[1].data[8 + 2 + (k + 1) * mss::modal::modeSize(1, 2) - 1], 3000.f);
    }

    struct Case {
        std::initializer_list<float> args;
        const char* message;
    };
    const Case cases[] = {
        { { 99.f, 0.f, -200.f, 1.f }, "model buffer 99 does not exist" },
        { { -1.f, 0.f, -200.f, 1.f }, "model buffer -1 does not exist" },
        { { 2.f, 0.f, -200.f, 1.f }, "bad magic number" },
        { { 3.f, 0.f, -200.f, 1.f }, "modal synthesis takes at most 256 of each" },
        { { 0.f, 0.f, -200.f, NAN }, "steps per sample" },
        { { 0.f, 0.f, -200.f, INFINITY }, "steps per sample" },
        { { 0.f, 0.f, -200.f, 0.f }, "steps per sample" },
        { { 0.f, 0.f, -200.f, -1e30f }, "steps per sample" },
    };
    for (const Case& c : cases) {
        fake::printed.clear();
        synth.bufGen("mssModes", 1, c.args);
        ASSERT_EQ(fake::printed.size(), 1u);
        EXPECT_NE(fake::printed[0].find(c.message), std::string::npos) << fake::printed[0];
        EXPECT_NE(fake::printed[0].find("no modes written"), std::string::npos) << fake::printed[0];
        ASSERT_GE(synth.buffers[1].samples, mss::modal::kHeaderSize);
        EXPECT_EQ(synth.buffers[1].data[2], 0.f) << "no modes";
        FakeSynth play("MSSModal", { 1.f, 1.f, 0.f }, { 2 }, 2, true, bufs, fake::AudioIn::constant(0.5f));
        play.buffers[1].data = synth.buffers[1].data;
        play.buffers[1].samples = synth.buffers[1].samples;
        play.buffers[1].frames = synth.buffers[1].frames;
        EXPECT_EQ(fake::counted([&] {
                      play.construct();
                      play.calc(4);
                      play.destroy();
                  }).total(),
                  0);
        EXPECT_TRUE(play.outputsFinite());
        EXPECT_EQ(play.peak(), 0.f) << "no modes: silence";
    }
    EXPECT_EQ(fake::rtLive, 0);
}
