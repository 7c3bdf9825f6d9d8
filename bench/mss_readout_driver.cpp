// Start-up-free benchmark of readout (mss_readout.hpp): what reading out 200 elements
// costs next to the model alone, stepped in 64-sample blocks as the UGen does
// (Readout::process: the readout observes the network's one stepping loop; slots written at
// the end of each block), process CPU clock,
// denormals flushed, variants interleaved, median of REPS.
//
//   mss_readout_driver SAMPLES REPS
//
// Scenes (2D, 200 mobile masses):
//   lattice   a 20 x 10 grid, links between neighbours (370), a noise force on mass 0,
//             stepped every sample (.ar); one output binding (mass 105, x)
//   alltoall  200 masses all linked to all (19900 links), stepped once per 64 samples
//             (.kr: the emergence instrument's model)
// Variants (each adds to the model):
//   model       the network alone (Network::process; no readout)
//   speeds      200 speeds as outputs (per sample)
//   slots       200 x and 200 y positions into the slots only (per block)
//   forces      200 force norms as outputs (the velocity copy per sample)
//   stats       mean and std of the speeds, kinetic energy, a test and its count (per sample)
//   everything  speeds + slots + stats + 200 link elongations as outputs
// Prints "SCENE VARIANT median_cpu_s ns_per_sample extra_ns_per_element_sample ratio".
// Build (bench/run_bench_readout.sh does this, with the plugin's flags):
//   g++ -O3 -DNDEBUG -std=c++17 -ffp-contract=off -fno-math-errno -I plugins/engine bench/mss_readout_driver.cpp
#include "bench_driver.hpp"
#include "mss_readout.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

namespace {

constexpr int kBlock = 64;
constexpr int kN = 200;

// Readout records (layout in mss_readout.hpp).
struct Section {
    std::vector<float> d;
    void record(int type, std::vector<float> p) {
        d.push_back(float(type));
        d.push_back(float(p.size() + 2));
        d.insert(d.end(), p.begin(), p.end());
    }
    void selection(int kind, int n) {
        std::vector<float> p { float(kind), float(n) };
        for (int i = 0; i < n; ++i)
            p.push_back(float(i));
        record(1, p);
    }
    void probe(int sel, mss::Quantity q, float axis, float outlet, bool slots) {
        record(2, { float(sel), float(int(q)), axis, outlet, 1, 0, 0, 0, slots ? 1.f : 0.f });
    }
    void stat(int sel, mss::Quantity q, mss::StatKind st, float outlet, float test = -1) {
        record(3, { float(sel), float(int(q)), 3, outlet, 1, 0, 0, 0, float(int(st)), test, 0 });
    }
};

struct Scene {
    std::string name;
    bool lattice;
    int links;
};

// One run: builds the scene, then steps it for `samples` samples; returns CPU seconds.
double run(const Scene& sc, const std::string& variant, int samples, float& sink) {
    mss::Capacity cap;
    cap.masses = kN;
    cap.links = sc.links;
    cap.outBindings = 1;
    cap.inBindings = 1;
    std::vector<char> mem(mss::Network<2>::bytesNeeded(cap));
    mss::Network<2> net;
    net.init(mem.data(), mem.size(), cap);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.f, 1.f);
    for (int i = 0; i < kN; ++i) {
        float x[2] = { sc.lattice ? float(i % 20) : 3.f * u(rng), sc.lattice ? float(i / 20) : 3.f * u(rng) };
        net.addMass(1.f, x);
    }
    if (sc.lattice) {
        for (int i = 0; i < kN; ++i) {
            if (i % 20 < 19)
                net.addLink(i, i + 1, 0.1f, 0.001f, 1.f, 1.f);
            if (i + 20 < kN)
                net.addLink(i, i + 20, 0.1f, 0.001f, 1.f, 1.f);
        }
    } else {
        for (int a = 0; a < kN; ++a)
            for (int b = a + 1; b < kN; ++b)
                net.addLink(a, b, 1e-5f, 1e-5f, 2.f, net.currentLength(a, b));
    }
    net.addInBinding({ mss::InKind::Force, 0, 0, 0, 0.01f });
    net.addOutBinding({ mss::OutKind::Pos, 0, 0, 105, 1.f });

