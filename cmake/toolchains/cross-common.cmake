# What both cross toolchain files share: libraries and packages come from the target's
# sysroot only (never the build machine's x86-64 ones: GoogleTest is then built from
# Debian's source, /usr/src/googletest), programs from the build machine. The header-only
# dependencies are platform-independent and taken from the build machine: Eigen
# (Eigen3_DIR) and SuperCollider's plugin headers (cmake/SuperColliderHeaders.cmake).
set(CMAKE_FIND_ROOT_PATH ${MSS_CROSS_SYSROOT})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
if(EXISTS /usr/share/eigen3/cmake/Eigen3Config.cmake)
    set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen (header-only) from the build machine")
endif()
