#!/usr/bin/env python3
"""The planner against brute force (issue 18, item 2, "Measured"): bench/REPORT_plan.md.

bench/bench_plan.py [--seconds 0.3] [--repeat 2] [--out bench/out/plan]

1. bench/bench_plan.scd (headless sclang, this checkout's classes) prints the planner's
   choice for each scene (string32, membrane, nonlinear) and request (loose 50 cents,
   medium 5, strict 0.5, over every mode; modal synthesis left out, at most 16
   sub-steps) and its prediction for every grid point (4 integrators x 1..16 sub-steps x
   float/double).
2. bench/mss_accuracy_driver.cpp runs every grid point of each scene: the measured mode
   errors (each mode's frequency from the simulation against the analytic
   eigenfrequencies; nonlinear: the driver's scene nlprestressed, the network pre-stressed,
   each mode's frequency, projected on the linearisation's mode shapes, against the same
   measurement on a converged run, double Forest-Ruth x32, checked against x64) and the
   measured cost (best of --repeat runs: the machine is shared).
3. For each request: the plan's measured error and cost, and the cheapest grid point
   whose measured error meets the request (brute force); target: the plan meets it and
   costs at most 1.25 x the brute-force cheapest. Writes results.json, results.md and
   front.png (python3-matplotlib, if installed).
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
SCENES = ["string32", "membrane", "nonlinear"]
# the driver's scene for each (nonlinear: pre-stressed, see mss_accuracy_driver.cpp's prestressed())
DRIVER_SCENE = {"string32": "string32", "membrane": "membrane", "nonlinear": "nlprestressed"}


def sclang_plans():
    env = dict(os.environ, MSS_SCLANG_TIMEOUT="300")
    out = subprocess.run([os.path.join(REPO, "scripts", "sclang-run"), os.path.join(HERE, "bench_plan.scd")],
                         capture_output=True, text=True, env=env).stdout
    plans, grid = [], []
    for line in out.splitlines():
        if line.startswith("PLAN "):
            plans.append(json.loads(line[5:]))
        elif line.startswith("GRID "):
            grid.append(json.loads(line[5:]))
    if not plans:
        sys.exit("bench_plan: no plans from sclang:\n" + out[-3000:])
    return plans, grid


def build(out):
    exe = os.path.join(out, "mss_accuracy_driver")
    subprocess.run([os.environ.get("CXX", "g++"), "-O3", "-DNDEBUG", "-std=c++17", "-ffp-contract=off",
                    "-fno-math-errno", "-Wno-psabi", "-I", os.path.join(REPO, "plugins", "engine"),
                    "-isystem", "/usr/include/eigen3", os.path.join(HERE, "mss_accuracy_driver.cpp"), "-o", exe],
                   check=True)
    return exe


def measure(exe, scene, scheme, n, bits, seconds, repeat):
    best = None
    for _ in range(repeat):
        out = subprocess.run([exe, DRIVER_SCENE[scene], scheme, str(n), str(bits), str(seconds)], check=True,
                             capture_output=True, text=True).stdout.strip().splitlines()[-1]
        out = out.replace("-nan", "NaN").replace("nan", "NaN").replace("-inf", "-Infinity").replace(" inf", " Infinity")
        r = json.loads(out)
        if best is None or r["ns"] < best["ns"]:
            best = r
    return best


def plot(rows, plans, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("bench_plan: no matplotlib, no plot", file=sys.stderr)
        return False
    scenes = SCENES
    fig, axes = plt.subplots(1, len(scenes), figsize=(5.5 * len(scenes), 4.8))
    marks = {"pmpd": "o", "verlet": "s", "forestRuth": "^", "implicit": "D"}
    for ax, scene in zip(axes, scenes):
        for scheme in marks:
            for bits, fill in ((32, "none"), (64, "full")):
                pts = [(r["ns"], abs(r["cents"])) for r in rows if r["scene"] == scene and r["integrator"] == scheme
                       and r["precision"] == bits and r["stable"] and r["cents"] is not None]
                if pts:
                    xs, ys = zip(*sorted(pts))
                    ax.plot(xs, ys, marker=marks[scheme], linestyle="-", fillstyle=fill, alpha=0.7,
                            label="%s %d-bit" % (scheme, bits))
        for p in plans:
            if p["scene"] == scene and p.get("measured"):
                m = p["measured"]
                ax.plot([m["ns"]], [abs(m["cents"])], marker="*", markersize=18, color="k", linestyle="none")
                ax.annotate("%s (%g c)" % (p["request"], p["cents"]), (m["ns"], abs(m["cents"])),
                            textcoords="offset points", xytext=(8, 6), fontsize=8)
                ax.axhline(p["cents"], color="grey", linewidth=0.6, linestyle=":")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title("%s: measured max mode error vs measured cost" % scene, fontsize=9)
        ax.set_xlabel("CPU ns per sample (measured)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("|max mode error| (cents, measured)")
    axes[0].legend(fontsize=6)
    fig.suptitle("MSS planner: its plans (stars) on the measured front (1..16 sub-steps); dotted: the requests")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    return True


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=0.3)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--out", default=os.path.join(HERE, "out", "plan"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    plans, grid = sclang_plans()
    exe = build(args.out)
    rows = []
    for g in grid:
        r = measure(exe, g["scene"], g["integrator"], g["substeps"], g["precision"], args.seconds, args.repeat)
        row = dict(g, ns=r["ns"], stable=bool(r["stable"]),
                   cents=r["cents_max"] if r["stable"] and r["cents_max"] == r["cents_max"] else None,
                   ref_converged=r.get("ref_converged"), ref_vs_linear=r.get("ref_vs_linear"))
        rows.append(row)
        print("%s %s x%d %d-bit: measured %s cents (predicted %s), %.0f ns (predicted %.0f)" % (
            g["scene"], g["integrator"], g["substeps"], g["precision"], row["cents"], g["predictedCents"], r["ns"],
            g["predictedNs"]), file=sys.stderr)
    lines = ["| scene | request | plan | predicted error (cents) | measured error (cents) | predicted ns | measured ns "
             "| brute-force cheapest (measured) | its ns | plan / cheapest |", "|---|---|---|---|---|---|---|---|---|---|"]
    for p in plans:
        mine = next(r for r in rows if r["scene"] == p["scene"] and r["integrator"] == p["integrator"]
                    and r["substeps"] == p["substeps"] and r["precision"] == p["precision"])
        p["measured"] = dict(ns=mine["ns"], cents=mine["cents"] if mine["cents"] is not None else float("nan"))
        ok = [r for r in rows if r["scene"] == p["scene"] and r["stable"] and r["cents"] is not None
              and abs(r["cents"]) <= p["cents"]]
        cheapest = min(ok, key=lambda r: r["ns"]) if ok else None
        p["cheapest"] = cheapest
        ratio = mine["ns"] / cheapest["ns"] if cheapest else float("nan")
        p["ratio"] = ratio
        lines.append("| %s | %s (%g cents) | %s x%d, %d-bit | %.3g | %s | %.0f | %.0f | %s | %s | %s |" % (
            p["scene"], p["request"], p["cents"], p["integrator"], p["substeps"], p["precision"], p["predictedCents"],
            "%.3g" % mine["cents"] if mine["cents"] is not None else "n/a", p["predictedNs"], mine["ns"],
            "%s x%d, %d-bit (%.3g cents)" % (cheapest["integrator"], cheapest["substeps"], cheapest["precision"],
                                              cheapest["cents"]) if cheapest else "n/a",
            "%.0f" % cheapest["ns"] if cheapest else "n/a", "%.2f" % ratio if cheapest else "n/a"))
    table = "\n".join(lines) + "\n"
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump(dict(seconds=args.seconds, plans=plans, rows=rows), f, indent=1)
    with open(os.path.join(args.out, "results.md"), "w") as f:
        f.write(table)
    plot(rows, plans, os.path.join(args.out, "front.png"))
    print(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
