// MSS engine: the model buffer, a flat float array that carries a model from the
// language to the server (packed by MSSModel.sc, read here). Layout version 1:
//
//   header (16 floats)
//     0 magic 7335 ("MSS")     1 version (1)          2 dim (1, 2, 3)
//     3 masses                 4 links                5 NLlinks
//     6 input bindings         7 output bindings      8 parameters
//     9 parameter bindings    10 inlets used         11 outlets used
//    12 stepping scheme (mss::Scheme: 0 pmpd, 1 Verlet, 2 Forest-Ruth, 3 implicit)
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
//   sections (optional), each: marker 7336 + kind, size n, then n floats of payload
//     kind 0 readout           the readout's records (mss_readout.hpp)
//     kinds 1..6: record sections, payload = record size r, then (n - 1) / r records
//     1 tables  (1)            source: a buffer number the UGen reads (tabLink tables)
//     2 xlinks  (27)           law (mss::LawKind), m1, m2, m3, K, D, Pow, L0, Lmin, Lmax, Lprev,
//                              p0..p3, dOffset, fMax, creep, plastic, breakLength, breakForce,
//                              morph, kTable, kCount, dTable, dCount, active  (mss_laws.hpp)
//     3 mass extras (8)        speed limit, overdamp, own bounds min x y z, max x y z
//                              (+-inf: none; records of 2 have no bounds) (one record per mass)
//     4 options (4)            gravity x y z, step order (mss::StepOrder) (at most one record)
//     5 interactors (21)       kind (mss::InterKind), first, count (-1: all masses), table X,
//                              table Y (-1: none), p0..p15  (mss_interactors.hpp)
//     6 interactor masses (1)  mass index (the lists interactors point into)
//     7 implicit factor (1)    the implicit scheme's factor, one float a record (its own
//                              layout: mss_implicit.hpp; the mssImplicit BufGen writes it)
//   Each kind at most once, in any order. A record may be longer than this plugin knows
//   (later fields are skipped). The sections end at the buffer's end or at a 0 (the rest
//   of a larger Buffer); any other number there is an error. Markers rather than a header
//   field, so that buffers without sections (and the zeros of a larger Buffer) read as none.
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
// Sections follow the model: marker + kind, size, payload (see above).
constexpr float kSectionMarker = 7336.f;
constexpr int kSectionPrefix = 2;
enum Section { SReadout = 0, STables, SXLinks, SMassExtras, SOptions, SInteractors, SInterMasses, SImplicit, SCount };
constexpr float kReadoutMarker = kSectionMarker + float(SReadout);

// The record layouts: each record's fields, in Buffer order, as (name, width, type); width
// -1 is the model's dimension (a mass's x, v, f); type Int: a whole number (index, code). These lists are the one description of the
// layout: the parser below reads records by these indices, MSSModel.sc packs them by these
// names (classes/generated/MSSProtocol.sc, printed from here by mss_protocol_sclang.cpp),
// and so does the tests' packer. The names are MSSModel's keys of the element Events.
#define MSS_HEADER_FIELDS(F) \
    F(magic, 1, Int) F(version, 1, Int) F(dim, 1, Int) F(masses, 1, Int) F(links, 1, Int) F(nlLinks, 1, Int) \
    F(inBindings, 1, Int) F(outBindings, 1, Int) F(params, 1, Int) F(paramBindings, 1, Int) F(inlets, 1, Int) \
    F(outlets, 1, Int) F(scheme, 1, Int) F(substeps, 1, Int) F(precision, 1, Int) F(onDiverge, 1, Int)
#define MSS_BOUNDS_FIELDS(F) F(min, 3, Real) F(max, 3, Real)
#define MSS_MASS_FIELDS(F) \
    F(m, 1, Real) F(x, -1, Real) F(v, -1, Real) F(f, -1, Real) F(dEnv, 1, Real) F(dEnvOffset, 1, Real)
#define MSS_LINK_FIELDS(F) F(m1, 1, Int) F(m2, 1, Int) F(k, 1, Real) F(d, 1, Real) F(l0, 1, Real) F(lPrev, 1, Real)
#define MSS_NLLINK_FIELDS(F) \
    F(m1, 1, Int) F(m2, 1, Int) F(nlK, 1, Real) F(nlD, 1, Real) F(nlPow, 1, Real) F(nlL0, 1, Real) \
    F(nlLMin, 1, Real) F(nlLMax, 1, Real) F(lStore, 1, Real)
