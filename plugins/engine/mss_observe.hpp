// MSS engine: the one vocabulary of observing a network's state, shared by the readout
// (mss_readout.hpp: UGen outputs and state slots, declared in the model) and pmpd's
// queries (mss_queries.hpp: testMass, testLink and the statistics, answered to messages;
// mss_outputs.hpp's test tables). Here, once: the quantities of an element, their
// components (an axis, the norm, the squared norm pmpd's tests compare), the comparisons
// of a condition (pmpd: Sup is >=, Inf is <), the statistics' sums, and each element's
// value.
//
// Values are computed from the state after the last step, with the step's own arithmetic
// (Network::lengthOf, powerLaw, speedOf), in the state's precision (Real); each user
// rounds as it always has: the readout to float before it compares or sums, the queries
// compare in Real (a double state against the float the message gave).
#pragma once

#include "mss_network.hpp"

#include <cmath>

namespace mss {

enum class Quantity : int {
    // masses
    Pos = 0,
    Vel = 1,
    Force = 2, // M (v - v_before): the force the last sample applied (0 for fixed masses)
    Accel = 3, // v - v_before over the last sample (all sub-steps)
    Dist = 4, // to the point (px, py, pz)
    Kinetic = 5, // M |v|^2 / 2 (0 for fixed masses)
    Mass = 6,
    NumLinks = 7, // links of every kind attached (links, NLlinks, xlinks)
    Mobile = 8, // 1 mobile, 0 fixed
    // masses, pmpd's tests only (queries; the readout's sections do not name them)
    PendingForce = 9, // what the force accumulator holds: pmpd's force (testMass forceX.., massInfo's f)
    Index = 10, // the element's index (pmpd's numSup, numInf)
    // links and NLlinks (and xlinks)
    Length = 16, // axis: x_a - x_b; norm: the length (1D: |x_a - x_b|)
    Elong = 17, // length - L0 (1D: x_a - x_b - L0)
    ElongSpeed = 18, // 1D v_a - v_b, 2D/3D L - L_prev (what the damper uses)
    LinkForce = 19, // the link's force along itself, > 0 pulling its ends together
    Potential = 20, // K e^2 / 2; NLlinks K |e|^(pow+1) / (pow+1) inside the gate
    Centre = 21, // (x_a + x_b) / 2
    // xlinks, pmpd's tests only (queries)
    Active = 22, // 1 active, 0 inactive
    LastLength = 23, // the length the last step measured (what its damper starts from; hinge: the angle)
    Connects = 24 // 1 if mass p[0] is one of its ends (a tLink's third mass too), else 0
};

enum class StatKind : int { Mean = 0, Std, Sum, Count, Min, Max, NumKinds };
enum class CmpOp : int { Ge = 0, Lt, Eq, Gt, Le, Ne, NumOps }; // pmpd: Sup is >=, Inf is <

namespace observe {

// Which elements (a selection's kind).
enum ElementKind { Masses = 0, Links = 1, NLLinks = 2, XLinks = 3 };

// Components: 0..dim-1 an axis; kNorm the Euclidean length (1D |x|); kNorm2 its square,
// summed axis by axis from 0 (what pmpd's norm and distance tests compare, against the
// square of the value); kAbs |x| of a scalar (pmpd's xlink force tests), the norm of a
// vector. Scalar quantities ignore the axis otherwise. The readout's sections name axes
// and kNorm only.
constexpr int kNorm = 3, kNorm2 = 4, kAbs = 5;

// A condition: quantity (of the test's elements), component, comparison, value; p: the
// point of Dist, the mass of Connects.
struct Cond {
    int q, axis, op;
    float value;
    float p[3];
};

// x op v, in the precision of x (a double state compares against the float it was given).
template <typename T> bool compare(T x, int op, float v) {
    switch (CmpOp(op)) {
    case CmpOp::Ge: return x >= v;
    case CmpOp::Lt: return x < v;
    case CmpOp::Eq: return x == v;
    case CmpOp::Gt: return x > v;
    case CmpOp::Le: return x <= v;
    default: return x != v;
    }
}

// A statistic's running sums, in double: count, sum, least and greatest.
struct Moments {
    double sum = 0.0, lo = 0.0, hi = 0.0;
    int n = 0;
    void add(double v) {
        lo = n == 0 || v < lo ? v : lo;
        hi = n == 0 || v > hi ? v : hi;
        sum += v;
        ++n;
    }
    double mean() const { return n > 0 ? sum / n : 0.0; }
};

// The population standard deviation of n values value(k), k < n, about their mean, in
// double: the second of pmpd_stat.c's two passes (the mean first, then the squares about
// it). A one-pass sqrt(sum of squares / n - mean^2) cancels when the mean is large
// against the spread: a percent off for a float state, nothing left of a double one.
// 0 for none.
template <class Value> double stdAbout(int n, double mean, Value&& value) {
    if (n == 0)
        return 0.0;
    double sq = 0.0;
    for (int k = 0; k < n; ++k) {
        const double d = double(value(k)) - mean;
        sq += d * d;
    }
    return std::sqrt(sq / n);
}

// A finished statistic (the readout's StatKind): Mean, Sum, Count, Min, Max from the
// sums; Std about the mean over the values kept (m.n of them). 0 for an empty selection.
inline double finish(StatKind k, const Moments& m, const float* values) {
    switch (k) {
    case StatKind::Count: return double(m.n);
    case StatKind::Sum: return m.sum;
    case StatKind::Min: return m.lo;
    case StatKind::Max: return m.hi;
    case StatKind::Mean: return m.mean();
    default: return stdAbout(m.n, m.mean(), [values](int k) { return values[k]; });
    }
}

// Each element's quantities, the one evaluation both kinds of observer use.
template <int Dim, typename Real> struct Values {
    using Net = Network<Dim, Real>;

    static bool exists(const Net& net, int kind, int i) {
        return kind == Masses ? net.validMass(i)
            : kind == Links   ? net.validLink(i)
            : kind == XLinks  ? net.validXLink(i)
                              : net.validNL(i);
    }

    // One quantity of element i (0 for an element the network no longer has). vPrev: the
    // velocities before the last sample, per axis (Force, Accel; null when not asked).
    static Real value(const Net& net, int kind, int q, int axis, const float* pt, int i, Real* const* vPrev) {
        if (kind == Masses)
            return net.validMass(i) ? massValue(net, q, axis, pt, i, vPrev) : Real(0);
        if (kind == Links)
            return net.validLink(i) ? linkValue(net, false, q, axis, i) : Real(0);
        if (kind == XLinks)
            return net.validXLink(i) ? xlinkValue(net, q, axis, pt, i) : Real(0);
        return net.validNL(i) ? linkValue(net, true, q, axis, i) : Real(0);
    }

    // Whether element i meets the condition, compared in T (Real, or float as the readout).
    template <typename T = Real>
    static bool holds(const Net& net, int kind, const Cond& c, int i, Real* const* vPrev) {
        return compare(T(value(net, kind, c.q, c.axis, c.p, i, vPrev)), c.op, c.value);
    }

    // A vector's component (as observe's components say).
    static Real pick(const Real* c, int axis) {
        if (axis == kNorm2) {
            Real q = 0;
            for (int k = 0; k < Dim; ++k)
                q += c[k] * c[k];
            return q;
        }
        if (axis == kNorm || axis == kAbs)
            return Dim == 1 ? Real(std::fabs(c[0])) : Net::lengthOf(c);
        return c[axis];
    }

    // The state's own vectors of mass i (Pos, Vel, PendingForce; 0 for the others) into c.
    static void stateVector(const Net& net, Quantity q, int i, Real* c) {
        for (int k = 0; k < Dim; ++k)
            c[k] = q == Quantity::Pos ? net.position(k, i)
                : q == Quantity::Vel  ? net.velocity(k, i)
                : q == Quantity::PendingForce ? net.force(k, i)
                                              : Real(0);
    }

    static Real massValue(const Net& net, int q, int axis, const float* pt, int i, Real* const* vPrev) {
        Real c[3] = { 0, 0, 0 };
        switch (Quantity(q)) {
        case Quantity::Pos:
        case Quantity::PendingForce:
            stateVector(net, Quantity(q), i, c);
            return pick(c, axis);
        case Quantity::Vel:
            if (axis == kNorm || axis == kAbs)
                return net.speedOf(i); // the step's own order of the squares
            stateVector(net, Quantity(q), i, c);
            return pick(c, axis);
        case Quantity::Accel:
        case Quantity::Force: {
            Real M = Quantity(q) == Quantity::Force ? (net.isMobile(i) ? Real(net.massM(i)) : Real(0)) : Real(1);
            for (int k = 0; k < Dim; ++k)
                c[k] = M * (net.velocity(k, i) - vPrev[k][i]);
            return pick(c, axis);
        }
        case Quantity::Dist:
            for (int k = 0; k < Dim; ++k)
                c[k] = net.position(k, i) - pt[k];
            return pick(c, axis);
        case Quantity::Kinetic: {
            if (!net.isMobile(i))
                return 0;
            Real v = net.speedOf(i);
            return Real(0.5f) * Real(net.massM(i)) * (v * v);
        }
        case Quantity::Mass: return net.massM(i);
        case Quantity::NumLinks: return float(net.numLinksAt(i));
        case Quantity::Mobile: return net.isMobile(i) ? 1.f : 0.f;
        case Quantity::Index: return float(i);
        default: return 0;
        }
    }

    // The link's ends a, b and x_a - x_b per axis; returns the length the step measures
    // (1D: signed x_a - x_b).
    static Real geometry(const Net& net, int a, int b, Real* d) {
        for (int k = 0; k < Dim; ++k)
            d[k] = net.position(k, a) - net.position(k, b);
        if (Dim == 1)
            return d[0];
        Real e[3] = { 0, 0, 0 };
        for (int k = 0; k < Dim; ++k)
            e[k] = net.position(k, b) - net.position(k, a); // the step's own order of subtraction
        return Net::lengthOf(e);
    }

    static Real linkValue(const Net& net, bool nl, int q, int axis, int i) {
        if (Quantity(q) == Quantity::Index)
            return float(i);
        const int a = nl ? net.nlA(i) : net.linkA(i);
        const int b = nl ? net.nlB(i) : net.linkB(i);
        Real d[3] = { 0, 0, 0 };
        const Real L = geometry(net, a, b, d);
        const Real L0 = nl ? net.nlRest(i) : net.linkRest(i);
        const Real K = nl ? net.nlK(i) : net.linkK(i);
        const Real D = nl ? net.nlD(i) : net.linkD(i);
        const Real e = L - L0;
        // what the damper sees: 1D the velocity difference, 2D/3D the length change
        const Real speed = Dim == 1 ? net.velocity(0, a) - net.velocity(0, b)
                                    : L - Real(nl ? net.nlStore(i) : net.linkPrev(i));
        switch (Quantity(q)) {
        case Quantity::Length:
            if (axis >= Dim) // kNorm (the others: the same, never out of d)
                return std::fabs(L);
            return d[axis];
        case Quantity::Elong: return e;
        case Quantity::ElongSpeed: return speed;
        case Quantity::LinkForce: {
            if (!nl) {
                Real F = K * e;
                return F + D * speed;
            }
            const Real gate = Dim == 1 ? e : L; // 1D gates the deformation, 2D/3D the length
            if (!(net.nlLMin(i) < gate && gate < net.nlLMax(i)))
                return 0;
            Real F = Net::powerLaw(float(K), e, net.nlPow(i));
            return F + D * speed;
        }
        case Quantity::Potential: {
            if (!nl)
                return Real(0.5f) * K * (e * e);
            const Real gate = Dim == 1 ? e : L;
            const float pw = net.nlPow(i);
            if (!(net.nlLMin(i) < gate && gate < net.nlLMax(i)) || !(pw > -1.f))
                return 0;
            return Real(double(K) * std::pow(double(std::fabs(e)), double(pw) + 1.0) / (double(pw) + 1.0));
        }
        case Quantity::Centre: {
            Real c[3] = { 0, 0, 0 };
            for (int k = 0; k < Dim; ++k)
                c[k] = Real(0.5f) * (net.position(k, a) + net.position(k, b));
            return pick(c, axis);
        }
        default: return 0;
        }
    }

    // An xlink's quantities (hinge: the angle for the length): the length and its rate as
    // its damper measures them (L - Lprev), the force the last step gave (0 outside the
    // gate, inactive or broken; kAbs: its magnitude); potential only for power laws.
    static Real xlinkValue(const Net& net, int q, int axis, const float* pt, int i) {
        const auto& l = net.xlink(i);
        switch (Quantity(q)) { // the ones that need no geometry
        case Quantity::Active: return l.active != 0 ? 1.f : 0.f;
        case Quantity::LastLength: return l.lPrev;
        case Quantity::Connects:
            return float(l.a) == pt[0] || float(l.b) == pt[0] || (l.c >= 0 && float(l.c) == pt[0]) ? 1.f : 0.f;
        case Quantity::Index: return float(i);
        case Quantity::LinkForce: return axis == kAbs ? std::fabs(l.force) : l.force;
        default: break;
        }
        Real d[3] = { 0, 0, 0 };
        Real L = geometry(net, l.a, l.b, d);
        if (l.kind == int(LawKind::Hinge)) {
            L = net.xLength(l);
            for (int k = 0; k < Dim; ++k)
                d[k] = k == 0 ? L : 0;
        }
        const Real e = L - Real(l.L0);
        switch (Quantity(q)) {
        case Quantity::Length:
            if (axis >= Dim)
                return std::fabs(L);
            return d[axis];
        case Quantity::Elong: return e;
        case Quantity::ElongSpeed: return L - l.lPrev;
        case Quantity::Potential: {
            const bool power = l.kind == int(LawKind::Power) || l.kind == int(LawKind::TLink);
            if (!power || !l.active || !(L >= l.lMin && L < l.lMax) || !(l.pow > -1.f))
                return 0;
            return Real(double(l.K) * std::pow(double(std::fabs(e)), double(l.pow) + 1.0) / (double(l.pow) + 1.0));
        }
        case Quantity::Centre: {
            Real c[3] = { 0, 0, 0 };
            for (int k = 0; k < Dim; ++k)
                c[k] = Real(0.5f) * (net.position(k, l.a) + net.position(k, l.b));
            return pick(c, axis);
        }
        default: return 0;
        }
    }
};

} // namespace observe
} // namespace mss
