// The model buffer (mss_model_format.hpp): hand-packed valid models load into a network
// that behaves exactly like the same network built by commands; malformed buffers are
// refused whole, with a message, leaving the network empty; random corruption never
// crashes; parameter bindings drive their fields like the setter commands.
#include "model_packer.hpp"
#include "test_helpers.hpp"

#include <algorithm>
#include <limits>
#include <random>

using mss_test::Channels;
using mss_test::Packer;
using mss_test::Model;
using mss_test::Snapshot;
using mss_test::snapshot;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();


// The same network twice: as a packed model and as the pmpd commands that build it.
struct Example {
    Packer packer;
    std::vector<std::pair<std::string, std::vector<float>>> commands;
};

template <int Dim> Example makeExample() {
    Example ex;
    Packer& p = ex.packer;
    p.dim = Dim;
    auto cmd = [&](const std::string& name, std::vector<float> args) { ex.commands.push_back({ name, args }); };
    auto axis = [](const char* stem, int a) { return std::string(stem) + "XYZ"[a]; };

    // masses: M, x, DEnv, DEnvOffset, and an initial force (the `force` command)
    const float M[4] = { 0, 1, 2, 1.5f };
    const float x[4][3] = { { 0, 0, 0 }, { 1, 0.2f, 0.1f }, { -0.5f, 0.7f, -0.3f }, { 0.3f, -0.6f, 0.4f } };
    const float dEnv[4] = { 0, 0.02f, 0.01f, 0 }, dOff[4] = { 0, 0.005f, 0, 0 };
    const float f0[4] = { 0, 0.1f, 0, -0.05f };
    // the positions as the engine stores them, to compute the initial lengths the same way
    Model<Dim> probe;
    for (int i = 0; i < 4; ++i) {
        std::vector<float> args { M[i] };
        for (int a = 0; a < Dim; ++a)
            args.push_back(x[i][a]);
        if (Dim > 1)
            args.push_back(dEnv[i]);
        cmd("mass", args);
        probe.msg("mass", args);
        std::vector<float> xs(x[i], x[i] + Dim), f(static_cast<std::size_t>(Dim), 0.f);
        f[0] = f0[i];
        p.mass(M[i], xs, {}, f, Dim > 1 ? dEnv[i] : 0.f, Dim > 1 ? dOff[i] : 0.f);
        if (Dim > 1 && dOff[i] != 0)
            cmd("setDEnvOffset", { float(i), dOff[i] });
        if (f0[i] != 0)
            cmd(Dim == 1 ? "force" : "forceX", { float(i), f0[i] });
    }
    // links: m1 m2 K D L0 (1D: L0 = 0, pmpd~ has none), Lprev = the current length
    const float lk[3][5] = { { 0, 1, 0.1f, 0.01f, 0.8f }, { 1, 2, 0.05f, 0.02f, 1.2f }, { 2, 3, 0.08f, 0, 0.9f } };
    for (const auto& l : lk) {
        float L0 = Dim == 1 ? 0.f : l[4];
        cmd("link", { l[0], l[1], l[2], l[3], L0 });
        p.links.push_back({ l[0], l[1], l[2], l[3], L0, probe.net.currentLength(int(l[0]), int(l[1])) });
    }
    // NLlinks: m1 m2 K D Pow L0 Lmin Lmax, Lstore = 1D deformation, 2D/3D length
    const float nl[2][8] = { { 0, 2, 0.05f, 0.01f, 1.5f, 0.9f, 0.1f, 2.5f }, { 1, 3, 0.04f, 0.005f, 0.7f, 1.0f, 0.2f, 1.6f } };
    for (const auto& l : nl) {
        float L0 = Dim == 1 ? -0.3f : l[5], lMin = Dim == 1 ? -2.f : l[6];
        cmd("NLlink", { l[0], l[1], l[2], l[3], l[4], L0, lMin, l[7] });
        float L = probe.net.currentLength(int(l[0]), int(l[1]));
        p.nlLinks.push_back({ l[0], l[1], l[2], l[3], l[4], L0, lMin, l[7], Dim == 1 ? L - L0 : L });
    }
    // bindings: kind axis port mass gain
    const int last = Dim - 1;
    cmd(Dim == 1 ? "inPos" : "inPosX", { 0, 0, 0.3f });
    p.ins.push_back({ 0, 0, 0, 0, 0.3f });
    cmd(Dim == 1 ? "inForce" : axis("inForce", last), { 1, 3, 0.05f });
    p.ins.push_back({ 1, float(last), 1, 3, 0.05f });
    cmd(Dim == 1 ? "outPos" : "outPosX", { 0, 1, 1 });
    p.outs.push_back({ 0, 0, 0, 1, 1 });
    cmd(Dim == 1 ? "outSpeed" : axis("outSpeed", last), { 1, 2, 2 });
    p.outs.push_back({ 1, float(last), 1, 2, 2 });
    if (Dim > 1) {
        cmd("outSpeed", { 1, 3, 1.5f }); // the norm
        p.outs.push_back({ 2, 0, 1, 3, 1.5f });
    }
    cmd(Dim == 1 ? "outPos" : axis("outPos", last), { 0, 3, -0.5f });
    p.outs.push_back({ 0, float(last), 0, 3, -0.5f });
    // bounds
    cmd("maxX", { 1.2f });
    p.bounds[3] = 1.2f;
    if (Dim > 1) {
        cmd("minY", { -0.9f });
        p.bounds[1] = -0.9f;
    }
    return ex;
}

