#!/usr/bin/env python3
"""Conformance check of one scene: renders it with MSS (bin/mss-pmpd, scsynth NRT) and
compares it with a reference we did not write:

  "reference": "pd"      the same scene rendered by Pd's pmpd~ (tests/pd/pmpd_render.py),
                         max abs difference <= 1e-5 of the reference's peak
  "reference": "expect"  the first samples listed in the scene (docs/pmpd-scenarios.md)

A scene may ask for a generated input: "input_gen": [kind, seed] (see tests/tools/mss_wavgen).
Both renders must also be free of NaN/Inf (mss_wavdiff checks).
usage: check_scene.py SCENE.json   (MSS_BUILD_DIR: the CMake build folder)
"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
from wavio import read_wav  # noqa: E402

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("MSS_BUILD_DIR", os.path.join(SOURCE, "build"))


def run(cmd):
    result = subprocess.run(cmd, capture_output=True, text=True)
    if result.returncode != 0:
        sys.stdout.write(result.stdout[-4000:])
        sys.stderr.write(result.stderr[-4000:])
        raise SystemExit("FAILED: %s (exit %d)" % (" ".join(cmd), result.returncode))
    return result.stdout


def main():
    scene_path = os.path.abspath(sys.argv[1])
    scene = json.load(open(scene_path))
    tmp = tempfile.mkdtemp(prefix="mss-conformance-")
    if "input_gen" in scene:
        kind, seed = scene["input_gen"]
        wav = os.path.join(tmp, "input.wav")
        run([os.path.join(BUILD, "tests", "mss_wavgen"), wav, kind, str(scene["samples"]),
             str(scene["rate"]), str(seed), str(scene["inlets"])])
        scene["input"] = wav
        scene_path = os.path.join(tmp, "scene.json")
        json.dump(scene, open(scene_path, "w"))

    mss_out = os.path.join(tmp, "mss.wav")
    run([os.path.join(SOURCE, "bin", "mss-pmpd"), scene_path, mss_out])
    print(scene.get("note", ""))

    if scene.get("reference", "pd") == "pd":
        pd_out = os.path.join(tmp, "pd.wav")
        run([sys.executable, os.path.join(SOURCE, "tests", "pd", "pmpd_render.py"), scene_path, pd_out])
        print(run([os.path.join(BUILD, "tests", "mss_wavdiff"), mss_out, pd_out, "--rel", "1e-5"]))
        return

    expect = scene["expect"]
    got = read_wav(mss_out)
    worst = 0.0
    for outlet, values in enumerate(expect["outlets"]):
        for n, v in enumerate(values):
            worst = max(worst, abs(got[outlet][n] - v))
            if abs(got[outlet][n] - v) > expect["tolerance"]:
                raise SystemExit("FAILED: outlet %d sample %d is %.9g, expected %.9g (tolerance %g)"
                                 % (outlet, n, got[outlet][n], v, expect["tolerance"]))
    for channel in got:
        if any(x != x or abs(x) == float("inf") for x in channel):
            raise SystemExit("FAILED: non-finite sample in the MSS render")
    print("matches the expected values within %g (max error %.3g)" % (expect["tolerance"], worst))


if __name__ == "__main__":
    main()
