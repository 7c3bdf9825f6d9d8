// MSS engine: the implicit scheme (Scheme::Implicit), its factor and its RT solver.
//
// The model M x'' = F(x, x') + f_in is split into a linear part, stepped by the
// trapezoidal rule (Newmark's average acceleration: unconditionally stable, no energy
// drift, frequencies warped to w_h = 2 atan(w h / 2) / h), and the rest, kicked
// explicitly around it (Strang splitting: half kick, trapezoidal step, half kick;
// symplectic and second order, like velocity Verlet for the explicit forces).
//
// What is linear (implicit), in each dimension:
//   1D     every link with K >= 0 and D >= 0: K (x_a - x_b - L0) + D (v_a - v_b)
//   2D/3D  links with rest length 0 and K >= 0: K (x_b - x_a), per axis (their damper
//          acts along the link, which is not linear: explicit)
//   all    the masses' DEnv where it acts (2D/3D; 1D with mass extras): -DEnv v per
//          axis (its DEnvOffset part is explicit)
// Everything else is explicit: NLlinks, xlinks, interactors, links with a rest length
// (2D/3D), negative stiffness or damping, input and command forces, mass extras (gravity,
// overdamp on the whole force; speed limits and bounds after each sub-step).
// The linear part forms A = M + (h/2) D + (h^2/4) K over the mobile masses (fixed masses
// are boundary values); because it is isotropic, one scalar matrix serves every axis.
//
// A is factored off the real-time thread (mss_implicit_factor.hpp, Eigen's
// SimplicialLDLT with AMD ordering, into the factor layout below); ImplicitSolver
// solves with it per sub-step by its own substitution over those arrays: no
// allocation, no Eigen. Parameters changed live (commands, parameter bindings) stay
// correct: the linear part keeps the values the factor was made for (K_f, D_f, M_f),
// and the difference from the current values is in the explicit kicks. Lowering a
// stiffness or a DEnv, or raising a mass, therefore stays stable; raising a stiffness
// (or lowering a mass) beyond the factored value adds its excess explicitly, stable
// only while that excess is within the explicit limit (excess K/M below about 4 per
// sub-step squared). Masses made fixed or mobile, created or removed since the factor
// was made make it stale: the solver refuses to step (stale() says so) and the network
// runs pmpd's step until a new factor is loaded.
//
// Factor layout (floats; indices are floats holding integers):
//   header (12)  0 magic 7338  1 version 1  2 dim  3 masses  4 n (mobile masses)
//                5 implicit links  6 nnz (L's entries below the diagonal)  7 sub-steps
//                8 links in the model  9..11 0
//   dof masses   n     the mobile masses, ascending (DOF j is mass dofMass[j])
//   order        n     the fill-reducing order: row j of P A P^T is DOF order[j]
//   column start n + 1 L in compressed columns (strictly lower, unit diagonal implied)
//   row          nnz
//   L values     3 nnz  each double exactly, as three floats holding integers: its
//                       64 bits in pieces of 22, 21 and 21 bits (highest first)
//   D values     3 n    the pivots of L D L^T, the same way
//   links        l     the implicit links
//   factored     n M, n DEnv (0 where it does not act), l K, l D: the values the factor was made for
#pragma once

#include "mss_model_format.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace mss {
namespace implicit {

constexpr float kMagic = 7338.f;
constexpr int kVersion = 1;
constexpr int kHeaderSize = 12;

enum Header { HMagic = 0, HVersion, HDim, HMasses, HDofs, HLinks, HNnz, HSubsteps, HModelLinks };

struct FactorHeader {
    int dim = 0, masses = 0, dofs = 0, links = 0, nnz = 0, substeps = 1, modelLinks = 0;
    long size = 0; // floats the factor occupies
};

inline long factorSize(int dofs, int links, int nnz) {
    return long(kHeaderSize) + 8L * dofs + 1 + 4L * nnz + 3L * links;
}

// Where each array starts, from the counts.
struct FactorOffsets {
    long dofMass, order, colStart, row, lValue, dValue, links, massM, dEnv, linkK, linkD;
    explicit FactorOffsets(const FactorHeader& h) {
        const long n = h.dofs, z = h.nnz, l = h.links;
        dofMass = kHeaderSize;
        order = dofMass + n;
        colStart = order + n;
        row = colStart + n + 1;
        lValue = row + z;
        dValue = lValue + 3 * z;
        links = dValue + 3 * n;
        massM = links + l;
        dEnv = massM + n;
        linkK = dEnv + n;
        linkD = linkK + l;
    }
};

// A double as three floats holding integers (exact: a float holds integers up to 2^24).
inline void encodeDouble(double v, float* out) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    out[0] = float(bits >> 42);
    out[1] = float((bits >> 21) & 0x1FFFFF);
    out[2] = float(bits & 0x1FFFFF);
}
// False if the floats are not such pieces, or the double is not finite.
inline bool decodeDouble(const float* in, double& v) {
    int piece[3];
    if (!mss::detail::asIndex(in[0], 1 << 22, piece[0]) || !mss::detail::asIndex(in[1], 1 << 21, piece[1])
        || !mss::detail::asIndex(in[2], 1 << 21, piece[2]))
        return false;
    std::uint64_t bits = (std::uint64_t(piece[0]) << 42) | (std::uint64_t(piece[1]) << 21) | std::uint64_t(piece[2]);
    std::memcpy(&v, &bits, sizeof v);
    return std::isfinite(v);
}

