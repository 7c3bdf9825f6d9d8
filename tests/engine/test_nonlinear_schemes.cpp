// xlinks, interactors and mass extras in every stepping scheme (pmpd's step, velocity
// Verlet, Forest-Ruth, sub-steps) and state type (float, double), against references
// computed here: a plain link of the same law (itself checked against the analytic
// oscillator in test_integrators.cpp), free fall under constant acceleration, terminal
// velocity F/D, and creep's geometric approach over one step's worth of evaluations.
#include "mss_network.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using mss::Scheme;

template <int Dim, typename Real> struct Net {
    std::vector<char> memory;
    mss::Network<Dim, Real> net;
    Net(Scheme scheme, int substeps) {
        mss::Capacity cap;
        cap.masses = 4;
        cap.links = 2;
        cap.xLinks = 2;
        cap.interactors = 2;
        cap.interMasses = 4;
        memory.resize(mss::Network<Dim, Real>::bytesNeeded(cap));
        EXPECT_TRUE(net.init(memory.data(), memory.size(), cap));
        net.setScheme(scheme, substeps);
    }
    void steps(int n) {
        float out = 0.f;
        float* outs[1] = { &out };
        for (int s = 0; s < n; ++s)
            net.process(nullptr, nullptr, 0, outs, 0, 1, 1);
    }
};

struct SchemeCase {
    Scheme scheme;
    int substeps;
};
const SchemeCase kCases[] = { { Scheme::Pmpd, 1 },   { Scheme::Pmpd, 4 },       { Scheme::Verlet, 1 },
                              { Scheme::Verlet, 3 }, { Scheme::ForestRuth, 1 }, { Scheme::ForestRuth, 2 } };

// A power xlink of exponent 1 is a link: the same motion in every scheme (its damper
// takes the velocity form wherever links do).
template <int Dim, typename Real> void xlinkIsALink(double tol) {
    for (const SchemeCase& c : kCases) {
        // 1D pmpd step: pmpd~'s link damps the velocity difference, pmpd's control link the
        // length change; they agree without damping
        const float D = (Dim == 1 && c.scheme == Scheme::Pmpd && c.substeps == 1) ? 0.f : 0.003f;
        const float K = 0.05f, L0 = Dim == 1 ? 0.f : 0.5f;
        Net<Dim, Real> a(c.scheme, c.substeps), b(c.scheme, c.substeps);
        const float origin[3] = { 0.f, 0.f, 0.f }, start[3] = { L0 + 0.3f, 0.2f, -0.1f };
        for (auto* n : { &a.net, &b.net }) {
            n->addMass(0.f, origin);
            n->addMass(1.3f, start);
        }
        a.net.addLink(1, 0, K, D, L0, a.net.currentLength(1, 0));
        mss::XLinkT<Real> x {};
        x.kind = int(mss::LawKind::Power);
        x.a = 1;
        x.b = 0;
        x.K = K;
        x.D = D;
        x.pow = 1.f;
        x.L0 = L0;
        x.lMin = -1e6f;
        x.lMax = 1e6f;
        x.active = 1;
        x.lPrev = b.net.xLength(x);
        ASSERT_EQ(b.net.addXLink(x), 0);
        double worst = 0.0;
        for (int s = 0; s < 400; ++s) {
            a.steps(1);
            b.steps(1);
            for (int k = 0; k < Dim; ++k)
                worst = std::fmax(worst, std::fabs(double(a.net.position(k, 1)) - double(b.net.position(k, 1))));
        }
        EXPECT_LT(worst, tol) << Dim << "D scheme " << int(c.scheme) << " x" << c.substeps;
        EXPECT_GT(std::fabs(double(a.net.position(0, 1)) - (L0 + 0.3)), 1e-3) << "it moved";
    }
}

TEST(NonlinearSchemes, PowerXLinkMovesLikeALinkInEveryScheme) {
    xlinkIsALink<1, float>(2e-5);
    xlinkIsALink<2, float>(2e-5);
    xlinkIsALink<3, float>(2e-5);
    xlinkIsALink<1, double>(1e-9);
    xlinkIsALink<2, double>(1e-9);
    xlinkIsALink<3, double>(1e-9);
}

// Gravity alone: pmpd's step gives x_n = x0 + g n (n + 1) / 2; the symplectic schemes
// integrate a constant acceleration exactly, x(t) = x0 + g t^2 / 2.
template <int Dim, typename Real> void freeFall(double tol) {
    for (const SchemeCase& c : kCases) {
        Net<Dim, Real> m(c.scheme, c.substeps);
        const float g = -0.001f, x0[3] = { 1.f, 2.f, 3.f };
        m.net.addMass(2.f, x0);
        m.net.setGravity(Dim - 1, g);
        const int n = 200;
        m.steps(n);
        const double exact = c.scheme == Scheme::Pmpd && c.substeps == 1
            ? double(x0[Dim - 1]) + double(g) * n * (n + 1) / 2.0
            : c.scheme == Scheme::Pmpd
            // symplectic Euler in s sub-steps of h = 1/s: x = x0 + g h^2 N (N + 1) / 2, N = n s
            ? double(x0[Dim - 1]) + double(g) * (double(n) * c.substeps) * (double(n) * c.substeps + 1) / 2.0
                / (double(c.substeps) * c.substeps)
            : double(x0[Dim - 1]) + double(g) * n * n / 2.0;
        EXPECT_NEAR(double(m.net.position(Dim - 1, 0)), exact, tol * std::fabs(exact))
            << Dim << "D scheme " << int(c.scheme) << " x" << c.substeps;
    }
}

