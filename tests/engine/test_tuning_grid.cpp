// Tuning of MSSString and MSSMembrane (mss::regular::Tuner) over a sparse grid that covers
// every axis and its corners: 16 to 1024 masses, every border, loops 1 to 4, 20 Hz up to
// the limit and above it, T60 0.05 to 30 s, hfLoss 0 to 1, inharm 0 to 0.01. Each case is
// rendered by the kernel and measured from the rendered output: the frequency within
// 1 cent and the T60 within 1 % of what was asked, or, above the limit, of
// Tuner::maxFreq(t60) (the number the server posts and MSSString.maxFreq returns).
//
// The measurement: the structure starts from its fundamental's shape (computed here,
// independently of the tuner: closed forms, or Eigen's dense solver on the stiffness
// matrix), so a pickup hears one damped sinusoid; a least-squares fit of
// A r^n cos(w n + phi) to it (Gauss-Newton from a linear-prediction start) gives its
// frequency and decay however few periods it lasts (T60 0.05 s at 20 Hz is one period).
// A second render from random positions checks that every mode stays bounded.
#include "regular_helpers.hpp"

#include <Eigen/Dense>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

using namespace mss_test;
using mss::regular::MembraneModel;
using mss::regular::StringModel;
using mss::regular::Tuner;

namespace {

const double kPi = 3.14159265358979323846;

// The shape (mass 0..n-1) of an axis' m-th mode of the nearest-neighbour operator A.
std::vector<double> closedShape(const Axis& a, int m) {
    std::vector<double> v(std::size_t(a.n));
    for (int i = 0; i < a.n; ++i) {
        double x;
        if (a.looped())
            x = std::cos(2.0 * kPi * double((m + 1) / 2) * double(i) / double(a.n));
        else if (a.lo == Border::Fixed && a.hi == Border::Fixed)
            x = std::sin(double(m + 1) * kPi * double(i + 1) / double(a.n + 1));
        else if (a.lo == Border::Open && a.hi == Border::Open)
            x = std::cos(double(m) * kPi * (double(i) + 0.5) / double(a.n));
        else if (a.lo == Border::Fixed)
            x = std::sin(double(2 * m + 1) * kPi * double(i + 1) / double(2 * a.n + 1));
        else
            x = std::sin(double(2 * m + 1) * kPi * double(a.n - i) / double(2 * a.n + 1));
        v[std::size_t(i)] = x;
    }
    return v;
}

// The m-th (m = 0, or 1 above a rigid mode) mode shape of an axis' stiffness matrix with
// bending beta: A's own modes where they are the stiffness matrix's, else dense inverse
// iteration (Eigen's LDLT; the rigid motion projected out).
std::vector<double> axisShape(const Axis& a, double beta, int m) {
    // a rigid axis' mode 0 is its rigid motion, whatever the bending (the inverse iteration
    // below would factor a singular matrix)
    if (beta == 0.0 || (a.lo != Border::Open && a.hi != Border::Open) || (m == 0 && mss::regular::axisRigid(a)))
        return closedShape(a, m);
    const int n = a.n;
    const std::size_t count = std::size_t(n);
    std::vector<double> d(count), e(count), g(count);
    mss::regular::axisStiffness(a, beta, d.data(), e.data(), g.data());
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) {
        H(i, i) = d[std::size_t(i)];
        if (i + 1 < n)
            H(i, i + 1) = H(i + 1, i) = e[std::size_t(i)];
        if (i + 2 < n)
            H(i, i + 2) = H(i + 2, i) = g[std::size_t(i)];
    }
    std::vector<double> start = closedShape(a, m);
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i)
        v(i) = start[std::size_t(i)];
    const bool deflate = m == 1 && mss::regular::axisRigid(a);
    const double guess = v.dot(H * v) / v.dot(v);
    Eigen::LDLT<Eigen::MatrixXd> solver(H + Eigen::MatrixXd::Identity(n, n) * (deflate ? 1e-3 * guess : 0.0));
    for (int it = 0; it < 200; ++it) {
        Eigen::VectorXd next = solver.solve(v);
        if (deflate)
            next.array() -= next.mean();
        next.normalize();
        double change = std::min((next - v).norm(), (next + v).norm());
        v = next;
        if (change < 1e-13)
            break;
    }
    std::vector<double> shape(count);
    for (int i = 0; i < n; ++i)
        shape[std::size_t(i)] = v(i);
    return shape;
}

