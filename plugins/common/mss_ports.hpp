// What each MSS UGen reads and writes of its SynthDef's declaration: how many inputs and
// outputs it touches, from the counts among its first inputs. A SynthDef written by any
// client (not only sclang's classes) may declare other counts; the wrappers check the
// declaration against these before they read an input or write an output, and refuse it
// (mss_unit_support.hpp: unit::checkDeclaration). The counts and their limits are the
// engine's (mss_port_counts.hpp). Free of SuperCollider, for the fuzz harnesses
// (tests/fuzz/fuzz_ports.cpp).
#pragma once

#include "mss_port_counts.hpp"

namespace mss::ports {

// What a UGen touches: exactly `inputs` inputs and from minOutputs to maxOutputs outputs.
// valid false: its count inputs are not counts (the wrapper says which, itself).
struct Ports {
    bool valid = false;
    int inputs = 0;
    int minOutputs = 0;
    int maxOutputs = 0;
    int optionalInputs = 0; // as many more inputs it may be given at control rate (MSS1D/2D/3D: the clock's trigger)
};

inline Ports need(int inputs, int minOutputs, int maxOutputs) { return { true, inputs, minOutputs, maxOutputs }; }

// MSS1D/2D/3D (mirrored in classes/MSSNetwork.sc; the names: mss_host.hpp's Input):
//   0 bufnum        ir  model Buffer (layout: plugins/engine/mss_model_format.hpp)
//   1 loops         ir  sub-steps per sample (nLoop), an integer from 1 to 1024
//   2 numInlets     ir  how many signal inputs follow
//   3 numParams     ir  how many parameter inputs follow them
//   4..8 capacity   ir  masses, links, NLlinks, input and output bindings (0: the model's own);
//                       xlinks (nonlinear-law links) and force tables get 64 spare places for commands
//   9 stateBuf      ir  Buffer the readout slots go to every block (-1: none)
//   10 stateEvery   ir  0: the slots overwrite the Buffer's start (live state); n >= 1: record
//                       one frame (numChannels slots) every n blocks, frames in a ring
//   11..            signal inputs (any rate), then parameter inputs (any rate), then (.kr,
//                   optional) the step trigger of pmpd's clock (mss_step_clock.hpp)
// Any number of outputs (none: a model read only through its state Buffer).
constexpr int kNetworkFixed = 11;
inline Ports network(const float* in) {
    const int inlets = countOf(in[2], kMaxNetworkSignals), params = countOf(in[3], kMaxNetworkSignals);
    if (inlets < 0 || params < 0)
        return {};
    Ports p = need(kNetworkFixed + inlets + params, 0, kMaxNetworkOutputs);
    p.optionalInputs = 1;
    return p;
}

// MSSString (Dim 1) and MSSMembrane (Dim 2): the fixed inputs, then per exciter and per
// pickup a group; one output per pickup. Counts at `numEx`, `numPk`.
// Their inputs (mirrored in classes/MSSString.sc; the membrane's differ where marked):
//   MSSString                        MSSMembrane
//   0 numMasses        ir            0 width, 1 height          ir
//   1 loops            ir            2 loops                    ir
//   2 mode             ir            3 mode                     ir   0 physical (Hz, s), 1 per-step (K, D, K2, Dg)
//   3, 4 borders       ir            4..7 borders               ir   0 fixed, 1 open, 2 looped
//   5 numExciters      ir            8
//   6 numPickups       ir            9                               = number of outputs
//   7 stateBuf         ir            10                              -1: none
//   8..11 parameters   any rate      11..14                          freq, t60, inharm, hfLoss | k, d, k2, dg
//   then per exciter:  type (ir: 0 force, 1 position), signal, pos, gate       (membrane: signal, x, y, gate)
//   then per pickup:   type (ir: 0 position, 1 velocity), pos                  (membrane: x, y)
struct RegularLayout {
    int fixed, numEx, numPk, exInputs, pkInputs, maxExciters, maxPickups;
};
inline Ports regular(const RegularLayout& l, const float* in) {
    const int ne = countOf(in[l.numEx], l.maxExciters), np = countOf(in[l.numPk], l.maxPickups);
    if (ne < 0 || np < 1)
        return {};
    return need(l.fixed + ne * l.exInputs + np * l.pkInputs, np, np);
}

// MSSScan, MSSShapeWriter: 22 fixed inputs, 4 per scanner (input 1); one output per
// scanner, or with none (the shape writer) the one that counts the updates.
// Their inputs (mirrored in classes/MSSScan.sc):
//   0 bufnum        ir  model Buffer (1D; layout: plugins/engine/mss_model_format.hpp)
//   1 numScanners   ir  = outputs of MSSScan (0 for MSSShapeWriter)
//   2 interp        ir  0 linear, 1 cubic
//   3 trajectory    ir  Buffer of element indices (-1: every element in order); re-read every block
//   4 exciteType    ir  0 hammer (velocity), 1 pluck (position)
//   5 exciteBuf     ir  Buffer holding the excitation shape (-1: built in)
//   6 shapeBuf      ir  Buffer the shape is written into after every update (-1: none)
//   7 shapeFormat   ir  0 plain, 1 wavetable (Osc, VOsc), 2 shaper wavetable (Shaper)
//   8 shapeQuantity ir  9 shapeTable ir   what the writer writes (mss_scan_host.hpp)
//   10 updateRate, 11 trig, 12 excitePos, 13 exciteWidth, 14 exciteAmp,
//   15 force, 16 forcePos, 17 forceWidth, 18 stiff, 19 damp, 20 mass, 21 centre   any rate
//   then per scanner: quantity (ir: 0 pos, 1 vel, 2 acc, 3 link length), table (ir: 0 shape,
//   1 ordered, 2 spectrum), read (ir: 0 forward, 1 back and forth, 2 phase input), and its
//   signal: frequency in Hz, or the phase (-1..1) for read 2 (any rate)
constexpr int kScanFixed = 22;
constexpr int kScannerInputs = 4;
inline Ports scan(const float* in) {
    const int ns = countOf(in[1], kMaxScanners);
    if (ns < 0)
        return {};
    const int outs = ns > 0 ? ns : 1;
    return need(kScanFixed + kScannerInputs * ns, outs, outs);
}

// MSSModal: bufnum, numInlets, then the inlets; up to kMaxModalPorts outputs.
constexpr int kModalFixed = 2;
inline Ports modal(const float* in) {
    const int inlets = countOf(in[1], kMaxNetworkSignals); // more than the modes read stay unread
    if (inlets < 0)
        return {};
    return need(kModalFixed + inlets, 0, kMaxModalPorts);
}

// Whether a declaration of `inputs` and `outputs` fits what the UGen touches. The
// optional inputs (the step trigger) count only for a control-rate UGen (controlRate),
// the only one that reads them: an audio-rate one given more inputs is refused.
inline bool fits(const Ports& p, int inputs, int outputs, bool controlRate) {
    const int optional = controlRate ? p.optionalInputs : 0;
    return !p.valid
        || (inputs >= p.inputs && inputs <= p.inputs + optional && outputs >= p.minOutputs && outputs <= p.maxOutputs);
}

} // namespace mss::ports
