# Three kinds of tests, all run by ctest:
#   engine/       C++ unit tests of the physics core (GoogleTest), analytic references
#   sclang/       class-library tests run by headless sclang
#   conformance/  NRT renders of scenes compared with Pd's pmpd~ and analytic values
# GoogleTest: the system's (libgtest-dev), or for a cross-build (no target library)
# built from Debian's source package googletest.
find_package(GTest QUIET)
if(NOT GTest_FOUND AND EXISTS /usr/src/googletest/CMakeLists.txt)
    set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
    set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
    add_subdirectory(/usr/src/googletest ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
    add_library(GTest::gtest ALIAS gtest)
    add_library(GTest::gtest_main ALIAS gtest_main)
elseif(NOT GTest_FOUND)
    message(FATAL_ERROR "GoogleTest not found: install libgtest-dev (or googletest for cross-builds)")
endif()
include(GoogleTest)

file(GLOB engine_test_sources ${CMAKE_CURRENT_SOURCE_DIR}/engine/test_*.cpp)
add_executable(mss_engine_tests ${engine_test_sources})
target_link_libraries(mss_engine_tests PRIVATE mss_engine GTest::gtest_main)
target_include_directories(mss_engine_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/engine)
# Eigen: dense reference eigensolver for the string/membrane tuning tests (test_string*.cpp)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
target_link_libraries(mss_engine_tests PRIVATE Eigen3::Eigen)
# Cross-builds run them through CMAKE_CROSSCOMPILING_EMULATOR (qemu, wine), listing too.
gtest_discover_tests(mss_engine_tests TEST_PREFIX engine. DISCOVERY_TIMEOUT 120
    PROPERTIES LABELS engine)

# A cross-build (cmake/toolchains/) has the engine tests only: the rest needs the target's
# SuperCollider, Pd and libsndfile. engine.regular: the regular kernels' tests alone, what
# `make test` cross-builds and runs (cross.aarch64 below).
if(CMAKE_CROSSCOMPILING)
    add_executable(mss_engine_tests_regular engine/test_string.cpp engine/test_membrane.cpp)
    target_link_libraries(mss_engine_tests_regular PRIVATE mss_engine GTest::gtest_main Eigen3::Eigen)
    target_include_directories(mss_engine_tests_regular PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/engine)
    set_target_properties(mss_engine_tests_regular PROPERTIES EXCLUDE_FROM_ALL ON)
    add_test(NAME engine.regular COMMAND mss_engine_tests_regular)
    # every plugin built exports the server's entry points (and on Windows needs no MinGW DLL)
    add_test(NAME cross.plugins COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cross/check_plugins.sh ${MSS_PLUGIN_OUTPUT_DIR})
    set_tests_properties(cross.plugins PROPERTIES LABELS plugins)
    return()
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)

# The regular kernels' portable lanes (what compilers without GNU vectors, e.g. MSVC,
# build: mss_regular.hpp) give the same samples as the MSS1D model and every variant.
add_executable(mss_engine_tests_portable engine/test_string.cpp engine/test_membrane.cpp)
target_link_libraries(mss_engine_tests_portable PRIVATE mss_engine GTest::gtest_main Eigen3::Eigen)
target_include_directories(mss_engine_tests_portable PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/engine)
target_compile_definitions(mss_engine_tests_portable PRIVATE MSS_PORTABLE_VECTORS)
add_test(NAME engine.portable COMMAND mss_engine_tests_portable)

# The cross targets (when scripts/setup-debian.sh installed the cross compilers, qemu and
# wine): the regular kernels' tests, cross-built and run on the target (cross/run.sh);
# make cross-test runs every engine test there.
find_program(MSS_AARCH64_CXX aarch64-linux-gnu-g++)
find_program(MSS_QEMU_AARCH64 qemu-aarch64-static)
if(MSS_AARCH64_CXX AND MSS_QEMU_AARCH64)
    add_test(NAME cross.aarch64 COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cross/run.sh ${CMAKE_BINARY_DIR} aarch64)
    set_tests_properties(cross.aarch64 PROPERTIES TIMEOUT 900 PROCESSORS 2)
endif()
find_program(MSS_MINGW_CXX x86_64-w64-mingw32-g++-posix)
find_program(MSS_WINE wine)
if(MSS_MINGW_CXX AND MSS_WINE)
    add_test(NAME cross.windows COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cross/run.sh ${CMAKE_BINARY_DIR} windows)
    set_tests_properties(cross.windows PROPERTIES TIMEOUT 900 PROCESSORS 2)