Channels testInputs(int n) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> noise(-1, 1);
    Channels in(2, std::vector<float>(static_cast<std::size_t>(n)));
    for (int s = 0; s < n; ++s) {
        in[0][static_cast<std::size_t>(s)] = float(std::sin(0.03 * s));
        in[1][static_cast<std::size_t>(s)] = noise(rng);
    }
    return in;
}

void expectSameOutputs(const Channels& a, const Channels& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t o = 0; o < a.size(); ++o)
        for (std::size_t s = 0; s < a[o].size(); ++s) {
            ASSERT_TRUE(Snapshot::bitEqual({ a[o][s] }, { b[o][s] })) << "outlet " << o << " sample " << s << ": "
                                                                     << a[o][s] << " vs " << b[o][s];
        }
}

template <int Dim> bool load(Model<Dim>& m, const std::vector<float>& buf, mss::Error& err, long size = -1) {
    return mss::loadModel(buf.data(), size < 0 ? long(buf.size()) : size, m.numInlets, m.numOutlets, m.net, err);
}

bool isEmpty(const Snapshot& s) {
    return s.masses == 0 && s.links == 0 && s.nlLinks == 0 && s.ins == 0 && s.outs == 0 && s.paramBindings == 0;
}

// ---- valid models ----

template <int Dim> void checkLoadedEqualsCommands() {
    Example ex = makeExample<Dim>();
    Model<Dim> byCommands(2, 2), byModel(2, 2);
    for (const auto& c : ex.commands)
        byCommands.msg(c.first.c_str(), c.second);
    mss::Error err;
    ASSERT_TRUE(load(byModel, ex.packer.pack(), err)) << err.text();
    EXPECT_TRUE(snapshot(byModel.net) == snapshot(byCommands.net));
    Channels in = testInputs(600);
    Channels a = byModel.run(600, in), b = byCommands.run(600, in);
    expectSameOutputs(a, b);
    EXPECT_TRUE(snapshot(byModel.net) == snapshot(byCommands.net));
    // not vacuous: the outputs move, and the bound acts (x of mass 1 starts at 1, max 1.2)
    EXPECT_NE(a[0][0], a[0][599]);
}

TEST(ModelFormat, Loaded1DModelEqualsCommandBuiltNetwork) { checkLoadedEqualsCommands<1>(); }
TEST(ModelFormat, Loaded2DModelEqualsCommandBuiltNetwork) { checkLoadedEqualsCommands<2>(); }
TEST(ModelFormat, Loaded3DModelEqualsCommandBuiltNetwork) { checkLoadedEqualsCommands<3>(); }

// Velocity and force fields of a mass record are loaded (commands cannot set a velocity).
TEST(ModelFormat, MassVelocityAndForceAreLoaded) {
    Packer p;
    p.dim = 2;
    p.mass(1, { 0, 0 }, { 0.25f, -0.5f }, { 0, 0 }, 0, 0);
    p.mass(2, { 0, 0 }, { 0, 0 }, { 0.5f, 0 }, 0, 0);
    p.outs = { { 1, 0, 0, 0, 1 }, { 1, 1, 1, 0, 1 }, { 1, 0, 2, 1, 1 } };
    p.outlets = 3;
    Model<2> m(1, 3);
    mss::Error err;
    ASSERT_TRUE(load(m, p.pack(), err)) << err.text();
    Channels out = m.run(3);
    for (int s = 0; s < 3; ++s) {
        EXPECT_EQ(out[0][static_cast<std::size_t>(s)], 0.25f);
        EXPECT_EQ(out[1][static_cast<std::size_t>(s)], -0.5f);
        EXPECT_EQ(out[2][static_cast<std::size_t>(s)], 0.25f); // f/M consumed in the first step
    }
    EXPECT_EQ(m.net.position(0, 0), 0.75f);
}

