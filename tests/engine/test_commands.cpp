// The command layer (mss_commands.hpp): every pmpd message name is accepted with good
// arguments where the model has it and does what it says; bad arguments are refused with
// a message and change nothing; reset; quirk Q-A3 and setLCurrent; isFinite; capacity.
#include "test_helpers.hpp"

#include <limits>

using mss_test::Channels;
using mss_test::Model;
using mss_test::Snapshot;
using mss_test::snapshot;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// buildBase's xlinks before its pluck and clipped links: tabLink, two pmpdLinks, then a
// tLink (2D/3D) and a hinge (2D).
int firstMiLibXLink(int dim) { return 3 + (dim > 1) + (dim == 2); }

// A small network with everything the commands address: 3 masses (one fixed), 2 links,
// 2 NLlinks, 2 inlets, 2 outlets, one output binding so a run shows the state.
template <int Dim> void buildBase(Model<Dim>& m) {
    const float x[3][3] = { { 0, 0, 0 }, { 0.5f, 0.3f, 0.2f }, { -0.7f, 0.4f, -0.3f } };
    const float M[3] = { 0, 1, 1.5f };
    for (int i = 0; i < 3; ++i) {
        std::vector<float> args { M[i] };
        for (int a = 0; a < Dim; ++a)
            args.push_back(x[i][a]);
        if (Dim > 1)
            args.push_back(0.01f); // DEnv
        m.msg("mass", args);
        if (Dim == 1)
            m.msg("setDEnv", { float(i), 0.01f }); // an MSS extension in 1D
    }
    m.msg("link", { 0, 1, 0.1f, 0.05f, Dim > 1 ? 0.4f : 0.f });
    m.msg("link", { 1, 2, 0.05f, 0.02f, Dim > 1 ? 0.9f : 0.f });
    m.msg("NLlink", { 0, 2, 0.08f, 0.01f, 1.5f, Dim > 1 ? 0.5f : -0.2f });
    m.msg("NLlink", { 1, 2, 0.1f, 0.02f, 1.5f, Dim > 1 ? 1.f : 0.3f, Dim > 1 ? 0.f : -3.f, 3 });
    m.msg(Dim == 1 ? "outPos" : "outPosX", { 0, 1, 1 });
    // xlinks: 0 a tabLink morphing between two K tables (buffers 10, 11), 1 a creeping
    // pmpd link, 2 an inactive one, then (2D/3D) a tLink and (2D) a hinge
    m.msg("tabLink", { 0, 1, 10, 1, -1, 1, 2 });
    static const std::vector<float> tableA { 0.f, 0.02f, 0.04f, 0.06f }, tableB { 0.f, 0.1f, 0.f, -0.1f };
    m.net.bindTable(0, tableA.data(), int(tableA.size()), 1);
    m.net.bindTable(1, tableB.data(), int(tableB.size()), 1);
    m.msg("setXK", { 0, 0.5f });
    m.msg("setXD", { 0, 0.01f });
    m.msg("pmpdLink", { 1, 2, 0.05f, 0.01f });
    m.msg("setCreep", { 1, 0.01f });
    m.msg("pmpdLink", { 0, 2, 0.05f, 0.01f });
    m.msg("setInactive", { 2 });
    if (Dim > 1)
        m.msg("tLink", { 0, 2, 0.05f, 0.01f, 1, 1, 1 });
    if (Dim == 2)
        m.msg("hinge", { 0, 1, 2, 0.01f, 0.001f });
    // then mi.lib's laws (a model's, no pmpd message makes them): a pluck reaching over
    // masses 0 and 1 (scale 2), a clipped spring on 1 and 2 (setScale, setKCubic, setKMax)
    const int pluck = m.net.numXLinks();
    ASSERT_EQ(pluck, firstMiLibXLink(Dim));
    m.msg("pmpdLink", { 0, 1, 0.1f, 0.01f });
    m.msg("pmpdLink", { 1, 2, 0.05f, 0.01f });
    m.net.xlink(pluck).kind = int(mss::LawKind::Pluck);
    m.net.xlink(pluck).param(mss::LawParam::Scale) = 2.f;
    m.net.xlink(pluck + 1).kind = int(mss::LawKind::Clipped);
    m.net.xlink(pluck + 1).L0 = 0.f;
    m.net.xlink(pluck + 1).param(mss::LawParam::KCubic) = 0.1f;
    m.net.xlink(pluck + 1).param(mss::LawParam::KMax) = 1.f;
    m.net.xlinksReshaped();
    // a persistent interactor for setInter: a gentle ambient viscosity on every mass
    mss::Interactor amb = mss::interactorFromArgs<Dim>(mss::InterKind::Ambient, nullptr, 0);
    amb.p[6] = 0.001f;
    ASSERT_EQ(m.net.addInteractor(amb, nullptr, -1), 0);
}

// Runs the network a little and returns the state, so hidden changes (K, D, bounds...) show.
template <int Dim> Snapshot runAndSnapshot(Model<Dim>& m, Channels* out = nullptr) {
    Channels o = m.run(60, { { 0.3f }, { -0.2f } });
    if (out)
        *out = o;
    return snapshot(m.net);
}

