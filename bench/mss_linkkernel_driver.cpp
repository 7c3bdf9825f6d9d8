// Start-up-free benchmark driver for the linear links' two-pass kernel (issue 16,
// plugins/engine/mss_linkkernel.hpp) against today's one-link-at-a-time loop, on the same
// generic mss::Network<Dim, float> scenes, side by side in one run, stepped in 64-sample
// blocks as scsynth does (pmpd's step, audio order), CPU clock, denormals flushed.
//
//   mss_linkkernel_driver [SECONDS_OF_WORK_PER_TIMING [REPS [SCENE_NAME_PART | sweep | masses]]]   (0.3, 5, all)
//
// "masses": the masses alone (no links), 1D string, 2D meshes, 3D lattices, DEnv on none
// and (2D/3D) on every mass, the mass update through Kernel::Scalar (the path before the
// kernels) and through each kernel's instruction set (mss_masskernel.hpp), side by side.
//
// "sweep" (issue 16 item 4): 2D meshes 23^2 .. 181^2 and 3D lattices 8^3 .. 32^3 (529 to
// 32,768 masses), in the builders' grid order and with the masses numbered in a random
// order (the same links in the same order, their ends renumbered), the scalar loop
// against the best kernel with pass 2 from the incidence lists and with pass 2 scattered
// in link order (fused with pass 1), each forced; "(auto)" marks the one Pass2::Auto takes.
//
// Scenes: 2D meshes W x W (links to the right and lower neighbours, rest length 1, the
// four corners fixed), 3D lattices N^3 (links along +x, +y, +z, the 8 corners fixed), a
// random 2D network of 1000 masses with 3000 links between random pairs (3 per mass, 6
// link ends per mass on average), 200 masses in 2D linked all to all (19,900 links, the
// size of examples/emergence.scd, with linear links), and the 2D 32 x 32 mesh with NLlinks
// instead of links (Pow 1.5, the scene, and Pow 1; gates open; the time split
// then gives links and masses for every kernel), and xlinks instead of links on the 32 x 32
// mesh (pmpd's `link`, the Power law, Pow 1.5 and 1; six laws in turn: Power, Pluck,
// Clipped, TLink, Bow, Saturating) and the 16^3 lattice (Power, Pow 1); hinges (pmpd2d)
// next to those xlinks: the 32 x 32 Power mesh with a hinge at every mass that has a left
// and an upper neighbour (961 hinges, K 0.02, D 0.001, the rest angle the starting one),
// and a 2D chain of 1024 masses with Power links and a hinge at each inner mass (its
// figures next to the same chain without hinges; hinges count as links in the per-link
// figures). K = 0.1, D = 0.001, masses 1, a random start of +-0.1 around the grid. Each
// kernel steps the same scene; the driver checks their final states are bit-identical.
// For each scene and kernel it prints ns per mass per sample and per link per sample
// (CPU time; the kernels and a network of the same masses without links are timed
// interleaved, rep after rep, and the least time of each is kept, the one least disturbed
// by other processes on a shared machine), and where the time goes: for the scalar loop
// the links' time per link (total minus the masses alone) and the masses' update per
// mass; for the two-pass kernel pass 1 (link forces) and pass 2 (accumulation) per link,
// each timed alone on copies of the network's arrays, the masses' update per mass and the
// rest per mass (total minus the three: clearing forces, the step's own overhead).
// Build (with the plugin's flags, as bench/bench_common.sh compile_driver does):
//   g++ -O3 -DNDEBUG -std=c++17 -ffp-contract=off -fno-math-errno -I plugins/engine bench/mss_linkkernel_driver.cpp
#include "bench_driver.hpp"
#include "mss_network.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace {

using mss::linkkernel::Kernel;
using mss::linkkernel::Pass2;

