// Start-up-free benchmark driver for MSSScan: the benchmark ring of bench/bench_scan.py
// (N masses, K = 0.01 per update, no damping, starting from sin(x) + 0.3 sin(3x), 750
// updates a second, one scanner forward at 220 Hz) run by the engine the UGen runs
// (plugins/engine/mss_scan.hpp), in blocks of 64 samples as scsynth does, timed with the
// process CPU clock, with denormals flushed as in scsynth.
//
//   mss_scan_driver N SAMPLES REPS linear|cubic
//
// Prints "rep K cpu_s S ns_per_sample X" per repetition, then the median line.
#include "bench_driver.hpp"
#include "mss_scan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace {

// The ring as a model Buffer (layout: plugins/engine/mss_model_format.hpp).
std::vector<float> ring(int n) {
    using namespace mss::format;
    std::vector<float> b(kHeaderSize, 0.f);
    b[HMagic] = kMagic;
    b[HVersion] = float(kVersion);
    b[HDim] = 1;
    b[HMasses] = float(n);
    b[HLinks] = float(n);
    b[HOutlets] = 1;
    for (float v : { -1e6f, -1e6f, -1e6f, 1e6f, 1e6f, 1e6f })
        b.push_back(v);
    for (int i = 0; i < n; ++i) {
        double x = 2 * M_PI * i / n;
        for (float v : { 1.f, float(std::sin(x) + 0.3 * std::sin(3 * x)), 0.f, 0.f, 0.f, 0.f }) // M, x, v, f, DEnv, DEnvOffset
            b.push_back(v);
    }
    for (int i = 0; i < n; ++i)
        for (float v : { float(i), float((i + 1) % n), 0.01f, 0.f, 0.f, 0.f })
            b.push_back(v);
    return b;
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 5) {
        std::fprintf(stderr, "usage: mss_scan_driver N SAMPLES REPS linear|cubic\n");
        return 2;
    }
    const int n = std::atoi(argv[1]), samples = std::atoi(argv[2]), reps = std::atoi(argv[3]);
    const bool cubic = std::strcmp(argv[4], "cubic") == 0;
    bench::flushDenormals();
    std::vector<float> model = ring(n);
    mss::scan::ScannerSpec spec;
    mss::scan::Config c;
    c.counts.masses = c.counts.links = n;
    c.interp = cubic ? mss::scan::Interp::Cubic : mss::scan::Interp::Linear;
    c.numScanners = 1;
    c.scanners = &spec;
    mss::Error err;
    if (!mss::scan::Scanner::check(c, err)) {
        std::fprintf(stderr, "%s\n", err.text());
        return 1;
    }
    std::vector<char> memory(mss::scan::Scanner::bytesNeeded(c));
    std::vector<double> times;
    std::vector<float> out(64);
    double sum = 0;
    const float rate = 750.f, freq = 220.f, zero = 0.f, one = 1.f, half = 0.5f;
    for (int r = 0; r < reps; ++r) {
        mss::scan::Scanner scan;
        if (!scan.init(memory.data(), memory.size(), c) || !scan.load(model.data(), long(model.size()), err)) {
            std::fprintf(stderr, "load failed: %s\n", err.text());
            return 1;
        }
        mss::scan::Inputs in;
        in.updateRate = { &rate, 0 };
        in.trig = in.exciteAmp = in.force = in.damp = in.centre = { &zero, 0 };
        in.excitePos = in.exciteWidth = in.forcePos = in.forceWidth = { &half, 0 };
        in.stiff = in.mass = { &one, 0 };
        mss::Signal f { &freq, 0 };
        in.scan = &f;
        float* o = out.data();
        double t0 = bench::cpuSeconds();
        for (int s = 0; s < samples; s += 64) {
            scan.process(in, &o, std::min(64, samples - s), 48000.0);
            sum += out[0];
        }
        double t = bench::cpuSeconds() - t0;
        times.push_back(t);
        std::printf("rep %d cpu_s %.6f ns_per_sample %.3f\n", r, t, t / samples * 1e9);
    }
    double m = bench::median(times);
    std::printf("median cpu_s %.6f ns_per_sample %.3f (checksum %g)\n", m, m / samples * 1e9, sum);
    return 0;
}
