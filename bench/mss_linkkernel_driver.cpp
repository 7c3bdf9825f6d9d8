// Start-up-free benchmark driver for the linear links' two-pass kernel (issue 16,
// plugins/engine/mss_linkkernel.hpp) against today's one-link-at-a-time loop, on the same
// generic mss::Network<Dim, float> scenes, side by side in one run, stepped in 64-sample
// blocks as scsynth does (pmpd's step, audio order), CPU clock, denormals flushed.
//
//   mss_linkkernel_driver [SECONDS_OF_WORK_PER_CASE] [REPS]     (defaults 0.3, 5)
//
// Scenes: 2D meshes W x W (links to the right and lower neighbours, rest length 1, the
// four corners fixed), 3D lattices N^3 (links along +x, +y, +z, the 8 corners fixed), a
// random 2D network of 1000 masses with 3000 links between random pairs. K = 0.1,
// D = 0.001, masses 1, a random start of +-0.1 around the grid. Each kernel steps the
// same scene; the driver checks their final states are bit-identical.
// For each scene and kernel it prints ns per mass per sample and per link per sample,
// and the split of the two-pass kernel's time: pass 1 (link forces, timed alone on the
// same arrays), pass 2 (accumulation: the rest of the link time) and the masses'
// update (a network with the same masses and no links).
// Build (with the plugin's flags, as bench/bench_common.sh compile_driver does):
//   g++ -O3 -DNDEBUG -std=c++17 -ffp-contract=off -fno-math-errno -I plugins/engine bench/mss_linkkernel_driver.cpp
#include "bench_driver.hpp"
#include "mss_network.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace {

using mss::linkkernel::Kernel;

struct SceneSpec {
    std::string name;
    int dim;
    int n; // grid side, or masses of the random network
    bool random;
};

struct Link {
    int a, b;
};

struct Geometry {
    std::vector<float> x; // dim per mass
    std::vector<bool> fixed;
    std::vector<Link> links;
    int masses = 0;
};

Geometry makeGeometry(const SceneSpec& s) {
    Geometry g;
    std::mt19937 rng(12345);
    std::uniform_real_distribution<float> jitter(-0.1f, 0.1f);
    if (s.random) {
        std::uniform_real_distribution<float> pos(0.f, 30.f);
        g.masses = s.n;
        for (int m = 0; m < s.n; ++m) {
            g.x.push_back(pos(rng));
            g.x.push_back(pos(rng));
            g.fixed.push_back(m % 50 == 0);
        }
        std::uniform_int_distribution<int> any(0, s.n - 1);
        while (int(g.links.size()) < 3 * s.n) {
            int a = any(rng), b = any(rng);
            if (a != b)
                g.links.push_back({ a, b });
        }
        return g;
    }
    const int n = s.n, nz = s.dim == 3 ? n : 1;
    auto id = [&](int i, int j, int k) { return (k * n + j) * n + i; };
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                g.x.push_back(float(i) + jitter(rng));
                g.x.push_back(float(j) + jitter(rng));
                if (s.dim == 3)
                    g.x.push_back(float(k) + jitter(rng));
                bool corner = (i == 0 || i == n - 1) && (j == 0 || j == n - 1) && (s.dim == 2 || k == 0 || k == n - 1);
                g.fixed.push_back(corner);
            }
    g.masses = n * n * nz;
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                if (i + 1 < n)
                    g.links.push_back({ id(i, j, k), id(i + 1, j, k) });
                if (j + 1 < n)
                    g.links.push_back({ id(i, j, k), id(i, j + 1, k) });
                if (s.dim == 3 && k + 1 < n)
                    g.links.push_back({ id(i, j, k), id(i, j, k + 1) });
            }
    return g;
}

template <int Dim> struct Net {
    std::vector<char> memory;
    mss::Network<Dim, float> net;
    Net(const Geometry& g, Kernel kernel, bool withLinks) {
        mss::Capacity cap;
        cap.masses = g.masses;
        cap.links = int(g.links.size());
        memory.resize(mss::Network<Dim, float>::bytesNeeded(cap));
        if (!net.init(memory.data(), memory.size(), cap))
            std::abort();
        net.setLinkKernel(kernel);
        for (int m = 0; m < g.masses; ++m)
            net.addMass(g.fixed[m] ? 0.f : 1.f, &g.x[std::size_t(m) * Dim]);
        if (withLinks)
            for (const Link& l : g.links)
                net.addLink(l.a, l.b, 0.1f, 0.001f, 1.f, net.currentLength(l.a, l.b));
    }
};

template <int Dim> double timeSteps(mss::Network<Dim, float>& net, int samples, int reps) {
    static const float kZero = 0.f;
    mss::Signal silence { &kZero, 0 };
    std::vector<double> t;
    for (int r = 0; r < reps; ++r) {
        bool ok;
        t.push_back(bench::timeBlocks(
            samples,
            [&](int, int len) {
                net.process(&silence, nullptr, 0, nullptr, 0, len, 1);
                return true;
            },
            ok));
    }
    return bench::median(t);
}

