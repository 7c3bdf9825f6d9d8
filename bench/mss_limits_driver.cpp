// How long the two Eigen BufGens take on models of growing size (off the real-time thread,
// but on the server's single NRT thread: a long one holds up every asynchronous command):
//   mss_limits_driver modes    chain|full|grid N   the mssModes eigen-decomposition (N mobile DOF);
//                                                   these models' damping is classical (D/K the same
//                                                   for every link): the symmetric path
//   mss_limits_driver modes-general chain|full|grid N   the same models forced through the general path
//   mss_limits_driver modes chain-nc N   a chain whose links alternate two D/K: non-classical, so
//                                        the symmetric solve, its test, then the general path
//   mss_limits_driver implicit chain|full|grid N   the mssImplicit sparse LDLT factor (N mobile masses)
// chain: N mobile masses in a 1D chain between two fixed ones; full: every pair linked
// (a dense model, the worst case of the sparse factor); grid: a square membrane of N
// masses (side sqrt(N)), each linked to its 4 neighbours, its border tied to the fixed ones. The caps are off here (what they
// guard against is measured); prints "seconds <wall> cpu <process CPU> modes|entries <count> <outcome>".
#include "model_packer.hpp"
#include "mss_implicit_factor.hpp"
#include "mss_modal.hpp"

#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <cstring>
#include <string>

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: %s modes|modes-general|implicit chain|full|grid N\n", argv[0]);
        return 2;
    }
    const std::string kind = argv[1], topo = argv[2];
    const int n = std::atoi(argv[3]);
    mss_test::Packer p;
    p.dim = 1;
    p.inlets = 1;
    p.outlets = 1;
    p.mass(0.f, { 0.f }, {}, {}, 0.f, 0.f);
    for (int i = 1; i <= n; ++i)
        p.mass(1.f, { 0.001f * float(i % 7) }, {}, {}, 0.f, 0.f);
    p.mass(0.f, { 0.f }, {}, {}, 0.f, 0.f);
    const int side = int(std::lround(std::sqrt(double(n))));
    if (topo == "grid" && side * side != n) {
        std::fprintf(stderr, "grid: N must be a square\n");
        return 2;
    }
    if (topo == "grid") {
        for (int r = 0; r < side; ++r)
            for (int c = 0; c < side; ++c) {
                const int i = 1 + r * side + c; // masses 1 .. side^2 (0 and n + 1 fixed)
                p.links.push_back({ float(i), float(c + 1 < side ? i + 1 : 0), 0.1f, 0.001f, 0.f, 0.f });
                p.links.push_back({ float(i), float(r + 1 < side ? i + side : n + 1), 0.1f, 0.001f, 0.f, 0.f });
            }
    } else if (topo == "full") {
        for (int a = 0; a < n + 2; ++a)
            for (int b = a + 1; b < n + 2; ++b)
                p.links.push_back({ float(a), float(b), 0.01f, 0.001f, 0.f, 0.f });
    } else {
        for (int i = 0; i <= n; ++i)
            p.links.push_back({ float(i), float(i + 1), 0.1f, topo == "chain-nc" && i % 2 ? 0.002f : 0.001f, 0.f, 0.f });
    }
    p.ins.push_back({ 1.f, 0.f, 0.f, 1.f, 1.f });
    p.outs.push_back({ 0.f, 0.f, 0.f, float(n / 2 + 1), 1.f });
    if (kind == "implicit")
        p.scheme = 3.f; // the implicit scheme (mss_model_format.hpp)
    const std::vector<float> model = p.pack();
    std::vector<float> out;
    mss::Error err;
    bool ok;
    long size = 0; // modes kept, or the factor's entries
    const char* path = "";
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    if (kind == "modes" || kind == "modes-general") {
        mss::modal::Options opt;
        opt.setCap(0); // no cap
        opt.classicalPath = kind == "modes";
        mss::modal::Summary sum;
        ok = mss::modal::computeModes(model.data(), long(model.size()), opt, out, sum, err);
        size = sum.kept;
        path = sum.classical ? " (classical path)" : " (general path)";
    } else {
        mss::implicit::FactorSummary sum;
        ok = mss::implicit::modelWithFactor(model.data(), long(model.size()), out, sum, err, 0);
        size = sum.nnz;
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    std::printf("seconds %.3f cpu %.3f %s %ld %s%s\n", s, cpu, kind == "implicit" ? "entries" : "modes", size,
                ok ? "ok" : err.text(), ok ? path : "");
    if (kind == "implicit") { // its work, from the refusal message of a cap of 1 (not timed)
        mss::implicit::FactorSummary none;
        if (!mss::implicit::modelWithFactor(model.data(), long(model.size()), out, none, err, 1.0))
            std::printf("%s\n", err.text());
    }
    return 0;
}
