// Real-time safety of MSSScan and MSSShapeWriter, as tests/rtsafety/test_rt_allocations.cpp
// proves it for MSS1D/2D/3D: the plugin binary in the fake server; no heap allocation or
// free while a unit is constructed, calculates (every table, reading and quantity, with
// trajectory, excitation and shape Buffers), takes `reload` and is destroyed; RTAlloc all
// given back; failures (bad Buffers, a 2D model, no real-time memory) give silence with a
// message; NaN inputs never reach the outputs; divergence is muted with one reply.
#include "fake_server.hpp"
#include "model_packer.hpp"

#include <cmath>
#include <string>
#include <vector>

using fake::counted;
using fake::FakeSynth;

namespace {

// A ring of 24 masses with a rest shape (dim 1), or a 2D one.
std::vector<float> ring(int dim = 1, float k = 0.05f, float bound = 1e6f) {
    mss_test::Packer p;
    p.dim = dim;
    for (int a = 0; a < 3; ++a) {
        p.bounds[a] = -bound;
        p.bounds[3 + a] = bound;
    }
    p.inlets = 0;
    p.outlets = 1;
    const int n = 24;
    for (int i = 0; i < n; ++i)
        p.mass(1.f, { std::cos(6.2832f * i / n), 0.f, 0.f }, {}, {}, 0.f, 0.f);
    for (int i = 0; i < n; ++i)
        p.links.push_back({ float(i), float((i + 1) % n), k, 0.001f, 0.f, 0.f });
    return p.pack();
}

// Inputs: model buffer 0, scanners, interp 1, trajectory buffer 1, hammer, exciteBuf 2,
// shapeBuf 3 (wavetable, pos, shape), then the 12 signals (trig: audio input 11), then
// per scanner (quantity, table, read, signal).
std::vector<float> inputs(const std::vector<std::vector<float>>& scanners, float traj = 1, float exciteBuf = 2,
                          float shapeBuf = 3, float updateRate = 1000, float stiff = 1) {
    std::vector<float> v = { 0, float(scanners.size()), 1, traj, 0, exciteBuf, shapeBuf, 1, 0, 0,
                             updateRate, 0, 0.5f, 0.2f, 0.1f, 0.01f, 0.5f, 0.2f, stiff, 0.001f, 1, 0.001f };
    for (const auto& s : scanners)
        v.insert(v.end(), s.begin(), s.end());
    return v;
}

struct ScanSynth : FakeSynth {
    ScanSynth(const char* name, const std::vector<float>& in, int outputs, std::vector<fake::BufferSpec> bufs,
              fake::AudioIn audioIn = fake::AudioIn::tone())
        : FakeSynth(name, in, { 11 }, outputs, true, std::move(bufs), audioIn) {}
};

class RTSafetyScan : public ::testing::Test {
protected:
    void SetUp() override {
        fake::loadPlugin(MSS_SCAN_PLUGIN_PATH);
        fake::resetState();
        model = ring();
        for (int i = 0; i < 24; ++i)
            trajectory.push_back(float(23 - i));
        excite.assign(16, 1.f);
        shape.assign(64, 0.f);
    }
    std::vector<fake::BufferSpec> buffers() {
        return { { model.data(), 1, int(model.size()) }, { trajectory.data(), 1, 24 }, { excite.data(), 1, 16 },
                 { shape.data(), 1, 64 } };
    }
    std::vector<float> model, trajectory, excite, shape;
};

} // namespace

TEST_F(RTSafetyScan, NoHeapUseAndAllMemoryReturned) {
    ASSERT_TRUE(fake::units.count("MSSScan") && fake::units.count("MSSShapeWriter"));
    // every quantity, table and reading (phase signal: audio input 11 doubles as a phase)
    std::vector<std::vector<float>> scanners;
    for (int q = 0; q < 4; ++q)
        for (int t = 0; t < 3; ++t)
            scanners.push_back({ float(q), float(t), float((q + t) % 3), 220.f + 10 * q + t });
    for (float traj : { -1.f, 1.f }) {
        ScanSynth synth("MSSScan", inputs(scanners, traj), int(scanners.size()), buffers());
        long before = fake::rtLive;
        long heap = counted([&] {
            synth.construct();
            synth.calc(100);
            synth.command("reload");
            synth.calc(10);
        }).total();
        EXPECT_EQ(heap, 0) << "heap use in construction, calculation or reload";
        EXPECT_EQ(fake::rtLive, before + 1) << "one RTAlloc block";
        EXPECT_GT(synth.peak(), 0.f) << "it plays";
        EXPECT_TRUE(synth.outputsFinite());
        EXPECT_NE(shape[1], 0.f) << "the shape Buffer is written";
        EXPECT_EQ(counted([&] { synth.destroy(); }).total(), 0);
        EXPECT_EQ(fake::rtLive, before) << "RTAlloc given back";
    }
    ScanSynth writer("MSSShapeWriter", inputs({}, -1, -1, 3), 1, buffers());
    shape.assign(64, 0.f);
    EXPECT_EQ(counted([&] {
        writer.construct();
        writer.calc(20);
        writer.destroy();
    }).total(),
              0);
    EXPECT_GT(writer.peak(), 0.f) << "the update counter";
    EXPECT_NE(shape[1], 0.f);
    EXPECT_EQ(fake::rtLive, 0);
}

