// The implicit scheme (mss_implicit.hpp, mss_implicit_factor.hpp) against references
// computed here: the trapezoidal rule's warped frequencies 2 atan(w h / 2) / h of the
// chain's analytic eigenfrequencies (and of a non-uniform chain's, from Eigen's dense
// generalised eigensolver), energy conservation far past the explicit limit, agreement
// with pmpd's step and with velocity Verlet, live parameter changes against the split
// scheme's own 2x2 amplification matrix, and malformed or stale factors.
#include "mss_implicit_factor.hpp"
#include "model_packer.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

using mss::Scheme;
using mss_test::Packer;

// A model (packed), its factor, the network loaded from it and the solver attached.
template <int Dim, typename Real> struct Implicit {
    std::vector<float> model, factor;
    std::vector<char> netMemory, solverMemory;
    mss::Network<Dim, Real> net;
    mss::ImplicitSolver<Dim, Real> solver;
    mss::implicit::FactorSummary summary;

    explicit Implicit(const Packer& p, bool attach = true) : model(p.pack()) {
        mss::ModelHeader h;
        mss::Error err;
        EXPECT_TRUE(mss::readHeader(model.data(), long(model.size()), h, err)) << err.text();
        netMemory.resize(mss::Network<Dim, Real>::bytesNeeded(h.counts));
        EXPECT_TRUE(net.init(netMemory.data(), netMemory.size(), h.counts));
        EXPECT_TRUE(mss::loadModel(model.data(), long(model.size()), p.inlets, p.outlets, net, err)) << err.text();
        EXPECT_TRUE(mss::implicit::makeFactor(model.data(), long(model.size()), factor, summary, err)) << err.text();
        if (attach) {
            EXPECT_TRUE(load(factor)) << lastError;
        }
    }

    std::string lastError;
    bool load(const std::vector<float>& f) {
        mss::Error err;
        mss::implicit::FactorHeader fh;
        bool ok = mss::implicit::readFactorHeader(f.data(), long(f.size()), fh, err);
        if (ok) {
            solverMemory.assign(mss::ImplicitSolver<Dim, Real>::bytesNeeded(fh), 0);
            ok = solver.init(solverMemory.data(), solverMemory.size(), f.data(), fh, net, err);
        }
        if (ok)
            solver.attach(net);
        lastError = err.text();
        return ok;
    }

    void run(int n) {
        float out[1];
        float* outs[1] = { out };
        net.process(nullptr, nullptr, 0, outs, 0, n, 1);
    }

    // Positions of `mass` on `axis` after each of n steps.
    std::vector<double> trace(int n, int mass, int axis = 0) {
        std::vector<double> x;
        for (int s = 0; s < n; ++s) {
            run(1);
            x.push_back(double(net.position(axis, mass)));
        }
        return x;
    }
};

// A fixed-fixed chain: masses 0 and N+1 fixed, N mobile ones (masses M[i], links K[i]),
// displaced by shape[i] (1D, or along y in 2D/3D with rest length 0).
Packer chain(int dim, const std::vector<double>& M, const std::vector<double>& K, const std::vector<double>& shape,
             Scheme scheme = Scheme::Implicit, int substeps = 1, double D = 0.0) {
    Packer p;
    p.dim = dim;
    p.inlets = p.outlets = 0;
    p.scheme = float(int(scheme));
    p.substeps = float(substeps);
    const int N = int(M.size());
    for (int i = 0; i < N + 2; ++i) {
        bool end = i == 0 || i == N + 1;
        std::vector<float> x { float(i) };
        if (dim == 1)
            x[0] = end ? 0.f : float(shape[std::size_t(i - 1)]);
        else
            x.push_back(end ? 0.f : float(shape[std::size_t(i - 1)]));
        p.mass(end ? 0.f : float(M[std::size_t(i - 1)]), x, {}, {}, 0.f, 0.f);
    }
    for (int i = 0; i <= N; ++i)
        p.links.push_back({ float(i), float(i + 1), float(K[std::size_t(i)]), float(D), 0.f, 0.f });
    for (auto& l : p.links)
        if (dim > 1) // 2D/3D: rest length 0, the x offsets make each link 1 long at rest
            l[4] = 0.f;
    return p;
}

