# Compares classes/generated/MSSProtocol.sc with what mss_protocol_sclang prints from the
# C++ tables: fails (the test protocol.generated) or warns (-DWARN_ONLY=ON, the build).
#   cmake -DTOOL=<mss_protocol_sclang> -DCOMMITTED=<file> [-DWARN_ONLY=ON] -P MSSProtocolCheck.cmake
execute_process(COMMAND ${TOOL} OUTPUT_VARIABLE printed RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${TOOL} failed (${rc})")
endif()
if(EXISTS ${COMMITTED})
    file(READ ${COMMITTED} committed)
endif()
if(NOT "${printed}" STREQUAL "${committed}")
    set(text "${COMMITTED} is not what the C++ protocol tables (mss_commands.hpp, mss_model_format.hpp) give: "
             "build the target mss_protocol_update and commit the file")
    if(WARN_ONLY)
        message(WARNING ${text})
    else()
        message(FATAL_ERROR ${text})
    endif()
endif()
