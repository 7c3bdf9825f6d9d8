// Speed versus accuracy of the stepping schemes (bench/REPORT_accuracy.md): runs one
// scene with one scheme, sub-step count and precision on mss::Network (the code the
// MSS1D UGen runs) and prints one JSON line of measurements:
//   cents      mode frequency errors against the continuous-time model's analytic
//              eigenfrequencies (linear scenes): max and fundamental, in cents; each
//              mode's frequency measured from the simulation, projected on its shape
//   wave_db    waveform error at the pickup over the first second against the exact
//              solution (linear scenes: the sum of the analytic modes) or a reference
//              run (--reference: a file of samples), RMS difference / RMS, in dB
//   drift      relative energy drift without damping over the run: mean energy of the
//              last second against the first
//   cents_modes  each measured mode's error, in cents (the order of the scene's list)
//   ns         CPU time per sample (the stepping only)
//   ns_first, ns_last  the same over the first and the last second (a decayed model must
//              cost no more than a moving one: scene decay32, a damped string, with and
//              without --ftz, the flush-to-zero / denormals-are-zero flags)
//   stable     false if the energy grew past 4 times its start (or stopped being finite)
//   ref_converged, ref_vs_linear  scenes measured against a converged run (nlprestressed):
//              the largest difference of its mode frequencies from the next refinement's,
//              and from the linearisation's, in cents (NaN for the other scenes)
//
// mss_accuracy_driver SCENE SCHEME SUBSTEPS BITS SECONDS [--write-wave FILE] [--reference FILE] [--ftz 1]
//   SCENE: string32, string256, membrane, pinned32, nonlinear, nlprestressed[@AMP], decay32
//   SCHEME: pmpd, verlet, forestRuth, implicit (its factor made here, as the mssImplicit BufGen does)
#include "mss_implicit_factor.hpp"

#include <Eigen/Dense>

#include <xmmintrin.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

constexpr int kRate = 48000;
constexpr double kPi = 3.14159265358979323846;

struct Mode {
    std::vector<double> shape; // over the mobile masses, unit norm
    double omega;              // analytic, rad/step
};

struct Scene {
    int mobile = 0;               // masses 0..mobile-1 move; the rest are fixed
    std::vector<float> x0;        // initial displacement of the mobile masses
    std::vector<std::array<int, 2>> links;
    std::vector<std::array<int, 2>> nlLinks;
    float K = 0.f, D = 0.f, nlK = 0.f, nlPow = 1.f, nlL0 = 0.f;
    std::vector<float> linkK;     // per link, if not all K
    std::vector<float> linkL0;    // per link rest length (1D: x_a - x_b at rest), if not all 0
    bool reference = false;       // mode frequencies against a converged run, not the analytic ones
    int pickup = 0;
    std::vector<Mode> modes;      // linear scenes: every mode (for the exact solution)
    std::vector<int> measured;    // which modes to measure
};

// A chain of n mobile masses between two fixed ones (mass n, n + 1): modes sin(j k pi / (n + 1)).
Scene string(int n) {
    Scene s;
    s.mobile = n;
    s.K = 0.25f; // the highest mode near 1 rad/step (7.6 kHz at 48 kHz)
    s.links.push_back({ n, 0 });
    for (int i = 0; i + 1 < n; ++i)
        s.links.push_back({ i, i + 1 });
    s.links.push_back({ n - 1, n + 1 });
    s.pickup = n / 5;
    for (int j = 1; j <= n; ++j) {
        Mode m;
        m.omega = 2.0 * std::sqrt(double(s.K)) * std::sin(j * kPi / (2.0 * (n + 1)));
        double norm = std::sqrt(2.0 / (n + 1));
        for (int k = 1; k <= n; ++k)
            m.shape.push_back(norm * std::sin(j * k * kPi / (n + 1)));
        s.modes.push_back(m);
    }
    for (int i = 0; i < n; ++i) // a pluck: a triangle peaking at 30 %
        s.x0.push_back(float(i < 3 * n / 10 ? double(i + 1) / (3 * n / 10) : double(n - i) / (n - 3 * n / 10)) * 0.1f);
    for (int j : { 1, 2, 3, 5, 8, n / 4, n / 2, 3 * n / 4, n })
        if (j >= 1 && j <= n && (s.measured.empty() || s.measured.back() != j - 1))
            s.measured.push_back(j - 1);
    return s;
}

