// MSS engine: what the fast kernels for regular structures (MSSString, MSSMembrane) share.
//
// A regular structure is a line (string) or a grid (membrane) of masses M = 1 moving in
// one direction, as a pmpd~ 1D model: each mass is linked to its neighbours along each
// axis (links K, D: F = K(x1 - x2) + D(v1 - v2)), optionally to its second neighbours
// (links K2, no damping), and optionally damped towards the ground (a link K = 0, D = Dg
// to a fixed mass: F = Dg v). Each end of an axis has a border:
//   Fixed  a fixed mass at rest beyond the end (x = 0). With second-neighbour links the
//          end is hinged: the second-neighbour link beyond it reaches the mirror image of
//          the end mass (x = -x_end), which is the same as a link of stiffness 2*K2 from
//          the end mass to the fixed mass.
//   Open   no link beyond the end.
//   Looped the two ends of the axis are neighbours (a ring; both ends must be Looped).
// One step is the pmpd~ step (docs/pmpd-behaviour.md §step): forces from the positions
// and velocities of the previous step, then v += f, x += v. The kernels compute it per
// mass as a stencil over contiguous arrays, in place, adding each mass's forces in the
// order pmpd~'s link loop adds them for the equivalent MSS1D model (mss_stencil.hpp), so
// they are bit-identical to that model (tests/engine/test_string.cpp, test_membrane.cpp).
//
// Positions 0..1 along an axis (excitation and pickup points) are linear between masses:
// 0 and 1 are the two ends; a fixed end is its fixed mass (one spacing beyond the last
// mobile mass), an open end is the last mass itself; on a loop, 0 and 1 are both mass 0.
// So with fixed ends mass i (0-based) sits at (i + 1) / (N + 1).
//
// This file also holds the tuning in physical units: fundamental frequency in Hz, T60
// in seconds, an inharmonicity coefficient and the share of frequency-dependent loss,
// turned into K, D, K2, Dg per step (closed forms where they exist, otherwise a banded
// inverse iteration on the structure's own stiffness matrix).
#pragma once

#include "mss_arena.hpp"
#include "mss_base.hpp" // mss::Signal

#include <cmath>
#include <limits>
#include <cstddef>
#include <cstdint>
#include <cstring>

// The kernels' vectors: GCC/clang vector extensions (SSE/AVX on x86, NEON on aarch64),
// or, for other compilers (MSVC) or with MSS_PORTABLE_VECTORS defined, plain arrays of
// lanes in loops the compiler may vectorise itself (mss_stencil.hpp). Same samples.
#if defined(__GNUC__) && !defined(MSS_PORTABLE_VECTORS)
#define MSS_GNU_VECTORS 1
#else
#define MSS_GNU_VECTORS 0
#endif

// Run-time choice among SSE2, AVX2 and AVX-512 variants: x86 with GNU vectors only.
#if MSS_GNU_VECTORS && (defined(__x86_64__) || defined(__i386__))
#define MSS_X86_DISPATCH 1
#else
#define MSS_X86_DISPATCH 0
#endif

namespace mss {
namespace regular {

enum class Border : int { Fixed = 0, Open = 1, Looped = 2 };

inline bool borderFromFloat(float v, Border& b) {
    if (v == 0.f)
        b = Border::Fixed;
    else if (v == 1.f)
        b = Border::Open;
    else if (v == 2.f)
        b = Border::Looped;
    else
        return false;
    return true;
}

inline const char* borderName(Border b) {
    return b == Border::Fixed ? "fixed" : b == Border::Open ? "open" : "looped";
}

// Per-step coefficients of the links (mass M = 1): neighbour K, D; second-neighbour K2;
// ground damping Dg.
struct StepCoeffs {
    float k = 0.f, d = 0.f, k2 = 0.f, dg = 0.f;
};

inline bool finite(float v) { return v - v == 0.f; }
inline float finiteOr(float v, float fallback) { return finite(v) ? v : fallback; }

// A T60 input (seconds) as the physical mode reads it: +inf means undamped (the help's
// word), so it becomes the largest float, which the Tuner takes as undamped (t60 >= 1e30)
// and which, unlike inf, passes the rule "a non-finite value is ignored, the last finite
// one holds" and ramps without NaN. NaN and -inf stay non-finite: ignored.
constexpr float kUndampedT60 = std::numeric_limits<float>::max();
inline float t60Input(float v) { return v == std::numeric_limits<float>::infinity() ? kUndampedT60 : v; }

// A point on an axis: up to two masses (i0, i1) with weights (1 - w, w). An index
// outside [0, n) is a fixed border mass: it takes no excitation and reads 0.
struct Point {
    int i0, i1;
    float w;
};

// One axis of a regular structure: n masses, a border at each end.
struct Axis {
    int n = 0;
    Border lo = Border::Fixed, hi = Border::Fixed;

