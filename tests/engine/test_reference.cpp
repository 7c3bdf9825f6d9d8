// Bit-exactness against an independent reference model (reference_network.hpp, written
// from docs/pmpd-behaviour.md §step and §float32): random 1D, 2D and 3D networks with
// everything pmpd~ has (fixed and inPos-driven masses, links, NLlinks with gates, DEnv
// with offsets, bounds, noise forces, all output kinds, nLoop 1 and 3, parameter changes
// mid-run). A float32 model with pmpd's rounding is bit-identical to pmpd
// (docs/pmpd-scenarios.md §S20), so any difference, even one ULP, is a failure.
#include "reference_network.hpp"
#include "test_helpers.hpp"

#include <cstring>
#include <random>
#include <string>

using mss_test::Channels;
using mss_test::Model;

namespace {

struct Message {
    std::string name;
    std::vector<float> args;
};

std::string axisName(const char* stem, int axis) { return std::string(stem) + "XYZ"[axis]; }

// Applies a pmpd message to the reference model (the subset the generator emits),
// reading arguments with pmpd's defaults.
void applyToReference(ref::Model& r, const Message& m) {
    const std::vector<float>& a = m.args;
    auto arg = [&](std::size_t i, float dflt = 0.f) { return i < a.size() ? a[i] : dflt; };
    auto idx = [&](std::size_t i) { return int(arg(i)); };
    const std::string& n = m.name;
    const int dim = r.dim();
    // "inPos" is the X axis, "inPosY" the Y axis, ...
    auto axisOf = [&](const std::string& stem) -> int { return n == stem ? 0 : n.back() - 'X'; };
    if (n == "mass") {
        float pos[3] = { arg(1), arg(2), arg(3) };
        r.mass(arg(0), pos, dim > 1 ? arg(std::size_t(1 + dim)) : 0.f);
    } else if (n == "link") {
        r.link(idx(0), idx(1), arg(2), arg(3), arg(4));
    } else if (n == "NLlink") {
        r.nlLink(idx(0), idx(1), arg(2), arg(3), arg(4, 1.f), arg(5), arg(6, -1e6f), arg(7, 1e6f));
    } else if (n.rfind("inPos", 0) == 0) {
        r.inPos(axisOf("inPos"), idx(0), idx(1), arg(2));
    } else if (n.rfind("inForce", 0) == 0) {
        r.inForce(axisOf("inForce"), idx(0), idx(1), arg(2));
    } else if (n.rfind("outPos", 0) == 0) {
        r.outPos(axisOf("outPos"), idx(0), idx(1), arg(2));
    } else if (n == "outSpeed") { // pmpd~: the X speed; pmpd2d~/3d~: the norm
        if (dim == 1)
            r.outSpeed(0, idx(0), idx(1), arg(2));
        else
            r.outSpeedNorm(idx(0), idx(1), arg(2));
    } else if (n.rfind("outSpeed", 0) == 0) {
        r.outSpeed(axisOf("outSpeed"), idx(0), idx(1), arg(2));
    } else if (n.rfind("pos", 0) == 0) {
        r.pos(axisOf("pos"), idx(0), arg(1));
    } else if (n.rfind("force", 0) == 0) {
        r.force(axisOf("force"), idx(0), arg(1));
    } else if (n == "setK") {
        r.setK(idx(0), arg(1));
    } else if (n == "setD") {
        r.setD(idx(0), arg(1));
    } else if (n == "setL") {
        r.setL(idx(0), arg(1));
    } else if (n == "setLCurrent") {
        r.setLCurrent(idx(0), arg(1, 1.f));
    } else if (n == "setM") {
        r.setM(idx(0), arg(1));
    } else if (n == "setDEnv") {
        r.setDEnv(idx(0), arg(1));
    } else if (n == "setDEnvOffset") {
        r.setDEnvOffset(idx(0), arg(1));
    } else if (n == "setNLK") {
        r.setNLK(idx(0), arg(1));
        if (a.size() > 2)
            r.setNLKPow(idx(0), arg(2));
    } else if (n == "setNLKPow") {
        r.setNLKPow(idx(0), arg(1));
    } else if (n == "setNLD") {
        r.setNLD(idx(0), arg(1));
    } else if (n == "setNLL") {
        r.setNLL(idx(0), arg(1));
    } else if (n == "setNLLMin") {
        r.setNLLMin(idx(0), arg(1));
    } else if (n == "setNLLMax") {
        r.setNLLMax(idx(0), arg(1));
    } else if (n == "setNLLCurrent") {
        r.setNLLCurrent(idx(0), arg(1, 1.f));
    } else if (n.rfind("min", 0) == 0) {
        r.setMin(axisOf("min"), arg(0));
    } else if (n.rfind("max", 0) == 0) {
        r.setMax(axisOf("max"), arg(0));
    } else {
        ADD_FAILURE() << "reference does not know " << n;
    }
}

// A random pmpd patch: the structure, then a batch of parameter messages for mid-run.
struct RandomPatch {
    static constexpr int kInlets = 3, kOutlets = 4;
    std::vector<Message> build, midRun;
};

RandomPatch makePatch(int dim, unsigned seed) {
    std::mt19937 rng(seed);
    auto uni = [&](float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); };
    auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
    auto chance = [&](double p) { return std::bernoulli_distribution(p)(rng); };
    RandomPatch p;
    auto& b = p.build;

