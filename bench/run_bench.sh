#!/bin/bash
# MSS1D (scsynth NRT) vs pmpd~ (Pd batch) on a 1D string of N masses; see bench/REPORT.md.
#   bench/run_bench.sh [bench_network.py options]     e.g. --rounds 5 --sizes 16,128,1024
# Writes bench/out/results.md (the Markdown tables, also on stdout), bench/out/results.json
# (every raw number) and keeps scenes, renders and logs in bench/out/.
# Needs: the plugin built in build/ (built here if missing), sclang/scsynth, pd + pd-pmpd,
# python3, g++ (for the engine driver; --no-driver skips it).
set -eu
. "$(dirname "$0")/bench_common.sh"
need_plugin MSS.so
run_report bench_network.py "$here/out" "$@"
