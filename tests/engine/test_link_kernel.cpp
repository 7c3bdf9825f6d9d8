// The linear links' two-pass kernel (mss_linkkernel.hpp, issue 16) against the
// one-link-at-a-time loop (Network::linkRange and its chain runs, linkkernel::Kernel::
// Scalar): random networks in 1D, 2D and 3D, float and double, every scheme's damping
// and both step orders, with links added while running; every variant of the kernel
// must give the scalar loop's state bit for bit, step after step.
#include "mss_network.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

namespace {

using mss::linkkernel::Kernel;
using mss::linkkernel::Pass2;

// The two-pass kernel's variants: every instruction set, with pass 2 from the lists and
// scattered in link order (for the links, pass 1 and the scatter fused), each forced.
struct Variant {
    Kernel kernel;
    Pass2 pass2;
};
std::vector<Variant> kernelVariants() {
    std::vector<Variant> v;
    for (Pass2 p : { Pass2::Lists, Pass2::Scatter }) {
        v.push_back({ Kernel::Sse2, p });
        if (mss::linkkernel::supported(Kernel::Avx2))
            v.push_back({ Kernel::Avx2, p });
    }
    return v;
}

template <int Dim, typename Real> struct Net {
    std::vector<char> memory;
    mss::Network<Dim, Real> net;
    explicit Net(const mss::Capacity& cap, Kernel k, Pass2 p = Pass2::Auto) {
        memory.resize(mss::Network<Dim, Real>::bytesNeeded(cap));
        EXPECT_TRUE(net.init(memory.data(), memory.size(), cap));
        net.setLinkKernel(k);
        net.setPass2(p);
    }
};

mss::Capacity capacityFor(int masses, int links) {
    mss::Capacity cap;
    cap.masses = masses;
    cap.links = links;
    return cap;
}

// A W x H mesh of masses 0 .. W H - 1, point by point as the builders make it: each
// point's link along x, then along y.
template <typename Link> void addMeshLinks(Link& link, int W, int H) {
    for (int j = 0; j < H; ++j)
        for (int i = 0; i < W; ++i) {
            const int m = j * W + i;
            if (i + 1 < W)
                link(m, m + 1);
            if (j + 1 < H)
                link(m, m + W);
        }
}

// Links as the builders make grids (MSSModelBuilders.sc's prGrid: point by point, each
// point's links in axis order), on masses [0, masses) (at least 48): a 17 x 2 mesh on
// masses 0-33 (its first row a stencil run of 2 phases, strides 1 and 17, its last
// point without a link along x; its second row a chain run), a run of 1 phase with
// stride 7 (masses 0-22), a run of 3 phases (strides 1, 5 and 9, masses 0-24), links of
// 3 phases too few to be a run (strides 1, 6 and 12, from masses 30-35, gathered), a
// run of reversed links (stride -1, masses 31-47), and two fans (mass 44 to masses 20-39;
// mass 45 to masses 28-47, itself among them).
template <typename Link> void addGridLinks(Link& link, int masses) {
    addMeshLinks(link, 17, 2);
    for (int m = 0; m < 16; ++m)
        link(m, m + 7);
    for (int m = 0; m < 16; ++m) {
        link(m, m + 1);
        link(m, m + 5);
        link(m, m + 9);
    }
    for (int m = 30; m < 36 && m + 12 < masses; ++m) {
        link(m, m + 1);
        link(m, m + 6);
        link(m, m + 12);
    }
    for (int m = 31; m < 48 && m < masses; ++m)
        link(m, m - 1);
    for (int m = 20; m < 40; ++m)
        link(44, m);
    for (int m = 28; m < 48; ++m)
        link(45, m);
}

// Random masses (a few fixed), then random links: a chain run (so the scalar loop takes
// its chain kernel too), repeated pairs, links to fixed masses and a link from a mass to
// itself. The same random stream builds every copy.
template <int Dim, typename Real> void buildRandom(mss::Network<Dim, Real>& net, std::uint32_t seed, int masses,
                                                   int links, bool string = false, bool chains = false,
                                                   bool grids = false) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> pos(-3.f, 3.f), mass(0.5f, 4.f), k(0.f, 0.08f), d(0.f, 0.03f),
        l0(0.f, 1.5f), denv(0.f, 0.01f);
    for (int m = 0; m < masses; ++m) {
        float x[3] = { pos(rng), pos(rng), pos(rng) };
        float M = m % 9 == 4 ? 0.f : mass(rng); // fixed
        net.addMass(M, x, Dim > 1 ? denv(rng) : 0.f);
    }
    std::uniform_int_distribution<int> any(0, masses - 1);
    auto link = [&](int a, int b) {
        net.addLink(a, b, k(rng), d(rng), l0(rng), net.currentLength(a, b));
    };
    if (string) { // all chain links: the chain case, until live edits add others
        for (int j = 0; j + 1 < masses; ++j)
            link(j, j + 1);
        return;
    }
    if (chains) { // chain runs (the kernel's chain case) of 8 to 20 links anywhere, random links between
        for (int r = 0; r < 5; ++r) {
            const int len = 8 + int(rng() % 13), m0 = int(rng() % unsigned(masses - len - 1));
            for (int j = m0; j < m0 + len; ++j)
                link(j, j + 1);
            for (int j = 0; j < 4; ++j)
                link(any(rng), any(rng));
        }
    }
    if (grids) // stencil runs of 1, 2 and 3 phases (linkkernel::findStencilRuns) among random links
        addGridLinks(link, masses);
    for (int j = 0; j + 1 < masses && j < 8; ++j)
        link(j, j + 1);
    link(3, 3);
    while (net.numLinks() < links) {
        int a = any(rng), b = any(rng);
        link(a, b);
        if (rng() % 5 == 0)
            link(a, b); // repeated pair
        if (rng() % 7 == 0)
            link(b, a);
    }
}

template <int Dim, typename Real> bool sameState(const mss::Network<Dim, Real>& p, const mss::Network<Dim, Real>& q) {
    if (p.numMasses() != q.numMasses())
        return false;
    for (int k = 0; k < Dim; ++k)
        for (int m = 0; m < p.numMasses(); ++m) {
            Real a[2] = { p.position(k, m), p.velocity(k, m) };
            Real b[2] = { q.position(k, m), q.velocity(k, m) };
            if (std::memcmp(a, b, sizeof a) != 0)
                return false;
        }
    return true;
}

// A state that moves: the random start is far from rest, and nothing diverged.
template <int Dim, typename Real> bool movingAndFinite(const mss::Network<Dim, Real>& n) {
    bool moving = false;
    for (int k = 0; k < Dim; ++k)
        for (int m = 0; m < n.numMasses(); ++m) {
            if (!std::isfinite(double(n.position(k, m))) || std::fabs(double(n.position(k, m))) > 1e3)
                return false;
            moving = moving || n.velocity(k, m) != 0;
        }
    return moving;
}

struct Setup {
    mss::StepOrder order;
    mss::Scheme scheme;
    int substeps;
    bool string = false;
    bool chains = false; // chain runs among random links (buildRandom)
    bool grids = false;  // stencil runs among random links (addGridLinks)
    bool hinges = false; // 2D: hinges among the random xlinks (addRandomX)
};

// Random NLlinks with Pow 1, 1.5 and 3 (and a few others), gates that cut some of them
// off part of the time (1D: on the deformation, 2D/3D: on the length), next to linear
// links, so each mass's sum crosses the two tiers.
template <int Dim, typename Real> void addNLLinkRandomly(mss::Network<Dim, Real>& net, std::mt19937& rng, int a,
                                                         int b) {
    static const float kPows[] = { 1.f, 1.5f, 3.f, 1.f, 1.5f, 3.f, 2.f, 0.5f };
    std::uniform_real_distribution<float> k(0.f, 0.02f), d(0.f, 0.02f), l0(0.f, 1.5f), lo(0.f, 1.f),
        hi(1.f, 6.f);
    const float pw = kPows[rng() % 8];
    const float K = pw == 3.f ? k(rng) * 0.1f : k(rng), L0 = l0(rng);
    float lMin = mss::kDefaultMin, lMax = mss::kDefaultMax;
    if (rng() % 3 != 0) { // an active gate
        lMin = Dim == 1 ? -lo(rng) - 0.5f : lo(rng);
        lMax = Dim == 1 ? lo(rng) + 0.5f : hi(rng);
    }
    const float store = Dim == 1 ? (net.position(0, a) - net.position(0, b)) - L0 : net.currentLength(a, b);
    net.addNLLink(a, b, K, d(rng), pw, L0, lMin, lMax, store);
}

template <int Dim, typename Real> void addRandomNL(mss::Network<Dim, Real>& net, std::mt19937& rng, int masses,
                                                   int count) {
    std::uniform_int_distribution<int> any(0, masses - 1);
    for (int j = 0; j < count; ++j) {
        int a = any(rng), b = any(rng);
        if (j % 11 == 3)
            b = a; // a mass to itself: L = 0
        addNLLinkRandomly(net, rng, a, b);
    }
}

mss::Capacity capacityFor(int masses, int links, int nlLinks, int xLinks = 0) {
    mss::Capacity cap = capacityFor(masses, links);
    cap.nlLinks = nlLinks;
    cap.xLinks = xLinks;
    cap.tables = 2;
    return cap;
}

// Two tables for the Table law (bound when the network has room for them).
const float kTableK[8] = { 0.f, 0.1f, 0.25f, 0.5f, 0.6f, 0.65f, 0.9f, 1.2f };
const float kTableD[5] = { 0.f, 0.3f, 0.5f, 0.55f, 0.6f };

