// The protocol (mss_commands.hpp, mss_model_format.hpp): the record field lists are the
// Buffer's layout (recordOf gives back, field for field, what loadModel read); every
// command that creates or restructures lists what it made or changed, with the values the
// server computed (its done replies: mss_host.hpp's doneReplies); refusals carry their reason and change nothing.
#include "model_packer.hpp"
#include "test_helpers.hpp"

#include <limits>
#include <set>
#include <string>

using mss_test::Model;
using mss_test::Packer;

namespace {

std::vector<float> recordOf(const mss::Network<2>& net, int record, int index) {
    std::vector<float> r(mss::format::kXLinkSize, -999.f);
    r.resize(std::size_t(mss::recordOf(net, record, index, r.data())));
    return r;
}

template <int Dim> std::vector<float> recordOfD(const mss::Network<Dim>& net, int record, int index) {
    std::vector<float> r(mss::format::kXLinkSize, -999.f);
    r.resize(std::size_t(mss::recordOf(net, record, index, r.data())));
    return r;
}

} // namespace

// The field lists add up to the sizes of layout version 1 (the documented table).
TEST(Protocol, RecordSizesAreLayoutVersion1) {
    using namespace mss::format;
    EXPECT_EQ(recordSize(kRecords[RMass], 1), 6);
    EXPECT_EQ(recordSize(kRecords[RMass], 3), 12);
    EXPECT_EQ(kLinkSize, 6);
    EXPECT_EQ(kNLSize, 9);
    EXPECT_EQ(kInSize, 5);
    EXPECT_EQ(kOutSize, 5);
    EXPECT_EQ(kParamBindingSize, 4);
    EXPECT_EQ(kXLinkSize, 27);
    EXPECT_EQ(kMassExtraSize, 8);
    EXPECT_EQ(kMassExtraMinSize, 2);
    EXPECT_EQ(kInteractorSize, 21);
    EXPECT_EQ(kOptionsSize, 4);
    EXPECT_EQ(kHeaderSize + kBoundsSize, 22);
    for (int r = 0; r < RCount; ++r) {
        if (kRecords[r].section >= 0) { // a record section needs at least its record size
            EXPECT_LE(sectionRecordSize(kRecords[r].section), recordSize(kRecords[r], 3)) << kRecords[r].name;
        }
    }
}

// What the server replies for an element is what the Buffer held for it: loadModel and
// recordOf read and write the same fields in the same places.
template <int Dim> void checkRecordsRoundTrip() {
    Packer p;
    p.dim = Dim;
    p.mass(0, { 0.1f, 0.2f, 0.3f }, { 0, 0, 0 }, { 0, 0, 0 }, 0.01f, 0.f);
    p.mass(1.5f, { 0.7f, -0.4f, 0.25f }, { 0.01f, 0.02f, 0.03f }, { 0.001f, 0.002f, 0.003f }, 0.02f, 0.003f);
    p.mass(2, { -0.6f, 0.5f, -0.1f }, { 0, 0, 0 }, { 0, 0, 0 }, 0.f, 0.f);
    p.links.push_back({ 0, 1, 0.1f, 0.01f, 0.3f, 0.35f });
    p.links.push_back({ 1, 2, 0.2f, 0.02f, -0.4f, 0.45f });
    p.nlLinks.push_back({ 0, 2, 0.05f, 0.01f, 1.5f, 0.2f, -3.f, 3.f, 0.25f });
    auto x = Packer::xlink(mss::LawKind::Power, 1, 2, 0.07f, 0.003f, 0.6f, 0.65f, Dim);
    x[mss::format::rec::xLink::creep] = 0.01f;
    x[mss::format::rec::xLink::breakLength] = 2.f;
    x[mss::format::rec::xLink::active] = 0.f;
    p.xlinks.push_back(x);
    const std::vector<float> b = p.pack();
    Model<Dim> m(2, 2);
    mss::Error err;
    ASSERT_TRUE(mss::loadModel(b.data(), long(b.size()), 2, 2, m.net, err)) << err.text();
    using namespace mss::format;
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(recordOfD(m.net, RMass, i), p.masses[std::size_t(i)]) << "mass " << i;
    }
    for (int i = 0; i < 2; ++i) {
        EXPECT_EQ(recordOfD(m.net, RLink, i), p.links[std::size_t(i)]) << "link " << i;
    }
    EXPECT_EQ(recordOfD(m.net, RNLLink, 0), p.nlLinks[0]);
    EXPECT_EQ(recordOfD(m.net, RXLink, 0), p.xlinks[0]);
}