bool rigid(const Axis& a) { return mss::regular::axisRigid(a); }

// The fundamental's mode index on each axis, as the tuner defines the fundamental (the
// lowest non-zero sum of one mode per axis; a rigid axis' mode 0 is its rigid motion).
void fundamentalModes(const Axis* axes, int dims, double beta, int* m) {
    if (dims == 1) {
        m[0] = rigid(axes[0]) ? 1 : 0;
        return;
    }
    m[0] = m[1] = 0;
    if (rigid(axes[0]) && rigid(axes[1])) {
        auto lam = [&](const Axis& a) {
            double la = mss::regular::axisEigenA(a, 1);
            return la + beta * la * la; // only used to pick the axis; both closed or nearly
        };
        if (lam(axes[0]) <= lam(axes[1]))
            m[0] = 1;
        else
            m[1] = 1;
    }
}

struct Fit {
    double freq, t60, residual;
};

// Least-squares fit of y[n] = exp(rho n) (a cos wn + b sin wn), n = 0..len-1 (y at rate
// samples per second): Levenberg-Marquardt from a start found by linear prediction
// (y[n+1] = p y[n] - q y[n-1], p = 2 r cos w, q = r^2), or by zero crossings.
Fit fitDampedSine(const std::vector<double>& y, double rate) {
    const std::size_t len = y.size();
    double s11 = 0, s12 = 0, s22 = 0, t1 = 0, t2 = 0;
    for (std::size_t n = 1; n + 1 < len; ++n) {
        double a = y[n], b = -y[n - 1], c = y[n + 1];
        s11 += a * a;
        s12 += a * b;
        s22 += b * b;
        t1 += a * c;
        t2 += b * c;
    }
    double det = s11 * s22 - s12 * s12;
    double p = (t1 * s22 - t2 * s12) / det, q = (s11 * t2 - s12 * t1) / det;
    double w = 0.0, rho = 0.0;
    if (q > 0.0 && std::fabs(p / (2.0 * std::sqrt(q))) < 1.0) {
        w = std::acos(p / (2.0 * std::sqrt(q)));
        rho = 0.5 * std::log(q);
    } else { // zero crossings
        int crossings = 0;
        std::size_t first = 0, last = 0;
        for (std::size_t n = 1; n < len; ++n)
            if ((y[n - 1] < 0.0) != (y[n] < 0.0)) {
                if (crossings++ == 0)
                    first = n;
                last = n;
            }
        w = crossings > 1 ? kPi * double(crossings - 1) / double(last - first) : kPi / double(len);
    }
    double A = y[0], B = 0.0, lambda = 1e-3;
    auto cost = [&](double a, double b, double ww, double rr, Eigen::Matrix4d* JtJ, Eigen::Vector4d* Jtr) {
        double sum = 0.0;
        if (JtJ) {
            JtJ->setZero();
            Jtr->setZero();
        }
        for (std::size_t n = 0; n < len; ++n) {
            double t = double(n), e = std::exp(rr * t), c = std::cos(ww * t), s = std::sin(ww * t);
            double model = e * (a * c + b * s), res = y[n] - model;
            sum += res * res;
            if (JtJ) {
                Eigen::Vector4d j(e * c, e * s, t * e * (-a * s + b * c), t * model);
                *JtJ += j * j.transpose();
                *Jtr += j * res;
            }
        }
        return sum;
    };
    Eigen::Matrix4d JtJ;
    Eigen::Vector4d Jtr;
    double current = cost(A, B, w, rho, &JtJ, &Jtr);
    for (int it = 0; it < 200; ++it) {
        Eigen::Matrix4d M = JtJ;
        for (int i = 0; i < 4; ++i)
            M(i, i) *= 1.0 + lambda;
        Eigen::Vector4d step = M.ldlt().solve(Jtr);
        double trial = cost(A + step(0), B + step(1), w + step(2), rho + step(3), nullptr, nullptr);
        if (trial < current) {
            A += step(0);
            B += step(1);
            w += step(2);
            rho += step(3);
            bool done = std::fabs(step(2)) <= 1e-12 * std::fabs(w) && std::fabs(step(3)) <= 1e-12 * std::fabs(rho) + 1e-16;
            current = cost(A, B, w, rho, &JtJ, &Jtr);
            lambda = std::max(lambda * 0.3, 1e-12);
            if (done)
                break;
        } else {
            lambda *= 10.0;
            if (lambda > 1e12)
                break;
        }
    }
    double energy = 0.0;
    for (double v : y)
        energy += v * v;
    Fit f;
    f.freq = std::fabs(w) * rate / (2.0 * kPi);
    f.t60 = rho < 0.0 ? std::log(1e-3) / rho / rate : HUGE_VAL;
    f.residual = std::sqrt(current / std::max(energy, 1e-300));
    return f;
}

