#!/usr/bin/env python3
"""bin/mss-pmpd takes messages as pmpd users write them (issue 17 item 4):

  - pmpd's control forms with a symbol Id (mass Id mobile M X.., link Id m1 m2 K D, ends
    given by Id) and group names where a message addresses elements, rendered and checked
    against analytic values: a released 1D oscillator (docs/pmpd-scenarios.md §S1: sample n
    is cos(w (n + 1) + w / 2) / cos(w / 2), cos w = 1 - K / 2M) and a free 2D mass pushed
    once by a one-shot iCircle (x_n = x0 - K (n + 1));
  - a symbol where a number belongs fails (exit status not 0) with a message naming the
    message, the argument and the value (pmpd would read 0: `mass corde 1 50 0` used to
    give a fixed mass and exit status 0).
usage: check_strict.py   (MSS_BUILD_DIR: the CMake build folder)
"""
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tools"))
from wavio import read_wav  # noqa: E402

SOURCE = os.path.dirname(os.path.dirname(HERE))
TMP = tempfile.mkdtemp(prefix="mss-pmpd-strict-")
failures = []


def render(name, scene):
    path = os.path.join(TMP, name + ".json")
    json.dump(scene, open(path, "w"))
    out = os.path.join(TMP, name + ".wav")
    r = subprocess.run([os.path.join(SOURCE, "bin", "mss-pmpd"), path, out], capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr, out


def expect_render(name, scene, expected, tolerance):
    rc, log, out = render(name, scene)
    if rc != 0:
        failures.append("%s: exit %d\n%s" % (name, rc, log[-2000:]))
        return
    got = read_wav(out)[0]
    worst = max(abs(g - e) for g, e in zip(got, expected))
    print("%s: max error %.3g over %d samples" % (name, worst, len(expected)))
    if worst > tolerance:
        failures.append("%s: max error %.3g > %g" % (name, worst, tolerance))


def expect_refusal(name, messages, words, dim=1):
    rc, log, _ = render(name, {"dim": dim, "samples": 64, "messages": messages})
    line = next((l for l in log.splitlines() if l.startswith("mss-pmpd:")), "")
    print("%s: exit %d: %s" % (name, rc, line))
    if rc == 0:
        failures.append("%s: exit status 0 for a bad message" % name)
    missing = [w for w in words if w not in line]
    if missing:
        failures.append("%s: the message lacks %s: %r" % (name, missing, line))


def main():
    n = 400
    k = 0.1
    w = math.acos(1 - k / 2)
    oscillator = [math.cos(w * (i + 1) + w / 2) / math.cos(w / 2) for i in range(n)]
    expect_render("ids_1d", {
        "dim": 1, "samples": n, "outlets": 1,
        "messages": [["mass", "fix", 0, 1, 0], ["mass", "corde", 1, 1, 1],
                     ["link", "ressort", "corde", "fix", k, 0],
                     ["setXL", "ressort", 0], ["outPos", 0, 1, 1]]}, oscillator, 2e-5)
    push = 0.25
    expect_render("ids_2d_icircle", {
        "dim": 2, "samples": 40, "outlets": 1,
        "messages": [["mass", "ball", 1, 1, 3, 0], ["mass", "ball", 0, 1, 0, 5],
                     ["iCircle", "ball", 0, 0, 1, push],
                     ["pmpdLink", 0, 1, 0], ["setEnd2", 0, 1], ["setEnd", 0, 1, 0], ["setXLCurrent", 0, 1],
                     ["outPosX", 0, 0, 1]]},
        [3 - push * (i + 1) for i in range(40)], 1e-5)
    expect_refusal("symbol_position", [["mass", 1, "corde", 0]], ["mass", "argument 2", "(X)", "corde"])
    expect_refusal("symbol_mass", [["mass", "corde", 1, "cinquante", 0]], ["mass", "argument 3", "(M)", "cinquante"])
    expect_refusal("symbol_gain", [["mass", 1, 0], ["outPos", 0, 0, "un"]], ["outPos", "argument 3", "(gain)", "un"])
    expect_refusal("unknown_group", [["mass", 1, 0], ["setM", "personne", 1]], ["setM", "personne"])
    expect_refusal("symbol_k", [["mass", 1, 0], ["mass", 1, 1], ["link", 0, 1, "raide", 0]],
                   ["link", "argument 3", "(K)", "raide"])
    if failures:
        raise SystemExit("FAILED:\n" + "\n".join(failures))
    print("all passed")


if __name__ == "__main__":
    main()
