# ambidex_scene_generator: seeded kitchens in families, with the grasp rule per shape and the
# checks of each family's promise (IK, collision, the head's view): `ambidex scene generate` and
# the `ambidex bench grasp` sweep.
ambidex_library(NAME ambidex_scene_generator SHARED EXPORT_NAME scene_generator
  SOURCES grasp_rules.cpp kitchen_checker.cpp kitchen_generator.cpp scene_yaml.cpp
  DEPS ambidex_scene ambidex_model ambidex_planning ambidex_perception ambidex_collision
    fmt::fmt Eigen3::Eigen)