    Section s;
    s.selection(0, kN); // 0: all masses
    s.selection(1, kN); // 1: the first 200 links
    int outlets = 1;
    const bool all = variant == "everything";
    if (variant == "speeds" || all) {
        s.probe(0, mss::Quantity::Vel, 3, float(outlets), false);
        outlets += kN;
    }
    if (variant == "slots" || all) {
        s.probe(0, mss::Quantity::Pos, 0, -1, true);
        s.probe(0, mss::Quantity::Pos, 1, -1, true);
    }
    if (variant == "forces") {
        s.probe(0, mss::Quantity::Force, 3, float(outlets), false);
        outlets += kN;
    }
    if (variant == "stats" || all) {
        s.stat(0, mss::Quantity::Vel, mss::StatKind::Mean, float(outlets++));
        s.stat(0, mss::Quantity::Vel, mss::StatKind::Std, float(outlets++));
        s.stat(0, mss::Quantity::Kinetic, mss::StatKind::Sum, float(outlets++));
        s.record(4, { 0, 0, 1, float(int(mss::Quantity::Vel)), 3, 0, 0.001f, 0, 0, 0 }); // speed >= 0.001
        s.stat(0, mss::Quantity::Pos, mss::StatKind::Count, float(outlets++), 0);
    }
    if (all) {
        s.probe(1, mss::Quantity::Elong, 0, float(outlets), false);
        outlets += kN;
    }

    mss::Error err;
    mss::readout::Counts counts;
    mss::Capacity model = cap;
    model.masses = net.numMasses();
    model.links = net.numLinks();
    if (!mss::Readout<2>::measure(s.d.data(), int(s.d.size()), model, outlets, counts, err, {})) {
        std::fprintf(stderr, "%s %s: %s\n", sc.name.c_str(), variant.c_str(), err.text());
        std::exit(1);
    }
    std::vector<char> rmem(mss::Readout<2>::bytesNeeded(counts, kN));
    mss::Readout<2> ro;
    ro.init(rmem.data(), rmem.size(), counts, kN);
    if (!ro.check(s.d.data(), int(s.d.size()), model, outlets, counts, err)) {
        std::fprintf(stderr, "%s %s: %s\n", sc.name.c_str(), variant.c_str(), err.text());
        std::exit(1);
    }
    ro.load(s.d.data(), int(s.d.size()), counts, net);
    std::vector<float> slots(std::size_t(ro.numSlots()) + 1);

    std::vector<float> noise(kBlock), outBuf(std::size_t(outlets) * kBlock);
    std::vector<float*> outs(static_cast<std::size_t>(outlets));
    for (int o = 0; o < outlets; ++o)
        outs[std::size_t(o)] = outBuf.data() + std::size_t(o) * kBlock;
    mss::Signal in { noise.data(), 1 };
    const int perBlock = sc.lattice ? kBlock : 1; // .kr: one step per block
    const int blocks = samples / kBlock;
    double t0 = bench::cpuSeconds();
    for (int b = 0; b < blocks; ++b) {
        for (int k = 0; k < kBlock; ++k)
            noise[std::size_t(k)] = u(rng);
        if (variant == "model")
            net.process(&in, nullptr, 0, outs.data(), outlets, perBlock, 1);
        else {
            ro.process(net, &in, nullptr, 0, outs.data(), outlets, perBlock, 1);
            ro.writeSlots(net, slots.data(), ro.numSlots());
        }
        sink += outBuf[std::size_t(b % outlets) * kBlock] + (slots.empty() ? 0.f : slots[0]);
        if (!net.isFinite()) {
            std::fprintf(stderr, "diverged\n");
            std::exit(1);
        }
    }
    return bench::cpuSeconds() - t0;
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: mss_readout_driver SAMPLES REPS\n");
        return 2;
    }
    bench::flushDenormals();
    const int samples = std::atoi(argv[1]), reps = std::atoi(argv[2]);
    const std::vector<Scene> scenes = { { "lattice", true, 2 * kN }, { "alltoall", false, kN * (kN - 1) / 2 } };
    const std::vector<std::string> variants = { "model", "speeds", "slots", "forces", "stats", "everything" };
    float sink = 0.f;
    for (const Scene& sc : scenes) {
        std::vector<std::vector<double>> t(variants.size());
        for (int r = 0; r < reps; ++r) // interleaved, order rotating
            for (std::size_t k = 0; k < variants.size(); ++k) {
                std::size_t v = (k + std::size_t(r)) % variants.size();
                t[v].push_back(run(sc, variants[v], samples, sink));
            }
        std::vector<double> med;
        for (auto& v : t)
            med.push_back(bench::median(v));
        for (std::size_t v = 0; v < variants.size(); ++v)
            std::printf("%s %s %.4f %.1f %.3f %.3f\n", sc.name.c_str(), variants[v].c_str(), med[v],
                        1e9 * med[v] / samples, 1e9 * (med[v] - med[0]) / (double(samples) * kN), med[v] / med[0]);
    }
    std::fprintf(stderr, "(checksum %g)\n", double(sink));
    return 0;
}