    bool looped() const { return lo == Border::Looped; }
    bool valid() const { return n >= 2 && ((lo == Border::Looped) == (hi == Border::Looped)); }
    // Spacings from position 0 to position 1.
    int span() const {
        if (looped())
            return n;
        return (hi == Border::Fixed ? n : n - 1) - (lo == Border::Fixed ? -1 : 0);
    }

    Point locate(float p) const {
        if (!finite(p))
            p = 0.f;
        Point pt;
        if (looped()) {
            float t = (p - std::floor(p)) * float(n);
            int i = int(t);
            if (i >= n)
                i = n - 1;
            if (i < 0)
                i = 0;
            pt.i0 = i;
            pt.i1 = i + 1 == n ? 0 : i + 1;
            pt.w = t - float(i);
            return pt;
        }
        p = p < 0.f ? 0.f : (p > 1.f ? 1.f : p);
        const int e0 = lo == Border::Fixed ? -1 : 0;
        const int e1 = hi == Border::Fixed ? n : n - 1;
        float t = float(e0) + p * float(e1 - e0);
        int i = int(std::floor(t));
        if (i > e1 - 1)
            i = e1 - 1;
        if (i < e0)
            i = e0;
        pt.i0 = i;
        pt.i1 = i + 1;
        pt.w = t - float(i);
        if (pt.w < 0.f)
            pt.w = 0.f;
        if (pt.w > 1.f)
            pt.w = 1.f;
        return pt;
    }
};

// An excitation point: a force added to, or a position imposed on, the masses around a
// continuous position. gate scales the force, or sets how firmly the position is held
// (0..1: 1 holds the masses at the signal, like an MSS1D fixed mass driven by inPos).
struct Exciter {
    bool position = false;
    Signal signal { nullptr, 0 };
    Signal pos[2] = { { nullptr, 0 }, { nullptr, 0 } }; // x (and y for membranes)
    Signal gate { nullptr, 0 };
};

// The two steps of an exciter's sample that strings and membranes share (the struct
// Now, one per kernel, has position, u and the weights w[] of the masses around the
// point). exciterGate: the signal at sample s into now.u (0 where not finite); returns
// the gate, which for a position exciter is the holding weight, in [0, 1].
template <class Now> MSS_ALWAYS_INLINE float exciterGate(const Exciter& e, int s, Now& now) {
    now.position = e.position;
    now.u = finiteOr(e.signal.data[std::ptrdiff_t(s) * e.signal.stride], 0.f);
    float g = finiteOr(e.gate.data[std::ptrdiff_t(s) * e.gate.stride], 0.f);
    if (e.position)
        g = g < 0.f ? 0.f : (g > 1.f ? 1.f : g);
    return g;
}

// Imposed positions: a position exciter holds each of its K masses (index(now, k): its
// offset in x and v) at its signal with its weight w; a weight of 0 is a fixed mass.
template <int K, class Now, class Index>
MSS_ALWAYS_INLINE void holdPositions(const Now* now, int numEx, float* x, float* v, Index index) {
    for (int e = 0; e < numEx; ++e) {
        if (!now[e].position)
            continue;
        for (int k = 0; k < K; ++k) {
            float w = now[e].w[k];
            if (w == 0.f)
                continue;
            std::ptrdiff_t p = index(now[e], k);
            x[p] = x[p] * (1.f - w) + now[e].u * w;
            v[p] = v[p] * (1.f - w);
        }
    }
}

// A pickup: the interpolated position or velocity around a continuous position.
struct Pickup {
    bool velocity = false;
    Signal pos[2] = { { nullptr, 0 }, { nullptr, 0 } };
    float* out = nullptr;
};

// Coefficients for each sample of a block: data[s * stride].
struct CoeffSignal {
    const StepCoeffs* data;
    int stride;
};

constexpr int kMaxExciters = 64;
constexpr int kMaxPickups = 512;
constexpr int kGhost = 16; // floats of padding on each side of a string array (64 bytes)

// ---- instruction-set dispatch ----

// Sse2 is the 4-lane variant every CPU runs: SSE2 on x86-64, NEON on aarch64 (the same
// GNU vector code, compiled for it), or the portable lanes.
enum class Isa : int { Sse2 = 0, Avx2 = 1, Avx512 = 2 };

#if !MSS_GNU_VECTORS
constexpr const char* kBaseIsaName = "portable";
#elif defined(__aarch64__) || defined(__ARM_NEON)
constexpr const char* kBaseIsaName = "neon";
#else
constexpr const char* kBaseIsaName = "sse2";
#endif

inline const char* isaName(Isa isa) {
    return isa == Isa::Avx512 ? "avx512f" : isa == Isa::Avx2 ? "avx2" : kBaseIsaName;
}

// The widest instruction set this CPU (and OS) supports among the kernels' variants.
// All variants compute the same operations in the same order (no FMA: the engine builds
// with -ffp-contract=off), so they give bit-identical results; only the speed differs.
inline bool isaSupported(Isa isa) {
#if MSS_X86_DISPATCH
    __builtin_cpu_init();
    switch (isa) {
    case Isa::Sse2: return true;
    case Isa::Avx2: return __builtin_cpu_supports("avx2");
    case Isa::Avx512: return __builtin_cpu_supports("avx512f");
    }
    return false;
#else
    return isa == Isa::Sse2;
#endif
}

// AVX-512 is taken where its clock penalty is small: cores with AVX512-VBMI2 (Intel Ice
// Lake and later, AMD Zen 4 and later), where it is 20-25 % faster than AVX2 (bench/
// REPORT_string.md). On Skylake-SP and Cascade Lake (no VBMI2) 512-bit arithmetic can lower
// the clock of the whole core, slowing every other UGen, so AVX2 is taken there.
inline bool avx512Cheap() {
#if MSS_X86_DISPATCH
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vbmi2");
#else
    return false;
#endif
}

inline Isa bestIsa() {
    if (avx512Cheap())
        return Isa::Avx512;
    return isaSupported(Isa::Avx2) ? Isa::Avx2 : Isa::Sse2;
}

// For a string of n masses: a string shorter than kAvx512MinString is one or a few
// vectors, where the 512-bit variant's higher fixed cost per step outweighs its width
// (measured: 2.4 against 1.4 ns per mass per sample at N = 16, even at N = 128; faster
// from about 256 masses on).
constexpr int kAvx512MinString = 256;
inline Isa bestStringIsa(Isa isa, int n) {
    return isa == Isa::Avx512 && n < kAvx512MinString && isaSupported(Isa::Avx2) ? Isa::Avx2 : isa;
}

// The instruction set a name forces on every structure (MSS_ISA=sse2|avx2|avx512 in the
// server's environment; null: none): true with isa set to it if this CPU supports it
// (another name forces the isa given, the best one); false, isa unchanged, otherwise.
inline bool forcedIsa(const char* name, Isa& isa) {
    if (!name)
        return false;
    Isa want = isa;
    if (!std::strcmp(name, "sse2"))
        want = Isa::Sse2;
    else if (!std::strcmp(name, "avx2"))
        want = Isa::Avx2;
    else if (!std::strcmp(name, "avx512"))
        want = Isa::Avx512;
    if (!isaSupported(want))
        return false;
    isa = want;
    return true;
}

// ---- banded symmetric eigen solver (tuning for open borders with bending stiffness) ----

// The lowest eigenpair of a symmetric pentadiagonal matrix H (diagonal d, first and
// second off-diagonals e, g), optionally restricted to vectors orthogonal to the
// constant vector (when H has the rigid-motion null space of an open-open axis).
// Inverse iteration with a small positive shift; x holds the start vector and gets the
// eigenvector. Work arrays: piv, l1, l2, y (n each). Returns the eigenvalue, or a
// negative number if the shifted matrix is not positive definite.
inline double lowestEigenpair(int n, const double* d, const double* e, const double* g, bool deflateConstant,
                              double shift, double* x, double* piv, double* l1, double* l2, double* y,
                              int maxIterations = 60) {
    // LDL^T of H + shift I (band 2)
    for (int j = 0; j < n; ++j) {
        double dj = d[j] + shift;
        if (j >= 1)
            dj -= l1[j - 1] * l1[j - 1] * piv[j - 1];
        if (j >= 2)
            dj -= l2[j - 2] * l2[j - 2] * piv[j - 2];
        if (!(dj > 0.0))
            return -1.0;
        piv[j] = dj;
        if (j + 1 < n) {
            double v = e[j];
            if (j >= 1)
                v -= l2[j - 1] * l1[j - 1] * piv[j - 1];
            l1[j] = v / dj;
        } else {
            l1[j] = 0.0;
        }
        l2[j] = j + 2 < n ? g[j] / dj : 0.0;
    }
    auto project = [&](double* v) {
        if (!deflateConstant)
            return;
        double m = 0.0;
        for (int i = 0; i < n; ++i)
            m += v[i];
        m /= double(n);
        for (int i = 0; i < n; ++i)
            v[i] -= m;
    };
    auto normalise = [&](double* v) {
        double s = 0.0;
        for (int i = 0; i < n; ++i)
            s += v[i] * v[i];
        s = std::sqrt(s);
        if (!(s > 0.0))
            return false;
        for (int i = 0; i < n; ++i)
            v[i] /= s;
        return true;
    };
    auto rayleigh = [&](const double* v) {
        double r = 0.0;
        for (int i = 0; i < n; ++i) {
            double hv = d[i] * v[i];
            if (i >= 1)
                hv += e[i - 1] * v[i - 1];
            if (i + 1 < n)
                hv += e[i] * v[i + 1];
            if (i >= 2)
                hv += g[i - 2] * v[i - 2];
            if (i + 2 < n)
                hv += g[i] * v[i + 2];
            r += v[i] * hv;
        }
        return r;
    };
    project(x);
    if (!normalise(x))
        return -1.0;
    double lambda = rayleigh(x);
    for (int it = 0; it < maxIterations; ++it) {
        for (int i = 0; i < n; ++i) { // forward: L z = x
            double z = x[i];
            if (i >= 1)
                z -= l1[i - 1] * y[i - 1];
            if (i >= 2)
                z -= l2[i - 2] * y[i - 2];
            y[i] = z;
        }
        for (int i = 0; i < n; ++i)
            y[i] /= piv[i];
        for (int i = n - 1; i >= 0; --i) { // backward: L^T x = y
            double z = y[i];
            if (i + 1 < n)
                z -= l1[i] * x[i + 1];
            if (i + 2 < n)
                z -= l2[i] * x[i + 2];
            x[i] = z;
        }
        project(x);
        if (!normalise(x))
            return -1.0;
        double next = rayleigh(x);
        bool done = std::fabs(next - lambda) <= 1e-13 * std::fabs(next);
        lambda = next;
        if (done)
            break;
    }
    return lambda;
}

// The number of eigenvalues of the pentadiagonal H below sigma (Sylvester's inertia:
// the negative pivots of the LDL^T factorisation of H - sigma I). piv, l1, l2: work.
inline int countBelow(int n, const double* d, const double* e, const double* g, double sigma, double* piv,
                      double* l1, double* l2) {
    int count = 0;
    for (int j = 0; j < n; ++j) {
        double dj = d[j] - sigma;
        if (j >= 1)
            dj -= l1[j - 1] * l1[j - 1] * piv[j - 1];
        if (j >= 2)
            dj -= l2[j - 2] * l2[j - 2] * piv[j - 2];
        if (dj == 0.0)
            dj = -1e-300; // on an eigenvalue: count it as below
        if (dj < 0.0)
            ++count;
        piv[j] = dj;
        if (j + 1 < n) {
            double v = e[j];
            if (j >= 1)
                v -= l2[j - 1] * l1[j - 1] * piv[j - 1];
            l1[j] = v / dj;
        }
        l2[j] = j + 2 < n ? g[j] / dj : 0.0;
    }
    return count;
}

// ---- tuning in physical units ----

// The eigenvalues of the nearest-neighbour operator A (unit links, fixed border masses
// at 0) of one axis, mode m = 0, 1, ... in ascending order (m = 0 is 0 for an axis that
// can move rigidly: open-open, looped). Exact for the discrete structure.
inline double axisEigenA(const Axis& a, int m) {
    const double pi = 3.14159265358979323846;
    auto s2 = [](double t) {
        double s = std::sin(t);
        return 4.0 * s * s;
    };
    if (a.looped()) {
        int k = (m + 1) / 2;
        return s2(double(k) * pi / double(a.n));
    }
    bool fl = a.lo == Border::Fixed, fh = a.hi == Border::Fixed;
    if (fl && fh)
        return s2(double(m + 1) * pi / (2.0 * double(a.n + 1)));
    if (!fl && !fh)
        return s2(double(m) * pi / (2.0 * double(a.n)));
    return s2(double(2 * m + 1) * pi / (2.0 * double(2 * a.n + 1)));
}

inline bool axisRigid(const Axis& a) { return a.looped() || (a.lo == Border::Open && a.hi == Border::Open); }

// The bending part has a closed form (H = A + beta A^2, the modes of A) unless an end is open.
inline bool axisClosedForm(const Axis& a) { return a.lo != Border::Open && a.hi != Border::Open; }

// Stiffness matrix of one axis (unit K_s: neighbour links 1 + 4 beta, second-neighbour
// links -beta, the border rules above), pentadiagonal, for a non-looped axis. With
// beta = 0 it is A itself.
inline void axisStiffness(const Axis& a, double beta, double* d, double* e, double* g) {
    const int n = a.n;
    const double s1 = 1.0 + 4.0 * beta, s2 = -beta;
    for (int i = 0; i < n; ++i)
        d[i] = e[i] = g[i] = 0.0;
    auto link = [&](int i, int j, double s) { // i < j, both masses
        d[i] += s;
        d[j] += s;
        if (j == i + 1)
            e[i] -= s;
        else
            g[i] -= s;
    };
    for (int i = 0; i + 1 < n; ++i)
        link(i, i + 1, s1);
    for (int i = 0; i + 2 < n; ++i)
        link(i, i + 2, s2);
    if (a.lo == Border::Fixed) {
        d[0] += s1 + 2.0 * s2; // link to the fixed mass, mirror link
        if (n >= 2)
            d[1] += s2;
    }
    if (a.hi == Border::Fixed) {
        d[n - 1] += s1 + 2.0 * s2;
        if (n >= 2)
            d[n - 2] += s2;
    }
}

// v^T A v for one axis (A: unit nearest-neighbour links, fixed borders).
inline double axisQuadA(const Axis& a, const double* v) {
    const int n = a.n;
    double s = 0.0;
    for (int i = 0; i + 1 < n; ++i) {
        double dv = v[i + 1] - v[i];
        s += dv * dv;
    }
    if (a.lo == Border::Fixed)
        s += v[0] * v[0];
    if (a.hi == Border::Fixed)
        s += v[n - 1] * v[n - 1];
    return s;
}

// Physical parameters of a string or membrane.
struct Physical {
    double freq = 220.0;  // fundamental, Hz
    double t60 = 2.0;     // seconds for the fundamental to decay by 60 dB
    double inharm = 0.0;  // bending stiffness, as a stiff string's inharmonicity coefficient B
    double hfLoss = 0.5;  // share (0..1) of the fundamental's loss due to link damping D
};

// Turns physical parameters into per-step coefficients for a structure of 1 or 2 axes.
// The eigen data depend only on the inharmonicity: setInharm computes them (closed form,
// or the banded inverse iteration for axes with an open end), coeffs is then cheap.
class Tuner {
public:
    static constexpr int kMaxDims = 2;

