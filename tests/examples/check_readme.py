#!/usr/bin/env python3
"""The README's quick start (its first supercollider code block) renders offline
(scripts/render-example: its MSSRender.play renders instead of playing) to a real sound
at a safe level: finite, not silent, every channel's peak below 0.5 (as SuperCollider's
help examples play), so a first try does not clip.
usage: check_readme.py"""
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
from wavio import read_wav  # noqa: E402

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MAX_PEAK = 0.5


def main():
    with open(os.path.join(SOURCE, "README.md")) as f:
        block = re.search(r"```supercollider\n(.*?)```", f.read(), re.S)
    if not block or "MSSRender.play" not in block.group(1):
        raise SystemExit("FAILED: README's first supercollider block is not a scene MSSRender.play plays")
    tmp = tempfile.mkdtemp(prefix="mss-readme-")
    scene, out = os.path.join(tmp, "quickstart.scd"), os.path.join(tmp, "quickstart.wav")
    with open(scene, "w") as f:
        f.write(block.group(1))
    result = subprocess.run([os.path.join(SOURCE, "scripts", "render-example"), scene, out],
                            capture_output=True, text=True)
    if result.returncode != 0 or not os.path.exists(out):
        sys.stdout.write(result.stdout[-4000:])
        raise SystemExit("FAILED: the quick start did not render")
    for c, samples in enumerate(read_wav(out)):
        if any(x != x or abs(x) == float("inf") for x in samples):
            raise SystemExit("FAILED: channel %d has non-finite samples" % c)
        peak = max(abs(x) for x in samples)
        print("channel %d: %d frames, peak %.3f" % (c, len(samples), peak))
        if peak < 1e-3:
            raise SystemExit("FAILED: channel %d is silent" % c)
        if peak >= MAX_PEAK:
            raise SystemExit("FAILED: channel %d peaks at %.3f, not below %g" % (c, peak, MAX_PEAK))


if __name__ == "__main__":
    main()