// A stiff square membrane (displacement model, 1D): w x w mobile masses, fixed border,
// K near pmpd's stability limit (the highest mode's K/M-equivalent 3.8 of 4).
Scene membrane(int w) {
    Scene s;
    s.mobile = w * w;
    s.K = 0.475f;
    const int fixed = s.mobile; // one fixed mass stands for the whole border
    auto id = [&](int r, int c) { return (r < 0 || c < 0 || r >= w || c >= w) ? fixed : r * w + c; };
    for (int r = 0; r < w; ++r)
        for (int c = 0; c < w; ++c) {
            s.links.push_back({ id(r, c), id(r, c + 1) });
            s.links.push_back({ id(r, c), id(r + 1, c) });
            if (r == 0)
                s.links.push_back({ id(-1, c), id(r, c) });
            if (c == 0)
                s.links.push_back({ id(r, -1), id(r, c) });
        }
    s.pickup = id(w / 3, w / 4);
    for (int p = 1; p <= w; ++p)
        for (int q = 1; q <= w; ++q) {
            Mode m;
            double sp = std::sin(p * kPi / (2.0 * (w + 1))), sq = std::sin(q * kPi / (2.0 * (w + 1)));
            m.omega = 2.0 * std::sqrt(double(s.K)) * std::sqrt(sp * sp + sq * sq);
            for (int r = 0; r < w; ++r)
                for (int c = 0; c < w; ++c)
                    m.shape.push_back(2.0 / (w + 1) * std::sin(p * (r + 1) * kPi / (w + 1))
                                      * std::sin(q * (c + 1) * kPi / (w + 1)));
            s.modes.push_back(m);
        }
    for (int r = 0; r < w; ++r)
        for (int c = 0; c < w; ++c) // a strike: a bump off-centre
            s.x0.push_back(float(0.1 * std::exp(-((r - w / 3.0) * (r - w / 3.0) + (c - w / 4.0) * (c - w / 4.0)) / 4.0)));
    for (int p : { 1, 2, w / 2, w })
        s.measured.push_back((p - 1) * w + (p - 1));
    s.measured.push_back(0 * w + 1); // (1, 2)
    return s;
}

// A link of stiffness k between masses a and b in the stiffness matrix of the n mobile
// masses (an index >= n is a fixed mass: only the mobile end's diagonal gets k).
void stampLink(Eigen::MatrixXd& Km, int n, int a, int b, double k) {
    if (a < n)
        Km(a, a) += k;
    if (b < n)
        Km(b, b) += k;
    if (a < n && b < n) {
        Km(a, b) -= k;
        Km(b, a) -= k;
    }
}

// The modes of a stiffness matrix of unit masses (Eigen's dense eigensolver): frequencies
// (rad per step) and shapes, lowest first.
std::vector<Mode> modesOf(const Eigen::MatrixXd& Km) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Km);
    std::vector<Mode> modes;
    for (int j = 0; j < int(Km.rows()); ++j) {
        Mode m;
        m.omega = std::sqrt(es.eigenvalues()(j));
        for (int k = 0; k < int(Km.rows()); ++k)
            m.shape.push_back(es.eigenvectors()(k, j));
        modes.push_back(m);
    }
    return modes;
}

// The string of 32 with its mass 10 also tied to the ground by a stiff spring (K/M = 400:
// 100 times pmpd's limit; a near-pin, as a bridge or a stopped fret): explicit schemes need
// 11 sub-steps or more, the audible modes stay low. Modes from Eigen's dense eigensolver.
Scene pinned(int n) {
    Scene s = string(n);
    s.linkK.assign(s.links.size(), s.K);
    s.links.push_back({ 10, n });
    s.linkK.push_back(400.f);
    Eigen::MatrixXd Km = Eigen::MatrixXd::Zero(n, n);
    for (std::size_t l = 0; l < s.links.size(); ++l)
        stampLink(Km, n, s.links[l][0], s.links[l][1], s.linkK[l]);
    s.modes = modesOf(Km);
    s.measured = { 0, 1, 2, 4, 8, n / 2, n - 2 }; // the top mode (the pin's, 20 rad/step) aliases: left out
    return s;
}

