# Simulated stereo perception (DDS-free): the pinhole stereo pair, the true-vs-believed head,
# object/obstacle localization and hand-marker tracking. The DDS component adapter comes later.
ambidex_library(NAME ambidex_perception SHARED EXPORT_NAME perception
  SOURCES
    stereo_camera.cpp
    stereo_head.cpp
    scene_localizer.cpp
    hand_marker_tracker.cpp
  DEPS ambidex_model ambidex_scene Eigen3::Eigen fmt::fmt)