// Which commands a Dim-D model has: no axis beyond Dim, `float` only in 1D (pmpd~),
// tLink in 2D/3D, hinges in 2D (pmpd2d).
bool existsIn(const mss::CommandSpec& c, int dim) {
    if (c.op == mss::Op::TLink)
        return dim > 1;
    if (c.op == mss::Op::Hinge)
        return dim == 2;
    if (c.op == mss::Op::Interact)
        return mss::inter::existsIn(mss::InterKind(c.axis), dim);
    if (c.op == mss::Op::Stat || c.op == mss::Op::TestMass || c.op == mss::Op::TestLink)
        return true; // axis: not an axis (the statistic, the test's form)
    if (c.op == mss::Op::Output) { // axis: the out::code (test_outputs.cpp checks each form)
        const auto q = mss::out::qtyOf(c.axis);
        const auto k = mss::out::compOf(c.axis);
        return dim == 1 ? mss::out::exists<1>(q, k) : dim == 2 ? mss::out::exists<2>(q, k) : mss::out::exists<3>(q, k);
    }
    if (c.op != mss::Op::SetX && c.op != mss::Op::Interact && c.axis >= dim)
        return false;
    if (c.op == mss::Op::ForceAll)
        return dim == 1;
    if (c.op == mss::Op::SetPosSpherical)
        return dim == 3;
    return true;
}

bool isQuery(mss::Op op) {
    return op == mss::Op::ClosestMass || op == mss::Op::GrabMass || op == mss::Op::TestMass || op == mss::Op::TestLink
        || op == mss::Op::Stat || op == mss::Op::ClosestMassN || op == mss::Op::MassInfo
        || op == mss::Op::LinkInfo || op == mss::Op::Output;
}

// Good arguments for every operation, chosen so that the effect shows.
std::vector<float> goodArgs(const mss::CommandSpec& c, int dim) {
    using mss::Op;
    using mss::XField;
    const float pluck = float(firstMiLibXLink(dim)), clipped = pluck + 1;
    if (c.op == Op::Interact)
        switch (mss::InterKind(c.axis)) {
        case mss::InterKind::Ambient: return { -1, 0.01f, 0.01f, 0.01f };
        case mss::InterKind::Circle: return { -1, 0, 0, 0.1f, 0.01f };
        case mss::InterKind::Line: return { -1, 0, 0, 1, 0, 0.01f };
        case mss::InterKind::Segment: return { -1, 10, 0, -10, 0, 100, 0.01f };
        case mss::InterKind::Sphere: return { -1, 0, 0, 0, 0, 0.01f };
        case mss::InterKind::Plane: return { -1, 0, 0, 1, 0, 0, 0, 0.01f };
        case mss::InterKind::Cylinder: return { -1, 0, 0, 1, 0, 0, 0, 0, 0.01f };
        case mss::InterKind::Matrix: return { -1, 0.1f, -1, 1, -1, 1, 2, 2, 10 };
        default: return {};
        }
    if ((c.op == Op::TestMass || c.op == Op::TestLink) && mss::TestReport(c.axis) == mss::TestReport::One)
        return { 0, 1, 0, 1 }; // tag, element 1, mobile / active 1
    if (c.op == Op::Output && mss::out::formOf(c.axis) == mss::out::Form::Distance)
        return { 0, 1 };
    if (c.op == Op::SetX)
        switch (XField(c.axis)) {
        case XField::Morph: return { 0, 0.5f };
        case XField::KTab: return { 0, 3 };
        case XField::DTab: return { 0, 0.5f };
        case XField::LMin: return { 1, 10 };  // closes the gate
        case XField::LMax: return { 1, -10 }; // closes the gate
        case XField::FMax: return { 1, 1e-4f };
        case XField::Plastic: return { 1, 1e6f }; // stops the creep
        case XField::DOffset: return { 1, 0.01f };
        case XField::Scale: return { pluck, 0.8f }; // |e| ~ 0.5-0.6: from K e to K (s/2 - e)
        case XField::KCubic: return { clipped, 0.3f };
        case XField::KMax: return { clipped, 0.06f }; // below K + Kc e^2
        default: return { 1, 0.3f };
        }
    switch (c.op) {
    case Op::Mass: return { 1, 0.5f, 0.5f, 0.5f, 0.1f };
    case Op::Link: return { 0, 2, 0.1f, 0.01f, 0.5f };
    case Op::NLLink: return { 0, 1, 0.1f, 0, 1.5f, 0, -1, 1 };
    case Op::InPos:
    case Op::InForce: return { 1, 2, 0.5f };
    case Op::OutPos:
    case Op::OutSpeed:
    case Op::OutSpeedNorm: return { 1, 2, 0.5f };
    case Op::Pos: return { 1, 0.25f };
    case Op::Force: return { 1, 0.25f };
    case Op::ForceAll: return { 0.5f };
    case Op::SetK: return { 1, 0.3f };
    case Op::SetD: return { 1, 0.3f };
    case Op::SetL: return { 1, 0.3f };
    case Op::SetLCurrent: return { 1, 0.5f };
    case Op::SetM: return { 1, 3 };
    case Op::SetDEnv: return { 1, 0.2f };
    case Op::SetDEnvOffset: return { 1, 0.05f };
    case Op::SetNLK: return { 1, 0.3f, 2 };
    case Op::SetNLKPow: return { 1, 2.5f };
    case Op::SetNLD: return { 1, 0.5f };
    case Op::SetNLL: return { 1, -0.5f };
    case Op::SetNLLMin: return { 1, 10 };  // closes the gate
    case Op::SetNLLMax: return { 1, -10 }; // closes the gate
    case Op::SetNLLCurrent: return { 1, 0.5f };
    case Op::Min: return { 0.1f };
    case Op::Max: return { 0.1f };
    case Op::MinAll: return { 0.1f, 0.1f, 0.1f };
    case Op::MaxAll: return { 0.1f, 0.1f, 0.1f };
    case Op::Reset: return {};
    case Op::TabLink: return { 0, 2, 3, 2, -1, 1 };
    case Op::PmpdLink: return { 0, 1, 0.1f, 0.01f, 1.5f };
    case Op::TLink: return { 0, 1, 0.1f, 0.01f, 1, -1, 1 };
    case Op::Hinge: return { 1, 2, 0, 0.1f, 0.01f };
    case Op::SetX: return {};
    case Op::SetXLCurrent: return { 1, 0.5f };
    case Op::SetActive: return { 2 };
    case Op::SetInactive: return { 1 };
    case Op::SetEnd1: return { 1, 0 };
    case Op::SetEnd2: return { 1, 0 };
    case Op::SetEnd: return { 1, 0, 1 };
    case Op::SetBreak: return { 1, 1e-3f };
    case Op::SetSpeedLimit: return { 1, 1e-4f };
    case Op::SetOverdamp: return { 1, 10 };
    case Op::Gravity: return { 0.01f, -0.02f, 0.03f };
    case Op::MassMin: return { 1, 5, 5, 5 };
    case Op::MassMax: return { 1, -5, -5, -5 };
    case Op::Interact: return {};
    case Op::SetInter: return { 0, 0, 0.05f };
    case Op::ClosestMass: return { 0.1f, 0.1f, 0.1f };
    case Op::GrabMass: return { 0.5f, 1, 1, 1 }; // grab = the argument after dim coordinates
    case Op::TestMass: return { 0, float(int(mss::MassTest::PosSup)), 0 };
    case Op::TestLink: return { 0, float(int(mss::LinkTest::Active)), 1 };
    case Op::Stat: return {};
    case Op::ClosestMassN: return { 2, 0.1f, 0.1f, 0.1f };
    case Op::MassInfo: return { 1 };
    case Op::LinkInfo: return { 1 };
    case Op::SetPosState:
    case Op::AddPos:
    case Op::SetSpeed:
    case Op::SetForce: return { 1, 0.25f, -0.125f, 0.0625f };
    case Op::SetFixed: return { 1 };
    case Op::SetMobile: return { 0 }; // mass 0 is fixed (M = 0): mobile with M = 1
    case Op::DelMass: return { 2 };   // mass 1 has an output binding: 2 is free to go
    case Op::DelLink: return { 1 };
    case Op::AddL: return { 1, 0.3f };
    case Op::SetPosSpherical: return { 1, 0.5f, 0.3f, 0.2f };
    case Op::Output: // every element (massDistance: above)
    case Op::OutputTable:
    case Op::TestMassTable:
    case Op::TestLinkTable: return {};
    }
    return {};
}

