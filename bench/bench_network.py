#!/usr/bin/env python3
"""MSS1D (scsynth NRT) vs pmpd~ (Pd batch): CPU cost of a 1D string of N masses.

usage: bench_network.py [--sizes 16,128,1024] [--rounds 9] [--samples 480000]
                        [--driver-reps 5] [--no-driver] [--no-setup-check]
                        [--perf-rounds 5] [--out DIR] [--json FILE]

The scene (same for both programs): mass 0 fixed, masses 1..N mobile (M = 1), mass
N+1 fixed, links between neighbours (K = 0.1, D = 0.001), a noise force (inForce,
inlet 0) on mass max(1, N/3), outPos of mass (N+1)/2 on outlet 0, `samples` samples
at 48 kHz. MSS renders it with bin/mss-pmpd (sclang -> scsynth NRT), Pd with
tests/pd/pmpd_render.py (pd -batch).

Method (holds on a small, noisy machine):
  * cost = CPU time (user + system) of the whole child process tree, from os.wait4;
  * net cost = cost(N) - cost(baseline), the baseline being a trivial model of the
    same length (2 masses: fixed mass 0, mobile mass 1, one link, same input and
    output), measured in the same round: start-up (sclang + class library, Pd),
    file I/O and per-sample host overhead cancel;
  * rounds interleave everything: every round runs each model size with both
    programs, MSS first in even rounds and Pd first in odd ones;
  * result = median over rounds of the net cost, also shown as min..max;
  * ns per mass per sample = net CPU seconds / (N * samples) * 1e9.
Set-up check (default on): every model is also rendered for 64 samples in the same
rounds; [cost(N, long) - cost(N, 64)] - [cost(2, long) - cost(2, 64)] also cancels
the model set-up (sclang builds the model from N messages, Pd parses them), which the
2-mass baseline leaves in. perf (default 5 rounds, if `perf` works): the CPU time the
renders spend inside the DSP code (MSS.so in scsynth, pmpd~.pd_linux in Pd), from
cpu-clock samples -- start-up-free for both programs, through the real renders.
A start-up-free second measurement comes from bench/mss_string_driver.cpp (the same
engine headers, the same scene, stepped in 64-sample blocks, process CPU clock).
Both renders of the last round are compared (max |MSS - Pd| relative to the peak),
and the driver's output with the MSS render (identical if the engine runs the same).

Standard library only. Prints a Markdown report; --json writes all raw numbers.
"""

import argparse
import array
import json
import os
import platform
import random
import shutil
import statistics
import struct
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
MSS = os.path.join(REPO, "bin", "mss-pmpd")
PD = os.path.join(REPO, "tests", "pd", "pmpd_render.py")
DRIVER_SRC = os.path.join(HERE, "mss_string_driver.cpp")
RATE = 48000
K, D = 0.1, 0.001
BASE = 2  # the trivial model: 2 masses
AGREE_TOL = 1e-4  # max |MSS - Pd| / peak accepted as "the same work"


# ---------------------------------------------------------------------------
# WAV (float32 mono) I/O; the wave module cannot do IEEE float.

def write_wav(path, samples):
    a = array.array("f", samples)
    if sys.byteorder != "little":
        a.byteswap()
    payload = a.tobytes()
    fmt = struct.pack("<HHIIHH", 3, 1, RATE, RATE * 4, 4, 32)
    body = (b"WAVE" + b"fmt " + struct.pack("<I", len(fmt)) + fmt
            + b"fact" + struct.pack("<II", 4, len(a))
            + b"data" + struct.pack("<I", len(payload)) + payload)
    with open(path, "wb") as f:
        f.write(b"RIFF" + struct.pack("<I", len(body)) + body)


