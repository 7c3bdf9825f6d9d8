// The UGens at their limits, in the fake server (fake_server.hpp), every plugin binary:
//   - declarations: every UGen at audio and control rate given too few, too many or no
//     inputs, and wrong output counts (what a SynthDef from any client may declare):
//     refused with one message, silent, outputs untouched beyond those declared; one more
//     input on MSS1D/2D/3D (the step trigger) is accepted at control rate only;
//   - counters that grow with time start near INT32_MAX (MSS_TEST_COUNTER_START, set
//     before the plugins load: mss_counters.hpp) and pass it: MSS1D's state ring stays
//     inside its Buffer;
//   - everything written into a Buffer is finite: the shape writer's tables of a ring at
//     3e38 (widened bounds) in every format, quantity, table and interpolation, and of
//     rings diverging (K 4.1 to 8); MSSString's and MSSMembrane's state Buffers with a
//     position exciter at 1e20;
//   - a stateBuf or shapeBuf that is the model's own Buffer is refused.
#include "fake_server.hpp"
#include "model_packer.hpp"

#include <climits>
#include <cstdio>
#include <limits>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

using fake::FakeSynth;

namespace {

constexpr long long kCounterStart = INT_MAX - 20LL; // passed within the first 21 blocks
const bool gCountersNearLimit = [] { return setenv("MSS_TEST_COUNTER_START", "2147483627", 1) == 0; }();

int timesPrinted(const char* text) {
    int n = 0;
    for (const std::string& s : fake::printed)
        n += s.find(text) != std::string::npos;
    return n;
}

bool allFinite(const std::vector<float>& v) {
    for (float x : v)
        if (!std::isfinite(x))
            return false;
    return true;
}

void loadAll() {
    ASSERT_TRUE(gCountersNearLimit);
    fake::loadPlugin(MSS_PLUGIN_PATH);
    fake::loadPlugin(MSS_STRING_PLUGIN_PATH);
    fake::loadPlugin(MSS_SCAN_PLUGIN_PATH);
    fake::loadPlugin(MSS_MODAL_PLUGIN_PATH);
    fake::resetState();
}

// A chain of 5 masses between fixed ends (dim 1..3), one outlet; with a readout of every
// position into the state slots.
std::vector<float> chain(int dim, bool slots) {
    mss_test::Packer p;
    p.dim = dim;
    p.inlets = 0;
    p.outlets = 1;
    for (int i = 0; i < 7; ++i)
        p.mass(i == 0 || i == 6 ? 0.f : 1.f, { float(i), 0.05f * float(i % 2), 0.f }, {}, {}, 0.f, 0.f);
    for (int i = 0; i < 6; ++i)
        p.links.push_back({ float(i), float(i + 1), 0.1f, 0.001f, 1.f, 1.f });
    p.outs.push_back({ 0.f, 0.f, 0.f, 3.f, 1.f });
    if (slots) {
        mss_test::ReadoutSection r;
        r.selection(0, { 0, 1, 2, 3, 4, 5, 6 });
        r.probe(0, mss::Quantity::Pos, 0, -1, true);
        p.readout = r.d;
    }
    return p.pack();
}

// A ring of 24 masses (scanning), at `scale` times a cosine, bounds +-bound.
std::vector<float> ring(float k, float scale, float bound) {
    mss_test::Packer p;
    for (int a = 0; a < 3; ++a) {
        p.bounds[a] = -bound;
        p.bounds[3 + a] = bound;
    }
    p.inlets = 0;
    p.outlets = 1;
    const int n = 24;
    for (int i = 0; i < n; ++i)
        p.mass(1.f, { scale * std::cos(6.2832f * float(i) / n) * (i % 2 ? 1.f : -1.f), 0.f, 0.f }, {}, {}, 0.f, 0.f);
    for (int i = 0; i < n; ++i)
        p.links.push_back({ float(i), float((i + 1) % n), k, 0.f, 0.f, 0.f });
    return p.pack();
}

// MSSShapeWriter's inputs: model 0, no scanner, interp, no trajectory, hammer, no exciteBuf,
// shapeBuf 1 (format, quantity, table), then the 12 signals.
std::vector<float> writerInputs(float interp, float format, float quantity, float table, float shapeBuf = 1,
                                float updateRate = 1000) {
    return { 0, 0, interp, -1, 0, -1, shapeBuf, format, quantity, table,
             updateRate, 0, 0.5f, 0.2f, 0.1f, 0, 0.5f, 0.2f, 1, 0, 1, 0 };
}

// Each UGen's correct declaration (its inputs, outputs) with its Buffers.
struct Declaration {
    const char* name;
    std::vector<float> inputs;
    int outputs;
    int fixed; // inputs read before the counts are known
    bool anyOutputs; // from 0 to 256 outputs
    int optional = 0; // inputs it may be given beyond (MSS1D/2D/3D: the step trigger)
};

} // namespace

