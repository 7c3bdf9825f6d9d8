// Nonlinear laws, link life, mass extras and pmpd's control step order, against the
// scenarios docs/pmpd-scenarios.md §S13, §S14, §S15, §S17 (tLink) and analytic values
// computed here: power links and their gates, nonlinear damping D(v - v0), force bounds,
// mi.lib's pluck, bow and clipped spring, saturating springs, hinges, creep and
// plasticity, breaking, active/inactive, reconnecting, speed limits, overdamp, gravity
// and a bouncing contact.
#include "test_helpers.hpp"

#include <algorithm>

using mss_test::Model;

namespace {

constexpr double kPi = 3.14159265358979323846;

template <int Dim> void controlOrder(Model<Dim>& m) { m.net.setStepOrder(mss::StepOrder::Control); }

// One bang (control order) or one sample (audio order).
template <int Dim> void step(Model<Dim>& m, int n = 1) { m.run(n); }

// A 1D pair for single-law checks: fixed mass 0 at 0, mobile mass 1 at x (control order,
// so one bang computes the force from the initial positions without moving anything).
Model<1> pair1D(float x) {
    Model<1> m;
    controlOrder(m);
    m.msg("mass", { 0, 0 });
    m.msg("mass", { 1, x });
    return m;
}

} // namespace

// ---- control step order ----

TEST(ControlOrder, S13_PositionsLagPmpdTildeByOneBang) {
    Model<1> m;
    controlOrder(m);
    m.msg("mass", { 0, 0 });
    m.msg("mass", { 1, 1 });
    m.msg("pmpdLink", { 0, 1, 0.1f, 0 });
    m.msg("setXL", { 0, 0 });
    const double expected[] = { 1, 0.9, 0.71, 0.449 };
    for (double e : expected) {
        step(m);
        EXPECT_NEAR(m.net.position(0, 1), e, 1e-6);
    }
    // positions after bang k equal pmpd~'s output sample k - 2 (S1)
    std::vector<double> s1 = mss_test::releasedOscillator(1 - double(0.1f) / 2, 200);
    for (int k = 5; k < 200; ++k) {
        step(m);
        ASSERT_NEAR(m.net.position(0, 1), s1[std::size_t(k - 2)], 2e-6) << k;
    }
    // without setL the link rests at its initial length: nothing moves
    Model<1> rest;
    controlOrder(rest);
    rest.msg("mass", { 0, 0 });
    rest.msg("mass", { 1, 1 });
    rest.msg("pmpdLink", { 0, 1, 0.1f, 0 });
    step(rest, 50);
    EXPECT_EQ(rest.net.position(0, 1), 1.f);
}

TEST(ControlOrder, S14_MassDamping) {
    Model<1> m;
    controlOrder(m);
    m.msg("mass", { 2, 0 });
    m.msg("setDEnv", { 0, 0.5f });
    m.net.setVelocity(0, 0, 1);
    const double v1[] = { 1, 0.75, 0.5625, 0.421875, 0.316406 };
    for (double e : v1) {
        step(m);
        EXPECT_NEAR(m.net.velocity(0, 0), e, 1e-6);
    }
    Model<2> m2;
    controlOrder(m2);
    m2.msg("mass", { 1, 0, 0 });
    m2.msg("setDEnv", { 0, 0.1f });
    m2.msg("setDEnvOffset", { 0, 0.5f });
    m2.net.setVelocity(0, 0, 1);
    const double v2[] = { 1, 1.4, 1.76, 2.084 };
    for (double e : v2) {
        step(m2);
        EXPECT_NEAR(m2.net.velocity(0, 0), e, 1e-5);
    }
    step(m2, 400);
    EXPECT_NEAR(m2.net.velocity(0, 0), 5, 1e-3); // terminal off / D2
}

