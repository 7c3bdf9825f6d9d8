// MSS engine: the nonlinear link laws ("xlinks") and force tables.
//
// An xlink joins two masses (three for a hinge) with one of several force laws,
// chosen per link (LawKind). Each law is one small function computing the scalar force
// along the link from its geometry; Network<Dim> dispatches on the kind, applies the
// common post-processing (force bound, breaking, creep and plasticity) and spreads the
// force to the masses. Semantics follow pmpd's control objects (docs/pmpd-behaviour.md
// §xlinks): Δ = x1 - x2, L = |Δ| (1D: the signed Δ), the gate Lmin <= L < Lmax and
// L != 0, the force F pulls the masses together when positive (f1 -= F Δ/L,
// f2 += F Δ/L), and the length rate L - Lprev is the damper's velocity (schemes with
// several force evaluations per step take the velocity form dL/dt instead, as links do).
//
// Real is the type of the state (float, pmpd's, or double): the laws compute in it.
// Parameters stay float.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace mss {

enum class LawKind : int {
    Table = 0,  // pmpd tabLink: F = D T_D(rate / D_L) + K T_K((L - L0) / K_L), tables morphable
    Power,      // pmpd/pmpd2d/pmpd3d `link`: F = D rate + K P(L - L0, Pow), gated (space-limited links)
    TLink,      // pmpd tLink: Power, force scaled component-wise by the unit vector V (p0..p2)
    Hinge,      // pmpd2d hinge (2D): angular spring at m2 between m1 and m3
    Pluck,      // mi.lib nlPluck: K e up to scale/2 (p0), falling back to 0 at scale
    Bow,        // mi.lib nlBow: friction on the relative velocity, D the coefficient, p0 the scale
    Clipped,    // mi.lib nlSpringDamperClipped: F = e min(K + Kc e^2, Kmax) + damping (Kc p0, Kmax p1)
    Saturating, // bounded force and stiffness: F = Fmax tanh(K e / Fmax) + damping (Fmax = fMax)
    Count
};

// The laws' own parameters, by name: each is a slot of XLinkT::p, which means something
// else per law. One table says which slot each name takes and which laws have it
// (kLawParamNames names them for sclang: MSSModel.set, the setScale/setKCubic/setKMax
// commands; the model buffer and the bindings keep the slots' names xP0 .. xP3).
enum class LawParam : int {
    KL,     // Table: the K table's input scale K_L (> 0)
    DL,     // Table: the D table's input scale D_L (> 0)
    DirX,   // TLink: the unit vector V the force is scaled by, component-wise
    DirY,
    DirZ,
    Scale,  // Pluck: the plectrum's reach; Bow: the friction curve's speed scale
    KCubic, // Clipped: Kc, the stiffening k + Kc e^2
    KMax,   // Clipped: the stiffness bound (0: none)
    Count
};
inline constexpr const char* kLawParamNames[] = { "kL", "dL", "dirX", "dirY", "dirZ", "scale", "kCubic", "kMax" };
static_assert(sizeof(kLawParamNames) / sizeof(kLawParamNames[0]) == std::size_t(LawParam::Count), "one name per parameter");

constexpr int lawParamSlot(LawParam q) {
    switch (q) {
    case LawParam::DL: return 1;
    case LawParam::DirY: return 1;
    case LawParam::DirZ: return 2;
    case LawParam::KMax: return 1;
    default: return 0;
    }
}

constexpr bool lawHasParam(LawKind law, LawParam q) {
    switch (q) {
    case LawParam::KL:
    case LawParam::DL: return law == LawKind::Table;
    case LawParam::DirX:
    case LawParam::DirY:
    case LawParam::DirZ: return law == LawKind::TLink;
    case LawParam::Scale: return law == LawKind::Pluck || law == LawKind::Bow;
    case LawParam::KCubic:
    case LawParam::KMax: return law == LawKind::Clipped;
    default: return false;
    }
}