TEST(Protocol, RecordsRoundTrip1D) { checkRecordsRoundTrip<1>(); }
TEST(Protocol, RecordsRoundTrip2D) { checkRecordsRoundTrip<2>(); }
TEST(Protocol, RecordsRoundTrip3D) { checkRecordsRoundTrip<3>(); }

// Every create and restructure command, accepted, lists at least one element (and at most
// maxStateReplies of its op); set commands none.
TEST(Protocol, EveryStructureCommandSaysWhatItDid) {
    Model<2> m(1, 1);
    struct Case {
        const char* name;
        std::vector<float> args;
    };
    const Case cases[] = {
        { "mass", { 1, 0, 0 } },
        { "mass", { 1, 1, 0 } },
        { "mass", { 1, 0.5f, 0.8f } },
        { "link", { 0, 1, 0.1f, 0.01f, 1 } },
        { "NLlink", { 0, 2, 0.1f, 0.01f } },
        { "inPosX", { 0, 0, 1 } },
        { "inForce", { 0, 1, 1 } },
        { "outPosY", { 0, 1, 1 } },
        { "outSpeed", { 0, 2, 1 } },
        { "outSpeedX", { 0, 2, 1 } },
        { "tabLink", { 0, 1, 10, 1, 11, 1 } },
        { "pmpdLink", { 1, 2, 0.1f, 0.01f } },
        { "tLink", { 0, 2, 0.1f, 0.01f, 0, 1 } },
        { "hinge", { 0, 1, 2, 0.01f, 0.001f } },
        { "setLCurrent", { 0, 1 } },
        { "setNLLCurrent", { 0, 0.5f } },
        { "setXLCurrent", { 1, 1 } },
        { "setEnd1", { 1, 0 } },
        { "setEnd2", { 1, 1 } },
        { "setEnd", { 1, 2, 0 } },
        { "setK", { 0, 0.2f } },
        { "posX", { 1, 0.3f } },
        { "addL", { 1, 0.1f } },
        { "delLink", { 0 } },
        { "mass", { 1, 2, 2 } }, // mass 3: no binding reads it
        { "delMass", { 3 } },
        { "reset", {} },
    };
    std::set<std::string> covered;
    for (const Case& c : cases) {
        m.msg(c.name, c.args);
        // no more replies than the unit keeps room for in its reply queue before it runs one
        EXPECT_LE(m.changes.count, mss::maxStateReplies(mss::findCommand(c.name)->op)) << c.name;
        const mss::Role role = mss::roleOf(mss::findCommand(c.name)->op);
        const bool structure = role == mss::Role::Create || role == mss::Role::Restructure;
        if (structure) {
            EXPECT_GT(m.changes.count, 0) << c.name << " made or changed something but says nothing";
            covered.insert(c.name);
        } else
            EXPECT_EQ(m.changes.count, 0) << c.name;
    }
    // every create / restructure op is exercised above (one name per op is enough)
    std::set<int> ops;
    for (const mss::CommandSpec& cmd : mss::kCommands) {
        const mss::Role role = mss::roleOf(cmd.op);
        if ((role == mss::Role::Create || role == mss::Role::Restructure) && covered.count(cmd.name)) {
            ops.insert(int(cmd.op));
        }
    }
    for (const mss::CommandSpec& cmd : mss::kCommands) {
        const mss::Role role = mss::roleOf(cmd.op);
        if (role == mss::Role::Create || role == mss::Role::Restructure) {
            EXPECT_TRUE(ops.count(int(cmd.op))) << cmd.name << ": no case of its op";
        }
    }
}

