// The masses' update and DEnv velocity damping per instruction set (mss_masskernel.hpp,
// issue 16) against the scalar path (linkkernel::Kernel::Scalar: the mass update inlined
// in the network, DEnv one mass at a time): random networks in 1D, 2D and 3D, float and
// double, masses pushed past the bounds and resting on them, fixed masses (invM 0), DEnv
// on some masses and not others, masses at rest (|v| = 0) and masses whose |v|^2
// underflows to 0, large and tiny forces; every variant must give the scalar path's state
// bit for bit after every step. And pmpd's formulas on single masses (analytic values).
#include "mss_network.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

namespace {

using mss::linkkernel::Kernel;

template <int Dim, typename Real> struct Net {
    std::vector<char> memory;
    mss::Network<Dim, Real> net;
    Net(int masses, int links, Kernel k) {
        mss::Capacity cap;
        cap.masses = masses;
        cap.links = links;
        memory.resize(mss::Network<Dim, Real>::bytesNeeded(cap));
        EXPECT_TRUE(net.init(memory.data(), memory.size(), cap));
        net.setLinkKernel(k);
    }
};

// positions, velocities and force accumulators, bit for bit
template <int Dim, typename Real> bool sameState(const mss::Network<Dim, Real>& p, const mss::Network<Dim, Real>& q) {
    for (int k = 0; k < Dim; ++k)
        for (int m = 0; m < p.numMasses(); ++m) {
            Real a[3] = { p.position(k, m), p.velocity(k, m), p.force(k, m) };
            Real b[3] = { q.position(k, m), q.velocity(k, m), q.force(k, m) };
            if (std::memcmp(a, b, sizeof a) != 0)
                return false;
        }
    return true;
}

// Random masses (every 7th fixed), DEnv on about half of them (2D/3D; 1D has none without
// mass extras), DEnvOffset on some, a few links, bounds inside the start's spread.
template <int Dim, typename Real> void build(mss::Network<Dim, Real>& net, std::uint32_t seed, int masses) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> pos(-3.f, 3.f), mass(0.25f, 4.f), u(0.f, 1.f);
    for (int m = 0; m < masses; ++m) {
        float x[3] = { pos(rng), pos(rng), pos(rng) };
        const float M = m % 7 == 3 ? 0.f : mass(rng);
        const float dEnv = Dim > 1 && rng() % 2 ? 0.02f * u(rng) : 0.f;
        const float dOff = rng() % 3 == 0 ? 0.05f * u(rng) : 0.f;
        net.addMass(M, x, dEnv, dOff);
    }
    for (int j = 0; j < masses && masses > 1; ++j) {
        const int a = int(rng() % unsigned(masses)), b = int(rng() % unsigned(masses));
        net.addLink(a, b, 0.05f * u(rng), 0.01f * u(rng), u(rng), net.currentLength(a, b));
    }
    for (int k = 0; k < Dim; ++k) { // some masses start past them, others are pushed there
        net.setMin(k, -2.f - 0.5f * float(k));
        net.setMax(k, 1.5f + 0.25f * float(k));
    }
}

// Between steps: forces from tiny to large (1e-30 .. 1e6: finite, no NaN), velocities set
// to 0 (at rest: DEnv's |v| = 0), to values whose square underflows (|v|^2 = 0 with v !=
// 0), and positions put exactly on a bound; the same on every copy.
template <int Dim, typename Real> void perturb(mss::Network<Dim, Real>& net, std::mt19937& rng) {
    const int n = net.numMasses();
    std::uniform_real_distribution<float> u(-1.f, 1.f);
    static const float kScale[] = { 1e-30f, 1e-6f, 0.01f, 0.3f, 5.f, 1e6f };
    for (int j = 0; j < 1 + n / 4; ++j) {
        const int m = int(rng() % unsigned(n)), k = int(rng() % unsigned(Dim));
        switch (rng() % 8) {
        case 0:
        case 1:
        case 2: net.addForce(k, m, u(rng) * kScale[rng() % 6]); break;
        case 3:
            for (int c = 0; c < Dim; ++c)
                net.setVelocity(c, m, 0.f);
            break;
        case 4:
            for (int c = 0; c < Dim; ++c)
                net.setVelocity(c, m, 1e-25f * u(rng)); // float: |v|^2 underflows to 0
            break;
        case 5: net.setPosition(k, m, rng() % 2 ? 1.5f + 0.25f * float(k) : -2.f - 0.5f * float(k)); break;
        case 6: net.setVelocity(k, m, 4.f * u(rng)); break; // out past a bound at the next step
        default: break;
        }
    }
}

template <int Dim, typename Real> void compareWithScalar(Kernel k) {
    // mass counts around the vector widths (4 and 8 floats, 2 and 4 doubles) and their tails
    for (int masses : { 1, 3, 8, 13, 61, 203 }) {
        const std::uint32_t seed = 1000u * unsigned(masses) + unsigned(Dim);
        Net<Dim, Real> ref(masses, masses, Kernel::Scalar), net(masses, masses, k);
        build(ref.net, seed, masses);
        build(net.net, seed, masses);
        ASSERT_EQ(ref.net.linkKernel(), Kernel::Scalar);
        ASSERT_EQ(net.net.linkKernel(), k);
        static const float kZero = 0.f;
        mss::Signal silence { &kZero, 0 };
        std::mt19937 rp(seed + 1), rq(seed + 1);
        int atBound = 0, moving = 0;
        for (int step = 0; step < 1500; ++step) {
            if (step % 3 == 0) {
                perturb(ref.net, rp);
                perturb(net.net, rq);
            }
            if (step == 700) // the Verlet scheme's kicks and DEnv (Damping::Velocity) too
                for (auto* n : { &ref.net, &net.net })
                    n->setScheme(mss::Scheme::Verlet, 2);
            if (step == 1100) // back to pmpd's step
                for (auto* n : { &ref.net, &net.net })
                    n->setScheme(mss::Scheme::Pmpd, 1);
            ref.net.process(&silence, nullptr, 0, nullptr, 0, 1, 1);
            net.net.process(&silence, nullptr, 0, nullptr, 0, 1, 1);
            ASSERT_TRUE(sameState(ref.net, net.net))
                << "kernel " << int(k) << ", " << masses << " masses: differs from the scalar path at step " << step;
            for (int m = 0; m < masses; ++m) {
                atBound += ref.net.position(0, m) == Real(-2.f) || ref.net.position(0, m) == Real(1.5f);
                moving += ref.net.velocity(0, m) != 0;
            }
        }
        for (int c = 0; c < Dim; ++c)
            for (int m = 0; m < masses; ++m)
                ASSERT_TRUE(std::isfinite(double(ref.net.position(c, m))));
        EXPECT_GT(atBound, 0) << masses << " masses: none reached a bound"; // the clamps were exercised
        EXPECT_GT(moving, 0);
    }
}