TEST(ControlOrder, S14_AudioOrderDEnvOffsetIn1D) {
    // pmpd2d~'s S14 (terminal speed Doff), here in 1D: the MSS extension behaves the same
    Model<1> m;
    m.msg("mass", { 1, 0 });
    m.msg("setDEnv", { 0, 0.1f });
    m.msg("setDEnvOffset", { 0, 0.5f });
    m.msg("forceX", { 0, 1 });
    m.msg("outSpeed", { 0, 0, 1 });
    std::vector<float> y = m.run(300)[0];
    EXPECT_NEAR(y[0], 1, 1e-6);
    EXPECT_NEAR(y[1], 0.95, 1e-6);
    EXPECT_NEAR(y[2], 0.905, 1e-6);
    EXPECT_NEAR(y[3], 0.8645, 1e-6);
    EXPECT_NEAR(y[299], 0.5, 1e-4);
}

TEST(ControlOrder, S15_PowerLinkAndGates) {
    Model<2> m;
    controlOrder(m);
    m.msg("mass", { 0, 0, 0 });
    m.msg("mass", { 1, 2, 0 });
    m.msg("pmpdLink", { 0, 1, 1, 0, 2 });
    m.msg("setXL", { 0, 1 });
    step(m);
    EXPECT_NEAR(m.net.force(0, 1), -1, 1e-6);
    EXPECT_NEAR(m.net.force(1, 1), 0, 1e-6);
    m.msg("setXL", { 0, 3 });
    step(m);
    EXPECT_NEAR(m.net.force(0, 1), 4, 1e-5); // P(-2, 2) = -4: pushes apart
    EXPECT_NEAR(m.net.force(1, 1), 0, 1e-6);

    Model<2> gated;
    controlOrder(gated);
    gated.msg("mass", { 0, 0, 0 });
    gated.msg("mass", { 1, 2, 0 });
    gated.msg("pmpdLink", { 0, 1, 1, 0, 1, 0, 1.5f });
    gated.msg("setXL", { 0, 1 });
    step(gated, 10);
    EXPECT_EQ(gated.net.position(0, 1), 2.f); // L = 2 >= Lmax: no force

    // 1D: the gate is on the signed length x1 - x2 = -2
    for (float lMin : { -1.5f, -3.f }) {
        Model<1> g1 = pair1D(2);
        g1.msg("pmpdLink", { 0, 1, 1, 0, 1, lMin });
        g1.msg("setXL", { 0, 0 });
        step(g1);
        EXPECT_NEAR(g1.net.force(0, 1), lMin < -2 ? -2 : 0, 1e-6) << lMin;
    }
    Model<1> same = pair1D(0); // coincident: no force even with L0 != 0
    same.msg("pmpdLink", { 0, 1, 1, 0 });
    same.msg("setXL", { 0, 1 });
    step(same);
    EXPECT_EQ(same.net.force(0, 1), 0.f);
}

// pmpd's control link rounds P(L - L0, Pow) to float before the product with K
// (pmpd_core.c: pow_ch returns a t_float; F = D (L - distance); F += K sgn(L) P). A
// float32 loop of pmpd's 1D bang, written from that source, against the engine bit for
// bit over 400 bangs with Pow != 1 (L > 0 throughout, where sgn(L) P(|L| - L0) is
// P(L - L0)). Forming K P in double and rounding once drifts by about 1e-6 relative.
TEST(ControlOrder, PowerLinkRoundsPowToFloatFirst) {
    const float K = 0.0123f, D = 0.0041f, Pow = 1.37f, L0 = 1.f, x0 = 1.5f;
    Model<1> m;
    controlOrder(m);
    m.msg("mass", { 1.3f, x0 });
    m.msg("mass", { 0, 0 });
    m.msg("pmpdLink", { 0, 1, K, D, Pow });
    m.msg("setXL", { 0, L0 });
    // pmpd: mass 0 mobile (invM = 1/M), mass 1 fixed; the link's L0 set to 1
    float x = x0, v = 0, f = 0, fFixed = 0, distance = x0;
    const float invM = 1.f / 1.3f;
    for (int k = 0; k < 400; ++k) {
        v += f * invM;
        x += v;
        f = -0.f * v;
        const float L = x - 0.f;
        const float absL = std::fabs(L);
        ASSERT_GT(L, 0.f);
        float F = D * (L - distance);
        const float P = float(absL - L0 > 0 ? std::pow(double(absL - L0), double(Pow))
                                            : -std::pow(double(-(absL - L0)), double(Pow)));
        F += K * (L > 0 ? 1.f : -1.f) * P;
        f -= F;
        fFixed += F;
        distance = L;
        step(m);
        ASSERT_EQ(m.net.position(0, 0), x) << k;
        ASSERT_EQ(m.net.velocity(0, 0), v) << k;
        ASSERT_EQ(m.net.force(0, 0), f) << k;
        ASSERT_EQ(m.net.force(0, 1), fFixed) << k; // Q-C5: the fixed mass accumulates
    }
}

