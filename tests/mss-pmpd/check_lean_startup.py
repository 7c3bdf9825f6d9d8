#!/usr/bin/env python3
"""bin/mss-pmpd's lean sclang start-up (scripts/sclang-run, MSS_SCLANG_LEAN): with it sclang
builds one channel's system SynthDefs instead of sixteen, and the render is the same.

  - MSS_SCLANG_LEAN=1 gives SystemSynthDefs.numChannels 1 when the script starts, unset 16
    (SuperCollider's default: the lean class must not reach other sclang runs);
  - a released 1D oscillator (docs/pmpd-scenarios.md S1) renders the same samples with the
    lean and the stock start-up (MSS_SCLANG_LEAN=0), and matches its closed form.
usage: check_lean_startup.py   (MSS_BUILD_DIR: the CMake build folder)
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
TMP = tempfile.mkdtemp(prefix="mss-pmpd-lean-")
failures = []


def env_with(lean):
    env = dict(os.environ)
    env.pop("MSS_SCLANG_LEAN", None)
    if lean is not None:
        env["MSS_SCLANG_LEAN"] = lean
    return env


probe = os.path.join(TMP, "probe.scd")
with open(probe, "w") as f:
    f.write('("CHANNELS %".format(SystemSynthDefs.numChannels).postln; 0.exit;)\n')
for lean, want in (("1", 1), (None, 16)):
    r = subprocess.run([os.path.join(SOURCE, "scripts", "sclang-run"), probe], capture_output=True, text=True,
                       env=env_with(lean))
    got = [l.split()[1] for l in r.stdout.splitlines() if l.startswith("CHANNELS ")]
    print("MSS_SCLANG_LEAN=%s: SystemSynthDefs.numChannels %s" % (lean, got))
    if got != [str(want)]:
        failures.append("MSS_SCLANG_LEAN=%s: numChannels %s, expected %d\n%s" % (lean, got, want, r.stdout[-2000:]))

# S1: mass 1 (M = 1) on a spring K to a fixed mass, released from x = 1
K, n = 0.01, 4800
scene = {"dim": 1, "samples": n, "rate": 48000, "inlets": 0, "outlets": 1,
         "messages": [["mass", 0, 0], ["mass", 1, 1], ["link", 0, 1, K, 0], ["outPos", 0, 1, 1]]}
path = os.path.join(TMP, "s1.json")
json.dump(scene, open(path, "w"))
renders = {}
for lean in ("1", "0"):
    out = os.path.join(TMP, "s1_%s.wav" % lean)
    r = subprocess.run([os.path.join(SOURCE, "bin", "mss-pmpd"), path, out], capture_output=True, text=True,
                       env=env_with(lean))
    if r.returncode != 0:
        failures.append("MSS_SCLANG_LEAN=%s: exit %d\n%s" % (lean, r.returncode, (r.stdout + r.stderr)[-2000:]))
        continue
    renders[lean] = read_wav(out)[0]
if len(renders) == 2:
    same = renders["1"] == renders["0"]
    print("lean and stock start-up: %s" % ("identical samples" if same else "DIFFERENT samples"))
    if not same:
        failures.append("the lean start-up changed the render")
    w = math.acos(1 - K / 2)
    worst = max(abs(g - math.cos(w * (i + 1) + w / 2) / math.cos(w / 2)) for i, g in enumerate(renders["1"]))
    print("S1 closed form: max error %.3g over %d samples" % (worst, n))
    if worst > 1e-3:
        failures.append("S1: max error %.3g" % worst)

if failures:
    print("FAIL:\n" + "\n".join(failures))
    sys.exit(1)
print("ok")
