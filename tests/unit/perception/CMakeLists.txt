ambidex_test(NAME perception_test
  SOURCES stereo_camera_test.cpp scene_localizer_test.cpp
  DEPS ambidex_perception)