TEST(ControlOrder, S17_TLinkScalesComponentwise) {
    Model<2> m;
    controlOrder(m);
    m.msg("mass", { 0, 0, 0 });
    m.msg("mass", { 1, 2, 0 });
    m.msg("tLink", { 0, 1, 1, 0, 1, 1 });
    m.msg("setXL", { 0, 1 });
    step(m);
    EXPECT_NEAR(m.net.force(0, 1), -0.707107, 1e-6); // quirk Q-C6: not the projection -0.5
    EXPECT_NEAR(m.net.force(1, 1), 0, 1e-6);
}

// ---- single laws, force after one bang against the formula ----

TEST(Laws, PowerLinkAtAudioRateIsTheS1Oscillator) {
    Model<1> m;
    m.msg("mass", { 0, 0 });
    m.msg("mass", { 1, 1 });
    m.msg("pmpdLink", { 0, 1, 0.1f, 0 });
    m.msg("setXL", { 0, 0 });
    m.msg("outPos", { 0, 1, 1 });
    std::vector<float> y = m.run(512)[0];
    EXPECT_LT(mss_test::maxAbsDiff(y, mss_test::releasedOscillator(1 - double(0.1f) / 2, 512)), 2e-6);
}

TEST(Laws, PowerExponentMakesFrequencyDependOnAmplitude) {
    // Pow = 3 (the paper's e > 1): a bigger amplitude oscillates faster
    auto crossings = [](float amp) {
        Model<1> m;
        m.msg("mass", { 0, 0 });
        m.msg("mass", { 1, amp });
        m.msg("pmpdLink", { 0, 1, 0.05f, 0, 3 });
        m.msg("setXL", { 0, 0 });
        m.msg("outPos", { 0, 1, 1 });
        std::vector<float> y = m.run(4000)[0];
        int c = 0;
        for (std::size_t n = 1; n < y.size(); ++n)
            c += y[n - 1] < 0 && y[n] >= 0;
        return c;
    };
    int small = crossings(0.5f), big = crossings(1.f);
    // for F = K x^3 the period scales as 1/amplitude: twice the amplitude, twice the crossings
    EXPECT_NEAR(double(big) / double(small), 2.0, 0.1);
}

TEST(Laws, ForceBound) {
    Model<1> m = pair1D(-10);
    m.msg("pmpdLink", { 0, 1, 1, 0 });
    m.msg("setXL", { 0, 0 });
    m.msg("setFMax", { 0, 0.25f });
    step(m);
    EXPECT_FLOAT_EQ(m.net.force(0, 1), 0.25f); // K L = 10, bounded
    EXPECT_FLOAT_EQ(m.net.xlink(0).force, 0.25f);
}