#define MSS_INBINDING_FIELDS(F) F(kind, 1, Int) F(axis, 1, Int) F(inlet, 1, Int) F(mass, 1, Int) F(gain, 1, Real)
#define MSS_OUTBINDING_FIELDS(F) F(kind, 1, Int) F(axis, 1, Int) F(outlet, 1, Int) F(mass, 1, Int) F(gain, 1, Real)
#define MSS_PARAM_FIELDS(F) F(value, 1, Real)
#define MSS_PARAMBINDING_FIELDS(F) F(param, 1, Int) F(field, 1, Int) F(index, 1, Int) F(factor, 1, Real)
#define MSS_TABLE_FIELDS(F) F(bufnum, 1, Int)
#define MSS_XLINK_FIELDS(F) \
    F(law, 1, Int) F(m1, 1, Int) F(m2, 1, Int) F(m3, 1, Int) F(xK, 1, Real) F(xD, 1, Real) F(xPow, 1, Real) \
    F(xL0, 1, Real) F(xLMin, 1, Real) F(xLMax, 1, Real) F(lPrev, 1, Real) F(xP0, 1, Real) F(xP1, 1, Real) \
    F(xP2, 1, Real) F(xP3, 1, Real) F(dOffset, 1, Real) F(fMax, 1, Real) F(creep, 1, Real) F(plastic, 1, Real) \
    F(breakLength, 1, Real) F(breakForce, 1, Real) F(morph, 1, Real) F(kTable, 1, Int) F(kCount, 1, Int) \
    F(dTable, 1, Int) F(dCount, 1, Int) F(active, 1, Int)
#define MSS_MASSEXTRA_FIELDS(F) F(speedLimit, 1, Real) F(overdamp, 1, Real) F(min, 3, Real) F(max, 3, Real)
#define MSS_OPTIONS_FIELDS(F) F(gravity, 3, Real) F(stepOrder, 1, Int)
#define MSS_INTERACTOR_FIELDS(F) \
    F(kind, 1, Int) F(first, 1, Int) F(count, 1, Int) F(tableX, 1, Int) F(tableY, 1, Int) F(p, 16, Real)
#define MSS_INTERMASS_FIELDS(F) F(mass, 1, Int)
#define MSS_IMPLICIT_FIELDS(F) F(value, 1, Real)

enum class FieldType { Real, Int }; // Int: an index, count or code (a whole number)
struct FieldSpec {
    const char* name;
    int width; // floats; -1: the model's dimension
    FieldType type;
};
// A field's first float (fixed-width records), and the record size as `size`.
#define MSS_FIELD_INDEX(name, width, type) name, name##Last_ = name + ((width) > 0 ? (width) : 1) - 1,
#define MSS_FIELD_SPEC(name, width, type) { #name, width, FieldType::type },
#define MSS_RECORD(ns, LIST)                                                                                           \
    namespace ns {                                                                                                     \
    enum : int { LIST(MSS_FIELD_INDEX) size };                                                                         \
    inline constexpr FieldSpec fields[] = { LIST(MSS_FIELD_SPEC) };                                                    \
    }
namespace rec {
MSS_RECORD(header, MSS_HEADER_FIELDS)
MSS_RECORD(bounds, MSS_BOUNDS_FIELDS)
MSS_RECORD(link, MSS_LINK_FIELDS)
MSS_RECORD(nlLink, MSS_NLLINK_FIELDS)
MSS_RECORD(inBinding, MSS_INBINDING_FIELDS)
MSS_RECORD(outBinding, MSS_OUTBINDING_FIELDS)
MSS_RECORD(param, MSS_PARAM_FIELDS)
MSS_RECORD(paramBinding, MSS_PARAMBINDING_FIELDS)
MSS_RECORD(table, MSS_TABLE_FIELDS)
MSS_RECORD(xLink, MSS_XLINK_FIELDS)
MSS_RECORD(massExtra, MSS_MASSEXTRA_FIELDS)
MSS_RECORD(options, MSS_OPTIONS_FIELDS)
MSS_RECORD(interactor, MSS_INTERACTOR_FIELDS)
MSS_RECORD(interMass, MSS_INTERMASS_FIELDS)
MSS_RECORD(implicitFactor, MSS_IMPLICIT_FIELDS)
namespace mass { // its vectors have the model's dimension: fields by ordinal, at(field, dim)
#define MSS_FIELD_ORDINAL(name, width, type) name,
enum Ordinal : int { MSS_MASS_FIELDS(MSS_FIELD_ORDINAL) count };
#undef MSS_FIELD_ORDINAL
inline constexpr FieldSpec fields[] = { MSS_MASS_FIELDS(MSS_FIELD_SPEC) };
// Where field `k` starts in a mass record of a dim-dimensional model.
constexpr int at(int k, int dim) {
    int n = 0;
    for (int i = 0; i < k; ++i)
        n += fields[i].width < 0 ? dim : fields[i].width;
    return n;
}
} // namespace mass
} // namespace rec