// A valid model replaces whatever the network held before.
TEST(ModelFormat, LoadReplacesThePreviousNetwork) {
    Model<1> m(2, 2);
    for (int i = 0; i < 10; ++i)
        m.msg("mass", { 1, float(i) });
    m.msg("max", { 5 });
    Example ex = makeExample<1>();
    mss::Error err;
    ASSERT_TRUE(load(m, ex.packer.pack(), err)) << err.text();
    Model<1> fresh(2, 2);
    ASSERT_TRUE(load(fresh, ex.packer.pack(), err)) << err.text();
    EXPECT_TRUE(snapshot(m.net) == snapshot(fresh.net));
    Channels in = testInputs(200);
    expectSameOutputs(m.run(200, in), fresh.run(200, in));
}

// ---- parameter bindings ----

// param 0 bound to link 0's K with factor 0.5: K = 0.5 * initial value right after loading.
TEST(ModelFormat, ParameterInitialValueIsApplied) {
    Example ex = makeExample<2>();
    ex.packer.params = { 0.4f };
    ex.packer.paramBindings = { { 0, float(mss::Field::LinkK), 0, 0.5f } };
    Model<2> byModel(2, 2), byCommands(2, 2);
    mss::Error err;
    ASSERT_TRUE(load(byModel, ex.packer.pack(), err)) << err.text();
    for (const auto& c : ex.commands)
        byCommands.msg(c.first.c_str(), c.second);
    byCommands.msg("setK", { 0, 0.5f * 0.4f });
    Channels in = testInputs(300);
    expectSameOutputs(byModel.run(300, in), byCommands.run(300, in));
}

// A parameter signal changed every sample through process() gives the same output as
// the setter command sent before every sample.
template <int Dim> void checkParamSignal(mss::Field field, int index, const char* setter, float base, float depth) {
    Example ex = makeExample<Dim>();
    ex.packer.params = { base };
    ex.packer.paramBindings = { { 0, float(field), float(index), 0.5f } };
    Model<Dim> byModel(2, 2), byCommands(2, 2);
    mss::Error err;
    ASSERT_TRUE(load(byModel, ex.packer.pack(), err)) << err.text();
    for (const auto& c : ex.commands)
        byCommands.msg(c.first.c_str(), c.second);
    const int n = 400;
    Channels in = testInputs(n);
    std::vector<float> param(static_cast<std::size_t>(n));
    for (int s = 0; s < n; ++s)
        param[static_cast<std::size_t>(s)] = base + depth * float(std::sin(0.05 * s));
    Channels a = byModel.run(n, in, { param });
    Channels b(2, std::vector<float>(static_cast<std::size_t>(n)));
    byCommands.msg(setter, { float(index), 0.5f * base });
    for (int s = 0; s < n; ++s) {
        byCommands.msg(setter, { float(index), 0.5f * param[static_cast<std::size_t>(s)] });
        Channels one = byCommands.run(1, { { in[0][static_cast<std::size_t>(s)] }, { in[1][static_cast<std::size_t>(s)] } });
        for (int o = 0; o < 2; ++o)
            b[static_cast<std::size_t>(o)][static_cast<std::size_t>(s)] = one[static_cast<std::size_t>(o)][0];
    }
    expectSameOutputs(a, b);
    // and the parameter matters: a run with the parameter held differs
    Model<Dim> held(2, 2);
    ASSERT_TRUE(load(held, ex.packer.pack(), err)) << err.text();
    Channels c = held.run(n, in);
    bool differs = false;
    for (int o = 0; o < 2; ++o)
        differs = differs || !Snapshot::bitEqual(a[static_cast<std::size_t>(o)], c[static_cast<std::size_t>(o)]);
    EXPECT_TRUE(differs) << "the parameter binding had no effect";
}

TEST(ModelFormat, ParamBoundToLinkKMatchesSetKEverySample) {
    checkParamSignal<1>(mss::Field::LinkK, 0, "setK", 0.2f, 0.1f);
    checkParamSignal<2>(mss::Field::LinkK, 1, "setK", 0.2f, 0.1f);
    checkParamSignal<3>(mss::Field::LinkK, 2, "setK", 0.2f, 0.1f);
}

