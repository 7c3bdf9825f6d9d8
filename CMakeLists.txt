cmake_minimum_required(VERSION 3.16)
project(MSS VERSION 0.1.0 LANGUAGES CXX)

# MSS: mass-spring-system physical modelling for SuperCollider.
#   plugins/engine  portable physics core (no SuperCollider include)
#   plugins/<UGen>  thin UGen wrappers, one folder per family
#   classes/        sclang classes;  HelpSource/  help;  tests/  bench/  examples/

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MSS_SUPERNOVA "Also build the supernova variant of every plugin" ON)
option(MSS_BUILD_TESTS "Build the tests and test tools" ON)
# SuperCollider's user Extensions folder (Platform.userExtensionDir) of each platform
if(WIN32)
    file(TO_CMAKE_PATH "$ENV{LOCALAPPDATA}" mss_user_data)
    set(mss_extensions "${mss_user_data}/SuperCollider/Extensions")
elseif(APPLE)
    set(mss_extensions "$ENV{HOME}/Library/Application Support/SuperCollider/Extensions")
else()
    set(mss_extensions "$ENV{HOME}/.local/share/SuperCollider/Extensions")
endif()
set(MSS_INSTALL_DIR "${mss_extensions}/MSS"
    CACHE PATH "Where `make install` puts the MSS package (plugins, classes, help)")
set(MSS_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/plugins)

include(cmake/SuperColliderHeaders.cmake)
include(cmake/MSSPlugin.cmake)

# The engine: header-only. No FMA contraction, so float results round exactly as
# pmpd's (docs/pmpd-behaviour.md §float32). No fast-math flags anywhere (refused
# below): the UGens rely on NaN/Inf checks. -fno-math-errno only lets sqrt vectorise
# (it changes no result).
# (mss_base.hpp, which every plugin includes, stops such a compile whatever the build.)
foreach(flags IN ITEMS CMAKE_CXX_FLAGS CMAKE_CXX_FLAGS_RELEASE CMAKE_CXX_FLAGS_RELWITHDEBINFO
        CMAKE_CXX_FLAGS_DEBUG CMAKE_CXX_FLAGS_MINSIZEREL)
    if("${${flags}}" MATCHES "fast-math|finite-math|unsafe-math|Ofast|fp:fast")
        message(FATAL_ERROR "${flags} asks for fast math; MSS needs IEEE NaN/Inf semantics")
    endif()
endforeach()
add_library(mss_engine INTERFACE)
target_include_directories(mss_engine INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/plugins/engine)
if(MSVC) # Visual Studio 2022: /fp:precise contracts nothing into FMA (no /fp:contract)
    target_compile_options(mss_engine INTERFACE /fp:precise /W4)
else()
    target_compile_options(mss_engine INTERFACE -ffp-contract=off -fno-math-errno -Wall -Wextra)
endif()

mss_add_plugin(MSS plugins/MSS/MSS.cpp plugins/MSS/MSSDefine.cpp)
mss_add_plugin(MSSString plugins/MSSString/MSSString.cpp)
# MSSModal: the mssModes BufGen eigen-decomposes models with Eigen (header-only), off the RT thread.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
mss_add_plugin(MSSModal plugins/MSSModal/MSSModal.cpp)
target_link_libraries(MSSModal PRIVATE Eigen3::Eigen)
if(MSS_SUPERNOVA)
    target_link_libraries(MSSModal_supernova PRIVATE Eigen3::Eigen)
endif()
mss_add_plugin(MSSScan plugins/MSSScan/MSSScan.cpp)
# MSSImplicit: the mssImplicit BufGen factors models for the implicit scheme with Eigen, off the RT thread.
mss_add_plugin(MSSImplicit plugins/MSSImplicit/MSSImplicit.cpp)
target_link_libraries(MSSImplicit PRIVATE Eigen3::Eigen)
if(MSS_SUPERNOVA)
    target_link_libraries(MSSImplicit_supernova PRIVATE Eigen3::Eigen)
endif()

# The sclang side of the protocol (classes/generated/MSSProtocol.sc) is printed from the C++
# tables by this tool. The file is committed (the folder works as a Quark without a build);
# every build checks it (a warning when stale), mss_protocol_update rewrites it, and the
# test protocol.generated fails while it differs. A host tool: a cross-build (cmake/
# toolchains/) does not build it (its program would not run here; the file is the same for
# every target, the host build checks it).
if(NOT CMAKE_CROSSCOMPILING)
    add_executable(mss_protocol_sclang plugins/engine/mss_protocol_sclang.cpp)
    target_link_libraries(mss_protocol_sclang PRIVATE mss_engine)
    set(MSS_PROTOCOL_SC ${CMAKE_CURRENT_SOURCE_DIR}/classes/generated/MSSProtocol.sc)
    add_custom_target(mss_protocol ALL
        COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:mss_protocol_sclang> -DCOMMITTED=${MSS_PROTOCOL_SC} -DWARN_ONLY=ON
                -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/MSSProtocolCheck.cmake
        DEPENDS mss_protocol_sclang VERBATIM)
    add_custom_target(mss_protocol_update COMMAND mss_protocol_sclang ${MSS_PROTOCOL_SC} VERBATIM)
endif()

# Components: `plugins` (the UGens, installed by mss_add_plugin) and `library` (classes,
# help, examples, the behaviour reference in docs/). Using the folder as a Quark needs the plugins only (make install-plugins).
install(DIRECTORY classes/ DESTINATION ${MSS_INSTALL_DIR}/classes COMPONENT library)
install(DIRECTORY HelpSource/ DESTINATION ${MSS_INSTALL_DIR}/HelpSource COMPONENT library)
install(DIRECTORY examples/ DESTINATION ${MSS_INSTALL_DIR}/examples COMPONENT library)
install(DIRECTORY docs/ DESTINATION ${MSS_INSTALL_DIR}/docs COMPONENT library)
install(FILES README.md CHANGELOG.md DESTINATION ${MSS_INSTALL_DIR} COMPONENT library)

# `make package`: MSS-<version>-<platform>.zip of this build (scripts/make-package), the
# platform named as SuperCollider users know it (linux-x86_64, linux-aarch64, windows-x86_64).
string(TOLOWER "${CMAKE_SYSTEM_NAME}" mss_os)
string(REPLACE "darwin" "macos" mss_os "${mss_os}")
string(TOLOWER "${CMAKE_SYSTEM_PROCESSOR}" mss_cpu)
string(REGEX REPLACE "^(amd64|x64)$" "x86_64" mss_cpu "${mss_cpu}")
string(REGEX REPLACE "^arm64$" "aarch64" mss_cpu "${mss_cpu}")
set(MSS_PLATFORM "${mss_os}-${mss_cpu}" CACHE STRING "Platform part of the release package's name")
set(MSS_PACKAGE_DIR ${CMAKE_SOURCE_DIR}/dist CACHE PATH "Where the release packages go")
add_custom_target(mss_package
    COMMAND ${CMAKE_SOURCE_DIR}/scripts/make-package ${CMAKE_BINARY_DIR}
            MSS-${PROJECT_VERSION}-${MSS_PLATFORM} ${MSS_PACKAGE_DIR}
    DEPENDS mss_plugins VERBATIM)

if(MSS_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
