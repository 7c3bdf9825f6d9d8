#!/bin/bash
# The regular kernels on aarch64, under qemu-aarch64-static: the NEON variant (GNU vectors,
# what the aarch64 plugins run) against the portable lanes (-DMSS_PORTABLE_VECTORS, the
# plain loop the compiler vectorises itself) and the generic network (MSS1D), on the same
# string and membrane (bench/mss_regular_driver.cpp, cross-compiled with the plugins'
# flags). Under emulation absolute times mean nothing about a real board, so only ratios
# are printed: each kernel's CPU time over the portable loop's (below 1: faster), and the
# largest difference of the NEON output from the network's (0: the same samples).
#   bench/run_bench_aarch64.sh [SAMPLES [REPS]]     (default 9600 samples, median of 3)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/.." && pwd)
samples=${1:-9600} reps=${2:-3}
cxx=aarch64-linux-gnu-g++ qemu=qemu-aarch64-static
for tool in "$cxx" "$qemu"; do
    command -v "$tool" > /dev/null || { echo "needs $tool (scripts/setup-debian.sh installs it)" >&2; exit 1; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
flags=(-O3 -DNDEBUG -std=c++17 -ffp-contract=off -fno-math-errno -Wno-psabi -I "$repo/plugins/engine")
"$cxx" "${flags[@]}" "$here/mss_regular_driver.cpp" -o "$tmp/neon"
"$cxx" "${flags[@]}" -DMSS_PORTABLE_VECTORS "$here/mss_regular_driver.cpp" -o "$tmp/portable"
run() { "$qemu" -L /usr/aarch64-linux-gnu "$@"; }
echo "# aarch64 under qemu: CPU time / the portable loop's (same scene), samples $samples, median of $reps"
echo "# scene kernel ratio_to_portable"
for scene in "string 64" "string 512" "membrane 16 16" "membrane 32 32"; do
    # shellcheck disable=SC2086
    run "$tmp/neon" $scene "$samples" "$reps" > "$tmp/neon.txt"
    # shellcheck disable=SC2086
    run "$tmp/portable" $scene "$samples" "$reps" > "$tmp/portable.txt"
    base=$(awk '$1 == "regular-portable" { print $2 }' "$tmp/portable.txt")
    base_hz=$(awk '$1 == "regular-hz-portable" { print $2 }' "$tmp/portable.txt")
    awk -v scene="${scene// /-}" -v base="$base" -v base_hz="$base_hz" '
        $1 == "regular-neon" { printf "%s neon %.3f\n", scene, $2 / base }
        $1 == "regular-hz-neon" { printf "%s neon-hz %.3f\n", scene, $2 / base_hz }
        $1 == "network" { printf "%s network %.3f\n", scene, $2 / base }
        $1 == "agreement" { printf "%s neon_vs_network max_abs_diff %s\n", scene, $3 }' "$tmp/neon.txt"
done
