// Real-time safety of MSSModal in the fake server (fake_server.hpp): no heap use while
// it is constructed, calculates, is reset and destroyed; bad buffers give a message and
// silence; a non-finite input is muted and replied once. The modes come from the
// engine's computeModes (what the mssModes BufGen runs off the RT thread).
#include "fake_server.hpp"
#include "model_packer.hpp"
#include "mss_modal.hpp"

#include <cmath>
#include <vector>

using fake::FakeSynth;

namespace {

std::vector<float> modes() {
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
    std::vector<float> model = p.pack(), out;
    mss::modal::Summary sum;
    mss::Error err;
    EXPECT_TRUE(mss::modal::computeModes(model.data(), long(model.size()), {}, out, sum, err)) << err.text();
    return out;
}

} // namespace

class RTModal : public ::testing::Test {
protected:
    void SetUp() override {
        fake::loadPlugin(MSS_MODAL_PLUGIN_PATH);
        fake::printed.clear();
        fake::replies = 0;
        fake::rtLive = 0;
        fake::rtBudget = 1L << 40;
    }
};

TEST_F(RTModal, NoHeapUseAndSound) {
    std::vector<float> m = modes();
    FakeSynth synth("MSSModal", { 0.f, 1.f, 0.f }, { 2 }, 2, true, { { m.data(), 1, int(m.size()) } }, 0.f);
    EXPECT_EQ(fake::counted([&] {
                  synth.construct();
                  synth.calc(10);
                  synth.command("reset");
                  synth.calc(10);
                  synth.destroy();
              }).total(),
              0);
    EXPECT_TRUE(synth.outputsFinite());
    EXPECT_GT(synth.peak(), 0.f) << "the initial state rings";
    EXPECT_EQ(fake::rtLive, 0);
}

TEST_F(RTModal, BadBuffersAndNonFiniteInputs) {
    std::vector<float> m = modes(), junk(16, 3.f), truncated(m.begin(), m.begin() + 20);
    for (std::vector<float>* b : { &junk, &truncated }) {
        fake::printed.clear();
        FakeSynth synth("MSSModal", { 0.f, 1.f, 0.f }, { 2 }, 2, true, { { b->data(), 1, int(b->size()) } }, 0.f);
        EXPECT_EQ(fake::counted([&] {
                      synth.construct();
                      synth.calc(4);
                      synth.destroy();
                  }).total(),
                  0);
        EXPECT_EQ(synth.peak(), 0.f);
        EXPECT_FALSE(fake::printed.empty()) << "says why";
    }
    for (float bad : { INFINITY, 1e30f }) { // (a NaN audioValue means a test tone in the fake server)
        fake::replies = 0;
        FakeSynth synth("MSSModal", { 0.f, 1.f, 0.f }, { 2 }, 2, true, { { m.data(), 1, int(m.size()) } }, bad);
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