struct SceneSpec {
    std::string name;
    int dim;
    int n; // grid side, or masses of the random network
    bool random;
    bool allToAll = false; // with random: every pair linked once
    float k = 0.1f;        // the links' K (199 links per mass need a small one to stay stable)
    float nlPow = 0.f;     // > 0: the links are NLlinks with this Pow (gates open), not linear links
    int xLaw = -1;         // >= 0: the links are xlinks of this law (mss::LawKind; Count: the laws in turn)
    float xPow = 1.f;      // their Pow (Power, TLink)
    bool shuffled = false; // the grid's masses numbered in a random order (the links' order kept)
    bool hinges = false;   // 2D: hinges too (pmpd2d), at every mass with the neighbours the geometry gives
    bool chain = false;    // 2D: a chain of n masses along x (the ends fixed) instead of a mesh
};

struct Link {
    int a, b;
};

struct Geometry {
    std::vector<float> x; // dim per mass
    std::vector<bool> fixed;
    std::vector<Link> links;
    std::vector<std::array<int, 3>> hinges; // a, b (the angle's vertex), c
    int masses = 0;
    float k = 0.1f;
    float nlPow = 0.f;
    int xLaw = -1;
    float xPow = 1.f;
};

Geometry makeGeometry(const SceneSpec& s) {
    Geometry g;
    g.k = s.k;
    g.nlPow = s.nlPow;
    g.xLaw = s.xLaw;
    g.xPow = s.xPow;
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
        if (s.allToAll) {
            for (int a = 0; a < s.n; ++a)
                for (int b = a + 1; b < s.n; ++b)
                    g.links.push_back({ a, b });
            return g;
        }
        std::uniform_int_distribution<int> any(0, s.n - 1);
        while (int(g.links.size()) < 3 * s.n) {
            int a = any(rng), b = any(rng);
            if (a != b)
                g.links.push_back({ a, b });
        }
        return g;
    }
    if (s.dim == 2 && s.chain) { // a 2D chain along x, the ends fixed; hinges at its inner masses
        g.masses = s.n;
        for (int i = 0; i < s.n; ++i) {
            g.x.push_back(float(i) + jitter(rng));
            g.x.push_back(jitter(rng));
            g.fixed.push_back(i == 0 || i == s.n - 1);
            if (i + 1 < s.n)
                g.links.push_back({ i, i + 1 });
            if (s.hinges && i > 0 && i + 1 < s.n)
                g.hinges.push_back({ i - 1, i, i + 1 });
        }
        return g;
    }
    if (s.dim == 1) { // a string, the ends fixed
        g.masses = s.n;
        for (int i = 0; i < s.n; ++i) {
            g.x.push_back(float(i) + jitter(rng));
            g.fixed.push_back(i == 0 || i == s.n - 1);
            if (i + 1 < s.n)
                g.links.push_back({ i, i + 1 });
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
                if (s.dim == 2 && s.hinges && i > 0 && j + 1 < n) // the angle at (i, j) from its left to its upper neighbour
                    g.hinges.push_back({ id(i - 1, j, k), id(i, j, k), id(i, j + 1, k) });
            }
    if (s.shuffled) { // mass m of the grid becomes mass perm[m]; the links keep their order
        std::vector<int> perm(std::size_t(g.masses));
        for (int m = 0; m < g.masses; ++m)
            perm[std::size_t(m)] = m;
        std::shuffle(perm.begin(), perm.end(), rng);
        std::vector<float> x(g.x.size());
        std::vector<bool> fixed(g.fixed.size());
        for (int m = 0; m < g.masses; ++m) {
            for (int c = 0; c < s.dim; ++c)
                x[std::size_t(perm[std::size_t(m)]) * s.dim + c] = g.x[std::size_t(m) * s.dim + c];
            fixed[std::size_t(perm[std::size_t(m)])] = g.fixed[std::size_t(m)];
        }
        g.x = x;
        g.fixed = fixed;
        for (Link& l : g.links) {
            l.a = perm[std::size_t(l.a)];
            l.b = perm[std::size_t(l.b)];
        }
    }
    return g;
}

