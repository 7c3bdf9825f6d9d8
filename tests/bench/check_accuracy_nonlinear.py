#!/usr/bin/env python3
"""Smoke test of the measured error of bench/REPORT_plan.md's nonlinear scene
(bench/mss_accuracy_driver.cpp, scene nlprestressed: string32 plus cubic NLlinks, K 2,
between every other pair, pre-stressed so that each NLlink rests deformed by 0.2).

Builds the driver and checks, for pmpd and Verlet at a few sub-steps:
- the driver's converged reference (double Forest-Ruth x32) is converged: within 0.01
  cents of x64 on every measured mode;
- the measured largest mode error (each mode's frequency from the nonlinear run, projected
  on the linearisation's shapes, against the reference) agrees within 0.1 cents with the
  closed form for the linearisation: the tangent stiffness's eigenvalues mu (found here by
  Jacobi rotations, not by the driver's Eigen), and the discrete frequency of pmpd's and
  Verlet's n sub-steps of h = 1/n, n * acos(1 - h^2 mu / 2) rad per step (both schemes
  share it), against sqrt(mu).

tests/bench/check_accuracy_nonlinear.py [REPO]
"""
import json
import math
import os
import subprocess
import sys
import tempfile

REPO = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def eigenvalues(a):
    """Symmetric Jacobi rotations (cyclic), sorted ascending."""
    n = len(a)
    a = [row[:] for row in a]
    for _ in range(100):
        off = sum(a[i][j] ** 2 for i in range(n) for j in range(n) if i != j)
        if off < 1e-26:
            break
        for p in range(n):
            for q in range(p + 1, n):
                if abs(a[p][q]) < 1e-300:
                    continue
                theta = (a[q][q] - a[p][p]) / (2 * a[p][q])
                t = (1 if theta >= 0 else -1) / (abs(theta) + math.sqrt(theta * theta + 1))
                c = 1 / math.sqrt(t * t + 1)
                s = t * c
                for k in range(n):
                    akp, akq = a[k][p], a[k][q]
                    a[k][p], a[k][q] = c * akp - s * akq, s * akp + c * akq
                for k in range(n):
                    apk, aqk = a[p][k], a[q][k]
                    a[p][k], a[q][k] = c * apk - s * aqk, s * apk + c * aqk
    return sorted(a[i][i] for i in range(n))


def tangent(n=32, K=0.25, nlK=2.0, C=0.2):
    # mobile masses 0..n-1, both ends fixed; links i-(i+1); NLlinks i-(i+2), i even, of slope 3 nlK C^2
    m = [[0.0] * n for _ in range(n)]

    def stamp(a, b, k):
        for i in (a, b):
            if 0 <= i < n:
                m[i][i] += k
        if 0 <= a < n and 0 <= b < n:
            m[a][b] -= k
            m[b][a] -= k
    for i in range(-1, n):
        stamp(i, i + 1, K)
    for i in range(0, n - 2, 2):
        stamp(i, i + 2, 3 * nlK * C * C)
    return m


def main():
    mus = eigenvalues(tangent())
    measured = [0, 1, 2, 4, 7, 15, 23, 31]  # modes 1, 2, 3, 5, 8, N/2, 3N/4, N (the driver's string list)
    with tempfile.TemporaryDirectory() as tmp:
        exe = os.path.join(tmp, "mss_accuracy_driver")
        subprocess.run([os.environ.get("CXX", "g++"), "-O2", "-DNDEBUG", "-std=c++17", "-ffp-contract=off",
                        "-fno-math-errno", "-Wno-psabi", "-I", os.path.join(REPO, "plugins", "engine"),
                        "-isystem", "/usr/include/eigen3", os.path.join(REPO, "bench", "mss_accuracy_driver.cpp"),
                        "-o", exe], check=True)
        failures = 0
        for scheme, n, bits in (("pmpd", 2, 32), ("pmpd", 4, 64), ("verlet", 8, 32)):
            out = subprocess.run([exe, "nlprestressed", scheme, str(n), str(bits), "0.1"], check=True,
                                 capture_output=True, text=True).stdout.strip().splitlines()[-1]
            r = json.loads(out.replace("-nan", "NaN").replace("nan", "NaN"))
            h = 1.0 / n
            predicted = max((1200 * math.log2(n * math.acos(1 - h * h * mus[j] / 2) / math.sqrt(mus[j]))
                             for j in measured), key=abs)
            ok = (r["stable"] and abs(r["ref_converged"]) < 0.01 and abs(r["cents_max"] - predicted) < 0.1)
            print("%s x%d %d-bit: measured %.4f cents, closed form %.4f; reference converged to %.2g cents, "
                  "%.3g cents from the linearisation: %s" % (scheme, n, bits, r["cents_max"], predicted,
                                                             r["ref_converged"], r["ref_vs_linear"],
                                                             "ok" if ok else "FAIL"))
            failures += not ok
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
