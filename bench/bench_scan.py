#!/usr/bin/env python3
"""MSSScan vs Csound's scantable: the same scanned ring, side by side (CPU and artefacts).

usage: bench_scan.py [--sizes 128,1024] [--rounds 5] [--seconds 60] [--out DIR] [--json FILE]

The scene, the same for both programs: a ring of N masses (M = 1), springs of rest length
0 between neighbours, no damping, starting at rest from the shape sin(x) + 0.3 sin(3x),
updated 750 times a second (Csound: kr at sr 48000, ksmps 64; MSSScan: updateRate 750),
scanned forward at 220 Hz, amplitude 0.5, one channel. Csound's scantable steps
  v' = (v - F / (m kr)) damp,  x' = x + v' / kr,  F = stiff (2x - x_left - x_right)
which, in per-update units (V = v / kr), is pmpd's symplectic Euler with K = stiff / kr^2:
stiff = 0.01 * 750^2 here, MSSScan's ring has K = 0.01. Programs: Csound 6 (csound, a
generated .csd, float WAV out), MSSScan with linear and with cubic interpolation
(bench/mss_scan_render.scd through scripts/sclang-run, scsynth NRT).

Method (bench/REPORT.md's): CPU time (user + system) of each render's process tree
(os.wait4); net cost = cost(N) - cost(the same program on a ring of 4 masses, same
length), measured in the same round; programs interleaved, their order rotating from
round to round; medians over rounds (min..max shown). Artefacts: the share of the
output's energy above 6 kHz (the scene's own partials are at 220 and 660 Hz and their
slow sidebands; everything up there is interpolation images and update steps), with
numpy when it is importable. A start-up-free second measurement of MSSScan comes from
bench/mss_scan_driver.cpp (the engine header, 64-sample blocks, the process CPU clock).
"""

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import bench_network as bn  # noqa: E402  (run_cpu, read_wav, machine_info, loadavg)

REPO = os.path.dirname(HERE)
RATE = 48000
KSMPS = 64
KR = RATE // KSMPS
K = 0.01
SCLANG_RUN = os.path.join(REPO, "scripts", "sclang-run")
RENDER = os.path.join(HERE, "mss_scan_render.scd")
DRIVER_SRC = os.path.join(HERE, "mss_scan_driver.cpp")
PROGS = ["csound", "mss-linear", "mss-cubic"]
NAMES = {"csound": "Csound scantable", "mss-linear": "MSSScan linear", "mss-cubic": "MSSScan cubic"}
BASE = 4


def csd(n, seconds):
    stiff = K * KR * KR
    return f"""<CsoundSynthesizer>
<CsOptions>
-d -m0
</CsOptions>
<CsInstruments>
sr = {RATE}
ksmps = {KSMPS}
nchnls = 1
0dbfs = 1
instr 1
a1 scantable 0.5, 220, 1, 2, 3, 4, 5
out a1
endin
</CsInstruments>
<CsScore>
f1 0 {n} -10 1 0 0.3
f2 0 {n} -7 1 {n} 1
f3 0 {n} -7 {stiff} {n} {stiff}
f4 0 {n} -7 1 {n} 1
f5 0 {n} -7 0 {n} 0
i1 0 {seconds}
</CsScore>
</CsoundSynthesizer>
"""


def command(prog, n, samples, out_dir):
    out = os.path.join(out_dir, f"{prog}-{n}.wav")
    if prog == "csound":
        path = os.path.join(out_dir, f"scan-{n}.csd")
        with open(path, "w") as f:
            f.write(csd(n, samples / RATE))
        return ["csound", "-W", "-f", "-o", out, path], out
    interp = prog.split("-")[1]
    return [SCLANG_RUN, RENDER, str(n), str(samples), interp, out], out


def hf_share(path):
    try:
        import numpy as np
    except ImportError:
        return None
    x = np.array(bn.read_wav(path), dtype=float)[RATE:2 * RATE]  # the second second
    if len(x) < RATE:
        return None
    spec = np.abs(np.fft.rfft(x * np.hanning(len(x)))) ** 2
    f = np.fft.rfftfreq(len(x), 1.0 / RATE)
    total = spec.sum()
    return float(10 * np.log10(spec[f > 6000].sum() / total)) if total > 0 else None