// Every record kind, in Buffer order: its name (MSSModel's list of such elements), the
// section that holds it (-1: the model's part, counted in the header), its fields.
struct RecordSpec {
    const char* name;
    int section;
    const FieldSpec* fields;
    int numFields;
};
enum Record { RMass = 0, RLink, RNLLink, RInBinding, ROutBinding, RParam, RParamBinding, RTable, RXLink, RMassExtra,
              ROptions, RInteractor, RInterMass, RImplicitFactor, RCount };
template <std::size_t N> constexpr int countOf(const FieldSpec (&)[N]) { return int(N); }
#define MSS_RECORD_SPEC(name, section, ns) { name, section, rec::ns::fields, countOf(rec::ns::fields) }
inline constexpr RecordSpec kRecords[] = {
    MSS_RECORD_SPEC("masses", -1, mass),
    MSS_RECORD_SPEC("links", -1, link),
    MSS_RECORD_SPEC("nlLinks", -1, nlLink),
    MSS_RECORD_SPEC("inBindings", -1, inBinding),
    MSS_RECORD_SPEC("outBindings", -1, outBinding),
    MSS_RECORD_SPEC("params", -1, param),
    MSS_RECORD_SPEC("paramBindings", -1, paramBinding),
    MSS_RECORD_SPEC("tables", STables, table),
    MSS_RECORD_SPEC("xLinks", SXLinks, xLink),
    MSS_RECORD_SPEC("massExtras", SMassExtras, massExtra),
    MSS_RECORD_SPEC("options", SOptions, options),
    MSS_RECORD_SPEC("interactors", SInteractors, interactor),
    MSS_RECORD_SPEC("interMasses", SInterMasses, interMass),
    MSS_RECORD_SPEC("implicitFactor", SImplicit, implicitFactor),
};
static_assert(sizeof(kRecords) / sizeof(kRecords[0]) == RCount, "one RecordSpec per Record");
#undef MSS_RECORD_SPEC
#undef MSS_RECORD

// A record's size in floats for a model of dimension dim.
constexpr int recordSize(const RecordSpec& r, int dim) {
    int n = 0;
    for (int k = 0; k < r.numFields; ++k)
        n += r.fields[k].width < 0 ? dim : r.fields[k].width;
    return n;
}

constexpr int kHeaderSize = rec::header::size;
constexpr int kBoundsSize = rec::bounds::size;
constexpr int kLinkSize = rec::link::size;
constexpr int kNLSize = rec::nlLink::size;
constexpr int kInSize = rec::inBinding::size;
constexpr int kOutSize = rec::outBinding::size;
constexpr int kParamSize = rec::param::size;
constexpr int kParamBindingSize = rec::paramBinding::size;
constexpr int kInteractorSize = rec::interactor::size;
constexpr int kTableSize = rec::table::size;
constexpr int kXLinkSize = rec::xLink::size;
constexpr int kMassExtraSize = rec::massExtra::size;
constexpr int kMassExtraMinSize = rec::massExtra::min; // speed limit and overdamp only
constexpr int kOptionsSize = rec::options::size;
static_assert(kHeaderSize == 16 && kXLinkSize == 27 && kInteractorSize == 5 + kInterParams && kMassExtraSize == 8,
              "layout version 1");

inline const char* sectionName(int kind) {
    static const char* const names[] = { "readout", "tables", "xlinks", "mass extras", "options", "interactors",
                                         "interactor masses", "implicit factor" };
    return kind >= 0 && kind < SCount ? names[kind] : "unknown";
}

// The record size a record section's kind needs at least (0: the readout, not records).
inline int sectionRecordSize(int kind) {
    switch (kind) {
    case STables: return kTableSize;
    case SXLinks: return kXLinkSize;
    case SMassExtras: return kMassExtraMinSize;
    case SOptions: return kOptionsSize;
    case SInteractors: return kInteractorSize;
    case SInterMasses: return 1;
    case SImplicit: return 1;
    default: return 0;
    }
}

inline int massSize(int dim) { return recordSize(kRecords[RMass], dim); }

