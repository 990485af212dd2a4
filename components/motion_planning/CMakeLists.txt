# ambidex_planning: the DDS-free planning core (C-space, termination, k-d tree, RRT-Connect,
# shortcut smoothing, synthetic problems) and, on top of the robot-agnostic kinematics of
# ambidex_model, the probabilistic IK solver and the IK-based planners. It never links collision
# code: validity comes in through framework/robotics/collision/validator.hpp (header-only interfaces).
# The exceptions are grasp_planning_problem.cpp, the scene -> MultiEEF-RRT setup shared by
# `ambidex plan` and `ambidex bench plan`, grasp_check.cpp (the hand placed at each grasp of
# a scene) and clearance.cpp, which link collision and scene.
ambidex_library(NAME ambidex_planning SHARED EXPORT_NAME planning
  SOURCES
    approach_line.cpp
    clearance.cpp
    goal_shortcut.cpp
    grasp_check.cpp
    grasp_planning_problem.cpp
    ik_rrt.cpp
    ik_solver.cpp
    kd_tree.cpp
    multi_eef_rrt.cpp
    path.cpp
    planner_status.cpp
    rrt_connect.cpp
    search_tree.cpp
    shortcut_smoother.cpp
    state_space.cpp
    synthetic_problems.cpp
    termination_condition.cpp
    validity.cpp
  DEPS ambidex_model ambidex_collision ambidex_scene Eigen3::Eigen TBB::tbb fmt::fmt
    Threads::Threads)

add_subdirectory(component)