// cos(w) of a pure sinusoid x_n, by least squares on x_{n+1} + x_{n-1} = 2 cos(w) x_n.
double cosOmega(const std::vector<double>& x) {
    double num = 0, den = 0;
    for (std::size_t n = 1; n + 1 < x.size(); ++n) {
        num += x[n] * (x[n + 1] + x[n - 1]);
        den += 2 * x[n] * x[n];
    }
    return num / den;
}

double warped(double w, int substeps) { // the trapezoidal rule's frequency, rad/step
    double h = 1.0 / substeps;
    return 2.0 / h * std::atan(w * h / 2.0);
}

} // namespace

// Each mode of a uniform fixed-fixed chain rings at the trapezoidal warp of the chain's
// analytic eigenfrequency w_j = 2 sqrt(K/M) sin(j pi / (2 (N + 1))), at small and at
// huge K/M (1e3: w up to 63 rad/step, far past pmpd's limit of 2), with 1 and 3 sub-steps.
TEST(Implicit, ChainModesAreTheWarpedAnalyticOnes) {
    const int N = 12;
    for (double KMd : { 0.05, 1e3 })
        for (int sub : { 1, 3 })
            for (int j : { 1, 4, N }) {
                const double KM = double(float(KMd)); // the link holds a float
                std::vector<double> shape;
                for (int i = 1; i <= N; ++i)
                    shape.push_back(std::sin(j * mss::kPi * i / (N + 1)));
                Implicit<1, double> m(chain(1, std::vector<double>(N, 1.0), std::vector<double>(N + 1, KM), shape,
                                            Scheme::Implicit, sub));
                double w = 2 * std::sqrt(KM) * std::sin(j * mss::kPi / (2.0 * (N + 1)));
                double measured = std::acos(cosOmega(m.trace(4000, 3)));
                double expected = warped(w, sub); // per sample (sub sub-steps), seen folded into [0, pi]
                EXPECT_NEAR(measured, std::acos(std::cos(expected)), 1e-7)
                    << "K/M " << KM << " sub " << sub << " mode " << j;
                if (expected < mss::kPi) { // against the continuous-time chain: flat by the warp, in cents
                    double cents = 1200 * std::log2(measured / w);
                    EXPECT_NEAR(cents, 1200 * std::log2(expected / w), 1e-3);
                    EXPECT_LT(cents, 0.0);
                }
            }
}

// A non-uniform chain in 1D and (rest length 0, transverse) in 2D and 3D: each mode of
// the generalised eigenproblem K u = w^2 M u (Eigen's dense solver, not the engine's
// matrices) rings at 2 atan(w / 2) when started from its shape.
template <int Dim> void checkNonUniformChain() {
    const int N = 9;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> um(0.5, 2.0), uk(10.0, 400.0);
    std::vector<double> M, K;
    for (int i = 0; i < N; ++i)
        M.push_back(double(float(um(rng))));
    for (int i = 0; i <= N; ++i)
        K.push_back(double(float(uk(rng))));
    Eigen::MatrixXd Km = Eigen::MatrixXd::Zero(N, N), Mm = Eigen::MatrixXd::Zero(N, N);
    for (int i = 0; i < N; ++i) {
        Mm(i, i) = M[std::size_t(i)];
        Km(i, i) = K[std::size_t(i)] + K[std::size_t(i + 1)];
        if (i + 1 < N)
            Km(i, i + 1) = Km(i + 1, i) = -K[std::size_t(i + 1)];
    }
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Km, Mm);
    for (int j : { 0, 4, N - 1 }) {
        std::vector<double> shape;
        for (int i = 0; i < N; ++i)
            shape.push_back(es.eigenvectors()(i, j) / es.eigenvectors().col(j).cwiseAbs().maxCoeff());
        // (the float positions hold the eigenvector to 1e-7: the other modes stay that small)
        Implicit<Dim, double> m(chain(Dim, M, K, shape));
        int probe = 1;
        for (int i = 0; i < N; ++i)
            if (std::fabs(shape[std::size_t(i)]) > std::fabs(shape[std::size_t(probe - 1)]))
                probe = i + 1;
        double w = std::sqrt(es.eigenvalues()(j));
        double measured = std::acos(cosOmega(m.trace(6000, probe, Dim == 1 ? 0 : 1)));
        EXPECT_NEAR(measured, 2 * std::atan(w / 2), 2e-5) << Dim << "D mode " << j;
    }
}

