// Test helpers for the regular-structure kernels (MSSString, MSSMembrane): the
// equivalent MSS1D model built link by link as an mss::Network<1>, signal generators and
// spectral measurements (frequency to a fraction of a cent, T60).
#pragma once

#include "mss_membrane.hpp"
#include "mss_network.hpp"
#include "mss_string.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace mss_test {

using mss::regular::Axis;
using mss::regular::Border;
using mss::regular::Exciter;
using mss::regular::Isa;
using mss::regular::Pickup;
using mss::regular::StepCoeffs;

constexpr int kRate = 48000; // the sample rate the kernels' tests run at

// A kernel in memory of its own (Model::bytesNeeded, then Model::init); ok: init's answer.
template <class Model> struct KernelRig {
    std::vector<char> memory;
    Model model;
    bool ok = false;

    template <class... Init> explicit KernelRig(std::size_t bytes, Init... init) : memory(bytes) {
        ok = model.init(memory.data(), memory.size(), init...);
    }
};

struct StringRig : KernelRig<mss::regular::StringModel> {
    StringRig(int n, Border lo, Border hi, mss::regular::Isa isa = mss::regular::bestIsa())
        : KernelRig(mss::regular::StringModel::bytesNeeded(n), n, lo, hi, isa) {}
};

struct MembraneRig : KernelRig<mss::regular::MembraneModel> {
    MembraneRig(int w, int h, const Border* b, mss::regular::Isa isa = mss::regular::bestIsa())
        : KernelRig(mss::regular::MembraneModel::bytesNeeded(w, h), w, h, b, isa) {}
};

// One axis' links in network indices: mass(i) for i in [0, n) and the fixed masses.
struct LinkSpec {
    int a, b;
    float k, d;
};

// The links of an axis of n masses, in the creation order mss_string.hpp defines (the
// order matters: pmpd~ accumulates forces in it); index(i) maps a mass of the axis to the
// network, loMass / hiMass are the fixed masses beyond each end.
template <typename Index>
void axisChainLinks(std::vector<LinkSpec>& links, int n, Border lo, Border hi, const StepCoeffs& c, Index index,
                    int loMass, int hiMass) {
    if (lo == Border::Fixed)
        links.push_back({ loMass, index(0), c.k, c.d });
    for (int i = 0; i + 1 < n; ++i)
        links.push_back({ index(i), index(i + 1), c.k, c.d });
    if (hi == Border::Fixed)
        links.push_back({ index(n - 1), hiMass, c.k, c.d });
    if (lo == Border::Looped)
        links.push_back({ index(n - 1), index(0), c.k, c.d });
}

template <typename Index>
void axisSecondLinks(std::vector<LinkSpec>& links, int n, Border lo, Border hi, const StepCoeffs& c, Index index,
                     int loMass, int hiMass) {
    if (c.k2 == 0.f)
        return;
    if (lo == Border::Fixed) {
        links.push_back({ loMass, index(0), 2.f * c.k2, 0.f }); // the hinge: the mirror image's link
        links.push_back({ loMass, index(1), c.k2, 0.f });
    }
    for (int i = 0; i + 2 < n; ++i)
        links.push_back({ index(i), index(i + 2), c.k2, 0.f });
    if (hi == Border::Fixed) {
        links.push_back({ index(n - 2), hiMass, c.k2, 0.f });
        links.push_back({ index(n - 1), hiMass, 2.f * c.k2, 0.f });
    }
    if (lo == Border::Looped) {
        links.push_back({ index(n - 2), index(0), c.k2, 0.f });
        links.push_back({ index(n - 1), index(1), c.k2, 0.f });
    }
}

// An excitation or pickup point on the network: masses and gains.
struct Tap {
    int mass[4];
    float gain[4];
    int count;
};

// The equivalent MSS1D network: mobile masses first, then fixed masses.
struct EquivNetwork {
    std::vector<char> memory;
    mss::Network<1> net;
    int numInlets = 0, numOutlets = 0;