// A string of 32 with linear links and, between every other pair, a stiffening cubic
// NLlink: no analytic modes; compared with a reference run.
Scene nonlinear() {
    Scene s = string(32);
    s.modes.clear();
    s.measured.clear();
    for (int i = 0; i + 2 < 32; i += 2)
        s.nlLinks.push_back({ i, i + 2 });
    s.nlK = 2.f;
    s.nlPow = 3.f;
    for (float& x : s.x0)
        x *= 3.f;
    return s;
}

// The nonlinear network again (string32 plus the cubic NLlinks, K 2, between every other
// pair), pre-stressed: every NLlink's rest length is -C, so at rest (every mass at 0) each
// is deformed by C and its tangent slope is 3 K C^2 (C = 0.2: 0.24, about the string's
// K); the linear links 0-1 .. 29-30 carry the compensating tension (rest length
// K_nl C^3 / K), so that rest is an equilibrium. The modes of the linearisation at rest
// (Eigen's dense solver on the tangent stiffness) give the shapes the frequencies are
// measured on; the excitation puts amp (default 0.005) of each measured mode's shape
// into the initial displacement. The motion runs the nonlinear law about C (its
// quadratic and cubic terms): at 0.005 the converged run's mode frequencies lie within
// 0.11 cents of the linearisation's, at 0.02 within 1.3 (and the weaker modes' zero
// crossings are then disturbed by what the nonlinear terms feed into them). The
// frequencies are compared with the same measurement on a converged run (double,
// Forest-Ruth x32; checked against x64).
Scene prestressed(double amp) {
    Scene s = string(32);
    const int n = 32;
    const double C = 0.2;
    for (int i = 0; i + 2 < n; i += 2)
        s.nlLinks.push_back({ i, i + 2 });
    s.nlK = 2.f;
    s.nlPow = 3.f;
    s.nlL0 = float(-C);
    s.linkL0.assign(s.links.size(), 0.f);
    for (std::size_t l = 0; l < s.links.size(); ++l)
        if (s.links[l][0] < n && s.links[l][1] < n && s.links[l][0] < 30) // j - (j + 1), j = 0..29
            s.linkL0[l] = float(double(s.nlK) * C * C * C / double(s.K));
    Eigen::MatrixXd Km = Eigen::MatrixXd::Zero(n, n);
    for (auto& l : s.links)
        stampLink(Km, n, l[0], l[1], s.K);
    for (auto& l : s.nlLinks)
        stampLink(Km, n, l[0], l[1], 3.0 * double(s.nlK) * C * C);
    s.modes = modesOf(Km);
    // every measured mode (the string's list) with the same amplitude: each one's signal
    // strong against what the nonlinear terms feed into its coordinate
    for (int i = 0; i < n; ++i) {
        double x = 0;
        for (int k : s.measured)
            x += s.modes[std::size_t(k)].shape[std::size_t(i)];
        s.x0[std::size_t(i)] = float(amp * x);
    }
    s.reference = true;
    return s;
}

Scene makeScene(const std::string& name) {
    if (name == "string32")
        return string(32);
    if (name == "string256")
        return string(256);
    if (name == "membrane")
        return membrane(12);
    if (name == "pinned32")
        return pinned(32);
    if (name == "nonlinear")
        return nonlinear();
    if (name == "nlprestressed")
        return prestressed(0.005);
    if (name.rfind("nlprestressed@", 0) == 0) // nlprestressed@AMP: another pluck amplitude
        return prestressed(std::atof(name.c_str() + 14));
    if (name == "decay32") { // damped: silent (and subnormal, without FTZ) long before 60 s
        Scene s = string(32);
        s.D = 0.3f;
        s.modes.clear();
        s.measured.clear();
        return s;
    }
    std::fprintf(stderr, "unknown scene %s\n", name.c_str());
    std::exit(2);
}

