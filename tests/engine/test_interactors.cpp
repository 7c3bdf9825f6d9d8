// Interactors (mss_interactors.hpp): pmpd's equations against the numbers of scenario
// §S17 (docs/pmpd-scenarios.md) and forces computed here (cylinder, segment, matrix,
// ambient), one-shot commands on one mass or every mass, persistent interactors on a
// mass list, and their model sections.
#include "model_packer.hpp"
#include "test_helpers.hpp"

using mss_test::Model;
using mss_test::Packer;

namespace {

// The force a one-shot interactor command leaves on mass 0 (at x) of a fresh model.
template <int Dim> std::vector<float> oneShot(std::vector<float> x, const char* name, std::vector<float> args) {
    Model<Dim> m;
    std::vector<float> mass { 1 };
    mass.insert(mass.end(), x.begin(), x.end());
    m.msg("mass", mass);
    args.insert(args.begin(), 0.f); // on mass 0
    m.msg(name, args);
    std::vector<float> f;
    for (int a = 0; a < Dim; ++a)
        f.push_back(m.net.force(a, 0));
    return f;
}

void expectVec(const std::vector<float>& got, std::vector<double> want, const char* what) {
    for (std::size_t k = 0; k < want.size(); ++k) {
        EXPECT_NEAR(got[k], want[k], 1e-6) << what << " component " << k;
    }
}

} // namespace

TEST(Interactors, S17_Circle) {
    expectVec(oneShot<2>({ 2, 0 }, "iCircle", { 0, 0, 1, 1 }), { -1, 0 }, "iCircle 0 0 1 1");
    expectVec(oneShot<2>({ 3, 0 }, "iCircle", { 0, 0, 1, 1, 2 }), { -4, 0 }, "p = 2");
    // the tangential part uses p too (pt parsed, unused, as in pmpd)
    expectVec(oneShot<2>({ 3, 0 }, "iCircle", { 0, 0, 1, 1, 2, 0.5f, 1 }), { -4, -2 }, "tangential");
    // inside the circle with Rmin = 0: no force (d = r - R <= Rmin)
    expectVec(oneShot<2>({ 0.5f, 0 }, "iCircle", { 0, 0, 1, 1 }), { 0, 0 }, "inside");
}

TEST(Interactors, S17_LineSpherePlane) {
    expectVec(oneShot<2>({ 0, 2 }, "iLine", { 0, 0, 1, 0, 1 }), { 0, -2 }, "iLine");
    expectVec(oneShot<3>({ 2, 0, 0 }, "iSphere", { 0, 0, 0, 1, 1 }), { -1, 0, 0 }, "iSphere");
    expectVec(oneShot<3>({ 2, 0, 0 }, "iSphere", { 0, 0, 0, 1, 2, 2 }), { -4, 0, 0 }, "iSphere K inside the power");
    expectVec(oneShot<3>({ 0, 0, -0.5f }, "iPlane", { 0, 0, 1, 0, 0, 0, 2 }), { 0, 0, 1 }, "iPlane");
}

TEST(Interactors, Cylinder) {
    // axis z through the origin, R = 1, K = 1, Kt = 0.5: mass at (2, 0, 5): radial b = (2, 0, 0),
    // n = (1, 0, 0), t = a x n = (0, 1, 0): F = P(1 (1 - 2)) n + P(0.5 (1 - 2)) t
    expectVec(oneShot<3>({ 2, 0, 5 }, "iCylinder", { 0, 0, 1, 0, 0, 0, 1, 1, 1, 0.5f, 1 }), { -1, -0.5, 0 }, "iCylinder");
    // a tilted axis: only the radial distance matters
    const float s = std::sqrt(0.5f);
    std::vector<float> f = oneShot<3>({ 2 * s, -2 * s, 3 }, "iCylinder", { 1, 1, 0, 0, 0, 3, 1, 1 });
    expectVec(f, { -s, s, 0 }, "tilted axis");
}

TEST(Interactors, Segment) {
    // segment (-1, 0) -> (1, 0): n = (0, 1), depth = y; acting for -Pmax < y < 0 over the segment
    auto seg = [](float x, float y, float vy) {
        Model<2> m;
        m.msg("mass", { 1, x, y });
        m.net.setVelocity(1, 0, vy);
        m.msg("iSeg", { 0, -1, 0, 1, 0, 0.5f, 0.01f, 1, 0.2f, 0 });
        return std::vector<float> { m.net.force(0, 0), m.net.force(1, 0) };
    };
    // FN + KN (-depth) - DN v.n along n
    expectVec(seg(0, -0.1f, 0.f), { 0, 0.01 + 0.1 }, "below the segment");
    expectVec(seg(0, -0.1f, -0.05f), { 0, 0.01 + 0.1 + 0.2 * 0.05 }, "with normal damping");
    expectVec(seg(2, -0.1f, 0.f), { 0, 0 }, "beyond its end");
    expectVec(seg(0, 0.1f, 0.f), { 0, 0 }, "on the other side");
    expectVec(seg(0, -0.6f, 0.f), { 0, 0 }, "deeper than Pmax");
}

