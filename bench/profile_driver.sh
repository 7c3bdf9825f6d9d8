#!/bin/bash
# Where MSS1D's time goes: profiles the engine driver (bench/mss_string_driver.cpp) on
# the N-mass benchmark string with perf (hot source lines and instructions) and, with
# --callgrind, valgrind's callgrind (instruction counts; slow, so a 48000-sample run).
#   bench/profile_driver.sh [N] [--callgrind]          (default N = 1024)
# Output in bench/out/profile/.
set -eu
. "$(dirname "$0")/bench_common.sh"
src="$repo/plugins/engine/mss_network.hpp"
n=1024
callgrind=0
for a in "$@"; do
    case "$a" in
        --callgrind) callgrind=1 ;;
        *) n=$a ;;
    esac
done
dir="$here/out/profile"
mkdir -p "$dir"
exe="$dir/mss_string_driver_g"
compile_driver "$here/mss_string_driver.cpp" "$exe" -g # the plugin's flags, plus symbols
"$exe" "$n" 480000 3 | tail -1
perf record -q -o "$dir/perf.data" -F 4000 "$exe" "$n" 480000 3 > /dev/null 2>&1
sym='(anonymous namespace)::runBlock'
perf annotate -i "$dir/perf.data" --stdio -l -s "$sym" > "$dir/annotate.txt" 2> /dev/null || true
# perf's per-source-line summary of the engine, hottest first, with the code of each line.
awk '/^Sorted summary/ { on = 1; next } on && /Percent \|/ { exit } on && /mss_network.hpp:/ { print }' \
    "$dir/annotate.txt" | while read -r pct loc; do
    line=${loc##*:}
    printf '%6s %-20s %s\n' "$pct" "$loc" "$(sed -n "${line}p" "$src" | sed 's/^ *//')"
done > "$dir/hot_lines.txt"
echo "perf: $dir/annotate.txt (instructions); hot source lines (% of samples):"
cat "$dir/hot_lines.txt"
if [ "$callgrind" = 1 ]; then
    valgrind --tool=callgrind --dump-instr=yes --callgrind-out-file="$dir/callgrind.out" \
        "$exe" "$n" 48000 1 > /dev/null 2> "$dir/callgrind.log"
    callgrind_annotate --auto=yes "$dir/callgrind.out" > "$dir/callgrind.txt" 2>&1 || true
    echo "callgrind: $dir/callgrind.txt (Ir per source line)"
    grep -E '^ *[0-9,]+ .*(for \(int i|float|f\[|v\[|x\[)' "$dir/callgrind.txt" | sort -t' ' -k1,1 -rn | head -20 || true
fi
