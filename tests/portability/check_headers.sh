#!/bin/bash
# Every engine header, in one translation unit, compiles as strict ISO C++17
# (-pedantic-errors: no GNU extension the standard diagnoses; no variable-length array,
# which MSVC lacks) with GCC and clang, and with the cross compilers of cmake/toolchains/
# where installed (MinGW-w64: a strict-ANSI C library, no M_PI; aarch64: no x86 intrinsics).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
engine=$(cd "$here/../../plugins/engine" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# The headers that include Eigen (mss_modal, mss_implicit_factor) take ~20 s of CPU per
# compiler: GCC checks them; the others check the rest.
eigen=$(grep -l "include <Eigen/" "$engine"/*.hpp)
for h in "$engine"/*.hpp; do
    echo "#include \"$(basename "$h")\"" >> "$tmp/all_headers.cpp"
    grep -qxF "$h" <<< "$eigen" || echo "#include \"$(basename "$h")\"" >> "$tmp/plain_headers.cpp"
done
flags=(-std=c++17 -pedantic-errors -Werror=vla -Wall -Wextra -fsyntax-only -I"$engine" -I/usr/include/eigen3)
failed=0 checked=0
for cxx in g++ clang++ aarch64-linux-gnu-g++ x86_64-w64-mingw32-g++-posix; do
    if ! command -v "$cxx" > /dev/null; then
        echo "skip: $cxx is not installed"
        continue
    fi
    checked=$((checked + 1))
    tu=$tmp/plain_headers.cpp
    [ "$cxx" = g++ ] && tu=$tmp/all_headers.cpp
    if "$cxx" "${flags[@]}" "$tu" 2> "$tmp/err"; then
        echo "ok: $cxx ($(grep -c include "$tu") headers)"
    else
        echo "FAIL: $cxx"
        head -40 "$tmp/err"
        failed=$((failed + 1))
    fi
done
# The regular kernels and the wrappers' shared support stay off the generic network: they
# include mss_base.hpp (Error, Signal, index checks), not the network header.
common=$(cd "$here/../../plugins/common" && pwd)
for h in "$engine/mss_string.hpp" "$engine/mss_membrane.hpp" "$common"/*.hpp; do
    deps=$(g++ -std=c++17 -M -I"$engine" -I"$common" "$h")
    if grep -q "mss_network.hpp" <<< "$deps"; then
        echo "FAIL: $(basename "$h") includes mss_network.hpp (use mss_base.hpp)"
        failed=$((failed + 1))
    else
        echo "ok: $(basename "$h") does not include mss_network.hpp"
    fi
done
# (Dependencies go to a variable first: with pipefail, `g++ -M | grep -q` fails whenever grep
# exits at its first match before g++ has written everything and g++ dies of SIGPIPE.)
# Fast math is refused by the code itself (mss_base.hpp), not only by CMakeLists.txt: every
# plugin source includes mss_base.hpp, and a compile with -ffast-math or -Ofast fails.
for flag in -ffast-math -ffinite-math-only -Ofast; do
    out=$(echo '#include "mss_base.hpp"' | g++ -std=c++17 -fsyntax-only $flag -I"$engine" -x c++ - 2>&1 || true)
    if grep -q "error: .*must not be compiled with fast math" <<< "$out"; then
        echo "ok: $flag refused"
    else
        echo "FAIL: mss_base.hpp compiles with $flag (or fails for another reason)"
        failed=$((failed + 1))
    fi
done
for src in "$here"/../../plugins/*/*.cpp; do
    deps=$(g++ -std=c++17 -M -I"$engine" -I"$common" -I/usr/include/SuperCollider/plugin_interface \
        -I/usr/include/SuperCollider/common -I/usr/include/eigen3 "$src")
    if grep -q "mss_base.hpp" <<< "$deps"; then
        echo "ok: $(basename "$src") includes mss_base.hpp"
    else
        echo "FAIL: $(basename "$src") does not include mss_base.hpp (the fast-math guard)"
        failed=$((failed + 1))
    fi
done
[ "$checked" -ge 2 ] || { echo "FAIL: neither g++ nor clang++ found"; exit 1; }
exit $failed