endif()

# The engine headers compile as strict C++17 (-pedantic-errors, no VLA) with GCC, clang
# and the cross compilers where installed (portability/check_headers.sh).
add_test(NAME portability.headers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/portability/check_headers.sh)
set_tests_properties(portability.headers PROPERTIES TIMEOUT 300)

# The same engine tests under AddressSanitizer and UndefinedBehaviorSanitizer.
option(MSS_SANITIZERS "Also run the engine tests under ASan and UBSan" ON)
if(MSS_SANITIZERS)
    add_executable(mss_engine_tests_sanitized ${engine_test_sources})
    target_link_libraries(mss_engine_tests_sanitized PRIVATE mss_engine GTest::gtest_main Eigen3::Eigen)
    target_include_directories(mss_engine_tests_sanitized PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/engine)
    set(sanitize -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
    # -O0 -g1: line tables only, enough for the reports' stacks (file, line, function). This is
    # the build's largest target: at -O1 -g it took about 6,800 s of CPU to compile, at -O1 -g1
    # about 4,100, at -O0 -g1 about 1,500; its run takes about twice as long at -O0.
    target_compile_options(mss_engine_tests_sanitized PRIVATE ${sanitize} -O0 -g1)
    # a sample of the slow accuracy grids (test_tuning_grid.cpp): this run is for memory errors
    target_compile_definitions(mss_engine_tests_sanitized PRIVATE MSS_SANITIZED=1)
    target_link_options(mss_engine_tests_sanitized PRIVATE ${sanitize})
    add_test(NAME engine.sanitized COMMAND mss_engine_tests_sanitized)
    set_tests_properties(engine.sanitized PROPERTIES
        ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1")
endif()

# Tools for render tests: compare WAV files, generate test inputs.
add_executable(mss_wavdiff tools/mss_wavdiff.cpp)
target_link_libraries(mss_wavdiff PRIVATE PkgConfig::SNDFILE)
add_executable(mss_wavgen tools/mss_wavgen.cpp)
target_link_libraries(mss_wavgen PRIVATE PkgConfig::SNDFILE)

set(MSS_TEST_ENV
    "MSS_BUILD_DIR=${CMAKE_BINARY_DIR}"
    "MSS_SOURCE_DIR=${CMAKE_SOURCE_DIR}")

# The committed sclang protocol (classes/generated/MSSProtocol.sc) is what the C++ tables print.
add_test(NAME protocol.generated COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:mss_protocol_sclang>
    -DCOMMITTED=${MSS_PROTOCOL_SC} -P ${CMAKE_SOURCE_DIR}/cmake/MSSProtocolCheck.cmake)

# sclang unit tests (classes, packing, controller, help files, examples).
add_test(NAME sclang COMMAND ${CMAKE_SOURCE_DIR}/tests/sclang/run.sh)
set_tests_properties(sclang PROPERTIES ENVIRONMENT "${MSS_TEST_ENV}" TIMEOUT 600)
# The test classes that render (MSSRender, every UGen family, values checked) again on
# supernova (MSSRender.serverProgram).
add_test(NAME supernova.sclang COMMAND ${CMAKE_SOURCE_DIR}/tests/sclang/run.sh)
set_tests_properties(supernova.sclang PROPERTIES TIMEOUT 600 ENVIRONMENT
    "${MSS_TEST_ENV};MSS_SERVER=supernova;MSS_TESTS=TestMSSRender,TestMSSString,TestMSSIdioms,TestMSSDef,TestMSSReload")

# bin/mss-pmpd takes messages as pmpd users write them: symbol Ids, group names, strict
# numbers (issue 17 item 4).
add_test(NAME mss-pmpd.strict COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/mss-pmpd/check_strict.py)
set_tests_properties(mss-pmpd.strict PROPERTIES ENVIRONMENT "${MSS_TEST_ENV}" TIMEOUT 300)
# bin/mss-pmpd's lean sclang start-up (scripts/sclang-run MSS_SCLANG_LEAN): active, confined, the same samples
add_test(NAME mss-pmpd.lean-startup COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/mss-pmpd/check_lean_startup.py)
set_tests_properties(mss-pmpd.lean-startup PROPERTIES ENVIRONMENT "${MSS_TEST_ENV}" TIMEOUT 300)

# bin/mss-pmpd --control: control-rate scenes step by step, against closed forms (issue 17 item 5).
add_test(NAME mss-pmpd.control COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/mss-pmpd/check_control.py)
set_tests_properties(mss-pmpd.control PROPERTIES ENVIRONMENT "${MSS_TEST_ENV}" TIMEOUT 300)
# pmpd's output families recorded by mss-pmpd --control (lists, records, statistics, get, a split list)
add_test(NAME mss-pmpd.control.outputs COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/mss-pmpd/check_control_outputs.py)
set_tests_properties(mss-pmpd.control.outputs PROPERTIES ENVIRONMENT "${MSS_TEST_ENV}" TIMEOUT 300)
# pmpd's table outputs written into Buffers in an NRT Score (MSSController.scoreEvent)
add_test(NAME mss-pmpd.control.tables COMMAND ${CMAKE_SOURCE_DIR}/scripts/sclang-run ${CMAKE_CURRENT_SOURCE_DIR}/mss-pmpd/check_table_nrt.scd)
set_tests_properties(mss-pmpd.control.tables PROPERTIES ENVIRONMENT "${MSS_TEST_ENV}" TIMEOUT 120)

# Conformance: every scene in conformance/scenes, rendered by bin/mss-pmpd and checked
# against Pd's pmpd~ (1D) or against the expected values stored with the scene; again on
# supernova for the scenes without an input file (supernova 3.13 in NRT does not feed the
# input file to the input buses: a plain In.ar pass-through renders silence there).
file(GLOB scenes ${CMAKE_CURRENT_SOURCE_DIR}/conformance/scenes/*.json)
foreach(scene IN LISTS scenes)
    get_filename_component(name ${scene} NAME_WE)
    file(READ ${scene} scene_text)
    set(servers scsynth)
    if(NOT scene_text MATCHES "\"input")
        list(APPEND servers supernova)
    endif()
    foreach(server IN LISTS servers)
        set(test conformance.${name})
        if(server STREQUAL "supernova")
            set(test supernova.${name})
        endif()
        add_test(NAME ${test} COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/conformance/check_scene.py ${scene})
        set_tests_properties(${test} PROPERTIES ENVIRONMENT "${MSS_TEST_ENV};MSS_SERVER=${server}" TIMEOUT 300)
    endforeach()
endforeach()

# Every example renders offline to a real sound.
file(GLOB examples ${CMAKE_SOURCE_DIR}/examples/*.scd)
foreach(example IN LISTS examples)
    get_filename_component(name ${example} NAME_WE)
    add_test(NAME example.${name}
        COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/examples/check_example.py ${example})
    set_tests_properties(example.${name} PROPERTIES ENVIRONMENT "${MSS_TEST_ENV}" TIMEOUT 300)
endforeach()

# The README's quick start renders at a safe level (peak below 0.5).
add_test(NAME readme.quickstart COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/examples/check_readme.py)
set_tests_properties(readme.quickstart PROPERTIES ENVIRONMENT "${MSS_TEST_ENV}" TIMEOUT 300)

# MSSString / MSSMembrane on supernova: the same samples as on scsynth and as the MSS1D model.
add_test(NAME supernova.regular
    COMMAND ${CMAKE_SOURCE_DIR}/scripts/sclang-run ${CMAKE_CURRENT_SOURCE_DIR}/supernova/regular_same.scd)
set_tests_properties(supernova.regular PROPERTIES
    ENVIRONMENT "${MSS_TEST_ENV};MSS_SCLANG_INCLUDE=${CMAKE_CURRENT_SOURCE_DIR}/sclang/ignore/classes;MSS_SCLANG_TIMEOUT=240"
    TIMEOUT 300 FAIL_REGULAR_EXPRESSION "FAIL |ERROR:")

# A realtime server (jackd dummy driver): loading, live unit commands, divergence reply.
add_test(NAME live COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/live/run.sh)
set_tests_properties(live PROPERTIES ENVIRONMENT "${MSS_TEST_ENV};MSS_SCLANG_TIMEOUT=120" TIMEOUT 200 RUN_SERIAL ON)
# MSSDef on a realtime server: synths follow redefinitions, at most 2 Buffers per name.
add_test(NAME live.mssdef COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/live/run.sh mssdef.scd)
set_tests_properties(live.mssdef PROPERTIES ENVIRONMENT "${MSS_TEST_ENV};MSS_SCLANG_TIMEOUT=120" TIMEOUT 200 RUN_SERIAL ON)
# pmpd's control outputs through MSSController on a realtime server (lists, records, tables)
add_test(NAME live.outputs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/live/run.sh outputs.scd)
set_tests_properties(live.outputs PROPERTIES ENVIRONMENT "${MSS_TEST_ENV};MSS_SCLANG_TIMEOUT=120" TIMEOUT 200 RUN_SERIAL ON)
# A query flood (40 packets of 100 massInfo to a 64-mass model) on a realtime scsynth and
# supernova: both keep answering, replies stay within the budget, the pool is back to its start.
foreach(server scsynth supernova)
    set(test live.flood)
    if(server STREQUAL "supernova")
        set(test supernova.live.flood)
    endif()
    add_test(NAME ${test} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/live/flood.sh ${server})
    set_tests_properties(${test} PROPERTIES ENVIRONMENT "${MSS_TEST_ENV};MSS_SCLANG_TIMEOUT=90" TIMEOUT 120 RUN_SERIAL ON)
endforeach()

# RT safety: each plugin in a fake server (rtsafety/fake_server.cpp) counts heap use in
# UGen construction, calculation, unit commands and destruction (must be zero), and
# RTAlloc balance; again against the supernova builds (their SndBuf carries a lock), with
# a fake server compiled as supernova's. One test per source rtsafety/test_rt_KIND.cpp:
#   allocations  MSS1D/2D/3D (test `rtsafety`), readout and state Buffers included
#   stability    MSS1D/MSS2D at the extremes (every scheme, both precisions), divergence choices
#   string       MSSString, MSSMembrane
#   scan         MSSScan, MSSShapeWriter
#   modal        MSSModal, and the mssModes BufGen (which runs off the RT thread)
#   limits       every UGen misdeclared (input and output counts), counters started near
#                INT32_MAX, Buffers written finite at extreme values, a model Buffer as state Buffer
#   reload       MSS1D/2D/3D: reload after NaN parameters, failed reloads keep the model,
#                reply and post budget under command floods
set(mss_rt_plugins MSS MSSString MSSScan MSSModal)
function(mss_add_rt_test kind server)
    set(target mss_rt_${kind})
    set(lib mss_fake_server)
    set(suffix "")
    set(test rtsafety.${kind})
    if(kind STREQUAL "allocations")
        set(test rtsafety)
    endif()
    if(server STREQUAL "supernova")
        set(suffix _supernova)
        set(test supernova.rtsafety.${kind})
    endif()
    if(NOT TARGET ${lib}${suffix})
        add_library(${lib}${suffix} STATIC rtsafety/fake_server.cpp)
        target_include_directories(${lib}${suffix} SYSTEM PUBLIC ${SC_INCLUDE_DIRS})
        target_link_libraries(${lib}${suffix} PUBLIC GTest::gtest ${CMAKE_DL_LIBS})
        if(suffix)
            target_compile_definitions(${lib}${suffix} PUBLIC SUPERNOVA)
        endif()
    endif()
    add_executable(${target}${suffix} rtsafety/test_rt_${kind}.cpp)
    target_link_libraries(${target}${suffix} PRIVATE mss_engine ${lib}${suffix} GTest::gtest_main Eigen3::Eigen)
    target_include_directories(${target}${suffix} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/engine)
    target_include_directories(${target}${suffix} SYSTEM PRIVATE ${SC_INCLUDE_DIRS})
    target_compile_definitions(${target}${suffix} PRIVATE
        MSS_PLUGIN_PATH="$<TARGET_FILE:MSS${suffix}>"
        MSS_STRING_PLUGIN_PATH="$<TARGET_FILE:MSSString${suffix}>"
        MSS_SCAN_PLUGIN_PATH="$<TARGET_FILE:MSSScan${suffix}>"
        MSS_MODAL_PLUGIN_PATH="$<TARGET_FILE:MSSModal${suffix}>")
    foreach(plugin IN LISTS mss_rt_plugins)
        add_dependencies(${target}${suffix} ${plugin}${suffix})
    endforeach()
    add_test(NAME ${test} COMMAND ${target}${suffix})
endfunction()
set(mss_rt_servers scsynth)
if(MSS_SUPERNOVA)
    list(APPEND mss_rt_servers supernova)
endif()
foreach(server IN LISTS mss_rt_servers)
    foreach(kind IN ITEMS allocations stability string scan modal limits reload)
        mss_add_rt_test(${kind} ${server})
    endforeach()
endforeach()

# Packaging: `make install`'s layout works alone, and the folder works as a Quark.
add_test(NAME package COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/run.sh
    ${CMAKE_BINARY_DIR} ${MSS_INSTALL_DIR} ${PROJECT_VERSION} ${MSS_PLATFORM})
set_tests_properties(package PROPERTIES ENVIRONMENT "${MSS_TEST_ENV}" TIMEOUT 300)

# Every guide's code blocks that play with MSSRender render offline to a real sound.
add_test(NAME guides COMMAND ${CMAKE_SOURCE_DIR}/scripts/sclang-run ${CMAKE_CURRENT_SOURCE_DIR}/guides/check_guides.scd)
set_tests_properties(guides PROPERTIES ENVIRONMENT "${MSS_TEST_ENV}" TIMEOUT 600)
# The guides' pictures are current: their scripts make them again, the same.
add_test(NAME guides.pictures COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/guides/check_pictures.py)
set_tests_properties(guides.pictures PROPERTIES ENVIRONMENT "${MSS_TEST_ENV}" TIMEOUT 300)
# The guide of all 303 pmpd messages is what its generator writes from the list and the classes.
add_test(NAME guides.pmpd_messages COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/guides/check_pmpd_messages.sh)
set_tests_properties(guides.pmpd_messages PROPERTIES TIMEOUT 300)

# The behaviour reference is what the repository cites: every citation of a docs/ page's
# section (`docs/pmpd-behaviour.md §step`) and every quirk code (Q-A3) in any file is
# defined in docs/, and nothing cites the internal notes docs/ replaces; the self-test
# plants each kind of fault and checks it is found.
add_test(NAME docs.citations COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_citations.py ${CMAKE_SOURCE_DIR})
add_test(NAME docs.citations.selftest COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_citations.py --self-test)

# Fuzz harnesses (clang, libFuzzer, sanitizers; no SuperCollider): fuzz/CMakeLists.txt.
add_subdirectory(fuzz)

# Server-level faults in NRT (malformed, wrong-size, missing, freed and replaced Buffers,
# models beyond the real-time pool, bad unit commands, NaN and Inf inputs): the server
# survives, posts each error once, and a sine beside the faulty synths renders
# sample-exact (faults/check_faults.py). Long near-silent decays in NRT (60 s: every
# integrator in float and double state, MSSString, MSSModal): every sample finite, none
# subnormal, each decayed to near silence (faults/check_decay.py). On both servers, and
# the fault score under valgrind memcheck (every UGen family plays in it).
# SynthDefs written byte by byte (tests/tools/scnrt.py) declaring wrong input and output
# counts for every UGen: refused with a message, a sine beside each sample-exact
# (faults/check_declarations.py). Buffers written at extreme finite inputs (state Buffers at
# 1e20, shape Buffers of rings at 3e38 or diverging), read back: all finite (faults/check_buffers.py).
foreach(server scsynth supernova)
    set(prefix "")
    if(server STREQUAL "supernova")
        set(prefix supernova.)
    endif()
    foreach(check faults decay declarations buffers)
        add_test(NAME ${prefix}${check}
            COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/faults/check_${check}.py --server ${server})
        set_tests_properties(${prefix}${check} PROPERTIES ENVIRONMENT "${MSS_TEST_ENV}" TIMEOUT 300)
    endforeach()
endforeach()
add_test(NAME valgrind COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/faults/check_faults.py --valgrind)
set_tests_properties(valgrind PROPERTIES ENVIRONMENT "${MSS_TEST_ENV}" TIMEOUT 600)

# Realtime soak, 30 s (bench/soak.sh runs it for 10 minutes): jackd dummy + scsynth,
# synths added and freed, unit-command bursts, modulation, reloads; the server keeps
# answering, output stays finite, real-time memory returns to its baseline, CPU in budget.
add_test(NAME soak.smoke COMMAND ${CMAKE_SOURCE_DIR}/bench/soak.sh 30)
set_tests_properties(soak.smoke PROPERTIES ENVIRONMENT "${MSS_TEST_ENV}" TIMEOUT 400 RUN_SERIAL ON)


# bench/REPORT_plan.md's nonlinear scene (the accuracy driver's nlprestressed): its converged
# reference is converged, and the measured mode error of a few schemes is the closed form
# for the linearisation (eigenvalues by Jacobi rotations here, not the driver's).
add_test(NAME bench.accuracy.nonlinear COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench/check_accuracy_nonlinear.py ${CMAKE_SOURCE_DIR})
set_tests_properties(bench.accuracy.nonlinear PROPERTIES TIMEOUT 300 LABELS bench)
