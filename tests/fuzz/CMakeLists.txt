# Fuzz harnesses (libFuzzer, ASan + UBSan), built without SuperCollider by clang: the
# engine's headers only. Each harness fuzz_NAME.cpp gets a target fuzz_NAME and a ctest
# smoke run fuzz.NAME over its seed corpus corpus/NAME/ (README.md: how to add one, and
# the long runs).
find_program(MSS_CLANGXX NAMES clang++ clang++-14)
set(MSS_FUZZ_SMOKE_SECONDS 8 CACHE STRING "Seconds of fuzzing per harness in ctest")
# -g1: line tables only, enough for a crash's stack (tests/CMakeLists.txt: engine.sanitized)
set(MSS_FUZZ_FLAGS -std=c++17 -O1 -g1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer -ffp-contract=off -fno-math-errno -Wno-format-security)

# clang must be able to link libFuzzer (Debian: clang and libclang-rt-14-dev).
set(probe ${CMAKE_CURRENT_BINARY_DIR}/fuzz_probe.cpp)
file(WRITE ${probe} "#include <cstdint>\n#include <cstddef>\nextern \"C\" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }\n")
if(MSS_CLANGXX)
    execute_process(COMMAND ${MSS_CLANGXX} ${MSS_FUZZ_FLAGS} ${probe} -o ${CMAKE_CURRENT_BINARY_DIR}/fuzz_probe
                    RESULT_VARIABLE probe_rc OUTPUT_QUIET ERROR_QUIET)
endif()
if(NOT MSS_CLANGXX OR NOT probe_rc EQUAL 0)
    message(WARNING "clang++ with libFuzzer not found (Debian: clang libclang-rt-14-dev): no fuzz harnesses")
    return()
endif()

# Eigen's headers, for the modal harness (mss_modal.hpp decomposes with Eigen)
get_target_property(MSS_EIGEN_INCLUDE Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)

function(mss_add_fuzzer name)
    set(src ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
    set(bin ${CMAKE_CURRENT_BINARY_DIR}/fuzz_${name})
    add_custom_command(OUTPUT ${bin}
        COMMAND ${MSS_CLANGXX} ${MSS_FUZZ_FLAGS} -I${CMAKE_SOURCE_DIR}/plugins/engine -I${CMAKE_SOURCE_DIR}/plugins/common -isystem ${MSS_EIGEN_INCLUDE}
                -MD -MF ${bin}.d ${src} -o ${bin}
        DEPFILE ${bin}.d
        DEPENDS ${src}
        COMMENT "Building fuzz harness fuzz_${name} (clang, libFuzzer, ASan+UBSan)"
        VERBATIM)
    add_custom_target(fuzz_${name} ALL DEPENDS ${bin})
    add_test(NAME fuzz.${name}
        COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${bin} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                ${MSS_FUZZ_SMOKE_SECONDS})
    set_tests_properties(fuzz.${name} PROPERTIES TIMEOUT 120)
endfunction()

mss_add_fuzzer(model)     # model Buffer parser and validator (MSS1D/2D/3D)
mss_add_fuzzer(commands)  # unit commands of MSS1D/2D/3D
mss_add_fuzzer(regular)   # MSSString, MSSMembrane: parameters, exciters, pickups, reset
mss_add_fuzzer(scan)      # MSSScan, MSSShapeWriter: trajectory, excitation and shape Buffers, signals, reload
mss_add_fuzzer(modal)     # the mssModes BufGen (any model, any arguments) and MSSModal's modes Buffer
mss_add_fuzzer(ports)     # every UGen's SynthDef declaration (input and output counts, rates, count values)
