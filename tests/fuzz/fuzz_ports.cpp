// Fuzz harness: the SynthDef declaration every UGen wrapper checks before it reads an
// input or writes an output (plugins/common/mss_ports.hpp, called by
// mss_unit_support.hpp's checkDeclaration): any UGen, any declared input and output
// counts, any calculation rate (the optional inputs count only at control rate), any
// init-time input values (counts that are NaN, 1e38, fractions, negative). The inputs and outputs are arrays of exactly the declared size
// (ASan sees a read or write beyond). Promises checked: the check reads only its fixed
// inputs, and only when they are declared; a declaration it accepts holds every input
// and output the wrapper then touches (each read and written here, as the wrapper does:
// its groups of inputs per inlet, exciter, pickup or scanner; its outputs per pickup or
// scanner, or the shape writer's update count); a refused one touches nothing but the
// silence of the outputs declared.
// Input: a byte for the UGen, a byte for the rate, 2 bytes each for the input and output
// counts, then the input values.
#include "fuzz_input.hpp"
#include "mss_ports.hpp"
#include "mss_regular.hpp" // kMaxExciters, kMaxPickups

namespace {

using namespace mss::ports;

constexpr int kBlock = 64;

// What checkDeclaration does, with the fixed inputs read from exactly `inputs` values.
template <int Fixed, typename Need>
bool declared(const std::vector<float>& in, int outputs, bool controlRate, Need need, Ports& p) {
    if (int(in.size()) < Fixed)
        return false;
    float fixed[Fixed];
    for (int k = 0; k < Fixed; ++k)
        fixed[k] = in.data()[k]; // ASan: a read past a short declaration
    p = need(fixed);
    return p.valid && fits(p, int(in.size()), outputs, controlRate);
}

float readAll(const std::vector<float>& in, int count) {
    float sum = 0.f;
    for (int k = 0; k < count; ++k)
        sum += in.data()[k];
    return sum;
}

void fuzzPorts(mss_fuzz::Input& in) {
    const int ugen = in.below(5);
    const int rate = in.below(3); // 0 scalar, 1 control, 2 audio
    const bool control = rate == 1;
    const int rateLength = rate == 2 ? kBlock : 1; // audio rate: a block per output; control, scalar: 1
    const int numInputs = (in.byte() | (in.byte() << 8)) % 1200;
    const int numOutputs = (in.byte() | (in.byte() << 8)) % 600;
    std::vector<float> inputs(static_cast<std::size_t>(numInputs));
    for (float& v : inputs)
        v = in.value();
    std::vector<std::vector<float>> outputs(static_cast<std::size_t>(numOutputs),
                                             std::vector<float>(static_cast<std::size_t>(rateLength)));
    auto write = [&](int o) {
        std::vector<float>& out = outputs.data()[o]; // ASan: a write to an output not declared
        for (int s = 0; s < rateLength; ++s)
            out.data()[s] = 0.f;
    };
    Ports p;
    bool ok = false;
    int written = 0; // outputs the wrapper writes once accepted
    switch (ugen) {
    case 0: // MSS1D/2D/3D: inlets then parameters; every declared output (the model's, the status)
        ok = declared<kNetworkFixed>(inputs, numOutputs, control, network, p);
        if (ok)
            MSS_FUZZ_CHECK(p.inputs == kNetworkFixed + countOf(inputs[2], kMaxNetworkSignals)
                                           + countOf(inputs[3], kMaxNetworkSignals));
        written = numOutputs;
        break;
    case 1:   // MSSString
    case 2: { // MSSMembrane
        const RegularLayout l = ugen == 1 ? RegularLayout { 12, 5, 6, 4, 2, mss::regular::kMaxExciters,
                                                            mss::regular::kMaxPickups }
                                          : RegularLayout { 15, 8, 9, 5, 3, mss::regular::kMaxExciters,
                                                            mss::regular::kMaxPickups };
        ok = ugen == 1 ? declared<12>(inputs, numOutputs, control, [&](const float* f) { return regular(l, f); }, p)
                       : declared<15>(inputs, numOutputs, control, [&](const float* f) { return regular(l, f); }, p);
        if (ok) {
            const int ne = countOf(inputs[std::size_t(l.numEx)], l.maxExciters);
            const int np = countOf(inputs[std::size_t(l.numPk)], l.maxPickups);
            MSS_FUZZ_CHECK(ne >= 0 && np >= 1 && p.inputs == l.fixed + ne * l.exInputs + np * l.pkInputs);
            written = np; // one per pickup
        }
        break;
    }
    case 3: // MSSScan, MSSShapeWriter: a group per scanner; its outputs, or the update count
        ok = declared<kScanFixed>(inputs, numOutputs, control, scan, p);
        if (ok) {
            const int ns = countOf(inputs[1], kMaxScanners);
            MSS_FUZZ_CHECK(ns >= 0 && p.inputs == kScanFixed + kScannerInputs * ns);
            written = ns > 0 ? ns : 1;
        }
        break;
    default: // MSSModal: its inlets; every declared output
        ok = declared<kModalFixed>(inputs, numOutputs, control, modal, p);
        if (ok)
            MSS_FUZZ_CHECK(p.inputs == kModalFixed + countOf(inputs[1], kMaxNetworkSignals));
        written = numOutputs;
        break;
    }
    if (ok) {
        // the optional inputs (MSS1D/2D/3D: the step trigger) are read when declared, at control rate only
        MSS_FUZZ_CHECK(numInputs >= p.inputs && numInputs <= p.inputs + (control ? p.optionalInputs : 0)
                       && numOutputs >= p.minOutputs
                       && numOutputs <= p.maxOutputs);
        readAll(inputs, numInputs);
        for (int o = 0; o < written; ++o)
            write(o);
    } else {
        for (int o = 0; o < numOutputs; ++o) // the silence calc function: declared outputs only
            write(o);
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
    mss_fuzz::Input in(data, size);
    fuzzPorts(in);
    return 0;
}
