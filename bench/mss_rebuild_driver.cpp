// What a structure edit costs on the real-time thread with the two-pass link kernels on
// (issue 16 item 2): the incidence rebuild (Network::buildIncidence / buildNLIncidence,
// a counting sort over the links plus the slices, done at the first step after a change)
// against one step of the same network and against a 64-sample block's real-time budget
// at 48 kHz (1333 us); and what the edits cost: addLink (joins the lists' tail), delMass
// (the command, the step after it, which rebuilds the lists, and the steps after that,
// while the slices are rebuilt a budget per step).
//
//   mss_rebuild_driver [REPS]   (default 15; the least time of REPS is kept)
//
// Scenes: a 3D lattice 32^3 (32,768 masses, 95,232 links), a random 2D network of 32,768
// masses with 100,000 links between random pairs, the same in NLlinks (Pow 1), and a 2D
// mesh 64 x 64 (4,096 masses, 8,064 links), in float.
// Build: g++ -O3 -DNDEBUG -std=c++17 -ffp-contract=off -fno-math-errno -I plugins/engine bench/mss_rebuild_driver.cpp
#include "bench_driver.hpp"
#include "mss_network.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace {

using Net2 = mss::Network<2, float>;
using Net3 = mss::Network<3, float>;

template <class Net> struct Owned {
    std::vector<char> mem;
    Net net;
    explicit Owned(const mss::Capacity& cap) : mem(Net::bytesNeeded(cap)) {
        if (!net.init(mem.data(), mem.size(), cap)) {
            std::fprintf(stderr, "init failed\n");
            std::exit(1);
        }
    }
};

struct Links {
    std::vector<std::pair<int, int>> ab;
    int masses = 0;
};

Links lattice3(int n) {
    Links l;
    l.masses = n * n * n;
    auto id = [n](int i, int j, int k) { return (k * n + j) * n + i; };
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                if (i + 1 < n)
                    l.ab.push_back({ id(i, j, k), id(i + 1, j, k) });
                if (j + 1 < n)
                    l.ab.push_back({ id(i, j, k), id(i, j + 1, k) });
                if (k + 1 < n)
                    l.ab.push_back({ id(i, j, k), id(i, j, k + 1) });
            }
    return l;
}

Links mesh2(int w) {
    Links l;
    l.masses = w * w;
    for (int j = 0; j < w; ++j)
        for (int i = 0; i < w; ++i) {
            if (i + 1 < w)
                l.ab.push_back({ j * w + i, j * w + i + 1 });
            if (j + 1 < w)
                l.ab.push_back({ j * w + i, (j + 1) * w + i });
        }
    return l;
}

Links random2(int masses, int links) {
    Links l;
    l.masses = masses;
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> any(0, masses - 1);
    while (int(l.ab.size()) < links) {
        int a = any(rng), b = any(rng);
        if (a != b)
            l.ab.push_back({ a, b });
    }
    return l;
}

template <int Dim> void build(mss::Network<Dim, float>& net, const Links& l, bool nl) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> pos(0.f, 30.f);
    for (int m = 0; m < l.masses; ++m) {
        float x[3] = { pos(rng), pos(rng), pos(rng) };
        net.addMass(m % 50 == 0 ? 0.f : 1.f, x);
    }
    for (auto [a, b] : l.ab) {
        if (nl)
            net.addNLLink(a, b, 0.01f, 0.001f, 1.f, 1.f, mss::kDefaultMin, mss::kDefaultMax, net.currentLength(a, b));
        else
            net.addLink(a, b, 0.01f, 0.001f, 1.f, net.currentLength(a, b));
    }
}

template <class F> double least(int reps, F f) {
    double best = 1e30;
    for (int r = 0; r < reps; ++r) {
        double t0 = bench::cpuSeconds();
        f();
        best = std::min(best, bench::cpuSeconds() - t0);
    }
    return best;
}

constexpr double kBlockBudgetUs = 64.0 / 48000.0 * 1e6; // 1333 us

