# ambidex_sphere_collision: a robot-agnostic sphere-model collision backend (robot = spheres per
# link from the URDF, world = spheres / boxes / capsules / cylinders, closed-form tests, no
# libccd) implementing collision::SegmentValidator. Used by `ambidex bench mbm`.
ambidex_library(NAME ambidex_sphere_collision SHARED EXPORT_NAME sphere_collision
  SOURCES sphere_world.cpp sphere_robot_model.cpp sphere_kinematics.cpp sphere_state_validator.cpp
  DEPS ambidex_model ambidex_collision Eigen3::Eigen fmt::fmt)
# The sphere loops are written to vectorise: no errno from sqrt, so it stays a vector instruction.
# No contraction into fused multiply-adds: a state checked in a lane of a batch must give bit for
# bit the single-state answer (only matters where the target has FMA).
# -Wno-psabi: the lane vectors (sphere_lanes.hpp) never cross a non-inlined call, so GCC's note
# that 32-byte vector arguments change the ABI without AVX does not apply.
target_compile_options(ambidex_sphere_collision PRIVATE -O3 -fno-math-errno -ffp-contract=off
  -Wno-psabi)
