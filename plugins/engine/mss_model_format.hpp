// MSS engine: the model buffer, a flat float array that carries a model from the
// language to the server (packed by MSSModel.sc, read here). Layout version 1:
//
//   header (16 floats)
//     0 magic 7335 ("MSS")     1 version (1)          2 dim (1, 2, 3)
//     3 masses                 4 links                5 NLlinks
//     6 input bindings         7 output bindings      8 parameters
//     9 parameter bindings    10 inlets used         11 outlets used
//    12 stepping scheme (mss::Scheme: 0 pmpd, 1 Verlet, 2 Forest-Ruth)
//    13 sub-steps per step (0 or 1: one)
//    14 state precision (0 or 32: float, 64: double)
//    15 on divergence: 0 mute, 1 reset (reload the model), 2 clamp; +4: the UGen's
//       last output is a status signal (0 running, 1 muted, 2 reset, 3 clamped)
//   bounds (6 floats)          min x y z, max x y z (unused axes ignored)
//   masses      (3 + 3*dim)    M, x[dim], v[dim], f[dim], DEnv, DEnvOffset
//   links       (6)            m1, m2, K, D, L0, Lprev
//   NLlinks     (9)            m1, m2, K, D, Pow, L0, Lmin, Lmax, Lstore
//   input bindings  (5)        kind (0 pos, 1 force), axis, inlet, mass, gain
//   output bindings (5)        kind (0 pos, 1 speed, 2 speed norm), axis, outlet, mass, gain
//   parameters  (1)            initial value
//   parameter bindings (4)     parameter, field (mss::Field), element index, factor
//   readout section (optional) marker 7336, size n, then n floats of records
//                              (mss_readout.hpp); buffers without one load as before
//
// Indices are 0-based floats holding integers. Every record is validated before
// anything is loaded: a malformed buffer is refused whole, with a message.
#pragma once

#include "mss_network.hpp"

#include <cmath>
#include <cstdio>

