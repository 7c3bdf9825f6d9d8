// Start-up-free benchmark driver: the benchmark string built directly as an
// mss::Network<1> (the same engine code the MSS1D UGen runs), stepped in blocks of 64
// samples as scsynth does, timed with the process CPU clock.
//
//   mss_string_driver N SAMPLES REPS [IN.wav [OUT.wav]]
//
// The string: mass 0 fixed, masses 1..N mobile (M = 1), mass N+1 fixed, links between
// neighbours (K = 0.1, D = 0.001), inForce on mass max(1, N/3) from inlet 0, outPos of
// mass (N+1)/2 on outlet 0 -- the same scene bench/bench_network.py renders with
// bin/mss-pmpd and with Pd's pmpd~. The input is the float32 mono IN.wav (else
// seeded uniform noise in [-1, 1)); OUT.wav (optional) gets the output of the last
// repetition, so it can be compared with the bin/mss-pmpd render (should be identical).
//
// Prints one line per repetition, "rep K cpu_s S ns_per_mass_sample X", then
// "median cpu_s S ns_per_mass_sample X". Denormals are flushed as in scsynth
// (set MSS_DRIVER_NO_FTZ=1 to keep them). Build (bench/run_bench.sh does this):
//   g++ -O3 -DNDEBUG -std=c++17 -ffp-contract=off -I plugins/engine bench/mss_string_driver.cpp
#include "bench_driver.hpp"
#include "mss_network.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

namespace {

using bench::kBlock;

struct String {
    std::vector<unsigned char> memory;
    mss::Network<1> net;

    explicit String(int n) {
        mss::Capacity cap;
        cap.masses = n + 2;
        cap.links = n + 1;
        cap.inBindings = 1;
        cap.outBindings = 1;
        memory.resize(mss::Network<1>::bytesNeeded(cap));
        if (!net.init(memory.data(), memory.size(), cap)) {
            std::fprintf(stderr, "mss_string_driver: network init failed\n");
            std::exit(1);
        }
        const float x0 = 0.f;
        net.addMass(0.f, &x0);
        for (int i = 1; i <= n; ++i)
            net.addMass(1.f, &x0);
        net.addMass(0.f, &x0);
        for (int i = 0; i <= n; ++i)
            net.addLink(i, i + 1, 0.1f, 0.001f, 0.f, net.currentLength(i, i + 1));
        net.addInBinding({ mss::InKind::Force, 0, 0, std::max(1, n / 3), 1.f });
        net.addOutBinding({ mss::OutKind::Pos, 0, 0, (n + 1) / 2, 1.f });
    }
};

// One control block, as MSSUnit<1>::run does it (process, then the divergence check).
// Not inlined into main, so the engine loops are compiled in a context like the UGen's
// (inlined into a big main, gcc spilled the array pointers and ran ~40% slower).
__attribute__((noinline)) bool runBlock(mss::Network<1>& net, const float* input, float* output, int len) {
    mss::Signal in { input, 1 };
    net.process(&in, nullptr, 0, &output, 1, len, 1);
    return net.isFinite();
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 4) {
        std::fprintf(stderr, "usage: mss_string_driver N SAMPLES REPS [IN.wav [OUT.wav]]\n");
        return 2;
    }
    const int n = std::atoi(argv[1]);
    const int samples = std::atoi(argv[2]);
    const int reps = std::atoi(argv[3]);
    if (n < 1 || samples < 1 || reps < 1) {
        std::fprintf(stderr, "mss_string_driver: N, SAMPLES and REPS must be positive\n");
        return 2;
    }
    // scsynth runs its UGens with denormals flushed (FTZ/DAZ); so does this driver,
    // which makes its output bit-identical to the bin/mss-pmpd render.
    if (!std::getenv("MSS_DRIVER_NO_FTZ"))
        bench::flushDenormals();
    std::vector<float> input;
    if (argc > 4) {
        input = bench::readWav(argv[4]);
        if (input.empty()) {
            std::fprintf(stderr, "mss_string_driver: cannot read float32 WAV %s\n", argv[4]);
            return 1;
        }
    }
    input.resize(size_t(samples), 0.f); // a short file is padded with silence, as in NRT
    if (argc <= 4) {
        std::mt19937 rng(1);
        std::uniform_real_distribution<float> u(-1.f, 1.f);
        for (float& v : input)
            v = u(rng);
    }
    std::vector<float> output(size_t(samples) + kBlock);
    std::vector<double> times;
    for (int r = 0; r < reps; ++r) {
        String s(n); // fresh state every repetition, so each one does the same work
        bool ok;
        double t = bench::timeBlocks(samples, [&](int pos, int len) {
            return runBlock(s.net, input.data() + pos, output.data() + pos, len);
        }, ok);
        if (!ok)
            std::fprintf(stderr, "mss_string_driver: warning: non-finite state\n");
        times.push_back(t);
        std::printf("rep %d cpu_s %.6f ns_per_mass_sample %.4f\n", r, t, t / (double(n) * samples) * 1e9);
    }
    double med = bench::median(times);
    std::printf("median cpu_s %.6f ns_per_mass_sample %.4f\n", med, med / (double(n) * samples) * 1e9);
    if (argc > 5) {
        output.resize(size_t(samples));
        if (!bench::writeWav(argv[5], output, 48000)) {
            std::fprintf(stderr, "mss_string_driver: cannot write %s\n", argv[5]);
            return 1;
        }
    }
    return 0;
}