TEST(Laws, NonlinearDampingDrivesTheRateTowardsV0) {
    // D (|rate| - v0) sgn(rate): a free mass dragged by a damper to a fixed one reaches
    // the length rate v0, whatever its initial speed (the paper's D(v - v0))
    for (float v : { 0.001f, 0.05f }) {
        Model<1> m;
        m.msg("mass", { 0, 0 });
        m.msg("mass", { 1, -1 });
        m.msg("pmpdLink", { 0, 1, 0, 0.1f });
        m.msg("setDOffset", { 0, 0.01f });
        m.net.setVelocity(0, 1, -v);
        m.run(400);
        EXPECT_NEAR(m.net.velocity(0, 1), -0.01, 1e-5) << v;
    }
    // v0 < 0: D(v + |v0|) always opposes the motion: the mass stops, faster than linearly
    Model<1> lin, off;
    for (Model<1>* m : { &lin, &off }) {
        m->msg("mass", { 0, 0 });
        m->msg("mass", { 1, -1 });
        m->msg("pmpdLink", { 0, 1, 0, 0.05f });
        m->net.setVelocity(0, 1, -0.1f);
    }
    off.msg("setDOffset", { 0, -0.01f });
    lin.run(100);
    off.run(100);
    EXPECT_LT(std::fabs(off.net.velocity(0, 1)), std::fabs(lin.net.velocity(0, 1)));
    // linear: the damper sees the length rate of the step before (0 at the first step, as
    // the link starts from its current length), so v_n = v0 (1 - D)^(n - 1)
    EXPECT_NEAR(lin.net.velocity(0, 1), -0.1 * std::pow(1 - double(0.05f), 99), 1e-6);
}

TEST(Laws, Pluck) {
    // mi.lib nlPluck: K e for |e| <= s/2, K (sgn(e) s/2 - e) up to s, 0 beyond
    const float K = 0.5f, s = 0.2f;
    for (float e = -0.3f; e <= 0.3f; e += 0.0125f) {
        if (std::fabs(e) < 1e-6f)
            continue;
        Model<1> m = pair1D(-e); // x1 - x2 = e
        m.msg("pmpdLink", { 0, 1 });
        m.net.xlink(0).kind = int(mss::LawKind::Pluck);
        m.net.xlink(0).K = K;
        m.net.xlink(0).p[0] = s;
        step(m);
        const double ae = std::fabs(e);
        const double F = ae <= s / 2 ? K * e : ae <= s ? K * ((e > 0 ? 0.5 : -0.5) * s - e) : 0;
        EXPECT_NEAR(m.net.force(0, 1), F, 1e-6) << e;
    }
}

TEST(Laws, Bow) {
    // mi.lib nlBow on the relative speed s = v1 - v2
    const float D = 0.4f, scale = 0.3f;
    for (float sp = -0.4f; sp <= 0.4f; sp += 0.025f) {
        Model<1> m;
        m.msg("mass", { 1, 0 });
        m.msg("mass", { 1, 1 });
        m.msg("pmpdLink", { 0, 1 });
        mss::XLink& l = m.net.xlink(0);
        l.kind = int(mss::LawKind::Bow);
        l.D = D;
        l.p[0] = scale;
        m.net.setVelocity(0, 0, sp);
        m.net.setVelocity(0, 1, 0);
        // audio order: forces from the current velocities, then the masses move
        m.net.step(nullptr, 0);
        const double as = std::fabs(sp);
        const double F = as < scale / 3 ? D * sp
            : as < scale                ? (sp > 0 ? 1 : -1) * ((scale / 3) * D - (D / 4) * as)
                                        : 0;
        // f1 -= F was applied to mass 0 then consumed: v0 = sp - F
        EXPECT_NEAR(m.net.velocity(0, 0), sp - F, 1e-6) << sp;
        EXPECT_NEAR(m.net.velocity(0, 1), F, 1e-6) << sp;
    }
}

TEST(Laws, ClippedAndSaturatingSprings) {
    for (float e : { 0.1f, 0.5f, 2.f, -3.f }) {
        Model<1> c = pair1D(-e);
        c.msg("pmpdLink", { 0, 1 });
        mss::XLink& l = c.net.xlink(0);
        l.kind = int(mss::LawKind::Clipped);
        l.K = 0.1f;
        l.p[0] = 0.4f; // cubic
        l.p[1] = 0.5f; // stiffness bound
        l.L0 = 0;
        step(c);
        EXPECT_NEAR(c.net.force(0, 1), e * std::min(0.1 + 0.4 * e * e, 0.5), 1e-6) << e;

        Model<1> s = pair1D(-e);
        s.msg("pmpdLink", { 0, 1 });
        mss::XLink& t = s.net.xlink(0);
        t.kind = int(mss::LawKind::Saturating);
        t.K = 0.3f;
        t.fMax = 0.2f;
        t.L0 = 0;
        step(s);
        EXPECT_NEAR(s.net.force(0, 1), 0.2 * std::tanh(0.3 * e / 0.2), 1e-6) << e;
    }
}