// Random xlinks of every law, each with its law's parameters (p[0], p[1], TLink's
// factors) and the common options on some of them: a gate that cuts them off part of the
// time, the damper's offset, a force bound, creep with and without a plasticity
// threshold, breaking on length or force (so links break while running), inactive links,
// links from a mass to itself (L = 0). hinges (2D): hinges too, about 2 in 9, some with
// their outer masses the same (a = c) or an arm of length 0, gates on the angle.
template <int Dim, typename Real> void addRandomX(mss::Network<Dim, Real>& net, std::mt19937& rng, int masses,
                                                  int count, bool hinges = false) {
    static const float kPows[] = { 1.f, 1.5f, 3.f, 2.f, 0.5f, 1.25f };
    static const mss::LawKind kLaws[] = { mss::LawKind::Table,   mss::LawKind::Power,   mss::LawKind::TLink,
                                          mss::LawKind::Pluck,   mss::LawKind::Bow,     mss::LawKind::Clipped,
                                          mss::LawKind::Saturating, mss::LawKind::Hinge, mss::LawKind::Hinge };
    const unsigned laws = hinges && Dim == 2 ? 9u : 7u;
    std::uniform_real_distribution<float> u(0.f, 1.f);
    std::uniform_int_distribution<int> any(0, masses - 1);
    for (int j = 0; j < count; ++j) {
        typename mss::Network<Dim, Real>::XLinkType l {};
        const mss::LawKind law = kLaws[rng() % laws];
        l.kind = int(law);
        l.a = any(rng);
        l.b = j % 13 == 5 ? l.a : any(rng);
        l.c = -1;
        l.K = 0.02f * u(rng);
        l.D = 0.01f * u(rng);
        l.pow = kPows[rng() % 6];
        if (l.pow == 3.f)
            l.K *= 0.1f;
        l.L0 = 1.5f * u(rng);
        l.lMin = mss::kDefaultMin;
        l.lMax = mss::kDefaultMax;
        if (rng() % 3 == 0) { // an active gate
            l.lMin = Dim == 1 ? -1.f - u(rng) : 0.3f * u(rng);
            l.lMax = Dim == 1 ? 1.f + u(rng) : 1.f + 5.f * u(rng);
        }
        switch (law) {
        case mss::LawKind::Table:
            l.p[0] = 0.5f + u(rng); // K's and D's scales
            l.p[1] = 0.5f + u(rng);
            if (net.numTables() == 2 && rng() % 3 != 0) {
                l.kTable = 0;
                l.kCount = 1 + int(rng() % 2); // 2: morphed between the two
                l.morph = u(rng);
                l.dTable = 1;
                l.dCount = 1;
            }
            break;
        case mss::LawKind::TLink:
            for (int k = 0; k < 3; ++k)
                l.p[k] = 0.2f + 0.8f * u(rng);
            break;
        case mss::LawKind::Pluck: l.p[0] = 0.5f + 3.f * u(rng); break;
        case mss::LawKind::Bow:
            l.p[0] = 0.01f + 0.2f * u(rng);
            l.D = 0.05f * u(rng);
            break;
        case mss::LawKind::Clipped:
            l.p[0] = 0.01f * u(rng);
            l.p[1] = rng() % 2 ? 0.03f : 0.f;
            break;
        case mss::LawKind::Saturating: l.fMax = rng() % 3 ? 0.01f + 0.05f * u(rng) : 0.f; break;
        case mss::LawKind::Hinge: // angular spring at b between arms a - b and c - b
            if (l.b == l.a)
                l.b = (l.a + 1) % masses;
            l.c = j % 7 == 3 ? l.a : any(rng); // a = c: both arms on one mass
            if (l.c == l.b)
                l.c = (l.b + 2) % masses;
            l.K = 0.001f * u(rng); // gentle, bounded: an arm can be short, and g = tau / r^2
            l.D = 0.001f * u(rng);
            l.fMax = 0.001f;
            l.L0 = 3.f * (2.f * u(rng) - 1.f); // rest angle
            l.lMin = -4.f; // the hinge command's gate
            l.lMax = 4.f;
            if (rng() % 3 == 0) { // a gate on the angle that cuts it off part of the time
                l.lMin = -0.5f - 2.f * u(rng);
                l.lMax = 0.5f + 2.f * u(rng);
            }
            break;
        default: break;
        }
        if (rng() % 4 == 0)
            l.dOffset = 0.002f * (u(rng) - 0.5f);
        if (law != mss::LawKind::Saturating && rng() % 4 == 0)
            l.fMax = 0.01f + 0.02f * u(rng);
        if (rng() % 6 == 0) {
            l.creep = 0.01f * u(rng);
            l.plastic = rng() % 2 ? 0.005f : 0.f;
        }
        if (rng() % 9 == 0)
            l.breakLength = 2.f + 4.f * u(rng);
        if (rng() % 9 == 0)
            l.breakForce = 0.01f + 0.02f * u(rng);
        l.active = rng() % 10 != 0;
        l.lPrev = net.xLength(l);
        net.addXLink(l);
    }
}

// The one random model of these tests: masses and links (buildRandom), then NLlinks and
// xlinks from their own streams, the step order and scheme.
template <int Dim, typename Real> void buildModel(mss::Network<Dim, Real>& n, std::uint32_t seed, const Setup& setup,
                                                  int masses, int links, int nl, int nx = 0) {
    buildRandom(n, seed, masses, links, setup.string, setup.chains, setup.grids);
    std::mt19937 rng(seed * 7919u);
    if (setup.grids && nl > 0) { // the NLlinks' stencil runs too, each NLlink's law and gate random
        auto link = [&](int a, int b) { addNLLinkRandomly(n, rng, a, b); };
        addGridLinks(link, masses);
    }
    addRandomNL(n, rng, masses, nl);
    if (n.capacity().tables >= 2 && n.numTables() == 0) {
        n.bindTable(n.addTable(0.f), kTableK, 8, 1);
        n.bindTable(n.addTable(1.f), kTableD, 5, 1);
    }
    std::mt19937 xr(seed * 104729u);
    addRandomX(n, xr, masses, nx, setup.hinges);
    n.setStepOrder(setup.order);
    n.setScheme(setup.scheme, setup.substeps);
}

template <int Dim, typename Real> void compareKernels(std::uint32_t seed, const Setup& setup) {
    const int masses = 48, startLinks = 110, cap = 200;
    const std::vector<Variant> kernels = kernelVariants();
    Net<Dim, Real> ref(capacityFor(masses + 8, cap), Kernel::Scalar);
    std::vector<Net<Dim, Real>*> nets;
    for (const Variant& k : kernels)
        nets.push_back(new Net<Dim, Real>(capacityFor(masses + 8, cap), k.kernel, k.pass2));
    auto all = [&](auto fn) {
        fn(ref.net);
        for (auto* n : nets)
            fn(n->net);
    };
    all([&](mss::Network<Dim, Real>& n) { buildModel(n, seed, setup, masses, startLinks, 0); });
    ASSERT_EQ(ref.net.linkKernel(), Kernel::Scalar);
    static const float kZero = 0.f;
    mss::Signal silence { &kZero, 0 };
    std::mt19937 rng(seed ^ 0x9e3779b9u);
    for (int step = 0; step < 3000; ++step) {
        if (step % 250 == 125 && ref.net.numLinks() + 6 <= cap) { // live edits: links added between steps
            int a = int(rng() % masses), b = int(rng() % masses);
            float K = float(rng() % 100) * 1e-3f, L0 = float(rng() % 10) * 0.1f;
            all([&](mss::Network<Dim, Real>& n) {
                n.addLink(a, b, K, 0.01f, L0, n.currentLength(a, b));
                n.addLink(b, a, K, 0.f, L0, n.currentLength(b, a));
                n.addLink(a, a, K, 0.f, L0, n.currentLength(a, a));
            });
        }
        if (step == 1700) // rebuilt from nothing, as after pmpd's reset
            all([&](mss::Network<Dim, Real>& n) {
                n.clear();
                buildModel(n, seed + 1, setup, masses, startLinks / 2, 0);
            });
        all([&](mss::Network<Dim, Real>& n) { n.process(&silence, nullptr, 0, nullptr, 0, 1, 1); });
        for (std::size_t v = 0; v < nets.size(); ++v) {
            ASSERT_TRUE(sameState(ref.net, nets[v]->net))
                << "kernel " << int(kernels[v].kernel) << ", pass 2 " << int(kernels[v].pass2) << " differs from the scalar loop at step " << step;
        }
    }
    EXPECT_TRUE(movingAndFinite(ref.net));
    EXPECT_GT(ref.net.numLinks(), setup.string ? masses : startLinks / 2);
    for (auto* n : nets)
        delete n;
}

const Setup kPmpd { mss::StepOrder::Audio, mss::Scheme::Pmpd, 1 };
const Setup kControl { mss::StepOrder::Control, mss::Scheme::Pmpd, 1 };
const Setup kVerlet { mss::StepOrder::Audio, mss::Scheme::Verlet, 2 }; // Damping::Velocity
// a string (chain runs: the chain case) that live edits turn into a network (the gathered case)
const Setup kString { mss::StepOrder::Audio, mss::Scheme::Pmpd, 1, true };
const Setup kStringVerlet { mss::StepOrder::Audio, mss::Scheme::Verlet, 2, true };
const Setup kStringControl { mss::StepOrder::Control, mss::Scheme::Pmpd, 1, true };
// chain runs of 8-20 links at random places among random links
const Setup kChains { mss::StepOrder::Audio, mss::Scheme::Pmpd, 1, false, true };
const Setup kChainsVerlet { mss::StepOrder::Audio, mss::Scheme::Verlet, 2, false, true };
// the builders' grids: stencil runs of 1, 2 and 3 phases among random links
const Setup kGrids { mss::StepOrder::Audio, mss::Scheme::Pmpd, 1, false, false, true };
const Setup kGridsVerlet { mss::StepOrder::Audio, mss::Scheme::Verlet, 2, false, false, true };

template <typename T> class LinkKernel : public ::testing::Test {};
template <int D, typename R> struct Case {
    static constexpr int kDim = D;
    using Real = R;
};
using Cases = ::testing::Types<Case<1, float>, Case<2, float>, Case<3, float>, Case<1, double>, Case<2, double>,
                               Case<3, double>>;
TYPED_TEST_SUITE(LinkKernel, Cases);

TYPED_TEST(LinkKernel, PmpdStepMatchesScalarLoop) {
    for (std::uint32_t seed : { 1u, 2u, 3u })
        compareKernels<TypeParam::kDim, typename TypeParam::Real>(seed, kPmpd);
}

TYPED_TEST(LinkKernel, ControlOrderMatchesScalarLoop) {
    compareKernels<TypeParam::kDim, typename TypeParam::Real>(7u, kControl);
}

TYPED_TEST(LinkKernel, VelocityDampingMatchesScalarLoop) {
    compareKernels<TypeParam::kDim, typename TypeParam::Real>(11u, kVerlet);
}

TYPED_TEST(LinkKernel, StringTurnedNetworkMatchesScalarLoop) {
    compareKernels<TypeParam::kDim, typename TypeParam::Real>(5u, kString);
}

// The chain case of the kernel (linkkernel::findChainRuns: pass 1 without index loads,
// pass 2's stripes and contiguous rows) against the scalar loop (its own chainRun):
// strings in every scheme's damping and step order, and chain runs among other links.
TYPED_TEST(LinkKernel, ChainRunsMatchScalarLoop) {
    compareKernels<TypeParam::kDim, typename TypeParam::Real>(13u, kStringVerlet);
    compareKernels<TypeParam::kDim, typename TypeParam::Real>(17u, kStringControl);
    for (std::uint32_t seed : { 19u, 23u })
        compareKernels<TypeParam::kDim, typename TypeParam::Real>(seed, kChains);
    compareKernels<TypeParam::kDim, typename TypeParam::Real>(29u, kChainsVerlet);
}

// The grids' stencil runs (pass 1 reading their masses contiguously and writing their
// shares phase by phase, pass 2 reading those slots) against the scalar loop, with the
// live edits of compareKernels (links added: the tail, gathered).
TYPED_TEST(LinkKernel, StencilRunsMatchScalarLoop) {
    for (std::uint32_t seed : { 31u, 37u })
        compareKernels<TypeParam::kDim, typename TypeParam::Real>(seed, kGrids);
    compareKernels<TypeParam::kDim, typename TypeParam::Real>(41u, kGridsVerlet);
}

