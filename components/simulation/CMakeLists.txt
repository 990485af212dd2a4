# The Simbody robot simulator (DDS-free). Compiled as C++17 because Simbody 3.7's headers do not
# compile as C++20; the public headers carry no SimTK types and are C++20-safe.
ambidex_library(NAME ambidex_simulation SHARED CXX17 EXPORT_NAME simulation
  SOURCES
    body_plan.cpp
    command_channel.cpp
    command_gate.cpp
    encoder_model.cpp
    hand_contact.cpp
    scene_contact.cpp
    simulator.cpp
    simulator_params.cpp
    tree_dynamics.cpp
  DEPS Eigen3::Eigen fmt::fmt
  PRIVATE_DEPS SimTKsimbody SimTKmath SimTKcommon urdfdom::urdfdom_model ccd)

# component/: the thin DDS component (C++20) and the plugin that registers it for graphs.
add_subdirectory(component)
