// MSS engine: modal synthesis of a linear time-invariant model.
//
// computeModes (off the real-time thread: it allocates, and uses Eigen) linearises a
// model buffer around its initial state, eigen-decomposes the state-space matrix
//     z = (x - x_eq, v),  z' = A z + B u,  A = [0 I; -M^-1 K  -M^-1 C],  B = [0; M^-1 F]
// (K, C: the links' tangent stiffness and damping, F: the force inputs) and writes the
// damped modes (with classical damping the same modes come from the symmetric problem
// M^-1/2 K M^-1/2: classicalModes; otherwise from A itself: generalModes), each advanced
// exactly over a sample (q <- e^(lambda T) q, inputs held over the sample:
// + (e^(lambda T) - 1) / lambda b u). Truncation: modes above maxHz,
// and modes whose coupling to the inputs, the initial state and the outputs is below
// minDb of the strongest, are dropped. ModalBank synthesises them (RT-safe, memory
// handed in). Time is in steps (one loop of one sample), as for Network.
//
// What is linear: links, NLlinks linearised at their initial deformation (Pow = 1:
// exactly), force inputs, position and speed outputs. Not modelled: position inputs,
// speed-norm outputs, DEnv, bounds (a model using them is refused, with the reason).
//
// Modes buffer (floats):
//   header (8)  0 magic 7337  1 version 1  2 modes kept  3 inlets  4 outlets
//               5 modes before truncation  6 steps per sample  7 the scene reduction's
//               predicted error (Options::maxError; 0: none)
//   offsets     one per outlet: the outputs at equilibrium
//   modes       per mode: p (re hi, re lo, im hi, im lo: e^(lambda T) in double as two
//               floats each), g (re, im), weight (2: a conjugate pair, 1: real),
//               q0 (re, im), b (re, im) per inlet, c (re, im) per outlet, frequency (Hz)
#pragma once

#include "mss_model_format.hpp"

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

