# Library of the `ambidex bench` commands (statistics, progress, problem sets), then the tool.
add_subdirectory(bench)
# Library of the `ambidex demo` report (analysis, SVG plots, summary.json).
add_subdirectory(report)
# Library of one demo run (`ambidex demo`, `ambidex bench grasp`).
add_subdirectory(demo)
# Library of the generated scenes (`ambidex scene generate`, `ambidex bench grasp`).
add_subdirectory(scene_generator)
add_subdirectory(ambidex)