    const int nMass = 8 + pick(13); // 8..20
    std::vector<std::vector<float>> x;
    std::vector<bool> hasDEnv;
    for (int i = 0; i < nMass; ++i) {
        // mass 0: fixed and driven by inPos; ~20% more fixed (M = 0 or negative)
        float M = i == 0 ? 0.f : chance(0.2) ? (chance(0.5) ? 0.f : -1.f) : uni(0.5f, 5.f);
        std::vector<float> args { M };
        std::vector<float> xi;
        for (int a = 0; a < dim; ++a) {
            xi.push_back(uni(-1, 1));
            args.push_back(xi.back());
        }
        bool d = dim > 1 && chance(0.4);
        if (dim > 1)
            args.push_back(d ? uni(0.001f, 0.05f) : 0.f);
        hasDEnv.push_back(d);
        x.push_back(xi);
        b.push_back({ "mass", args });
    }
    auto distance = [&](int i, int j) {
        double q = 0;
        for (int a = 0; a < dim; ++a)
            q += double(x[static_cast<std::size_t>(i)][static_cast<std::size_t>(a)] - x[static_cast<std::size_t>(j)][static_cast<std::size_t>(a)])
                * (x[static_cast<std::size_t>(i)][static_cast<std::size_t>(a)] - x[static_cast<std::size_t>(j)][static_cast<std::size_t>(a)]);
        return float(std::sqrt(q));
    };
    auto pair = [&](int& i, int& j) {
        i = pick(nMass);
        do
            j = pick(nMass);
        while (j == i);
    };

    const int nLinks = nMass + pick(nMass + 1);
    auto addLink = [&](int i, int j) {
        float K = uni(0.005f, 0.15f), D = chance(0.3) ? 0.f : uni(0.f, 0.05f);
        if (dim == 1) // pmpd~ links have no rest length
            b.push_back({ "link", { float(i), float(j), K, D } });
        else
            b.push_back({ "link", { float(i), float(j), K, D, chance(0.2) ? 0.f : distance(i, j) * uni(0.5f, 1.5f) } });
    };
    for (int k = 0; k < nLinks; ++k) {
        // halfway, most patches get a chain (j, j+1), (j+1, j+2), ...: the engine's
        // vectorised chain kernel must agree with one-link-at-a-time
        if (k == nLinks / 2 && chance(0.8)) {
            int first = pick(nMass / 2), len = 4 + pick(nMass - first - 4);
            for (int c = 0; c < len; ++c)
                addLink(first + c, first + c + 1);
        }
        int i, j;
        pair(i, j);
        addLink(i, j);
    }

    const int nNL = 2 + pick(nMass / 2);
    for (int k = 0; k < nNL; ++k) {
        int i, j;
        pair(i, j);
        float K = uni(0.005f, 0.1f), D = uni(0.f, 0.03f), Pow = uni(0.5f, 2.f);
        float L0 = dim == 1 ? uni(-0.5f, 0.5f) : distance(i, j) * uni(0.5f, 1.2f);
        float Lmin = dim == 1 ? uni(-1.5f, -0.2f) : uni(0.f, 0.5f);
        float Lmax = dim == 1 ? uni(0.2f, 1.5f) : uni(0.8f, 2.f);
        std::vector<float> args { float(i), float(j), K, D, Pow, L0, Lmin, Lmax };
        int keep = chance(0.25) ? 2 + pick(5) : 8; // some use the defaults for trailing arguments
        args.resize(static_cast<std::size_t>(keep));
        b.push_back({ "NLlink", args });
    }