namespace mss {
namespace modal {

constexpr float kMagic = 7337.f;
constexpr int kVersion = 1;
constexpr int kHeaderSize = 8;
// At most this many inlets and outlets (MSSModal's outputs): a model header may declare
// up to 2^24, which would only make the decomposition's matrices huge.
constexpr int kMaxPorts = 256;

inline int modeSize(int inlets, int outlets) { return 4 + 2 + 1 + 2 + 2 * inlets + 2 * outlets + 1; }

// Size caps, in mobile degrees of freedom (masses x axes): both decompositions are dense
// and cost about n^3 (measured: MSSModes's help), and they run on the server's one
// non-real-time thread, which every asynchronous command waits for. A model whose damping
// is classical (the undamped modes diagonalise it: no damping, or damping proportional to
// the stiffness, as when every link has the same D/K) takes the symmetric n x n
// decomposition, far cheaper than the general 2n x 2n one the others need.
constexpr int kDefaultMaxDofs = 1200;       // classical damping
constexpr int kDefaultMaxDofsGeneral = 300; // any other damping
// The classical test: the modal damping matrix Phi^T C Phi is diagonal to this, relative to
// its largest diagonal entry. Floats' resolution (1e-7) lets through only damping that is
// classical up to rounding (measured 1e-14 there at 2000 DOF).
constexpr double kClassicalTolerance = 1e-9;

struct Options {
    double stepsPerSample = 1.0; // loops
    int maxDofs = kDefaultMaxDofs;               // cap with classical damping; 0: no cap
    int maxDofsGeneral = kDefaultMaxDofsGeneral; // cap otherwise; 0: no cap
    bool classicalPath = true; // false: always the general decomposition (tests, bench)
    double sampleRate = 48000.0;
    double maxHz = 0.0;          // 0: no frequency limit
    double minDb = -200.0;       // coupling threshold relative to the strongest mode
    // Reduction by the scene (issue 18): drop the modes whose share of the outputs' energy
    // (sceneEnergy: an impulse on every inlet and the initial state, heard at every outlet,
    // over `seconds`) is smallest, as long as the relative RMS error of the outputs they
    // leave out (the square root of their summed energy over the total) stays <= maxError.
    // 0: off. After maxHz and minDb.
    double maxError = 0.0;
    double seconds = 10.0; // the horizon of the energies (undamped modes: their energy up to it)
    void setCap(int dofs) { maxDofs = maxDofsGeneral = dofs; } // one cap for both (MSSModes's maxDofs)
};

struct Summary {
    int kept = 0;
    int total = 0;
    int sceneDropped = 0;        // modes dropped by maxError (after maxHz and minDb)
    double predictedError = 0.0; // the reduction's predicted relative RMS error of the outputs
    bool classical = false; // decomposed by the symmetric (classical damping) path
};

namespace detail {

// The linearised model: M x'' + C x' + K (x - x0) = f0 + F u, outputs Cpos x + Cvel v.
struct Linear {
    int n = 0;
    Eigen::MatrixXd K, C, F, Cpos, Cvel;
    Eigen::VectorXd x0, v0, f0, minv;
};

// A decomposition: the eigenvalues with Im >= 0 (a conjugate pair is its Im > 0 member),
// and per eigenvalue the initial modal state, the input gains and the output gains. Each
// mode's scale is the decomposition's own: products c b and c q0 are what is defined.
struct Modes {
    std::vector<std::complex<double>> lam;
    Eigen::VectorXcd q0;
    Eigen::MatrixXcd b; // eigenvalues x inlets
    Eigen::MatrixXcd c; // outlets x eigenvalues
    Eigen::VectorXd xeq;
};

inline bool movesFreely(Error& err) {
    return err.fail("the model moves freely (a rigid motion, no restoring force): fix a mass or add links");
}
inline bool degenerate(Error& err) {
    return err.fail("the model's modes are degenerate (critically damped modes): change a damping slightly");
}

// The general path: the non-symmetric 2n x 2n state-space matrix
// A = [0 I; -M^-1 K  -M^-1 C], its eigenvectors V and their inverse.
inline bool generalModes(const Linear& L, Modes& m, Error& err) {
    using Eigen::MatrixXcd;
    using Eigen::MatrixXd;
    const int n = L.n;
    // Equilibrium of the linearised forces f0 - K (x - x0).
    Eigen::FullPivLU<MatrixXd> klu(L.K);
    if (klu.rank() < n)
        return movesFreely(err);
    m.xeq = L.x0 + klu.solve(L.f0);
    MatrixXd A = MatrixXd::Zero(2 * n, 2 * n);
    A.topRightCorner(n, n).setIdentity();
    A.bottomLeftCorner(n, n) = -(L.minv.asDiagonal() * L.K);
    A.bottomRightCorner(n, n) = -(L.minv.asDiagonal() * L.C);
    MatrixXd B = MatrixXd::Zero(2 * n, L.F.cols());
    B.bottomRows(n) = L.minv.asDiagonal() * L.F;
    MatrixXd Cz(L.Cpos.rows(), 2 * n);
    Cz << L.Cpos, L.Cvel;
    Eigen::EigenSolver<MatrixXd> es(A);
    if (es.info() != Eigen::Success)
        return err.fail("the eigen-decomposition did not converge");
    MatrixXcd V = es.eigenvectors();
    Eigen::PartialPivLU<MatrixXcd> vlu(V);
    if (!(std::fabs(vlu.determinant()) > 0.0) || (vlu.inverse() * V - MatrixXcd::Identity(2 * n, 2 * n)).norm() > 1e-6)
        return degenerate(err);
    MatrixXcd Vinv = vlu.inverse();
    Eigen::VectorXd z0(2 * n);
    z0 << L.x0 - m.xeq, L.v0;
    Eigen::VectorXcd q0 = Vinv * z0;
    MatrixXcd Bq = Vinv * B;
    MatrixXcd Cq = Cz * V;
    std::vector<int> keep;
    for (int k = 0; k < 2 * n; ++k)
        if (es.eigenvalues()(k).imag() >= 0)
            keep.push_back(k);
    const int nk = int(keep.size());
    m.lam.resize(std::size_t(nk));
    m.q0.resize(nk);
    m.b.resize(nk, B.cols());
    m.c.resize(Cz.rows(), nk);
    for (int j = 0; j < nk; ++j) {
        m.lam[std::size_t(j)] = es.eigenvalues()(keep[std::size_t(j)]);
        m.q0(j) = q0(keep[std::size_t(j)]);
        m.b.row(j) = Bq.row(keep[std::size_t(j)]);
        m.c.col(j) = Cq.col(keep[std::size_t(j)]);
    }
    return true;
}

enum class Path { Done, NotClassical, NearCritical, Failed };
// A mode this close (relative) to critical damping goes to the general path.
constexpr double kNearCritical = 1e-6;

// The classical path: with S = M^-1/2 K M^-1/2 = U W U^T (symmetric), the mass-normalised
// modes Phi = M^-1/2 U. If Phi^T C Phi = U^T (M^-1/2 C M^-1/2) U is diagonal (d_k), each
// mode is the oscillator eta'' + d eta' + w^2 eta = Phi^T F u, whose state-space
// eigenvalues are l+- = (-d +- sqrt(d^2 - 4 w^2)) / 2 with eigenvectors (phi, l phi): the
// general path's answer, computed exactly from the symmetric problem.
inline Path classicalModes(const Linear& L, Modes& m, Error& err) {
    using Eigen::MatrixXd;
    using Eigen::VectorXd;
    using cd = std::complex<double>;
    const int n = L.n;
    const VectorXd s = L.minv.cwiseSqrt(); // M^-1/2
    Eigen::SelfAdjointEigenSolver<MatrixXd> es(s.asDiagonal() * L.K * s.asDiagonal());
    if (es.info() != Eigen::Success)
        return Path::NotClassical; // let the general path try
    const VectorXd& w2 = es.eigenvalues();
    const MatrixXd& U = es.eigenvectors();
    const double w2max = w2.cwiseAbs().maxCoeff();
    // K singular (to the same relative threshold as the general path's rank test)
    if (!(w2.cwiseAbs().minCoeff() > n * std::numeric_limits<double>::epsilon() * w2max)) {
        movesFreely(err);
        return Path::Failed;
    }
    // Damping in modal coordinates: R = (M^-1/2 C M^-1/2) U, d_k = u_k . R_k; diagonal iff
    // R_k = d_k u_k. C has a few entries per degree of freedom unless the model is densely
    // linked: a sparse product then, a dense one otherwise (n^3, as fast as the solve).
    const MatrixXd Cs = s.asDiagonal() * L.C * s.asDiagonal();
    const Eigen::SparseMatrix<double> sparseC = Cs.sparseView();
    const MatrixXd R = sparseC.nonZeros() * 8 > Eigen::Index(n) * n ? MatrixXd(Cs * U) : MatrixXd(sparseC * U);
    VectorXd d(n), off(n);
    for (int k = 0; k < n; ++k) {
        d(k) = U.col(k).dot(R.col(k));
        off(k) = (R.col(k) - d(k) * U.col(k)).norm();
    }
    if (off.maxCoeff() > kClassicalTolerance * d.cwiseAbs().maxCoeff())
        return Path::NotClassical;
    // x_eq = x0 + K^-1 f0, K^-1 = M^-1/2 U W^-1 U^T M^-1/2
    m.xeq = L.x0 + s.asDiagonal() * (U * (U.transpose() * s.asDiagonal() * L.f0).cwiseQuotient(w2));
    // modal initial state (eta = Phi^T M (x - x_eq) = U^T M^1/2 (x - x_eq)), input and output gains
    const VectorXd eta0 = U.transpose() * (L.x0 - m.xeq).cwiseQuotient(s);
    const VectorXd etav = U.transpose() * L.v0.cwiseQuotient(s);
    const MatrixXd phiF = U.transpose() * (s.asDiagonal() * L.F); // n x inlets
    const MatrixXd posPhi = L.Cpos * s.asDiagonal() * U, velPhi = L.Cvel * s.asDiagonal() * U; // outlets x n
    m.lam.clear();
    std::vector<int> of;  // the oscillator of each eigenvalue
    std::vector<cd> other, delta; // its other eigenvalue, and lam - other
    for (int k = 0; k < n; ++k) {
        const double disc = d(k) * d(k) - 4 * w2(k);
        const cd root = disc < 0 ? cd(0, std::sqrt(-disc)) : cd(std::sqrt(disc), 0);
        const cd lp = (-d(k) + root) / 2.0, lm = (-d(k) - root) / 2.0;
        // (nearly) critically damped: a double eigenvalue with one eigenvector, or a pair
        // whose coefficients cancel each other; left to the general path, whose
        // eigenvector test decides as it always did (refused when it can)
        if (!(std::abs(root) > kNearCritical * std::max(std::abs(lp), std::abs(lm))))
            return Path::NearCritical;
        m.lam.push_back(lp), of.push_back(k), other.push_back(lm), delta.push_back(root);
        if (disc >= 0) // overdamped: two real eigenvalues, both kept
            m.lam.push_back(lm), of.push_back(k), other.push_back(lp), delta.push_back(-root);
    }
    // (eta, eta') = q+ (1, l+) + q- (1, l-): q = (eta' - l_other eta) / (l - l_other)
    const int nk = int(m.lam.size());
    m.q0.resize(nk);
    m.b.resize(nk, L.F.cols());
    m.c.resize(L.Cpos.rows(), nk);
    for (int j = 0; j < nk; ++j) {
        const int k = of[std::size_t(j)];
        const cd lam = m.lam[std::size_t(j)], inv = 1.0 / delta[std::size_t(j)];
        m.q0(j) = (etav(k) - other[std::size_t(j)] * eta0(k)) * inv;
        m.b.row(j) = phiF.row(k).cast<cd>() * inv;
        m.c.col(j) = posPhi.col(k).cast<cd>() + lam * velPhi.col(k).cast<cd>();
    }
    return Path::Done;
}

// Mode k's energy in the outputs (issue 18, the reduction by the scene): the sum over
// outlets of its output's squares over N samples, for a unit impulse of force on every
// inlet (one sample: b T per inlet) plus the initial state (q0). A pair's output is
// 2 Re(c q): mean square 2 |c q|^2; a real mode's (c q)^2. Decay weights it: the geometric
// sum (1 - |p|^2N) / (1 - |p|^2), p = e^(lambda T) per sample (N for an undamped mode).
// Modes at different frequencies are treated as orthogonal (no cross terms).
inline double sceneEnergy(const Modes& M, int k, double weight, int inlets, int outlets, double T, double N) {
    const std::complex<double> lam = M.lam[std::size_t(k)];
    double amp = std::abs(M.q0(k));
    for (int i = 0; i < inlets; ++i)
        amp += std::abs(M.b(k, i)) * T;
    double c2 = 0;
    for (int o = 0; o < outlets; ++o)
        c2 += std::norm(M.c(o, k));
    const double r2 = std::exp(2 * lam.real() * T);
    const double life = r2 < 1 - 1e-12 ? -std::expm1(N * std::log(r2)) / (1 - r2) : N;
    return (weight > 1 ? 2.0 : 1.0) * c2 * amp * amp * life;
}

template <int Dim>
bool compute(const float* data, long size, const ModelHeader& h, const Options& opt, std::vector<float>& out,
             Summary& sum, Error& err, Modes* decomposition) {
    using Eigen::MatrixXd;
    using cd = std::complex<double>;
    // Load through the engine's own loader (validation included), in double.
    Capacity cap = h.counts;
    std::vector<char> memory(Network<Dim, double>::bytesNeeded(cap));
    Network<Dim, double> net;
    if (!net.init(memory.data(), memory.size(), cap))
        return err.fail("internal error: memory layout");
    if (!loadModel(data, size, h.inlets, h.outlets, net, err))
        return false;
    for (int k = 0; k < net.numInBindings(); ++k)
        if (net.inBinding(k).kind != InKind::Force)
            return err.fail("modal synthesis takes force inputs only (input binding %d drives a position)", k);
    for (int k = 0; k < net.numOutBindings(); ++k)
        if (net.outBinding(k).kind == OutKind::SpeedNorm)
            return err.fail("modal synthesis cannot output a speed norm (output binding %d)", k);
    for (int i = 0; i < net.numMasses(); ++i)
        if (Dim > 1 && net.dEnv(i) != 0.f)
            return err.fail("modal synthesis has no DEnv (mass %d): use link dampers", i);

    // Free masses' degrees of freedom.
    std::vector<int> dof(std::size_t(net.numMasses()) * Dim, -1);
    int n = 0;
    for (int i = 0; i < net.numMasses(); ++i)
        if (net.invMass(i) > 0.f)
            for (int a = 0; a < Dim; ++a)
                dof[std::size_t(i) * Dim + a] = n++;
    if (n == 0)
        return err.fail("the model has no moving mass");
    // Which path a size allows: the classical one is tried first (its symmetric solve also
    // tells whether the damping is classical), the general one after it, or alone.
    auto within = [n](int c) { return c <= 0 || n <= c; };
    const bool tryClassical = opt.classicalPath && within(opt.maxDofs);
    if (!tryClassical && !within(opt.maxDofsGeneral))
        return err.fail("the model has %d mobile degrees of freedom; the cap is %d (the decomposition's time grows as "
                        "their cube: raise the cap with the maxDofs argument, or use MSS1D/2D/3D)",
                        n, opt.classicalPath ? std::max(opt.maxDofs, opt.maxDofsGeneral) : opt.maxDofsGeneral);
    Linear L;
    L.n = n;
    MatrixXd& K = L.K;
    MatrixXd& C = L.C;
    K = MatrixXd::Zero(n, n);
    C = MatrixXd::Zero(n, n);
    // One link's tangent stiffness k n n^T + (F/L)(I - n n^T) and damping d n n^T.
    auto addLink = [&](int a, int b, double k, double tension, double d) {
        double dv[3] = { 0, 0, 0 }, L = 0;
        for (int c = 0; c < Dim; ++c) {
            dv[c] = double(net.position(c, b)) - double(net.position(c, a));
            L += dv[c] * dv[c];
        }
        L = std::sqrt(L);
        double nv[3] = { 1, 0, 0 };
        if (Dim > 1 && L > 0)
            for (int c = 0; c < Dim; ++c)
                nv[c] = dv[c] / L;
        double geo = (Dim > 1 && L > 0) ? tension / L : 0.0;
        for (int r = 0; r < Dim; ++r)
            for (int c = 0; c < Dim; ++c) {
                double kt = k * nv[r] * nv[c] + geo * ((r == c ? 1.0 : 0.0) - nv[r] * nv[c]);
                double ct = d * nv[r] * nv[c];
                int ar = dof[std::size_t(a) * Dim + r], ac = dof[std::size_t(a) * Dim + c];
                int br = dof[std::size_t(b) * Dim + r], bc = dof[std::size_t(b) * Dim + c];
                if (ar >= 0 && ac >= 0) { K(ar, ac) += kt; C(ar, ac) += ct; }
                if (br >= 0 && bc >= 0) { K(br, bc) += kt; C(br, bc) += ct; }
                if (ar >= 0 && bc >= 0) { K(ar, bc) -= kt; C(ar, bc) -= ct; }
                if (br >= 0 && ac >= 0) { K(br, ac) -= kt; C(br, ac) -= ct; }
            }
    };
    for (int i = 0; i < net.numLinks(); ++i) {
        double L = net.currentLength(net.linkA(i), net.linkB(i));
        addLink(net.linkA(i), net.linkB(i), net.linkK(i), double(net.linkK(i)) * (L - net.linkRest(i)), net.linkD(i));
    }
    for (int i = 0; i < net.numNLLinks(); ++i) {
        double L = net.currentLength(net.nlA(i), net.nlB(i));
        double e = L - double(net.nlRest(i)), p = net.nlPow(i);
        double slope = p == 1.0 ? 1.0 : (e == 0.0 ? (p > 1.0 ? 0.0 : HUGE_VAL) : p * std::pow(std::fabs(e), p - 1));
        if (!std::isfinite(slope))
            return err.fail("NLlink %d (Pow %g) has no finite stiffness at its initial deformation", i, p);
        double tension = double(net.nlK(i)) * (e < 0 ? -1.0 : 1.0) * std::pow(std::fabs(e), p);
        addLink(net.nlA(i), net.nlB(i), double(net.nlK(i)) * slope, tension, net.nlD(i));
    }

    // The initial state and the forces there (the engine's own force model, v = 0).
    L.x0.resize(n), L.v0.resize(n), L.f0.resize(n), L.minv.resize(n);
    std::vector<double> savedV(std::size_t(net.numMasses()) * Dim);
    for (int i = 0; i < net.numMasses(); ++i)
        for (int a = 0; a < Dim; ++a) {
            savedV[std::size_t(i) * Dim + a] = net.velocity(a, i);
            net.setVelocity(a, i, 0.f);
        }
    net.clearForces();
    net.template accumulateForces<Damping::Velocity>();
    for (int i = 0; i < net.numMasses(); ++i)
        for (int a = 0; a < Dim; ++a) {
            int d = dof[std::size_t(i) * Dim + a];
            if (d >= 0) {
                L.x0(d) = net.position(a, i);
                L.v0(d) = savedV[std::size_t(i) * Dim + a];
                L.f0(d) = net.force(a, i);
                L.minv(d) = net.invMass(i);
            }
        }
    L.F = MatrixXd::Zero(n, std::max(h.inlets, 1));
    for (int k = 0; k < net.numInBindings(); ++k) {
        const InBinding& ib = net.inBinding(k);
        int d = dof[std::size_t(ib.mass) * Dim + ib.axis];
        if (d >= 0)
            L.F(d, ib.inlet) += ib.gain;
    }
    L.Cpos = MatrixXd::Zero(std::max(h.outlets, 1), n);
    L.Cvel = MatrixXd::Zero(std::max(h.outlets, 1), n);
    for (int k = 0; k < net.numOutBindings(); ++k) {
        const OutBinding& ob = net.outBinding(k);
        int d = dof[std::size_t(ob.mass) * Dim + ob.axis];
        if (d >= 0)
            (ob.kind == OutKind::Pos ? L.Cpos : L.Cvel)(ob.outlet, d) += ob.gain;
    }

    Modes M;
    const Path path = tryClassical ? classicalModes(L, M, err) : Path::NotClassical;
    if (path == Path::Failed)
        return false;
    sum.classical = path == Path::Done;
    if (!sum.classical) {
        if (path == Path::NearCritical && !within(opt.maxDofsGeneral))
            return degenerate(err);
        if (!within(opt.maxDofsGeneral))
            return err.fail("the model has %d mobile degrees of freedom; the cap is %d for non-classical damping (not "
                            "proportional to the stiffness: the general decomposition, its time growing as their cube; "
                            "raise the cap with maxDofs, or use MSS1D/2D/3D)",
                            n, opt.maxDofsGeneral);
        if (!generalModes(L, M, err))
            return false;
    }
    if (decomposition)
        *decomposition = M;
    // The outputs at equilibrium (a fixed mass: a constant position, no speed).
    std::vector<double> offset(std::size_t(std::max(h.outlets, 1)), 0.0);
    for (int k = 0; k < net.numOutBindings(); ++k) {
        const OutBinding& ob = net.outBinding(k);
        int d = dof[std::size_t(ob.mass) * Dim + ob.axis];
        if (ob.kind == OutKind::Pos)
            offset[std::size_t(ob.outlet)] += double(ob.gain) * (d < 0 ? double(net.position(ob.axis, ob.mass)) : M.xeq(d));
    }

    const double T = opt.stepsPerSample, stepRate = opt.sampleRate * opt.stepsPerSample;
    struct Kept {
        int k;
        double weight, hz, strength;
    };
    std::vector<Kept> modes;
    double strongest = 0;
    for (int k = 0; k < int(M.lam.size()); ++k) {
        const cd lam = M.lam[std::size_t(k)];
        Kept m { k, lam.imag() > 0 ? 2.0 : 1.0, lam.imag() / (2 * kPi) * stepRate, 0.0 };
        double in = 0, outC = 0;
        for (int i = 0; i < h.inlets; ++i)
            in += std::abs(M.b(k, i));
        for (int o = 0; o < h.outlets; ++o)
            outC = std::max(outC, std::abs(M.c(o, k)));
        m.strength = m.weight * outC * (in / std::max(std::abs(lam), 1e-12) + std::abs(M.q0(k)));
        strongest = std::max(strongest, m.strength);
        modes.push_back(m);
    }
    sum.total = int(modes.size());
    std::vector<Kept> kept;
    for (const Kept& m : modes) {
        if (opt.maxHz > 0 && m.hz > opt.maxHz)
            continue;
        if (!(m.strength > 0) || 20 * std::log10(m.strength / strongest) < opt.minDb)
            continue;
        kept.push_back(m);
    }
    if (opt.maxError > 0 && !kept.empty()) {
        // each mode's energy in the outputs (sceneEnergy); the total over every mode
        const double N = std::max(1.0, opt.seconds * opt.sampleRate);
        std::vector<double> e(kept.size());
        double total = 0;
        for (const Kept& m : modes)
            total += sceneEnergy(M, m.k, m.weight, h.inlets, h.outlets, T, N);
        for (std::size_t j = 0; j < kept.size(); ++j)
            e[j] = sceneEnergy(M, kept[j].k, kept[j].weight, h.inlets, h.outlets, T, N);
        // what maxHz and minDb already left out counts against the budget
        double dropped = total;
        for (double v : e)
            dropped -= v;
        dropped = std::max(0.0, dropped);
        std::vector<std::size_t> order(kept.size());
        for (std::size_t j = 0; j < order.size(); ++j)
            order[j] = j;
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return e[a] < e[b]; });
        std::vector<bool> drop(kept.size(), false);
        const double budget = opt.maxError * opt.maxError * total;
        for (std::size_t j = 0; j + 1 < order.size(); ++j) { // the strongest mode stays
            if (dropped + e[order[j]] > budget)
                break;
            dropped += e[order[j]];
            drop[order[j]] = true;
            ++sum.sceneDropped;
        }
        std::vector<Kept> reduced;
        for (std::size_t j = 0; j < kept.size(); ++j)
            if (!drop[j])
                reduced.push_back(kept[j]);
        kept.swap(reduced);
        sum.predictedError = total > 0 ? std::sqrt(dropped / total) : 0.0;
    }
    std::sort(kept.begin(), kept.end(), [](const Kept& a, const Kept& b) { return a.hz < b.hz; });
    sum.kept = int(kept.size());

