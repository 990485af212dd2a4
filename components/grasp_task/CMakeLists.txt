# ambidex_grasp_task: the DDS-free grasp task (state machine, lift planner); the component and
# its plugin in component/. The `ambidex` tool links the library (the demo's summary uses it).
ambidex_library(NAME ambidex_grasp_task SHARED EXPORT_NAME grasp_task
  SOURCES grasp_task.cpp lift_planner.cpp head_aim.cpp recovery.cpp
  DEPS ambidex_planning ambidex_model fmt::fmt Eigen3::Eigen)
add_subdirectory(component)