TEST(Laws, HingeTorqueAndSign) {
    // m1 at (0,1), m2 at the origin, m3 at (1,0): rest angle pi/2; setXL pi/4 turns m3
    // towards m1 (pmpd2d's sign check, docs/pmpd-behaviour.md §xlinks), and the forces
    // sum to zero
    Model<2> m;
    controlOrder(m);
    m.msg("mass", { 0, 0, 1 });
    m.msg("mass", { 0, 0, 0 });
    m.msg("mass", { 1, 1, 0 });
    m.msg("hinge", { 0, 1, 2, 0.01f, 0 });
    EXPECT_NEAR(m.net.xlink(0).L0, kPi / 2, 1e-6);
    step(m, 3);
    EXPECT_NEAR(m.net.position(0, 2), 1, 1e-7); // at rest: no torque
    m.msg("setXL", { 0, float(kPi / 4) });
    step(m);
    // tau = K (pi/2 - pi/4); force on m3 = -(tau / r3^2) (y3 - y2, x2 - x3) = (0, tau)
    const double tau = 0.01 * (kPi / 2 - kPi / 4);
    EXPECT_NEAR(m.net.force(0, 2), 0, 1e-7);
    EXPECT_NEAR(m.net.force(1, 2), tau, 1e-6);
    for (int a = 0; a < 2; ++a) { // fixed masses accumulate: the three sum to zero
        EXPECT_NEAR(m.net.force(a, 0) + m.net.force(a, 1) + m.net.force(a, 2), 0, 1e-7);
    }
    step(m, 20);
    const double angle = std::atan2(m.net.position(0, 2), m.net.position(1, 2)); // from +Y
    EXPECT_LT(angle, kPi / 2 - 0.01) << "m3 turned towards m1";
}

// ---- link life ----

TEST(LinkLife, CreepFollowsTheLengthGeometrically) {
    // both ends fixed: L stays 2; L0_n = L - (L - L0_0)(1 - r)^n
    Model<1> m;
    m.msg("mass", { 0, 0 });
    m.msg("mass", { 0, -2 });
    m.msg("pmpdLink", { 0, 1, 0.1f, 0 });
    m.msg("setXL", { 0, 0.5f });
    m.msg("setCreep", { 0, 0.05f });
    for (int n = 1; n <= 60; ++n) {
        m.run(1);
        ASSERT_NEAR(m.net.xlink(0).L0, 2 - 1.5 * std::pow(0.95, n), 1e-5) << n;
    }
}

TEST(LinkLife, PlasticityStopsBelowTheThreshold) {
    // creep only while |F| = K |L - L0| > thr: L0 stops within one creep step of L - thr/K
    const double K = 0.1, thr = 0.05, r = 0.1, L = 2;
    Model<1> m;
    m.msg("mass", { 0, 0 });
    m.msg("mass", { 0, -2 });
    m.msg("pmpdLink", { 0, 1, float(K), 0 });
    m.msg("setXL", { 0, 0 });
    m.msg("setCreep", { 0, float(r) });
    m.msg("setPlastic", { 0, float(thr) });
    m.run(500);
    const double gap = L - m.net.xlink(0).L0;
    EXPECT_LE(gap, thr / K + 1e-5);
    EXPECT_GT(gap, (thr / K) * (1 - r) - 1e-5);
    const float l0 = m.net.xlink(0).L0;
    m.run(100);
    EXPECT_EQ(m.net.xlink(0).L0, l0) << "below the threshold: no more deformation";
}

