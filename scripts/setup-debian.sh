#!/bin/bash
# Installs the Debian packages MSS needs to build, test and render, if any is missing.
set -eu
packages=(
    cmake g++ make pkg-config clang libclang-rt-14-dev valgrind
    supercollider-server supercollider-language supercollider-dev supercollider-supernova
    libeigen3-dev libsndfile1-dev libgtest-dev
    puredata-core pd-pmpd jackd2 python3 zip
    # cross-builds (cmake/toolchains/) and their tests: GoogleTest's source for the targets
    g++-aarch64-linux-gnu qemu-user-static g++-mingw-w64-x86-64 wine wine64 googletest
)
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2> /dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "Installing Debian packages: ${missing[*]}"
sudo=""
[ "$(id -u)" -ne 0 ] && sudo=sudo
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
