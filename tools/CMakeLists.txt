# Library of the `ambidex bench` commands (statistics, progress, problem sets), then the tool.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
add_subdirectory(ambidex)