// The header's fields by index (rec::header's names).
enum Header {
    HMagic = rec::header::magic,
    HVersion = rec::header::version,
    HDim = rec::header::dim,
    HMasses = rec::header::masses,
    HLinks = rec::header::links,
    HNLLinks = rec::header::nlLinks,
    HInBindings = rec::header::inBindings,
    HOutBindings = rec::header::outBindings,
    HParams = rec::header::params,
    HParamBindings = rec::header::paramBindings,
    HInlets = rec::header::inlets,
    HOutlets = rec::header::outlets,
    HScheme = rec::header::scheme,
    HSubsteps = rec::header::substeps,
    HPrecision = rec::header::precision,
    HOnDiverge = rec::header::onDiverge
};

// What a UGen does when its model's state stops being finite.
enum class OnDiverge : int { Mute = 0, Reset = 1, Clamp = 2, Count };
constexpr int kStatusOutputFlag = 4;

// The names of the codes records hold, in code order (MSSModel's symbols for them).
inline constexpr const char* kSchemeNames[] = { "pmpd", "verlet", "forestRuth", "implicit" };
inline constexpr const char* kOnDivergeNames[] = { "mute", "reset", "clamp" };
inline constexpr const char* kStepOrderNames[] = { "audio", "control" };
inline constexpr const char* kLawNames[] = { "table", "power", "tLink", "hinge", "pluck", "bow", "clipped", "saturating" };
inline constexpr const char* kInterNames[] = { "ambient", "circle", "line", "segment", "sphere", "plane", "cylinder",
                                               "matrix" };
// mss::Field: what a parameter binding drives (MSSModel's keys of those fields; m: \mass)
inline constexpr const char* kFieldNames[] = { "mass", "dEnv", "dEnvOffset", "k", "d", "l0", "nlK", "nlD", "nlPow", "nlL0",
                                               "nlLMin", "nlLMax", "xK", "xD", "xPow", "xL0", "xLMin", "xLMax", "morph",
                                               "xP0", "xP1" };
inline constexpr const char* kInKindNames[] = { "pos", "force" };
inline constexpr const char* kOutKindNames[] = { "pos", "speed", "speedNorm" };
template <typename E, std::size_t N> constexpr bool namesAll(const char* const (&)[N]) { return N == std::size_t(E::Count); }
static_assert(namesAll<Scheme>(kSchemeNames) && namesAll<OnDiverge>(kOnDivergeNames)
                  && namesAll<StepOrder>(kStepOrderNames) && namesAll<LawKind>(kLawNames)
                  && namesAll<InterKind>(kInterNames) && namesAll<Field>(kFieldNames)
                  && namesAll<InKind>(kInKindNames) && namesAll<OutKind>(kOutKindNames),
              "one name per code");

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
    long modelSize = 0; // floats of the model's records, before its sections
    // The record sections: where their records start, how many, how long each (0: absent).
    struct SectionRef {
        int count = 0, recordSize = 0;
        long offset = 0;
        bool present = false;
    };
    SectionRef sections[format::SCount];
};


// The sections after the model's records (from h.totalSize on): each checked for its
// kind, size and record size, at most once; h.totalSize grows past them.
inline bool readSections(const float* data, long size, ModelHeader& h, Error& err) {
    using namespace format;
    h.readoutOffset = h.totalSize;
    h.readoutSize = 0;
    for (auto& ref : h.sections)
        ref = ModelHeader::SectionRef();
    while (h.totalSize < size && data[h.totalSize] != 0.f) {
        const float* sh = data + h.totalSize;
        int kind;
        if (!detail::asIndex(sh[0] - kSectionMarker, int(SCount), kind))
            return err.fail("model buffer: %g at %ld is not a section marker (%g..%g; a newer model layout?)",
                            double(sh[0]), h.totalSize, double(kSectionMarker), double(kSectionMarker + SCount - 1));
        if (h.totalSize + kSectionPrefix > size || !detail::isCount(sh[1]))
            return err.fail("model's %s section has no valid size (truncated upload?)", sectionName(kind));
        const int n = int(sh[1]);
        const long payload = h.totalSize + kSectionPrefix;
        if (payload + n > size)
            return err.fail("model with its %s section needs %ld floats but the buffer holds only %ld "
                            "(truncated upload?)", sectionName(kind), payload + n, size);
        ModelHeader::SectionRef& ref = h.sections[kind];
        if (ref.present)
            return err.fail("model's %s section appears twice", sectionName(kind));
        ref.present = true;
        if (kind == SReadout) {
            h.readoutOffset = payload;
            h.readoutSize = n;
        } else {
            if (n < 1 || !detail::isCount(data[payload]) || data[payload] < float(sectionRecordSize(kind))
                || (n - 1) % int(data[payload]) != 0)
                return err.fail("model's %s section: record size %g does not fit its %d floats (needs >= %d)",
                                sectionName(kind),
                                n < 1 ? 0.0 : double(data[payload]), n, sectionRecordSize(kind));
            ref.recordSize = int(data[payload]);
            ref.count = (n - 1) / ref.recordSize;
            ref.offset = payload + 1;
        }
        h.totalSize = payload + n;
    }
    h.counts.tables = h.sections[STables].count;
    h.counts.xLinks = h.sections[SXLinks].count;
    h.counts.interactors = h.sections[SInteractors].count;
    h.counts.interMasses = h.sections[SInterMasses].count;
    if (h.sections[SMassExtras].present && h.sections[SMassExtras].count != h.counts.masses)
        return err.fail("mass extras section has %d records for %d masses", h.sections[SMassExtras].count,
                        h.counts.masses);
    if (h.sections[SOptions].count > 1)
        return err.fail("options section has %d records (at most 1)", h.sections[SOptions].count);
    return true;
}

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
        return err.fail("model stepping scheme %g is not 0 (pmpd), 1 (Verlet), 2 (Forest-Ruth) or 3 (implicit)",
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
    h.modelSize = h.totalSize;
    return readSections(data, size, h, err);
}

