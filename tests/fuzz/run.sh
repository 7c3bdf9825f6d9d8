#!/bin/bash
# Runs one fuzz harness over its seed corpus for SECONDS, keeping what it finds out of
# the repository (new inputs and crash reproducers go to a temporary folder; new inputs
# are kept there with MSS_FUZZ_KEEP=1, for merging into the corpus: README.md).
# Exit status non-zero on a crash, hang, leak or sanitizer report.
# usage: run.sh HARNESS CORPUS_DIR SECONDS [libFuzzer options...]
set -u
harness=$1 corpus=$2 seconds=$3
shift 3
work=$(mktemp -d /tmp/mss-fuzz.XXXXXX)
mkdir -p "$work/new"
"$harness" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$work/" "$@" "$work/new" "$corpus" > "$work/log" 2>&1
rc=$?
grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|^Done|ERROR|SUMMARY|engine promise" "$work/log"
if [ $rc -ne 0 ]; then
    tail -60 "$work/log"
    echo "FAILED: $(basename "$harness") exit $rc; reproducers in $work (run the harness on a file to replay)"
    exit $rc
fi
echo "$(basename "$harness"): no crash, hang or sanitizer report in ${seconds} s"
if [ -n "${MSS_FUZZ_KEEP:-}" ]; then
    echo "$(ls "$work/new" | wc -l) new inputs kept in $work/new"
else
    rm -rf "$work"
fi
