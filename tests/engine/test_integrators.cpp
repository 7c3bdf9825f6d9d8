// Stepping schemes (mss::Scheme) against analytic references computed here: the
// harmonic oscillator's exact solution, each scheme's one-step amplification matrix
// (its exact discrete frequency and stability limit, from 2x2 matrix products written
// independently of the engine), the damped oscillator's decay, and energy conservation.
#include "mss_network.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using mss::Scheme;

// One mass (M) tied to a fixed mass at 0 by a link (K, D), started at x0 with v = 0:
// M x'' = -K x - D x'. In 2D/3D the link has rest length L0 and the motion is radial.
template <int Dim, typename Real> struct Oscillator {
    std::vector<char> memory;
    mss::Network<Dim, Real> net;

    Oscillator(Scheme scheme, int substeps, double K, double M, double x0, double D = 0.0, float L0 = 0.f) {
        mss::Capacity cap;
        cap.masses = 2;
        cap.links = 1;
        cap.outBindings = 1;
        memory.resize(mss::Network<Dim, Real>::bytesNeeded(cap));
        EXPECT_TRUE(net.init(memory.data(), memory.size(), cap));
        float origin[3] = { 0.f, 0.f, 0.f };
        float start[3] = { float(L0 + x0), 0.f, 0.f };
        net.addMass(0.f, origin);
        net.addMass(float(M), start);
        for (int a = 0; a < Dim; ++a) {
            net.setMin(a, -1e30f);
            net.setMax(a, 1e30f);
        }
        net.addLink(1, 0, float(K), float(D), L0, net.currentLength(1, 0));
        net.addOutBinding({ mss::OutKind::Pos, 0, 0, 1, 1.f });
        net.setScheme(scheme, substeps);
    }

    // Runs n steps; returns the displacement x(t) - L0 after each.
    std::vector<double> run(int n, float L0 = 0.f) {
        std::vector<double> x(static_cast<std::size_t>(n));
        std::vector<float> out(1);
        float* outs[1] = { out.data() };
        for (int s = 0; s < n; ++s) {
            net.process(nullptr, nullptr, 0, outs, 1, 1, 1);
            x[static_cast<std::size_t>(s)] = double(net.position(0, 1)) - L0;
        }
        return x;
    }
};

// Angular frequency (rad/step) from upward zero crossings, interpolated linearly.
double measuredOmega(const std::vector<double>& x) {
    std::vector<double> crossings;
    for (std::size_t s = 1; s < x.size(); ++s)
        if (x[s - 1] < 0.0 && x[s] >= 0.0)
            crossings.push_back(double(s - 1) + x[s - 1] / (x[s - 1] - x[s]));
    EXPECT_GE(crossings.size(), 3u);
    if (crossings.size() < 2)
        return 0.0;
    double period = (crossings.back() - crossings.front()) / double(crossings.size() - 1);
    return 2.0 * mss::kPi / period;
}

// The one-step amplification matrix of a scheme for x'' = -w2 x (state (x, v)), from
// its drift (x += c v) and kick (v -= d w2 x) sequence: independent of the engine.
struct Mat {
    double a, b, c, d;
};
Mat mul(const Mat& p, const Mat& q) {
    return { p.a * q.a + p.b * q.c, p.a * q.b + p.b * q.d, p.c * q.a + p.d * q.c, p.c * q.b + p.d * q.d };
}
Mat drift(double c) { return { 1.0, c, 0.0, 1.0 }; }
Mat kick(double d, double w2) { return { 1.0, 0.0, -d * w2, 1.0 }; }

Mat stepMatrix(Scheme scheme, double w2, double h) {
    const double th = 1.0 / (2.0 - std::cbrt(2.0));
    std::vector<Mat> ops; // applied in order
    switch (scheme) {
    case Scheme::Pmpd: ops = { kick(h, w2), drift(h) }; break;
    case Scheme::Verlet: ops = { kick(h / 2, w2), drift(h), kick(h / 2, w2) }; break;
    default:
        ops = { drift(th * h / 2), kick(th * h, w2), drift((1 - th) * h / 2), kick((1 - 2 * th) * h, w2),
                drift((1 - th) * h / 2), kick(th * h, w2), drift(th * h / 2) };
        break;
    }
    Mat m { 1.0, 0.0, 0.0, 1.0 };
    for (const Mat& op : ops)
        m = mul(op, m);
    return m;
}