TEST(RTLimits, EveryMisdeclarationIsRefusedWithSilence) {
    loadAll();
    std::vector<float> net = chain(1, false), net2 = chain(2, false), net3 = chain(3, false),
                       ringModel = ring(0.05f, 0.1f, 1e6f), shape(64, 0.f);
    const std::vector<float> netIn = { 0, 1, 0, 0, 0, 0, 0, 0, 0, -1, 0 };
    const std::vector<Declaration> good = {
        { "MSS1D", netIn, 1, 11, true, 1 },
        { "MSS2D", { 1, 1, 0, 0, 0, 0, 0, 0, 0, -1, 0 }, 1, 11, true, 1 },
        { "MSS3D", { 2, 1, 0, 0, 0, 0, 0, 0, 0, -1, 0 }, 1, 11, true, 1 },
        { "MSSString", { 16, 1, 0, 0, 0, 1, 1, -1, 220, 1, 0, 0, 0, 0.1f, 0.3f, 1, 0, 0.7f }, 1, 12, false },
        { "MSSMembrane", { 6, 5, 1, 0, 0, 0, 0, 0, 1, 1, -1, 220, 1, 0, 0, 0, 0.1f, 0.3f, 0.4f, 1, 0, 0.7f, 0.6f }, 1,
          15, false },
        { "MSSShapeWriter", { 3, 0, 1, -1, 0, -1, 4, 0, 0, 0, 100, 0, 0.5f, 0.2f, 0.1f, 0, 0.5f, 0.2f, 1, 0, 1, 0 }, 1,
          22, false },
        { "MSSScan", { 3, 1, 1, -1, 0, -1, -1, 0, 0, 0, 100, 0, 0.5f, 0.2f, 0.1f, 0, 0.5f, 0.2f, 1, 0, 1, 0, 0, 0, 0,
                       220 }, 1, 22, false },
        { "MSSScan", { 3, 0, 1, -1, 0, -1, 4, 0, 0, 0, 100, 0, 0.5f, 0.2f, 0.1f, 0, 0.5f, 0.2f, 1, 0, 1, 0 }, 1, 22,
          false }, // no scanner: a shape writer
        { "MSSModal", { 5, 0 }, 1, 2, true },
    };
    std::vector<float> noModes(4, 0.f);
    for (const Declaration& d : good)
      for (bool audio : { true, false }) {
        const int n = int(d.inputs.size());
        struct Try {
            int inputs, outputs;
            bool refused;
        };
        // the optional inputs (the step trigger) only at control rate: .ar with one more is refused
        const int optional = audio ? 0 : d.optional;
        std::vector<Try> tries = { { 0, d.outputs, true },          { 1, d.outputs, true },
                                   { d.fixed - 1, d.outputs, true }, { n - 1, d.outputs, true },
                                   { n + 1, d.outputs, optional < 1 }, { n + 1 + optional, d.outputs, true },
                                   { n + 7, d.outputs, true },
                                   { n, d.outputs + 1, !d.anyOutputs }, { n, 0, !d.anyOutputs },
                                   { n, 300, true } };
        for (const Try& t : tries) {
            std::vector<float> in(std::size_t(t.inputs), 0.25f);
            for (int k = 0; k < t.inputs && k < n; ++k)
                in[std::size_t(k)] = d.inputs[std::size_t(k)];
            std::vector<fake::BufferSpec> bufs = { { net.data(), 1, int(net.size()) },
                                                   { net2.data(), 1, int(net2.size()) },
                                                   { net3.data(), 1, int(net3.size()) },
                                                   { ringModel.data(), 1, int(ringModel.size()) },
                                                   { shape.data(), 1, 64 },
                                                   { noModes.data(), 1, 4 } };
            FakeSynth synth(d.name, in, {}, t.outputs, audio, bufs);
            for (float* o : synth.outBufs)
                std::fill(o, o + 64, 9.f);
            fake::printed.clear();
            synth.construct();
            synth.calc(3);
            const bool refused = timesPrinted("the SynthDef declares") == 1;
            EXPECT_EQ(refused, t.refused) << d.name << (audio ? ".ar" : ".kr") << " with " << t.inputs << " inputs, "
                                          << t.outputs << " outputs";
            if (t.refused) {
                EXPECT_EQ(synth.peak(), 0.f) << d.name << ": silence";
                EXPECT_EQ(fake::printed.size(), 1u) << d.name << ": one message, " << fake::printed.back();
            }
            synth.destroy();
        }
      }
    EXPECT_EQ(fake::rtLive, 0);
}

