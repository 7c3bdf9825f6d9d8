// Table links (pmpd's tabLink, docs/pmpd-behaviour.md §tables and docs/pmpd-scenarios.md
// §S16): the force read from tables by length and length speed, pmpd's table
// interpolation (odd, sgn(0) = -1, last value beyond the end, identity when missing),
// morphing between several K tables, the model buffer's version-2 sections that carry
// them, and version-1 buffers still loading.
#include "model_packer.hpp"
#include "test_helpers.hpp"

#include <algorithm>
#include <limits>

using mss_test::Model;
using mss_test::Packer;

namespace {

// pmpd's T(a, p), written out again from the formula (docs/pmpd-behaviour.md §tables).
double specTable(const std::vector<float>& a, double p) {
    const int n = int(a.size());
    const double s = p > 0 ? 1 : -1;
    const double q = std::fabs(p) * n;
    const int i = int(q);
    if (i >= n - 1)
        return s * a[std::size_t(n - 1)];
    return s * ((q - i) * a[std::size_t(i + 1)] + (1 - (q - i)) * a[std::size_t(i)]);
}

const std::vector<float> kTK { 0.f, 0.2f, 0.4f, 0.6f, 0.8f }; // S16's tK

// S16's scene in pmpd's control order: `mass a 0 1 0, mass b 1 1 x, tabLink t 0 1 tK kL tD dL`,
// then `bang`; returns massForce of b (mass 1).
float s16Force(float xb, float kL, const std::vector<float>* tK, const std::vector<float>* tD, bool bFixed = false,
               int bangs = 1) {
    Model<1> m;
    m.net.setStepOrder(mss::StepOrder::Control);
    m.msg("mass", { 0, 0 });             // a: fixed at 0
    m.msg("mass", { bFixed ? 0.f : 1.f, xb }); // b
    m.msg("tabLink", { 0, 1, tK ? 3.f : -1.f, kL, tD ? 4.f : -1.f, 1 });
    int t = 0;
    if (tK)
        m.net.bindTable(t++, tK->data(), int(tK->size()), 1);
    if (tD)
        m.net.bindTable(t, tD->data(), int(tD->size()), 1);
    m.run(bangs);
    return m.net.force(0, 1);
}

} // namespace

TEST(TableLinks, S16_ForceFromLength) {
    const std::vector<float> zeros(5, 0.f);
    EXPECT_NEAR(s16Force(-0.5f, 1, &kTK, &zeros), 0.5, 1e-6);  // T(0.5) between 0.4 and 0.6
    EXPECT_NEAR(s16Force(-0.5f, 2, &kTK, &zeros), 0.25, 1e-6); // K_L = 2: T(0.25)
    EXPECT_NEAR(s16Force(-3.f, 1, &kTK, &zeros), 0.8, 1e-6);   // beyond the end: the last value
    // against the formula, over a sweep of lengths (both signs: the table is made odd)
    for (float xb = -2.f; xb <= 2.f; xb += 0.0625f) {
        if (xb == 0.f)
            continue; // coincident masses: no force (pmpd's L != 0 gate)
        const double L = double(0.f - xb);
        EXPECT_NEAR(s16Force(xb, 1.3f, &kTK, &zeros), specTable(kTK, L / double(1.3f)), 1e-6) << xb;
    }
}

TEST(TableLinks, S16_DampingTableAndFixedMassAccumulation) {
    // tD = [0.3 ...] with both masses fixed: the length rate is 0, T(0) = -a[0] (sgn(0) = -1),
    // and fixed masses keep accumulating their force: -0.3, then -0.6.
    const std::vector<float> tD { 0.3f, 0.3f, 0.3f, 0.3f, 0.3f }, zeros(5, 0.f);
    EXPECT_NEAR(s16Force(-0.5f, 1, &zeros, &tD, true, 1), -0.3, 1e-6);
    EXPECT_NEAR(s16Force(-0.5f, 1, &zeros, &tD, true, 2), -0.6, 1e-6);
}

TEST(TableLinks, S16_MissingTablesAreTheIdentity) {
    EXPECT_NEAR(s16Force(-0.5f, 1, nullptr, nullptr), 0.5, 1e-6); // F = 1 * 0 + 1 * L
    // a table named but not bound (the UGen: buffer missing) is the identity too
    Model<1> m;
    m.net.setStepOrder(mss::StepOrder::Control);
    m.msg("mass", { 0, 0 });
    m.msg("mass", { 1, -0.5f });
    m.msg("tabLink", { 0, 1, 7, 1, 8, 1 });
    EXPECT_EQ(m.net.numTables(), 2);
    m.run(1);
    EXPECT_NEAR(m.net.force(0, 1), 0.5, 1e-6);
}