    out.assign({ kMagic, float(kVersion), float(kept.size()), float(h.inlets), float(h.outlets), float(sum.total),
                 float(opt.stepsPerSample), float(sum.predictedError) });
    for (int o = 0; o < h.outlets; ++o)
        out.push_back(float(offset[std::size_t(o)]));
    auto split = [&](double v) {
        float hi = float(v);
        out.push_back(hi);
        out.push_back(float(v - double(hi)));
    };
    for (const Kept& m : kept) {
        const cd lam = M.lam[std::size_t(m.k)];
        cd p = std::exp(lam * T);
        cd g = std::abs(lam) > 1e-300 ? (p - 1.0) / lam : cd(T, 0);
        split(p.real());
        split(p.imag());
        out.push_back(float(g.real()));
        out.push_back(float(g.imag()));
        out.push_back(float(m.weight));
        out.push_back(float(M.q0(m.k).real()));
        out.push_back(float(M.q0(m.k).imag()));
        for (int i = 0; i < h.inlets; ++i) {
            out.push_back(float(M.b(m.k, i).real()));
            out.push_back(float(M.b(m.k, i).imag()));
        }
        for (int o = 0; o < h.outlets; ++o) {
            out.push_back(float(M.c(o, m.k).real()));
            out.push_back(float(M.c(o, m.k).imag()));
        }
        out.push_back(float(m.hz));
    }
    // MSSModal refuses a modes Buffer with a non-finite number: say so here, where the cause is known
    if (!mss::detail::allFinite(out.data(), int(out.size())))
        return err.fail("the modes do not fit in floats (masses, stiffnesses or steps per sample too extreme for "
                        "modal synthesis)");
    return true;
}

} // namespace detail

