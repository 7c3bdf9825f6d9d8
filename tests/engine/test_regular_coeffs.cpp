// regular::CoeffBlock (mss_regular_coeffs.hpp): the per-sample link coefficients MSSString
// and MSSMembrane step with. Per-step parameters pass through (audio rate sample by
// sample; control rate ramped linearly to the block's last value, ending exactly on it);
// a non-finite value is ignored; in the physical mode the coefficients are the Tuner's
// for the block's last values, at the block's inharmonicity.
#include "mss_regular_coeffs.hpp"
#include "mss_string.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

using namespace mss;
using namespace mss::regular;

namespace {

constexpr int kBlock = 4;

struct Params {
    float v[4][kBlock];
    Signal sig[4];
    Params(float k, float d, float k2, float dg, int stride) {
        const float x[4] = { k, d, k2, dg };
        for (int p = 0; p < 4; ++p) {
            for (int s = 0; s < kBlock; ++s)
                v[p][s] = x[p];
            sig[p] = { v[p], stride };
        }
    }
};

} // namespace

TEST(RegularCoeffs, PerStepControlRateRampsToTheBlocksValue) {
    std::vector<StepCoeffs> storage(kBlock + 1);
    CoeffBlock cb;
    cb.init(storage.data(), nullptr, { 0.1f, 0.01f, 0.f, 0.f });
    Params same(0.1f, 0.01f, 0.f, 0.f, 0);
    CoeffSignal c = cb.block(same.sig, false, kBlock);
    EXPECT_EQ(c.stride, 0); // unchanged: held
    EXPECT_EQ(c.data[0].k, 0.1f);
    EXPECT_EQ(c.data[0].d, 0.01f);
    Params next(0.5f, 0.03f, 0.2f, 0.4f, 0);
    c = cb.block(next.sig, false, kBlock);
    ASSERT_EQ(c.stride, 1);
    for (int s = 0; s < kBlock - 1; ++s) {
        const float t = float(s + 1) / float(kBlock);
        EXPECT_FLOAT_EQ(c.data[s].k, 0.1f + 0.4f * t) << s;
        EXPECT_FLOAT_EQ(c.data[s].d, 0.01f + 0.02f * t) << s;
        EXPECT_FLOAT_EQ(c.data[s].k2, 0.2f * t) << s;
        EXPECT_FLOAT_EQ(c.data[s].dg, 0.4f * t) << s;
    }
    EXPECT_EQ(c.data[kBlock - 1].k, 0.5f); // exactly on the value at the block's end
    EXPECT_EQ(c.data[kBlock - 1].dg, 0.4f);
}

TEST(RegularCoeffs, NonFiniteValuesHoldTheLastFiniteOne) {
    std::vector<StepCoeffs> storage(kBlock + 1);
    CoeffBlock cb;
    cb.init(storage.data(), nullptr, { 0.2f, 0.f, 0.f, 0.f });
    Params bad(std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), 0.f, 0.f, 0);
    CoeffSignal c = cb.block(bad.sig, false, kBlock);
    EXPECT_EQ(c.stride, 0);
    EXPECT_EQ(c.data[0].k, 0.2f);
    EXPECT_EQ(c.data[0].d, 0.f);
    EXPECT_EQ(cb.param(0), 0.2f);
    // audio rate: sample by sample, a NaN sample takes the previous finite value
    Params audio(0.3f, 0.f, 0.f, 0.f, 1);
    audio.v[0][1] = 0.6f;
    audio.v[0][2] = std::numeric_limits<float>::quiet_NaN();
    c = cb.block(audio.sig, true, kBlock);
    ASSERT_EQ(c.stride, 1);
    EXPECT_EQ(c.data[0].k, 0.3f);
    EXPECT_EQ(c.data[1].k, 0.6f);
    EXPECT_EQ(c.data[2].k, 0.6f);
    EXPECT_EQ(c.data[3].k, 0.3f);
    EXPECT_EQ(cb.param(0), 0.3f);
}

TEST(RegularCoeffs, PhysicalModeIsTheTunersCoefficientsAtTheBlocksEnd) {
    const double rate = 48000.0;
    std::vector<char> mem(StringModel::bytesNeeded(16));
    StringModel model;
    ASSERT_TRUE(model.init(mem.data(), mem.size(), 16, Border::Fixed, Border::Fixed));
    Axis a = model.axis();
    std::vector<char> tmem(Tuner::bytesNeeded(&a, 1)), rmem(Tuner::bytesNeeded(&a, 1));
    Tuner tuner, reference;
    ASSERT_TRUE(tuner.init(tmem.data(), tmem.size(), &a, 1, rate));
    ASSERT_TRUE(reference.init(rmem.data(), rmem.size(), &a, 1, rate));
    std::vector<StepCoeffs> storage(kBlock + 1);
    CoeffBlock cb;
    cb.init(storage.data(), &tuner, { 220.f, 1.f, 0.f, 0.5f });
    Params p(330.f, 0.8f, 0.001f, 0.3f, 0);
    const CoeffSignal c = cb.block(p.sig, false, kBlock);
    reference.setInharm(double(0.001f));
    const StepCoeffs want = reference.coeffs(330.0, double(0.8f), double(0.3f));
    ASSERT_EQ(c.stride, 1);
    EXPECT_EQ(c.data[kBlock - 1].k, want.k);
    EXPECT_EQ(c.data[kBlock - 1].d, want.d);
    EXPECT_EQ(c.data[kBlock - 1].k2, want.k2);
    EXPECT_EQ(c.data[kBlock - 1].dg, want.dg);
}