// Stencil runs: at least kMinRunSteps steps and kMinRunLinks links; link i joining m and
// m + 1 and link i + 1 joining m + 1 and m + 2 is a chain run (1 phase, stride 1); a
// mesh row (2 phases), a lattice row (3) and a fan (one mass to consecutive masses) are
// runs; a jump, a change of stride or a shorter run is not one.
TEST(LinkKernel, FindsStencilRuns) {
    using mss::linkkernel::kMinRunSteps;
    std::vector<std::int32_t> A, B;
    auto add = [&](int a, int b) {
        A.push_back(a);
        B.push_back(b);
    };
    auto chain = [&](int m0, int n, int stride) {
        for (int j = m0; j < m0 + n; ++j)
            add(j, j + stride);
    };
    auto meshRow = [&](int m0, int n, int stride) {
        for (int j = m0; j < m0 + n; ++j) {
            add(j, j + 1);
            add(j, j + stride);
        }
    };
    const int L = kMinRunSteps;
    struct Want {
        int start, len, q, s0, s1, s2;
        int fan = 0;
    };
    std::vector<Want> want;
    want.push_back({ int(A.size()), L + 3, 1, 1, 0, 0 });
    chain(10, L + 2, 1);        // a chain run from mass 10 ..
    add(10 + L + 2, 11 + L + 2); // .. which this link continues
    add(5, 4);                   // reversed (stride -1, one link)
    chain(100, L - 1, 1);        // one step too few
    want.push_back({ int(A.size()), L, 1, 1, 0, 0 });
    chain(200, L, 1); // a run of kMinRunSteps
    want.push_back({ int(A.size()), L, 1, 1, 0, 0 });
    chain(200 + L + 1, L, 1); // another right after it (one mass skipped: a jump)
    want.push_back({ int(A.size()), L + 4, 2, 1, 34, 0 });
    meshRow(400, L + 4, 34);       // a mesh row, 2 phases (strides 1, 34) ..
    add(400 + L + 4, 434 + L + 4); // .. and its last point, without its link along x
    want.push_back({ int(A.size()), L + 4, 3, 1, 9, 81 });
    for (int j = 600; j < 600 + L + 4; ++j) { // a lattice row: 3 phases
        add(j, j + 1);
        add(j, j + 9);
        add(j, j + 81);
    }
    meshRow(800, L - 1, 9); // a mesh row one step too short
    chain(900, L, 5); // stride 5 for kMinRunSteps - 1 links, then stride 6 from the next mass ..
    A.back() = 900 + L - 1;
    B.back() = A.back() + 6;
    want.push_back({ int(A.size()) - 1, L + 1, 1, 6, 0, 0 });
    chain(900 + L, L, 6); // .. a run from the link of stride 6 on
    want.push_back({ int(A.size()), L + 2, 1, -5, 0, 0, 1 });
    for (int j = 0; j < L + 2; ++j) // a fan: mass 1000 to masses 995 .., itself among them
        add(1000, 995 + j);
    for (int j = 0; j < L - 1; ++j) // a fan one step too short
        add(1100, 1200 + j);
    std::vector<mss::linkkernel::StencilRun> run(int(A.size()) / mss::linkkernel::kMinRunLinks + 1);
    const int runs = mss::linkkernel::findStencilRuns(0, int(A.size()), A.data(), B.data(), run.data());
    ASSERT_EQ(runs, int(want.size()));
    for (int r = 0; r < runs; ++r) {
        EXPECT_EQ(run[r].start, want[r].start) << "run " << r;
        EXPECT_EQ(run[r].len, want[r].len) << "run " << r;
        EXPECT_EQ(run[r].q, want[r].q) << "run " << r;
        EXPECT_EQ(run[r].fan, want[r].fan) << "run " << r;
        EXPECT_EQ(run[r].s[0], want[r].s0) << "run " << r;
        if (run[r].q > 1) {
            EXPECT_EQ(run[r].s[1], want[r].s1) << "run " << r;
        }
        if (run[r].q > 2) {
            EXPECT_EQ(run[r].s[2], want[r].s2) << "run " << r;
        }
    }
    // the finder gives each run its shares' order (stencilTerms): for the mesh row, b of
    // phase 1 (stride 34), b of phase 0, a of phase 0, a of phase 1
    const std::int32_t meshTerms[4] = { 3, 1, 0, 2 };
    for (int j = 0; j < 4; ++j)
        EXPECT_EQ(run[3].term[j], meshTerms[j]) << "term " << j;
    // from inside the mesh row (a merge of a tail that starts there): too few of its
    // steps are left; the runs after it are found
    const int later = mss::linkkernel::findStencilRuns(want[3].start + 9, int(A.size()), A.data(), B.data(),
                                                       run.data());
    ASSERT_EQ(later, 3);
    EXPECT_EQ(run[0].start, want[4].start);
    EXPECT_EQ(run[1].start, want[5].start);
    EXPECT_EQ(run[2].start, want[6].start);
    // a run's slots: phase by phase, a permutation of its links' own
    const mss::linkkernel::StencilRun row { 46, 20, 2, { 1, 34 }, {}, 0 };
    std::vector<int> seen(40, 0);
    for (int i = 46; i < 86; ++i) {
        const int slot = mss::linkkernel::stencilSlot(row, i);
        ASSERT_GE(slot, 46);
        ASSERT_LT(slot, 86);
        ++seen[slot - 46];
        EXPECT_EQ(slot, 46 + ((i - 46) % 2) * 20 + (i - 46) / 2);
    }
    for (int c : seen)
        EXPECT_EQ(c, 1);
}

// The order in which a run's shares reach each of its masses (fusedStencil): by the link
// they come from (the larger stride first, then the phase), a before b in one link.
TEST(LinkKernel, StencilTermsInLinkOrder) {
    std::int32_t term[4];
    const mss::linkkernel::StencilRun mesh { 0, 20, 2, { 1, 34 }, {}, 0 };
    ASSERT_EQ(mss::linkkernel::stencilTerms(mesh, term), 4);
    // mass u: b of link (u - 34, 1), b of (u - 1, 0), a of (u, 0), a of (u, 1)
    EXPECT_EQ(term[0], 3);
    EXPECT_EQ(term[1], 1);
    EXPECT_EQ(term[2], 0);
    EXPECT_EQ(term[3], 2);
    const mss::linkkernel::StencilRun back { 0, 20, 2, { -1, 0 }, {}, 0 }; // a reversed link, then a self-link
    ASSERT_EQ(mss::linkkernel::stencilTerms(back, term), 4);
    // mass u: a of (u, 0), a then b of the self-link (u, 1), b of (u + 1, 0)
    EXPECT_EQ(term[0], 0);
    EXPECT_EQ(term[1], 2);
    EXPECT_EQ(term[2], 3);
    EXPECT_EQ(term[3], 1);
}

// Pass 2 on its own, every SIMD kernel: starting from forces f (-0 on every 4th mass,
// else drawn from u), accumulate gives each mass's list sum (f + its shares in list
// order) bit for bit; a mass without shares keeps its sign (-0 stays -0).
template <typename Real, typename Rng, typename Dist>
void expectListSums(const std::vector<std::vector<std::int32_t>>& lists, const std::vector<Real>& share,
                    const std::vector<std::int32_t>& start, const std::vector<std::int32_t>& inc,
                    const std::vector<std::int32_t>& sliceStart, const std::vector<std::int32_t>& width,
                    const std::vector<std::int32_t>& rows, const std::int32_t* contig, const std::int32_t* stripe,
                    Rng& rng, Dist& u) {
    const int masses = int(lists.size());
    std::vector<Real> f(masses), want(masses);
    for (int m = 0; m < masses; ++m) {
        f[m] = m % 4 == 0 ? Real(-0.) : u(rng);
        Real w = f[m];
        for (std::int32_t j : lists[m])
            w += share[j];
        want[m] = w;
    }
    for (Kernel k : { Kernel::Sse2, Kernel::Avx2 }) {
        if (!mss::linkkernel::supported(k))
            continue;
        std::vector<Real> g = f;
        mss::linkkernel::AccumArgs<1, Real> p;
        p.masses = masses;
        p.start = start.data();
        p.inc = inc.data();
        p.sliceStart = sliceStart.data();
        p.width = width.data();
        p.rows = rows.data();
        p.contig = contig;
        p.stripe = stripe;
        p.share[0] = share.data();
        p.f[0] = g.data();
        mss::linkkernel::accumulate<1, Real>(k, p);
        EXPECT_EQ(0, std::memcmp(g.data(), want.data(), sizeof(Real) * masses)) << "kernel " << int(k);
        for (int m = 0; m < masses; ++m) {
            if (lists[m].empty()) {
                EXPECT_TRUE(std::signbit(g[m]) == std::signbit(f[m])) << "mass " << m;
            }
        }
    }
}

// Pass 2's stripes and contiguous rows: the shares of a chain of masses (mass m: slot
// off + m - 1 then slot m) with other shares on some masses, summed with the stripes and
// contiguous rows, equal the lists' sums bit for bit, and the stripes are found.
// Pass 2 in link order from stored shares (scatterShares, which the benchmark times): a
// stencil run's shares, stored phase by phase by pass 1, are added as stripes, and the
// forces are the fused pass's (linkPassScatter) and the gathered pass's, bit for bit.
TEST(LinkKernel, ScatterSharesReadsRunsAsTheFusedPass) {
    std::vector<std::int32_t> A, B;
    auto link = [&](int a, int b) {
        A.push_back(a);
        B.push_back(b);
    };
    const int W = 24, H = 5, nm = W * H + 30;
    addMeshLinks(link, W, H); // runs of 2 phases, the last row a chain
    for (int t = 0; t < 20; ++t) // a fan
        link(125, 100 + t);
    std::mt19937 rng(71);
    for (int j = 0; j < 40; ++j)
        link(int(rng() % nm), int(rng() % nm));
    const int n = int(A.size());
    std::vector<mss::linkkernel::StencilRun> run(n / mss::linkkernel::kMinRunLinks + 1);
    const int runs = mss::linkkernel::findStencilRuns(0, n, A.data(), B.data(), run.data());
    ASSERT_GE(runs, H + 1);
    std::uniform_real_distribution<float> u(-1.f, 1.f);
    std::vector<float> x[2], v[2], K(n), D(n), L0(n), lPrev0(n), share[2];
    for (int k = 0; k < 2; ++k) {
        for (int m = 0; m < nm; ++m) {
            x[k].push_back(float(k == 0 ? m % W : m / W) + 0.2f * u(rng));
            v[k].push_back(0.01f * u(rng));
        }
        share[k].assign(2 * n + 1, 0.f);
    }
    for (int i = 0; i < n; ++i) {
        K[i] = 0.1f * (1.f + u(rng));
        D[i] = 0.01f * (1.f + u(rng));
        L0[i] = 1.f + 0.1f * u(rng);
        lPrev0[i] = 1.f + 0.2f * u(rng);
    }
    auto forces = [&](int way) { // 0: pass 1 then scatterShares with the runs, 1: fused, 2: gathered
        std::vector<float> lPrev = lPrev0, f[2] = { std::vector<float>(nm, 0.f), std::vector<float>(nm, 0.f) };
        mss::linkkernel::PassArgs<2, float> p;
        p.n = n;
        p.a = A.data();
        p.b = B.data();
        for (int k = 0; k < 2; ++k) {
            p.x[k] = x[k].data();
            p.v[k] = v[k].data();
            p.shareA[k] = share[k].data();
            p.shareB[k] = share[k].data() + n;
        }
        p.K = K.data();
        p.D = D.data();
        p.L0 = L0.data();
        p.lPrev = lPrev.data();
        p.runs = way == 2 ? 0 : runs;
        p.run = run.data();
        float* fp[2] = { f[0].data(), f[1].data() };
        float* sp[2] = { share[0].data(), share[1].data() };
        if (way == 1) {
            mss::linkkernel::linkPassScatter<2, float, false>(mss::linkkernel::best(), p, fp);
        } else {
            mss::linkkernel::linkPass<2, float, false>(mss::linkkernel::best(), p);
            mss::linkkernel::scatterShares<2, float>(n, A.data(), B.data(), n, sp, p.runs, p.run, fp);
        }
        std::vector<float> all(f[0]);
        all.insert(all.end(), f[1].begin(), f[1].end());
        return all;
    };
    const std::vector<float> stored = forces(0), fused = forces(1), gathered = forces(2);
    EXPECT_EQ(std::memcmp(stored.data(), fused.data(), stored.size() * sizeof(float)), 0);
    EXPECT_EQ(std::memcmp(stored.data(), gathered.data(), stored.size() * sizeof(float)), 0);
    bool moved = false;
    for (float g : stored)
        moved = moved || g != 0.f;
    EXPECT_TRUE(moved);
}

