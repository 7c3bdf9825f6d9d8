#!/usr/bin/env python3
"""The planner's cost model (MSSPlan, classes/MSSPlan.sc), calibrated on this machine.

bench/bench_plan_cost.py [--seconds 1] [--write] [--out bench/out/plan_cost]

Runs the engine's stepping (bench/mss_accuracy_driver.cpp: mss::Network, the code MSS1D
runs) for the scenes string32, string256, membrane (12 x 12) and nonlinear (string32 + 15
NLlinks), every integrator x precision at 1 and 2 sub-steps, and MSSModal's synthesis
(bench/mss_modal_cost_driver.cpp) for a few mode / port counts, then fits by least
squares, per integrator and precision,
    ns per sample = a + substeps (b (masses + links) + e nlLinks)      (one loop)
(pmpd at one sub-step runs its own, faster path, fitted apart: key pmpd32_1), for
MSSModal  ns per sample = a + modes (b + c inlets + d outlets), and for the MSSString
kernel (bench/mss_regular_driver.cpp, its fastest instruction set, Hz mode)
ns per sample per loop = a + b masses.
Each point is the best of --repeat runs (a shared machine: the least disturbed).
--write: writes classes/generated/MSSCostModel.sc (the class MSSPlan reads); otherwise
prints it. The fit's worst relative residual is printed and written into the class.
"""
import argparse
import json
import os
import subprocess
import sys
import time


HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
SCHEMES = ["pmpd", "verlet", "forestRuth", "implicit"]
# scene: (mobile masses, links, nlLinks)
SCENES = {"string32": (32, 33, 0), "string256": (256, 257, 0), "membrane": (144, 312, 0), "nonlinear": (32, 33, 15)}
MODAL = [(16, 1, 1), (64, 1, 1), (256, 1, 1), (256, 4, 1), (256, 1, 4), (1024, 1, 1)]
# C of the rounding drift C eps sqrt(sub-steps): from bench/REPORT_accuracy.md's 60 s float
# drifts where rounding dominates (the double figure under a tenth of the float one); see fit_drift
DRIFT_ROWS_60S = [  # scene, scheme, sub-steps, float drift, double drift
    ("string32", "verlet", 4, 6.8e-05, 2.2e-07), ("string32", "forestRuth", 1, 5.0e-05, 6.1e-07),
    ("string32", "forestRuth", 4, 5.1e-05, 6.8e-10), ("string32", "implicit", 1, 4.1e-05, 6.0e-14),
    ("string32", "implicit", 4, 2.3e-05, 5.8e-15), ("string256", "verlet", 1, 5.5e-06, 2.2e-07),
    ("string256", "verlet", 4, 5.5e-05, 3.3e-07), ("string256", "forestRuth", 1, 5.7e-05, 1.9e-07),
    ("string256", "forestRuth", 4, 2.2e-04, 8.1e-11), ("string256", "implicit", 1, 8.8e-06, 3.3e-14),
    ("string256", "implicit", 4, 1.2e-05, 1.1e-13), ("membrane", "forestRuth", 4, 1.3e-05, 4.3e-09),
    ("membrane", "implicit", 1, 1.8e-05, 3.6e-15), ("membrane", "implicit", 4, 6.0e-06, 1.9e-15),
    ("string32", "verlet", 1, 1.1e-05, 1.8e-06), ("membrane", "verlet", 4, 1.7e-05, 9.2e-07),
]


def build(out, source, name):
    exe = os.path.join(out, name)
    subprocess.run([os.environ.get("CXX", "g++"), "-O3", "-DNDEBUG", "-std=c++17", "-ffp-contract=off",
                    "-fno-math-errno", "-Wno-psabi", "-I", os.path.join(REPO, "plugins", "engine"),
                    "-isystem", "/usr/include/eigen3", os.path.join(HERE, source), "-o", exe], check=True)
    return exe


def best_of(cmd, repeat):
    ns = []
    for _ in range(repeat):
        out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.strip().splitlines()[-1]
        out = out.replace("-nan", "NaN").replace("nan", "NaN").replace("-inf", "-Infinity").replace(" inf", " Infinity")
        ns.append(json.loads(out)["ns"])
    return min(ns)


def lstsq_rel(A, y):
    """Least squares of A c = y with every row weighed by 1 / y (relative residuals),
    coefficients kept >= 0 (a negative one is dropped and the rest fitted again); no numpy."""
    k = len(A[0])
    active = list(range(k))
    while True:
        rows = [[a[j] / v for j in active] for a, v in zip(A, y)]
        rhs = [1.0 for _ in y]
        n = len(active)
        M = [[sum(r[i] * r[j] for r in rows) for j in range(n)] + [sum(r[i] * b for r, b in zip(rows, rhs))]
             for i in range(n)]
        for i in range(n):  # Gauss-Jordan with partial pivoting
            p = max(range(i, n), key=lambda r: abs(M[r][i]))
            M[i], M[p] = M[p], M[i]
            if abs(M[i][i]) < 1e-300:
                M[i][i] = 1e-300
            for r in range(n):
                if r != i:
                    f = M[r][i] / M[i][i]
                    M[r] = [x - f * z for x, z in zip(M[r], M[i])]
        sol = [M[i][n] / M[i][i] for i in range(n)]
        if all(v >= 0 for v in sol) or n == 1:
            c = [0.0] * k
            for j, v in zip(active, sol):
                c[j] = max(v, 0.0)
            worst = max(abs(sum(cj * aj for cj, aj in zip(c, a)) - v) / v for a, v in zip(A, y))
            return c, worst
        active = [j for j, v in zip(active, sol) if v >= 0] or active[:1]


