// mss_instance.hpp: a model Buffer parsed once, and the instance (network, readout,
// solver, scratch) sized by one counting carve, against a Network loaded directly.
#include "mss_instance.hpp"
#include "model_packer.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace {

using mss_test::Packer;

// A 1D chain of n mobile masses between two fixed ones, struck at mass 1, one output.
Packer chain(int n, float K) {
    Packer p;
    p.dim = 1;
    p.inlets = 0;
    p.outlets = 1;
    p.mass(0.f, { 0.f }, { 0.f }, { 0.f }, 0.f, 0.f);
    for (int i = 0; i < n; ++i)
        p.mass(1.f, { float(i + 1) }, { i == 0 ? 0.3f : 0.f }, { 0.f }, 0.f, 0.f);
    p.mass(0.f, { float(n + 1) }, { 0.f }, { 0.f }, 0.f, 0.f);
    for (int i = 0; i <= n; ++i)
        p.links.push_back({ float(i), float(i + 1), K, 0.01f, 1.f, 1.f });
    p.outs.push_back({ 0.f, 0.f, 0.f, 1.f, 1.f });
    return p;
}

template <typename Real> struct Held {
    std::vector<char> memory;
    mss::ModelInstance<1>* inst = nullptr;
    mss::ModelInstance<1>::Layout layout;

    bool make(const std::vector<float>& buf, int extraMasses = 0) {
        mss::ParsedModel m;
        mss::Error err;
        EXPECT_EQ(mss::parseModel(buf.data(), long(buf.size()), 1, 1, m, err), mss::Parsed::Ok) << err.text();
        layout.cap = m.header.counts;
        layout.cap.masses += extraMasses;
        layout.readout = m.readout;
        layout.signals = 0;
        layout.scratchFloats = 16;
        const bool dbl = sizeof(Real) == sizeof(double);
        memory.assign(mss::instanceBytes<1>(dbl, layout), 0);
        // too little memory: refused, never a partial instance
        EXPECT_EQ(mss::createInstance<1>(dbl, memory.data(), memory.size() / 2, layout), nullptr);
        inst = mss::createInstance<1>(dbl, memory.data(), memory.size(), layout);
        if (!inst)
            return false;
        EXPECT_EQ(inst->isDouble(), dbl);
        mss::Attach a;
        mss::Error ierr;
        return inst->load(m, 0, 1, err, a, ierr);
    }
};

template <typename Real> void sameAsNetwork() {
    Packer p = chain(5, 0.2f);
    if (sizeof(Real) == sizeof(double))
        p.precision = 64.f;
    const std::vector<float> buf = p.pack();
    Held<Real> held;
    ASSERT_TRUE(held.make(buf));

    // the same model straight into a Network of the same state type
    mss::ModelHeader h;
    mss::Error err;
    ASSERT_TRUE(mss::readHeader(buf.data(), long(buf.size()), h, err));
    std::vector<char> netMemory(mss::Network<1, Real>::bytesNeeded(h.counts));
    mss::Network<1, Real> net;
    ASSERT_TRUE(net.init(netMemory.data(), netMemory.size(), h.counts));
    ASSERT_TRUE(mss::loadModel(buf.data(), long(buf.size()), 0, 1, net, err)) << err.text();

    constexpr int kBlock = 64;
    float a[kBlock], b[kBlock];
    float* outA[1] = { a };
    float* outB[1] = { b };
    bool moved = false;
    for (int block = 0; block < 8; ++block) {
        ASSERT_TRUE(held.inst->process(0, 0, outA, 1, kBlock, 1));
        net.process(nullptr, nullptr, 0, outB, 1, kBlock, 1);
        for (int s = 0; s < kBlock; ++s) {
            ASSERT_EQ(a[s], b[s]) << "block " << block << " sample " << s;
        }
        moved = moved || a[kBlock - 1] != 1.f;
    }
    EXPECT_TRUE(moved) << "the struck mass should move";
}

TEST(Instance, FloatStepsAsItsNetwork) { sameAsNetwork<float>(); }
TEST(Instance, DoubleStepsAsItsNetwork) { sameAsNetwork<double>(); }

TEST(Instance, ParseRefusesWhatIsNoModel) {
    std::vector<float> zeros(64, 0.f);
    mss::ParsedModel m;
    mss::Error err;
    EXPECT_EQ(mss::parseModel(zeros.data(), long(zeros.size()), 1, 1, m, err), mss::Parsed::NoModel);
    EXPECT_EQ(mss::parseModel(nullptr, 0, 1, 1, m, err), mss::Parsed::NoModel);
    // a readout record of an unknown type: a model, with a bad readout
    Packer p = chain(2, 0.1f);
    p.readout = { 9.f, 2.f };
    const std::vector<float> buf = p.pack();
    EXPECT_EQ(mss::parseModel(buf.data(), long(buf.size()), 1, 1, m, err), mss::Parsed::BadReadout);
    // another dimension: parsed (the UGen says which), its readout not measured
    EXPECT_EQ(mss::parseModel(buf.data(), long(buf.size()), 2, 1, m, err), mss::Parsed::Ok);
}

// A model larger than the instance's capacity is refused before anything is replaced:
// the playing model steps on as if nothing had been asked.
TEST(Instance, LoadThatDoesNotFitLeavesTheModel) {
    const std::vector<float> small = chain(3, 0.2f).pack();
    const std::vector<float> large = chain(9, 0.2f).pack();
    Held<float> held, twin;
    ASSERT_TRUE(held.make(small, 2));
    ASSERT_TRUE(twin.make(small, 2));
    mss::ParsedModel m;
    mss::Error err;
    ASSERT_EQ(mss::parseModel(large.data(), long(large.size()), 1, 1, m, err), mss::Parsed::Ok);
    EXPECT_FALSE(held.inst->fits(m, 1, err));
    mss::Attach a;
    mss::Error ierr;
    EXPECT_FALSE(held.inst->load(m, 0, 1, err, a, ierr));
    EXPECT_NE(std::string(err.text()).find("exceed its capacity"), std::string::npos) << err.text();
    float x[32], y[32];
    float* ox[1] = { x };
    float* oy[1] = { y };
    held.inst->process(0, 0, ox, 1, 32, 1);
    twin.inst->process(0, 0, oy, 1, 32, 1);
    for (int s = 0; s < 32; ++s) {
        ASSERT_EQ(x[s], y[s]);
    }
}

} // namespace
