// mss_regular_host.hpp and mss_scan_host.hpp: the setup MSSString/MSSMembrane and
// MSSScan/MSSShapeWriter take from the engine. The regular host: the init-time inputs
// read and refused in the UGen's order with its messages (readShape), the plan's checks
// and memory, the amplitude block (its sums taken in the model's loop) equal to the plain block, the state
// it writes against its definition (positions; RMS smoothed by 1 - exp(-n / (kStateTime *
// rate))), reset. The scan host: the init-time codes, the model Buffer and the Buffers
// beside it (readModel), the plan's check, the Inputs' mapping.
#include "model_packer.hpp"
#include "mss_regular_host.hpp"
#include "mss_scan_host.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace {

using namespace mss;
using namespace mss::regular;

RegularShape stringShape(int n, bool state) {
    RegularShape s;
    s.size[0] = n;
    s.borders[0] = s.borders[1] = Border::Fixed;
    s.physical = false; // per-step coefficients
    s.loops = 1;
    s.numEx = 1;
    s.numPk = 1;
    s.numInputs = 4;
    s.bufferSize = 64;
    s.state = state;
    return s;
}

// A string (Dim 1, n masses) or membrane (Dim 2, n x 3 masses) host made in memory of
// its own, parameters k, d, k2, dg as inputs 0..3.
template <int Dim> struct Rig {
    RegularHost<Dim> host;
    std::vector<char> memory;
    float params[4] = { 0.2f, 0.001f, 0.f, 0.0001f };
    float strike[64] = {};
    float exPos[2] = { 0.3f, 0.4f }, gate = 1.f, pkPos[2] = { 0.55f, 0.6f };

    bool make(int n, bool state) {
        Error err;
        RegularShape s = stringShape(n, state);
        if (Dim == 2) {
            s.size[1] = 3;
            s.borders[2] = s.borders[3] = Border::Fixed;
        }
        const std::size_t bytes = host.plan(s, err);
        if (bytes == 0)
            return false;
        memory.assign(bytes, 0);
        strike[0] = 1.f;
        return host.create(memory.data(), bytes, Isa::Sse2, 48000.0, [this](int i) { return params[i]; }, 0, err);
    }

    // nSamples of output (at most 64), the first block struck.
    void block(float* out, int nSamples, bool amplitude) {
        Signal p[4];
        for (int k = 0; k < 4; ++k)
            p[k] = { &params[k], 0 };
        const CoeffSignal c = host.coefficients.block(p, false, nSamples);
        Exciter& e = host.ex[0];
        e.signal = { strike, 1 };
        e.gate = { &gate, 0 };
        Pickup& q = host.pk[0];
        for (int k = 0; k < Dim; ++k) {
            e.pos[k] = { &exPos[k], 0 };
            q.pos[k] = { &pkPos[k], 0 };
        }
        q.out = out;
        host.process(nSamples, c, amplitude);
        for (float& v : strike)
            v = 0.f;
    }

    // mass m in the state's order (row by row)
    float position(int m) const {
        if constexpr (Dim == 1)
            return host.model->position(m);
        else
            return host.model->position(m % host.model->width(), m / host.model->width());
    }
};

TEST(RegularHost, PlanRefusesAHalfLoopedAxisAndCountsTheStateSums) {
    RegularHost<1> host;
    Error err;
    RegularShape s = stringShape(16, false);
    s.borders[0] = Border::Looped;
    EXPECT_EQ(host.plan(s, err), 0u);
    EXPECT_STREQ(err.text(), "a looped border must be looped at both ends of its axis");
    const std::size_t plain = host.plan(stringShape(16, false), err);
    const std::size_t state = host.plan(stringShape(16, true), err);
    ASSERT_GT(plain, 0u);
    EXPECT_EQ(state - plain, 2 * sizeof(double) * 16); // smoothed means, block sums

    RegularHost<2> membrane;
    RegularShape m = stringShape(4, false);
    m.size[1] = 5;
    m.borders[2] = Border::Open;
    m.borders[3] = Border::Looped;
    EXPECT_EQ(membrane.plan(m, err), 0u);
    m.borders[2] = Border::Looped;
    EXPECT_GT(membrane.plan(m, err), 0u);
    EXPECT_EQ(membrane.numMasses(), 20);
}

