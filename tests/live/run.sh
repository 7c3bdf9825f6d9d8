#!/bin/bash
# Runs a live server test (default live_server.scd; or the script named) beside a jackd
# with the dummy driver (scripts/with-jackd).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
# a port of its own, so that checkouts tested side by side do not collide
export MSS_LIVE_PORT=${MSS_LIVE_PORT:-$((57300 + $$ % 2000))}
log=$(mktemp)
"$here/../../scripts/with-jackd" "$here/../../scripts/sclang-run" "$here/${1:-live_server.scd}" > "$log" 2>&1 || true
grep -E "FAIL|passed|ERROR" "$log" || tail -20 "$log"
grep -qE "^[0-9]+ passed, 0 failed$" "$log"