template <int Dim> struct Net {
    std::vector<char> memory;
    mss::Network<Dim, float> net;
    Net(const Geometry& g, Kernel kernel, bool withLinks, Pass2 pass2 = Pass2::Auto) {
        mss::Capacity cap;
        cap.masses = g.masses;
        (g.xLaw >= 0 ? cap.xLinks : g.nlPow > 0.f ? cap.nlLinks : cap.links) = int(g.links.size());
        cap.xLinks += int(g.hinges.size());
        memory.resize(mss::Network<Dim, float>::bytesNeeded(cap));
        if (!net.init(memory.data(), memory.size(), cap))
            std::abort();
        net.setLinkKernel(kernel);
        net.setPass2(pass2);
        for (int m = 0; m < g.masses; ++m)
            net.addMass(g.fixed[m] ? 0.f : 1.f, &g.x[std::size_t(m) * Dim]);
        static const mss::LawKind kLaws[] = { mss::LawKind::Power, mss::LawKind::Pluck, mss::LawKind::Clipped,
                                              mss::LawKind::TLink, mss::LawKind::Bow, mss::LawKind::Saturating };
        int j = 0;
        if (withLinks) {
            for (const Link& l : g.links)
                if (g.xLaw >= 0) { // pmpd's `link` and the other laws, gates open
                    typename mss::Network<Dim, float>::XLinkType x {};
                    x.kind = g.xLaw == int(mss::LawKind::Count) ? int(kLaws[j++ % 6]) : g.xLaw;
                    x.a = l.a;
                    x.b = l.b;
                    x.c = -1;
                    x.K = g.k;
                    x.D = 0.001f;
                    x.pow = g.xPow;
                    x.L0 = 1.f;
                    x.lMin = Dim == 1 ? mss::kDefaultMin : 0.f;
                    x.lMax = mss::kDefaultMax;
                    x.p[0] = x.p[1] = x.p[2] = x.kind == int(mss::LawKind::TLink) ? 0.7f : 4.f; // scales, factors
                    x.p[1] = x.kind == int(mss::LawKind::Clipped) ? 1.f : x.p[1];               // Kmax
                    x.fMax = x.kind == int(mss::LawKind::Saturating) ? 1.f : 0.f;
                    x.active = 1;
                    x.lPrev = net.xLength(x);
                    net.addXLink(x);
                } else if (g.nlPow > 0.f)
                    net.addNLLink(l.a, l.b, g.k, 0.001f, g.nlPow, 1.f, mss::kDefaultMin, mss::kDefaultMax,
                                  net.currentLength(l.a, l.b));
                else
                    net.addLink(l.a, l.b, g.k, 0.001f, 1.f, net.currentLength(l.a, l.b));
        }
        if (withLinks)
            for (const auto& h : g.hinges) { // pmpd2d's hinge: K, D, the rest angle the current one, gate +-4
                typename mss::Network<Dim, float>::XLinkType x {};
                x.kind = int(mss::LawKind::Hinge);
                x.a = h[0];
                x.b = h[1];
                x.c = h[2];
                x.K = 0.02f;
                x.D = 0.001f;
                x.pow = 1.f;
                x.lMin = -4.f;
                x.lMax = 4.f;
                x.active = 1;
                x.lPrev = x.L0 = net.xLength(x);
                if (net.addXLink(x) < 0)
                    std::abort();
            }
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

// Pass 1 and pass 2 alone, on a copy of the network's arrays, `samples` times each,
// interleaved over reps; the least time of each (the least disturbed by other processes).
struct PassTimes {
    double pass1 = 1e30, pass2 = 1e30; // pass 2 from the lists
    double scatter = 1e30, fused = 1e30; // pass 2 scattered in link order; pass 1 and the scatter fused
};

template <int Dim> PassTimes timePasses(const mss::Network<Dim, float>& net, Kernel k, int samples, int reps) {
    const int nl = net.numLinks(), nm = net.numMasses();
    std::vector<std::int32_t> a(nl), b(nl);
    std::vector<float> K(nl), D(nl), L0(nl), lPrev(nl), x[Dim], v[Dim], share[Dim], f[Dim];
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
    mss::linkkernel::AccumArgs<Dim, float> q;
    for (int c = 0; c < Dim; ++c) {
        x[c].resize(nm);
        v[c].resize(nm);
        f[c].assign(nm, 0.f);
        for (int m = 0; m < nm; ++m) {
            x[c][m] = net.position(c, m);
            v[c][m] = net.velocity(c, m);
        }
        share[c].assign(2 * nl + 1, -0.f);
        p.x[c] = x[c].data();
        p.v[c] = v[c].data();
        p.shareA[c] = share[c].data();
        p.shareB[c] = share[c].data() + nl;
        q.share[c] = share[c].data();
        q.f[c] = f[c].data();
    }
    p.K = K.data();
    p.D = D.data();
    p.L0 = L0.data();
    p.lPrev = lPrev.data();
    // the incidence lists, stencil runs and slices, as Network::buildIncidence makes them
    mss::Arena count;
    mss::linkkernel::Incidence inc;
    inc.take(count, std::size_t(nm), std::size_t(nl));
    std::vector<char> memory(count.used());
    mss::Arena arena = mss::alignedArena(memory.data(), memory.size());
    inc.take(arena, std::size_t(nm), std::size_t(nl));
    std::vector<std::int32_t> tmp(std::size_t(nm) + 1);
    inc.reset();
    inc.merge(nm, nl, a.data(), b.data(), nl, tmp.data(), true);
    inc.buildSlicesStep(1 << 30, 2 * nl);
    p.runs = inc.runs;
    p.run = inc.run;
    q.contig = inc.contig;
    q.stripe = inc.stripe;
    q.masses = nm;
    q.start = inc.start;
    q.inc = inc.inc;
    q.sliceStart = inc.sliceStart;
    q.width = inc.width;
    q.rows = inc.rows;
    float* shares[Dim];
    for (int c = 0; c < Dim; ++c)
        shares[c] = share[c].data();
    PassTimes t;
    for (int r = 0; r < reps; ++r) {
        double t0 = bench::cpuSeconds();
        for (int s = 0; s < samples; ++s)
            mss::linkkernel::linkPass<Dim, float, false>(k, p);
        double t1 = bench::cpuSeconds();
        for (int s = 0; s < samples; ++s)
            mss::linkkernel::accumulate<Dim, float>(k, q);
        double t2 = bench::cpuSeconds();
        for (int s = 0; s < samples; ++s)
            mss::linkkernel::scatterShares<Dim, float>(nl, a.data(), b.data(), nl, shares, p.runs, p.run, q.f);
        double t3 = bench::cpuSeconds();
        for (int s = 0; s < samples; ++s)
            mss::linkkernel::linkPassScatter<Dim, float, false>(k, p, q.f);
        double t4 = bench::cpuSeconds();
        t.fused = std::min(t.fused, t4 - t3);
        t.pass1 = std::min(t.pass1, t1 - t0);
        t.pass2 = std::min(t.pass2, t2 - t1);
        t.scatter = std::min(t.scatter, t3 - t2);
    }
    return t;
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

template <int Dim> bool finite(const mss::Network<Dim, float>& p) {
    for (int c = 0; c < Dim; ++c)
        for (int m = 0; m < p.numMasses(); ++m)
            if (!std::isfinite(p.position(c, m)))
                return false;
    return true;
}

const char* kernelName(Kernel k) { return k == Kernel::Scalar ? "scalar" : k == Kernel::Avx2 ? "avx2" : "sse2"; }

template <int Dim> void runScene(const SceneSpec& s, double work, int reps, bool sweep = false) {
    Geometry g = makeGeometry(s);
    const int nm = g.masses, nl = int(g.links.size() + g.hinges.size()); // (hinges count as links)
    // samples so that one timing is about `work` seconds at ~5 ns per mass per sample
    int samples = int(work / (5e-9 * (nm + nl)));
    samples = std::max(bench::kBlock, samples / bench::kBlock * bench::kBlock);
    std::vector<Kernel> kernels = { Kernel::Scalar, Kernel::Sse2 };
    if (mss::linkkernel::supported(Kernel::Avx2))
        kernels.push_back(Kernel::Avx2);
    std::vector<Pass2> modes(kernels.size(), Pass2::Auto);
    if (sweep) { // the size sweep: the scalar loop and the best kernel, pass 2 from the lists and scattered
        kernels = { Kernel::Scalar, mss::linkkernel::best(), mss::linkkernel::best() };
        modes = { Pass2::Auto, Pass2::Lists, Pass2::Scatter };
    }
    auto perSample = [&](double t) { return 1e9 * t / double(samples); };

    // the masses alone (each kernel's: the masses' update takes its instruction set), then
    // every kernel, interleaved rep after rep, the least time of each
    std::vector<std::unique_ptr<Net<Dim>>> nets, bare;
    for (std::size_t v = 0; v < kernels.size(); ++v) {
        nets.emplace_back(new Net<Dim>(g, kernels[v], true, modes[v]));
        bare.emplace_back(new Net<Dim>(g, kernels[v], false));
    }
    for (std::size_t v = 0; v < kernels.size(); ++v) { // warm-up, and builds the incidence lists
        timeSteps(bare[v]->net, samples / 4, 1);
        timeSteps(nets[v]->net, samples / 4, 1);
    }
    std::vector<double> t(kernels.size(), 1e30), tBare(kernels.size(), 1e30);
    for (int r = 0; r < reps; ++r)
        for (std::size_t v = 0; v < kernels.size(); ++v) {
            tBare[v] = std::min(tBare[v], timeSteps(bare[v]->net, samples, 1));
            t[v] = std::min(t[v], timeSteps(nets[v]->net, samples, 1));
        }
    const double tScalar = perSample(t[0]);
    for (std::size_t v = 0; v < kernels.size(); ++v) {
        const Kernel k = kernels[v];
        const double tk = perSample(t[v]), tMasses = perSample(tBare[v]);
        const char* same = !sameState(nets.front()->net, nets[v]->net) ? "NO"
                           : finite(nets[v]->net)                       ? "yes"
                                                                        : "yes (diverged)";
        // the kernel's name; in the sweep, its pass 2 (lists or scatter), "(auto)" on the one Auto takes
        std::string name = kernelName(k);
        if (k != Kernel::Scalar && modes[v] != Pass2::Auto)
            name += std::string(modes[v] == Pass2::Scatter ? ", scatter" : ", lists")
                    + ((modes[v] == Pass2::Scatter) == nets[v]->net.linkAutoScatters() ? " (auto)" : "");
        std::printf("| %s | %d | %d | %s | %.2f | %.2f | %.2fx | %s |", s.name.c_str(), nm, nl, name.c_str(), tk / nm,
                    tk / nl, tScalar / tk, same);
        if (k == Kernel::Scalar || g.nlPow > 0.f || g.xLaw >= 0) { // (pass times: the linear links' kernel only)
            std::printf(" links %.2f, masses %.2f |\n", (tk - tMasses) / nl, tMasses / nm);
        } else {
            const PassTimes p = timePasses(nets[v]->net, k, samples, reps);
            if (nets[v]->net.linkPass2Scatters()) // both passes fused; the scatter alone, after pass 1, in brackets
                std::printf(" passes 1 and 2 fused %.2f (pass 1 %.2f, then scatter %.2f), masses %.2f, rest %.2f |\n",
                            perSample(p.fused) / nl, perSample(p.pass1) / nl, perSample(p.scatter) / nl,
                            tMasses / nm, (tk - tMasses - perSample(p.fused)) / nm);
            else
                std::printf(" pass 1 %.2f, pass 2 %.2f, masses %.2f, rest %.2f |\n", perSample(p.pass1) / nl,
                            perSample(p.pass2) / nl, tMasses / nm,
                            (tk - tMasses - perSample(p.pass1) - perSample(p.pass2)) / nm);
        }
        std::fflush(stdout);
    }
}

// The masses alone (no links: pmpd's mass update, and DEnv on every mass or on none), the
// mass update through the scalar path (Kernel::Scalar, the loop before the kernels) and
// through each kernel's instruction set, interleaved rep after rep, the least time of each.
template <int Dim> void runMasses(const SceneSpec& s, double work, int reps) {
    Geometry g = makeGeometry(s);
    const int nm = g.masses;
    int samples = int(work / (2e-9 * nm));
    samples = std::max(bench::kBlock, samples / bench::kBlock * bench::kBlock);
    std::vector<Kernel> kernels = { Kernel::Scalar, Kernel::Sse2 };
    if (mss::linkkernel::supported(Kernel::Avx2))
        kernels.push_back(Kernel::Avx2);
    for (int denv = 0; denv < (Dim > 1 ? 2 : 1); ++denv) {
        std::vector<std::unique_ptr<Net<Dim>>> nets;
        for (Kernel k : kernels) {
            nets.emplace_back(new Net<Dim>(g, k, false));
            std::mt19937 rng(7);
            std::uniform_real_distribution<float> vel(-0.01f, 0.01f);
            for (int m = 0; m < nm; ++m) { // moving masses (DEnv slow enough to keep them moving)
                if (denv)
                    nets.back()->net.setDEnv(m, 1e-6f);
                for (int c = 0; c < Dim; ++c)
                    if (!g.fixed[m])
                        nets.back()->net.setVelocity(c, m, vel(rng));
            }
            timeSteps(nets.back()->net, samples / 4, 1);
        }
        std::vector<double> t(kernels.size(), 1e30);
        for (int r = 0; r < reps; ++r)
            for (std::size_t v = 0; v < kernels.size(); ++v)
                t[v] = std::min(t[v], timeSteps(nets[v]->net, samples, 1));
        for (std::size_t v = 0; v < kernels.size(); ++v)
            std::printf("| %s | %d | %s | %s | %.2f | %.2fx | %s |\n", s.name.c_str(), nm, denv ? "every mass" : "none",
                        kernelName(kernels[v]), 1e9 * t[v] / double(samples) / nm, t[0] / t[v],
                        sameState(nets.front()->net, nets[v]->net) ? "yes" : "NO");
        std::fflush(stdout);
    }
}

} // namespace

int main(int argc, char** argv) {
    const double work = argc > 1 ? std::atof(argv[1]) : 0.3;
    const int reps = argc > 2 ? std::atoi(argv[2]) : 5;
    bench::flushDenormals();
    if (argc > 3 && std::string(argv[3]) == "masses") { // the masses' update alone, scalar path and kernels
        std::printf("| scene | masses | DEnv | mass update | ns/mass/sample | vs scalar | same state |\n"
                    "|---|---|---|---|---|---|---|\n");
        const SceneSpec scenes[] = { { "1D string 1024", 1, 1024, false }, { "2D mesh 16x16", 2, 16, false },
                                     { "2D mesh 32x32", 2, 32, false },   { "2D mesh 64x64", 2, 64, false },
                                     { "3D lattice 8^3", 3, 8, false },   { "3D lattice 16^3", 3, 16, false },
                                     { "3D lattice 32^3", 3, 32, false } };
        for (const SceneSpec& s : scenes)
            s.dim == 1 ? runMasses<1>(s, work, reps) : s.dim == 2 ? runMasses<2>(s, work, reps) : runMasses<3>(s, work, reps);
        return 0;
    }
    std::printf("| scene | masses | links | kernel | ns/mass/sample | ns/link/sample | vs scalar | same state | "
                "time split (ns: links and passes per link, masses and rest per mass, per sample) |\n"
                "|---|---|---|---|---|---|---|---|---|\n");
    const SceneSpec scenes[] = {
        { "1D string 1024", 1, 1024, false }, { "2D mesh 16x16", 2, 16, false }, { "2D mesh 32x32", 2, 32, false }, { "2D mesh 64x64", 2, 64, false },
        { "3D lattice 8^3", 3, 8, false }, { "3D lattice 16^3", 3, 16, false }, { "3D lattice 32^3", 3, 32, false },
        { "2D random 1000x3", 2, 1000, true }, { "2D all-to-all 200", 2, 200, true, true, 0.002f },
        { "2D NLlink mesh 32x32 Pow 1.5", 2, 32, false, false, 0.1f, 1.5f },
        { "2D NLlink mesh 32x32 Pow 1", 2, 32, false, false, 0.1f, 1.f },
        { "2D xlink mesh 32x32 Power Pow 1.5", 2, 32, false, false, 0.1f, 0.f, int(mss::LawKind::Power), 1.5f },
        { "2D xlink mesh 32x32 Power Pow 1", 2, 32, false, false, 0.1f, 0.f, int(mss::LawKind::Power), 1.f },
        { "2D xlink mesh 32x32 six laws", 2, 32, false, false, 0.1f, 0.f, int(mss::LawKind::Count), 1.f },
        { "3D xlink lattice 16^3 Power Pow 1", 3, 16, false, false, 0.1f, 0.f, int(mss::LawKind::Power), 1.f },
        // hinges (pmpd2d): the Power mesh with a hinge at every mass that has a left and an
        // upper neighbour (961 hinges), and a chain of 1024 masses with a hinge at each inner one
        { "2D hinge mesh 32x32 + Power Pow 1", 2, 32, false, false, 0.1f, 0.f, int(mss::LawKind::Power), 1.f, false,
          true },
        { "2D hinge chain 1024 + Power Pow 1", 2, 1024, false, false, 0.1f, 0.f, int(mss::LawKind::Power), 1.f, false,
          true, true },
        { "2D xlink chain 1024 Power Pow 1", 2, 1024, false, false, 0.1f, 0.f, int(mss::LawKind::Power), 1.f, false,
          false, true },
    };
    if (argc > 3 && std::string(argv[3]) == "sweep") { // issue 16 item 4: cost per mass from ~500 to 32,768 masses
        const int sides2[] = { 23, 32, 45, 64, 91, 128, 181 }, sides3[] = { 8, 10, 13, 16, 20, 25, 32 };
        // each size in grid order then shuffled, one after the other (the two orders timed
        // close together on a shared machine)
        for (int w : sides2)
            for (int shuffled = 0; shuffled < 2; ++shuffled) {
                SceneSpec s { "2D mesh " + std::to_string(w) + "x" + std::to_string(w) + (shuffled ? " shuffled" : " grid order"), 2, w, false };
                s.shuffled = shuffled;
                runScene<2>(s, work, reps, true);
            }
        for (int w : sides3)
            for (int shuffled = 0; shuffled < 2; ++shuffled) {
                SceneSpec s { "3D lattice " + std::to_string(w) + "^3" + (shuffled ? " shuffled" : " grid order"), 3, w, false };
                s.shuffled = shuffled;
                runScene<3>(s, work, reps, true);
            }
        return 0;
    }
    for (const SceneSpec& s : scenes) {
        if (argc > 3 && s.name.find(argv[3]) == std::string::npos)
            continue;
        if (s.dim == 1)
            runScene<1>(s, work, reps);
        else if (s.dim == 2)
            runScene<2>(s, work, reps);
        else
            runScene<3>(s, work, reps);
    }
    return 0;
}
