// pmpd's control-rate outputs (mss_outputs.hpp through the commands): lists, records,
// statistics, counts, massDistance and the table outputs, in 1D, 2D and 3D. Every
// expected value is computed here from the positions, speeds and forces the test sets
// (pmpd_list.c, pmpd_get.c, pmpd_stat.c, pmpd_tab.c: what each output holds), not read
// from the engine.
#include "test_helpers.hpp"

#include <cmath>
#include <vector>

using mss_test::Model;

namespace {

// The list answer as one vector: the replies put together (first, total, values...).
template <int Dim> std::vector<float> listOf(Model<Dim>& m, const char* name, std::vector<float> args = {}) {
    EXPECT_TRUE(m.tryMsg(name, args)) << name << ": " << m.lastError;
    const mss::Reply& r = m.reply;
    std::vector<float> v;
    EXPECT_EQ(r.record, mss::out::kChunkRecord);
    for (int at = 0; at + 2 <= r.count; at += r.record) {
        const int first = int(r.values[at]), total = int(r.values[at + 1]);
        EXPECT_EQ(first, int(v.size()));
        for (int k = 0; k < mss::out::kChunk && first + k < total; ++k)
            v.push_back(r.values[at + 2 + k]);
    }
    return v;
}

template <int Dim> std::vector<float> answer(Model<Dim>& m, const char* name, std::vector<float> args = {}) {
    EXPECT_TRUE(m.tryMsg(name, args)) << name << ": " << m.lastError;
    return std::vector<float>(m.reply.values, m.reply.values + m.reply.count);
}

// Three masses with known position, speed and force: mass i at p[i], speed v[i], force f[i].
struct State {
    float p[3][3], v[3][3], f[3][3];
};
const State kState = { { { 1, 2, 3 }, { -4, 0.5f, 2 }, { 3, -6, 0 } },
                       { { 0.5f, -1, 2 }, { 1, 1, 1 }, { -2, 0, 4 } },
                       { { 3, 4, 0 }, { 0, -1, 1 }, { 6, 8, 0 } } };

template <int Dim> Model<Dim> threeMasses() {
    Model<Dim> m;
    for (int i = 0; i < 3; ++i) {
        std::vector<float> a { 1 };
        for (int k = 0; k < Dim; ++k)
            a.push_back(kState.p[i][k]);
        if (Dim > 1)
            a.push_back(0); // DEnv
        m.msg("mass", a);
        std::vector<float> v { float(i) }, f { float(i) };
        for (int k = 0; k < Dim; ++k) {
            v.push_back(kState.v[i][k]);
            f.push_back(kState.f[i][k]);
        }
        m.msg("setSpeed", v);
        m.msg("setForce", f);
    }
    // two control links: 0 -> 1 and 2 -> 0 (end 1 first)
    m.msg("pmpdLink", { 0, 1, 1, 0 });
    m.msg("pmpdLink", { 2, 0, 1, 0 });
    return m;
}

double norm(const double* v, int n) {
    double q = 0;
    for (int k = 0; k < n; ++k)
        q += v[k] * v[k];
    return std::sqrt(q);
}

const char* const kAxes[] = { "X", "Y", "Z" };

template <int Dim> void massLists() {
    Model<Dim> m = threeMasses<Dim>();
    const char* const qty[] = { "massPos", "massSpeed", "massForce" };
    const char* const old[] = { "massesPos", "massesSpeeds", "massesForces" };
    const float (*src[])[3] = { kState.p, kState.v, kState.f };
    for (int q = 0; q < 3; ++q) {
        for (int a = 0; a < Dim; ++a) {
            std::vector<float> want;
            for (int i = 0; i < 3; ++i)
                want.push_back(src[q][i][a]);
            for (const char* base : { qty[q], old[q] }) {
                const std::string name = std::string(base) + kAxes[a] + "L";
                EXPECT_EQ(listOf(m, name.c_str()), want) << name;
                EXPECT_STREQ(m.reply.name, ("/mss_" + name).c_str());
                // one index, a range, nothing (0 -1)
                EXPECT_EQ(listOf(m, name.c_str(), { 2 }), std::vector<float> { want[2] }) << name;
                EXPECT_EQ(listOf(m, name.c_str(), { 1, 2 }), (std::vector<float> { want[1], want[2] })) << name;
                EXPECT_EQ(listOf(m, name.c_str(), { 0, -1 }), std::vector<float> {}) << name;
            }
        }
        // the vector form: x, y.. per mass (pmpd2d_list.c massPosL), and the norm
        std::vector<float> vec, nrm;
        for (int i = 0; i < 3; ++i) {
            double d[3];
            for (int a = 0; a < Dim; ++a) {
                vec.push_back(src[q][i][a]);
                d[a] = src[q][i][a];
            }
            nrm.push_back(float(norm(d, Dim)));
        }
        EXPECT_EQ(listOf(m, (std::string(qty[q]) + "L").c_str()), vec);
        EXPECT_EQ(listOf(m, (std::string(old[q]) + "L").c_str()), vec);
        if (Dim > 1) {
            EXPECT_EQ(listOf(m, (std::string(qty[q]) + "NormL").c_str()), nrm);
            EXPECT_EQ(listOf(m, (std::string(old[q]) + "NormL").c_str()), nrm);
        } else {
            EXPECT_FALSE(m.tryMsg("massPosNormL"));
            EXPECT_EQ(m.lastReason, int(mss::Refusal::NotInDimension));
        }
    }
    // an axis the model lacks
    for (int a = Dim; a < 3; ++a) {
        EXPECT_FALSE(m.tryMsg((std::string("massPos") + kAxes[a] + "L").c_str()));
        EXPECT_EQ(m.lastReason, int(mss::Refusal::NotInDimension));
    }
    // bad selections: no mass 3, a descending range, NaN
    EXPECT_FALSE(m.tryMsg("massPosXL", { 3 }));
    EXPECT_EQ(m.lastReason, int(mss::Refusal::NoElement));
    EXPECT_FALSE(m.tryMsg("massPosXL", { 2, 1 }));
    EXPECT_FALSE(m.tryMsg("massPosXL", { NAN }));
    EXPECT_FALSE(m.tryMsg("massPosXL", { 0.5f }));
}

template <int Dim> void linkLists() {
    Model<Dim> m = threeMasses<Dim>();
    const int ends[2][2] = { { 0, 1 }, { 2, 0 } };
    // linkPos: (x1 + x2) / 2; linkLength: x2 - x1 (pmpd_list.c); PosSpeed, LengthSpeed the same of v
    struct Case {
        const char* name;
        const float (*src)[3];
        bool mid;
    };
    for (const Case& c : { Case { "linkPos", kState.p, true }, Case { "linkLength", kState.p, false },
                           Case { "linkPosSpeed", kState.v, true }, Case { "linkLengthSpeed", kState.v, false } }) {
        std::vector<std::vector<float>> axis(3);
        std::vector<float> vec, nrm;
        for (const auto& e : ends) {
            double d[3];
            for (int a = 0; a < Dim; ++a) {
                const double x1 = c.src[e[0]][a], x2 = c.src[e[1]][a];
                d[a] = c.mid ? (x1 + x2) / 2 : x2 - x1;
                axis[a].push_back(float(d[a]));
                vec.push_back(float(d[a]));
            }
            nrm.push_back(float(norm(d, Dim)));
        }
        const std::string plural = std::string("links") + (c.name + 4);
        for (const std::string& base : { std::string(c.name), plural }) {
            for (int a = 0; a < Dim; ++a) {
                EXPECT_EQ(listOf(m, (base + kAxes[a] + "L").c_str()), axis[a]) << base << kAxes[a];
            }
            EXPECT_EQ(listOf(m, (base + "L").c_str()), vec) << base;
            if (Dim > 1) {
                EXPECT_EQ(listOf(m, (base + "NormL").c_str()), nrm) << base;
            }
        }
        EXPECT_EQ(listOf(m, (std::string(c.name) + "XL").c_str(), { 1 }), std::vector<float> { axis[0][1] });
    }
    EXPECT_FALSE(m.tryMsg("linkPosXL", { 2 })); // two xlinks
    EXPECT_EQ(m.lastReason, int(mss::Refusal::NoElement));
}

} // namespace

