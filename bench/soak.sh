#!/bin/bash
# Realtime soak: a realtime scsynth driven by bench/soak.scd for DURATION seconds
# (default 600), beside a jackd of its own with the dummy driver (scripts/with-jackd), on
# a UDP port of its own (MSS_SOAK_PORT), so runs side by side do not collide. Prints the
# result line and writes it to RESULT_FILE if given. ctest runs a 30 s version (soak.smoke).
# usage: bench/soak.sh [DURATION] [RESULT_FILE]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
duration=${1:-600}
result=${2:-}
export MSS_BUILD_DIR=${MSS_BUILD_DIR:-$here/../build}
export MSS_SOAK_PORT=${MSS_SOAK_PORT:-$((59400 + $$ % 2000))}
log=$(mktemp)
MSS_SCLANG_TIMEOUT=$((duration + 240)) "$here/../scripts/with-jackd" "$here/../scripts/sclang-run" \
    "$here/soak.scd" "$duration" $result > "$log" 2>&1 || true
grep -E "^FAIL|^baseline|^budget|^after|^duration_s|passed|ERROR" "$log" || tail -30 "$log"
grep -qE "^1 passed, 0 failed$" "$log"