TEST(RegularHost, TooLittleMemoryIsRefused) {
    RegularHost<1> host;
    Error err;
    const std::size_t bytes = host.plan(stringShape(16, true), err);
    std::vector<char> small(bytes / 2);
    EXPECT_FALSE(host.create(small.data(), small.size(), Isa::Sse2, 48000.0, [](int) { return 0.f; }, 0, err));
    EXPECT_STREQ(err.text(), "internal error: memory layout");
}

// The amplitude's sums are taken inside the model's stepping loop: the block plays as the
// plain block (same samples, same state), and the sums are the squares of the positions
// a twin run one sample at a time goes through.
template <int Dim> void amplitudeBlockPlaysAsThePlainBlock() {
    Rig<Dim> a, plain, b;
    ASSERT_TRUE(a.make(16, true));
    ASSERT_TRUE(plain.make(16, true));
    ASSERT_TRUE(b.make(16, true));
    const int masses = a.host.numMasses();
    constexpr int n = 32;
    constexpr double rate = 48000.0;
    float outA[n], outPlain[n], outB[1];
    a.block(outA, n, true);
    plain.block(outPlain, n, false);
    // b: one sample at a time, its squared positions summed from the definition
    std::vector<double> sums(masses, 0.0);
    bool moved = false;
    for (int s = 0; s < n; ++s) {
        b.block(outB, 1, false);
        if (s == 0)
            for (float& v : b.strike)
                v = 0.f;
        EXPECT_EQ(outA[s], outB[0]) << "sample " << s;
        EXPECT_EQ(outA[s], outPlain[s]) << "sample " << s;
        moved = moved || outB[0] != 0.f;
        for (int m = 0; m < masses; ++m)
            sums[m] += double(b.position(m)) * double(b.position(m));
    }
    EXPECT_TRUE(moved);
    std::vector<float> state(masses * 2, -1.f);
    a.host.writeState(state.data(), 2, true, n, rate);
    const double smooth = 1.0 - std::exp(-double(n) / (double(kStateTime) * rate));
    int excited = 0;
    for (int m = 0; m < masses; ++m) {
        EXPECT_EQ(state[2 * m], b.position(m)) << m;
        EXPECT_EQ(state[2 * m], plain.position(m)) << m;
        EXPECT_NEAR(state[2 * m + 1], std::sqrt(sums[m] / n * smooth), 1e-6 * (1.0 + std::sqrt(sums[m] / n)))
            << m;
        excited += sums[m] > 0.0;
    }
    EXPECT_GT(excited, 1);
    // one channel: positions only; reset: at rest, the amplitude forgotten
    a.host.reset();
    std::vector<float> one(masses, -1.f);
    a.host.writeState(one.data(), 1, true, n, rate);
    for (float v : one) {
        EXPECT_EQ(v, 0.f);
    }
    a.host.writeState(state.data(), 2, true, n, rate);
    for (int m = 0; m < masses; ++m) {
        EXPECT_EQ(state[2 * m + 1], 0.f) << "smoothed amplitude after reset, mass " << m;
    }
}

TEST(RegularHost, AmplitudeBlockPlaysAsThePlainBlockAndWritesItsDefinition) {
    amplitudeBlockPlaysAsThePlainBlock<1>();
}

TEST(RegularHost, MembraneAmplitudeBlockPlaysAsThePlainBlockAndWritesItsDefinition) {
    amplitudeBlockPlaysAsThePlainBlock<2>();
}

TEST(RegularHost, RampsStartAtTheInputsFiniteValues) {
    RegularHost<1> host;
    Error err;
    RegularShape s = stringShape(8, false);
    s.numInputs = 6;
    const std::size_t bytes = host.plan(s, err);
    std::vector<char> memory(bytes);
    const float values[6] = { 0.1f, 0.f, 0.f, 0.f, std::nanf(""), 7.f };
    ASSERT_TRUE(host.create(memory.data(), bytes, Isa::Sse2, 48000.0, [&](int i) { return values[i]; }, 0, err));
    EXPECT_EQ(host.lastValues()[0], 0.1f);
    EXPECT_EQ(host.lastValues()[4], 0.f); // NaN: 0
    EXPECT_EQ(host.lastValues()[5], 7.f);
    EXPECT_EQ(host.coefficients.param(0), 0.1f);
}