    static std::size_t bytesNeeded(const Axis* axes, int dims) {
        Tuner t;
        Arena counter;
        t.carve(counter, axes, dims);
        return counter.used();
    }

    bool init(void* memory, std::size_t bytes, const Axis* axes, int dims, double stepRate) {
        if (dims < 1 || dims > kMaxDims || !(stepRate > 0.0))
            return false;
        Arena arena = alignedArena(memory, bytes);
        carve(arena, axes, dims);
        if (arena.overflowed())
            return false;
        mDims = dims;
        mRate = stepRate;
        for (int k = 0; k < dims; ++k) {
            mAxis[k] = axes[k];
            mWarm[k] = false;
        }
        mBeta = -1.0;
        setInharm(0.0);
        return true;
    }

    // beta: the bending-to-tension ratio K_b / K_s of the links, from B (>= 0).
    double betaFor(double inharm) const {
        if (!(inharm > 0.0))
            return 0.0;
        const double pi = 3.14159265358979323846;
        double len = 0.0;
        for (int k = 0; k < mDims; ++k) {
            double l = mAxis[k].looped() ? double(mAxis[k].n) / 2.0 : double(mAxis[k].span());
            len = l > len ? l : len;
        }
        double beta = inharm * (len / pi) * (len / pi);
        return beta < 1e6 ? beta : 1e6;
    }

