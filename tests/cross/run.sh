#!/bin/bash
# cross.aarch64, cross.windows: the CI-sized part of `make cross-test`, in `make test`.
# Cross-builds the regular kernels' engine tests (MSSString, MSSMembrane: tests/engine/
# test_string.cpp, test_membrane.cpp, every kernel variant against the MSS1D model) from
# the target's toolchain file and runs a subset of them on it: under qemu-aarch64-static
# (aarch64: the NEON variant) or wine (Windows: SSE2, AVX2 and AVX-512 as the CPU has them,
# with the Windows x64 stack's alignment).
#   run.sh BUILD_DIR aarch64|windows     (the cross-build goes into BUILD_DIR/cross-TARGET)
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
target=$2
case "$target" in
aarch64) toolchain=aarch64-linux-gnu ;;
windows) toolchain=x86_64-w64-mingw32 ;;
*) echo "run.sh: unknown target $target" >&2; exit 2 ;;
esac
build=$1/cross-$target
cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release -DMSS_SUPERNOVA=OFF \
    -DCMAKE_TOOLCHAIN_FILE="$repo/cmake/toolchains/$toolchain.cmake" > "$build.configure.log" 2>&1 ||
    { cat "$build.configure.log"; exit 1; }
cmake --build "$build" --target mss_engine_tests_regular -j2 > "$build.build.log" 2>&1 ||
    { tail -50 "$build.build.log"; exit 1; }
# A filtered subset, seconds on an idle machine: every kernel variant against the network
# model, without the three largest membranes and the tuning tests (no kernel code in them).
export GTEST_FILTER='String.*:Membrane.*:-Membrane.IdenticalToNetworkEveryBorderCombination:Membrane.IdenticalToNetworkFixedEdges:Membrane.LargeGridIdenticalToNetwork'
# One retry: the emulator itself sometimes fails to start (wine has exited in 0.01 s with
# no output, the same binary passing at once when run again); a real failure fails twice.
cd "$build" && ctest -R '^engine\.regular$' --output-on-failure --repeat until-pass:2
