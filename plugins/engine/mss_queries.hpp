// MSS engine: pmpd's queries on a Network (docs/pmpd-behaviour.md §queries: tests,
// statistics, closestMass, grabMass): tests of masses and xlinks against conditions, the
// closest mass to a point, and means and standard deviations. The results go into a
// Reply the host sends to the language (the UGens: a node reply /mss_<query>). Built on
// observing's one vocabulary (mss_observe.hpp, with the readout): pmpd's condition codes
// become its conditions, each element's value and the statistics' sums are computed there;
// the queries compare in the state's precision and sum in double.
#pragma once

#include "mss_network.hpp"
#include "mss_observe.hpp"
#include "mss_reply.hpp"

#include <cmath>
#include <initializer_list>

namespace mss {

// Condition codes of testMass (pairs code value, distance: code x.. r), as MSSController
// encodes pmpd's keywords. "Sup" is >=, "Inf" is < (pmpd); norms compare squares.
enum class MassTest : int {
    Mobile = 0, // value 1: mobile, 0: fixed
    PosSup,     // + axis: PosSup + 2 * axis, PosInf = PosSup + 1 + 2 * axis (X, Y, Z)
    PosInf,
    SpeedSup = 7,
    SpeedInf,
    SpeedNormSup = 13,
    SpeedNormInf,
    ForceSup = 15,
    ForceInf,
    ForceNormSup = 21,
    ForceNormInf,
    MassSup = 23,
    MassInf,
    DistanceSup = 25, // centre (dim values) then radius
    DistanceInf,
    NbLinkSup = 27, // links of every kind attached: > (pmpd's nbLinkSup is strict), <, ==
    NbLinkInf,
    NbLinkEqual,
    NumSup = 30, // the mass's index: >=, < (pmpd2d's numSup/numInf)
    NumInf,
    Count
};

enum class LinkTest : int { Active = 0, LengthSup, LengthInf, ForceSup, ForceInf, ConnectedTo, NumSup, NumInf, Count };

namespace query {

template <int Dim, typename Real> using Values = observe::Values<Dim, Real>;

// Mass i's squared distance to point p (Dim values), as testMass's distance conditions
// measure it (observe's Dist, squared norm).
template <int Dim, typename Real> Real distance2(const Network<Dim, Real>& net, int i, const float* p) {
    return Values<Dim, Real>::value(net, observe::Masses, int(Quantity::Dist), observe::kNorm2, p, i, nullptr);
}

// How many floats a mass condition takes (code included); 0: unknown code.
template <int Dim> int massConditionSize(int code) {
    if (code < 0 || code >= int(MassTest::Count))
        return 0;
    if (code == int(MassTest::DistanceSup) || code == int(MassTest::DistanceInf))
        return 2 + Dim;
    return 2;
}

// Per-axis conditions name an axis the model may lack (Y, Z in 1D): false then.
template <int Dim> bool massConditionValid(int code) {
    auto axisOf = [](int c, int base) { return (c - base) / 2; };
    if (code >= int(MassTest::PosSup) && code < int(MassTest::SpeedSup))
        return axisOf(code, int(MassTest::PosSup)) < Dim;
    if (code >= int(MassTest::SpeedSup) && code < int(MassTest::SpeedNormSup))
        return axisOf(code, int(MassTest::SpeedSup)) < Dim;
    if (code >= int(MassTest::ForceSup) && code < int(MassTest::ForceNormSup))
        return axisOf(code, int(MassTest::ForceSup)) < Dim;
    return code >= 0 && code < int(MassTest::Count);
}

// pmpd's condition at c (code, then its values) in observe's vocabulary: a quantity, a
// component, a comparison (pmpd: Sup is >=, Inf is <; nbLinkSup is >) and a value. Norms
// and distances compare squares, as pmpd: the squared norm against the value's square.
template <int Dim> observe::Cond massCondition(const float* c) {
    using observe::kNorm2;
    const int code = int(c[0]);
    const float v = c[1];
    const int sup = int(CmpOp::Ge), inf = int(CmpOp::Lt);
    auto axisForm = [&](Quantity q, int base) {
        const int a = (code - base) / 2;
        return observe::Cond { int(q), a, (code - base) % 2 == 0 ? sup : inf, v, { 0, 0, 0 } };
    };
    auto scalar = [&](Quantity q, int axis, int op, float value) {
        return observe::Cond { int(q), axis, op, value, { 0, 0, 0 } };
    };
    if (code == int(MassTest::Mobile))
        return scalar(Quantity::Mobile, 0, int(CmpOp::Eq), v > 0.f ? 1.f : 0.f);
    if (code < int(MassTest::SpeedSup))
        return axisForm(Quantity::Pos, int(MassTest::PosSup));
    if (code < int(MassTest::SpeedNormSup))
        return axisForm(Quantity::Vel, int(MassTest::SpeedSup));
    if (code <= int(MassTest::SpeedNormInf))
        return scalar(Quantity::Vel, kNorm2, code == int(MassTest::SpeedNormSup) ? sup : inf, v * v);
    if (code < int(MassTest::ForceNormSup))
        return axisForm(Quantity::PendingForce, int(MassTest::ForceSup));
    if (code <= int(MassTest::ForceNormInf))
        return scalar(Quantity::PendingForce, kNorm2, code == int(MassTest::ForceNormSup) ? sup : inf, v * v);
    if (code <= int(MassTest::MassInf))
        return scalar(Quantity::Mass, 0, code == int(MassTest::MassSup) ? sup : inf, v);
    if (code >= int(MassTest::NbLinkSup) && code <= int(MassTest::NbLinkEqual)) {
        const int op = code == int(MassTest::NbLinkSup) ? int(CmpOp::Gt)
            : code == int(MassTest::NbLinkInf)           ? inf
                                                         : int(CmpOp::Eq);
        return scalar(Quantity::NumLinks, 0, op, v);
    }
    if (code >= int(MassTest::NumSup))
        return scalar(Quantity::Index, 0, code == int(MassTest::NumSup) ? sup : inf, v);
    // distance: the centre (Dim values), then the radius
    observe::Cond d = scalar(Quantity::Dist, kNorm2, code == int(MassTest::DistanceSup) ? sup : inf, 0.f);
    for (int a = 0; a < Dim; ++a)
        d.p[a] = c[1 + a];
    const float r = c[1 + Dim];
    d.value = r * r;
    return d;
}

// testLink's condition at c (code, value) in observe's vocabulary; false for an unknown code.
inline bool linkCondition(const float* c, observe::Cond& out) {
    const float v = c[1];
    const int sup = int(CmpOp::Ge), inf = int(CmpOp::Lt);
    auto set = [&](Quantity q, int axis, int op, float value) {
        out = observe::Cond { int(q), axis, op, value, { 0, 0, 0 } };
        return true;
    };
    switch (LinkTest(int(c[0]))) {
    case LinkTest::Active: return set(Quantity::Active, 0, int(CmpOp::Eq), v > 0.f ? 1.f : 0.f);
    case LinkTest::LengthSup: return set(Quantity::LastLength, 0, sup, v);
    case LinkTest::LengthInf: return set(Quantity::LastLength, 0, inf, v);
    case LinkTest::ForceSup: return set(Quantity::LinkForce, observe::kAbs, sup, v);
    case LinkTest::ForceInf: return set(Quantity::LinkForce, observe::kAbs, inf, v);
    case LinkTest::ConnectedTo:
        set(Quantity::Connects, 0, int(CmpOp::Eq), 1.f);
        out.p[0] = v;
        return true;
    case LinkTest::NumSup: return set(Quantity::Index, 0, sup, v);
    case LinkTest::NumInf: return set(Quantity::Index, 0, inf, v);
    default: return false;
    }
}

// Whether mass i meets every condition of c (n floats; checked: testConditionsValid),
// compared in the state's precision.
template <int Dim, typename Real> bool massPasses(const Network<Dim, Real>& net, int i, const float* c, int n) {
    for (int k = 0; k < n; k += massConditionSize<Dim>(int(c[k])))
        if (!Values<Dim, Real>::holds(net, observe::Masses, massCondition<Dim>(c + k), i, nullptr))
            return false;
    return true;
}

// Whether xlink i meets every condition of c (code value pairs).
template <int Dim, typename Real> bool linkPasses(const Network<Dim, Real>& net, int i, const float* c, int n) {
    for (int k = 0; k + 1 < n; k += 2) {
        observe::Cond cond;
        if (!linkCondition(c + k, cond) || !Values<Dim, Real>::holds(net, observe::XLinks, cond, i, nullptr))
            return false;
    }
    return true;
}

// The mass closest to point p (Euclidean; 1D: |x - p|, not pmpd's signed quirk Q-C7), or -1.
template <int Dim, typename Real> int closestMass(const Network<Dim, Real>& net, const float* p) {
    int best = -1;
    Real bestQ = 0;
    for (int i = 0; i < net.numMasses(); ++i) {
        const Real q = distance2(net, i, p);
        if (best < 0 || q < bestQ) {
            best = i;
            bestQ = q;
        }
    }
    return best;
}

// The n masses closest to p, nearest first (ties: lower index first), as pmpd's
// closestMassN pairs: index, then d = p - x in 1D (the point minus the mass's position,
// signed, pmpd), the squared distance in 2D/3D. Ranked by distance (1D: |p - x|, as
// closestMass above). n <= kMaxClosest.
constexpr int kMaxClosest = 256; // (its ranking arrays live on the RT thread's stack)
static_assert(2 * kMaxClosest <= Reply::kMinFloats, "closestMassN's pairs fit every reply");
template <int Dim, typename Real> void closestMasses(const Network<Dim, Real>& net, const float* p, int n, Reply& r) {
    int best[kMaxClosest];
    Real bestQ[kMaxClosest];
    int found = 0;
    for (int i = 0; i < net.numMasses(); ++i) {
        const Real q = distance2(net, i, p);
        if (found == n && !(q < bestQ[n - 1]))
            continue;
        int k = found < n ? found++ : n - 1; // insert after every entry not farther (stable)
        for (; k > 0 && q < bestQ[k - 1]; --k) {
            best[k] = best[k - 1];
            bestQ[k] = bestQ[k - 1];
        }
        best[k] = i;
        bestQ[k] = q;
    }
    for (int k = 0; k < found; ++k) {
        r.add(float(best[k]));
        r.add(Dim == 1 ? float(p[0] - net.position(0, best[k])) : float(bestQ[k]));
    }
}

// pmpd's massInfo record: idx Id mobile M D2 x.. v.. f... The engine knows no group Id:
// its slot carries the number of masses (how many records a full answer has);
// MSSController puts the mass's group names there.
template <int Dim> constexpr int massInfoSize() { return 5 + 3 * Dim; }
template <int Dim, typename Real> void massInfo(const Network<Dim, Real>& net, int i, Reply& r) {
    r.add(float(i));
    r.add(float(net.numMasses()));
    r.add(net.invMass(i) > 0.f ? 1.f : 0.f);
    r.add(net.massM(i));
    r.add(net.dEnv(i));
    for (auto get : { &Network<Dim, Real>::position, &Network<Dim, Real>::velocity, &Network<Dim, Real>::force })
        for (int a = 0; a < Dim; ++a)
            r.add(float((net.*get)(a, i)));
}

// pmpd's linkInfo record for xlink i: type idx Id active m1 m2 K D Pow L0 Lmin Lmax V..
// (type: the mss::LawKind code; Id: the number of xlinks, as massInfo; V: a tLink's unit
// direction, 0 for the other kinds, so every record has the same size).
template <int Dim> constexpr int linkInfoSize() { return 12 + Dim; }
template <int Dim, typename Real> void linkInfo(const Network<Dim, Real>& net, int i, Reply& r) {
    const auto& l = net.xlink(i);
    for (float v : { float(l.kind), float(i), float(net.numXLinks()), float(l.active), float(l.a), float(l.b), l.K, l.D,
                     l.pow, l.L0, l.lMin, l.lMax })
        r.add(v);
    for (int a = 0; a < Dim; ++a)
        r.add(l.kind == int(LawKind::TLink) ? l.param(tLinkDir(a)) : 0.f);
}

// Mean and population standard deviation of a mass quantity (Pos, Vel, PendingForce) per
// axis, then (2D/3D) of its norm, over every mass, in double: the mean, then (std) the
// squares about it, as pmpd_stat.c (observe::stdAbout).
template <int Dim, typename Real> void massStatistics(const Network<Dim, Real>& net, Quantity quantity, bool stdDev, Reply& r) {
    // component a (3: the norm) of mass i
    auto component = [&](int i, int a) {
        Real c[3] = { 0, 0, 0 };
        Values<Dim, Real>::stateVector(net, quantity, i, c);
        if (a < 3)
            return double(c[a]);
        double q = 0;
        for (int k = 0; k < Dim; ++k)
            q += double(c[k]) * double(c[k]);
        return std::sqrt(q);
    };
    const int n = net.numMasses();
    for (int a = 0; a < 4; ++a) {
        if (a >= Dim && a < 3)
            continue;
        if (Dim == 1 && a == 3)
            continue; // 1D: the signed value only
        observe::Moments m;
        for (int i = 0; i < n; ++i)
            m.add(component(i, a));
        r.add(float(stdDev ? observe::stdAbout(n, m.mean(), [&](int i) { return component(i, a); }) : m.mean()));
    }
}

// Mean or standard deviation of the xlinks' lengths as their last step measured them.
template <int Dim, typename Real> void linkLengthStatistics(const Network<Dim, Real>& net, bool stdDev, Reply& r) {
    auto length = [&](int i) {
        return double(Values<Dim, Real>::value(net, observe::XLinks, int(Quantity::LastLength), 0, nullptr, i, nullptr));
    };
    const int n = net.numXLinks();
    observe::Moments m;
    for (int i = 0; i < n; ++i)
        m.add(length(i));
    r.add(float(stdDev ? observe::stdAbout(n, m.mean(), length) : m.mean()));
}

} // namespace query
} // namespace mss