TEST(Outputs, MassLists1D) { massLists<1>(); }
TEST(Outputs, MassLists2D) { massLists<2>(); }
TEST(Outputs, MassLists3D) { massLists<3>(); }
TEST(Outputs, LinkLists1D) { linkLists<1>(); }
TEST(Outputs, LinkLists2D) { linkLists<2>(); }
TEST(Outputs, LinkLists3D) { linkLists<3>(); }

// A list larger than one reply is split: 600 masses' X positions in 3 replies of 254.
TEST(Outputs, ListSplitIntoReplies) {
    Model<1> m(1, 1, 1, mss_test::makeCapacity(600));
    for (int i = 0; i < 600; ++i)
        m.msg("mass", { 1, float(i) * 0.5f });
    ASSERT_TRUE(m.tryMsg("massPosXL"));
    EXPECT_EQ(m.reply.count, 3 * mss::out::kChunkRecord);
    EXPECT_EQ(m.reply.values[0], 0.f);
    EXPECT_EQ(m.reply.values[1], 600.f);
    EXPECT_EQ(m.reply.values[mss::out::kChunkRecord], float(mss::out::kChunk));
    EXPECT_EQ(m.reply.values[2 * mss::out::kChunkRecord], float(2 * mss::out::kChunk));
    std::vector<float> v = listOf(m, "massPosXL");
    ASSERT_EQ(v.size(), 600u);
    for (int i = 0; i < 600; ++i) {
        EXPECT_EQ(v[std::size_t(i)], float(i) * 0.5f);
    }
    // every element once always fits; only a selection naming them again and again can
    // ask more than the answers hold: refused, with the reason
    EXPECT_TRUE(m.tryMsg("massPosXL", { 0, 99 })); // a range
    std::vector<float> again;
    for (int k = 0; k < 16; ++k)
        again.insert(again.end(), { 0, 599 });
    EXPECT_FALSE(m.tryMsg("massPosXL", again));
    EXPECT_EQ(m.lastReason, int(mss::Refusal::TooLarge));
    EXPECT_NE(m.lastError.find("name each element once"), std::string::npos) << m.lastError;
}

