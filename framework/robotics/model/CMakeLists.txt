# Kinematics: URDF -> KinematicTree (FK, Jacobians, limits, collision primitives), chains, the
# end-effector files and the joint-name map (joint states by name -> configuration vector).
# DDS-free: Eigen, urdfdom, tinyxml2 (line numbers), yaml-cpp.
ambidex_library(NAME ambidex_model SHARED EXPORT_NAME model
  SOURCES
    kinematic_tree.cpp
    urdf_checks.cpp
    chain.cpp
    chain_reach.cpp
    end_effector_set.cpp
    planar_base.cpp
    yaml_reader.cpp
    joint_map.cpp
  DEPS Eigen3::Eigen fmt::fmt
  PRIVATE_DEPS urdfdom::urdfdom_model tinyxml2::tinyxml2 yaml-cpp)