TEST(ModelFormat, EveryParamFieldMatchesItsSetter) {
    using F = mss::Field;
    checkParamSignal<2>(F::MassM, 1, "setM", 2.f, 1.f);
    checkParamSignal<2>(F::MassDEnv, 1, "setDEnv", 0.04f, 0.03f);
    checkParamSignal<2>(F::MassDEnvOffset, 1, "setDEnvOffset", 0.01f, 0.01f);
    checkParamSignal<2>(F::LinkD, 0, "setD", 0.04f, 0.03f);
    checkParamSignal<2>(F::LinkL, 1, "setL", 1.6f, 0.5f);
    checkParamSignal<2>(F::NLK, 0, "setNLK", 0.1f, 0.05f);
    checkParamSignal<2>(F::NLD, 1, "setNLD", 0.02f, 0.02f);
    checkParamSignal<2>(F::NLPow, 0, "setNLKPow", 2.f, 1.f);
    checkParamSignal<2>(F::NLL, 0, "setNLL", 1.4f, 0.6f);
    checkParamSignal<2>(F::NLLMin, 0, "setNLLMin", 1.6f, 0.6f);
    checkParamSignal<2>(F::NLLMax, 1, "setNLLMax", 2.2f, 1.4f);
    checkParamSignal<3>(F::NLL, 1, "setNLL", 1.6f, 0.6f);
    checkParamSignal<1>(F::NLL, 0, "setNLL", -0.4f, 0.6f);
}

// ---- malformed buffers ----

// Loads a valid model first (so "left as it was" is observable), then the bad buffer.
template <int Dim>
void expectRejected(const std::vector<float>& bad, const char* what, long size = -1, int inlets = 2, int outlets = 2,
                    const mss::Capacity& cap = mss_test::makeCapacity()) {
    Model<Dim> m(inlets, outlets, 1, cap);
    Example ex = makeExample<Dim>();
    mss::Error err;
    if (cap.masses >= 4 && cap.links >= 3 && cap.nlLinks >= 2 && cap.inBindings >= 2 && cap.outBindings >= 4 && inlets >= 2 && outlets >= 2) {
        ASSERT_TRUE(load(m, ex.packer.pack(), err)) << err.text();
        ASSERT_FALSE(isEmpty(snapshot(m.net)));
    }
    const Snapshot before = snapshot(m.net);
    mss::Error badErr;
    EXPECT_FALSE(mss::loadModel(bad.empty() ? nullptr : bad.data(), size < 0 ? long(bad.size()) : size, inlets,
                                outlets, m.net, badErr))
        << what;
    EXPECT_STRNE(badErr.text(), "") << what << ": refused without a message";
    EXPECT_TRUE(snapshot(m.net) == before) << what << ": a refused model changed the loaded one";
}

template <int Dim> void checkMalformedHeaders() {
    using namespace mss::format;
    const Example ex = makeExample<Dim>();
    const std::vector<float> good = ex.packer.pack();
    auto with = [&](int index, float value) {
        std::vector<float> b = good;
        b[static_cast<std::size_t>(index)] = value;
        return b;
    };
    expectRejected<Dim>({}, "empty buffer");
    expectRejected<Dim>(std::vector<float>(good.begin(), good.begin() + 10), "too small");
    expectRejected<Dim>(std::vector<float>(good.begin(), good.begin() + kHeaderSize + kBoundsSize - 1), "header only");
    expectRejected<Dim>(with(HMagic, 7336), "bad magic");
    expectRejected<Dim>(with(HMagic, 0), "zero magic");
    expectRejected<Dim>(with(HMagic, kNaN), "NaN magic");
    expectRejected<Dim>(with(HVersion, 3), "version 3");
    expectRejected<Dim>(with(HVersion, 0), "version 0");
    expectRejected<Dim>(with(HVersion, 1.5f), "version 1.5");
    expectRejected<Dim>(with(HDim, float(Dim % 3 + 1)), "another dimension");
    expectRejected<Dim>(with(HDim, 0), "dim 0");
    expectRejected<Dim>(with(HDim, 4), "dim 4");
    expectRejected<Dim>(with(HDim, 1.5f), "dim 1.5");
    expectRejected<Dim>(with(HDim, kNaN), "dim NaN");
    for (int field = HMasses; field <= HOutlets; ++field) {
        const std::string f = "header field " + std::to_string(field);
        expectRejected<Dim>(with(field, -1), (f + " negative").c_str());
        expectRejected<Dim>(with(field, 0.5f), (f + " not an integer").c_str());
        expectRejected<Dim>(with(field, 1e9f), (f + " huge").c_str());
        expectRejected<Dim>(with(field, float(kMaxCount)), (f + " 2^24").c_str());
        expectRejected<Dim>(with(field, kNaN), (f + " NaN").c_str());
        expectRejected<Dim>(with(field, kInf), (f + " Inf").c_str());
    }
    // counts that fit the rules but not the buffer
    for (int field = HMasses; field <= HParamBindings; ++field)
        expectRejected<Dim>(with(field, good[static_cast<std::size_t>(field)] + 1), "one record more than present");
    expectRejected<Dim>(with(HMasses, 1e6f), "a million masses in a small buffer");
    expectRejected<Dim>(good, "truncated by one float", long(good.size()) - 1);
}