// The discrete frequency (rad/step) of n sub-steps of h = 1/n: acos(trace / 2) per sub-step.
double theoreticalOmega(Scheme scheme, double w2, int n) {
    Mat m = stepMatrix(scheme, w2, 1.0 / n);
    return std::acos((m.a + m.d) / 2.0) * n;
}

// The largest K/M (one sub-step) with |trace| < 2, by bisection on the matrix.
double theoreticalLimit(Scheme scheme) {
    double lo = 0.01, hi = 100.0;
    for (int it = 0; it < 200; ++it) {
        double mid = std::sqrt(lo * hi);
        Mat m = stepMatrix(scheme, mid, 1.0);
        (std::fabs(m.a + m.d) < 2.0 ? lo : hi) = mid;
    }
    return lo;
}

const Scheme kSchemes[] = { Scheme::Pmpd, Scheme::Verlet, Scheme::ForestRuth };
const char* name(Scheme s) { return s == Scheme::Pmpd ? "pmpd" : s == Scheme::Verlet ? "Verlet" : "ForestRuth"; }

} // namespace

// Each scheme's measured frequency is its amplification matrix's, and it converges to
// the continuous-time sqrt(K/M) at the scheme's order (2 for pmpd/Verlet at these
// sub-steps, 4 for Forest-Ruth).
TEST(Integrators, OscillatorFrequencyMatchesTheoryAndOrder) {
    const double K = 0.3, M = 1.0, w = std::sqrt(K / M);
    for (Scheme scheme : kSchemes) {
        double err[2];
        for (int n : { 1, 2 }) {
            Oscillator<1, double> o(scheme, n, K, M, 1.0);
            double measured = measuredOmega(o.run(20000));
            double theory = theoreticalOmega(scheme, K / M, n);
            EXPECT_NEAR(measured, theory, 1e-6 * theory) << name(scheme) << " n=" << n;
            err[n - 1] = std::fabs(measured - w);
        }
        double order = std::log2(err[0] / err[1]);
        EXPECT_NEAR(order, scheme == Scheme::ForestRuth ? 4.0 : 2.0, 0.15) << name(scheme);
    }
    // Forest-Ruth's error constant is large (about half of pmpd's at one sub-step here),
    // but at two sub-steps it is over 20 times closer to sqrt(K/M) than pmpd's step.
    Oscillator<1, double> fr(Scheme::ForestRuth, 2, K, M, 1.0), pm(Scheme::Pmpd, 1, K, M, 1.0);
    EXPECT_LT(std::fabs(measuredOmega(fr.run(20000)) - w) * 20, std::fabs(measuredOmega(pm.run(20000)) - w));
}

// The measured stability limit (largest K/M that stays bounded) is the theoretical one:
// 4 for pmpd's step and Verlet, about 2.47 for Forest-Ruth; sub-steps raise it by n^2.
TEST(Integrators, StabilityLimitMatchesTheory) {
    for (Scheme scheme : kSchemes) {
        double theory = theoreticalLimit(scheme);
        if (scheme != Scheme::ForestRuth) {
            EXPECT_NEAR(theory, 4.0, 1e-9);
        }
        for (int n : { 1, 2 }) {
            auto bounded = [&](double km) {
                Oscillator<1, double> o(scheme, n, km, 1.0, 1.0);
                std::vector<double> x = o.run(3000);
                for (double q : x)
                    if (!(std::fabs(q) < 1e3))
                        return false;
                return true;
            };
            double lo = 0.5, hi = 1000.0;
            for (int it = 0; it < 40; ++it) {
                double mid = std::sqrt(lo * hi);
                (bounded(mid) ? lo : hi) = mid;
            }
            EXPECT_NEAR(lo, theory * n * n, 0.01 * theory * n * n) << name(scheme) << " n=" << n;
        }
    }
}

