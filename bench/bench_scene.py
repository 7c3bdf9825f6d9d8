#!/usr/bin/env python3
"""Reduction by the scene (issue 18, item 3): builds bench/mss_scene_driver.cpp and prints
the table of bench/REPORT_scene.md (modes kept, predicted and measured error, cost against
the full network and the full modes) for the three scenes, at four maxError values.
   python3 bench/bench_scene.py [--seconds 2] [--out bench/out/scene]
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=2.0)
    ap.add_argument("--out", default=os.path.join(HERE, "out", "scene"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    exe = os.path.join(args.out, "mss_scene_driver")
    subprocess.run([os.environ.get("CXX", "g++"), "-O3", "-DNDEBUG", "-std=c++17", "-ffp-contract=off",
                    "-fno-math-errno", "-Wno-psabi", "-I", os.path.join(REPO, "plugins", "engine"),
                    "-I", os.path.join(REPO, "tests", "engine"), "-isystem", "/usr/include/eigen3",
                    os.path.join(HERE, "mss_scene_driver.cpp"), "-o", exe, "-lgtest", "-pthread"], check=True)
    out = subprocess.run([exe, str(args.seconds)], check=True, capture_output=True, text=True).stdout
    rows = [json.loads(l) for l in out.splitlines() if l.startswith("{")]
    lines = ["| scene | maxError | modes (all / after minDb / kept) | predicted error | measured error "
             "| ns: network | ns: all modes | ns: kept modes | kept / network |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| %s | %g | %d / %d / %d | %.3g | %.3g | %.0f | %.0f | %.0f | %.2f |" % (
            r["scene"], r["maxError"], r["modesTotal"], r["modesFull"], r["modesKept"], r["predictedError"],
            r["measuredError"], r["nsNetwork"], r["nsModalFull"], r["nsModalReduced"],
            r["nsModalReduced"] / r["nsNetwork"]))
    table = "\n".join(lines) + "\n"
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump(dict(seconds=args.seconds, rows=rows), f, indent=1)
    print(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