// A record section of a read header, or nullptr when the model has none.
inline const ModelHeader::SectionRef* findSection(const ModelHeader& h, int kind) {
    return kind > 0 && kind < format::SCount && h.sections[kind].present ? &h.sections[kind] : nullptr;
}

namespace detail {

// An xlink record (mss_laws.hpp field order) as an XLink, unchecked.
template <typename Real> XLinkT<Real> xlinkFromRecord(const float* r) {
    namespace x = format::rec::xLink;
    XLinkT<Real> l {};
    l.kind = int(r[x::law]);
    l.a = int(r[x::m1]);
    l.b = int(r[x::m2]);
    l.c = l.kind == int(LawKind::Hinge) ? int(r[x::m3]) : -1; // checked for hinges only
    l.K = r[x::xK];
    l.D = r[x::xD];
    l.pow = r[x::xPow];
    l.L0 = r[x::xL0];
    l.lMin = r[x::xLMin];
    l.lMax = r[x::xLMax];
    l.lPrev = r[x::lPrev];
    for (int k = 0; k < 4; ++k)
        l.p[k] = r[x::xP0 + k];
    l.dOffset = r[x::dOffset];
    l.fMax = r[x::fMax];
    l.creep = r[x::creep];
    l.plastic = r[x::plastic];
    l.breakLength = r[x::breakLength];
    l.breakForce = r[x::breakForce];
    l.morph = r[x::morph];
    l.kTable = int(r[x::kTable]);
    l.kCount = int(r[x::kCount]);
    l.dTable = int(r[x::dTable]);
    l.dCount = int(r[x::dCount]);
    l.active = int(r[x::active]);
    l.broken = 0;
    l.force = 0;
    return l;
}

} // namespace detail