TEST(LinkKernel, StripesAddInListOrder) {
    const int masses = 8 * 12 + 3, off = 200, slots = 2 * off;
    std::mt19937 rng(5);
    std::vector<std::vector<std::int32_t>> lists(masses);
    for (int m = 1; m < masses - 1; ++m) { // a chain over every mass
        lists[m].push_back(off + m - 1);
        lists[m].push_back(m);
        if (m >= 60 && m < 70) // masses 60-69: a third share, breaking their slices' stripe
            lists[m].push_back(150 + m);
    }
    lists[0].push_back(0);
    lists[masses - 1].push_back(off + masses - 2);
    std::vector<std::int32_t> start(masses + 1, 0), inc;
    for (int m = 0; m < masses; ++m) {
        inc.insert(inc.end(), lists[m].begin(), lists[m].end());
        start[m + 1] = std::int32_t(inc.size());
    }
    std::vector<double> share(slots + 1);
    std::uniform_real_distribution<double> u(-1., 1.);
    for (double& x : share)
        x = u(rng) * std::pow(10., double(int(rng() % 9)) - 4.);
    share[slots] = -0.;
    const int slices = masses / 8 + 1;
    std::vector<std::int32_t> sliceStart(slices), width(slices), rows(2 * slots + 2 * 8 * slices),
        contig(rows.size() / 8 + 1), stripe(slices);
    mss::linkkernel::buildSlices(masses, start.data(), inc.data(), slots, sliceStart.data(), width.data(),
                                 rows.data(), contig.data(), stripe.data());
    EXPECT_EQ(stripe[0], 0); // mass 0's single share: padded
    EXPECT_EQ(stripe[1], 1);
    EXPECT_EQ(stripe[2], 2);
    EXPECT_EQ(stripe[7], 0); // masses 56-63 (60-63 with a third share)
    EXPECT_EQ(stripe[8], 0);
    EXPECT_EQ(stripe[9], 1);
    expectListSums(lists, share, start, inc, sliceStart, width, rows, contig.data(), stripe.data(), rng, u);
}

// Pass 2 alone: slices (padded with the -0 slot) and lists give the lists' sums bit for
// bit, a force of -0 stays -0, a slice with one hub mass falls back to the lists, and
// the last partial slice is summed too.
TEST(LinkKernel, SlicesAddInListOrder) {
    const int masses = 8 * 3 + 5, slots = 400;
    std::mt19937 rng(3);
    std::vector<std::vector<std::int32_t>> lists(masses);
    for (int j = 0; j < slots; ++j) {
        int m = j < 120 ? 9 : int(rng() % masses); // mass 9: a hub in slice 1
        if (m == 20 || m == 23)
            continue; // masses without shares in slice 2: padding only
        lists[m].push_back(j);
    }
    std::vector<std::int32_t> start(masses + 1, 0), inc;
    for (int m = 0; m < masses; ++m) {
        inc.insert(inc.end(), lists[m].begin(), lists[m].end());
        start[m + 1] = std::int32_t(inc.size());
    }
    std::vector<float> share(slots + 1);
    std::uniform_real_distribution<float> u(-1.f, 1.f);
    for (float& x : share)
        x = u(rng) * std::pow(10.f, float(int(rng() % 9)) - 4.f);
    share[slots] = -0.f;
    const int slices = masses / 8 + 1;
    std::vector<std::int32_t> sliceStart(slices), width(slices), rows(2 * slots + 2 * 8 * slices);
    mss::linkkernel::buildSlices(masses, start.data(), inc.data(), slots, sliceStart.data(), width.data(),
                                 rows.data());
    EXPECT_EQ(width[1], -1); // the hub's slice
    EXPECT_GE(width[0], 0);
    EXPECT_GE(width[2], 0);
    ASSERT_TRUE(lists[20].empty() && lists[23].empty());
    expectListSums(lists, share, start, inc, sliceStart, width, rows, nullptr, nullptr, rng, u);
}

// ---- NLlinks (pmpd's nonlinear links: Pow, L0, Lmin, Lmax) through the two-pass kernel ----

template <int Dim, typename Real> void compareNLKernels(std::uint32_t seed, const Setup& setup, int linkCount) {
    const int masses = 48, startNL = 120, cap = 420;
    const std::vector<Variant> kernels = kernelVariants();
    const mss::Capacity capacity = capacityFor(masses + 8, cap, cap);
    Net<Dim, Real> ref(capacity, Kernel::Scalar);
    std::vector<Net<Dim, Real>*> nets;
    for (const Variant& k : kernels)
        nets.push_back(new Net<Dim, Real>(capacity, k.kernel, k.pass2));
    auto all = [&](auto fn) {
        fn(ref.net);
        for (auto* n : nets)
            fn(n->net);
    };
    all([&](mss::Network<Dim, Real>& n) { buildModel(n, seed, setup, masses, linkCount, startNL); });
    static const float kZero = 0.f;
    mss::Signal silence { &kZero, 0 };
    std::uint32_t editSeed = seed ^ 0x85ebca6bu;
    int gatedOut = 0, gatedIn = 0;
    for (int step = 0; step < 3000; ++step) {
        if (step % 250 == 125 && ref.net.numNLLinks() + 8 <= cap) { // live edits: NLlinks and links added
            ++editSeed;
            all([&](mss::Network<Dim, Real>& n) {
                std::mt19937 rng(editSeed);
                addRandomNL(n, rng, masses, 6);
                if (n.numLinks() + 1 <= cap) {
                    const int a = int(rng() % masses), b = int(rng() % masses);
                    n.addLink(a, b, 0.01f, 0.001f, 0.5f, n.currentLength(a, b));
                }
            });
        }
        if (step == 1700) // rebuilt from nothing, as after pmpd's reset
            all([&](mss::Network<Dim, Real>& n) {
                n.clear();
                buildModel(n, seed + 1, setup, masses, linkCount / 2, startNL / 2);
            });
        all([&](mss::Network<Dim, Real>& n) { n.process(&silence, nullptr, 0, nullptr, 0, 1, 1); });
        for (std::size_t v = 0; v < nets.size(); ++v) {
            ASSERT_TRUE(sameState(ref.net, nets[v]->net))
                << "kernel " << int(kernels[v].kernel) << ", pass 2 " << int(kernels[v].pass2) << " differs from the scalar loop at step " << step;
        }
        if (step % 100 == 0) // the gates really cut links off and let others act
            for (int i = 0; i < ref.net.numNLLinks(); ++i) {
                const Real g = ref.net.nlStore(i);
                const bool in = ref.net.nlLMin(i) < g && g < ref.net.nlLMax(i);
                (in ? gatedIn : gatedOut) += 1;
            }
    }
    EXPECT_TRUE(movingAndFinite(ref.net));
    EXPECT_GT(gatedOut, 100);
    EXPECT_GT(gatedIn, 100);
    for (auto* n : nets)
        delete n;
}

template <typename T> class NLLinkKernel : public ::testing::Test {};
TYPED_TEST_SUITE(NLLinkKernel, Cases);

TYPED_TEST(NLLinkKernel, PmpdStepMatchesScalarLoop) {
    for (std::uint32_t seed : { 1u, 2u })
        compareNLKernels<TypeParam::kDim, typename TypeParam::Real>(seed, kPmpd, 110);
}

TYPED_TEST(NLLinkKernel, NLLinksAloneMatchScalarLoop) {
    compareNLKernels<TypeParam::kDim, typename TypeParam::Real>(4u, kPmpd, 0);
}

TYPED_TEST(NLLinkKernel, ControlOrderMatchesScalarLoop) {
    compareNLKernels<TypeParam::kDim, typename TypeParam::Real>(7u, kControl, 110);
}

TYPED_TEST(NLLinkKernel, VelocityDampingMatchesScalarLoop) {
    compareNLKernels<TypeParam::kDim, typename TypeParam::Real>(11u, kVerlet, 110);
}

// The grids of addGridLinks as NLlinks (gathered: the NLlinks' tier finds no runs), each
// with its own Pow and gate, next to the same grids as links (stencil runs and fans),
// pass 2 from the lists and scattered, against the scalar loop, with NLlinks added live.
TYPED_TEST(NLLinkKernel, GridsMatchScalarLoop) {
    compareNLKernels<TypeParam::kDim, typename TypeParam::Real>(43u, kGrids, 110);
    compareNLKernels<TypeParam::kDim, typename TypeParam::Real>(47u, kGridsVerlet, 110);
}

// linear links in the chain case (a string) with NLlinks in the two-pass kernel
TYPED_TEST(NLLinkKernel, StringWithNLLinksMatchesScalarLoop) {
    compareNLKernels<TypeParam::kDim, typename TypeParam::Real>(5u, kString, 0);
}

// The power's Pow == 1 shortcut (K |e| in double, rounded once) is pow(|e|, 1) bit for
// bit: ~9e6 floats |e| spread over every binade (every float was checked once, outside
// the suite: none differs), and doubles around every binade's edges.
TEST(NLLinkKernel, PowerOfOneIsExact) {
    std::uint64_t differ = 0;
    for (std::uint64_t u = 0; u <= 0x7f800000u; u += 1 + (u >> 20)) { // every float below 2^-126, then sparser
        const std::uint32_t w = std::uint32_t(u);
        float f;
        std::memcpy(&f, &w, sizeof f);
        const double y = double(f), p = std::pow(y, 1.0);
        differ += std::memcmp(&y, &p, sizeof y) != 0;
    }
    for (int e = -1074; e <= 1023; ++e) {
        double y = std::ldexp(1.0, e);
        for (int j = 0; j < 4; ++j) {
            const double lo = std::nextafter(y, 0.0);
            const double q = std::pow(y, 1.0), r = std::pow(lo, 1.0);
            differ += std::memcmp(&y, &q, sizeof y) != 0;
            differ += std::memcmp(&lo, &r, sizeof y) != 0;
            y = std::nextafter(y, HUGE_VAL);
        }
    }
    EXPECT_EQ(differ, 0u);
    // and the kernel's shortcut against the scalar power, on both signs and both precisions
    for (float e : { 0.f, -0.f, 1e-30f, -2.5f, 3.f, 1e30f, -7.25e-3f })
        for (float K : { 0.1f, -0.3f, 0.f, 1e20f }) {
            const float want = mss::linkkernel::nlPower<float>(K, e, 1.f);
            const float f1 = float(double(K) * double(std::fabs(e)));
            const float got = e < 0 ? -f1 : f1;
            EXPECT_EQ(0, std::memcmp(&want, &got, sizeof want)) << K << " " << e;
        }
}