    if (dim > 1)
        for (int i = 0; i < nMass; ++i)
            if (hasDEnv[static_cast<std::size_t>(i)] && chance(0.7))
                b.push_back({ "setDEnvOffset", { float(i), uni(0.f, 0.01f) } });

    // bounds on some axes, outside the initial positions and the inPos drive
    for (int a = 0; a < dim; ++a) {
        if (chance(0.6))
            b.push_back({ axisName("min", a), { -uni(1.05f, 1.5f) } });
        if (chance(0.6))
            b.push_back({ axisName("max", a), { uni(1.05f, 1.5f) } });
    }

    // inlet 0 drives mass 0 (every axis, different gains); inlets 1, 2 add noise forces
    for (int a = 0; a < dim; ++a)
        b.push_back({ dim == 1 ? std::string("inPos") : axisName("inPos", a), { 0, 0, uni(0.5f, 1.f) } });
    const int nForce = 3 + pick(4);
    for (int k = 0; k < nForce; ++k) {
        int a = pick(dim);
        b.push_back({ dim == 1 ? std::string("inForce") : axisName("inForce", a),
                      { float(1 + pick(2)), float(pick(nMass)), uni(-0.02f, 0.02f) } });
    }

    // outputs of every kind, interleaved, several per outlet (the sum order matters)
    for (int o = 0; o < RandomPatch::kOutlets; ++o)
        b.push_back({ "outPos", { float(o), float(1 + pick(nMass - 1)), uni(-2, 2) } });
    const int nOut = 6 + pick(6);
    for (int k = 0; k < nOut; ++k) {
        int kind = pick(3), a = pick(dim);
        std::string name = kind == 0 ? (dim == 1 ? std::string("outPos") : axisName("outPos", a))
            : kind == 1              ? (dim == 1 ? std::string("outSpeed") : axisName("outSpeed", a))
                                     : std::string("outSpeed"); // the norm in 2D/3D
        b.push_back({ name, { float(pick(RandomPatch::kOutlets)), float(pick(nMass)), uni(-2, 2) } });
    }

    // mid-run: the parameter messages a patch would send
    auto& m = p.midRun;
    for (int k = 0; k < 3; ++k) {
        m.push_back({ "setK", { float(pick(nLinks)), uni(0.005f, 0.15f) } });
        m.push_back({ "setD", { float(pick(nLinks)), uni(0.f, 0.05f) } });
        m.push_back({ "setM", { float(1 + pick(nMass - 1)), uni(0.5f, 5.f) } });
        m.push_back({ "setNLK", { float(pick(nNL)), uni(0.005f, 0.1f), uni(0.5f, 2.f) } });
        m.push_back({ "setNLK", { float(pick(nNL)), uni(0.005f, 0.1f) } });
        m.push_back({ "setNLKPow", { float(pick(nNL)), uni(0.5f, 2.f) } });
        m.push_back({ "setNLD", { float(pick(nNL)), uni(0.f, 0.03f) } });
        m.push_back({ "setNLL", { float(pick(nNL)), dim == 1 ? uni(-0.5f, 0.5f) : uni(0.3f, 1.f) } });
        m.push_back({ "setNLLMin", { float(pick(nNL)), dim == 1 ? uni(-1.5f, -0.2f) : uni(0.f, 0.5f) } });
        m.push_back({ "setNLLMax", { float(pick(nNL)), dim == 1 ? uni(0.2f, 1.5f) : uni(0.8f, 2.f) } });
        m.push_back({ "setNLLCurrent", { float(pick(nNL)), uni(0.f, 1.f) } });
        m.push_back({ "setNLLCurrent", { float(pick(nNL)) } });
        int a = pick(dim);
        m.push_back({ dim == 1 ? std::string("pos") : axisName("pos", a), { float(1 + pick(nMass - 1)), uni(-1, 1) } });
        m.push_back({ dim == 1 ? std::string("force") : axisName("force", a), { float(pick(nMass)), uni(-0.1f, 0.1f) } });
        if (dim > 1) {
            m.push_back({ "setL", { float(pick(nLinks)), uni(0.2f, 1.5f) } });
            m.push_back({ "setLCurrent", { float(pick(nLinks)), uni(0.f, 1.f) } });
            m.push_back({ "setLCurrent", { float(pick(nLinks)) } });
            m.push_back({ "setDEnv", { float(pick(nMass)), uni(0.f, 0.05f) } });
            m.push_back({ "setDEnvOffset", { float(pick(nMass)), uni(0.f, 0.01f) } });
        }
    }
    return p;
}