template <typename T> class MassKernel : public ::testing::Test {};
template <int D, typename R> struct Case {
    static constexpr int kDim = D;
    using Real = R;
};
using Cases = ::testing::Types<Case<1, float>, Case<2, float>, Case<3, float>, Case<1, double>, Case<2, double>,
                               Case<3, double>>;
TYPED_TEST_SUITE(MassKernel, Cases);

TYPED_TEST(MassKernel, Sse2MatchesScalarPath) {
    compareWithScalar<TypeParam::kDim, typename TypeParam::Real>(Kernel::Sse2);
}

TYPED_TEST(MassKernel, Avx2MatchesScalarPath) {
    if (!mss::linkkernel::supported(Kernel::Avx2))
        GTEST_SKIP() << "no AVX2 on this CPU";
    compareWithScalar<TypeParam::kDim, typename TypeParam::Real>(Kernel::Avx2);
}

// The scalar path and every instruction set this CPU runs.
std::vector<Kernel> kernelsHere() {
    std::vector<Kernel> kernels = { Kernel::Scalar, Kernel::Sse2 };
    if (mss::linkkernel::supported(Kernel::Avx2))
        kernels.push_back(Kernel::Avx2);
    return kernels;
}

// pmpd's mass update on one mass, every kernel: v += F/M, x += v, and past a bound the
// mass stops on it, its velocity what it really moved; a fixed mass does not move.
TEST(MassKernel, PmpdUpdateAndBoundsOnOneMass) {
    static const float kZero = 0.f;
    mss::Signal silence { &kZero, 0 };
    for (Kernel k : kernelsHere()) {
        Net<2, float> n(2, 0, k);
        const float x0[2] = { 1.25f, 0.f }, x1[2] = { 0.5f, 0.5f };
        n.net.addMass(2.f, x0);
        n.net.addMass(0.f, x1); // fixed
        n.net.setMax(0, 2.f);
        n.net.setVelocity(0, 0, 0.5f);
        n.net.addForce(0, 0, 1.f);  // v = 0.5 + 1/2 = 1, x = 2.25 past 2: x = 2, v = 1 - 0.25
        n.net.addForce(1, 0, -1.f); // v = -0.5, x = -0.5
        n.net.addForce(0, 1, 3.f);
        n.net.process(&silence, nullptr, 0, nullptr, 0, 1, 1);
        EXPECT_EQ(n.net.position(0, 0), 2.f) << int(k);
        EXPECT_EQ(n.net.velocity(0, 0), 0.75f) << int(k);
        EXPECT_EQ(n.net.position(1, 0), -0.5f) << int(k);
        EXPECT_EQ(n.net.velocity(1, 0), -0.5f) << int(k);
        EXPECT_EQ(n.net.position(0, 1), 0.5f) << int(k);
        EXPECT_EQ(n.net.velocity(0, 1), 0.f) << int(k);
        EXPECT_EQ(n.net.force(0, 0), 0.f) << int(k);
    }
}

// pmpd2d's DEnv on one mass: f += -(|v| - Doff) DEnv v/|v|; v = (3, 4), |v| = 5, DEnv
// 0.125, Doff 1: F = -0.5 along v, (-0.3, -0.4); M = 1, so v = (2.7, 3.6) after the step.
// A mass at rest, and a mass with DEnv 0, are untouched.
TEST(MassKernel, DEnvOnOneMass) {
    static const float kZero = 0.f;
    mss::Signal silence { &kZero, 0 };
    for (Kernel k : kernelsHere()) {
        Net<2, double> n(3, 0, k);
        const float x[2] = { 0.f, 0.f };
        n.net.addMass(1.f, x, 0.125f, 1.f);
        n.net.addMass(1.f, x, 0.125f, 1.f); // at rest
        n.net.addMass(1.f, x, 0.f, 1.f);    // no DEnv
        n.net.setVelocity(0, 0, 3.f);
        n.net.setVelocity(1, 0, 4.f);
        n.net.setVelocity(0, 2, 3.f);
        n.net.process(&silence, nullptr, 0, nullptr, 0, 1, 1);
        EXPECT_NEAR(n.net.velocity(0, 0), 2.7, 1e-15) << int(k);
        EXPECT_NEAR(n.net.velocity(1, 0), 3.6, 1e-15) << int(k);
        EXPECT_EQ(n.net.velocity(0, 1), 0.0) << int(k);
        EXPECT_EQ(n.net.velocity(1, 1), 0.0) << int(k);
        EXPECT_EQ(n.net.velocity(0, 2), 3.0) << int(k);
        EXPECT_EQ(n.net.position(0, 2), 3.0) << int(k);
    }
}

} // namespace