TEST(Interactors, MatrixFieldAndGradient) {
    // a 3 x 2 grid over [0, 2) x [0, 1): fx table = 10 * column, fy table = row
    const std::vector<float> tx { 0, 10, 20, 0, 10, 20 }, ty { 0, 0, 0, 1, 1, 1 };
    Model<2> m;
    m.msg("mass", { 1, 0.5f, 0.25f });
    m.msg("mass", { 1, 3, 0 }); // outside the rectangle
    m.msg("iMatrix", { -1, 0.5f, 0, 2, 0, 1, 3, 2, 4, 5 });
    ASSERT_EQ(m.net.numTables(), 2);
    // tables are bound after the command in the UGen; here bind and apply again
    m.net.bindTable(0, tx.data(), 6, 1);
    m.net.bindTable(1, ty.data(), 6, 1);
    m.msg("iMatrix", { -1, 0.5f, 0, 2, 0, 1, 3, 2, 4, 5 });
    // grid coordinates (0.5, 0.25): fx = 10 * 0.5 = 5, fy = 0.25, times K = 0.5
    EXPECT_NEAR(m.net.force(0, 0), 2.5, 1e-5);
    EXPECT_NEAR(m.net.force(1, 0), 0.125, 1e-6);
    EXPECT_EQ(m.net.force(0, 1), 0.f);
    // one table: K (t[i] - t[i+1], t[i] - t[i+nx]) at the cell's corner
    Model<2> g;
    g.msg("mass", { 1, 1.5f, 0.5f }); // cell (1, 0)
    g.msg("iMatrix", { 0, 1, 0, 2, 0, 1, 3, 2, 4 });
    g.net.bindTable(0, tx.data(), 6, 1);
    g.msg("iMatrix", { 0, 1, 0, 2, 0, 1, 3, 2, 4 });
    EXPECT_NEAR(g.net.force(0, 0), 10 - 20, 1e-6);
    EXPECT_NEAR(g.net.force(1, 0), 10 - 10, 1e-6);
}

// A grid size far beyond int (found by fuzz_commands with extreme values): no grid of the
// table, no force (and no float-to-int overflow: engine.sanitized).
TEST(Interactors, MatrixOfAHugeGridReadsNothing) {
    const std::vector<float> tx { 0, 10, 20, 0, 10, 20 };
    for (const std::vector<float>& size : { std::vector<float> { 3.2e29f, 2 }, { 3, 1e30f }, { 3e38f, 3e38f } }) {
        Model<2> g;
        g.msg("mass", { 1, 1.5f, 0.5f });
        g.msg("iMatrix", { 0, 1, 0, 2, 0, 1, size[0], size[1], 4 });
        g.net.bindTable(0, tx.data(), 6, 1);
        g.msg("iMatrix", { 0, 1, 0, 2, 0, 1, size[0], size[1], 4 });
        EXPECT_EQ(g.net.force(0, 0), 0.f) << size[0] << " x " << size[1];
        EXPECT_EQ(g.net.force(1, 0), 0.f);
    }
}

TEST(Interactors, AmbientForceViscosityNoiseAndBox) {
    Model<2> m;
    m.msg("mass", { 1, 0, 0 });
    m.msg("mass", { 1, 5, 0 }); // outside the box
    m.net.setVelocity(0, 0, 0.5f);
    m.net.setVelocity(0, 1, 0.5f);
    // F = (0.1, -0.2), no noise, D = 0.4, box (-1, -1) .. (1, 1)
    m.msg("iAmbient", { -1, 0.1f, -0.2f, 0, 0, 0.4f, -1, -1, 1, 1 });
    EXPECT_NEAR(m.net.force(0, 0), 0.1 - 0.4 * 0.5, 1e-6);
    EXPECT_NEAR(m.net.force(1, 0), -0.2, 1e-6);
    EXPECT_EQ(m.net.force(0, 1), 0.f);
    // noise: within its amplitude, not constant, deterministic, about zero on average
    Model<1> a, b;
    for (Model<1>* n : { &a, &b })
        n->msg("mass", { 0, 0 });
    double sum = 0, sumSq = 0;
    for (int k = 0; k < 4000; ++k) {
        float before = a.net.force(0, 0);
        a.msg("iAmbient", { 0, 0, 0.3f });
        b.msg("iAmbient", { 0, 0, 0.3f });
        float r = a.net.force(0, 0) - before;
        ASSERT_LE(std::fabs(r), 0.3f);
        sum += r;
        sumSq += double(r) * r;
    }
    EXPECT_EQ(a.net.force(0, 0), b.net.force(0, 0)) << "the same noise every run";
    EXPECT_NEAR(sum / 4000, 0, 0.02);
    EXPECT_NEAR(sumSq / 4000, 0.09 / 3, 0.005) << "uniform in [-0.3, 0.3): variance a^2/3";
}