def read_wav(path):
    """All samples of a float32 WAV (interleaved if several channels)."""
    with open(path, "rb") as f:
        d = f.read()
    if d[0:4] != b"RIFF" or d[8:12] != b"WAVE":
        raise ValueError(f"{path}: not a WAV file")
    pos, tag, bits = 12, None, None
    while pos + 8 <= len(d):
        cid = d[pos:pos + 4]
        size = struct.unpack_from("<I", d, pos + 4)[0]
        if cid == b"fmt ":
            tag, _, _, _, _, bits = struct.unpack_from("<HHIIHH", d, pos + 8)
            if tag == 0xFFFE and size >= 40:
                tag = struct.unpack_from("<H", d, pos + 8 + 24)[0]
        elif cid == b"data":
            if tag != 3 or bits != 32:
                raise ValueError(f"{path}: not float32")
            a = array.array("f")
            a.frombytes(d[pos + 8:pos + 8 + min(size, len(d) - pos - 8) // 4 * 4])
            if sys.byteorder != "little":
                a.byteswap()
            return a
        pos += 8 + size + (size & 1)
    raise ValueError(f"{path}: no data chunk")


def compare(a, b):
    n = min(len(a), len(b))
    peak = max(max(map(abs, a[:n])), max(map(abs, b[:n])))
    diff = max(abs(x - y) for x, y in zip(a[:n], b[:n]))
    return dict(frames=(len(a), len(b)), peak=peak, max_abs_diff=diff,
                rel=diff / peak if peak > 0 else float("inf"),
                identical=len(a) == len(b) and diff == 0)


# ---------------------------------------------------------------------------
# Scenes

def string_scene(n, samples):
    """The benchmark string; n == BASE gives the trivial baseline model."""
    if n == BASE:  # fixed mass 0, mobile mass 1, one link
        msgs = [["mass", 0, 0], ["mass", 1, 0], ["link", 0, 1, K, D],
                ["inForce", 0, 1, 1], ["outPos", 0, 1, 1]]
    else:
        msgs = [["mass", 0, 0]] + [["mass", 1, 0]] * n + [["mass", 0, 0]]
        msgs += [["link", i, i + 1, K, D] for i in range(n + 1)]
        msgs += [["inForce", 0, input_mass(n), 1], ["outPos", 0, output_mass(n), 1]]
    return {"dim": 1, "loops": 1, "samples": samples, "rate": RATE,
            "inlets": 1, "outlets": 1, "messages": msgs, "input": "in.wav"}


def input_mass(n):
    return max(1, n // 3)


def output_mass(n):
    return (n + 1) // 2


# ---------------------------------------------------------------------------
# Measurement

def run_cpu(cmd, log_path):
    """Runs cmd; returns (user + system CPU seconds of its process tree, wall s)."""
    with open(log_path, "w") as log:
        t0 = time.monotonic()
        p = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT)
        _, status, ru = os.wait4(p.pid, 0)
        wall = time.monotonic() - t0
    p.returncode = os.waitstatus_to_exitcode(status)
    if p.returncode != 0:
        with open(log_path) as f:
            tail = f.read()[-3000:]
        raise RuntimeError(f"{' '.join(cmd)} failed (rc {p.returncode}):\n{tail}")
    return ru.ru_utime + ru.ru_stime, wall


def compile_driver(src, exe):
    """Builds one of bench/'s engine drivers with the plugin's flags: CMake Release (-O3 -DNDEBUG)
    plus the engine's -ffp-contract=off -fno-math-errno."""
    cmd = [os.environ.get("CXX", "g++"), "-O3", "-DNDEBUG", "-std=c++17", "-ffp-contract=off", "-fno-math-errno",
           "-Wall", "-Wextra", "-Wno-psabi", "-I", os.path.join(REPO, "plugins", "engine"), src, "-o", exe]
    subprocess.run(cmd, check=True)
    return exe


def perf_period(cmd, data, dso):
    """Runs cmd under `perf record` (cpu-clock, 2 kHz, into the file data); returns the sampled
    period inside the shared object dso in ns, or None (and says why) when perf fails."""
    try:
        subprocess.run(["perf", "record", "-q", "-F", "2000", "-o", data, "--"] + cmd,
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        rep = subprocess.run(["perf", "report", "-i", data, "--stdio", "-g", "none", "--sort", "dso",
                              "-F", "period,dso"], check=True, capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        print(f"perf failed ({e}); skipping the perf measurement", file=sys.stderr)
        return None
    return sum(int(ln.split()[0]) for ln in rep.splitlines()
               if ln.strip() and not ln.startswith("#") and ln.split()[-1] == dso)


def build_driver(out_dir):
    return compile_driver(DRIVER_SRC, os.path.join(out_dir, "mss_string_driver"))


def run_driver(exe, n, samples, reps, in_wav, out_wav):
    out = subprocess.run([exe, str(n), str(samples), str(reps), in_wav, out_wav],
                         check=True, capture_output=True, text=True).stdout
    times = [float(ln.split()[3]) for ln in out.splitlines() if ln.startswith("rep ")]
    return times


def machine_info():
    model = "?"
    try:
        with open("/proc/cpuinfo") as f:
            for ln in f:
                if ln.startswith("model name"):
                    model = ln.split(":", 1)[1].strip()
                    break
    except OSError:
        pass

    def version(cmd):
        try:
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=20)
            return (r.stdout + r.stderr).strip().splitlines()[0]
        except (OSError, subprocess.SubprocessError, IndexError):
            return "?"

    return dict(nproc=os.cpu_count(), cpu=model, kernel=platform.release(),
                scsynth=version(["scsynth", "-v"]), pd=version(["pd", "-version"]),
                cxx=version([os.environ.get("CXX", "g++"), "--version"]),
                python=platform.python_version())


def loadavg():
    try:
        with open("/proc/loadavg") as f:
            return " ".join(f.read().split()[:3])
    except OSError:
        return "?"


# ---------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", default="16,128,1024")
    ap.add_argument("--rounds", type=int, default=9)
    ap.add_argument("--samples", type=int, default=10 * RATE)
    ap.add_argument("--driver-reps", type=int, default=5)
    ap.add_argument("--no-driver", action="store_true")
    ap.add_argument("--no-setup-check", dest="setup_check", action="store_false",
                    help="skip the 64-sample renders of every model (interleaved, same rounds) that measure the "
                         "model set-up cost (message parsing, model building), which the 2-mass baseline "
                         "does not cancel, and give the set-up-corrected figures")
    ap.add_argument("--perf-rounds", type=int, default=5,
                    help="rounds of renders under `perf record` (0: none) to read the CPU time spent in "
                         "the DSP code itself (MSS.so in scsynth, pmpd~.pd_linux in Pd)")
    ap.add_argument("--stock-startup", action="store_true",
                    help="also render with sclang's stock start-up (MSS_SCLANG_LEAN=0: the system SynthDefs for "
                         "16 channels), side by side in the same rounds, for the whole-render table")
    ap.add_argument("--out", default=os.path.join(HERE, "out"), help="work dir (scenes, renders, logs)")
    ap.add_argument("--json", help="write all raw numbers here")
    args = ap.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    if any(n <= BASE for n in sizes):
        sys.exit("sizes must be > 2 (2 masses is the baseline)")
    samples = args.samples
    if samples <= 64:
        args.setup_check = False  # the set-up renders are 64 samples long
    os.makedirs(args.out, exist_ok=True)
    out = args.out
    t_start = time.monotonic()
    info = machine_info()
    info["loadavg_start"] = loadavg()
    print(f"# machine: {info['nproc']} CPUs, {info['cpu']}, load {info['loadavg_start']}", file=sys.stderr)

    # Input: uniform noise in [-1, 1), seeded, float32 mono; one file for everything.
    in_wav = os.path.join(out, "in.wav")
    rng = random.Random(1)
    write_wav(in_wav, [rng.uniform(-1.0, 1.0) for _ in range(samples)])
    models = [BASE] + sizes
    scene_path = {}
    for n in models:
        scene_path[n] = os.path.join(out, f"string{n}.json")
        with open(scene_path[n], "w") as f:
            json.dump(string_scene(n, samples), f)

    short_path = {}
    if args.setup_check:
        for n in models:
            short_path[n] = os.path.join(out, f"short{n}.json")
            with open(short_path[n], "w") as f:
                json.dump(string_scene(n, 64), f)

    progs = {"mss": [MSS], "pd": [PD]}
    if args.stock_startup:  # bin/mss-pmpd with sclang's stock start-up (scripts/sclang-run)
        progs["mss0"] = ["env", "MSS_SCLANG_LEAN=0", MSS]
    compared = ["mss", "pd"]  # the per-mass, set-up and perf figures
    setup = {p: {n: [] for n in models} for p in progs}  # CPU s of 64-sample renders
    cost = {p: {n: [] for n in models} for p in progs}  # CPU s per round
    wall = {p: {n: [] for n in models} for p in progs}
    for r in range(args.rounds):
        order = ["mss", "pd"] if r % 2 == 0 else ["pd", "mss"]
        everyone = order + [p for p in progs if p not in order]
        for n in models:
            for prog in everyone:
                wav = os.path.join(out, f"{prog}{n}.wav")
                c, w = run_cpu(progs[prog] + [scene_path[n], wav], os.path.join(out, f"{prog}{n}.log"))
                cost[prog][n].append(c)
                wall[prog][n].append(w)
                print(f"round {r + 1}/{args.rounds} N={n:<5} {prog:<3} cpu {c:7.3f} s  wall {w:6.2f} s",
                      file=sys.stderr)
            if args.setup_check:
                for prog in order:
                    c, _ = run_cpu(progs[prog] + [short_path[n], os.path.join(out, f"short_{prog}{n}.wav")],
                                   os.path.join(out, f"short_{prog}{n}.log"))
                    setup[prog][n].append(c)

    def per_mass(prog, n):
        nets = [c - b for c, b in zip(cost[prog][n], cost[prog][BASE])]
        ns = [x / (n * samples) * 1e9 for x in nets]
        return dict(net_s=statistics.median(nets), ns=statistics.median(ns), ns_min=min(ns), ns_max=max(ns),
                    nets=nets)

    res = {n: {p: per_mass(p, n) for p in compared} for n in sizes}

    def corrected(prog, n):
        # [cost(N, long) - cost(N, 64)] - [cost(2, long) - cost(2, 64)], per round: cancels
        # start-up, the model set-up of N masses and the host's per-sample overhead.
        c, cs = cost[prog], setup[prog]
        nets = [(c[n][r] - cs[n][r]) - (c[BASE][r] - cs[BASE][r]) for r in range(args.rounds)]
        ns = [x / (n * (samples - 64)) * 1e9 for x in nets]
        return dict(net_s=statistics.median(nets), ns=statistics.median(ns), ns_min=min(ns), ns_max=max(ns),
                    nets=nets)

    res_corr = {n: {p: corrected(p, n) for p in compared} for n in sizes} if args.setup_check else {}

    # CPU time inside the DSP code, from perf samples of whole renders.
    dso = {"mss": "MSS.so", "pd": "pmpd~.pd_linux"}
    perf_ns = {p: {n: [] for n in sizes} for p in compared}
    perf_ok = args.perf_rounds > 0 and shutil.which("perf") is not None
    for r in range(args.perf_rounds if perf_ok else 0):
        order = ["mss", "pd"] if r % 2 == 0 else ["pd", "mss"]
        for n in sizes:
            for prog in order:
                period = perf_period(progs[prog] + [scene_path[n], os.path.join(out, f"perf_{prog}{n}.wav")],
                                     os.path.join(out, "perf.data"), dso[prog])
                if period is None:
                    perf_ok = False
                    break
                perf_ns[prog][n].append(period / (n * samples))  # cpu-clock period is in ns
                print(f"perf round {r + 1}/{args.perf_rounds} N={n:<5} {prog:<3} {period / 1e9:.3f} s in {dso[prog]}",
                      file=sys.stderr)
            if not perf_ok:
                break
        if not perf_ok:
            break
    perf_ok = perf_ok and all(perf_ns[p][n] for p in compared for n in sizes)

    # Agreement of the last round's renders.
    agree = {}
    for n in models:
        agree[n] = compare(read_wav(os.path.join(out, f"mss{n}.wav")), read_wav(os.path.join(out, f"pd{n}.wav")))

    driver = {}
    if not args.no_driver:
        exe = build_driver(out)
        for n in [BASE] + sizes:
            dwav = os.path.join(out, f"driver{n}.wav")
            times = run_driver(exe, n, samples, args.driver_reps, in_wav, dwav)
            driver[n] = dict(times=times, median=statistics.median(times))
            if n != BASE:
                # The driver's N=2 model is a 2-mobile-mass string, not the renders'
                # 2-mass baseline, so only N > 2 is compared with the renders.
                driver[n]["vs_mss"] = compare(read_wav(dwav), read_wav(os.path.join(out, f"mss{n}.wav")))
        for n in sizes:
            d = driver[n]
            d["ns"] = d["median"] / (n * samples) * 1e9
            # The driver's N=2 run is a 2-mobile-mass string: its per-sample overhead
            # plus 2 masses' work, hence N - 2 in the denominator.
            d["ns_net"] = (d["median"] - driver[BASE]["median"]) / ((n - BASE) * samples) * 1e9

    info["loadavg_end"] = loadavg()
    elapsed = time.monotonic() - t_start
    seconds = samples / RATE

    # ---- report ----
    p = print
    p(f"## Results ({args.rounds} rounds, {samples} samples = {seconds:g} s at {RATE} Hz, "
      f"{elapsed / 60:.1f} min total)\n")
    p(f"Machine: nproc {info['nproc']}, {info['cpu']}, kernel {info['kernel']}, "
      f"load average {info['loadavg_start']} at start, {info['loadavg_end']} at end.  ")
    p(f"{info['scsynth']}; {info['pd']}; {info['cxx']}; Python {info['python']}.\n")
    p("Baseline (2-mass model, whole program, median CPU s / wall s): "
      + ", ".join(f"{prog} {statistics.median(cost[prog][BASE]):.3f} / {statistics.median(wall[prog][BASE]):.2f}"
                  for prog in progs) + "\n")
    def rows(r):  # one row per size: MSS1D and pmpd~ ns/mass/sample, their ratio, their shares
        p("|---:|---:|---:|---:|---:|---:|")
        for n in sizes:
            m, q = r[n]["mss"], r[n]["pd"]
            ratio = f"{q['ns'] / m['ns']:.2f}" if m["ns"] > 0 and q["ns"] > 0 else "n/a (noise)"
            p(f"| {n} | {m['ns']:.2f} ({m['ns_min']:.2f}..{m['ns_max']:.2f}) | "
              f"{q['ns']:.2f} ({q['ns_min']:.2f}..{q['ns_max']:.2f}) | {ratio} | "
              f"{100 * m['net_s'] / seconds:.2f} % | {100 * q['net_s'] / seconds:.2f} % |")

    p("| N | MSS1D ns/mass/sample | pmpd~ ns/mass/sample | ratio pmpd~/MSS1D | MSS1D share of one core | "
      "pmpd~ share of one core |")
    rows(res)
    p("\nns/mass/sample: median over rounds of (CPU(N) - CPU(2 masses)) / (N x samples), "
      "in brackets min..max over rounds. Share of one core: median net CPU s / audio s.\n")

    if res_corr:
        p("Set-up-corrected (median over rounds of [CPU(N, 10 s) - CPU(N, 64 samples)] - "
          "[CPU(2, 10 s) - CPU(2, 64 samples)], / (N x (samples - 64))):\n")
        p("| N | MSS1D ns/mass/sample | pmpd~ ns/mass/sample | ratio | MSS1D share | pmpd~ share |")
        rows(res_corr)
        p("")

    if perf_ok:
        p(f"CPU time inside the DSP code of the same renders (perf record, cpu-clock, {args.perf_rounds} rounds; "
          "MSS.so in scsynth = MSSUnit<1>::run with the engine inlined, pmpd~.pd_linux in Pd = "
          "pmpd_tilde_perform), median ns/mass/sample:\n")
        p("| N | MSS1D | pmpd~ | ratio of medians | median of per-round ratios (min..max) | MSS1D share | "
          "pmpd~ share |")
        p("|---:|---:|---:|---:|---:|---:|---:|")
        for n in sizes:
            m, q = statistics.median(perf_ns["mss"][n]), statistics.median(perf_ns["pd"][n])
            pr = [b / a for a, b in zip(perf_ns["mss"][n], perf_ns["pd"][n]) if a > 0]
            p(f"| {n} | {m:.2f} | {q:.2f} | {q / m:.2f} | {statistics.median(pr):.2f} ({min(pr):.2f}..{max(pr):.2f}) | "
              f"{100 * m * n * samples * 1e-9 / seconds:.2f} % | {100 * q * n * samples * 1e-9 / seconds:.2f} % |")
        p("")

    # What a user pays for one render, start-up and model set-up included (issue 16's
    # whole-render target): medians of the whole programs, nothing subtracted.
    p("Whole renders, set-up included (median whole-program CPU s and wall s; ratio pmpd~/MSS1D):\n")
    stock = "mss0" in progs
    p("| N | MSS1D CPU s | pmpd~ CPU s | CPU ratio | MSS1D wall s | pmpd~ wall s | wall ratio |"
      + (" MSS1D stock start-up CPU s / wall s | its CPU ratio / wall ratio |" if stock else ""))
    p("|---:|---:|---:|---:|---:|---:|---:|" + ("---:|---:|" if stock else ""))
    for n in models:
        mc, pc = statistics.median(cost["mss"][n]), statistics.median(cost["pd"][n])
        mw, pw = statistics.median(wall["mss"][n]), statistics.median(wall["pd"][n])
        extra = ""
        if stock:
            sc, sw = statistics.median(cost["mss0"][n]), statistics.median(wall["mss0"][n])
            extra = f" {sc:.3f} / {sw:.2f} | {pc / sc:.2f} / {pw / sw:.2f} |"
        p(f"| {n} | {mc:.3f} | {pc:.3f} | {pc / mc:.2f} | {mw:.2f} | {pw:.2f} | {pw / mw:.2f} |" + extra)
    p("")

    p("Raw whole-program CPU seconds per round (MSS | Pd):\n")
    p("| N | MSS1D (bin/mss-pmpd) | pmpd~ (pmpd_render.py) |")
    p("|---:|---|---|")
    for n in models:
        p(f"| {n} | {' '.join(f'{c:.3f}' for c in cost['mss'][n])} | {' '.join(f'{c:.3f}' for c in cost['pd'][n])} |")
    p("")

    if args.setup_check:
        p("Set-up check: the same models rendered for 64 samples only (median CPU s over rounds; the "
          "difference to N=2 is the model set-up cost that the 2-mass baseline leaves in the net figures):\n")
        p("| N | MSS1D | MSS1D - N=2 | pmpd~ | pmpd~ - N=2 |")
        p("|---:|---:|---:|---:|---:|")
        for n in models:
            ms, ps = statistics.median(setup["mss"][n]), statistics.median(setup["pd"][n])
            p(f"| {n} | {ms:.3f} | {ms - statistics.median(setup['mss'][BASE]):+.3f} | {ps:.3f} | "
              f"{ps - statistics.median(setup['pd'][BASE]):+.3f} |")
        p("")

    if driver:
        p(f"Start-up-free engine driver (bench/mss_string_driver.cpp, median of {args.driver_reps} repetitions):\n")
        p("| N | CPU s | ns/mass/sample | net of the N=2 run, /(N-2) | share of one core |")
        p("|---:|---:|---:|---:|---:|")
        p(f"| {BASE} | {driver[BASE]['median']:.4f} | {driver[BASE]['median'] / (BASE * samples) * 1e9:.2f} | - | "
          f"{100 * driver[BASE]['median'] / seconds:.3f} % |")
        for n in sizes:
            d = driver[n]
            p(f"| {n} | {d['median']:.4f} | {d['ns']:.2f} | {d['ns_net']:.2f} | {100 * d['median'] / seconds:.2f} % |")
        p("")

    p("Growth with N (median ns/mass/sample; linear cost = constant per-mass cost):\n")
    head = "| | " + " | ".join(f"N={n}" for n in sizes) + " |"
    p(head)
    p("|---|" + "---:|" * len(sizes))
    p("| MSS1D (scsynth) | " + " | ".join(f"{res[n]['mss']['ns']:.2f}" for n in sizes) + " |")
    p("| pmpd~ (Pd) | " + " | ".join(f"{res[n]['pd']['ns']:.2f}" for n in sizes) + " |")
    if res_corr:
        p("| MSS1D, set-up-corrected | " + " | ".join(f"{res_corr[n]['mss']['ns']:.2f}" for n in sizes) + " |")
        p("| pmpd~, set-up-corrected | " + " | ".join(f"{res_corr[n]['pd']['ns']:.2f}" for n in sizes) + " |")
    if perf_ok:
        p("| MSS1D, perf (MSS.so) | " + " | ".join(f"{statistics.median(perf_ns['mss'][n]):.2f}" for n in sizes) + " |")
        p("| pmpd~, perf (pmpd~.pd_linux) | " + " | ".join(f"{statistics.median(perf_ns['pd'][n]):.2f}" for n in sizes) + " |")
    if driver:
        p("| MSS engine driver | " + " | ".join(f"{driver[n]['ns']:.2f}" for n in sizes) + " |")
    p("")

    p(f"Agreement (last round, max |MSS1D - pmpd~| / peak, accepted below {AGREE_TOL:g}):\n")
    p("| N | frames | peak | max abs diff | relative | ok |")
    p("|---:|---:|---:|---:|---:|---|")
    ok_all = True
    for n in models:
        a = agree[n]
        ok = a["frames"][0] == a["frames"][1] == samples and a["rel"] < AGREE_TOL
        ok_all &= ok
        p(f"| {n} | {a['frames'][0]} / {a['frames'][1]} | {a['peak']:.6g} | {a['max_abs_diff']:.3g} | "
          f"{a['rel']:.2e} | {'yes' if ok else 'NO'} |")
    if driver:
        same = all(driver[n]["vs_mss"]["identical"] for n in sizes)
        p(f"\nDriver output vs bin/mss-pmpd render: "
          + ", ".join(f"N={n}: {'identical' if driver[n]['vs_mss']['identical'] else 'max diff %.3g' % driver[n]['vs_mss']['max_abs_diff']}"
                      for n in sizes) + ("" if same else " (NOT identical)"))
    if "mss0" in progs:
        st = {n: compare(read_wav(os.path.join(out, f"mss{n}.wav")), read_wav(os.path.join(out, f"mss0{n}.wav")))
              for n in models}
        p("\nRenders with the lean and the stock sclang start-up: "
          + ", ".join(f"N={n}: {'identical' if st[n]['identical'] else 'max diff %.3g' % st[n]['max_abs_diff']}"
                      for n in models))
    p("")

    if args.json:
        with open(args.json, "w") as f:
            json.dump(dict(info=info, samples=samples, rounds=args.rounds, sizes=sizes, cost=cost, wall=wall, setup=setup, perf_ns=perf_ns,
                           result=res, result_corrected=res_corr, agreement=agree, driver=driver, elapsed_s=elapsed), f, indent=1)
    return 0 if ok_all else 1


if __name__ == "__main__":
    sys.exit(main())