TEST(NonlinearSchemes, GravityInEveryScheme) {
    freeFall<1, float>(1e-5);
    freeFall<2, float>(1e-5);
    freeFall<3, double>(1e-12);
}

// Speed limit: gravity against a limit, the mass reaches |v| = vMax and stays there.
TEST(NonlinearSchemes, SpeedLimitInEveryScheme) {
    for (const SchemeCase& c : kCases) {
        Net<2, double> m(c.scheme, c.substeps);
        const float x0[3] = { 0.f, 0.f, 0.f };
        m.net.addMass(1.f, x0);
        m.net.setGravity(1, -0.01f);
        m.net.setSpeedLimit(0, 0.05f);
        double top = 0.0;
        for (int s = 0; s < 100; ++s) {
            m.steps(1);
            top = std::fmax(top, std::fabs(m.net.velocity(1, 0)));
        }
        EXPECT_NEAR(std::fabs(m.net.velocity(1, 0)), 0.05, 1e-9) << int(c.scheme) << " x" << c.substeps;
        EXPECT_LE(top, 0.05 + 1e-9);
    }
}

// Ambient force F with viscosity D on every mass: terminal velocity F / D in every scheme.
TEST(NonlinearSchemes, InteractorsActInEveryScheme) {
    for (const SchemeCase& c : kCases) {
        Net<2, double> m(c.scheme, c.substeps);
        const float x0[3] = { 0.f, 0.f, 0.f };
        m.net.addMass(1.f, x0);
        mss::Interactor amb {};
        amb.kind = int(mss::InterKind::Ambient);
        amb.tableX = amb.tableY = -1;
        amb.p[0] = 0.002f; // F x
        amb.p[6] = 0.05f;  // D
        for (int k = 0; k < 3; ++k) {
            amb.p[7 + k] = -1e6f;
            amb.p[10 + k] = 1e6f;
        }
        ASSERT_EQ(m.net.addInteractor(amb, nullptr, -1), 0);
        m.steps(1500);
        EXPECT_NEAR(m.net.velocity(0, 0), 0.002 / 0.05, 1e-6) << int(c.scheme) << " x" << c.substeps;
    }
}

// Creep acts per step: with both ends fixed at distance 1, L0 = 1 - (1 - c)^n after n pmpd
// steps; the other schemes evaluate forces more often and give each evaluation its share,
// so L0 follows the same curve (to first order in c), not c times faster.
TEST(NonlinearSchemes, CreepIsPerStepInEveryScheme) {
    for (const SchemeCase& c : kCases) {
        Net<2, double> m(c.scheme, c.substeps);
        const float a[3] = { 0.f, 0.f, 0.f }, b[3] = { 1.f, 0.f, 0.f };
        m.net.addMass(0.f, a);
        m.net.addMass(0.f, b);
        mss::XLinkT<double> x {};
        x.kind = int(mss::LawKind::Power);
        x.a = 0;
        x.b = 1;
        x.pow = 1.f;
        x.lMin = -1e6f;
        x.lMax = 1e6f;
        x.active = 1;
        x.creep = 0.01f;
        x.lPrev = 1;
        m.net.addXLink(x);
        m.steps(100);
        const double pmpd = 1.0 - std::pow(1.0 - double(0.01f), 100.0);
        EXPECT_NEAR(double(m.net.xlink(0).L0), pmpd, 3e-3) << int(c.scheme) << " x" << c.substeps;
    }
}

// A mass's own bounds: a falling mass stops on its own floor (y = -1), or on the global
// one where that is higher; its neighbour, without bounds of its own, falls on.
TEST(NonlinearSchemes, PerMassBoundsInEveryScheme) {
    for (const SchemeCase& c : kCases)
        for (float globalMin : { -1e6f, -0.5f }) {
            Net<2, double> m(c.scheme, c.substeps);
            const float x0[3] = { 0.f, 0.f, 0.f };
            m.net.addMass(1.f, x0);
            m.net.addMass(1.f, x0);
            m.net.setMin(1, globalMin);
            m.net.setGravity(1, -0.01f);
            m.net.setMassMin(1, 0, -1.f);
            m.net.setMassMax(0, 0, 0.25f); // another axis: no effect here
            m.steps(60);
            const double floor = globalMin > -1.f ? globalMin : -1.0;
            EXPECT_EQ(m.net.position(1, 0), floor) << int(c.scheme) << " x" << c.substeps;
            EXPECT_LE(std::fabs(m.net.velocity(1, 0)), 0.01 + 1e-12) << "resting on it (at most a step of gravity)";
            EXPECT_EQ(m.net.position(1, 1), globalMin > -1.f ? double(globalMin) : m.net.position(1, 1));
            if (globalMin < -1.f) {
                EXPECT_LT(m.net.position(1, 1), -5.0) << "the other mass falls on";
            }
        }
}

} // namespace
