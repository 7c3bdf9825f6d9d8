#!/usr/bin/env python3
"""The guides' pictures are current: runs the scripts that make them (scripts/make-*-pictures.scd,
MSS renders drawn by the library) into a temporary folder and compares every picture with
the one committed in HelpSource/Guides/images: the same size, not blank, and the same
picture (mean luminance difference under 1 %, which leaves room for font rendering).
usage: check_pictures.py"""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(SOURCE, "tests", "tools"))
from pngio import luminance_variance, read_png  # noqa: E402

SCRIPTS = {"make-motion-pictures.scd": ["mss_guide-motion.png", "mss_guide-instability.png"],
           "make-data-pictures.scd": ["mss_guide-voices.png", "mss_guide-view.png"],
           # the emergence instrument (examples/emergence.scd); the script also checks the
           # three arrangements are drawn and differ
           "make-emergence-pictures.scd": ["mss_emergence-%d.png" % k for k in (1, 2, 3)]}


def main():
    out = tempfile.mkdtemp(prefix="mss-pictures-")
    failed = 0
    for script, pictures in SCRIPTS.items():
        r = subprocess.run([os.path.join(SOURCE, "scripts", "sclang-run"), os.path.join(SOURCE, "scripts", script), out],
                           capture_output=True, text=True)
        for name in pictures:
            made, kept = os.path.join(out, name), os.path.join(SOURCE, "HelpSource", "Guides", "images", name)
            if not os.path.exists(made):
                sys.stdout.write(r.stdout[-3000:])
                print("FAILED: %s did not make %s" % (script, name))
                failed += 1
                continue
            w1, h1, a = read_png(made)
            w2, h2, b = read_png(kept)
            var = luminance_variance(a)
            diff = (sum(abs(x - y) for ra, rb in zip(a, b) for x, y in zip(ra, rb)) / (w1 * h1)
                    if (w1, h1) == (w2, h2) else float("inf"))
            ok = (w1, h1) == (w2, h2) and var > 1e-4 and diff < 0.01
            failed += not ok
            print("%s %s: %d x %d (committed %d x %d), luminance variance %.4f, mean difference %.5f"
                  % ("ok" if ok else "FAILED:", name, w1, h1, w2, h2, var, diff))
    if failed:
        raise SystemExit("%d picture(s) not current: run the scripts (see their headers) and commit the PNGs" % failed)


if __name__ == "__main__":
    main()
