// Fuzz harness: modal synthesis (mss_modal.hpp), both halves as MSSModal.cpp runs them.
//   mode 0  the mssModes BufGen: computeModes on a model Buffer (any contents) with any
//           arguments (maxHz, minDb, steps per sample: raw bits, so NaN, Inf, 1e38, < 0),
//           then, if it succeeded, MSSModal playing what it wrote
//   mode 1  MSSModal on a modes Buffer of any contents (readModesHeader, ModalBank)
// Input: mode byte, the UGen's inlets and outputs (bytes), then mode 0: 3 raw floats of
// arguments, the model's floats; mode 1: the modes Buffer's floats, with input values
// and `reset` commands taken from its last bytes as blocks go by.
// Promises checked: a refused model or modes Buffer says why; what the BufGen writes is
// always a modes Buffer MSSModal accepts (the header it declares, finite numbers; none when it failed) with
// kept <= total modes; the bank runs memory-safe for any accepted modes Buffer.
#include "fuzz_input.hpp"
#include "mss_modal.hpp"

#include <exception>

namespace {

using namespace mss;
using namespace mss::modal;

constexpr int kBlock = 16;

// MSSModal's constructor checks and memory, then blocks of inputs and resets.
void play(const float* data, long size, int numInlets, int numOutputs, mss_fuzz::Input& in) {
    ModesHeader h;
    Error err;
    if (!readModesHeader(data, size, h, err)) {
        MSS_FUZZ_CHECK(err.text()[0] != '\0');
        return;
    }
    if (h.inlets > numInlets || h.outlets > numOutputs)
        return; // the unit refuses (and says so)
    mss_fuzz::Block memory(ModalBank::bytesNeeded(h));
    ModalBank bank;
    MSS_FUZZ_CHECK(bank.init(memory.data(), memory.bytes.size(), data, h));
    MSS_FUZZ_CHECK(bank.numModes() == h.modes);
    float signal[4][kBlock];
    std::vector<Signal> inputs;
    for (int i = 0; i < numInlets; ++i)
        inputs.push_back({ signal[i], 1 });
    float outBuf[4][kBlock];
    float* outs[4] = { outBuf[0], outBuf[1], outBuf[2], outBuf[3] };
    for (int b = 0; b < 8; ++b) {
        for (int i = 0; i < numInlets; ++i)
            for (float& v : signal[i])
                v = in.value();
        if (in.below(8) == 0)
            bank.reset();
        bank.process(inputs.data(), outs, kBlock);
        if (!bank.isFinite())
            return; // the unit mutes until reset
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
    mss_fuzz::Input in(data, size);
    const int mode = in.below(2);
    const int numInlets = in.below(5), numOutputs = in.below(5);
    if (mode == 1) {
        std::vector<float> modes;
        // the floats first; the bytes left over (none, mostly) feed the blocks
        const std::size_t n = in.remaining() / 4;
        for (std::size_t k = 0; k < n; ++k)
            modes.push_back(in.raw());
        play(modes.data(), long(modes.size()), numInlets, numOutputs, in);
        return 0;
    }
    Options opt;
    opt.maxHz = in.raw();
    opt.minDb = in.raw();
    opt.stepsPerSample = in.raw();
    opt.sampleRate = 48000.0;
    std::vector<float> model;
    while (!in.empty())
        model.push_back(in.raw());
    ModelHeader header;
    Error err;
    // keep the fuzzer's time bounded: the decomposition is cubic in the degrees of freedom
    if (readHeader(model.data(), long(model.size()), header, err) && header.counts.masses * header.dim > 48)
        return 0;
    std::vector<float> out;
    Summary sum;
    bool ok = false;
    try { // as the BufGen (off the RT thread, where Eigen and std::vector may allocate)
        ok = computeModes(model.data(), long(model.size()), opt, out, sum, err);
    } catch (const std::exception& e) {
        err.fail("%s", e.what());
    }
    if (!ok) { // the BufGen says why and writes a modes Buffer without modes
        MSS_FUZZ_CHECK(err.text()[0] != '\0');
        noModes(opt, out);
        ModesHeader h;
        Error modesErr;
        MSS_FUZZ_CHECK(readModesHeader(out.data(), long(out.size()), h, modesErr) && h.modes == 0);
        return 0;
    }
    MSS_FUZZ_CHECK(sum.kept <= sum.total);
    ModesHeader h;
    Error modesErr;
    MSS_FUZZ_CHECK(readModesHeader(out.data(), long(out.size()), h, modesErr));
    MSS_FUZZ_CHECK(h.modes == sum.kept && h.total == sum.total && h.inlets == header.inlets
                   && h.outlets == header.outlets);
    mss_fuzz::Input none(nullptr, 0);
    play(out.data(), long(out.size()), h.inlets < 4 ? h.inlets : 4, h.outlets < 4 ? h.outlets : 4, none);
    return 0;
}