template <int Dim> void checkEveryCommand() {
    int accepted = 0;
    for (const mss::CommandSpec& c : mss::kCommands) {
        if (mss::isOutput(c.op) && c.op != mss::Op::Output)
            continue; // the table outputs wait for an instance's step: test_outputs.cpp
        Model<Dim> m(2, 2), twin(2, 2);
        buildBase(m);
        buildBase(twin);
        // a few steps first, so velocities, Lprev and Lstore are not the initial ones
        m.run(5, { { 0.3f }, { -0.2f } });
        twin.run(5, { { 0.3f }, { -0.2f } });
        const Snapshot before = snapshot(m.net);
        bool ok = m.tryMsg(c.name, goodArgs(c, Dim));
        if (!existsIn(c, Dim)) {
            EXPECT_FALSE(ok) << c.name << " must not exist in " << Dim << "D";
            EXPECT_FALSE(m.lastError.empty()) << c.name;
            EXPECT_TRUE(snapshot(m.net) == before) << c.name << " changed the network although refused";
            continue;
        }
        ++accepted;
        EXPECT_TRUE(ok) << c.name << " in " << Dim << "D: " << m.lastError;
        if (isQuery(c.op)) { // answers rather than changes (grabMass also moves on later calls)
            EXPECT_NE(m.reply.name, nullptr) << c.name << " gave no reply";
            continue;
        }
        // it has an effect: on the state right away, or on how the network runs
        Channels outM, outTwin;
        const bool changedNow = !(snapshot(m.net) == before);
        const Snapshot afterM = runAndSnapshot(m, &outM), afterTwin = runAndSnapshot(twin, &outTwin);
        const bool changedLater = !(afterM == afterTwin) || !Snapshot::bitEqual(outM[0], outTwin[0])
            || !Snapshot::bitEqual(outM[1], outTwin[1]);
        EXPECT_TRUE(changedNow || changedLater) << c.name << " in " << Dim << "D had no visible effect";
    }
    EXPECT_GT(accepted, 20);
}

TEST(Commands, EveryCommandWorksWhereItExists1D) { checkEveryCommand<1>(); }
TEST(Commands, EveryCommandWorksWhereItExists2D) { checkEveryCommand<2>(); }
TEST(Commands, EveryCommandWorksWhereItExists3D) { checkEveryCommand<3>(); }

TEST(Commands, UnknownNameIsNotFound) {
    EXPECT_EQ(mss::findCommand("nosuch"), nullptr);
    EXPECT_EQ(mss::findCommand("Mass"), nullptr); // names are case-sensitive, like Pd selectors
    ASSERT_NE(mss::findCommand("setNLLCurrent"), nullptr);
    EXPECT_EQ(mss::findCommand("setNLLCurrent")->op, mss::Op::SetNLLCurrent);
}