// A model at its capacity: every list and record output and massInfo / linkInfo of every
// element answer whole (the Reply holds the largest answer of the capacity, answerFloats:
// the old fixed 4096 floats refused them), and the values are the model's: positions set
// analytically (x_i = 0.25 i - 7 on axis 0, i / 8 on axis 1, 3 - i / 16 on axis 2),
// xlinks i -> i + 1. In 1D massPosXL is 20,000 values.
template <int Dim> void fullCapacity(int n) {
    Model<Dim> m(1, 1, 1, mss_test::makeCapacity(n, n));
    auto pos = [](int i, int a) { return a == 0 ? 0.25f * float(i) - 7.f : a == 1 ? float(i) / 8.f : 3.f - float(i) / 16.f; };
    for (int i = 0; i < n; ++i) {
        std::vector<float> a { 1 };
        for (int k = 0; k < Dim; ++k)
            a.push_back(pos(i, k));
        if (Dim > 1)
            a.push_back(0);
        ASSERT_TRUE(m.tryMsg("mass", a)) << m.lastError;
    }
    for (int i = 0; i + 1 < n; ++i) {
        ASSERT_TRUE(m.tryMsg("pmpdLink", { float(i), float(i + 1), 1, 0 })) << m.lastError;
    }
    ASSERT_EQ(m.net.numXLinks(), n - 1);
    int answered = 0;
    for (int c = 0; c < mss::kNumCommands; ++c) {
        const mss::CommandSpec& cmd = mss::kCommands[c];
        using namespace mss::out;
        if (cmd.op != mss::Op::Output || !exists<Dim>(qtyOf(cmd.axis), compOf(cmd.axis)))
            continue;
        const Form f = formOf(cmd.axis);
        if (f != Form::List && f != Form::Record)
            continue;
        ASSERT_TRUE(m.tryMsg(cmd.name)) << cmd.name << ": " << m.lastError;
        const int elements = onLinks(qtyOf(cmd.axis)) ? n - 1 : n, w = width<Dim>(qtyOf(cmd.axis), compOf(cmd.axis));
        if (f == Form::List) {
            EXPECT_EQ(int(listOf(m, cmd.name).size()), elements * w) << cmd.name;
        } else {
            EXPECT_EQ(m.reply.count, elements * (2 + w)) << cmd.name;
        }
        ++answered;
    }
    EXPECT_GT(answered, 20);
    for (int a = 0; a < Dim; ++a) {
        const std::vector<float> v = listOf(m, (std::string("massPos") + kAxes[a] + "L").c_str());
        ASSERT_EQ(int(v.size()), n);
        for (int i = 0; i < n; ++i) {
            ASSERT_EQ(v[std::size_t(i)], pos(i, a)) << "mass " << i << " axis " << a;
        }
    }
    ASSERT_TRUE(m.tryMsg("massInfo")) << m.lastError;
    EXPECT_EQ(m.reply.count, n * mss::query::massInfoSize<Dim>());
    ASSERT_TRUE(m.tryMsg("linkInfo")) << m.lastError;
    EXPECT_EQ(m.reply.count, (n - 1) * mss::query::linkInfoSize<Dim>());
    EXPECT_LE(m.reply.count, m.reply.capacity);
}
TEST(Outputs, FullCapacityAnswersWhole1D) { fullCapacity<1>(20000); }
TEST(Outputs, FullCapacityAnswersWhole2D) { fullCapacity<2>(6000); }
TEST(Outputs, FullCapacityAnswersWhole3D) { fullCapacity<3>(5000); }