template <typename Real> struct Run {
    Scene sc;
    std::vector<char> memory, solverMemory;
    mss::Network<1, Real> net;
    mss::ImplicitSolver<1, Real> solver;

    Run(const Scene& s, mss::Scheme scheme, int substeps) : sc(s) {
        mss::Capacity cap;
        cap.masses = s.mobile + 2;
        cap.links = int(s.links.size());
        cap.nlLinks = int(s.nlLinks.size());
        cap.outBindings = 1;
        memory.resize(mss::Network<1, Real>::bytesNeeded(cap));
        net.init(memory.data(), memory.size(), cap);
        for (int i = 0; i < s.mobile; ++i) {
            float x = s.x0[std::size_t(i)];
            net.addMass(1.f, &x);
        }
        float zero = 0.f;
        net.addMass(0.f, &zero);
        net.addMass(0.f, &zero);
        for (std::size_t l = 0; l < s.links.size(); ++l)
            net.addLink(s.links[l][0], s.links[l][1], linkK(l), s.D, linkL0(l),
                        net.currentLength(s.links[l][0], s.links[l][1]));
        for (auto& l : s.nlLinks)
            net.addNLLink(l[0], l[1], s.nlK, 0.f, s.nlPow, s.nlL0, -1e6f, 1e6f,
                          net.currentLength(l[0], l[1]) - s.nlL0);
        net.addOutBinding({ mss::OutKind::Pos, 0, 0, s.pickup, 1.f });
        net.setScheme(scheme, substeps);
        if (scheme == mss::Scheme::Implicit) {
            std::vector<float> factor;
            mss::implicit::FactorSummary sum;
            mss::implicit::FactorHeader fh;
            mss::Error err;
            if (!mss::implicit::factorNetwork(net, factor, sum, err)
                || !mss::implicit::readFactorHeader(factor.data(), long(factor.size()), fh, err)) {
                std::fprintf(stderr, "factor: %s\n", err.text());
                std::exit(1);
            }
            solverMemory.resize(mss::ImplicitSolver<1, Real>::bytesNeeded(fh));
            if (!solver.init(solverMemory.data(), solverMemory.size(), factor.data(), fh, net, err)) {
                std::fprintf(stderr, "solver: %s\n", err.text());
                std::exit(1);
            }
            solver.attach(net);
        }
    }

    float linkK(std::size_t l) const { return sc.linkK.empty() ? sc.K : sc.linkK[l]; }
    float linkL0(std::size_t l) const { return sc.linkL0.empty() ? 0.f : sc.linkL0[l]; }

    // the energy above the rest state's (a pre-stressed scene stores some at rest)
    double restEnergy() const {
        double e = 0;
        for (std::size_t l = 0; l < sc.links.size(); ++l)
            e += 0.5 * double(linkK(l)) * double(linkL0(l)) * double(linkL0(l));
        for (std::size_t l = 0; l < sc.nlLinks.size(); ++l)
            e += double(sc.nlK) * std::pow(std::fabs(double(sc.nlL0)), double(sc.nlPow) + 1) / (double(sc.nlPow) + 1);
        return e;
    }

    double energy() const {
        double e = -restEnergy();
        for (int i = 0; i < sc.mobile; ++i) {
            double v = double(net.velocity(0, i));
            e += 0.5 * v * v;
        }
        for (std::size_t l = 0; l < sc.links.size(); ++l) {
            double d = double(net.position(0, sc.links[l][0])) - double(net.position(0, sc.links[l][1]))
                - double(linkL0(l));
            e += 0.5 * double(linkK(l)) * d * d;
        }
        for (auto& l : sc.nlLinks) {
            double d = std::fabs(double(net.position(0, l[0])) - double(net.position(0, l[1])) - double(sc.nlL0));
            e += double(sc.nlK) * std::pow(d, double(sc.nlPow) + 1) / (double(sc.nlPow) + 1);
        }
        return e;
    }

    double project(const Mode& m) const {
        double q = 0;
        for (int i = 0; i < sc.mobile; ++i)
            q += m.shape[std::size_t(i)] * double(net.position(0, i));
        return q;
    }
};

double zeroCrossingOmega(const std::vector<double>& x) {
    double first = -1, last = -1;
    int count = 0;
    for (std::size_t s = 1; s < x.size(); ++s)
        if (x[s - 1] < 0.0 && x[s] >= 0.0) {
            double t = double(s - 1) + x[s - 1] / (x[s - 1] - x[s]);
            if (first < 0)
                first = t;
            last = t;
            ++count;
        }
    return count >= 2 ? 2.0 * kPi * (count - 1) / (last - first) : NAN;
}