TEST(Interactors, PersistentActsEveryStepOnItsMasses) {
    // a persistent circle pulls masses 1 and 2 (not 0) back inside R = 1, every step;
    // the same network with a one-shot iCircle before every step gives the same samples
    auto build = [](Model<2>& m) {
        m.msg("mass", { 1, 2, 0 });
        m.msg("mass", { 1, 0, 1.5f });
        m.msg("mass", { 1, -3, 0 });
        m.msg("outPosX", { 0, 0, 1 });
        m.msg("outPosY", { 0, 1, 1 });
    };
    Model<2> p, o;
    build(p);
    build(o);
    mss::Interactor c = mss::interactorFromArgs<2>(mss::InterKind::Circle, std::vector<float> { 0, 0, 1, 0.01f, 1 }.data(), 5);
    const int masses[] = { 1, 2 };
    ASSERT_EQ(p.net.addInteractor(c, masses, 2), 0);
    std::vector<float> yp = p.run(200)[0], yo;
    for (int s = 0; s < 200; ++s) {
        for (float mass : { 1.f, 2.f })
            o.msg("iCircle", { mass, 0, 0, 1, 0.01f, 1 });
        yo.push_back(o.run(1)[0][0]);
    }
    EXPECT_TRUE(mss_test::Snapshot::bitEqual(yp, yo));
    EXPECT_EQ(p.net.position(0, 0), 2.f) << "mass 0 is not in its list";
    EXPECT_LT(std::fabs(p.net.position(1, 1)), 1.5f) << "mass 1 pulled back";
    // setInter changes a parameter live
    p.msg("setInter", { 0, 3, 0 });
    EXPECT_EQ(p.net.interactor(0).p[3], 0.f);
}

TEST(Interactors, ModelSections) {
    Packer pk;
    pk.dim = 2;
    pk.mass(1.f, { 2, 0 }, {}, {}, 0, 0);
    pk.mass(1.f, { 0, 3 }, {}, {}, 0, 0);
    std::vector<float> circle(21, 0.f), amb(21, 0.f);
    circle[0] = float(int(mss::InterKind::Circle));
    circle[1] = 0;
    circle[2] = 1; // mass list entry 0
    circle[3] = circle[4] = -1;
    const float cp[] = { 0, 0, 1, 1, 0, 0, 0, 0, 1e6f };
    std::copy(cp, cp + 9, circle.begin() + 5);
    amb[0] = float(int(mss::InterKind::Ambient));
    amb[2] = -1; // every mass
    amb[3] = amb[4] = -1;
    amb[5] = 0.5f; // Fx
    for (int k = 0; k < 3; ++k) {
        amb[5 + 7 + k] = -1e6f;
        amb[5 + 10 + k] = 1e6f;
    }
    pk.interactors = { circle, amb };
    pk.interMasses = { { 1 } };
    std::vector<float> buf = pk.pack();
    Model<2> m;
    mss::Error err;
    ASSERT_TRUE(mss::loadModel(buf.data(), long(buf.size()), 1, 1, m.net, err)) << err.text();
    ASSERT_EQ(m.net.numInteractors(), 2);
    m.net.step(nullptr, 0);
    // mass 0: only the ambient force 0.5 in x; mass 1 at (0, 3): circle d = 2, P(2, 0) = 1 -> (0, -1), + ambient
    EXPECT_NEAR(m.net.velocity(0, 0), 0.5, 1e-6);
    EXPECT_NEAR(m.net.velocity(0, 1), 0.5, 1e-6);
    EXPECT_NEAR(m.net.velocity(1, 1), -1, 1e-6);
    // malformed: a 3D kind in 2D, a mass list beyond its section, an unknown kind
    const int off = pk.sectionsOffset() + 3; // first interactor record
    for (auto bad : { std::pair<int, float> { off, float(int(mss::InterKind::Sphere)) }, { off + 2, 2 }, { off, 99 } }) {
        std::vector<float> b = buf;
        b[std::size_t(bad.first)] = bad.second;
        Model<2> r;
        EXPECT_FALSE(mss::loadModel(b.data(), long(b.size()), 1, 1, r.net, err)) << bad.first;
        EXPECT_EQ(r.net.numInteractors(), 0);
    }
}
