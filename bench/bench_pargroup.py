#!/usr/bin/env python3
"""Multi-core on supernova: a ParGroup of independent MSS1D models rendered in NRT with 1
and with 2 DSP threads (supernova -T). Throughput ratio = wall time with 1 thread / wall
time with 2 threads (2.0 would be perfect scaling on 2 cores).

usage: bench_pargroup.py [--num 8] [--masses 256] [--seconds 10] [--rounds 5] [--report FILE]

Method (the machine is shared): the 1- and 2-thread renders alternate (1 2 2 1 1 2 ...),
medians over rounds; wall time and CPU time (user + system, os.wait4) of each render;
the same score with 0 strings gives the start-up cost, subtracted. Both thread counts
must render the same samples (the models are independent, so the order of their
computation cannot change a sample).
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
BUILD = os.environ.get("MSS_BUILD_DIR", os.path.join(REPO, "build"))
sys.path.insert(0, os.path.join(REPO, "tests", "tools"))
from wavio import read_wav  # noqa: E402


def write_score(path, num, masses, seconds):
    r = subprocess.run([os.path.join(REPO, "scripts", "sclang-run"), os.path.join(HERE, "pargroup_score.scd"),
                        path, str(num), str(masses), str(seconds)], capture_output=True, text=True)
    if "score written" not in r.stdout:
        sys.stdout.write(r.stdout[-3000:])
        raise SystemExit("pargroup_score.scd failed")


def render(score, out, threads):
    cmd = ["supernova", "-N", score, "_", out, "48000", "WAV", "float", "-o", "2", "-i", "0",
           "-T", str(threads), "-m", "65536", "-D", "0",
           "-U", os.path.join(BUILD, "plugins") + ":/usr/lib/SuperCollider/plugins"]
    start = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.monotonic() - start
    if status != 0:
        raise SystemExit("supernova failed: " + " ".join(cmd))
    return wall, usage.ru_utime + usage.ru_stime


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--num", type=int, default=8)
    ap.add_argument("--masses", type=int, default=256)
    ap.add_argument("--seconds", type=float, default=10)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--report")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="mss-pargroup-")
    score, empty = os.path.join(tmp, "score.osc"), os.path.join(tmp, "empty.osc")
    write_score(score, a.num, a.masses, a.seconds)
    write_score(empty, 0, a.masses, a.seconds)
    wall = {1: [], 2: []}
    cpu = {1: [], 2: []}
    base = {1: [], 2: []}
    for r in range(a.rounds):
        order = (1, 2) if r % 2 == 0 else (2, 1)
        for t in order:
            w0, _ = render(empty, os.path.join(tmp, "empty%d.wav" % t), t)
            w, c = render(score, os.path.join(tmp, "out%d.wav" % t), t)
            base[t].append(w0)
            wall[t].append(w - w0)
            cpu[t].append(c)
            print("round %d, %d thread(s): %.2f s wall (start-up %.2f s), %.2f s CPU" % (r, t, w, w0, c), flush=True)
    one, two = read_wav(os.path.join(tmp, "out1.wav")), read_wav(os.path.join(tmp, "out2.wav"))
    same = one == two
    med = {t: statistics.median(wall[t]) for t in (1, 2)}
    ratio = med[1] / med[2]
    per_round = [wall[1][i] / wall[2][i] for i in range(a.rounds)]
    lines = [
        "| threads | median net wall time (min..max) | median CPU time |",
        "| --- | --- | --- |",
    ]
    for t in (1, 2):
        lines.append("| %d | %.2f s (%.2f..%.2f) | %.2f s |" % (t, med[t], min(wall[t]), max(wall[t]),
                                                              statistics.median(cpu[t])))
    text = "\n".join(lines)
    summary = ("%d MSS1D strings of %d masses in one ParGroup, %.0f s of audio at 48 kHz, %d rounds: "
               "throughput with 2 threads / 1 thread = %.2f (per round %s); identical samples: %s"
               % (a.num, a.masses, a.seconds, a.rounds, ratio, ", ".join("%.2f" % x for x in per_round), same))
    print(text)
    print(summary)
    if a.report:
        with open(a.report, "w") as f:
            f.write(text + "\n\n" + summary + "\n")
    if not same:
        raise SystemExit("FAILED: 1 and 2 threads rendered different samples")


if __name__ == "__main__":
    main()
