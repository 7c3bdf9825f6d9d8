#!/bin/bash
# MSS1D (scsynth NRT) vs pmpd~ (Pd batch) on a 1D string of N masses; see bench/REPORT.md.
#   bench/run_bench.sh [bench_network.py options]     e.g. --rounds 5 --sizes 16,128,1024
# Writes bench/out/results.md (the Markdown tables, also on stdout), bench/out/results.json
# (every raw number) and keeps scenes, renders and logs in bench/out/.
# Needs: the plugin built in build/ (built here if missing), sclang/scsynth, pd + pd-pmpd,
# python3, g++ (for the engine driver; --no-driver skips it).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
repo=$(dirname "$here")
export MSS_BUILD_DIR="${MSS_BUILD_DIR:-$repo/build}"
if [ ! -f "$MSS_BUILD_DIR/plugins/MSS.so" ]; then
    echo "run_bench: building the plugin in $MSS_BUILD_DIR" >&2
    cmake --build "$MSS_BUILD_DIR" -j2 >&2
fi
mkdir -p "$here/out"
python3 "$here/bench_network.py" --out "$here/out" --json "$here/out/results.json" "$@" | tee "$here/out/results.md"
exit "${PIPESTATUS[0]}"