TEST(TableLinks, TableReadEdgeCases) {
    const std::vector<float> a { 0.1f, 0.5f, 2.f };
    mss::Table t;
    t.data = a.data();
    t.size = 3;
    EXPECT_FLOAT_EQ(mss::law::readTable(t, 0.f), -0.1f);  // sgn(0) = -1: T(0) = -a[0]
    EXPECT_FLOAT_EQ(mss::law::readTable(t, 0.5f), float(specTable(a, 0.5)));
    EXPECT_FLOAT_EQ(mss::law::readTable(t, -0.5f), -float(specTable(a, 0.5)));
    EXPECT_FLOAT_EQ(mss::law::readTable(t, 0.99f), 2.f);  // q = 2.97 >= n - 1: the last value
    EXPECT_FLOAT_EQ(mss::law::readTable(t, 1e30f), 2.f);  // no integer overflow
    EXPECT_FLOAT_EQ(mss::law::readTable(t, -1e30f), -2.f);
    float nan = std::numeric_limits<float>::quiet_NaN();
    EXPECT_TRUE(std::isfinite(mss::law::readTable(t, nan)));
    // a strided table (a 2-channel Buffer: channel 0)
    const std::vector<float> inter { 0.1f, 9.f, 0.5f, 9.f, 2.f, 9.f };
    mss::Table s;
    s.data = inter.data();
    s.size = 3;
    s.stride = 2;
    EXPECT_FLOAT_EQ(mss::law::readTable(s, 0.5f), mss::law::readTable(t, 0.5f));
}

// The emergence instrument's curve: morph m between K tables interpolates linearly.
TEST(TableLinks, MorphBetweenTables) {
    const std::vector<float> t0 { 0.f, 0.1f, 0.2f, 0.3f }, t1 { 0.f, -0.2f, 0.4f, 0.1f }, t2 { 1.f, 1.f, 1.f, 1.f };
    for (float morph : { 0.f, 0.25f, 1.f, 1.5f, 2.f, 7.f, -1.f }) {
        Model<2> m;
        m.net.setStepOrder(mss::StepOrder::Control);
        m.msg("mass", { 0, 0, 0 });
        m.msg("mass", { 1, 0.3f, 0.4f }); // L = 0.5
        m.msg("tabLink", { 0, 1, 20, 1, -1, 1, 3 }); // K tables in buffers 20, 21, 22
        ASSERT_EQ(m.net.numTables(), 3);
        EXPECT_EQ(m.net.table(2).source, 22.f);
        m.net.bindTable(0, t0.data(), 4, 1);
        m.net.bindTable(1, t1.data(), 4, 1);
        m.net.bindTable(2, t2.data(), 4, 1);
        m.net.xlink(0).D = 0; // no damping table: identity times 0
        m.msg("setMorph", { 0, morph });
        m.run(1);
        const double L = 0.5;
        const std::vector<float>* ts[3] = { &t0, &t1, &t2 };
        double mc = std::min(std::max(double(morph), 0.0), 2.0);
        int j = std::min(int(mc), 1);
        double fr = mc - j;
        double F = (1 - fr) * specTable(*ts[j], L) + fr * specTable(*ts[j + 1], L);
        // f2 += F * (x1 - x2) / L: a positive F pulls mass 1 towards mass 0
        EXPECT_NEAR(m.net.force(0, 1), F * -0.3 / L, 1e-6) << morph;
        EXPECT_NEAR(m.net.force(1, 1), F * -0.4 / L, 1e-6) << morph;
    }
}

