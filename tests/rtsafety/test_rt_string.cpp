// Real-time safety of MSSString and MSSMembrane, as tests/rtsafety/test_rt_allocations.cpp
// proves it for MSS1D/2D/3D: the plugin binary is loaded into a small fake server, and
// every heap allocation and free made while a UGen is constructed, calculates, takes the
// `reset` command and is destroyed is counted (must be 0). RTAlloc must all be given
// back; a failed RTAlloc gives silence; non-finite inputs never reach the outputs;
// divergence sends one reply.
#include "fake_server.hpp"

#include <cmath>
#include <string>
#include <vector>

using fake::Count;
using fake::counted;
using fake::FakeSynth;

namespace {

// One UGen with a state buffer (buffer 0, 2 channels; 0 frames: not allocated).
struct StateSynth : FakeSynth {
    std::vector<float> state;
    StateSynth(const std::string& name, const std::vector<float>& values, const std::vector<int>& audio,
               int numOutputs, int stateFrames = 0, fake::AudioIn audioIn = fake::AudioIn::tone())
        : FakeSynth(name, values, audio, numOutputs, true, {}, audioIn) {
        state.assign(size_t(stateFrames) * 2, 0.f);
        buffers = std::vector<SndBuf>(1); // in place: a supernova SndBuf cannot be copied
        SndBuf& b = buffers[0];
        b.data = stateFrames ? state.data() : nullptr;
        b.channels = 2;
        b.frames = stateFrames;
        b.samples = stateFrames * 2;
        world.mNumSndBufs = 1;
        world.mSndBufs = buffers.data();
    }
};

// MSSString inputs: N, loops, mode, borders (2), 1 exciter, 2 pickups, stateBuf, params,
// exciter (type, signal, pos, gate), pickups (type, pos) x 2. The signal is audio rate.
std::vector<float> stringInputs(float n, float mode, float p0, float p1, float p2, float p3, float state = 0,
                                float lo = 0, float hi = 1) {
    return { n, 1, mode, lo, hi, 1, 2, state, p0, p1, p2, p3, 0, 0, 0.3f, 1, 0, 0.6f, 1, 0.25f };
}
// MSSMembrane: W, H, loops, mode, borders (4: fixed x, looped y), 1 exciter, 2 pickups,
// stateBuf, params, exciter (type, signal, x, y, gate), pickups (type, x, y) x 2.
std::vector<float> membraneInputs(float w, float h, float mode, float p0, float p1, float p2, float p3) {
    return { w, h, 1, mode, 0, 0, 2, 2, 1, 2, -1, p0, p1, p2, p3, 0, 0, 0.3f, 0.4f, 1, 0, 0.6f, 0.7f, 1, 0.2f, 0.8f };
}

} // namespace

TEST(RTSafetyString, NoHeapUseAndAllMemoryReturned) {
    fake::loadPlugin(MSS_STRING_PLUGIN_PATH);
    ASSERT_TRUE(fake::units.count("MSSString") && fake::units.count("MSSMembrane"));
    struct Case {
        const char* name;
        std::vector<float> inputs;
        std::vector<int> audio;
        int outputs, stateFrames;
    };
    const std::vector<Case> cases = {
        // Hz mode with a stateBuf (its amplitude channel too); an audio-rate exciter position
        { "MSSString", stringInputs(64, 0, 220, 2, 0.001f, 0.5f, 0), { 13, 14 }, 2, 64 },
        // open ends with bending: the tuner's eigen solver runs in the constructor
        { "MSSString", stringInputs(64, 0, 220, 2, 0.01f, 0.5f, -1, 1, 1), { 13 }, 2, 0 },
        { "MSSString", stringInputs(48, 1, 0.1f, 0.001f, -0.01f, 0.0001f), { 13 }, 2, 0 }, // per-step
        { "MSSMembrane", membraneInputs(12, 9, 0, 200, 1, 0.001f, 0.5f), { 16, 17 }, 2, 0 },
        { "MSSMembrane", membraneInputs(12, 9, 1, 0.1f, 0.001f, -0.004f, 0.0001f), { 16 }, 2, 0 },
    };
    for (const Case& c : cases) {
        StateSynth synth(c.name, c.inputs, c.audio, c.outputs, c.stateFrames);
        long live = fake::rtLive;
        Count ctor = counted([&] { synth.construct(); });
        EXPECT_EQ(ctor.total(), 0) << c.name << ": heap use in the constructor";
        ASSERT_NE(synth.unit->mCalcFunc, nullptr);
        EXPECT_EQ(fake::rtLive, live + 1) << c.name << ": one RTAlloc block";
        Count calc = counted([&] { synth.calc(50); });
        EXPECT_EQ(calc.total(), 0) << c.name << ": heap use in the calc function";
        EXPECT_GT(synth.peak(), 0.f) << c.name << ": it plays";
        EXPECT_TRUE(synth.outputsFinite());
        Count cmd = counted([&] { synth.command("reset"); synth.calc(2); });
        EXPECT_EQ(cmd.total(), 0) << c.name << ": heap use in reset";
        Count dtor = counted([&] { synth.destroy(); });
        EXPECT_EQ(dtor.total(), 0) << c.name << ": heap use in the destructor";
        EXPECT_EQ(fake::rtLive, live) << c.name << ": RTAlloc given back";
        if (c.stateFrames) {
            EXPECT_NE(synth.state[0], 0.f) << "the state buffer was written";
        }
    }
}

TEST(RTSafetyString, FailedRTAllocGivesSilence) {
    fake::loadPlugin(MSS_STRING_PLUGIN_PATH);
    fake::rtBudget = 1000; // bytes: too little for any string
    StateSynth synth("MSSString", stringInputs(64, 0, 220, 2, 0, 0.5f), { 13 }, 2);
    fake::printed.clear();
    Count all = counted([&] {
        synth.construct();
        synth.calc(3);
        synth.destroy();
    });
    fake::rtBudget = 1L << 40;
    EXPECT_EQ(all.total(), 0);
    EXPECT_EQ(synth.peak(), 0.f);
    ASSERT_FALSE(fake::printed.empty());
    EXPECT_NE(fake::printed.back().find("not enough real-time memory"), std::string::npos) << fake::printed.back();
}

TEST(RTSafetyString, NonFiniteInputsAndDivergenceNeverReachTheOutputs) {
    fake::loadPlugin(MSS_STRING_PLUGIN_PATH);
    const float nan = NAN, inf = INFINITY;
    // NaN parameters and an excitation signal of NaN, Inf or 1e30: ignored or muted
    for (float bad : { nan, inf, 1e30f }) {
        StateSynth a("MSSString", stringInputs(32, 0, nan, nan, nan, nan), { 13 }, 2, 0, fake::AudioIn::constant(bad));
        a.construct();
        for (int b = 0; b < 20; ++b) {
            a.calc(1);
            ASSERT_TRUE(a.outputsFinite()) << bad;
        }
        a.destroy();
    }
    // per-step k beyond stability: muted, one reply
    int replies = fake::replies;
    StateSynth d("MSSString", stringInputs(32, 1, 1.5f, 0, 0, 0), { 13 }, 2);
    d.construct();
    for (int b = 0; b < 400; ++b) {
        d.calc(1);
        ASSERT_TRUE(d.outputsFinite());
    }
    EXPECT_EQ(fake::replies, replies + 1) << "one /mss_diverged reply";
    EXPECT_EQ(d.peak(), 0.f) << "muted";
    d.command("reset");
    d.calc(1);
    EXPECT_TRUE(d.outputsFinite());
    d.destroy();
}
