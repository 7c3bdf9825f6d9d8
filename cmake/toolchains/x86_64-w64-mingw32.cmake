# Cross-build for 64-bit Windows with MinGW-w64 (plugins: .scx, as SuperCollider's own):
#   cmake -S . -B build-win -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/x86_64-w64-mingw32.cmake
# Debian packages: g++-mingw-w64-x86-64; wine runs the tests (ctest) here.
set(CMAKE_SYSTEM_NAME Windows)
set(CMAKE_SYSTEM_PROCESSOR x86_64)
# the posix thread model: std::thread and std::mutex (GCC 12's win32 model has neither)
set(CMAKE_C_COMPILER x86_64-w64-mingw32-gcc-posix)
set(CMAKE_CXX_COMPILER x86_64-w64-mingw32-g++-posix)
set(CMAKE_RC_COMPILER x86_64-w64-mingw32-windres)
set(MSS_CROSS_SYSROOT /usr/x86_64-w64-mingw32)
include(${CMAKE_CURRENT_LIST_DIR}/cross-common.cmake)
# GCC does not align the Windows x64 stack for 32- and 64-byte vectors (GCC bug 54412):
# the AVX2/AVX-512 kernels' spills would fault on aligned moves. The assembler makes
# every aligned vector move an unaligned one (same speed on aligned data).
set(CMAKE_C_FLAGS_INIT "-Wa,-muse-unaligned-vector-move")
set(CMAKE_CXX_FLAGS_INIT "-Wa,-muse-unaligned-vector-move")
# The C and C++ runtimes linked in: a plugin (.scx) or test (.exe) needs no MinGW DLL.
set(CMAKE_EXE_LINKER_FLAGS_INIT "-static")
set(CMAKE_MODULE_LINKER_FLAGS_INIT "-static")
set(CMAKE_SHARED_LINKER_FLAGS_INIT "-static")
find_program(MSS_WINE wine)
if(MSS_WINE)
    set(CMAKE_CROSSCOMPILING_EMULATOR ${CMAKE_CURRENT_LIST_DIR}/wine-run.sh)
endif()