// A T60 of +inf in the physical mode is undamped (the help's word), at the start, held
// or at audio rate: no link or ground damping, the Tuner's coefficients for t60 = inf.
// It used to be ignored as non-finite, so that a string started with t60 inf played the
// clamp of the "last finite" value 0: T60 1 ms. NaN (and -inf) stay ignored.
TEST(RegularCoeffs, InfiniteT60IsUndampedNaNIsIgnored) {
    const double rate = 48000.0;
    const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
    std::vector<char> mem(StringModel::bytesNeeded(32));
    StringModel model;
    ASSERT_TRUE(model.init(mem.data(), mem.size(), 32, Border::Fixed, Border::Fixed));
    Axis a = model.axis();
    std::vector<char> tmem(Tuner::bytesNeeded(&a, 1)), rmem(Tuner::bytesNeeded(&a, 1));
    Tuner tuner, reference;
    ASSERT_TRUE(tuner.init(tmem.data(), tmem.size(), &a, 1, rate));
    ASSERT_TRUE(reference.init(rmem.data(), rmem.size(), &a, 1, rate));
    reference.setInharm(0.0);
    const StepCoeffs undamped = reference.coeffs(220.0, double(inf), 0.5);
    ASSERT_EQ(undamped.d, 0.f);
    ASSERT_EQ(undamped.dg, 0.f);
    ASSERT_GT(undamped.k, 0.f);
    std::vector<StepCoeffs> storage(kBlock + 1);
    CoeffBlock cb;
    cb.init(storage.data(), &tuner, { 220.f, inf, 0.f, 0.5f }); // started undamped
    Params held(220.f, inf, 0.f, 0.5f, 0);
    CoeffSignal c = cb.block(held.sig, false, kBlock);
    EXPECT_EQ(c.stride, 0);
    EXPECT_EQ(c.data[0].k, undamped.k);
    EXPECT_EQ(c.data[0].d, 0.f);
    EXPECT_EQ(c.data[0].dg, 0.f);
    EXPECT_FALSE(cb.param(1) < 1e30f);
    // to a finite T60 and back to inf: damped, then undamped again
    const StepCoeffs damped = reference.coeffs(220.0, 1.0, 0.5);
    ASSERT_GT(damped.d + damped.dg, 0.f);
    Params one(220.f, 1.f, 0.f, 0.5f, 0);
    c = cb.block(one.sig, false, kBlock);
    EXPECT_EQ(c.data[kBlock - 1].d, damped.d);
    EXPECT_EQ(c.data[kBlock - 1].dg, damped.dg);
    c = cb.block(held.sig, false, kBlock);
    EXPECT_EQ(c.data[kBlock - 1].d, 0.f);
    EXPECT_EQ(c.data[kBlock - 1].dg, 0.f);
    // NaN and -inf: ignored, the undamped value holds
    Params bad(220.f, nan, 0.f, 0.5f, 0), negInf(220.f, -inf, 0.f, 0.5f, 0);
    c = cb.block(bad.sig, false, kBlock);
    EXPECT_EQ(c.data[0].d, 0.f);
    EXPECT_EQ(c.data[0].dg, 0.f);
    c = cb.block(negInf.sig, false, kBlock);
    EXPECT_EQ(c.data[0].d, 0.f);
    EXPECT_EQ(c.data[0].dg, 0.f);
    // audio rate: an inf sample is undamped, a NaN one holds the previous sample's
    Params audio(220.f, 1.f, 0.f, 0.5f, 1);
    audio.v[1][1] = inf;
    audio.v[1][2] = nan;
    c = cb.block(audio.sig, true, kBlock);
    ASSERT_EQ(c.stride, 1);
    EXPECT_EQ(c.data[0].d, damped.d);
    EXPECT_EQ(c.data[1].d, 0.f);
    EXPECT_EQ(c.data[1].dg, 0.f);
    EXPECT_EQ(c.data[2].d, 0.f);
    EXPECT_EQ(c.data[2].dg, 0.f);
    EXPECT_EQ(c.data[3].d, damped.d);
    // the per-step mode: an inf d is ignored as before (no Tuner)
    CoeffBlock ps;
    ps.init(storage.data(), nullptr, { 0.2f, inf, 0.f, 0.f });
    EXPECT_EQ(ps.param(1), 0.f);
    EXPECT_EQ(CoeffBlock::input(true, 1, inf), kUndampedT60);
    EXPECT_EQ(CoeffBlock::input(false, 1, inf), inf);
    EXPECT_TRUE(std::isnan(CoeffBlock::input(true, 1, nan)));
}
