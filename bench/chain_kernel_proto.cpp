// Prototype only (not engine code): how fast could MSS1D step the benchmark string if
// the engine had a fast path for "chain" links (link i joins masses i and i+1, in
// order)? Runs the current mss::Network<1> and a two-pass chain kernel on the same
// string and input, checks that the outputs are bit-identical, and times both.
//
//   chain_kernel_proto N SAMPLES REPS
//
// The chain kernel keeps pmpd~'s float operations and their order per element:
//   pass 1 (links, contiguous, vectorisable):  L = x[i] - x[i+1];  Lprev[i] = L;
//          F[i] = K[i] * (L - L0[i]);  F[i] = F[i] + D[i] * (v[i] - v[i+1])
//   pass 2 (masses, contiguous, vectorisable): the generic loop does, for mass j,
//          f[j] += F[j-1] (link j-1, j is its mass 2) and then f[j] -= F[j] (link j,
//          j is its mass 1), so  f[j] = (f[j] + F[j-1]) - F[j]  is the same rounding;
//          then the usual update v += f * invM, f = 0, x += v, clamp.
// Build: g++ -O3 -DNDEBUG -std=c++17 -ffp-contract=off -I plugins/engine bench/chain_kernel_proto.cpp
#include "mss_network.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <pmmintrin.h>
#include <random>
#include <vector>
#include <xmmintrin.h>