// The float state's powers without std::pow (Pow 0.5, 1.5, 2, 3; linkkernel::
// nlFastPowers) are std::pow's wherever they are taken, and they are taken almost
// everywhere: random arguments over 60 binades, both signs of e and K, and the edges
// (0, -0, subnormal, huge, inf, NaN: std::pow for the non-finite ones).
TEST(NLLinkKernel, FastPowersAreStdPow) {
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> mant(1.f, 2.f), kk(-2.f, 2.f);
    const int n = mss::linkkernel::kNLChunk;
    std::vector<float> e(n), K(n), pw(n), Pf(n);
    std::vector<std::int32_t> ok(n);
    long wrong = 0;
    const float edges[] = { 0.f, -0.f, 1e-45f, -1e-40f, 3e38f, -1e30f, HUGE_VALF, -HUGE_VALF, NAN };
    for (float p : { 1.5f, 3.f, 2.f, 0.5f, 1.25f }) {
        long taken = 0, total = 0;
        for (int rep = 0; rep < 4000; ++rep) {
            for (int i = 0; i < n; ++i) {
                e[i] = std::ldexp(mant(rng), int(rng() % 60) - 30) * (rng() % 2 ? 1.f : -1.f);
                K[i] = i % 17 == 0 ? 0.f : kk(rng) * std::pow(10.f, float(int(rng() % 7)) - 3.f);
                pw[i] = p;
            }
            if (rep == 0)
                for (int i = 0; i < 9; ++i)
                    e[i] = edges[i];
            mss::linkkernel::nlFastPowers<float>(n, e.data(), K.data(), pw.data(), Pf.data(), ok.data());
            for (int i = 0; i < n; ++i) {
                ++total;
                if (!ok[i])
                    continue;
                ++taken;
                const float want = mss::linkkernel::nlPower<float>(K[i], e[i], p);
                wrong += std::memcmp(&want, &Pf[i], sizeof want) != 0;
            }
            if (rep == 0)
                for (int i = 6; i < 9; ++i) { // inf and NaN arguments: std::pow
                    EXPECT_EQ(ok[i], 0) << e[i];
                }
        }
        if (p == 1.25f) {
            EXPECT_EQ(taken, 0) << "Pow 1.25 has no shortcut";
        } else {
            EXPECT_GT(taken, total - total / 10000 - 3) << p; // all but a few (inf, NaN: 3)
    }
    EXPECT_EQ(wrong, 0);
        }
    // double state: always std::pow
    std::vector<double> ed(n, 1.5), Pd(n);
    mss::linkkernel::nlFastPowers<double>(n, ed.data(), K.data(), pw.data(), Pd.data(), ok.data());
    for (int i = 0; i < n; ++i) {
        EXPECT_EQ(ok[i], 0);
    }
}

// ---- xlinks (every law but the hinge) through the two-pass kernel ----

// The xlinks' state the step changes (lPrev, force, L0 by creep, active and broken by
// breaking), bit for bit.
template <int Dim, typename Real> bool sameXLinks(const mss::Network<Dim, Real>& p, const mss::Network<Dim, Real>& q) {
    if (p.numXLinks() != q.numXLinks())
        return false;
    for (int i = 0; i < p.numXLinks(); ++i) {
        const auto &a = p.xlink(i), &b = q.xlink(i);
        if (std::memcmp(&a.lPrev, &b.lPrev, sizeof a.lPrev) || std::memcmp(&a.force, &b.force, sizeof a.force)
            || std::memcmp(&a.L0, &b.L0, sizeof a.L0) || a.active != b.active || a.broken != b.broken)
            return false;
    }
    return true;
}

struct XCounts {
    int broken = 0, gatedOut = 0, gatedIn = 0, laws[int(mss::LawKind::Count)] = {};
};

// Random networks with linear links, NLlinks and xlinks of every kernel law; xlinks
// added, deleted, reconnected and switched on and off every 250 steps, the network
// cleared and rebuilt at step 1700; every kernel variant against the scalar loop, state,
// xlinks and the queue of broken links, after each of 3000 steps.
template <int Dim, typename Real> void compareXKernels(std::uint32_t seed, const Setup& setup, int linkCount,
                                                       int nlCount, XCounts& counts) {
    const int masses = 48, startX = 150, cap = 400;
    const std::vector<Variant> kernels = kernelVariants();
    const mss::Capacity capacity = capacityFor(masses + 8, cap, cap, cap);
    Net<Dim, Real> ref(capacity, Kernel::Scalar);
    std::vector<std::unique_ptr<Net<Dim, Real>>> nets;
    for (const Variant& k : kernels)
        nets.emplace_back(new Net<Dim, Real>(capacity, k.kernel, k.pass2));
    auto all = [&](auto fn) {
        fn(ref.net);
        for (auto& n : nets)
            fn(n->net);
    };
    all([&](mss::Network<Dim, Real>& n) { buildModel(n, seed, setup, masses, linkCount, nlCount, startX); });
    static const float kZero = 0.f;
    mss::Signal silence { &kZero, 0 };
    std::uint32_t editSeed = seed ^ 0x27d4eb2fu;
    for (int step = 0; step < 3000; ++step) {
        if (step % 250 == 125) {
            ++editSeed;
            all([&](mss::Network<Dim, Real>& n) {
                std::mt19937 rng(editSeed);
                if (n.numXLinks() + 6 <= cap)
                    addRandomX(n, rng, masses, 6, setup.hinges);
                const int x = int(rng() % n.numXLinks());
                n.removeXLink(x);
                const int y = int(rng() % n.numXLinks()), m1 = int(rng() % masses), m2 = int(rng() % masses);
                n.setXEnds(y, m1, m2);
                for (int j = 0; j < 3; ++j) { // broken ones back on, others off
                    const int z = int(rng() % n.numXLinks());
                    n.setXActive(z, !n.xlink(z).active);
                }
            });
        }
        if (step == 1700) // rebuilt from nothing, as after pmpd's reset
            all([&](mss::Network<Dim, Real>& n) {
                n.clear();
                buildModel(n, seed + 1, setup, masses, linkCount / 2, nlCount / 2, startX / 2);
            });
        all([&](mss::Network<Dim, Real>& n) { n.process(&silence, nullptr, 0, nullptr, 0, 1, 1); });
        int want[64], got[64];
        const int nw = ref.net.takeBroken(want, 64), lostW = ref.net.takeBrokenLost();
        counts.broken += nw;
        for (std::size_t v = 0; v < nets.size(); ++v) {
            ASSERT_TRUE(sameState(ref.net, nets[v]->net))
                << "kernel " << int(kernels[v].kernel) << ", pass 2 " << int(kernels[v].pass2) << " differs from the scalar loop at step " << step;
            ASSERT_TRUE(sameXLinks(ref.net, nets[v]->net))
                << "kernel " << int(kernels[v].kernel) << ", pass 2 " << int(kernels[v].pass2) << ": xlinks differ from the scalar loop's at step " << step;
            const int ng = nets[v]->net.takeBroken(got, 64), lostG = nets[v]->net.takeBrokenLost();
            ASSERT_EQ(nw, ng) << "step " << step;
            ASSERT_EQ(lostW, lostG);
            for (int j = 0; j < nw; ++j) {
                ASSERT_EQ(want[j], got[j]) << "broken queue, step " << step;
            }
        }
        if (step % 100 == 0)
            for (int i = 0; i < ref.net.numXLinks(); ++i) {
                const auto& l = ref.net.xlink(i);
                if (!l.active)
                    continue;
                const bool in = l.lPrev >= l.lMin && l.lPrev < l.lMax && l.lPrev != 0;
                (in ? counts.gatedIn : counts.gatedOut) += 1;
                if (in && l.force != 0)
                    ++counts.laws[l.kind];
            }
    }
    EXPECT_TRUE(movingAndFinite(ref.net));
}

template <typename T> class XLinkKernel : public ::testing::Test {};
TYPED_TEST_SUITE(XLinkKernel, Cases);

// Each law acts (a force that is not 0, inside the gate), some links break, the gates
// cut some off.
template <int Dim, typename Real>
void expectEveryLaw(std::uint32_t seed, const Setup& setup, int linkCount, int nlCount) {
    XCounts c;
    compareXKernels<Dim, Real>(seed, setup, linkCount, nlCount, c);
    EXPECT_GT(c.broken, 0);
    EXPECT_GT(c.gatedOut, 50);
    EXPECT_GT(c.gatedIn, 500);
    for (mss::LawKind k : { mss::LawKind::Table, mss::LawKind::Power, mss::LawKind::TLink, mss::LawKind::Pluck,
                            mss::LawKind::Bow, mss::LawKind::Clipped, mss::LawKind::Saturating })
        EXPECT_GT(c.laws[int(k)], 20) << "law " << int(k);
}

TYPED_TEST(XLinkKernel, PmpdStepMatchesScalarLoop) {
    for (std::uint32_t seed : { 1u, 2u })
        expectEveryLaw<TypeParam::kDim, typename TypeParam::Real>(seed, kPmpd, 110, 60);
}

TYPED_TEST(XLinkKernel, XLinksAloneMatchScalarLoop) {
    expectEveryLaw<TypeParam::kDim, typename TypeParam::Real>(4u, kPmpd, 0, 0);
}

TYPED_TEST(XLinkKernel, ControlOrderMatchesScalarLoop) {
    expectEveryLaw<TypeParam::kDim, typename TypeParam::Real>(7u, kControl, 110, 60);
}

TYPED_TEST(XLinkKernel, VelocityDampingMatchesScalarLoop) {
    // Verlet: two force evaluations per step, creep weighted by each one's share
    expectEveryLaw<TypeParam::kDim, typename TypeParam::Real>(11u, kVerlet, 110, 60);
}

TYPED_TEST(XLinkKernel, StringWithXLinksMatchesScalarLoop) {
    expectEveryLaw<TypeParam::kDim, typename TypeParam::Real>(5u, kString, 0, 0);
}

template <int Dim, typename Real> typename mss::Network<Dim, Real>::XLinkType powerXLink(
    const mss::Network<Dim, Real>& net, int a, int b, float K, float D, float L0) {
    typename mss::Network<Dim, Real>::XLinkType l {};
    l.kind = int(mss::LawKind::Power);
    l.a = a;
    l.b = b;
    l.c = -1;
    l.K = K;
    l.D = D;
    l.pow = 1.f;
    l.L0 = L0;
    l.lMin = mss::kDefaultMin;
    l.lMax = mss::kDefaultMax;
    l.active = 1;
    l.lPrev = net.xLength(l);
    return l;
}

// ---- hinges (pmpd2d, 2D) through the two-pass kernel (linkkernel::xHingePass) ----