// Pass 1 alone, on a copy of the network's arrays, `samples` times.
template <int Dim> double timePass1(const mss::Network<Dim, float>& net, Kernel k, int samples, int reps) {
    const int nl = net.numLinks(), nm = net.numMasses();
    std::vector<std::int32_t> a(nl), b(nl);
    std::vector<float> K(nl), D(nl), L0(nl), lPrev(nl), x[Dim], v[Dim], sa[Dim], sb[Dim];
    for (int i = 0; i < nl; ++i) {
        a[i] = net.linkA(i);
        b[i] = net.linkB(i);
        K[i] = net.linkK(i);
        D[i] = net.linkD(i);
        L0[i] = net.linkRest(i);
        lPrev[i] = net.currentLength(a[i], b[i]);
    }
    mss::linkkernel::PassArgs<Dim, float> p;
    p.n = nl;
    p.a = a.data();
    p.b = b.data();
    for (int c = 0; c < Dim; ++c) {
        x[c].resize(nm);
        v[c].resize(nm);
        for (int m = 0; m < nm; ++m) {
            x[c][m] = net.position(c, m);
            v[c][m] = net.velocity(c, m);
        }
        sa[c].resize(nl);
        sb[c].resize(nl);
        p.x[c] = x[c].data();
        p.v[c] = v[c].data();
        p.shareA[c] = sa[c].data();
        p.shareB[c] = sb[c].data();
    }
    p.K = K.data();
    p.D = D.data();
    p.L0 = L0.data();
    p.lPrev = lPrev.data();
    std::vector<double> t;
    for (int r = 0; r < reps; ++r) {
        double t0 = bench::cpuSeconds();
        for (int s = 0; s < samples; ++s)
            mss::linkkernel::linkPass<Dim, float, false>(k, p);
        t.push_back(bench::cpuSeconds() - t0);
    }
    return bench::median(t);
}

template <int Dim> bool sameState(const mss::Network<Dim, float>& p, const mss::Network<Dim, float>& q) {
    for (int c = 0; c < Dim; ++c)
        for (int m = 0; m < p.numMasses(); ++m) {
            float u[2] = { p.position(c, m), p.velocity(c, m) }, w[2] = { q.position(c, m), q.velocity(c, m) };
            if (std::memcmp(u, w, sizeof u))
                return false;
        }
    return true;
}

const char* kernelName(Kernel k) { return k == Kernel::Scalar ? "scalar" : k == Kernel::Avx2 ? "avx2" : "sse2"; }

template <int Dim> void runScene(const SceneSpec& s, double work, int reps) {
    Geometry g = makeGeometry(s);
    const int nm = g.masses, nl = int(g.links.size());
    // samples so that one timing is about `work` seconds at ~5 ns per mass per sample
    int samples = int(work / (5e-9 * (nm + nl)));
    samples = std::max(bench::kBlock, samples / bench::kBlock * bench::kBlock);
    std::vector<Kernel> kernels = { Kernel::Scalar, Kernel::Sse2 };
    if (mss::linkkernel::supported(Kernel::Avx2))
        kernels.push_back(Kernel::Avx2);
    auto perSample = [&](double t) { return 1e9 * t / double(samples); };

    Net<Dim> bare(g, Kernel::Sse2, false);
    timeSteps(bare.net, samples / 4, 1); // warm-up
    const double tMasses = perSample(timeSteps(bare.net, samples, reps));

    std::vector<std::unique_ptr<Net<Dim>>> nets;
    double tScalar = 0;
    for (Kernel k : kernels) {
        nets.emplace_back(new Net<Dim>(g, k, true));
        Net<Dim>& n = *nets.back();
        timeSteps(n.net, samples / 4, 1); // warm-up, and builds the incidence list
        const double t = perSample(timeSteps(n.net, samples, reps));
        if (k == Kernel::Scalar)
            tScalar = t;
        const bool same = sameState(nets.front()->net, n.net);
        std::printf("| %s | %d | %d | %s | %.2f | %.2f | %.2fx | %s |", s.name.c_str(), nm, nl, kernelName(k), t / nm,
                    t / nl, tScalar / t, same ? "yes" : "NO");
        if (k == Kernel::Scalar) {
            std::printf(" links %.0f%%, masses %.0f%% |\n", 100 * (t - tMasses) / t, 100 * tMasses / t);
        } else {
            const double tPass1 = perSample(timePass1(n.net, k, samples, reps));
            const double tPass2 = t - tMasses - tPass1;
            std::printf(" pass 1 %.0f%%, pass 2 %.0f%%, masses %.0f%% |\n", 100 * tPass1 / t, 100 * tPass2 / t,
                        100 * tMasses / t);
        }
        std::fflush(stdout);
    }
}

} // namespace

int main(int argc, char** argv) {
    const double work = argc > 1 ? std::atof(argv[1]) : 0.3;
    const int reps = argc > 2 ? std::atoi(argv[2]) : 5;
    bench::flushDenormals();
    std::printf("| scene | masses | links | kernel | ns/mass/sample | ns/link/sample | vs scalar | same state | "
                "time split |\n|---|---|---|---|---|---|---|---|---|\n");
    const SceneSpec scenes[] = {
        { "2D mesh 16x16", 2, 16, false }, { "2D mesh 32x32", 2, 32, false }, { "2D mesh 64x64", 2, 64, false },
        { "3D lattice 8^3", 3, 8, false }, { "3D lattice 16^3", 3, 16, false },
        { "2D random 1000x3", 2, 1000, true },
    };
    for (const SceneSpec& s : scenes) {
        if (s.dim == 2)
            runScene<2>(s, work, reps);
        else
            runScene<3>(s, work, reps);
    }
    return 0;
}
