# Collision checking (DDS-free): exact primitive tests (closed form + libccd), the broad phase,
# CollisionWorld / CollisionChecker, and the StateValidator / MotionValidator implementations.
ambidex_library(NAME ambidex_collision SHARED EXPORT_NAME collision
  SOURCES primitives.cpp sphere_cover.cpp collision_world.cpp collision_checker.cpp
    robot_state_validator.cpp discrete_motion_validator.cpp motion_bound.cpp
    kinematic_tree_adapter.cpp
  DEPS Eigen3::Eigen fmt::fmt ambidex_scene ambidex_model
  PRIVATE_DEPS ccd)