// The header's counts, checked against the size held (the arrays are checked by init).
inline bool readFactorHeader(const float* data, long size, FactorHeader& h, Error& err) {
    if (!data || size < kHeaderSize || data[HMagic] != kMagic)
        return err.fail("no implicit factor (make it with the mssImplicit BufGen)");
    if (data[HVersion] != float(kVersion))
        return err.fail("implicit factor layout version %g is not supported", double(data[HVersion]));
    for (int k = HDim; k <= HModelLinks; ++k)
        if (!mss::detail::isCount(data[k]))
            return err.fail("implicit factor header field %d (%g) is not a count", k, double(data[k]));
    h.dim = int(data[HDim]);
    h.masses = int(data[HMasses]);
    h.dofs = int(data[HDofs]);
    h.links = int(data[HLinks]);
    h.nnz = int(data[HNnz]);
    h.substeps = int(data[HSubsteps]);
    h.modelLinks = int(data[HModelLinks]);
    if (h.dim < 1 || h.dim > 3 || h.dofs > h.masses || h.links > h.modelLinks || h.substeps < 1
        || h.substeps > kMaxSubsteps || double(h.nnz) > 0.5 * double(h.dofs) * double(h.dofs))
        return err.fail("implicit factor header is inconsistent (dim %d, %d of %d masses, %d entries)", h.dim,
                        h.dofs, h.masses, h.nnz);
    h.size = factorSize(h.dofs, h.links, h.nnz);
    if (h.size > size)
        return err.fail("implicit factor truncated (%ld floats needed, %ld held)", h.size, size);
    if (!mss::detail::allFinite(data, int(h.size)))
        return err.fail("implicit factor holds a non-finite number");
    return true;
}

// Where a model buffer's factor starts (its section, format::SImplicit) and how many
// floats it has; false if the model has none.
inline bool findFactor(const ModelHeader& h, long& offset, long& size) {
    const ModelHeader::SectionRef* s = findSection(h, format::SImplicit);
    if (!s)
        return false;
    offset = s->offset;
    size = long(s->count) * s->recordSize;
    return true;
}

} // namespace implicit