TEST(RTLimits, StateRingStaysInsideItsBufferPastInt32Frames) {
    loadAll();
    ASSERT_EQ(std::getenv("MSS_TEST_COUNTER_START"), std::string("2147483627"));
    for (bool audio : { true, false }) {
        std::vector<float> model = chain(1, true);
        const int frames = 4, channels = 7, guard = 64;
        std::vector<float> store(std::size_t(2 * guard + frames * channels), 777.f);
        std::vector<fake::BufferSpec> bufs = { { model.data(), 1, int(model.size()) },
                                               { store.data() + guard, channels, frames } };
        // stateBuf 1, a frame every block
        FakeSynth synth("MSS1D", { 0, 1, 0, 0, 0, 0, 0, 0, 0, 1, 1 }, {}, 1, audio, bufs);
        synth.construct();
        synth.calc(40); // frames INT_MAX - 20 .. INT_MAX + 19
        for (int i = 0; i < guard; ++i) {
            ASSERT_EQ(store[std::size_t(i)], 777.f) << "written before the Buffer, " << guard - i << " floats";
            ASSERT_EQ(store[store.size() - 1 - std::size_t(i)], 777.f) << "written after the Buffer";
        }
        // the last block's frame, (start + 39) mod 4, holds its positions; mass 0 is fixed at 0
        const long long last = (kCounterStart + 39) % frames;
        const float* f = store.data() + guard + last * channels;
        EXPECT_EQ(f[0], 0.f);
        EXPECT_EQ(f[6], 6.f);
        for (int i = 0; i < frames * channels; ++i) {
            EXPECT_NE(store[std::size_t(guard + i)], 777.f) << "every frame written";
        }
        synth.destroy();
    }
    EXPECT_EQ(fake::rtLive, 0);
}

TEST(RTLimits, ModelBufferAsStateOrShapeBufferIsRefused) {
    loadAll();
    std::vector<float> model = chain(1, true), keep = model;
    {
        std::vector<fake::BufferSpec> bufs = { { model.data(), 1, int(model.size()) } };
        FakeSynth synth("MSS1D", { 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0 }, {}, 1, true, bufs); // stateBuf 0 = the model
        synth.construct();
        synth.calc(5);
        EXPECT_EQ(timesPrinted("stateBuf 0 is the model Buffer itself"), 1);
        EXPECT_EQ(model, keep) << "the model (its magic number first) is intact";
        EXPECT_EQ(synth.peak(), 0.f);
        synth.destroy();
    }
    std::vector<float> r = ring(0.05f, 0.1f, 1e6f), rkeep = r;
    std::vector<fake::BufferSpec> bufs = { { r.data(), 1, int(r.size()) } };
    FakeSynth writer("MSSShapeWriter", writerInputs(1, 0, 0, 0, 0), {}, 1, true, bufs);
    writer.construct();
    writer.calc(5);
    EXPECT_EQ(timesPrinted("shapeBuf 0 is the model Buffer itself"), 1);
    EXPECT_EQ(r, rkeep);
    writer.destroy();
    EXPECT_EQ(fake::rtLive, 0);
}