// A tLink's direction, axis k.
constexpr LawParam tLinkDir(int k) { return LawParam(int(LawParam::DirX) + k); }

// One xlink. Plain data, so the model buffer and the commands fill it field by field.
// Real: the state type (the last length and force), as the network's.
template <typename Real> struct XLinkT {
    std::int32_t kind;
    std::int32_t a, b, c;   // masses (c: hinge only)
    float K, D, pow, L0;    // stiffness, damping, exponent, rest length (hinge: rest angle)
    float lMin, lMax;       // gate on the length (hinge: the angle)
    Real lPrev;             // last length (hinge: angle), for the damper
    float p[4];             // the law's parameters (LawParam: param() reads them by name)
    float dOffset;          // nonlinear damping: D (|rate| - dOffset) sgn(rate); 0: linear D rate
    float fMax;             // |F| <= fMax (0: unbounded); Saturating: the force bound
    float creep;            // L0 += creep (L - L0) each step ...
    float plastic;          // ... only while |F| > plastic (0: always): plastic deformation
    float breakLength;      // the link breaks when |L| > breakLength (0: never) ...
    float breakForce;       // ... or |F| > breakForce (0: never)
    float morph;            // position in the K (and D) table list, 0 .. count - 1
    std::int32_t kTable, kCount, dTable, dCount; // Table: first table index and count (0: identity)
    std::int32_t active;    // 0: inactive (no force, lPrev frozen), 1: active
    std::int32_t broken;    // set when it broke (it is then inactive)
    Real force;             // the last scalar force (for queries, tests and plasticity)

    float& param(LawParam q) { return p[lawParamSlot(q)]; }
    float param(LawParam q) const { return p[lawParamSlot(q)]; }
};
using XLink = XLinkT<float>;

// A table the host binds to a Buffer (or any memory): values data[k * stride], k < size.
struct Table {
    float source = -1.f; // the host's name for it (the UGen: a buffer number)
    const float* data = nullptr;
    int size = 0;
    int stride = 1;
};