// At audio rate (pmpd~ order) the same law; a table link with a linear table [0, 1/n, ...]
// is a linear spring K L (rest length L0 by the index offset): the oscillator of S1.
TEST(TableLinks, LinearTableIsASpring) {
    const int n = 64;
    std::vector<float> lin(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k)
        lin[std::size_t(k)] = float(k) / float(n) * 8.f; // T(p) = 8p for p < (n-1)/n
    Model<1> m;
    m.msg("mass", { 0, 0 });
    m.msg("mass", { 1, -1 });
    m.msg("tabLink", { 0, 1, 0, 8, -1, 1 }); // K_L = 8: T(L / 8) = L
    m.net.bindTable(0, lin.data(), n, 1);
    m.net.xlink(0).K = 0.1f;
    m.net.xlink(0).D = 0.f;
    m.msg("outPos", { 0, 1, 1 });
    std::vector<float> y = m.run(400)[0];
    // mass 1 released from -1, spring 0.1 to a fixed mass at 0: y = -S1's shape
    std::vector<double> ref = mss_test::releasedOscillator(1 - double(0.1f) / 2, 400);
    for (std::size_t k = 0; k < y.size(); ++k) {
        ASSERT_NEAR(y[k], -ref[k], 2e-5) << k;
    }
}

// ---- the model buffer ----

namespace {

// A 2D model with a table link (2 morphed K tables, a D table), a pmpd link and a hinge,
// mass extras and options, in sections after the model.
Packer sectionModel() {
    Packer p;
    p.dim = 2;
    p.mass(0.f, { 0, 0 }, {}, {}, 0, 0);
    p.mass(1.f, { 0.3f, 0.4f }, {}, {}, 0, 0);
    p.mass(1.f, { -0.5f, 0.2f }, {}, {}, 0, 0);
    p.tables = { { 5 }, { 6 }, { 9 } };
    auto tab = Packer::xlink(mss::LawKind::Table, 0, 1, 0.7f, 0.2f, 0.f, 0.5f, 2);
    tab[21] = 0.5f; // morph
    tab[22] = 0;    // K tables 0, 1
    tab[23] = 2;
    tab[24] = 2;    // D table 2
    tab[25] = 1;
    p.xlinks.push_back(tab);
    p.xlinks.push_back(Packer::xlink(mss::LawKind::Power, 1, 2, 0.05f, 0.01f, 0.3f, 0.8f, 2));
    auto hinge = Packer::xlink(mss::LawKind::Hinge, 0, 1, 0.02f, 0.f, 1.f, 1.f, 2);
    hinge[3] = 2;
    hinge[8] = -4;
    hinge[9] = 4;
    p.xlinks.push_back(hinge);
    p.massExtras = { { 0, 0 }, { 0.5f, 0 }, { 0, 0.1f } };
    p.options = { { 0, -0.001f, 0, 0 } };
    p.outs.push_back({ 0, 0, 0, 1, 1 });
    p.outs.push_back({ 0, 1, 1, 2, 1 });
    return p;
}

} // namespace

TEST(TableLinks, SectionsLoadAsCommandsBuildThem) {
    Packer p = sectionModel();
    std::vector<float> buf = p.pack();
    EXPECT_EQ(buf[std::size_t(p.sectionsOffset())], mss::format::kSectionMarker + float(mss::format::STables));
    Model<2> loaded(2, 2);
    mss::Error err;
    ASSERT_TRUE(mss::loadModel(buf.data(), long(buf.size()), 2, 2, loaded.net, err)) << err.text();
    ASSERT_EQ(loaded.net.numXLinks(), 3);
    ASSERT_EQ(loaded.net.numTables(), 3);
    EXPECT_EQ(loaded.net.table(1).source, 6.f);
    EXPECT_EQ(loaded.net.xlink(2).c, 2);
    EXPECT_FLOAT_EQ(loaded.net.speedLimit(1), 0.5f);
    EXPECT_FLOAT_EQ(loaded.net.overdamp(2), 0.1f);
    EXPECT_FLOAT_EQ(loaded.net.gravity(1), -0.001f);

    // the same by commands
    Model<2> built(2, 2);
    built.msg("mass", { 0, 0, 0 });
    built.msg("mass", { 1, 0.3f, 0.4f });
    built.msg("mass", { 1, -0.5f, 0.2f });
    built.msg("tabLink", { 0, 1, 5, 1, 9, 1, 2 });
    built.msg("setXK", { 0, 0.7f });
    built.msg("setXD", { 0, 0.2f });
    built.msg("setMorph", { 0, 0.5f });
    built.net.xlink(0).lPrev = 0.5f;
    built.msg("pmpdLink", { 1, 2, 0.05f, 0.01f });
    built.msg("setXL", { 1, 0.3f });
    built.msg("hinge", { 0, 1, 2, 0.02f, 0 });
    built.msg("setXL", { 2, 1.f });
    built.net.xlink(2).lPrev = 1.f;
    built.net.xlink(1).lPrev = 0.8f;
    built.msg("setSpeedLimit", { 1, 0.5f });
    built.msg("setOverdamp", { 2, 0.1f });
    built.msg("gravity", { 0, -0.001f });
    built.msg("outPosX", { 0, 1, 1 });
    built.msg("outPosY", { 1, 2, 1 });
    const std::vector<float> t0 { 0, 0.1f, 0.3f }, t1 { 0, -0.1f, 0.2f, 0.1f }, td { 0.f, 0.5f };
    for (Model<2>* m : { &loaded, &built }) {
        m->net.bindTable(0, t0.data(), 3, 1);
        m->net.bindTable(1, t1.data(), 4, 1);
        m->net.bindTable(2, td.data(), 2, 1);
    }
    mss_test::Channels a = loaded.run(300), b = built.run(300);
    for (int o = 0; o < 2; ++o) {
        EXPECT_TRUE(mss_test::Snapshot::bitEqual(a[std::size_t(o)], b[std::size_t(o)])) << o;
    }
    EXPECT_TRUE(std::isfinite(a[0][299]) && std::fabs(a[0][299] - a[0][0]) > 1e-4);
}