TEST(RTLimits, ShapeBufferIsAlwaysFinite) {
    loadAll();
    const float kBound = 3.4e38f;
    // a ring at rest at 3e38 (K 0: it stays), then rings that diverge
    std::vector<std::pair<float, float>> rings = { { 0.f, 3e38f }, { 1e-30f, 1.5e38f } };
    for (float k = 4.1f; k <= 8.05f; k += 0.65f)
        rings.push_back({ k, 0.1f });
    for (const auto& [k, scale] : rings)
        for (int format = 0; format < 3; ++format)
            for (int quantity = 0; quantity < 4; ++quantity)
                for (int table = 0; table < 3; ++table)
                    for (int interp = 0; interp < 2; ++interp) {
                        std::vector<float> model = ring(k, scale, kBound), shape(64, 0.f);
                        std::vector<fake::BufferSpec> bufs = { { model.data(), 1, int(model.size()) },
                                                               { shape.data(), 1, 64 } };
                        FakeSynth synth("MSSShapeWriter",
                                        writerInputs(float(interp), float(format), float(quantity), float(table)), {},
                                        1, true, bufs);
                        fake::printed.clear();
                        synth.construct();
                        bool finite = allFinite(shape);
                        for (int b = 0; b < 150 && finite; ++b) {
                            synth.calc(1);
                            finite = allFinite(shape);
                        }
                        EXPECT_TRUE(finite) << "K " << k << " at " << scale << ": format " << format << " quantity "
                                            << quantity << " table " << table << " interp " << interp;
                        EXPECT_LE(timesPrinted("diverged"), 1);
                        if (k > 4.f) {
                            EXPECT_EQ(timesPrinted("diverged"), 1) << "K " << k << " diverges, told once";
                        }
                        synth.destroy();
                    }
    EXPECT_EQ(fake::rtLive, 0);
}

TEST(RTLimits, StringAndMembraneStateBuffersAreFiniteAtHugePositions) {
    loadAll();
    struct Case {
        const char* name;
        std::vector<float> inputs;
        int audio, masses;
    };
    // a position exciter (type 1) driven by DC 1e20; state Buffer 0 of 2 channels
    const std::vector<Case> cases = {
        { "MSSString", { 24, 1, 0, 0, 0, 1, 1, 0, 220, 1, 0, 0, 1, 0, 0.3f, 1, 0, 0.7f }, 13, 24 },
        { "MSSMembrane", { 8, 6, 1, 0, 0, 0, 0, 0, 1, 1, 0, 220, 1, 0, 0, 1, 0, 0.3f, 0.4f, 1, 0, 0.7f, 0.6f }, 16,
          48 },
    };
    for (const Case& c : cases) {
        std::vector<float> state(std::size_t(c.masses) * 2, 0.f);
        std::vector<fake::BufferSpec> bufs = { { state.data(), 2, c.masses } };
        FakeSynth synth(c.name, c.inputs, { c.audio }, 1, true, bufs, fake::AudioIn::constant(1e20f));
        fake::printed.clear();
        synth.construct();
        for (int b = 0; b < 40; ++b) {
            synth.calc(1);
            ASSERT_TRUE(allFinite(state)) << c.name << ", block " << b;
            ASSERT_TRUE(synth.outputsFinite());
        }
        float largest = 0.f;
        for (std::size_t m = 0; m < state.size(); m += 2)
            largest = std::max(largest, state[m + 1]);
        EXPECT_GT(largest, 1e19f) << c.name << ": the RMS channel shows the huge displacement";
        synth.destroy();
    }
    EXPECT_EQ(fake::rtLive, 0);
}