Channels makeInputs(unsigned seed, int n) {
    std::mt19937 rng(seed * 7919u + 1);
    std::uniform_real_distribution<float> noise(-1, 1);
    Channels in(RandomPatch::kInlets, std::vector<float>(static_cast<std::size_t>(n)));
    for (int s = 0; s < n; ++s) {
        in[0][static_cast<std::size_t>(s)] = float(0.6 * std::sin(0.02 * s) + 0.2 * std::sin(0.31 * s));
        in[1][static_cast<std::size_t>(s)] = noise(rng);
        in[2][static_cast<std::size_t>(s)] = noise(rng) * noise(rng);
    }
    return in;
}

Channels slice(const Channels& in, int from, int n) {
    Channels out;
    for (const auto& c : in)
        out.emplace_back(c.begin() + from, c.begin() + from + n);
    return out;
}

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Compares two runs sample by sample; reports the first difference of each outlet.
void expectBitIdentical(const Channels& engine, const Channels& reference, const std::string& what) {
    ASSERT_EQ(engine.size(), reference.size());
    for (std::size_t o = 0; o < engine.size(); ++o) {
        ASSERT_EQ(engine[o].size(), reference[o].size());
        for (std::size_t s = 0; s < engine[o].size(); ++s)
            if (!sameBits(engine[o][s], reference[o][s])) {
                ADD_FAILURE() << what << ": outlet " << o << " sample " << s << ": engine "
                              << testing::PrintToString(engine[o][s]) << " reference "
                              << testing::PrintToString(reference[o][s]) << " (diff "
                              << double(engine[o][s]) - double(reference[o][s]) << ")";
                break;
            }
    }
}

template <int Dim> void expectSameState(const mss::Network<Dim>& net, const ref::Model& r, const std::string& what) {
    ASSERT_EQ(net.numMasses(), int(r.masses().size()));
    for (int i = 0; i < net.numMasses(); ++i)
        for (int a = 0; a < Dim; ++a) {
            ASSERT_TRUE(sameBits(net.position(a, i), r.masses()[static_cast<std::size_t>(i)].x[a])) << what << " mass " << i;
            ASSERT_TRUE(sameBits(net.velocity(a, i), r.masses()[static_cast<std::size_t>(i)].v[a])) << what << " mass " << i;
        }
    for (int i = 0; i < net.numLinks(); ++i) {
        ASSERT_TRUE(sameBits(net.linkRest(i), r.links()[static_cast<std::size_t>(i)].L0)) << what << " link " << i;
    }
    for (int i = 0; i < net.numNLLinks(); ++i) {
        ASSERT_TRUE(sameBits(net.nlRest(i), r.nlLinks()[static_cast<std::size_t>(i)].L0)) << what << " NLlink " << i;
    }
}

void expectFiniteAndAlive(const Channels& out, const std::string& what) {
    double energy = 0;
    for (const auto& c : out)
        for (float v : c) {
            ASSERT_TRUE(std::isfinite(v)) << what << ": the random network blew up";
            energy += double(v) * v;
        }
    EXPECT_GT(energy, 1e-3) << what << ": outputs are (nearly) silent, the comparison would be vacuous";
}

constexpr int kSamples = 3000;

template <int Dim> ref::Coverage runRandomNetwork(unsigned seed, int loops) {
    const std::string what = std::to_string(Dim) + "D seed " + std::to_string(seed) + " loops " + std::to_string(loops);
    RandomPatch patch = makePatch(Dim, seed);
    Model<Dim> engine(RandomPatch::kInlets, RandomPatch::kOutlets, loops, mss_test::makeCapacity(64, 64, 64));
    ref::Model reference(Dim, RandomPatch::kInlets, RandomPatch::kOutlets, loops);
    for (const Message& m : patch.build) {
        engine.msg(m.name.c_str(), m.args);
        applyToReference(reference, m);
    }
    if (Dim == 1) { // pmpd~ has no rest length: the engine's optional 1D L0 must stay 0
        for (int i = 0; i < engine.net.numLinks(); ++i) {
            EXPECT_EQ(engine.net.linkRest(i), 0.f);
        }
    }

    Channels in = makeInputs(seed, kSamples);
    const int half = kSamples / 2;
    Channels e1 = engine.run(half, slice(in, 0, half));
    Channels r1 = reference.run(slice(in, 0, half), half);
    expectBitIdentical(e1, r1, what + " (first half)");
    expectSameState(engine.net, reference, what + " (first half)");
    for (const Message& m : patch.midRun) {
        engine.msg(m.name.c_str(), m.args);
        applyToReference(reference, m);
    }
    Channels e2 = engine.run(kSamples - half, slice(in, half, kSamples - half));
    Channels r2 = reference.run(slice(in, half, kSamples - half), kSamples - half);
    expectBitIdentical(e2, r2, what + " (second half)");
    expectSameState(engine.net, reference, what + " (end)");
    expectFiniteAndAlive(e1, what);
    expectFiniteAndAlive(e2, what);
    return reference.coverage();
}