namespace {

constexpr int kBlock = 64;

double cpuSeconds() {
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// The benchmark string (bench/mss_string_driver.cpp) as the engine builds it.
struct EngineString {
    std::vector<unsigned char> memory;
    mss::Network<1> net;
    explicit EngineString(int n) {
        mss::Capacity cap;
        cap.masses = n + 2;
        cap.links = n + 1;
        cap.inBindings = cap.outBindings = 1;
        memory.resize(mss::Network<1>::bytesNeeded(cap));
        net.init(memory.data(), memory.size(), cap);
        const float x0 = 0.f;
        net.addMass(0.f, &x0);
        for (int i = 1; i <= n; ++i)
            net.addMass(1.f, &x0);
        net.addMass(0.f, &x0);
        for (int i = 0; i <= n; ++i)
            net.addLink(i, i + 1, 0.1f, 0.001f, 0.f, net.currentLength(i, i + 1));
        net.addInBinding({ mss::InKind::Force, 0, 0, std::max(1, n / 3), 1.f });
        net.addOutBinding({ mss::OutKind::Pos, 0, 0, (n + 1) / 2, 1.f });
    }
};

__attribute__((noinline)) bool engineBlock(mss::Network<1>& net, const float* input, float* output, int len) {
    mss::Signal in { input, 1 };
    net.process(&in, nullptr, 0, &output, 1, len, 1);
    return net.isFinite();
}

// The same string in plain arrays, stepped with the chain fast path.
struct ChainString {
    int nm, nl, inMass, outMass;
    std::vector<float> x, v, f, invM, K, D, L0, Lprev, F;
    float lo = mss::kDefaultMin, hi = mss::kDefaultMax;
    explicit ChainString(int n)
        : nm(n + 2), nl(n + 1), inMass(std::max(1, n / 3)), outMass((n + 1) / 2), x(nm), v(nm), f(nm),
          invM(nm, 1.f), K(nl, 0.1f), D(nl, 0.001f), L0(nl), Lprev(nl), F(nl + 1) {
        invM[0] = invM[nm - 1] = 0.f;
    }
};

// Pass 1: every link's force, from contiguous arrays (vectorises).
inline void chainLinkForces(int nl, const float* __restrict x, const float* __restrict v,
                            const float* __restrict K, const float* __restrict D, const float* __restrict L0,
                            float* __restrict Lprev, float* __restrict F) {
    for (int i = 0; i < nl; ++i) {
        float L = x[i] - x[i + 1];
        Lprev[i] = L;
        float Fi = K[i] * (L - L0[i]);
        F[i] = Fi + D[i] * (v[i] - v[i + 1]);
    }
}

// Pass 2: masses 0 .. count-1, each taking + F[j-1] then - F[j] (F[-1] must be 0).
inline void chainMasses(int count, float* __restrict x, float* __restrict v, float* __restrict f,
                        const float* __restrict invM, const float* __restrict F, float lo, float hi) {
    for (int j = 0; j < count; ++j) {
        float fj = (f[j] + F[j - 1]) - F[j];
        float vi = v[j] + fj * invM[j];
        f[j] = 0.f;
        float xi = x[j] + vi;
        float cl = xi < lo ? lo : (xi > hi ? hi : xi);
        v[j] = vi - (xi - cl);
        x[j] = cl;
    }
}

__attribute__((noinline)) bool chainBlock(ChainString& c, const float* input, float* output, int len) {
    float* x = c.x.data();
    float* v = c.v.data();
    float* f = c.f.data();
    float* F = c.F.data() + 1; // F[-1] == 0: mass 0 is no link's mass 2
    const int nl = c.nl, nm = c.nm;
    for (int s = 0; s < len; ++s) {
        f[c.inMass] += 1.f * input[s]; // inForce, gain 1
        chainLinkForces(nl, x, v, c.K.data(), c.D.data(), c.L0.data(), c.Lprev.data(), F);
        // The last mass is no link's mass 1: it takes only + F[nl-1].
        chainMasses(nm - 1, x, v, f, c.invM.data(), F, c.lo, c.hi);
        {
            int j = nm - 1;
            float fj = f[j] + F[j - 1];
            float vi = v[j] + fj * c.invM[j];
            f[j] = 0.f;
            float xi = x[j] + vi;
            float cl = xi < c.lo ? c.lo : (xi > c.hi ? c.hi : xi);
            v[j] = vi - (xi - cl);
            x[j] = cl;
        }
        output[s] = 0.f;
        output[s] += x[c.outMass] * 1.f;
    }
    float sum = 0.f; // the same divergence check as Network::isFinite
    for (int i = 0; i < nm; ++i)
        sum += (x[i] - x[i]) + (v[i] - v[i]) + (f[i] - f[i]);
    return sum == 0.f;
}

double median(std::vector<double> t) {
    std::sort(t.begin(), t.end());
    return t.size() % 2 ? t[t.size() / 2] : 0.5 * (t[t.size() / 2 - 1] + t[t.size() / 2]);
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: chain_kernel_proto N SAMPLES REPS\n");
        return 2;
    }
    const int n = std::atoi(argv[1]), samples = std::atoi(argv[2]), reps = std::atoi(argv[3]);
    if (n < 1 || samples < 1 || reps < 1)
        return 2;
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON); // as scsynth
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
    std::vector<float> input(static_cast<size_t>(samples));
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-1.f, 1.f);
    for (float& s : input)
        s = u(rng);
    std::vector<float> outE(static_cast<size_t>(samples)), outC(static_cast<size_t>(samples));
    std::vector<double> tE, tC;
    for (int r = 0; r < reps; ++r) { // interleaved
        EngineString e(n);
        double t0 = cpuSeconds();
        for (int pos = 0; pos < samples; pos += kBlock)
            engineBlock(e.net, input.data() + pos, outE.data() + pos, std::min(kBlock, samples - pos));
        tE.push_back(cpuSeconds() - t0);
        ChainString c(n);
        t0 = cpuSeconds();
        for (int pos = 0; pos < samples; pos += kBlock)
            chainBlock(c, input.data() + pos, outC.data() + pos, std::min(kBlock, samples - pos));
        tC.push_back(cpuSeconds() - t0);
    }
    bool same = std::memcmp(outE.data(), outC.data(), sizeof(float) * size_t(samples)) == 0;
    double e = median(tE), c = median(tC), scale = 1e9 / (double(n) * samples);
    std::printf("N %d engine %.3f ns/mass/sample, chain kernel %.3f ns/mass/sample, speed-up %.2fx, output %s\n",
                n, e * scale, c * scale, e / c, same ? "bit-identical" : "DIFFERENT");
    return same ? 0 : 1;
}
