# ambidex_sphere_collision: a robot-agnostic sphere-model collision backend (robot = spheres per
# link from the URDF, world = spheres / boxes / capsules / cylinders, closed-form tests, no
# libccd) implementing collision::StateValidator. Used by `ambidex bench mbm`.
ambidex_library(NAME ambidex_sphere_collision SHARED EXPORT_NAME sphere_collision
  SOURCES sphere_world.cpp sphere_robot_model.cpp sphere_state_validator.cpp
  DEPS ambidex_model ambidex_collision Eigen3::Eigen fmt::fmt)
# The sphere loops are written to vectorise: no errno from sqrt, so it stays a vector instruction.
target_compile_options(ambidex_sphere_collision PRIVATE -fno-math-errno)