// The modes buffer of a model buffer (see the top of this file); false with a message.
// decomposition (tests): receives every mode, before truncation, in double.
inline bool computeModes(const float* data, long size, const Options& opt, std::vector<float>& out, Summary& sum,
                         Error& err, detail::Modes* decomposition = nullptr) {
    ModelHeader h;
    if (!readHeader(data, size, h, err))
        return false;
    if (!(opt.stepsPerSample >= 1.0) || !std::isfinite(opt.stepsPerSample) || !(opt.sampleRate > 0.0)
        || !std::isfinite(opt.sampleRate))
        return err.fail("steps per sample must be a finite number >= 1 and the sample rate > 0");
    if (h.inlets > kMaxPorts || h.outlets > kMaxPorts)
        return err.fail("the model declares %d inlets and %d outlets; modal synthesis takes at most %d of each",
                        h.inlets, h.outlets, kMaxPorts);
    switch (h.dim) {
    case 1: return detail::compute<1>(data, size, h, opt, out, sum, err, decomposition);
    case 2: return detail::compute<2>(data, size, h, opt, out, sum, err, decomposition);
    default: return detail::compute<3>(data, size, h, opt, out, sum, err, decomposition);
    }
}

// What the BufGen writes when it cannot make modes: a valid modes Buffer with none (MSSModal plays silence).
inline void noModes(const Options& opt, std::vector<float>& out) {
    const float steps = std::isfinite(opt.stepsPerSample) ? float(opt.stepsPerSample) : 1.f;
    out.assign({ kMagic, float(kVersion), 0.f, 0.f, 0.f, 0.f, steps, 0.f });
}

