# ambidex_planning: the DDS-free planning core (C-space, termination, k-d tree, RRT-Connect,
# shortcut smoothing, synthetic problems). Robot-agnostic: it links no model or collision code.
ambidex_library(NAME ambidex_planning SHARED EXPORT_NAME planning
  SOURCES
    kd_tree.cpp
    path.cpp
    planner_status.cpp
    rrt_connect.cpp
    search_tree.cpp
    shortcut_smoother.cpp
    state_space.cpp
    synthetic_problems.cpp
    termination_condition.cpp
    validity.cpp
  DEPS fmt::fmt Threads::Threads)