template <int Dim> void scene(const char* name, const Links& l, bool nl, int reps) {
    using Net = mss::Network<Dim, float>;
    mss::Capacity cap;
    cap.masses = l.masses + 16;
    cap.links = nl ? 16 : int(l.ab.size()) + 64;
    cap.nlLinks = nl ? int(l.ab.size()) + 64 : 0;
    auto o = std::make_unique<Owned<Net>>(cap);
    Net& net = o->net;
    build<Dim>(net, l, nl);
    static const float kZero = 0.f;
    mss::Signal silence { &kZero, 0 };
    net.process(&silence, nullptr, 0, nullptr, 0, 1, 1); // builds the incidence once
    const double rebuild = least(reps, [&] {
        net.rebuildIncidence(); // both tiers: the empty one costs its masses' pass
    });
    const double step = least(reps, [&] { net.process(&silence, nullptr, 0, nullptr, 0, 1, 1); });
    // an edit between two blocks and the block after it: addLink (or addNLLink), then a
    // step (the link joins the incidence's tail: no rebuild)
    const double addStep = least(reps, [&] {
        const int a = 1, b = 2;
        if (nl) {
            if (net.numNLLinks() < cap.nlLinks)
                net.addNLLink(a, b, 0.f, 0.f, 1.f, 1.f, mss::kDefaultMin, mss::kDefaultMax, net.currentLength(a, b));
        } else if (net.numLinks() < cap.links) {
            net.addLink(a, b, 0.f, 0.f, 1.f, net.currentLength(a, b));
        }
        net.process(&silence, nullptr, 0, nullptr, 0, 1, 1);
    });
    // pmpd's delMass of a mass in the middle: the command alone (it moves the arrays down),
    // the step after it (the lists rebuilt), and the mean of the 63 steps after that (the
    // slices rebuilt 128 per step, pass 2 on the lists meanwhile)
    double del = 1e30, after = 1e30, rest = 1e30;
    const int masses0 = net.numMasses(), links0 = nl ? net.numNLLinks() : net.numLinks();
    for (int r = 0; r < reps; ++r) {
        double t0 = bench::cpuSeconds();
        net.removeMass(net.numMasses() / 2);
        double t1 = bench::cpuSeconds();
        net.process(&silence, nullptr, 0, nullptr, 0, 1, 1);
        double t2 = bench::cpuSeconds();
        net.process(&silence, nullptr, 0, nullptr, 0, 63, 1);
        double t3 = bench::cpuSeconds();
        del = std::min(del, t1 - t0);
        after = std::min(after, t2 - t1);
        rest = std::min(rest, (t3 - t2) / 63);
    }
    std::printf("| %s | %d | %d | %.1f | %.1f | %.2f | %.1f %% | %.1f | %.1f | %.1f | %.1f |\n", name, masses0, links0,
                rebuild * 1e6, step * 1e6, rebuild / step, 100.0 * rebuild * 1e6 / kBlockBudgetUs,
                (addStep - step) * 1e6, del * 1e6, (after - step) * 1e6, (rest - step) * 1e6);
}

} // namespace

int main(int argc, char** argv) {
    bench::flushDenormals();
    const int reps = argc > 1 ? std::atoi(argv[1]) : 15;
    std::printf("| scene | masses | links | full rebuild (us) | one step (us) | rebuild / step | rebuild / 64-sample "
                "block at 48 kHz | addLink: its step's extra (us) | delMass command (us) | delMass: next step's extra "
                "(us) | the 63 steps after: extra per step (us) |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
    scene<2>("2D mesh 64 x 64", mesh2(64), false, reps);
    scene<3>("3D lattice 32^3", lattice3(32), false, reps);
    scene<2>("random 2D 32k masses, 100k links", random2(32768, 100000), false, reps);
    scene<2>("random 2D 32k masses, 100k NLlinks", random2(32768, 100000), true, reps);
    return 0;
}