TEST_F(RTSafetyScan, FailuresGiveSilenceAndAMessage) {
    auto two = ring(2);
    std::vector<float> bad = model;
    bad[0] = 1234; // not a model
    std::vector<float> badTraj(24, 99.f);
    struct Case {
        std::vector<fake::BufferSpec> bufs;
        std::vector<float> in;
        const char* message;
    };
    const std::vector<std::vector<float>> one = { { 0, 0, 0, 220 } };
    const std::vector<Case> cases = {
        { { { two.data(), 1, int(two.size()) } }, inputs(one, -1, -1, -1), "1D" },
        { { { bad.data(), 1, int(bad.size()) } }, inputs(one, -1, -1, -1), "magic" },
        { { { nullptr, 1, 0 } }, inputs(one, -1, -1, -1), "not allocated" },
        { buffers(), inputs(one, 7), "trajectory buffer" },
        { buffers(), inputs({ { 9, 0, 0, 220 } }), "out of range" },
    };
    for (const Case& c : cases) {
        ScanSynth synth("MSSScan", c.in, 1, c.bufs);
        fake::printed.clear();
        EXPECT_EQ(counted([&] {
            synth.construct();
            synth.calc(3);
            synth.command("reload");
            synth.destroy();
        }).total(),
                  0);
        EXPECT_EQ(synth.peak(), 0.f);
        ASSERT_FALSE(fake::printed.empty());
        std::string all;
        for (const auto& p : fake::printed)
            all += p;
        EXPECT_NE(all.find(c.message), std::string::npos) << all;
    }
    EXPECT_EQ(fake::rtLive, 0);
    // a trajectory index that is not a mass: reported once, the scan goes on
    {
        std::vector<fake::BufferSpec> bufs = buffers();
        bufs[1].data = badTraj.data();
        ScanSynth synth("MSSScan", inputs(one), 1, bufs);
        fake::printed.clear();
        synth.construct();
        synth.calc(20);
        int reports = 0;
        for (const auto& p : fake::printed)
            reports += p.find("not an element") != std::string::npos;
        EXPECT_EQ(reports, 1);
        EXPECT_GT(synth.peak(), 0.f);
        synth.destroy();
    }
    // no real-time memory
    fake::rtBudget = 500;
    ScanSynth synth("MSSScan", inputs(one), 1, buffers());
    fake::printed.clear();
    synth.construct();
    synth.calc(2);
    fake::rtBudget = 1L << 40;
    EXPECT_EQ(synth.peak(), 0.f);
    ASSERT_FALSE(fake::printed.empty());
    EXPECT_NE(fake::printed.front().find("not enough real-time memory"), std::string::npos);
    synth.destroy();
    EXPECT_EQ(fake::rtLive, 0);
}

