#!/bin/bash
# The linear links' two-pass kernel against today's one-link-at-a-time loop on 2D meshes,
# 3D lattices, a random 2D network and 200 masses all to all, side by side in one run
# (bench/mss_linkkernel_driver.cpp; report in bench/REPORT.md, "Two-pass link kernel").
# bench/run_bench_linkkernel.sh [SECONDS_OF_WORK_PER_TIMING [REPS [SCENE_NAME_PART | sweep | masses]]]
# (sweep: the size sweep of issue 16 item 4, grid order and shuffled, ~500 to 32,768 masses;
# masses: the masses' update alone, the scalar path against each instruction set, REPORT.md
# "The masses' update and DEnv per instruction set")
# Writes bench/out/linkkernel/results.md (also on stdout).
set -eu
. "$(dirname "$0")/bench_common.sh"
out="$here/out/linkkernel"
mkdir -p "$out"
compile_driver "$here/mss_linkkernel_driver.cpp" "$out/mss_linkkernel_driver"
{
    echo "<!-- $(date -u) nproc=$(nproc) load=$(cut -d' ' -f1-3 /proc/loadavg) $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2) -->"
    "$out/mss_linkkernel_driver" "${1:-0.3}" "${2:-7}" ${3:+"$3"}
    echo "<!-- load at the end: $(cut -d' ' -f1-3 /proc/loadavg) -->"
} | tee "$out/results.md"