TEST(Implicit, NonUniformChainModes1D) { checkNonUniformChain<1>(); }
TEST(Implicit, NonUniformChainModes2D) { checkNonUniformChain<2>(); }
TEST(Implicit, NonUniformChainModes3D) { checkNonUniformChain<3>(); }

namespace {

// A membrane: a G x G grid of masses (border fixed), links to the 4 neighbours. 1D
// (transverse displacement) or 3D (rest length 0, displaced along z).
template <int Dim> Packer membrane(int G, double K, double M, double D, unsigned seed) {
    Packer p;
    p.dim = Dim;
    p.inlets = p.outlets = 0;
    p.scheme = float(int(Scheme::Implicit));
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int r = 0; r < G; ++r)
        for (int c = 0; c < G; ++c) {
            bool border = r == 0 || c == 0 || r == G - 1 || c == G - 1;
            float z = border ? 0.f : float(u(rng));
            std::vector<float> x = Dim == 1 ? std::vector<float> { z } : std::vector<float> { float(c), float(r), z };
            p.mass(border ? 0.f : float(M), x, {}, {}, 0.f, 0.f);
        }
    auto at = [G](int r, int c) { return float(r * G + c); };
    for (int r = 0; r < G; ++r)
        for (int c = 0; c < G; ++c) {
            if (c + 1 < G)
                p.links.push_back({ at(r, c), at(r, c + 1), float(K), float(D), 0.f, 0.f });
            if (r + 1 < G)
                p.links.push_back({ at(r, c), at(r + 1, c), float(K), float(D), 0.f, 0.f });
        }
    return p;
}

// The energy of a linear network: kinetic plus every link's K e^2 / 2, e the per-axis stretch.
template <int Dim, typename Real> double energy(const mss::Network<Dim, Real>& net) {
    double E = 0;
    for (int i = 0; i < net.numMasses(); ++i)
        if (net.isMobile(i))
            for (int a = 0; a < Dim; ++a)
                E += 0.5 * net.massM(i) * double(net.velocity(a, i)) * double(net.velocity(a, i));
    for (int l = 0; l < net.numLinks(); ++l)
        for (int a = 0; a < Dim; ++a) {
            double e = double(net.position(a, net.linkA(l))) - double(net.position(a, net.linkB(l)));
            if (Dim == 1)
                e -= net.linkRest(l);
            else if (a < 2) // the grid's rest offsets lie in x and y
                continue;
            E += 0.5 * net.linkK(l) * e * e;
        }
    return E;
}

} // namespace