// Random 2D networks mixing hinges with every other law (and links, NLlinks), xlinks and
// hinges added, deleted, reconnected and switched on and off while playing, the network
// cleared and rebuilt: every kernel variant against the scalar loop, state, xlinks and the
// queue of broken links, after each step; each law acts, hinges included.
template <typename Real> void expectHinges(std::uint32_t seed, Setup setup, int linkCount, int nlCount) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed << ", scheme " << int(setup.scheme) << ", order "
                                      << int(setup.order));
    setup.hinges = true;
    XCounts c;
    compareXKernels<2, Real>(seed, setup, linkCount, nlCount, c);
    EXPECT_GT(c.broken, 0);
    EXPECT_GT(c.gatedOut, 50);
    EXPECT_GT(c.gatedIn, 500);
    for (mss::LawKind k : { mss::LawKind::Table, mss::LawKind::Power, mss::LawKind::TLink, mss::LawKind::Pluck,
                            mss::LawKind::Bow, mss::LawKind::Clipped, mss::LawKind::Saturating, mss::LawKind::Hinge })
        EXPECT_GT(c.laws[int(k)], 20) << "law " << int(k);
}

const Setup kForestRuth { mss::StepOrder::Audio, mss::Scheme::ForestRuth, 1 }; // Damping::Velocity, creep weighted
const Setup kImplicit { mss::StepOrder::Audio, mss::Scheme::Implicit, 1 };

template <typename Real> void everyHingeCase() {
    for (std::uint32_t seed : { 1u, 2u })
        expectHinges<Real>(seed, kPmpd, 110, 60);
    expectHinges<Real>(4u, kPmpd, 0, 0); // xlinks alone
    expectHinges<Real>(7u, kControl, 110, 60);
    expectHinges<Real>(11u, kVerlet, 110, 60);
    expectHinges<Real>(13u, kForestRuth, 110, 60);
    expectHinges<Real>(17u, kImplicit, 110, 60);
    expectHinges<Real>(5u, kString, 0, 0);
}

TEST(XLinkKernel, HingesMatchScalarLoopFloat) { everyHingeCase<float>(); }
TEST(XLinkKernel, HingesMatchScalarLoopDouble) { everyHingeCase<double>(); }

// The kernel takes a network with hinges (before, every xlink of such a network took the
// scalar loop): hinges at their edge cases, an angle of exactly 0 (three masses in a row,
// the gate's th != 0), an arm of length 0 (a on b), a = c, an inactive hinge, a hinge that
// breaks (its angle past breakLength), a hinge whose torque is bounded, next to other
// xlinks on the same masses; the same samples as the scalar loop, before and after hinges
// are deleted and added while playing.
template <typename Real> void hingesTakeTheKernel() {
    using X = typename mss::Network<2, Real>::XLinkType;
    std::vector<Kernel> kernels = { Kernel::Sse2 };
    if (mss::linkkernel::supported(Kernel::Avx2))
        kernels.push_back(Kernel::Avx2);
    const mss::Capacity cap = capacityFor(16, 16, 16, 40);
    Net<2, Real> ref(cap, Kernel::Scalar);
    std::vector<std::unique_ptr<Net<2, Real>>> nets;
    for (Kernel k : kernels)
        nets.emplace_back(new Net<2, Real>(cap, k));
    auto all = [&](auto fn) {
        fn(ref.net);
        for (auto& n : nets)
            fn(n->net);
    };
    auto hinge = [](const mss::Network<2, Real>& n, int a, int b, int c, float K, float D) {
        X h {};
        h.kind = int(mss::LawKind::Hinge);
        h.a = a;
        h.b = b;
        h.c = c;
        h.K = K;
        h.D = D;
        h.pow = 1.f;
        h.lMin = -4.f;
        h.lMax = 4.f;
        h.active = 1;
        h.lPrev = h.L0 = float(n.xLength(h));
        return h;
    };
    all([&](mss::Network<2, Real>& n) {
        const float xy[10][2] = { { 0, 0 }, { 1, 0 }, { 2, 0 }, { 1, 1 }, { 0.5f, 2 },
                                  { 1, 0 }, { 3, 1 }, { 2, 2.5f }, { -1, 1 }, { 0, -1 } };
        for (int m = 0; m < 10; ++m) {
            float x[3] = { xy[m][0], xy[m][1], 0 };
            n.addMass(m == 9 ? 0.f : 1.f + 0.1f * float(m), x, 0.001f);
        }
        n.addXLink(powerXLink(n, 0, 3, 0.01f, 0.001f, 0.8f));
        X h0 = hinge(n, 0, 1, 2, 0.02f, 0.01f); // masses 0, 1, 2 in a row: the angle is pi, not 0
        h0.L0 = 2.5f;
        n.addXLink(h0);
        X h1 = hinge(n, 2, 1, 0, 0.01f, 0.f); // 2, 1, 0 in a row the other way
        n.addXLink(h1);
        X z = hinge(n, 0, 1, 2, 0.01f, 0.f); // a = c side: 5 sits on 1 (an arm of length 0)
        z.a = 5;
        z.lPrev = float(n.xLength(z));
        n.addXLink(z);
        X same = hinge(n, 3, 1, 3, 0.01f, 0.f); // a = c: the angle 0, gated off
        n.addXLink(same);
        X bent = hinge(n, 4, 3, 6, 0.03f, 0.005f);
        bent.L0 = bent.L0 + 0.7f;
        bent.fMax = 0.004f; // bounded torque
        n.addXLink(bent);
        X off = hinge(n, 7, 6, 8, 0.05f, 0.f);
        off.active = 0;
        n.addXLink(off);
        X brk = hinge(n, 8, 0, 7, 0.02f, 0.f);
        brk.L0 = brk.L0 - 1.f;
        brk.breakForce = 0.01f; // its torque, 0.02, breaks it at the first step
        n.addXLink(brk);
        X pw = hinge(n, 6, 7, 4, 0.02f, 0.002f);
        pw.pow = 1.5f;
        pw.L0 = pw.L0 - 0.5f;
        pw.creep = 0.01f;
        n.addXLink(pw);
        n.addXLink(powerXLink(n, 1, 3, 0.02f, 0.001f, 0.9f)); // on hinge 0's middle mass
        n.addLink(2, 9, 0.01f, 0.001f, 2.f, n.currentLength(2, 9));
        n.addNLLink(3, 4, 0.01f, 0.f, 1.5f, 1.f, mss::kDefaultMin, mss::kDefaultMax, n.currentLength(3, 4));
    });
    for (auto& n : nets) {
        EXPECT_TRUE(n->net.xLinksTwoPass()) << "the kernel takes a network with hinges";
    }
    EXPECT_FALSE(ref.net.xLinksTwoPass());
    static const float kZero = 0.f;
    mss::Signal silence { &kZero, 0 };
    int broke = 0;
    for (int step = 0; step < 900; ++step) {
        if (step == 300) // delLink of a hinge and of a power link, a hinge added
            all([&](mss::Network<2, Real>& n) {
                n.removeXLink(2);
                n.removeXLink(0);
                n.addXLink(hinge(n, 9, 2, 4, 0.01f, 0.002f));
            });
        if (step == 600) // the inactive hinge switched on
            all([&](mss::Network<2, Real>& n) { n.setXActive(4, true); });
        all([&](mss::Network<2, Real>& n) { n.process(&silence, nullptr, 0, nullptr, 0, 1, 1); });
        int want[64], got[64];
        const int nw = ref.net.takeBroken(want, 64);
        broke += nw;
        for (std::size_t v = 0; v < nets.size(); ++v) {
            ASSERT_TRUE(sameState(ref.net, nets[v]->net)) << "kernel " << int(kernels[v]) << ", step " << step;
            ASSERT_TRUE(sameXLinks(ref.net, nets[v]->net)) << "kernel " << int(kernels[v]) << ", step " << step;
            ASSERT_TRUE(nets[v]->net.xLinksTwoPass());
            ASSERT_EQ(nets[v]->net.takeBroken(got, 64), nw);
            for (int j = 0; j < nw; ++j) {
                ASSERT_EQ(want[j], got[j]);
            }
        }
    }
    EXPECT_EQ(broke, 1) << "the hinge with a breaking angle broke";
    EXPECT_TRUE(movingAndFinite(ref.net));
    int acting = 0;
    for (int i = 0; i < ref.net.numXLinks(); ++i)
        acting += ref.net.xlink(i).kind == int(mss::LawKind::Hinge) && ref.net.xlink(i).force != 0;
    EXPECT_GE(acting, 3) << "hinges act";
}

// The hinge kernel's wrap (linkkernel::xWrap, fmod's exact cases without std::fmod) is
// law::wrapAngle (pmpd2d's fmodf wrap) bit for bit wherever it says so, and says so for
// every argument a hinge gives it (|a| < 2.5 pi); the edges: +-pi', +-3 pi', 0, -0, the
// largest values it takes, inf and NaN (std::fmod).
template <typename Real> void expectWrapIsWrapAngle() {
    std::mt19937 rng(31);
    std::uniform_real_distribution<double> u(-1., 1.);
    const Real pi = Real(3.1415926f);
    std::vector<Real> args = { Real(0), -Real(0), pi, -pi, 3 * pi, -3 * pi, 2 * pi, -2 * pi, 4 * pi, -4 * pi,
                               Real(HUGE_VAL), -Real(HUGE_VAL), Real(NAN), Real(1e-40), -Real(1e-40) };
    for (Real b : { pi, 3 * pi, -pi, -3 * pi, 2 * pi, -2 * pi }) // around the edges, ulp by ulp
        for (int k = 0; k < 8; ++k) {
            args.push_back(b);
            args.push_back(-b);
            b = std::nextafter(b, Real(0));
        }
    for (int j = 0; j < 2000000; ++j)
        args.push_back(Real(u(rng) * (j % 4 == 0 ? 20. : 3. * 3.1415926)));
    long differ = 0, fallback = 0;
    for (Real a : args) {
        std::int32_t ok;
        const Real got = mss::linkkernel::xWrap(a, ok), want = mss::law::wrapAngle(a);
        if (!ok) {
            ++fallback;
            EXPECT_FALSE(std::fabs(a) < Real(2.5) * pi) << a;
            continue;
        }
        differ += std::memcmp(&got, &want, sizeof got) != 0;
    }
    EXPECT_EQ(differ, 0);
    EXPECT_GT(fallback, 3); // inf, NaN, the large ones
}

TEST(XLinkKernel, HingeWrapIsWrapAngle) {
    expectWrapIsWrapAngle<float>();
    expectWrapIsWrapAngle<double>();
}

TEST(XLinkKernel, KernelTakesHingesFloat) { hingesTakeTheKernel<float>(); }
TEST(XLinkKernel, KernelTakesHingesDouble) { hingesTakeTheKernel<double>(); }

// ---- live structure (issue 16 item 2): edits while playing ----
//
// A model played while masses, links, NLlinks and xlinks are added and masses (with the
// links they take along) and xlinks deleted between steps, with the two-pass kernels
// on: it must give, step for step and bit for bit, (1) the same model and edits on the
// one-link-at-a-time loop (Kernel::Scalar), and (2) after each edit, the model built at
// once in its edited form (a fresh network: every element created in the live one's
// order, its state copied), whose incidence lists are built from nothing, where the
// live one's were kept up by the edits (tail, merge, rebuild after delMass, slices
// rebuilt a budget per step).

