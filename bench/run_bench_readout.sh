#!/bin/bash
# Readout cost: 200 elements read out vs the model alone (bench/mss_readout_driver.cpp;
# report in bench/REPORT_readout.md). bench/run_bench_readout.sh [SAMPLES [REPS]]
# Writes bench/out/readout/results.txt (also on stdout).
set -eu
. "$(dirname "$0")/bench_common.sh"
out="$here/out/readout"
mkdir -p "$out"
compile_driver "$here/mss_readout_driver.cpp" "$out/mss_readout_driver"
{
    echo "# $(date -u) nproc=$(nproc) load=$(cut -d' ' -f1-3 /proc/loadavg)"
    echo "# scene variant median_cpu_s ns_per_sample extra_ns_per_element_sample ratio_to_model"
    "$out/mss_readout_driver" "${1:-480000}" "${2:-5}"
    echo "# load at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
} | tee "$out/results.txt"