// A stiff membrane (K/M = 1e3 per sample, 500 times pmpd's limit): without damping the
// trapezoidal rule keeps the energy exactly (to rounding: it never grows), with damping
// it only decreases; Verlet on the same membrane diverges. 1D and 3D.
template <int Dim> void checkStiffMembrane() {
    {
        Implicit<Dim, double> m(membrane<Dim>(8, 1e3, 1.0, 0.0, 3));
        double E0 = energy(m.net), Emax = E0;
        for (int b = 0; b < 200; ++b) {
            m.run(100);
            Emax = std::fmax(Emax, energy(m.net));
        }
        EXPECT_GT(E0, 1.0);
        EXPECT_LT(Emax / E0 - 1, 1e-10) << Dim << "D";
        EXPECT_NEAR(energy(m.net) / E0, 1.0, 1e-10);
    }
    if (Dim == 1) {
        Implicit<Dim, double> m(membrane<Dim>(8, 1e3, 1.0, 2.0, 3));
        double prev = energy(m.net);
        for (int b = 0; b < 100; ++b) {
            m.run(10);
            double E = energy(m.net);
            EXPECT_LE(E, prev * (1 + 1e-12));
            prev = E;
        }
        EXPECT_LT(prev, 1e-3 * energy(Implicit<Dim, double>(membrane<Dim>(8, 1e3, 1.0, 2.0, 3)).net));
    }
    Packer v = membrane<Dim>(8, 1e3, 1.0, 0.0, 3);
    v.scheme = float(int(Scheme::Verlet));
    Implicit<Dim, double> explicitRun(v, false);
    explicitRun.run(200);
    EXPECT_FALSE(explicitRun.net.isFinite() && energy(explicitRun.net) < 1e6) << "the test is not past the limit";
}

TEST(Implicit, StiffMembraneKeepsItsEnergy1D) { checkStiffMembrane<1>(); }
TEST(Implicit, StiffMembraneKeepsItsEnergy3D) { checkStiffMembrane<3>(); }

// At small K/M the implicit scheme and pmpd's step solve the same model: a damped,
// plucked chain agrees to 1% of its amplitude over 3000 samples; float state follows
// double state.
TEST(Implicit, AgreesWithPmpdStepAtSmallStiffness) {
    const int N = 10;
    std::vector<double> shape;
    for (int i = 1; i <= N; ++i)
        shape.push_back(i <= 3 ? i / 3.0 : (N + 1 - i) / double(N - 2));
    auto p = chain(1, std::vector<double>(N, 1.0), std::vector<double>(N + 1, 1e-3), shape, Scheme::Implicit, 1, 2e-4);
    Implicit<1, double> imp(p);
    auto q = p;
    q.scheme = float(int(Scheme::Pmpd));
    Implicit<1, double> pmpd(q, false);
    Implicit<1, float> impFloat(p);
    std::vector<double> a = imp.trace(3000, 3), b = pmpd.trace(3000, 3), c = impFloat.trace(3000, 3);
    double diff = 0, diffFloat = 0, peak = 0;
    for (std::size_t s = 0; s < a.size(); ++s) {
        diff = std::fmax(diff, std::fabs(a[s] - b[s]));
        diffFloat = std::fmax(diffFloat, std::fabs(a[s] - c[s]));
        peak = std::fmax(peak, std::fabs(b[s]));
    }
    EXPECT_GT(peak, 0.3);
    EXPECT_LT(diff, 0.01 * peak);
    EXPECT_GT(diff, 1e-6 * peak) << "two different schemes cannot agree exactly";
    EXPECT_LT(diffFloat, 1e-5 * peak);
}

