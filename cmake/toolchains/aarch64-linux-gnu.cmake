# Cross-build for 64-bit ARM Linux (Raspberry Pi 4/5 and other aarch64 boards):
#   cmake -S . -B build-arm -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake
# Debian packages: g++-aarch64-linux-gnu; qemu-user-static runs the tests (ctest) here.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(MSS_CROSS_SYSROOT /usr/aarch64-linux-gnu)
include(${CMAKE_CURRENT_LIST_DIR}/cross-common.cmake)
find_program(MSS_QEMU_AARCH64 qemu-aarch64-static)
if(MSS_QEMU_AARCH64)
    set(CMAKE_CROSSCOMPILING_EMULATOR ${MSS_QEMU_AARCH64} -L ${MSS_CROSS_SYSROOT})
endif()