// The header of a modes buffer, checked against its size.
struct ModesHeader {
    int modes = 0, inlets = 0, outlets = 0, total = 0;
};

inline bool readModesHeader(const float* data, long size, ModesHeader& h, Error& err) {
    if (!data || size < kHeaderSize || data[0] != kMagic)
        return err.fail("buffer does not hold MSS modes (make it with the mssModes BufGen)");
    if (data[1] != float(kVersion))
        return err.fail("modes layout version %g is not supported", double(data[1]));
    for (int k = 2; k <= 5; ++k)
        if (!mss::detail::isCount(data[k]))
            return err.fail("modes header field %d (%g) is not a count", k, double(data[k]));
    h.modes = int(data[2]);
    h.inlets = int(data[3]);
    h.outlets = int(data[4]);
    h.total = int(data[5]);
    long need = kHeaderSize + h.outlets + long(h.modes) * modeSize(h.inlets, h.outlets);
    if (need > size)
        return err.fail("modes buffer truncated (%ld floats needed, %ld held)", need, size);
    if (!mss::detail::allFinite(data, int(need)))
        return err.fail("modes buffer holds a non-finite number");
    return true;
}

// The modes, synthesised: q <- p q + g (b . u), y = offset + sum weight Re(c q).
// Double state; memory handed in (bytesNeeded).
class ModalBank {
public:
    static std::size_t bytesNeeded(const ModesHeader& h) {
        ModalBank probe;
        Arena counter;
        probe.carve(counter, h);
        return counter.used();
    }

