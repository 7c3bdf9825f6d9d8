#!/bin/bash
# Realtime soak: jackd (dummy driver, no audio device) + a realtime scsynth driven by
# bench/soak.scd for DURATION seconds (default 600). Prints the result line and writes it
# to RESULT_FILE if given. Its own jackd server name and UDP port (MSS_SOAK_PORT), so
# runs side by side do not collide. ctest runs a 30 s version (soak.smoke).
# usage: bench/soak.sh [DURATION] [RESULT_FILE]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
duration=${1:-600}
result=${2:-}
export MSS_BUILD_DIR=${MSS_BUILD_DIR:-$here/../build}
export JACK_NO_AUDIO_RESERVATION=1
jackd --no-realtime -n mss-soak-$$ -d dummy -r 48000 -p 256 > /dev/null 2>&1 &
jack=$!
trap 'kill $jack 2> /dev/null || true' EXIT
export JACK_DEFAULT_SERVER=mss-soak-$$
export MSS_SOAK_PORT=${MSS_SOAK_PORT:-$((59400 + $$ % 2000))}
sleep 1
log=$(mktemp)
MSS_SCLANG_TIMEOUT=$((duration + 240)) "$here/../scripts/sclang-run" "$here/soak.scd" "$duration" $result > "$log" 2>&1 || true
grep -E "^FAIL|^baseline|^budget|^after|^duration_s|passed|ERROR" "$log" || tail -30 "$log"
grep -qE "^1 passed, 0 failed$" "$log"
