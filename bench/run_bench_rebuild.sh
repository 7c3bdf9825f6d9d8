#!/bin/bash
# What a structure edit costs the real-time thread with the two-pass link kernels on:
# the incidence rebuild against one step and a 64-sample block, addLink, delMass
# (bench/mss_rebuild_driver.cpp; report in bench/REPORT.md, "Live structure").
# bench/run_bench_rebuild.sh [REPS]
# Writes bench/out/rebuild/results.md (also on stdout).
set -eu
. "$(dirname "$0")/bench_common.sh"
out="$here/out/rebuild"
mkdir -p "$out"
compile_driver "$here/mss_rebuild_driver.cpp" "$out/mss_rebuild_driver"
{
    echo "<!-- $(date -u) nproc=$(nproc) load=$(cut -d' ' -f1-3 /proc/loadavg) $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2) -->"
    "$out/mss_rebuild_driver" "${1:-15}"
    echo "<!-- load at the end: $(cut -d' ' -f1-3 /proc/loadavg) -->"
} | tee "$out/results.md"
