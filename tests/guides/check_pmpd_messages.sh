#!/bin/bash
# The committed HelpSource/Guides/MSS_pmpd_Messages.schelp is what
# scripts/pmpd-messages-guide.scd writes from docs/pmpd-messages.tsv and the classes
# (run it and commit the file when this fails).
set -eu
repo=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
MSS_SCLANG_TIMEOUT=120 "$repo/scripts/sclang-run" "$repo/scripts/pmpd-messages-guide.scd" "$tmp/guide.schelp" > "$tmp/log" 2>&1 || { cat "$tmp/log"; exit 1; }
diff -u "$repo/HelpSource/Guides/MSS_pmpd_Messages.schelp" "$tmp/guide.schelp" \
    || { echo "FAIL: the pmpd messages guide is stale: run scripts/sclang-run scripts/pmpd-messages-guide.scd"; exit 1; }
echo "ok: the pmpd messages guide is current"