namespace mss {
namespace format {

constexpr float kMagic = 7335.f;
constexpr int kVersion = 1;
constexpr int kHeaderSize = 16;
constexpr int kBoundsSize = 6;
constexpr int kLinkSize = 6;
constexpr int kNLSize = 9;
constexpr int kInSize = 5;
constexpr int kOutSize = 5;
constexpr int kParamSize = 1;
constexpr int kParamBindingSize = 4;
constexpr int kMaxCount = 1 << 24; // floats hold integers exactly up to 2^24
// The readout section follows the model: marker, size, records. A marker rather than a
// header field, so that older buffers (and the zeros of a larger Buffer) read as no section.
constexpr float kReadoutMarker = 7336.f;
constexpr int kReadoutPrefix = 2;

inline int massSize(int dim) { return 3 + 3 * dim; }

enum Header {
    HMagic = 0,
    HVersion,
    HDim,
    HMasses,
    HLinks,
    HNLLinks,
    HInBindings,
    HOutBindings,
    HParams,
    HParamBindings,
    HInlets,
    HOutlets,
    HScheme,
    HSubsteps,
    HPrecision,
    HOnDiverge
};

// What a UGen does when its model's state stops being finite.
enum class OnDiverge : int { Mute = 0, Reset = 1, Clamp = 2, Count };
constexpr int kStatusOutputFlag = 4;

} // namespace format

// What a model buffer declares, read from its header.
struct ModelHeader {
    int dim = 0;
    Capacity counts; // the model's own element counts
    int inlets = 0;
    int outlets = 0;
    long totalSize = 0; // floats the whole model occupies
    Scheme scheme = Scheme::Pmpd;
    int substeps = 1;
    bool doublePrecision = false;
    format::OnDiverge onDiverge = format::OnDiverge::Mute;
    bool statusOutput = false; // the UGen's last output reports the state
    long readoutOffset = 0; // where the readout section's records start, and their size in floats
    int readoutSize = 0;
};

// Collects one error message in fixed storage (no allocation: usable on the RT thread).
class Error {
public:
    template <typename... Args> bool fail(const char* fmt, Args... args) {
        std::snprintf(mText, sizeof(mText), fmt, args...);
        return false;
    }
    const char* text() const { return mText; }

private:
    char mText[256] = "";
};

namespace detail {

inline bool isCount(float v) { return std::isfinite(v) && v >= 0.f && v < float(format::kMaxCount) && v == std::floor(v); }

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

// Reads and checks the header of a model held in data[0 .. size).
inline bool readHeader(const float* data, long size, ModelHeader& h, Error& err) {
    using namespace format;
    if (!data || size < kHeaderSize + kBoundsSize)
        return err.fail("model buffer too small (%ld floats): not an MSS model", size);
    if (data[HMagic] != kMagic)
        return err.fail("buffer does not hold an MSS model (bad magic number %g)", double(data[HMagic]));
    if (data[HVersion] != float(kVersion))
        return err.fail("model layout version %g is not supported (this plugin reads version %d)",
                        double(data[HVersion]), kVersion);
    float dim = data[HDim];
    if (!(dim == 1.f || dim == 2.f || dim == 3.f))
        return err.fail("model dimension %g is not 1, 2 or 3", double(dim));
    for (int k = HMasses; k <= HOutlets; ++k)
        if (!detail::isCount(data[k]))
            return err.fail("model header field %d (%g) is not a valid count", k, double(data[k]));
    h.dim = int(dim);
    h.counts.masses = int(data[HMasses]);
    h.counts.links = int(data[HLinks]);
    h.counts.nlLinks = int(data[HNLLinks]);
    h.counts.inBindings = int(data[HInBindings]);
    h.counts.outBindings = int(data[HOutBindings]);
    h.counts.params = int(data[HParams]);
    h.counts.paramBindings = int(data[HParamBindings]);
    h.inlets = int(data[HInlets]);
    h.outlets = int(data[HOutlets]);
    int scheme = 0, div = 0;
    if (!detail::asIndex(data[HScheme], int(Scheme::Count), scheme))
        return err.fail("model stepping scheme %g is not 0 (pmpd), 1 (Verlet) or 2 (Forest-Ruth)",
                        double(data[HScheme]));
    if (!detail::isCount(data[HSubsteps]) || data[HSubsteps] > float(kMaxSubsteps))
        return err.fail("model sub-steps %g are not between 1 and %d", double(data[HSubsteps]), kMaxSubsteps);
    if (!(data[HPrecision] == 0.f || data[HPrecision] == 32.f || data[HPrecision] == 64.f))
        return err.fail("model precision %g is not 32 or 64 (bits)", double(data[HPrecision]));
    if (!detail::asIndex(data[HOnDiverge], 2 * kStatusOutputFlag, div) || (div & 3) >= int(OnDiverge::Count))
        return err.fail("model divergence choice %g is not 0 (mute), 1 (reset) or 2 (clamp), +4 for a status output",
                        double(data[HOnDiverge]));
    h.scheme = Scheme(scheme);
    h.substeps = data[HSubsteps] < 1.f ? 1 : int(data[HSubsteps]);
    h.doublePrecision = data[HPrecision] == 64.f;
    h.onDiverge = OnDiverge(div & 3);
    h.statusOutput = (div & kStatusOutputFlag) != 0;
    h.totalSize = long(kHeaderSize) + kBoundsSize + long(h.counts.masses) * massSize(h.dim)
        + long(h.counts.links) * kLinkSize + long(h.counts.nlLinks) * kNLSize
        + long(h.counts.inBindings) * kInSize + long(h.counts.outBindings) * kOutSize
        + long(h.counts.params) * kParamSize + long(h.counts.paramBindings) * kParamBindingSize;
    if (h.totalSize > size)
        return err.fail("model needs %ld floats but the buffer holds only %ld (truncated upload?)", h.totalSize,
                        size);
    h.readoutOffset = h.totalSize;
    h.readoutSize = 0;
    if (h.totalSize < size && data[h.totalSize] == kReadoutMarker) {
        if (h.totalSize + kReadoutPrefix > size || !detail::isCount(data[h.totalSize + 1]))
            return err.fail("model's readout section has no valid size (truncated upload?)");
        h.readoutSize = int(data[h.totalSize + 1]);
        h.readoutOffset = h.totalSize + kReadoutPrefix;
        h.totalSize = h.readoutOffset + h.readoutSize;
        if (h.totalSize > size)
            return err.fail("model with its readout section needs %ld floats but the buffer holds only %ld "
                            "(truncated upload?)", h.totalSize, size);
    }
    return true;
}

// Checks every record of the model, then loads it into `net` (which must have room:
// its capacity at least the model's counts). numInlets/numOutlets: what the UGen has.
// On failure `net` is left empty and `err` says why.
template <int Dim, typename Real>
bool loadModel(const float* data, long size, int numInlets, int numOutlets, Network<Dim, Real>& net, Error& err) {
    using namespace format;
    net.clear();
    ModelHeader h;
    if (!readHeader(data, size, h, err))
        return false;
    if (h.dim != Dim)
        return err.fail("model is %dD but this UGen is %dD", h.dim, Dim);
    const Capacity& cap = net.capacity();
    const Capacity& n = h.counts;
    if (n.masses > cap.masses || n.links > cap.links || n.nlLinks > cap.nlLinks || n.inBindings > cap.inBindings
        || n.outBindings > cap.outBindings || n.params > cap.params || n.paramBindings > cap.paramBindings)
        return err.fail("model (%d masses, %d links, %d NLlinks, %d/%d bindings) exceeds the UGen's capacity "
                        "(%d, %d, %d, %d/%d)",
                        n.masses, n.links, n.nlLinks, n.inBindings, n.outBindings, cap.masses, cap.links,
                        cap.nlLinks, cap.inBindings, cap.outBindings);

    // Pass 1: validate everything, so a bad record never leaves a half-loaded model.
    const float* p = data + kHeaderSize;
    if (!detail::allFinite(p, kBoundsSize))
        return err.fail("model bounds are not finite");
    const float* bounds = p;
    p += kBoundsSize;
    const float* masses = p;
    const int ms = massSize(Dim);
    if (!detail::allFinite(masses, n.masses * ms))
        return err.fail("a mass record holds a non-finite number");
    p += long(n.masses) * ms;
    const float* links = p;
    for (int i = 0; i < n.links; ++i) {
        const float* r = links + i * kLinkSize;
        int a, b;
        if (!detail::asIndex(r[0], n.masses, a) || !detail::asIndex(r[1], n.masses, b))
            return err.fail("link %d connects masses %g and %g, but the model has %d masses", i, double(r[0]),
                            double(r[1]), n.masses);
        if (!detail::allFinite(r + 2, kLinkSize - 2))
            return err.fail("link %d holds a non-finite number", i);
    }
    p += long(n.links) * kLinkSize;
    const float* nls = p;
    for (int i = 0; i < n.nlLinks; ++i) {
        const float* r = nls + i * kNLSize;
        int a, b;
        if (!detail::asIndex(r[0], n.masses, a) || !detail::asIndex(r[1], n.masses, b))
            return err.fail("NLlink %d connects masses %g and %g, but the model has %d masses", i, double(r[0]),
                            double(r[1]), n.masses);
        if (!detail::allFinite(r + 2, kNLSize - 2))
            return err.fail("NLlink %d holds a non-finite number", i);
    }
    p += long(n.nlLinks) * kNLSize;
    const float* ins = p;
    for (int i = 0; i < n.inBindings; ++i) {
        const float* r = ins + i * kInSize;
        int kind, axis, inlet, mass;
        if (!detail::asIndex(r[0], int(InKind::Count), kind) || !detail::asIndex(r[1], Dim, axis))
            return err.fail("input binding %d has an invalid kind (%g) or axis (%g)", i, double(r[0]), double(r[1]));
        if (!detail::asIndex(r[2], numInlets, inlet))
            return err.fail("input binding %d reads inlet %g, but the UGen has %d inputs", i, double(r[2]),
                            numInlets);
        if (!detail::asIndex(r[3], n.masses, mass) || !std::isfinite(r[4]))
            return err.fail("input binding %d: mass %g out of range or gain not finite", i, double(r[3]));
    }
    p += long(n.inBindings) * kInSize;
    const float* outs = p;
    for (int i = 0; i < n.outBindings; ++i) {
        const float* r = outs + i * kOutSize;
        int kind, axis, outlet, mass;
        if (!detail::asIndex(r[0], int(OutKind::Count), kind) || !detail::asIndex(r[1], Dim, axis))
            return err.fail("output binding %d has an invalid kind (%g) or axis (%g)", i, double(r[0]),
                            double(r[1]));
        if (!detail::asIndex(r[2], numOutlets, outlet))
            return err.fail("output binding %d writes outlet %g, but the UGen has %d outputs", i, double(r[2]),
                            numOutlets);
        if (!detail::asIndex(r[3], n.masses, mass) || !std::isfinite(r[4]))
            return err.fail("output binding %d: mass %g out of range or gain not finite", i, double(r[3]));
    }
    p += long(n.outBindings) * kOutSize;
    const float* params = p;
    if (!detail::allFinite(params, n.params))
        return err.fail("a parameter's initial value is not finite");
    p += long(n.params) * kParamSize;
    const float* pbs = p;
    for (int i = 0; i < n.paramBindings; ++i) {
        const float* r = pbs + i * kParamBindingSize;
        int param, field, index;
        if (!detail::asIndex(r[0], n.params, param) || !detail::asIndex(r[1], int(Field::Count), field))
            return err.fail("parameter binding %d: parameter %g or field %g out of range", i, double(r[0]),
                            double(r[1]));
        Field f = Field(field);
        int limit = isMassField(f) ? n.masses : isLinkField(f) ? n.links : n.nlLinks;
        if (!detail::asIndex(r[2], limit, index) || !std::isfinite(r[3]))
            return err.fail("parameter binding %d: element %g out of range or factor not finite", i, double(r[2]));
    }

    // Pass 2: load. Nothing below can fail: indices and counts were checked above.
    net.setScheme(h.scheme, h.substeps);
    for (int a = 0; a < Dim; ++a) {
        net.setMin(a, bounds[a]);
        net.setMax(a, bounds[3 + a]);
    }
    for (int i = 0; i < n.masses; ++i) {
        const float* r = masses + i * ms;
        int m = net.addMass(r[0], r + 1, r[1 + 3 * Dim], r[2 + 3 * Dim]);
        for (int a = 0; a < Dim; ++a) {
            net.setVelocity(a, m, r[1 + Dim + a]);
            net.addForce(a, m, r[1 + 2 * Dim + a]);
        }
    }
    for (int i = 0; i < n.links; ++i) {
        const float* r = links + i * kLinkSize;
        net.addLink(int(r[0]), int(r[1]), r[2], r[3], r[4], r[5]);
    }
    for (int i = 0; i < n.nlLinks; ++i) {
        const float* r = nls + i * kNLSize;
        net.addNLLink(int(r[0]), int(r[1]), r[2], r[3], r[4], r[5], r[6], r[7], r[8]);
    }
    for (int i = 0; i < n.inBindings; ++i) {
        const float* r = ins + i * kInSize;
        net.addInBinding({ InKind(int(r[0])), int(r[1]), int(r[2]), int(r[3]), r[4] });
    }
    for (int i = 0; i < n.outBindings; ++i) {
        const float* r = outs + i * kOutSize;
        net.addOutBinding({ OutKind(int(r[0])), int(r[1]), int(r[2]), int(r[3]), r[4] });
    }
    for (int i = 0; i < n.params; ++i)
        net.setParamValue(i, params[i]);
    for (int i = 0; i < n.paramBindings; ++i) {
        const float* r = pbs + i * kParamBindingSize;
        net.addParamBinding({ int(r[0]), Field(int(r[1])), int(r[2]), r[3] });
    }
    net.applyParams();
    return true;
}

} // namespace mss