    void setInharm(double inharm) {
        double beta = betaFor(inharm);
        if (beta == mBeta)
            return;
        mBeta = beta;
        AxisModes modes[kMaxDims];
        for (int k = 0; k < mDims; ++k)
            modes[k] = axisModes(k, beta);
        // the fundamental: the lowest non-zero sum of one mode per axis
        if (mDims == 1) {
            const AxisModes& m = modes[0];
            mLambda = m.rigid ? m.lambda1 : m.lambda0;
            mQuadA = m.rigid ? m.quad1 : m.quad0;
        } else {
            const AxisModes& x = modes[0];
            const AxisModes& y = modes[1];
            if (!(x.rigid && y.rigid)) {
                mLambda = x.lambda0 + y.lambda0;
                mQuadA = x.quad0 + y.quad0;
            } else if (x.lambda1 <= y.lambda1) {
                mLambda = x.lambda1;
                mQuadA = x.quad1;
            } else {
                mLambda = y.lambda1;
                mQuadA = y.quad1;
            }
        }
    }

    double beta() const { return mBeta; }
    // The fundamental's eigenvalue of the stiffness operator per unit K_s, and of A.
    double lambda() const { return mLambda; }
    double quadA() const { return mQuadA; }
    double stepRate() const { return mRate; }