// With nothing linear (NLlinks only, and 2D links with a rest length) the implicit
// scheme is velocity Verlet, sample for sample; with both kinds mixed it converges to
// the same solution as Verlet at many sub-steps.
TEST(Implicit, ExplicitPartIsVerlet) {
    Packer p;
    p.dim = 2;
    p.inlets = p.outlets = 0;
    p.scheme = float(int(Scheme::Implicit));
    p.mass(0.f, { 0.f, 0.f }, {}, {}, 0.f, 0.f);
    p.mass(1.f, { 1.2f, 0.1f }, {}, {}, 0.f, 0.f);
    p.mass(2.f, { 2.1f, -0.3f }, {}, {}, 0.f, 0.f);
    p.links.push_back({ 0.f, 1.f, 0.2f, 0.01f, 1.f, 1.f });
    p.nlLinks.push_back({ 1.f, 2.f, 0.1f, 0.02f, 1.5f, 1.f, 0.f, 100.f, 1.f });
    Implicit<2, double> imp(p);
    EXPECT_EQ(imp.summary.links, 0);
    auto q = p;
    q.scheme = float(int(Scheme::Verlet));
    Implicit<2, double> ver(q, false);
    for (int s = 0; s < 2000; ++s) {
        imp.run(1);
        ver.run(1);
        for (int i = 0; i < 3; ++i)
            for (int a = 0; a < 2; ++a) {
                ASSERT_EQ(imp.net.position(a, i), ver.net.position(a, i)) << "sample " << s;
            }
    }

    // Mixed 1D: a chain (implicit) with an NLlink across it (explicit).
    const int N = 8;
    auto mixed = chain(1, std::vector<double>(N, 1.0), std::vector<double>(N + 1, 0.05),
                       std::vector<double>(N, 0.0), Scheme::Implicit, 1, 0.001);
    mixed.masses[3][2] = 0.5f; // initial velocity of mass 3
    mixed.nlLinks.push_back({ 2.f, 6.f, 0.02f, 0.f, 3.f, 0.f, -100.f, 100.f, 0.f });
    auto reference = mixed;
    reference.scheme = float(int(Scheme::Verlet));
    reference.substeps = 64.f;
    Implicit<1, double> ref(reference, false);
    std::vector<double> r = ref.trace(400, 4);
    double err[2], peak = 0;
    for (int k = 0; k < 2; ++k) {
        auto q = mixed;
        q.substeps = float(4 << k);
        Implicit<1, double> a(q);
        EXPECT_EQ(a.summary.links, N + 1);
        std::vector<double> x = a.trace(400, 4);
        err[k] = 0;
        for (std::size_t s = 0; s < r.size(); ++s) {
            err[k] = std::fmax(err[k], std::fabs(x[s] - r[s]));
            peak = std::fmax(peak, std::fabs(r[s]));
        }
    }
    EXPECT_LT(err[1], 0.1 * peak);
    EXPECT_NEAR(err[0] / err[1], 4.0, 1.0) << "second order";
}

namespace {

// The split scheme on one oscillator (mass M_c, factored K_f, M_f; current K_c): one
// step's 2x2 matrix, written out independently of the engine. Returns cos(w) (trace / 2)
// and the determinant.
void splitMatrix(double Kc, double Kf, double Mc, double Mf, double& halfTrace, double& det) {
    auto step = [&](double x, double v, double& xo, double& vo) {
        auto kick = [&](double xx, double& vv) { vv += 0.5 * (-Kc * xx / Mc + Kf * xx / Mf); };
        kick(x, v);
        double a = -Kf * x / Mf;
        double r = -Kf * (v + 0.5 * a);
        double da = r / (Mf + 0.25 * Kf);
        double dv = a + 0.5 * da;
        x += v + 0.5 * dv;
        v += dv;
        kick(x, v);
        xo = x;
        vo = v;
    };
    double a, b, c, d;
    step(1, 0, a, c);
    step(0, 1, b, d);
    halfTrace = (a + d) / 2;
    det = a * d - b * c;
}

} // namespace