// Without damping every scheme is symplectic: its one-step matrix m keeps the quadratic
// form Q = c x^2 + (d - a) x v - b v^2 (the discrete energy), so over 10^6 steps Q does
// not drift; double state keeps it to rounding.
TEST(Integrators, NoEnergyDriftWithoutDamping) {
    const double K = 0.5, M = 1.0;
    for (Scheme scheme : kSchemes) {
        Mat m = stepMatrix(scheme, K / M, 1.0);
        Oscillator<1, double> o(scheme, 1, K, M, 1.0);
        auto Q = [&]() {
            double x = o.net.position(0, 1), v = o.net.velocity(0, 1);
            return m.c * x * x + (m.d - m.a) * x * v - m.b * v * v;
        };
        double q0 = Q();
        o.run(1000000);
        EXPECT_NEAR(Q() / q0, 1.0, 1e-9) << name(scheme);
    }
}

// Damping with several force evaluations per step: the decay of x'' + (D/M) x' + (K/M) x = 0,
// in 1D and (radially, through the velocity along the link) in 2D and 3D. The kicks take
// the damper at the velocity they start from (first order in D h), so the schemes
// converge to it as sub-steps grow; Verlet at 64 sub-steps is within 1e-5.
template <int Dim> void checkDampedDecay() {
    const double K = 0.02, M = 1.0, D = 0.004, L0 = 2.0;
    const double zeta = D / (2 * M), wd = std::sqrt(K / M - zeta * zeta);
    for (Scheme scheme : { Scheme::Verlet, Scheme::ForestRuth }) {
        double err[2] = { 0, 0 };
        for (int k = 0; k < 2; ++k) {
            Oscillator<Dim, double> o(scheme, k == 0 ? 16 : 64, K, M, 0.5, D, float(L0));
            std::vector<double> x = o.run(4000, float(L0));
            for (int s : { 999, 1999, 3999 }) {
                double t = s + 1;
                double exact = 0.5 * std::exp(-zeta * t) * (std::cos(wd * t) + zeta / wd * std::sin(wd * t));
                err[k] = std::max(err[k], std::fabs(x[std::size_t(s)] - exact));
            }
        }
        EXPECT_LT(err[1] * 3, err[0]) << Dim << "D " << name(scheme) << ": converges";
        if (scheme == Scheme::Verlet) {
            EXPECT_LT(err[1], 1e-5) << Dim << "D";
        }
    }
}

TEST(Integrators, DampedOscillatorMatchesAnalytic) {
    checkDampedDecay<1>();
    checkDampedDecay<2>();
    checkDampedDecay<3>();
}

// float state rounds, double keeps the discrete energy Q (see above) to 1e-10 over 10^5
// Forest-Ruth steps, at least 100 times better than float.
TEST(Integrators, DoubleStateIsMoreAccurate) {
    const double K = 0.1, M = 1.0;
    Mat m = stepMatrix(Scheme::ForestRuth, double(float(K)) / M, 1.0); // the link holds a float
    auto drift = [&](auto& o) {
        auto Q = [&]() {
            double x = o.net.position(0, 1), v = o.net.velocity(0, 1);
            return m.c * x * x + (m.d - m.a) * x * v - m.b * v * v;
        };
        double q0 = Q();
        o.run(100000);
        return std::fabs(Q() / q0 - 1.0);
    };
    Oscillator<1, float> f(Scheme::ForestRuth, 1, K, M, 1.0);
    Oscillator<1, double> d(Scheme::ForestRuth, 1, K, M, 1.0);
    double ef = drift(f), ed = drift(d);
    EXPECT_LT(ed, 1e-10);
    EXPECT_LT(ed * 100, ef);
}

// pmpd's step in the generic scheme path (sub-steps 1, forced through schemeStep by a
// different scheme then back) and the exact path agree, and double state follows the
// float path closely.
TEST(Integrators, PmpdStepInDoubleFollowsFloat) {
    Oscillator<2, float> f(Scheme::Pmpd, 1, 0.2, 1.0, 0.3, 0.01, 1.f);
    Oscillator<2, double> d(Scheme::Pmpd, 1, 0.2, 1.0, 0.3, 0.01, 1.f);
    std::vector<double> xf = f.run(2000, 1.f), xd = d.run(2000, 1.f);
    for (std::size_t s = 0; s < xf.size(); ++s) {
        ASSERT_NEAR(xf[s], xd[s], 1e-4) << s;
    }
}