// The replies carry the server's values: the new element's index, its record (a pmpd
// link's rest length the current length, the hinge's the current angle), new tables first.
TEST(Protocol, CreationRepliesTheServersValues) {
    using namespace mss::format;
    Model<2> m(1, 1);
    m.msg("mass", { 1, 0, 0 });
    m.msg("mass", { 1, 0.3f, 0.4f });
    ASSERT_EQ(m.changes.count, 1);
    EXPECT_EQ(m.changes.items[0].record, RMass);
    EXPECT_EQ(m.changes.items[0].index, 1);
    const std::vector<float> mass = recordOf(m.net, RMass, 1);
    EXPECT_EQ(mass[rec::mass::at(rec::mass::m, 2)], 1.f);
    EXPECT_EQ(mass[rec::mass::at(rec::mass::x, 2) + 1], 0.4f);
    m.msg("pmpdLink", { 0, 1, 0.1f, 0.01f });
    ASSERT_EQ(m.changes.count, 1);
    EXPECT_EQ(m.changes.items[0].record, RXLink);
    const std::vector<float> x = recordOf(m.net, RXLink, m.changes.items[0].index);
    EXPECT_NEAR(x[rec::xLink::xL0], 0.5f, 1e-6f); // |(0.3, 0.4)|: the server measured it
    EXPECT_EQ(x[rec::xLink::law], float(int(mss::LawKind::Power)));
    m.msg("tabLink", { 0, 1, 20, 1, 21, 1, 2 }); // K tables in buffers 20, 21; D table 21: that one again
    ASSERT_EQ(m.changes.count, 3);
    EXPECT_EQ(m.changes.items[0].record, RTable);
    EXPECT_EQ(recordOf(m.net, RTable, m.changes.items[0].index), std::vector<float> { 20.f });
    EXPECT_EQ(m.changes.items[1].record, RTable);
    EXPECT_EQ(recordOf(m.net, RTable, m.changes.items[1].index), std::vector<float> { 21.f });
    EXPECT_EQ(m.changes.items[2].record, RXLink);
    EXPECT_EQ(m.net.xlink(m.changes.items[2].index).dTable, m.changes.items[1].index) << "the D table is the shared one";
    m.msg("outPosY", { 0, 1, 0.5f });
    ASSERT_EQ(m.changes.count, 1);
    EXPECT_EQ(m.changes.items[0].record, ROutBinding);
    const float expected[] = { float(int(mss::OutKind::Pos)), 1, 0, 1, 0.5f };
    EXPECT_EQ(std::vector<float>(m.changes.binding, m.changes.binding + kOutSize),
              std::vector<float>(expected, expected + kOutSize));
    m.msg("reset");
    ASSERT_EQ(m.changes.count, 1);
    EXPECT_EQ(m.changes.items[0].record, mss::kRecordAll);
}

// A refused command says why, lists nothing and changes nothing.
TEST(Protocol, RefusalsCarryTheirReason) {
    mss::Capacity cap = mss_test::makeCapacity();
    cap.masses = 2;
    cap.links = 1;
    Model<2> m(1, 1, 1, cap);
    m.msg("mass", { 1, 0, 0 });
    m.msg("mass", { 1, 1, 0 });
    m.msg("link", { 0, 1, 0.1f, 0 });
    struct Case {
        const char* name;
        std::vector<float> args;
        mss::Refusal why;
    };
    const Case cases[] = {
        { "mass", { 1, 2, 0 }, mss::Refusal::Capacity },
        { "link", { 0, 1, 0.1f, 0 }, mss::Refusal::Capacity },
        { "setK", { 3, 0.1f }, mss::Refusal::NoElement },
        { "posX", { 5, 0.1f }, mss::Refusal::NoElement },
        { "posZ", { 0, 0.1f }, mss::Refusal::NotInDimension },
        { "setInter", { 4, 0, 1 }, mss::Refusal::NoElement },
        { "link", { 0, 1, 0.1f, std::numeric_limits<float>::quiet_NaN() }, mss::Refusal::BadArgument },
    };
    const mss_test::Snapshot before = mss_test::snapshot(m.net);
    for (const Case& c : cases) {
        EXPECT_FALSE(m.tryMsg(c.name, c.args)) << c.name;
        EXPECT_EQ(m.lastReason, int(c.why)) << c.name << ": " << m.lastError;
        EXPECT_EQ(m.changes.count, 0) << c.name;
    }
    EXPECT_TRUE(mss_test::snapshot(m.net) == before);
    Model<3> m3(1, 1);
    m3.msg("mass", { 1, 0, 0, 0 });
    m3.msg("mass", { 1, 1, 0, 0 });
    m3.msg("mass", { 1, 0, 1, 0 });
    EXPECT_FALSE(m3.tryMsg("hinge", { 0, 1, 2 }));
    EXPECT_EQ(m3.lastReason, int(mss::Refusal::NotInDimension));
}

// The names the generated sclang tables carry: one per code, none twice.
TEST(Protocol, EveryCodeHasOneName) {
    std::set<std::string> names;
    for (const mss::CommandSpec& c : mss::kCommands) {
        EXPECT_TRUE(names.insert(c.name).second) << "command " << c.name << " twice";
    }
    names.clear();
    for (const char* n : mss::kMassTestNames) {
        EXPECT_TRUE(names.insert(n).second) << n;
    }
    for (const mss::TestAlias& a : mss::kMassTestAliases) {
        EXPECT_TRUE(names.insert(a.name).second) << a.name;
    }
    for (int r = 0; r < mss::format::RCount; ++r) {
        std::set<std::string> fields;
        for (int k = 0; k < mss::format::kRecords[r].numFields; ++k) {
            EXPECT_TRUE(fields.insert(mss::format::kRecords[r].fields[k].name).second)
                << mss::format::kRecords[r].name << "." << mss::format::kRecords[r].fields[k].name;
        }
    }
}
