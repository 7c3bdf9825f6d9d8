// MSS engine: the small types every part shares, in one short header: the error type
// (a message in fixed storage), the signal a host hands in, and the checks that turn a
// float of a Buffer or an input into a count or an index. The regular kernels
// (mss_regular.hpp) and the unit support of the wrappers (plugins/common) need no more
// than this; the generic network (mss_network.hpp) and the model format build on it.
//
// Plain C++17, no SuperCollider include, no allocation.
#pragma once

// Every UGen's promise that nothing non-finite leaves it rests on std::isfinite and NaN
// comparisons, and its samples on pmpd's order of operations: fast math (-ffast-math,
// -ffinite-math-only, -Ofast; clang's and GCC's __FAST_MATH__ / __FINITE_MATH_ONLY__)
// would drop the one and reorder the other. Every plugin includes this header, so no
// build of MSS, whatever its flags, can have them (CMakeLists.txt refuses them too).
#if defined(__FAST_MATH__) || (defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__)
#error "MSS must not be compiled with fast math (-ffast-math, -ffinite-math-only, -Ofast): its NaN/Inf checks and pmpd's rounding depend on IEEE semantics"
#endif

#include <cmath>
#include <cstdio>

// Forced inlining, portably (the kernels rely on it to vectorise across their helpers).
#if defined(__GNUC__)
#define MSS_ALWAYS_INLINE inline __attribute__((always_inline))
#define MSS_LAMBDA_INLINE __attribute__((always_inline))
#elif defined(_MSC_VER)
#define MSS_ALWAYS_INLINE __forceinline
#define MSS_LAMBDA_INLINE
#else
#define MSS_ALWAYS_INLINE inline
#define MSS_LAMBDA_INLINE
#endif

// A loop whose iterations are independent, told so (GCC's ivdep): GCC otherwise versions
// a loop that writes through one pointer at offsets only known at run time (the phases of
// a stencil run, mss_linkkernel.hpp) and runs its scalar copy where its check fails.
#if defined(__GNUC__) && !defined(__clang__)
#define MSS_INDEPENDENT_ITERATIONS _Pragma("GCC ivdep")
#else
#define MSS_INDEPENDENT_ITERATIONS
#endif

namespace mss {

// pi (M_PI is not standard C++: strict-ANSI builds such as MinGW's -std=c++17 lack it)
constexpr double kPi = 3.14159265358979323846;

// A signal the host hands in: sample s is data[s * stride] (stride 0 holds a value).
struct Signal {
    const float* data;
    int stride;
};

// Collects one error message in fixed storage (no allocation: usable on the RT thread).
// A refusal also carries a reason code (mss::Refusal in mss_commands.hpp; 0: a bad argument).
class Error {
public:
    template <typename... Args> bool fail(const char* fmt, Args... args) {
        std::snprintf(mText, sizeof(mText), fmt, args...);
        return false;
    }
    template <typename... Args> bool refuse(int reason, const char* fmt, Args... args) {
        mReason = reason;
        return fail(fmt, args...);
    }
    const char* text() const { return mText; }
    int reason() const { return mReason; }

private:
    char mText[256] = "";
    int mReason = 0;
};

// A message a host hands its UGen to post as "<unit>: <text>", in fixed storage (room for
// an Error's text quoted in it).
class Note {
public:
    template <typename... Args> bool set(const char* fmt, Args... args) {
        std::snprintf(mText, sizeof(mText), fmt, args...);
        return true;
    }
    const char* text() const { return mText; }

private:
    char mText[512] = "";
};

namespace format {
constexpr int kMaxCount = 1 << 24; // floats hold integers exactly up to 2^24
} // namespace format

namespace detail {

// A count of a Buffer's records: a whole number from 0 below kMaxCount.
inline bool isCount(float v) { return std::isfinite(v) && v >= 0.f && v < float(format::kMaxCount) && v == std::floor(v); }

// An index below limit: a whole number from 0 (NaN, Inf and fractions are not).
inline bool asIndex(float v, int limit, int& out) {
    if (!std::isfinite(v) || v != std::floor(v) || v < 0.f || v >= float(limit))
        return false;
    out = static_cast<int>(v);
    return true;
}

inline bool allFinite(const float* p, int n) {
    for (int i = 0; i < n; ++i)
        if (!std::isfinite(p[i]))
            return false;
    return true;
}

} // namespace detail

// Sub-steps per sample of every UGen that has a `loops` input (pmpd~'s nLoop).
constexpr int kMaxLoops = 1024;

// A whole number from lo to hi (an init-time input of a UGen: sub-steps, counts, codes),
// or false (NaN, Inf and fractions are refused, never cast).
inline bool asWhole(float v, int lo, int hi, int& out) {
    if (!(v >= float(lo) && v <= float(hi)) || v != std::floor(v))
        return false;
    out = static_cast<int>(v);
    return true;
}

// An integer init-time input named `what` (asWhole), or false with err naming it and the
// value: the one rule and message of every wrapper (plugins/common's integerInput posts it).
inline bool wholeInput(const char* what, float v, int lo, int hi, int& out, Error& err) {
    return asWhole(v, lo, hi, out) || err.fail("%s must be an integer from %d to %d (got %g)", what, lo, hi, double(v));
}

// `loops`: the same rule for every UGen that has it (MSS1D/2D/3D, MSSString,
// MSSMembrane): an integer from 1 to kMaxLoops (2.5 is refused, not truncated).
inline bool loopsInput(float v, int& out, Error& err) { return wholeInput("loops", v, 1, kMaxLoops, out, err); }

} // namespace mss
