#pragma once
/// @file
/// Builds a Simulator for a scene file (docs/scene-format.md): the scene's robot at its pose,
/// in its start configuration, with its obstacles (fixed) and objects (graspable).
/// Separate from Simulator so that the simulator library does not depend on the scene library.
#include <memory>

#include "components/simulation/simulator.hpp"
#include "framework/robotics/scene/scene.hpp"

namespace ambidex::simulation {

/// @param params robot_pose is replaced by the scene's.
/// @param object_mass mass given to every object [kg] (scene files carry no masses).
/// @throws ambidex::InputError as Simulator, or with `file:line:col` for a start joint the robot
///   does not have.
std::unique_ptr<Simulator> MakeSimulator(const scene::Scene& scene, SimulatorParams params,
                                         double object_mass = 0.5);

}  // namespace ambidex::simulation