// Specific effects of the creation and binding commands.
TEST(Commands, CreationCommandsStoreWhatTheySay) {
    Model<2> m(2, 2);
    m.msg("mass", { 2, 0.5f, -0.25f, 0.1f });
    m.msg("mass", { -1, 1.5f, -0.25f });
    EXPECT_EQ(m.net.numMasses(), 2);
    EXPECT_EQ(m.net.position(0, 0), 0.5f);
    EXPECT_EQ(m.net.position(1, 0), -0.25f);
    m.msg("link", { 0, 1, 0, 0, 0.5f }); // K = D = 0: no force, only the stored rest length
    EXPECT_EQ(m.net.linkRest(0), 0.5f);
    m.msg("NLlink", { 0, 1 }); // only the two masses: K 0, D 0, Pow 1, L0 0, gate +-1e6
    EXPECT_EQ(m.net.nlRest(0), 0.f);
    m.msg("forceX", { 0, 1 });
    m.msg("forceX", { 0, 1 }); // additive
    EXPECT_EQ(m.net.force(0, 0), 2.f);
    m.msg("posY", { 1, 3 });
    EXPECT_EQ(m.net.position(1, 1), 3.f);
    EXPECT_EQ(m.net.velocity(1, 1), 0.f); // pos leaves the velocity alone
    // the mass with M = 2 and DEnv 0.1 takes force/2 and then damps
    m.msg("outSpeedX", { 0, 0, 1 });
    m.msg("outSpeedX", { 1, 1, 1 }); // the fixed mass (M = -1 is fixed)
    Channels out = m.run(2);
    EXPECT_EQ(out[0][0], 1.f);
    EXPECT_NEAR(out[0][1], 1 - 0.1f * 1 / 2, 1e-7);
    EXPECT_EQ(out[1][0], 0.f);
}

// 1D: `link` has no rest length in pmpd~ (the 5th argument is an MSS extension); the
// 3rd argument of `mass` is accepted and ignored.
TEST(Commands, OneDLinkAndMassArguments) {
    Model<1> m;
    m.msg("mass", { 0, 0, 7 });
    m.msg("mass", { 1, 1 });
    m.msg("link", { 0, 1, 0.1f, 0 });
    EXPECT_EQ(m.net.linkRest(0), 0.f);
    EXPECT_EQ(m.net.numMasses(), 2);
    EXPECT_EQ(m.net.position(0, 0), 0.f);
}

// ---- refused commands change nothing ----

struct BadCommand {
    int dim; // 0: every dim
    const char* name;
    std::vector<float> args;
};

