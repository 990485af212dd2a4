# The example plugin (example::Talker, example::Listener). This file builds it both inside the
# Ambidex tree and as an OUTSIDE project against an installed Ambidex, the way a third-party
# plugin developer would:
#   cmake -S plugins/example -B build-example -DCMAKE_PREFIX_PATH=<ambidex prefix>
# components.cmake (the sources) defines the plugin target with
#   ambidex_add_plugin(NAME ambidex_example SOURCES ...)
# and includes its headers as "plugins/example/<file>.hpp".
cmake_minimum_required(VERSION 3.22)

if(NOT PROJECT_NAME STREQUAL "Ambidex")
  # Outside project: only the installed package is used.
  project(AmbidexExamplePlugin VERSION 0.1.0 LANGUAGES C CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  find_package(Ambidex REQUIRED CONFIG)
  # The sources include their headers repo-relative ("plugins/example/talker.hpp"); give them
  # that root without exposing the rest of the repository (the framework headers must come
  # from the installed tree).
  file(GLOB example_headers ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
  file(COPY ${example_headers} DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/include/plugins/example)
  set(AMBIDEX_EXAMPLE_INCLUDE_DIR ${CMAKE_CURRENT_BINARY_DIR}/include)
  set(AMBIDEX_EXAMPLE_OUTSIDE ON)
else()
  include(AmbidexPlugin)
  set(AMBIDEX_EXAMPLE_OUTSIDE OFF)
endif()

include(${CMAKE_CURRENT_LIST_DIR}/components.cmake)

if(AMBIDEX_EXAMPLE_OUTSIDE)
  get_property(example_targets DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t ${example_targets})
    target_include_directories(${t} PRIVATE ${AMBIDEX_EXAMPLE_INCLUDE_DIR})
  endforeach()
endif()
