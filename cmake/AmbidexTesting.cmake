# ambidex_add_system_test(NAME <target> SOURCES ... [PLUGINS <plugin target>...] [DEPS ...]
#                         [GRAPH_DIR dir] [TIMEOUT seconds])
# A GoogleTest system test against an installed Ambidex (find_package(Ambidex) includes this
# file): links Ambidex::testing and gtest_main, and registers every TEST with ctest, each run with
#   AMBIDEX_PLUGIN_PATH     the output folders of PLUGINS (built first), then the installed plugins
#   CYCLONEDDS_URI          the installed loopback-only DDS configuration (Ambidex_TEST_DDS_CONFIG)
#   AMBIDEX_TEST_GRAPH_DIR  GRAPH_DIR (default: this folder), where relative graph paths resolve
# The installed `ambidex` is found by Ambidex::testing beside itself; nothing points into the
# Ambidex build or source tree.
function(ambidex_add_system_test)
  cmake_parse_arguments(A "" "NAME;GRAPH_DIR;TIMEOUT" "SOURCES;PLUGINS;DEPS" ${ARGN})
  if(NOT A_NAME OR NOT A_SOURCES)
    message(FATAL_ERROR "ambidex_add_system_test: NAME and SOURCES are required")
  endif()
  if(NOT TARGET GTest::gtest_main)
    find_package(GTest REQUIRED)
  endif()
  include(GoogleTest)
  if(NOT A_GRAPH_DIR)
    set(A_GRAPH_DIR ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 120)
  endif()
  add_executable(${A_NAME} ${A_SOURCES})
  set_target_properties(${A_NAME} PROPERTIES CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON)
  target_link_libraries(${A_NAME} PRIVATE Ambidex::testing GTest::gtest_main ${A_DEPS})
  set(plugin_path "")
  foreach(p ${A_PLUGINS})
    add_dependencies(${A_NAME} ${p})
    get_target_property(dir ${p} LIBRARY_OUTPUT_DIRECTORY)
    if(NOT dir)
      get_target_property(dir ${p} BINARY_DIR)
    endif()
    list(APPEND plugin_path ${dir})
  endforeach()
  list(REMOVE_DUPLICATES plugin_path)
  string(REPLACE ";" ":" plugin_path "${plugin_path}")
  # The environment through a launcher: gtest_discover_tests (CMake 3.25) splits an ENVIRONMENT
  # list into separate arguments, so only its first variable would reach the test.
  set_property(TARGET ${A_NAME} PROPERTY CROSSCOMPILING_EMULATOR ${CMAKE_COMMAND} -E env
    "AMBIDEX_PLUGIN_PATH=${plugin_path}" "CYCLONEDDS_URI=file://${Ambidex_TEST_DDS_CONFIG}"
    "AMBIDEX_TEST_GRAPH_DIR=${A_GRAPH_DIR}")
  gtest_discover_tests(${A_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${A_TIMEOUT})
endfunction()
