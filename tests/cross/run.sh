#!/bin/bash
# cross.aarch64: the CI-sized part of `make cross-test`, in `make test`. Cross-builds the
# regular kernels' engine tests (MSSString, MSSMembrane: the NEON variant against the
# MSS1D model, tests/engine/test_string.cpp, test_membrane.cpp) for aarch64 from the
# toolchain file and runs a subset of them under qemu-aarch64-static.
#   run.sh BUILD_DIR     (the cross-build goes into BUILD_DIR/cross-aarch64)
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
build=$1/cross-aarch64
cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release -DMSS_SUPERNOVA=OFF \
    -DCMAKE_TOOLCHAIN_FILE="$repo/cmake/toolchains/aarch64-linux-gnu.cmake" > "$build.configure.log" 2>&1 ||
    { cat "$build.configure.log"; exit 1; }
cmake --build "$build" --target mss_engine_tests_regular -j2 > "$build.build.log" 2>&1 ||
    { tail -50 "$build.build.log"; exit 1; }
# A filtered subset, seconds on an idle machine: every kernel variant against the network
# model, without the three largest membranes and the tuning tests (no kernel code in them).
export GTEST_FILTER='String.*:Membrane.*:-Membrane.IdenticalToNetworkEveryBorderCombination:Membrane.IdenticalToNetworkFixedEdges:Membrane.LargeGridIdenticalToNetwork'
cd "$build" && ctest -R '^engine\.regular$' --output-on-failure
