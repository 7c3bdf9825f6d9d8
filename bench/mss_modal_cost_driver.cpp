// The cost of MSSModal's synthesis (mss::modal::ModalBank, the code the UGen runs) for
// the planner's cost model (bench/bench_plan_cost.py): a synthetic modes buffer of MODES
// decaying modes, INLETS inputs and OUTLETS outputs, run for SECONDS at 48 kHz in blocks
// of 64; prints one JSON line {"ns": ns per sample}.
//   mss_modal_cost_driver MODES INLETS OUTLETS SECONDS
#include "mss_modal.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
    if (argc < 5) {
        std::fprintf(stderr, "usage: %s MODES INLETS OUTLETS SECONDS\n", argv[0]);
        return 2;
    }
    const int modes = std::atoi(argv[1]), inlets = std::atoi(argv[2]), outlets = std::atoi(argv[3]);
    const double seconds = std::atof(argv[4]);
    using namespace mss::modal;
    std::vector<float> data = { kMagic, float(kVersion), float(modes), float(inlets), float(outlets), float(modes), 1.f, 0.f };
    for (int o = 0; o < outlets; ++o)
        data.push_back(0.f);
    for (int k = 0; k < modes; ++k) {
        double w = 0.01 + 2.5 * k / modes, r = 0.99999;
        data.insert(data.end(), { float(r * std::cos(w)), 0.f, float(r * std::sin(w)), 0.f, 1.f, 0.f, 2.f, 1.f, 0.f });
        for (int i = 0; i < inlets + outlets; ++i)
            data.insert(data.end(), { 0.5f, 0.25f });
        data.push_back(float(w * 48000 / 6.283));
    }
    ModesHeader h;
    mss::Error err;
    if (!readModesHeader(data.data(), long(data.size()), h, err)) {
        std::fprintf(stderr, "%s\n", err.text());
        return 1;
    }
    std::vector<char> memory(ModalBank::bytesNeeded(h));
    ModalBank bank;
    if (!bank.init(memory.data(), memory.size(), data.data(), h))
        return 1;
    const int block = 64;
    std::vector<float> in(block, 0.f), outBuf(std::size_t(block) * std::size_t(outlets));
    std::vector<mss::Signal> ins(std::size_t(inlets), mss::Signal{ in.data(), 1 });
    std::vector<float*> outs(static_cast<std::size_t>(outlets));
    for (int o = 0; o < outlets; ++o)
        outs[std::size_t(o)] = outBuf.data() + std::size_t(o) * block;
    const long total = long(seconds * 48000);
    double sink = 0;
    auto t0 = std::chrono::steady_clock::now();
    for (long done = 0; done < total; done += block) {
        in[0] = done == 0 ? 1.f : 0.f;
        bank.process(ins.data(), outs.data(), block);
        sink += outBuf[0];
    }
    double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("{\"ns\": %.6g, \"sink\": %.3g}\n", dt * 1e9 / double(total), sink);
    return 0;
}
