# The scene generator: the grasp rule per shape, every family's promise on many seeds (checked
# again independently of the generator's own checks), the scene files it writes.
ambidex_test(NAME grasp_rules_test SOURCES grasp_rules_test.cpp DEPS ambidex_scene_generator)
ambidex_test(NAME kitchen_generator_test SOURCES kitchen_generator_test.cpp
  DEPS ambidex_scene_generator ambidex_planning ambidex_scene TIMEOUT 600 SLOW)
ambidex_test(NAME grasp_refusal_test SOURCES grasp_refusal_test.cpp
  DEPS ambidex_scene_generator ambidex_planning ambidex_scene TIMEOUT 600 SLOW)
