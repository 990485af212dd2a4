# Library of the `ambidex bench` commands (statistics, progress, problem sets), then the tool.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
# Library of the `ambidex demo` report (analysis, SVG plots, summary.json).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/report/CMakeLists.txt)
  add_subdirectory(report)
endif()
# Library of one demo run (`ambidex demo`, `ambidex bench grasp`).
add_subdirectory(demo)
# Library of the generated scenes (`ambidex scene generate`, `ambidex bench grasp`).
add_subdirectory(scene_generator)
add_subdirectory(ambidex)