TEST_F(RTSafetyScan, NonFiniteInputsAndDivergenceNeverReachTheOutputs) {
    const std::vector<std::vector<float>> one = { { 0, 0, 0, NAN }, { 0, 2, 2, 0 } };
    ScanSynth a("MSSScan", inputs(one, -1, -1, -1, NAN, INFINITY), 2, buffers(), fake::AudioIn::constant(NAN));
    a.construct();
    for (int b = 0; b < 20; ++b) {
        a.calc(1);
        ASSERT_TRUE(a.outputsFinite());
    }
    a.destroy();
    ScanSynth inf("MSSScan", inputs({ { 0, 0, 2, 0 } }, -1, -1, -1), 1, buffers(), fake::AudioIn::constant(INFINITY));
    inf.construct();
    inf.calc(20);
    EXPECT_TRUE(inf.outputsFinite());
    inf.destroy();
    // stiffness beyond stability at every sample, no position bounds: overflows; muted, one
    // reply; reload recovers
    model = ring(1, 0.05f, 3e38f);
    ScanSynth d("MSSScan", inputs({ { 0, 0, 0, 220 } }, -1, -1, 3, 48000, 1e4f), 1, buffers());
    d.construct();
    for (int b = 0; b < 200; ++b) {
        d.calc(1);
        ASSERT_TRUE(d.outputsFinite());
    }
    EXPECT_EQ(fake::replies, 1) << "one /mss_diverged reply";
    EXPECT_EQ(d.peak(), 0.f);
    for (float v : shape) {
        ASSERT_TRUE(std::isfinite(v)) << "nothing non-finite in the shape Buffer";
    }
    d.command("reload");
    d.calc(1);
    EXPECT_TRUE(d.outputsFinite());
    d.destroy();
}

// Buffers replaced while a scan plays (the unit re-reads them every block): a trajectory
// of NaN, negative, fractional and huge indices, then fewer frames, two channels, none
// (freed); the excitation and shape Buffers freed and resized; a reload of a model of
// another size (refused: the trajectory and tables were sized for the first one), which
// leaves the scanners silent until a reload of the right size. No heap use, every output
// finite, each problem posted once.
TEST_F(RTSafetyScan, BuffersReplacedWhilePlayingAndReloadOfAnotherSize) {
    std::vector<std::vector<float>> scanners = { { 0, 0, 0, 220 }, { 3, 2, 1, 110 }, { 1, 1, 2, 0 } };
    ScanSynth synth("MSSScan", inputs(scanners), 3, buffers());
    std::vector<float> junk = { NAN, -1, 0.5f, 1e30f, INFINITY, -INFINITY, 23, 24 };
    std::vector<float> wide(48, 3.f), smaller;
    {
        mss_test::Packer p; // a ring of 12: another size
        p.inlets = 0;
        p.outlets = 1;
        for (int i = 0; i < 12; ++i)
            p.mass(1.f, { std::cos(6.2832f * i / 12) }, {}, {}, 0.f, 0.f);
        for (int i = 0; i < 12; ++i)
            p.links.push_back({ float(i), float((i + 1) % 12), 0.05f, 0.001f, 0.f, 0.f });
        smaller = p.pack();
    }
    auto setBuf = [&](int i, float* data, int channels, int frames) {
        SndBuf& b = synth.buffers[std::size_t(i)];
        b.data = data;
        b.channels = channels;
        b.frames = frames;
        b.samples = channels * frames;
    };
    long heap = counted([&] {
        synth.construct();
        synth.calc(10);
        setBuf(1, junk.data(), 1, int(junk.size()));
        synth.calc(10);
        setBuf(1, trajectory.data(), 1, 3);
        synth.calc(5);
        setBuf(1, wide.data(), 2, 24);
        synth.calc(5);
        setBuf(1, nullptr, 1, 0);
        synth.calc(5);
        setBuf(2, nullptr, 1, 0);
        setBuf(3, shape.data(), 1, 7);
        synth.calc(5);
        setBuf(3, nullptr, 1, 0);
        synth.calc(5);
        setBuf(0, smaller.data(), 1, int(smaller.size()));
        synth.command("reload");
    }).total();
    EXPECT_EQ(heap, 0);
    EXPECT_TRUE(synth.outputsFinite());
    std::string all;
    for (const auto& p : fake::printed)
        all += p;
    auto count = [&](const char* what) {
        int n = 0;
        for (std::size_t at = all.find(what); at != std::string::npos; at = all.find(what, at + 1))
            ++n;
        return n;
    };
    EXPECT_EQ(count("not an element of the model"), 1) << all;
    EXPECT_EQ(count("shape buffer 3 does not exist or is not allocated"), 1) << all;
    EXPECT_EQ(count("the model has 12 masses and 12 links, the UGen was built for 24 and 24"), 1) << all;
    counted([&] { synth.calc(3); });
    EXPECT_EQ(synth.peak(), 0.f) << "a failed reload: silence";
    setBuf(0, model.data(), 1, int(model.size()));
    setBuf(1, trajectory.data(), 1, 24);
    synth.command("reload");
    synth.calc(20);
    EXPECT_TRUE(synth.outputsFinite());
    EXPECT_GT(synth.peak(), 0.f) << "a reload of the right size plays again";
    synth.destroy();
    EXPECT_EQ(fake::rtLive, 0);
}