def fit_drift():
    eps = 2.0 ** -24
    ratios = [f / (eps * (60 * 48000 * n) ** 0.5) for _, _, n, f, _ in DRIFT_ROWS_60S]
    return max(ratios), min(ratios)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=1.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--write", action="store_true")
    ap.add_argument("--out", default=os.path.join(HERE, "out", "plan_cost"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    net = build(args.out, "mss_accuracy_driver.cpp", "mss_accuracy_driver")
    modal = build(args.out, "mss_modal_cost_driver.cpp", "mss_modal_cost_driver")
    rows, coeffs, worst = [], {}, 0.0
    for scheme in SCHEMES:
        for bits in (32, 64):
            fits = {"": ([], [])}
            if scheme == "pmpd":
                fits["_1"] = ([], [])
            for scene, (m, l, nl) in SCENES.items():
                for n in ((1, 2, 4) if scheme == "pmpd" else (1, 2)):
                    ns = best_of([net, scene, scheme, str(n), str(bits), str(args.seconds)], args.repeat)
                    rows.append(dict(scheme=scheme, bits=bits, scene=scene, substeps=n, ns=ns))
                    print("%s %d-bit %s x%d: %.0f ns" % (scheme, bits, scene, n, ns), file=sys.stderr)
                    A, y = fits["_1" if scheme == "pmpd" and n == 1 else ""]
                    A.append([1.0, n * (m + l), n * nl])
                    y.append(ns)
            for suffix, (A, y) in fits.items():
                c, res = lstsq_rel(A, y)
                worst = max(worst, res)
                coeffs["%s%d%s" % (scheme, bits, suffix)] = [c[0], c[1], c[1], c[2]]
    A, y = [], []
    for modes, ins, outs in MODAL:
        ns = best_of([modal, str(modes), str(ins), str(outs), str(args.seconds)], args.repeat)
        rows.append(dict(modal=True, modes=modes, inlets=ins, outlets=outs, ns=ns))
        print("modal %d modes %d in %d out: %.0f ns" % (modes, ins, outs, ns), file=sys.stderr)
        A.append([1.0, modes, modes * ins, modes * outs])
        y.append(ns)
    mc, modal_worst = lstsq_rel(A, y)
    drift_hi, drift_lo = fit_drift()
    # the MSSString kernel: ns per sample of one loop, a + b masses
    reg = build(args.out, "mss_regular_driver.cpp", "mss_regular_driver")
    A, y = [], []
    for n in (32, 128, 512):
        out = subprocess.run([reg, "string", str(n), "48000", str(max(3, args.repeat))], check=True,
                             capture_output=True, text=True).stdout
        per = min(float(line.split()[2]) for line in out.splitlines() if line.startswith("regular-hz-"))
        rows.append(dict(regular=True, masses=n, ns=per * n))
        print("MSSString kernel %d masses: %.0f ns" % (n, per * n), file=sys.stderr)
        A.append([1.0, n])
        y.append(per * n)
    rc, reg_worst = lstsq_rel(A, y)
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump(dict(rows=rows, network=coeffs, modal=mc, regular=rc, worst=worst, modal_worst=modal_worst), f, indent=1)
    fmt = lambda v: "[%s]" % ", ".join("%.4g" % x for x in v)
    machine = "%s, %s, %s" % (os.uname().nodename, os.uname().machine, time.strftime("%Y-%m-%d"))
    text = """// MSSCostModel: the planner's cost model (MSSPlan), ns per sample on the machine
// bench/bench_plan_cost.py ran on. GENERATED by bench/bench_plan_cost.py: do not edit,
// run it again (python3 bench/bench_plan_cost.py --write).
// network: per integrator and precision, [a, b, c, e]: ns = loops (a + substeps
// (b masses + c links + e nlLinks)), b = c (fitted on masses + links); pmpd32_1 and
// pmpd64_1: pmpd's own path at one sub-step; regular: [a, b], the MSSString / MSSMembrane
// kernel, ns = loops (a + b masses); modal: [a, b, c, d]: ns = a + modes (b + c inlets
// + d outlets); driftScale: C of the rounding drift C eps sqrt(sub-steps).
// Fit: worst relative residual %.2f (network), %.2f (modal), %.2f (regular); drift: measured / predicted
// %.2f to %.2f over bench/REPORT_accuracy.md's 60 s float rows where rounding dominates.

MSSCostModel {
	*network {
		^(%s)
	}
	*modal { ^%s }
	*regular { ^%s }
	*driftScale { ^%.3g }
	*machine { ^"%s" }
	*fitResidual { ^%.3g }
}
""" % (worst, modal_worst, reg_worst, drift_lo, drift_hi,
       ",\n\t\t\t".join("%s: %s" % (k, fmt(v)) for k, v in coeffs.items()), fmt(mc), fmt(rc), drift_hi, machine, worst)
    if args.write:
        with open(os.path.join(REPO, "classes", "generated", "MSSCostModel.sc"), "w") as f:
            f.write(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