// Stiffness and mass changed live (commands, parameter bindings) after factoring: the
// difference runs explicitly. Lowering K or raising M stays stable at any amount;
// raising K by an excess within the explicit limit too, beyond it the model grows (and
// the UGen's divergence handling takes over). The measured frequency is the split
// scheme's own, from its 2x2 matrix.
TEST(Implicit, LiveChangesRunTheDifferenceExplicitly) {
    const double Kf = 500.0;
    struct Case {
        double Kc, Mc;
    };
    for (Case c : { Case { 250.0, 1.0 }, Case { 5.0, 1.0 }, Case { 500.0, 4.0 }, Case { 502.0, 1.0 } }) {
        Packer p = chain(1, { 1.0 }, { Kf, 0.0 }, { 1.0 });
        Implicit<1, double> m(p);
        m.net.setLinkK(0, float(c.Kc));
        m.net.setMass(1, float(c.Mc));
        EXPECT_FALSE(m.solver.valuesCurrent());
        double ht, det;
        splitMatrix(c.Kc, Kf, c.Mc, 1.0, ht, det);
        ASSERT_LT(std::fabs(ht), 1.0) << "stable by theory";
        EXPECT_NEAR(det, 1.0, 1e-12);
        std::vector<double> x = m.trace(3000, 1);
        EXPECT_NEAR(cosOmega(x), ht, 1e-9) << c.Kc << " " << c.Mc;
        double peak = 0;
        for (double q : x)
            peak = std::fmax(peak, std::fabs(q));
        EXPECT_LT(peak, 2.0);
        EXPECT_FALSE(m.solver.stale());
    }
    // Beyond the limit: K raised by 10 (excess K/M 10 > 4).
    double ht, det;
    splitMatrix(510.0, Kf, 1.0, 1.0, ht, det);
    EXPECT_GT(std::fabs(ht), 1.0);
    Implicit<1, double> m(chain(1, { 1.0 }, { Kf, 0.0 }, { 1.0 }));
    m.net.setLinkK(0, 510.f);
    m.run(2000);
    EXPECT_FALSE(m.net.isFinite() && std::fabs(m.net.position(0, 1)) < 1e3);
}

// A factor that does not fit the model is refused with a reason: another mass count,
// other sub-steps, a corrupted order, columns, rows or pivot, a truncated or non-finite
// one. A network set to the implicit scheme without a (valid) factor runs pmpd's step.
TEST(Implicit, RefusesMalformedOrStaleFactors) {
    const int N = 6;
    std::vector<double> shape(N, 0.0);
    shape[2] = 0.5;
    Packer p = chain(1, std::vector<double>(N, 1.0), std::vector<double>(N + 1, 0.3), shape);
    Implicit<1, double> m(p, false);
    const std::vector<float> good = m.factor;
    const mss::implicit::FactorOffsets o([&] {
        mss::implicit::FactorHeader h;
        mss::Error err;
        EXPECT_TRUE(mss::implicit::readFactorHeader(good.data(), long(good.size()), h, err));
        return h;
    }());
    ASSERT_GT(good[mss::implicit::HNnz], 0.f);
    struct Bad {
        const char* what;
        long at;
        float value;
        const char* says;
    };
    const Bad cases[] = {
        { "magic", 0, 1.f, "no implicit factor" },
        { "version", 1, 9.f, "version" },
        { "masses", mss::implicit::HMasses, float(N + 3), "another model" },
        { "sub-steps", mss::implicit::HSubsteps, 2.f, "sub-steps" },
        { "dof", o.dofMass, 0.f, "mobile mass" },
        { "order", o.order + 1, good[std::size_t(o.order)], "permutation" },
        { "column", o.colStart + 1, 1e6f, "column" },
        { "row", o.row, 0.f, "below the diagonal" },
        { "pivot", o.dValue, -1.f, "pivot" },
        { "nan", o.lValue, NAN, "non-finite" },
        { "encoding", o.lValue + 1, 0.5f, "encoded" },
        { "link", o.links, 99.f, "link" },
        { "mass value", o.massM, 0.f, "not positive" },
    };
    for (const Bad& b : cases) {
        std::vector<float> f = good;
        f[std::size_t(b.at)] = b.value;
        if (b.at == o.dValue) { // -1.0 exactly
            mss::implicit::encodeDouble(-1.0, &f[std::size_t(b.at)]);
        }
        EXPECT_FALSE(m.load(f)) << b.what;
        EXPECT_NE(m.lastError.find(b.says), std::string::npos) << b.what << ": " << m.lastError;
    }
    std::vector<float> truncated(good.begin(), good.end() - 1);
    EXPECT_FALSE(m.load(truncated));
    EXPECT_NE(m.lastError.find("truncated"), std::string::npos) << m.lastError;

    // Another model's factor (one mass more).
    Packer other = chain(1, std::vector<double>(N + 1, 1.0), std::vector<double>(N + 2, 0.3),
                         std::vector<double>(N + 1, 0.0));
    Implicit<1, double> o2(other, false);
    EXPECT_FALSE(m.load(o2.factor));
    EXPECT_NE(m.lastError.find("another model"), std::string::npos) << m.lastError;

    // No factor: the implicit scheme runs pmpd's step (symplectic Euler), sample for sample.
    Packer q = p;
    q.scheme = float(int(Scheme::Pmpd));
    q.substeps = 2.f; // through schemeStep, as the fallback
    Implicit<1, double> none(p, false), pmpd(q, false);
    none.net.setScheme(Scheme::Implicit, 2);
    for (int s = 0; s < 500; ++s) {
        none.run(1);
        pmpd.run(1);
        ASSERT_EQ(none.net.position(0, 3), pmpd.net.position(0, 3));
    }

    // Stale at run time: a mass made fixed. The solver says so, the network runs pmpd's
    // step (stays finite and bounded), and recovers when the mass is mobile again.
    Implicit<1, double> live(p);
    live.run(10);
    EXPECT_FALSE(live.solver.stale());
    live.net.setMass(3, 0.f);
    live.run(100);
    EXPECT_TRUE(live.solver.stale());
    EXPECT_TRUE(live.net.isFinite());
    live.net.setMass(3, 1.f);
    live.solver.clearStale();
    live.run(100);
    EXPECT_FALSE(live.solver.stale());
}

