// MSS engine: pmpd's control-rate output families (pmpd_get.c, pmpd_list.c, pmpd_tab.c,
// pmpd_stat.c and their 2D/3D versions) as one table-driven piece: every output is a
// quantity of an element (masses: position, speed, force; xlinks: the middle of the two
// ends, its speed, the vector from end 1 to end 2, its speed, the ends, the force), one
// component of it (an axis, the vector, its norm, spherical coordinates), in one form (a
// list reply, a table written into a Buffer, one record per element, a mean or standard
// deviation, a count). A command row (mss_commands.hpp kCommands) names the three with
// out::code; the extractor (quantity), the component and the form each have one function
// here. Independent of the command table: mss_commands.hpp turns the Status into messages.
//
// Selections (which elements): the arguments after the fixed ones are index ranges, pairs
// `first last` (inclusive), a last lone value one index; none: every element, in index
// order. MSSController turns pmpd's Id (a group of the model) into such ranges.
#pragma once

#include "mss_network.hpp"
#include "mss_queries.hpp"
#include "mss_reply.hpp"

#include <cmath>

namespace mss {
namespace out {

enum class Qty : int {
    MassPos,
    MassSpeed,
    MassForce,
    LinkMid,         // (x1 + x2) / 2: pmpd's linkPos
    LinkMidSpeed,    // (v1 + v2) / 2: linkPosSpeed
    LinkDelta,       // x2 - x1: linkLength (the lists and tables)
    LinkDeltaSpeed,  // v2 - v1: linkLengthSpeed
    LinkDeltaRev,    // x1 - x2: the one-element linkLength reply (pmpd_get.c)
    LinkEnd,         // x1.., x2..: linkEnd, linkEndT
    LinkEnd1,        // x1..
    LinkEnd2,        // x2..
    LinkForceNorm,   // -|F|, |F| per link: linkEndForceNorm (pmpd2d_tab.c)
    Count
};
// A component: an axis (0..2), the vector, its norm, spherical (R, acos(x / R), atan2(z, y):
// pmpd3d's car2sph macros as massPosSphericalT calls them), the vector then its norm.
enum class Comp : int { X = 0, Y, Z, Vec, Norm, Spherical, VecNorm, Count };
// List: one answer, split into replies of kChunk values; Table: written into a Buffer at
// the end of the step; Record: one reply per element, its index then its values; Mean,
// Std: over the selection (per axis, then the norm in 2D/3D); Number: how many;
// Distance: massDistance's record (i, j, xi - xj.., |xi - xj|).
enum class Form : int { List, Table, Record, Mean, Std, Number, Distance, TestTable, Count };

constexpr int code(Qty q, Comp c, Form f) { return int(q) | int(c) << 8 | int(f) << 16; }
constexpr Qty qtyOf(int code) { return Qty(code & 0xff); }
constexpr Comp compOf(int code) { return Comp((code >> 8) & 0xff); }
constexpr Form formOf(int code) { return Form((code >> 16) & 0xff); }

constexpr bool onLinks(Qty q) { return q >= Qty::LinkMid; }
constexpr bool isAxis(Comp c) { return int(c) < 3; }

// Whether a quantity's component exists in Dim (pmpd has no Y in 1D, no norm in 1D,
// spherical coordinates in 3D and of positions only).
template <int Dim> constexpr bool exists(Qty q, Comp c) {
    if (isAxis(c))
        return int(c) < Dim && q != Qty::LinkForceNorm;
    if (c == Comp::Norm)
        return Dim > 1 && q != Qty::LinkEnd && q != Qty::LinkForceNorm;
    if (c == Comp::Spherical)
        return Dim == 3 && q == Qty::MassPos;
    return true;
}

// Values per element of a quantity's component.
template <int Dim> constexpr int width(Qty q, Comp c) {
    if (q == Qty::LinkForceNorm)
        return 2;
    const int ends = q == Qty::LinkEnd ? 2 : 1;
    switch (c) {
    case Comp::Vec: return ends * Dim;
    case Comp::Norm: return 1;
    case Comp::Spherical: return 3;
    case Comp::VecNorm: return Dim > 1 ? Dim + 1 : 1;
    default: return ends;
    }
}

// The extractor: element i's quantity as a vector v (Dim values; LinkEnd: 2 Dim; LinkForceNorm: 1).
template <int Dim, typename Real> void vectorOf(const Network<Dim, Real>& net, Qty q, int i, double* v) {
    using Net = Network<Dim, Real>;
    if (!onLinks(q)) {
        auto get = q == Qty::MassPos ? &Net::position : q == Qty::MassSpeed ? &Net::velocity : &Net::force;
        for (int a = 0; a < Dim; ++a)
            v[a] = double((net.*get)(a, i));
        return;
    }
    const auto& l = net.xlink(i);
    if (q == Qty::LinkForceNorm) {
        v[0] = std::fabs(double(l.force));
        return;
    }
    const bool speed = q == Qty::LinkMidSpeed || q == Qty::LinkDeltaSpeed;
    auto at = [&](int a, int m) { return double(speed ? net.velocity(a, m) : net.position(a, m)); };
    for (int a = 0; a < Dim; ++a) {
        const double p1 = at(a, l.a), p2 = at(a, l.b);
        switch (q) {
        case Qty::LinkMid:
        case Qty::LinkMidSpeed: v[a] = (p1 + p2) / 2; break;
        case Qty::LinkDelta:
        case Qty::LinkDeltaSpeed: v[a] = p2 - p1; break;
        case Qty::LinkDeltaRev: v[a] = p1 - p2; break;
        case Qty::LinkEnd:
            v[a] = p1;
            v[Dim + a] = p2;
            break;
        case Qty::LinkEnd2: v[a] = p2; break;
        default: v[a] = p1; break; // LinkEnd1
        }
    }
}

inline double norm(const double* v, int n) {
    double q = 0;
    for (int k = 0; k < n; ++k)
        q += v[k] * v[k];
    return std::sqrt(q);
}

// The component: element i's values (width<Dim>(q, c) of them) into out.
template <int Dim, typename Real> int values(const Network<Dim, Real>& net, Qty q, Comp c, int i, float* out) {
    double v[2 * 3] = {};
    vectorOf(net, q, i, v);
    if (q == Qty::LinkForceNorm) {
        out[0] = float(-v[0]);
        out[1] = float(v[0]);
        return 2;
    }
    const int ends = q == Qty::LinkEnd ? 2 : 1;
    switch (c) {
    case Comp::Vec:
        for (int k = 0; k < ends * Dim; ++k)
            out[k] = float(v[k]);
        return ends * Dim;
    case Comp::Norm: out[0] = float(norm(v, Dim)); return 1;
    case Comp::Spherical: {
        const double R = norm(v, 3);
        out[0] = float(R);
        out[1] = float(R > 0 ? std::acos(v[0] / R) : 0.0); // pmpd: NaN at the origin
        out[2] = float(std::atan2(v[Dim > 2 ? 2 : 0], v[Dim > 1 ? 1 : 0]));
        return 3;
    }
    case Comp::VecNorm:
        for (int k = 0; k < Dim; ++k)
            out[k] = float(v[k]);
        if (Dim > 1)
            out[Dim] = float(norm(v, Dim));
        return Dim > 1 ? Dim + 1 : 1;
    default:
        out[0] = float(v[int(c)]);
        if (ends == 2)
            out[1] = float(v[Dim + int(c)]);
        return ends;
    }
}

// A selection: ranges `first last`, a last lone value one index (module comment).
struct Selection {
    const float* v = nullptr;
    int n = 0;
    bool all() const { return n == 0; }
};

// Whether every index of s is an element (< total) and every range ascends; bad: the
// first value that is not. The pair `0 -1` selects nothing (an Id no element has).
inline bool valid(const Selection& s, int total, float& bad) {
    for (int k = 0; k < s.n; k += 2) {
        int a = 0, b = 0;
        const bool pair = k + 1 < s.n;
        if (pair && s.v[k] == 0.f && s.v[k + 1] == -1.f)
            continue;
        if (!detail::asIndex(s.v[k], total, a)) {
            bad = s.v[k];
            return false;
        }
        if (pair && (!detail::asIndex(s.v[k + 1], total, b) || b < a)) {
            bad = s.v[k + 1];
            return false;
        }
    }
    return true;
}

template <typename F> void forEach(const Selection& s, int total, F&& f) {
    if (s.all()) {
        for (int i = 0; i < total; ++i)
            f(i);
        return;
    }
    for (int k = 0; k < s.n; k += 2) {
        const int a = int(s.v[k]), b = k + 1 < s.n ? int(s.v[k + 1]) : a;
        for (int i = a; i <= b; ++i)
            f(i);
    }
}

inline int count(const Selection& s, int total) {
    int n = 0;
    forEach(s, total, [&](int) { ++n; });
    return n;
}

template <int Dim, typename Real> int total(const Network<Dim, Real>& net, Qty q) {
    return onLinks(q) ? net.numXLinks() : net.numMasses();
}

// A list answer goes in replies of kChunkRecord floats: first, total, then kChunk values
// (the last reply padded with zeros; `total` says how many are values). Any length: the
// Reply holds the largest list of the model's capacity (answerFloats, mss_commands.hpp)
// and the host sends its replies over as many control periods as it takes.
constexpr int kChunkRecord = Reply::kReplyFloats;
constexpr int kChunk = kChunkRecord - 2;
// The floats of a list answer of n values (n = 0: one reply saying so).
constexpr long listFloats(long n) { return (n > 0 ? (n + kChunk - 1) / kChunk : 1) * long(kChunkRecord); }

enum class Status { Ok, NotInDimension, BadSelection, TooLarge, NoElement };

template <int Dim, typename Real>
Status list(const Network<Dim, Real>& net, Qty q, Comp c, const Selection& s, const char* name, Reply& r) {
    const int n = count(s, total(net, q)) * width<Dim>(q, c);
    if (!r.fits(listFloats(n)))
        return Status::TooLarge;
    r.start(name, kChunkRecord);
    int done = 0;
    float buf[6];
    auto chunkHead = [&]() {
        r.add(float(done));
        r.add(float(n));
    };
    if (n == 0)
        chunkHead();
    forEach(s, total(net, q), [&](int i) {
        const int w = values(net, q, c, i, buf);
        for (int k = 0; k < w; ++k) {
            if (done % kChunk == 0)
                chunkHead();
            r.add(buf[k]);
            ++done;
        }
    });
    while (r.count % kChunkRecord != 0)
        r.add(0.f);
    return Status::Ok;
}

// One record per element (packed several to a node reply: mss_reply.hpp): how many records the answer has (the slot where pmpd has the
// element's Id, which the engine does not know: MSSController puts it there), the
// element's index, then its values.
template <int Dim, typename Real>
Status records(const Network<Dim, Real>& net, Qty q, Comp c, const Selection& s, const char* name, Reply& r) {
    const int size = 2 + width<Dim>(q, c);
    const int n = count(s, total(net, q));
    if (!r.fits(long(n) * size))
        return Status::TooLarge;
    r.startRecords(name, size);
    float buf[8];
    forEach(s, total(net, q), [&](int i) {
        r.add(float(n));
        r.add(float(i));
        const int w = values(net, q, c, i, buf);
        for (int k = 0; k < w; ++k)
            r.add(buf[k]);
    });
    return Status::Ok;
}

// Mean or population standard deviation, per axis then of the norm (2D/3D; pmpd's
// "somme"); of xlink lengths and length speeds the axes are |x1 - x2| (pmpd_stat.c).
// An empty selection answers zeros (pmpd's j > 0 guard).
template <int Dim, typename Real>
Status statistics(const Network<Dim, Real>& net, Qty q, bool stdDev, const Selection& s, const char* name, Reply& r) {
    const bool absolute = q == Qty::LinkDelta || q == Qty::LinkDeltaSpeed;
    const int m = Dim > 1 ? Dim + 1 : 1;
    double sum[4] = {}, sq[4] = {};
    int n = 0;
    auto sample = [&](int i, double* e) {
        double v[6] = {};
        vectorOf(net, q, i, v);
        for (int a = 0; a < Dim; ++a)
            e[a] = absolute ? std::fabs(v[a]) : v[a];
        if (Dim > 1)
            e[Dim] = norm(v, Dim);
    };
    forEach(s, total(net, q), [&](int i) {
        double e[4];
        sample(i, e);
        for (int k = 0; k < m; ++k)
            sum[k] += e[k];
        ++n;
    });
    double mean[4] = {};
    for (int k = 0; k < m; ++k)
        mean[k] = n > 0 ? sum[k] / n : 0.0;
    if (stdDev) // two passes, as pmpd: no cancellation of large means
        forEach(s, total(net, q), [&](int i) {
            double e[4];
            sample(i, e);
            for (int k = 0; k < m; ++k)
                sq[k] += (e[k] - mean[k]) * (e[k] - mean[k]);
        });
    r.start(name);
    for (int k = 0; k < m; ++k)
        r.add(float(stdDev ? (n > 0 ? std::sqrt(sq[k] / n) : 0.0) : mean[k]));
    return Status::Ok;
}

// The floats a table output writes for selection s (width per element).
template <int Dim, typename Real> int tableSize(const Network<Dim, Real>& net, Qty q, Comp c, const Selection& s) {
    return count(s, total(net, q)) * width<Dim>(q, c);
}

// Writes the table output into data[k * stride], k < size; false (nothing written) if it
// does not fit.
template <int Dim, typename Real>
bool writeTable(const Network<Dim, Real>& net, Qty q, Comp c, const Selection& s, float* data, int size, int stride) {
    if (!data || tableSize(net, q, c, s) > size)
        return false;
    int k = 0;
    float buf[6];
    forEach(s, total(net, q), [&](int i) {
        const int w = values(net, q, c, i, buf);
        for (int j = 0; j < w; ++j)
            data[std::size_t(k++) * std::size_t(stride)] = buf[j];
    });
    return true;
}

// Table outputs wait for the end of the step: the commands queue them here (the
// instance's); after the step the host points each at its Buffer and has it written under
// the Buffer's lock (writeTables, plugins/common: missing or too small, it says so and the
// write is dropped: the Buffer stays as it was), then empties the queue.
struct TableWrite {
    static constexpr int kArgs = 32;
    const char* name = nullptr; // the command
    int code = 0;               // Form Table, or TestTable (qty MassPos: masses, else xlinks)
    float buffer = -1.f;
    float args[kArgs];          // after the buffer: the selection, or the test's conditions
    int argc = 0;
    float* data = nullptr;
    int size = 0, stride = 1;
    bool live = true;
};
struct TableWrites {
    static constexpr int kMax = 16;
    TableWrite w[kMax];
    int count = 0;
};

// The floats a queued write needs now.
template <int Dim, typename Real> int needs(const Network<Dim, Real>& net, const TableWrite& w) {
    if (formOf(w.code) == Form::TestTable)
        return total(net, qtyOf(w.code));
    return tableSize(net, qtyOf(w.code), compOf(w.code), Selection { w.args, w.argc });
}

// After the step: one queued write, if live and bound (the UGen binds it and writes it
// under its Buffer's lock, one at a time: plugins/common's writeTables).
template <int Dim, typename Real> void performWrite(const Network<Dim, Real>& net, TableWrite& w) {
    if (!w.live || !w.data || needs(net, w) > w.size)
        return;
    if (formOf(w.code) == Form::TestTable) {
        const bool masses = qtyOf(w.code) == Qty::MassPos;
        for (int i = 0; i < total(net, qtyOf(w.code)); ++i) {
            const bool pass = masses ? query::massPasses(net, i, w.args, w.argc) : query::linkPasses(net, i, w.args, w.argc);
            w.data[std::size_t(i) * std::size_t(w.stride)] = pass ? 1.f : 0.f;
        }
    } else
        writeTable(net, qtyOf(w.code), compOf(w.code), Selection { w.args, w.argc }, w.data, w.size, w.stride);
}

// Every live, bound write, then the queue is empty.
template <int Dim, typename Real> void performWrites(const Network<Dim, Real>& net, TableWrites& t) {
    for (int k = 0; k < t.count; ++k)
        performWrite(net, t.w[k]);
    t.count = 0;
}

} // namespace out
} // namespace mss