// Element `index`'s record of kind `record` (mss::format::Record) as the network holds it
// now, in the Buffer's layout (what loadModel reads): the server's word on an element a
// command made or changed (the network host puts it in its done replies, mss_host.hpp's
// doneReplies; MSS1D/2D/3D send them as /mss_done). Returns the floats written (0: a kind
// without elements here). out: room for kXLinkSize floats.
template <int Dim, typename Real> int recordOf(const Network<Dim, Real>& net, int record, int index, float* out) {
    using namespace format;
    const int i = index;
    switch (record) {
    case RMass: {
        using namespace rec::mass;
        out[at(m, Dim)] = net.massM(i);
        for (int a = 0; a < Dim; ++a) {
            out[at(x, Dim) + a] = float(net.position(a, i));
            out[at(v, Dim) + a] = float(net.velocity(a, i));
            out[at(f, Dim) + a] = float(net.force(a, i));
        }
        out[at(dEnv, Dim)] = net.dEnv(i);
        out[at(dEnvOffset, Dim)] = net.dEnvOffset(i);
        return massSize(Dim);
    }
    case RLink: {
        namespace f = rec::link;
        out[f::m1] = float(net.linkA(i));
        out[f::m2] = float(net.linkB(i));
        out[f::k] = net.linkK(i);
        out[f::d] = net.linkD(i);
        out[f::l0] = net.linkRest(i);
        out[f::lPrev] = float(net.linkPrev(i));
        return f::size;
    }
    case RNLLink: {
        namespace f = rec::nlLink;
        out[f::m1] = float(net.nlA(i));
        out[f::m2] = float(net.nlB(i));
        out[f::nlK] = net.nlK(i);
        out[f::nlD] = net.nlD(i);
        out[f::nlPow] = net.nlPow(i);
        out[f::nlL0] = net.nlRest(i);
        out[f::nlLMin] = net.nlLMin(i);
        out[f::nlLMax] = net.nlLMax(i);
        out[f::lStore] = float(net.nlStore(i));
        return f::size;
    }
    case RTable: out[rec::table::bufnum] = net.table(i).source; return rec::table::size;
    case RXLink: {
        namespace x = rec::xLink;
        const auto& l = net.xlink(i);
        out[x::law] = float(l.kind);
        out[x::m1] = float(l.a);
        out[x::m2] = float(l.b);
        out[x::m3] = float(l.c);
        out[x::xK] = l.K;
        out[x::xD] = l.D;
        out[x::xPow] = l.pow;
        out[x::xL0] = l.L0;
        out[x::xLMin] = l.lMin;
        out[x::xLMax] = l.lMax;
        out[x::lPrev] = float(l.lPrev);
        for (int k = 0; k < 4; ++k)
            out[x::xP0 + k] = l.p[k];
        out[x::dOffset] = l.dOffset;
        out[x::fMax] = l.fMax;
        out[x::creep] = l.creep;
        out[x::plastic] = l.plastic;
        out[x::breakLength] = l.breakLength;
        out[x::breakForce] = l.breakForce;
        out[x::morph] = l.morph;
        out[x::kTable] = float(l.kTable);
        out[x::kCount] = float(l.kCount);
        out[x::dTable] = float(l.dTable);
        out[x::dCount] = float(l.dCount);
        out[x::active] = float(l.active);
        return x::size;
    }
    default: return 0;
    }
}