template <int Dim, typename Real> void copyBuiltAtOnce(const mss::Network<Dim, Real>& from,
                                                       mss::Network<Dim, Real>& to) {
    to.clear();
    for (int t = 0; t < from.numTables(); ++t)
        to.bindTable(to.addTable(from.table(t).source), from.table(t).data, from.table(t).size, from.table(t).stride);
    to.setStepOrder(from.stepOrder());
    to.setScheme(from.scheme(), from.substeps());
    for (int m = 0; m < from.numMasses(); ++m) {
        float x[3] = { 0, 0, 0 };
        to.addMass(from.massM(m), x, from.dEnv(m), from.dEnvOffset(m));
        for (int k = 0; k < Dim; ++k)
            to.setStateExact(k, m, from.position(k, m), from.velocity(k, m), from.force(k, m));
    }
    for (int i = 0; i < from.numLinks(); ++i) {
        to.addLink(from.linkA(i), from.linkB(i), from.linkK(i), from.linkD(i), from.linkRest(i), 0.f);
        to.setLinkPrev(i, from.linkPrev(i));
    }
    for (int i = 0; i < from.numNLLinks(); ++i) {
        to.addNLLink(from.nlA(i), from.nlB(i), from.nlK(i), from.nlD(i), from.nlPow(i), from.nlRest(i),
                     from.nlLMin(i), from.nlLMax(i), 0.f);
        to.setNLStore(i, from.nlStore(i));
    }
    for (int i = 0; i < from.numXLinks(); ++i)
        to.addXLink(from.xlink(i));
}

// The networks of the live-edit tests: the scalar loop (ref), and for every variant of
// the kernels one network edited live and its twin built at once after each edit.
template <int Dim, typename Real> struct LiveRig {
    std::vector<Variant> kernels = kernelVariants();
    Net<Dim, Real> ref;
    std::vector<std::unique_ptr<Net<Dim, Real>>> live, fresh;
    explicit LiveRig(const mss::Capacity& cap): ref(cap, Kernel::Scalar) {
        for (const Variant& k : kernels) {
            live.emplace_back(new Net<Dim, Real>(cap, k.kernel, k.pass2));
            fresh.emplace_back(new Net<Dim, Real>(cap, k.kernel, k.pass2));
        }
    }
    // fn on the scalar loop's network and every live one (edits the twins do not see)
    template <typename Fn> void all(Fn fn) {
        fn(ref.net);
        for (auto& n : live)
            fn(n->net);
    }
    void rebuildFresh() {
        for (std::size_t v = 0; v < live.size(); ++v)
            copyBuiltAtOnce(live[v]->net, fresh[v]->net);
    }
    // One step of every network; false, with a failure, if a live network differs from
    // the scalar loop or from its twin.
    bool step(int step) {
        static const float kZero = 0.f;
        mss::Signal silence { &kZero, 0 };
        all([&](mss::Network<Dim, Real>& n) { n.process(&silence, nullptr, 0, nullptr, 0, 1, 1); });
        for (auto& n : fresh)
            n->net.process(&silence, nullptr, 0, nullptr, 0, 1, 1);
        for (std::size_t v = 0; v < live.size(); ++v) {
            const char* what = !sameState(ref.net, live[v]->net)          ? "the scalar loop"
                               : !sameState(fresh[v]->net, live[v]->net) ? "the model built at once"
                                                                          : nullptr;
            if (what) {
                ADD_FAILURE() << "kernel " << int(kernels[v].kernel) << ", pass 2 " << int(kernels[v].pass2)
                              << ", edited live, differs from " << what << " at step " << step;
                return false;
            }
        }
        return true;
    }
};

template <int Dim, typename Real> void compareLiveEdits(std::uint32_t seed, const Setup& setup, int bigMasses = 0) {
    const int masses = bigMasses ? bigMasses : 40;
    const int links = bigMasses ? 3 * bigMasses : 100, nl = bigMasses ? bigMasses : 60;
    mss::Capacity cap = capacityFor(masses + 40, links + 2400, nl + 400); // room for the burst
    cap.xLinks = 200;
    cap.tables = 2;
    LiveRig<Dim, Real> rig(cap);
    auto all = [&](auto fn) { rig.all(fn); };
    const auto& ref = rig.ref;
    all([&](mss::Network<Dim, Real>& n) { buildModel(n, seed, setup, masses, links, nl, 30); });
    auto rebuildFresh = [&] { rig.rebuildFresh(); };
    rebuildFresh();
    std::uint32_t editSeed = seed ^ 0xc2b2ae35u;
    int removedMasses = 0, removedX = 0, addedLinks = 0;
    const int steps = bigMasses ? 400 : 2400;
    for (int step = 0; step < steps; ++step) {
        const int phase = step % 60;
        if (phase == 17 || phase == 18 || phase == 43) { // edits between steps, on two steps running
            ++editSeed;
            all([&](mss::Network<Dim, Real>& n) {
                std::mt19937 rng(editSeed);
                const int kind = int(editSeed % 5);
                const int nm = n.numMasses();
                if (kind == 0 && nm > 12) { // delMass: a mass and every link to it
                    int m = int(rng() % nm);
                    for (int tries = 0; tries < 8 && n.deletionBlocker(0, m); ++tries)
                        m = int(rng() % nm);
                    if (!n.deletionBlocker(0, m) && n.removeMass(m) && &n == &ref.net)
                        ++removedMasses;
                } else if (kind == 1) { // a mass and links to it
                    float x[3] = { float(rng() % 7) - 3.f, float(rng() % 5) - 2.f, 0.5f };
                    const int m = n.addMass(1.5f, x);
                    if (m >= 0)
                        for (int j = 0; j < 3; ++j) {
                            const int b = int(rng() % nm);
                            n.addLink(m, b, 0.01f, 0.002f, 0.8f, n.currentLength(m, b));
                        }
                } else if (kind == 2) { // links, repeated pairs and a self-link among them
                    for (int j = 0; j < 5; ++j) {
                        const int a = int(rng() % nm), b = j == 3 ? a : int(rng() % nm);
                        if (n.addLink(a, b, float(rng() % 60) * 1e-3f, 0.001f, 0.6f, n.currentLength(a, b)) >= 0
                            && &n == &ref.net)
                            ++addedLinks;
                    }
                } else if (kind == 3) { // NLlinks
                    addRandomNL(n, rng, nm, 4);
                } else { // xlinks: added (every law), one deleted (pmpd's delLink), one
                         // reconnected (setEnd), one switched on or off (setActive)
                    const int a = int(rng() % nm), b = int(rng() % nm);
                    n.addXLink(powerXLink(n, a, b, 0.01f, 0.f, 0.3f));
                    addRandomX(n, rng, nm, 2, setup.hinges);
                    if (n.numXLinks() > 3) {
                        const int x = int(rng() % n.numXLinks());
                        if (!n.deletionBlocker(1, x) && n.removeXLink(x) && &n == &ref.net)
                            ++removedX;
                        const int y = int(rng() % n.numXLinks()), m1 = int(rng() % nm), m2 = int(rng() % nm);
                        n.setXEnds(y, m1, m2);
                        const int z = int(rng() % n.numXLinks());
                        n.setXActive(z, !n.xlink(z).active);
                    }
                }
            });
            rebuildFresh();
        }
        if (bigMasses && step == 100) { // a burst past the tail's bound: merged into the lists
            all([&](mss::Network<Dim, Real>& n) {
                std::mt19937 rng(seed * 131u);
                if (setup.grids) // a 38 x 20 mesh's links (1,462), merged with the rest as a tail
                    for (int j = 0; j < 20; ++j)
                        for (int i = 0; i < 38; ++i) {
                            const int m = 1000 + j * 38 + i;
                            if (i + 1 < 38) {
                                EXPECT_GE(n.addLink(m, m + 1, 0.005f, 0.001f, 0.6f, n.currentLength(m, m + 1)), 0);
                            }
                            if (j + 1 < 20) {
                                EXPECT_GE(n.addLink(m, m + 38, 0.005f, 0.001f, 0.6f, n.currentLength(m, m + 38)), 0);
                            }
                        }
                for (int j = setup.grids ? 1462 : 0; j < 1600; ++j) {
                    const int a = int(rng() % n.numMasses()), b = int(rng() % n.numMasses());
                    EXPECT_GE(n.addLink(a, b, 0.005f, 0.001f, 0.6f, n.currentLength(a, b)), 0);
                }
            });
            rebuildFresh();
        }
        if (step == steps / 2) // rebuilt from nothing, as after pmpd's reset
            all([&](mss::Network<Dim, Real>& n) {
                n.clear();
                buildModel(n, seed + 1, setup, masses, links / 2, nl / 2, 15);
            });
        if (step == steps / 2)
            rebuildFresh();
        if (!rig.step(step))
            return;
    }
    EXPECT_TRUE(movingAndFinite(ref.net));
    EXPECT_GT(removedMasses, 0);
    EXPECT_GT(removedX, 0);
    EXPECT_GT(addedLinks, 0);
}

// A grid's links added live past the tail's bound (a merge of the tail alone): the runs
// before the merge keep their slots, the tail's own runs are found at the merge, and the
// links added after it wait in the tail, gathered. Every kernel against the scalar loop,
// step by step, and against the same network built at once.
template <int Dim, typename Real> void compareGridTailMerge(bool nlLinks) {
    const int masses = 1000;
    mss::Capacity cap = capacityFor(masses, 2600, nlLinks ? 2600 : 0);
    LiveRig<Dim, Real> rig(cap);
    std::mt19937 rng(53u);
    std::uniform_real_distribution<float> jitter(-0.2f, 0.2f);
    std::vector<std::array<float, 3>> pos;
    for (int m = 0; m < masses; ++m) // a 40 x 25 grid, masses in raster order
        pos.push_back({ float(m % 40) + jitter(rng), float(m / 40) + jitter(rng), jitter(rng) });
    // rows [j0, j1) of the mesh on the grid, point by point, each point's links along x
    // then y: links, or NLlinks (Pow 1.5, one in three gated)
    auto mesh = [&](mss::Network<Dim, Real>& n, int j0, int j1) {
        auto link = [&](int a, int b) {
            if (!nlLinks) {
                n.addLink(a, b, 0.05f, 0.01f, 1.f, n.currentLength(a, b));
                return;
            }
            const bool gated = (a + b) % 3 == 0;
            const float lMin = gated ? (Dim == 1 ? -1.1f : 0.9f) : mss::kDefaultMin;
            const float lMax = gated ? (Dim == 1 ? 1.1f : 1.1f) : mss::kDefaultMax;
            const float store = Dim == 1 ? (n.position(0, a) - n.position(0, b)) - 1.f : n.currentLength(a, b);
            n.addNLLink(a, b, 0.05f, 0.01f, 1.5f, 1.f, lMin, lMax, store);
        };
        for (int j = j0; j < j1; ++j)
            for (int i = 0; i < 40; ++i) {
                const int m = j * 40 + i;
                if (i + 1 < 40)
                    link(m, m + 1);
                if (j + 1 < 25)
                    link(m, m + 40);
            }
    };
    auto all = [&](auto fn) { rig.all(fn); };
    auto& live = rig.live;
    auto runs = [&] { return live[0]->net.linkStencilRuns(); };
    auto inLists = [&] { return nlLinks ? live[0]->net.nlLinksInLists() : live[0]->net.linksInLists(); };
    auto count = [&] { return nlLinks ? live[0]->net.numNLLinks() : live[0]->net.numLinks(); };
    all([&](mss::Network<Dim, Real>& n) {
        for (int m = 0; m < masses; ++m)
            n.addMass(m % 97 == 0 ? 0.f : 1.f, pos[std::size_t(m)].data(), 0.001f);
        mesh(n, 0, 10);
    });
    int runsBefore = 0;
    for (int step = 0; step < 400; ++step) {
        if (step == 50) { // rows 10-24: about 1,100 links, past the tail's bound
            runsBefore = runs();
            all([&](mss::Network<Dim, Real>& n) { mesh(n, 10, 25); });
        }
        if (step == 150) // a few more: the tail again
            all([&](mss::Network<Dim, Real>& n) { mesh(n, 24, 25); });
        if (step == 0 || step == 50 || step == 150)
            rig.rebuildFresh();
        if (!rig.step(step))
            return;
        if (step == 50) {
            EXPECT_EQ(inLists(), count()) << "the tail was merged";
            if (!nlLinks) { // the NLlinks' tier finds no runs
                EXPECT_GT(runsBefore, 0);
                EXPECT_GT(runs(), runsBefore) << "the tail's runs were found";
            }
        }
        if (step == 150) {
            EXPECT_LT(inLists(), count()) << "the last links wait in the tail";
        }
    }
    EXPECT_TRUE(movingAndFinite(rig.ref.net));
}