// A buffer with only the readout section (the layout before the record sections) loads
// as before, with the sections in any order and the zeros of a larger Buffer after them.
TEST(TableLinks, ReadoutOnlyBuffersAndZeroTailsStillLoad) {
    Packer p;
    p.dim = 1;
    p.mass(0.f, { 0 }, {}, {}, 0, 0);
    p.mass(1.f, { 1 }, {}, {}, 0, 0);
    p.links.push_back({ 0, 1, 0.1f, 0, 0, 1 });
    p.outs.push_back({ 0, 0, 0, 1, 1 });
    mss_test::ReadoutSection ro;
    ro.selection(0, { 1 });
    ro.probe(0, mss::Quantity::Pos, 0, -1, true);
    p.readout = ro.d;
    std::vector<float> old = p.pack();
    const std::size_t at = std::size_t(p.readoutMarkerOffset());
    ASSERT_EQ(old[at], 7336.f) << "the readout's marker, as before the record sections";
    ASSERT_EQ(old[at + 1], float(ro.d.size()));
    ASSERT_EQ(old.size(), at + 2 + ro.d.size());
    old.resize(old.size() + 20, 0.f); // a larger Buffer
    mss::ModelHeader h;
    mss::Error err;
    ASSERT_TRUE(mss::readHeader(old.data(), long(old.size()), h, err)) << err.text();
    EXPECT_EQ(h.readoutOffset, long(at + 2));
    EXPECT_EQ(h.readoutSize, int(ro.d.size()));
    Model<1> m;
    ASSERT_TRUE(mss::loadModel(old.data(), long(old.size()), 1, 1, m.net, err)) << err.text();
    EXPECT_EQ(m.net.numXLinks(), 0);
    EXPECT_NEAR(m.run(1)[0][0], 0.9, 1e-6); // S1

    // the readout before a record section: found all the same
    std::vector<float> both(old.begin(), old.begin() + long(at + 2 + ro.d.size()));
    both.insert(both.end(), { mss::format::kSectionMarker + float(mss::format::SOptions), 5, 4, 0, -0.001f, 0, 0 });
    ASSERT_TRUE(mss::readHeader(both.data(), long(both.size()), h, err)) << err.text();
    EXPECT_EQ(h.readoutSize, int(ro.d.size()));
    EXPECT_TRUE(mss::findSection(h, mss::format::SOptions) != nullptr);
    EXPECT_EQ(h.totalSize, long(both.size()));

    // anything but a 0 or a marker after the model is refused
    std::vector<float> junk = old;
    junk[at + 2 + ro.d.size()] = 5.f;
    EXPECT_FALSE(mss::readHeader(junk.data(), long(junk.size()), h, err));
    EXPECT_NE(std::string(err.text()).find("section marker"), std::string::npos) << err.text();
}

