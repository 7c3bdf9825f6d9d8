#!/bin/bash
# MSSString / MSSMembrane vs MSS1D vs pmpd~ on the same strings and membranes; see
# bench/REPORT_string.md. bench/run_bench_string.sh [bench_string.py options]
# Writes bench/out/string/results.md (also on stdout) and results.json.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
repo=$(dirname "$here")
export MSS_BUILD_DIR="${MSS_BUILD_DIR:-$repo/build}"
if [ ! -f "$MSS_BUILD_DIR/plugins/MSSString.so" ]; then
    echo "run_bench_string: building the plugins in $MSS_BUILD_DIR" >&2
    cmake --build "$MSS_BUILD_DIR" -j2 >&2
fi
mkdir -p "$here/out/string"
python3 "$here/bench_string.py" --out "$here/out/string" --json "$here/out/string/results.json" "$@" | tee "$here/out/string/results.md"
exit "${PIPESTATUS[0]}"