const std::vector<BadCommand>& badCommands() {
    static const std::vector<BadCommand> list = {
        // index out of range (the base has 3 masses, 2 links, 2 NLlinks)
        { 0, "setK", { 2, 1 } },
        { 0, "setK", { -1, 1 } },
        { 0, "setD", { 5, 1 } },
        { 0, "setL", { 2, 1 } },
        { 0, "setLCurrent", { 2 } },
        { 0, "setM", { 3, 1 } },
        { 0, "posX", { 3, 1 } },
        { 0, "pos", { -1, 1 } },
        { 0, "forceX", { 3, 1 } },
        { 0, "force", { 1e9f, 1 } },
        { 0, "link", { 0, 3, 1, 0 } },
        { 0, "link", { 3, 0, 1, 0 } },
        { 0, "link", { -1, 0, 1, 0 } },
        { 0, "NLlink", { 0, 3 } },
        { 0, "NLlink", { 5, 0, 1 } },
        { 0, "setNLK", { 2, 1 } },
        { 0, "setNLKPow", { 2, 1 } },
        { 0, "setNLD", { -1, 1 } },
        { 0, "setNLL", { 2, 1 } },
        { 0, "setNLLMin", { 2, 1 } },
        { 0, "setNLLMax", { 2, 1 } },
        { 0, "setNLLCurrent", { 2 } },
        { 0, "inPos", { 0, 3, 1 } },
        { 0, "inForce", { 0, -1, 1 } },
        { 0, "outPos", { 0, 3, 1 } },
        { 0, "outSpeed", { 0, 3, 1 } },
        { 2, "setDEnv", { 3, 1 } },
        { 3, "setDEnvOffset", { 3, 1 } },
        // missing index: defaults to -1 internally, i.e. refused
        { 0, "setK", {} },
        { 0, "setM", {} },
        // non-finite arguments
        { 0, "setK", { 0, kNaN } },
        { 0, "setK", { kNaN, 1 } },
        { 0, "mass", { kNaN, 0 } },
        { 0, "mass", { 1, kInf } },
        { 0, "posX", { 0, kInf } },
        { 0, "forceX", { 1, -kInf } },
        { 0, "link", { 0, 1, kNaN } },
        { 0, "NLlink", { 0, 1, 1, 0, kInf } },
        { 0, "maxX", { kNaN } },
        { 0, "minX", { -kInf } },
        { 0, "inPos", { 0, 1, kNaN } },
        { 0, "setNLLCurrent", { 0, kNaN } },
        // axes the model lacks
        { 1, "posY", { 0, 1 } },
        { 1, "forceY", { 0, 1 } },
        { 1, "inPosY", { 0, 0, 1 } },
        { 1, "inForceY", { 0, 0, 1 } },
        { 1, "outPosY", { 0, 0, 1 } },
        { 1, "outSpeedY", { 0, 0, 1 } },
        { 1, "minY", { 0 } },
        { 1, "maxY", { 0 } },
        { 2, "posZ", { 0, 1 } },
        { 2, "inForceZ", { 0, 0, 1 } },
        { 2, "outSpeedZ", { 0, 0, 1 } },
        { 2, "minZ", { 0 } },
        { 2, "outPosZ", { 0, 0, 1 } },
        // messages the model kind does not have
        { 2, "float", { 1 } },
        { 3, "float", { 1 } },
        // xlinks: masses, indices, dimensions, directions
        { 0, "tabLink", { 1, 1 } },
        { 0, "tabLink", { 0, 9 } },
        { 0, "tabLink", { 0, 1, 2.5f } },
        { 0, "tabLink", { 0, 1, 3, 1, -1, 1, 0 } },
        { 0, "pmpdLink", { 0, 3 } },
        { 1, "tLink", { 0, 1, 1, 0, 1 } },
        { 2, "tLink", { 0, 1, 1, 0, 0, 0 } },
        { 1, "hinge", { 0, 1, 2 } },
        { 3, "hinge", { 0, 1, 2 } },
        { 2, "hinge", { 0, 1, 1 } },
        { 0, "setXK", { 9, 1 } },
        { 0, "setMorph", { -1, 1 } },
        { 0, "setCreep", { 0, kNaN } },
        { 0, "setActive", { 7 } },
        { 0, "setEnd", { 0, 1, 1 } },
        { 0, "setEnd1", { 0, 9 } },
        { 0, "setBreak", { 9, 1 } },
        { 0, "setSpeedLimit", { 5, 1 } },
        // a law parameter on an xlink whose law lacks it (1: a pmpd link, 0: a table link)
        { 0, "setScale", { 1, 0.5f } },
        { 0, "setKCubic", { 0, 0.5f } },
        { 0, "setKMax", { 9, 1 } },
        { 0, "setOverdamp", { -1, 1 } },
        { 0, "gravity", { kNaN } },
        { 1, "iCircle", { -1, 0, 0, 1, 1 } },
        { 3, "iCircle", { -1, 0, 0, 1, 1 } },
        { 2, "iSphere", { -1, 0, 0, 0, 1, 1 } },
        { 0, "iAmbient", { 7, 1 } },
        { 0, "iAmbient", { -2, 1 } },
        { 2, "iMatrix", { -1, 1, 0, 1, 0, 1, 2, 2, -1 } },
        { 0, "setInter", { 5, 0, 1 } },
        { 0, "setInter", { 0, 16, 1 } },
        { 0, "testMass", { 0, 99, 1 } },
        { 0, "testLink", { 0, -1, 1 } },
        { 0, "testMassL", { 0, 99, 1 } },
        { 0, "testMassN", { 0, 99, 1, 1 } },
        { 0, "testLinkNumber", { 0, 1 } },
        { 0, "closestMassN", { 0, 0 } },
        { 0, "massInfo", { 99 } },
        { 0, "linkInfo", { 99 } },
        // NLlink needs at least two arguments
        { 0, "NLlink", {} },
        { 0, "NLlink", { 0 } },
        // inlets and outlets the UGen lacks (it has 2 of each)
        { 0, "inPos", { 2, 0, 1 } },
        { 0, "inForce", { -1, 0, 1 } },
        { 0, "outPos", { 2, 0, 1 } },
        { 0, "outSpeed", { 5, 0, 1 } },
        { 2, "outSpeedY", { -1, 0, 1 } },
        // one value per axis
        { 2, "min", { 1 } },
        { 3, "max", { 1, 2 } },
        // pmpd's state setters: masses, values, axes
        { 0, "setPosX", { 3, 1 } },
        { 0, "setPosX", { 0, kNaN } },
        { 0, "setSpeedX", { kNaN, 1 } },
        { 0, "setForce", { -1, 1, 1, 1 } },
        { 0, "addPosX", { 0, kInf } },
        { 0, "setFixed", { 3 } },
        { 0, "setMobile", { kNaN } },
        { 0, "setMobile", {} },
        { 0, "setPow", { 9, 1 } },
        { 1, "setPosY", { 0, 1 } },
        { 1, "addPosY", { 0, 1 } },
        { 2, "setSpeedZ", { 0, 1 } },
        { 2, "setForceZ", { 0, 1 } },
        { 1, "Ymin", { 0 } },
        { 2, "Zmax", { 0 } },
        { 2, "setPos", { 0, 1 } },
        { 3, "addPos", { 0, 1, 2 } },
        { 2, "setSpeed", { 0 } },
    };
    return list;
}

template <int Dim> void checkBadCommands() {
    int checked = 0;
    for (const BadCommand& bad : badCommands()) {
        if (bad.dim != 0 && bad.dim != Dim)
            continue;
        ++checked;
        Model<Dim> m(2, 2), twin(2, 2);
        buildBase(m);
        buildBase(twin);
        m.run(5, { { 0.3f }, { -0.2f } });
        twin.run(5, { { 0.3f }, { -0.2f } });
        const Snapshot before = snapshot(m.net);
        std::string what = std::string(bad.name) + " in " + std::to_string(Dim) + "D (case " + std::to_string(checked) + ")";
        EXPECT_FALSE(m.tryMsg(bad.name, bad.args)) << what << " was accepted";
        EXPECT_FALSE(m.lastError.empty()) << what << " refused without a message";
        EXPECT_TRUE(snapshot(m.net) == before) << what << " changed the state";
        // nothing hidden changed either (K, D, bounds, ...): it runs exactly like the twin
        Channels a, b;
        EXPECT_TRUE(runAndSnapshot(m, &a) == runAndSnapshot(twin, &b)) << what;
        EXPECT_TRUE(Snapshot::bitEqual(a[0], b[0])) << what;
    }
    EXPECT_GT(checked, 30);
}

