#!/bin/bash
# sclang as a live client, before and after, side by side in one run (issue 15, item 3;
# bench/REPORT_sclang.md): the classes of BEFORE (a git revision, default main) against
# this checkout's, each in its own sclang with its own scsynth beside a jackd (dummy).
#   bench/run_bench_sclang.sh [BEFORE] [REPS]
# Writes bench/out/sclang/results.tsv and a Markdown table (also on stdout).
set -eu
. "$(dirname "$0")/bench_common.sh"
before=${1:-main}
reps=${2:-5}
out="$here/out/sclang"
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# "before": that revision's classes, exported (no worktree: nothing to clean up in git)
git -C "$repo" archive "$before" classes | tar -x -C "$tmp"
: > "$out/results.tsv"
export MSS_SCLANG_TIMEOUT=${MSS_SCLANG_TIMEOUT:-3000}
MSS_SCLANG_REPO_CLASSES=0 MSS_SCLANG_INCLUDE="$tmp/classes" \
    "$repo/scripts/with-jackd" "$repo/scripts/sclang-run" "$here/bench_sclang.scd" before "$out/results.tsv" "$reps" \
    | grep -E "^before" || true
"$repo/scripts/with-jackd" "$repo/scripts/sclang-run" "$here/bench_sclang.scd" after "$out/results.tsv" "$reps" \
    | grep -E "^after" || true
python3 - "$out/results.tsv" "$before" <<'PY' | tee "$out/results.md"
import sys, collections
rows = [l.rstrip("\n").split("\t") for l in open(sys.argv[1]) if l.strip()]
by = collections.OrderedDict()
for label, case, what, wall, cpu, reps, floats, msgs in rows:
    by.setdefault((case, what), {})[label] = (float(wall), float(cpu), floats, msgs)
print("| model | measure | before (%s): median wall s / CPU s | after: median wall s / CPU s | speed-up (wall) | floats | messages before / after |" % sys.argv[2])
print("|---|---|---|---|---|---|---|")
for (case, what), d in by.items():
    b, a = d.get("before"), d.get("after")
    if not (a and b):
        continue
    msgs = "%s / %s" % (b[3], a[3]) if a[3] else ""
    print("| %s | %s | %.4f / %.3f | %.4f / %.3f | %.0fx | %s | %s |" % (case, what, b[0], b[1], a[0], a[1], b[0] / max(a[0], 1e-9), a[2], msgs))
PY