    // Per-step coefficients for a fundamental freq (Hz), decay t60 (s), loss share
    // hfLoss, at the inharmonicity of the last setInharm. With modal damping (every
    // border combination without an open end and bending) the fundamental of the
    // discrete structure is exactly freq and decays exactly in t60.
    //
    // Per mode of the step (docs/pmpd-scenarios.md §S2), with mu its stiffness and eta its damping
    // eigenvalue per step, x[n+1] = (2 - mu - eta) x[n] - (1 - eta) x[n-1]: stable iff
    // mu + 2 eta < 4. The fundamental needs eta = delta (from t60) whatever the split;
    // the link dampers' share h gives the top mode eta_top = delta (1 - h + h aMax / quadA),
    // which grows with (N + 1)^2, while ground damping gives every mode the same delta.
    // So the split keeps the largest link share up to hfLoss that leaves the top mode
    // stable, and moves the rest to ground damping: freq and t60 stay exact. Only if even
    // ground damping alone leaves no room (freq above maxFreq(t60)) is the stiffness
    // lowered: the structure then plays maxFreq(t60), still with the exact t60.
    StepCoeffs coeffs(double freq, double t60, double hfLoss) const {
        const double pi = 3.14159265358979323846;
        double w = freq > 0.0 ? 2.0 * pi * freq / mRate : 0.0;
        if (!(w < pi))
            w = pi;
        double delta = 0.0;
        if (t60 < 1e-3)
            t60 = 1e-3;
        if (t60 < 1e30) {
            double steps = t60 * mRate;
            delta = -std::expm1(-6.0 * std::log(10.0) / steps); // amplitude factor sqrt(1 - delta) per step
        }
        double h = hfLoss > 0.0 ? (hfLoss < 1.0 ? hfLoss : 1.0) : 0.0;
        double r = std::sqrt(1.0 - delta);
        double sw = std::sin(w / 2.0);
        // docs/pmpd-scenarios.md §S2: cos w = (2 - mu - delta) / (2 sqrt(1 - delta)),
        // without cancellation
        double mu = (1.0 - r) * (1.0 - r) + 4.0 * r * sw * sw;
        double ks = mLambda > 0.0 ? mu / mLambda : 0.0;
        // Gershgorin bounds of the top mode, per unit K_s and per unit link D
        const double muTopPerKs = stiffnessBound(), etaTopPerD = 4.0 * double(mDims);
        const double muTopMax = kStabilityLimit - 2.0 * delta; // with all the loss on the ground
        mClamped = ks * muTopPerKs > muTopMax;
        if (mClamped)
            ks = muTopMax / muTopPerKs;
        // the link share the top mode can take: mu_top + 2 delta (1 + h (aMax / quadA - 1)) <= limit
        double share = h;
        const double excess = mQuadA > 0.0 ? etaTopPerD / mQuadA - 1.0 : 0.0;
        if (h > 0.0 && delta > 0.0 && excess > 0.0) {
            double most = (muTopMax - ks * muTopPerKs) / (2.0 * delta * excess);
            share = most < h ? (most > 0.0 ? most : 0.0) : h;
        }
        mLinkShare = share;
        const double kb = mBeta * ks;
        StepCoeffs c;
        c.k = float(ks + 4.0 * kb);
        c.k2 = float(-kb);
        c.d = float(mQuadA > 0.0 ? share * delta / mQuadA : 0.0);
        c.dg = float((1.0 - share) * delta);
        return c;
    }

