# Sourced by bench/run_bench*.sh and bench/profile_driver.sh: the paths, the plugin
# build and the engine-driver build they share.
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(dirname "$here")
export MSS_BUILD_DIR="${MSS_BUILD_DIR:-$repo/build}"

# need_plugin NAME.so: builds the plugins in $MSS_BUILD_DIR when NAME.so is not there.
need_plugin() {
    if [ ! -f "$MSS_BUILD_DIR/plugins/$1" ]; then
        echo "$(basename "$0"): building the plugins in $MSS_BUILD_DIR" >&2
        cmake --build "$MSS_BUILD_DIR" -j2 >&2
    fi
}

# compile_driver SRC EXE [FLAGS...]: an engine driver with the plugin's flags (CMake
# Release -O3 -DNDEBUG, the engine's -ffp-contract=off -fno-math-errno), as
# bench_network.compile_driver does it for the Python benchmarks.
compile_driver() {
    local src=$1 exe=$2
    shift 2
    "${CXX:-g++}" -O3 -DNDEBUG -std=c++17 -ffp-contract=off -fno-math-errno -Wno-psabi "$@" \
        -I "$repo/plugins/engine" "$src" -o "$exe"
}

# run_report SCRIPT.py OUTDIR [options]: runs a Python benchmark with --out OUTDIR and
# --json OUTDIR/results.json; its Markdown report goes to stdout and OUTDIR/results.md.
run_report() {
    local py=$1 out=$2
    shift 2
    mkdir -p "$out"
    python3 "$here/$py" --out "$out" --json "$out/results.json" "$@" | tee "$out/results.md"
    return "${PIPESTATUS[0]}"
}