TEST(ModelFormat, MalformedHeadersAreRefused1D) { checkMalformedHeaders<1>(); }
TEST(ModelFormat, MalformedHeadersAreRefused2D) { checkMalformedHeaders<2>(); }
TEST(ModelFormat, MalformedHeadersAreRefused3D) { checkMalformedHeaders<3>(); }

template <int Dim> void checkMalformedRecords() {
    Example ex = makeExample<Dim>();
    ex.packer.params = { 0.3f };
    ex.packer.paramBindings = { { 0, float(mss::Field::LinkK), 0, 0.5f } };
    const Packer& p = ex.packer;
    const std::vector<float> good = p.pack();
    {
        Model<Dim> m(2, 2);
        mss::Error err;
        ASSERT_TRUE(load(m, good, err)) << "the base model must be valid: " << err.text();
    }
    auto with = [&](int index, float value) {
        std::vector<float> b = good;
        b[static_cast<std::size_t>(index)] = value;
        return b;
    };
    const float nMasses = float(p.masses.size());

    // a NaN or an infinity anywhere after the header is refused
    for (int i = mss::format::kHeaderSize; i < int(good.size()); ++i)
        for (float v : { kNaN, kInf, -kInf })
            expectRejected<Dim>(with(i, v), ("non-finite value at float " + std::to_string(i)).c_str());

    // link and NLlink indices: out of range, negative, not an integer
    for (int end = 0; end < 2; ++end) {
        for (float v : { nMasses, -1.f, 0.5f, 1e30f }) {
            expectRejected<Dim>(with(p.linkOffset(1) + end, v), "link mass index");
            expectRejected<Dim>(with(p.nlOffset(1) + end, v), "NLlink mass index");
        }
    }
    // bindings: kind, axis, inlet/outlet, mass
    for (float v : { 2.f, -1.f, 0.5f })
        expectRejected<Dim>(with(p.inOffset(0), v), "input kind");
    for (float v : { 3.f, -1.f, 1.5f })
        expectRejected<Dim>(with(p.outOffset(0), v), "output kind");
    for (float v : { float(Dim), -1.f, 0.5f }) {
        expectRejected<Dim>(with(p.inOffset(0) + 1, v), "input axis");
        expectRejected<Dim>(with(p.outOffset(0) + 1, v), "output axis");
    }
    for (float v : { 2.f, -1.f, 0.5f }) { // the UGen has 2 inlets and 2 outlets
        expectRejected<Dim>(with(p.inOffset(1) + 2, v), "inlet the UGen lacks");
        expectRejected<Dim>(with(p.outOffset(1) + 2, v), "outlet the UGen lacks");
    }
    for (float v : { nMasses, -1.f, 0.5f }) {
        expectRejected<Dim>(with(p.inOffset(0) + 3, v), "input mass");
        expectRejected<Dim>(with(p.outOffset(0) + 3, v), "output mass");
    }
    // the same model on a UGen with fewer inputs or outputs than it binds
    expectRejected<Dim>(good, "model reads inlet 1 of a 1-inlet UGen", -1, 1, 2);
    expectRejected<Dim>(good, "model writes outlet 1 of a 1-outlet UGen", -1, 2, 1);

    // parameter bindings: parameter index, field code, element index per field kind
    const int pb = p.paramBindingOffset(0);
    for (float v : { 1.f, -1.f, 0.5f })
        expectRejected<Dim>(with(pb, v), "parameter index");
    for (float v : { float(mss::Field::Count), -1.f, 2.5f, 99.f })
        expectRejected<Dim>(with(pb + 1, v), "field code");
    struct {
        mss::Field field;
        float count;
    } targets[] = { { mss::Field::MassM, nMasses },
                    { mss::Field::LinkK, float(p.links.size()) },
                    { mss::Field::NLK, float(p.nlLinks.size()) } };
    for (const auto& t : targets) {
        std::vector<float> b = with(pb + 1, float(t.field));
        b[static_cast<std::size_t>(pb + 2)] = t.count;
        expectRejected<Dim>(b, "element index out of range for its field");
        b[static_cast<std::size_t>(pb + 2)] = -1;
        expectRejected<Dim>(b, "negative element index");
    }
}