    void build(int mobile, int fixed, const std::vector<LinkSpec>& links, int inBindings, int outBindings) {
        mss::Capacity cap;
        cap.masses = mobile + fixed;
        cap.links = int(links.size());
        cap.inBindings = inBindings;
        cap.outBindings = outBindings;
        memory.resize(mss::Network<1>::bytesNeeded(cap));
        ASSERT_TRUE(net.init(memory.data(), memory.size(), cap));
        const float zero = 0.f;
        for (int i = 0; i < mobile; ++i)
            net.addMass(1.f, &zero);
        for (int i = 0; i < fixed; ++i)
            net.addMass(0.f, &zero);
        for (const auto& l : links)
            ASSERT_GE(net.addLink(l.a, l.b, l.k, l.d, 0.f, 0.f), 0);
    }

    void forceTap(int inlet, const Tap& t) {
        for (int k = 0; k < t.count; ++k)
            ASSERT_TRUE(net.addInBinding({ mss::InKind::Force, 0, inlet, t.mass[k], t.gain[k] }));
        numInlets = std::max(numInlets, inlet + 1);
    }

    void posInput(int inlet, int mass) { // a fixed mass driven by inPos
        net.setMass(mass, 0.f);
        ASSERT_TRUE(net.addInBinding({ mss::InKind::Pos, 0, inlet, mass, 1.f }));
        numInlets = std::max(numInlets, inlet + 1);
    }

    void pickup(int outlet, const Tap& t, bool velocity) {
        for (int k = 0; k < t.count; ++k)
            ASSERT_TRUE(net.addOutBinding(
                { velocity ? mss::OutKind::Speed : mss::OutKind::Pos, 0, outlet, t.mass[k], t.gain[k] }));
        numOutlets = std::max(numOutlets, outlet + 1);
    }

    std::vector<std::vector<float>> run(const std::vector<std::vector<float>>& inputs, int n, int loops) {
        std::vector<mss::Signal> in;
        for (const auto& s : inputs)
            in.push_back({ s.data(), 1 });
        std::vector<std::vector<float>> out(static_cast<std::size_t>(numOutlets), std::vector<float>(static_cast<std::size_t>(n)));
        std::vector<float*> ptr;
        for (auto& o : out)
            ptr.push_back(o.data());
        net.process(in.data(), nullptr, 0, ptr.data(), numOutlets, n, loops);
        return out;
    }
};

// A deterministic excitation: a burst (a few hundred samples of pseudo-noise) followed
// by a quiet sine, so the structure both rings freely and is driven.
inline std::vector<float> burst(int n, int length, float amp, unsigned seed) {
    std::vector<float> s(std::size_t(n), 0.f);
    unsigned r = seed * 2654435761u + 1u;
    for (int i = 0; i < n; ++i) {
        r = r * 1664525u + 1013904223u;
        float noise = float(int(r >> 8) % 2001 - 1000) / 1000.f;
        float env = i < length ? 1.f : 0.f;
        s[std::size_t(i)] = amp * (env * noise + 0.01f * std::sin(0.0123f * float(i)));
    }
    return s;
}

inline double peakOf(const std::vector<float>& a) {
    double p = 0.0;
    for (float v : a)
        p = std::max(p, double(std::fabs(v)));
    return p;
}

inline double maxDiff(const std::vector<float>& a, const std::vector<float>& b) {
    double m = 0.0;
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
        double d = std::fabs(double(a[i]) - double(b[i]));
        if (!(d <= m))
            m = d; // NaN propagates as "different"
    }
    return m;
}

// A fast kernel's pickups against the network's: the worst max |fast - network| / peak
// and the smallest peak (a silent pickup would compare nothing).
struct Comparison {
    double worst = 0.0;
    double minPeak = 1e300;