// The inputs of an MSSString (the rtsafety tests' good declaration): 16 masses, loops 1,
// physical, fixed borders, one force exciter at 0.3, one position pickup at 0.7.
std::vector<float> stringInputs() { return { 16, 1, 0, 0, 0, 1, 1, -1, 220, 1, 0, 0, 0, 0.1f, 0.3f, 1, 0, 0.7f }; }

// readShape's verdict on inputs v: "" when accepted, else its message.
template <int Dim> std::string shapeVerdict(const std::vector<float>& v, RegularShape& s) {
    Error err;
    return readShape<Dim>([&](int i) { return v.at(std::size_t(i)); }, s, err) ? std::string() : err.text();
}

TEST(RegularHost, ReadShapeRefusesInTheUGensOrderWithItsMessages) {
    using L = InputLayout<1>;
    RegularShape s;
    ASSERT_EQ(shapeVerdict<1>(stringInputs(), s), "");
    EXPECT_EQ(s.size[0], 16);
    EXPECT_EQ(s.loops, 1);
    EXPECT_TRUE(s.physical);
    EXPECT_EQ(s.borders[0], Border::Fixed);
    EXPECT_EQ(s.borders[1], Border::Fixed);
    EXPECT_EQ(s.numEx, 1);
    EXPECT_EQ(s.numPk, 1);
    EXPECT_EQ(exciterInput<1>(0, 0), 12);
    EXPECT_EQ(pickupInput<1>(1, 0, 1), 17);
    EXPECT_EQ(pickupInput<2>(2, 1, 0), 15 + 2 * 5 + 3);
    auto with = [](std::initializer_list<std::pair<int, float>> changes) {
        std::vector<float> v = stringInputs();
        for (const auto& c : changes)
            v[std::size_t(c.first)] = c.second;
        return v;
    };
    EXPECT_EQ(shapeVerdict<1>(with({ { L::Size0, 2.5f } }), s), "numMasses must be an integer from 2 to 16777216 (got 2.5)");
    EXPECT_EQ(shapeVerdict<1>(with({ { L::Size0, 1.f } }), s), "numMasses must be an integer from 2 to 16777216 (got 1)");
    // loops before the mode, the mode before the borders: the first refusal is said
    EXPECT_EQ(shapeVerdict<1>(with({ { L::Loops, 2.5f }, { L::Mode, 2.f } }), s),
              "loops must be an integer from 1 to 1024 (got 2.5)");
    EXPECT_EQ(shapeVerdict<1>(with({ { L::Loops, 1025.f } }), s), "loops must be an integer from 1 to 1024 (got 1025)");
    EXPECT_EQ(shapeVerdict<1>(with({ { L::Mode, 2.f }, { L::Border0, 3.f } }), s),
              "mode must be 0 (physical units) or 1 (per-step coefficients)");
    EXPECT_EQ(shapeVerdict<1>(with({ { L::Border0, 3.f } }), s), "a border must be 0 (fixed), 1 (open) or 2 (looped)");
    EXPECT_EQ(shapeVerdict<1>(with({ { L::Border0, 2.f } }), s), "a looped border must be looped at both ends of its axis");
    EXPECT_EQ(shapeVerdict<1>(with({ { L::NumEx, 65.f } }), s), "numExciters must be an integer from 0 to 64 (got 65)");
    EXPECT_EQ(shapeVerdict<1>(with({ { L::NumPk, 0.f } }), s), "numPickups must be an integer from 1 to 512 (got 0)");
    EXPECT_EQ(shapeVerdict<1>(with({ { 12, 2.f } }), s), "an exciter type must be 0 (force) or 1 (position)");
    EXPECT_EQ(shapeVerdict<1>(with({ { 16, 0.5f } }), s), "a pickup type must be 0 (position) or 1 (velocity)");
    // no exciter: the pickup's type is the first input after the fixed ones
    std::vector<float> bare = with({ { L::NumEx, 0.f } });
    bare.erase(bare.begin() + 12, bare.begin() + 16);
    EXPECT_EQ(shapeVerdict<1>(bare, s), "");
    bare[12] = 3.f;
    EXPECT_EQ(shapeVerdict<1>(bare, s), "a pickup type must be 0 (position) or 1 (velocity)");
    // a membrane: its width and height, and the masses in all
    std::vector<float> m = { 6, 5, 1, 1, 0, 0, 0, 0, 0, 1, -1, 220, 1, 0, 0, 0.f, 0.4f, 0.3f };
    ASSERT_EQ(shapeVerdict<2>(m, s), "");
    EXPECT_EQ(s.size[0], 6);
    EXPECT_EQ(s.size[1], 5);
    EXPECT_FALSE(s.physical);
    EXPECT_EQ(s.numEx, 0);
    m[1] = 0.5f;
    EXPECT_EQ(shapeVerdict<2>(m, s), "height must be an integer from 2 to 16777216 (got 0.5)");
    m[0] = m[1] = 5000.f;
    EXPECT_EQ(shapeVerdict<2>(m, s), "25000000 masses is more than any real-time memory can hold");
}

