#!/bin/bash
# Runs the sclang UnitTests in tests/sclang/ignore/classes headlessly; prints "N passed, N failed".
# MSS_TESTS=ClassA,ClassB runs only those test classes.
# The folder is named `ignore` because sclang skips folders of that name when it compiles a
# Quark (`Quarks.install` of this repository): the test classes stay out of a user's library.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
export MSS_SCLANG_INCLUDE="$here/ignore/classes"
export MSS_SCLANG_TIMEOUT=${MSS_SCLANG_TIMEOUT:-500}
# a log of its own: the scsynth and supernova runs may run side by side
log=$(mktemp "${TMPDIR:-/tmp}/mss-sclang-tests.XXXXXX")
trap 'rm -f "$log"' EXIT
"$here/../../scripts/sclang-run" "$here/run_tests.scd" 2>&1 | grep -v -E '^(	Compiling|	Found|compiling|Read |NumPrim|QStandardPaths|Sandboxing|WebEngine|localhost :|internal :|-> )' | tee "$log"
grep -qE '^[0-9]+ passed, 0 failed$' "$log"
