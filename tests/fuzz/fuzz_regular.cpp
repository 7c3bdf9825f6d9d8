// Fuzz harness: MSSString and MSSMembrane (mss_string.hpp, mss_membrane.hpp, the
// Tuner of mss_regular.hpp), driven as plugins/MSSString/MSSString.cpp drives them:
// init-time sizes, borders, loops and mode, then blocks whose parameters (freq, t60,
// inharm, hfLoss or per-step K, D, K2, Dg), exciters (type, signal, position, gate) and
// pickups (type, position) come from the input, held or moving within the block, and
// the `reset` unit command between blocks.
// Promises checked: memory-safe whatever the input; in physical mode (the Tuner keeps
// every mode inside the explicit step's stability limit) a bounded excitation
// (|signal|, |gate| <= 1) never makes the structure blow up.
#include "fuzz_input.hpp"
#include "mss_membrane.hpp"
#include "mss_string.hpp"

#include <cmath>

namespace {

using namespace mss::regular;

constexpr int kBlock = 16;
constexpr int kMaxEx = 4, kMaxPk = 4;

// A signal for one block: held (stride 0) or moving (stride 1), from the input.
struct FuzzSignal {
    float v[kBlock];
    mss::Signal make(mss_fuzz::Input& in, bool bounded) {
        bool moving = in.byte() & 1;
        int n = moving ? kBlock : 1;
        for (int s = 0; s < n; ++s) {
            float x = in.value();
            if (bounded)
                x = std::isfinite(x) ? (x > 1.f ? 1.f : (x < -1.f ? -1.f : x)) : 0.f;
            v[s] = x;
        }
        return { v, moving ? 1 : 0 };
    }
};

template <int Dim> void fuzzRegular(mss_fuzz::Input& in) {
    using Model = typename std::conditional<Dim == 1, StringModel, MembraneModel>::type;
    int size[2] = { 2 + in.below(Dim == 1 ? 63 : 11), 2 + in.below(11) };
    Border borders[4];
    for (int k = 0; k < 2 * Dim; ++k)
        borderFromFloat(float(in.below(3)), borders[k]);
    const int loops = 1 + in.below(4);
    const bool physical = in.byte() & 1;
    const bool bounded = physical && (in.byte() & 1);
    Axis axes[2];
    for (int k = 0; k < Dim; ++k) {
        axes[k].n = size[k];
        axes[k].lo = borders[2 * k];
        axes[k].hi = borders[2 * k + 1];
    }
    const std::size_t modelBytes =
        Dim == 1 ? StringModel::bytesNeeded(size[0]) : MembraneModel::bytesNeeded(size[0], size[1]);
    mss_fuzz::Block modelMem(modelBytes);
    Model model;
    bool ok;
    if constexpr (Dim == 1)
        ok = model.init(modelMem.data(), modelBytes, size[0], borders[0], borders[1]);
    else
        ok = model.init(modelMem.data(), modelBytes, size[0], size[1], borders);
    bool valid = true;
    for (int k = 0; k < Dim; ++k)
        valid = valid && axes[k].valid();
    MSS_FUZZ_CHECK(ok == valid); // a looped border on one end only is refused, the rest accepted
    if (!ok)
        return;
    Tuner tuner;
    mss_fuzz::Block tunerMem(Tuner::bytesNeeded(axes, Dim));
    if (physical)
        MSS_FUZZ_CHECK(tuner.init(tunerMem.data(), tunerMem.bytes.size(), axes, Dim, 48000.0 * loops));

    const int numEx = in.below(kMaxEx + 1), numPk = 1 + in.below(kMaxPk);
    Exciter ex[kMaxEx];
    Pickup pk[kMaxPk];
    FuzzSignal exSig[kMaxEx][4], pkSig[kMaxPk][2];
    float out[kMaxPk][kBlock];
    StepCoeffs coeffs {};
    float param[4] = { 220.f, 2.f, 0.f, 0.5f };
    for (int e = 0; e < numEx; ++e)
        ex[e].position = in.byte() & 1;
    for (int p = 0; p < numPk; ++p) {
        pk[p].velocity = in.byte() & 1;
        pk[p].out = out[p];
    }

    for (int block = 0; block < 64 && !in.empty(); ++block) {
        if (in.below(16) == 0) { // the `reset` unit command
            model.clear();
            continue;
        }
        for (float& v : param) {
            float x = in.value();
            if (std::isfinite(x)) // the wrapper holds the last finite value
                v = x;
        }
        if (physical) {
            tuner.setInharm(double(param[2]));
            coeffs = tuner.coeffs(double(param[0]), double(param[1]), double(param[3]));
        } else {
            coeffs = { param[0], param[1], param[2], param[3] };
        }
        for (int e = 0; e < numEx; ++e) {
            ex[e].signal = exSig[e][0].make(in, bounded);
            for (int k = 0; k < Dim; ++k)
                ex[e].pos[k] = exSig[e][1 + k].make(in, false);
            ex[e].gate = exSig[e][3].make(in, bounded);
        }
        for (int p = 0; p < numPk; ++p)
            for (int k = 0; k < Dim; ++k)
                pk[p].pos[k] = pkSig[p][k].make(in, false);
        model.process(kBlock, loops, CoeffSignal { &coeffs, 0 }, ex, numEx, pk, numPk);
        if (bounded) {
            // forces <= numEx per step grow a displacement at most quadratically in the
            // number of steps (a free rigid mode); an unstable mode grows exponentially
            const double steps = double(block + 1) * kBlock * loops;
            const double limit = 1.0 + double(numEx) * steps * steps;
            MSS_FUZZ_CHECK(model.isFinite());
            for (int p = 0; p < numPk; ++p)
                for (int s = 0; s < kBlock; ++s)
                    MSS_FUZZ_CHECK(std::fabs(out[p][s]) <= limit);
        }
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
    mss_fuzz::Input in(data, size);
    if (in.byte() & 1)
        fuzzRegular<2>(in);
    else
        fuzzRegular<1>(in);
    return 0;
}