struct Case {
    int size[2]; // n (string) or w, h (membrane)
    int dims;
    Border b[4];
    double freq; // Hz; < 0: that many times the limit
    double t60, hfLoss, inharm;
    int loops;
};

std::string describe(const Case& k, double freq) {
    char buf[256];
    std::string borders;
    for (int i = 0; i < 2 * k.dims; ++i)
        borders += std::string(i ? "-" : "") + mss::regular::borderName(k.b[i]);
    std::snprintf(buf, sizeof buf, "%s %dx%d %s, %.4g Hz, T60 %g s, hfLoss %g, inharm %g, loops %d",
                  k.dims == 1 ? "string" : "membrane", k.size[0], k.dims == 1 ? 1 : k.size[1], borders.c_str(), freq,
                  k.t60, k.hfLoss, k.inharm, k.loops);
    return buf;
}

// Renders a case and checks it.
void runCase(const Case& k) {
    const auto started = std::chrono::steady_clock::now();
    Axis axes[2];
    for (int d = 0; d < k.dims; ++d) {
        axes[d].n = k.size[d];
        axes[d].lo = k.b[2 * d];
        axes[d].hi = k.b[2 * d + 1];
    }
    const double stepRate = double(kRate) * double(k.loops);
    std::vector<char> tm(Tuner::bytesNeeded(axes, k.dims));
    Tuner tuner;
    ASSERT_TRUE(tuner.init(tm.data(), tm.size(), axes, k.dims, stepRate));
    tuner.setInharm(k.inharm);
    const double limit = tuner.maxFreq(k.t60);
    // k.freq -f: f times the limit; inside the range (f 0.35) not below 20 Hz: issue 18's grid
    // runs from 20 Hz to the limit (below 20 Hz see bench/REPORT_tuning.md)
    double asked = k.freq > 0.0 ? k.freq : -k.freq * limit;
    if (k.freq < 0.0 && -k.freq < 0.9)
        asked = std::max(asked, 20.0);
    StepCoeffs c = tuner.coeffs(asked, k.t60, k.hfLoss);
    const bool above = asked > limit || limit == 0.0; // 0: no oscillation with this T60 at all
    const double expected = above ? limit : asked;
    const std::string what = describe(k, asked);
    EXPECT_EQ(tuner.clamped(), above) << what << " (limit " << limit << " Hz)";

    // the fundamental's shape
    int m[2] = { 0, 0 };
    fundamentalModes(axes, k.dims, tuner.beta(), m);
    std::vector<double> shape[2];
    for (int d = 0; d < k.dims; ++d)
        shape[d] = axisShape(axes[d], tuner.beta(), m[d]);
    double peak = 0.0;
    for (int d = 0; d < k.dims; ++d)
        for (double v : shape[d])
            peak = std::max(peak, std::fabs(v));

    // Rendered one step per output sample (loops 1 at the step rate: the same steps as
    // `loops` per sample, heard at every step, so a fundamental above the output's
    // Nyquist frequency is measured too), kept every `every` steps (some 40 per period).
    // Long enough for the fit: a period and min(T60, 0.5 s); at most 120 dB of decay and
    // 4000 periods.
    const double period = expected > 0.0 ? stepRate / expected : stepRate;
    double steps = std::max(period, std::min(k.t60, 0.5) * stepRate);
    steps = std::min(steps, std::min(2.0 * k.t60 * stepRate, 4000.0 * period));
    steps = std::max(steps, 256.0);
    const std::size_t every = std::size_t(std::max(1.0, std::floor(period / 40.0)));
    const std::size_t total = std::size_t(steps / double(every)) * every;
    std::vector<double> y;
    std::vector<float> chunk(4096);
    float px = 0.377f, py = 0.413f;
    Pickup pk;
    pk.pos[0] = { &px, 0 };
    pk.pos[1] = { &py, 0 };
    bool finiteAfter = true;
    double normStart = 0.0, normEnd = 0.0;
    auto norm = [](const std::vector<float>& x) {
        double sum = 0.0;
        for (float v : x)
            sum += double(v) * double(v);
        return std::sqrt(sum);
    };
    // renders the fundamental; then, from the top mode (or near it: a checkerboard), the
    // mode that goes unstable first, 4096 samples of `loops` steps: stable, its envelope
    // is bounded (the largest norm of the positions in the second half is not above the
    // first half's), unstable, it grows
    auto run = [&](auto& model, auto setShape, auto setTop, auto positions) {
        setShape();
        for (std::size_t done = 0; done < total; done += chunk.size()) {
            const std::size_t n = std::min(chunk.size(), total - done);
            pk.out = chunk.data();
            model.process(int(n), 1, { &c, 0 }, nullptr, 0, &pk, 1);
            for (std::size_t i = 0; i < n; ++i)
                if ((done + i) % every == 0)
                    y.push_back(chunk[i]);
        }
        model.clear();
        setTop();
        for (int i = 0; i < 4096; ++i) {
            pk.out = chunk.data();
            model.process(1, k.loops, { &c, 0 }, nullptr, 0, &pk, 1);
            double& peakOf = i < 2048 ? normStart : normEnd;
            peakOf = std::max(peakOf, norm(positions()));
        }
        finiteAfter = model.isFinite();
    };
    if (k.dims == 1) {
        StringRig rig(k.size[0], k.b[0], k.b[1]);
        ASSERT_TRUE(rig.ok);
        run(
            rig.model,
            [&] {
                for (int i = 0; i < k.size[0]; ++i)
                    rig.model.setPosition(i, float(shape[0][std::size_t(i)] / peak));
            },
            [&] {
                for (int i = 0; i < k.size[0]; ++i)
                    rig.model.setPosition(i, i % 2 ? -1.f : 1.f);
            },
            [&] { return std::vector<float>(rig.model.positions(), rig.model.positions() + k.size[0]); });
    } else {
        MembraneRig rig(k.size[0], k.size[1], k.b);
        ASSERT_TRUE(rig.ok);
        run(
            rig.model,
            [&] {
                for (int j = 0; j < k.size[1]; ++j)
                    for (int i = 0; i < k.size[0]; ++i)
                        rig.model.setPosition(i, j, float(shape[0][std::size_t(i)] * shape[1][std::size_t(j)]));
            },
            [&] {
                for (int j = 0; j < k.size[1]; ++j)
                    for (int i = 0; i < k.size[0]; ++i)
                        rig.model.setPosition(i, j, (i + j) % 2 ? -1.f : 1.f);
            },
            [&] {
                std::vector<float> x(std::size_t(k.size[0] * k.size[1]));
                rig.model.copyPositions(x.data());
                return x;
            });
    }
    EXPECT_TRUE(finiteAfter) << what;
    EXPECT_LT(normEnd, 1.5 * normStart) << what << ": the top modes grow (unstable)";
    // a structure that can move as a whole: its rigid part (from the shape's rounding)
    // stays put; the difference of successive values removes it and keeps the fundamental
    bool anyRigid = false;
    for (int d = 0; d < k.dims; ++d)
        anyRigid = anyRigid || rigid(axes[d]);
    if (anyRigid) {
        for (std::size_t i = y.size() - 1; i > 0; --i)
            y[i] -= y[i - 1];
        y.erase(y.begin());
    }

    if (expected == 0.0) { // no oscillation at all: overdamped, at most one zero crossing
        int crossings = 0;
        for (std::size_t i = 1; i < y.size(); ++i)
            crossings += (y[i - 1] < 0.0) != (y[i] < 0.0);
        EXPECT_LE(crossings, 1) << what << ": the limit is 0 Hz (overdamped), yet it oscillates";
        if (std::getenv("MSS_TUNING_VERBOSE"))
            std::printf("%s: limit 0 Hz (overdamped), %d zero crossings\n", what.c_str(), crossings);
        return;
    }
    Fit f = fitDampedSine(y, stepRate / double(every));
    const double err = cents(f.freq, expected), t60err = f.t60 / k.t60 - 1.0;
    // The one exception (MSSString.schelp, Tuning): an open end with bending and link
    // damping is not modal (the dampers couple the fundamental to the other modes, the
    // tuner uses the first-order estimate); where the fundamental dies within two periods
    // its frequency is within 7 cents (the full grid's worst: 6.1 cents flat, a 4x4 open
    // membrane, B 0.01, 20 Hz, T60 0.05 s, hfLoss 1; strings 2.2; bench/REPORT_tuning.md).
    bool openBending = false;
    for (int d = 0; d < k.dims; ++d)
        openBending = openBending || ((axes[d].lo == Border::Open || axes[d].hi == Border::Open) && k.inharm > 0.0);
    const double centsTolerance = openBending && tuner.linkShare() > 0.0 && k.t60 * expected < 2.0 ? 7.0 : 1.0;
    EXPECT_LT(std::fabs(err), centsTolerance) << what << (above ? " (above the limit)" : "") << ": plays " << f.freq
                                   << " Hz, expected " << expected << " (limit " << limit << "), fit residual "
                                   << f.residual;
    if (k.t60 < 1e30) {
        EXPECT_LT(std::fabs(t60err), 0.01) << what << ": T60 " << f.t60 << " s, link share " << tuner.linkShare()
                                           << ", fit residual " << f.residual;
    }
    if (std::getenv("MSS_TUNING_VERBOSE"))
        std::printf("%s: limit %.4f Hz%s, plays %.4f Hz (%+.4f cents, tolerance %g), T60 %+.4f %%, link share %.3f, "
                    "residual %.1e, %.0f ms\n",
                    what.c_str(), limit, above ? " (asked above it)" : "", f.freq, err, centsTolerance, 100.0 * t60err,
                    tuner.linkShare(), f.residual,
                    std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count());
}