// Steps a Network<Dim, Real> with Scheme::Implicit, from a factor. Memory handed in
// (bytesNeeded); init validates the factor against the network, attach hooks it in. It
// reads and steps the network through its public interface only: the elements'
// accessors, the state's arrays (positions, velocities, forces, heldForces) and the
// force evaluation (evalForces, massExtrasForce).
template <int Dim, typename Real> class ImplicitSolver final : public SubstepSolver<Real> {
public:
    using Net = Network<Dim, Real>;
    using FactorHeader = implicit::FactorHeader;

    static std::size_t bytesNeeded(const FactorHeader& h) {
        ImplicitSolver probe;
        Arena counter;
        probe.carve(counter, h);
        return counter.used();
    }

    // Copies and checks the factor in data (its header h read by readFactorHeader)
    // against `net` as it is now. False, with the reason, if it does not belong to it.
    bool init(void* memory, std::size_t bytes, const float* data, const FactorHeader& h, const Net& net,
              Error& err) {
        mReady = false;
        Arena arena = alignedArena(memory, bytes);
        carve(arena, h);
        if (arena.overflowed())
            return err.fail("internal error: implicit solver memory layout");
        if (h.dim != Dim || h.masses != net.numMasses() || h.modelLinks != net.numLinks())
            return err.fail("the implicit factor was made for another model (%dD, %d masses, %d links; this one "
                            "%dD, %d, %d): run mssImplicit again",
                            h.dim, h.masses, h.modelLinks, Dim, net.numMasses(), net.numLinks());
        if (h.substeps != net.substeps())
            return err.fail("the implicit factor was made for %d sub-steps, the model runs %d: run mssImplicit again",
                            h.substeps, net.substeps());
        mH = h;
        const implicit::FactorOffsets o(h);
        const int n = h.dofs;
        for (int i = 0; i < h.masses; ++i)
            mDofOf[i] = -1;
        int mobile = 0;
        for (int i = 0; i < h.masses; ++i)
            mobile += net.isMobile(i) ? 1 : 0;
        if (mobile != n)
            return err.fail("the implicit factor has %d mobile masses, the model %d: run mssImplicit again", n, mobile);
        for (int j = 0; j < n; ++j) {
            int m;
            if (!mss::detail::asIndex(data[o.dofMass + j], h.masses, m) || mDofOf[m] >= 0 || !net.isMobile(m))
                return err.fail("implicit factor: DOF %d is not a distinct mobile mass", j);
            mDofOf[m] = j;
            mDofMass[j] = m;
        }
        for (int j = 0; j < n; ++j)
            mSeen[j] = 0;
        for (int j = 0; j < n; ++j) {
            int d;
            if (!mss::detail::asIndex(data[o.order + j], n, d) || mSeen[d])
                return err.fail("implicit factor: the ordering is not a permutation");
            mSeen[d] = 1;
            mOrderMass[j] = mDofMass[d];
        }
        int prev = 0;
        for (int j = 0; j <= n; ++j) {
            int c;
            if (!mss::detail::asIndex(data[o.colStart + j], h.nnz + 1, c) || c < prev || (j == 0 && c != 0)
                || (j == n && c != h.nnz))
                return err.fail("implicit factor: column %d's start is out of order", j);
            mColStart[j] = c;
            prev = c;
        }
        for (int j = 0; j < n; ++j)
            for (int p = mColStart[j]; p < mColStart[j + 1]; ++p) {
                int r;
                if (!mss::detail::asIndex(data[o.row + p], n, r) || r <= j || (p > mColStart[j] && r <= mRow[p - 1]))
                    return err.fail("implicit factor: entry %d of column %d is not below the diagonal, in order", p, j);
                mRow[p] = r;
                if (!implicit::decodeDouble(data + o.lValue + 3 * p, mL[p]))
                    return err.fail("implicit factor: entry %d of L is not an encoded number", p);
            }
        for (int j = 0; j < n; ++j) {
            double d = 0;
            if (!implicit::decodeDouble(data + o.dValue + 3 * j, d) || !(d > 0.0))
                return err.fail("implicit factor: pivot %d (%g) is not positive", j, d);
            mDInv[j] = 1.0 / d;
        }
        for (int k = 0; k < h.links; ++k) {
            int l;
            if (!mss::detail::asIndex(data[o.links + k], h.modelLinks, l))
                return err.fail("implicit factor: link %g out of range", double(data[o.links + k]));
            mLink[k] = l;
            mK[k] = data[o.linkK + k];
            mD[k] = Dim == 1 ? data[o.linkD + k] : 0.f;
        }
        for (int i = 0; i < h.masses; ++i) {
            mMInv[i] = 0.0;
            mMassF[i] = 0.f;
            mDEnv[i] = 0.f;
        }
        for (int j = 0; j < n; ++j) {
            float M = data[o.massM + j];
            if (!(M > 0.f))
                return err.fail("implicit factor: mass %d (%g) is not positive", mDofMass[j], double(M));
            mMInv[mDofMass[j]] = 1.0 / double(M);
            mMassF[mDofMass[j]] = M;
            mDEnv[mDofMass[j]] = data[o.dEnv + j];
            if (!(mDEnv[mDofMass[j]] >= 0.f))
                return err.fail("implicit factor: DEnv of mass %d (%g) is negative", mDofMass[j],
                                double(mDEnv[mDofMass[j]]));
        }
        mReady = true;
        mStale = false;
        return true;
    }

    // Hooks the solver into net's implicit scheme (net must be the one init checked).
    void attach(Net& net) {
        mNet = &net;
        net.setImplicitStep(this);
    }
    static void detach(Net& net) { net.setImplicitStep(nullptr); }

    bool ready() const { return mReady; }
    // True once a sub-step found the masses changed since the factor was made (the
    // network then ran pmpd's step); clearStale() re-arms the report.
    bool stale() const { return mStale; }
    void clearStale() { mStale = false; }
    int dofs() const { return mH.dofs; }
    int implicitLinks() const { return mH.links; }

    // True if the factored values (M, DEnv, link K and D) are the network's current ones.
    bool valuesCurrent() const {
        const Net& net = *mNet;
        for (int j = 0; j < mH.dofs; ++j) {
            int m = mDofMass[j];
            if (net.massM(m) != mMassF[m])
                return false;
            if ((net.dEnvActs() && net.dEnv(m) > 0.f ? net.dEnv(m) : 0.f) != mDEnv[m])
                return false;
        }
        for (int k = 0; k < mH.links; ++k)
            if (net.linkK(mLink[k]) != mK[k] || (Dim == 1 && net.linkD(mLink[k]) != mD[k]))
                return false;
        return true;
    }

    // rhs (per mass) := A^-1 rhs on the mobile masses, with P A P^T = L D L^T (fixed
    // masses' entries are left as they are).
    void solve(double* rhs) const {
        const int n = mH.dofs;
        double* w = mW;
        for (int j = 0; j < n; ++j)
            w[j] = rhs[mOrderMass[j]];
        for (int j = 0; j < n; ++j) {
            const double wj = w[j];
            for (int p = mColStart[j]; p < mColStart[j + 1]; ++p)
                w[mRow[p]] -= mL[p] * wj;
        }
        for (int j = 0; j < n; ++j)
            w[j] *= mDInv[j];
        for (int j = n - 1; j >= 0; --j) {
            double s = w[j];
            for (int p = mColStart[j]; p < mColStart[j + 1]; ++p)
                s -= mL[p] * w[mRow[p]];
            w[j] = s;
        }
        for (int j = 0; j < n; ++j)
            rhs[mOrderMass[j]] = w[j];
    }

private:
    // The masses' mobility is still the factor's (cheap: one pass over the masses).
    bool structureCurrent() const {
        const Net& net = *mNet;
        if (net.numMasses() != mH.masses)
            return false;
        for (int i = 0; i < mH.masses; ++i)
            if (net.isMobile(i) != (mDofOf[i] >= 0))
                return false;
        return true;
    }

    // out := the factored linear force at positions p and velocities q, one axis:
    // link k: -(K_f (p_a - p_b - rest L0) + D_f (q_a - q_b)) on a, the opposite on b;
    // DEnv: -DEnv_f q. 2D/3D links were factored with L0 = 0 (rest is ignored there).
    template <typename P, typename Q> void linearForce(const P* p, const Q* q, double rest, double* out) const {
        const Net& net = *mNet;
        for (int i = 0; i < mH.masses; ++i)
            out[i] = -double(mDEnv[i]) * double(q[i]);
        for (int k = 0; k < mH.links; ++k) {
            const int l = mLink[k], a = net.linkA(l), b = net.linkB(l);
            double e = double(p[a]) - double(p[b]);
            if (Dim == 1)
                e -= rest * double(net.linkRest(l));
            double F = double(mK[k]) * e;
            if (Dim == 1)
                F += double(mD[k]) * (double(q[a]) - double(q[b]));
            out[a] -= F;
            out[b] += F;
        }
    }

    // True if the whole force is the factored linear one plus the held input forces:
    // nothing explicit (every link factored, with the values it was made for; 2D/3D
    // without dampers on links or DEnv offsets), so the kicks need no force evaluation.
    bool onlyLinear() const {
        const Net& net = *mNet;
        if (!net.linksOnly() || net.numLinks() != mH.links || !valuesCurrent())
            return false;
        if (Dim > 1)
            for (int k = 0; k < mH.links; ++k)
                if (net.linkD(mLink[k]) != 0.f || net.linkRest(mLink[k]) != 0.f)
                    return false;
        if (net.dEnvActs())
            for (int i = 0; i < mH.masses; ++i)
                if (net.dEnvOffset(i) != 0.f && net.dEnv(i) != 0.f)
                    return false;
        return true;
    }

    // The explicit half kick: v += h/2 (F/M - F_lin,f/M_f), F the whole force at the state
    // (with nothing explicit: the held input forces alone).
    void explicitKick(double h2, bool linear) {
        Net& net = *mNet;
        const int m = mH.masses;
        if (linear) {
            for (int k = 0; k < Dim; ++k) {
                Real* v = net.velocities(k);
                const Real* f = net.heldForces(k);
                for (int i = 0; i < m; ++i)
                    v[i] = Real(double(v[i]) + h2 * (double(f[i]) * double(net.invMass(i))));
            }
            return;
        }
        net.evalForces();
        for (int k = 0; k < Dim; ++k)
            linearForce(net.positions(k), net.velocities(k), 1.0, mWork + std::size_t(k) * std::size_t(m));
        for (int i = 0; i < m; ++i) {
            Real f[3] = { 0, 0, 0 };
            for (int k = 0; k < Dim; ++k)
                f[k] = net.forces(k)[i];
            if (net.massExtras()) // gravity, overdamp (on the whole force, explicitly)
                net.massExtrasForce(i, f);
            for (int k = 0; k < Dim; ++k) {
                const double lin = mWork[std::size_t(k) * std::size_t(m) + std::size_t(i)];
                Real* v = net.velocities(k);
                v[i] = Real(double(v[i]) + h2 * (double(f[k]) * double(net.invMass(i)) - lin * mMInv[i]));
            }
        }
    }

    // One sub-step of length h (Network::schemeStep applies bounds after it).
    bool substep(Real hReal) override {
        if (!mReady || !structureCurrent()) {
            mStale = true;
            return false;
        }
        Net& net = *mNet;
        const double h = double(hReal);
        const bool linear = onlyLinear();
        explicitKick(h / 2, linear);
        for (int k = 0; k < Dim; ++k) {
            Real* x = net.positions(k);
            Real* v = net.velocities(k);
            // The trapezoidal rule for M_f v' = F_lin: with F_lin(t + h) = F_lin - K dx - D dv
            // and dx = h (v + dv / 2), A dv = h F_lin - (h^2 / 2) K v (fixed masses: dx = h v),
            // which is F_lin's formula at positions h x + (h^2 / 2) v, velocities h v, rest h L0.
            for (int i = 0; i < mH.masses; ++i) {
                mY[i] = h * double(x[i]) + 0.5 * h * h * double(v[i]);
                mZ[i] = h * double(v[i]);
            }
            linearForce(mY, mZ, h, mWork);
            solve(mWork);
            for (int i = 0; i < mH.masses; ++i) {
                double dv = mDofOf[i] >= 0 ? mWork[i] : 0.0;
                x[i] = Real(double(x[i]) + h * (double(v[i]) + 0.5 * dv));
                v[i] = Real(double(v[i]) + dv);
            }
        }
        explicitKick(h / 2, linear);
        return true;
    }

    template <typename A> void carve(A& arena, const FactorHeader& h) {
        const std::size_t m = std::size_t(h.masses), n = std::size_t(h.dofs), z = std::size_t(h.nnz),
                          l = std::size_t(h.links);
        mDofOf = arena.template take<std::int32_t>(m);
        mDofMass = arena.template take<std::int32_t>(n);
        mOrderMass = arena.template take<std::int32_t>(n);
        mSeen = arena.template take<std::int32_t>(n);
        mColStart = arena.template take<std::int32_t>(n + 1);
        mRow = arena.template take<std::int32_t>(z);
        mL = arena.template take<double>(z);
        mDInv = arena.template take<double>(n);
        mLink = arena.template take<std::int32_t>(l);
        mK = arena.template take<float>(l);
        mD = arena.template take<float>(l);
        mMInv = arena.template take<double>(m);
        mMassF = arena.template take<float>(m);
        mDEnv = arena.template take<float>(m);
        mWork = arena.template take<double>(m * std::size_t(Dim));
        mY = arena.template take<double>(m);
        mZ = arena.template take<double>(m);
        mW = arena.template take<double>(n);
    }

    FactorHeader mH;
    Net* mNet = nullptr;
    bool mReady = false;
    bool mStale = false;
    std::int32_t* mDofOf = nullptr;     // per mass: its DOF, or -1 (fixed)
    std::int32_t* mDofMass = nullptr;   // per DOF: its mass
    std::int32_t* mOrderMass = nullptr; // per row of P A P^T: its mass
    std::int32_t* mSeen = nullptr;
    std::int32_t* mColStart = nullptr;
    std::int32_t* mRow = nullptr;
    double* mL = nullptr;
    double* mDInv = nullptr;
    std::int32_t* mLink = nullptr;
    float* mK = nullptr; // factored values
    float* mD = nullptr;
    double* mMInv = nullptr; // per mass: 1 / M_f, 0 for fixed ones
    float* mMassF = nullptr;
    float* mDEnv = nullptr;
    double* mWork = nullptr; // per mass (Dim of them in the kicks)
    double* mY = nullptr;
    double* mZ = nullptr;
    double* mW = nullptr; // per DOF
};

} // namespace mss
