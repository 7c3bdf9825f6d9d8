// Start-up-free benchmark driver for the regular-structure kernels (MSSString,
// MSSMembrane) next to the generic engine (mss::Network<1>, what MSS1D runs) on the
// same structure, stepped in 64-sample blocks as scsynth does, with the UGen's
// per-block divergence check, timed with the process CPU clock, denormals flushed.
//
//   mss_regular_driver string N SAMPLES REPS [IN.wav [OUT.wav]]
//   mss_regular_driver membrane W H SAMPLES REPS [IN.wav [OUT.wav]]
//
// The string is bench/bench_network.py's: N mobile masses between two fixed ends,
// links K = 0.1, D = 0.001, a force (the input, else seeded noise in [-1, 1)) on mobile
// mass max(1, N/3) - 1, heard at mobile mass (N+1)/2 - 1 (0-based). The membrane: W x H
// masses with fixed edges, the same links, the force at (W/3, H/3), heard at (W/2, H/2).
// For each kernel it prints "KERNEL median_cpu_s ns_per_mass_sample share_of_core_48k":
//   regular-<isa>   the MSSString / MSSMembrane kernel for each instruction set this CPU has
//   regular-hz-<isa> the same with all damping terms (Hz mode: D and Dg, hfLoss 0.5)
//   regular-amp-<isa> the first, also summing every mass's squared displacement per sample
//                    (a state Buffer with two channels: the RMS), best instruction set only
//   network         mss::Network<1> on the equivalent model (bit-identical output)
// OUT.wav (optional) gets the best instruction set's output, to compare with a render.
// Build (bench/run_bench_string.sh does this, with the plugin's flags):
//   g++ -O3 -DNDEBUG -std=c++17 -ffp-contract=off -fno-math-errno -I plugins/engine bench/mss_regular_driver.cpp
#include "bench_driver.hpp"
#include "mss_membrane.hpp"
#include "mss_network.hpp"
#include "mss_string.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace mss::regular;
using bench::kBlock;
constexpr double kRate = 48000.0;

struct Scene {
    bool membrane = false;
    int w = 0, h = 1;
    int masses() const { return w * h; }
    // excitation and pickup masses (0-based, in the structure) and their positions
    int exI() const { return std::max(1, w / 3) - (membrane ? 0 : 1); }
    int exJ() const { return membrane ? std::max(1, h / 3) : 0; }
    int pkI() const { return (w + 1) / 2 - (membrane ? 0 : 1); }
    int pkJ() const { return membrane ? (h + 1) / 2 : 0; }
    // fixed ends: mass i at (i + 1) / (n + 1)
    static float posOf(int i, int n) { return float(double(i + 1) / double(n + 1)); }
};

// One block of the fast kernel, as RegularUnit::next does it (process, divergence check);
// squares: the state writer's sums (null: none).
template <typename Model>
__attribute__((noinline)) bool regularBlock(Model& m, const StepCoeffs& c, Exciter& e, Pickup& p, const float* in,
                                            float* out, int len, double* squares) {
    e.signal.data = in;
    p.out = out;
    m.process(len, 1, { &c, 0 }, &e, 1, &p, 1, squares);
    float sum = 0.f;
    for (int s = 0; s < len; ++s)
        sum += out[s] - out[s];
    return sum == 0.f && m.isFinite();
}

__attribute__((noinline)) bool networkBlock(mss::Network<1>& net, const float* in, float* out, int len) {
    mss::Signal sig { in, 1 };
    net.process(&sig, nullptr, 0, &out, 1, len, 1);
    return net.isFinite();
}

struct Result {
    double seconds;
    std::vector<float> out;
};

