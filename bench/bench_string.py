#!/usr/bin/env python3
"""MSSString / MSSMembrane vs MSS1D vs pmpd~: CPU cost of strings and membranes.

usage: bench_string.py [--sizes 16,128,1024,4096] [--membranes 32,64] [--rounds 5]
                       [--samples 480000] [--driver-reps 5] [--no-driver] [--no-pd]
                       [--out DIR] [--json FILE]

The scenes, the same for the three programs:
  string N: N mobile masses (M = 1) between two fixed masses, links K = 0.1, D = 0.001
    between neighbours, a noise force (uniform in [-1, 1), seed 1) on mobile mass
    max(1, N/3), heard at mobile mass (N+1)/2 (bench/bench_network.py's string);
  membrane W: W x W mobile masses, fixed edges (one fixed mass, linked to every edge
    mass, as pmpd~ patches do it), the same links along rows and columns, the force at
    (W/3, W/3), heard at ((W+1)/2, (W+1)/2) (0-based).
MSSString / MSSMembrane render with bench/mss_regular_render.scd (sclang -> scsynth NRT,
per-step coefficients k = 0.1, d = 0.001), MSS1D with bin/mss-pmpd, pmpd~ with
tests/pd/pmpd_render.py (pd -batch).

Method (bench/REPORT.md's, which holds on a small noisy machine): CPU time (user +
system) of each render's whole process tree (os.wait4); net cost = cost(scene) -
cost(the same program on a trivial model of the same length: 2 masses for MSS1D and
pmpd~, MSSString with 2 masses, MSSMembrane 2 x 2), measured in the same round, so
start-up, file I/O and per-sample host work cancel; every round runs every scene with
every program, the order of the programs rotating from round to round; medians over
rounds (min..max shown); ns per mass per sample = net CPU s / (masses x samples) x 1e9;
share of one core = net CPU s / audio s. A start-up-free second measurement comes from
bench/mss_regular_driver.cpp (the engine headers, 64-sample blocks, per instruction
set, next to mss::Network<1> on the same structure, whose output it must equal).
The renders of the last round are compared (max |difference| / peak).

Standard library only. Prints a Markdown report; --json writes every raw number.
"""

import argparse
import json
import os
import random
import shutil
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import bench_network as bn  # noqa: E402  (measurement and WAV helpers)

REPO = os.path.dirname(HERE)
RATE = bn.RATE
K, D = bn.K, bn.D
SCLANG_RUN = os.path.join(REPO, "scripts", "sclang-run")
RENDER = os.path.join(HERE, "mss_regular_render.scd")
DRIVER_SRC = os.path.join(HERE, "mss_regular_driver.cpp")
PROGS = ["fast", "mss1d", "pd"]
NAMES = {"fast": "MSSString/MSSMembrane", "mss1d": "MSS1D", "pd": "pmpd~"}