// Runs several seeds and both loop counts; the runs together must exercise every branch.
template <int Dim> void runRandomNetworks() {
    ref::Coverage total;
    for (unsigned seed = 1; seed <= 6; ++seed)
        for (int loops : { 1, 3 }) {
            ref::Coverage c = runRandomNetwork<Dim>(seed * 100 + Dim, loops);
            total.clamps += c.clamps;
            total.nlInside += c.nlInside;
            total.nlOutside += c.nlOutside;
            total.dEnvApplied += c.dEnvApplied;
            if (testing::Test::HasFatalFailure())
                return;
        }
    EXPECT_GT(total.clamps, 0) << "no bound was ever hit";
    EXPECT_GT(total.nlInside, 0) << "no NLlink was ever inside its gate";
    EXPECT_GT(total.nlOutside, 0) << "no NLlink was ever outside its gate";
    if (Dim > 1) {
        EXPECT_GT(total.dEnvApplied, 0) << "DEnv never acted";
    }
}

TEST(ReferenceModel, Random1DNetworksBitIdentical) { runRandomNetworks<1>(); }
TEST(ReferenceModel, Random2DNetworksBitIdentical) { runRandomNetworks<2>(); }
TEST(ReferenceModel, Random3DNetworksBitIdentical) { runRandomNetworks<3>(); }

// docs/pmpd-scenarios.md §S20: 6 masses (one fixed), links with L0, 2 NLlinks Pow 1.5
// with Lmin/Lmax, DEnv with offset, driven for 2000 samples: zero difference.
TEST(ReferenceModel, S20_BitExactRegression2D) {
    const std::vector<Message> patch = {
        { "mass", { 0, 0, 0 } },
        { "mass", { 1, 1, 0, 0.01f } },
        { "mass", { 2, 1, 1, 0.02f } },
        { "mass", { 1.5f, 0, 1 } },
        { "mass", { 1, 0.5f, 0.5f, 0.005f } },
        { "mass", { 3, 2, 0.5f } },
        { "setDEnvOffset", { 1, 0.003f } },
        { "setDEnvOffset", { 4, 0.001f } },
        { "link", { 0, 1, 0.1f, 0.01f, 0.9f } },
        { "link", { 1, 2, 0.05f, 0.02f, 1.1f } },
        { "link", { 2, 3, 0.08f, 0.f, 1 } },
        { "link", { 3, 0, 0.1f, 0.005f, 1 } },
        { "link", { 4, 5, 0.07f, 0.01f, 1.5f } },
        { "link", { 1, 4, 0.05f, 0.01f, 0.7f } },
        { "NLlink", { 0, 4, 0.05f, 0.01f, 1.5f, 0.6f, 0.2f, 1.0f } },
        { "NLlink", { 2, 5, 0.04f, 0.005f, 1.5f, 1.0f, 0.5f, 1.3f } },
        { "inForceX", { 0, 2, 0.05f } },
        { "inForceY", { 0, 5, 0.05f } },
        { "outPosX", { 0, 2, 1 } },
        { "outPosY", { 1, 5, 1 } },
        { "outSpeed", { 0, 4, 1 } },
    };
    const int n = 2000;
    Model<2> engine(1, 2);
    ref::Model reference(2, 1, 2, 1);
    for (const Message& m : patch) {
        engine.msg(m.name.c_str(), m.args);
        applyToReference(reference, m);
    }
    Channels in(1, std::vector<float>(static_cast<std::size_t>(n)));
    std::mt19937 rng(20);
    std::uniform_real_distribution<float> noise(-1, 1);
    for (float& v : in[0])
        v = noise(rng);
    Channels e = engine.run(n, in);
    Channels r = reference.run(in, n);
    expectBitIdentical(e, r, "S20");
    expectSameState(engine.net, reference, "S20");
    EXPECT_GT(reference.coverage().nlInside, 0);
    EXPECT_GT(reference.coverage().nlOutside, 0);
}

} // namespace