// The factor is deterministic, and covers what the table in mss_implicit.hpp says:
// 1D every link with K, D >= 0; 2D links with rest length 0 only; negative K explicit.
TEST(Implicit, FactorIsDeterministicAndSelectsTheLinearLinks) {
    Packer p = membrane<1>(6, 10.0, 1.0, 0.1, 5);
    Implicit<1, double> a(p), b(p);
    EXPECT_EQ(a.factor, b.factor);
    EXPECT_EQ(a.summary.links, a.summary.modelLinks - 4 * 5); // the border's links join two fixed masses
    Packer q = p;
    q.links[7][2] = -1.f; // negative stiffness: explicit
    Implicit<1, double> c(q);
    EXPECT_EQ(c.summary.links, a.summary.links - 1);
    Packer r;
    r.dim = 2;
    r.inlets = r.outlets = 0;
    r.mass(0.f, { 0.f, 0.f }, {}, {}, 0.f, 0.f);
    r.mass(1.f, { 1.f, 0.f }, {}, {}, 0.f, 0.f);
    r.mass(1.f, { 2.f, 0.f }, {}, {}, 0.f, 0.f);
    r.links.push_back({ 0.f, 1.f, 1.f, 0.f, 0.f, 0.f });
    r.links.push_back({ 1.f, 2.f, 1.f, 0.f, 1.f, 1.f });
    Implicit<2, double> d(r);
    EXPECT_EQ(d.summary.links, 1);
    EXPECT_EQ(d.summary.dofs, 2);
}

// The factor travels in the model's implicit factor section (what the mssImplicit BufGen
// writes): other sections are kept, a second run replaces the section instead of adding
// one, and the section holds exactly the factor of the model.
TEST(Implicit, FactorSectionReplacesItselfAndKeepsTheOthers) {
    Packer p = chain(1, std::vector<double>(5, 1.0), std::vector<double>(6, 2.0), { 0.1, 0.2, 0.3, 0.2, 0.1 });
    mss_test::ReadoutSection r;
    r.selection(0, { 1, 2, 3 });
    p.readout = r.d;
    const std::vector<float> model = p.pack();
    std::vector<float> once, twice, factor;
    mss::implicit::FactorSummary sum;
    mss::Error err;
    ASSERT_TRUE(mss::implicit::modelWithFactor(model.data(), long(model.size()), once, sum, err)) << err.text();
    ASSERT_TRUE(mss::implicit::modelWithFactor(once.data(), long(once.size()), twice, sum, err)) << err.text();
    EXPECT_EQ(once, twice);
    ASSERT_TRUE(mss::implicit::makeFactor(model.data(), long(model.size()), factor, sum, err));
    mss::ModelHeader h;
    ASSERT_TRUE(mss::readHeader(once.data(), long(once.size()), h, err)) << err.text();
    long at = 0, n = 0;
    ASSERT_TRUE(mss::implicit::findFactor(h, at, n));
    EXPECT_EQ(std::vector<float>(once.begin() + at, once.begin() + at + n), factor);
    ASSERT_EQ(h.readoutSize, int(r.d.size()));
    EXPECT_EQ(std::vector<float>(once.begin() + h.readoutOffset, once.begin() + h.readoutOffset + h.readoutSize), r.d);
    EXPECT_EQ(std::vector<float>(once.begin(), once.begin() + h.modelSize),
              std::vector<float>(model.begin(), model.begin() + h.modelSize));
}