// ---- scan ----

using namespace mss::scan;

struct Codes {
    float in[FirstScanner + 2 * kScannerInputs] = {};
    float operator()(int i) const { return in[i]; }
};

TEST(ScanHost, CodesAreReadOrRefusedWithTheirName) {
    Codes v;
    Config c;
    ScannerSpec specs[2];
    Format fmt = Format::Plain;
    Error err;
    v.in[InterpIn] = 2.f;
    EXPECT_FALSE(readCodes(v, 0, true, c, specs, fmt, err));
    EXPECT_STREQ(err.text(), "interp must be 0 (linear) or 1 (cubic)");
    v.in[InterpIn] = 0.f;
    v.in[ExciteType] = 0.5f;
    EXPECT_FALSE(readCodes(v, 0, true, c, specs, fmt, err));
    EXPECT_STREQ(err.text(), "exciteType must be 0 (hammer) or 1 (pluck)");
    v.in[ExciteType] = 1.f;
    EXPECT_FALSE(readCodes(v, 0, false, c, specs, fmt, err));
    EXPECT_STREQ(err.text(), "MSSShapeWriter needs a Buffer to write into");
    v.in[ShapeFormat] = 3.f;
    EXPECT_FALSE(readCodes(v, 0, true, c, specs, fmt, err));
    v.in[ShapeFormat] = 1.f;
    v.in[ShapeQuantity] = 2.f;
    v.in[ShapeTable] = 1.f;
    const int second = FirstScanner + kScannerInputs;
    v.in[second] = 4.f; // no fifth quantity
    EXPECT_FALSE(readCodes(v, 2, true, c, specs, fmt, err));
    EXPECT_STREQ(err.text(), "scanner 1: quantity, table or read out of range");
    v.in[second] = 3.f;
    v.in[second + 1] = 2.f;
    v.in[second + 2] = 1.f;
    ASSERT_TRUE(readCodes(v, 2, true, c, specs, fmt, err)) << err.text();
    EXPECT_EQ(c.interp, Interp::Linear);
    EXPECT_EQ(c.excite, Excite::Pluck);
    EXPECT_EQ(fmt, Format::Wavetable);
    EXPECT_EQ(c.writerKind, tableKind(scan::Quantity::Acc, scan::Table::Ordered));
    EXPECT_EQ(c.numScanners, 2);
    EXPECT_EQ(c.scanners, specs);
    EXPECT_EQ(specs[0].quantity, scan::Quantity::Pos);
    EXPECT_EQ(specs[1].quantity, scan::Quantity::Length);
    EXPECT_EQ(specs[1].table, scan::Table::Spectrum);
    EXPECT_EQ(specs[1].read, Read::BackForth);
}