TEST(Commands, BadArgumentsChangeNothing1D) { checkBadCommands<1>(); }
TEST(Commands, BadArgumentsChangeNothing2D) { checkBadCommands<2>(); }
TEST(Commands, BadArgumentsChangeNothing3D) { checkBadCommands<3>(); }

// ---- capacity ----

TEST(Commands, CapacityExactlyReachedThenOneMoreFails) {
    mss::Capacity cap;
    cap.masses = 4;
    cap.links = 3;
    cap.nlLinks = 2;
    cap.inBindings = 2;
    cap.outBindings = 3;
    Model<2> m(1, 1, 1, cap);
    for (int i = 0; i < 4; ++i)
        m.msg("mass", { 1, float(i), 0 });
    for (int i = 0; i < 3; ++i)
        m.msg("link", { float(i), float(i + 1), 0.1f, 0, 1 });
    for (int i = 0; i < 2; ++i)
        m.msg("NLlink", { float(i), float(i + 2) });
    m.msg("inPosX", { 0, 0, 1 });
    m.msg("inForceY", { 0, 1, 1 }); // one capacity for all input kinds and axes together
    m.msg("outPosX", { 0, 1, 1 });
    m.msg("outPosY", { 0, 1, 1 });
    m.msg("outSpeed", { 0, 2, 1 });
    const Snapshot full = snapshot(m.net);
    EXPECT_EQ(full.masses, 4);
    EXPECT_EQ(full.links, 3);
    EXPECT_EQ(full.nlLinks, 2);
    EXPECT_EQ(full.ins, 2);
    EXPECT_EQ(full.outs, 3);
    const BadCommand more[] = {
        { 0, "mass", { 1, 9, 9 } },         { 0, "link", { 0, 3, 0.1f, 0, 1 } }, { 0, "NLlink", { 0, 3 } },
        { 0, "inForceX", { 0, 2, 1 } },      { 0, "inPosY", { 0, 3, 1 } },        { 0, "outSpeedX", { 0, 3, 1 } },
        { 0, "outPosX", { 0, 0, 1 } },
    };
    for (const BadCommand& c : more) {
        EXPECT_FALSE(m.tryMsg(c.name, c.args)) << c.name << " beyond the capacity";
        EXPECT_NE(m.lastError.find("too many"), std::string::npos) << c.name << ": " << m.lastError;
        EXPECT_TRUE(snapshot(m.net) == full) << c.name;
    }
    // the full network still runs
    m.run(10);
    EXPECT_TRUE(m.net.isFinite());
}

// ---- reset ----

template <int Dim> void checkReset() {
    Model<Dim> m(2, 2);
    buildBase(m);
    m.msg(Dim == 1 ? "inPos" : "inPosX", { 0, 0, 1 });
    for (int a = 0; a < Dim; ++a) {
        m.msg((std::string("min") + "XYZ"[a]).c_str(), { -3 });
        m.msg((std::string("max") + "XYZ"[a]).c_str(), { 3 });
    }
    m.run(10, { { 0.3f }, { -0.2f } });
    m.msg("reset");
    EXPECT_TRUE(mss_test::snapshot(m.net) == Snapshot()) << "reset must remove everything";
    Channels out = m.run(3);
    for (const auto& o : out)
        for (float v : o) {
            EXPECT_EQ(v, 0.f) << "no output binding survives reset";
        }
    // bounds are back to +-1e6: fixed masses created outside them are clamped there
    for (int a = 0; a < Dim; ++a) {
        std::vector<float> above { 0 }, below { 0 };
        for (int b = 0; b < Dim; ++b) {
            above.push_back(b == a ? 2e6f : 0.f);
            below.push_back(b == a ? -2e6f : 0.f);
        }
        if (Dim > 1) {
            above.push_back(0);
            below.push_back(0);
        }
        m.msg("mass", above);
        m.msg("mass", below);
        m.msg(Dim == 1 ? "outPos" : (std::string("outPos") + "XYZ"[a]).c_str(), { 0, 0, 1 });
        m.msg(Dim == 1 ? "outPos" : (std::string("outPos") + "XYZ"[a]).c_str(), { 1, 1, 1 });
        out = m.run(1);
        EXPECT_EQ(out[0][0], 1e6f) << "axis " << a;
        EXPECT_EQ(out[1][0], -1e6f) << "axis " << a;
        m.msg("reset");
    }
    // inside the default bounds nothing is clamped
    m.msg("mass", std::vector<float>(std::size_t(1 + Dim), 0.f));
    m.msg("posX", { 0, 999999 });
    m.msg("outPosX", { 0, 0, 1 });
    EXPECT_EQ(m.run(1)[0][0], 999999.f);
}

TEST(Commands, ResetEmptiesAndRestoresBounds1D) { checkReset<1>(); }
TEST(Commands, ResetEmptiesAndRestoresBounds2D) { checkReset<2>(); }
TEST(Commands, ResetEmptiesAndRestoresBounds3D) { checkReset<3>(); }

