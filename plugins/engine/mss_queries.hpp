// MSS engine: pmpd's queries on a Network (docs/pmpd-behaviour.md §queries: tests,
// statistics, closestMass, grabMass): tests of masses and xlinks against conditions, the
// closest mass to a point, and means and standard deviations. The results go into a
// Reply the host sends to the language (the UGens: a node reply /mss_<query>).
#pragma once

#include "mss_network.hpp"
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

template <int Dim, typename Real>
Real norm2(const Network<Dim, Real>& net, int i, Real (Network<Dim, Real>::*get)(int, int) const) {
    Real q = 0;
    for (int k = 0; k < Dim; ++k) {
        Real v = (net.*get)(k, i);
        q += v * v;
    }
    return q;
}

// Mass i's squared distance to point p (Dim values).
template <int Dim, typename Real> Real distance2(const Network<Dim, Real>& net, int i, const float* p) {
    Real q = 0;
    for (int a = 0; a < Dim; ++a) {
        const Real d = net.position(a, i) - p[a];
        q += d * d;
    }
    return q;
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

template <int Dim, typename Real> bool massPasses(const Network<Dim, Real>& net, int i, const float* c, int n) {
    for (int k = 0; k < n;) {
        const int code = int(c[k]);
        const float v = c[k + 1];
        bool ok = true;
        if (code == int(MassTest::Mobile)) {
            ok = (net.invMass(i) > 0.f) == (v > 0.f);
        } else if (code < int(MassTest::SpeedSup)) {
            const int a = (code - 1) / 2;
            ok = ((code - 1) % 2 == 0) ? net.position(a, i) >= v : net.position(a, i) < v;
        } else if (code < int(MassTest::SpeedNormSup)) {
            const int a = (code - 7) / 2;
            ok = ((code - 7) % 2 == 0) ? net.velocity(a, i) >= v : net.velocity(a, i) < v;
        } else if (code <= int(MassTest::SpeedNormInf)) {
            const Real q = norm2(net, i, &Network<Dim, Real>::velocity);
            ok = code == int(MassTest::SpeedNormSup) ? q >= v * v : q < v * v;
        } else if (code < int(MassTest::ForceNormSup)) {
            const int a = (code - 15) / 2;
            ok = ((code - 15) % 2 == 0) ? net.force(a, i) >= v : net.force(a, i) < v;
        } else if (code <= int(MassTest::ForceNormInf)) {
            const Real q = norm2(net, i, &Network<Dim, Real>::force);
            ok = code == int(MassTest::ForceNormSup) ? q >= v * v : q < v * v;
        } else if (code <= int(MassTest::MassInf)) {
            ok = code == int(MassTest::MassSup) ? net.massM(i) >= v : net.massM(i) < v;
        } else if (code >= int(MassTest::NbLinkSup) && code <= int(MassTest::NbLinkEqual)) {
            const float d = float(net.numLinksAt(i));
            ok = code == int(MassTest::NbLinkSup) ? d > v : code == int(MassTest::NbLinkInf) ? d < v : d == v;
        } else if (code >= int(MassTest::NumSup)) {
            ok = code == int(MassTest::NumSup) ? float(i) >= v : float(i) < v;
        } else {
            const Real q = distance2(net, i, c + k + 1);
            const float r = c[k + 1 + Dim];
            ok = code == int(MassTest::DistanceSup) ? q >= r * r : q < r * r;
        }
        if (!ok)
            return false;
        k += massConditionSize<Dim>(code);
    }
    return true;
}

template <int Dim, typename Real> bool linkPasses(const Network<Dim, Real>& net, int i, const float* c, int n) {
    const auto& l = net.xlink(i);
    for (int k = 0; k + 1 < n; k += 2) {
        const int code = int(c[k]);
        const float v = c[k + 1];
        bool ok = true;
        switch (LinkTest(code)) {
        case LinkTest::Active: ok = (l.active != 0) == (v > 0.f); break;
        case LinkTest::LengthSup: ok = l.lPrev >= v; break;
        case LinkTest::LengthInf: ok = l.lPrev < v; break;
        case LinkTest::ForceSup: ok = std::fabs(l.force) >= v; break;
        case LinkTest::ForceInf: ok = std::fabs(l.force) < v; break;
        case LinkTest::ConnectedTo: ok = float(l.a) == v || float(l.b) == v || (l.c >= 0 && float(l.c) == v); break;
        case LinkTest::NumSup: ok = float(i) >= v; break;
        case LinkTest::NumInf: ok = float(i) < v; break;
        default: ok = false; break;
        }
        if (!ok)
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
        r.add(l.kind == int(LawKind::TLink) ? l.p[a] : 0.f);
}

// Mean and population standard deviation of a mass quantity per axis and of its norm.
template <int Dim, typename Real>
void massStatistics(const Network<Dim, Real>& net, Real (Network<Dim, Real>::*get)(int, int) const, bool stdDev, Reply& r) {
    const int n = net.numMasses();
    double sum[4] = { 0, 0, 0, 0 }, sq[4] = { 0, 0, 0, 0 };
    for (int i = 0; i < n; ++i) {
        double q = 0;
        for (int a = 0; a < Dim; ++a) {
            const double v = (net.*get)(a, i);
            sum[a] += v;
            sq[a] += v * v;
            q += v * v;
        }
        sum[3] += std::sqrt(q);
        sq[3] += q;
    }
    for (int a = 0; a < 4; ++a) {
        if (a >= Dim && a < 3)
            continue;
        if (Dim == 1 && a == 3)
            continue; // 1D: the signed value only
        const double mean = n > 0 ? sum[a] / n : 0.0;
        const double var = n > 0 ? sq[a] / n - mean * mean : 0.0;
        r.add(float(stdDev ? std::sqrt(var > 0 ? var : 0) : mean));
    }
}

} // namespace query
} // namespace mss
