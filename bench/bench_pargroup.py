#!/usr/bin/env python3
"""Multi-core on supernova: a ParGroup of independent MSS1D models on a realtime supernova
(jackd with the dummy driver) with 1 and with 2 DSP threads (-T). Throughput ratio =
median DSP load with 1 thread / median DSP load with 2 threads: how much more of the same
work the server can take with 2 threads (2.0 would be perfect scaling on 2 cores).

usage: bench_pargroup.py [--num 8] [--masses 256] [--seconds 20] [--rounds 5] [--report FILE]

Method (the machine is shared): each run (bench/pargroup_rt.scd) boots supernova, plays
NUM strings of MASSES masses in one ParGroup, waits 3 s, then reads the server's average
DSP load (/status) once a second for SECONDS and takes the median; 1- and 2-thread runs
alternate (1 2 2 1 1 2 ...), medians over rounds. Each run also reports the CPU time of
every server thread over the window (from /proc), which shows the ParGroup's work spread
over the threads: all threads' CPU time / the busiest thread's is the speed-up that split
allows where both cores are free (on a shared machine the DSP load also counts the time
the server waits for a core). Not in NRT: supernova 3.13's NRT mode computed a ParGroup on one thread
with -T 2 (per-thread CPU 0.50 s and 0.02 s in a probe), so it cannot show scaling.
"""
import argparse
import os
import re
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)


def run(threads, num, masses, seconds, port):
    env = dict(os.environ, MSS_BENCH_PORT=str(port),
               MSS_BUILD_DIR=os.environ.get("MSS_BUILD_DIR", os.path.join(REPO, "build")))
    r = subprocess.run([os.path.join(REPO, "scripts", "with-jackd"), os.path.join(REPO, "scripts", "sclang-run"),
                        os.path.join(HERE, "pargroup_rt.scd"), str(threads), str(num), str(masses), str(seconds)],
                       capture_output=True, text=True, env=env, timeout=seconds + 120)
    m = re.search(r"^threads (\d+) load ([0-9.]+) thread_cpu \[(.*)\]", r.stdout, re.M)
    if not m:
        sys.stdout.write(r.stdout[-3000:])
        raise SystemExit("pargroup_rt.scd failed")
    return float(m.group(2)), [float(x) for x in m.group(3).replace(",", " ").split()]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--num", type=int, default=8)
    ap.add_argument("--masses", type=int, default=256)
    ap.add_argument("--seconds", type=int, default=20)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--report")
    a = ap.parse_args()
    port = 58500 + os.getpid() % 1000
    load = {1: [], 2: []}
    split = []  # 2 threads: CPU time of all server threads / of the busiest one
    for r in range(a.rounds):
        for t in ((1, 2) if r % 2 == 0 else (2, 1)):
            value, per_thread = run(t, a.num, a.masses, a.seconds, port)
            load[t].append(value)
            if t == 2 and per_thread:
                split.append(sum(per_thread) / max(per_thread))
            print("round %d, %d thread(s): median DSP load %.1f %%, CPU s per server thread %s"
                  % (r, t, value, " ".join("%.2f" % x for x in per_thread)), flush=True)
    med = {t: statistics.median(load[t]) for t in (1, 2)}
    ratio = med[1] / med[2]
    per_round = [load[1][i] / load[2][i] for i in range(a.rounds)]
    lines = ["| DSP threads | median DSP load (min..max over rounds) |", "| --- | --- |"]
    for t in (1, 2):
        lines.append("| %d | %.1f %% (%.1f..%.1f) |" % (t, med[t], min(load[t]), max(load[t])))
    summary = ("%d MSS1D strings of %d masses in one ParGroup, realtime supernova, %d rounds of %d s: "
               "throughput with 2 threads / 1 thread = %.2f (per round %s); with 2 threads the CPU time of all "
               "server threads / the busiest one = %.2f (median; the speed-up this split allows on 2 free cores)"
               % (a.num, a.masses, a.rounds, a.seconds, ratio, ", ".join("%.2f" % x for x in per_round),
                  statistics.median(split) if split else 0.0))
    print("\n".join(lines))
    print(summary)
    if a.report:
        with open(a.report, "w") as f:
            f.write("\n".join(lines) + "\n\n" + summary + "\n")


if __name__ == "__main__":
    main()