// The factorisation's work cap, checked after the symbolic analysis and before any value
// is computed. A densely linked model (every pair of n mobile masses linked) has a full
// factor whatever the ordering: its columns hold n - 1, n - 2, ..., 0 entries below the
// diagonal, n (n - 1) / 2 in all, and the work (their squares' sum) is (n - 1) n (2n - 1) / 6;
// a chain's columns hold one entry each. Refused beyond the cap with the work in the
// message; the model then keeps no factor.
TEST(Implicit, RefusesFactorisationsBeyondTheWorkCap) {
    auto dense = [](int n) {
        Packer p = chain(1, std::vector<double>(std::size_t(n), 1.0), std::vector<double>(std::size_t(n) + 1, 0.1),
                         std::vector<double>(std::size_t(n), 0.01));
        for (int a = 1; a <= n; ++a)
            for (int b = a + 2; b <= n; ++b)
                p.links.push_back({ float(a), float(b), 0.01f, 0.f, 0.f, 0.f });
        return p;
    };
    auto work = [](double n) { return (n - 1) * n * (2 * n - 1) / 6; };
    std::vector<float> out;
    mss::implicit::FactorSummary sum;
    mss::Error err;
    Packer p40 = dense(40);
    std::vector<float> model = p40.pack();
    ASSERT_TRUE(mss::implicit::makeFactor(model.data(), long(model.size()), out, sum, err, 0)) << err.text();
    EXPECT_EQ(sum.nnz, 40 * 39 / 2);
    ASSERT_TRUE(mss::implicit::makeFactor(model.data(), long(model.size()), out, sum, err, work(40)))
        << err.text(); // the cap itself is allowed
    EXPECT_FALSE(mss::implicit::makeFactor(model.data(), long(model.size()), out, sum, err, work(40) - 1));
    const std::string expected = "would take 2.054e+04 multiply-adds (780 factor entries, 40 mobile masses, "
        + std::to_string(p40.links.size()) + " linear links); the cap is 2.054e+04";
    EXPECT_NE(std::string(err.text()).find(expected), std::string::npos) << err.text();
    // the default cap, 1e9: a dense model of 1450 masses (1.01e9) is refused
    ASSERT_GT(work(1450), mss::implicit::kDefaultMaxWork);
    model = dense(1450).pack();
    EXPECT_FALSE(mss::implicit::modelWithFactor(model.data(), long(model.size()), out, sum, err)) << "factored";
    EXPECT_NE(std::string(err.text()).find("would take 1.015e+09 multiply-adds (1050525 factor entries"),
              std::string::npos)
        << err.text();
    EXPECT_EQ(out.size(), model.size()); // the model alone, without a factor section
    // while a long chain is far below it
    model = chain(1, std::vector<double>(5000, 1.0), std::vector<double>(5001, 0.1), std::vector<double>(5000, 0.0))
                .pack();
    ASSERT_TRUE(mss::implicit::modelWithFactor(model.data(), long(model.size()), out, sum, err)) << err.text();
    EXPECT_EQ(sum.nnz, 4999);
}
