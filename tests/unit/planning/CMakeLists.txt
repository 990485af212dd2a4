# Unit tests of ambidex_planning (DDS-free, synthetic problems only).
ambidex_test(NAME planning_test
  SOURCES
    kd_tree_test.cpp
    random_test.cpp
    rrt_connect_test.cpp
    shortcut_smoother_test.cpp
    state_space_test.cpp
    termination_condition_test.cpp
    validity_test.cpp
  DEPS ambidex_planning)

# A separate binary: it replaces the global operator new to count allocations in Solve().
ambidex_test(NAME planning_alloc_test SOURCES allocation_test.cpp
  DEPS ambidex_planning ambidex_model ambidex_test_allocation_counter)

# The IK solver needs the kinematics library (ARMAR-III chains from robots/armar3/).
ambidex_test(NAME planning_ik_test SOURCES ik_solver_test.cpp ik_rrt_test.cpp multi_eef_rrt_test.cpp
  goal_shortcut_test.cpp approach_line_test.cpp
  DEPS ambidex_planning ambidex_model)

# `ambidex plan` end to end (runs the built bin/ambidex).
ambidex_test(NAME planning_command_test SOURCES plan_command_test.cpp
  DEPS ambidex_model ambidex_collision ambidex_scene nlohmann_json::nlohmann_json
  ambidex_test_run_tool)

# Grasp checks and the planner's refusal of palm-inside grasps; `ambidex scene check` end to end.
ambidex_test(NAME planning_grasp_check_test SOURCES grasp_check_test.cpp
  DEPS ambidex_planning ambidex_model ambidex_collision ambidex_scene fmt::fmt
  nlohmann_json::nlohmann_json ambidex_test_run_tool)

# Clearance from the bodies that are not the target (grown shapes, the planner's start check).
ambidex_test(NAME planning_clearance_test SOURCES clearance_test.cpp
  DEPS ambidex_planning ambidex_scene ambidex_model ambidex_collision)

# The scene check of plan and demo (CheckScene): CheckScene itself, the planning problem of a
# scene file, and `ambidex plan` / `ambidex demo` giving one verdict.
ambidex_test(NAME planning_scene_check_test SOURCES scene_check_test.cpp
  DEPS ambidex_planning ambidex_model ambidex_scene ambidex_test_run_tool)

# Far objects: the platform joins the chains where the arm reaches no grasp (kitchen_far.yaml).
ambidex_test(NAME planning_platform_test SOURCES platform_planning_test.cpp
  DEPS ambidex_planning ambidex_model ambidex_scene)
