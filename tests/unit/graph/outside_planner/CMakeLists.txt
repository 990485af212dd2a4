# An OUTSIDE planner plugin project, built by install_test.cmake against an installed Ambidex
# only (never added to the Ambidex build): what a third-party planner developer writes.
#   cmake -S tests/unit/graph/outside_planner -B <dir> -DCMAKE_PREFIX_PATH=<ambidex prefix>
#         -DPLANNER_SOURCE=<a planner plugin .cpp>
# The source is the third-party test planner of tests/unit/planners ("acme::via_point"), so the
# in-tree and the outside build compile the same file.
cmake_minimum_required(VERSION 3.22)
project(AmbidexOutsidePlanner VERSION 0.1.0 LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Ambidex REQUIRED CONFIG)
if(NOT TARGET Ambidex::planning)
  message(FATAL_ERROR "this Ambidex installation has no Ambidex::planning (AMBIDEX_HAS_PLANNING=${AMBIDEX_HAS_PLANNING})")
endif()
if(NOT PLANNER_SOURCE)
  message(FATAL_ERROR "set -DPLANNER_SOURCE=<planner plugin source file>")
endif()

# The planner API (plugins/planners/planner.hpp, register_planners.hpp) and the planning core
# come from the installed package.
ambidex_add_plugin(NAME acme_planners SOURCES ${PLANNER_SOURCE} DEPS Ambidex::planning)