TEST(LinkLife, BreakingByLengthAndForce) {
    Model<1> m;
    m.msg("mass", { 0, 0 });
    m.msg("mass", { 1, -1 });
    m.msg("pmpdLink", { 0, 1, 0, 0 });   // no force: the mass drifts
    m.msg("setBreak", { 0, 1.5f });      // breaks beyond |L| = 1.5
    m.msg("pmpdLink", { 0, 1, 0.001f, 0 }); // a soft spring that breaks by force
    m.msg("setBreak", { 1, 0, 0.002f });
    m.msg("setXL", { 1, 0 });
    m.net.setVelocity(0, 1, -0.1f);
    int broken[4];
    int firstBreak = -1;
    for (int n = 0; n < 20; ++n) {
        m.run(1);
        int k = m.net.takeBroken(broken, 4);
        for (int j = 0; j < k; ++j) {
            if (broken[j] == 1) {
                EXPECT_EQ(firstBreak, -1) << "reported once";
                firstBreak = n;
                // |F| = 0.001 |L| > 0.002 first when |L| > 2
                EXPECT_GT(std::fabs(m.net.position(0, 1)), 1.9f);
            }
        }
    }
    EXPECT_GE(firstBreak, 0);
    EXPECT_FALSE(m.net.xlink(0).active);
    EXPECT_TRUE(m.net.xlink(0).broken);
    EXPECT_FALSE(m.net.xlink(1).active);
    EXPECT_EQ(m.net.xlink(1).force, 0.f);
    // reactivated, it acts again (and may break again)
    m.msg("setBreak", { 1, 0, 0 });
    m.msg("setActive", { 1 });
    EXPECT_FALSE(m.net.xlink(1).broken);
    m.run(1);
    EXPECT_NE(m.net.xlink(1).force, 0.f);
}

TEST(LinkLife, InactiveLinksAndReconnection) {
    Model<1> m;
    m.msg("mass", { 0, 0 });
    m.msg("mass", { 1, -1 });
    m.msg("mass", { 0, -5 });
    m.msg("pmpdLink", { 0, 1, 0.1f, 0.5f });
    m.msg("setXL", { 0, 0 });
    m.msg("setInactive", { 0 });
    m.run(10);
    EXPECT_EQ(m.net.position(0, 1), -1.f) << "inactive: no force";
    m.net.setPosition(0, 1, -1.5f);
    m.msg("setActive", { 0 });
    m.run(1);
    // the damper restarts from the current length: no kick, only the spring K L
    EXPECT_NEAR(m.net.xlink(0).force, 0.1 * 1.5, 1e-6);
    // reconnect to mass 2: the force is now between masses 2 and 1
    m.msg("setEnd1", { 0, 2 });
    EXPECT_EQ(m.net.xlink(0).a, 2);
    const float x1 = m.net.position(0, 1);
    m.run(1);
    EXPECT_NEAR(m.net.xlink(0).force, 0.1 * (-5 - x1), 1e-5);
    EXPECT_FALSE(m.tryMsg("setEnd", { 0, 1, 1 }));
}

// ---- mass extras ----

TEST(MassExtras, GravityIsAConstantAcceleration) {
    Model<2> m;
    m.msg("mass", { 2, 0, 10 });
    m.msg("mass", { 0, 1, 10 }); // fixed: gravity does not move it
    m.msg("gravity", { 0, -0.01f });
    m.msg("outPosY", { 0, 0, 1 });
    std::vector<float> y = m.run(100)[0];
    for (int n = 1; n <= 100; ++n) { // pmpd's step: v_n = n g, x_n = x0 + g n (n + 1) / 2
        ASSERT_NEAR(y[std::size_t(n - 1)], 10 - 0.01 * n * (n + 1) / 2, 1e-4) << n;
    }
    EXPECT_EQ(m.net.position(1, 1), 10.f);
}

TEST(MassExtras, SpeedLimit) {
    Model<3> m;
    m.msg("mass", { 1, 0, 0, 0 });
    m.msg("setSpeedLimit", { 0, 0.05f });
    m.msg("inForceX", { 0, 0, 1 });
    m.msg("inForceZ", { 0, 0, 1 });
    m.run(200, { { 0.01f } });
    const double v = std::hypot(m.net.velocity(0, 0), m.net.velocity(2, 0));
    EXPECT_NEAR(v, 0.05, 1e-6);
    EXPECT_NEAR(m.net.velocity(0, 0), m.net.velocity(2, 0), 1e-7) << "the direction is kept";
}

