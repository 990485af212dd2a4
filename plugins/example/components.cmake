# The example components (owned by the runtime engineer); included by plugins/example/CMakeLists.txt
# both inside the Ambidex build and in an outside project against an installed Ambidex.
set(ambidex_example_sources
  ${CMAKE_CURRENT_LIST_DIR}/talker.cpp
  ${CMAKE_CURRENT_LIST_DIR}/listener.cpp)
ambidex_add_plugin(NAME ambidex_example SOURCES ${ambidex_example_sources}
  ${CMAKE_CURRENT_LIST_DIR}/plugin.cpp)
if(NOT AMBIDEX_EXAMPLE_OUTSIDE)
  # The same components linked directly, for the runtime's unit tests and benchmarks.
  ambidex_library(NAME ambidex_example_components STATIC SOURCES ${ambidex_example_sources}
    DEPS ambidex_framework)
endif()