// ---- setNLLCurrent (quirk Q-A3) and setLCurrent ----

// pmpd~ stores the deformation x1 - x2 - L0, so setNLLCurrent with p = 1 gives
// L0 := x1 - x2 - L0_old: 1.5 for x1 - x2 = 2 and L0 = 0.5, not 2.
TEST(Commands, QuirkQA3SetNLLCurrent1DUsesTheDeformation) {
    for (float p : { 1.f, 0.5f }) {
        Model<1> m;
        m.msg("mass", { 0, 2 });
        m.msg("mass", { 0, 0 });
        m.msg("NLlink", { 0, 1, 0, 0, 1, 0.5f });
        m.run(1);
        if (p == 1.f)
            m.msg("setNLLCurrent", { 0 }); // p defaults to 1
        else
            m.msg("setNLLCurrent", { 0, p });
        // L0 += p (Lstore - L0) with Lstore = 2 - 0.5 = 1.5
        EXPECT_FLOAT_EQ(m.net.nlRest(0), 0.5f + p * (1.5f - 0.5f)) << "p = " << p;
    }
    Model<1> m;
    m.msg("mass", { 0, 2 });
    m.msg("mass", { 0, 0 });
    m.msg("NLlink", { 0, 1, 0, 0, 1, 0.5f });
    m.run(1);
    m.msg("setNLLCurrent", { 0 });
    EXPECT_EQ(m.net.nlRest(0), 1.5f);
}

// 2D/3D store the length, so setNLLCurrent and setLCurrent set L0 to the current length.
template <int Dim> void checkLCurrentMultiD() {
    for (float p : { 1.f, 0.5f }) {
        Model<Dim> m;
        std::vector<float> a(std::size_t(Dim + 1), 0.f), b(std::size_t(Dim + 1), 0.f);
        b[std::size_t(Dim)] = 2; // along the last axis, at distance 2
        m.msg("mass", a);
        m.msg("mass", b);
        m.msg("link", { 0, 1, 0, 0, 0.5f });
        m.msg("NLlink", { 0, 1, 0, 0, 1, 0.5f });
        m.run(1);
        const std::vector<float> args = p == 1.f ? std::vector<float> { 0 } : std::vector<float> { 0, p };
        m.msg("setLCurrent", args);
        m.msg("setNLLCurrent", args);
        EXPECT_FLOAT_EQ(m.net.linkRest(0), 0.5f + p * (2.f - 0.5f)) << Dim << "D p = " << p;
        EXPECT_FLOAT_EQ(m.net.nlRest(0), 0.5f + p * (2.f - 0.5f)) << Dim << "D p = " << p;
    }
}

TEST(Commands, SetLCurrentAndSetNLLCurrent2D) { checkLCurrentMultiD<2>(); }
TEST(Commands, SetLCurrentAndSetNLLCurrent3D) { checkLCurrentMultiD<3>(); }

// setLCurrent uses the length of the last step (Lprev), not the one after a `pos` move.
TEST(Commands, SetLCurrentUsesTheLastComputedLength) {
    Model<2> m;
    m.msg("mass", { 0, 0, 0 });
    m.msg("mass", { 0, 1, 0 });
    m.msg("link", { 0, 1, 0, 0, 0.5f });
    m.run(1);
    m.msg("posX", { 1, 3 });
    m.msg("setLCurrent", { 0 });
    EXPECT_EQ(m.net.linkRest(0), 1.f);
}

// ---- isFinite ----

TEST(Commands, IsFiniteDetectsNaNAndInf) {
    auto base = [](Model<2>& m) {
        m.msg("mass", { 0, 0, 0 });
        m.msg("mass", { 1, 1, 0 });
        m.msg("link", { 0, 1, 0.1f, 0, 0.5f });
        m.msg("inForceX", { 0, 1, 1 });
        m.msg("inPosY", { 1, 0, 1 });
    };
    {
        Model<2> m(2, 1);
        base(m);
        m.run(10);
        EXPECT_TRUE(m.net.isFinite());
    }
    {   // an infinite force on a free mass
        Model<2> m(2, 1);
        base(m);
        m.run(1, { { kInf } });
        EXPECT_FALSE(m.net.isFinite());
    }
    {   // the command layer refuses it, the engine API takes it
        Model<2> m(2, 1);
        base(m);
        EXPECT_FALSE(m.tryMsg("forceX", { 1, kInf }));
        EXPECT_TRUE(m.net.isFinite());
        m.net.addForce(0, 1, kInf);
        EXPECT_FALSE(m.net.isFinite());
    }
    {   // NaN driven into a position
        Model<2> m(2, 1);
        base(m);
        m.run(1, { {}, { kNaN } });
        EXPECT_FALSE(m.net.isFinite());
    }
    {   // a NaN velocity alone
        Model<2> m(2, 1);
        base(m);
        m.net.setVelocity(1, 1, kNaN);
        EXPECT_FALSE(m.net.isFinite());
        m.msg("reset");
        EXPECT_TRUE(m.net.isFinite());
    }
}

// Q-A2: an NLlink with Pow = -1 at L = L0 gives an infinite force; on the fixed mass
// Inf * invM(0) = NaN.
TEST(Commands, QuirkQA2InfiniteForceMakesFixedMassNaN) {
    Model<2> m;
    m.msg("mass", { 0, 0, 0 });
    m.msg("mass", { 1, 1, 0 });
    m.msg("NLlink", { 0, 1, 1, 0, -1, 1 });
    m.run(1);
    EXPECT_FALSE(m.net.isFinite());
    EXPECT_TRUE(std::isnan(m.net.position(0, 0)));
}

} // namespace