// Each measured mode's frequency (rad/step) in a run of scene: the positions projected on
// the mode's shape every sample over 0.25 s, its zero crossings (the series' mean removed
// when the scene is pre-stressed: the nonlinear law's rectification shifts it).
template <typename Real> std::vector<double> modeOmegas(const Scene& scene, mss::Scheme scheme, int substeps) {
    Run<Real> p(scene, scheme, substeps);
    std::vector<float> out(1);
    float* outs[1] = { out.data() };
    std::vector<std::vector<double>> series(scene.measured.size());
    for (long s = 0; s < kRate / 4; ++s) {
        p.net.process(nullptr, nullptr, 0, outs, 1, 1, 1);
        for (std::size_t k = 0; k < scene.measured.size(); ++k)
            series[k].push_back(p.project(scene.modes[std::size_t(scene.measured[k])]));
    }
    std::vector<double> w;
    for (auto& x : series) {
        if (scene.reference) {
            double mean = 0;
            for (double q : x)
                mean += q;
            mean /= double(x.size());
            for (double& q : x)
                q -= mean;
        }
        w.push_back(zeroCrossingOmega(x));
    }
    return w;
}

template <typename Real> int runAll(const Scene& scene, mss::Scheme scheme, int substeps, double seconds,
                                    const char* writeWave, const char* reference) {
    Run<Real> r(scene, scheme, substeps);
    const long total = long(seconds * kRate);
    const int block = 64;
    std::vector<float> out(block), wave;
    float* outs[1] = { out.data() };
    double eFirst = 0, eLast = 0, e0 = r.energy(), eMax = e0;
    int nFirst = 0, nLast = 0;
    double cpu = 0, cpuFirst = 0, cpuLast = 0;
    for (long done = 0; done < total; done += block) {
        auto t0 = std::chrono::steady_clock::now();
        r.net.process(nullptr, nullptr, 0, outs, 1, block, 1);
        double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        cpu += dt;
        if (done < kRate)
            cpuFirst += dt;
        if (done >= total - kRate)
            cpuLast += dt;
        if (done % (block * 16) == 0) // unstable: the energy grows (or stops being finite)
            eMax = std::max(eMax, std::isfinite(r.energy()) ? r.energy() : HUGE_VAL);
        if (done < kRate) {
            wave.insert(wave.end(), out.begin(), out.end());
            eFirst += r.energy();
            ++nFirst;
        } else if (done >= total - kRate) {
            eLast += r.energy();
            ++nLast;
        }
    }
    double drift = nLast > 0 ? std::fabs(eLast / nLast / (eFirst / nFirst) - 1.0) : NAN;

    // Mode frequencies: a second run, projected every sample over 0.25 s; against the
    // analytic ones, or (scene.reference) the same measurement on a converged run.
    double maxCents = 0, f1Cents = NAN, refConverged = NAN, refVsLinear = NAN;
    std::string perMode; // each measured mode's cents, in the order of scene.measured
    if (!scene.modes.empty()) {
        std::vector<double> w = modeOmegas<Real>(scene, scheme, substeps), exact;
        for (int m : scene.measured)
            exact.push_back(scene.modes[std::size_t(m)].omega);
        if (scene.reference) { // converged: double, Forest-Ruth x32, checked against x64 (the most sub-steps)
            std::vector<double> r64 = modeOmegas<double>(scene, mss::Scheme::ForestRuth, 32);
            std::vector<double> r128 = modeOmegas<double>(scene, mss::Scheme::ForestRuth, 64);
            refConverged = 0;
            refVsLinear = 0;
            for (std::size_t k = 0; k < r64.size(); ++k) {
                double c = 1200.0 * std::log2(r64[k] / r128[k]), l = 1200.0 * std::log2(r64[k] / exact[k]);
                if (!(std::fabs(c) <= std::fabs(refConverged)))
                    refConverged = c;
                if (!(std::fabs(l) <= std::fabs(refVsLinear)))
                    refVsLinear = l;
            }
            exact = r64;
        }
        for (std::size_t k = 0; k < w.size(); ++k) {
            double cents = std::isfinite(w[k]) ? 1200.0 * std::log2(w[k] / exact[k]) : NAN;
            char buf[40];
            std::snprintf(buf, sizeof buf, "%s%.6g", k ? ", " : "", cents);
            perMode += buf;
            if (k == 0)
                f1Cents = cents;
            if (!std::isfinite(cents) || std::fabs(cents) > std::fabs(maxCents) || !std::isfinite(maxCents))
                maxCents = cents;
        }
    }

    // Waveform error over the first second: the exact modal sum, or a reference file.
    std::vector<double> ref;
    if (!scene.modes.empty() && !scene.reference) {
        std::vector<double> amp;
        for (const Mode& m : scene.modes) {
            double a = 0;
            for (int i = 0; i < scene.mobile; ++i)
                a += m.shape[std::size_t(i)] * double(scene.x0[std::size_t(i)]);
            amp.push_back(a * m.shape[std::size_t(scene.pickup)]);
        }
        for (long s = 1; s <= long(wave.size()); ++s) {
            double q = 0;
            for (std::size_t k = 0; k < scene.modes.size(); ++k)
                q += amp[k] * std::cos(scene.modes[k].omega * double(s));
            ref.push_back(q);
        }
    } else if (reference) { // (nlprestressed: e.g. a Forest-Ruth x32 double run's --write-wave)
        FILE* f = std::fopen(reference, "rb");
        double v;
        while (f && std::fread(&v, sizeof v, 1, f) == 1)
            ref.push_back(v);
        if (f)
            std::fclose(f);
    }
    double waveDb = NAN;
    if (ref.size() >= wave.size() && !wave.empty()) {
        double num = 0, den = 0;
        for (std::size_t s = 0; s < wave.size(); ++s) {
            num += (wave[s] - ref[s]) * (wave[s] - ref[s]);
            den += ref[s] * ref[s];
        }
        waveDb = 10.0 * std::log10(num / den + 1e-300);
    }
    if (writeWave) {
        FILE* f = std::fopen(writeWave, "wb");
        for (float q : wave) {
            double v = q;
            std::fwrite(&v, sizeof v, 1, f);
        }
        std::fclose(f);
    }
    std::printf("{\"cents_max\": %.6g, \"cents_f1\": %.6g, \"wave_db\": %.6g, \"drift\": %.6g, \"ns\": %.6g, "
                "\"ns_first\": %.6g, \"ns_last\": %.6g, \"ref_converged\": %.6g, \"ref_vs_linear\": %.6g, "
                "\"cents_modes\": [%s], \"stable\": %s}\n",
                maxCents, f1Cents, waveDb, drift, cpu * 1e9 / double(total), cpuFirst * 1e9 / kRate,
                cpuLast * 1e9 / kRate, refConverged, refVsLinear, perMode.c_str(),
                r.net.isFinite() && eMax < 4 * e0 ? "true" : "false");
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 6) {
        std::fprintf(stderr, "usage: %s SCENE SCHEME SUBSTEPS BITS SECONDS [--write-wave F] [--reference F]\n", argv[0]);
        return 2;
    }
    Scene scene = makeScene(argv[1]);
    std::string sch = argv[2];
    mss::Scheme scheme = sch == "verlet"   ? mss::Scheme::Verlet
        : sch == "forestRuth"              ? mss::Scheme::ForestRuth
        : sch == "implicit"                ? mss::Scheme::Implicit
                                           : mss::Scheme::Pmpd;
    int substeps = std::atoi(argv[3]);
    int bits = std::atoi(argv[4]);
    double seconds = std::atof(argv[5]);
    const char *writeWave = nullptr, *reference = nullptr;
    for (int i = 6; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--write-wave"))
            writeWave = argv[i + 1];
        else if (!std::strcmp(argv[i], "--reference"))
            reference = argv[i + 1];
        else if (!std::strcmp(argv[i], "--ftz") && std::atoi(argv[i + 1]))
            _mm_setcsr(_mm_getcsr() | 0x8040); // FTZ | DAZ
    }
    return bits == 64 ? runAll<double>(scene, scheme, substeps, seconds, writeWave, reference)
                      : runAll<float>(scene, scheme, substeps, seconds, writeWave, reference);
}