TEST(TableLinks, MalformedSectionsAreRefused) {
    using namespace mss::format;
    const Packer base = sectionModel();
    const std::vector<float> good = base.pack();
    const int s0 = base.sectionsOffset();
    // section order in the packed buffer: tables (3 x 1), xlinks (3 x 27), extras, options;
    // each: marker + kind, size, record size, records
    const int tab0 = s0 + 3, xl0 = tab0 + 3 + 3, xl2 = xl0 + 2 * kXLinkSize;
    struct Case {
        int index;
        float value;
        const char* what;
    } cases[] = {
        { s0, 9, "not a section marker" },
        { s0, kSectionMarker + float(SCount), "unknown section kind" },
        { s0, kSectionMarker + 1.5f, "fractional section kind" },
        { s0 + 2, 0, "record size below the known one" },
        { s0 + 1, 1e6f, "size beyond the buffer" },
        { s0 + 1, 0, "record section without a record size" },
        { xl0 - 2, 1 + 3 * kXLinkSize + 1, "size not a whole number of records" },
        { xl0 - 3, kSectionMarker + float(STables), "a section kind twice" },
        { tab0, -1, "negative buffer number" },
        { tab0 + 1, 2.5f, "fractional buffer number" },
        { xl0, 8, "unknown law" },
        { xl0 + 1, 3, "xlink mass out of range" },
        { xl0 + 22, 2, "K tables beyond the table list" },
        { xl0 + 23, 4, "too many K tables" },
        { xl0 + 26, 0.5f, "active not 0/1" },
        { xl0 + 5, std::numeric_limits<float>::infinity(), "non-finite xlink field" },
        { xl2 + 3, 7, "hinge third mass out of range" },
    };
    for (const Case& c : cases) {
        std::vector<float> bad = good;
        bad[std::size_t(c.index)] = c.value;
        Model<2> m(2, 2);
        mss::Error err;
        EXPECT_FALSE(mss::loadModel(bad.data(), long(bad.size()), 2, 2, m.net, err)) << c.what;
        EXPECT_STRNE(err.text(), "") << c.what;
        EXPECT_EQ(m.net.numMasses(), 0) << c.what;
        EXPECT_EQ(m.net.numXLinks(), 0) << c.what;
    }
    // truncated in the middle of a section
    Model<2> m(2, 2);
    mss::Error err;
    EXPECT_FALSE(mss::loadModel(good.data(), long(good.size()) - 2, 2, 2, m.net, err));
    // a hinge in a 3D model
    Packer p3 = sectionModel();
    p3.dim = 3;
    p3.masses.clear();
    for (int i = 0; i < 3; ++i)
        p3.mass(1.f, { float(i), 0, 0 }, {}, {}, 0, 0);
    std::vector<float> b3 = p3.pack();
    Model<3> m3(2, 2);
    EXPECT_FALSE(mss::loadModel(b3.data(), long(b3.size()), 2, 2, m3.net, err));
    EXPECT_NE(std::string(err.text()).find("hinge"), std::string::npos) << err.text();
}

TEST(TableLinks, CapacityOfTablesAndXLinks) {
    mss::Capacity cap = mss_test::makeCapacity();
    cap.xLinks = 1;
    cap.tables = 2;
    Model<1> m(1, 1, 1, cap);
    m.msg("mass", { 0, 0 });
    m.msg("mass", { 1, 1 });
    EXPECT_FALSE(m.tryMsg("tabLink", { 0, 1, 0, 1, 1, 1, 3 })); // 3 + 1 tables > 2
    EXPECT_EQ(m.net.numXLinks(), 0);
    EXPECT_EQ(m.net.numTables(), 0);
    m.msg("tabLink", { 0, 1, 0, 1, 0, 1 }); // one buffer for both: one table
    EXPECT_EQ(m.net.numTables(), 1);
    EXPECT_FALSE(m.tryMsg("pmpdLink", { 0, 1 })); // xlinks full
    EXPECT_NE(m.lastError.find("capacity"), std::string::npos);
}

// A tabLink refused for its D table adds no K table either (fuzz_commands found the K
// tables added before the D side was checked).
TEST(TableLinks, RefusedTabLinkAddsNoTable) {
    mss::Capacity cap = mss_test::makeCapacity();
    cap.xLinks = 2;
    cap.tables = 4;
    Model<1> m(1, 1, 1, cap);
    m.msg("mass", { 0, 0 });
    m.msg("mass", { 1, 1 });
    EXPECT_FALSE(m.tryMsg("tabLink", { 0, 1, 5, 1, 0.5f, 1 })); // D "buffer" 0.5
    EXPECT_EQ(m.net.numTables(), 0);
    // K tables from buffers 5.., D table buffer 9 (another buffer: tables of one buffer are shared)
    EXPECT_FALSE(m.tryMsg("tabLink", { 0, 1, 5, 1, 9, 1, 4 })); // 4 K tables + 1 D table > 4
    EXPECT_EQ(m.net.numTables(), 0);
    EXPECT_EQ(m.net.numXLinks(), 0);
    m.msg("tabLink", { 0, 1, 5, 1, 9, 1, 3 }); // 3 + 1: fits
    EXPECT_EQ(m.net.numTables(), 4);
}