def membrane_scene(w, samples):
    """W x W masses with fixed edges as a pmpd~ message list (mass 0: the fixed mass)."""
    m = lambda i, j: 1 + j * w + i  # noqa: E731
    msgs = [["mass", 0, 0]] + [["mass", 1, 0]] * (w * w)
    for j in range(w):  # rows, then columns: MSSMembrane's link order
        msgs.append(["link", 0, m(0, j), K, D])
        msgs += [["link", m(i, j), m(i + 1, j), K, D] for i in range(w - 1)]
        msgs.append(["link", m(w - 1, j), 0, K, D])
    for i in range(w):
        msgs.append(["link", 0, m(i, 0), K, D])
        msgs += [["link", m(i, j), m(i, j + 1), K, D] for j in range(w - 1)]
        msgs.append(["link", m(i, w - 1), 0, K, D])
    e, p = max(1, w // 3), (w + 1) // 2
    msgs += [["inForce", 0, m(e, e), 1], ["outPos", 0, m(p, p), 1]]
    return {"dim": 1, "loops": 1, "samples": samples, "rate": RATE, "inlets": 1, "outlets": 1,
            "messages": msgs, "input": "in.wav"}


def build_driver(out_dir):
    return bn.compile_driver(DRIVER_SRC, os.path.join(out_dir, "mss_regular_driver"))


def run_driver(exe, args, samples, reps, in_wav):
    out = subprocess.run([exe] + args + [str(samples), str(reps), in_wav], check=True, capture_output=True,
                         text=True).stdout
    res = {}
    for ln in out.splitlines():
        f = ln.split()
        if ln.startswith("agreement"):
            res["agreement"] = dict(max_abs_diff=float(f[2]), peak=float(f[4]))
        elif len(f) == 4:
            res[f[0]] = dict(cpu_s=float(f[1]), ns=float(f[2]), share=float(f[3]))
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", default="16,128,1024,4096")
    ap.add_argument("--membranes", default="32,64")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--samples", type=int, default=10 * RATE)
    ap.add_argument("--driver-reps", type=int, default=5)
    ap.add_argument("--no-driver", action="store_true")
    ap.add_argument("--no-pd", action="store_true", help="leave pmpd~ out (no Pd installed)")
    ap.add_argument("--no-setup-check", dest="setup_check", action="store_false",
                    help="skip the 64-sample renders of every scene (same rounds) that remove the model set-up "
                         "cost (MSS1D and pmpd~ parse thousands of messages for the big scenes)")
    ap.add_argument("--perf-rounds", type=int, default=3,
                    help="rounds of renders under `perf record` (0: none): CPU time inside the DSP code "
                         "(MSSString.so, MSS.so, pmpd~.pd_linux), free of start-up for every program")
    ap.add_argument("--out", default=os.path.join(HERE, "out", "string"))
    ap.add_argument("--json")
    args = ap.parse_args()
    sizes = [int(s) for s in args.sizes.split(",") if s]
    mems = [int(s) for s in args.membranes.split(",") if s]
    samples = args.samples
    out = args.out
    os.makedirs(out, exist_ok=True)
    progs = [p for p in PROGS if not (args.no_pd and p == "pd")]
    t_start = time.monotonic()
    info = bn.machine_info()
    info["loadavg_start"] = bn.loadavg()
    print(f"# machine: {info['nproc']} CPUs, {info['cpu']}, load {info['loadavg_start']}", file=sys.stderr)

    in_wav = os.path.join(out, "in.wav")
    rng = random.Random(1)
    bn.write_wav(in_wav, [rng.uniform(-1.0, 1.0) for _ in range(samples)])

    # scenes: ("s", N) strings, ("m", W) membranes, ("base", 0) the trivial models
    scenes = [("base", 0)] + [("s", n) for n in sizes] + [("m", w) for w in mems]
    masses = {("s", n): n for n in sizes}
    masses.update({("m", w): w * w for w in mems})
    json_path = {}
    lengths = [samples, 64] if args.setup_check else [samples]
    for sc in scenes:
        kind, n = sc
        for length in lengths:
            scene = bn.string_scene(bn.BASE, length) if kind == "base" else (
                bn.string_scene(n, length) if kind == "s" else membrane_scene(n, length))
            json_path[sc, length] = os.path.join(out, f"{kind}{n}_{length}.json")
            with open(json_path[sc, length], "w") as f:
                json.dump(scene, f)

    def command(prog, sc, wav, length):
        kind, n = sc
        if prog == "mss1d":
            return [bn.MSS, json_path[sc, length], wav]
        if prog == "pd":
            return [bn.PD, json_path[sc, length], wav]
        if kind == "mbase":
            return [SCLANG_RUN, RENDER, "membrane", "2", "2", str(length), in_wav, wav]
        if kind == "m":
            return [SCLANG_RUN, RENDER, "membrane", str(n), str(n), str(length), in_wav, wav]
        return [SCLANG_RUN, RENDER, "string", str(n if kind == "s" else 2), str(length), in_wav, wav]

    def fast_base(sc):  # the fast UGens' own trivial model
        return ("mbase", 0) if sc[0] == "m" else ("base", 0)

    cost = {p: {} for p in progs}   # CPU s per round, full length
    short = {p: {} for p in progs}  # CPU s per round, 64 samples (set-up check)
    scenes_fast_extra = [("mbase", 0)] if mems and "fast" in progs else []
    for r in range(args.rounds):
        order = progs[r % len(progs):] + progs[:r % len(progs)]
        for sc in scenes + scenes_fast_extra:
            for length in lengths:
                for prog in order:
                    if sc == ("mbase", 0) and prog != "fast":
                        continue
                    tag = f"{prog}_{sc[0]}{sc[1]}" + ("" if length == samples else "_short")
                    wav = os.path.join(out, tag + ".wav")
                    c, w = bn.run_cpu(command(prog, sc, wav, length), os.path.join(out, tag + ".log"))
                    (cost if length == samples else short)[prog].setdefault(sc, []).append(c)
                    print(f"round {r + 1}/{args.rounds} {sc[0]}{sc[1]:<5} {length:>7} {prog:<5} cpu {c:7.3f} s  "
                          f"wall {w:6.2f} s", file=sys.stderr)

    seconds = samples / RATE

    def net(prog, sc):
        base = fast_base(sc) if prog == "fast" else ("base", 0)
        if args.setup_check:
            # [cost(scene, long) - cost(scene, 64)] - [cost(base, long) - cost(base, 64)]: also
            # cancels the model set-up (messages parsed, model built), which the baseline leaves in
            c, s = cost[prog], short[prog]
            nets = [(c[sc][r] - s[sc][r]) - (c[base][r] - s[base][r]) for r in range(args.rounds)]
            length = samples - 64
        else:
            nets = [c - b for c, b in zip(cost[prog][sc], cost[prog][base])]
            length = samples
        ns = [x / (masses[sc] * length) * 1e9 for x in nets]
        return dict(net_s=statistics.median(nets), share=statistics.median(nets) / (length / RATE),
                    ns=statistics.median(ns), ns_min=min(ns), ns_max=max(ns), nets=nets)

    measured = [sc for sc in scenes if sc[0] != "base"]
    res = {sc: {p: net(p, sc) for p in progs} for sc in measured}

    # CPU time inside the DSP code of whole renders, from perf cpu-clock samples (period in ns)
    dso = {"fast": "MSSString.so", "mss1d": "MSS.so", "pd": "pmpd~.pd_linux"}
    perf_ns = {q: {sc: [] for sc in measured} for q in progs}
    perf_ok = args.perf_rounds > 0 and shutil.which("perf") is not None
    for r in range(args.perf_rounds if perf_ok else 0):
        order = progs[r % len(progs):] + progs[:r % len(progs)]
        for sc in measured:
            for prog in order:
                wav = os.path.join(out, f"perf_{prog}_{sc[0]}{sc[1]}.wav")
                period = bn.perf_period(command(prog, sc, wav, samples), os.path.join(out, "perf.data"), dso[prog])
                if period is None:
                    perf_ok = False
                    break
                perf_ns[prog][sc].append(period / (masses[sc] * samples))
                print(f"perf round {r + 1}/{args.perf_rounds} {sc[0]}{sc[1]:<5} {prog:<5} {period / 1e9:.3f} s "
                      f"in {dso[prog]}", file=sys.stderr)
            if not perf_ok:
                break
        if not perf_ok:
            break
    perf_ok = perf_ok and all(perf_ns[q][sc] for q in progs for sc in measured)

    agree = {}
    for sc in measured:
        a = bn.read_wav(os.path.join(out, f"fast_{sc[0]}{sc[1]}.wav"))
        agree[sc] = {p: bn.compare(a, bn.read_wav(os.path.join(out, f"{p}_{sc[0]}{sc[1]}.wav")))
                     for p in progs if p != "fast"}

    driver = {}
    if not args.no_driver:
        exe = build_driver(out)
        for sc in measured:
            a = ["string", str(sc[1])] if sc[0] == "s" else ["membrane", str(sc[1]), str(sc[1])]
            driver[sc] = run_driver(exe, a, samples, args.driver_reps, in_wav)
    info["loadavg_end"] = bn.loadavg()
    elapsed = time.monotonic() - t_start

    # ---- report ----
    p = print
    label = lambda sc: f"string N = {sc[1]}" if sc[0] == "s" else f"membrane {sc[1]} x {sc[1]}"  # noqa: E731
    p(f"## Results ({args.rounds} rounds, {samples} samples = {seconds:g} s at {RATE} Hz, "
      f"{elapsed / 60:.1f} min total)\n")
    p(f"Machine: nproc {info['nproc']}, {info['cpu']}, kernel {info['kernel']}, load average "
      f"{info['loadavg_start']} at start, {info['loadavg_end']} at end.  ")
    p(f"{info['scsynth']}; {info['pd']}; {info['cxx']}; Python {info['python']}.\n")
    p("Whole renders, net of the trivial model" + (" and of the model set-up" if args.setup_check else "")
      + " (median ns per mass per sample, min..max over rounds; share of one core at 48 kHz):\n")
    head = "| scene | " + " | ".join(NAMES[q] for q in progs) + " | MSS1D / fast | " + (
        "pmpd~ / fast | " if "pd" in progs else "") + " ".join(f"{NAMES[q]} share |" for q in progs)
    p(head)
    p("|---" + "|---:" * (len(progs) * 2 + (2 if "pd" in progs else 1)) + "|")
    for sc in measured:
        r = res[sc]
        cells = [f"{r[q]['ns']:.3f} ({r[q]['ns_min']:.3f}..{r[q]['ns_max']:.3f})" for q in progs]
        ratios = [f"{r['mss1d']['ns'] / r['fast']['ns']:.1f}" if r["fast"]["ns"] > 0 else "n/a"]
        if "pd" in progs:
            ratios.append(f"{r['pd']['ns'] / r['fast']['ns']:.1f}" if r["fast"]["ns"] > 0 else "n/a")
        shares = [f"{100 * r[q]['share']:.2f} %" for q in progs]
        p(f"| {label(sc)} | " + " | ".join(cells + ratios + shares) + " |")
    p("")
    if perf_ok:
        p(f"CPU time inside the DSP code of the same renders (perf record, cpu-clock, {args.perf_rounds} rounds: "
          "MSSString.so in scsynth, MSS.so in scsynth, pmpd~.pd_linux in Pd), median ns per mass per sample, "
          "share of one core at 48 kHz:\n")
        p("| scene | " + " | ".join(NAMES[q] for q in progs) + " | MSS1D / fast | "
          + ("pmpd~ / fast | " if "pd" in progs else "") + " ".join(f"{NAMES[q]} share |" for q in progs))
        p("|---" + "|---:" * (len(progs) * 2 + (2 if "pd" in progs else 1)) + "|")
        for sc in measured:
            med = {q: statistics.median(perf_ns[q][sc]) for q in progs}
            cells = [f"{med[q]:.3f}" for q in progs]
            ratios = [f"{med['mss1d'] / med['fast']:.1f}"] + ([f"{med['pd'] / med['fast']:.1f}"] if "pd" in progs else [])
            shares = [f"{100 * med[q] * masses[sc] * RATE * 1e-9:.2f} %" for q in progs]
            p(f"| {label(sc)} | " + " | ".join(cells + ratios + shares) + " |")
        p("")
    if driver:
        isas = [k for k in driver[measured[0]] if k.startswith("regular-") and not k.startswith(("regular-hz", "regular-amp"))]
        p("Engine driver (start-up free, process CPU clock, median of "
          f"{args.driver_reps}; ns per mass per sample, share of one core in brackets):\n")
        cols = isas + ["regular-hz-" + k[len("regular-"):] for k in isas]
        cols += [k for k in driver[measured[0]] if k.startswith("regular-amp")] + ["network"]
        p("| scene | " + " | ".join(cols) + " | network / regular-avx2 | output = network |")
        p("|---" + "|---:" * (len(cols) + 2) + "|")
        for sc in measured:
            d = driver[sc]
            cells = [f"{d[c]['ns']:.3f} ({100 * d[c]['share']:.2f} %)" for c in cols if c in d]
            ref = d.get("regular-avx2", d.get("regular-sse2"))
            same = "identical" if d["agreement"]["max_abs_diff"] == 0 else f"differs by {d['agreement']['max_abs_diff']:.3g}"
            p(f"| {label(sc)} | " + " | ".join(cells) + f" | {d['network']['ns'] / ref['ns']:.1f} | {same} |")
        p("\nregular-<isa>: the MSSString/MSSMembrane kernel with the benchmark's K, D; regular-hz-<isa>: the same "
          "structure with the coefficients Hz mode makes (K, D and ground damping Dg); regular-amp-<isa>: the first "
          "with the state Buffer's amplitude summed in the kernel's loop; network: mss::Network<1> "
          "(MSS1D's engine) on the equivalent model.\n")
    p("Same work? Last round's renders, max |MSSString - other| / peak:\n")
    p("| scene | " + " | ".join(f"vs {NAMES[q]}" for q in progs if q != "fast") + " |")
    p("|---" + "|---:" * (len(progs) - 1) + "|")
    for sc in measured:
        p(f"| {label(sc)} | " + " | ".join(f"{agree[sc][q]['rel']:.2e}" for q in progs if q != "fast") + " |")
    p("\nRaw whole-program CPU seconds per round:\n")
    p("| scene | program | CPU s per round |")
    p("|---|---|---|")
    for sc in scenes + scenes_fast_extra:
        for q in progs:
            if sc in cost[q]:
                p(f"| {sc[0]}{sc[1]} | {NAMES[q]} | " + ", ".join(f"{c:.3f}" for c in cost[q][sc]) + " |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(dict(info=info, samples=samples, rounds=args.rounds,
                           cost={q: {f"{k[0]}{k[1]}": v for k, v in cost[q].items()} for q in progs},
                           short={q: {f"{k[0]}{k[1]}": v for k, v in short[q].items()} for q in progs},
                           results={f"{k[0]}{k[1]}": v for k, v in res.items()},
                           agreement={f"{k[0]}{k[1]}": v for k, v in agree.items()},
                           driver={f"{k[0]}{k[1]}": v for k, v in driver.items()},
                           perf_ns={q: {f"{k[0]}{k[1]}": v for k, v in perf_ns[q].items()} for q in progs}),
                      f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
