# The planner plugin shipped with Ambidex (`rrt_connect`) and the planner interface third-party
# planner plugins implement (planner.hpp, register_planners.hpp; header-only).
include(AmbidexPlugin)
ambidex_add_plugin(NAME ambidex_planners
  SOURCES plugin.cpp rrt_connect_planner.cpp
  DEPS ambidex_planning fmt::fmt)
target_include_directories(ambidex_planners PRIVATE ${PROJECT_SOURCE_DIR})
