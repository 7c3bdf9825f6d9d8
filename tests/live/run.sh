#!/bin/bash
# Starts jackd with the dummy driver (no audio device needed), runs the live server test.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
export JACK_NO_AUDIO_RESERVATION=1
jackd --no-realtime -n mss-live-$$ -d dummy -r 48000 -p 256 > /dev/null 2>&1 &
jack=$!
trap 'kill $jack 2> /dev/null || true' EXIT
export JACK_DEFAULT_SERVER=mss-live-$$
# a port of its own, so that checkouts tested side by side do not collide
export MSS_LIVE_PORT=${MSS_LIVE_PORT:-$((57300 + $$ % 2000))}
sleep 1
log=$(mktemp)
"$here/../../scripts/sclang-run" "$here/live_server.scd" > "$log" 2>&1 || true
grep -E "FAIL|passed|ERROR" "$log" || tail -20 "$log"
grep -qE "^[0-9]+ passed, 0 failed$" "$log"