namespace law {

template <typename R> R sgnPmpd(R z) { return z > 0 ? R(1) : R(-1); } // pmpd's sgn: sgn(0) = -1

// pmpd's power law K |z|^p, signed like z, in the two roundings pmpd uses (they differ in
// the last bit, and at z = 0 in the sign, so each keeps its own samples):
//
// power: pmpd's control objects (xlinks, hinges). Their pow_ch() computes pow() in double
// and returns a t_float, so P(z, p) = z^p for z > 0, -((-z)^p) otherwise, is rounded to
// the state type first and the product with K is a product in it (docs/pmpd-behaviour.md
// §float32). -(K * m) is K * (-m) bit for bit.
template <typename R> R power(float K, R z, float p) {
    const R m = static_cast<R>(std::pow(static_cast<double>(z > 0 ? z : -z), static_cast<double>(p)));
    return z > 0 ? R(K) * m : -(R(K) * m);
}

// powerProduct: pmpd~'s NLlinks. C's promotion rules make them form the product
// K * pow() in double and round it once; negative for z < 0. (mss_linkkernel.hpp's
// nlPower computes the same inside the NLlinks' two-pass kernel.)
template <typename R> R powerProduct(float K, R z, float p) {
    R f = static_cast<R>(static_cast<double>(K) * std::pow(static_cast<double>(std::fabs(z)), static_cast<double>(p)));
    return z < 0 ? -f : f;
}

// pmpd's table read T(a, p) (§tables): q = |p| n, linear between a[i] and a[i+1],
// the last value beyond the end, made odd with sgn(0) = -1. A missing table is the identity.
template <typename R> R readTable(const Table& t, R p) {
    if (!t.data || t.size < 1)
        return p;
    const int n = t.size;
    const R s = sgnPmpd(p);
    const R q = std::fabs(p) * R(n);
    if (!(q < R(n - 1))) // also NaN
        return s * t.data[(n - 1) * t.stride];
    const int i = int(q);
    const R fr = q - R(i);
    return s * (fr * t.data[(i + 1) * t.stride] + (1 - fr) * t.data[i * t.stride]);
}

// A list of `count` tables from `first`, morphed: m in [0, count - 1] interpolates
// linearly between neighbours (the emergence instrument's curve interpolation).
// count 0: the identity; count 1: the plain pmpd table read.
template <typename R> R readMorph(const Table* tables, int first, int count, float m, R p) {
    if (count <= 1)
        return count == 1 ? readTable(tables[first], p) : p;
    if (!(m > 0.f)) // also NaN
        return readTable(tables[first], p);
    if (m >= float(count - 1))
        return readTable(tables[first + count - 1], p);
    const int j = int(m);
    const float fr = m - float(j);
    const R lo = readTable(tables[first + j], p);
    const R hi = readTable(tables[first + j + 1], p);
    return lo + fr * (hi - lo);
}

// The damper: D rate, or with an offset v0, D (|rate| - v0) sgn(rate) (the paper's
// D(v - v0) for v0 > 0, which drives the length rate towards v0, and D(v + v0) for
// v0 < 0, which always opposes the motion). At rate 0 the offset form gives 0.
template <typename R> R damping(float D, R rate, float v0) {
    if (v0 == 0.f)
        return D * rate;
    if (rate == 0)
        return 0;
    R m = D * (std::fabs(rate) - v0);
    return rate > 0 ? m : -m;
}

template <typename R> R tableLaw(const XLinkT<R>& l, const Table* tables, R L, R rate) {
    const float kScale = l.param(LawParam::KL), dScale = l.param(LawParam::DL);
    R F = l.D * readMorph(tables, l.dTable, l.dCount, l.morph, rate / dScale);
    return F + l.K * readMorph(tables, l.kTable, l.kCount, l.morph, (L - l.L0) / kScale);
}

template <typename R> R powerLaw(const XLinkT<R>& l, R L, R rate) {
    return damping(l.D, rate, l.dOffset) + power(l.K, L - l.L0, l.pow);
}

template <typename R> R pluckLaw(const XLinkT<R>& l, R L, R rate) {
    const float scale = l.param(LawParam::Scale);
    const R e = L, ae = std::fabs(e);
    R F = 0;
    if (ae <= scale * 0.5f)
        F = l.K * e;
    else if (ae <= scale)
        F = l.K * ((e > 0 ? 0.5f : -0.5f) * scale - e);
    return F + damping(l.D, rate, l.dOffset);
}

// s: the relative speed (signed in 1D, its norm in 2D/3D).
template <typename R> R bowLaw(const XLinkT<R>& l, R s) {
    const float scale = l.param(LawParam::Scale);
    const R as = std::fabs(s);
    if (as < scale / 3.f)
        return l.D * s;
    if (as < scale) {
        R m = (scale / 3.f) * l.D - (l.D / 4.f) * as;
        return s > 0 ? m : -m;
    }
    return 0;
}

template <typename R> R clippedLaw(const XLinkT<R>& l, R L, R rate) {
    const R e = L - l.L0;
    const float kCubic = l.param(LawParam::KCubic), kMax = l.param(LawParam::KMax);
    R k = l.K + kCubic * e * e;
    if (kMax > 0.f && k > kMax)
        k = kMax;
    return e * k + damping(l.D, rate, l.dOffset);
}

template <typename R> R saturatingLaw(const XLinkT<R>& l, R L, R rate) {
    const R e = L - l.L0;
    const R spring = l.fMax > 0.f ? l.fMax * std::tanh(l.K * e / l.fMax) : l.K * e;
    return spring + damping(l.D, rate, l.dOffset);
}

// pmpd2d's angle wrap to (-pi, pi] with its pi (3.1415926) and fmodf.
template <typename R> R wrapAngle(R a) {
    const R pi = R(3.1415926f);
    R w = std::fmod(a + pi, 2 * pi);
    if (w <= 0)
        w += 2 * pi;
    return w - pi;
}

} // namespace law
} // namespace mss
