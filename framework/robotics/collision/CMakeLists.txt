# Collision checking (DDS-free): exact primitive tests (closed form + libccd), the broad phase,
# CollisionWorld / CollisionChecker, and the StateValidator / MotionValidator implementations.
set(_collision_sources primitives.cpp sphere_cover.cpp collision_world.cpp collision_checker.cpp
  robot_state_validator.cpp discrete_motion_validator.cpp motion_bound.cpp)
set(_collision_deps Eigen3::Eigen fmt::fmt ambidex_scene)
if(TARGET ambidex_model AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/kinematic_tree_adapter.cpp)
  list(APPEND _collision_sources kinematic_tree_adapter.cpp)
  list(APPEND _collision_deps ambidex_model)
endif()
ambidex_library(NAME ambidex_collision SHARED EXPORT_NAME collision
  SOURCES ${_collision_sources}
  DEPS ${_collision_deps}
  PRIVATE_DEPS ccd)