    bool init(void* memory, std::size_t bytes, const float* data, const ModesHeader& h) {
        Arena arena = alignedArena(memory, bytes);
        carve(arena, h);
        if (arena.overflowed())
            return false;
        mH = h;
        const float* p = data + kHeaderSize;
        for (int o = 0; o < h.outlets; ++o)
            mOffset[o] = p[o];
        p += h.outlets;
        const int ms = modeSize(h.inlets, h.outlets);
        for (int k = 0; k < h.modes; ++k, p += ms) {
            mP[k] = { double(p[0]) + double(p[1]), double(p[2]) + double(p[3]) };
            mG[k] = { p[4], p[5] };
            mW[k] = p[6];
            mQ0[k] = { p[7], p[8] };
            for (int i = 0; i < h.inlets; ++i)
                mB[std::size_t(k) * h.inlets + i] = { p[9 + 2 * i], p[10 + 2 * i] };
            for (int o = 0; o < h.outlets; ++o)
                mC[std::size_t(k) * h.outlets + o] = { p[9 + 2 * h.inlets + 2 * o], p[10 + 2 * h.inlets + 2 * o] };
        }
        reset();
        return true;
    }

    void reset() {
        for (int k = 0; k < mH.modes; ++k)
            mQ[k] = mQ0[k];
    }