    // True if the last coeffs call had to lower the stiffness to stay stable: the
    // fundamental asked for is above maxFreq(t60), the highest this structure can play
    // with that decay (more loops, fewer masses or less inharmonicity raise it).
    bool clamped() const { return mClamped; }

    // The share of the fundamental's loss the last coeffs call gave the link dampers:
    // hfLoss, or less where the top mode could not take more (the rest is ground damping).
    double linkShare() const { return mLinkShare; }

    // The highest stable fundamental (Hz) with decay t60 (s; inf: undamped) at the current
    // inharmonicity, whatever hfLoss (the loss the link dampers cannot carry goes to the
    // ground): what coeffs plays for any freq above it. MSSRegular.sc (*maxFreq) mirrors it.
    double maxFreq(double t60) const {
        const double pi = 3.14159265358979323846;
        const double delta = deltaFor(t60);
        const double r = std::sqrt(1.0 - delta);
        const double mu = (kStabilityLimit - 2.0 * delta) / stiffnessBound() * mLambda;
        const double s2 = (mu - (1.0 - r) * (1.0 - r)) / (4.0 * r); // sin^2(w / 2), inverting coeffs
        if (!(s2 > 0.0))
            return 0.0;
        return s2 < 1.0 ? 2.0 * std::asin(std::sqrt(s2)) * mRate / (2.0 * pi) : mRate / 2.0;
    }