TEST(MassExtras, Overdamp) {
    // v = 1, opposing force -0.1: g = 1 + od * max(0, -v f) = 1 + 2 * 0.1 = 1.2
    Model<1> m;
    m.msg("mass", { 1, 0 });
    m.msg("setOverdamp", { 0, 2 });
    m.net.setVelocity(0, 0, 1);
    m.msg("force", { 0, -0.1f });
    m.run(1);
    EXPECT_NEAR(m.net.velocity(0, 0), 1 - 0.12, 1e-6);
    // a force along the motion is not amplified
    m.msg("force", { 0, 0.1f });
    const float v = m.net.velocity(0, 0);
    m.run(1);
    EXPECT_NEAR(m.net.velocity(0, 0), v + 0.1f, 1e-6);
}

// ---- a scene: the paper's bouncing ball (space-limited link) ----

TEST(Scenes, BouncingBallKeepsItsHeight) {
    // a ball falls under gravity onto a fixed mass; a contact (force only closer than
    // 0.5) throws it back up. Without damping it returns to its height (to the accuracy
    // of the step); with damping it bounces lower each time.
    auto peakAfterBounce = [](float d) {
        Model<2> m;
        m.msg("mass", { 0, 0, 0 });
        m.msg("mass", { 1, 0, 2 });
        m.msg("gravity", { 0, -0.001f });
        m.msg("pmpdLink", { 0, 1, 0.05f, d, 1, 0, 0.5f }); // gate: L < 0.5
        m.msg("setXL", { 0, 0.5f });
        m.msg("outPosY", { 0, 1, 1 });
        std::vector<float> y = m.run(6000)[0];
        auto low = std::min_element(y.begin(), y.end());
        EXPECT_GT(*low, 0.f) << "the ball never passes through the floor";
        EXPECT_LT(*low, 0.5f) << "it touched it";
        return *std::max_element(low, y.end());
    };
    EXPECT_NEAR(peakAfterBounce(0), 2, 0.1); // energy kept to the step's accuracy (K dt^2 = 0.05)
    EXPECT_LT(peakAfterBounce(0.02f), 1.9);
}

// The breaking cube of examples/nonlinear_breaking_cube.scd: a growing pull distorts it until links
// break, one after another, and the network stays finite.
TEST(Scenes, CubeLinksBreakUnderAGrowingPull) {
    const int n = 3;
    const float step = 0.5f;
    mss::Capacity cap = mss_test::makeCapacity(64, 256, 8);
    Model<3> m(2, 1, 1, cap);
    auto index = [&](int i, int j, int k) { return float(i + n * j + n * n * k); };
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                m.msg("mass", { k == 0 ? 0.f : 1.f, i * step, j * step, k * step });
    const int offsets[9][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 1, 0 }, { 1, 0, 1 },
                                { 0, 1, 1 }, { 1, -1, 0 }, { 1, 0, -1 }, { 0, 1, -1 } };
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                for (const auto& o : offsets) {
                    int c[3] = { i + o[0], j + o[1], k + o[2] };
                    if (c[0] < 0 || c[1] < 0 || c[2] < 0 || c[0] >= n || c[1] >= n || c[2] >= n)
                        continue;
                    m.msg("pmpdLink", { index(i, j, k), index(c[0], c[1], c[2]), 0.04f, 0.0004f });
                    const int l = m.net.numXLinks() - 1;
                    m.msg("setBreak", { float(l), m.net.xlink(l).L0 * 1.25f });
                }
    ASSERT_EQ(m.net.numXLinks(), 54 + 72); // edges along the 3 axes + the face diagonals
    m.msg("inForceX", { 0, index(2, 2, 2), 1 });
    m.msg("inForceZ", { 1, index(2, 2, 2), 1 });
    m.msg("outPosX", { 0, index(1, 2, 2), 1 });
    const int len = 48000;
    std::vector<float> pull(static_cast<std::size_t>(len)), half(pull.size());
    for (int s = 0; s < len; ++s) {
        pull[std::size_t(s)] = 0.02f * float(s) / float(len);
        half[std::size_t(s)] = 0.5f * pull[std::size_t(s)];
    }
    std::vector<float> y = m.run(len, { pull, half })[0];
    int broken[64], total = 0;
    for (int k; (k = m.net.takeBroken(broken, 64)) > 0;)
        total += k;
    EXPECT_GT(total, 1) << "links broke";
    EXPECT_LT(total, m.net.numXLinks()) << "not all at once";
    EXPECT_TRUE(m.net.isFinite());
    for (float v : y) {
        ASSERT_TRUE(std::isfinite(v));
    }
}

