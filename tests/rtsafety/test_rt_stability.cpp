// Stability at the extremes, through the real MSS1D/MSS2D UGens in the fake server
// (fake_server.hpp): for every stepping scheme (the implicit one with its factor) and both precisions, a grid of masses
// (0, 1e-6 .. 1e6), stiffness and damping ratios (K/M 1e-6 .. 1e3, D/M -0.1 .. 10),
// NLlink powers (-2 .. 5) and input signals (0, NaN, Inf, 1e30) never puts a non-finite
// sample on an output; and a divergence is handled as the model chose (mute, reset,
// clamp), reported once by a reply and on the status output.
#include "fake_server.hpp"
#include "model_packer.hpp"
#include "mss_commands.hpp"
#include "mss_implicit_factor.hpp"

#include <cmath>
#include <vector>

using fake::FakeSynth;

namespace {

// A fixed mass, a mass M at x = 1 linked to it (K, D) and by an NLlink (K, D, Pow) to a
// third mass, a force input on the moving mass; outputs: its position, its speed.
std::vector<float> gridModel(int dim, float M, float K, float D, float pow, float scheme, float bits,
                             float onDiverge = 0.f) {
    mss_test::Packer p;
    p.dim = dim;
    p.inlets = 1;
    p.outlets = 2;
    p.scheme = scheme;
    p.substeps = 2.f;
    p.precision = bits;
    p.onDiverge = onDiverge;
    p.mass(0.f, { 0.f, 0.f, 0.f }, {}, {}, 0.f, 0.f);
    p.mass(M, { 1.f, 0.5f, 0.f }, {}, {}, 0.f, 0.f);
    p.mass(M, { 2.f, 0.f, 0.f }, {}, {}, 0.f, 0.f);
    p.links.push_back({ 0.f, 1.f, K, D, dim > 1 ? 0.5f : 0.f, 1.f });
    p.nlLinks.push_back({ 1.f, 2.f, K, D, pow, dim > 1 ? 0.5f : 0.f, -1e6f, 1e6f, 1.f });
    p.ins.push_back({ 1.f, 0.f, 0.f, 1.f, 1.f });
    p.outs.push_back({ 0.f, 0.f, 0.f, 1.f, 1.f });
    p.outs.push_back({ 1.f, 0.f, 1.f, 2.f, 1.f });
    if (scheme != float(int(mss::Scheme::Implicit)))
        return p.pack();
    std::vector<float> model = p.pack(), withFactor; // the implicit scheme: its factor after the model
    mss::implicit::FactorSummary sum;
    mss::Error err;
    EXPECT_TRUE(mss::implicit::modelWithFactor(model.data(), long(model.size()), withFactor, sum, err)) << err.text();
    return withFactor;
}

// bufnum, loops, numInlets, numParams, 5 capacities (the model's), state Buffer and mode, one audio input.
const std::vector<float> kInputs = { 0.f, 1.f, 1.f, 0.f, 0.f, 0.f, 0.f, 0.f, 0.f, -1.f, 0.f, 0.f }; // no state Buffer

} // namespace

class Stability : public ::testing::Test {
protected:
    void SetUp() override {
        fake::loadPlugin(MSS_PLUGIN_PATH);
        fake::resetState();
    }
};

