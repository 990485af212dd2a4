ambidex_test(NAME perception_test
  SOURCES stereo_camera_test.cpp scene_localizer_test.cpp self_occlusion_test.cpp
  DEPS ambidex_perception)
# Own binary: it links the operator new counter (tests/support).
ambidex_test(NAME perception_queue_test SOURCES delay_queue_test.cpp
  DEPS ambidex_perception ambidex_test_allocation_counter)
ambidex_test(NAME perception_defaults_test SOURCES perception_defaults_test.cpp
  DEPS ambidex_perception_component)
