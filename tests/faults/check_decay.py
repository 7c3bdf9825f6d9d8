#!/usr/bin/env python3
"""Long NRT runs of near-silent decays (tests/faults/decay_score.scd writes the score):
plucked, damped networks, one per integrator and state precision, an MSSString and an
MSSModal, left to decay for SECONDS (default 60) on scsynth or supernova. Checks, per
channel: it sounds at first (peak of the first second > 1e-3); it decays to near silence
(peak of the last 10 s below 1e-6 of the first second's); no sample is ever non-finite;
no sample is subnormal (0 < |x| < 2^-126: the float states pass through that range
after about 30 s, where a CPU without flush-to-zero slows down many times; the server
sets FTZ/DAZ, and what leaves the UGens must not be subnormal either).
That a decayed model then costs no more CPU than a moving one is measured by
bench/bench_decay.py in both servers (bench/REPORT_decay.md) and by
bench/bench_accuracy.py for the engine alone, with and without FTZ/DAZ
(bench/REPORT_accuracy.md, "decayed vs moving").
usage: check_decay.py [--server scsynth|supernova] [--seconds S]
"""
import argparse
import array
import os
import struct
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from check_faults import RATE, SOURCE, render, run  # noqa: E402


def read_raw(path):
    """Float32 WAV -> (channels, the data as array('f') and as array('I'), interleaved)."""
    data = open(path, "rb").read()
    pos, channels = 12, None
    while pos < len(data):
        tag, size = data[pos:pos + 4], struct.unpack("<I", data[pos + 4:pos + 8])[0]
        if tag == b"fmt ":
            channels = struct.unpack("<H", data[pos + 10:pos + 12])[0]
        elif tag == b"data":
            body = data[pos + 8:pos + 8 + size]
            return channels, array.array("f", body), array.array("I", body)
        pos += 8 + size + (size & 1)
    raise SystemExit("%s has no data chunk" % path)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--server", default=os.environ.get("MSS_SERVER", "scsynth"))
    parser.add_argument("--seconds", type=float, default=60.0)
    args = parser.parse_args()
    tmp = tempfile.mkdtemp(prefix="mss-decay-")
    made = run([os.path.join(SOURCE, "scripts", "sclang-run"), os.path.join(HERE, "decay_score.scd"), tmp,
                str(args.seconds)])
    if "score written" not in made.stdout:
        sys.stdout.write(made.stdout[-4000:])
        raise SystemExit("FAILED: decay_score.scd wrote no score")
    names = open(os.path.join(tmp, "channels.txt")).read().split("\n")[:-1]
    wav = os.path.join(tmp, "decay.wav")
    render(args.server, os.path.join(tmp, "decay.osc"), wav, channels=len(names))
    channels, values, bits = read_raw(wav)
    os.remove(wav)
    frames = len(values) // channels
    if channels != len(names) or frames < int(args.seconds * RATE) - 64:
        raise SystemExit("FAILED: %d channels of %d frames, not %d of %g s" % (channels, frames, len(names),
                                                                                 args.seconds))
    failures = []
    second, tail = RATE, int(10 * RATE)
    for c, name in enumerate(names):
        ch_bits = bits[c::channels]
        nonfinite = sum(1 for u in ch_bits if u & 0x7f800000 == 0x7f800000)
        subnormal = sum(1 for u in ch_bits if u & 0x7f800000 == 0 and u & 0x7fffff)
        ch = values[c::channels]
        first = max(map(abs, ch[:second]))
        last = max(map(abs, ch[frames - tail:frames])) if nonfinite == 0 else float("nan")
        print("%-24s peak first second %.3g, last 10 s %.3g; %d non-finite, %d subnormal samples"
              % (name, first, last, nonfinite, subnormal))
        if nonfinite:
            failures.append("%s: %d non-finite samples" % (name, nonfinite))
        if subnormal:
            failures.append("%s: %d subnormal samples" % (name, subnormal))
        if not first > 1e-3:
            failures.append("%s: silent from the start (peak %g)" % (name, first))
        elif not last < 1e-6 * first:
            failures.append("%s: not decayed (last 10 s peak %g, first second %g)" % (name, last, first))
    if failures:
        for f in failures:
            print("FAILED:", f)
        raise SystemExit(1)
    print("%s: %d decays of %g s, every sample finite and normal (or 0)" % (args.server, len(names), args.seconds))


if __name__ == "__main__":
    main()