TEST(ScanHost, ReadModelChecksTheModelBufferAndTheBuffersBesideIt) {
    mss_test::Packer p;
    p.inlets = 0;
    p.outlets = 1;
    for (int i = 0; i < 6; ++i)
        p.mass(1.f, { float(i) }, {}, {}, 0.f, 0.f);
    for (int i = 0; i < 5; ++i)
        p.links.push_back({ float(i), float(i + 1), 0.1f, 0.f, 0.f, 0.f });
    const std::vector<float> model = p.pack();
    p.dim = 2;
    p.masses.clear();
    for (int i = 0; i < 6; ++i)
        p.mass(1.f, { float(i), 0.f }, {}, {}, 0.f, 0.f);
    const std::vector<float> model2 = p.pack();
    const std::vector<float> zeros(64, 0.f);
    const ScanBuffers good { 3, true, model.data(), long(model.size()), false, 4, false, -1, 0 };
    auto verdict = [](ScanBuffers b, Config& c) {
        Error err;
        return readModel(b, c, err) ? std::string() : std::string(err.text());
    };
    Config c;
    ASSERT_EQ(verdict(good, c), "");
    EXPECT_EQ(c.counts.masses, 6);
    EXPECT_EQ(c.counts.links, 5);
    EXPECT_EQ(c.massPoints, 0);
    ScanBuffers b = good;
    b.found = false;
    EXPECT_EQ(verdict(b, c), "model buffer 3 does not exist");
    b = good;
    b.data = nullptr;
    EXPECT_EQ(verdict(b, c), "model buffer 3 is not allocated");
    b = good;
    b.data = zeros.data();
    b.samples = long(zeros.size());
    EXPECT_EQ(verdict(b, c).rfind("buffer 3: ", 0), 0u) << verdict(b, c);
    b = good;
    b.shapeIsModel = true;
    EXPECT_EQ(verdict(b, c), "shapeBuf 4 is the model Buffer itself (the shape would overwrite the model); give it a "
                             "Buffer of its own");
    b = good;
    b.data = model2.data();
    b.samples = long(model2.size());
    EXPECT_EQ(verdict(b, c), "buffer 3 holds a 2D model; scanning reads 1D models");
    b = good;
    b.trajectory = true;
    b.trajectoryBuf = 5;
    b.trajectoryFrames = 1;
    EXPECT_EQ(verdict(b, c), "trajectory buffer 5 does not exist or holds fewer than 2 frames");
    b.trajectoryFrames = 0;
    EXPECT_EQ(verdict(b, c), "trajectory buffer 5 does not exist or holds fewer than 2 frames");
    b.trajectoryFrames = 9;
    Config t;
    ASSERT_EQ(verdict(b, t), "");
    EXPECT_EQ(t.massPoints, 9);
    EXPECT_EQ(t.linkPoints, 9);
}

TEST(ScanHost, PlanChecksTheConfigAndLaysOutTheScanner) {
    ScanHost host;
    Config c;
    ScannerSpec spec[1];
    c.numScanners = 1;
    c.scanners = spec;
    c.counts.masses = 1;
    Error err;
    EXPECT_FALSE(host.plan(c, 64, err));
    EXPECT_STREQ(err.text(), "the model has 1 masses; scanning needs at least 2");
    c.counts.masses = 8;
    c.counts.links = 7;
    ASSERT_TRUE(host.plan(c, 64, err)) << err.text();
    EXPECT_GE(host.bytes(), Scanner::bytesNeeded(c));
    std::vector<char> memory(host.bytes());
    ASSERT_TRUE(host.create(memory.data(), memory.size(), c));
    ASSERT_NE(host.scan, nullptr);
    EXPECT_EQ(host.rampOf(0) + 64, host.lastValues());
    ScanHost small;
    ASSERT_TRUE(small.plan(c, 64, err));
    std::vector<char> half(small.bytes() / 2);
    EXPECT_FALSE(small.create(half.data(), half.size(), c));
}

TEST(ScanHost, InputsMapTheUGensSignalsInOrder) {
    ScanHost host;
    float values[FirstScanner];
    for (int k = 0; k < FirstScanner; ++k)
        values[k] = float(k);
    const Inputs in = host.inputs([&](int k) { return Signal { &values[k], 0 }; });
    EXPECT_EQ(*in.updateRate.data, float(UpdateRate));
    EXPECT_EQ(*in.trig.data, float(Trig));
    EXPECT_EQ(*in.excitePos.data, float(ExcitePos));
    EXPECT_EQ(*in.exciteWidth.data, float(ExciteWidth));
    EXPECT_EQ(*in.exciteAmp.data, float(ExciteAmp));
    EXPECT_EQ(*in.force.data, float(Force));
    EXPECT_EQ(*in.forcePos.data, float(ForcePos));
    EXPECT_EQ(*in.forceWidth.data, float(ForceWidth));
    EXPECT_EQ(*in.stiff.data, float(Stiff));
    EXPECT_EQ(*in.damp.data, float(Damp));
    EXPECT_EQ(*in.mass.data, float(Mass));
    EXPECT_EQ(*in.centre.data, float(Centre));
    EXPECT_EQ(UpdateRate, 10);
    EXPECT_EQ(FirstScanner, 22);
}

} // namespace
