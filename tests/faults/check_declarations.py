#!/usr/bin/env python3
"""SynthDefs that declare the wrong number of inputs or outputs for every UGen of the
library (written byte by byte, tests/tools/scnrt.py: any client can send such a file),
rendered in NRT. Each synth holds one MSS UGen, then a SinOsc written to a channel of
its own; one more synth plays the SinOsc alone (the reference). Checks:
  - the server renders the whole score (it survives);
  - every misdeclared UGen posts its refusal once ("the SynthDef declares ..."), and no
    correctly declared one does;
  - every channel is sample-exact the reference sine: a UGen that wrote past its
    outputs (or read past its inputs) would have changed the SinOsc after it.
usage: check_declarations.py [--server scsynth|supernova]
"""
import argparse
import os
import struct
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(SOURCE, "tests", "tools"))
sys.path.insert(0, os.path.join(SOURCE, "tests", "fuzz"))
import scnrt  # noqa: E402
from scnrt import AR, KR  # noqa: E402
from make_corpus import model, ring_model  # noqa: E402
from wavio import read_wav  # noqa: E402

BUILD = os.environ.get("MSS_BUILD_DIR", os.path.join(SOURCE, "build"))
REFUSED = "the SynthDef declares"
WIRES = ("-w", "1024")


def model_floats(data):
    return list(struct.unpack("<%df" % (len(data) // 4), data))


# Buffers: 0..2 a model of each dimension, 3 a ring (scanning), 4 a shape Buffer, 5 modes
def network_model(dim):
    masses = [(0, [0] * dim), (1, [0.1] * dim), (1, [0.2] * dim), (0, [0.3] * dim)]
    links = [(i, i + 1, 0.1, 0.01, 0.1, 0.1) for i in range(3)]
    return model(dim, masses, links=links, outs=[(0, 0, 0, 1, 1)], inlets=0, outlets=1)


def good_inputs():
    """Each UGen's correctly declared inputs (mirroring classes/*.sc) and outputs."""
    net = lambda b: [b, 1, 0, 0, 0, 0, 0, 0, 0, -1, 0]  # bufnum, loops, inlets, params, capacities, stateBuf/Every
    scan_common = [3, 1, 1, -1, 0, -1]  # bufnum, numScanners, interp, trajectory, exciteType, exciteBuf
    signals = [100, 0, 0.5, 0.2, 0.1, 0, 0.5, 0.2, 1, 0, 1, 0]  # updateRate .. centre
    return {
        "MSS1D": (net(0), 1), "MSS2D": (net(1), 1), "MSS3D": (net(2), 1),
        # numMasses, loops, mode, 2 borders, 1 exciter, 1 pickup, stateBuf, freq t60 inharm hfLoss,
        # exciter (type, signal, pos, gate), pickup (type, pos)
        "MSSString": ([16, 1, 0, 0, 0, 1, 1, -1, 220, 1, 0, 0, 0, 0.1, 0.3, 1, 0, 0.7], 1),
        "MSSMembrane": ([6, 5, 1, 0, 0, 0, 0, 0, 1, 1, -1, 220, 1, 0, 0, 0, 0.1, 0.3, 0.4, 1, 0, 0.7, 0.6], 1),
        "MSSScan": (scan_common[:1] + [1] + scan_common[2:] + [-1, 0, 0, 0] + signals + [0, 0, 0, 220], 1),
        "MSSShapeWriter": ([3, 0] + scan_common[2:] + [4, 0, 0, 0] + signals, 1),
        "MSSModal": ([5, 0], 1),
    }


def cases():
    """(ugen, rate, inputs, outputs, refused) for every UGen: its good declaration, then
    no inputs, too few, too many (a network .kr: its trigger, then too many), no outputs, too many outputs."""
    for name, (inputs, outputs) in good_inputs().items():
        for rate in (AR, KR):
            yield name, rate, inputs, outputs, False
            yield name, rate, [], outputs, True
            yield name, rate, inputs[:len(inputs) // 2], outputs, True
            yield name, rate, inputs[:-1], outputs, True
            network = name.startswith("MSS") and name[3:4].isdigit()
            # one more input on a network at control rate is its optional step trigger (pmpd's
            # clock, read only at .kr): accepted there, refused at .ar; two more are too many
            yield name, rate, inputs + [0.5], outputs, not (network and rate == KR)
            if network:
                yield name, rate, inputs + [0.5, 0.5], outputs, True
            network_or_modal = network or name == "MSSModal"
            yield name, rate, inputs, 0, not network_or_modal  # a network or modal bank may have none
            yield name, rate, inputs, 257 if network_or_modal else outputs + 1, True


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--server", default="scsynth")
    args = parser.parse_args()
    tmp = tempfile.mkdtemp(prefix="mss-declarations-")
    all_cases = list(cases())
    channels = len(all_cases) + 1
    events = []
    buffers = [model_floats(network_model(d)) for d in (1, 2, 3)] + [model_floats(ring_model())]
    for b, data in enumerate(buffers):
        events.append((0.0, ["/b_alloc", b, len(data), 1]))
        events += [(0.0, m) for m in scnrt.set_buffer(b, data)]
    events.append((0.0, ["/b_alloc", 4, 256, 1]))
    events.append((0.0, ["/b_gen", 5, "mssModes", 0, 0.0, -200.0, 1.0]))
    defs = []
    for c, (name, rate, inputs, outputs, _) in enumerate([("none", AR, [], 0, False)] + all_cases):
        d = scnrt.SynthDef("decl%d" % c)
        if name != "none":
            d.ugen(name, rate, inputs, outputs)
        sine = d.ugen("SinOsc", AR, [440.0 + c, 0.0], 1)
        d.ugen("Out", AR, [float(c), (sine, 0)], 0)
        defs.append(d)
    for d in defs:
        events.append((0.0, ["/d_recv", d.bytes()]))
    for c, d in enumerate(defs):
        events.append((0.0, ["/s_new", d.name, 1000 + c, 1, 0]))
    events.append((0.2, ["/c_set", 0, 0]))
    score = os.path.join(tmp, "score.osc")
    scnrt.write_score(score, events)
    out = os.path.join(tmp, "out.wav")
    # wire buffers for 257 audio-rate outputs (the servers' default, 64, refuses the synth itself)
    rc, log = scnrt.render(args.server, score, out, channels, BUILD, extra=WIRES)
    if rc != 0 or not os.path.exists(out):
        sys.stdout.write(log[-5000:])
        raise SystemExit("FAILED: %s exited %d (the server did not survive)" % (args.server, rc))
    wav = read_wav(out)
    failures = []
    frames = int(0.15 * 48000)
    if len(wav) != channels or len(wav[0]) < frames:
        failures.append("the render has %d channels of %d frames, not %d of >= %d"
                        % (len(wav), len(wav[0]) if wav else 0, channels, frames))
    else:
        # each channel c plays SinOsc at 440 + c Hz: the reference is the same SinOsc alone,
        # rendered in a second score (one synth per channel, nothing beside it)
        ref_events = [(0.0, ["/d_recv", d.bytes()]) for d in [ref_def(c) for c in range(channels)]]
        ref_events += [(0.0, ["/s_new", "ref%d" % c, 1000 + c, 1, 0]) for c in range(channels)]
        ref_events.append((0.2, ["/c_set", 0, 0]))
        ref_score = os.path.join(tmp, "ref.osc")
        scnrt.write_score(ref_score, ref_events)
        ref_out = os.path.join(tmp, "ref.wav")
        rc, _ = scnrt.render(args.server, ref_score, ref_out, channels, BUILD, extra=WIRES)
        ref = read_wav(ref_out)
        for c in range(channels):
            what = "the SinOsc alone" if c == 0 else "%s.%s with %d inputs, %d outputs" % (
                all_cases[c - 1][0], "ar" if all_cases[c - 1][1] == AR else "kr", len(all_cases[c - 1][2]),
                all_cases[c - 1][3])
            diff = [n for n in range(frames) if wav[c][n] != ref[c][n]]
            if diff or max(abs(x) for x in wav[c][:frames]) < 0.5:
                failures.append("channel %d (%s): the sine beside it differs in %d samples" % (c, what, len(diff)))
    for name in good_inputs():
        expected = sum(1 for n, _, _, _, refused in all_cases if n == name and refused)
        got = log.count("%s: %s" % (name, REFUSED))
        if got != expected:
            failures.append("%s: %d refusals posted, expected %d" % (name, got, expected))
    if failures:
        sys.stdout.write(log[-5000:])
        for f in failures:
            print("FAILED:", f)
        raise SystemExit(1)
    print("%s: %d declarations (%d refused, each posted once), every sine beside them sample-exact"
          % (args.server, len(all_cases), sum(1 for c in all_cases if c[4])))


def ref_def(c):
    d = scnrt.SynthDef("ref%d" % c)
    sine = d.ugen("SinOsc", AR, [440.0 + c, 0.0], 1)
    d.ugen("Out", AR, [float(c), (sine, 0)], 0)
    return d


if __name__ == "__main__":
    main()