// The grid: for every size and border, cases that rotate through the other axes' values
// (so each value of each axis meets many of the others), plus the corners.
std::vector<Case> gridCases(int dims) {
    const double freqs[] = { 20.0, -0.35, -0.999, -1.5 }; // Hz, or times the limit (runCase)
    const double t60s[] = { 0.05, 1.0, 30.0 };
    const double hfLosses[] = { 0.0, 0.5, 1.0 };
    const double inharms[] = { 0.0, 0.01 };
    const int loopsList[] = { 1, 2, 3, 4 };
    std::vector<Case> cases;
    const Border F = Border::Fixed, O = Border::Open, L = Border::Looped;
    std::vector<std::vector<Border>> borders;
    std::vector<std::vector<int>> sizes;
    if (dims == 1) {
        borders = { { F, F }, { F, O }, { O, F }, { O, O }, { L, L } };
        sizes = { { 16 }, { 64 }, { 256 }, { 1024 } };
    } else {
        borders = { { F, F, F, F }, { O, O, O, O }, { L, L, L, L }, { L, L, F, F }, { O, F, F, O }, { F, O, L, L } };
        sizes = { { 4, 4 }, { 8, 8 }, { 16, 16 }, { 32, 32 } };
    }
    int serial = 0;
    for (std::size_t si = 0; si < sizes.size(); ++si)
        for (std::size_t bi = 0; bi < borders.size(); ++bi) {
            const int perCombination = dims == 1 ? 5 : 3;
            for (int j = 0; j < perCombination; ++j, ++serial) {
                Case k {};
                k.dims = dims;
                k.size[0] = sizes[si][0];
                k.size[1] = dims == 2 ? sizes[si][1] : 1;
                for (int d = 0; d < 2 * dims; ++d)
                    k.b[d] = borders[bi][std::size_t(d)];
                k.freq = freqs[(serial + j) % 4];
                k.t60 = t60s[(serial / 4 + j) % 3];
                k.hfLoss = hfLosses[(serial / 3 + 2 * j) % 3];
                k.inharm = inharms[(serial / 2 + j) % 2];
                k.loops = loopsList[(serial / 5 + j) % 4];
                cases.push_back(k);
            }
            // corners: the lowest and highest of every axis together
            Case lo {}, hi {};
            lo.dims = hi.dims = dims;
            for (int d = 0; d < 2; ++d)
                lo.size[d] = hi.size[d] = d < dims ? sizes[si][std::size_t(d)] : 1;
            for (int d = 0; d < 2 * dims; ++d)
                lo.b[d] = hi.b[d] = borders[bi][std::size_t(d)];
            lo.freq = 20.0, lo.t60 = 0.05, lo.hfLoss = 0.0, lo.inharm = 0.0, lo.loops = 1;
            hi.freq = -0.999, hi.t60 = 30.0, hi.hfLoss = 1.0, hi.inharm = 0.01, hi.loops = 4;
            cases.push_back(lo);
            cases.push_back(hi);
        }
    return cases;
}