TEST(RTLimits, ShapeWriterUpdateCountShowsEveryUpdate) {
    loadAll();
    // the count starts near a multiple of 2^24 (the counter start modulo 2^24 = 2^24 - 21),
    // where a float holds only even numbers: every update must still show
    std::vector<float> model = ring(0.05f, 0.1f, 1e6f), shape(64, 0.f);
    std::vector<fake::BufferSpec> bufs = { { model.data(), 1, int(model.size()) }, { shape.data(), 1, 64 } };
    FakeSynth synth("MSSShapeWriter", writerInputs(1, 0, 0, 0, 1, 24000), {}, 1, true, bufs); // an update every 2 samples
    synth.construct();
    synth.calc(1);
    double last = synth.outBufs[0][63];
    for (int b = 0; b < 40; ++b) {
        synth.calc(1);
        const double now = synth.outBufs[0][63];
        EXPECT_EQ(std::fmod(now - last + 16777216.0, 16777216.0), 32.0) << "block " << b << ": " << last << " -> " << now;
        EXPECT_LT(now, 16777216.0);
        last = now;
    }
    synth.destroy();
}

// One rule for `loops` in every wrapper that has it (plugins/engine/mss_base.hpp, loopsInput): an
// integer from 1 to 1024, anything else refused with the same message and silence (MSS1D
// once truncated 2.5 to 2; MSSString refused it).
TEST(RTLimits, LoopsOfEveryWrapperFollowOneRule) {
    loadAll();
    std::vector<float> net = chain(1, false);
    struct Unit {
        const char* name;
        std::vector<float> inputs;
        int loops; // which input
    };
    const std::vector<Unit> units = {
        { "MSS1D", { 0, 1, 0, 0, 0, 0, 0, 0, 0, -1, 0 }, 1 },
        { "MSSString", { 16, 1, 0, 0, 0, 1, 1, -1, 220, 1, 0, 0, 0, 0.1f, 0.3f, 1, 0, 0.7f }, 1 },
        { "MSSMembrane", { 6, 5, 1, 0, 0, 0, 0, 0, 1, 1, -1, 220, 1, 0, 0, 0, 0.1f, 0.3f, 0.4f, 1, 0, 0.7f, 0.6f }, 2 },
    };
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (const Unit& u : units) {
        for (float loops : { 2.5f, 0.f, -1.f, 1025.f, nan, 1e30f }) {
            std::vector<float> in = u.inputs;
            in[std::size_t(u.loops)] = loops;
            std::vector<fake::BufferSpec> bufs = { { net.data(), 1, int(net.size()) } };
            FakeSynth synth(u.name, in, {}, 1, true, bufs);
            for (float* o : synth.outBufs)
                std::fill(o, o + 64, 9.f);
            fake::printed.clear();
            synth.construct();
            synth.calc(3);
            char want[160];
            std::snprintf(want, sizeof(want), "%s: loops must be an integer from 1 to 1024 (got %g); the UGen plays "
                          "silence", u.name, double(loops));
            EXPECT_EQ(timesPrinted(want), 1) << u.name << " loops " << loops << ": "
                                              << (fake::printed.empty() ? "" : fake::printed.back());
            EXPECT_EQ(fake::printed.size(), 1u) << u.name << ": one message";
            EXPECT_EQ(synth.peak(), 0.f) << u.name << " loops " << loops << ": silence";
            synth.destroy();
        }
        // and a whole number plays
        std::vector<float> in = u.inputs;
        in[std::size_t(u.loops)] = 3.f;
        std::vector<fake::BufferSpec> bufs = { { net.data(), 1, int(net.size()) } };
        FakeSynth synth(u.name, in, {}, 1, true, bufs);
        fake::printed.clear();
        synth.construct();
        synth.calc(3);
        EXPECT_EQ(timesPrinted("loops must be"), 0) << u.name;
        synth.destroy();
    }
    EXPECT_EQ(fake::rtLive, 0);
}