// The answers' storage follows the capacity: small for a small model (at least
// Reply::kMinFloats), the largest answer for a large one.
TEST(Outputs, AnswerStorageFollowsTheCapacity) {
    EXPECT_EQ(mss::answerFloats<1>(mss_test::makeCapacity(4, 4)), long(mss::Reply::kMinFloats));
    const mss::Capacity big = mss_test::makeCapacity(10000, 10000);
    // 3D: linksEndL, 6 values per xlink, in replies of 256 (254 values each)
    EXPECT_GE(mss::answerFloats<3>(big), mss::out::listFloats(6L * 10000));
    EXPECT_GE(mss::answerFloats<3>(big), 10000L * mss::query::linkInfoSize<3>());
    EXPECT_LT(mss::answerFloats<3>(big), 10000L * 32);
}

// The one-element replies: [count, index, values...] per element (MSSController puts
// pmpd's Id in the count's slot): massPos x.., linkEnd x1.. x2.., linkLength (pmpd_get.c:
// x1 - x2.., then the norm in 2D/3D), linkPos the middle.
template <int Dim> void records() {
    Model<Dim> m = threeMasses<Dim>();
    std::vector<float> r = answer(m, "massPos", { 1 });
    std::vector<float> want { 1, 1 };
    for (int a = 0; a < Dim; ++a)
        want.push_back(kState.p[1][a]);
    EXPECT_EQ(r, want);
    EXPECT_EQ(m.reply.record, 2 + Dim);
    r = answer(m, "massForce");
    ASSERT_EQ(int(r.size()), 3 * (2 + Dim));
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(r[std::size_t(i * (2 + Dim))], 3.f);
        EXPECT_EQ(r[std::size_t(i * (2 + Dim) + 1)], float(i));
        for (int a = 0; a < Dim; ++a) {
            EXPECT_EQ(r[std::size_t(i * (2 + Dim) + 2 + a)], kState.f[i][a]);
        }
    }
    // xlink 1: from mass 2 to mass 0
    r = answer(m, "linkEnd", { 1 });
    want = { 1, 1 };
    for (int a = 0; a < Dim; ++a)
        want.push_back(kState.p[2][a]);
    for (int a = 0; a < Dim; ++a)
        want.push_back(kState.p[0][a]);
    EXPECT_EQ(r, want);
    r = answer(m, "linkLength", { 1 });
    want = { 1, 1 };
    double d[3];
    for (int a = 0; a < Dim; ++a) {
        d[a] = double(kState.p[2][a]) - kState.p[0][a];
        want.push_back(float(d[a]));
    }
    if (Dim > 1)
        want.push_back(float(norm(d, Dim)));
    EXPECT_EQ(r, want);
    r = answer(m, "linkPos", { 0 });
    want = { 1, 0 };
    for (int a = 0; a < Dim; ++a)
        want.push_back(float((double(kState.p[0][a]) + kState.p[1][a]) / 2));
    EXPECT_EQ(r, want);
    EXPECT_FALSE(m.tryMsg("massSpeed", { 5 }));
    EXPECT_EQ(m.lastReason, int(mss::Refusal::NoElement));
    // counts, and massDistance (pmpd2d_various.c: i j xi - xj.. |xi - xj|)
    EXPECT_EQ(answer(m, "massNumber"), std::vector<float> { 3 });
    EXPECT_EQ(answer(m, "massNumber", { 0, 0, 2, 2 }), std::vector<float> { 2 });
    EXPECT_EQ(answer(m, "linkNumber"), std::vector<float> { 2 });
    r = answer(m, "massDistance", { 0, 2 });
    want = { 0, 2 };
    for (int a = 0; a < Dim; ++a) {
        d[a] = double(kState.p[0][a]) - kState.p[2][a];
        want.push_back(float(d[a]));
    }
    if (Dim > 1)
        want.push_back(float(norm(d, Dim)));
    EXPECT_EQ(r, want);
    EXPECT_FALSE(m.tryMsg("massDistance", { 0, 3 }));
}