// Each persistent interactor owns its part of the mass list: lists that overlap (two
// interactors on the same entries) would need more room than the model declares.
TEST(TableLinks, OverlappingInteractorListsAreRefused) {
    Packer p;
    p.dim = 2;
    for (int i = 0; i < 3; ++i)
        p.mass(1.f, { float(i), 0 }, {}, {}, 0, 0);
    std::vector<float> circle(std::size_t(mss::format::kInteractorSize), 0.f);
    circle[0] = float(int(mss::InterKind::Circle));
    circle[1] = 0; // first
    circle[2] = 2; // count
    circle[3] = circle[4] = -1;
    p.interactors = { circle, circle };
    p.interMasses = { { 1 }, { 2 } };
    std::vector<float> b = p.pack();
    Model<2> m;
    mss::Error err;
    EXPECT_FALSE(mss::loadModel(b.data(), long(b.size()), 1, 1, m.net, err));
    EXPECT_NE(std::string(err.text()).find("overlap"), std::string::npos) << err.text();
    EXPECT_EQ(m.net.numInteractors(), 0);
    p.interMasses = { { 1 }, { 2 }, { 0 }, { 1 } }; // disjoint: 0..1 and 2..3
    p.interactors[1][1] = 2;
    b = p.pack();
    ASSERT_TRUE(mss::loadModel(b.data(), long(b.size()), 1, 1, m.net, err)) << err.text();
    EXPECT_EQ(m.net.numInteractors(), 2);
}

// Mass extras records of 8 carry a mass's own bounds (infinite: none); records of 2 none.
TEST(TableLinks, MassExtrasWithOwnBounds) {
    Packer p;
    p.dim = 2;
    p.mass(1.f, { 0, 0 }, {}, {}, 0, 0);
    p.mass(1.f, { 0, 0 }, {}, {}, 0, 0);
    const float inf = std::numeric_limits<float>::infinity();
    p.massExtras = { { 0, 0, -inf, -0.3f, -inf, inf, inf, inf }, { 0.2f, 0, -inf, -inf, -inf, inf, inf, inf } };
    p.options = { { 0, -0.01f, 0, 0 } };
    p.outs.push_back({ 0, 1, 0, 0, 1 });
    p.outs.push_back({ 0, 1, 1, 1, 1 });
    std::vector<float> b = p.pack();
    Model<2> m(1, 2);
    mss::Error err;
    ASSERT_TRUE(mss::loadModel(b.data(), long(b.size()), 1, 2, m.net, err)) << err.text();
    EXPECT_EQ(m.net.massMin(1, 0), -0.3f);
    EXPECT_EQ(m.net.massMin(0, 0), -inf);
    EXPECT_EQ(m.net.massMax(1, 1), inf);
    mss_test::Channels out = m.run(100);
    EXPECT_EQ(out[0][99], -0.3f) << "on its own floor";
    EXPECT_LT(out[1][99], -1.f) << "the other falls on";
    // the same by commands
    Model<2> c(1, 2);
    c.msg("mass", { 1, 0, 0 });
    c.msg("mass", { 1, 0, 0 });
    c.msg("massMin", { 0, -1e30f, -0.3f }); // commands take finite numbers: a far bound is none
    c.msg("setSpeedLimit", { 1, 0.2f });
    c.msg("gravity", { 0, -0.01f });
    c.msg("outPosY", { 0, 0, 1 });
    c.msg("outPosY", { 1, 1, 1 });
    mss_test::Channels outC = c.run(100);
    EXPECT_TRUE(mss_test::Snapshot::bitEqual(out[0], outC[0]) && mss_test::Snapshot::bitEqual(out[1], outC[1]));
    // a NaN bound is refused
    std::vector<float> bad = b;
    bad[std::size_t(p.sectionsOffset() + 3 + 3)] = std::numeric_limits<float>::quiet_NaN();
    EXPECT_FALSE(mss::loadModel(bad.data(), long(bad.size()), 1, 2, m.net, err));
}