def driver(out_dir, sizes, samples):
    """ns per output sample of the engine alone, per size and interpolation (median of 5)."""
    exe = bn.compile_driver(DRIVER_SRC, os.path.join(out_dir, "mss_scan_driver"))
    result = {}
    for n in [BASE] + sizes:
        for interp in ("linear", "cubic"):
            out = subprocess.run([exe, str(n), str(samples), "5", interp], check=True, capture_output=True,
                                 text=True).stdout
            result[(interp, n)] = float(out.splitlines()[-1].split()[4])
    return result


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", default="128,1024")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--seconds", type=float, default=60)
    ap.add_argument("--out", default=os.path.join(HERE, "out", "scan"))
    ap.add_argument("--json")
    a = ap.parse_args()
    if not shutil.which("csound"):
        sys.exit("csound not found: run bench/run_bench_scan.sh (it installs Debian's csound)")
    os.makedirs(a.out, exist_ok=True)
    sizes = [int(s) for s in a.sizes.split(",")]
    samples = int(a.seconds * RATE)
    cost = {(p, n): [] for p in PROGS for n in sizes + [BASE]}
    logs = tempfile.mkdtemp(prefix="mss-bench-scan-")
    for r in range(a.rounds):
        order = PROGS[r % len(PROGS):] + PROGS[:r % len(PROGS)]
        for n in [BASE] + sizes:
            for p in order:
                cmd, _ = command(p, n, samples, a.out)
                cpu, _ = bn.run_cpu(cmd, os.path.join(logs, f"{p}-{n}.log"))
                cost[(p, n)].append(cpu)
        print(f"round {r + 1}/{a.rounds} done (load {bn.loadavg()})", file=sys.stderr)

    def med(v):
        return statistics.median(v), min(v), max(v)

    rows = []
    for n in sizes:
        for p in PROGS:
            net = [c - b for c, b in zip(cost[(p, n)], cost[(p, BASE)])]
            m, lo, hi = med(net)
            rows.append(dict(prog=p, n=n, net=m, lo=lo, hi=hi, ns_sample=m / samples * 1e9,
                             ns_mass_update=m / (n * a.seconds * KR) * 1e9,
                             hf=hf_share(command(p, n, samples, a.out)[1])))
    drv = driver(a.out, sizes, samples)
    info = bn.machine_info()
    print(f"# MSSScan vs Csound scantable ({a.seconds:g} s at {RATE} Hz, update rate {KR} Hz, "
          f"{a.rounds} rounds)\n")
    print(f"Machine: {info['cpu']}, {info['nproc']} cores; {info['scsynth']}; load {bn.loadavg()}\n")
    print("| N | program | net CPU s (min..max) | ns per output sample | ns per mass per update | "
          "energy above 6 kHz |")
    print("|---|---|---|---|---|---|")
    for row in rows:
        hf = "n/a" if row["hf"] is None else f"{row['hf']:.1f} dB"
        print(f"| {row['n']} | {NAMES[row['prog']]} | {row['net']:.3f} ({row['lo']:.3f}..{row['hi']:.3f}) | "
              f"{row['ns_sample']:.1f} | {row['ns_mass_update']:.2f} | {hf} |")
    print()
    for n in sizes:
        base = next(r for r in rows if r["n"] == n and r["prog"] == "csound")["net"]
        for p in PROGS[1:]:
            mine = next(r for r in rows if r["n"] == n and r["prog"] == p)["net"]
            print(f"N {n}: {NAMES[p]} / Csound CPU ratio {mine / base:.2f}" if base > 0 else
                  f"N {n}: Csound's net cost is not above noise")
    print("\nThe engine alone (bench/mss_scan_driver.cpp), ns per output sample, median of 5: "
          + "; ".join(f"N {n} {i} {drv[(i, n)]:.1f}" for n in [BASE] + sizes for i in ("linear", "cubic")))
    print("Per mass per update (N minus the 4-mass ring): "
          + "; ".join(f"N {n} {i} {(drv[(i, n)] - drv[(i, BASE)]) * RATE / (KR * (n - BASE)):.2f} ns"
                      for n in sizes for i in ("linear", "cubic")))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(dict(rows=rows, raw={f"{p}-{n}": v for (p, n), v in cost.items()}, machine=info,
                           driver={f"{i}-{n}": v for (i, n), v in drv.items()}), f,
                      indent=1)


if __name__ == "__main__":
    main()
