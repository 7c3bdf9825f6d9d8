#!/bin/bash
# The full tuning grid of issue 18 item 1 (tests/engine/test_tuning_grid.cpp, whose
# `make test` part is a sample of it): 5760 strings and 6912 membranes, every combination
# of 16 to 1024 masses, every border, 20 Hz to the limit and above it, T60 0.05 to 30 s,
# hfLoss 0 to 1, inharm 0 to 0.01, loops 1 to 4, measured from rendered output. Takes
# some 20 to 40 minutes. Writes bench/out/tuning/grid.log and results.md (also on stdout);
# bench/REPORT_tuning.md is its summary. bench/run_bench_tuning.sh [String|Membrane]
set -eu
. "$(dirname "$0")/bench_common.sh"
out="$here/out/tuning"
mkdir -p "$out"
cmake --build "$MSS_BUILD_DIR" -j2 --target mss_engine_tests >&2
filter="TuningGrid.DISABLED_Full${1:-*}"
rc=0
MSS_TUNING_VERBOSE=1 "$MSS_BUILD_DIR/tests/mss_engine_tests" --gtest_also_run_disabled_tests \
    --gtest_filter="$filter" > "$out/grid.log" 2>&1 || rc=$?
python3 "$here/bench_tuning.py" "$out/grid.log" | tee "$out/results.md"
exit $rc