TEST(Outputs, Records1D) { records<1>(); }
TEST(Outputs, Records2D) { records<2>(); }
TEST(Outputs, Records3D) { records<3>(); }

// Statistics (pmpd_stat.c, pmpd2d_deprecated.c): per axis then of the norm; population
// standard deviation; linkLengthSpeed's axes are |v1 - v2|.
template <int Dim> void statistics() {
    Model<Dim> m = threeMasses<Dim>();
    auto check = [&](const char* name, std::vector<std::vector<double>> samples, bool sd) {
        std::vector<float> got = answer(m, name);
        const int n = int(samples.size());
        std::vector<float> want;
        for (int k = 0; k < int(samples[0].size()); ++k) {
            double mean = 0, var = 0;
            for (const auto& s : samples)
                mean += s[std::size_t(k)] / n;
            for (const auto& s : samples)
                var += (s[std::size_t(k)] - mean) * (s[std::size_t(k)] - mean) / n;
            want.push_back(float(sd ? std::sqrt(var) : mean));
        }
        ASSERT_EQ(got.size(), want.size()) << name;
        for (std::size_t k = 0; k < want.size(); ++k) {
            EXPECT_NEAR(got[k], want[k], 1e-5) << name << " " << k;
        }
    };
    auto sample = [&](const float* v, bool absolute) {
        std::vector<double> s;
        double d[3];
        for (int a = 0; a < Dim; ++a) {
            d[a] = v[a];
            s.push_back(absolute ? std::fabs(v[a]) : v[a]);
        }
        if (Dim > 1)
            s.push_back(norm(d, Dim));
        return s;
    };
    std::vector<std::vector<double>> pos, spd, frc;
    for (int i = 0; i < 3; ++i) {
        pos.push_back(sample(kState.p[i], false));
        spd.push_back(sample(kState.v[i], false));
        frc.push_back(sample(kState.f[i], false));
    }
    for (bool sd : { false, true }) {
        check(sd ? "massesPosStd" : "massesPosMean", pos, sd);
        check(sd ? "massesSpeedsStd" : "massesSpeedsMean", spd, sd);
        check(sd ? "massesForcesStd" : "massesForcesMean", frc, sd);
    }
    check("massesForecesMean", frc, false);
    const int ends[2][2] = { { 0, 1 }, { 2, 0 } };
    std::vector<std::vector<double>> mid, midSpeed, lengthSpeed;
    for (const auto& e : ends) {
        float a[3], b[3], c[3];
        for (int k = 0; k < Dim; ++k) {
            a[k] = (kState.p[e[0]][k] + kState.p[e[1]][k]) / 2;
            b[k] = (kState.v[e[0]][k] + kState.v[e[1]][k]) / 2;
            c[k] = kState.v[e[0]][k] - kState.v[e[1]][k];
        }
        mid.push_back(sample(a, false));
        midSpeed.push_back(sample(b, false));
        lengthSpeed.push_back(sample(c, true));
    }
    for (bool sd : { false, true }) {
        check(sd ? "linkPosStd" : "linkPosMean", mid, sd);
        check(sd ? "linkPosSpeedStd" : "linkPosSpeedMean", midSpeed, sd);
        check(sd ? "linkLengthSpeedStd" : "linkLengthSpeedMean", lengthSpeed, sd);
    }
    // a selection: masses 1..2 only
    std::vector<float> got = answer(m, "massesPosMean", { 1, 2 });
    EXPECT_NEAR(got[0], (kState.p[1][0] + kState.p[2][0]) / 2, 1e-6);
    // nothing selected: zeros (pmpd's guard)
    got = answer(m, "massesPosMean", { 0, -1 });
    for (float v : got) {
        EXPECT_EQ(v, 0.f);
    }
}

