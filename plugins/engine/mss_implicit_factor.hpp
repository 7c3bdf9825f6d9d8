// MSS engine: the implicit scheme's factor (mss_implicit.hpp), made off the real-time
// thread: it allocates and uses Eigen. Deterministic (AMD ordering, no threads), so an
// NRT score gets the same factor every time.
#pragma once

#include "mss_implicit.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <cmath>
#include <vector>

namespace mss {
namespace implicit {

struct FactorSummary {
    int dofs = 0, links = 0, modelLinks = 0, nnz = 0;
};

// At most this much work (multiply-adds, about the sum over the factor's columns of their
// squared entry counts, known from the symbolic analysis before any value is computed) by
// default: the mssImplicit BufGen's cap, raised by its argument (0 here: no cap). A chain's
// work is its length, a 200 x 200 membrane's about 1e8; a densely linked model of n masses
// has n^3 / 3, 1e9 at 1443 masses (about 1 s: bench/mss_limits_driver.cpp, MSSModel's help).
constexpr double kDefaultMaxWork = 1e9;

namespace detail {

// Eigen's LDLT, with the count of its factor's entries after the symbolic analysis.
struct CountedLDLT : Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> {
    long entries() const { return long(m_nonZerosPerCol.cast<long>().sum()); }
    double work() const { return m_nonZerosPerCol.cast<double>().squaredNorm(); }
};

// Is link i part of the linear (implicit) set? (mss_implicit.hpp's table)
template <int Dim, typename Real> bool isLinear(const Network<Dim, Real>& net, int i) {
    int a = net.linkA(i), b = net.linkB(i);
    if (a == b || !(net.isMobile(a) || net.isMobile(b)) || !(net.linkK(i) >= 0.f))
        return false;
    return Dim == 1 ? net.linkD(i) >= 0.f : net.linkRest(i) == 0.f;
}

} // namespace detail

// The factor of a network as it is now (the layout in mss_implicit.hpp); false with a message.
template <int Dim, typename Real>
bool factorNetwork(const Network<Dim, Real>& net, std::vector<float>& out, FactorSummary& sum, Error& err,
                   double maxWork = kDefaultMaxWork) {
    using detail::isLinear;
    const int masses = net.numMasses();
    const double step = 1.0 / double(net.substeps());
    std::vector<int> dofOf(std::size_t(masses), -1), dofMass;
    for (int i = 0; i < masses; ++i)
        if (net.isMobile(i)) {
            dofOf[std::size_t(i)] = int(dofMass.size());
            dofMass.push_back(i);
        }
    const int n = int(dofMass.size());
    std::vector<int> links;
    for (int i = 0; i < net.numLinks(); ++i)
        if (isLinear(net, i))
            links.push_back(i);

    // A = M + (h/2) D + (h^2/4) K over the mobile masses.
    std::vector<Eigen::Triplet<double>> entries;
    for (int j = 0; j < n; ++j) {
        int m = dofMass[std::size_t(j)];
        double denv = net.dEnvActs() && net.dEnv(m) > 0.f ? double(net.dEnv(m)) : 0.0;
        entries.emplace_back(j, j, double(net.massM(m)) + 0.5 * step * denv);
    }
    for (int l : links) {
        double c = 0.25 * step * step * double(net.linkK(l)) + (Dim == 1 ? 0.5 * step * double(net.linkD(l)) : 0.0);
        int a = dofOf[std::size_t(net.linkA(l))], b = dofOf[std::size_t(net.linkB(l))];
        if (a >= 0)
            entries.emplace_back(a, a, c);
        if (b >= 0)
            entries.emplace_back(b, b, c);
        if (a >= 0 && b >= 0) {
            entries.emplace_back(a, b, -c);
            entries.emplace_back(b, a, -c);
        }
    }
    Eigen::SparseMatrix<double> A(n, n);
    A.setFromTriplets(entries.begin(), entries.end());
    detail::CountedLDLT ldlt;
    if (n > 0) {
        ldlt.analyzePattern(A); // the factor's size, known before its (costly) values
        if (ldlt.info() != Eigen::Success)
            return err.fail("the implicit matrix could not be factored");
        if (maxWork > 0 && ldlt.work() > maxWork)
            return err.fail("the implicit factorisation would take %.4g multiply-adds (%ld factor entries, %d mobile "
                            "masses, %d linear links); the cap is %.4g (a model this densely linked: use pmpd's "
                            "step, or raise the cap with the BufGen's argument)",
                            ldlt.work(), ldlt.entries(), n, int(links.size()), maxWork);
        ldlt.factorize(A);
        if (ldlt.info() != Eigen::Success)
            return err.fail("the implicit matrix could not be factored");
    }

    // Export L (strictly lower, by columns), D, the order, and the factored values.
    std::vector<int> colStart(std::size_t(n) + 1, 0), row;
    std::vector<double> lValue;
    if (n > 0) {
        const auto& L = ldlt.matrixL().nestedExpression();
        for (int j = 0; j < n; ++j) {
            for (typename std::decay_t<decltype(L)>::InnerIterator it(L, j); it; ++it)
                if (it.row() > j) {
                    row.push_back(int(it.row()));
                    lValue.push_back(it.value());
                }
            colStart[std::size_t(j) + 1] = int(row.size());
        }
    }
    const int nnz = int(row.size());
    if (long(nnz) >= long(format::kMaxCount) || factorSize(n, int(links.size()), nnz) >= long(format::kMaxCount))
        return err.fail("the implicit factor is too large (%d entries)", nnz);
    out.assign(std::size_t(kHeaderSize), 0.f);
    out[HMagic] = kMagic;
    out[HVersion] = float(kVersion);
    out[HDim] = float(Dim);
    out[HMasses] = float(masses);
    out[HDofs] = float(n);
    out[HLinks] = float(links.size());
    out[HNnz] = float(nnz);
    out[HSubsteps] = float(net.substeps());
    out[HModelLinks] = float(net.numLinks());
    auto encode = [&](double v) {
        float piece[3];
        encodeDouble(v, piece);
        out.insert(out.end(), piece, piece + 3);
    };
    for (int m : dofMass)
        out.push_back(float(m));
    for (int j = 0; j < n; ++j) // (P b)_j = b_{Pinv(j)}: row j of P A P^T is DOF Pinv(j)
        out.push_back(float(ldlt.permutationPinv().indices()(j)));
    for (int c : colStart)
        out.push_back(float(c));
    for (int r : row)
        out.push_back(float(r));
    for (double v : lValue)
        encode(v);
    const Eigen::VectorXd diag = n > 0 ? ldlt.vectorD() : Eigen::VectorXd(); // a copy: once, not per j
    for (int j = 0; j < n; ++j) {
        double d = diag(j);
        if (!(d > 0.0) || !std::isfinite(d))
            return err.fail("the implicit matrix is not positive definite (pivot %g)", d);
        encode(d);
    }
    for (int l : links)
        out.push_back(float(l));
    for (int m : dofMass)
        out.push_back(net.massM(m));
    for (int m : dofMass)
        out.push_back(net.dEnvActs() && net.dEnv(m) > 0.f ? net.dEnv(m) : 0.f);
    for (int l : links)
        out.push_back(net.linkK(l));
    for (int l : links)
        out.push_back(net.linkD(l));

    // Check the exported factor with the solver that will use it: A x = b for a fixed b.
    FactorHeader fh;
    if (!readFactorHeader(out.data(), long(out.size()), fh, err))
        return false;
    std::vector<char> solverMemory(ImplicitSolver<Dim, Real>::bytesNeeded(fh));
    ImplicitSolver<Dim, Real> solver;
    if (!solver.init(solverMemory.data(), solverMemory.size(), out.data(), fh, net, err))
        return false;
    std::vector<double> b(std::size_t(masses), 0.0);
    Eigen::VectorXd bd(n);
    for (int j = 0; j < n; ++j)
        b[std::size_t(dofMass[std::size_t(j)])] = bd(j) = std::sin(1.0 + j);
    solver.solve(b.data());
    Eigen::VectorXd x(n);
    for (int j = 0; j < n; ++j)
        x(j) = b[std::size_t(dofMass[std::size_t(j)])];
    if (n > 0 && !((A * x - bd).norm() <= 1e-9 * bd.norm()))
        return err.fail("internal error: the implicit factor does not solve its matrix");
    sum.dofs = n;
    sum.links = int(links.size());
    sum.modelLinks = net.numLinks();
    sum.nnz = nnz;
    return true;
}

namespace detail {

template <int Dim>
bool factor(const float* data, long size, const ModelHeader& h, std::vector<float>& out, FactorSummary& sum,
            Error& err, double maxWork) {
    std::vector<char> memory(Network<Dim, double>::bytesNeeded(h.counts));
    Network<Dim, double> net;
    if (!net.init(memory.data(), memory.size(), h.counts))
        return err.fail("internal error: memory layout");
    if (!loadModel(data, size, h.inlets, h.outlets, net, err))
        return false;
    return factorNetwork(net, out, sum, err, maxWork);
}

} // namespace detail

// The implicit factor of a model buffer (the layout in mss_implicit.hpp); false with a message.
inline bool makeFactor(const float* data, long size, std::vector<float>& out, FactorSummary& sum, Error& err,
                       double maxWork = kDefaultMaxWork) {
    ModelHeader h;
    if (!readHeader(data, size, h, err))
        return false;
    switch (h.dim) {
    case 1: return detail::factor<1>(data, size, h, out, sum, err, maxWork);
    case 2: return detail::factor<2>(data, size, h, out, sum, err, maxWork);
    default: return detail::factor<3>(data, size, h, out, sum, err, maxWork);
    }
}

// The model buffer with its factor in an implicit factor section (replacing any it had):
// what the mssImplicit BufGen writes. False with a message (out then holds the model alone
// with its other sections, or nothing if it is not a model).
inline bool modelWithFactor(const float* data, long size, std::vector<float>& out, FactorSummary& sum, Error& err,
                            double maxWork = kDefaultMaxWork) {
    using namespace format;
    out.clear();
    ModelHeader h;
    if (!readHeader(data, size, h, err))
        return false;
    out.assign(data, data + h.modelSize);
    for (long at = h.modelSize; at < h.totalSize;) { // the sections (readHeader checked them)
        const long n = long(data[at + 1]);
        if (data[at] != kSectionMarker + float(SImplicit))
            out.insert(out.end(), data + at, data + at + kSectionPrefix + n);
        at += kSectionPrefix + n;
    }
    std::vector<float> factor;
    if (!makeFactor(out.data(), long(out.size()), factor, sum, err, maxWork))
        return false;
    out.push_back(kSectionMarker + float(SImplicit));
    out.push_back(float(factor.size() + 1));
    out.push_back(1.f); // record size
    out.insert(out.end(), factor.begin(), factor.end());
    return true;
}

} // namespace implicit
} // namespace mss