Result runRegular(const Scene& sc, Isa isa, const StepCoeffs& c, const std::vector<float>& input, int samples,
                  int reps, bool amplitude = false) {
    std::vector<double> times;
    std::vector<double> squares(size_t(sc.masses()), 0.0);
    double* sq = amplitude ? squares.data() : nullptr;
    Result r;
    r.out.assign(size_t(samples) + kBlock, 0.f);
    for (int rep = 0; rep < reps; ++rep) {
        std::vector<char> mem;
        StringModel sm;
        MembraneModel mm;
        const Border fixed4[4] = { Border::Fixed, Border::Fixed, Border::Fixed, Border::Fixed };
        if (sc.membrane) {
            mem.resize(MembraneModel::bytesNeeded(sc.w, sc.h));
            mm.init(mem.data(), mem.size(), sc.w, sc.h, fixed4, isa);
        } else {
            mem.resize(StringModel::bytesNeeded(sc.w));
            sm.init(mem.data(), mem.size(), sc.w, Border::Fixed, Border::Fixed, isa);
        }
        float one = 1.f;
        float ex[2] = { Scene::posOf(sc.exI(), sc.w), Scene::posOf(sc.exJ(), sc.h) };
        float pk[2] = { Scene::posOf(sc.pkI(), sc.w), Scene::posOf(sc.pkJ(), sc.h) };
        Exciter e;
        e.pos[0] = { &ex[0], 0 };
        e.pos[1] = { &ex[1], 0 };
        e.gate = { &one, 0 };
        e.signal = { input.data(), 1 };
        Pickup p;
        p.pos[0] = { &pk[0], 0 };
        p.pos[1] = { &pk[1], 0 };
        bool ok;
        times.push_back(bench::timeBlocks(samples, [&](int pos, int len) {
            if (sq)
                std::fill(squares.begin(), squares.end(), 0.0); // as RegularHost, per block
            return sc.membrane ? regularBlock(mm, c, e, p, input.data() + pos, r.out.data() + pos, len, sq)
                               : regularBlock(sm, c, e, p, input.data() + pos, r.out.data() + pos, len, sq);
        }, ok));
        if (!ok)
            std::fprintf(stderr, "mss_regular_driver: warning: non-finite state\n");
    }
    r.seconds = bench::median(times);
    r.out.resize(size_t(samples));
    return r;
}

Result runNetwork(const Scene& sc, const StepCoeffs& c, const std::vector<float>& input, int samples, int reps) {
    const int n = sc.masses();
    const int w = sc.w, h = sc.h;
    std::vector<double> times;
    Result r;
    r.out.assign(size_t(samples) + kBlock, 0.f);
    for (int rep = 0; rep < reps; ++rep) {
        mss::Capacity cap;
        cap.masses = n + 1;
        cap.links = sc.membrane ? (w + 1) * h + (h + 1) * w : n + 1;
        cap.inBindings = 2;
        cap.outBindings = 2;
        std::vector<unsigned char> mem(mss::Network<1>::bytesNeeded(cap));
        mss::Network<1> net;
        net.init(mem.data(), mem.size(), cap);
        const float x0 = 0.f;
        for (int i = 0; i < n; ++i)
            net.addMass(1.f, &x0);
        const int anchor = net.addMass(0.f, &x0);
        auto link = [&](int a, int b) { net.addLink(a, b, c.k, c.d, 0.f, 0.f); };
        auto chain = [&](int count, auto index) { // MSSString's group 1, fixed ends
            link(anchor, index(0));
            for (int i = 0; i + 1 < count; ++i)
                link(index(i), index(i + 1));
            link(index(count - 1), anchor);
        };
        for (int j = 0; j < h; ++j)
            chain(w, [=](int i) { return j * w + i; });
        if (sc.membrane)
            for (int i = 0; i < w; ++i)
                chain(h, [=](int j) { return j * w + i; });
        net.addInBinding({ mss::InKind::Force, 0, 0, sc.exJ() * w + sc.exI(), 1.f });
        net.addOutBinding({ mss::OutKind::Pos, 0, 0, sc.pkJ() * w + sc.pkI(), 1.f });
        bool ok;
        times.push_back(bench::timeBlocks(samples, [&](int pos, int len) {
            return networkBlock(net, input.data() + pos, r.out.data() + pos, len);
        }, ok));
        if (!ok)
            std::fprintf(stderr, "mss_regular_driver: warning: non-finite network state\n");
    }
    r.seconds = bench::median(times);
    r.out.resize(size_t(samples));
    return r;
}

void report(const char* name, const Scene& sc, double seconds, int samples) {
    double ns = seconds / (double(sc.masses()) * samples) * 1e9;
    double share = seconds / (double(samples) / kRate);
    std::printf("%-16s %.6f %.4f %.5f\n", name, seconds, ns, share);
}

} // namespace