TEST_F(Stability, GridNeverOutputsNonFinite) {
    const float masses[] = { 0.f, 1e-6f, 1.f, 1e6f };
    const float kOverM[] = { 1e-6f, 1e-3f, 0.1f, 1.f, 3.9f, 4.1f, 10.f, 1e3f };
    const float dOverM[] = { -0.1f, 0.f, 0.1f, 1.f, 10.f };
    const float pows[] = { -2.f, 0.5f, 1.f, 3.f, 5.f };
    const float inputs[] = { 0.f, NAN, INFINITY, 1e30f };
    int cases = 0, diverged = 0;
    for (int dim : { 1, 2 })
        for (float scheme : { 0.f, 1.f, 2.f, 3.f })
            for (float bits : { 32.f, 64.f })
                for (float M : masses)
                    for (float km : kOverM)
                        for (float dm : dOverM)
                            for (float pw : pows)
                                for (float in : inputs) {
                                    if (M == 0.f && (km != 1.f || pw != 1.f)) // M = 0: nothing moves
                                        continue;
                                    float m = M == 0.f ? 1.f : M;
                                    std::vector<float> model = gridModel(dim, M, km * m, dm * m, pw, scheme, bits);
                                    FakeSynth synth(dim == 1 ? "MSS1D" : "MSS2D", kInputs, { 11 }, 2, true,
                                                    { { model.data(), 1, int(model.size()) } },
                                                    fake::AudioIn::constant(in), 64);
                                    fake::replies = 0;
                                    synth.construct();
                                    bool finite = synth.outputsFinite();
                                    for (int b = 0; b < 8 && finite; ++b) {
                                        synth.calc(1);
                                        finite = synth.outputsFinite();
                                    }
                                    ASSERT_TRUE(finite) << dim << "D scheme " << scheme << " " << bits << " bits M "
                                                        << M << " K/M " << km << " D/M " << dm << " pow " << pw
                                                        << " input " << in;
                                    diverged += fake::replies > 0;
                                    ++cases;
                                    synth.destroy();
                                }
    EXPECT_GT(cases, 10000);
    EXPECT_GT(diverged, 0) << "some of the grid diverges (and was muted)";
    EXPECT_LT(diverged, cases) << "most of the grid runs";
}

// What a divergence does, as the model chose; the status output (the last) tells it.
// (float state: the bounds, at most float's 1e38, keep a double state finite, so only a
// float state can be driven to Inf here; the grid above covers double.)
TEST_F(Stability, DivergenceHandledAsChosen) {
    for (float bits : { 32.f })
        for (float scheme : { 0.f, 1.f, 2.f, 3.f })
            for (int choice : { 0, 1, 2 }) {
                std::vector<float> model
                    = gridModel(1, 1.f, 0.1f, 0.f, 1.f, scheme, bits, float(choice + mss::format::kStatusOutputFlag));
                for (int a = 0; a < 3; ++a) { // no bounds: the explosion reaches Inf
                    model[std::size_t(mss::format::kHeaderSize + a)] = -1e38f;
                    model[std::size_t(mss::format::kHeaderSize + 3 + a)] = 1e38f;
                }
                FakeSynth synth("MSS1D", kInputs, { 11 }, 3, true, { { model.data(), 1, int(model.size()) } },
                                fake::AudioIn::constant(0.f), 64);
                fake::replies = 0;
                synth.construct();
                synth.calc(4);
                EXPECT_EQ(synth.outBufs[2][63], 0.f) << "status: running";
                EXPECT_NE(synth.outBufs[0][63], 0.f);
                synth.command("setK", { 0.f, 1e30f }); // explodes within a block, in double too
                synth.calc(1);
                EXPECT_TRUE(synth.outputsFinite());
                EXPECT_EQ(fake::replies, 1) << "detected and replied in the block, choice " << choice;
                EXPECT_EQ(synth.outBufs[2][63], float(choice + 1)) << "status, choice " << choice;
                synth.calc(2);
                EXPECT_TRUE(synth.outputsFinite());
                EXPECT_EQ(fake::replies, 1) << "one reply per episode, choice " << choice;
                // back to a sane stiffness: reset has already reloaded K = 0.1, clamp runs on
                synth.command("setK", { 0.f, 0.1f });
                synth.calc(4);
                EXPECT_TRUE(synth.outputsFinite());
                if (choice == 0) {
                    EXPECT_EQ(synth.outBufs[0][63], 0.f) << "muted until reset";
                    EXPECT_EQ(synth.outBufs[1][63], 0.f) << "muted until reset";
                    synth.command("reload");
                    synth.calc(4);
                }
                if (choice != 2) { // clamp zeroes what was not finite: the model may be at rest
                    EXPECT_NE(synth.outBufs[0][63], 0.f) << "runs again, choice " << choice;
                }
                EXPECT_EQ(synth.outBufs[2][63], 0.f) << "status back to running";
                synth.destroy();
            }
}