// The full grid: every combination of the axes' values above (bench/run_bench_tuning.sh
// runs it; its result is in bench/REPORT_tuning.md).
std::vector<Case> fullGridCases(int dims) {
    const double freqs[] = { 20.0, -0.35, -0.999, -1.5 };
    const double t60s[] = { 0.05, 1.0, 30.0 };
    const double hfLosses[] = { 0.0, 0.5, 1.0 };
    const double inharms[] = { 0.0, 0.01 };
    const int loopsList[] = { 1, 2, 3, 4 };
    std::vector<Case> cases;
    for (const Case& base : gridCases(dims)) {
        // one base case per size and border combination (the first of each)
        if (!cases.empty()) {
            const Case& last = cases.back();
            bool same = last.size[0] == base.size[0] && last.size[1] == base.size[1];
            for (int d = 0; d < 2 * dims; ++d)
                same = same && last.b[d] == base.b[d];
            if (same)
                continue;
        }
        for (double f : freqs)
            for (double t : t60s)
                for (double h : hfLosses)
                    for (double b : inharms)
                        for (int l : loopsList) {
                            Case k = base;
                            k.freq = f, k.t60 = t, k.hfLoss = h, k.inharm = b, k.loops = l;
                            cases.push_back(k);
                        }
    }
    return cases;
}

