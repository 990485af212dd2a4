# Simulated stereo perception (DDS-free): the pinhole stereo pair, the true-vs-believed head,
# object/obstacle localization, hand-marker tracking, the latency queue and self-occlusion.
# component/: the perception::Perception DDS component and its plugin.
ambidex_library(NAME ambidex_perception SHARED EXPORT_NAME perception
  SOURCES
    stereo_camera.cpp
    stereo_head.cpp
    scene_localizer.cpp
    hand_marker_tracker.cpp
    self_occlusion.cpp
  DEPS ambidex_model ambidex_scene ambidex_collision Eigen3::Eigen fmt::fmt)

add_subdirectory(component)