    StepCoeffs coeffs(const Physical& p) {
        setInharm(p.inharm);
        return coeffs(p.freq, p.t60, p.hfLoss);
    }

private:
    // mu + 2 eta of the top mode stays below this (4 is the edge; 0.25 % margin)
    static constexpr double kStabilityLimit = 3.99;

    // The per-step damping eigenvalue that decays in t60 s: amplitude sqrt(1 - delta) per
    // step. t60 is at least 1 ms, and delta at most what leaves the top mode some stiffness.
    double deltaFor(double t60) const {
        if (!(t60 < 1e30))
            return 0.0;
        if (!(t60 >= 1e-3))
            t60 = 1e-3;
        double delta = -std::expm1(-6.0 * std::log(10.0) / (t60 * mRate));
        const double most = (kStabilityLimit - 0.5) / 2.0; // absurdly short decays at low step rates
        return delta < most ? delta : most;
    }

    // Gershgorin bound of the stiffness operator's top eigenvalue per unit K_s.
    double stiffnessBound() const { return double(mDims) * (4.0 + 16.0 * mBeta); }

    struct AxisModes {
        bool rigid;
        double lambda0, quad0; // lowest mode (0, 0 for a rigid axis)
        double lambda1, quad1; // lowest non-zero mode of a rigid axis
    };

