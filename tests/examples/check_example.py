#!/usr/bin/env python3
"""Renders one example offline (scripts/render-example) and checks the result is a real
sound: finite everywhere, not silent, and not clipping far beyond full scale. An example
that draws (its code writes PNGs: writePNG, writeFrames, plotPNG) puts its pictures
next to the rendered sound (MSSRender.outputPath's folder); there must be at least one,
and none may be blank (luminance variance, as the MSSView tests measure it).
usage: check_example.py EXAMPLE.scd"""
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
from pngio import luminance_variance, read_png  # noqa: E402
from wavio import read_wav  # noqa: E402

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def main():
    example = os.path.abspath(sys.argv[1])
    out = os.path.join(tempfile.mkdtemp(prefix="mss-example-"), "out.wav")
    result = subprocess.run([os.path.join(SOURCE, "scripts", "render-example"), example, out],
                            capture_output=True, text=True)
    if result.returncode != 0 or not os.path.exists(out):
        sys.stdout.write(result.stdout[-4000:])
        raise SystemExit("FAILED: %s did not render" % example)
    channels = read_wav(out)
    for c, samples in enumerate(channels):
        if any(x != x or abs(x) == float("inf") for x in samples):
            raise SystemExit("FAILED: channel %d has non-finite samples" % c)
        peak = max(abs(x) for x in samples)
        if peak < 1e-4:
            raise SystemExit("FAILED: channel %d is silent (peak %g)" % (c, peak))
        if peak > 4:
            raise SystemExit("FAILED: channel %d peaks at %g: far too loud" % (c, peak))
        print("channel %d: %d frames, peak %.3f" % (c, len(samples), peak))
    check_pictures(example, os.path.dirname(out))


DRAWS = ("writePNG", "writeFrames", "plotPNG")


def check_pictures(example, folder):
    with open(example) as f:
        draws = any(word in f.read() for word in DRAWS)
    pngs = sorted(os.path.join(d, n) for d, _, names in os.walk(folder) for n in names if n.endswith(".png"))
    if draws and not pngs:
        raise SystemExit("FAILED: %s draws, but wrote no PNG next to the sound" % example)
    for path in pngs:
        width, height, rows = read_png(path)
        var = luminance_variance(rows)
        if var < 1e-4:
            raise SystemExit("FAILED: %s is blank (luminance variance %g)" % (path, var))
        print("%s: %d x %d, luminance variance %.4f" % (os.path.relpath(path, folder), width, height, var))


if __name__ == "__main__":
    main()