TEST(LiveEdits, GridMergedAsATailMatchesScalarLoop) {
    compareGridTailMerge<1, float>(false);
    compareGridTailMerge<2, float>(false);
    compareGridTailMerge<3, float>(false);
    compareGridTailMerge<2, double>(false);
    compareGridTailMerge<3, double>(false);
}

TEST(LiveEdits, NLGridMergedAsATailMatchesScalarLoop) {
    compareGridTailMerge<1, float>(true);
    compareGridTailMerge<2, float>(true);
    compareGridTailMerge<3, float>(true);
    compareGridTailMerge<2, double>(true);
    compareGridTailMerge<3, double>(true);
}

template <typename T> class LiveEdits : public ::testing::Test {};
TYPED_TEST_SUITE(LiveEdits, Cases);

TYPED_TEST(LiveEdits, PmpdStepMatchesScalarAndBuiltAtOnce) {
    for (std::uint32_t seed : { 1u, 2u, 3u })
        compareLiveEdits<TypeParam::kDim, typename TypeParam::Real>(seed, kPmpd);
}

TYPED_TEST(LiveEdits, ControlOrderMatchesScalarAndBuiltAtOnce) {
    compareLiveEdits<TypeParam::kDim, typename TypeParam::Real>(7u, kControl);
}

TYPED_TEST(LiveEdits, VelocityDampingMatchesScalarAndBuiltAtOnce) {
    compareLiveEdits<TypeParam::kDim, typename TypeParam::Real>(11u, kVerlet);
}

TYPED_TEST(LiveEdits, StringEditedLiveMatchesScalarAndBuiltAtOnce) {
    compareLiveEdits<TypeParam::kDim, typename TypeParam::Real>(5u, kString);
}

// Grids edited live: a delMass renumbers the masses and the links (the lists and the
// runs rebuilt), and in the large model the burst of links that is merged as a tail is
// itself a grid, whose runs are found at that merge next to the runs from before.
TYPED_TEST(LiveEdits, GridsEditedLiveMatchScalarAndBuiltAtOnce) {
    compareLiveEdits<TypeParam::kDim, typename TypeParam::Real>(43u, kGrids);
    compareLiveEdits<TypeParam::kDim, typename TypeParam::Real>(47u, kGrids, 3000);
}

// 2D with hinges among the xlinks added live (two arms each in the xlinks' incidence).
TEST(LiveEdits, HingesEditedLiveMatchScalarAndBuiltAtOnce) {
    ::Setup hinges = kPmpd;
    hinges.hinges = true;
    compareLiveEdits<2, float>(19u, hinges);
    compareLiveEdits<2, double>(23u, hinges);
    hinges = kVerlet;
    hinges.hinges = true;
    compareLiveEdits<2, float>(29u, hinges);
}

// Enough masses for many slices (rebuilt a budget per step over several steps, the
// lists meanwhile) and links for a tail merge: 3,000 masses, 9,000 links.
TYPED_TEST(LiveEdits, LargeModelSlicesRebuiltOverSteps) {
    compareLiveEdits<TypeParam::kDim, typename TypeParam::Real>(13u, kPmpd, 3000);
}

// The default is the two-pass kernel, and asking for a variant the CPU lacks falls back.
TEST(LinkKernel, DefaultIsTwoPass) {
    mss::Network<2, float> fresh;
    std::vector<char> mem(mss::Network<2, float>::bytesNeeded(capacityFor(4, 4)));
    ASSERT_TRUE(fresh.init(mem.data(), mem.size(), capacityFor(4, 4)));
    EXPECT_NE(fresh.linkKernel(), Kernel::Scalar);
    fresh.setLinkKernel(Kernel::Avx2);
    EXPECT_EQ(fresh.linkKernel(), mss::linkkernel::supported(Kernel::Avx2) ? Kernel::Avx2 : Kernel::Sse2);
}

// Pass2::Auto (issue 16 item 4): a lattice whose masses are numbered in a random order,
// with shares past kScatterBytes, scatters; the same lattice in the builders' grid order,
// and a small one in a random order, read the lists. Whichever it takes, the samples are
// the scalar loop's, before and after links added live (the tail, then a merge).
template <int Dim, typename Real> void buildLattice(mss::Network<Dim, Real>& net, int n, bool shuffled) {
    const int nm = Dim == 2 ? n * n : n * n * n;
    std::vector<int> perm(static_cast<std::size_t>(nm));
    for (int m = 0; m < nm; ++m)
        perm[std::size_t(m)] = m;
    std::mt19937 rng(4242);
    if (shuffled)
        std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<int> gridOf(perm.size()); // mass number -> grid point
    for (int m = 0; m < nm; ++m)
        gridOf[std::size_t(perm[std::size_t(m)])] = m;
    std::uniform_real_distribution<float> jitter(-0.2f, 0.2f);
    for (int q = 0; q < nm; ++q) {
        const int g = gridOf[std::size_t(q)];
        float x[3] = { float(g % n) + jitter(rng), float((g / n) % n) + jitter(rng), float(g / (n * n)) + jitter(rng) };
        net.addMass(g % 97 == 0 ? 0.f : 1.f, x, Dim > 1 ? 0.001f : 0.f);
    }
    auto id = [&](int i, int j, int k) { return perm[std::size_t((k * n + j) * n + i)]; };
    auto link = [&](int a, int b) { net.addLink(a, b, 0.1f, 0.002f, 1.f, net.currentLength(a, b)); };
    for (int k = 0; k < (Dim == 3 ? n : 1); ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) { // point by point, as MSSModel's grid builder
                if (i + 1 < n)
                    link(id(i, j, k), id(i + 1, j, k));
                if (j + 1 < n)
                    link(id(i, j, k), id(i, j + 1, k));
                if (Dim == 3 && k + 1 < n)
                    link(id(i, j, k), id(i, j, k + 1));
            }
}

template <int Dim, typename Real> void expectAutoPass2(int n, bool shuffled, bool scatters) {
    const int nm = Dim == 2 ? n * n : n * n * n;
    const mss::Capacity cap = capacityFor(nm, 3 * nm + 2000);
    Net<Dim, Real> ref(cap, Kernel::Scalar), net(cap, mss::linkkernel::best());
    buildLattice(ref.net, n, shuffled);
    buildLattice(net.net, n, shuffled);
    static const float kZero = 0.f;
    mss::Signal silence { &kZero, 0 };
    std::mt19937 rng(99);
    for (int step = 0; step < 40; ++step) {
        if (step == 10 || step == 20) { // live: 300 links (the tail), then 1,500 (past the tail's bound: a merge)
            const int count = step == 10 ? 300 : 1500;
            for (int j = 0; j < count; ++j) {
                const int a = int(rng() % unsigned(nm)), b = int(rng() % unsigned(nm));
                for (auto* m : { &ref.net, &net.net })
                    m->addLink(a, b, 0.01f, 0.001f, 0.5f, m->currentLength(a, b));
            }
        }
        ref.net.process(&silence, nullptr, 0, nullptr, 0, 1, 1);
        net.net.process(&silence, nullptr, 0, nullptr, 0, 1, 1);
        ASSERT_TRUE(sameState(ref.net, net.net)) << "Auto's pass 2 differs from the scalar loop at step " << step;
        EXPECT_EQ(net.net.linkPass2Scatters(), scatters) << "at step " << step;
    }
    EXPECT_TRUE(movingAndFinite(ref.net));
}

// An all-to-all network as MSSModel.allToAll makes it (mass by mass: fans), links and
// NLlinks: the links' fans are found (most links in fans of 96 steps or more), Auto keeps
// pass 2 on the lists (fans are not stripes: they do not count as long runs), and every
// step is the scalar loop's, bit for bit.
TEST(LinkKernel, FansOfAllToAllKeepTheLists) {
    const int nm = 160, links = nm * (nm - 1) / 2; // 12,720: 8,160 of them in fans of 96 or more
    mss::Capacity cap = capacityFor(nm, links, links);
    Net<2, float> ref(cap, Kernel::Scalar), net(cap, mss::linkkernel::best());
    std::mt19937 rng(61);
    std::uniform_real_distribution<float> pos(-2.f, 2.f);
    for (auto* n : { &ref.net, &net.net }) {
        std::mt19937 r(rng);
        for (int m = 0; m < nm; ++m) {
            float x[3] = { pos(r), pos(r), 0.f };
            n->addMass(m % 17 == 0 ? 0.f : 1.f, x);
        }
        for (int a = 0; a < nm; ++a)
            for (int b = a + 1; b < nm; ++b) {
                n->addLink(a, b, 0.0005f, 0.0002f, 1.f, n->currentLength(a, b));
                if (a % 2 == 0) // NLlinks: every second mass's fan
                    n->addNLLink(a, b, 0.0005f, 0.0002f, 1.5f, 1.f, mss::kDefaultMin, mss::kDefaultMax,
                                 n->currentLength(a, b));
            }
    }
    static const float kZero = 0.f;
    mss::Signal silence { &kZero, 0 };
    for (int step = 0; step < 300; ++step) {
        ref.net.process(&silence, nullptr, 0, nullptr, 0, 1, 1);
        net.net.process(&silence, nullptr, 0, nullptr, 0, 1, 1);
        ASSERT_TRUE(sameState(ref.net, net.net)) << "differs from the scalar loop at step " << step;
    }
    EXPECT_GE(net.net.linkStencilRuns(), nm - 16) << "each mass's fan of 16 links or more is a run";
    EXPECT_FALSE(net.net.linkPass2Scatters());
    EXPECT_FALSE(net.net.nlAutoScatters());
    EXPECT_TRUE(movingAndFinite(ref.net));
}

TEST(LinkKernel, AutoScattersOnlyForAPoorOrderPastL2) {
    expectAutoPass2<3, float>(26, true, true);   // 17,576 masses, 50,700 links: 1.2 MB of shares
    expectAutoPass2<3, float>(26, false, false); // grid order
    expectAutoPass2<3, float>(10, true, false);  // 2,700 links: the shares fit
    expectAutoPass2<2, double>(130, true, true); // 33,540 links: 1.07 MB in double
    expectAutoPass2<2, float>(130, true, false); // half that in float
}

} // namespace
