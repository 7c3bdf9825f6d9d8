# mss_add_plugin(NAME source...): builds the scsynth plugin NAME.so and, with
# MSS_SUPERNOVA, its twin NAME_supernova.so, both into ${MSS_PLUGIN_OUTPUT_DIR} (.scx on
# macOS and Windows). The targets mss_plugins (every plugin) and mss_scsynth_plugins (the
# scsynth ones: what `make demo` needs) build them without the tests.
if(NOT TARGET mss_plugins)
    add_custom_target(mss_plugins)
    add_custom_target(mss_scsynth_plugins)
endif()
function(mss_add_plugin name)
    set(variants scsynth)
    if(MSS_SUPERNOVA)
        list(APPEND variants supernova)
    endif()
    foreach(server IN LISTS variants)
        if(server STREQUAL "supernova")
            set(target ${name}_supernova)
        else()
            set(target ${name})
        endif()
        add_library(${target} MODULE ${ARGN})
        target_link_libraries(${target} PRIVATE mss_engine)
        target_include_directories(${target} SYSTEM PRIVATE ${SC_INCLUDE_DIRS})
        target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR}/plugins/common)
        if(server STREQUAL "supernova")
            target_compile_definitions(${target} PRIVATE SUPERNOVA)
        endif()
        set_target_properties(${target} PROPERTIES
            PREFIX ""
            CXX_VISIBILITY_PRESET hidden
            VISIBILITY_INLINES_HIDDEN ON
            LIBRARY_OUTPUT_DIRECTORY ${MSS_PLUGIN_OUTPUT_DIR})
        if(APPLE OR WIN32)
            set_target_properties(${target} PROPERTIES SUFFIX ".scx")
        endif()
        add_dependencies(mss_plugins ${target})
        if(server STREQUAL "scsynth")
            add_dependencies(mss_scsynth_plugins ${target})
        endif()
        install(TARGETS ${target} LIBRARY DESTINATION ${MSS_INSTALL_DIR}/plugins COMPONENT plugins)
    endforeach()
endfunction()
