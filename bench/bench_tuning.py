#!/usr/bin/env python3
"""Summary of a full tuning-grid run (bench/run_bench_tuning.sh): the log of
mss_engine_tests with MSS_TUNING_VERBOSE=1, one line per case, and GoogleTest's failures.
Prints Markdown: the cases, the failures, and the worst frequency and T60 errors, overall
and per structure, border and axis value."""
import re
import sys
from collections import defaultdict

LINE = re.compile(
    r"^(?P<kind>string|membrane) (?P<size>\d+x\d+) (?P<border>\S+), (?P<freq>\S+) Hz, T60 (?P<t60>\S+) s, "
    r"hfLoss (?P<hf>\S+), inharm (?P<inharm>\S+), loops (?P<loops>\d+): limit (?P<limit>\S+) Hz"
    r"(?P<rest>.*)$")
PLAYS = re.compile(r"plays (?P<plays>\S+) Hz \((?P<cents>\S+) cents, tolerance (?P<tol>\S+)\), T60 (?P<t60err>\S+) %, "
                   r"link share (?P<share>\S+), residual (?P<res>\S+), (?P<ms>\S+) ms")


def main(path):
    cases, overdamped, failures = [], 0, []
    for raw in open(path, errors="replace"):
        line = raw.rstrip("\n")
        if "Failure" in line or line.startswith("[  FAILED  ]"):
            failures.append(line)
        m = LINE.match(line)
        if not m:
            continue
        c = m.groupdict()
        if "overdamped" in c["rest"]:
            overdamped += 1
            continue
        p = PLAYS.search(c["rest"])
        if not p:
            continue
        c.update(p.groupdict())
        c["above"] = "asked above it" in c["rest"]
        for k in ("cents", "t60err", "share", "res", "ms", "tol", "limit", "plays"):
            c[k] = float(c[k])
        cases.append(c)
    n = len(cases) + overdamped
    print(f"# Tuning grid: {n} cases\n")
    strict = [c for c in cases if c["tol"] == 1.0]
    print(f"* measured (damped sinusoid fit): {len(cases)}; overdamped (limit 0 Hz, checked not to oscillate): "
          f"{overdamped}")
    print(f"* asked above the limit (must play the limit, Tuner::maxFreq = MSSString.maxFreq): "
          f"{sum(c['above'] for c in cases)}; link share below hfLoss (loss moved to the ground): "
          f"{sum(c['share'] < float(c['hf']) - 1e-3 for c in cases)}")
    print(f"* GoogleTest failure lines: {sum('Failure' in f for f in failures)}")
    if cases:
        wc = max(strict, key=lambda c: abs(c["cents"])) if strict else None
        wt = max(cases, key=lambda c: abs(c["t60err"]))
        print(f"* worst frequency error (1-cent cases, {len(strict)}): {wc['cents']:+.4f} cents "
              f"({describe(wc)})" if wc else "")
        loose = [c for c in cases if c["tol"] != 1.0]
        if loose:
            wl = max(loose, key=lambda c: abs(c["cents"]))
            print(f"* the non-modal corner (open end, bending, link loss, dying within two periods; 7-cent "
                  f"bound), {len(loose)} cases: worst {wl['cents']:+.4f} cents ({describe(wl)})")
        print(f"* worst T60 error: {wt['t60err']:+.4f} % ({describe(wt)})")
        print(f"* render and fit time: {sum(c['ms'] for c in cases) / 1000:.0f} s in all\n")
        for axis, label in (("kind", "structure"), ("size", "size"), ("border", "borders"), ("loops", "loops"),
                            ("t60", "T60 (s)"), ("hf", "hfLoss"), ("inharm", "inharm"), ("above", "above the limit")):
            groups = defaultdict(list)
            for c in cases:
                groups[(c["kind"], c[axis]) if axis not in ("kind",) else c[axis]].append(c)
            print(f"| {label} | cases | worst cents (1-cent cases) | worst T60 % |")
            print("|---|---:|---:|---:|")
            for key in sorted(groups, key=str):
                g = groups[key]
                gs = [c for c in g if c["tol"] == 1.0]
                wcs = max((abs(c["cents"]) for c in gs), default=0.0)
                wts = max(abs(c["t60err"]) for c in g)
                name = " ".join(map(str, key)) if isinstance(key, tuple) else str(key)
                print(f"| {name} | {len(g)} | {wcs:.4f} | {wts:.4f} |")
            print()
    if failures:
        print("## Failures\n")
        for f in failures[:50]:
            print(f"    {f}")


def describe(c):
    return (f"{c['kind']} {c['size']} {c['border']}, {c['freq']} Hz, T60 {c['t60']} s, hfLoss {c['hf']}, "
            f"inharm {c['inharm']}, loops {c['loops']}")


if __name__ == "__main__":
    main(sys.argv[1])