    AxisModes axisModes(int k, double beta) {
        const Axis& a = mAxis[k];
        AxisModes m;
        m.rigid = axisRigid(a);
        auto closed = [beta](double la) { return la + beta * la * la; };
        double la0 = axisEigenA(a, 0), la1 = axisEigenA(a, 1);
        m.lambda0 = closed(la0);
        m.quad0 = la0;
        m.lambda1 = closed(la1);
        m.quad1 = la1;
        if (axisClosedForm(a) || beta == 0.0 || !mVec[k])
            return m;
        // an open end with bending: the lowest (non-rigid) eigenpair of the stiffness matrix
        const int n = a.n;
        axisStiffness(a, beta, mD[k], mE[k], mG[k]);
        double* v = mVec[k];
        // A generic start (every symmetry class: with bending a symmetric mode can fall
        // below the first antisymmetric one), or the last eigenvector plus a little of it.
        for (int i = 0; i < n; ++i) {
            double generic = std::sin(1.234567 * double(i) + 0.4) + 0.3 * std::cos(0.377 * double(i));
            v[i] = mWarm[k] ? v[i] + 1e-3 * generic : generic;
        }
        double guess = m.rigid ? m.lambda1 : m.lambda0;
        double shift = m.rigid ? 1e-3 * guess : 0.0;
        const int below = m.rigid ? 1 : 0; // the rigid mode (0) lies below an open-open axis's fundamental
        double lam = -1.0;
        for (int attempt = 0; attempt < 2 && lam <= 0.0; ++attempt) {
            if (attempt == 1)
                for (int i = 0; i < n; ++i)
                    v[i] = std::sin(0.731 * double(i * i) + 1.1);
            lam = lowestEigenpair(n, mD[k], mE[k], mG[k], m.rigid, shift, v, mPiv[k], mL1[k], mL2[k], mY[k],
                                  attempt == 0 ? 200 : 2000);
            // verify: no other eigenvalue below (besides the rigid one)
            if (lam > 0.0
                && countBelow(n, mD[k], mE[k], mG[k], lam * (1.0 - 1e-7), mPiv[k], mL1[k], mL2[k]) > below)
                lam = -1.0;
        }
        if (lam > 0.0) {
            mWarm[k] = true;
            double q = axisQuadA(a, v);
            if (m.rigid) {
                m.lambda1 = lam;
                m.quad1 = q;
            } else {
                m.lambda0 = lam;
                m.quad0 = q;
            }
        } else {
            mWarm[k] = false; // keep the estimate without bending
        }
        return m;
    }

    template <typename A> void carve(A& arena, const Axis* axes, int dims) {
        for (int k = 0; k < kMaxDims; ++k) {
            mVec[k] = mD[k] = mE[k] = mG[k] = mPiv[k] = mL1[k] = mL2[k] = mY[k] = nullptr;
            if (k >= dims || axisClosedForm(axes[k]))
                continue;
            const std::size_t n = std::size_t(axes[k].n > 0 ? axes[k].n : 0);
            mVec[k] = arena.template take<double>(n);
            mD[k] = arena.template take<double>(n);
            mE[k] = arena.template take<double>(n);
            mG[k] = arena.template take<double>(n);
            mPiv[k] = arena.template take<double>(n);
            mL1[k] = arena.template take<double>(n);
            mL2[k] = arena.template take<double>(n);
            mY[k] = arena.template take<double>(n);
        }
        arena.template take<char>(1); // never an empty layout
    }

    int mDims = 1;
    double mRate = 48000.0;
    Axis mAxis[kMaxDims];
    double mBeta = 0.0;
    double mLambda = 0.0, mQuadA = 0.0;
    mutable bool mClamped = false;
    mutable double mLinkShare = 0.0;
    bool mWarm[kMaxDims] = { false, false };
    double* mVec[kMaxDims] = {};
    double* mD[kMaxDims] = {};
    double* mE[kMaxDims] = {};
    double* mG[kMaxDims] = {};
    double* mPiv[kMaxDims] = {};
    double* mL1[kMaxDims] = {};
    double* mL2[kMaxDims] = {};
    double* mY[kMaxDims] = {};
};

} // namespace regular
} // namespace mss
