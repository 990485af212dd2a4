# ambidex_execution: the DDS-free execution core of section V (C-space path follower with
# temporary goals, Algorithm 1 ComputeCSpaceDelta for the visual correction).
ambidex_library(NAME ambidex_execution SHARED EXPORT_NAME execution
  SOURCES
    cspace_delta.cpp
    gaze_controller.cpp
    marker_calibration.cpp
    path_executor.cpp
    trajectory_follower.cpp
  DEPS ambidex_model Eigen3::Eigen fmt::fmt)

# The DDS component and its plugin.
add_subdirectory(component)
