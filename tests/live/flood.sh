#!/bin/bash
# Runs the query-flood test (query_flood.scd) on a realtime SERVER (scsynth or supernova)
# beside a jackd of its own with the dummy driver (scripts/with-jackd).
#   tests/live/flood.sh scsynth|supernova
set -eu
here=$(cd "$(dirname "$0")" && pwd)
export MSS_LIVE_PORT=${MSS_LIVE_PORT:-$((55300 + $$ % 2000))}
log=$(mktemp)
"$here/../../scripts/with-jackd" "$here/../../scripts/sclang-run" "$here/query_flood.scd" "${1:-scsynth}" > "$log" 2>&1 || true
grep -E "FAIL|passed|ERROR|baseline|after:|replies received|creation flood|did not apply" "$log" || tail -20 "$log"
grep -qE "^[0-9]+ passed, 0 failed$" "$log"
