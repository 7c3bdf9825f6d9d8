#!/usr/bin/env python3
"""What the UGens write into Buffers is finite, as their outputs are, at extreme finite
inputs, on a real server in NRT (SynthDefs and score written byte by byte,
tests/tools/scnrt.py). The Buffers are written to files at the end (/b_write) and read
back here:
  - MSSString and MSSMembrane with a position exciter driven by DC.ar(1e20) and a state
    Buffer of 2 channels (positions, RMS displacement: its squares overflow float);
  - MSSShapeWriter on a ring at +-3e38 (bounds widened to 3.4e38, K 0: it stays there)
    and on rings that diverge (K 4.1 and 8), in every format, with cubic interpolation
    (whose float arithmetic overflows past about 1.4e38, as the wavetable's 2a - b does).
Checks: the server renders the score, every value read back is finite, the RMS channel
shows the displacement (above 1e19), and a sine on channel 0 renders beside them.
usage: check_buffers.py [--server scsynth|supernova]
"""
import argparse
import math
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
from make_corpus import model  # noqa: E402
from wavio import read_wav  # noqa: E402

BUILD = os.environ.get("MSS_BUILD_DIR", os.path.join(SOURCE, "build"))
RATE = 48000
BOUND = 3.4e38
HEADER = 16  # floats before the bounds (mss_model_format.hpp)


def ring(k, scale, n=24):
    """A 1D ring at +-scale (alternate masses), no damping, bounds +-3.4e38."""
    masses = [(1, [scale * math.cos(2 * math.pi * i / n) * (1 if i % 2 else -1)]) for i in range(n)]
    links = [(i, (i + 1) % n, k, 0, 0, 0) for i in range(n)]
    data = model(1, masses, links=links, outlets=0, inlets=0)
    floats = list(struct.unpack("<%df" % (len(data) // 4), data))
    floats[HEADER:HEADER + 6] = [-BOUND] * 3 + [BOUND] * 3
    return floats


def string_synth(d, name, frames_in, state_buf):
    """MSSString (numMasses) or MSSMembrane (width, height): one position exciter on DC.ar(1e20), one pickup."""
    dc = d.ugen("DC", AR, [1e20], 1)
    if name == "MSSString":
        inputs = [frames_in[0], 1, 0, 0, 0, 1, 1, state_buf, 220, 1, 0, 0, 1, (dc, 0), 0.3, 1, 0, 0.7]
    else:
        inputs = [frames_in[0], frames_in[1], 1, 0, 0, 0, 0, 0, 1, 1, state_buf, 220, 1, 0, 0,
                  1, (dc, 0), 0.3, 0.4, 1, 0, 0.7, 0.6]
    d.ugen(name, AR, inputs, 1)


def writer_inputs(model_buf, shape_buf, fmt):
    # model, no scanner, cubic, no trajectory, hammer, no exciteBuf, shapeBuf (format, pos, shape), signals
    return [model_buf, 0, 1, -1, 0, -1, shape_buf, fmt, 0, 0, 2000, 0, 0.5, 0.2, 0.1, 0, 0.5, 0.2, 1, 0, 1, 0]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--server", default="scsynth")
    args = parser.parse_args()
    tmp = tempfile.mkdtemp(prefix="mss-buffers-")
    events, written = [], []  # written: (what, bufnum, channels, file)
    d = scnrt.SynthDef("buffers")
    sine = d.ugen("SinOsc", AR, [440.0, 0.0], 1)
    d.ugen("Out", AR, [0.0, (sine, 0)], 0)
    # state Buffers 0 (string: 24 masses) and 1 (membrane: 8 x 6)
    for b, (name, size) in enumerate((("MSSString", (24,)), ("MSSMembrane", (8, 6)))):
        masses = size[0] * (size[1] if len(size) > 1 else 1)
        events.append((0.0, ["/b_alloc", b, masses, 2]))
        string_synth(d, name, size, b)
        written.append(("%s state (positions, RMS)" % name, b, 2))
    # models 10.. and their shape Buffers 20..
    b = 10
    for k, scale in ((0.0, 3e38), (4.1, 0.1), (8.0, 0.1)):
        for fmt in (0, 1, 2):
            data = ring(k, scale)
            events.append((0.0, ["/b_alloc", b, len(data), 1]))
            events += [(0.0, m) for m in scnrt.set_buffer(b, data)]
            events.append((0.0, ["/b_alloc", b + 10, 64, 1]))
            d.ugen("MSSShapeWriter", AR, writer_inputs(b, b + 10, fmt), 1)
            written.append(("shape Buffer: ring K %g at %g, format %d" % (k, scale, fmt), b + 10, 1))
            b += 1
    events.append((0.0, ["/d_recv", d.bytes()]))
    events.append((0.0, ["/s_new", "buffers", 1000, 0, 0]))
    end = 0.3
    for what, buf, channels in written:
        path = os.path.join(tmp, "buf%d.wav" % buf)
        events.append((end, ["/b_write", buf, path, "wav", "float"]))
    events.append((end + 0.01, ["/c_set", 0, 0]))
    score = os.path.join(tmp, "score.osc")
    scnrt.write_score(score, events)
    out = os.path.join(tmp, "out.wav")
    rc, log = scnrt.render(args.server, score, out, 1, BUILD)
    failures = []
    if rc != 0 or not os.path.exists(out):
        sys.stdout.write(log[-5000:])
        raise SystemExit("FAILED: %s exited %d (the server did not survive)" % (args.server, rc))
    wav = read_wav(out)
    frames = int(0.25 * RATE)
    sine_err = max(abs(wav[0][n] - math.sin(2 * math.pi * 440 * n / RATE)) for n in range(frames))
    if sine_err > 1e-3:
        failures.append("the sine on channel 0 is not a sine (error %g)" % sine_err)
    for what, buf, channels in written:
        path = os.path.join(tmp, "buf%d.wav" % buf)
        if not os.path.exists(path):
            failures.append("%s: not written" % what)
            continue
        data = read_wav(path)
        bad = sum(1 for ch in data for x in ch if not math.isfinite(x))
        if bad:
            failures.append("%s: %d of %d values not finite" % (what, bad, sum(len(ch) for ch in data)))
        elif "RMS" in what and max(data[1]) < 1e19:
            failures.append("%s: the RMS channel peaks at %g, not above 1e19" % (what, max(data[1])))
    if failures:
        sys.stdout.write(log[-3000:])
        for f in failures:
            print("FAILED:", f)
        raise SystemExit(1)
    print("%s: %d Buffers written at extreme values, read back, every value finite; the sine beside them exact"
          % (args.server, len(written)))


if __name__ == "__main__":
    main()