// pmpd's control objects' state setters (pmpd_set.c, pmpd_various.c and the 2D/3D files):
// setPos / setPosX.. set the position and zero the velocity and force of that axis; addPos
// adds to the position only; setSpeed and setForce replace; setFixed stops a mass keeping
// its velocity and M (stored as -M), setMobile frees it with that M (M 0: 1); setPow is an
// xlink's Pow; Xmin .. Zmax are minX .. maxZ. Expected values from those sources.
template <int Dim> void checkStateSetters() {
    Model<Dim> m;
    std::vector<float> at { 2 };
    for (int a = 0; a < Dim; ++a)
        at.push_back(0.5f * float(a + 1));
    if (Dim > 1)
        at.push_back(0);
    m.msg("mass", at);
    m.msg("mass", at);
    for (int a = 0; a < Dim; ++a) {
        m.net.setVelocity(a, 0, 0.25f);
        m.net.addForce(a, 0, 0.125f);
    }
    const char* const X[3] = { "X", "Y", "Z" };
    const int last = Dim - 1;
    // setPosX.. on the last axis: that axis only, velocity and force 0 there
    m.msg((std::string("setPos") + X[last]).c_str(), { 0, 3 });
    EXPECT_EQ(m.net.position(last, 0), 3.f);
    EXPECT_EQ(m.net.velocity(last, 0), 0.f);
    EXPECT_EQ(m.net.force(last, 0), 0.f);
    if (Dim > 1) {
        EXPECT_EQ(m.net.position(0, 0), 0.5f) << "the other axes keep theirs";
        EXPECT_EQ(m.net.velocity(0, 0), 0.25f);
        EXPECT_EQ(m.net.force(0, 0), 0.125f);
    }
    // setPos: every axis
    std::vector<float> v { 0 };
    for (int a = 0; a < Dim; ++a)
        v.push_back(-1.f - float(a));
    m.msg("setPos", v);
    for (int a = 0; a < Dim; ++a) {
        EXPECT_EQ(m.net.position(a, 0), -1.f - float(a));
        EXPECT_EQ(m.net.velocity(a, 0), 0.f);
        EXPECT_EQ(m.net.force(a, 0), 0.f);
    }
    // addPos: the position only
    m.net.setVelocity(0, 0, 0.5f);
    m.msg("addPosX", { 0, 0.25f });
    EXPECT_EQ(m.net.position(0, 0), -0.75f);
    EXPECT_EQ(m.net.velocity(0, 0), 0.5f);
    m.msg("addPos", v);
    EXPECT_EQ(m.net.position(0, 0), -1.75f);
    // setSpeed, setForce: replace
    m.msg((std::string("setSpeed") + X[last]).c_str(), { 1, -0.5f });
    EXPECT_EQ(m.net.velocity(last, 1), -0.5f);
    m.net.addForce(0, 1, 1.f);
    m.msg("setForceX", { 1, 0.375f });
    EXPECT_EQ(m.net.force(0, 1), 0.375f);
    m.msg("setSpeed", v);
    EXPECT_EQ(m.net.velocity(0, 0), -1.f);
    m.msg("setForce", v);
    EXPECT_EQ(m.net.force(last, 0), -1.f - float(last));
    // setFixed keeps M (as -M) and the velocity; setMobile restores M
    m.msg("setFixed", { 1 });
    EXPECT_EQ(m.net.invMass(1), 0.f);
    EXPECT_EQ(m.net.massM(1), -2.f);
    EXPECT_EQ(m.net.velocity(last, 1), -0.5f);
    m.msg("setFixed", { 1 });
    EXPECT_EQ(m.net.massM(1), -2.f) << "fixed twice: still -M";
    m.msg("setMobile", { 1 });
    EXPECT_EQ(m.net.massM(1), 2.f);
    EXPECT_EQ(m.net.invMass(1), 0.5f);
    m.msg("setM", { 1, 0 });
    m.msg("setMobile", { 1 });
    EXPECT_EQ(m.net.massM(1), 1.f) << "M 0: pmpd's control masses have M 1";
    m.msg("setMobile", { 1 });
    EXPECT_EQ(m.net.massM(1), 1.f) << "mobile already: unchanged";
    // setPow, the old bound spellings
    m.msg("pmpdLink", { 0, 1, 0.1f, 0 });
    m.msg("setPow", { 0, 1.5f });
    EXPECT_EQ(m.net.xlink(0).pow, 1.5f);
    m.msg("setXK", { 0, 0 }); // no force: the bounds alone below
    m.msg("Xmin", { -3 });
    m.msg((std::string(X[last]) + "max").c_str(), { 4 });
    m.msg("setPosX", { 0, -10 });
    m.msg((std::string("setPos") + X[last]).c_str(), { 1, 10 });
    m.run(1);
    EXPECT_EQ(m.net.position(0, 0), -3.f) << "Xmin bounds X";
    EXPECT_EQ(m.net.position(last, 1), 4.f) << "the last axis' max";
}

TEST(Commands, PmpdStateSetters1D) { checkStateSetters<1>(); }
TEST(Commands, PmpdStateSetters2D) { checkStateSetters<2>(); }
TEST(Commands, PmpdStateSetters3D) { checkStateSetters<3>(); }
