# Finds the SuperCollider plugin headers: Debian's /usr/include/SuperCollider
# (supercollider-dev) or an SC source tree given as -DSC_PATH=/path/to/supercollider.
# Defines SC_INCLUDE_DIRS. The headers are platform-independent: a cross-build (cmake/
# toolchains/) takes them from the build machine too (CMAKE_FIND_ROOT_PATH_BOTH).
find_path(SC_INCLUDE_ROOT
    NAMES plugin_interface/SC_PlugIn.h
    HINTS ${SC_PATH} ${SC_PATH}/include
    PATH_SUFFIXES SuperCollider
    CMAKE_FIND_ROOT_PATH_BOTH
    DOC "folder holding plugin_interface/SC_PlugIn.h")
if(NOT SC_INCLUDE_ROOT)
    message(FATAL_ERROR "SuperCollider plugin headers not found: install supercollider-dev "
                        "or pass -DSC_PATH=<SuperCollider source tree>")
endif()
set(SC_INCLUDE_DIRS ${SC_INCLUDE_ROOT}/plugin_interface ${SC_INCLUDE_ROOT}/common)
message(STATUS "SuperCollider headers: ${SC_INCLUDE_ROOT}")