// Checks every record of the model, then loads it into `net` (which must have room:
// its capacity at least the model's counts). numInlets/numOutlets: what the UGen has.
// On failure `net` is left as it was (a reload that fails keeps the model playing
// whole) and `err` says why.
template <int Dim, typename Real>
bool loadModel(const float* data, long size, int numInlets, int numOutlets, Network<Dim, Real>& net, Error& err) {
    using namespace format;
    ModelHeader h;
    if (!readHeader(data, size, h, err))
        return false;
    if (h.dim != Dim)
        return err.fail("model is %dD but this UGen is %dD", h.dim, Dim);
    const Capacity& cap = net.capacity();
    const Capacity& n = h.counts;
    if (n.masses > cap.masses || n.links > cap.links || n.nlLinks > cap.nlLinks || n.inBindings > cap.inBindings
        || n.outBindings > cap.outBindings || n.params > cap.params || n.paramBindings > cap.paramBindings
        || n.xLinks > cap.xLinks || n.tables > cap.tables || n.interactors > cap.interactors
        || n.interMasses > cap.interMasses)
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
        int limit = isMassField(f) ? n.masses : isLinkField(f) ? n.links : isXField(f) ? n.xLinks : n.nlLinks;
        if (!detail::asIndex(r[2], limit, index) || !std::isfinite(r[3]))
            return err.fail("parameter binding %d: element %g out of range or factor not finite", i, double(r[2]));
    }

    const auto* tables = findSection(h, STables);
    const auto* xls = findSection(h, SXLinks);
    const auto* extras = findSection(h, SMassExtras);
    const auto* options = findSection(h, SOptions);
    if (tables)
        for (int i = 0; i < tables->count; ++i) {
            float src = data[tables->offset + long(i) * tables->recordSize];
            if (!detail::isCount(src))
                return err.fail("table %d: buffer number %g is not valid", i, double(src));
        }
    if (xls)
        for (int i = 0; i < xls->count; ++i) {
            const float* r = data + xls->offset + long(i) * xls->recordSize;
            int kind, a, b, c = 0, kT, kC, dT, dC;
            if (!detail::allFinite(r, kXLinkSize))
                return err.fail("xlink %d holds a non-finite number", i);
            namespace x = rec::xLink;
            if (!detail::asIndex(r[x::law], int(LawKind::Count), kind))
                return err.fail("xlink %d has an unknown law %g", i, double(r[x::law]));
            if (!detail::asIndex(r[x::m1], n.masses, a) || !detail::asIndex(r[x::m2], n.masses, b)
                || (kind == int(LawKind::Hinge) && !detail::asIndex(r[x::m3], n.masses, c)))
                return err.fail("xlink %d connects masses %g, %g (%g), but the model has %d masses", i,
                                double(r[x::m1]), double(r[x::m2]), double(r[x::m3]), n.masses);
            if (kind == int(LawKind::Hinge) && Dim != 2)
                return err.fail("xlink %d is a hinge: hinges exist only in 2D models (as in pmpd2d)", i);
            const int nt = n.tables;
            if (!detail::asIndex(r[x::kTable], nt + 1, kT) || !detail::asIndex(r[x::kCount], nt + 1 - kT, kC)
                || !detail::asIndex(r[x::dTable], nt + 1, dT) || !detail::asIndex(r[x::dCount], nt + 1 - dT, dC))
                return err.fail("xlink %d reads tables %g (+%g) and %g (+%g), but the model has %d tables", i,
                                double(r[x::kTable]), double(r[x::kCount]), double(r[x::dTable]),
                                double(r[x::dCount]), nt);
            if (!(r[x::active] == 0.f || r[x::active] == 1.f))
                return err.fail("xlink %d: active must be 0 or 1, not %g", i, double(r[x::active]));
        }
    const auto* inters = findSection(h, SInteractors);
    const auto* pool = findSection(h, SInterMasses);
    const int poolSize = pool ? pool->count : 0;
    if (pool)
        for (int i = 0; i < pool->count; ++i) {
            int m;
            if (!detail::asIndex(data[pool->offset + long(i) * pool->recordSize], n.masses, m))
                return err.fail("interactor mass list entry %d is not a mass of the model", i);
        }
    long listed = 0; // the interactors' lists, each its own part of the mass list
    if (inters)
        for (int i = 0; i < inters->count; ++i) {
            const float* r = data + inters->offset + long(i) * inters->recordSize;
            int kind, first, count, tx;
            if (!detail::allFinite(r, kInteractorSize) || !detail::asIndex(r[0], int(InterKind::Count), kind))
                return err.fail("interactor %d: unknown kind %g or a non-finite number", i, double(r[0]));
            if (!inter::existsIn(InterKind(kind), Dim))
                return err.fail("interactor %d: this kind does not exist in %dD models", i, Dim);
            if (r[2] != -1.f
                && (!detail::asIndex(r[1], poolSize + 1, first) || !detail::asIndex(r[2], poolSize + 1 - first, count)))
                return err.fail("interactor %d: masses %g (+%g) beyond the %d listed", i, double(r[1]), double(r[2]),
                                poolSize);
            listed += r[2] > 0.f ? long(r[2]) : 0;
            if (listed > poolSize)
                return err.fail("interactor %d: the interactors' mass lists overlap (%ld masses, %d listed)", i, listed,
                                poolSize);
            if (kind == int(InterKind::Matrix)
                && (!detail::asIndex(r[3], n.tables, tx) || !(r[4] == -1.f || detail::asIndex(r[4], n.tables, tx))))
                return err.fail("interactor %d: the matrix reads tables %g, %g, but the model has %d", i, double(r[3]),
                                double(r[4]), n.tables);
        }
    if (extras)
        for (int i = 0; i < extras->count; ++i) {
            const float* r = data + extras->offset + long(i) * extras->recordSize;
            const int nb = extras->recordSize >= kMassExtraSize ? kMassExtraSize : kMassExtraMinSize;
            bool ok = detail::allFinite(r, kMassExtraMinSize);
            for (int k = kMassExtraMinSize; k < nb; ++k)
                ok = ok && !std::isnan(r[k]); // an infinite bound: none
            if (!ok)
                return err.fail("mass extras record %d: a speed limit or overdamp not finite, or a bound NaN", i);
        }
    if (options) {
        const float* r = data + options->offset;
        int order;
        if (options->count == 1 && (!detail::allFinite(r, 3) || !detail::asIndex(r[3], int(StepOrder::Count), order)))
            return err.fail("options: gravity not finite or step order %g unknown", double(r[3]));
    }

    // Pass 2: load. Nothing below can fail: indices and counts were checked above.
    net.clear();
    net.setScheme(h.scheme, h.substeps);
    for (int a = 0; a < Dim; ++a) {
        net.setMin(a, bounds[a]);
        net.setMax(a, bounds[3 + a]);
    }
    for (int i = 0; i < n.masses; ++i) {
        const float* r = masses + i * ms;
        using namespace rec::mass;
        const int idx = net.addMass(r[at(m, Dim)], r + at(x, Dim), r[at(dEnv, Dim)], r[at(dEnvOffset, Dim)]);
        for (int a = 0; a < Dim; ++a) {
            net.setVelocity(a, idx, r[at(v, Dim) + a]);
            net.addForce(a, idx, r[at(f, Dim) + a]);
        }
    }
    for (int i = 0; i < n.links; ++i) {
        const float* r = links + i * kLinkSize;
        namespace f = rec::link;
        net.addLink(int(r[f::m1]), int(r[f::m2]), r[f::k], r[f::d], r[f::l0], r[f::lPrev]);
    }
    for (int i = 0; i < n.nlLinks; ++i) {
        const float* r = nls + i * kNLSize;
        namespace f = rec::nlLink;
        net.addNLLink(int(r[f::m1]), int(r[f::m2]), r[f::nlK], r[f::nlD], r[f::nlPow], r[f::nlL0], r[f::nlLMin],
                      r[f::nlLMax], r[f::lStore]);
    }
    // bindings key by key (a pass per key: linear in their number, no memory), so that
    // each is appended in pmpd's order rather than inserted
    using Net = Network<Dim, Real>;
    for (int key = 0; key < Net::kBindingKeys; ++key) {
        for (int i = 0; i < n.inBindings; ++i) {
            const float* r = ins + i * kInSize;
            namespace f = rec::inBinding;
            const InBinding b { InKind(int(r[f::kind])), int(r[f::axis]), int(r[f::inlet]), int(r[f::mass]), r[f::gain] };
            if (Net::bindingKey(b) == key)
                net.addInBinding(b);
        }
        for (int i = 0; i < n.outBindings; ++i) {
            const float* r = outs + i * kOutSize;
            namespace f = rec::outBinding;
            const OutBinding b { OutKind(int(r[f::kind])), int(r[f::axis]), int(r[f::outlet]), int(r[f::mass]),
                                 r[f::gain] };
            if (Net::bindingKey(b) == key)
                net.addOutBinding(b);
        }
    }
    if (tables)
        for (int i = 0; i < tables->count; ++i)
            net.addTable(data[tables->offset + long(i) * tables->recordSize]);
    if (xls)
        for (int i = 0; i < xls->count; ++i)
            net.addXLink(detail::xlinkFromRecord<Real>(data + xls->offset + long(i) * xls->recordSize));
    if (extras)
        for (int i = 0; i < extras->count; ++i) {
            const float* r = data + extras->offset + long(i) * extras->recordSize;
            namespace f = rec::massExtra;
            net.setSpeedLimit(i, r[f::speedLimit]);
            net.setOverdamp(i, r[f::overdamp]);
            if (extras->recordSize >= kMassExtraSize)
                for (int a = 0; a < Dim; ++a) {
                    if (r[f::min + a] != -kNoBound)
                        net.setMassMin(a, i, r[f::min + a]);
                    if (r[f::max + a] != kNoBound)
                        net.setMassMax(a, i, r[f::max + a]);
                }
        }
    if (options && options->count == 1) {
        const float* r = data + options->offset;
        for (int a = 0; a < Dim; ++a)
            net.setGravity(a, r[rec::options::gravity + a]);
        net.setStepOrder(StepOrder(int(r[rec::options::stepOrder])));
    }
    if (inters)
        for (int i = 0; i < inters->count; ++i) {
            const float* r = data + inters->offset + long(i) * inters->recordSize;
            namespace f = rec::interactor;
            Interactor it {};
            it.kind = int(r[f::kind]);
            it.tableX = it.kind == int(InterKind::Matrix) ? int(r[f::tableX]) : -1;
            it.tableY = it.kind == int(InterKind::Matrix) ? int(r[f::tableY]) : -1;
            for (int k = 0; k < kInterParams; ++k)
                it.p[k] = r[f::p + k];
            int masses[1];
            if (r[f::count] == -1.f) {
                net.addInteractor(it, masses, -1);
                continue;
            }
            // the pool entries of this interactor, in order (checked above)
            const int first = int(r[f::first]), count = int(r[f::count]);
            const float* list = pool ? data + pool->offset : data; // count 0: no list to read
            const int stride = pool ? pool->recordSize : 1;
            net.addInteractorWith(it, count, [=](int k) { return int(list[long(first + k) * stride]); });
        }
    for (int i = 0; i < n.params; ++i)
        net.setParamValue(i, params[i]);
    for (int i = 0; i < n.paramBindings; ++i) {
        const float* r = pbs + i * kParamBindingSize;
        namespace f = rec::paramBinding;
        net.addParamBinding({ int(r[f::param]), Field(int(r[f::field])), int(r[f::index]), r[f::factor] });
    }
    net.applyParams();
    return true;
}

} // namespace mss