    int numModes() const { return mH.modes; }

    // in[i]: inlet signals (sample s at data[s * stride]); out[o]: numOutlets buffers.
    void process(const Signal* in, float* const* out, int nSamples) {
        using cd = std::complex<double>;
        const int ni = mH.inlets, no = mH.outlets;
        for (int s = 0; s < nSamples; ++s) {
            for (int i = 0; i < ni; ++i)
                mU[i] = in[i].data[s * in[i].stride];
            for (int o = 0; o < no; ++o)
                mY[o] = mOffset[o];
            for (int k = 0; k < mH.modes; ++k) {
                cd bu = 0;
                for (int i = 0; i < ni; ++i)
                    bu += mB[std::size_t(k) * ni + i] * mU[i];
                cd q = mP[k] * mQ[k] + mG[k] * bu;
                mQ[k] = q;
                for (int o = 0; o < no; ++o) {
                    const cd& c = mC[std::size_t(k) * no + o];
                    mY[o] += mW[k] * (c.real() * q.real() - c.imag() * q.imag());
                }
            }
            for (int o = 0; o < no; ++o)
                out[o][s] = float(mY[o]);
        }
    }

    bool isFinite() const {
        double sum = 0;
        for (int k = 0; k < mH.modes; ++k)
            sum += (mQ[k].real() - mQ[k].real()) + (mQ[k].imag() - mQ[k].imag());
        return sum == 0;
    }

private:
    template <typename A> void carve(A& arena, const ModesHeader& h) {
        using cd = std::complex<double>;
        const std::size_t m = std::size_t(h.modes);
        mP = arena.template take<cd>(m);
        mG = arena.template take<cd>(m);
        mQ = arena.template take<cd>(m);
        mQ0 = arena.template take<cd>(m);
        mW = arena.template take<double>(m);
        mB = arena.template take<cd>(m * std::size_t(h.inlets));
        mC = arena.template take<cd>(m * std::size_t(h.outlets));
        mU = arena.template take<double>(std::size_t(h.inlets));
        mY = arena.template take<double>(std::size_t(h.outlets));
        mOffset = arena.template take<double>(std::size_t(h.outlets));
    }

    ModesHeader mH;
    std::complex<double>*mP = nullptr, *mG = nullptr, *mQ = nullptr, *mQ0 = nullptr, *mB = nullptr, *mC = nullptr;
    double *mW = nullptr, *mU = nullptr, *mY = nullptr, *mOffset = nullptr;
};

} // namespace modal
} // namespace mss