    void add(const std::vector<float>& fast, const std::vector<float>& net) {
        double peak = peakOf(net);
        minPeak = std::min(minPeak, peak);
        worst = std::max(worst, maxDiff(fast, net) / (peak > 0 ? peak : 1.0));
    }
};

// |DFT| of a Hann-windowed span at frequency f (Hz). Two rotating phasors (the
// frequency's and the window's), so no trigonometry per sample.
inline double dftMag(const std::vector<float>& s, std::size_t from, std::size_t len, double rate, double f) {
    const double pi = 3.14159265358979323846;
    const double w = 2.0 * pi * f / rate, ww = 2.0 * pi / double(len - 1);
    const double cr = std::cos(w), ci = std::sin(w), wr = std::cos(ww), wi = std::sin(ww);
    double re = 0.0, im = 0.0, pr = 1.0, pim = 0.0, qr = 1.0, qi = 0.0;
    for (std::size_t n = 0; n < len; ++n) {
        double x = double(s[from + n]) * (0.5 - 0.5 * qr);
        re += x * pr;
        im -= x * pim;
        double nr = pr * cr - pim * ci;
        pim = pr * ci + pim * cr;
        pr = nr;
        double mr = qr * wr - qi * wi;
        qi = qr * wi + qi * wr;
        qr = mr;
    }
    return std::sqrt(re * re + im * im);
}

// The frequency of the strongest spectral peak within [lo, hi] Hz: a scan, then a
// golden-section search of the windowed DFT magnitude, to 1e-3 Hz (a cent at 110 Hz is
// 0.06 Hz).
inline double peakFrequency(const std::vector<float>& s, double rate, double lo, double hi, std::size_t from = 0,
                            std::size_t len = 0) {
    if (len == 0)
        len = s.size() - from;
    const int steps = 24;
    double best = lo, bestMag = -1.0;
    for (int k = 0; k <= steps; ++k) {
        double f = lo + (hi - lo) * k / steps;
        double m = dftMag(s, from, len, rate, f);
        if (m > bestMag) {
            bestMag = m;
            best = f;
        }
    }
    double step = (hi - lo) / steps;
    double a = std::max(lo, best - step), b = std::min(hi, best + step);
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double c = b - g * (b - a), d = a + g * (b - a);
    double mc = dftMag(s, from, len, rate, c), md = dftMag(s, from, len, rate, d);
    while (b - a > 1e-3) {
        if (mc > md) {
            b = d;
            d = c;
            md = mc;
            c = b - g * (b - a);
            mc = dftMag(s, from, len, rate, c);
        } else {
            a = c;
            c = d;
            mc = md;
            d = a + g * (b - a);
            md = dftMag(s, from, len, rate, d);
        }
    }
    return 0.5 * (a + b);
}

// y[n] - y[n-1]: removes the drift of structures that can move as a whole (open or
// looped), whose leakage would bias the spectral measurements; it scales each partial
// by a constant, so neither its frequency nor its decay changes.
inline std::vector<float> differenced(const std::vector<float>& y) {
    std::vector<float> d(y.size(), 0.f);
    for (std::size_t i = 1; i < y.size(); ++i)
        d[i] = y[i] - y[i - 1];
    return d;
}

inline double cents(double f, double ref) { return 1200.0 * std::log2(f / ref); }

// T60 of the partial at f: the slope of its level (dB) over successive windows, by least squares.
inline double measureT60(const std::vector<float>& s, double rate, double f, std::size_t from, std::size_t window,
                         int count) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int k = 0; k < count; ++k) {
        std::size_t start = from + std::size_t(k) * window;
        double t = (double(start) + 0.5 * double(window)) / rate;
        double db = 20.0 * std::log10(dftMag(s, start, window, rate, f) + 1e-300);
        sx += t;
        sy += db;
        sxx += t * t;
        sxy += t * db;
    }
    double slope = (count * sxy - sx * sy) / (count * sxx - sx * sx);
    return -60.0 / slope;
}

} // namespace mss_test
