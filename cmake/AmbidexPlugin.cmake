# ambidex_add_plugin(NAME <target> SOURCES ... [DEPS ...] [OUTPUT_DIRECTORY dir] [NO_INSTALL])
# Builds an Ambidex plugin: a MODULE library (loaded with dlopen, never linked) with hidden
# visibility, so that the only exported symbol is the entry point that AMBIDEX_REGISTER_PLUGIN
# (framework/runtime/plugin/register.hpp) defines. A plugin without that macro fails to link
# ("undefined symbol: ambidex_plugin_v2"), not later at load time; NO_ENTRY_POINT lifts this for
# the loader's own tests of such files. Used inside the Ambidex build and, installed
# with the package config, by plugin developers after find_package(Ambidex).
# Inside the Ambidex build the plugin lands in ${AMBIDEX_BUILD_PLUGIN_DIR} (where `ambidex` in the
# build tree looks); it is installed into ${AMBIDEX_PLUGIN_INSTALL_DIR} (lib/ambidex/plugins).
include(${CMAKE_CURRENT_LIST_DIR}/AmbidexMessages.cmake)

function(ambidex_add_plugin)
  cmake_parse_arguments(A "NO_INSTALL;NO_ENTRY_POINT" "NAME;OUTPUT_DIRECTORY" "SOURCES;DEPS" ${ARGN})
  if(NOT A_NAME)
    message(FATAL_ERROR "ambidex_add_plugin: NAME is required")
  endif()
  add_library(${A_NAME} MODULE ${A_SOURCES})
  target_link_libraries(${A_NAME} PRIVATE Ambidex::framework ${A_DEPS})
  set_target_properties(${A_NAME} PROPERTIES
    CXX_VISIBILITY_PRESET hidden
    C_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    CXX_STANDARD 20
    CXX_STANDARD_REQUIRED ON
    # Installed into <prefix>/lib/ambidex/plugins: the framework library is two levels up.
    INSTALL_RPATH "$ORIGIN/../..")
  if(NOT A_NO_ENTRY_POINT)
    target_link_options(${A_NAME} PRIVATE "LINKER:--require-defined=ambidex_plugin_v2")
  endif()
  if(AMBIDEX_WARNINGS)
    target_compile_options(${A_NAME} PRIVATE ${AMBIDEX_WARNINGS})
  endif()
  if(A_OUTPUT_DIRECTORY)
    set_target_properties(${A_NAME} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${A_OUTPUT_DIRECTORY})
  elseif(AMBIDEX_BUILD_PLUGIN_DIR)
    set_target_properties(${A_NAME} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${AMBIDEX_BUILD_PLUGIN_DIR})
  else()
    set_target_properties(${A_NAME} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
  if(NOT A_NO_INSTALL)
    if(NOT AMBIDEX_PLUGIN_INSTALL_DIR)
      set(AMBIDEX_PLUGIN_INSTALL_DIR lib/ambidex/plugins)
    endif()
    install(TARGETS ${A_NAME} LIBRARY DESTINATION ${AMBIDEX_PLUGIN_INSTALL_DIR})
  endif()
endfunction()