TEST(Outputs, Statistics1D) { statistics<1>(); }
TEST(Outputs, Statistics2D) { statistics<2>(); }
TEST(Outputs, Statistics3D) { statistics<3>(); }

// Table outputs: queued by the command, written after the step into the bound memory;
// too small or missing memory: nothing written.
namespace {
template <int Dim> bool queue(Model<Dim>& m, mss::out::TableWrites& w, const char* name, std::vector<float> args) {
    const mss::CommandSpec* c = mss::findCommand(name);
    EXPECT_NE(c, nullptr) << name;
    mss::Error err;
    mss::CommandContext ctx { 1, 1, &m.reply, &m.changes, &w };
    const bool ok = c && mss::runCommand(m.net, *c, args.data(), int(args.size()), ctx, err);
    m.lastError = err.text();
    m.lastReason = ok ? 0 : err.reason();
    return ok;
}
} // namespace

template <int Dim> void tables() {
    Model<Dim> m = threeMasses<Dim>();
    mss::out::TableWrites w;
    std::vector<float> table(16, -7.f), small(2, -7.f);
    ASSERT_TRUE(queue(m, w, "massPosXT", { 5 }));
    ASSERT_TRUE(queue(m, w, "massesSpeedsT", { 6, 1, 2 }));
    ASSERT_TRUE(queue(m, w, "linkEndT", { 7 }));
    ASSERT_TRUE(queue(m, w, "massForceXT", { 8 }));
    ASSERT_EQ(w.count, 4);
    EXPECT_EQ(w.w[0].buffer, 5.f);
    EXPECT_EQ(mss::out::needs(m.net, w.w[0]), 3);
    EXPECT_EQ(mss::out::needs(m.net, w.w[1]), 2 * Dim);
    EXPECT_EQ(mss::out::needs(m.net, w.w[2]), 4 * Dim);
    std::vector<float> t1 = table, t2 = table, t3 = table, t4 = small;
    w.w[0].data = t1.data(), w.w[0].size = 16;
    w.w[1].data = t2.data(), w.w[1].size = 16;
    w.w[2].data = t3.data(), w.w[2].size = 16;
    w.w[3].data = t4.data(), w.w[3].size = 2; // too small: 3 masses
    mss::out::performWrites(m.net, w);
    EXPECT_EQ(w.count, 0);
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(t1[std::size_t(i)], kState.p[i][0]);
    }
    EXPECT_EQ(t1[3], -7.f);
    for (int i = 1; i < 3; ++i)
        for (int a = 0; a < Dim; ++a) {
            EXPECT_EQ(t2[std::size_t((i - 1) * Dim + a)], kState.v[i][a]);
        }
    for (int a = 0; a < Dim; ++a) { // xlink 0: mass 0 -> 1, xlink 1: mass 2 -> 0
        EXPECT_EQ(t3[std::size_t(a)], kState.p[0][a]);
        EXPECT_EQ(t3[std::size_t(Dim + a)], kState.p[1][a]);
        EXPECT_EQ(t3[std::size_t(2 * Dim + a)], kState.p[2][a]);
        EXPECT_EQ(t3[std::size_t(3 * Dim + a)], kState.p[0][a]);
    }
    EXPECT_EQ(t4, small); // unchanged
    // a freed Buffer (no memory bound): nothing written, the queue empties
    ASSERT_TRUE(queue(m, w, "massPosXT", { 5 }));
    mss::out::performWrites(m.net, w);
    EXPECT_EQ(w.count, 0);
    // refusals: no buffer number, an axis the model lacks, a bad Id range, NaN, a full queue
    EXPECT_FALSE(queue(m, w, "massPosXT", {}));
    EXPECT_FALSE(queue(m, w, "massPosXT", { -1 }));
    EXPECT_FALSE(queue(m, w, "massPosXT", { 5, 4 }));
    EXPECT_EQ(m.lastReason, int(mss::Refusal::NoElement));
    EXPECT_FALSE(queue(m, w, "massPosXT", { NAN }));
    if (Dim < 3) {
        EXPECT_FALSE(queue(m, w, "massPosZT", { 5 }));
        EXPECT_EQ(m.lastReason, int(mss::Refusal::NotInDimension));
    }
    EXPECT_EQ(w.count, 0); // refused: nothing queued
    for (int k = 0; k < mss::out::TableWrites::kMax; ++k) {
        ASSERT_TRUE(queue(m, w, "massPosXT", { 5 }));
    }
    EXPECT_FALSE(queue(m, w, "massPosXT", { 5 }));
    EXPECT_EQ(m.lastReason, int(mss::Refusal::Capacity));
    w.count = 0;
    // without a host that writes Buffers (no queue): refused
    EXPECT_FALSE(m.tryMsg("massPosXT", { 5 }));
    // testMassT: one flag per mass (pmpd_test.c); posXSup 0: masses 0 and 2
    const float posXSup = float(int(mss::MassTest::PosSup));
    ASSERT_TRUE(queue(m, w, "testMassT", { 3, posXSup, 0 }));
    std::vector<float> flags(4, -1.f);
    w.w[0].data = flags.data(), w.w[0].size = 4;
    mss::out::performWrites(m.net, w);
    EXPECT_EQ(flags, (std::vector<float> { 1, 0, 1, -1 }));
    EXPECT_FALSE(queue(m, w, "testMassT", { 3, 99, 0 })); // unknown condition
    // testLinkT: xlink 1 has mass 2 at an end (connectedTo 2)
    ASSERT_TRUE(queue(m, w, "testLinkT", { 3, float(int(mss::LinkTest::ConnectedTo)), 2 }));
    w.w[0].data = flags.data(), w.w[0].size = 4;
    mss::out::performWrites(m.net, w);
    EXPECT_EQ(flags[0], 0.f);
    EXPECT_EQ(flags[1], 1.f);
}