// Under the sanitizers (engine.sanitized: memory errors, not accuracy) a sample of the
// grid keeps the run short.
#ifdef MSS_SANITIZED
const std::size_t kGridStride = 7;
#else
const std::size_t kGridStride = 1;
#endif

void runGrid(const std::vector<Case>& cases) {
    for (std::size_t i = 0; i < cases.size(); i += kGridStride)
        runCase(cases[i]);
}

} // namespace

TEST(TuningGrid, StringExactOrHonestlyLimited) { runGrid(gridCases(1)); }

TEST(TuningGrid, MembraneExactOrHonestlyLimited) { runGrid(gridCases(2)); }

// bench only (--gtest_also_run_disabled_tests): 5760 strings and 6912 membranes
TEST(TuningGrid, DISABLED_FullString) {
    for (const Case& k : fullGridCases(1))
        runCase(k);
}

TEST(TuningGrid, DISABLED_FullMembrane) {
    for (const Case& k : fullGridCases(2))
        runCase(k);
}

// The issue's three strings (issue 18): 256 masses at 41.2 Hz, 128 at 55 Hz with
// hfLoss 1, 512 at 30 Hz with T60 2.5 s, default hfLoss 0.5 and no inharmonicity.
TEST(TuningGrid, TheIssuesStrings) {
    const Border F = Border::Fixed;
    runCase({ { 256, 1 }, 1, { F, F }, 41.2, 1.0, 0.5, 0.0, 1 });
    runCase({ { 128, 1 }, 1, { F, F }, 55.0, 1.0, 1.0, 0.0, 1 });
    runCase({ { 512, 1 }, 1, { F, F }, 30.0, 2.5, 0.5, 0.0, 1 });
}
// The corner where the link dampers are not modal: an open end with bending (inharm
// 0.01), all of the loss in the links, heavy loss (the fundamental dies within a few
// periods).
TEST(TuningGrid, OpenEndsWithBendingAndHeavyLinkLoss) {
    const Border O = Border::Open, F = Border::Fixed;
    for (int n : { 16, 64 })
        for (double t60 : { 0.05, 0.2 })
            for (double freq : { 20.0, 100.0 }) {
                runCase({ { n, 1 }, 1, { O, O }, freq, t60, 1.0, 0.01, 1 });
                runCase({ { n, 1 }, 1, { F, O }, freq, t60, 1.0, 0.01, 1 });
            }
}