TEST(Laws, LawParametersSetByName) {
    // setScale, setKCubic, setKMax write the law's parameter (mss::LawParam) and the law
    // follows: a pluck at e = x1 - x2 = 0.15 with scale 0.2 is past its half reach
    // (K (s/2 - e)); a clipped spring's stiffness K + Kc e^2, then bounded by Kmax.
    {
        const float K = 0.5f, e = 0.15f;
        Model<1> m = pair1D(-e);
        m.msg("pmpdLink", { 0, 1 });
        m.net.xlink(0).kind = int(mss::LawKind::Pluck);
        m.net.xlink(0).K = K;
        m.net.xlinksReshaped();
        m.msg("setScale", { 0, 0.2f });
        EXPECT_EQ(m.net.xlink(0).p[0], 0.2f);
        step(m);
        EXPECT_NEAR(m.net.force(0, 1), K * (0.5 * 0.2 - e), 1e-6);
        EXPECT_FALSE(m.tryMsg("setKCubic", { 0, 1 })) << "a pluck has no kCubic";
        EXPECT_NE(m.lastError.find("kCubic"), std::string::npos) << m.lastError;
        EXPECT_EQ(m.net.xlink(0).p[0], 0.2f) << "the refused command changed the scale";
    }
    {
        const float K = 0.1f, e = 0.5f;
        auto clipped = [&](std::initializer_list<std::pair<const char*, float>> params) {
            Model<1> m = pair1D(-e);
            m.msg("pmpdLink", { 0, 1 });
            m.msg("setXL", { 0, 0 });
            m.net.xlink(0).kind = int(mss::LawKind::Clipped);
            m.net.xlink(0).K = K;
            m.net.xlinksReshaped();
            for (const auto& q : params)
                m.msg(q.first, { 0, q.second });
            step(m);
            return m;
        };
        Model<1> m = clipped({ { "setKCubic", 0.4f } });
        EXPECT_NEAR(m.net.force(0, 1), e * (K + 0.4 * e * e), 1e-6);
        Model<1> b = clipped({ { "setKCubic", 0.4f }, { "setKMax", 0.15f } });
        EXPECT_NEAR(b.net.force(0, 1), e * 0.15, 1e-6);
        EXPECT_FALSE(b.tryMsg("setScale", { 0, 1 })) << "a clipped spring has no scale";
    }
}

TEST(Laws, TableScalesLeaveOtherLawsAlone) {
    // pmpd's setLKTab and setLDTab set K_L and D_L, which only tabLinks read: on a tLink
    // they change nothing (MSS keeps a tLink's direction in the slots a table link keeps
    // its scales in).
    Model<2> m, twin;
    for (Model<2>* n : { &m, &twin }) {
        n->msg("mass", { 1, 0, 0 });
        n->msg("mass", { 1, 0.6f, 0.8f });
        n->msg("tLink", { 0, 1, 0.1f, 0.01f, 0, 1 });
    }
    m.msg("setLKTab", { 0, 3 });
    m.msg("setLDTab", { 0, 0.5f });
    EXPECT_EQ(m.net.xlink(0).param(mss::tLinkDir(0)), 0.f);
    EXPECT_EQ(m.net.xlink(0).param(mss::tLinkDir(1)), 1.f);
    step(m, 20);
    step(twin, 20);
    for (int a = 0; a < 2; ++a)
        for (int i = 0; i < 2; ++i) {
            EXPECT_EQ(m.net.position(a, i), twin.net.position(a, i)) << a << " " << i;
        }
}