TEST(Outputs, Tables1D) { tables<1>(); }
TEST(Outputs, Tables2D) { tables<2>(); }
TEST(Outputs, Tables3D) { tables<3>(); }

// massPosSphericalT (pmpd3d_tab.c's car2sph as called): R, acos(x / R), atan2(z, y).
TEST(Outputs, SphericalTable3D) {
    Model<3> m;
    m.msg("mass", { 1, 0, 3, 4, 0 });
    m.msg("mass", { 1, 2, 0, 0, 0 });
    mss::out::TableWrites w;
    ASSERT_TRUE(queue(m, w, "massPosSphericalT", { 1 }));
    std::vector<float> t(6, 0.f);
    w.w[0].data = t.data(), w.w[0].size = 6;
    mss::out::performWrites(m.net, w);
    EXPECT_NEAR(t[0], 5, 1e-6);
    EXPECT_NEAR(t[1], std::acos(0.0), 1e-6);
    EXPECT_NEAR(t[2], std::atan2(4.0, 3.0), 1e-6);
    EXPECT_NEAR(t[3], 2, 1e-6);
    EXPECT_NEAR(t[4], 0, 1e-6);
    EXPECT_NEAR(t[5], 0, 1e-6);
    Model<2> flat;
    flat.msg("mass", { 1, 0, 0, 0 });
    EXPECT_FALSE(flat.tryMsg("massPosSphericalT", { 1 }));
}

