# ambidex_planning: the DDS-free planning core (C-space, termination, k-d tree, RRT-Connect,
# shortcut smoothing, synthetic problems) and, on top of the robot-agnostic kinematics of
# ambidex_model, the probabilistic IK solver and the IK-based planners. It never links collision
# code: validity comes in through framework/robotics/collision/validator.hpp (header-only interfaces).
# The exceptions are grasp_planning_problem.cpp, the scene -> MultiEEF-RRT setup shared by
# `ambidex plan` and `ambidex bench plan`, and grasp_check.cpp (the hand placed at each grasp of
# a scene), which it uses; they are built only when collision and scene exist.
set(planning_sources
  kd_tree.cpp
  path.cpp
  planner_status.cpp
  rrt_connect.cpp
  search_tree.cpp
  shortcut_smoother.cpp
  state_space.cpp
  synthetic_problems.cpp
  termination_condition.cpp
  validity.cpp)
set(planning_deps fmt::fmt Threads::Threads)
if(TARGET ambidex_model)
  list(APPEND planning_sources ik_solver.cpp ik_rrt.cpp multi_eef_rrt.cpp goal_shortcut.cpp)
  list(APPEND planning_deps ambidex_model Eigen3::Eigen TBB::tbb)
  if(TARGET ambidex_collision AND TARGET ambidex_scene)
    list(APPEND planning_sources grasp_planning_problem.cpp grasp_check.cpp clearance.cpp)
    list(APPEND planning_deps ambidex_collision ambidex_scene)
  endif()
endif()
ambidex_library(NAME ambidex_planning SHARED EXPORT_NAME planning
  SOURCES ${planning_sources}
  DEPS ${planning_deps})

if(TARGET ambidex_framework)
  add_subdirectory(component)
endif()
