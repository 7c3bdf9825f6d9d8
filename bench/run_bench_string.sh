#!/bin/bash
# MSSString / MSSMembrane vs MSS1D vs pmpd~ on the same strings and membranes; see
# bench/REPORT_string.md. bench/run_bench_string.sh [bench_string.py options]
# Writes bench/out/string/results.md (also on stdout) and results.json.
set -eu
. "$(dirname "$0")/bench_common.sh"
need_plugin MSSString.so
run_report bench_string.py "$here/out/string" "$@"
