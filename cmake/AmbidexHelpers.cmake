# Small helpers shared by every folder. Warnings are errors everywhere.
set(AMBIDEX_WARNINGS -Wall -Wextra -Werror)

# ambidex_library(NAME <target> [SHARED|STATIC] SOURCES ... DEPS ... [CXX17])
# A library whose public include root is the repository root (include paths are repo-relative:
# #include "framework/robotics/model/kinematic_tree.hpp"). CXX17 is for translation units that
# include <Simbody.h>, whose 3.7 headers do not compile as C++20.
function(ambidex_library)
  cmake_parse_arguments(A "SHARED;STATIC;CXX17;NO_INSTALL" "NAME;EXPORT_NAME" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(kind STATIC)
  if(A_SHARED)
    set(kind SHARED)
  endif()
  add_library(${A_NAME} ${kind} ${A_SOURCES})
  target_include_directories(${A_NAME} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ambidex>)
  target_compile_options(${A_NAME} PRIVATE ${AMBIDEX_WARNINGS})
  target_link_libraries(${A_NAME} PUBLIC ${A_DEPS} PRIVATE ${A_PRIVATE_DEPS})
  if(A_CXX17)
    set_target_properties(${A_NAME} PROPERTIES CXX_STANDARD 17)
  endif()
  if(A_EXPORT_NAME)
    set_target_properties(${A_NAME} PROPERTIES EXPORT_NAME ${A_EXPORT_NAME})
    add_library(Ambidex::${A_EXPORT_NAME} ALIAS ${A_NAME})
  endif()
endfunction()

# ambidex_test(NAME <target> SOURCES ... DEPS ... [BUILD_DEPS ...] [LABELS ...] [SERIAL] [SLOW])
# A GoogleTest executable; every TEST becomes one ctest entry so `ctest -j` runs them in parallel.
# It compiles with the flags of ambidex_test_base and reuses one precompiled header
# (tests/support/CMakeLists.txt). BUILD_DEPS are targets built first (the `ambidex` tool, plugins).
# SLOW marks a test of whole runs that a sanitizer makes many times slower and whose code other
# tests run: with AMBIDEX_SKIP_SLOW_TESTS (the CI's sanitizer job) it is not built at all.
option(AMBIDEX_SKIP_SLOW_TESTS "Leave out the tests marked SLOW (the CI's sanitizer job)" OFF)
function(ambidex_test)
  cmake_parse_arguments(A "SERIAL;SLOW" "NAME;TIMEOUT" "SOURCES;DEPS;BUILD_DEPS;LABELS" ${ARGN})
  if(A_SLOW AND AMBIDEX_SKIP_SLOW_TESTS)
    return()
  endif()
  add_executable(${A_NAME} ${A_SOURCES})
  if(A_BUILD_DEPS)
    add_dependencies(${A_NAME} ${A_BUILD_DEPS})
  endif()
  target_link_libraries(${A_NAME} PRIVATE ${A_DEPS} ambidex_test_base GTest::gtest_main)
  target_precompile_headers(${A_NAME} REUSE_FROM ambidex_test_pch)
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 120)
  endif()
  # The environment through a launcher: gtest_discover_tests (CMake 3.25) splits an ENVIRONMENT
  # list into separate arguments, so only its first variable would reach the test.
  set_property(TARGET ${A_NAME} PROPERTY CROSSCOMPILING_EMULATOR ${CMAKE_COMMAND} -E env
    "AMBIDEX_PLUGIN_PATH=${AMBIDEX_BUILD_PLUGIN_DIR}"
    "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/tests/dds/loopback.xml"
    "AMBIDEX_TEST_GRAPH_DIR=${PROJECT_SOURCE_DIR}")
  set(props TIMEOUT ${A_TIMEOUT})
  if(A_LABELS)
    list(APPEND props LABELS "${A_LABELS}")
  endif()
  if(A_SERIAL)
    list(APPEND props RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(${A_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES ${props})
endfunction()

# ambidex_benchmark(NAME <target> SOURCES ... DEPS ...)
function(ambidex_benchmark)
  if(NOT AMBIDEX_BUILD_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(A "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_executable(${A_NAME} ${A_SOURCES})
  target_compile_options(${A_NAME} PRIVATE ${AMBIDEX_WARNINGS})
  target_link_libraries(${A_NAME} PRIVATE ${A_DEPS} benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${A_NAME} PRIVATE
    AMBIDEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}" AMBIDEX_BINARY_DIR="${PROJECT_BINARY_DIR}")
endfunction()