// linkEndForceNorm (pmpd2d_tab.c): -|F|, |F| per link, F the link's last force.
TEST(Outputs, LinkForceNormTable2D) {
    Model<2> m;
    m.msg("mass", { 0, 0, 0, 0 });
    m.msg("mass", { 1, 2, 0, 0 });
    m.msg("pmpdLink", { 0, 1, 0.5f, 0 });
    m.msg("setXL", { 0, 1 }); // stretched by 1: |F| = K * 1
    m.run(1);
    mss::out::TableWrites w;
    ASSERT_TRUE(queue(m, w, "linkEndForceNorm", { 1 }));
    std::vector<float> t(2, 0.f);
    w.w[0].data = t.data(), w.w[0].size = 2;
    mss::out::performWrites(m.net, w);
    const float f = std::fabs(float(m.net.xlink(0).force));
    EXPECT_GT(f, 0.f);
    EXPECT_EQ(t[0], -f);
    EXPECT_EQ(t[1], f);
}

// Every output row names a quantity and component that exist in some dimension, answers
// under /mss_<name> (the answered forms), and the table has pmpd's 70 L and 84 T forms.
TEST(Outputs, TableRowsConsistent) {
    int lists = 0, tablesN = 0;
    for (const mss::CommandSpec& c : mss::kCommands) {
        if (c.op == mss::Op::Output) {
            EXPECT_NE(c.reply, nullptr) << c.name;
            EXPECT_EQ(std::string(c.reply), std::string("/mss_") + c.name);
            lists += mss::out::formOf(c.axis) == mss::out::Form::List;
        }
        if (c.op == mss::Op::OutputTable)
            ++tablesN;
        if (mss::isOutput(c.op) && c.op != mss::Op::TestMassTable && c.op != mss::Op::TestLinkTable) {
            const auto q = mss::out::qtyOf(c.axis);
            const auto k = mss::out::compOf(c.axis);
            EXPECT_TRUE(mss::out::exists<3>(q, k) || mss::out::exists<2>(q, k)) << c.name;
        }
    }
    EXPECT_EQ(lists, 70);
    EXPECT_EQ(tablesN, 85); // the 84 T forms and linkEndForceNorm
}