int main(int argc, char** argv) {
    Scene sc;
    int arg = 1;
    if (argc >= 5 && !std::strcmp(argv[1], "string")) {
        sc.w = std::atoi(argv[2]);
        arg = 3;
    } else if (argc >= 6 && !std::strcmp(argv[1], "membrane")) {
        sc.membrane = true;
        sc.w = std::atoi(argv[2]);
        sc.h = std::atoi(argv[3]);
        arg = 4;
    } else {
        std::fprintf(stderr, "usage: mss_regular_driver string N SAMPLES REPS [IN.wav [OUT.wav]]\n"
                             "       mss_regular_driver membrane W H SAMPLES REPS [IN.wav [OUT.wav]]\n");
        return 2;
    }
    const int samples = std::atoi(argv[arg]);
    const int reps = std::atoi(argv[arg + 1]);
    const char* inPath = argc > arg + 2 ? argv[arg + 2] : nullptr;
    const char* outPath = argc > arg + 3 ? argv[arg + 3] : nullptr;
    if (sc.w < 2 || sc.h < 1 || samples < 1 || reps < 1) {
        std::fprintf(stderr, "mss_regular_driver: sizes, SAMPLES and REPS must be positive (N >= 2)\n");
        return 2;
    }
    bench::flushDenormals(); // as scsynth
    std::vector<float> input;
    if (inPath) {
        input = bench::readWav(inPath);
        if (input.empty()) {
            std::fprintf(stderr, "mss_regular_driver: cannot read float32 WAV %s\n", inPath);
            return 1;
        }
    } else {
        std::mt19937 rng(1);
        std::uniform_real_distribution<float> u(-1.f, 1.f);
        input.resize(size_t(samples));
        for (float& v : input)
            v = u(rng);
    }
    input.resize(size_t(samples) + kBlock, 0.f);

    const StepCoeffs step { 0.1f, 0.001f, 0.f, 0.f };
    // Hz mode's coefficients for this structure: every damping term in use
    Axis axes[2];
    axes[0].n = sc.w;
    axes[1].n = sc.h;
    std::vector<char> tm(Tuner::bytesNeeded(axes, sc.membrane ? 2 : 1));
    Tuner tuner;
    tuner.init(tm.data(), tm.size(), axes, sc.membrane ? 2 : 1, kRate);
    StepCoeffs hz = tuner.coeffs(sc.membrane ? 100.0 : 55.0, 2.0, 0.5);

    Result best;
    bool haveBest = false;
    Isa bestRun = Isa::Sse2;
    for (Isa isa : { Isa::Sse2, Isa::Avx2, Isa::Avx512 }) {
        if (!isaSupported(isa))
            continue;
        Result r = runRegular(sc, isa, step, input, samples, reps);
        report((std::string("regular-") + isaName(isa)).c_str(), sc, r.seconds, samples);
        Result rh = runRegular(sc, isa, hz, input, samples, reps);
        report((std::string("regular-hz-") + isaName(isa)).c_str(), sc, rh.seconds, samples);
        if (isa == bestIsa() || !haveBest) {
            best = r;
            haveBest = true;
            bestRun = isa;
        }
    }
    Result amp = runRegular(sc, bestRun, step, input, samples, reps, true);
    report((std::string("regular-amp-") + isaName(bestRun)).c_str(), sc, amp.seconds, samples);
    if (amp.out != best.out)
        std::fprintf(stderr, "mss_regular_driver: the amplitude's sums changed the output\n");
    Result net = runNetwork(sc, step, input, samples, reps);
    report("network", sc, net.seconds, samples);
    double diff = 0.0, peak = 0.0;
    for (int s = 0; s < samples; ++s) {
        diff = std::max(diff, double(std::fabs(best.out[size_t(s)] - net.out[size_t(s)])));
        peak = std::max(peak, double(std::fabs(net.out[size_t(s)])));
    }
    std::printf("agreement max_abs_diff %.9g peak %.9g\n", diff, peak);
    if (outPath && !bench::writeWav(outPath, best.out, int(kRate))) {
        std::fprintf(stderr, "mss_regular_driver: cannot write %s\n", outPath);
        return 1;
    }
    return 0;
}