TEST(ModelFormat, MalformedRecordsAreRefused1D) { checkMalformedRecords<1>(); }
TEST(ModelFormat, MalformedRecordsAreRefused2D) { checkMalformedRecords<2>(); }
TEST(ModelFormat, MalformedRecordsAreRefused3D) { checkMalformedRecords<3>(); }

TEST(ModelFormat, ModelBeyondCapacityIsRefused) {
    Example ex = makeExample<2>();
    ex.packer.params = { 0.3f };
    ex.packer.paramBindings = { { 0, float(mss::Field::LinkK), 0, 0.5f } };
    const std::vector<float> good = ex.packer.pack();
    const mss::Capacity full = mss_test::makeCapacity();
    {
        Model<2> m(2, 2, 1, full);
        mss::Error err;
        ASSERT_TRUE(load(m, good, err)) << err.text();
    }
    // each capacity one below what the model needs (4 masses, 3 links, 2 NLlinks, 2 in,
    // 4 out, 1 parameter, 1 parameter binding)
    int mss::Capacity::*fields[] = { &mss::Capacity::masses,     &mss::Capacity::links,
                                     &mss::Capacity::nlLinks,    &mss::Capacity::inBindings,
                                     &mss::Capacity::outBindings, &mss::Capacity::params,
                                     &mss::Capacity::paramBindings };
    const int need[] = { 4, 3, 2, 2, 4, 1, 1 };
    for (int k = 0; k < 7; ++k) {
        mss::Capacity cap = full;
        cap.*fields[k] = need[k] - 1;
        expectRejected<2>(good, "capacity too small", -1, 2, 2, cap);
        cap.*fields[k] = need[k]; // exactly enough is fine
        Model<2> m(2, 2, 1, cap);
        mss::Error err;
        EXPECT_TRUE(load(m, good, err)) << "capacity exactly reached, field " << k << ": " << err.text();
    }
}

// ---- random corruption ----

TEST(ModelFormat, RandomMutationsNeverCrash) {
    Example ex = makeExample<2>();
    ex.packer.params = { 0.3f, 1.f };
    ex.packer.paramBindings = { { 0, float(mss::Field::LinkK), 0, 0.5f }, { 1, float(mss::Field::NLPow), 1, 1.f } };
    const std::vector<float> good = ex.packer.pack();
    const float special[] = { kNaN, kInf, -kInf, -1, 1e30f, 0.5f, 0, 1, 2, 3, -0.f, 1e-30f, 7335, 16777216.f };
    std::mt19937 rng(12345);
    std::uniform_int_distribution<int> where(0, int(good.size()) - 1), howMany(1, 3);
    std::uniform_real_distribution<float> anyValue(-5, 5);
    std::bernoulli_distribution useSpecial(0.7);
    std::uniform_int_distribution<int> whichSpecial(0, int(sizeof special / sizeof special[0]) - 1);

    Model<2> m(2, 2);
    const Channels in = testInputs(64);
    int accepted = 0, refused = 0;
    for (int iter = 0; iter < 20000; ++iter) {
        std::vector<float> b = good;
        for (int k = howMany(rng); k > 0; --k)
            b[static_cast<std::size_t>(where(rng))] = useSpecial(rng) ? special[whichSpecial(rng)] : anyValue(rng);
        mss::Error err;
        const Snapshot before = snapshot(m.net);
        if (load(m, b, err)) {
            ++accepted;
            ASSERT_LE(m.net.numMasses(), m.net.capacity().masses);
            m.run(64, in); // must not crash; NaN results are allowed
        } else {
            ++refused;
            ASSERT_STRNE(err.text(), "") << "iteration " << iter;
            ASSERT_TRUE(snapshot(m.net) == before) << "iteration " << iter << ": a refused model changed the loaded one";
        }
    }
    // both paths were exercised
    EXPECT_GT(accepted, 1000);
    EXPECT_GT(refused, 1000);
}

} // namespace
